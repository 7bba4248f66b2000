//! Triangles: the watertight ray-triangle test and the surface record at a hit.
//!
//! The intersection is Woop, Benthin & Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1) 2013:
//! the vertices are moved into a space where the ray is the +z axis through the origin, and the 2D edge
//! functions are evaluated there. Two triangles sharing an edge evaluate that edge's function on the
//! same numbers with opposite sign, so a ray can never pass between them; values that round to exactly
//! zero are recomputed in `f64`. The conservative lower bound on `t` follows the error analysis of
//! pbrt-v4 (section 6.8.4): hits closer than the rounding error of `t` are rejected.

use cherenkov_core::math::{Frame, Vec2, Vec3};

use crate::traversal_ray::TraversalRay;

/// `n * eps / (1 - n * eps)`: the classical bound on accumulated relative rounding error.
#[inline]
pub(crate) const fn gamma(n: i32) -> f32 {
    let e = f32::EPSILON * 0.5;
    (n as f32 * e) / (1.0 - n as f32 * e)
}

/// `max(max(a, b), c)` by compare and select (`maxss`), equal to `f32::max` for numbers that are
/// not NaN.
#[inline(always)]
fn max3(a: f32, b: f32, c: f32) -> f32 {
    let m = if a > b { a } else { b };
    if m > c {
        m
    } else {
        c
    }
}

/// A ray-triangle hit: parameter and barycentrics of `p0`, `p1`, `p2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TriangleHit {
    /// Ray parameter.
    pub t: f32,
    /// Barycentric coordinates of the hit (sum to 1).
    pub b: [f32; 3],
}

/// Watertight intersection of `ray` with triangle `(p0, p1, p2)` in `(0, t_max)`.
///
/// One copy of the test per dominant axis of the direction, so that the axis permutation is fixed
/// at compile time (coordinates stay in registers instead of being indexed through memory).
#[inline(always)]
pub(crate) fn intersect(
    ray: &TraversalRay,
    p0: Vec3,
    p1: Vec3,
    p2: Vec3,
    t_max: f32,
) -> Option<TriangleHit> {
    match ray.kz {
        0 => intersect_axes::<1, 2, 0>(ray, p0, p1, p2, t_max),
        1 => intersect_axes::<2, 0, 1>(ray, p0, p1, p2, t_max),
        _ => intersect_axes::<0, 1, 2>(ray, p0, p1, p2, t_max),
    }
}

/// The watertight test with the ray's dominant axis `KZ` and the other two `KX`, `KY` (cyclic).
///
/// Unlike Woop et al., `KX` and `KY` are not swapped when the direction along `KZ` is negative:
/// the swap only negates `u`, `v`, `w`, `det` and the scaled `t` exactly, and the test accepts both
/// signs; the error bound below is symmetric in x and y, so the result is the same bit for bit.
#[inline(always)]
fn intersect_axes<const KX: usize, const KY: usize, const KZ: usize>(
    ray: &TraversalRay,
    p0: Vec3,
    p1: Vec3,
    p2: Vec3,
    t_max: f32,
) -> Option<TriangleHit> {
    let (kx, ky, kz) = (KX, KY, KZ);
    let a = (p0 - ray.o).to_array();
    let b = (p1 - ray.o).to_array();
    let c = (p2 - ray.o).to_array();
    let (sx, sy, sz) = (ray.shear.x, ray.shear.y, ray.shear.z);
    let ax = a[kx] - sx * a[kz];
    let ay = a[ky] - sy * a[kz];
    let bx = b[kx] - sx * b[kz];
    let by = b[ky] - sy * b[kz];
    let cx = c[kx] - sx * c[kz];
    let cy = c[ky] - sy * c[kz];
    let mut u = cx * by - cy * bx;
    let mut v = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    if u == 0.0 || v == 0.0 || w == 0.0 {
        let (ax, ay, bx, by, cx, cy) = (
            ax as f64, ay as f64, bx as f64, by as f64, cx as f64, cy as f64,
        );
        u = (cx * by - cy * bx) as f32;
        v = (ax * cy - ay * cx) as f32;
        w = (bx * ay - by * ax) as f32;
    }
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let az = sz * a[kz];
    let bz = sz * b[kz];
    let cz = sz * c[kz];
    let t_scaled = u * az + v * bz + w * cz;
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled <= t_max * det) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled >= t_max * det) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;

    // Reject t within its own rounding error of zero (so a ray leaving a surface does not re-hit it).
    // `max3` is `f32::max` at half the instructions unless a value is NaN; then `t` or `dt` is NaN
    // and the candidate is rejected.
    let max_z = max3(az.abs(), bz.abs(), cz.abs());
    let dz = gamma(3) * max_z;
    let max_x = max3(ax.abs(), bx.abs(), cx.abs());
    let max_y = max3(ay.abs(), by.abs(), cy.abs());
    let dx = gamma(5) * (max_x + max_z);
    let dy = gamma(5) * (max_y + max_z);
    // Grouped so that swapping x and y gives the same bits (see `intersect_axes`).
    let de = 2.0 * (gamma(2) * (max_x * max_y) + (dy * max_x + dx * max_y));
    let max_e = max3(u.abs(), v.abs(), w.abs());
    let dt = 3.0 * (gamma(3) * max_e * max_z + de * max_z + dz * max_e) * inv_det.abs();
    if !(t > dt) {
        return None;
    }
    Some(TriangleHit {
        t,
        b: [u * inv_det, v * inv_det, w * inv_det],
    })
}

