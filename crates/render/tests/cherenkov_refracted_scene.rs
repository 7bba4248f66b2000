//! The path tracer reaches a Cherenkov track through a flat water surface (docs/cherenkov-light.md,
//! "Through one planar interface"): a track in a water block, a diffuse screen in the air above its
//! top face, seen by a camera in the water. All light on the screen crossed the surface once (a
//! percent or less returns from the block's far faces), so the path tracer, connecting through the
//! face, and SPPM's photons see the same ring. Without the refracted connection the straight shadow
//! ray to the cone is blocked by the surface and the path tracer's screen stays black.

mod common;
use cherenkov_film::Image;
use common::*;

const RES: u32 = 32;

const SCENE: &str = r#"
Film "rgb" "integer xresolution" [ 32 ] "integer yresolution" [ 32 ]
LookAt 0 0 -0.5  0 0 1  0 1 0
Camera "orthographic" "float screenwindow" [ -1.2 1.2 -1.2 1.2 ]
WorldBegin
LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
    "point3 from" [ 0 0 0 ] "point3 to" [ 0 0 0.5 ] "float maxlength" [ 0.1 ]
    "integer particles" [ 16 ] "float rate" [ 1e18 ] "string transport" "straight"
AttributeBegin
    Material "diffuse" "rgb reflectance" [ 0.2 0.2 0.2 ]
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point3 P" [ -1.5 -1.5 0.8 -1.5 1.5 0.8 1.5 1.5 0.8 1.5 -1.5 0.8 ]
    "normal N" [ 0 0 -1 0 0 -1 0 0 -1 0 0 -1 ]
AttributeEnd
AttributeBegin
    Material "dielectric" "float eta" [ 1.33 ]
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 5 6 4 6 7 8 9 10 8 10 11 12 13 14 12 14 15 16 17 18 16 18 19 20 21 22 20 22 23 ]
    "point3 P" [ 2 -2 -1 2 2 -1 2 2 0.6 2 -2 0.6 -2 -2 -1 -2 -2 0.6 -2 2 0.6 -2 2 -1 -2 2 -1 -2 2 0.6 2 2 0.6 2 2 -1 -2 -2 -1 2 -2 -1 2 -2 0.6 -2 -2 0.6 -2 -2 0.6 2 -2 0.6 2 2 0.6 -2 2 0.6 -2 -2 -1 -2 2 -1 2 2 -1 2 -2 -1 ]
    "normal N" [ 1 0 0 1 0 0 1 0 0 1 0 0 -1 0 0 -1 0 0 -1 0 0 -1 0 0 0 1 0 0 1 0 0 1 0 0 1 0 0 -1 0 0 -1 0 0 -1 0 0 -1 0 0 0 1 0 0 1 0 0 1 0 0 1 0 0 -1 0 0 -1 0 0 -1 0 0 -1 ]
AttributeEnd
"#;

/// (power: the sum of luminance over the image, radius: the luminance-weighted mean screen radius).
fn power_and_radius(img: &Image) -> (f64, f64) {
    let (mut power, mut moment) = (0.0, 0.0);
    let s = 2.4 / RES as f64;
    for y in 0..img.height {
        for x in 0..img.width {
            let v = lum(img.pixels[(y * img.width + x) as usize]).max(0.0);
            let r = (-1.2 + s * (x as f64 + 0.5)).hypot(-1.2 + s * (y as f64 + 0.5));
            power += v;
            moment += v * r;
        }
    }
    (power, moment / power.max(1e-300))
}

#[test]
fn path_tracer_sees_the_ring_through_the_water_surface() {
    let scene = build(&scene_from_str(SCENE, &repo_root().join("scenes")));
    let (p_path, r_path) = power_and_radius(&path(&scene, 16, 3, 1));
    let (p_sppm, r_sppm) = power_and_radius(&sppm(&scene, &sppm_settings(16, 100_000, 0.03, 3, 1)));
    let (dp, dr) = (p_path / p_sppm - 1.0, r_path / r_sppm - 1.0);
    println!(
        "path power {p_path:.5e} radius {r_path:.4}; sppm photons power {p_sppm:.5e} radius {r_sppm:.4} ({:+.2} %, {:+.2} %)",
        100.0 * dp,
        100.0 * dr
    );
    assert!(p_sppm > 0.0);
    assert!(dp.abs() < 0.05, "power: path {p_path} sppm {p_sppm}");
    assert!(dr.abs() < 0.02, "radius: path {r_path} sppm {r_sppm}");
}
