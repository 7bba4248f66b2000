//! What the renderer does not render yet is said, never silently dropped: Cherenkov lights under the
//! path tracer give a warning that names what is left out; participating media are rendered by both
//! integrators and give none.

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
fn the_path_tracer_says_it_leaves_cherenkov_lights_black() {
    let scene = build(&scene_from_str(CHERENKOV_SCENE, Path::new(".")));
    let w = scene.integrator_warnings("path");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("Cherenkov") && w[0].contains("sppm"),
        "{}",
        w[0]
    );
    assert!(scene.integrator_warnings("sppm").is_empty());
    // A scene without Cherenkov lights has nothing to say to the path tracer.
    let plain = build(&scene_from_str(MEDIUM_SCENE, Path::new(".")));
    assert!(plain.integrator_warnings("path").is_empty());
}
