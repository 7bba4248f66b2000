//! SPPM in participating media (docs/sppm.md, "Participating media"): the point x beam estimate of
//! single scattering against a closed form (and the volumetric path tracer), the fog Cornell box
//! against pbrt-v3's volpath reference, and determinism and mergeability with media.

mod common;
use cherenkov_film::{read_exr, Film, Image};
use cherenkov_render::integrator::sppm::render_sppm;
use common::*;
use std::path::Path;

const SIGMA_A: f64 = 0.1;
const SIGMA_S: f64 = 0.5;
const G: f64 = 0.3;
/// The fog ball's radius and the point light's offset from the camera ray.
const R: f64 = 1.5;
const LIGHT_X: f64 = 0.7;
const LIGHT_Z: f64 = -0.3;

/// A ball of grey fog (no surfaces that reflect) with a point light inside, seen along its diameter
/// by an orthographic camera with a tiny window: every pixel sees the ray x = y = 0.
fn fog_ball_scene() -> String {
    fog_ball_with(&format!(
        r#""homogeneous" "spectrum sigma_a" [ 300 {SIGMA_A} 900 {SIGMA_A} ]
    "spectrum sigma_s" [ 300 {SIGMA_S} 900 {SIGMA_S} ] "float g" [ {G} ]"#
    ))
}

/// The fog ball with the same fog as a density grid (constant density 1 in a 2x2x2 grid around the
/// ball): the same radiance through the grid code (delta tracking, ratio-tracked transmittance).
fn grid_fog_ball_scene() -> String {
    fog_ball_with(&format!(
        r#""uniformgrid" "spectrum sigma_a" [ 300 {SIGMA_A} 900 {SIGMA_A} ]
    "spectrum sigma_s" [ 300 {SIGMA_S} 900 {SIGMA_S} ] "float g" [ {G} ]
    "integer nx" [ 2 ] "integer ny" [ 2 ] "integer nz" [ 2 ] "point3 p0" [ -2 -2 -2 ] "point3 p1" [ 2 2 2 ]
    "float density" [ 1 1 1 1 1 1 1 1 ]"#
    ))
}