/// Unit geometric normal by pbrt's winding rule: `normalize((p0 - p2) x (p1 - p2))`, negated when
/// `flip` (reverse orientation XOR a handedness-swapping transform). Zero for a degenerate triangle.
#[inline]
pub(crate) fn winding_normal(p0: Vec3, p1: Vec3, p2: Vec3, flip: bool) -> Vec3 {
    let n = (p0 - p2).cross(p1 - p2).normalize_or_zero();
    if flip {
        -n
    } else {
        n
    }
}

/// pbrt's default (u, v) of the three vertices when a mesh has none.
pub(crate) const DEFAULT_UV: [Vec2; 3] = [
    Vec2::new(0.0, 0.0),
    Vec2::new(1.0, 0.0),
    Vec2::new(1.0, 1.0),
];

/// dp/du from the vertex positions and (u, v)s; any tangent of `ng` when the uvs are degenerate.
pub(crate) fn dpdu(p: [Vec3; 3], uv: [Vec2; 3], ng: Vec3) -> Vec3 {
    let duv02 = uv[0] - uv[2];
    let duv12 = uv[1] - uv[2];
    let dp02 = p[0] - p[2];
    let dp12 = p[1] - p[2];
    let det = duv02.x * duv12.y - duv02.y * duv12.x;
    if det.abs() > 1e-12 {
        let d = (dp02 * duv12.y - dp12 * duv02.y) / det;
        let dv = (dp12 * duv02.x - dp02 * duv12.x) / det;
        if d.is_finite() && d.cross(dv).length_squared() > 0.0 {
            return d;
        }
    }
    if ng == Vec3::ZERO {
        return Vec3::ZERO;
    }
    Frame::from_normal(ng).s
}

