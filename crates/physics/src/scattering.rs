//! Multiple Coulomb scattering: Highland's width of the angular distribution and a sampled deflection.
//!
//! Highland's formula as refined by Lynch & Dahl, NIM B 58, 6 (1991) (PDG review, passage of particles
//! through matter): the plane-projected rms angle after a path x of a material of radiation length X0 is
//!
//! ```text
//! theta0 = (13.6 MeV / (beta c p)) z sqrt(x/X0) [1 + 0.038 ln(x z^2 / (X0 beta^2))]
//! ```
//!
//! good to 11 % for 1e-3 < x/X0 < 100. The projected angles in two perpendicular planes are taken as
//! independent Gaussians of width theta0 (the central 98 % of the distribution), so the space angle is
//! Rayleigh distributed with scale theta0. The bracket is held at zero or more: far below x/X0 = 1e-3 the
//! logarithm would otherwise turn it negative.

use crate::constants::HIGHLAND_SCALE_MEV;
use crate::vector::{around_axis, Vec3};

/// Highland's theta0 in radians for momentum p c = `momentum_mev`, speed `beta`, charge `charge_e`, after
/// `path_cm` of a material of radiation length `radiation_length_cm`.
pub fn highland_theta0_rad(
    momentum_mev: f64,
    beta: f64,
    charge_e: f64,
    path_cm: f64,
    radiation_length_cm: f64,
) -> f64 {
    if !(path_cm > 0.0 && momentum_mev > 0.0 && beta > 0.0 && radiation_length_cm > 0.0) {
        return 0.0;
    }
    let t = path_cm / radiation_length_cm;
    let z = charge_e.abs();
    let bracket = (1.0 + 0.038 * (t * z * z / (beta * beta)).ln()).max(0.0);
    HIGHLAND_SCALE_MEV / (beta * momentum_mev) * z * t.sqrt() * bracket
}

/// `direction` deflected by a space angle drawn for projected width `theta0_rad`, from two uniform numbers.
pub fn deflect(direction: Vec3, theta0_rad: f64, xi_angle: f64, xi_azimuth: f64) -> Vec3 {
    if theta0_rad <= 0.0 {
        return direction;
    }
    let theta = (theta0_rad * (-2.0 * (1.0 - xi_angle).max(f64::MIN_POSITIVE).ln()).sqrt())
        .min(std::f64::consts::PI);
    around_axis(
        direction,
        theta.cos(),
        2.0 * std::f64::consts::PI * xi_azimuth,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vector::dot;

    #[test]
    fn highland_by_hand() {
        // beta = 1, p c = 1 GeV, 1 cm of water: sqrt(1/36.08) = 0.166481790,
        // bracket 1 + 0.038 ln(1/36.08) = 0.863741930, theta0 = 13.6e-3 * product = 1.95564331e-3 rad.
        let th = highland_theta0_rad(1000.0, 1.0, 1.0, 1.0, 36.08);
        assert!((th - 1.955_643_31e-3).abs() < 1e-11, "{th}");
        // A 2 MeV electron (p c = 2.458454 MeV, beta = 0.979074) through 1 mm of water: 0.231379 rad.
        let th = highland_theta0_rad(2.458_453_945, 0.979_074_063, -1.0, 0.1, 36.08);
        assert!((th - 0.231_379_247).abs() < 1e-8, "{th}");
        // Charge 2 doubles the prefactor and adds ln 4 inside the bracket.
        let two = highland_theta0_rad(1000.0, 1.0, 2.0, 1.0, 36.08);
        let expect = 13.6e-3 * 2.0 * 0.166_481_79 * (1.0 + 0.038 * (4.0f64 / 36.08).ln());
        assert!((two - expect).abs() < 1e-9);
        assert_eq!(highland_theta0_rad(1000.0, 1.0, 1.0, 0.0, 36.08), 0.0);
    }

    #[test]
    fn deflection_angle_follows_rayleigh_median() {
        let d = [0.0, 0.0, 1.0];
        // Rayleigh median: theta0 sqrt(2 ln 2).
        let out = deflect(d, 0.01, 0.5, 0.25);
        let angle = dot(out, d).clamp(-1.0, 1.0).acos();
        assert!((angle - 0.01 * (2.0 * std::f64::consts::LN_2).sqrt()).abs() < 1e-9);
        assert_eq!(deflect(d, 0.0, 0.5, 0.5), d);
    }
}
