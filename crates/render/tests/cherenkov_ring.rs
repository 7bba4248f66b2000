//! The Cherenkov ring of scenes/ring.pbrt: a short beam in a medium and a screen at distance d show a
//! ring of radius d tan(theta), for two media and two particle energies (from photon-screen hits), in the
//! renderer's image (SPPM), with the outer edge bluer than the inner one in dispersive water; below
//! threshold the image is black, except in the paper's mode (isotropic subluminal emission).

use cherenkov_core::math::Vec2;
use cherenkov_core::rng::Pcg32;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_film::Film;
use cherenkov_physics::{Particle, RefractiveIndex};
use cherenkov_render::integrator::sppm::{render_sppm, RadiusUpdate, SppmSettings};
use cherenkov_render::light::Light;
use cherenkov_render::scene::RenderScene;
use std::path::Path;

/// The index parameter of ring.pbrt's water.
const WATER: &str = "\"spectrum eta\" \"water\"";

/// Distance from the beam's midpoint to the screen, m.
const D: f64 = 0.995;

fn ring_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/ring.pbrt");
    std::fs::read_to_string(path).expect("scenes/ring.pbrt")
}

/// ring.pbrt with `energy` MeV, the water's index parameter replaced by `eta`, extra light
/// parameters and a small film.
fn ring_scene(
    energy: f64,
    eta: &str,
    extra: &str,
    res: u32,
) -> (cherenkov_scene::Scene, RenderScene) {
    let text = ring_text()
        .replace(
            "\"float energy\" [ 2 ]",
            &format!("\"float energy\" [ {energy} ] {extra}"),
        )
        .replace("\"spectrum eta\" \"water\"", eta)
        .replace("[ 128 ]", &format!("[ {res} ]"));
    let desc = cherenkov_scene::parse_str(&text, "ring.pbrt", Path::new(".")).unwrap();
    let scene = RenderScene::build(&desc).unwrap();
    (desc, scene)
}

/// Mean radius on the screen (z = 1) of photons of wavelength `lambda` traced straight from the light.
fn hit_radius(scene: &RenderScene, lambda: f32) -> f64 {
    let Light::Cherenkov(light) = &scene.lights[0] else {
        panic!("a Cherenkov light");
    };
    let w = SampledWavelengths {
        lambda: [lambda; 4],
        pdf: [1.0; 4],
    };
    let mut rng = Pcg32::new(7, 1);
    let (mut sum, mut n) = (0.0, 0);
    for _ in 0..4000 {
        let u1 = Vec2::new(rng.next_f32(), rng.next_f32());
        let u2 = Vec2::new(rng.next_f32(), rng.next_f32());
        let le = light.sample_le(u1, u2, &w).expect("a photon");
        let hit = scene.geometry.intersect(&le.ray).expect("the screen");
        assert!((hit.p.z - 1.0).abs() < 1e-4, "{}", hit.p);
        sum += (hit.p.x as f64).hypot(hit.p.y as f64);
        n += 1;
    }
    sum / n as f64
}

fn tan_theta(energy: f64, n: f64) -> f64 {
    let beta = Particle::ELECTRON.at_kinetic_energy(energy).unwrap().beta;
    (1.0 / (beta * n)).acos().tan()
}

#[test]
fn photon_hits_make_a_ring_of_radius_d_tan_theta() {
    let water = RefractiveIndex::named("water").unwrap();
    for energy in [2.0, 1.0] {
        for (eta, n550) in [(WATER, water.n(550.0)), ("\"float eta\" [ 1.5 ]", 1.5)] {
            let (_, scene) = ring_scene(energy, eta, "", 16);
            let r = hit_radius(&scene, 550.0);
            let want = D * tan_theta(energy, n550);
            println!("E = {energy} MeV, eta {eta}: ring radius {r:.5} m, d tan(theta) {want:.5} m");
            assert!(((r - want) / want).abs() < 0.02, "{r} {want}");
        }
    }
    let (_, scene) = ring_scene(2.0, WATER, "", 16);
    let (blue, red) = (hit_radius(&scene, 420.0), hit_radius(&scene, 680.0));
    println!("water: blue ring {blue:.5} m, red ring {red:.5} m");
    assert!(blue > red + 0.01);
}

