//! The shipped Cherenkov scenes parse and build, every one of them with Cherenkov lights that emit and a
//! stated transport (the straight ones warn where their tracks outrun the CSDA range; the reactor's
//! electrons, drawn from a Compton spectrum, are walked and emit from a participating water); in
//! cornell-cylinders the particles reach all four targets and no photon comes from the air one (1.5 MeV
//! electrons are far below air's threshold); the built-in example of `cherenkov render` is
//! scenes/cornell-beam.pbrt.

use cherenkov_core::math::Vec2;
use cherenkov_core::rng::Pcg32;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_render::light::Light;
use cherenkov_render::scene::RenderScene;
use std::path::Path;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn shipped_scenes_build_with_emitting_cherenkov_lights() {
    // (scene, lights, media where straight tracks outrun the CSDA range: one warning each).
    for (name, lights, outrun) in [
        ("cornell-beam", 1, 1),
        ("cornell-cylinders", 1, 3),
        ("reactor", 58, 0),
        ("ring", 1, 1),
    ] {
        let path = root().join(format!("scenes/{name}.pbrt"));
        let text = std::fs::read_to_string(&path).unwrap();
        // Every shipped scene says which transport it uses (the reactor's electrons are walked, the
        // others' tracks are the paper's straight ones).
        let transport = if name == "reactor" {
            "randomwalk"
        } else {
            "straight"
        };
        assert!(
            text.contains(&format!("\"string transport\" \"{transport}\"")),
            "{name}"
        );
        assert!(
            text.contains(&format!("# Transport: \"{transport}\"")),
            "{name}"
        );
        let desc = cherenkov_scene::parse_file(&path).unwrap();
        let scene = RenderScene::build(&desc).unwrap();
        assert_eq!(scene.warnings.len(), outrun, "{name}: {:?}", scene.warnings);
        for w in &scene.warnings {
            assert!(w.contains("straight tracks keep beta"), "{name}: {w}");
        }
        let reports: Vec<_> = scene
            .lights
            .iter()
            .filter_map(|l| match l {
                Light::Cherenkov(c) => Some(c.report()),
                _ => None,
            })
            .collect();
        assert_eq!(reports.len(), lights, "{name}");
        for r in &reports {
            assert!(
                r.photons_per_s > 0.0 && r.superluminal_length_m > 0.0,
                "{name}: {r:?}"
            );
        }
        if name == "cornell-cylinders" {
            // Particles reach all four targets.
            for m in ["air", "water", "pmma", "glass-BK7"] {
                let length: f64 = reports[0]
                    .media
                    .iter()
                    .filter(|r| r.0 == m)
                    .map(|r| r.1)
                    .sum();
                assert!(length > 1.0, "{m}: {:?}", reports[0].media);
            }
        }
    }
}

/// The bounding box of the first `point3 P` after the line `AttributeBegin # {name}` of `text`.
fn target_bounds(text: &str, name: &str) -> ([f32; 3], [f32; 3]) {
    let start = text
        .find(&format!("AttributeBegin # {name}\n"))
        .unwrap_or_else(|| panic!("no {name} target"));
    let rest = &text[start..];
    let p = rest.find("\"point3 P\" [").expect("a mesh") + "\"point3 P\" [".len();
    let end = p + rest[p..].find(']').expect("closed list");
    let v: Vec<f32> = rest[p..end]
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for q in v.chunks(3) {
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    (lo, hi)
}

#[test]
fn no_photon_of_cornell_cylinders_comes_from_the_air_target() {
    let path = root().join("scenes/cornell-cylinders.pbrt");
    let text = std::fs::read_to_string(&path).unwrap();
    let desc = cherenkov_scene::parse_file(&path).unwrap();
    let scene = RenderScene::build(&desc).unwrap();
    let targets = ["air", "water", "pmma", "glass-BK7"];
    let bounds: Vec<_> = targets.iter().map(|t| target_bounds(&text, t)).collect();
    let inside =
        |b: &([f32; 3], [f32; 3]), p: [f32; 3]| (0..3).all(|k| p[k] >= b.0[k] && p[k] <= b.1[k]);
    let Light::Cherenkov(light) = &scene.lights[0] else {
        panic!("the scene's first light is the Cherenkov light");
    };
    let mut counts = [0usize; 4];
    let mut rng = Pcg32::new(11, 3);
    for k in 0..20_000 {
        let w = SampledWavelengths::sample_visible((k as f32 + 0.5) / 20_000.0);
        let u1 = Vec2::new(rng.next_f32(), rng.next_f32());
        let u2 = Vec2::new(rng.next_f32(), rng.next_f32());
        let le = light.sample_le(u1, u2, &w).expect("the light emits");
        let o = [le.ray.o.x, le.ray.o.y, le.ray.o.z];
        let t = bounds
            .iter()
            .position(|b| inside(b, o))
            .unwrap_or_else(|| panic!("photon from {o:?}, outside every target"));
        counts[t] += 1;
    }
    println!("photons from air, water, pmma, glass-BK7: {counts:?}");
    assert_eq!(counts[0], 0, "the air target emits: {counts:?}");
    assert!(counts[1..].iter().all(|&c| c > 1000), "{counts:?}");
}

#[test]
fn the_built_in_example_is_cornell_beam() {
    let example = std::fs::read_to_string(root().join("crates/cli/scenes/example.pbrt")).unwrap();
    let beam = std::fs::read_to_string(root().join("scenes/cornell-beam.pbrt")).unwrap();
    let world = |s: &str| s[s.find("WorldBegin").unwrap()..].to_string();
    assert_eq!(world(&example), world(&beam));
    assert!(!example.contains("Include"));
}