/// Area of the triangle.
#[inline]
pub(crate) fn area(p0: Vec3, p1: Vec3, p2: Vec3) -> f32 {
    0.5 * (p1 - p0).cross(p2 - p0).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_inside_misses_outside() {
        let (p0, p1, p2) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let r = TraversalRay::new(Vec3::new(0.25, 0.25, 1.0), Vec3::new(0.0, 0.0, -2.0));
        let h = intersect(&r, p0, p1, p2, f32::INFINITY).unwrap();
        assert!((h.t - 0.5).abs() < 1e-6);
        assert!((h.b[0] - 0.5).abs() < 1e-6 && (h.b[1] - 0.25).abs() < 1e-6);
        assert!(
            intersect(&r, p0, p1, p2, 0.5).is_none(),
            "t_max is exclusive"
        );
        let miss = TraversalRay::new(Vec3::new(0.75, 0.75, 1.0), -Vec3::Z);
        assert!(intersect(&miss, p0, p1, p2, f32::INFINITY).is_none());
        let behind = TraversalRay::new(Vec3::new(0.25, 0.25, 1.0), Vec3::Z);
        assert!(intersect(&behind, p0, p1, p2, f32::INFINITY).is_none());
        let parallel = TraversalRay::new(Vec3::new(-1.0, 0.25, 0.0), Vec3::X);
        assert!(intersect(&parallel, p0, p1, p2, f32::INFINITY).is_none());
    }

    #[test]
    fn rotated_and_mirrored_axes_give_the_same_hits_bit_for_bit() {
        // Rotating x -> y -> z -> x moves the dominant axis to each of the three copies of the
        // test; mirroring z flips the direction's sign along it (where Woop et al. swap two axes).
        // Either way the test computes the same numbers, so t and the barycentrics are identical.
        let rot = |v: Vec3| Vec3::new(v.z, v.x, v.y);
        let mirror = |v: Vec3| Vec3::new(v.x, v.y, -v.z);
        let mut r = cherenkov_core::rng::Pcg32::new(21, 2);
        let mut rnd = || Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) - 0.5;
        let mut hits = 0;
        for _ in 0..4000 {
            let (p0, p1, p2) = (rnd(), rnd(), rnd());
            // Aimed near the centroid: about half hit, some close to an edge or vertex.
            let o = rnd() * 3.0;
            let d = (p0 + p1 + p2) / 3.0 + rnd() * 0.6 - o;
            let want = intersect(&TraversalRay::new(o, d), p0, p1, p2, f32::INFINITY);
            hits += want.is_some() as usize;
            let bits = |h: Option<TriangleHit>| h.map(|h| (h.t.to_bits(), h.b.map(f32::to_bits)));
            for f in [
                &rot as &dyn Fn(Vec3) -> Vec3,
                &|v| rot(rot(v)),
                &mirror,
                &|v| rot(mirror(v)),
            ] {
                let got = intersect(
                    &TraversalRay::new(f(o), f(d)),
                    f(p0),
                    f(p1),
                    f(p2),
                    f32::INFINITY,
                );
                assert_eq!(bits(got), bits(want), "{o} {d}");
            }
        }
        assert!(hits > 500, "{hits}");
    }

    #[test]
    fn max3_is_f32_max_for_numbers() {
        let special = [
            0.0,
            f32::MIN_POSITIVE,
            1e-40,
            1.0,
            3.5,
            f32::MAX,
            f32::INFINITY,
        ];
        let mut r = cherenkov_core::rng::Pcg32::new(9, 9);
        let mut vals: Vec<f32> = special.to_vec();
        vals.extend(
            (0..60).map(|_| (r.next_f32() - 0.5) * 10f32.powi((r.next_f32() * 20.0) as i32 - 10)),
        );
        for &a in &vals {
            for &b in &vals {
                for &c in &vals {
                    assert_eq!(
                        max3(a, b, c).to_bits(),
                        a.max(b).max(c).to_bits(),
                        "{a} {b} {c}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_ray_leaving_its_hit_point_does_not_hit_the_triangle_again() {
        // Hit points of oblique rays on a tilted triangle far from the origin, then rays from them
        // away from the triangle on either side: the conservative t bound rejects the self-hit.
        let (p0, p1, p2) = (
            Vec3::new(10.0, -3.0, 7.0),
            Vec3::new(14.0, -2.0, 8.5),
            Vec3::new(11.0, 1.0, 6.0),
        );
        let mut r = cherenkov_core::rng::Pcg32::new(4, 4);
        let mut hits = 0;
        for _ in 0..2000 {
            let (u, v) = (r.next_f32(), r.next_f32());
            let (u, v) = if u + v > 1.0 {
                (1.0 - u, 1.0 - v)
            } else {
                (u, v)
            };
            let target = p0 + (p1 - p0) * u + (p2 - p0) * v;
            let o = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 4.0 - 2.0;
            let ray = TraversalRay::new(o, target - o);
            let Some(h) = intersect(&ray, p0, p1, p2, f32::INFINITY) else {
                continue;
            };
            hits += 1;
            let at = o + (target - o) * h.t;
            for d in [o - target, target - o] {
                let again = TraversalRay::new(at, d);
                assert!(
                    intersect(&again, p0, p1, p2, f32::INFINITY).is_none(),
                    "{at} {d}"
                );
            }
        }
        assert!(hits > 1900, "{hits}");
    }

    #[test]
    fn winding_gives_right_handed_normal() {
        assert_eq!(winding_normal(Vec3::ZERO, Vec3::X, Vec3::Y, false), Vec3::Z);
        assert_eq!(winding_normal(Vec3::ZERO, Vec3::X, Vec3::Y, true), -Vec3::Z);
        let d = dpdu([Vec3::ZERO, Vec3::X, Vec3::Y], DEFAULT_UV, Vec3::Z);
        // Default uvs: u runs from p0 to p1.
        assert!((d - Vec3::X).length() < 1e-6, "{d}");
    }
}
