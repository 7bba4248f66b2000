//! The Cherenkov light emits what Frank and Tamm say: for a beam through nested dielectrics (a glass
//! prism inside a water box) the tracks find their media, starting media included, and the light's photon
//! flux equals rate x the photons per track computed here independently of the physics crate: the
//! closed form 2 pi alpha z^2 (1/lambda1 - 1/lambda2)(1 - 1/(beta n)^2) per length for constant
//! indices, and a numerical integral of the Frank-Tamm spectrum over the band for dispersive ones
//! (the media's n(lambda) is the only input taken from the physics crate), to 0.1 %.

use cherenkov_core::math::Vec2;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_physics::{Particle, RefractiveIndex};
use cherenkov_render::cherenkov::CherenkovLight;
use cherenkov_render::light::{Light, LightSampler};
use cherenkov_render::scene::RenderScene;
use std::f64::consts::PI;
use std::path::Path;

/// Sides of the glass prism (a closed polygonal cylinder along z, radius R to its vertices).
const SIDES: usize = 48;
const R: f64 = 0.3;

/// A closed prism of `SIDES` sides around the z axis, |z| <= 0.5, vertices at half-step angles so the x
/// axis meets the middle of two faces.
fn prism() -> String {
    let mut p = Vec::new();
    for k in 0..SIDES {
        let a = 2.0 * PI * (k as f64 + 0.5) / SIDES as f64;
        for z in [-0.5, 0.5] {
            p.push(format!("{} {} {z}", R * a.cos(), R * a.sin()));
        }
    }
    p.push("0 0 -0.5".into());
    p.push("0 0 0.5".into());
    let (c0, c1) = (2 * SIDES, 2 * SIDES + 1);
    let mut idx = Vec::new();
    for k in 0..SIDES {
        let (a0, a1) = (2 * k, 2 * k + 1);
        let (b0, b1) = (2 * ((k + 1) % SIDES), 2 * ((k + 1) % SIDES) + 1);
        idx.extend([a0, b0, b1, a0, b1, a1, c0, b0, a0, c1, a1, b1]);
    }
    let idx: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
    format!(
        "Shape \"trianglemesh\" \"integer indices\" [ {} ] \"point3 P\" [ {} ]",
        idx.join(" "),
        p.join(" ")
    )
}

fn water_box() -> &'static str {
    "Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
     \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]"
}

/// The scene: water box, glass prism, one beam along +x from `from_x` with `extra` parameters.
fn scene(from_x: f64, extra: &str) -> RenderScene {
    scene_with(
        from_x,
        extra,
        "\"spectrum eta\" \"water\"",
        "\"spectrum eta\" \"glass-BK7\"",
    )
}

/// The scene with the box's and the prism's index parameters `box_eta` and `prism_eta`.
fn scene_with(from_x: f64, extra: &str, box_eta: &str, prism_eta: &str) -> RenderScene {
    let text = format!(
        "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
         Camera \"perspective\"
         WorldBegin
         LightSource \"cherenkov\" \"float energy\" [ 2 ] \"point3 from\" [ {from_x} 0 0 ]
             \"point3 to\" [ 1 0 0 ] \"integer particles\" [ 10 ] \"float rate\" [ 1e9 ] {extra}
         AttributeBegin Material \"dielectric\" {box_eta} {} AttributeEnd
         AttributeBegin Material \"dielectric\" {prism_eta} {} AttributeEnd",
        water_box(),
        prism()
    );
    let desc = cherenkov_scene::parse_str(&text, "flux.pbrt", Path::new(".")).unwrap();
    RenderScene::build(&desc).unwrap()
}

fn cherenkov(scene: &RenderScene) -> &CherenkovLight {
    match &scene.lights[0] {
        Light::Cherenkov(c) => c,
        _ => panic!("the scene's light is a Cherenkov light"),
    }
}

/// Fine-structure constant (CODATA 2018).
const ALPHA: f64 = 7.297_352_569_3e-3;
/// The band, nm.
const BAND: (f64, f64) = (360.0, 830.0);

/// Beta of a 2 MeV electron, from its mass (CODATA 2018, 0.51099895 MeV).
fn beta() -> f64 {
    let gamma: f64 = 1.0 + 2.0 / 0.510_998_95;
    (1.0 - 1.0 / (gamma * gamma)).sqrt()
}

/// Frank-Tamm photons per cm over the band for a constant index: the closed form
/// 2 pi alpha (1/lambda1 - 1/lambda2)(1 - 1/(beta n)^2), lambda in cm.
fn closed_form_per_cm(n: f64) -> f64 {
    let (l1, l2) = (BAND.0 * 1e-7, BAND.1 * 1e-7);
    2.0 * PI * ALPHA * (1.0 / l1 - 1.0 / l2) * (1.0 - 1.0 / (beta() * n).powi(2)).max(0.0)
}

