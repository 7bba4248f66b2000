//! The shipped Cherenkov scenes parse and build, every one of them with Cherenkov lights that emit and a
//! stated transport (the straight ones warn where their tracks outrun the CSDA range), and the built-in
//! example of `cherenkov render` is scenes/cornell-beam.pbrt.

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
        // Every shipped scene says which transport it uses.
        assert!(text.contains("\"string transport\" \"straight\""), "{name}");
        assert!(text.contains("# Transport: \"straight\""), "{name}");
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
            // Particles reach all four targets; the air one stays dark.
            let media: Vec<&str> = reports[0].media.iter().map(|m| m.0.as_str()).collect();
            for m in ["air", "water", "pmma", "glass-BK7"] {
                assert!(media.contains(&m), "{media:?}");
            }
        }
    }
}

#[test]
fn the_built_in_example_is_cornell_beam() {
    let example = std::fs::read_to_string(root().join("crates/cli/scenes/example.pbrt")).unwrap();
    let beam = std::fs::read_to_string(root().join("scenes/cornell-beam.pbrt")).unwrap();
    let world = |s: &str| s[s.find("WorldBegin").unwrap()..].to_string();
    assert_eq!(world(&example), world(&beam));
    assert!(!example.contains("Include"));
}
