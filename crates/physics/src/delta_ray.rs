//! Delta rays: the knock-on electrons a heavy charged particle (muon, pion, proton, alpha) frees from
//! the medium, their spectrum, count, energy and direction, and the continuous energy loss that remains
//! below a production cut.
//!
//! The spectrum of knock-on electrons of kinetic energy T per unit path (PDG review of particle physics,
//! passage of particles through matter, the section on delta rays), for I << T <= W_max:
//!
//! ```text
//! d2N/(dT dx) = (K/2) z^2 (Z/A) rho (1/beta^2) F(T) / T^2,   K/2 (Z/A) rho = 2 pi r_e^2 m_e c^2 n_el
//! F(T) = 1 - beta^2 T / W_max                  (spin 0: pion, alpha)
//! F(T) = 1 - beta^2 T / W_max + T^2 / (2 E^2)  (spin 1/2: muon, proton; E the total energy)
//! W_max = 2 m_e beta^2 gamma^2 / (1 + 2 gamma m_e/M + (m_e/M)^2)
//! ```
//!
//! Above a cut T_c its integrals are closed forms, with C = (K/2) z^2 (Z/A) rho / beta^2:
//!
//! ```text
//! N(>T_c) = C [ 1/T_c - 1/W - (beta^2/W) ln(W/T_c) + s (W - T_c)/(2 E^2) ]      per cm
//! E(>T_c) = C [ ln(W/T_c) - beta^2 (W - T_c)/W + s (W^2 - T_c^2)/(4 E^2) ]     MeV per cm
//! ```
//!
//! (s = 1 for spin 1/2, 0 for spin 0). The spin-0 part of E(>T_c) is exactly the difference between the
//! Bethe-Bloch loss and the PDG's restricted loss with T_cut = T_c, so the continuous loss below the
//! cut is taken as the crate's Bethe-Bloch collision loss less E(>T_c): deltas above the cut made
//! explicitly plus this continuous loss give back, on average, the full stopping power
//! ([`crate::stopping_power`]). Electrons and positrons (Moller and Bhabha scattering) are not covered.
//!
//! A delta ray of kinetic energy T leaves at cos theta = (T / p) (p_max / W_max) to the particle's
//! direction, p and p_max the momenta of electrons of T and W_max (PDG, same section).

use crate::constants::{BETHE_K_MEV_CM2_PER_MOL, ELECTRON_MASS_MEV};
use crate::material::Material;
use crate::particle::{Particle, Species};
use crate::rng::UniformSource;
use crate::stopping_power::collision_mev_cm2_g;

/// The largest kinetic energy (MeV) a particle of kinetic energy `kinetic_energy_mev` can give a free
/// electron in one collision, W_max; `None` for electrons and positrons or a bad energy.
pub fn max_energy_transfer_mev(particle: &Particle, kinetic_energy_mev: f64) -> Option<f64> {
    if particle.is_electron_or_positron() {
        return None;
    }
    let k = particle.at_kinetic_energy(kinetic_energy_mev).ok()?;
    let r = ELECTRON_MASS_MEV / particle.mass_mev;
    let bg2 = k.beta * k.beta * k.gamma * k.gamma;
    Some(2.0 * ELECTRON_MASS_MEV * bg2 / (1.0 + 2.0 * k.gamma * r + r * r))
}

/// The delta-ray spectrum of one particle at one kinetic energy in one medium, above a cut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeltaRays {
    /// C = (K/2) z^2 (Z/A) rho / beta^2, MeV per cm.
    c_mev_per_cm: f64,
    /// beta^2 of the particle.
    beta2: f64,
    /// W_max, MeV.
    w_max_mev: f64,
    /// 1 / (2 E^2) for spin 1/2, 0 for spin 0, 1/MeV^2.
    spin_term: f64,
    /// The cut T_c, MeV.
    cut_mev: f64,
}

impl DeltaRays {
    /// The delta rays above `cut_mev` of `particle` at `kinetic_energy_mev` in `material`; `None` for
    /// electrons and positrons, a bad energy, a cut that is not positive, or a cut at or above W_max
    /// (no delta ray can pass it).
    pub fn new(
        material: &Material,
        particle: &Particle,
        kinetic_energy_mev: f64,
        cut_mev: f64,
    ) -> Option<DeltaRays> {
        let w_max_mev = max_energy_transfer_mev(particle, kinetic_energy_mev)?;
        let k = particle.at_kinetic_energy(kinetic_energy_mev).ok()?;
        if !(cut_mev > 0.0 && cut_mev < w_max_mev) {
            return None;
        }
        let beta2 = k.beta * k.beta;
        let z2 = particle.charge_e * particle.charge_e;
        let spin_half = matches!(
            particle.species,
            Species::Muon | Species::Antimuon | Species::Proton
        );
        Some(DeltaRays {
            c_mev_per_cm: 0.5
                * BETHE_K_MEV_CM2_PER_MOL
                * z2
                * material.z_over_a
                * material.density_g_cm3
                / beta2,
            beta2,
            w_max_mev,
            spin_term: if spin_half {
                0.5 / (k.total_energy_mev * k.total_energy_mev)
            } else {
                0.0
            },
            cut_mev,
        })
    }

