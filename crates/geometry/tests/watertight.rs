//! Rays through the shared edges and vertices of closed meshes cross each surface exactly once: the
//! particle tracker counts these crossings to know which medium it is in.

mod common;

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_core::rng::Pcg32;
use cherenkov_core::sampling::sample_uniform_sphere;
use cherenkov_geometry::Geometry;
use cherenkov_scene::Transform;
use common::*;

/// Number of surface crossings along the whole line `o + t d`, t > 0, stepping from hit to hit.
fn crossings(g: &Geometry, o: Vec3, d: Vec3) -> usize {
    let mut ray = Ray::new(o, d);
    let mut n = 0;
    while let Some(h) = g.intersect(&ray) {
        n += 1;
        assert!(n < 100, "stuck");
        ray = spawn_ray(h.p, h.ng, d);
    }
    n
}

fn closed_meshes() -> Vec<(Geometry, Vec<Vec3>, Vec<u32>, Vec3)> {
    let mut out = Vec::new();
    for (levels, tr) in [
        (1, Transform::IDENTITY),
        (
            2,
            compose(&translate(3.0, -2.0, 7.5), &rotate(33.0, [1.0, 2.0, 3.0])),
        ),
        (
            3,
            compose(&translate(1e3, 2e3, -5e2), &scale(40.0, 40.0, 40.0)),
        ),
    ] {
        let (v, i) = icosphere(levels, 1.0);
        let sc = scene(vec![mesh(v.clone(), i.clone(), tr)], vec![], vec![]);
        let g = Geometry::from_scene(&sc).unwrap();
        let world: Vec<Vec3> = v
            .iter()
            .map(|p| {
                let w = tr.point([p[0] as f64, p[1] as f64, p[2] as f64]);
                Vec3::new(w[0] as f32, w[1] as f32, w[2] as f32)
            })
            .collect();
        let c = tr.point([0.0; 3]);
        out.push((
            g,
            world,
            i,
            Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32),
        ));
    }
    out
}

#[test]
fn rays_through_vertices_and_edges_cross_twice() {
    let mut r = Pcg32::new(5, 5);
    for (g, v, idx, centre) in closed_meshes() {
        let scale = (v[0] - centre).length();
        let mut targets = v.clone();
        for t in idx.chunks_exact(3) {
            for e in 0..3 {
                let (a, b) = (v[t[e] as usize], v[t[(e + 1) % 3] as usize]);
                targets.push(a.lerp(b, 0.5));
                targets.push(a.lerp(b, r.next_f32()));
            }
        }
        for (k, &p) in targets.iter().enumerate() {
            // From a random outside point through the target, and from the centre out through it.
            let dir = sample_uniform_sphere(Vec2::new(r.next_f32(), r.next_f32()));
            let inward = (centre - p).normalize();
            let d = (inward + dir * 0.5).normalize();
            let o = p - d * (3.0 * scale);
            assert_eq!(crossings(&g, o, d), 2, "target {k} at {p}");
            assert_eq!(
                crossings(&g, centre, p - centre),
                1,
                "target {k} from inside"
            );
        }
    }
}

#[test]
fn random_rays_through_a_closed_mesh_cross_an_even_number_of_times() {
    let mut r = Pcg32::new(8, 1);
    for (g, _, _, centre) in closed_meshes() {
        let (lo, hi) = g.bounds();
        for _ in 0..5000 {
            let o = lo + (hi - lo) * Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) * 3.0
                - (hi - lo);
            let d = sample_uniform_sphere(Vec2::new(r.next_f32(), r.next_f32()));
            let n = crossings(&g, o, d);
            // Inside the inscribed sphere of the polyhedron, or outside its circumscribed one.
            let dist = (o - centre).length() / ((hi - lo).x / 2.0);
            if dist < 0.85 {
                assert_eq!(n, 1);
            } else if dist > 1.01 {
                assert!(n == 0 || n == 2, "{n} crossings");
            }
        }
    }
}

/// A closed cube `[-1, 1]^3`, each face a `n x n` grid of quads split into two triangles, with shared
/// vertices: grid points are exact binary fractions, so rays can pass exactly through them.
fn grid_cube(n: u32) -> (Vec<[f32; 3]>, Vec<u32>) {
    let mut pos: Vec<[f32; 3]> = Vec::new();
    let mut map = std::collections::HashMap::new();
    let mut idx = Vec::new();
    let mut vid = |p: [f32; 3], pos: &mut Vec<[f32; 3]>| {
        *map.entry(p.map(f32::to_bits)).or_insert_with(|| {
            pos.push(p);
            pos.len() as u32 - 1
        })
    };
    let g = |i: u32| -1.0 + 2.0 * i as f32 / n as f32;
    for axis in 0..3 {
        for side in [-1.0f32, 1.0] {
            let (a1, a2) = ((axis + 1) % 3, (axis + 2) % 3);
            for i in 0..n {
                for j in 0..n {
                    let corner = |di: u32, dj: u32| {
                        let mut p = [0.0; 3];
                        p[axis] = side;
                        p[a1] = g(i + di);
                        p[a2] = g(j + dj);
                        p
                    };
                    let q = [corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)]
                        .map(|p| vid(p, &mut pos));
                    // Wind counter-clockwise seen from outside.
                    let tris = if side > 0.0 {
                        [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
                    } else {
                        [[q[0], q[2], q[1]], [q[0], q[3], q[2]]]
                    };
                    idx.extend(tris.into_iter().flatten());
                }
            }
        }
    }
    (pos, idx)
}

#[test]
fn rays_exactly_through_grid_vertices_and_edges_cross_twice() {
    let (v, i) = grid_cube(4);
    let g = Geometry::from_scene(&scene(
        vec![mesh(v, i, Transform::IDENTITY)],
        vec![],
        vec![],
    ))
    .unwrap();
    // Outward normals: the +z face faces +z.
    let h = g
        .intersect(&Ray::new(Vec3::new(0.1, 0.2, 5.0), -Vec3::Z))
        .unwrap();
    assert!((h.ng - Vec3::Z).length() < 1e-6);
    let steps: Vec<f32> = (0..=16).map(|k| -1.0 + k as f32 / 8.0).collect();
    for &x in &steps {
        for &y in &steps {
            let inside_face = x.abs() < 1.0 && y.abs() < 1.0;
            for d in [
                Vec3::Z,
                -Vec3::Z,
                Vec3::new(0.25, 0.5, 1.0),
                Vec3::new(-1.0, 1.0, 4.0),
            ] {
                let o = Vec3::new(x, y, 0.0) - d * 4.0;
                // Every line through an interior point of a convex solid crosses it twice (lines
                // through boundary points may only touch it, so they are not checked).
                if inside_face {
                    assert_eq!(crossings(&g, o, d), 2, "through ({x}, {y}) along {d}");
                }
            }
            // From the centre through every grid point of the +z face: exactly one crossing.
            if x.abs() <= 1.0 && y.abs() <= 1.0 {
                assert_eq!(crossings(&g, Vec3::ZERO, Vec3::new(x, y, 1.0)), 1);
            }
        }
    }
}
