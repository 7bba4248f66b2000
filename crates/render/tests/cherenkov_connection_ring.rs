//! The ring of scenes/ring.pbrt rendered three ways agrees: the path tracer (which reaches the light
//! only by connecting to the cones), SPPM with photons only and SPPM with the connection for the
//! direct light and photons for the rest (`"string cherenkovestimator" "both"`): ring radius within
//! 0.5 %, ring power within 2 % (in water of constant index). And a Cherenkov-lit point whose direct light the connection gives
//! receives no photons' first hits (nothing counted twice): SPPM with the connection alone and with
//! both see the same ring here, where all light on the screen is direct.

mod common;
use cherenkov_film::Image;
use cherenkov_render::integrator::sppm::CherenkovEstimator;
use common::*;

const RES: u32 = 48;

fn ring() -> cherenkov_render::scene::RenderScene {
    let text = std::fs::read_to_string(repo_root().join("scenes/ring.pbrt")).unwrap();
    // A constant index and 20 cm of track: the ring is the same at every wavelength and a few
    // pixels wide, so that a few samples per pixel measure its power (the shipped ring, 1 cm of
    // track in dispersive water, is lit in each pixel by a narrow band of wavelengths and a sliver
    // of its area only; docs/validation.md has its long runs).
    let text = text
        .replace("[ 128 ]", &format!("[ {RES} ]"))
        .replace(
            "\"float maxlength\" [ 0.01 ]",
            "\"float maxlength\" [ 0.2 ]",
        )
        .replace("\"spectrum eta\" \"water\"", "\"float eta\" [ 1.33 ]");
    build(&scene_from_str(&text, &repo_root().join("scenes")))
}

/// (power: the sum of luminance over the image, radius: the luminance-weighted mean screen radius).
fn power_and_radius(img: &Image) -> (f64, f64) {
    let (mut power, mut moment) = (0.0, 0.0);
    let s = 2.4 / RES as f64;
    for y in 0..img.height {
        for x in 0..img.width {
            let v = lum(img.pixels[(y * img.width + x) as usize]).max(0.0);
            let r = (-1.2 + s * (x as f64 + 0.5)).hypot(-1.2 + s * (y as f64 + 0.5));
            power += v;
            moment += v * r;
        }
    }
    (power, moment / power)
}

fn sppm_ring(estimator: CherenkovEstimator, iterations: u32) -> (f64, f64) {
    let scene = ring();
    let mut s = sppm_settings(iterations, 40_000, 0.03, 2, 1);
    s.cherenkov = estimator;
    power_and_radius(&sppm(&scene, &s))
}

#[test]
fn path_tracer_and_sppm_rings_agree() {
    let scene = ring();
    let (p_path, r_path) = power_and_radius(&path(&scene, 16, 2, 1));
    assert!(p_path > 0.0, "the path tracer renders the ring");
    for (estimator, iterations) in [
        (CherenkovEstimator::Photons, 16),
        (CherenkovEstimator::Both, 16),
        (CherenkovEstimator::Connection, 16),
    ] {
        let (p, r) = sppm_ring(estimator, iterations);
        let (dp, dr) = (p / p_path - 1.0, r / r_path - 1.0);
        println!(
            "{}: power {p:.5e} vs path {p_path:.5e} ({:+.2} %), radius {r:.4} vs {r_path:.4} ({:+.3} %)",
            estimator.name(),
            100.0 * dp,
            100.0 * dr
        );
        assert!(
            dp.abs() < 0.02,
            "{}: power {p} path {p_path}",
            estimator.name()
        );
        assert!(
            dr.abs() < 0.005,
            "{}: radius {r} path {r_path}",
            estimator.name()
        );
    }
}

