//! Cherenkov light benchmark: scenes/cornell-beam.pbrt at 512x512 with SPPM; prints the track build time
//! and photons/s (overall and in the photon pass), and the emission rate alone (photons sampled from the
//! light per second, no tracing).
//!
//! `cargo bench -p cherenkov-render --bench cherenkov -- [--iterations N] [--photons N] [--threads N]`

use cherenkov_core::math::Vec2;
use cherenkov_core::rng::Pcg32;
use cherenkov_render::integrator::sppm::{
    iteration_wavelengths, render_sppm, RadiusUpdate, SppmSettings,
};
use cherenkov_render::light::Light;
use cherenkov_render::scene::RenderScene;
use std::path::Path;
use std::time::Instant;

fn arg(args: &[String], name: &str) -> Option<u64> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(t) = arg(&args, "--threads") {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t as usize)
            .build_global()
            .expect("thread pool");
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-beam.pbrt");
    let mut desc = cherenkov_scene::parse_file(&path).expect("scene parses");
    desc.film.x_resolution = 512;
    desc.film.y_resolution = 512;
    let t0 = Instant::now();
    let scene = RenderScene::build(&desc).expect("scene builds");
    let build = t0.elapsed().as_secs_f64();

    // Emission alone.
    let light = scene
        .lights
        .iter()
        .find(|l| matches!(l, Light::Cherenkov(_)))
        .expect("a Cherenkov light");
    let mut rng = Pcg32::new(1, 1);
    let n = 2_000_000u32;
    let t = Instant::now();
    let mut emitted = 0u32;
    for i in 0..n {
        let w = iteration_wavelengths(0, i / 1000);
        let u1 = Vec2::new(rng.next_f32(), rng.next_f32());
        let u2 = Vec2::new(rng.next_f32(), rng.next_f32());
        emitted += light.sample_le(&scene.geometry, u1, u2, &w).is_some() as u32;
    }
    let emit = n as f64 / t.elapsed().as_secs_f64();

    let iterations = arg(&args, "--iterations").unwrap_or(8) as u32;
    let photons = arg(&args, "--photons").unwrap_or(500_000);
    let settings = SppmSettings {
        iterations,
        photons_per_iteration: photons,
        radius: None,
        alpha: 2.0 / 3.0,
        max_depth: desc.integrator.max_depth,
        seed: 0,
        radius_update: RadiusUpdate::Global,
        time_limit: None,
        cherenkov: Default::default(),
        cherenkov_direct: true,
    };
    let mut film = cherenkov_film::Film::new(&desc.film);
    let t = Instant::now();
    let out = render_sppm(
        &scene,
        &settings,
        0..iterations,
        &mut film,
        &|_| {},
        &|| false,
    );
    let secs = t.elapsed().as_secs_f64();
    println!(
        "cherenkov cornell-beam 512x512: tracks built in {build:.3} s; emission {emit:.3e} photons/s ({emitted} of {n} emitted); \
         SPPM {iterations} it x {photons} photons: {secs:.2} s, {:.3e} photons/s overall, photon pass {:.3e} photons/s, camera pass {:.2} s, threads {}",
        out.photons as f64 / secs,
        out.photons as f64 / out.photon_time.as_secs_f64(),
        out.camera_time.as_secs_f64(),
        rayon::current_num_threads()
    );
}
