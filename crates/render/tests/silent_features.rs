//! What the renderer does not render yet is said, never silently dropped: participating media and
//! Cherenkov light off the cone under the path tracer give warnings that name what is left out.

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
fn participating_media_are_reported_with_their_statement() {
    let scene = build(&scene_from_str(MEDIUM_SCENE, Path::new(".")));
    let w: Vec<&String> = scene
        .warnings
        .iter()
        .filter(|w| w.contains("MakeNamedMedium"))
        .collect();
    assert_eq!(w.len(), 1, "one warning per medium: {:?}", scene.warnings);
    assert!(
        w[0].starts_with("<test>:5:1") && w[0].contains("\"fog\"") && w[0].contains("not rendered"),
        "{}",
        w[0]
    );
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
    // Light on the cone only: the path tracer connects to it (docs/cherenkov-light.md,
    // "Connecting to the cone") and has nothing to say.
    let scene = build(&scene_from_str(CHERENKOV_SCENE, Path::new(".")));
    assert!(scene.integrator_warnings("path").is_empty());
    assert!(scene.integrator_warnings("sppm").is_empty());
    // The paper's isotropic light below threshold is off the cone: the path tracer leaves it black.
    let paper = CHERENKOV_SCENE.replace(
        "\"float energy\" [ 2 ]",
        "\"float energy\" [ 0.2 ] \"string sampling\" \"paper\"",
    );
    let scene = build(&scene_from_str(&paper, Path::new(".")));
    let w = scene.integrator_warnings("path");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("Cherenkov") && w[0].contains("isotropic") && w[0].contains("sppm"),
        "{}",
        w[0]
    );
    assert!(scene.integrator_warnings("sppm").is_empty());
    // A scene without Cherenkov lights has nothing to say.
    let plain = build(&scene_from_str(MEDIUM_SCENE, Path::new(".")));
    assert!(plain.integrator_warnings("path").is_empty());
}
