//! Iterative 4-wide traversal: the four child boxes of a node against the ray in one set of
//! four-lane slab tests, the children hit visited nearest entry first, entries on the stack culled
//! when a closer hit has been found since they were pushed.

use super::stack::Stack;
use super::wide::{WideNode, INTERIOR, WIDTH};
use super::Bvh;
use crate::traversal_ray::TraversalRay;

/// Rounding allowance on the far slab distance (pbrt-v4: `1 + 2 gamma(3)`), so that boxes of flat
/// primitives are never missed by the rounding of the slab test.
pub(crate) const FAR_PAD: f32 = 1.0 + 2.0 * crate::shapes::triangle::gamma(3);

/// `max` that ignores a NaN first argument (maps to `maxss`/`maxps`).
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

/// A child to visit: a leaf of `count` items from `child`, or interior node `child` when
/// `count == INTERIOR`; `t` is where the ray enters its box.
#[derive(Clone, Copy, Debug, Default)]
struct Entry {
    child: u32,
    count: u32,
    t: f32,
}

/// What the slab tests need of the ray, per axis: which side of a box it enters by (the row of
/// `WideNode::bounds`), and the reciprocal direction, padded for the far side.
#[derive(Clone, Copy, Debug)]
struct SlabRay {
    o: [f32; 3],
    inv: [f32; 3],
    inv_far: [f32; 3],
    near: [usize; 3],
    far: [usize; 3],
}

impl SlabRay {
    #[inline(always)]
    fn new(r: &TraversalRay) -> SlabRay {
        let inv = r.inv_d.to_array();
        let near = [0, 1, 2].map(|a| 2 * a + r.neg[a] as usize);
        SlabRay {
            o: r.o.to_array(),
            inv,
            inv_far: inv.map(|i| i * FAR_PAD),
            near,
            far: near.map(|n| n ^ 1),
        }
    }

    /// Per child of `n`: where the ray enters its box, and in bit `k` of the mask whether it meets
    /// the box of child `k` within `(0, t_max)`. A slab whose distances are NaN (the ray runs inside the slab's plane) does not
    /// restrict the interval, which keeps flat boxes conservative; the empty box of an unused slot
    /// is never met.
    #[inline(always)]
    fn hit_children(&self, n: &WideNode, t_max: f32) -> ([f32; WIDTH], u32) {
        let b = &n.bounds;
        let (xn, yn, zn) = (&b[self.near[0]], &b[self.near[1]], &b[self.near[2]]);
        let (xf, yf, zf) = (&b[self.far[0]], &b[self.far[1]], &b[self.far[2]]);
        let [ox, oy, oz] = self.o;
        let [ix, iy, iz] = self.inv;
        let [jx, jy, jz] = self.inv_far;
        let mut t0 = [0.0; WIDTH];
        let mut t1 = [0.0; WIDTH];
        for k in 0..WIDTH {
            let tx0 = (xn[k] - ox) * ix;
            let ty0 = (yn[k] - oy) * iy;
            let tz0 = (zn[k] - oz) * iz;
            let tx1 = (xf[k] - ox) * jx;
            let ty1 = (yf[k] - oy) * jy;
            let tz1 = (zf[k] - oz) * jz;
            t0[k] = fmax(tx0, fmax(ty0, fmax(tz0, 0.0)));
            t1[k] = fmin(tx1, fmin(ty1, fmin(tz1, t_max)));
        }
        let mut mask = 0;
        for k in 0..WIDTH {
            mask |= ((t0[k] <= t1[k]) as u32) << k;
        }
        (t0, mask)
    }
}

