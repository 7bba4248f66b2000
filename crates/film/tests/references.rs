//! Our EXR reader on pbrt's reference renders (half float, tests/data/references/README.md): every one
//! decodes with its size, and a crop render keeps its data window. (How pbrt's renders compare with each
//! other is a property of pbrt, not of this code: the README's figures are reproduced with
//! `cargo run -p cherenkov-film --example compare -- A.exr B.exr 16`. Our renders are compared with these
//! references in crates/render/tests/cornell.rs and glossy.rs.)

use cherenkov_film::compare::block_mean_rel_error;
use cherenkov_film::{read_exr, read_exr_window, Image};
use std::path::PathBuf;

fn reference(name: &str) -> Image {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/references")
        .join(name);
    read_exr(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_reference_decodes_with_its_documented_size() {
    // Half-float EXRs written by pbrt-v3 and pbrt-v4 (tests/data/references/README.md).
    for (name, w, h) in [
        ("cornell-path-256-ref.exr", 256, 256),
        ("cornell-path-256-ref-spectral.exr", 256, 256),
        ("cornell-path-256-v4-1024.exr", 256, 256),
        ("cornell-glass-path-256-ref.exr", 256, 256),
        ("cornell-glass-sppm-256-ref.exr", 256, 256),
        ("coffee-path-256.exr", 256, 320),
    ] {
        let img = reference(name);
        assert_eq!((img.width, img.height), (w, h), "{name}");
        assert!(
            img.pixels.iter().all(|p| p.iter().all(|v| v.is_finite())),
            "{name}: a non-finite pixel"
        );
        // Finite, not non-negative: pbrt-v4 writes slightly negative out-of-gamut pixels.
        // A lit scene: most pixels see something.
        let lit = img
            .pixels
            .iter()
            .filter(|p| p.iter().any(|&v| v > 0.0))
            .count();
        assert!(lit > img.pixels.len() / 2, "{name}: {lit} lit pixels");
        let m = img.channel_means();
        assert!(m.iter().all(|&c| c > 0.0 && c < 10.0), "{name}: {m:?}");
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
