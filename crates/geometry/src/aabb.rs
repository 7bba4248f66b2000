//! Axis-aligned bounding boxes: what the BVH stores and what every primitive reports.

use cherenkov_core::math::Vec3;

/// A box `[min, max]`; empty when `min > max` on some axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Aabb {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box: the identity of [`Aabb::union`].
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// The smallest box holding all `points`.
    pub fn from_points(points: &[Vec3]) -> Aabb {
        let mut b = Aabb::EMPTY;
        for &p in points {
            b.grow(p);
        }
        b
    }

    /// Extends the box to hold `p`.
    #[inline]
    pub fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// The smallest box holding both.
    #[inline]
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// Whether the ray may meet the box within `(0, t_max)`: the slab test of the BVH's nodes, as
    /// conservative (the far distances padded for rounding; a slab whose distances are NaN, the ray
    /// running in its plane, restricts nothing). Never true for an empty box.
    #[inline]
    pub fn may_meet(&self, r: &crate::traversal_ray::TraversalRay, t_max: f32) -> bool {
        let (mut enter, mut exit) = (0.0f32, t_max);
        for a in 0..3 {
            let (near, far) = if r.neg[a] {
                (self.max[a], self.min[a])
            } else {
                (self.min[a], self.max[a])
            };
            let t0 = (near - r.o[a]) * r.inv_d[a];
            let t1 = (far - r.o[a]) * r.inv_d[a] * crate::bvh::FAR_PAD;
            if t0 > enter {
                enter = t0;
            }
            if t1 < exit {
                exit = t1;
            }
        }
        enter <= exit && !self.is_empty()
    }

    /// True if the box holds no point.
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y && self.min.z <= self.max.z)
    }

    /// Surface area (0 for an empty box).
    #[inline]
    pub fn surface_area(&self) -> f32 {
        let d = self.max - self.min;
        if d.x < 0.0 || d.y < 0.0 || d.z < 0.0 {
            return 0.0;
        }
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }

    /// The box grown on every side by a small relative margin, so that boxes computed by transforming
    /// other boxes in `f32` still contain what they bound despite rounding.
    pub fn padded(&self) -> Aabb {
        let m = self.min.abs().max(self.max.abs()).max_element();
        let ext = (self.max - self.min).max_element();
        let pad = 4.0 * f32::EPSILON * m.max(ext) + f32::MIN_POSITIVE;
        Aabb {
            min: self.min - Vec3::splat(pad),
            max: self.max + Vec3::splat(pad),
        }
    }

    /// The eight corners.
    pub fn corners(&self) -> [Vec3; 8] {
        let mut c = [Vec3::ZERO; 8];
        for (i, ci) in c.iter_mut().enumerate() {
            *ci = Vec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            );
        }
        c
    }
}

impl Default for Aabb {
    fn default() -> Self {
        Aabb::EMPTY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_area_and_emptiness() {
        let a = Aabb::from_points(&[Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0)]);
        assert!((a.surface_area() - 22.0).abs() < 1e-6);
        assert!(Aabb::EMPTY.is_empty() && !a.is_empty());
        assert_eq!(Aabb::EMPTY.union(&a), a);
        assert_eq!(Aabb::EMPTY.surface_area(), 0.0);
        let p = a.padded();
        assert!(p.min.cmplt(a.min).all() && p.max.cmpgt(a.max).all());
    }

    #[test]
    fn may_meet_is_conservative_for_flat_boxes() {
        use crate::traversal_ray::TraversalRay;
        // A flat light-like quad's box: y = 1.98 exactly.
        let b = Aabb {
            min: Vec3::new(-0.24, 1.98, -0.22),
            max: Vec3::new(0.23, 1.98, 0.16),
        };
        let up = |o: Vec3, d: Vec3| TraversalRay::new(o, d);
        // Straight up from below, and obliquely through it.
        assert!(b.may_meet(&up(Vec3::new(0.0, 0.0, 0.0), Vec3::Y), f32::INFINITY));
        assert!(b.may_meet(
            &up(Vec3::new(-0.5, 0.0, 0.0), Vec3::new(0.25, 1.0, 0.0)),
            10.0
        ));
        // In its plane (the y slab is NaN or zero-width): not ruled out.
        assert!(b.may_meet(&up(Vec3::new(-1.0, 1.98, 0.0), Vec3::X), f32::INFINITY));
        // Beside it, away from it, or stopped short of it.
        assert!(!b.may_meet(&up(Vec3::new(1.0, 0.0, 0.0), Vec3::Y), f32::INFINITY));
        assert!(!b.may_meet(&up(Vec3::ZERO, -Vec3::Y), f32::INFINITY));
        assert!(!b.may_meet(&up(Vec3::ZERO, Vec3::Y), 1.9));
        assert!(!Aabb::EMPTY.may_meet(&up(Vec3::ZERO, Vec3::Y), f32::INFINITY));
    }
}
