//! Paper mode against the default (yield) mode where the paper's assumptions hold: constant indices and a
//! particle superluminal everywhere. scenes/ring.pbrt with its medium made n = 1.1 and a 20 cm beam whose
//! second half runs inside a nested block of n = 1.8 (five times the yield per length). Both modes must
//! converge to the same image; the default mode, which spends photons where the yield is, gets there
//! sooner. Prints (1) the relative RMS difference of a default-mode and a paper-mode render from a
//! default-mode render of another seed (a fixed SPPM radius, so all three estimate the same image) and
//! (2) the relative standard deviation per photon of each mode's estimate of the emitted power and the
//! photons and time each needs for a 1 % error.
//!
//! `cargo run --release -p cherenkov-render --example cherenkov_modes -- [--width W] [--photons N]`

use cherenkov_core::math::Vec2;
use cherenkov_core::rng::Pcg32;
use cherenkov_core::spectrum::{SampledWavelengths, LAMBDA_MAX, LAMBDA_MIN};
use cherenkov_film::Film;
use cherenkov_render::integrator::sppm::{render_sppm, RadiusUpdate, SppmSettings};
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
        cherenkov: Default::default(),
        cherenkov_direct: true,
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

/// Emission alone: the relative standard deviation per photon of the estimate of the light's power over
/// 360-830 nm (a uniform wavelength per photon), and the seconds per photon.
fn emission_variance(scene: &RenderScene, n: u32) -> (f64, f64, f64) {
    let Light::Cherenkov(light) = &scene.lights[0] else {
        return (0.0, 0.0, 0.0);
    };
    let mut rng = Pcg32::new(5, 3);
    let (mut sum, mut sum2) = (0.0f64, 0.0f64);
    let t = Instant::now();
    for _ in 0..n {
        let w = SampledWavelengths::sample_uniform(rng.next_f32(), LAMBDA_MIN, LAMBDA_MAX);
        let u1 = Vec2::new(rng.next_f32(), rng.next_f32());
        let u2 = Vec2::new(rng.next_f32(), rng.next_f32());
        if let Some(le) = light.sample_le(u1, u2, &w) {
            let x = le.l[0] as f64 / (le.pdf_pos as f64 * le.pdf_dir as f64) / w.pdf[0] as f64;
            sum += x;
            sum2 += x * x;
        }
    }
    let secs = t.elapsed().as_secs_f64() / n as f64;
    let mean = sum / n as f64;
    let var = (sum2 / n as f64 - mean * mean).max(0.0);
    (mean, var.sqrt() / mean, secs)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let width = arg(&args, "--width").unwrap_or(64) as u32;
    let photons = arg(&args, "--photons").unwrap_or(50_000);
    let iterations = arg(&args, "--iterations").unwrap_or(128) as u32;
    let render = |mode: &str, seed: u64| {
        let (desc, scene) = scene(mode, width);
        let mut film = Film::new(&desc.film);
        let t = Instant::now();
        let s = settings(iterations, photons, seed);
        render_sppm(&scene, &s, 0..iterations, &mut film, &|_| {}, &|| false);
        (pixels(&film), t.elapsed().as_secs_f64())
    };
    let (reference, t_ref) = render("yield", 99);
    let (yield2, t_yield) = render("yield", 98);
    let (paper, t_paper) = render("paper", 98);
    println!(
        "images, {iterations} iterations x {photons} photons, {width}x{width}, fixed radius: relative RMS against \
         a default-mode render of another seed: default {:.4} ({t_yield:.1} s), paper {:.4} ({t_paper:.1} s); \
         reference {t_ref:.1} s",
        rms(&yield2, &reference),
        rms(&paper, &reference)
    );
    let n = 2_000_000;
    for mode in ["yield", "paper"] {
        let (_, scene) = scene(mode, width);
        let (mean, rel_sd, secs) = emission_variance(&scene, n);
        // Photons (and seconds) for a 1 % relative standard error of the emitted power.
        let need = (rel_sd / 0.01).powi(2);
        println!(
            "emission, {mode:<5}: power {mean:.5e}, relative sd per photon {rel_sd:.4}, {:.1} ns per photon; \
             1 % error needs {need:.0} photons, {:.3} ms",
            secs * 1e9,
            need * secs * 1e3
        );
    }
}
