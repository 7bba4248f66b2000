//! Renders a Cherenkov scene with SPPM and prints its particle tracks and timings: how the previews in
//! docs/ and the figures in docs/cherenkov-light.md were made.
//!
//! `cargo run --release -p cherenkov-render --example cherenkov_render -- scenes/cornell-beam.pbrt
//! out.png [--iterations N] [--photons N] [--radius R] [--width W]`
//! writes out.png and out.exr (linear sRGB spectral radiance, W m^-2 sr^-1 nm^-1).

use cherenkov_render::integrator::sppm::{render_sppm, RadiusUpdate, SppmSettings};
use cherenkov_render::light::Light;
use cherenkov_render::scene::RenderScene;
use std::path::Path;
use std::time::Instant;

fn arg(args: &[String], name: &str) -> Option<f64> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(scene_path), Some(out)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: cherenkov_render SCENE.pbrt OUT.png [--iterations N] [--photons N] [--radius R] [--width W]");
        std::process::exit(2);
    };
    let t0 = Instant::now();
    let mut desc = match cherenkov_scene::parse_file(Path::new(scene_path)) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    if let Some(w) = arg(&args, "--width") {
        let h = (desc.film.y_resolution as f64 * w / desc.film.x_resolution as f64).round();
        desc.film.x_resolution = w as u32;
        desc.film.y_resolution = h as u32;
    }
    let scene = match RenderScene::build(&desc) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let build = t0.elapsed().as_secs_f64();
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let mut flux = 0.0;
    let mut tracks = 0u64;
    for l in &scene.lights {
        if let Light::Cherenkov(c) = l {
            let r = c.report();
            flux += r.photons_per_s;
            tracks += r.tracks as u64;
        }
    }
    println!(
        "{scene_path}: {} lights, {tracks} tracks, {flux:.4e} photons/s (360-830 nm), build {build:.2} s",
        scene.lights.len()
    );
    let p = &desc.integrator.params;
    let iterations = arg(&args, "--iterations")
        .map(|v| v as i64)
        .or(p.int("iterations"))
        .unwrap_or(64) as u32;
    let photons = arg(&args, "--photons")
        .map(|v| v as i64)
        .or(p.int("photonsperiteration"))
        .unwrap_or(262_144) as u64;
    let settings = SppmSettings {
        iterations,
        photons_per_iteration: photons,
        radius: arg(&args, "--radius")
            .or(p.float("radius"))
            .map(|r| r as f32),
        alpha: 2.0 / 3.0,
        max_depth: desc.integrator.max_depth,
        seed: 0,
        radius_update: RadiusUpdate::Global,
        time_limit: None,
        cherenkov: Default::default(),
        cherenkov_direct: true,
    };
    let t = Instant::now();
    let mut film = cherenkov_film::Film::new(&desc.film);
    let stats = render_sppm(
        &scene,
        &settings,
        0..iterations,
        &mut film,
        &|_| {},
        &|| false,
    );
    let secs = t.elapsed().as_secs_f64();
    let image = film.image(1.0);
    let means = image.channel_means();
    println!(
        "{}x{} {iterations} iterations x {photons} photons, radius {:.4}: {secs:.1} s, {:.3e} photons/s, threads {}, mean linear RGB {:.4} {:.4} {:.4}",
        desc.film.x_resolution,
        desc.film.y_resolution,
        stats.initial_radius,
        stats.photons as f64 / stats.photon_time.as_secs_f64(),
        rayon::current_num_threads(),
        means[0],
        means[1],
        means[2]
    );
    let out = Path::new(out);
    if let Err(e) = cherenkov_film::write_png(out, &image, 0.0)
        .and_then(|_| cherenkov_film::write_exr(&out.with_extension("exr"), &image, &[]))
    {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
