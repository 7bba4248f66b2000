//! Alpha cut-outs: a checkerboard alpha texture on a card in front of a bright background lets exactly
//! the background through where alpha is 0, and a constant alpha of 0.5 lets half of it through.

mod common;
use common::*;
use std::path::Path;

fn scene(alpha: &str) -> String {
    format!(
        r#"
LookAt 0 0 5  0 0 0  0 1 0
Camera "orthographic" "float screenwindow" [ -1 1 -1 1 ]
Film "rgb" "integer xresolution" [ 32 ] "integer yresolution" [ 32 ]
PixelFilter "box" "float xradius" [ 0.5 ] "float yradius" [ 0.5 ]
WorldBegin
Texture "checks" "float" "checkerboard" "float uscale" [ 2 ] "float vscale" [ 2 ] "float tex1" [ 1 ] "float tex2" [ 0 ]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 1 1 1 ]
  Shape "trianglemesh" "point3 P" [ -3 -3 -1  3 -3 -1  3 3 -1  -3 3 -1 ] "integer indices" [ 0 1 2  0 2 3 ]
AttributeEnd
Material "diffuse" "rgb reflectance" [ 0 0 0 ]
Shape "trianglemesh" "point3 P" [ -1 -1 0  1 -1 0  1 1 0  -1 1 0 ] "integer indices" [ 0 1 2  0 2 3 ]
    "point2 uv" [ 0 0  1 0  1 1  0 1 ] {alpha}
"#
    )
}

#[test]
fn checkerboard_alpha_cuts_out_half_the_card() {
    let built = build(&scene_from_from(r#""texture alpha" "checks""#));
    let img = path(&built, 4, 1, 1);
    // Quadrants: the checkerboard with 2x2 squares over the card's uv; the card fills the image.
    let q = |x0, y0| mean_lum(&img, x0, y0, x0 + 16, y0 + 16);
    let quads = [q(0, 0), q(16, 0), q(0, 16), q(16, 16)];
    let lit = quads.iter().filter(|&&v| v > 0.9).count();
    let dark = quads.iter().filter(|&&v| v < 0.01).count();
    assert_eq!((lit, dark), (2, 2), "quadrant luminances {quads:?}");
    // Diagonal quadrants agree (a checkerboard).
    assert!(
        (quads[0] - quads[3]).abs() < 1e-3 && (quads[1] - quads[2]).abs() < 1e-3,
        "{quads:?}"
    );
}

#[test]
fn constant_half_alpha_lets_half_the_light_through() {
    let built = build(&scene_from_from(r#""float alpha" [ 0.5 ]"#));
    let img = path(&built, 64, 1, 2);
    let m = mean_lum(&img, 0, 0, 32, 32);
    assert!((m - 0.5).abs() < 0.03, "mean {m}");
}

fn scene_from_from(alpha: &str) -> cherenkov_scene::Scene {
    scene_from_str(&scene(alpha), Path::new("."))
}
