//! Energy conservation (directional albedo <= 1 for white inputs), reciprocity, and the specular lobes'
//! delta weights.

mod common;

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::spectrum::SampledSpectrum;
use cherenkov_shading::bsdf::Bxdf;
use cherenkov_shading::bxdf::conductor::{ConductorBxdf, ConductorFresnel};
use cherenkov_shading::bxdf::dielectric::{DielectricBxdf, ThinDielectricBxdf};
use cherenkov_shading::bxdf::diffuse::{DiffuseBxdf, DiffuseTransmissionBxdf};
use cherenkov_shading::bxdf::layered::CoatedDiffuseBxdf;
use cherenkov_shading::bxdf::lobes::{Lobe, LobeFresnel, Lobes};
use cherenkov_shading::bxdf::microfacet::TrowbridgeReitz;
use cherenkov_shading::TransportMode;
use common::{albedo, local_bsdf};

fn one() -> SampledSpectrum {
    SampledSpectrum::one()
}

fn white_bxdfs() -> Vec<(&'static str, Bxdf)> {
    let tr = |a: f32| TrowbridgeReitz::new(a, a);
    let mirror_k = 2.0 * 0.9999f32.sqrt() / (1.0f32 - 0.9999).sqrt();
    let mut fb = Lobes::default();
    fb.push(Lobe::FresnelBlend {
        rd: one(),
        rs: SampledSpectrum::splat(0.04),
        distrib: tr(0.3),
    });
    let mut plastic = Lobes::default();
    plastic.push(Lobe::Lambert(SampledSpectrum::splat(0.5)));
    plastic.push(Lobe::MicrofacetReflection {
        r: SampledSpectrum::splat(0.5),
        distrib: tr(0.2),
        fresnel: LobeFresnel::Dielectric {
            eta_i: 1.5,
            eta_t: 1.0,
        },
    });
    vec![
        ("diffuse", Bxdf::Diffuse(DiffuseBxdf { r: one() })),
        (
            "diffuse transmission",
            Bxdf::DiffuseTransmission(DiffuseTransmissionBxdf {
                r: SampledSpectrum::splat(0.5),
                t: SampledSpectrum::splat(0.5),
            }),
        ),
        (
            "smooth dielectric",
            Bxdf::Dielectric(DielectricBxdf {
                eta: 1.5,
                distrib: tr(0.0),
            }),
        ),
        (
            "rough dielectric",
            Bxdf::Dielectric(DielectricBxdf {
                eta: 1.5,
                distrib: tr(0.3),
            }),
        ),
        (
            "thin dielectric",
            Bxdf::ThinDielectric(ThinDielectricBxdf { eta: 1.5 }),
        ),
        (
            "smooth conductor",
            Bxdf::Conductor(ConductorBxdf {
                distrib: tr(0.0),
                fresnel: ConductorFresnel::Complex {
                    eta: one(),
                    k: SampledSpectrum::splat(mirror_k),
                },
            }),
        ),
        (
            "rough conductor",
            Bxdf::Conductor(ConductorBxdf {
                distrib: tr(0.5),
                fresnel: ConductorFresnel::Constant(one()),
            }),
        ),
        (
            "coated diffuse smooth",
            Bxdf::CoatedDiffuse(CoatedDiffuseBxdf::new(one(), 1.5, tr(0.0), 1e-6)),
        ),
        (
            "coated diffuse rough",
            Bxdf::CoatedDiffuse(CoatedDiffuseBxdf::new(one(), 1.5, tr(0.4), 0.01)),
        ),
        ("substrate", Bxdf::Lobes(fb)),
        ("plastic kd + ks = 1", Bxdf::Lobes(plastic)),
    ]
}

#[test]
fn directional_albedo_never_exceeds_one() {
    for (name, bxdf) in white_bxdfs() {
        let b = local_bsdf(bxdf);
        for c in [1.0f32, 0.7, 0.3, 0.05] {
            let wo = Vec3::new((1.0 - c * c).sqrt(), 0.0, c);
            for mode in [TransportMode::Importance, TransportMode::Radiance] {
                let a = albedo(&b, wo, 100_000, 5, mode);
                // Radiance-mode transmission carries 1/eta^2 and may not be compared with 1 from outside.
                if mode == TransportMode::Radiance
                    && name.contains("dielectric")
                    && !name.contains("thin")
                {
                    continue;
                }
                assert!(a[0] <= 1.01, "{name} cos {c}: albedo {a:?}");
                assert!(a[0] >= 0.0);
            }
        }
    }
}

