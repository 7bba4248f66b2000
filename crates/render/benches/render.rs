//! Render benchmarks on the Cornell box with the glass sphere at 512x512 (the scenes of
//! crates/scene/tests/data/cornell-box/): prints seconds, rays/s (path) and photons/s (SPPM).
//!
//! `cargo bench -p cherenkov-render --bench render -- [path|sppm] [--threads N] [--spp N] [--iterations N]`

use cherenkov_render::integrator::sppm::{render_sppm, RadiusUpdate, SppmSettings};
use cherenkov_render::render::{render_path, PathSettings};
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
    let which: Vec<&str> = ["path", "sppm"]
        .into_iter()
        .filter(|w| args.iter().any(|a| a == w))
        .collect();
    let which = if which.is_empty() {
        vec!["path", "sppm"]
    } else {
        which
    };
    if let Some(t) = arg(&args, "--threads") {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t as usize)
            .build_global()
            .expect("thread pool");
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data/cornell-box");
    for w in which {
        let file = if w == "path" {
            "cornell-glass-path-512.pbrt"
        } else {
            "cornell-glass-sppm-512.pbrt"
        };
        let t0 = Instant::now();
        let desc = cherenkov_scene::parse_file(&dir.join(file)).expect("scene parses");
        let scene = RenderScene::build(&desc).expect("scene builds");
        let load = t0.elapsed().as_secs_f64();
        if w == "path" {
            let spp = arg(&args, "--spp").unwrap_or(desc.sampler.pixel_samples as u64) as u32;
            let s = PathSettings {
                spp,
                max_depth: desc.integrator.max_depth,
                seed: 0,
                time_limit: None,
                cherenkov_direct: true,
            };
            let out = render_path(&scene, &s, &|_| {});
            let secs = out.elapsed.as_secs_f64();
            let rays = out.rays + out.shadow_rays;
            println!(
                "path  {file}: {}x{} {spp} spp maxdepth {}: {secs:.2} s (load {load:.2} s), {:.3} M rays/s ({} rays: {} closest-hit, {} shadow), threads {}",
                desc.film.x_resolution, desc.film.y_resolution, s.max_depth, rays as f64 / secs / 1e6, rays, out.rays, out.shadow_rays,
                rayon::current_num_threads()
            );
        } else {
            let p = &desc.integrator.params;
            let iterations = arg(&args, "--iterations")
                .unwrap_or(p.int("iterations").unwrap_or(64) as u64)
                as u32;
            let photons = p.int("photonsperiteration").unwrap_or(262_144) as u64;
            let s = SppmSettings {
                iterations,
                photons_per_iteration: photons,
                radius: p.float("radius").map(|r| r as f32),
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
            let out = render_sppm(&scene, &s, 0..iterations, &mut film, &|_| {}, &|| false);
            let secs = t.elapsed().as_secs_f64();
            println!(
                "sppm  {file}: {}x{} {iterations} it x {photons} photons, radius {}: {secs:.2} s (load {load:.2} s), {:.0} photons/s overall, photon pass {:.2} s ({:.0} photons/s), camera pass {:.2} s, grid entries {}, peak RSS {} MiB, threads {}",
                desc.film.x_resolution, desc.film.y_resolution, out.initial_radius,
                out.photons as f64 / secs, out.photon_time.as_secs_f64(), out.photons as f64 / out.photon_time.as_secs_f64(),
                out.camera_time.as_secs_f64(), out.grid_entries, peak_rss_mib(), rayon::current_num_threads()
            );
        }
    }
}

/// Peak resident memory of this process (Linux), MiB.
fn peak_rss_mib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .map(|l| l.to_string())
        })
        .and_then(|l| {
            l.split_whitespace()
                .nth(1)
                .and_then(|v| v.parse::<u64>().ok())
        })
        .map_or(0, |kb| kb / 1024)
}