/// Frank-Tamm photons per cm over the band for a dispersive index: composite Gauss-Legendre (3 points
/// per 1 nm panel) of 2 pi alpha (1 - 1/(beta n(lambda))^2) / lambda^2 where it is positive.
fn integral_per_cm(index: &RefractiveIndex) -> f64 {
    let nodes = [
        (-0.774_596_669_241_483_4, 5.0 / 9.0),
        (0.0, 8.0 / 9.0),
        (0.774_596_669_241_483_4, 5.0 / 9.0),
    ];
    let panels = (BAND.1 - BAND.0) as usize;
    let mut s = 0.0;
    for k in 0..panels {
        let mid = BAND.0 + k as f64 + 0.5;
        for (x, w) in nodes {
            let lambda = mid + 0.5 * x;
            let l_cm = lambda * 1e-7;
            let f = (1.0 - 1.0 / (beta() * index.n(lambda)).powi(2)).max(0.0);
            // d lambda in nm is 1e-7 cm.
            s += 0.5 * w * 2.0 * PI * ALPHA * f / (l_cm * l_cm) * 1e-7;
        }
    }
    s
}

/// Photons per second expected for `water_cm` of water and `glass_cm` of glass per track.
fn expected(water_cm: f64, glass_cm: f64) -> f64 {
    let w = RefractiveIndex::named("water").unwrap();
    let g = RefractiveIndex::named("glass-BK7").unwrap();
    1e9 * (integral_per_cm(&w) * water_cm + integral_per_cm(&g) * glass_cm)
}

/// The light's photon flux over 360-830 nm: Simpson's rule over its spectral photon rate.
fn integrated(light: &CherenkovLight) -> f64 {
    let (a, b, n) = (360.0, 830.0, 2000);
    let h = (b - a) / n as f64;
    let mut s = light.spectral_photon_rate(a) + light.spectral_photon_rate(b);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        s += w * light.spectral_photon_rate(a + h * i as f64);
    }
    s * h / 3.0
}

#[test]
fn flux_equals_rate_times_frank_tamm_photons_through_nested_dielectrics() {
    let chord = 2.0 * R * (PI / SIDES as f64).cos();
    // From inside the water (the starting medium is found by the tracker) through the glass and out.
    let s = scene(-0.9, "");
    let light = cherenkov(&s);
    let report = light.report();
    let want = expected((1.9 - chord) * 100.0, chord * 100.0);
    let got = integrated(light);
    println!(
        "flux {got:.6e} photons/s, Frank-Tamm integral {want:.6e}, report {:.6e}, relative {:.2e}; media {:?}",
        report.photons_per_s,
        (got - want) / want,
        report.media
    );
    assert!(((got - want) / want).abs() < 1e-3, "{got} {want}");
    assert!(((report.photons_per_s - want) / want).abs() < 1e-3);
    assert_eq!(report.tracks, 10);
    let glass_m: f64 = report
        .media
        .iter()
        .filter(|m| m.0 == "glass-BK7")
        .map(|m| m.1)
        .sum();
    assert!((glass_m - 10.0 * chord).abs() < 1e-4, "{glass_m}");
    assert!(report.superluminal_length_m > 10.0 * 1.89);

    // Starting inside the glass prism, itself inside the water.
    let s = scene(0.0, "");
    let light = cherenkov(&s);
    let want = expected((1.0 - 0.5 * chord) * 100.0, 0.5 * chord * 100.0);
    let got = integrated(light);
    assert!(((got - want) / want).abs() < 1e-3, "{got} {want}");
}

#[test]
fn flux_of_constant_indices_equals_the_closed_form() {
    let chord = 2.0 * R * (PI / SIDES as f64).cos();
    let s = scene_with(-0.9, "", "\"float eta\" [ 1.33 ]", "\"float eta\" [ 1.5 ]");
    let light = cherenkov(&s);
    let want = 1e9
        * (closed_form_per_cm(1.33) * (1.9 - chord) * 100.0
            + closed_form_per_cm(1.5) * chord * 100.0);
    let got = integrated(light);
    println!("constant indices: flux {got:.6e} photons/s, closed form {want:.6e}");
    assert!(((got - want) / want).abs() < 1e-3, "{got} {want}");
    let report = light.report().photons_per_s;
    assert!(((report - want) / want).abs() < 1e-3, "{report} {want}");
    // The numerical integral used for dispersive media agrees with the closed form.
    let flat = RefractiveIndex::Constant(1.33);
    let (a, b) = (integral_per_cm(&flat), closed_form_per_cm(1.33));
    assert!(((a - b) / b).abs() < 1e-6, "{a} {b}");
}

