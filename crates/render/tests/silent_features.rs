//! What the renderer does not render yet is said, never silently dropped: Cherenkov light off the cone
//! under the path tracer gives a warning that names what is left out; participating media are rendered
//! by both integrators and give none.

mod common;
use common::*;
use std::path::Path;

const MEDIUM_SCENE: &str = r#"
Camera "perspective"
Film "rgb" "integer xresolution" [ 4 ] "integer yresolution" [ 4 ]
WorldBegin
MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [ 0.1 0.1 0.1 ]
LightSource "point" "point3 from" [ 0 0 2 ]
Material "diffuse"
Shape "sphere" "float radius" [ 1 ]
"#;

#[test]
fn participating_media_are_rendered_by_both_integrators_without_warnings() {
    let scene = build(&scene_from_str(MEDIUM_SCENE, Path::new(".")));
    assert!(
        !scene.warnings.iter().any(|w| w.contains("not rendered")),
        "{:?}",
        scene.warnings
    );
    assert!(scene.integrator_warnings("path").is_empty());
    let w = scene.integrator_warnings("sppm");
    assert!(w.is_empty(), "{w:?}");
}

const CHERENKOV_SCENE: &str = r#"
Camera "perspective"
Film "rgb" "integer xresolution" [ 4 ] "integer yresolution" [ 4 ]
WorldBegin
LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
    "point3 from" [ 0 0 0 ] "point3 to" [ 0 0 1 ] "float maxlength" [ 0.01 ]
Material "dielectric" "spectrum eta" "water"
Shape "sphere" "float radius" [ 1 ]
"#;

#[test]
fn the_path_tracer_says_which_cherenkov_lights_it_leaves_black() {
    // Light on the cone, from a track inside a water sphere, seen by an orthographic camera (no
    // light tracing): the path tracer connects to it (docs/cherenkov-light.md, "Connecting to the
    // cone") through at most one flat face, and says that what needs more specular bounces is
    // missing.
    let ortho = CHERENKOV_SCENE.replace("Camera \"perspective\"", "Camera \"orthographic\"");
    let scene = build(&scene_from_str(&ortho, Path::new(".")));
    assert!(!scene.cherenkov_light_traced());
    let w = scene.integrator_warnings("path");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("one flat face") && w[0].contains("sppm"),
        "{}",
        w[0]
    );
    assert!(scene.integrator_warnings("sppm").is_empty());
    // With a pinhole, the light tracer takes what follows specular bounces; what is seen through a
    // specular surface after two or more is still missing, and said.
    let scene = build(&scene_from_str(CHERENKOV_SCENE, Path::new(".")));
    assert!(scene.cherenkov_light_traced());
    let w = scene.integrator_warnings("path");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("light tracing") || w[0].contains("traces Cherenkov photons"),
        "{}",
        w[0]
    );
    assert!(w[0].contains("seen through a specular surface") && w[0].contains("sppm"));
    // The same track in vacuum reaches every surface straight: nothing to say.
    let bare = CHERENKOV_SCENE.replace("Shape \"sphere\" \"float radius\" [ 1 ]", "");
    let scene = build(&scene_from_str(&bare, Path::new(".")));
    assert!(scene.integrator_warnings("path").is_empty());
    // The paper's isotropic light below threshold is off the cone: the orthographic path tracer
    // leaves it black; with a pinhole it is light-traced, except where seen through glass.
    let paper = |text: &str| {
        text.replace(
            "\"float energy\" [ 2 ]",
            "\"float energy\" [ 0.2 ] \"string sampling\" \"paper\"",
        )
    };
    for (text, traced) in [(ortho.as_str(), false), (CHERENKOV_SCENE, true)] {
        let scene = build(&scene_from_str(&paper(text), Path::new(".")));
        let w = scene.integrator_warnings("path");
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("Cherenkov") && w[0].contains("isotropic") && w[0].contains("sppm"),
            "{}",
            w[0]
        );
        assert_eq!(w[0].contains("stay black"), !traced, "{}", w[0]);
        assert!(scene.integrator_warnings("sppm").is_empty());
    }
    // A scene without Cherenkov lights has nothing to say to the path tracer.
    let plain = build(&scene_from_str(MEDIUM_SCENE, Path::new(".")));
    assert!(plain.integrator_warnings("path").is_empty());
}

#[test]
fn cherenkov_light_in_a_scene_with_media_says_what_it_cannot_do_yet() {
    use cherenkov_render::integrator::sppm::CherenkovEstimator;
    use cherenkov_render::settings::{IntegratorSettings, Overrides, RenderSettings};
    // The water sphere is also a fog: the scene has media.
    let text = CHERENKOV_SCENE.replace(
        "Material \"dielectric\"",
        "MakeNamedMedium \"fog\" \"string type\" \"homogeneous\" \"rgb sigma_a\" [ 0.1 0.1 0.1 ]\n\
         MediumInterface \"fog\" \"\"\nMaterial \"dielectric\"",
    );
    let desc = scene_from_str(&text, Path::new("."));
    let scene = build(&desc);
    assert!(scene.has_media());
    // The path tracer connects to the cones in media (docs/media.md) and light-traces the rest:
    // what it says is what it says without the fog.
    let w = scene.integrator_warnings("path");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("seen through a specular surface")
            && !w[0].contains("media")
            && w[0].contains("sppm"),
        "{}",
        w[0]
    );
    // SPPM's connection is not there in media yet: photons render the light, and it says so.
    let o = Overrides {
        integrator: Some("sppm".into()),
        cherenkov: Some(CherenkovEstimator::Both),
        ..Default::default()
    };
    let s = RenderSettings::from_scene(&desc, &o).unwrap();
    let IntegratorSettings::Sppm(sppm) = &s.integrator else {
        panic!("{:?}", s.integrator)
    };
    assert_eq!(sppm.cherenkov, CherenkovEstimator::Photons);
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("both") && w.contains("photons")),
        "{:?}",
        s.warnings
    );
}
