//! The Cornell box through our path tracer and SPPM against pbrt's reference renders
//! (tests/data/references/, see its README), at a reduced resolution so the test stays fast: our
//! 64x64 image is compared with the 256x256 references averaged over 4x4 pixels, by the mean relative
//! error of 4x4-pixel block means of luminance (16x16 blocks at the references' resolution).

mod common;
use cherenkov_film::{read_exr, Image};
use common::*;

fn downsample(img: &Image, f: u32) -> Image {
    let (w, h) = (img.width / f, img.height / f);
    let mut out = Image::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let mut s = [0.0f64; 3];
            for dy in 0..f {
                for dx in 0..f {
                    let p = img.pixels[((y * f + dy) * img.width + x * f + dx) as usize];
                    for c in 0..3 {
                        s[c] += p[c] as f64;
                    }
                }
            }
            let n = (f * f) as f64;
            out.pixels[(y * w + x) as usize] =
                [(s[0] / n) as f32, (s[1] / n) as f32, (s[2] / n) as f32];
        }
    }
    out
}

fn reference(name: &str) -> Image {
    let p = repo_root().join("tests/data/references").join(name);
    downsample(&read_exr(&p).unwrap_or_else(|e| panic!("{e}")), 4)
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
