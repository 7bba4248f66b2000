//! Cherenkov light emitted inside a participating medium (docs/media.md, "Cherenkov light inside
//! media"): a straight electron beam in a tank of `water`, a white Lambertian screen at distance d,
//! SPPM photons; the light reaching the screen is the Frank-Tamm light of tests/cherenkov_radiance.rs
//! times the transmittance of the water along each photon's flight, in each CIE band (X, Y, Z).
//!
//! The scene (metres) is that of tests/cherenkov_radiance.rs: 2 MeV electrons along +z from z = a to
//! z = b, a screen on the plane x = d, both inside a closed dielectric block, here
//! `"string interior" "water"` (the water medium, `"float scale" S`, pure water: absorption a(lambda)
//! of Pope & Fry and Morel's molecular scattering b(lambda), from the physics crate). The orthographic
//! camera is in the water too, `c` in front of the screen. A photon emitted at the track point z' at
//! azimuth phi meets the screen point (y, z) after the distance s = sqrt(d^2 + y^2) / sin(theta)
//! along the cone, and with `maxdepth 1` a photon that scatters on its way is stored in the water and
//! goes no further, so the screen's radiance is the no-medium radiance times
//! exp(-S (a + b) (s + c)) (the c for the camera ray's own stretch through the water; the in-scattered
//! light the camera gathers along that 2 mm is below 1e-4 of the signal).
//!
//! Estimator and noise: each SPPM iteration's photons carry one wavelength, so a render's level
//! fluctuates by the spectral estimator's deviation. The water render and a no-medium render of the
//! same seed share every iteration's wavelength, so their ratio per band cancels that common factor;
//! its remaining deviation (delta method over the wavelength density) is computed here, and 4 of it
//! must stay below 1 %, the tolerance of the assertion (the ratio to 1 % of the closed form).
//! (Measured: X +0.07 %, Y -0.13 %, Z +0.09 %. Z, the blue band, stays 0.1 % above for other seeds,
//! more than its wavelength noise; not explained yet: the in-scattered light the camera gathers over
//! its 2 mm is estimated at below 1e-4.)
//!
//! Before photons started in their emission point's medium, a Cherenkov light's photons started in
//! the medium "at the light" (vacuum here) and never met the water: the ratio was 1 in every band.

mod common;
use cherenkov_physics::water_optics::{absorption_per_m, molecular_scattering_per_m};
use cherenkov_physics::RefractiveIndex;
use cherenkov_shading::spectrum::{cie_xyz, linear_srgb_to_xyz};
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
/// Distance from the camera to the screen, m.
const C: f64 = 0.002;
/// The water's `scale`: its coefficients times S (the tank is then S times as deep, optically).
const S: f64 = 10.0;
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
const ITERATIONS: u32 = 12000;
const PHOTONS: u64 = 200;

fn beta() -> f64 {
    let gamma = 1.0 + T / ME;
    (1.0 - 1.0 / (gamma * gamma)).sqrt()
}

fn scene_text(water: bool) -> String {
    let (before_camera, block) = if water {
        (
            format!(
                "MakeNamedMedium \"water\" \"string type\" \"water\" \"float scale\" [ {S} ]
                 MediumInterface \"water\" \"water\""
            ),
            "Material \"dielectric\" \"string interior\" \"water\"",
        )
    } else {
        (
            "MakeNamedMedium \"clear\" \"string type\" \"homogeneous\"
                 \"rgb sigma_a\" [ 0 0 0 ] \"rgb sigma_s\" [ 0 0 0 ]
             MediumInterface \"clear\" \"clear\""
                .to_string(),
            "Material \"dielectric\" \"string interior\" \"clear\" \"spectrum eta\" \"water\"",
        )
    };
    format!(
        "Film \"rgb\" \"integer xresolution\" [ {W} ] \"integer yresolution\" [ {H} ]
         PixelFilter \"box\"
         LookAt {} 0 {Z0}  1 0 {Z0}  0 0 1
         {before_camera}
         Camera \"orthographic\" \"float screenwindow\" [ {} {HY} {} {HZ} ]
         WorldBegin
         MediumInterface \"\" \"\"
         LightSource \"cherenkov\" \"string particle\" \"electron\" \"float energy\" [ {T} ]
             \"point3 from\" [ 0 0 {A} ] \"point3 to\" [ 0 0 1 ] \"float maxlength\" [ {} ]
             \"integer particles\" [ 1 ] \"float rate\" [ {RATE} ]
         AttributeBegin
             Material \"diffuse\" \"spectrum reflectance\" [ 300 {R} 900 {R} ]
             Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 ]
                 \"point3 P\" [ {D} -0.6 -0.4  {D} 0.6 -0.4  {D} 0.6 0.9  {D} -0.6 0.9 ]
         AttributeEnd
         AttributeBegin {block}
         # Outward normals, as media interfaces need (docs/media.md).
         Shape \"trianglemesh\" \"integer indices\" [ 0 2 1 0 3 2 4 5 6 4 6 7 0 5 4 0 1 5 3 6 2 3 7 6 0 7 3 0 4 7 1 6 5 1 2 6 ]
             \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
         AttributeEnd",
        D - C,
        -HY,
        -HZ,
        B - A,
    )
}

