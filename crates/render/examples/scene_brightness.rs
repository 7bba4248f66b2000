//! Prints the mean pixel value of scenes rendered with SPPM at a reduced size: how the brightness of the
//! shipped Cherenkov scenes is compared before and after a change (docs/validation.md).
//!
//! `cargo run --release -p cherenkov-render --example scene_brightness -- [--width 64]
//! [--iterations 16] [--photons 100000] SCENE.pbrt...`
//! prints, per scene, the mean linear sRGB and luminance (W m^-2 sr^-1 nm^-1 for Cherenkov scenes).

use cherenkov_render::scene::RenderScene;
use cherenkov_render::settings::{render, Overrides, RenderSettings};
use std::path::Path;

fn main() {
    let mut args = std::env::args().skip(1).peekable();
    let (mut width, mut iterations, mut photons) = (64u32, 16u32, 100_000u64);
    let mut scenes = Vec::new();
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> u64 {
            args.next()
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("{name} needs a number"))
        };
        match a.as_str() {
            "--width" => width = value("--width") as u32,
            "--iterations" => iterations = value("--iterations") as u32,
            "--photons" => photons = value("--photons"),
            _ => scenes.push(a),
        }
    }
    println!("scene | mean R | mean G | mean B | mean luminance");
    for path in scenes {
        let mut desc = match cherenkov_scene::parse_file(Path::new(&path)) {
            Ok(d) => d,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        let h = (desc.film.y_resolution as f64 * width as f64 / desc.film.x_resolution as f64)
            .round()
            .max(1.0) as u32;
        desc.film.x_resolution = width;
        desc.film.y_resolution = h;
        let scene = match RenderScene::build(&desc) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        let overrides = Overrides {
            integrator: Some("sppm".into()),
            iterations: Some(iterations),
            photons: Some(photons),
            ..Default::default()
        };
        let settings = match RenderSettings::from_scene(&desc, &overrides) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        let (film, _) =
            render(&scene, &settings, &|_| {}, &|| false).unwrap_or_else(|e| panic!("{e}"));
        let img = film.image(0.0);
        let n = img.pixels.len() as f64;
        let mut m = [0.0f64; 3];
        for p in &img.pixels {
            for c in 0..3 {
                m[c] += p[c] as f64 / n;
            }
        }
        let lum = 0.2126 * m[0] + 0.7152 * m[1] + 0.0722 * m[2];
        println!(
            "{path} | {:.4e} | {:.4e} | {:.4e} | {lum:.4e}",
            m[0], m[1], m[2]
        );
    }
}
