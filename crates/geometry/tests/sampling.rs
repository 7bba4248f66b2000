//! Area-light sampling: `sample_area` densities integrate to the primitive's area, sampled normals are
//! the normals a hit would report, `pdf_toward` equals `sample_toward`'s density at its samples, and
//! that density integrates to one over the sphere of directions (so it is the true density).

mod common;

use std::sync::Arc;

use cherenkov_core::math::{Vec2, Vec3, PI};
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_core::rng::Pcg32;
use cherenkov_core::sampling::sample_uniform_sphere;
use cherenkov_geometry::Geometry;
use cherenkov_scene::{Mesh, ShapeDesc, ShapeKind, Transform};
use common::*;

struct Case {
    name: &'static str,
    shape: ShapeDesc,
    /// Analytic world-space area.
    area: f64,
    /// Reference points to sample from.
    refs: Vec<Vec3>,
    /// Only the first hit along a direction can be sampled (cone sampling of a full sphere).
    first_hit_only: bool,
}

fn cases() -> Vec<Case> {
    let tri = mesh(
        vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.5]],
        vec![0, 1, 2],
        compose(&translate(0.5, 0.2, 0.0), &rotate(20.0, [0.0, 1.0, 0.0])),
    );
    let tri_area = 0.5 * (Vec3::new(2.0, 0.0, 0.0).cross(Vec3::new(0.0, 1.0, 0.5))).length() as f64;
    let mut with_normals = tri.clone();
    with_normals.kind = ShapeKind::Mesh(Arc::new(Mesh {
        positions: vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.5]],
        indices: vec![0, 1, 2],
        normals: Some(vec![[0.0, 0.2, -1.0]; 3]),
        uvs: None,
    }));
    let disk = shape(
        ShapeKind::Disk {
            height: 0.3,
            radius: 1.0,
            inner_radius: 0.4,
            phimax: 250.0,
        },
        compose(&translate(0.0, 0.0, 1.0), &scale(1.5, 1.5, 1.5)),
    );
    let disk_area = 2.25 * 0.5 * 250f64.to_radians() * (1.0 - 0.16);
    let cyl = shape(
        ShapeKind::Cylinder {
            radius: 0.8,
            zmin: -0.5,
            zmax: 1.0,
            phimax: 200.0,
        },
        rotate(30.0, [1.0, 0.0, 0.0]),
    );
    let cyl_area = 1.5 * 0.8 * 200f64.to_radians();
    let mut part = shape(
        ShapeKind::Sphere {
            radius: 1.0,
            zmin: -0.6,
            zmax: 0.9,
            phimax: 300.0,
        },
        translate(0.0, 0.0, 0.5),
    );
    part.reverse_orientation = true;
    let part_area = 300f64.to_radians() * 1.5;
    let full = sphere(
        0.7,
        compose(&translate(0.3, 0.1, 0.0), &scale(-1.2, 1.2, 1.2)),
    );
    let r = 0.7 * 1.2f64;
    // Prolate spheroid (semi-axes 1, 1, 2): 2 pi a^2 (1 + c/(a e) asin e).
    let ellipsoid = sphere(1.0, scale(1.0, 1.0, 2.0));
    let e = (1.0f64 - 0.25).sqrt();
    let ell_area = 2.0 * std::f64::consts::PI * (1.0 + 2.0 / e * e.asin());
    vec![
        Case {
            name: "triangle",
            shape: tri,
            area: tri_area,
            refs: vec![Vec3::new(0.8, 0.6, 1.0), Vec3::new(0.5, 0.3, -0.6)],
            first_hit_only: false,
        },
        Case {
            name: "triangle with vertex normals",
            shape: with_normals,
            area: tri_area,
            refs: vec![Vec3::new(0.8, 0.6, 1.0)],
            first_hit_only: false,
        },
        Case {
            name: "disk",
            shape: disk,
            area: disk_area,
            refs: vec![Vec3::new(0.3, -0.2, 2.5), Vec3::new(0.3, 0.2, 0.0)],
            first_hit_only: false,
        },
        Case {
            name: "cylinder",
            shape: cyl,
            area: cyl_area,
            refs: vec![Vec3::new(0.1, 0.0, 0.2), Vec3::new(2.0, 1.0, 0.5)],
            first_hit_only: false,
        },
        Case {
            name: "partial sphere",
            shape: part,
            area: part_area,
            refs: vec![Vec3::new(0.1, -0.1, 0.6), Vec3::new(-1.5, 1.0, 0.5)],
            first_hit_only: false,
        },
        Case {
            name: "full sphere (cone sampling)",
            shape: full,
            area: 4.0 * std::f64::consts::PI * r * r,
            refs: vec![Vec3::new(1.5, 0.9, 0.4), Vec3::new(30.0, 5.0, 0.0)],
            first_hit_only: true,
        },
        Case {
            name: "full sphere from inside",
            shape: sphere(0.7, translate(0.3, 0.1, 0.0)),
            area: 4.0 * std::f64::consts::PI * 0.49,
            refs: vec![Vec3::new(0.5, 0.0, 0.1)],
            first_hit_only: false,
        },
        Case {
            name: "ellipsoid",
            shape: ellipsoid,
            area: ell_area,
            refs: vec![Vec3::new(0.2, 0.1, -0.5), Vec3::new(2.0, 0.0, 1.0)],
            first_hit_only: false,
        },
    ]
}

