//! The BVH (two-level, with instances) returns the same closest hits and occlusion answers as a linear
//! scan over every primitive, on random rays through random scenes.

mod common;

use std::sync::Arc;

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_core::rng::Pcg32;
use cherenkov_core::sampling::sample_uniform_sphere;
use cherenkov_geometry::Geometry;
use cherenkov_scene::{InstanceDesc, Mesh, ObjectDesc, ShapeDesc, ShapeKind, Transform};
use common::*;

fn rnd3(r: &mut Pcg32) -> Vec3 {
    Vec3::new(r.next_f32(), r.next_f32(), r.next_f32())
}

fn random_soup(r: &mut Pcg32, n: usize, extent: f32, size: f32) -> ShapeDesc {
    let mut positions = Vec::new();
    for _ in 0..n {
        let c = rnd3(r) * extent;
        for _ in 0..3 {
            positions.push((c + (rnd3(r) - 0.5) * size).to_array());
        }
    }
    let indices = (0..3 * n as u32).collect();
    let mut s = mesh(positions, indices, Transform::IDENTITY);
    s.material = 1;
    s
}

fn random_transform(r: &mut Pcg32, extent: f32) -> Transform {
    let t = rnd3(r) * extent;
    let axis = (rnd3(r) - 0.5).normalize_or(Vec3::Z);
    let s = 0.5 + r.next_f32();
    let sx = if r.next_f32() < 0.3 { -s } else { s };
    let sz = if r.next_f32() < 0.3 { 0.5 * s } else { s };
    compose(
        &translate(t.x as f64, t.y as f64, t.z as f64),
        &compose(
            &rotate(
                360.0 * r.next_f32() as f64,
                [axis.x as f64, axis.y as f64, axis.z as f64],
            ),
            &scale(sx as f64, s as f64, sz as f64),
        ),
    )
}

fn random_quadric(r: &mut Pcg32, extent: f32) -> ShapeDesc {
    let radius = 0.2 + r.next_f32();
    let kind = match r.next_u32() % 3 {
        0 => ShapeKind::Sphere {
            radius,
            zmin: -radius + r.next_f32() * radius,
            zmax: radius - r.next_f32() * radius * 0.5,
            phimax: 90.0 + 270.0 * r.next_f32(),
        },
        1 => ShapeKind::Disk {
            height: r.next_f32() - 0.5,
            radius,
            inner_radius: 0.5 * radius * r.next_f32(),
            phimax: 360.0 * r.next_f32().max(0.1),
        },
        _ => ShapeKind::Cylinder {
            radius,
            zmin: -r.next_f32(),
            zmax: r.next_f32(),
            phimax: 360.0 * r.next_f32().max(0.1),
        },
    };
    let mut s = shape(kind, random_transform(r, extent));
    s.material = 2;
    s.reverse_orientation = r.next_f32() < 0.5;
    s
}

fn random_scene(seed: u64) -> cherenkov_scene::Scene {
    let mut r = Pcg32::new(seed, 7);
    let extent = 10.0;
    let mut shapes = vec![random_soup(&mut r, 600, extent, 1.5)];
    for _ in 0..20 {
        shapes.push(random_quadric(&mut r, extent));
    }
    // A prototype mixing a closed mesh and quadrics, placed several times.
    let (v, i) = icosphere(1, 0.8);
    let proto_shapes = vec![
        shape(
            ShapeKind::Mesh(Arc::new(Mesh {
                positions: v,
                indices: i,
                normals: None,
                uvs: None,
            })),
            translate(1.0, 0.0, 0.0),
        ),
        random_quadric(&mut r, 1.0),
        random_soup(&mut r, 50, 2.0, 0.8),
    ];
    let instances = (0..12)
        .map(|k| InstanceDesc {
            object: 0,
            transform: random_transform(&mut r, extent),
            loc: loc(100 + k),
        })
        .collect();
    scene(
        shapes,
        vec![ObjectDesc {
            name: "thing".into(),
            shapes: proto_shapes,
        }],
        instances,
    )
}

