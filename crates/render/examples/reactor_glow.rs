//! The colour of the reactor's glow (docs/cherenkov-light.md, "The reactor's colour"): renders
//! scenes/reactor.pbrt twice, through its water (the participating medium `pool`) and bare (the same
//! scene with the water a plain dielectric: refraction, no absorption or scattering), prints the CIE
//! xy chromaticity of the mean of the core region of each beside that of the Frank-Tamm spectrum, and
//! writes the two side by side (bare left, through water right) as one PNG.
//!
//! `cargo run --release -p cherenkov-render --example reactor_glow -- [--width 128] [--iterations 32]
//! [--photons 100000] [--out docs/cherenkov-reactor-water.png] [SCENE]`
//!
//! The core region is the brightest tenth of the pixels of the render through water (the core and the
//! water glowing above it); the bare render is measured over the same pixels.

use cherenkov_film::Image;
use cherenkov_physics::water_optics::absorption_per_m;
use cherenkov_physics::{Particle, RefractiveIndex};
use cherenkov_render::scene::RenderScene;
use cherenkov_render::settings::{render, Overrides, RenderSettings};
use cherenkov_shading::spectrum::{cie_xyz, linear_srgb_to_xyz};
use std::path::{Path, PathBuf};

fn xy(xyz: [f64; 3]) -> [f64; 2] {
    let s = xyz[0] + xyz[1] + xyz[2];
    [xyz[0] / s, xyz[1] / s]
}

/// CIE xy of the Frank-Tamm power spectrum (1 - 1/(beta n)^2) / lambda^3 in water over 360-830 nm,
/// times the transmittance of `depth_m` of pure water.
fn frank_tamm_xy(beta: f64, depth_m: f64) -> [f64; 2] {
    let water = RefractiveIndex::named("water").expect("water");
    let mut xyz = [0.0f64; 3];
    for i in 0..4700 {
        let lambda = 360.0 + (i as f64 + 0.5) * 0.1;
        let n = water.n(lambda);
        let s = (1.0 - 1.0 / (beta * beta * n * n)).max(0.0) / lambda.powi(3)
            * (-absorption_per_m(lambda) * depth_m).exp();
        let c = cie_xyz(lambda as f32);
        for k in 0..3 {
            xyz[k] += c[k] as f64 * s;
        }
    }
    xy(xyz)
}

fn render_text(text: &str, base: &Path, width: u32, iterations: u32, photons: u64) -> Image {
    let mut desc = cherenkov_scene::parse_str(text, "reactor.pbrt", base).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    });
    let h = (desc.film.y_resolution as f64 * width as f64 / desc.film.x_resolution as f64)
        .round()
        .max(1.0) as u32;
    desc.film.x_resolution = width;
    desc.film.y_resolution = h;
    let scene = RenderScene::build(&desc).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    });
    let overrides = Overrides {
        iterations: Some(iterations),
        photons: Some(photons),
        ..Default::default()
    };
    let settings = RenderSettings::from_scene(&desc, &overrides).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1)
    });
    let (film, _) = render(&scene, &settings, &|_| {}, &|| false).unwrap_or_else(|e| panic!("{e}"));
    film.image(0.0)
}

fn mean_xyz(img: &Image, region: &[usize]) -> [f64; 3] {
    let mut m = [0.0f64; 3];
    for &i in region {
        let c = linear_srgb_to_xyz(img.pixels[i]);
        for k in 0..3 {
            m[k] += c[k] as f64 / region.len() as f64;
        }
    }
    m
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut args = std::env::args().skip(1);
    let (mut width, mut iterations, mut photons) = (128u32, 32u32, 100_000u64);
    let mut out = root.join("docs/cherenkov-reactor-water.png");
    let mut scene = root.join("scenes/reactor.pbrt");
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> String {
            args.next()
                .unwrap_or_else(|| panic!("{name} needs a value"))
        };
        match a.as_str() {
            "--width" => width = value("--width").parse().expect("a number"),
            "--iterations" => iterations = value("--iterations").parse().expect("a number"),
            "--photons" => photons = value("--photons").parse().expect("a number"),
            "--out" => out = PathBuf::from(value("--out")),
            _ => scene = PathBuf::from(a),
        }
    }
    let text = std::fs::read_to_string(&scene).unwrap_or_else(|e| {
        eprintln!("{}: {e}", scene.display());
        std::process::exit(1)
    });
    let base = scene.parent().unwrap_or(Path::new("."));
    let interior = "\"string interior\" \"pool\" ";
    if !text.contains(interior) {
        eprintln!(
            "{}: no water medium ({interior}) to take out",
            scene.display()
        );
        std::process::exit(1);
    }
    let water = render_text(&text, base, width, iterations, photons);
    let bare = render_text(
        &text.replace(interior, ""),
        base,
        width,
        iterations,
        photons,
    );
    // The core region: the brightest tenth of the pixels through water.
    let lum = |p: &[f32; 3]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let mut order: Vec<usize> = (0..water.pixels.len()).collect();
    order.sort_by(|&a, &b| lum(&water.pixels[b]).total_cmp(&lum(&water.pixels[a])));
    let region = &order[..(order.len() / 10).max(1)];
    let (w, b) = (mean_xyz(&water, region), mean_xyz(&bare, region));
    let mean_mev = 1.2082;
    let beta = Particle::ELECTRON.beta_at(mean_mev);
    let ft = frank_tamm_xy(beta, 0.0);
    let ft_water = frank_tamm_xy(beta, 6.3);
    println!(
        "core glow (brightest 10 % of {} pixels, {width} px wide, {iterations} x {photons} photons):",
        water.pixels.len()
    );
    println!(
        "  through water: x {:.4} y {:.4} (Y {:.4e})",
        xy(w)[0],
        xy(w)[1],
        w[1]
    );
    println!(
        "  bare:          x {:.4} y {:.4} (Y {:.4e})",
        xy(b)[0],
        xy(b)[1],
        b[1]
    );
    println!(
        "  Frank-Tamm spectrum (beta {beta:.4}, {mean_mev} MeV): x {:.4} y {:.4}; after 6.3 m of pure water: x {:.4} y {:.4}",
        ft[0], ft[1], ft_water[0], ft_water[1]
    );
    // Side by side: bare left, through water right.
    let mut both = Image::new(water.width * 2, water.height);
    for y in 0..water.height {
        for x in 0..water.width {
            let i = (y * water.width + x) as usize;
            let row = (y * both.width) as usize;
            both.pixels[row + x as usize] = bare.pixels[i];
            both.pixels[row + (water.width + x) as usize] = water.pixels[i];
        }
    }
    match cherenkov_film::output::png_file::write_png(&out, &both, 0.0) {
        Ok(()) => println!("wrote {}", out.display()),
        Err(e) => {
            eprintln!("{}: {e}", out.display());
            std::process::exit(1)
        }
    }
}