fn u2(r: &mut Pcg32) -> Vec2 {
    Vec2::new(r.next_f32(), r.next_f32())
}

#[test]
fn area_densities_integrate_to_the_area() {
    for c in cases() {
        let g = Geometry::from_scene(&scene(vec![c.shape], vec![], vec![])).unwrap();
        let a = g.primitive_area(0) as f64;
        assert!(
            (a - c.area).abs() < 2e-3 * c.area,
            "{}: area {a} vs {}",
            c.name,
            c.area
        );
        let mut r = Pcg32::new(11, 3);
        let n = 100_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let s = g.sample_area(0, u2(&mut r));
            assert!(
                s.pdf_area > 0.0 && (s.n.length() - 1.0).abs() < 1e-4,
                "{}",
                c.name
            );
            sum += 1.0 / s.pdf_area as f64;
        }
        let est = sum / n as f64;
        assert!(
            (est - c.area).abs() < 5e-3 * c.area,
            "{}: {est} vs {}",
            c.name,
            c.area
        );
    }
}

#[test]
fn sampled_points_and_normals_are_what_a_hit_reports() {
    for c in cases() {
        let g = Geometry::from_scene(&scene(vec![c.shape], vec![], vec![])).unwrap();
        let mut r = Pcg32::new(2, 9);
        for &reference in &c.refs {
            let mut visible = 0;
            for _ in 0..2000 {
                let Some(s) = g.sample_toward(0, reference, u2(&mut r)) else {
                    continue;
                };
                assert!((s.wi.length() - 1.0).abs() < 1e-4);
                assert!((reference + s.wi * s.dist - s.p).length() < 1e-4 * (1.0 + s.dist));
                let pdf = g.pdf_toward(0, reference, s.p, s.n);
                assert!(
                    (pdf - s.pdf_solid_angle).abs() <= 1e-3 * s.pdf_solid_angle,
                    "{}: pdf_toward {pdf} vs {}",
                    c.name,
                    s.pdf_solid_angle
                );
                let a = g.sample_area(0, u2(&mut r));
                let hit = g.intersect(&Ray::new(reference, s.wi));
                // Unless something nearer is in the way, the ray toward the sample hits it.
                if let Some(h) = hit.filter(|h| (h.p - s.p).length() < 1e-4 * (1.0 + s.dist)) {
                    visible += 1;
                    assert!(
                        (h.ng - s.n).length() < 1e-3,
                        "{}: ng {} vs {}",
                        c.name,
                        h.ng,
                        s.n
                    );
                }
                // Area samples too: hit from their normal's side, straight at them.
                let h = g.intersect(&Ray::new(a.p + a.n * 0.01, -a.n)).unwrap();
                assert!(
                    (h.p - a.p).length() < 1e-4,
                    "{}: {} vs {}",
                    c.name,
                    h.p,
                    a.p
                );
                assert!(
                    (h.ng - a.n).length() < 1e-3,
                    "{}: {} vs {}",
                    c.name,
                    h.ng,
                    a.n
                );
            }
            assert!(visible > 300, "{}: only {visible} samples visible", c.name);
        }
    }
}