#[test]
fn bvh_agrees_with_brute_force_on_random_scenes() {
    for seed in 0..4 {
        let sc = random_scene(seed);
        let g = Geometry::from_scene(&sc).unwrap();
        assert_eq!(g.instance_count(), 12);
        let mut r = Pcg32::new(seed, 99);
        let (lo, hi) = g.bounds();
        let mut hits = 0;
        let mut instanced_hits = 0;
        for k in 0..4000 {
            let o = lo + (hi - lo) * (rnd3(&mut r) * 1.4 - 0.2);
            let d = sample_uniform_sphere(Vec2::new(r.next_f32(), r.next_f32()))
                * (0.1 + 3.0 * r.next_f32());
            let t_max = if k % 3 == 0 {
                f32::INFINITY
            } else {
                20.0 * r.next_f32()
            };
            let ray = Ray { o, d, t_max };
            let a = g.intersect(&ray);
            let b = g.intersect_brute_force(&ray);
            assert_eq!(g.occluded(&ray), b.is_some(), "seed {seed} ray {k}");
            match (a, b) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    hits += 1;
                    if a.prim as usize >= g.primitive_count() {
                        instanced_hits += 1;
                    }
                    // Same t; on an exact tie the primitive may differ.
                    assert_eq!(a.t, b.t, "seed {seed} ray {k}");
                    if a.prim == b.prim {
                        assert_eq!(a, b);
                    }
                }
                (a, b) => panic!("seed {seed} ray {k}: bvh {a:?} brute force {b:?}"),
            }
        }
        assert!(hits > 400 && instanced_hits > 50, "{hits} {instanced_hits}");
    }
}

#[test]
fn degenerate_rays_do_not_hit_or_panic() {
    let g = Geometry::from_scene(&random_scene(9)).unwrap();
    for ray in [
        Ray::new(Vec3::ZERO, Vec3::ZERO),
        Ray::new(Vec3::NAN, Vec3::X),
        Ray::new(Vec3::ZERO, Vec3::new(f32::INFINITY, 0.0, 0.0)),
        Ray {
            o: Vec3::splat(5.0),
            d: Vec3::X,
            t_max: 0.0,
        },
    ] {
        assert!(g.intersect(&ray).is_none() && !g.occluded(&ray));
    }
    // Axis-aligned directions (infinite reciprocal components) still agree.
    let mut r = Pcg32::new(1, 2);
    let (lo, hi) = g.bounds();
    for _ in 0..500 {
        let o = lo + (hi - lo) * rnd3(&mut r);
        for d in [Vec3::X, -Vec3::Y, Vec3::Z, -Vec3::X] {
            let ray = Ray::new(o, d);
            assert_eq!(
                g.intersect(&ray).map(|h| h.t),
                g.intersect_brute_force(&ray).map(|h| h.t)
            );
        }
    }
}

#[test]
fn empty_scene() {
    let g = Geometry::from_scene(&scene(vec![], vec![], vec![])).unwrap();
    assert_eq!(g.bounds(), (Vec3::ZERO, Vec3::ZERO));
    assert_eq!(g.primitive_count(), 0);
    assert!(g.intersect(&Ray::new(Vec3::ZERO, Vec3::X)).is_none());
    assert!(!g.occluded(&Ray::new(Vec3::ZERO, Vec3::X)));
}

#[test]
fn intersect_among_finds_the_closest_listed_primitive() {
    let sc = random_scene(5);
    let g = Geometry::from_scene(&sc).unwrap();
    // Every 7th world primitive (triangles and quadrics).
    let listed: Vec<u32> = (0..g.primitive_count() as u32).step_by(7).collect();
    let list = g.primitive_list(&listed);
    let mut r = Pcg32::new(5, 3);
    let (lo, hi) = g.bounds();
    let (mut agreed, mut behind) = (0, 0);
    for k in 0..4000 {
        let o = lo + (hi - lo) * (rnd3(&mut r) * 1.4 - 0.2);
        let d = sample_uniform_sphere(Vec2::new(r.next_f32(), r.next_f32()));
        let ray = Ray::new(o, d);
        let a = g.intersect_among(&ray, &list);
        let b = g.intersect(&ray);
        if let Some(a) = a {
            assert!(listed.contains(&a.prim), "ray {k}: {} not listed", a.prim);
            let b = b.expect("a listed hit is a hit");
            assert!(a.t >= b.t, "ray {k}");
            if a.t > b.t {
                behind += 1;
            }
        }
        if let Some(b) = b {
            if listed.contains(&b.prim) {
                let a = a.expect("the closest hit is listed");
                assert_eq!(a.t, b.t, "ray {k}");
                agreed += 1;
            }
        }
    }
    assert!(agreed > 20 && behind > 10, "{agreed} {behind}");
    let empty = g.primitive_list(&[]);
    assert!(empty.is_empty() && g.intersect_among(&Ray::new(lo, hi - lo), &empty).is_none());
}
