//! The in-scattered glow (docs/media.md, "Cherenkov light inside media"): light of a Cherenkov beam
//! scattered once by the medium it crosses, gathered by SPPM's volume photons along the camera's
//! segments, against a numerical integral of the single-scattering radiance (absolute).
//!
//! Scene (metres): 2 MeV electrons along +z from z = A to z = B inside a closed dielectric block of
//! constant index N (so the cone angle theta is one for all wavelengths) filled with a homogeneous
//! medium of isotropic phase, scattering coefficient SIGMA_S and no absorption. An orthographic camera
//! in the medium at y = YC looks along -y at the window x in [X0, X1], z in [Z0 - HZ, Z0 + HZ]: a
//! pixel's ray is the line (x, ., z). With `maxdepth 1` only single scattering counts:
//!
//!   L(x, z, lambda) = int dy  SIGMA_S / (4 pi)  E(rho, lambda)  exp(-SIGMA_S (rho / sin theta + YC - y)),
//!
//! rho = sqrt(x^2 + y^2) the distance of the point from the beam, E = N'(lambda) h c / lambda /
//! (2 pi rho sin theta) the straight segment's irradiance normal to the arriving photons
//! (docs/cherenkov-light.md, "Connecting to the cone", `crates/render/src/cherenkov/connection.rs`),
//! nonzero where the emitting point z - rho cot theta lies on the track, and rho / sin theta the
//! photon's flight from it. N' = rate 2 pi alpha sin^2 theta / lambda^2 per m and per nm, so
//! L = G(x, z) / lambda^3 with a geometric factor G; the image's CIE Y is the window's mean G times
//! int ybar / lambda^3 / int ybar.
//!
//! Noise: each iteration's photons carry the iteration's four wavelengths, so the estimate of Y
//! fluctuates by the wavelength estimator's deviation (computed below, as in
//! tests/cherenkov_in_water.rs) besides the photon noise; the test asks 3 %.
//!
//! Before photons started in the medium of their emitting segment (docs/media.md), a Cherenkov
//! light's photons started in vacuum, never scattered in the medium, and this image was black.

mod common;
use cherenkov_shading::spectrum::{cie_xyz, linear_srgb_to_xyz};
use common::*;
use std::f64::consts::PI;
use std::path::Path;

/// Fine-structure constant (CODATA 2018).
const ALPHA: f64 = 7.297_352_569_3e-3;
/// Planck constant times the speed of light, J m.
const HC: f64 = 6.626_070_15e-34 * 299_792_458.0;
/// Electron mass, MeV.
const ME: f64 = 0.510_998_95;
/// Kinetic energy of the electrons, MeV.
const T: f64 = 2.0;
/// Beam rate, electrons per second.
const RATE: f64 = 1e18;
/// Refractive index of the block.
const N: f64 = 1.33;
/// Scattering coefficient, per m (optically thin: a photon's flight here is at most about 0.6 m).
const SIGMA_S: f64 = 0.3;
/// Track ends (z), m.
const A: f64 = -0.3;
const B: f64 = 0.3;
/// The camera's y, and the block's half-size (the view rays end at y = -HALF).
const YC: f64 = 0.6;
const HALF: f64 = 1.0;
/// Window: x in [X0, X1], z in [Z0 - HZ, Z0 + HZ].
const X0: f64 = 0.05;
const X1: f64 = 0.25;
const Z0: f64 = 0.1;
const HZ: f64 = 0.05;
/// Film.
const W: u32 = 16;
const H: u32 = 8;
const ITERATIONS: u32 = 3000;
const PHOTONS: u64 = 2000;

fn cone() -> (f64, f64) {
    let gamma = 1.0 + T / ME;
    let beta = (1.0 - 1.0 / (gamma * gamma)).sqrt();
    let cos = 1.0 / (beta * N);
    (cos, (1.0 - cos * cos).sqrt())
}

fn scene_text() -> String {
    scene_with(&format!(
        "\"homogeneous\" \"spectrum sigma_a\" [ 300 0 900 0 ] \"spectrum sigma_s\" [ 300 {SIGMA_S} 900 {SIGMA_S} ]"
    ))
}

/// The scene with the medium `medium` (its type and parameters) in the block.
fn scene_with(medium: &str) -> String {
    let xc = 0.5 * (X0 + X1);
    let hx = 0.5 * (X1 - X0);
    format!(
        "Film \"rgb\" \"integer xresolution\" [ {W} ] \"integer yresolution\" [ {H} ]
         PixelFilter \"box\"
         LookAt {xc} {YC} {Z0}  {xc} 0 {Z0}  0 0 1
         MakeNamedMedium \"thin\" \"string type\" {medium}
         MediumInterface \"thin\" \"thin\"
         Camera \"orthographic\" \"float screenwindow\" [ {} {hx} {} {HZ} ]
         WorldBegin
         MediumInterface \"\" \"\"
         LightSource \"cherenkov\" \"string particle\" \"electron\" \"float energy\" [ {T} ]
             \"point3 from\" [ 0 0 {A} ] \"point3 to\" [ 0 0 1 ] \"float maxlength\" [ {} ]
             \"integer particles\" [ 1 ] \"float rate\" [ {RATE} ]
         AttributeBegin
         Material \"dielectric\" \"string interior\" \"thin\" \"float eta\" [ {N} ]
         # Outward normals, as media interfaces need (docs/media.md).
         Shape \"trianglemesh\" \"integer indices\" [ 0 2 1 0 3 2 4 5 6 4 6 7 0 5 4 0 1 5 3 6 2 3 7 6 0 7 3 0 4 7 1 6 5 1 2 6 ]
             \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
         AttributeEnd",
        -hx,
        -HZ,
        B - A,
    )
}

