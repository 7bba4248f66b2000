//! Shared test harness: a chi-square test that a BSDF's samples follow its pdf, directional albedo
//! estimates, and a hand-built scene holding given materials.

#![allow(dead_code)]

use cherenkov_core::math::{Frame, Vec2, Vec3, PI};
use cherenkov_core::rng::Pcg32;
use cherenkov_scene::*;
use cherenkov_shading::bsdf::{Bsdf, Bxdf};
use cherenkov_shading::TransportMode;

/// A BSDF in the frame z = normal, with the geometric normal +z.
pub fn local_bsdf(bxdf: Bxdf) -> Bsdf {
    Bsdf::from_frame(Frame::from_normal(Vec3::Z), Vec3::Z, bxdf)
}

const N_THETA: usize = 24;
const N_PHI: usize = 32;

fn bin_of(w: Vec3) -> usize {
    let c = (w.z.clamp(-1.0, 1.0).acos() / PI * N_THETA as f32) as usize;
    let phi = w.y.atan2(w.x);
    let phi = if phi < 0.0 { phi + 2.0 * PI } else { phi };
    let p = (phi / (2.0 * PI) * N_PHI as f32) as usize;
    c.min(N_THETA - 1) * N_PHI + p.min(N_PHI - 1)
}

/// Upper tail probability of a chi-square variable with `dof` degrees of freedom (Wilson-Hilferty).
fn chi2_p_value(x: f64, dof: f64) -> f64 {
    let z = ((x / dof).cbrt() - (1.0 - 2.0 / (9.0 * dof))) / (2.0 / (9.0 * dof)).sqrt();
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

fn erfc(x: f64) -> f64 {
    // Numerical Recipes' erfcc, fractional error < 1.2e-7.
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// Chi-square test of the non-delta samples of `bsdf` from `wo` against its pdf; also checks that each
/// sample's pdf and value agree with `pdf()` and `f()`. Panics with a message on failure.
pub fn chi2_test(name: &str, bsdf: &Bsdf, wo: Vec3, n: usize, seed: u64) {
    let mode = TransportMode::Radiance;
    let mut observed = vec![0.0f64; N_THETA * N_PHI];
    let mut rng = Pcg32::new(seed, 7);
    for _ in 0..n {
        let uc = rng.next_f32();
        let u = Vec2::new(rng.next_f32(), rng.next_f32());
        let Some(s) = bsdf.sample_f(wo, uc, u, mode) else {
            continue;
        };
        if s.flags.is_specular() {
            continue;
        }
        let p = bsdf.pdf(wo, s.wi, mode);
        assert!(
            (p - s.pdf).abs() <= 5e-3 * p.max(s.pdf) + 1e-5,
            "{name}: sample pdf {} vs pdf() {p} at {:?}",
            s.pdf,
            s.wi
        );
        let f = bsdf.f(wo, s.wi, mode);
        for i in 0..4 {
            assert!(
                (f[i] - s.f[i]).abs() <= 5e-3 * f[i].max(s.f[i]) + 1e-5,
                "{name}: sample f {:?} vs f() {:?}",
                s.f,
                f
            );
        }
        observed[bin_of(s.wi)] += 1.0;
    }
    // Expected counts: the pdf integrated over each bin (midpoint rule in theta and phi, 24 x 12 per bin,
    // fine enough for the pdf cut-offs at the microfacet horizon).
    let (sub_t, sub_p) = (24, 12);
    let mut expected = vec![0.0f64; N_THETA * N_PHI];
    for (b, e) in expected.iter_mut().enumerate() {
        let (ci, pi) = (b / N_PHI, b % N_PHI);
        let dtheta = std::f64::consts::PI / N_THETA as f64;
        let dphi = 2.0 * std::f64::consts::PI / N_PHI as f64;
        let mut sum = 0.0;
        for a in 0..sub_t {
            for c in 0..sub_p {
                let theta = (ci as f64 + (a as f64 + 0.5) / sub_t as f64) * dtheta;
                let phi = (pi as f64 + (c as f64 + 0.5) / sub_p as f64) * dphi;
                let (sin, cos) = theta.sin_cos();
                let wi = Vec3::new(
                    (sin * phi.cos()) as f32,
                    (sin * phi.sin()) as f32,
                    cos as f32,
                );
                sum += bsdf.pdf(wo, wi, mode) as f64 * sin;
            }
        }
        *e = sum / (sub_t * sub_p) as f64 * dtheta * dphi * n as f64;
    }
    // Pool bins with small expectations.
    let mut idx: Vec<usize> = (0..expected.len()).collect();
    idx.sort_by(|&a, &b| expected[a].partial_cmp(&expected[b]).unwrap());
    let (mut chi2, mut dof) = (0.0f64, 0usize);
    let (mut pool_o, mut pool_e) = (0.0f64, 0.0f64);
    for &i in &idx {
        if expected[i] < 5.0 {
            pool_o += observed[i];
            pool_e += expected[i];
            continue;
        }
        chi2 += (observed[i] - expected[i]).powi(2) / expected[i];
        dof += 1;
    }
    if pool_e > 5.0 {
        chi2 += (pool_o - pool_e).powi(2) / pool_e;
        dof += 1;
    } else {
        assert!(
            pool_o < 10.0 + 3.0 * pool_e,
            "{name}: {pool_o} samples where the pdf expects {pool_e}"
        );
    }
    assert!(dof > 1, "{name}: too few populated bins");
    let p = chi2_p_value(chi2, (dof - 1) as f64);
    if p <= 1e-5 {
        let mut worst: Vec<(f64, usize)> = (0..expected.len())
            .filter(|&i| expected[i] >= 5.0)
            .map(|i| ((observed[i] - expected[i]).powi(2) / expected[i], i))
            .collect();
        worst.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
        let w: Vec<String> = worst
            .iter()
            .take(6)
            .map(|&(c, i)| {
                format!(
                    "(theta {} phi {}: obs {} exp {:.1}, {c:.0})",
                    i / N_PHI,
                    i % N_PHI,
                    observed[i],
                    expected[i]
                )
            })
            .collect();
        panic!(
            "{name}: chi2 {chi2:.1} with {} dof, p = {p:e}; worst bins {}",
            dof - 1,
            w.join(" ")
        );
    }
}

/// Monte Carlo directional albedo: mean of f |cos| / pdf over samples (delta lobes included).
pub fn albedo(bsdf: &Bsdf, wo: Vec3, n: usize, seed: u64, mode: TransportMode) -> [f64; 4] {
    let mut rng = Pcg32::new(seed, 11);
    let mut sum = [0.0f64; 4];
    for _ in 0..n {
        let uc = rng.next_f32();
        let u = Vec2::new(rng.next_f32(), rng.next_f32());
        if let Some(s) = bsdf.sample_f(wo, uc, u, mode) {
            let w = s.wi.z.abs() / s.pdf;
            for (acc, f) in sum.iter_mut().zip(s.f.0) {
                *acc += (f * w) as f64;
            }
        }
    }
    sum.map(|v| v / n as f64)
}

/// A scene with no geometry holding `materials`.
pub fn scene_with(materials: Vec<MaterialKind>) -> Scene {
    let loc = Loc::default();
    Scene {
        camera: CameraDesc {
            kind: CameraKind::Perspective { fov: 45.0 },
            transform: Transform::IDENTITY,
            lens_radius: 0.0,
            focal_distance: 1.0,
            screen_window: None,
            loc: loc.clone(),
        },
        film: FilmDesc {
            x_resolution: 16,
            y_resolution: 16,
            crop_window: [0.0, 1.0, 0.0, 1.0],
            filename: None,
            loc: loc.clone(),
            time: None,
        },
        sampler: SamplerDesc {
            name: "random".into(),
            pixel_samples: 1,
            seed: None,
        },
        filter: FilterDesc {
            kind: FilterKind::Box,
            radius: [0.5, 0.5],
        },
        integrator: IntegratorDesc {
            name: "path".into(),
            max_depth: 5,
            params: ParamList::default(),
            loc: loc.clone(),
        },
        shapes: vec![],
        materials: materials
            .into_iter()
            .enumerate()
            .map(|(i, kind)| MaterialDesc {
                name: format!("m{i}"),
                kind,
                bump: None,
                loc: loc.clone(),
            })
            .collect(),
        textures: vec![],
        lights: vec![],
        media: vec![],
        objects: vec![],
        instances: vec![],
        camera_medium: None,
        warnings: vec![],
    }
}

/// A hit at the origin facing +z with uv (0.5, 0.5).
pub fn hit_facing_z() -> cherenkov_core::SurfaceHit {
    cherenkov_core::SurfaceHit {
        t: 1.0,
        p: Vec3::ZERO,
        ng: Vec3::Z,
        ns: Vec3::Z,
        uv: Vec2::new(0.5, 0.5),
        dpdu: Vec3::X,
        prim: 0,
        material: 0,
        light: u32::MAX,
    }
}