#[test]
fn every_photon_carries_the_spectral_power_and_the_cone_angle() {
    let s = scene(-0.9, "\"float scale\" [ 3 ]");
    let light = cherenkov(&s);
    let beta = Particle::ELECTRON.at_kinetic_energy(2.0).unwrap().beta;
    let water = RefractiveIndex::named("water").unwrap();
    let glass = RefractiveIndex::named("glass-BK7").unwrap();
    for (i, u) in [0.1f32, 0.35, 0.6, 0.85].into_iter().enumerate() {
        let w = SampledWavelengths::sample_visible(u);
        let lambda = w.lambda[0] as f64;
        let p = light.spectral_power(lambda);
        assert!(p > 0.0);
        let (cw, cg) = (
            1.0 / (beta * water.n(lambda)),
            1.0 / (beta * glass.n(lambda)),
        );
        for k in 0..64 {
            let u1 = Vec2::new((k as f32 + 0.5) / 64.0, 0.37 + 0.01 * i as f32);
            let le = light.sample_le(u1, Vec2::new(0.3, 0.7), &w).expect("emits");
            assert!(((le.l[0] as f64 - p) / p).abs() < 1e-5);
            assert_eq!(le.l[1], 0.0);
            assert_eq!(le.pdf_pos * le.pdf_dir, 1.0);
            // The direction lies on the cone of the medium at the emission point.
            let cos = le.ray.d.normalize().x as f64;
            let inside_glass = le.ray.o.x.abs() < (R * (PI / SIDES as f64).cos()) as f32;
            let want = if inside_glass { cg } else { cw };
            assert!((cos - want).abs() < 1e-4, "{cos} {want} at {}", le.ray.o);
        }
    }
    // Power for light choice: the mean spectral power at the wavelengths.
    let w = SampledWavelengths::sample_visible(0.2);
    let mean: f64 = w
        .lambda
        .iter()
        .map(|&l| light.spectral_power(l as f64))
        .sum::<f64>()
        / 4.0;
    assert!(((light.power_at(&w) as f64 - mean) / mean).abs() < 1e-5);
    assert!(!s.lights[0].reachable_by_nee() && s.lights[0].emits_one_wavelength());
    // Next-event estimation never picks it; photon emission does, by its spectral power.
    assert_eq!(s.lights[0].power(&s.geometry), 0.0);
    assert!(s.lights[0].power_at(&s.geometry, &w) > 0.0);
}

#[test]
fn photon_emission_chooses_between_cherenkov_and_ordinary_lights_by_power() {
    let text = "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
         Camera \"perspective\"
         WorldBegin
         LightSource \"point\" \"rgb I\" [ 1 1 1 ] \"point3 from\" [ 0 0.5 0 ]
         LightSource \"cherenkov\" \"point3 from\" [ -0.9 0 0 ] \"point3 to\" [ 1 0 0 ] \"float rate\" [ 1e19 ]
         AttributeBegin Material \"dielectric\" \"spectrum eta\" \"water\" {box} AttributeEnd"
        .replace("{box}", water_box());
    let desc = cherenkov_scene::parse_str(&text, "mixed.pbrt", Path::new(".")).unwrap();
    let s = RenderScene::build(&desc).unwrap();
    assert!(matches!(s.lights[1], Light::Cherenkov(_)));
    let w = SampledWavelengths::sample_visible(0.4);
    let (p0, p1) = (
        s.lights[0].power_at(&s.geometry, &w),
        s.lights[1].power_at(&s.geometry, &w),
    );
    assert!(p0 > 0.0 && p1 > 0.0);
    let photons = LightSampler::for_wavelengths(&s.lights, &s.geometry, &w);
    let want = p1 / (p0 + p1);
    assert!(
        (photons.pmf(1) - want).abs() < 1e-4 * want.max(1e-3),
        "{} {want}",
        photons.pmf(1)
    );
    // Next-event estimation only ever picks the point light.
    assert_eq!(s.light_sampler.pmf(1), 0.0);
    assert_eq!(s.light_sampler.pmf(0), 1.0);
}

#[test]
fn paper_and_default_photons_agree_where_the_papers_assumptions_hold() {
    // One constant index, superluminal along the whole track: the paper's estimator and ours coincide.
    let build = |sampling: &str| {
        let text = format!(
            "Film \"rgb\" \"integer xresolution\" [ 8 ] \"integer yresolution\" [ 8 ]
             Camera \"perspective\"
             WorldBegin
             LightSource \"cherenkov\" \"point3 from\" [ -0.5 0 0 ] \"point3 to\" [ 1 0 0 ]
                 \"float maxlength\" [ 1 ] \"string sampling\" \"{sampling}\"
             AttributeBegin Material \"dielectric\" \"float eta\" [ 1.33 ] {} AttributeEnd",
            water_box()
        );
        let desc = cherenkov_scene::parse_str(&text, "paper.pbrt", Path::new(".")).unwrap();
        RenderScene::build(&desc).unwrap()
    };
    let (ours, paper) = (build("yield"), build("paper"));
    for u in [0.05f32, 0.5, 0.95] {
        let w = SampledWavelengths::sample_visible(u);
        for k in 0..16 {
            let u1 = Vec2::new((k as f32 + 0.5) / 16.0, 0.5);
            let u2 = Vec2::new(0.25, 0.75);
            let a = cherenkov(&ours).sample_le(u1, u2, &w).unwrap();
            let b = cherenkov(&paper).sample_le(u1, u2, &w).unwrap();
            let (wa, wb) = (
                a.l[0] / (a.pdf_pos * a.pdf_dir),
                b.l[0] / (b.pdf_pos * b.pdf_dir),
            );
            assert!(((wa - wb) / wa).abs() < 1e-4, "{wa} {wb}");
            assert!((a.ray.d - b.ray.d).length() < 1e-5);
        }
    }
}
