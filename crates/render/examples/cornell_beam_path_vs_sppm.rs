//! cornell-beam as it was before its water became a participating medium
//! (`crates/render/benches/data/cornell-beam-2026-12-16.pbrt`) rendered by the path tracer (connection plus light tracing) and by SPPM's photons,
//! compared block by block outside the pixels where the camera sees the water block (there the
//! camera looks through a specular surface at light that needs two or more specular bounces from
//! the track, which neither the connection nor the light tracer reaches: docs/cherenkov-light.md,
//! "Light tracing in the path tracer"). Prints the mean and the largest block error and the ratio
//! of the means inside and outside those pixels.
//!
//! `cargo run --release -p cherenkov-render --example cornell_beam_path_vs_sppm [resolution] [spp] [iterations]`
//! (defaults 48, 256, 64; 300,000 photons per iteration, radius 0.015).

use cherenkov_core::math::Vec2;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_render::integrator::sppm::{render_sppm, RadiusUpdate, SppmSettings};
use cherenkov_render::render::{render_path, PathSettings};
use cherenkov_render::scene::RenderScene;
use std::path::Path;
use std::time::Instant;

fn lum(p: [f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

fn main() {
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("arguments: resolution spp iterations"))
        .collect();
    let (res, spp, iterations) = (
        args.first().copied().unwrap_or(48),
        args.get(1).copied().unwrap_or(256),
        args.get(2).copied().unwrap_or(64),
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let file = root.join("crates/render/benches/data/cornell-beam-2026-12-16.pbrt");
    let text = std::fs::read_to_string(&file)
        .expect("crates/render/benches/data/cornell-beam-2026-12-16.pbrt")
        .replace(
            "\"integer xresolution\" [ 256 ] \"integer yresolution\" [ 256 ]",
            &format!("\"integer xresolution\" [ {res} ] \"integer yresolution\" [ {res} ]"),
        );
    let desc = cherenkov_scene::parse_str(&text, "cornell-beam.pbrt", &root.join("scenes"))
        .expect("scene parses");
    let scene = RenderScene::build(&desc).expect("scene builds");
    let t = Instant::now();
    let path_settings = PathSettings {
        spp,
        max_depth: 6,
        seed: 1,
        time_limit: None,
        cherenkov_direct: true,
    };
    let pt = render_path(&scene, &path_settings, &|_| {}).film.image(0.0);
    let t_path = t.elapsed().as_secs_f64();
    let s = SppmSettings {
        iterations,
        photons_per_iteration: 300_000,
        radius: Some(0.015),
        alpha: 2.0 / 3.0,
        max_depth: 6,
        seed: 1,
        radius_update: RadiusUpdate::Global,
        time_limit: None,
        cherenkov: Default::default(),
        cherenkov_direct: true,
    };
    let mut film = cherenkov_film::Film::new(&scene.film);
    render_sppm(&scene, &s, 0..iterations, &mut film, &|_| {}, &|| false);
    let pm = film.image(0.0);
    let t_sppm = t.elapsed().as_secs_f64() - t_path;
    // Pixels whose camera ray first meets a purely specular surface.
    let n = (res * res) as usize;
    let mut masked = vec![false; n];
    for y in 0..res {
        for x in 0..res {
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let ray = scene.camera.generate_ray(p, Vec2::splat(0.5));
            if let Some(h) = scene.intersect_surface(&ray) {
                let mut w = SampledWavelengths::sample_visible(0.5);
                let b = scene.materials.bsdf(h.material, &h, &mut w, 0.5);
                masked[(y * res + x) as usize] = !b.flags().has_non_specular();
            }
        }
    }
    let (mut inside, mut outside) = ([0.0f64; 2], [0.0f64; 2]);
    for (i, &m) in masked.iter().enumerate() {
        let s = if m { &mut inside } else { &mut outside };
        s[0] += lum(pt.pixels[i]);
        s[1] += lum(pm.pixels[i]);
    }
    let bs = (res / 8).max(1);
    let mut errors = Vec::new();
    for by in 0..res / bs {
        for bx in 0..res / bs {
            let (mut a, mut b, mut k) = (0.0, 0.0, 0u32);
            for y in by * bs..(by + 1) * bs {
                for x in bx * bs..(bx + 1) * bs {
                    let i = (y * res + x) as usize;
                    if !masked[i] {
                        a += lum(pt.pixels[i]);
                        b += lum(pm.pixels[i]);
                        k += 1;
                    }
                }
            }
            if 2 * k >= bs * bs && b > 0.0 {
                errors.push((a / b - 1.0).abs());
            }
        }
    }
    let mean = errors.iter().sum::<f64>() / errors.len().max(1) as f64;
    let max = errors.iter().copied().fold(0.0, f64::max);
    println!(
        "cornell-beam {res}x{res}: path tracer {spp} spp {t_path:.1} s, SPPM {iterations} x 300k {t_sppm:.1} s"
    );
    println!(
        "seen through the block: {} pixels, path/SPPM {:.3}; elsewhere path/SPPM {:.4}",
        masked.iter().filter(|&&m| m).count(),
        inside[0] / inside[1],
        outside[0] / outside[1]
    );
    println!(
        "elsewhere, {} blocks of {bs}x{bs}: mean block error {:.2} %, largest {:.2} %",
        errors.len(),
        100.0 * mean,
        100.0 * max
    );
}