#[test]
fn lossless_surfaces_conserve_energy_exactly() {
    let tr = |a: f32| TrowbridgeReitz::new(a, a);
    for (name, bxdf) in [
        ("diffuse", Bxdf::Diffuse(DiffuseBxdf { r: one() })),
        (
            "smooth dielectric",
            Bxdf::Dielectric(DielectricBxdf {
                eta: 1.5,
                distrib: tr(0.0),
            }),
        ),
        (
            "thin dielectric",
            Bxdf::ThinDielectric(ThinDielectricBxdf { eta: 1.5 }),
        ),
        (
            "coated diffuse smooth",
            Bxdf::CoatedDiffuse(CoatedDiffuseBxdf::new(one(), 1.5, tr(0.0), 1e-6)),
        ),
    ] {
        let b = local_bsdf(bxdf);
        let a = albedo(
            &b,
            Vec3::new(0.6, 0.0, 0.8),
            200_000,
            9,
            TransportMode::Importance,
        );
        if name.starts_with("coated") {
            // pbrt-v4's walk stops after 10 interface events (5 internal round trips): with R = 1 about
            // 0.6^5 of the light is still inside then, as in pbrt-v4 itself.
            assert!(a[0] > 0.88 && a[0] < 1.0, "{name}: {a:?}");
        } else {
            assert!((a[0] - 1.0).abs() < 0.01, "{name}: {a:?}");
        }
    }
}

#[test]
fn reflection_is_reciprocal() {
    let tr = |a: f32| TrowbridgeReitz::new(a, a * 0.6);
    let mut plastic = Lobes::default();
    plastic.push(Lobe::Lambert(SampledSpectrum::splat(0.5)));
    plastic.push(Lobe::MicrofacetReflection {
        r: SampledSpectrum::splat(0.5),
        distrib: tr(0.2),
        fresnel: LobeFresnel::Dielectric {
            eta_i: 1.0,
            eta_t: 1.5,
        },
    });
    let mut fb = Lobes::default();
    fb.push(Lobe::FresnelBlend {
        rd: SampledSpectrum::splat(0.7),
        rs: SampledSpectrum::splat(0.04),
        distrib: tr(0.3),
    });
    let cases = [
        (
            "diffuse",
            Bxdf::Diffuse(DiffuseBxdf {
                r: SampledSpectrum::splat(0.7),
            }),
        ),
        (
            "conductor",
            Bxdf::Conductor(ConductorBxdf {
                distrib: tr(0.3),
                fresnel: ConductorFresnel::Complex {
                    eta: SampledSpectrum::splat(0.2),
                    k: SampledSpectrum::splat(3.0),
                },
            }),
        ),
        (
            "dielectric reflection",
            Bxdf::Dielectric(DielectricBxdf {
                eta: 1.5,
                distrib: tr(0.3),
            }),
        ),
        ("plastic", Bxdf::Lobes(plastic)),
        ("substrate", Bxdf::Lobes(fb)),
    ];
    let mut rng = cherenkov_core::rng::Pcg32::new(4, 4);
    for (name, bxdf) in cases {
        let b = local_bsdf(bxdf);
        for _ in 0..200 {
            let wo = cherenkov_core::sampling::sample_uniform_hemisphere(Vec2::new(
                rng.next_f32(),
                rng.next_f32(),
            ));
            let wi = cherenkov_core::sampling::sample_uniform_hemisphere(Vec2::new(
                rng.next_f32(),
                rng.next_f32(),
            ));
            let a = b.f(wo, wi, TransportMode::Radiance)[0];
            let c = b.f(wi, wo, TransportMode::Radiance)[0];
            assert!(
                (a - c).abs() <= 1e-3 * a.max(c) + 1e-6,
                "{name}: {a} vs {c}"
            );
        }
    }
}

