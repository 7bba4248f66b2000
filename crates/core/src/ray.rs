//! Rays and robust spawning of secondary rays from surfaces.

use crate::math::Vec3;

/// A ray `o + t d`, valid for `t` in `(0, t_max)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction (not necessarily unit length; shapes must not assume it is).
    pub d: Vec3,
    /// Farthest parameter of interest.
    pub t_max: f32,
}

impl Ray {
    /// A ray with unbounded extent.
    pub fn new(o: Vec3, d: Vec3) -> Ray {
        Ray {
            o,
            d,
            t_max: f32::INFINITY,
        }
    }

    /// Point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }
}

/// Offsets a surface point along its geometric normal, towards the side `w` leaves to, so a ray
/// spawned there cannot re-hit the surface it starts on.
///
/// Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems
/// ch. 6 (2019): move the point by a fixed number of float ulps (integer offset), which scales with the
/// magnitude of the coordinates, and by a tiny absolute amount near the origin.
#[inline]
pub fn offset_origin(p: Vec3, ng: Vec3, w: Vec3) -> Vec3 {
    const ORIGIN: f32 = 1.0 / 32.0;
    const FLOAT_SCALE: f32 = 1.0 / 65536.0;
    const INT_SCALE: f32 = 256.0;
    let n = if ng.dot(w) < 0.0 { -ng } else { ng };
    let of_i = [
        (INT_SCALE * n.x) as i32,
        (INT_SCALE * n.y) as i32,
        (INT_SCALE * n.z) as i32,
    ];
    let pc = [p.x, p.y, p.z];
    let nc = [n.x, n.y, n.z];
    let mut out = [0.0f32; 3];
    for k in 0..3 {
        let bits = pc[k].to_bits() as i32;
        let shifted = bits.wrapping_add(if pc[k] < 0.0 { -of_i[k] } else { of_i[k] });
        let p_i = f32::from_bits(shifted as u32);
        out[k] = if pc[k].abs() < ORIGIN {
            pc[k] + FLOAT_SCALE * nc[k]
        } else {
            p_i
        };
    }
    Vec3::new(out[0], out[1], out[2])
}

/// A ray leaving surface point `p` (geometric normal `ng`) in direction `d`.
#[inline]
pub fn spawn_ray(p: Vec3, ng: Vec3, d: Vec3) -> Ray {
    Ray::new(offset_origin(p, ng, d), d)
}

/// A shadow ray from surface point `p` towards point `target`, stopping just short of it.
#[inline]
pub fn spawn_ray_to(p: Vec3, ng: Vec3, target: Vec3) -> Ray {
    let o = offset_origin(p, ng, target - p);
    Ray {
        o,
        d: target - o,
        t_max: 1.0 - 1e-4,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_moves_to_the_side_of_w() {
        let p = Vec3::new(123.456, -7.0, 0.001);
        let n = Vec3::new(0.0, 0.0, 1.0);
        let up = offset_origin(p, n, Vec3::Z);
        let down = offset_origin(p, n, -Vec3::Z);
        assert!(up.z > p.z && down.z < p.z);
        let far = Vec3::new(0.0, 0.0, 5000.0);
        assert!(offset_origin(far, n, Vec3::Z).z > far.z);
        assert!(offset_origin(far, n, -Vec3::Z).z < far.z);
    }
}
