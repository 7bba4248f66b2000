//! Mass stopping powers (MeV cm^2/g) of charged particles, and the continuous energy loss along a step.
//!
//! - Electrons and positrons, collision loss: the Bethe formula in the Rohrlich-Carlson form of ICRU
//!   Report 37 (1984), eq. 2.2 ff., with the density effect:
//!   S_col/rho = (K/2) (Z/A) (1/beta^2) [ ln(tau^2 (tau + 2) / (2 (I/m)^2)) + F(tau) - delta ],
//!   tau = T/m, F-(tau) = 1 - beta^2 + (tau^2/8 - (2 tau + 1) ln 2)/(tau + 1)^2 for electrons and
//!   F+(tau) = 2 ln 2 - (beta^2/12) (23 + 14/(tau+2) + 10/(tau+2)^2 + 4/(tau+2)^3) for positrons.
//! - Electrons and positrons, radiative loss: the unscreened Bethe-Heitler bremsstrahlung loss
//!   S_rad/rho = alpha r_e^2 N_A [sum w Z(Z+1)/A] E Phi, with Phi = 4 ln(2E/m) - 4/3, not below its
//!   non-relativistic value 16/3, and the whole capped by the complete-screening limit E / X0. Against ESTAR
//!   for water it is within 15 % from 0.5 to 10 MeV, where radiation is under 9 % of the total loss.
//! - Heavier particles: the Bethe-Bloch formula (PDG review, passage of particles through matter)
//!   -dE/dx = K z^2 (Z/A) (1/beta^2) [ (1/2) ln(2 m beta^2 gamma^2 W_max / I^2) - beta^2 - delta/2 ],
//!   without shell or Barkas corrections, so good to a few percent for beta gamma above about 0.1;
//!   radiative loss of heavy particles is negligible at the energies of this crate and left out.
//!
//! Where a formula would go negative (far below its validity) the stopping power is held at a small positive
//! floor so that ranges and steps stay finite.

use crate::constants::{
    AVOGADRO_PER_MOL, BETHE_K_MEV_CM2_PER_MOL, CLASSICAL_ELECTRON_RADIUS_CM, ELECTRON_MASS_MEV,
    FINE_STRUCTURE,
};
use crate::material::Material;
use crate::particle::{Particle, Species};

/// The smallest stopping power returned, MeV cm^2/g: keeps ranges finite where a formula breaks down.
const FLOOR_MEV_CM2_G: f64 = 1e-3;

/// Collision (ionisation and excitation) mass stopping power in MeV cm^2/g at kinetic energy
/// `kinetic_energy_mev`.
pub fn collision_mev_cm2_g(
    material: &Material,
    particle: &Particle,
    kinetic_energy_mev: f64,
) -> f64 {
    let Ok(k) = particle.at_kinetic_energy(kinetic_energy_mev) else {
        return f64::NAN;
    };
    if k.beta <= 0.0 {
        return FLOOR_MEV_CM2_G;
    }
    let b2 = k.beta * k.beta;
    let i_mev = material.mean_excitation_ev * 1e-6;
    let delta = material
        .density_effect
        .delta_at(k.momentum_mev, particle.mass_mev);
    let s = match particle.species {
        Species::Electron | Species::Positron => {
            let m = ELECTRON_MASS_MEV;
            let tau = kinetic_energy_mev / m;
            let ln2 = std::f64::consts::LN_2;
            let f = if particle.species == Species::Electron {
                1.0 - b2 + (tau * tau / 8.0 - (2.0 * tau + 1.0) * ln2) / ((tau + 1.0) * (tau + 1.0))
            } else {
                let y = 1.0 / (tau + 2.0);
                2.0 * ln2 - b2 / 12.0 * (23.0 + 14.0 * y + 10.0 * y * y + 4.0 * y * y * y)
            };
            let i_over_m = i_mev / m;
            let log = (tau * tau * (tau + 2.0) / (2.0 * i_over_m * i_over_m)).ln();
            0.5 * BETHE_K_MEV_CM2_PER_MOL * material.z_over_a / b2 * (log + f - delta)
        }
        _ => {
            let me = ELECTRON_MASS_MEV;
            let ratio = me / particle.mass_mev;
            let bg2 = b2 * k.gamma * k.gamma;
            let w_max = 2.0 * me * bg2 / (1.0 + 2.0 * k.gamma * ratio + ratio * ratio);
            let z2 = particle.charge_e * particle.charge_e;
            let log = 0.5 * (2.0 * me * bg2 * w_max / (i_mev * i_mev)).ln();
            BETHE_K_MEV_CM2_PER_MOL * z2 * material.z_over_a / b2 * (log - b2 - 0.5 * delta)
        }
    };
    s.max(FLOOR_MEV_CM2_G)
}

