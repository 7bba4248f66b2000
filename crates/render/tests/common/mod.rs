//! Helpers shared by the render crate's end-to-end tests.
#![allow(dead_code)]

pub mod front;

use cherenkov_film::Image;
use cherenkov_render::integrator::sppm::{render_sppm, RadiusUpdate, SppmSettings};
use cherenkov_render::render::{render_path, PathSettings};
use cherenkov_render::scene::RenderScene;
use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Parses scene text (includes resolved against `base`).
pub fn scene_from_str(text: &str, base: &Path) -> cherenkov_scene::Scene {
    cherenkov_scene::parse_str(text, "<test>", base)
        .unwrap_or_else(|e| panic!("scene does not parse: {e}"))
}

/// Builds a scene.
pub fn build(scene: &cherenkov_scene::Scene) -> RenderScene {
    RenderScene::build(scene).unwrap_or_else(|e| panic!("scene does not build: {e}"))
}

/// Path-traces a built scene.
pub fn path(scene: &RenderScene, spp: u32, max_depth: u32, seed: u64) -> Image {
    let s = PathSettings {
        spp,
        max_depth,
        seed,
        time_limit: None,
        cherenkov_direct: true,
    };
    render_path(scene, &s, &|_| {}).film.image(0.0)
}

/// SPPM settings with the global radius schedule.
pub fn sppm_settings(
    iterations: u32,
    photons: u64,
    radius: f32,
    max_depth: u32,
    seed: u64,
) -> SppmSettings {
    SppmSettings {
        iterations,
        photons_per_iteration: photons,
        radius: Some(radius),
        alpha: 2.0 / 3.0,
        max_depth,
        seed,
        radius_update: RadiusUpdate::Global,
        time_limit: None,
        cherenkov: Default::default(),
        cherenkov_direct: true,
    }
}

/// Renders all iterations of SPPM.
pub fn sppm(scene: &RenderScene, s: &SppmSettings) -> Image {
    let mut film = cherenkov_film::Film::new(&scene.film);
    render_sppm(scene, s, 0..s.iterations, &mut film, &|_| {}, &|| false);
    film.image(0.0)
}

/// Luminance (Rec. 709 weights of linear sRGB).
pub fn lum(p: [f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

/// Mean luminance over a rectangle of pixels.
pub fn mean_lum(img: &Image, x0: u32, y0: u32, x1: u32, y1: u32) -> f64 {
    let mut s = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            s += lum(img.pixels[(y * img.width + x) as usize]);
        }
    }
    s / ((x1 - x0) * (y1 - y0)) as f64
}

/// Runs `f` on a pool of `n` threads (determinism tests).
pub fn with_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .expect("pool")
        .install(f)
}

/// The image's pixels as bit patterns, for bit-identity checks.
pub fn bits(img: &Image) -> Vec<u32> {
    img.pixels
        .iter()
        .flat_map(|p| p.map(f32::to_bits))
        .collect()
}