/// A diffuse room inside a block of water, lit by a short beam: light bounces between the walls, so
/// photons carry much of it, and the direct part must not be counted by both the connection and the
/// photons' first hits.
const ROOM: &str = r#"
Film "rgb" "integer xresolution" [ 24 ] "integer yresolution" [ 24 ]
LookAt 0 0 -0.9  0 0 1  0 1 0
Camera "perspective" "float fov" [ 90 ]
WorldBegin
LightSource "cherenkov" "point3 from" [ 0 -0.2 -0.3 ] "point3 to" [ 0.3 0.2 1 ] "float maxlength" [ 0.05 ]
    "integer particles" [ 8 ] "float rate" [ 1e18 ] "string transport" "straight"
AttributeBegin
    Material "diffuse" "rgb reflectance" [ 0.6 0.6 0.6 ]
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
    "point3 P" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
AttributeEnd
AttributeBegin
    Material "dielectric" "spectrum eta" "water"
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
    "point3 P" [ -2 -2 -2  2 -2 -2  2 2 -2  -2 2 -2  -2 -2 2  2 -2 2  2 2 2  -2 2 2 ]
AttributeEnd
"#;

fn mean(img: &Image) -> f64 {
    img.pixels.iter().map(|&p| lum(p)).sum::<f64>() / img.pixels.len() as f64
}

#[test]
fn the_connection_and_photons_count_the_direct_light_once() {
    let scene = build(&scene_from_str(ROOM, std::path::Path::new(".")));
    // The connection's estimate near the track varies by +-10 % from seed to seed at this size, so
    // the estimators are compared over four seeds.
    let render = |e: CherenkovEstimator| {
        let total: f64 = (2..6u64)
            .map(|seed| {
                let mut s = sppm_settings(16, 30_000, 0.1, 4, seed);
                s.cherenkov = e;
                mean(&sppm(&scene, &s))
            })
            .sum();
        total / 4.0
    };
    let photons = render(CherenkovEstimator::Photons);
    let both = render(CherenkovEstimator::Both);
    let direct = render(CherenkovEstimator::Connection);
    println!("room: photons {photons:.5e}, both {both:.5e}, connection only {direct:.5e}");
    // The direct light is a good part of the image, and both estimators agree on the whole.
    assert!(
        direct > 0.2 * both && direct < 0.9 * both,
        "{direct} {both}"
    );
    assert!((both / photons - 1.0).abs() < 0.03, "{both} {photons}");
}

#[test]
fn sppm_with_the_connection_is_deterministic_and_its_iterations_merge() {
    use cherenkov_film::Film;
    use cherenkov_render::integrator::sppm::render_sppm;
    let scene = build(&scene_from_str(ROOM, std::path::Path::new(".")));
    let with_threads = |n: usize, f: &(dyn Fn() -> Image + Sync)| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("pool")
            .install(f)
    };
    let bits = |img: &Image| -> Vec<u32> {
        img.pixels
            .iter()
            .flat_map(|p| p.map(f32::to_bits))
            .collect()
    };
    for e in [CherenkovEstimator::Both, CherenkovEstimator::Connection] {
        let mut s = sppm_settings(4, 8_000, 0.1, 4, 3);
        s.cherenkov = e;
        let a = with_threads(1, &|| sppm(&scene, &s));
        let b = with_threads(2, &|| sppm(&scene, &s));
        assert_eq!(bits(&a), bits(&b), "{}", e.name());
        let mut first = Film::new(&scene.film);
        let mut second = Film::new(&scene.film);
        render_sppm(&scene, &s, 0..1, &mut first, &|_| {}, &|| false);
        render_sppm(&scene, &s, 1..4, &mut second, &|_| {}, &|| false);
        first.merge(&second);
        for (p, q) in a.pixels.iter().zip(&first.image(0.0).pixels) {
            for c in 0..3 {
                assert!(
                    (p[c] - q[c]).abs() <= 1e-6 * p[c].abs().max(1e-6),
                    "{}: {p:?} vs {q:?}",
                    e.name()
                );
            }
        }
    }
}
