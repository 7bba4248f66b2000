//! The all-glossy coffee scene (every surface glossy or specular; pbrt-v3's SPPM makes no visible
//! points there and aborts) against pbrt-v3's path-traced reference, block by block.
//!
//! Our 64x80 renders are compared with the 256x320 reference averaged over 4x4 pixels, by luminance
//! means of 8x8-pixel blocks (80 blocks). The noise is measured, not assumed: two renders with different
//! seeds differ per block by sqrt(2) times one render's noise; the noise of a block is the larger of its
//! own estimate and the relative noise pooled over all blocks (one pair is a poor estimate alone). A
//! block of the mean of the two renders must lie within 5 standard deviations of that mean plus 2 %
//! (the documented gap between pbrt-v3's RGB rendering and a spectral one: 1.9 % on the Cornell box,
//! tests/data/references/README.md).

mod common;
use cherenkov_film::Image;
use common::*;

/// Luminance means of `b` x `b` blocks of `img` downsampled by `f` first.
fn blocks(img: &Image, f: u32, b: u32) -> Vec<f64> {
    let (w, h) = (img.width / f / b, img.height / f / b);
    let s = f * b;
    let mut out = Vec::new();
    for by in 0..h {
        for bx in 0..w {
            out.push(mean_lum(img, bx * s, by * s, (bx + 1) * s, (by + 1) * s));
        }
    }
    out
}

fn coffee() -> cherenkov_render::scene::RenderScene {
    let dir = repo_root().join("crates/scene/tests/data/coffee");
    let mut scene = cherenkov_scene::parse_file(&dir.join("coffee-path-256.pbrt")).expect("parses");
    scene.film.x_resolution = 64;
    scene.film.y_resolution = 80;
    build(&scene)
}

fn reference() -> Vec<f64> {
    let img =
        cherenkov_film::read_exr(&repo_root().join("tests/data/references/coffee-path-256.exr"))
            .expect("reference");
    blocks(&img, 4, 8)
}

/// Per-block relative errors of the mean of `a` and `b` against `r`, and the tolerance of each block.
fn compare(a: &[f64], b: &[f64], r: &[f64]) -> Vec<(f64, f64)> {
    let d: Vec<f64> = (0..r.len()).map(|i| (a[i] - b[i]) / r[i]).collect();
    // One render's relative noise, pooled: E[(a - b)^2] = 2 sigma^2.
    let pooled = (d.iter().map(|x| x * x).sum::<f64>() / (2.0 * d.len() as f64)).sqrt();
    (0..r.len())
        .map(|i| {
            let sigma = pooled.max(d[i].abs() / 2f64.sqrt());
            let err = 0.5 * (a[i] + b[i]) / r[i] - 1.0;
            // The mean of two renders has sigma / sqrt(2).
            (err, 0.02 + 5.0 * sigma / 2f64.sqrt())
        })
        .collect()
}

/// Asserts that the mean of renders `a` and `b` matches pbrt's reference block by block (`compare`).
fn assert_blocks_match(name: &str, a: &Image, b: &Image) {
    let res = compare(&blocks(a, 1, 8), &blocks(b, 1, 8), &reference());
    let worst = res.iter().map(|(e, t)| e.abs() / t).fold(0.0, f64::max);
    let mean_err = res.iter().map(|(e, _)| e.abs()).sum::<f64>() / res.len() as f64;
    eprintln!(
        "coffee {name}: mean |block error| {:.2} %, worst block at {:.2} of its tolerance",
        mean_err * 100.0,
        worst
    );
    for (i, (e, t)) in res.iter().enumerate() {
        assert!(
            e.abs() < *t,
            "{name}, block {i}: relative error {e:+.4}, tolerance {t:.4}"
        );
    }
}

#[test]
fn path_tracer_matches_pbrt_v3_block_by_block_on_the_coffee_scene() {
    let scene = coffee();
    let (a, b) = (path(&scene, 64, 17, 9), path(&scene, 64, 17, 10));
    assert_blocks_match("path 64x80 2x64 spp", &a, &b);
}

/// SPPM block by block, as the path tracer above. The floor and the orange plastic are pbrt `substrate`
/// with alpha 0.001: with visible points there, photons almost never arrived inside so narrow a lobe
/// and the floor's reflections came out 15-24 % too dark (a bias: two seeds agreed to 1 % per block);
/// SPPM now samples lobes sharper than `SHARP_GLOSSY_ALPHA` instead of making visible points on them.
#[test]
fn sppm_matches_pbrt_v3_block_by_block_on_the_all_glossy_coffee_scene() {
    let scene = coffee();
    let (a, b) = (
        sppm(&scene, &sppm_settings(48, 30_000, 0.02, 17, 4)),
        sppm(&scene, &sppm_settings(48, 30_000, 0.02, 17, 5)),
    );
    // Finite everywhere (channels may dip below zero: out-of-gamut spectral colours in linear sRGB).
    assert!(a.pixels.iter().all(|p| p.iter().all(|v| v.is_finite())));
    assert_blocks_match("SPPM 64x80 2x48x30k", &a, &b);
}
