//! Materials built from a scene description: dispersion, mixes, interfaces, clamping with warnings, and
//! colour round trips of upsampled albedos.

mod common;

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_scene::{FloatTex, MaterialKind, Roughness, SpectrumDesc, SpectrumTex};
use cherenkov_shading::spectrum::rgb2spec::reflectance_to_rgb;
use cherenkov_shading::texture::rgb_to_sampled;
use cherenkov_shading::{Materials, Spectrum, SpectrumUsage, TransportMode};
use common::{hit_facing_z, scene_with};

fn smooth() -> Roughness {
    Roughness {
        u: FloatTex::Value(0.0),
        v: FloatTex::Value(0.0),
        remap: false,
    }
}

fn dielectric(eta: SpectrumDesc) -> MaterialKind {
    MaterialKind::Dielectric {
        eta,
        roughness: smooth(),
    }
}

#[test]
fn dispersive_dielectric_refracts_by_snell_at_the_hero_wavelength() {
    let m = Materials::from_scene(&scene_with(vec![dielectric(SpectrumDesc::Named(
        "glass-F11".into(),
    ))]))
    .unwrap();
    let glass = Spectrum::named("glass-F11").unwrap();
    let wo = Vec3::new(0.6, 0.0, 0.8);
    let mut angles = Vec::new();
    for u in [0.05f32, 0.5, 0.95] {
        let mut w = SampledWavelengths::sample_uniform(u, 360.0, 830.0);
        let bsdf = m.bsdf(0, &hit_facing_z(), &mut w, 0.3);
        assert!(w.secondary_terminated(), "dispersion keeps one wavelength");
        let s = bsdf
            .sample_f(wo, 0.999, Vec2::new(0.5, 0.5), TransportMode::Radiance)
            .unwrap();
        assert!(s.flags.is_transmissive());
        let n = glass.eval(w.lambda[0]);
        let sin_t = (s.wi.x * s.wi.x + s.wi.y * s.wi.y).sqrt();
        assert!(
            (0.6 / n - sin_t).abs() < 1e-5,
            "Snell at {} nm: n {n}, sin_t {sin_t}",
            w.lambda[0]
        );
        assert!((s.eta - n).abs() < 1e-6);
        angles.push(sin_t);
    }
    // Blue bends more than red.
    assert!(angles[0] < angles[1] && angles[1] < angles[2], "{angles:?}");
}

#[test]
fn constant_eta_keeps_all_wavelengths() {
    let m = Materials::from_scene(&scene_with(vec![
        dielectric(SpectrumDesc::Constant(1.5)),
        dielectric(SpectrumDesc::Named("water".into())),
    ]))
    .unwrap();
    let mut w = SampledWavelengths::sample_visible(0.4);
    m.bsdf(0, &hit_facing_z(), &mut w, 0.5);
    assert!(!w.secondary_terminated());
    m.bsdf(1, &hit_facing_z(), &mut w, 0.5);
    assert!(w.secondary_terminated());
}

#[test]
fn mix_interface_and_clamping() {
    let red = SpectrumTex::Value(SpectrumDesc::Rgb([0.8, 0.1, 0.1]));
    let blue = SpectrumTex::Value(SpectrumDesc::Rgb([0.1, 0.1, 0.8]));
    let scene = scene_with(vec![
        MaterialKind::Diffuse { reflectance: red },
        MaterialKind::Diffuse { reflectance: blue },
        MaterialKind::Mix {
            materials: [0, 1],
            amount: FloatTex::Value(0.25),
        },
        MaterialKind::Interface,
        MaterialKind::Diffuse {
            reflectance: SpectrumTex::Value(SpectrumDesc::Rgb([1.5, 0.5, -0.2])),
        },
        MaterialKind::Mix {
            materials: [0, 17],
            amount: FloatTex::Value(0.5),
        },
    ]);
    let m = Materials::from_scene(&scene).unwrap();
    assert!(m.is_interface(3) && !m.is_interface(0) && m.is_interface(99) && m.is_interface(5));
    assert!(
        m.warnings().iter().any(|w| w.contains("clamped")),
        "{:?}",
        m.warnings()
    );
    let wo = Vec3::new(0.0, 0.0, 1.0);
    let wi = Vec3::new(0.0, 0.6, 0.8);
    // Count how often the mix picks the blue one: u < 0.25.
    let mut blue_picks = 0;
    for k in 0..100 {
        let mut w = SampledWavelengths::sample_uniform(0.1, 360.0, 830.0); // lambda[0] = 407 nm (blue)
        let f = m
            .bsdf(2, &hit_facing_z(), &mut w, (k as f32 + 0.5) / 100.0)
            .f(wo, wi, TransportMode::Radiance);
        if f[0] > 0.1 {
            blue_picks += 1;
        }
    }
    assert_eq!(blue_picks, 25);
    let mut w = SampledWavelengths::sample_visible(0.3);
    let f = m
        .bsdf(4, &hit_facing_z(), &mut w, 0.5)
        .f(wo, wi, TransportMode::Radiance);
    assert!(f
        .0
        .iter()
        .all(|v| v.is_finite() && *v >= 0.0 && *v <= 1.0 / std::f32::consts::PI + 1e-6));
    let none = m.bsdf(3, &hit_facing_z(), &mut w, 0.5);
    assert!(!none.flags().is_non_zero());
}

