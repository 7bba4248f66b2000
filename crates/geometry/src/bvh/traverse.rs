//! Iterative BVH traversal: slab tests against the precomputed reciprocal direction, near child first.

use super::{Bvh, Node, MAX_DEPTH};
use crate::traversal_ray::TraversalRay;

/// Rounding allowance on the far slab distance (pbrt-v4: `1 + 2 gamma(3)`), so that boxes of flat
/// primitives are never missed by the rounding of the slab test.
const FAR_PAD: f32 = 1.0 + 2.0 * crate::shapes::triangle::gamma(3);

/// `max` that ignores a NaN first argument (maps to one `maxss`).
#[inline(always)]
fn fmax(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// `min` that ignores a NaN first argument.
#[inline(always)]
fn fmin(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// True if the ray meets the node's box within `(0, t_max)`. A slab whose distances are NaN (the ray
/// runs inside the slab's plane) does not restrict the interval, which keeps flat boxes conservative.
#[inline(always)]
fn hit_box(n: &Node, r: &TraversalRay, t_max: f32) -> bool {
    let (lo, hi) = (&n.min, &n.max);
    let sel = |axis: usize| {
        if r.neg[axis] {
            (hi[axis], lo[axis])
        } else {
            (lo[axis], hi[axis])
        }
    };
    let (x0, x1) = sel(0);
    let (y0, y1) = sel(1);
    let (z0, z1) = sel(2);
    let tx0 = (x0 - r.o.x) * r.inv_d.x;
    let tx1 = (x1 - r.o.x) * r.inv_d.x * FAR_PAD;
    let ty0 = (y0 - r.o.y) * r.inv_d.y;
    let ty1 = (y1 - r.o.y) * r.inv_d.y * FAR_PAD;
    let tz0 = (z0 - r.o.z) * r.inv_d.z;
    let tz1 = (z1 - r.o.z) * r.inv_d.z * FAR_PAD;
    let t0 = fmax(tx0, fmax(ty0, fmax(tz0, 0.0)));
    let t1 = fmin(tx1, fmin(ty1, fmin(tz1, t_max)));
    t0 <= t1
}

impl Bvh {
    /// Visits every item whose leaf box the ray meets before `*t_max`, near boxes first.
    /// `visit(item, t_max)` tests one item, shrinking `*t_max` on a hit and returning true; with
    /// `any_hit` the walk stops at the first hit. Returns whether anything was hit.
    #[inline(always)]
    pub fn traverse<F: FnMut(u32, &mut f32) -> bool>(
        &self,
        r: &TraversalRay,
        t_max: &mut f32,
        any_hit: bool,
        mut visit: F,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let nodes = &self.nodes[..];
        let mut stack = [0u32; MAX_DEPTH];
        let mut sp = 0usize;
        let mut idx = 0usize;
        let mut hit = false;
        loop {
            let n = &nodes[idx];
            if hit_box(n, r, *t_max) {
                if n.count > 0 {
                    let first = n.offset;
                    for item in first..first + n.count as u32 {
                        if visit(item, t_max) {
                            hit = true;
                            if any_hit {
                                return true;
                            }
                        }
                    }
                } else {
                    let (near, far) = if r.neg[n.axis as usize] {
                        (n.offset as usize, idx + 1)
                    } else {
                        (idx + 1, n.offset as usize)
                    };
                    stack[sp] = far as u32;
                    sp += 1;
                    idx = near;
                    continue;
                }
            }
            if sp == 0 {
                break;
            }
            sp -= 1;
            idx = stack[sp] as usize;
        }
        hit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aabb::Aabb;
    use crate::bvh::build;
    use cherenkov_core::math::Vec3;
    use cherenkov_core::rng::Pcg32;

    #[test]
    fn closest_hit_in_a_soup_tests_few_triangles() {
        let mut r = Pcg32::new(1, 1);
        let n = 50_000;
        let mut tris = Vec::new();
        let mut boxes = Vec::new();
        for _ in 0..n {
            let c = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32());
            let p: [Vec3; 3] = std::array::from_fn(|_| {
                c + (Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) - 0.5) * 0.02
            });
            boxes.push(Aabb::from_points(&p));
            tris.push(p);
        }
        let (bvh, order) = build(&boxes);
        let mut tested = 0usize;
        let rays = 2000;
        for _ in 0..rays {
            let o = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32());
            let d = (Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) - 0.5).normalize();
            let ray = TraversalRay::new(o, d);
            let mut t_max = f32::INFINITY;
            bvh.traverse(&ray, &mut t_max, false, |i, t| {
                tested += 1;
                let [a, b, c] = tris[order[i as usize] as usize];
                match crate::shapes::triangle::intersect(&ray, a, b, c, *t) {
                    Some(h) => {
                        *t = h.t;
                        true
                    }
                    None => false,
                }
            });
        }
        let per_ray = tested as f64 / rays as f64;
        // Brute force would test all 50 000; a good tree tests a handful.
        assert!(per_ray < 20.0, "{per_ray} items tested per ray");
    }
}