/// Radiative (bremsstrahlung) mass stopping power in MeV cm^2/g; zero for particles heavier than the
/// electron.
pub fn radiative_mev_cm2_g(
    material: &Material,
    particle: &Particle,
    kinetic_energy_mev: f64,
) -> f64 {
    if !particle.is_electron_or_positron() {
        return 0.0;
    }
    if !(kinetic_energy_mev.is_finite() && kinetic_energy_mev >= 0.0) {
        return f64::NAN;
    }
    let m = ELECTRON_MASS_MEV;
    let e = kinetic_energy_mev + m;
    let phi = (4.0 * (2.0 * e / m).ln() - 4.0 / 3.0).max(16.0 / 3.0);
    let r2 = CLASSICAL_ELECTRON_RADIUS_CM * CLASSICAL_ELECTRON_RADIUS_CM;
    let unscreened =
        FINE_STRUCTURE * r2 * AVOGADRO_PER_MOL * material.bremsstrahlung_z2_over_a * e * phi;
    unscreened.min(e / material.radiation_length_g_cm2)
}

/// Total mass stopping power (collision + radiative) in MeV cm^2/g.
pub fn total_mev_cm2_g(material: &Material, particle: &Particle, kinetic_energy_mev: f64) -> f64 {
    collision_mev_cm2_g(material, particle, kinetic_energy_mev)
        + radiative_mev_cm2_g(material, particle, kinetic_energy_mev)
}

/// Linear stopping power -dT/ds in MeV/cm (total mass stopping power times density).
pub fn total_mev_per_cm(material: &Material, particle: &Particle, kinetic_energy_mev: f64) -> f64 {
    total_mev_cm2_g(material, particle, kinetic_energy_mev) * material.density_g_cm3
}

/// Kinetic energy (MeV) after a path of `path_cm` with continuous energy loss, integrated by classical
/// fourth-order Runge-Kutta in sub-steps that each lose at most about 2 % of the energy; never negative.
pub fn kinetic_energy_after_mev(
    material: &Material,
    particle: &Particle,
    kinetic_energy_mev: f64,
    path_cm: f64,
) -> f64 {
    energy_after_mev(kinetic_energy_mev, path_cm, |t| {
        total_mev_per_cm(material, particle, t.max(0.0))
    })
}

/// Kinetic energy (MeV) after `path_cm` under the loss `loss(T)` (MeV/cm), by classical fourth-order
/// Runge-Kutta in sub-steps that each lose at most about 2 % of the energy; never negative. Shared by
/// the total and the restricted (delta-ray) losses.
pub(crate) fn energy_after_mev(
    kinetic_energy_mev: f64,
    path_cm: f64,
    loss: impl Fn(f64) -> f64,
) -> f64 {
    let mut t = kinetic_energy_mev;
    let mut left = path_cm;
    while left > 0.0 && t > 0.0 {
        let s0 = loss(t);
        let h = left.min(0.02 * t / s0).max(left.min(1e-12));
        let k1 = -s0;
        let k2 = -loss(t + 0.5 * h * k1);
        let k3 = -loss(t + 0.5 * h * k2);
        let k4 = -loss(t + h * k3);
        t += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        left -= h;
    }
    t.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn electron_in_water_at_one_mev_matches_icru_form() {
        let w = Material::named("water").unwrap();
        let s = collision_mev_cm2_g(&w, &Particle::ELECTRON, 1.0);
        assert!((s - 1.849).abs() / 1.849 < 0.01, "{s}");
    }

    #[test]
    fn positron_and_electron_differ_slightly() {
        let w = Material::named("water").unwrap();
        let e = collision_mev_cm2_g(&w, &Particle::ELECTRON, 1.0);
        let p = collision_mev_cm2_g(&w, &Particle::POSITRON, 1.0);
        assert!((e - p).abs() / e < 0.05 && e != p);
    }

    #[test]
    fn muon_minimum_ionising_in_water() {
        // PDG: minimum ionisation of muons in water 1.992 MeV cm^2/g near beta gamma = 3.5.
        let w = Material::named("water").unwrap();
        let p = Particle::MUON;
        let t = p.mass_mev * ((1.0f64 + 3.5 * 3.5).sqrt() - 1.0);
        let s = collision_mev_cm2_g(&w, &p, t);
        assert!((s - 1.992).abs() / 1.992 < 0.02, "{s}");
    }

    #[test]
    fn energy_after_step_is_consistent_with_stopping_power() {
        let w = Material::named("water").unwrap();
        let p = Particle::ELECTRON;
        let t = kinetic_energy_after_mev(&w, &p, 2.0, 0.01);
        let expect = 2.0 - 0.01 * total_mev_per_cm(&w, &p, 2.0);
        assert!((t - expect).abs() < 1e-4);
        assert_eq!(kinetic_energy_after_mev(&w, &p, 2.0, 10.0), 0.0);
    }
}
