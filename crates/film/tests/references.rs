//! Reads pbrt's reference EXRs (half float) and reproduces the comparison figures documented with them
//! (tests/data/references/README.md).

use cherenkov_film::compare::{block_mean_rel_error, luminance_block_error};
use cherenkov_film::{read_exr, read_exr_window, Image};
use std::path::PathBuf;

fn reference(name: &str) -> Image {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/references")
        .join(name);
    read_exr(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn near(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got:.5}, want {want:.5} +- {tol}"
    );
}

#[test]
fn pbrt_v4_against_v3_luminance() {
    let v4 = reference("cornell-path-256-v4-1024.exr");
    let v3 = reference("cornell-path-256-ref.exr");
    assert_eq!((v3.width, v3.height), (256, 256));
    let e = block_mean_rel_error(&v4, &v3, 16);
    eprintln!("{e:?}");
    near(
        luminance_block_error(&v4, &v3, 16),
        0.0193,
        0.00005,
        "luminance error",
    );
    near(
        e.luminance.mean_ratio,
        0.994,
        0.0005,
        "luminance mean ratio",
    );
    near(e.channel_mean_ratios[0], 0.994, 0.0005, "R ratio");
    near(e.channel_mean_ratios[1], 0.995, 0.0005, "G ratio");
    near(e.channel_mean_ratios[2], 0.964, 0.0005, "B ratio");
}

#[test]
fn sppm_against_path_glass() {
    let sppm = reference("cornell-glass-sppm-256-ref.exr");
    let path = reference("cornell-glass-path-256-ref.exr");
    let e = block_mean_rel_error(&sppm, &path, 16);
    eprintln!("{e:?}");
    near(e.mean, 0.01566, 0.000005, "mean");
    near(e.median, 0.00116, 0.000005, "median");
    near(e.p95, 0.12526, 0.000005, "p95");
    near(e.max, 0.5664, 0.00005, "max");
    near(e.image_mean_ratio, 1.0042, 0.00005, "image-mean ratio");
    assert_eq!(e.count, 768);
}

#[test]
fn spectral_against_rgb_build() {
    let spectral = reference("cornell-path-256-ref-spectral.exr");
    let rgb = reference("cornell-path-256-ref.exr");
    let e = block_mean_rel_error(&spectral, &rgb, 16);
    eprintln!("{e:?}");
    near(e.mean, 0.21864, 0.000005, "mean");
    near(e.median, 0.15081, 0.000005, "median");
    near(e.p95, 0.51637, 0.000005, "p95");
    near(e.max, 0.6491, 0.00005, "max");
    near(e.image_mean_ratio, 0.8026, 0.00005, "image-mean ratio");
    let want = [0.720, 0.886, 0.950];
    for (got, want) in e.channel_mean_ratios.into_iter().zip(want) {
        near(got, want, 0.0005, "channel ratio");
    }
}

#[test]
fn crop_render_keeps_its_data_window() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/references/cornell-glass-path-256-crop-maxdepth10.exr");
    let crop = read_exr_window(&path).unwrap();
    assert_eq!((crop.x0, crop.y0), (16, 160));
    assert_eq!((crop.image.width, crop.image.height), (96, 96));
    assert_eq!(crop.display, (256, 256));
    // The crop shows the same pixels as the full render of the scene: its brightness differs
    // (maxdepth 10 against 5), but once both are normalised the best-matching placement of the crop
    // in the full image is the data window's offset.
    let full = reference("cornell-glass-path-256-ref.exr");
    let normalised = |img: &Image| {
        let m = img.channel_means();
        Image {
            pixels: img
                .pixels
                .iter()
                .map(|p| std::array::from_fn(|c| (f64::from(p[c]) / m[c]) as f32))
                .collect(),
            ..img.clone()
        }
    };
    let test = normalised(&crop.image);
    let mut best = (f64::INFINITY, 0, 0);
    for dy in -2i32..=2 {
        for dx in -2i32..=2 {
            let mut cut = Image::new(96, 96);
            for y in 0..96 {
                for x in 0..96 {
                    let (fx, fy) = ((x + 16 + dx) as u32, (y + 160 + dy).min(255) as u32);
                    cut.pixels[(y * 96 + x) as usize] = full.get(fx, fy).unwrap();
                }
            }
            let e = block_mean_rel_error(&test, &normalised(&cut), 2).mean;
            if e < best.0 {
                best = (e, dx, dy);
            }
        }
    }
    assert_eq!((best.1, best.2), (0, 0), "{best:?}");
}
