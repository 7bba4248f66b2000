//! A ray with everything traversal and the watertight triangle test precompute once per ray.

use cherenkov_core::math::Vec3;

/// A ray prepared for BVH traversal (reciprocal direction, octant) and for the watertight triangle
/// test (axis permutation and shear, Woop, Benthin & Wald 2013).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TraversalRay {
    /// Origin.
    pub o: Vec3,
    /// Direction.
    pub d: Vec3,
    /// Component-wise reciprocal of the direction (infinite for zero components).
    pub inv_d: Vec3,
    /// Sign of each direction component (true: negative).
    pub neg: [bool; 3],
    /// The dominant direction axis; the triangle test's other two axes follow it cyclically
    /// (`kx = kz + 1`, `ky = kz + 2`, mod 3).
    pub kz: usize,
    /// Shear constants: `(d[kx]/d[kz], d[ky]/d[kz], 1/d[kz])`, stored as multipliers.
    pub shear: Vec3,
}

impl TraversalRay {
    /// Prepares a ray `o + t d`.
    #[inline]
    pub fn new(o: Vec3, d: Vec3) -> TraversalRay {
        let inv_d = Vec3::ONE / d;
        let a = d.abs();
        let kz = if a.x > a.y {
            if a.x > a.z {
                0
            } else {
                2
            }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let kx = if kz == 2 { 0 } else { kz + 1 };
        let ky = if kx == 2 { 0 } else { kx + 1 };
        let dz = d[kz];
        // `1 / dz` is `inv_d[kz]` bit for bit: one division fewer.
        let inv_dz = inv_d[kz];
        TraversalRay {
            o,
            d,
            inv_d,
            neg: [
                inv_d.x.is_sign_negative(),
                inv_d.y.is_sign_negative(),
                inv_d.z.is_sign_negative(),
            ],
            kz,
            shear: Vec3::new(d[kx] / dz, d[ky] / dz, inv_dz),
        }
    }

    /// True if the direction is usable (finite and not zero).
    pub fn is_valid(&self) -> bool {
        // `0 x` is 0 for a finite `x` and NaN for an infinite or NaN one: one vector compare
        // checks all six coordinates (the three `is_finite` pairs cost three times as much).
        let f = self.o * 0.0 + self.d * 0.0;
        f.cmpeq(Vec3::ZERO).all() && self.d.cmpne(Vec3::ZERO).any()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn valid_only_for_finite_origin_and_nonzero_finite_direction() {
        let ok = TraversalRay::new(Vec3::new(1.0, -2.0, 3.0), Vec3::new(0.0, 0.0, -1e-30));
        assert!(ok.is_valid());
        assert!(TraversalRay::new(Vec3::MAX, Vec3::MIN).is_valid());
        assert!(!TraversalRay::new(Vec3::ONE, Vec3::ZERO).is_valid());
        assert!(!TraversalRay::new(Vec3::ONE, -Vec3::ZERO).is_valid());
        for bad in [f32::INFINITY, f32::NEG_INFINITY, f32::NAN] {
            for axis in 0..3 {
                let mut v = Vec3::new(0.5, 0.25, 1.0);
                v[axis] = bad;
                assert!(!TraversalRay::new(v, Vec3::X).is_valid(), "o {v}");
                assert!(!TraversalRay::new(Vec3::ZERO, v).is_valid(), "d {v}");
            }
        }
    }
}