/// The fog ball scene with the medium `medium` ("type" and parameters).
fn fog_ball_with(medium: &str) -> String {
    format!(
        r#"
LookAt 0 0 10  0 0 0  0 1 0
Camera "orthographic" "float screenwindow" [ -0.01 0.01 -0.01 0.01 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
PixelFilter "box" "float xradius" [ 0.5 ] "float yradius" [ 0.5 ]
WorldBegin
MakeNamedMedium "fog" "string type" {medium}
AttributeBegin
  Translate {LIGHT_X} 0 {LIGHT_Z}
  LightSource "point" "spectrum I" [ 300 1  900 1 ] "float scale" [ 5 ]
AttributeEnd
AttributeBegin
  MediumInterface "fog" ""
  Material "interface"
  Shape "sphere" "float radius" [ {R} ]
AttributeEnd
"#
    )
}

/// Single-scattered radiance along the camera ray (z from R down to -R, direction -z) by Simpson's
/// rule: the integral of Tr(camera side) sigma_s p_HG(cos) I Tr(light) / dist^2. `g` is the
/// asymmetry used for the phase function (the test also evaluates the wrong sign).
fn single_scattering(g: f64) -> f64 {
    let st = SIGMA_A + SIGMA_S;
    let f = |z: f64| {
        let (dx, dz) = (LIGHT_X, LIGHT_Z - z);
        let d2 = dx * dx + dz * dz;
        let dist = d2.sqrt();
        // Light flies from the light to (0, 0, z), then scatters towards +z (the camera).
        let cos = -dz / dist;
        let hg =
            (1.0 - g * g) / (4.0 * std::f64::consts::PI * (1.0 + g * g - 2.0 * g * cos).powf(1.5));
        (-st * (R - z)).exp() * SIGMA_S * hg * 5.0 * (-st * dist).exp() / d2
    };
    let n = 20_000;
    let h = 2.0 * R / n as f64;
    let mut s = f(-R) + f(R);
    for i in 1..n {
        s += f(-R + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

fn mean(img: &Image) -> f64 {
    mean_lum(img, 0, 0, img.width, img.height)
}

#[test]
fn sppm_single_scattering_in_a_fog_ball_matches_the_closed_form() {
    let scene = build(&scene_from_str(&fog_ball_scene(), Path::new(".")));
    assert!(scene.integrator_warnings("sppm").is_empty());
    let expected = single_scattering(G);
    let flipped = single_scattering(-G);
    // The test tells the phase function's orientation apart.
    assert!(
        (flipped / expected - 1.0).abs() > 0.1,
        "{flipped} vs {expected}"
    );
    // max_depth 1: single scattering only. 12.8M photons and radius 0.06: over seeds the estimate
    // spreads by about 1 % (5 seeds: -1.7 % to +0.9 %); at 2.6M photons and radius 0.03 it spread by
    // 7 %, so a pass there was luck.
    let s = sppm(&scene, &sppm_settings(128, 100_000, 0.06, 1, 3));
    let got = mean(&s);
    let p = mean(&path(&scene, 256, 1, 5));
    eprintln!(
        "fog ball single scattering: closed form {expected:.5}, SPPM {got:.5}, volpath {p:.5}"
    );
    assert!(
        (got / expected - 1.0).abs() < 0.04,
        "SPPM {got} vs {expected}"
    );
    assert!(
        (p / expected - 1.0).abs() < 0.03,
        "volpath {p} vs {expected}"
    );
}

/// Mean image value of SPPM renders with seeds `seeds` (for estimates whose spread over seeds
/// exceeds what one render can be held to).
fn sppm_mean_over_seeds(
    scene: &cherenkov_render::scene::RenderScene,
    (iterations, photons, radius, max_depth): (u32, u64, f32, u32),
    seeds: std::ops::Range<u64>,
) -> f64 {
    let n = seeds.end - seeds.start;
    let total: f64 = seeds
        .map(|seed| {
            mean(&sppm(
                scene,
                &sppm_settings(iterations, photons, radius, max_depth, seed),
            ))
        })
        .sum();
    total / n as f64
}

#[test]
fn sppm_single_scattering_in_a_grid_fog_ball_matches_the_closed_form() {
    let scene = build(&scene_from_str(&grid_fog_ball_scene(), Path::new(".")));
    let expected = single_scattering(G);
    let got = sppm_mean_over_seeds(&scene, (128, 40_000, 0.03, 1), 3..6);
    eprintln!("grid fog ball single scattering: closed form {expected:.5}, SPPM {got:.5}");
    // Noisier than the homogeneous ball: each photon's transmittance to the camera is one
    // ratio-tracking estimate, 0 or 1 in a grid whose majorant is its density. Single renders
    // over seeds 3..9 gave -1.6 % to +7.8 % (Sobol samples) and +1.0 % to +10.4 % (independent
    // ones), so the test takes the mean of three.
    assert!(
        (got / expected - 1.0).abs() < 0.07,
        "SPPM {got} vs {expected}"
    );
}

#[test]
fn sppm_multiple_scattering_in_a_fog_ball_matches_the_path_tracer() {
    let scene = build(&scene_from_str(&fog_ball_scene(), Path::new(".")));
    let s = sppm_mean_over_seeds(&scene, (64, 40_000, 0.03, 20), 4..7);
    let p = mean(&path(&scene, 1024, 20, 6));
    eprintln!("fog ball, all orders: SPPM {s:.5}, volpath {p:.5}");
    assert!(
        s > 1.1 * single_scattering(G),
        "multiple scattering adds light"
    );
    // SPPM sits 4-5 % above the path tracer here at radius 0.03 and 64 iterations, with about 1 %
    // of noise per render (seeds 4..8 over this volpath render: 1.038-1.066 with Sobol samples,
    // 1.031-1.061 with independent ones), and volpath at 1024 spp carries about 2 %.
    assert!((s / p - 1.0).abs() < 0.08, "SPPM {s} vs volpath {p}");
}

fn cornell_fog(res: u32) -> cherenkov_render::scene::RenderScene {
    let dir = repo_root().join("crates/scene/tests/data/cornell-fog");
    let mut scene = cherenkov_scene::parse_file(&dir.join("cornell-fog-128-ref.pbrt"))
        .unwrap_or_else(|e| panic!("{e}"));
    scene.film.x_resolution = res;
    scene.film.y_resolution = res;
    build(&scene)
}

/// The fog Cornell box at 32x32 against pbrt-v3 volpath's 128x128 reference averaged over 4x4
/// pixels: mean relative error of 4x4-pixel block means of luminance (16x16 blocks of the
/// reference).
#[test]
fn sppm_matches_pbrt_v3_volpath_on_the_fog_cornell_box() {
    let scene = cornell_fog(32);
    let reference = read_exr(&repo_root().join("tests/data/references/cornell-fog-128-ref.exr"))
        .unwrap_or_else(|e| panic!("{e}"))
        .downsample(4);
    let img = sppm(&scene, &sppm_settings(128, 12_000, 0.06, 10, 8));
    let e = cherenkov_film::compare::luminance_block_error(&img, &reference, 4);
    let ratio = mean(&img) / mean(&reference);
    eprintln!(
        "cornell fog 32x32 SPPM 128x12k vs pbrt-v3 volpath: {:.2} % block error, mean ratio {ratio:.4}",
        e * 100.0
    );
    assert!(e < 0.05, "block error {e}");
}

#[test]
fn sppm_in_fog_is_bit_identical_for_one_and_two_threads_and_iteration_ranges_add_up() {
    let scene = cornell_fog(16);
    let s = sppm_settings(4, 10_000, 0.08, 10, 9);
    let a = with_threads(1, || sppm(&scene, &s));
    let b = with_threads(2, || sppm(&scene, &s));
    assert_eq!(bits(&a), bits(&b));
    assert!(mean(&a) > 0.0);
    let mut continued = Film::new(&scene.film);
    render_sppm(&scene, &s, 0..1, &mut continued, &|_| {}, &|| false);
    render_sppm(&scene, &s, 1..4, &mut continued, &|_| {}, &|| false);
    assert_eq!(bits(&a), bits(&continued.image(0.0)));
    let mut first = Film::new(&scene.film);
    let mut second = Film::new(&scene.film);
    render_sppm(&scene, &s, 0..3, &mut first, &|_| {}, &|| false);
    render_sppm(&scene, &s, 3..4, &mut second, &|_| {}, &|| false);
    first.merge(&second);
    for (p, q) in a.pixels.iter().zip(&first.image(0.0).pixels) {
        for c in 0..3 {
            assert!(
                (p[c] - q[c]).abs() <= 1e-6 * p[c].abs().max(1e-6),
                "{p:?} vs {q:?}"
            );
        }
    }
}
