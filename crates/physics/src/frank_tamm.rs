//! The Frank-Tamm formula: how many Cherenkov photons a charged particle emits, at which wavelengths and
//! angles.
//!
//! For a particle of charge z e and speed beta in a medium of index n(lambda) (magnetic permeability 1):
//!
//! ```text
//! d2N/(dx dlambda) = (2 pi alpha z^2 / lambda^2) (1 - 1/(beta^2 n(lambda)^2))    where beta n > 1, else 0
//! cos theta(lambda) = 1 / (beta n(lambda))
//! d2N/(dx dE)      = (alpha z^2 / (hbar c)) (1 - 1/(beta^2 n^2))                  (E the photon energy)
//! d2E/(dx dlambda) = (h c / lambda) d2N/(dx dlambda)                              (emitted energy)
//! ```
//!
//! Band integrals are done in u = 1/lambda, where d2N/(dx du) = 2 pi alpha z^2 sin^2 theta is smooth and,
//! for constant n, flat: 64 panels of 8-point Gauss-Legendre, each panel split at any point where beta n
//! crosses 1, so the kink at threshold costs no accuracy. For constant n the result equals the closed form
//! dN/dx = 2 pi alpha z^2 (1/l1 - 1/l2) sin^2 theta to rounding. Yields are per cm of path and per nm of
//! wavelength; wavelengths are vacuum wavelengths in nm.

use crate::band::Band;
use crate::constants::{FINE_STRUCTURE, HBAR_C_EV_NM, HC_EV_NM, NM_PER_CM};
use crate::quadrature::{bisect, gauss_legendre_8};
use crate::refractive_index::RefractiveIndex;

/// Panels of the band integral in 1/lambda.
const BAND_PANELS: usize = 64;

/// sin^2 theta = 1 - 1/(beta n)^2 where beta n > 1, else 0: the spectral shape factor.
pub fn sin2_theta(beta: f64, n: f64) -> f64 {
    let bn = beta * n;
    if bn > 1.0 {
        1.0 - 1.0 / (bn * bn)
    } else {
        0.0
    }
}

/// cos theta = 1/(beta n), or `None` below threshold (beta n <= 1).
pub fn cos_theta(beta: f64, n: f64) -> Option<f64> {
    let bn = beta * n;
    (bn > 1.0).then(|| 1.0 / bn)
}

/// The Cherenkov angle in radians for speed `beta` and index `n`, or `None` below threshold.
pub fn angle_rad(beta: f64, n: f64) -> Option<f64> {
    cos_theta(beta, n).map(f64::acos)
}

/// The Cherenkov angle in radians at `wavelength_nm` in a medium, or `None` below threshold there.
pub fn angle_at_rad(beta: f64, index: &RefractiveIndex, wavelength_nm: f64) -> Option<f64> {
    angle_rad(beta, index.n(wavelength_nm))
}

/// d2N/(dx dlambda) in photons per cm per nm for charge `charge_e`, speed `beta`, index `n` at
/// `wavelength_nm`.
pub fn photons_per_cm_per_nm_at_n(charge_e: f64, beta: f64, n: f64, wavelength_nm: f64) -> f64 {
    let z2 = charge_e * charge_e;
    2.0 * std::f64::consts::PI * FINE_STRUCTURE * z2 / (wavelength_nm * wavelength_nm)
        * sin2_theta(beta, n)
        * NM_PER_CM
}

/// d2N/(dx dlambda) in photons per cm per nm at `wavelength_nm` in a medium.
pub fn photons_per_cm_per_nm(
    charge_e: f64,
    beta: f64,
    index: &RefractiveIndex,
    wavelength_nm: f64,
) -> f64 {
    photons_per_cm_per_nm_at_n(charge_e, beta, index.n(wavelength_nm), wavelength_nm)
}

/// d2N/(dx dE) in photons per cm per eV of photon energy, for index `n`.
pub fn photons_per_cm_per_ev_at_n(charge_e: f64, beta: f64, n: f64) -> f64 {
    FINE_STRUCTURE * charge_e * charge_e / HBAR_C_EV_NM * NM_PER_CM * sin2_theta(beta, n)
}

/// d2E/(dx dlambda), the emitted energy spectrum, in eV per cm per nm at `wavelength_nm`.
pub fn energy_ev_per_cm_per_nm(
    charge_e: f64,
    beta: f64,
    index: &RefractiveIndex,
    wavelength_nm: f64,
) -> f64 {
    photons_per_cm_per_nm(charge_e, beta, index, wavelength_nm) * HC_EV_NM / wavelength_nm
}

