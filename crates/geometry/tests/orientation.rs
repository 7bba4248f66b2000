//! Hit positions lie on the surfaces, and geometric normals follow pbrt's orientation rules (winding,
//! ReverseOrientation, handedness of the transform, vertex normals); materials, primitive ids, lights,
//! alpha and errors come back as the scene said.

mod common;

use std::sync::Arc;

use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_core::rng::Pcg32;
use cherenkov_core::sampling::sample_uniform_sphere;
use cherenkov_geometry::Geometry;
use cherenkov_scene::{FloatTex, InstanceDesc, Mesh, ObjectDesc, ShapeDesc, ShapeKind, Transform};
use common::*;

fn one(shape: ShapeDesc) -> Geometry {
    Geometry::from_scene(&scene(vec![shape], vec![], vec![])).unwrap()
}

fn down(x: f32, y: f32) -> Ray {
    Ray::new(Vec3::new(x, y, 10.0), -Vec3::Z)
}

fn triangle(tr: Transform) -> ShapeDesc {
    mesh(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        vec![0, 1, 2],
        tr,
    )
}

#[test]
fn triangle_winding_reverse_and_mirror() {
    let h = one(triangle(Transform::IDENTITY))
        .intersect(&down(0.2, 0.2))
        .unwrap();
    assert_eq!(h.ng, Vec3::Z);
    assert_eq!(h.ns, Vec3::Z);
    assert!((h.p - Vec3::new(0.2, 0.2, 0.0)).length() < 1e-6 && (h.t - 10.0).abs() < 1e-5);
    // pbrt's default uvs (0,0) (1,0) (1,1): at barycentrics (0.6, 0.2, 0.2) uv = (0.4, 0.2).
    assert!((h.uv - Vec2::new(0.4, 0.2)).length() < 1e-5, "{}", h.uv);
    assert!((h.dpdu - Vec3::X).length() < 1e-5);
    assert_eq!((h.material, h.light, h.prim), (0, NONE, 0));

    let mut rev = triangle(Transform::IDENTITY);
    rev.reverse_orientation = true;
    assert_eq!(one(rev).intersect(&down(0.2, 0.2)).unwrap().ng, -Vec3::Z);

    // Mirroring x reverses the world winding; the handedness flip restores the normal's side.
    let mirrored = one(triangle(scale(-1.0, 1.0, 1.0)));
    let h = mirrored.intersect(&down(-0.2, 0.2)).unwrap();
    assert_eq!(h.ng, Vec3::Z);
    let mut both = triangle(scale(-1.0, 1.0, 1.0));
    both.reverse_orientation = true;
    assert_eq!(one(both).intersect(&down(-0.2, 0.2)).unwrap().ng, -Vec3::Z);
    // Hits from below report the same normal: orientation does not depend on the ray.
    let up = Ray::new(Vec3::new(-0.2, 0.2, -3.0), Vec3::Z);
    assert_eq!(mirrored.intersect(&up).unwrap().ng, Vec3::Z);
}

#[test]
fn vertex_normals_decide_the_side_of_ng() {
    let m = |normals: Vec<[f32; 3]>, reverse: bool| {
        let mut s = shape(
            ShapeKind::Mesh(Arc::new(Mesh {
                positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                indices: vec![0, 1, 2],
                normals: Some(normals),
                uvs: Some(vec![[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]]),
            })),
            Transform::IDENTITY,
        );
        s.reverse_orientation = reverse;
        one(s).intersect(&down(0.25, 0.25)).unwrap()
    };
    // Vertex normals opposite to the winding: pbrt-v4 turns ng to their side.
    let n = [0.3, 0.0, -1.0];
    let h = m(vec![n, n, n], false);
    assert_eq!(h.ng, -Vec3::Z);
    assert!((h.ns - Vec3::new(0.3, 0.0, -1.0).normalize()).length() < 1e-5);
    assert!(h.ns.dot(h.ng) > 0.0);
    assert!((h.uv - Vec2::new(0.5, 0.5)).length() < 1e-5);
    // ReverseOrientation negates the vertex normals, and ng follows them.
    let h = m(vec![n, n, n], true);
    assert_eq!(h.ng, Vec3::Z);
    assert!(h.ns.z > 0.0);
    let up = [0.0, 0.0, 1.0];
    assert_eq!(m(vec![up, up, up], false).ng, Vec3::Z);
}

