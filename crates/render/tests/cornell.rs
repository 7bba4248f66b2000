//! The Cornell box through our path tracer and SPPM against pbrt's reference renders
//! (tests/data/references/, see its README), at a reduced resolution so the test stays fast: our
//! 64x64 image is compared with the 256x256 references averaged over 4x4 pixels, by the mean relative
//! error of 4x4-pixel block means of luminance (16x16 blocks at the references' resolution).

mod common;
use cherenkov_film::{read_exr, Image};
use common::*;

fn reference(name: &str) -> Image {
    let p = repo_root().join("tests/data/references").join(name);
    read_exr(&p).unwrap_or_else(|e| panic!("{e}")).downsample(4)
}

fn cornell(header: &str) -> cherenkov_render::scene::RenderScene {
    let dir = repo_root().join("crates/scene/tests/data/cornell-box");
    let mut scene =
        cherenkov_scene::parse_file(&dir.join(header)).unwrap_or_else(|e| panic!("{e}"));
    scene.film.x_resolution = 64;
    scene.film.y_resolution = 64;
    build(&scene)
}

#[test]
fn path_tracer_matches_pbrt_v4_and_v3_on_the_cornell_box() {
    let scene = cornell("cornell-path-256.pbrt");
    let ours = path(&scene, 256, 5, 7);
    let v4 = cherenkov_film::compare::luminance_block_error(
        &ours,
        &reference("cornell-path-256-v4-1024.exr"),
        4,
    );
    let v3 = cherenkov_film::compare::luminance_block_error(
        &ours,
        &reference("cornell-path-256-ref.exr"),
        4,
    );
    eprintln!(
        "cornell path 64x64 @256spp: vs pbrt-v4 {:.3} %, vs pbrt-v3 RGB {:.3} %",
        v4 * 100.0,
        v3 * 100.0
    );
    // Noise alone at this sample count is about 1 %; the colour-pipeline gap v4-v3 is 1.9 %.
    assert!(v4 < 0.025, "vs pbrt-v4: {v4}");
    assert!(v3 < 0.035, "vs pbrt-v3: {v3}");
}

#[test]
fn sppm_matches_the_path_tracer_on_the_cornell_box() {
    let scene = cornell("cornell-path-256.pbrt");
    let p = path(&scene, 128, 5, 11);
    let s = sppm(&scene, &sppm_settings(32, 40_000, 0.04, 5, 12));
    let e = cherenkov_film::compare::luminance_block_error(&s, &p, 4);
    eprintln!(
        "cornell 64x64: SPPM 32x40k vs path 128 spp: {:.3} %",
        e * 100.0
    );
    assert!(e < 0.05, "SPPM vs path: {e}");
}

#[test]
fn sppm_with_pbrt_v3_per_pixel_radius_matches_the_path_tracer() {
    let scene = cornell("cornell-path-256.pbrt");
    let p = path(&scene, 128, 5, 11);
    let mut s = sppm_settings(32, 40_000, 0.04, 5, 13);
    s.radius_update = cherenkov_render::integrator::sppm::RadiusUpdate::Pixel;
    let img = sppm(&scene, &s);
    let e = cherenkov_film::compare::luminance_block_error(&img, &p, 4);
    eprintln!(
        "cornell 64x64: SPPM (per-pixel radius) 32x40k vs path 128 spp: {:.3} %",
        e * 100.0
    );
    assert!(e < 0.05, "SPPM (pixel radius) vs path: {e}");
}

/// Luminance means of 8x8-pixel blocks.
fn blocks8(img: &Image) -> Vec<f64> {
    let mut out = Vec::new();
    for by in 0..img.height / 8 {
        for bx in 0..img.width / 8 {
            out.push(mean_lum(img, bx * 8, by * 8, bx * 8 + 8, by * 8 + 8));
        }
    }
    out
}

/// The glass-sphere box through our path tracer against pbrt-v3's 4096-spp path reference, block by
/// block (8x8 blocks of our 64x64 image). The noise is measured from K = 6 renders of different seeds:
/// per block, the larger of its own sample standard deviation and the median one over blocks
/// (the caustic under the sphere is heavy-tailed: a path tracer finds it only by BSDF sampling through
/// two refractions, so few seeds understate its noise). The mean of the K renders must lie within 5 of
/// its standard deviations plus 1 % plus that block's gap between pbrt-v4's spectral and pbrt-v3's RGB
/// render of the box without the sphere (pbrt-v3 renders in RGB; we, like pbrt-v4, render spectra: on
/// the red wall the two pbrts differ by 9-10 % in luminance, elsewhere by about 1 %).
#[test]
fn path_tracer_matches_pbrt_v3_block_by_block_through_the_glass_sphere() {
    const K: usize = 6;
    let scene = cornell("cornell-glass-path-256.pbrt");
    let runs: Vec<Vec<f64>> = (0..K as u64)
        .map(|s| blocks8(&path(&scene, 96, 5, 21 + s)))
        .collect();
    let r = blocks8(&reference("cornell-glass-path-256-ref.exr"));
    let v4 = blocks8(&reference("cornell-path-256-v4-1024.exr"));
    let v3 = blocks8(&reference("cornell-path-256-ref.exr"));
    let n = r.len();
    let mean: Vec<f64> = (0..n)
        .map(|i| runs.iter().map(|x| x[i]).sum::<f64>() / K as f64)
        .collect();
    // One render's relative standard deviation per block.
    let sd: Vec<f64> = (0..n)
        .map(|i| {
            let v = runs.iter().map(|x| (x[i] - mean[i]).powi(2)).sum::<f64>() / (K - 1) as f64;
            v.sqrt() / r[i]
        })
        .collect();
    let mut sorted = sd.clone();
    sorted.sort_by(f64::total_cmp);
    let pooled = sorted[n / 2];
    let mut worst = 0.0f64;
    for i in 0..n {
        let sigma = pooled.max(sd[i]) / (K as f64).sqrt();
        let err = mean[i] / r[i] - 1.0;
        let gap = (v4[i] / v3[i] - 1.0).abs();
        let tol = 0.01 + gap + 5.0 * sigma;
        worst = worst.max(err.abs() / tol);
        assert!(
            err.abs() < tol,
            "block {i}: relative error {err:+.4}, tolerance {tol:.4} (sd {:.4}, pbrt v4/v3 gap {gap:.4})",
            sd[i]
        );
    }
    eprintln!(
        "cornell glass path 64x64 {K}x96 spp vs pbrt-v3: median noise {:.2} % per block and render, worst block at {worst:.2} of its tolerance",
        pooled * 100.0
    );
}
