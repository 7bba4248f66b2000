//! Charged particles and their kinematics.
//!
//! A particle is a rest energy m (MeV) and a charge z (units of the elementary charge). Its kinematic
//! state follows from the kinetic energy T or from the speed beta = v/c:
//! gamma = 1 + T/m, p c = sqrt(T (T + 2m)), beta = p c / (T + m) (this form keeps full precision as
//! beta -> 1, where sqrt(1 - 1/gamma^2) loses digits). Cherenkov light is emitted where beta n > 1, so the
//! threshold is beta_t = 1/n, or in kinetic energy T_t = m (1/sqrt(1 - 1/n^2) - 1).

use crate::constants::{
    ALPHA_MASS_MEV, CHARGED_PION_MASS_MEV, ELECTRON_MASS_MEV, MUON_MASS_MEV, PROTON_MASS_MEV,
};

/// The kinds of particle the crate knows by name; `Custom` is any other (mass, charge).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Species {
    /// e-.
    Electron,
    /// e+.
    Positron,
    /// mu-.
    Muon,
    /// mu+.
    Antimuon,
    /// pi+ or pi- (the charge sign does not change Cherenkov emission or energy loss here).
    ChargedPion,
    /// p.
    Proton,
    /// The helium-4 nucleus, charge 2.
    Alpha,
    /// A particle given by its mass and charge (energy loss by the Bethe-Bloch formula).
    Custom,
}

/// Canonical names accepted by [`Particle::named`].
pub const PARTICLE_NAMES: &[&str] = &[
    "electron", "positron", "muon", "antimuon", "pion", "proton", "alpha",
];

/// A charged particle: its kind, rest energy and charge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    /// Which particle this is (selects the energy-loss formula).
    pub species: Species,
    /// Rest energy m c^2 in MeV.
    pub mass_mev: f64,
    /// Charge in units of the elementary charge (sign kept; only z^2 enters the formulas).
    pub charge_e: f64,
}

/// The kinematic state of a particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Kinetic energy T in MeV.
    pub kinetic_energy_mev: f64,
    /// Total energy E = T + m in MeV.
    pub total_energy_mev: f64,
    /// Lorentz factor gamma = E / m.
    pub gamma: f64,
    /// Speed beta = v / c.
    pub beta: f64,
    /// Momentum p c in MeV (p in MeV/c).
    pub momentum_mev: f64,
}

/// Why a particle or kinematic state could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum ParticleError {
    /// Mass must be finite and positive.
    BadMass(f64),
    /// Charge must be finite and non-zero (a neutral particle emits no Cherenkov light).
    BadCharge(f64),
    /// Kinetic energy must be finite and not negative.
    BadEnergy(f64),
    /// beta must lie in [0, 1).
    BadBeta(f64),
}

impl std::fmt::Display for ParticleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BadMass(m) => {
                write!(f, "particle mass must be a positive number of MeV, got {m}")
            }
            Self::BadCharge(z) => write!(f, "particle charge must be a non-zero number, got {z}"),
            Self::BadEnergy(t) => write!(f, "kinetic energy must be zero or more MeV, got {t}"),
            Self::BadBeta(b) => write!(f, "beta must be at least 0 and below 1, got {b}"),
        }
    }
}

impl std::error::Error for ParticleError {}

impl Particle {
    /// The electron.
    pub const ELECTRON: Particle = Particle::known(Species::Electron, ELECTRON_MASS_MEV, -1.0);
    /// The positron.
    pub const POSITRON: Particle = Particle::known(Species::Positron, ELECTRON_MASS_MEV, 1.0);
    /// The negative muon.
    pub const MUON: Particle = Particle::known(Species::Muon, MUON_MASS_MEV, -1.0);
    /// The positive muon.
    pub const ANTIMUON: Particle = Particle::known(Species::Antimuon, MUON_MASS_MEV, 1.0);
    /// The positive charged pion.
    pub const PION: Particle = Particle::known(Species::ChargedPion, CHARGED_PION_MASS_MEV, 1.0);
    /// The proton.
    pub const PROTON: Particle = Particle::known(Species::Proton, PROTON_MASS_MEV, 1.0);
    /// The alpha particle.
    pub const ALPHA: Particle = Particle::known(Species::Alpha, ALPHA_MASS_MEV, 2.0);

