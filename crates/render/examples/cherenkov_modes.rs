//! Paper mode against the default (yield) mode where the paper's assumptions hold: constant indices and a
//! particle superluminal everywhere. scenes/ring.pbrt with its medium made n = 1.1 and a 20 cm beam whose
//! second half runs inside a nested block of n = 1.8 (five times the yield per length). Both modes must
//! converge to the same image; the default mode, which spends photons where the yield is, gets there
//! sooner. Prints the relative RMS error against a long default-mode reference after 4, 8, 16 and 32
//! iterations of each mode, with times, and the two modes' long renders against each other.
//!
//! `cargo run --release -p cherenkov-render --example cherenkov_modes -- [--width W] [--photons N]`

use cherenkov_film::Film;
use cherenkov_render::integrator::sppm::{render_sppm, RadiusUpdate, SppmSettings};
use cherenkov_render::scene::RenderScene;
use std::path::Path;
use std::time::Instant;

fn arg(args: &[String], name: &str) -> Option<u64> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
}

/// A block of n = 1.8 around the second half of the beam, inside ring.pbrt's medium (made n = 1.1).
const INNER: &str = "AttributeBegin
    Material \"dielectric\" \"float eta\" [ 1.8 ]
    Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
        \"point3 P\" [ -0.3 -0.3 0.1  0.3 -0.3 0.1  0.3 0.3 0.1  -0.3 0.3 0.1  -0.3 -0.3 0.3  0.3 -0.3 0.3  0.3 0.3 0.3  -0.3 0.3 0.3 ]
AttributeEnd
";

fn scene(sampling: &str, width: u32) -> (cherenkov_scene::Scene, RenderScene) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/ring.pbrt");
    let text = std::fs::read_to_string(path)
        .expect("scenes/ring.pbrt")
        .replace("\"spectrum eta\" \"water\"", "\"float eta\" [ 1.1 ]")
        .replace(
            "\"float maxlength\" [ 0.01 ]",
            &format!("\"float maxlength\" [ 0.2 ] \"string sampling\" \"{sampling}\""),
        )
        .replace("WorldBegin", &format!("WorldBegin\n{INNER}"));
    let mut desc = cherenkov_scene::parse_str(&text, "modes.pbrt", Path::new(".")).expect("parses");
    desc.film.x_resolution = width;
    desc.film.y_resolution = width;
    let scene = RenderScene::build(&desc).expect("builds");
    (desc, scene)
}

fn settings(iterations: u32, photons: u64, seed: u64) -> SppmSettings {
    SppmSettings {
        iterations,
        photons_per_iteration: photons,
        radius: Some(0.03),
        // A fixed radius: both modes then estimate the same (blurred) image, and the error against a
        // long reference measures the variance of the emission sampling alone.
        alpha: 1.0,
        max_depth: 2,
        seed,
        radius_update: RadiusUpdate::Global,
        time_limit: None,
    }
}

fn pixels(film: &Film) -> Vec<[f32; 3]> {
    let img = film.image(1.0);
    let (w, h) = film.full_resolution();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| img.get(x, y).unwrap_or([0.0; 3]))
        .collect()
}

fn rms(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    let (mut e, mut m) = (0.0, 0.0);
    for (p, q) in a.iter().zip(b) {
        for k in 0..3 {
            e += (p[k] as f64 - q[k] as f64).powi(2);
            m += q[k] as f64;
        }
    }
    let n = (a.len() * 3) as f64;
    (e / n).sqrt() / (m / n).abs().max(1e-30)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let width = arg(&args, "--width").unwrap_or(64) as u32;
    let photons = arg(&args, "--photons").unwrap_or(50_000);
    let (desc, reference_scene) = scene("yield", width);
    let steps = [4u32, 8, 16, 32];
    let total = *steps.last().unwrap_or(&32);
    // Reference: the default mode, 8 times the longest run, another seed.
    let t = Instant::now();
    let mut reference = Film::new(&desc.film);
    let long = settings(total * 8, photons, 99);
    render_sppm(
        &reference_scene,
        &long,
        0..total * 8,
        &mut reference,
        &|_| {},
        &|| false,
    );
    let reference = pixels(&reference);
    println!(
        "reference: default mode, {} iterations x {photons} photons, {width}x{width}: {:.1} s",
        total * 8,
        t.elapsed().as_secs_f64()
    );
    println!("mode     iterations  seconds  relative RMS error");
    for mode in ["yield", "paper"] {
        let (desc, scene) = scene(mode, width);
        let s = settings(total, photons, 1);
        let mut film = Film::new(&desc.film);
        let t = Instant::now();
        let mut done = 0;
        for &k in &steps {
            render_sppm(&scene, &s, done..k, &mut film, &|_| {}, &|| false);
            done = k;
            println!(
                "{mode:<8} {k:>10}  {:>7.2}  {:.4}",
                t.elapsed().as_secs_f64(),
                rms(&pixels(&film), &reference)
            );
        }
    }
    // The paper mode's own long render against the default mode's.
    let (_, paper) = scene("paper", width);
    let mut film = Film::new(&desc.film);
    render_sppm(&paper, &long, 0..total * 8, &mut film, &|_| {}, &|| false);
    println!(
        "paper mode, {} iterations, against the reference: relative RMS {:.4}",
        total * 8,
        rms(&pixels(&film), &reference)
    );
}
