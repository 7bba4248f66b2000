//! Absolute Cherenkov radiance: an SPPM render of a Lambertian screen beside a straight electron beam
//! against the closed-form irradiance of a straight track, in W m^-2 sr^-1 nm^-1, with nothing taken
//! from the renderer or the physics crate but the CIE y-bar table and the medium's index.
//!
//! The scene (in metres): a beam of 2 MeV electrons along +z from z = a to z = b on the z axis, inside
//! a large closed dielectric block, and a white Lambertian screen (albedo R) on the plane x = d, also
//! inside the block; an orthographic camera inside the block looks along +x at the screen, so the camera
//! sub-path never meets a dielectric surface, and `maxdepth 1` keeps only the photons' first hits (the
//! screen is flat and nothing else reflects diffusely).
//!
//! Irradiance: a track emits N'(lambda) photons per metre, per nm and per second on a cone of half-angle
//! theta, azimuth phi uniform. A photon from track point z' at azimuth phi meets the plane at
//! y = d tan(phi), z = z' + (d / cos phi) cot(theta); the Jacobian of (phi, z') -> (y, z) is d / cos^2(phi),
//! so the photon irradiance is N' / (2 pi) cos^2(phi) / d = N' d / (2 pi (d^2 + y^2)) wherever the source
//! point z' = z - sqrt(d^2 + y^2) cot(theta) lies on the track (zero elsewhere), for any theta. With
//! N'(lambda) = rate 2 pi alpha z^2 (1 - 1/(beta n)^2) / lambda^2 (Frank-Tamm) and h c / lambda per photon,
//! the screen's spectral radiance is L = R E / pi, and a pixel's luminance is its y-bar-weighted mean over
//! 360-830 nm (docs/cherenkov-light.md, "Units and what a pixel means").
//!
//! Noise: every Cherenkov photon of an SPPM iteration carries the same wavelength, so the image's overall
//! level fluctuates from iteration to iteration by the spectral estimator's relative standard deviation
//! sigma_lambda (computed here from the wavelength density, about 0.9); after N iterations the level's
//! relative error is sigma_lambda / sqrt(N) (plus the far smaller photon noise, measured from the per-pixel
//! spread). The level is asserted to 4 standard deviations of that; the shape across the screen, where the
//! common wavelength factor cancels, to 4 standard deviations of the photon noise.

mod common;
use cherenkov_physics::RefractiveIndex;
use cherenkov_shading::spectrum::cie::cie_y;
use common::*;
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
/// Screen albedo.
const R: f64 = 0.5;
/// Distance from the beam to the screen, m.
const D: f64 = 0.2;
/// Track ends (z), m.
const A: f64 = -0.3;
const B: f64 = 0.3;
/// What the camera sees: y in [-HY, HY], z in [Z0 - HZ, Z0 + HZ] on the screen.
const HY: f64 = 0.2;
const HZ: f64 = 0.1;
const Z0: f64 = 0.29;
/// Film.
const W: u32 = 16;
const H: u32 = 8;

fn beta() -> f64 {
    let gamma = 1.0 + T / ME;
    (1.0 - 1.0 / (gamma * gamma)).sqrt()
}

fn block() -> &'static str {
    "Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
     \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]"
}

fn scene_text(eta: &str) -> String {
    format!(
        "Film \"rgb\" \"integer xresolution\" [ {W} ] \"integer yresolution\" [ {H} ]
         PixelFilter \"box\"
         LookAt 0.05 0 {Z0}  1 0 {Z0}  0 0 1
         Camera \"orthographic\" \"float screenwindow\" [ {} {HY} {} {HZ} ]
         WorldBegin
         LightSource \"cherenkov\" \"string particle\" \"electron\" \"float energy\" [ {T} ]
             \"point3 from\" [ 0 0 {A} ] \"point3 to\" [ 0 0 1 ] \"float maxlength\" [ {} ]
             \"integer particles\" [ 1 ] \"float rate\" [ {RATE} ]
         AttributeBegin
             Material \"diffuse\" \"spectrum reflectance\" [ 300 {R} 900 {R} ]
             Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 ]
                 \"point3 P\" [ {D} -0.6 -0.4  {D} 0.6 -0.4  {D} 0.6 0.9  {D} -0.6 0.9 ]
         AttributeEnd
         AttributeBegin Material \"dielectric\" {eta} {} AttributeEnd",
        -HY,
        -HZ,
        B - A,
        block()
    )
}

/// Spectral radiance of the screen at (y, z), W m^-2 sr^-1 nm^-1, for index `n` at `lambda` nm.
fn radiance(y: f64, z: f64, lambda: f64, n: f64) -> f64 {
    let b = beta();
    let cos = 1.0 / (b * n);
    if cos >= 1.0 {
        return 0.0;
    }
    let cot = cos / (1.0 - cos * cos).sqrt();
    let source = z - (D * D + y * y).sqrt() * cot;
    if !(A..=B).contains(&source) {
        return 0.0;
    }
    let l = lambda * 1e-9;
    // Photons per metre of track per nm per second.
    let yield_per_m_nm =
        RATE * 2.0 * std::f64::consts::PI * ALPHA * (1.0 - cos * cos) / (l * l) * 1e-9;
    let photon_irradiance = yield_per_m_nm * D / (2.0 * std::f64::consts::PI * (D * D + y * y));
    R / std::f64::consts::PI * photon_irradiance * HC / l
}