    const fn known(species: Species, mass_mev: f64, charge_e: f64) -> Particle {
        Particle {
            species,
            mass_mev,
            charge_e,
        }
    }

    /// A particle by name: electron (e-), positron (e+), muon (mu-), antimuon (mu+), pion (pi+, pi-,
    /// charged-pion), proton (p), alpha; case is ignored.
    pub fn named(name: &str) -> Option<Particle> {
        let p = match name.trim().to_ascii_lowercase().as_str() {
            "electron" | "e-" | "e" => Particle::ELECTRON,
            "positron" | "e+" => Particle::POSITRON,
            "muon" | "mu-" | "mu" => Particle::MUON,
            "antimuon" | "mu+" => Particle::ANTIMUON,
            "pion" | "pi+" | "charged-pion" | "charged_pion" => Particle::PION,
            "pi-" => Particle {
                charge_e: -1.0,
                ..Particle::PION
            },
            "proton" | "p" => Particle::PROTON,
            "alpha" => Particle::ALPHA,
            _ => return None,
        };
        Some(p)
    }

    /// A particle of rest energy `mass_mev` and charge `charge_e` (elementary charges).
    pub fn custom(mass_mev: f64, charge_e: f64) -> Result<Particle, ParticleError> {
        if !(mass_mev.is_finite() && mass_mev > 0.0) {
            return Err(ParticleError::BadMass(mass_mev));
        }
        if !(charge_e.is_finite() && charge_e != 0.0) {
            return Err(ParticleError::BadCharge(charge_e));
        }
        Ok(Particle {
            species: Species::Custom,
            mass_mev,
            charge_e,
        })
    }

    /// The canonical name ("custom" for a custom particle). A negative pion is "pi-", so that the name
    /// reads back as the same particle through [`Particle::named`].
    pub fn name(&self) -> &'static str {
        match self.species {
            Species::ChargedPion if self.charge_e < 0.0 => "pi-",
            Species::Electron => "electron",
            Species::Positron => "positron",
            Species::Muon => "muon",
            Species::Antimuon => "antimuon",
            Species::ChargedPion => "pion",
            Species::Proton => "proton",
            Species::Alpha => "alpha",
            Species::Custom => "custom",
        }
    }

    /// Whether this is an electron or positron (energy loss by the Rohrlich-Carlson formula plus
    /// bremsstrahlung rather than by Bethe-Bloch).
    pub fn is_electron_or_positron(&self) -> bool {
        matches!(self.species, Species::Electron | Species::Positron)
    }

    /// The state at kinetic energy `kinetic_energy_mev` (>= 0, finite).
    pub fn at_kinetic_energy(&self, kinetic_energy_mev: f64) -> Result<Kinematics, ParticleError> {
        if !(kinetic_energy_mev.is_finite() && kinetic_energy_mev >= 0.0) {
            return Err(ParticleError::BadEnergy(kinetic_energy_mev));
        }
        let m = self.mass_mev;
        let t = kinetic_energy_mev;
        let total = t + m;
        let p = (t * (t + 2.0 * m)).sqrt();
        Ok(Kinematics {
            kinetic_energy_mev: t,
            total_energy_mev: total,
            gamma: total / m,
            beta: p / total,
            momentum_mev: p,
        })
    }

    /// The state at speed `beta` (0 <= beta < 1).
    pub fn at_beta(&self, beta: f64) -> Result<Kinematics, ParticleError> {
        if !(beta.is_finite() && (0.0..1.0).contains(&beta)) {
            return Err(ParticleError::BadBeta(beta));
        }
        let m = self.mass_mev;
        let b2 = beta * beta;
        let gamma = 1.0 / (1.0 - b2).sqrt();
        // T = m (gamma - 1) written as m beta^2 gamma^2 / (gamma + 1): no cancellation at small beta.
        let t = m * b2 * gamma * gamma / (gamma + 1.0);
        Ok(Kinematics {
            kinetic_energy_mev: t,
            total_energy_mev: m * gamma,
            gamma,
            beta,
            momentum_mev: m * beta * gamma,
        })
    }

    /// beta at kinetic energy `kinetic_energy_mev` (NaN for a negative energy).
    pub fn beta_at(&self, kinetic_energy_mev: f64) -> f64 {
        self.at_kinetic_energy(kinetic_energy_mev)
            .map_or(f64::NAN, |k| k.beta)
    }

    /// The Cherenkov threshold in kinetic energy for refractive index `n`:
    /// T_t = m (1/sqrt(1 - 1/n^2) - 1); infinite where n <= 1 (no emission at any speed).
    pub fn threshold_kinetic_energy_mev(&self, n: f64) -> f64 {
        if n.is_nan() || n <= 1.0 {
            return f64::INFINITY;
        }
        self.mass_mev * (1.0 / (1.0 - 1.0 / (n * n)).sqrt() - 1.0)
    }
}