/// dN/dx: photons per cm emitted over `band`, with the dispersion of `index` integrated.
pub fn photons_per_cm(charge_e: f64, beta: f64, index: &RefractiveIndex, band: Band) -> f64 {
    band_integral(charge_e, beta, index, band, |_| 1.0)
}

/// dE/dx into Cherenkov light: eV per cm emitted over `band`.
pub fn energy_ev_per_cm(charge_e: f64, beta: f64, index: &RefractiveIndex, band: Band) -> f64 {
    band_integral(charge_e, beta, index, band, |u| HC_EV_NM * u)
}

/// The closed form for constant n: dN/dx = 2 pi alpha z^2 (1/l1 - 1/l2) sin^2 theta, photons per cm.
pub fn photons_per_cm_constant_n(charge_e: f64, beta: f64, n: f64, band: Band) -> f64 {
    2.0 * std::f64::consts::PI
        * FINE_STRUCTURE
        * charge_e
        * charge_e
        * (1.0 / band.from_nm - 1.0 / band.to_nm)
        * sin2_theta(beta, n)
        * NM_PER_CM
}

/// 2 pi alpha z^2 times the integral over u = 1/lambda of sin^2 theta(u) weight(u), per cm.
fn band_integral(
    charge_e: f64,
    beta: f64,
    index: &RefractiveIndex,
    band: Band,
    weight: impl Fn(f64) -> f64,
) -> f64 {
    let prefactor = 2.0 * std::f64::consts::PI * FINE_STRUCTURE * charge_e * charge_e * NM_PER_CM;
    let (u_lo, u_hi) = (1.0 / band.to_nm, 1.0 / band.from_nm);
    let mut f = |u: f64| sin2_theta(beta, index.n(1.0 / u)) * weight(u);
    let g = |u: f64| beta * index.n(1.0 / u) - 1.0;
    let panels = if index.is_dispersive() {
        BAND_PANELS
    } else {
        1
    };
    let h = (u_hi - u_lo) / panels as f64;
    let mut sum = 0.0;
    for i in 0..panels {
        let a = u_lo + h * i as f64;
        let b = if i + 1 == panels { u_hi } else { a + h };
        let (ga, gb) = (g(a), g(b));
        if ga <= 0.0 && gb <= 0.0 {
            continue;
        }
        if (ga > 0.0) != (gb > 0.0) {
            let r = bisect(g, a, b);
            sum += gauss_legendre_8(&mut f, a, r) + gauss_legendre_8(&mut f, r, b);
        } else {
            sum += gauss_legendre_8(&mut f, a, b);
        }
    }
    prefactor * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_n_integral_equals_closed_form() {
        let band = Band::new(300.0, 700.0).unwrap();
        let idx = RefractiveIndex::constant(1.33);
        for beta in [0.76, 0.8, 0.95, 0.999] {
            let a = photons_per_cm(-1.0, beta, &idx, band);
            let b = photons_per_cm_constant_n(-1.0, beta, 1.33, band);
            assert!(((a - b) / b).abs() < 1e-12, "{a} {b}");
        }
        assert_eq!(photons_per_cm(1.0, 0.7, &idx, band), 0.0);
    }

    #[test]
    fn energy_form_matches_geant4_constant() {
        // alpha/(hbar c) = 369.81 photons per eV per cm for sin^2 theta = 1.
        let v = photons_per_cm_per_ev_at_n(1.0, 1.0 - 1e-16, 1e9);
        assert!((v - 369.81).abs() < 0.01);
    }

    #[test]
    fn angle_below_threshold_is_none() {
        assert!(angle_rad(0.7, 1.33).is_none());
        assert!((angle_rad(1.0, 2.0).unwrap() - std::f64::consts::FRAC_PI_3).abs() < 1e-12);
    }

    #[test]
    fn charge_squared_scaling() {
        let idx = RefractiveIndex::named("water").unwrap();
        let band = Band::new(300.0, 600.0).unwrap();
        let one = photons_per_cm(1.0, 0.9, &idx, band);
        let two = photons_per_cm(2.0, 0.9, &idx, band);
        assert!((two / one - 4.0).abs() < 1e-12);
    }
}
