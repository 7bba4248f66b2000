//! Measurements of the connection to the Cherenkov cone (docs/validation.md, "Connecting to the
//! cone"; docs/cherenkov-light.md):
//!
//! 1. The ring (scenes/ring.pbrt): a long path-traced reference, then SPPM with photons only and SPPM
//!    with the connection (`both`) at equal time, their relative RMS error against the reference.
//! 2. The shipped Cherenkov scenes at a small resolution: SPPM photons only vs both at equal time,
//!    iterations done and noise (two seeds: RMS of the difference / sqrt 2, over the mean), and the
//!    path tracer's mean against SPPM's.
//!
//! `cargo run --release -p cherenkov-render --example cherenkov_connection [SECONDS] [RES] [ring|scenes]`
//! [SCENE] (default 10 s per render, 96 pixels, both parts, every scene; the reference takes 6 x SECONDS).

use cherenkov_film::Image;
use cherenkov_render::integrator::sppm::CherenkovEstimator;
use cherenkov_render::scene::RenderScene;
use cherenkov_render::settings::{render, Overrides, RenderSettings, RenderStats};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn lum(p: [f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

fn load(path: &Path, res: u32) -> (cherenkov_scene::Scene, RenderScene) {
    let mut desc = cherenkov_scene::parse_file(path).expect("scene parses");
    desc.film.x_resolution = res;
    desc.film.y_resolution = res;
    let scene = RenderScene::build(&desc).expect("scene builds");
    (desc, scene)
}

/// Renders and returns (image, seconds, iterations or spp done).
fn run(desc: &cherenkov_scene::Scene, scene: &RenderScene, o: &Overrides) -> (Image, f64, u32) {
    let settings = RenderSettings::from_scene(desc, o).expect("settings");
    let t = Instant::now();
    let (film, stats) = render(scene, &settings, &|_| {}, &|| false).expect("render");
    let done = match stats {
        RenderStats::Path { spp_done, .. } => spp_done,
        RenderStats::Sppm(s) => s.iterations.len() as u32,
    };
    (film.image(0.0), t.elapsed().as_secs_f64(), done)
}

fn mean(img: &Image) -> f64 {
    img.pixels.iter().map(|&p| lum(p)).sum::<f64>() / img.pixels.len() as f64
}

/// Relative RMS difference of luminance: sqrt(mean((a - b)^2)) / mean(b).
fn rel_rms(a: &Image, b: &Image) -> f64 {
    let n = a.pixels.len() as f64;
    let s: f64 = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .map(|(&x, &y)| (lum(x) - lum(y)).powi(2))
        .sum();
    (s / n).sqrt() / mean(b)
}

fn sppm(estimator: CherenkovEstimator, seconds: f64, seed: u64) -> Overrides {
    Overrides {
        integrator: Some("sppm".into()),
        iterations: Some(100_000),
        time_limit: Some(Duration::from_secs_f64(seconds)),
        seed: Some(seed),
        cherenkov: Some(estimator),
        ..Default::default()
    }
}

/// `converge SCENE ITERATIONS RES [RADIUS]`: photons only, both and the connection alone with the same
/// iterations, their means.
fn converge(args: &[String]) {
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let name = &args[2];
    let iterations: u32 = args[3].parse().expect("iterations");
    let res: u32 = args[4].parse().expect("resolution");
    let radius: Option<f32> = args.get(5).and_then(|r| r.parse().ok());
    let (desc, scene) = load(&scenes.join(format!("{name}.pbrt")), res);
    let mut images = Vec::new();
    for e in [
        CherenkovEstimator::Photons,
        CherenkovEstimator::Both,
        CherenkovEstimator::Connection,
    ] {
        let o = Overrides {
            integrator: Some("sppm".into()),
            iterations: Some(iterations),
            cherenkov: Some(e),
            seed: Some(1),
            radius,
            ..Default::default()
        };
        let (img, t, _) = run(&desc, &scene, &o);
        println!(
            "{name} {}: {iterations} iterations in {t:.1} s, mean {:.5e}",
            e.name(),
            mean(&img)
        );
        images.push(img);
    }
    println!(
        "{name}: both / photons = {:.4}, relative RMS difference {:.4}",
        mean(&images[1]) / mean(&images[0]),
        rel_rms(&images[1], &images[0])
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("converge") {
        converge(&args);
        return;
    }
    let seconds: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let res: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(96);
    let scenes = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let part = args.get(3).map(String::as_str);
    if part != Some("scenes") {
        ring(&scenes, seconds, res);
    }
    if part != Some("ring") {
        shipped(&scenes, seconds, res, args.get(4).map(String::as_str));
    }
}

/// Part 1: the ring against a long path-traced reference.
fn ring(scenes: &Path, seconds: f64, res: u32) {
    let (desc, scene) = load(&scenes.join("ring.pbrt"), res);
    let reference = Overrides {
        integrator: Some("path".into()),
        spp: Some(1 << 20),
        time_limit: Some(Duration::from_secs_f64(6.0 * seconds)),
        seed: Some(99),
        ..Default::default()
    };
    let (refimg, t, spp) = run(&desc, &scene, &reference);
    println!(
        "ring reference: path tracer {spp} spp in {t:.1} s, mean {:.5e}",
        mean(&refimg)
    );
    let mut errors = Vec::new();
    for e in [CherenkovEstimator::Photons, CherenkovEstimator::Both] {
        let (img, t, it) = run(&desc, &scene, &sppm(e, seconds, 1));
        let err = rel_rms(&img, &refimg);
        println!(
            "ring sppm {:>10}: {it} iterations in {t:.1} s, mean {:.5e} ({:+.2} % of the reference), \
             relative RMS error {err:.4}",
            e.name(),
            mean(&img),
            100.0 * (mean(&img) / mean(&refimg) - 1.0)
        );
        errors.push(err);
    }
    println!(
        "ring: photons' error / both's error at equal time = {:.1}",
        errors[0] / errors[1]
    );
}

/// Part 2: the shipped Cherenkov scenes.
fn shipped(scenes: &Path, seconds: f64, res: u32, only: Option<&str>) {
    for name in [
        "cornell-beam",
        "cornell-cylinders",
        "reactor",
        "water-shower",
        "track-file",
    ] {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        let (desc, scene) = load(&scenes.join(format!("{name}.pbrt")), res);
        let mut means = Vec::new();
        for e in [CherenkovEstimator::Photons, CherenkovEstimator::Both] {
            let (a, t, it) = run(&desc, &scene, &sppm(e, seconds, 1));
            let (b, _, _) = run(&desc, &scene, &sppm(e, seconds, 2));
            let noise = rel_rms(&a, &b) / std::f64::consts::SQRT_2;
            let m = 0.5 * (mean(&a) + mean(&b));
            println!(
                "{name:>18} sppm {:>10}: {it} iterations in {t:.1} s ({:.3} s each), mean {m:.4e}, \
                 relative noise {noise:.4}",
                e.name(),
                t / it.max(1) as f64
            );
            means.push(m);
        }
        let path = Overrides {
            integrator: Some("path".into()),
            spp: Some(1 << 20),
            time_limit: Some(Duration::from_secs_f64(seconds)),
            seed: Some(1),
            ..Default::default()
        };
        let (img, t, spp) = run(&desc, &scene, &path);
        println!(
            "{name:>18} path tracer: {spp} spp in {t:.1} s, mean {:.4e} = {:.3} x SPPM's (photons)",
            mean(&img),
            mean(&img) / means[0]
        );
    }
}