/// Random rays at a shape from outside its bounds; returns the hits.
fn shoot(g: &Geometry, n: usize) -> Vec<cherenkov_core::SurfaceHit> {
    let mut r = Pcg32::new(4, 4);
    let (lo, hi) = g.bounds();
    let c = (lo + hi) * 0.5;
    let radius = (hi - lo).length();
    let mut hits = Vec::new();
    for _ in 0..n {
        let o = c + sample_uniform_sphere(Vec2::new(r.next_f32(), r.next_f32())) * radius * 2.0;
        let target = lo + (hi - lo) * Vec3::new(r.next_f32(), r.next_f32(), r.next_f32());
        if let Some(h) = g.intersect(&Ray::new(o, target - o)) {
            hits.push(h);
        }
    }
    assert!(hits.len() > n / 10);
    hits
}

/// Signed distance to an object-space surface and its outward normal there.
type SurfaceFn = Box<dyn Fn(Vec3) -> (f32, Vec3)>;

#[test]
fn quadric_hits_lie_on_the_surface_with_pbrt_normals() {
    let tr = compose(&translate(1.0, -2.0, 3.0), &rotate(40.0, [1.0, 1.0, 0.0]));
    let local = |p: Vec3| {
        let q = tr.m_inv;
        let w = [p.x as f64, p.y as f64, p.z as f64];
        let r = |i: usize| (q[i][0] * w[0] + q[i][1] * w[1] + q[i][2] * w[2] + q[i][3]) as f32;
        Vec3::new(r(0), r(1), r(2))
    };
    let vec_local = |v: Vec3| {
        let q = tr.m_inv;
        let r = |i: usize| q[i][0] as f32 * v.x + q[i][1] as f32 * v.y + q[i][2] as f32 * v.z;
        Vec3::new(r(0), r(1), r(2))
    };
    let cases: Vec<(ShapeKind, SurfaceFn)> = vec![
        (
            ShapeKind::Sphere {
                radius: 1.5,
                zmin: -1.0,
                zmax: 1.2,
                phimax: 270.0,
            },
            Box::new(|p: Vec3| (p.length() - 1.5, p / 1.5)),
        ),
        (
            ShapeKind::Cylinder {
                radius: 0.7,
                zmin: -1.0,
                zmax: 2.0,
                phimax: 300.0,
            },
            Box::new(|p: Vec3| {
                let r = Vec2::new(p.x, p.y).length();
                (r - 0.7, Vec3::new(p.x, p.y, 0.0) / r)
            }),
        ),
        (
            ShapeKind::Disk {
                height: 0.5,
                radius: 2.0,
                inner_radius: 0.5,
                phimax: 360.0,
            },
            Box::new(|p: Vec3| (p.z - 0.5, Vec3::Z)),
        ),
    ];
    for (kind, surface) in cases {
        for reverse in [false, true] {
            let mut s = shape(kind.clone(), tr);
            s.reverse_orientation = reverse;
            s.material = 3;
            let g = one(s);
            for h in shoot(&g, 2000) {
                let p = local(h.p);
                let (dist, n) = surface(p);
                assert!(dist.abs() < 2e-5, "{kind:?}: off the surface by {dist}");
                let n_local = vec_local(h.ng);
                let expect = if reverse { -n } else { n };
                assert!(
                    (n_local - expect).length() < 1e-4,
                    "{kind:?} {n_local} {expect}"
                );
                assert_eq!(h.ns, h.ng);
                assert!((h.ng.length() - 1.0).abs() < 1e-5);
                assert!(h.dpdu.dot(h.ng).abs() < 1e-3 * h.dpdu.length().max(1.0));
                assert!(h.uv.x >= 0.0 && h.uv.x <= 1.0 && h.uv.y >= -1e-5 && h.uv.y <= 1.0 + 1e-5);
                assert_eq!(h.material, 3);
            }
        }
    }
}

#[test]
fn mirrored_sphere_faces_inward_as_in_pbrt() {
    // pbrt flips analytic normals when the transform swaps handedness, although the transformed
    // normal already points outward: a mirrored sphere faces inward.
    let h = one(sphere(1.0, scale(-1.0, 1.0, 1.0)))
        .intersect(&down(0.0, 0.0))
        .unwrap();
    assert!((h.p.z - 1.0).abs() < 1e-6);
    assert!((h.ng + Vec3::Z).length() < 1e-4, "{h:?}");
    let h = one(sphere(1.0, scale(2.0, 2.0, 2.0)))
        .intersect(&down(0.0, 0.0))
        .unwrap();
    assert!((h.p.z - 2.0).abs() < 1e-6 && (h.ng - Vec3::Z).length() < 1e-4);
}