#[test]
fn dielectric_transmission_scales_with_eta_squared_in_radiance_mode() {
    let b = local_bsdf(Bxdf::Dielectric(DielectricBxdf {
        eta: 1.5,
        distrib: TrowbridgeReitz::new(0.0, 0.0),
    }));
    let wo = Vec3::new(0.0, 0.0, 1.0);
    // uc = 0.999 picks transmission (T = 0.96).
    let r = b
        .sample_f(wo, 0.999, Vec2::new(0.5, 0.5), TransportMode::Radiance)
        .unwrap();
    let i = b
        .sample_f(wo, 0.999, Vec2::new(0.5, 0.5), TransportMode::Importance)
        .unwrap();
    assert!(r.flags.is_specular() && r.flags.is_transmissive());
    assert!((r.eta - 1.5).abs() < 1e-6);
    assert!((i.f[0] / r.f[0] - 2.25).abs() < 1e-4);
    assert!((i.f[0] * i.wi.z.abs() / i.pdf - 1.0).abs() < 1e-5);
    // Specular lobes are invisible to f() and pdf().
    assert_eq!(b.f(wo, -wo, TransportMode::Radiance)[0], 0.0);
    assert_eq!(b.pdf(wo, -wo, TransportMode::Radiance), 0.0);
}

#[test]
fn light_leaks_are_refused() {
    use cherenkov_core::math::Frame;
    use cherenkov_shading::bsdf::Bsdf;
    // Shading normal tilted away from the geometric normal +z.
    let ns = Vec3::new(0.6, 0.0, 0.8);
    let b = Bsdf::from_frame(
        Frame::from_normal(ns),
        Vec3::Z,
        Bxdf::Diffuse(DiffuseBxdf { r: one() }),
    );
    let wo = Vec3::new(-0.7, 0.0, 0.714).normalize();
    // wi below the geometric surface but above the shading one.
    let wi = Vec3::new(0.99, 0.0, -0.1).normalize();
    assert!(wi.dot(ns) > 0.0 && wo.dot(ns) > 0.0);
    assert_eq!(b.f(wo, wi, TransportMode::Radiance)[0], 0.0);
    assert_eq!(b.pdf(wo, wi, TransportMode::Radiance), 0.0);
    let mut rng = cherenkov_core::rng::Pcg32::new(1, 2);
    for _ in 0..10_000 {
        if let Some(s) = b.sample_f(
            wo,
            rng.next_f32(),
            Vec2::new(rng.next_f32(), rng.next_f32()),
            TransportMode::Radiance,
        ) {
            assert!(s.wi.z > 0.0, "leaked {:?}", s.wi);
        }
    }
}

#[test]
fn layered_f_and_sample_f_agree() {
    // The directional albedo from f() (uniform directions) equals the one from sample_f's walks.
    let tr = |a: f32| TrowbridgeReitz::new(a, a);
    for (name, distrib, thickness) in [("smooth", tr(0.0), 0.01), ("rough", tr(0.3), 0.1)] {
        let c = CoatedDiffuseBxdf::new(SampledSpectrum::splat(0.6), 1.5, distrib, thickness);
        let b = local_bsdf(Bxdf::CoatedDiffuse(c));
        let wo = Vec3::new(0.5, 0.0, 0.866);
        let by_sampling = albedo(&b, wo, 100_000, 3, TransportMode::Radiance)[0];
        let mut rng = cherenkov_core::rng::Pcg32::new(6, 6);
        let n = 100_000;
        let mut by_f = 0.0f64;
        for _ in 0..n {
            let wi = cherenkov_core::sampling::sample_uniform_hemisphere(Vec2::new(
                rng.next_f32(),
                rng.next_f32(),
            ));
            by_f += (b.f(wo, wi, TransportMode::Radiance)[0] * wi.z * 2.0 * std::f32::consts::PI)
                as f64;
        }
        let by_f = by_f / n as f64;
        // A smooth coat's delta reflection is only in sample_f: add it to the f() estimate.
        let delta = if name == "smooth" {
            cherenkov_shading::bxdf::fresnel::fr_dielectric(wo.z, 1.5) as f64
        } else {
            0.0
        };
        assert!(
            (by_f + delta - by_sampling).abs() < 0.02,
            "{name}: f {by_f} + {delta} vs sample_f {by_sampling}"
        );
        assert!(
            by_sampling < 1.0 && by_sampling > 0.15,
            "{name}: {by_sampling}"
        );
        // pdf() is a positive density estimate everywhere on the hemisphere.
        assert!(b.pdf(wo, Vec3::new(0.0, 0.6, 0.8), TransportMode::Radiance) > 0.0);
    }
}