    /// W_max, MeV.
    pub fn max_energy_mev(&self) -> f64 {
        self.w_max_mev
    }

    /// The cut, MeV.
    pub fn cut_mev(&self) -> f64 {
        self.cut_mev
    }

    /// F(T) / T^2 without the prefactor.
    fn shape(&self, t: f64) -> f64 {
        (1.0 - self.beta2 * t / self.w_max_mev + self.spin_term * t * t) / (t * t)
    }

    /// d2N/(dT dx) at delta-ray kinetic energy `t_mev`, per MeV per cm; 0 outside [cut, W_max].
    pub fn density_per_mev_cm(&self, t_mev: f64) -> f64 {
        if !(t_mev >= self.cut_mev && t_mev <= self.w_max_mev) {
            return 0.0;
        }
        self.c_mev_per_cm * self.shape(t_mev)
    }

    /// The mean number of delta rays above the cut per cm of path (the closed form in the module docs).
    pub fn mean_number_per_cm(&self) -> f64 {
        let (tc, w) = (self.cut_mev, self.w_max_mev);
        self.c_mev_per_cm
            * (1.0 / tc - 1.0 / w - self.beta2 / w * (w / tc).ln() + self.spin_term * (w - tc))
    }

    /// The mean kinetic energy carried by delta rays above the cut per cm of path, MeV/cm.
    pub fn mean_energy_mev_per_cm(&self) -> f64 {
        let (tc, w) = (self.cut_mev, self.w_max_mev);
        self.c_mev_per_cm
            * ((w / tc).ln() - self.beta2 * (w - tc) / w + 0.5 * self.spin_term * (w * w - tc * tc))
    }

    /// A delta-ray kinetic energy (MeV) drawn from the spectrum above the cut: 1/T^2 by inversion, then
    /// F(T) by rejection against its largest value (F is convex, so its largest value on the interval is
    /// at one end).
    pub fn sample_energy_mev(&self, rng: &mut impl UniformSource) -> f64 {
        let (tc, w) = (self.cut_mev, self.w_max_mev);
        let f = |t: f64| 1.0 - self.beta2 * t / w + self.spin_term * t * t;
        let f_max = f(tc).max(f(w));
        loop {
            let u = rng.uniform();
            let t = (tc * w / (w - u * (w - tc))).clamp(tc, w);
            if rng.uniform() * f_max <= f(t) {
                return t;
            }
        }
    }

    /// cos theta between a delta ray of kinetic energy `t_mev` and the particle that made it.
    pub fn cos_theta(&self, t_mev: f64) -> f64 {
        let m = ELECTRON_MASS_MEV;
        let p = (t_mev * (t_mev + 2.0 * m)).sqrt();
        let w = self.w_max_mev;
        let p_max = (w * (w + 2.0 * m)).sqrt();
        if p > 0.0 {
            (t_mev / p * p_max / w).clamp(-1.0, 1.0)
        } else {
            0.0
        }
    }
}

/// The continuous (restricted) energy loss -dT/dx in MeV/cm of a heavy particle whose delta rays above
/// `cut_mev` are made explicitly: the Bethe-Bloch collision loss less the mean energy of those delta
/// rays; the full collision loss when no delta ray can pass the cut. Electrons and positrons get their
/// full collision loss.
pub fn restricted_mev_per_cm(
    material: &Material,
    particle: &Particle,
    kinetic_energy_mev: f64,
    cut_mev: f64,
) -> f64 {
    let total =
        collision_mev_cm2_g(material, particle, kinetic_energy_mev) * material.density_g_cm3;
    let above = DeltaRays::new(material, particle, kinetic_energy_mev, cut_mev)
        .map_or(0.0, |d| d.mean_energy_mev_per_cm());
    // The Bethe-Bloch floor keeps the loss positive far below the formula's validity.
    (total - above).max(1e-3 * material.density_g_cm3)
}