impl Bvh {
    /// Visits every item whose leaf box the ray meets before `*t_max`, nearest boxes first.
    /// `visit(item, t_max)` tests one item, shrinking `*t_max` on a hit and returning true; with
    /// `any_hit` the walk stops at the first hit (and does not sort the children). Returns whether
    /// anything was hit.
    #[inline(always)]
    pub fn traverse<F: FnMut(u32, &mut f32) -> bool>(
        &self,
        r: &TraversalRay,
        t_max: &mut f32,
        any_hit: bool,
        mut visit: F,
    ) -> bool {
        let nodes = &self.nodes[..];
        if nodes.is_empty() {
            return false;
        }
        let ray = SlabRay::new(r);
        let mut stack = Stack::<Entry>::new();
        let mut cur = Entry {
            child: 0,
            count: INTERIOR,
            t: 0.0,
        };
        let mut hit = false;
        loop {
            if cur.count == INTERIOR {
                let n = &nodes[cur.child as usize];
                let (t0, mut mask) = ray.hit_children(n, *t_max);
                let entry = |k: u32| {
                    let k = k as usize;
                    Entry {
                        child: n.child[k],
                        count: n.count[k],
                        t: t0[k],
                    }
                };
                if mask != 0 {
                    // One or two children met (the common cases) without the general sort; the
                    // order is the insertion sort's, so the walk is the same.
                    let first = entry(mask.trailing_zeros());
                    mask &= mask - 1;
                    if mask == 0 {
                        cur = first;
                        continue;
                    }
                    let second = entry(mask.trailing_zeros());
                    mask &= mask - 1;
                    if mask == 0 {
                        let (near, far) = if !any_hit && first.t > second.t {
                            (second, first)
                        } else {
                            (first, second)
                        };
                        stack.push(far);
                        cur = near;
                        continue;
                    }
                    let mut e = [Entry::default(); WIDTH];
                    e[0] = first;
                    e[1] = second;
                    let mut m = 2;
                    while mask != 0 {
                        e[m] = entry(mask.trailing_zeros());
                        mask &= mask - 1;
                        m += 1;
                    }
                    if !any_hit {
                        sort_by_t(&mut e[..m]);
                    }
                    for &f in e[1..m].iter().rev() {
                        stack.push(f);
                    }
                    cur = e[0];
                    continue;
                }
            } else {
                for item in cur.child..cur.child + cur.count {
                    if visit(item, t_max) {
                        hit = true;
                        if any_hit {
                            return true;
                        }
                    }
                }
            }
            loop {
                match stack.pop() {
                    None => return hit,
                    Some(e) if e.t <= *t_max => {
                        cur = e;
                        break;
                    }
                    Some(_) => {}
                }
            }
        }
    }
}