/// An SPPM render of the scene: linear sRGB pixels and the film's width.
fn render(
    desc: &cherenkov_scene::Scene,
    scene: &RenderScene,
    iterations: u32,
) -> (Vec<[f32; 3]>, u32) {
    let settings = SppmSettings {
        iterations,
        photons_per_iteration: 60_000,
        radius: Some(0.02),
        alpha: 2.0 / 3.0,
        max_depth: 2,
        seed: 1,
        radius_update: RadiusUpdate::Global,
        time_limit: None,
        cherenkov: Default::default(),
        cherenkov_direct: true,
    };
    let mut film = Film::new(&desc.film);
    render_sppm(scene, &settings, 0..iterations, &mut film, &|_| {}, &|| {
        false
    });
    let image = film.image(1.0);
    let (w, h) = (desc.film.x_resolution, desc.film.y_resolution);
    let pixels = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| image.get(x, y).unwrap())
        .collect();
    (pixels, w)
}

/// Screen radius of pixel i of a `w` x `w` image of the window [-1.2, 1.2]^2.
fn pixel_radius(i: usize, w: u32) -> f64 {
    let (x, y) = ((i as u32 % w) as f64, (i as u32 / w) as f64);
    let s = 2.4 / w as f64;
    (-1.2 + s * (x + 0.5)).hypot(-1.2 + s * (y + 0.5))
}

/// Weighted mean radius of the pixels whose `weight` exceeds a quarter of the largest.
fn centroid(pixels: &[[f32; 3]], w: u32, weight: impl Fn(&[f32; 3]) -> f64) -> f64 {
    let top = pixels.iter().map(&weight).fold(0.0, f64::max);
    let (mut s, mut n) = (0.0, 0.0);
    for (i, p) in pixels.iter().enumerate() {
        let v = weight(p);
        if v > 0.25 * top {
            s += v * pixel_radius(i, w);
            n += v;
        }
    }
    s / n
}

#[test]
fn the_rendered_ring_has_radius_d_tan_theta_and_a_bluer_outer_edge() {
    let lum = |p: &[f32; 3]| (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]).max(0.0) as f64;
    let n_water = RefractiveIndex::named("water").unwrap().n(550.0);
    for energy in [2.0, 1.0] {
        for (eta, n) in [(WATER, n_water), ("\"float eta\" [ 1.5 ]", 1.5)] {
            let (desc, scene) = ring_scene(energy, eta, "", 96);
            let (pixels, w) = render(&desc, &scene, 3);
            let r = centroid(&pixels, w, lum);
            let want = D * tan_theta(energy, n);
            println!(
                "E = {energy} MeV, {eta}: image ring radius {r:.4} m, d tan theta {want:.4} m"
            );
            assert!(((r - want) / want).abs() < 0.02, "{r} {want}");
            if eta == WATER && energy == 2.0 {
                let blue = centroid(&pixels, w, |p| p[2].max(0.0) as f64);
                let red = centroid(&pixels, w, |p| p[0].max(0.0) as f64);
                println!("  blue-weighted radius {blue:.4} m, red-weighted {red:.4} m");
                assert!(blue > red, "{blue} {red}");
            }
        }
    }
}

#[test]
fn below_threshold_is_black_except_in_paper_mode() {
    let (desc, scene) = ring_scene(0.2, WATER, "", 24);
    let (pixels, _) = render(&desc, &scene, 1);
    assert!(pixels.iter().all(|p| p.iter().all(|&v| v == 0.0)));
    let (desc, scene) = ring_scene(0.2, WATER, "\"string sampling\" \"paper\"", 24);
    let (pixels, _) = render(&desc, &scene, 1);
    let sum: f64 = pixels
        .iter()
        .map(|p| p[0] as f64 + p[1] as f64 + p[2] as f64)
        .sum();
    assert!(sum > 0.0, "{sum}");
}
