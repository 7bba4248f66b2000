//! Analytic scenes with exact answers: a white furnace and the inverse-square law, through both
//! integrators.

mod common;
use common::*;
use std::path::Path;

/// A diffuse sphere of albedo 1 under a uniform environment: it must vanish into the background.
const FURNACE: &str = r#"
LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 30 ]
Film "rgb" "integer xresolution" [ 32 ] "integer yresolution" [ 32 ]
PixelFilter "box"
WorldBegin
LightSource "infinite" "spectrum L" [ 300 1  900 1 ]
Material "diffuse" "spectrum reflectance" [ 300 1  900 1 ]
Shape "sphere" "float radius" [ 1 ]
"#;

#[test]
fn white_furnace_path_tracer_sphere_vanishes() {
    let scene = build(&scene_from_str(FURNACE, Path::new(".")));
    let img = path(&scene, 64, 50, 1);
    // Background (corner) and sphere (centre) have the same radiance.
    let bg = mean_lum(&img, 0, 0, 4, 4);
    let sphere = mean_lum(&img, 12, 12, 20, 20);
    assert!(bg > 0.0);
    assert!(
        (sphere / bg - 1.0).abs() < 0.01,
        "sphere {sphere} background {bg}"
    );
}

#[test]
fn white_furnace_sppm_sphere_vanishes() {
    let scene = build(&scene_from_str(FURNACE, Path::new(".")));
    let img = sppm(&scene, &sppm_settings(16, 100_000, 0.05, 50, 2));
    let bg = mean_lum(&img, 0, 0, 4, 4);
    let sphere = mean_lum(&img, 12, 12, 20, 20);
    assert!(
        (sphere / bg - 1.0).abs() < 0.03,
        "sphere {sphere} background {bg}"
    );
}

/// A point light of intensity I at height h over a white diffuse plane seen from above: radiance at the
/// foot of the light is (1/pi) I / h^2 (luminance, since the light is normalised to luminance I).
fn inverse_square_scene(h: f32) -> String {
    format!(
        r#"
LookAt 0 0 10  0 0 0  0 1 0
Camera "orthographic" "float screenwindow" [ -0.05 0.05 -0.05 0.05 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
PixelFilter "box" "float xradius" [ 0.5 ] "float yradius" [ 0.5 ]
WorldBegin
LightSource "point" "point3 from" [ 0 0 {h} ] "spectrum I" [ 300 1  900 1 ] "float scale" [ 7 ]
Material "diffuse" "spectrum reflectance" [ 300 1  900 1 ]
Shape "trianglemesh" "point3 P" [ -10 -10 0  10 -10 0  10 10 0  -10 10 0 ] "integer indices" [ 0 1 2 0 2 3 ]
"#
    )
}

#[test]
fn inverse_square_law_is_exact() {
    for &h in &[1.0f32, 2.0, 4.0] {
        let scene = build(&scene_from_str(&inverse_square_scene(h), Path::new(".")));
        let img = path(&scene, 8, 1, 3);
        let got = mean_lum(&img, 3, 3, 5, 5);
        // The 0.1x0.1 window: cos^3 falloff over +-0.05 changes the mean by < 0.2 % at h = 1.
        let expected = 7.0 / std::f64::consts::PI / (h as f64 * h as f64);
        assert!(
            (got / expected - 1.0).abs() < 4e-3,
            "h {h}: got {got}, expected {expected}"
        );
    }
}