/// Insertion sort by entry distance (at most four entries).
#[inline(always)]
fn sort_by_t(e: &mut [Entry]) {
    for i in 1..e.len() {
        let x = e[i];
        let mut j = i;
        while j > 0 && e[j - 1].t > x.t {
            e[j] = e[j - 1];
            j -= 1;
        }
        e[j] = x;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aabb::Aabb;
    use crate::bvh::build;
    use crate::shapes::triangle;
    use cherenkov_core::math::Vec3;
    use cherenkov_core::rng::Pcg32;

    fn rnd3(r: &mut Pcg32) -> Vec3 {
        Vec3::new(r.next_f32(), r.next_f32(), r.next_f32())
    }

    /// Triangles of about `size` around random centres in the unit cube.
    fn soup(r: &mut Pcg32, n: usize, size: f32) -> Vec<[Vec3; 3]> {
        (0..n)
            .map(|_| {
                let c = rnd3(r);
                std::array::from_fn(|_| c + (rnd3(r) - 0.5) * size)
            })
            .collect()
    }

    /// Closest hit by the BVH: (t, triangle), and how many triangles were tested.
    fn closest(
        bvh: &Bvh,
        order: &[u32],
        tris: &[[Vec3; 3]],
        ray: &TraversalRay,
        t_max: f32,
    ) -> (Option<(f32, u32)>, usize) {
        let mut t = t_max;
        let mut best = None;
        let mut tested = 0;
        bvh.traverse(ray, &mut t, false, |i, t| {
            tested += 1;
            let k = order[i as usize];
            let [a, b, c] = tris[k as usize];
            match triangle::intersect(ray, a, b, c, *t) {
                Some(h) => {
                    *t = h.t;
                    best = Some((h.t, k));
                    true
                }
                None => false,
            }
        });
        (best, tested)
    }

    fn occluded(
        bvh: &Bvh,
        order: &[u32],
        tris: &[[Vec3; 3]],
        ray: &TraversalRay,
        t_max: f32,
    ) -> bool {
        let mut t = t_max;
        bvh.traverse(ray, &mut t, true, |i, t| {
            let [a, b, c] = tris[order[i as usize] as usize];
            triangle::intersect(ray, a, b, c, *t).is_some()
        })
    }

    /// Closest t over every triangle.
    fn brute_force(tris: &[[Vec3; 3]], ray: &TraversalRay, t_max: f32) -> Option<f32> {
        let mut t = t_max;
        let mut hit = None;
        for &[a, b, c] in tris {
            if let Some(h) = triangle::intersect(ray, a, b, c, t) {
                t = h.t;
                hit = Some(h.t);
            }
        }
        hit
    }

    fn boxes(tris: &[[Vec3; 3]]) -> Vec<Aabb> {
        tris.iter().map(|p| Aabb::from_points(p)).collect()
    }

    /// Checks closest hit and occlusion against brute force for `rays`; returns the number of hits.
    fn agree(tris: &[[Vec3; 3]], rays: &[(TraversalRay, f32)]) -> usize {
        let (bvh, order) = build(&boxes(tris));
        let mut hits = 0;
        for (k, (ray, t_max)) in rays.iter().enumerate() {
            let (got, _) = closest(&bvh, &order, tris, ray, *t_max);
            let want = brute_force(tris, ray, *t_max);
            assert_eq!(got.map(|g| g.0), want, "ray {k}: {ray:?}");
            if let Some((t, _)) = got {
                assert!(t.is_finite() && t > 0.0 && t < *t_max);
                hits += 1;
            }
            assert_eq!(
                occluded(&bvh, &order, tris, ray, *t_max),
                want.is_some(),
                "ray {k}"
            );
        }
        hits
    }

    #[test]
    fn closest_hit_and_occlusion_agree_with_brute_force_on_soups() {
        let mut r = Pcg32::new(11, 3);
        for (n, size) in [(1, 0.5), (3, 0.5), (7, 0.3), (40, 0.2), (2000, 0.1)] {
            let tris = soup(&mut r, n, size);
            let rays: Vec<_> = (0..3000)
                .map(|k| {
                    let o = rnd3(&mut r) * 1.6 - 0.3;
                    let d = (rnd3(&mut r) - 0.5) * (0.1 + 3.0 * r.next_f32());
                    let t_max = if k % 2 == 0 {
                        f32::INFINITY
                    } else {
                        2.0 * r.next_f32()
                    };
                    (TraversalRay::new(o, d), t_max)
                })
                .collect();
            let hits = agree(&tris, &rays);
            assert!(
                hits > 0 && (n < 2000 || hits > 300),
                "{n} triangles: {hits} hits"
            );
        }
    }

    #[test]
    fn flat_boxes_and_axis_parallel_rays() {
        // Axis-aligned squares on a grid in the planes z = 0, y = 0.5, x = 0.25 (flat boxes), and
        // rays along the axes, some running exactly in a plane of the boxes (NaN slab distances).
        let mut tris = Vec::new();
        for i in 0..8 {
            for j in 0..8 {
                let (u, v, h) = (i as f32 / 8.0, j as f32 / 8.0, 1.0 / 8.0);
                let quad = |p: &dyn Fn(f32, f32) -> Vec3| {
                    [
                        [p(u, v), p(u + h, v), p(u + h, v + h)],
                        [p(u, v), p(u + h, v + h), p(u, v + h)],
                    ]
                };
                tris.extend(quad(&|a, b| Vec3::new(a, b, 0.0)));
                tris.extend(quad(&|a, b| Vec3::new(a, 0.5, b)));
                tris.extend(quad(&|a, b| Vec3::new(0.25, a, b)));
            }
        }
        let mut r = Pcg32::new(5, 8);
        let mut rays = Vec::new();
        for _ in 0..400 {
            let mut o = rnd3(&mut r) * 1.2 - 0.1;
            if r.next_f32() < 0.3 {
                o.z = 0.0;
            }
            if r.next_f32() < 0.3 {
                o.y = 0.5;
            }
            for d in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
                rays.push((TraversalRay::new(o, d), f32::INFINITY));
            }
            let d = Vec3::new(r.next_f32() - 0.5, r.next_f32() - 0.5, 0.0);
            rays.push((TraversalRay::new(o, d), f32::INFINITY));
        }
        let hits = agree(&tris, &rays);
        assert!(hits > 500, "{hits}");
    }

    #[test]
    fn a_deep_tree_spills_the_stack_and_still_agrees() {
        // Many tiny triangles spread along a line, crossed lengthwise: the ray meets most boxes.
        let mut r = Pcg32::new(2, 2);
        let tris: Vec<[Vec3; 3]> = (0..20_000)
            .map(|i| {
                let c = Vec3::new(i as f32 * 1e-3, 0.0, 0.0) + (rnd3(&mut r) - 0.5) * 1e-3;
                [
                    c + Vec3::new(0.0, -0.01, -0.01),
                    c + Vec3::new(0.0, 0.01, -0.01),
                    c + Vec3::new(0.0, 0.0, 0.01),
                ]
            })
            .collect();
        let rays: Vec<_> = (0..200)
            .map(|_| {
                let o = Vec3::new(
                    -1.0,
                    (r.next_f32() - 0.5) * 0.01,
                    (r.next_f32() - 0.5) * 0.01,
                );
                (
                    TraversalRay::new(o, Vec3::new(1.0, 1e-4, 0.0)),
                    f32::INFINITY,
                )
            })
            .collect();
        agree(&tris, &rays);
    }

    #[test]
    fn closest_hit_in_a_soup_tests_few_triangles() {
        let mut r = Pcg32::new(1, 1);
        let tris = soup(&mut r, 50_000, 0.02);
        let (bvh, order) = build(&boxes(&tris));
        let mut tested = 0usize;
        let rays = 2000;
        for _ in 0..rays {
            let o = rnd3(&mut r);
            let d = (rnd3(&mut r) - 0.5).normalize();
            let ray = TraversalRay::new(o, d);
            tested += closest(&bvh, &order, &tris, &ray, f32::INFINITY).1;
        }
        let per_ray = tested as f64 / rays as f64;
        // Brute force would test all 50 000; a good tree tests a handful.
        assert!(per_ray < 20.0, "{per_ray} items tested per ray");
    }
}
