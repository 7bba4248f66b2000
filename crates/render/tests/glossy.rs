//! Scenes pbrt-v3's SPPM cannot render: in the coffee scene every surface is glossy or specular, so
//! pbrt-v3 makes no visible points and aborts. Ours makes visible points on glossy surfaces.

mod common;
use common::*;

#[test]
fn sppm_renders_the_all_glossy_coffee_scene() {
    let dir = repo_root().join("crates/scene/tests/data/coffee");
    let mut scene = cherenkov_scene::parse_file(&dir.join("coffee-path-256.pbrt")).expect("parses");
    scene.film.x_resolution = 64;
    scene.film.y_resolution = 80;
    let built = build(&scene);
    let img = sppm(&built, &sppm_settings(6, 60_000, 0.02, 17, 4));
    // Finite everywhere (channels may dip below zero: out-of-gamut spectral colours in linear sRGB).
    assert!(img.pixels.iter().all(|p| p.iter().all(|v| v.is_finite())));
    let reference =
        cherenkov_film::read_exr(&repo_root().join("tests/data/references/coffee-path-256.exr"))
            .expect("reference");
    let ours = mean_lum(&img, 0, 0, img.width, img.height);
    let theirs = mean_lum(&reference, 0, 0, reference.width, reference.height);
    eprintln!("coffee SPPM mean luminance {ours:.4}, pbrt-v3 path reference {theirs:.4}");
    assert!(
        (ours / theirs - 1.0).abs() < 0.08,
        "ours {ours} vs pbrt {theirs}"
    );
}
