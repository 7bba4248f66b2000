//! Every BSDF with an exact pdf samples by it (chi-square), and sample values match `f`. The stochastic
//! layered BSDF (coated diffuse) is checked in `energy.rs` instead.

mod common;

use cherenkov_core::math::Vec3;
use cherenkov_core::spectrum::SampledSpectrum;
use cherenkov_shading::bsdf::Bxdf;
use cherenkov_shading::bxdf::conductor::{ConductorBxdf, ConductorFresnel};
use cherenkov_shading::bxdf::dielectric::DielectricBxdf;
use cherenkov_shading::bxdf::diffuse::{DiffuseBxdf, DiffuseTransmissionBxdf};
use cherenkov_shading::bxdf::lobes::{Lobe, LobeFresnel, Lobes};
use cherenkov_shading::bxdf::microfacet::TrowbridgeReitz;
use common::{chi2_test, local_bsdf};

const N: usize = 200_000;

fn directions() -> [Vec3; 3] {
    [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.5, 0.2, 0.7).normalize(),
        Vec3::new(-0.8, 0.3, 0.25).normalize(),
    ]
}

fn check(name: &str, bxdf: Bxdf, both_sides: bool) {
    let b = local_bsdf(bxdf);
    for (k, wo) in directions().into_iter().enumerate() {
        chi2_test(&format!("{name} wo {k}"), &b, wo, N, k as u64 + 1);
        if both_sides {
            chi2_test(&format!("{name} wo {k} below"), &b, -wo, N, k as u64 + 11);
        }
    }
}

fn grey(v: f32) -> SampledSpectrum {
    SampledSpectrum::splat(v)
}

#[test]
fn diffuse_sampling_matches_pdf() {
    check("diffuse", Bxdf::Diffuse(DiffuseBxdf { r: grey(0.8) }), true);
    check(
        "diffuse transmission",
        Bxdf::DiffuseTransmission(DiffuseTransmissionBxdf {
            r: grey(0.3),
            t: grey(0.6),
        }),
        true,
    );
}

#[test]
fn rough_conductor_sampling_matches_pdf() {
    for (ax, ay) in [(0.3, 0.3), (0.15, 0.5), (0.8, 0.8)] {
        let c = ConductorBxdf {
            distrib: TrowbridgeReitz::new(ax, ay),
            fresnel: ConductorFresnel::Complex {
                eta: grey(0.2),
                k: grey(3.9),
            },
        };
        check(&format!("conductor {ax} {ay}"), Bxdf::Conductor(c), true);
    }
}

#[test]
fn rough_dielectric_sampling_matches_pdf() {
    for (eta, a) in [(1.5, 0.3), (1.33, 0.6), (1.0 / 1.5, 0.4)] {
        let d = DielectricBxdf {
            eta,
            distrib: TrowbridgeReitz::new(a, a),
        };
        check(
            &format!("dielectric eta {eta} alpha {a}"),
            Bxdf::Dielectric(d),
            true,
        );
    }
}

#[test]
fn pbrt_v3_lobes_sampling_matches_pdf() {
    let distrib = TrowbridgeReitz::new(0.3, 0.3);
    let mut plastic = Lobes::default();
    plastic.push(Lobe::Lambert(grey(0.5)));
    plastic.push(Lobe::MicrofacetReflection {
        r: grey(0.4),
        distrib,
        fresnel: LobeFresnel::Dielectric {
            eta_i: 1.5,
            eta_t: 1.0,
        },
    });
    check("plastic", Bxdf::Lobes(plastic), true);

    let mut substrate = Lobes::default();
    substrate.push(Lobe::FresnelBlend {
        rd: grey(0.6),
        rs: grey(0.04),
        distrib: TrowbridgeReitz::new(0.2, 0.4),
    });
    check("substrate", Bxdf::Lobes(substrate), true);

    let mut translucent = Lobes::default();
    translucent.push(Lobe::Lambert(grey(0.3)));
    translucent.push(Lobe::LambertTransmission(grey(0.3)));
    translucent.push(Lobe::MicrofacetReflection {
        r: grey(0.2),
        distrib,
        fresnel: LobeFresnel::Dielectric {
            eta_i: 1.0,
            eta_t: 1.5,
        },
    });
    translucent.push(Lobe::MicrofacetTransmission {
        t: grey(0.2),
        distrib,
        eta: 1.5,
    });
    check("translucent", Bxdf::Lobes(translucent), true);

    let mut uber = Lobes::default();
    uber.push(Lobe::Lambert(grey(0.4)));
    uber.push(Lobe::MicrofacetReflection {
        r: grey(0.2),
        distrib,
        fresnel: LobeFresnel::Dielectric {
            eta_i: 1.0,
            eta_t: 1.5,
        },
    });
    uber.push(Lobe::SpecularReflection {
        r: grey(0.2),
        fresnel: LobeFresnel::Dielectric {
            eta_i: 1.0,
            eta_t: 1.5,
        },
    });
    check("uber", Bxdf::Lobes(uber), false);
}