/// Spectral radiance of the screen at (y, z) seen by the camera, W m^-2 sr^-1 nm^-1, at `lambda`
/// nm (index `n`), with or without the water.
fn radiance(y: f64, z: f64, lambda: f64, n: f64, water: bool) -> f64 {
    let cos = 1.0 / (beta() * n);
    if cos >= 1.0 {
        return 0.0;
    }
    let sin = (1.0 - cos * cos).sqrt();
    let rho = (D * D + y * y).sqrt();
    let source = z - rho * cos / sin;
    if !(A..=B).contains(&source) {
        return 0.0;
    }
    let l = lambda * 1e-9;
    let yield_per_m_nm = RATE * 2.0 * std::f64::consts::PI * ALPHA * sin * sin / (l * l) * 1e-9;
    let photon_irradiance = yield_per_m_nm * D / (2.0 * std::f64::consts::PI * rho * rho);
    let bare = R / std::f64::consts::PI * photon_irradiance * HC / l;
    if !water {
        return bare;
    }
    let sigma_t = S * (absorption_per_m(lambda) + molecular_scattering_per_m(lambda));
    bare * (-sigma_t * (rho / sin + C)).exp()
}

/// Per wavelength (0.1 nm steps over 360-830 nm), the image's mean X, Y, Z (CIE matching function
/// times radiance, averaged over a 4x4 grid in every pixel, over the Y integral), with and without
/// water.
struct Spectra {
    lambda: Vec<f64>,
    water: Vec<[f64; 3]>,
    bare: Vec<[f64; 3]>,
}

fn spectra() -> Spectra {
    let index = RefractiveIndex::named("water").unwrap();
    let y_integral: f64 = (0..4700)
        .map(|i| cie_xyz(360.0 + (i as f32 + 0.5) * 0.1)[1] as f64 * 0.1)
        .sum();
    let mut out = Spectra {
        lambda: Vec::new(),
        water: Vec::new(),
        bare: Vec::new(),
    };
    for i in 0..4700 {
        let lambda = 360.0 + (i as f64 + 0.5) * 0.1;
        let n = index.n(lambda);
        let (mut w, mut b) = (0.0, 0.0);
        for j in 0..H * 4 {
            for k in 0..W * 4 {
                let u = (k as f64 + 0.5) / (W * 4) as f64;
                let v = (j as f64 + 0.5) / (H * 4) as f64;
                let (y, z) = (-HY + 2.0 * HY * u, Z0 + HZ - 2.0 * HZ * v);
                w += radiance(y, z, lambda, n, true);
                b += radiance(y, z, lambda, n, false);
            }
        }
        let m = (W * H * 16) as f64 * y_integral;
        let xyz = cie_xyz(lambda as f32).map(|c| c as f64);
        out.lambda.push(lambda);
        out.water.push(xyz.map(|c| c * w / m));
        out.bare.push(xyz.map(|c| c * b / m));
    }
    out
}

/// pbrt-v4's visible-wavelength density (SampledWavelengths::sample_visible).
fn wavelength_pdf(lambda: f64) -> f64 {
    0.003_939_804 / (0.0072 * (lambda - 538.0)).cosh().powi(2)
}

fn image_xyz(img: &cherenkov_film::Image) -> [f64; 3] {
    let mut s = [0.0f64; 3];
    for p in &img.pixels {
        let xyz = linear_srgb_to_xyz(*p);
        for c in 0..3 {
            s[c] += xyz[c] as f64;
        }
    }
    s.map(|v| v / img.pixels.len() as f64)
}

/// Asserts that a rendered band value `got` equals the band of `spectrum` (per 0.1 nm) within 1 %
/// plus 4 deviations of the wavelength estimator over `draws` wavelength samples.
fn check_absolute(
    band: &str,
    c: usize,
    got: f64,
    spectrum: &[[f64; 3]],
    lambda: &[f64],
    draws: u64,
) {
    let want: f64 = spectrum.iter().map(|f| f[c] * 0.1).sum();
    let var: f64 = spectrum
        .iter()
        .zip(lambda)
        .map(|(f, &l)| (f[c] / want).powi(2) / wavelength_pdf(l) * 0.1)
        .sum();
    let sd = ((var - 1.0).max(0.0) / draws as f64).sqrt();
    let e = got / want - 1.0;
    eprintln!(
        "band {band}: absolute {got:.5e} vs {want:.5e}: {:+.2} % (sd {:.2} %)",
        100.0 * e,
        100.0 * sd
    );
    assert!(
        e.abs() < 0.01 + 4.0 * sd,
        "band {band}: absolute {got} vs closed form {want}"
    );
}

