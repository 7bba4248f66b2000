//! Continuous-slowing-down quantities: the CSDA range and the Cherenkov photons emitted while a particle
//! slows to threshold.
//!
//! CSDA range R(T) = integral from T_low to T of dT' / S(T'), with S the total mass stopping power of
//! [`crate::stopping_power`], integrated in ln T by 64 panels of 8-point Gauss-Legendre. T_low is the energy
//! at beta = 0.05 (0.64 keV for electrons, 1.2 MeV for protons), below which the stopping-power formulas do
//! not hold; the range left below it is under 0.1 % of the electron ranges this crate is used for (ESTAR:
//! 0.0014 % at 1 MeV for 1 keV) and is left out.
//!
//! Photons to threshold: N = integral from T_t to T of (dN/dx)(beta(T')) / (rho S(T')) dT', the yield over a
//! band of the Frank-Tamm formula accumulated along the slowing-down path, T_t the threshold for the largest
//! index in the band.

use crate::band::Band;
use crate::frank_tamm::photons_per_cm;
use crate::material::Material;
use crate::particle::Particle;
use crate::quadrature::composite;
use crate::stopping_power::{total_mev_cm2_g, total_mev_per_cm};
use crate::substance::Substance;

/// beta below which ranges are not integrated.
pub const LOWEST_BETA: f64 = 0.05;

/// Panels of the range and photon integrals.
const PANELS: usize = 64;

/// The kinetic energy (MeV) below which ranges are not integrated, for `particle`.
pub fn lowest_kinetic_energy_mev(particle: &Particle) -> f64 {
    particle
        .at_beta(LOWEST_BETA)
        .map_or(0.0, |k| k.kinetic_energy_mev)
}

/// The CSDA range in g/cm^2 at kinetic energy `kinetic_energy_mev` (0 for non-finite or tiny energies).
pub fn range_g_cm2(material: &Material, particle: &Particle, kinetic_energy_mev: f64) -> f64 {
    let t_low = lowest_kinetic_energy_mev(particle);
    if !(kinetic_energy_mev.is_finite() && kinetic_energy_mev > t_low) {
        return 0.0;
    }
    composite(
        |v| {
            let t = v.exp();
            t / total_mev_cm2_g(material, particle, t)
        },
        t_low.ln(),
        kinetic_energy_mev.ln(),
        PANELS,
    )
}

/// The CSDA range in cm.
pub fn range_cm(material: &Material, particle: &Particle, kinetic_energy_mev: f64) -> f64 {
    range_g_cm2(material, particle, kinetic_energy_mev) / material.density_g_cm3
}

/// The photon count over `band` emitted while slowing from `kinetic_energy_mev` to the threshold of the
/// band (0 if the particle starts below it).
pub fn photons_to_threshold(
    medium: &Substance,
    particle: &Particle,
    kinetic_energy_mev: f64,
    band: Band,
) -> f64 {
    let n_max = medium.refractive_index.max_n_in(band.from_nm, band.to_nm);
    let t_threshold = particle.threshold_kinetic_energy_mev(n_max);
    if !(kinetic_energy_mev.is_finite() && kinetic_energy_mev > t_threshold) {
        return 0.0;
    }
    composite(
        |t| {
            let beta = particle.beta_at(t);
            photons_per_cm(particle.charge_e, beta, &medium.refractive_index, band)
                / total_mev_per_cm(&medium.material, particle, t)
        },
        t_threshold,
        kinetic_energy_mev,
        PANELS / 2,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn electron_range_in_water_near_estar() {
        let w = Material::named("water").unwrap();
        let r = range_g_cm2(&w, &Particle::ELECTRON, 1.0);
        assert!((r - 0.4367).abs() / 0.4367 < 0.02, "{r}");
        assert_eq!(range_g_cm2(&w, &Particle::ELECTRON, 1e-4), 0.0);
    }

    #[test]
    fn no_photons_below_threshold() {
        let w = Substance::named("water").unwrap();
        let band = Band::new(300.0, 700.0).unwrap();
        assert_eq!(
            photons_to_threshold(&w, &Particle::ELECTRON, 0.2, band),
            0.0
        );
        assert!(photons_to_threshold(&w, &Particle::ELECTRON, 2.0, band) > 10.0);
    }
}