/// The Cherenkov threshold speed for refractive index `n`: beta_t = 1/n.
pub fn threshold_beta(n: f64) -> f64 {
    1.0 / n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn kinematics_closed_forms() {
        let e = Particle::ELECTRON.at_kinetic_energy(2.0).unwrap();
        let m = ELECTRON_MASS_MEV;
        let gamma = 1.0 + 2.0 / m;
        assert!(rel(e.gamma, gamma) < 1e-12);
        assert!(rel(e.beta, (1.0 - 1.0 / (gamma * gamma)).sqrt()) < 1e-12);
        assert!(rel(e.momentum_mev, (2.0 * (2.0 + 2.0 * m)).sqrt()) < 1e-12);
    }

    #[test]
    fn beta_and_energy_round_trip() {
        for p in [
            Particle::ELECTRON,
            Particle::MUON,
            Particle::PROTON,
            Particle::ALPHA,
        ] {
            for t in [1e-4, 0.5, 2.0, 100.0] {
                let k = p.at_kinetic_energy(t).unwrap();
                let back = p.at_beta(k.beta).unwrap();
                assert!(rel(back.kinetic_energy_mev, t) < 1e-7, "{p:?} {t}");
            }
        }
    }

    #[test]
    fn threshold_gives_beta_one_over_n() {
        let n = 1.333;
        for p in [Particle::ELECTRON, Particle::PION, Particle::PROTON] {
            let t = p.threshold_kinetic_energy_mev(n);
            assert!(rel(p.beta_at(t), 1.0 / n) < 1e-12);
        }
        assert!(Particle::ELECTRON
            .threshold_kinetic_energy_mev(1.0)
            .is_infinite());
        assert!(rel(threshold_beta(1.5), 1.0 / 1.5) < 1e-15);
    }

    #[test]
    fn every_named_particle_reads_back_from_its_name() {
        for name in PARTICLE_NAMES
            .iter()
            .copied()
            .chain(["pi-", "pi+", "e+", "mu+"])
        {
            let p = Particle::named(name).unwrap();
            assert_eq!(Particle::named(p.name()), Some(p), "{name} -> {}", p.name());
        }
    }

    #[test]
    fn names_and_bad_input() {
        for name in PARTICLE_NAMES {
            assert_eq!(Particle::named(name).unwrap().name(), *name);
        }
        assert_eq!(Particle::ALPHA.charge_e, 2.0);
        assert!(Particle::named("graviton").is_none());
        assert!(Particle::custom(-1.0, 1.0).is_err());
        assert!(Particle::custom(1.0, 0.0).is_err());
        assert_eq!(
            Particle::custom(500.0, 1.0).unwrap().species,
            Species::Custom
        );
        assert!(Particle::ELECTRON.at_kinetic_energy(-1.0).is_err());
        assert!(Particle::ELECTRON.at_kinetic_energy(f64::NAN).is_err());
        assert!(Particle::ELECTRON.at_beta(1.0).is_err());
    }
}