/// The volumetric path tracer reaches the same light by connecting the screen to the cone
/// (docs/media.md, "Cherenkov light inside media"): its shadow leg through the water takes the
/// transmittance exp(-S (a + b) s) in closed form, so each band must equal the closed form itself,
/// absolutely (1 % plus the wavelength noise of its 4 wavelengths per sample). Before the path
/// tracer connected in media it rendered this scene black.
#[test]
fn path_tracer_connects_through_the_water_to_the_closed_form_per_band() {
    const SPP: u32 = 512;
    let desc = scene_from_str(&scene_text(true), Path::new("."));
    let scene = build(&desc);
    let got = image_xyz(&path(&scene, SPP, 1, 3));
    let sp = spectra();
    for (c, band) in ["X", "Y", "Z"].iter().enumerate() {
        check_absolute(
            band,
            c,
            got[c],
            &sp.water,
            &sp.lambda,
            4 * (SPP * W * H) as u64,
        );
    }
}

#[test]
fn beam_in_a_water_tank_reaches_the_screen_attenuated_by_the_water_per_band() {
    let render = |water: bool| {
        let desc = scene_from_str(&scene_text(water), Path::new("."));
        let scene = build(&desc);
        image_xyz(&sppm(
            &scene,
            &sppm_settings(ITERATIONS, PHOTONS, 0.02, 1, 5),
        ))
    };
    let (got_w, got_b) = (render(true), render(false));
    let sp = spectra();
    for (c, band) in ["X", "Y", "Z"].iter().enumerate() {
        // Expected band values and the ratio estimator's deviation (delta method): per iteration the
        // estimates are f(lambda) / p(lambda), f the band's spectral density.
        let (mut ew, mut eb) = (0.0, 0.0);
        for i in 0..sp.lambda.len() {
            ew += sp.water[i][c] * 0.1;
            eb += sp.bare[i][c] * 0.1;
        }
        let want = ew / eb;
        let mut var = 0.0;
        for i in 0..sp.lambda.len() {
            let p = wavelength_pdf(sp.lambda[i]);
            let g = (sp.water[i][c] - want * sp.bare[i][c]) / ew;
            var += g * g / p * 0.1;
        }
        // Per iteration, the photons share four stratified wavelengths (SampledWavelengths::
        // sample_visible): no more variance than four independent ones, hence the 4.
        let sd = (var / (4 * ITERATIONS) as f64).sqrt();
        let got = got_w[c] / got_b[c];
        let err = got / want - 1.0;
        eprintln!(
            "band {band}: water {:.5e}, bare {:.5e} (closed form {ew:.5e}, {eb:.5e}); \
             transmitted share {got:.4} rendered, {want:.4} closed form, error {:+.2} %, sd {:.2} %",
            got_w[c],
            got_b[c],
            100.0 * err,
            100.0 * sd
        );
        // Absolute values too, not only their ratio (a factor shared by both renders cancels in it):
        // each render's band against its closed form, within 1 % plus 4 deviations of the wavelength
        // estimator (which the ratio cancels but an absolute value keeps).
        for (got_abs, spectrum) in [(got_w[c], &sp.water), (got_b[c], &sp.bare)] {
            check_absolute(
                band,
                c,
                got_abs,
                spectrum,
                &sp.lambda,
                4 * ITERATIONS as u64,
            );
        }
        assert!(4.0 * sd < 0.01, "band {band}: the test cannot resolve 1 %");
        assert!(err.abs() < 0.01, "band {band}: {got} vs {want}");
        // The water takes a visible share out of each band: a ratio of 1 (photons that never enter
        // the water) fails by far more than the tolerance.
        assert!(1.0 - want > 0.03, "band {band}: the water barely absorbs");
    }
    // The colour: the light through the water is bluer (smaller x and y) than the bare Frank-Tamm
    // light, and its chromaticity is the closed form's.
    let xy = |v: [f64; 3]| {
        let s = v[0] + v[1] + v[2];
        [v[0] / s, v[1] / s]
    };
    let band = |spectrum: &[[f64; 3]]| {
        let mut v = [0.0f64; 3];
        for f in spectrum {
            for c in 0..3 {
                v[c] += f[c] * 0.1;
            }
        }
        v
    };
    let (w, b) = (xy(got_w), xy(got_b));
    let (cw, cb) = (xy(band(&sp.water)), xy(band(&sp.bare)));
    eprintln!(
        "chromaticity: through water x {:.4} y {:.4} (closed form {:.4} {:.4}), bare x {:.4} y {:.4} \
         (closed form {:.4} {:.4})",
        w[0], w[1], cw[0], cw[1], b[0], b[1], cb[0], cb[1]
    );
    assert!(w[0] < b[0] - 0.01 && w[1] < b[1] - 0.01, "{w:?} vs {b:?}");
    for (got, want) in [(w, cw), (b, cb)] {
        assert!(
            (got[0] - want[0]).abs() < 0.003 && (got[1] - want[1]).abs() < 0.003,
            "{got:?} vs {want:?}"
        );
    }
}
