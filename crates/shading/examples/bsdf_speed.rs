//! Prints the cost of building a BSDF from a material and sampling it, per kind, in ns per call.
//!
//! `cargo run --release -p cherenkov-shading --example bsdf_speed`

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::rng::Pcg32;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_core::SurfaceHit;
use cherenkov_scene::*;
use cherenkov_shading::{Materials, TransportMode};
use std::time::Instant;

fn scene(materials: Vec<MaterialKind>) -> Scene {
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
            x_resolution: 1,
            y_resolution: 1,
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
            .map(|kind| MaterialDesc {
                name: String::new(),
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

fn main() {
    let rgb = |r, g, b| SpectrumTex::Value(SpectrumDesc::Rgb([r, g, b]));
    let rough = |a| Roughness {
        u: FloatTex::Value(a),
        v: FloatTex::Value(a),
        remap: false,
    };
    let kinds = vec![
        (
            "diffuse",
            MaterialKind::Diffuse {
                reflectance: rgb(0.63, 0.065, 0.05),
            },
        ),
        (
            "dielectric",
            MaterialKind::Dielectric {
                eta: SpectrumDesc::Constant(1.5),
                roughness: rough(0.0),
            },
        ),
        (
            "rough conductor",
            MaterialKind::Conductor {
                eta: SpectrumTex::Value(SpectrumDesc::Named("metal-Cu-eta".into())),
                k: SpectrumTex::Value(SpectrumDesc::Named("metal-Cu-k".into())),
                reflectance: None,
                roughness: rough(0.2),
            },
        ),
        (
            "coated diffuse",
            MaterialKind::CoatedDiffuse {
                reflectance: rgb(0.5, 0.3, 0.2),
                roughness: rough(0.1),
                thickness: FloatTex::Value(0.01),
                eta: SpectrumDesc::Constant(1.5),
            },
        ),
        (
            "substrate",
            MaterialKind::Substrate {
                kd: rgb(0.5, 0.3, 0.2),
                ks: rgb(0.04, 0.04, 0.04),
                roughness: rough(0.1),
            },
        ),
    ];
    let names: Vec<&str> = kinds.iter().map(|k| k.0).collect();
    let m =
        Materials::from_scene(&scene(kinds.into_iter().map(|k| k.1).collect())).expect("materials");
    let hit = SurfaceHit {
        t: 1.0,
        p: Vec3::ZERO,
        ng: Vec3::Z,
        ns: Vec3::Z,
        uv: Vec2::ZERO,
        dpdu: Vec3::X,
        prim: 0,
        material: 0,
        light: u32::MAX,
    };
    let n = 200_000;
    for (id, name) in names.iter().enumerate() {
        let mut rng = Pcg32::new(1, id as u64);
        let mut acc = 0.0f32;
        let t = Instant::now();
        for _ in 0..n {
            let mut w = SampledWavelengths::sample_visible(rng.next_f32());
            let b = m.bsdf(id as u32, &hit, &mut w, rng.next_f32());
            let wo = Vec3::new(0.3, 0.1, 0.9).normalize();
            if let Some(s) = b.sample_f(
                wo,
                rng.next_f32(),
                Vec2::new(rng.next_f32(), rng.next_f32()),
                TransportMode::Radiance,
            ) {
                acc += s.f[0] / s.pdf;
                acc += b.f(
                    wo,
                    Vec3::new(-0.2, 0.3, 0.93).normalize(),
                    TransportMode::Radiance,
                )[0];
            }
        }
        let ns = t.elapsed().as_secs_f64() * 1e9 / n as f64;
        println!("{name:16} {ns:8.0} ns per bsdf + sample_f + f   (checksum {acc:.3})");
    }
    println!(
        "size of Bsdf: {} bytes",
        std::mem::size_of::<cherenkov_shading::Bsdf>()
    );
}
