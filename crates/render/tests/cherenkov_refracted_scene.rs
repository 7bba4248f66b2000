//! The path tracer reaches a Cherenkov track through a flat water surface (docs/cherenkov-light.md,
//! "Through one planar interface"): a track in a water block, a diffuse screen in the air above its
//! top face, seen by a camera in the water. All light on the screen crossed the surface once (a
//! percent or less returns from the block's far faces), so the path tracer, connecting through the
//! face, and SPPM's photons see the same ring. Without the refracted connection the straight shadow
//! ray to the cone is blocked by the surface and the path tracer's screen stays black.
//!
//! Absolute check: the track is normal to the surface, so every photon meets it at the cone angle
//! theta and crosses with the same Fresnel transmittance T(theta); the screen catches the whole ring,
//! so the sum of its luminance over the screen is (R / pi) T Phi_Y / A_pixel, with Phi_Y the
//! luminance-weighted Frank-Tamm power of the track (closed form below). The camera, in the water,
//! sees that radiance through the surface at normal incidence: times n^2 (radiance over n^2 is what
//! refraction keeps) and the normal transmittance T(0). So light and camera are on both sides of the
//! interface, and each side's factor is checked in absolute terms.
//!
//! Noise: the ring is about one pixel wide, so the path tracer's sum fluctuates with how many of its
//! samples land in the ring (2.3 % at 16 spp, measured over six seeds; 0.25 % at 256); SPPM's with
//! its iterations' wavelengths (about 2 % at 64 iterations, over three seeds). An earlier version of
//! this test compared 16 spp with 16 iterations and read their -3.7 % difference as a bias: at 256
//! spp against 64 iterations the difference over three seeds is +1.0, -3.0 and -0.1 %.

mod common;
use cherenkov_film::Image;
use cherenkov_shading::bxdf::fresnel::fr_dielectric;
use cherenkov_shading::spectrum::{cie_xyz, linear_srgb_to_xyz};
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

/// The closed form of the image's luminance sum (module comment): 2 MeV electrons at 1e18 per
/// second over 0.1 m of index 1.33, Frank-Tamm's 2 pi alpha sin^2(theta) / lambda^2 photons per metre
/// and nm, each of energy hc / lambda, weighted by CIE y over its integral (the film's Y), times the
/// transmittance, the screen's R / pi and 1 / A_pixel; seen from the water: times n^2 T(0).
fn closed_form_luminance_sum() -> f64 {
    const ALPHA: f64 = 7.297_352_569_3e-3;
    const HC: f64 = 6.626_070_15e-34 * 299_792_458.0;
    let gamma: f64 = 1.0 + 2.0 / 0.510_998_95;
    let beta = (1.0 - 1.0 / (gamma * gamma)).sqrt();
    let n = 1.33;
    let cos = 1.0 / (beta * n);
    let sin2 = 1.0 - cos * cos;
    let transmittance = 1.0 - fr_dielectric(cos as f32, (1.0 / n) as f32) as f64;
    let (mut phi_y, mut y_integral) = (0.0, 0.0);
    for i in 0..4700 {
        let lambda = 360.0 + (i as f64 + 0.5) * 0.1;
        let l = lambda * 1e-9;
        let ybar = cie_xyz(lambda as f32)[1] as f64;
        let photons_per_s_nm =
            1e18 * 0.1 * 2.0 * std::f64::consts::PI * ALPHA * sin2 / (l * l) * 1e-9;
        phi_y += photons_per_s_nm * HC / l * ybar * 0.1;
        y_integral += ybar * 0.1;
    }
    let pixel_area = (2.4 / RES as f64).powi(2);
    let camera_side = n * n * (1.0 - fr_dielectric(1.0, n as f32) as f64);
    0.2 / std::f64::consts::PI * transmittance * (phi_y / y_integral) / pixel_area * camera_side
}

/// (power: the sum of luminance over the image, radius: the luminance-weighted mean screen radius).
fn power_and_radius(img: &Image) -> (f64, f64) {
    let (mut power, mut moment) = (0.0, 0.0);
    let s = 2.4 / RES as f64;
    for y in 0..img.height {
        for x in 0..img.width {
            let v =
                (linear_srgb_to_xyz(img.pixels[(y * img.width + x) as usize])[1] as f64).max(0.0);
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
    let (p_path, r_path) = power_and_radius(&path(&scene, 128, 3, 1));
    let (p_sppm, r_sppm) = power_and_radius(&sppm(&scene, &sppm_settings(64, 50_000, 0.03, 3, 1)));
    let want = closed_form_luminance_sum();
    let (dp, dr, da) = (
        p_path / p_sppm - 1.0,
        r_path / r_sppm - 1.0,
        p_path / want - 1.0,
    );
    println!(
        "path power {p_path:.5e} radius {r_path:.4}; sppm photons power {p_sppm:.5e} radius \
         {r_sppm:.4} ({:+.2} %, {:+.2} %); closed form {want:.5e} (path {:+.2} %)",
        100.0 * dp,
        100.0 * dr,
        100.0 * da
    );
    assert!(p_sppm > 0.0);
    // Absolute: the path tracer's noise at 128 spp is about 0.4 %, the photons returning from the
    // block's far faces (which it does not reach) below 0.5 %.
    assert!(da.abs() < 0.015, "path {p_path} vs closed form {want}");
    // SPPM's wavelength noise at 64 iterations is about 2 % (module comment).
    assert!(dp.abs() < 0.06, "power: path {p_path} sppm {p_sppm}");
    assert!(dr.abs() < 0.01, "radius: path {r_path} sppm {r_sppm}");
}