/// The geometric factor G(x, z) of the radiance L = G / lambda^3 (lambda in m, L per nm), by the
/// midpoint rule over the view ray in 0.1 mm steps.
fn geometric(x: f64, z: f64) -> f64 {
    let (cos, sin) = cone();
    let cot = cos / sin;
    // N' lambda^2 per m per nm, times h c, over 2 pi sin theta: E lambda^3 rho.
    let k = RATE * 2.0 * PI * ALPHA * sin * sin * 1e-9 * HC / (2.0 * PI * sin);
    let steps = 16_000;
    let h = (YC + HALF) / steps as f64;
    let mut sum = 0.0;
    for i in 0..steps {
        let y = -HALF + (i as f64 + 0.5) * h;
        let rho = (x * x + y * y).sqrt();
        let source = z - rho * cot;
        if !(A..=B).contains(&source) {
            continue;
        }
        let tr = (-SIGMA_S * (rho / sin + YC - y)).exp();
        sum += SIGMA_S / (4.0 * PI) * k / rho * tr * h;
    }
    sum
}

/// pbrt-v4's visible-wavelength density (SampledWavelengths::sample_visible).
fn wavelength_pdf(lambda: f64) -> f64 {
    0.003_939_804 / (0.0072 * (lambda - 538.0)).cosh().powi(2)
}

#[test]
fn sppm_volume_photons_give_the_single_scattered_glow_of_a_beam() {
    let desc = scene_from_str(&scene_text(), Path::new("."));
    assert!(desc.warnings.is_empty(), "{:?}", desc.warnings);
    let scene = build(&desc);
    assert!(scene.has_media());
    let img = sppm(&scene, &sppm_settings(ITERATIONS, PHOTONS, 0.005, 1, 7));
    // The window's mean G, over 4 x 4 points in every pixel.
    let (mut g, mut count) = (0.0, 0);
    for j in 0..H * 4 {
        for i in 0..W * 4 {
            let x = X0 + (X1 - X0) * (i as f64 + 0.5) / (W * 4) as f64;
            let z = Z0 - HZ + 2.0 * HZ * (j as f64 + 0.5) / (H * 4) as f64;
            g += geometric(x, z);
            count += 1;
        }
    }
    let g = g / count as f64;
    // The bands: int cmf / lambda^3 over int ybar, and the wavelength estimator's deviation.
    let steps = 4700;
    let y_integral: f64 = (0..steps)
        .map(|i| cie_xyz(360.0 + (i as f32 + 0.5) * 0.1)[1] as f64 * 0.1)
        .sum();
    let mut got = [0.0f64; 3];
    for p in &img.pixels {
        let xyz = linear_srgb_to_xyz(*p);
        for c in 0..3 {
            got[c] += xyz[c] as f64 / img.pixels.len() as f64;
        }
    }
    for (c, band) in [(1, "Y"), (2, "Z")] {
        let f = |i: usize| {
            let lambda = 360.0 + (i as f64 + 0.5) * 0.1;
            let l = lambda * 1e-9;
            (
                lambda,
                cie_xyz(lambda as f32)[c] as f64 / (l * l * l) / y_integral,
            )
        };
        let want: f64 = (0..steps).map(|i| f(i).1 * 0.1).sum::<f64>() * g;
        let var: f64 = (0..steps)
            .map(|i| {
                let (lambda, v) = f(i);
                (v * g / want).powi(2) / wavelength_pdf(lambda) * 0.1
            })
            .sum();
        let sd = ((var - 1.0).max(0.0) / (4 * ITERATIONS) as f64).sqrt();
        let err = got[c] / want - 1.0;
        eprintln!(
            "glow {band}: SPPM {:.5e}, single scattering {want:.5e}: {:+.2} % (wavelength sd {:.2} %)",
            got[c],
            100.0 * err,
            100.0 * sd
        );
        // The deviation is that of independent wavelengths; the iterations' stratified ones do
        // better (measured: both bands within 0.1 %).
        assert!(sd < 0.02, "band {band}: the test cannot resolve 3 %");
        assert!(err.abs() < 0.03, "band {band}: {} vs {want}", got[c]);
    }
}

/// Turbidity (per m at 550 nm) and scale of the water of the second test.
const TURBIDITY: f64 = 0.3;
const WATER_SCALE: f64 = 1.0;