#[test]
fn directional_density_integrates_to_one() {
    for c in cases() {
        let g = Geometry::from_scene(&scene(vec![c.shape], vec![], vec![])).unwrap();
        let mut r = Pcg32::new(5, 1);
        for &reference in &c.refs {
            // E over uniform directions of 4 pi * sum of pdf_toward at every point along the ray.
            let n = 200_000;
            let mut sum = 0.0f64;
            for _ in 0..n {
                let d = sample_uniform_sphere(u2(&mut r));
                let mut ray = Ray::new(reference, d);
                while let Some(h) = g.intersect(&ray) {
                    sum += g.pdf_toward(0, reference, h.p, h.ng) as f64;
                    if c.first_hit_only {
                        break;
                    }
                    ray = spawn_ray(h.p, h.ng, d);
                }
            }
            let integral = 4.0 * std::f64::consts::PI * sum / n as f64;
            assert!(
                (integral - 1.0).abs() < 0.03,
                "{} from {reference}: {integral}",
                c.name
            );
        }
    }
}

/// Solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983).
fn triangle_solid_angle(a: Vec3, b: Vec3, c: Vec3) -> f64 {
    let (a, b, c) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let num = a.dot(b.cross(c)).abs();
    let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * num.atan2(den)
}

#[test]
fn inverse_directional_density_estimates_the_solid_angle() {
    // The triangle of the first case, in world space.
    let tr = compose(&translate(0.5, 0.2, 0.0), &rotate(20.0, [0.0, 1.0, 0.0]));
    let w = |p: [f64; 3]| {
        let q = tr.point(p);
        Vec3::new(q[0] as f32, q[1] as f32, q[2] as f32)
    };
    let (a, b, cc) = (w([0.0; 3]), w([2.0, 0.0, 0.0]), w([0.0, 1.0, 0.5]));
    let cs = cases();
    let g_tri = Geometry::from_scene(&scene(vec![cs[0].shape.clone()], vec![], vec![])).unwrap();
    let g_sph = Geometry::from_scene(&scene(vec![cs[5].shape.clone()], vec![], vec![])).unwrap();
    let mut r = Pcg32::new(8, 8);
    let estimate = |g: &Geometry, reference: Vec3, r: &mut Pcg32| {
        let n = 100_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            if let Some(s) = g.sample_toward(0, reference, u2(r)) {
                sum += 1.0 / s.pdf_solid_angle as f64;
            }
        }
        sum / n as f64
    };
    for reference in [Vec3::new(0.8, 0.6, 1.0), Vec3::new(-1.0, 2.0, 0.3)] {
        let exact = triangle_solid_angle(a - reference, b - reference, cc - reference);
        let est = estimate(&g_tri, reference, &mut r);
        assert!(
            (est - exact).abs() < 0.02 * exact,
            "triangle: {est} vs {exact}"
        );
    }
    // Full sphere: the cone's solid angle 2 pi (1 - cos theta_max).
    let (centre, radius) = (Vec3::new(0.3, 0.1, 0.0), 0.84f32);
    for reference in [Vec3::new(1.5, 0.9, 0.4), Vec3::new(30.0, 5.0, 0.0)] {
        let d = (reference - centre).length() as f64;
        let exact = 2.0 * PI as f64 * (1.0 - (1.0 - (radius as f64 / d).powi(2)).sqrt());
        let est = estimate(&g_sph, reference, &mut r);
        assert!(
            (est - exact).abs() < 1e-3 * exact,
            "sphere: {est} vs {exact}"
        );
    }
}

#[test]
fn sampling_bad_ids_is_harmless() {
    let g = Geometry::from_scene(&scene(
        vec![sphere(1.0, Transform::IDENTITY)],
        vec![],
        vec![],
    ))
    .unwrap();
    assert_eq!(g.sample_area(7, Vec2::splat(0.5)).pdf_area, 0.0);
    assert!(g
        .sample_toward(7, Vec3::splat(3.0), Vec2::splat(0.5))
        .is_none());
    assert_eq!(g.pdf_toward(7, Vec3::splat(3.0), Vec3::Z, Vec3::Z), 0.0);
    assert_eq!(g.primitive_area(7), 0.0);
    // A reference point on the surface itself yields no sample rather than an infinite density.
    let on = Vec3::new(0.0, 0.0, 1.0);
    let s = g.sample_toward(0, on, Vec2::new(0.0, 0.0));
    assert!(s.is_none_or(|s| s.pdf_solid_angle.is_finite()));
}