/// The kinetic energy (MeV) after `path_cm` of continuous restricted loss ([`restricted_mev_per_cm`]),
/// by classical fourth-order Runge-Kutta in sub-steps losing at most about 2 % of the energy; never
/// negative.
pub fn restricted_energy_after_mev(
    material: &Material,
    particle: &Particle,
    kinetic_energy_mev: f64,
    path_cm: f64,
    cut_mev: f64,
) -> f64 {
    crate::stopping_power::energy_after_mev(kinetic_energy_mev, path_cm, |t| {
        restricted_mev_per_cm(material, particle, t.max(0.0), cut_mev)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::gauss_legendre_8;
    use crate::rng::SplitMix64;

    fn water() -> Material {
        Material::named("water").unwrap()
    }

    /// The integral of `f` over [a, b] in log-spaced Gauss-Legendre panels.
    fn integral(a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let panels = 400;
        let r = (b / a).ln() / panels as f64;
        (0..panels)
            .map(|i| {
                let (lo, hi) = (a * (r * i as f64).exp(), a * (r * (i + 1) as f64).exp());
                gauss_legendre_8(&mut f, lo, hi)
            })
            .sum()
    }

    #[test]
    fn w_max_of_a_1_gev_muon_by_hand() {
        // gamma = 1105.658/105.658 = 10.464452, beta^2 gamma^2 = gamma^2 - 1 = 108.50476,
        // W = 2 x 0.51099895 x 108.50476 / (1 + 2 x 10.464452 x 0.00483633 + 0.00483633^2) = 100.697 MeV.
        let w = max_energy_transfer_mev(&Particle::MUON, 1000.0).unwrap();
        assert!((w - 100.697).abs() < 0.001, "{w}");
        assert!(max_energy_transfer_mev(&Particle::ELECTRON, 1.0).is_none());
    }

    #[test]
    fn mean_number_and_energy_above_a_cut_are_the_integrals_of_the_spectrum() {
        for (particle, t, cut) in [
            (Particle::MUON, 1000.0, 0.25),
            (Particle::MUON, 300.0, 1.0),
            (Particle::PROTON, 2000.0, 0.1),
            (Particle::PION, 500.0, 0.5),
            (Particle::ALPHA, 4000.0, 0.05),
        ] {
            let d = DeltaRays::new(&water(), &particle, t, cut).unwrap();
            let w = d.max_energy_mev();
            let n = integral(cut, w, |x| d.density_per_mev_cm(x));
            let e = integral(cut, w, |x| x * d.density_per_mev_cm(x));
            assert!(
                (d.mean_number_per_cm() / n - 1.0).abs() < 1e-9,
                "{particle:?} {n}"
            );
            assert!(
                (d.mean_energy_mev_per_cm() / e - 1.0).abs() < 1e-9,
                "{particle:?} {e}"
            );
        }
        // By hand for a 1 GeV muon in water above 0.25 MeV: beta^2 = 0.990868, C = 0.5 x 0.307075 x
        // 0.55509 / 0.990868 = 0.0860126 MeV/cm, 1/0.25 - 1/W - (beta^2/W) ln(4 W) + (W - 0.25)/(2 E^2)
        // = 4 - 0.0099308 - 0.0590249 + 0.0000411 = 3.9310854, so 0.338123 per cm.
        let d = DeltaRays::new(&water(), &Particle::MUON, 1000.0, 0.25).unwrap();
        assert!(
            (d.mean_number_per_cm() - 0.338_123).abs() < 2e-6,
            "{}",
            d.mean_number_per_cm()
        );
        // No delta ray can pass a cut at W_max; electrons are not covered.
        assert!(DeltaRays::new(&water(), &Particle::MUON, 1000.0, 101.0).is_none());
        assert!(DeltaRays::new(&water(), &Particle::ELECTRON, 10.0, 0.25).is_none());
        assert_eq!(d.density_per_mev_cm(0.2), 0.0);
    }

    #[test]
    fn sampled_energies_follow_the_spectrum() {
        let d = DeltaRays::new(&water(), &Particle::MUON, 1000.0, 0.25).unwrap();
        let mut rng = SplitMix64::new(5);
        let n = 200_000;
        let mut above_1 = 0usize;
        let mut below_w = true;
        for _ in 0..n {
            let t = d.sample_energy_mev(&mut rng);
            below_w &= (0.25..=d.max_energy_mev()).contains(&t);
            above_1 += (t > 1.0) as usize;
        }
        assert!(below_w);
        // The fraction above 1 MeV is N(>1) / N(>0.25) from the closed form.
        let d1 = DeltaRays::new(&water(), &Particle::MUON, 1000.0, 1.0).unwrap();
        let p = d1.mean_number_per_cm() / d.mean_number_per_cm();
        let f = above_1 as f64 / n as f64;
        let sigma = (p * (1.0 - p) / n as f64).sqrt();
        assert!((f - p).abs() < 4.0 * sigma, "{f} vs {p}");
        // Forward for a small T, close to along the muon for T -> W_max.
        assert!(d.cos_theta(0.3) > 0.4 && d.cos_theta(0.3) < 0.6);
        assert!((d.cos_theta(d.max_energy_mev()) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn restricted_loss_plus_mean_delta_energy_is_the_full_loss() {
        let w = water();
        for (particle, t) in [(Particle::MUON, 1000.0), (Particle::PROTON, 500.0)] {
            let full = collision_mev_cm2_g(&w, &particle, t) * w.density_g_cm3;
            let d = DeltaRays::new(&w, &particle, t, 0.25).unwrap();
            let restricted = restricted_mev_per_cm(&w, &particle, t, 0.25);
            assert!(restricted < full && restricted > 0.5 * full);
            assert!((restricted + d.mean_energy_mev_per_cm() - full).abs() < 1e-12 * full);
        }
        // Over 6 cm of water a 1 GeV muon loses about 6 x 1.5 MeV restricted to below 0.25 MeV.
        let after = restricted_energy_after_mev(&w, &Particle::MUON, 1000.0, 6.0, 0.25);
        let slope = restricted_mev_per_cm(&w, &Particle::MUON, 1000.0, 0.25);
        assert!(
            (1000.0 - after - 6.0 * slope).abs() < 0.01 * 6.0 * slope,
            "{after}"
        );
    }
}