/// Luminance (y-bar-weighted mean over 360-830 nm, 1 nm trapezoid) of the screen at (y, z).
fn luminance(y: f64, z: f64, index: &dyn Fn(f64) -> f64) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..=470 {
        let lambda = 360.0 + i as f64;
        let w = if i == 0 || i == 470 { 0.5 } else { 1.0 };
        let ybar = cie_y(lambda as f32) as f64;
        num += w * ybar * radiance(y, z, lambda, index(lambda));
        den += w * ybar;
    }
    num / den
}

/// Relative standard deviation of one SPPM iteration's level: the estimator f(lambda) / p(lambda) of
/// the luminance, lambda drawn from the renderer's visible-wavelength density p, f = y-bar L.
fn wavelength_sigma(index: &dyn Fn(f64) -> f64) -> f64 {
    let (mut m1, mut m2, mut norm) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..4700 {
        let lambda = 360.0 + (i as f64 + 0.5) * 0.1;
        let f = cie_y(lambda as f32) as f64 * radiance(0.0, Z0, lambda, index(lambda));
        // pbrt-v4's visible-wavelength density (docs: SampledWavelengths::sample_visible).
        let p = 0.003_939_804 / (0.0072 * (lambda - 538.0)).cosh().powi(2);
        m1 += f * 0.1;
        m2 += f * f / p * 0.1;
        norm += p * 0.1;
    }
    // The density is a density: otherwise the estimator is biased and sigma meaningless.
    assert!(
        (norm - 1.0).abs() < 1e-3,
        "visible wavelength pdf integrates to {norm}"
    );
    (m2 / (m1 * m1) - 1.0).sqrt()
}

/// Expected luminance of each pixel (mean over a 4x4 grid in the pixel) and of the image.
fn expected(index: &dyn Fn(f64) -> f64) -> (Vec<f64>, f64) {
    let mut px = vec![0.0; (W * H) as usize];
    for j in 0..H {
        for i in 0..W {
            let mut s = 0.0;
            for sy in 0..4 {
                for sx in 0..4 {
                    let u = (i as f64 + (sx as f64 + 0.5) / 4.0) / W as f64;
                    let v = (j as f64 + (sy as f64 + 0.5) / 4.0) / H as f64;
                    s += luminance(-HY + 2.0 * HY * u, Z0 + HZ - 2.0 * HZ * v, index);
                }
            }
            px[(j * W + i) as usize] = s / 16.0;
        }
    }
    let mean = px.iter().sum::<f64>() / px.len() as f64;
    (px, mean)
}

const ITERATIONS: u32 = 10_000;

fn check(eta: &str, index: &dyn Fn(f64) -> f64, what: &str) {
    let desc = scene_from_str(&scene_text(eta), Path::new("."));
    let scene = build(&desc);
    let img = sppm(&scene, &sppm_settings(ITERATIONS, 400, 0.02, 1, 3));
    let (want_px, want) = expected(index);
    let lums: Vec<f64> = img.pixels.iter().map(|&p| lum(p)).collect();
    let got = lums.iter().sum::<f64>() / lums.len() as f64;

    // Photon noise: the per-pixel scatter of got/want about its mean, over the image.
    let ratios: Vec<f64> = lums.iter().zip(&want_px).map(|(g, w)| g / w).collect();
    let rm = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let pixel_sd =
        (ratios.iter().map(|r| (r - rm).powi(2)).sum::<f64>() / (ratios.len() - 1) as f64).sqrt();
    let level_sd = wavelength_sigma(index) / (ITERATIONS as f64).sqrt();
    let tol = 4.0 * (level_sd.powi(2) + pixel_sd.powi(2) / ratios.len() as f64).sqrt();
    eprintln!(
        "{what}: image luminance {got:.5e}, analytic {want:.5e} W m^-2 sr^-1 nm^-1, ratio {:.4}; \
         level sd {level_sd:.4} (wavelengths), pixel sd {pixel_sd:.4}; tolerance {tol:.4}",
        got / want
    );
    assert!((got / want - 1.0).abs() < tol, "{what}: {got} vs {want}");

    // The shape across the screen: column means over the level, against d^2 / (d^2 + y^2).
    let col = |v: &[f64], i: u32| (0..H).map(|j| v[(j * W + i) as usize]).sum::<f64>() / H as f64;
    let col_sd = pixel_sd / (H as f64).sqrt();
    for i in 0..W {
        let r = col(&lums, i) / got / (col(&want_px, i) / want);
        assert!(
            (r - 1.0).abs() < 4.0 * col_sd + 0.01,
            "{what}: column {i}: shape ratio {r} (sd {col_sd})"
        );
    }
}

#[test]
fn screen_beside_a_straight_beam_has_the_analytic_radiance_constant_index() {
    check("\"float eta\" [ 1.33 ]", &|_| 1.33, "n = 1.33");
}

#[test]
fn screen_beside_a_straight_beam_has_the_analytic_radiance_in_water() {
    let water = RefractiveIndex::named("water").unwrap();
    check(
        "\"spectrum eta\" \"water\"",
        &|l| water.n(l),
        "water (dispersive)",
    );
}