/// The water medium of the physics crate: Pope & Fry's absorption a, Morel's molecular scattering
/// b_m with its phase function, and particles of `TURBIDITY` with an isotropic phase (g = 0):
/// L(x, z, lambda) = int dy [b_m p_m(cos) + b_p / (4 pi)] E exp(-(a + b_m + b_p) (rho / sin theta + YC - y)),
/// cos the scattering angle between the photon's flight and the direction to the camera (+y), all
/// coefficients times `WATER_SCALE`. The test integrates it at 10 nm steps (linear in between) over the
/// view rays of 2 x 2 points per pixel.
#[test]
fn sppm_volume_photons_give_the_single_scattered_glow_in_turbid_water() {
    use cherenkov_physics::water_optics::{
        absorption_per_m, molecular_phase, molecular_scattering_per_m, particle_scattering_per_m,
    };
    let desc = scene_from_str(
        &scene_with(&format!(
            "\"water\" \"float turbidity\" [ {TURBIDITY} ] \"float g\" [ 0 ] \"float scale\" [ {WATER_SCALE} ]"
        )),
        Path::new("."),
    );
    assert!(desc.warnings.is_empty(), "{:?}", desc.warnings);
    let scene = build(&desc);
    let img = sppm(&scene, &sppm_settings(ITERATIONS, PHOTONS, 0.005, 1, 7));
    let (cos_t, sin_t) = cone();
    let cot = cos_t / sin_t;
    let k = RATE * 2.0 * PI * ALPHA * sin_t * sin_t * 1e-9 * HC / (2.0 * PI * sin_t);
    // L lambda^3 on a 10 nm grid over 360-830 nm, averaged over the window.
    let grid: Vec<f64> = (0..=47).map(|i| 360.0 + 10.0 * i as f64).collect();
    let coef: Vec<(f64, f64, f64)> = grid
        .iter()
        .map(|&l| {
            let (a, bm, bp) = (
                absorption_per_m(l),
                molecular_scattering_per_m(l),
                particle_scattering_per_m(l, TURBIDITY),
            );
            (
                WATER_SCALE * bm,
                WATER_SCALE * bp,
                WATER_SCALE * (a + bm + bp),
            )
        })
        .collect();
    let mut l3 = vec![0.0f64; grid.len()];
    let (nx, nz, steps) = (W * 2, H * 2, 4000);
    let h = (YC + HALF) / steps as f64;
    for j in 0..nz {
        for i in 0..nx {
            let x = X0 + (X1 - X0) * (i as f64 + 0.5) / nx as f64;
            let z = Z0 - HZ + 2.0 * HZ * (j as f64 + 0.5) / nz as f64;
            for s in 0..steps {
                let y = -HALF + (s as f64 + 0.5) * h;
                let rho = (x * x + y * y).sqrt();
                if !(A..=B).contains(&(z - rho * cot)) {
                    continue;
                }
                let cos = y * sin_t / rho;
                let pm = molecular_phase(cos);
                let d = rho / sin_t + YC - y;
                for (g, &(bm, bp, c)) in coef.iter().enumerate() {
                    l3[g] += (bm * pm + bp / (4.0 * PI)) * k / rho * (-c * d).exp() * h;
                }
            }
        }
    }
    for v in &mut l3 {
        *v /= (nx * nz) as f64;
    }
    let at = |lambda: f64| {
        let t = ((lambda - 360.0) / 10.0).clamp(0.0, 46.999);
        let g = t as usize;
        l3[g] + (t - g as f64) * (l3[g + 1] - l3[g])
    };
    let steps_l = 4700;
    let y_integral: f64 = (0..steps_l)
        .map(|i| cie_xyz(360.0 + (i as f32 + 0.5) * 0.1)[1] as f64 * 0.1)
        .sum();
    let mut got = [0.0f64; 3];
    for p in &img.pixels {
        let xyz = linear_srgb_to_xyz(*p);
        for c in 0..3 {
            got[c] += xyz[c] as f64 / img.pixels.len() as f64;
        }
    }
    for (c, band) in [(1, "Y"), (2, "Z")] {
        let f = |i: usize| {
            let lambda = 360.0 + (i as f64 + 0.5) * 0.1;
            let l = lambda * 1e-9;
            (
                lambda,
                cie_xyz(lambda as f32)[c] as f64 * at(lambda) / (l * l * l) / y_integral,
            )
        };
        let want: f64 = (0..steps_l).map(|i| f(i).1 * 0.1).sum();
        let var: f64 = (0..steps_l)
            .map(|i| {
                let (lambda, v) = f(i);
                (v / want).powi(2) / wavelength_pdf(lambda) * 0.1
            })
            .sum();
        let sd = ((var - 1.0).max(0.0) / (4 * ITERATIONS) as f64).sqrt();
        let err = got[c] / want - 1.0;
        eprintln!(
            "turbid water glow {band}: SPPM {:.5e}, single scattering {want:.5e}: {:+.2} % (wavelength sd {:.2} %)",
            got[c],
            100.0 * err,
            100.0 * sd
        );
        assert!(sd < 0.02, "band {band}: the test cannot resolve 3 %");
        assert!(err.abs() < 0.03, "band {band}: {} vs {want}", got[c]);
    }
}