#[test]
fn instances_transform_hits_and_share_prototype_ids() {
    let (v, i) = icosphere(2, 1.0);
    let proto = ObjectDesc {
        name: "ball".into(),
        shapes: vec![
            mesh(v, i, Transform::IDENTITY),
            sphere(0.5, translate(0.0, 0.0, 3.0)),
        ],
    };
    let inst = |x: f64| InstanceDesc {
        object: 0,
        transform: compose(&translate(x, 0.0, 0.0), &scale(2.0, 2.0, 2.0)),
        loc: loc(7),
    };
    let sc = scene(
        vec![triangle(translate(0.0, 0.0, -10.0))],
        vec![proto],
        vec![inst(-5.0), inst(5.0)],
    );
    let mut g = Geometry::from_scene(&sc).unwrap();
    assert_eq!(g.primitive_count(), 1);
    assert_eq!(g.prototype_primitive_count(), 321);
    g.set_primitive_light(0, 9);
    for x in [-5.0f32, 5.0] {
        let h = g
            .intersect(&Ray::new(Vec3::new(x, 0.0, 20.0), -Vec3::Z))
            .unwrap();
        // The prototype's sphere sits at z = 3 scaled by 2: top at z = 7.
        assert!((h.p - Vec3::new(x, 0.0, 7.0)).length() < 1e-4, "{}", h.p);
        assert!((h.ng - Vec3::Z).length() < 1e-4, "{h:?}");
        assert_eq!(h.prim, 321);
        assert_eq!(h.light, NONE);
        let side = g
            .intersect(&Ray::new(Vec3::new(x, -10.0, 0.0), Vec3::Y))
            .unwrap();
        assert!((side.p.y + 2.0).abs() < 0.1, "{}", side.p);
        assert!(side.ng.y < -0.9);
        assert!((1..321).contains(&side.prim));
    }
    let h = g.intersect(&down(0.2, 0.2)).unwrap();
    assert_eq!((h.prim, h.light), (0, 9));
}

#[test]
fn shape_ids_alpha_and_warnings() {
    let mut hidden = sphere(1.0, translate(0.0, 0.0, 5.0));
    hidden.alpha = Some(FloatTex::Value(0.0));
    let mut textured = sphere(1.0, translate(0.0, 0.0, 5.0));
    textured.alpha = Some(FloatTex::Texture(0));
    let mut t = triangle(Transform::IDENTITY);
    t.material = 4;
    let sc = scene(vec![hidden, textured, t], vec![], vec![]);
    let g = Geometry::from_scene(&sc).unwrap();
    assert_eq!(g.shape_primitives(0), 0..0);
    assert_eq!(g.shape_primitives(1), 0..1);
    assert_eq!(g.shape_primitives(2), 1..2);
    assert_eq!(g.shape_primitives(99), 0..0);
    // Textured alpha of world shapes is the renderer's to apply: no warning here.
    assert!(g.warnings().is_empty(), "{:?}", g.warnings());
    // The textured-alpha sphere is an ordinary primitive to the geometry; the hidden one is gone.
    let h = g.intersect(&down(0.0, 0.0)).unwrap();
    assert_eq!(h.prim, 0);
    assert!((h.p.z - 6.0).abs() < 1e-5);
    let h = g
        .intersect(&Ray::new(Vec3::new(0.2, 0.2, 3.0), -Vec3::Z))
        .unwrap();
    assert_eq!((h.prim, h.material), (1, 4));
    // Interface shapes are ordinary hits: integrators skip them by material.
    assert!(g.occluded(&Ray {
        o: Vec3::new(0.2, 0.2, 3.0),
        d: -Vec3::Z,
        t_max: 3.5
    }));
    assert!(!g.occluded(&Ray {
        o: Vec3::new(0.2, 0.2, 3.0),
        d: -Vec3::Z,
        t_max: 2.9
    }));
}

#[test]
fn bad_shapes_are_errors_with_their_location() {
    let bad_index = mesh(vec![[0.0; 3]; 3], vec![0, 1, 3], Transform::IDENTITY);
    let mut bad_radius = sphere(-1.0, Transform::IDENTITY);
    bad_radius.loc = loc(42);
    let mut singular = triangle(scale(1.0, 0.0, 1.0));
    singular.loc = loc(43);
    let mut nan = mesh(
        vec![[f32::NAN, 0.0, 0.0]; 3],
        vec![0, 1, 2],
        Transform::IDENTITY,
    );
    nan.loc = loc(44);
    for (s, line) in [(bad_index, 1), (bad_radius, 42), (singular, 43), (nan, 44)] {
        let e = Geometry::from_scene(&scene(vec![s], vec![], vec![])).unwrap_err();
        assert_eq!(e.loc.line, line);
        assert!(
            e.to_string().starts_with(&format!("test.pbrt:{line}:1: ")),
            "{e}"
        );
    }
    let e = Geometry::from_scene(&scene(
        vec![],
        vec![],
        vec![InstanceDesc {
            object: 3,
            transform: Transform::IDENTITY,
            loc: loc(50),
        }],
    ))
    .unwrap_err();
    assert_eq!(e.loc.line, 50);
}
