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
//!
//! A random walk deflects its particle after every step by [`highland_theta0_step_rad`], the increment of
//! Highland's variance over the step at the thickness accumulated so far, so that the walk's spread does
//! not depend on how its path is cut into steps.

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

/// The projected width of the deflection over one step of `step_x0` radiation lengths taken after
/// `before_x0` radiation lengths of the same track, at momentum p c = `momentum_mev` and speed `beta`.
///
/// Highland's formula is not additive: its logarithm belongs to the whole path, so a path cut into N
/// steps each deflected by theta0(x/N) spreads less than one of theta0(x) (the PDG review warns of this),
/// and a walk built from it depends on its step length. Here a step gets the increment of Highland's
/// variance at the accumulated thickness, theta0^2(before + step) - theta0^2(before), both evaluated at
/// this step's momentum and speed: at constant momentum the increments add up to Highland's theta0 of
/// the whole path for any division into steps, and a slowing particle's accumulated variance converges
/// as the steps shrink.
pub fn highland_theta0_step_rad(
    momentum_mev: f64,
    beta: f64,
    charge_e: f64,
    before_x0: f64,
    step_x0: f64,
) -> f64 {
    if !(step_x0 > 0.0 && momentum_mev > 0.0 && beta > 0.0) {
        return 0.0;
    }
    let z = charge_e.abs();
    // Highland's variance divided by the momentum factor squared, at thickness t radiation lengths.
    let shape = |t: f64| {
        if t.is_nan() || t <= 0.0 {
            return 0.0;
        }
        let bracket = (1.0 + 0.038 * (t * z * z / (beta * beta)).ln()).max(0.0);
        t * bracket * bracket
    };
    let before = before_x0.max(0.0);
    let increment = (shape(before + step_x0) - shape(before)).max(0.0);
    HIGHLAND_SCALE_MEV / (beta * momentum_mev) * z * increment.sqrt()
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

    #[test]
    fn step_increments_add_up_to_highland_of_the_whole_path() {
        // 1 GeV, 1 cm of water (0.0277 X0) in one step, in 10 and in 1000 equal steps: the variances add
        // up to Highland's of the whole path, while per-step Highland would shrink with the step.
        let x0 = 36.08;
        let whole = highland_theta0_rad(1000.0, 1.0, 1.0, 1.0, x0);
        for n in [1usize, 10, 1000] {
            let step = 1.0 / x0 / n as f64;
            let var: f64 = (0..n)
                .map(|i| highland_theta0_step_rad(1000.0, 1.0, 1.0, i as f64 * step, step).powi(2))
                .sum();
            assert!(
                (var.sqrt() / whole - 1.0).abs() < 1e-9,
                "{n}: {} {whole}",
                var.sqrt()
            );
            let naive =
                (n as f64).sqrt() * highland_theta0_rad(1000.0, 1.0, 1.0, 1.0 / n as f64, x0);
            if n > 1 {
                assert!(naive < 0.95 * whole, "{n}: {naive} {whole}");
            }
        }
        assert_eq!(highland_theta0_step_rad(1000.0, 1.0, 1.0, 0.1, 0.0), 0.0);
    }
}