#[test]
fn every_material_kind_builds_finite_bsdfs() {
    let g = |v: f32| SpectrumTex::Value(SpectrumDesc::Rgb([v, v * 0.8, v * 0.6]));
    let r = Roughness {
        u: FloatTex::Value(0.1),
        v: FloatTex::Value(0.2),
        remap: true,
    };
    let kinds = vec![
        MaterialKind::Conductor {
            eta: SpectrumTex::Value(SpectrumDesc::Named("metal-Au-eta".into())),
            k: SpectrumTex::Value(SpectrumDesc::Named("metal-Au-k".into())),
            reflectance: None,
            roughness: r.clone(),
        },
        MaterialKind::Conductor {
            eta: g(1.0),
            k: g(1.0),
            reflectance: Some(g(0.9)),
            roughness: smooth(),
        },
        MaterialKind::Mirror {
            reflectance: g(0.9),
        },
        MaterialKind::ThinDielectric {
            eta: SpectrumDesc::Constant(1.5),
        },
        MaterialKind::CoatedDiffuse {
            reflectance: g(0.5),
            roughness: r.clone(),
            thickness: FloatTex::Value(0.01),
            eta: SpectrumDesc::Constant(1.5),
        },
        MaterialKind::Plastic {
            kd: g(0.5),
            ks: g(0.3),
            roughness: FloatTex::Value(0.1),
            remap: true,
        },
        MaterialKind::Substrate {
            kd: g(0.5),
            ks: g(0.04),
            roughness: r.clone(),
        },
        MaterialKind::Uber {
            kd: g(0.5),
            ks: g(0.2),
            kr: g(0.1),
            kt: g(0.0),
            roughness: r.clone(),
            eta: SpectrumDesc::Constant(1.5),
            opacity: g(1.0),
        },
        MaterialKind::Translucent {
            kd: g(0.5),
            ks: g(0.2),
            reflect: g(0.5),
            transmit: g(0.5),
            roughness: FloatTex::Value(0.1),
            remap: true,
        },
        MaterialKind::DiffuseTransmission {
            reflectance: g(0.4),
            transmittance: g(0.4),
            scale: 1.0,
        },
        MaterialKind::Dielectric {
            eta: SpectrumDesc::Constant(1.5),
            roughness: r,
        },
    ];
    let n = kinds.len() as u32;
    let m = Materials::from_scene(&scene_with(kinds)).unwrap();
    let mut rng = cherenkov_core::rng::Pcg32::new(8, 8);
    for id in 0..n {
        for _ in 0..200 {
            let mut w = SampledWavelengths::sample_visible(rng.next_f32());
            let b = m.bsdf(id, &hit_facing_z(), &mut w, rng.next_f32());
            assert!(b.flags().is_non_zero(), "material {id}");
            let wo = cherenkov_core::sampling::sample_uniform_sphere(Vec2::new(
                rng.next_f32(),
                rng.next_f32(),
            ));
            if let Some(s) = b.sample_f(
                wo,
                rng.next_f32(),
                Vec2::new(rng.next_f32(), rng.next_f32()),
                TransportMode::Radiance,
            ) {
                assert!(
                    !s.f.has_non_finite() && s.pdf > 0.0 && s.pdf.is_finite(),
                    "material {id}: {s:?}"
                );
                let f = b.f(wo, s.wi, TransportMode::Radiance);
                assert!(!f.has_non_finite());
            }
        }
    }
}

#[test]
fn upsampled_albedos_reproduce_their_rgb() {
    // Exact fits (scene constants) within 1e-3; the coarse texture table within 2e-2 (mean ~2e-3).
    let mut rng = cherenkov_core::rng::Pcg32::new(12, 1);
    let mut worst_table = 0.0f32;
    for _ in 0..60 {
        let rgb = [rng.next_f32(), rng.next_f32(), rng.next_f32()].map(|v| 0.02 + 0.96 * v);
        let s = Spectrum::rgb(rgb, SpectrumUsage::Albedo);
        let back = reflectance_to_rgb(|l| s.eval(l));
        for k in 0..3 {
            assert!((back[k] - rgb[k]).abs() < 1e-3, "{rgb:?} -> {back:?}");
        }
        let table = reflectance_to_rgb(|l| {
            let w = SampledWavelengths {
                lambda: [l; 4],
                pdf: [1.0; 4],
            };
            rgb_to_sampled(rgb, &w, SpectrumUsage::Albedo)[0]
        });
        for k in 0..3 {
            worst_table = worst_table.max((table[k] - rgb[k]).abs());
        }
    }
    assert!(worst_table < 2e-2, "table round trip error {worst_table}");
}
