//! Kinetic-energy spectra of the electrons a reactor or a source makes: beta decay (allowed and unique
//! first-forbidden shapes) and Compton electrons knocked out by gammas (Klein-Nishina), as densities and
//! as samplers, so that a light can emit electrons of many energies rather than one.
//!
//! Beta decay: dN/dT ∝ F(Z, E) p E (Q - T)² S(T), with T the kinetic energy, E = T + m and p the
//! electron's total energy and momentum (MeV), Q the endpoint, F the non-relativistic Fermi function
//! 2πη / (1 - exp(-2πη)), η = Z α E / p (Z of the daughter nucleus, positive for β-), and S = 1 for
//! allowed decays or p² + q² (q = Q - T, the antineutrino's momentum) for unique first-forbidden ones
//! (Sr-90, Y-90). The non-relativistic F is good for light nuclei (mean energies of H-3, C-14 and P-32
//! within 0.3 % of the evaluated ones, tests below) and off by about 4 % in the mean for Z ≈ 40.
//!
//! Compton electrons: for a photon of energy k (κ = k / m), the electron's kinetic energy T lies in
//! [0, T_max], T_max = k 2κ / (1 + 2κ), with the Klein-Nishina density
//! dσ/dT = π r_e² / (m κ²) [2 + s² / (κ² (1 - s)²) + s / (1 - s) (s - 2/κ)], s = T / k,
//! whose integral is the Klein-Nishina total cross-section (checked below).

use crate::constants::{CLASSICAL_ELECTRON_RADIUS_CM, ELECTRON_MASS_MEV, FINE_STRUCTURE};
use crate::rng::UniformSource;

/// The shape of a beta spectrum beyond the statistical factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BetaShape {
    /// Allowed transitions: S = 1.
    Allowed,
    /// Unique first-forbidden transitions (ΔJ = 2, parity change): S = p² + q².
    UniqueFirstForbidden,
}

/// A beta emitter by name: the endpoint and daughter of its main branch and the branch's shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BetaEmitter {
    /// The nuclide, as scenes name it (`"Y-90"`).
    pub name: &'static str,
    /// Endpoint (Q value of the main branch), MeV.
    pub endpoint_mev: f64,
    /// Charge of the daughter nucleus.
    pub daughter_z: f64,
    /// The shape of the main branch.
    pub shape: BetaShape,
}

/// Beta emitters a scene may name (`"string nuclide"`), main branches only (ENSDF endpoints): the
/// light nuclides the tests check, the cobalt of activated steel, and the fission products Sr-90, Y-90
/// and Cs-137 (unique first-forbidden).
pub const BETA_EMITTERS: &[BetaEmitter] = &[
    BetaEmitter {
        name: "H-3",
        endpoint_mev: 0.018591,
        daughter_z: 2.0,
        shape: BetaShape::Allowed,
    },
    BetaEmitter {
        name: "C-14",
        endpoint_mev: 0.156476,
        daughter_z: 7.0,
        shape: BetaShape::Allowed,
    },
    BetaEmitter {
        name: "P-32",
        endpoint_mev: 1.71066,
        daughter_z: 16.0,
        shape: BetaShape::Allowed,
    },
    BetaEmitter {
        name: "Co-60",
        endpoint_mev: 0.3179,
        daughter_z: 28.0,
        shape: BetaShape::Allowed,
    },
    BetaEmitter {
        name: "Sr-90",
        endpoint_mev: 0.5459,
        daughter_z: 39.0,
        shape: BetaShape::UniqueFirstForbidden,
    },
    BetaEmitter {
        name: "Y-90",
        endpoint_mev: 2.2788,
        daughter_z: 40.0,
        shape: BetaShape::UniqueFirstForbidden,
    },
    BetaEmitter {
        name: "Cs-137",
        endpoint_mev: 0.514,
        daughter_z: 56.0,
        shape: BetaShape::UniqueFirstForbidden,
    },
];

/// The names of [`BETA_EMITTERS`], in their order.
pub const BETA_EMITTER_NAMES: &[&str] =
    &["H-3", "C-14", "P-32", "Co-60", "Sr-90", "Y-90", "Cs-137"];

/// The beta emitter called `name` (case-insensitive), if [`BETA_EMITTERS`] has it.
pub fn beta_emitter(name: &str) -> Option<&'static BetaEmitter> {
    BETA_EMITTERS
        .iter()
        .find(|e| e.name.eq_ignore_ascii_case(name))
}

/// A tabulated kinetic-energy spectrum on [0, T_max] with its cumulative distribution, for sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergySpectrum {
    /// Bin edges in MeV (`n + 1` values from 0 to T_max).
    edges: Vec<f64>,
    /// Cumulative probability at each edge (0 ... 1).
    cdf: Vec<f64>,
    /// Mean kinetic energy, MeV.
    mean_mev: f64,
}

/// Bins of the tables (midpoint rule inside each; the densities are smooth).
const BINS: usize = 4096;

impl EnergySpectrum {
    /// Tabulates `density` (any non-negative function of T in MeV) on [0, `t_max`].
    fn tabulate(t_max: f64, density: impl Fn(f64) -> f64) -> Option<EnergySpectrum> {
        if !(t_max.is_finite() && t_max > 0.0) {
            return None;
        }
        let h = t_max / BINS as f64;
        let mut edges = Vec::with_capacity(BINS + 1);
        let mut cdf = Vec::with_capacity(BINS + 1);
        let (mut sum, mut first_moment) = (0.0, 0.0);
        edges.push(0.0);
        cdf.push(0.0);
        for i in 0..BINS {
            let t = (i as f64 + 0.5) * h;
            let f = density(t).max(0.0);
            if !f.is_finite() {
                return None;
            }
            sum += f * h;
            first_moment += f * t * h;
            edges.push((i + 1) as f64 * h);
            cdf.push(sum);
        }
        if sum <= 0.0 {
            return None;
        }
        for c in &mut cdf {
            *c /= sum;
        }
        Some(EnergySpectrum {
            edges,
            cdf,
            mean_mev: first_moment / sum,
        })
    }

    /// The beta spectrum of a decay with endpoint `q_mev` to a daughter of charge `z_daughter`
    /// (negative for β+ decay), or `None` if the endpoint is not positive and finite.
    pub fn beta(q_mev: f64, z_daughter: f64, shape: BetaShape) -> Option<EnergySpectrum> {
        let m = ELECTRON_MASS_MEV;
        EnergySpectrum::tabulate(q_mev, |t| {
            let p = (t * t + 2.0 * t * m).sqrt();
            let e = t + m;
            let q = q_mev - t;
            let eta = z_daughter * FINE_STRUCTURE * e / p;
            let x = 2.0 * std::f64::consts::PI * eta;
            let fermi = if x.abs() < 1e-9 {
                1.0
            } else {
                x / (1.0 - (-x).exp())
            };
            let s = match shape {
                BetaShape::Allowed => 1.0,
                BetaShape::UniqueFirstForbidden => p * p + q * q,
            };
            fermi * p * e * q * q * s
        })
    }

    /// The spectrum of Compton electrons knocked out by photons of `k_mev` (Klein-Nishina), or `None`
    /// if the photon energy is not positive and finite.
    pub fn compton(k_mev: f64) -> Option<EnergySpectrum> {
        if !(k_mev.is_finite() && k_mev > 0.0) {
            return None;
        }
        EnergySpectrum::tabulate(compton_edge_mev(k_mev), |t| {
            klein_nishina_dsigma_dt(k_mev, t)
        })
    }

    /// The probability of a kinetic energy in [`lo_mev`, `hi_mev`] (from the tabulated distribution).
    pub fn probability_between(&self, lo_mev: f64, hi_mev: f64) -> f64 {
        (self.cdf_at(hi_mev) - self.cdf_at(lo_mev)).max(0.0)
    }

    /// Mean kinetic energy in MeV.
    pub fn mean_mev(&self) -> f64 {
        self.mean_mev
    }

    /// The largest kinetic energy (the endpoint or the Compton edge), MeV.
    pub fn max_mev(&self) -> f64 {
        *self.edges.last().unwrap_or(&0.0)
    }

    /// Fraction of the electrons above `t_mev` (e.g. above the Cherenkov threshold).
    pub fn fraction_above(&self, t_mev: f64) -> f64 {
        1.0 - self.cdf_at(t_mev)
    }

    fn cdf_at(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let max = self.max_mev();
        if t >= max {
            return 1.0;
        }
        let x = t / max * BINS as f64;
        let i = (x as usize).min(BINS - 1);
        self.cdf[i] + (x - i as f64) * (self.cdf[i + 1] - self.cdf[i])
    }

    /// Draws one kinetic energy (MeV), by inverting the tabulated distribution (linear inside a bin).
    pub fn sample(&self, rng: &mut impl UniformSource) -> f64 {
        let u = rng.uniform();
        let i = self.cdf.partition_point(|&c| c <= u).clamp(1, BINS) - 1;
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let f = if c1 > c0 { (u - c0) / (c1 - c0) } else { 0.5 };
        self.edges[i] + f * (self.edges[i + 1] - self.edges[i])
    }
}

/// The Compton edge: the largest kinetic energy a photon of `k_mev` gives an electron.
pub fn compton_edge_mev(k_mev: f64) -> f64 {
    let kappa = k_mev / ELECTRON_MASS_MEV;
    k_mev * 2.0 * kappa / (1.0 + 2.0 * kappa)
}

/// Klein-Nishina dσ/dT (cm² per MeV) for a photon of `k_mev` giving an electron kinetic energy `t_mev`.
pub fn klein_nishina_dsigma_dt(k_mev: f64, t_mev: f64) -> f64 {
    let m = ELECTRON_MASS_MEV;
    let kappa = k_mev / m;
    if !(t_mev >= 0.0 && t_mev <= compton_edge_mev(k_mev)) {
        return 0.0;
    }
    let s = t_mev / k_mev;
    let re2 = CLASSICAL_ELECTRON_RADIUS_CM * CLASSICAL_ELECTRON_RADIUS_CM;
    std::f64::consts::PI * re2 / (m * kappa * kappa)
        * (2.0
            + s * s / (kappa * kappa * (1.0 - s) * (1.0 - s))
            + s / (1.0 - s) * (s - 2.0 / kappa))
}

/// The Klein-Nishina total cross-section per electron (cm²) for a photon of `k_mev`.
pub fn klein_nishina_sigma_cm2(k_mev: f64) -> f64 {
    let k = k_mev / ELECTRON_MASS_MEV;
    let l = (1.0 + 2.0 * k).ln();
    let re2 = CLASSICAL_ELECTRON_RADIUS_CM * CLASSICAL_ELECTRON_RADIUS_CM;
    2.0 * std::f64::consts::PI
        * re2
        * ((1.0 + k) / (k * k) * (2.0 * (1.0 + k) / (1.0 + 2.0 * k) - l / k) + l / (2.0 * k)
            - (1.0 + 3.0 * k) / ((1.0 + 2.0 * k) * (1.0 + 2.0 * k)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::composite;
    use crate::SplitMix64;

    #[test]
    fn allowed_beta_spectra_have_the_evaluated_mean_energies() {
        // Mean beta energies from the evaluated nuclear data (NNDC / ENSDF): H-3 5.685 keV
        // (Q 18.591 keV), C-14 49.47 keV (Q 156.476 keV), P-32 694.9 keV (Q 1710.66 keV).
        for (name, q, z, mean) in [
            ("H-3", 0.018591, 2.0, 0.005685),
            ("C-14", 0.156476, 7.0, 0.04947),
            ("P-32", 1.71066, 16.0, 0.6949),
        ] {
            let s = EnergySpectrum::beta(q, z, BetaShape::Allowed).unwrap();
            let err = s.mean_mev() / mean - 1.0;
            assert!(
                err.abs() < 0.005,
                "{name}: {} vs {mean} ({err:+.4})",
                s.mean_mev()
            );
            assert_eq!(s.max_mev(), q);
        }
        // The Coulomb attraction of beta- decay pulls the spectrum down: without it the mean rises.
        let with = EnergySpectrum::beta(1.71066, 16.0, BetaShape::Allowed).unwrap();
        let without = EnergySpectrum::beta(1.71066, 0.0, BetaShape::Allowed).unwrap();
        assert!(without.mean_mev() > with.mean_mev() * 1.02);
    }

    #[test]
    fn unique_forbidden_shape_is_harder_than_allowed() {
        // Y-90 (Q 2.2788 MeV, unique first forbidden): evaluated mean 0.9267 MeV; the
        // non-relativistic Fermi function at Z = 40 leaves it within 5 %, and the allowed shape is
        // softer than the forbidden one.
        let f = EnergySpectrum::beta(2.2788, 40.0, BetaShape::UniqueFirstForbidden).unwrap();
        let a = EnergySpectrum::beta(2.2788, 40.0, BetaShape::Allowed).unwrap();
        assert!(
            (f.mean_mev() / 0.9267 - 1.0).abs() < 0.05,
            "{}",
            f.mean_mev()
        );
        assert!(f.mean_mev() > a.mean_mev());
    }

    #[test]
    fn klein_nishina_density_integrates_to_the_total_cross_section() {
        // Low-energy limit: sigma = sigma_Thomson (1 - 2 kappa + 26/5 kappa^2 - ...), at kappa = 0.01.
        let thomson = 8.0 * std::f64::consts::PI / 3.0 * CLASSICAL_ELECTRON_RADIUS_CM.powi(2);
        let kappa = 0.01;
        let series = 1.0 - 2.0 * kappa + 5.2 * kappa * kappa;
        let ratio = klein_nishina_sigma_cm2(kappa * ELECTRON_MASS_MEV) / thomson;
        assert!((ratio / series - 1.0).abs() < 3e-5, "{ratio} vs {series}");
        // The density integrates to the closed-form total at energies from 100 keV to 10 MeV (Cs-137,
        // Co-60 and Tl-208 lines among them).
        for k in [0.1, 0.662, 1.173, 1.333, 2.614, 10.0] {
            let integral = composite(
                |t| klein_nishina_dsigma_dt(k, t),
                0.0,
                compton_edge_mev(k),
                4000,
            );
            let total = klein_nishina_sigma_cm2(k);
            assert!(
                (integral / total - 1.0).abs() < 1e-6,
                "{k}: {integral} vs {total}"
            );
        }
        // Cs-137's 662 keV gamma has its Compton edge at 477.3 keV.
        assert!((compton_edge_mev(0.661657) - 0.4773).abs() < 2e-4);
    }

    #[test]
    fn samples_follow_the_spectrum() {
        let s = EnergySpectrum::compton(1.333).unwrap();
        let mut rng = SplitMix64::new(9);
        let n = 200_000;
        let (mut sum, mut above) = (0.0, 0);
        for _ in 0..n {
            let t = s.sample(&mut rng);
            assert!((0.0..=s.max_mev()).contains(&t));
            sum += t;
            above += usize::from(t > 0.5);
        }
        let mean = sum / n as f64;
        assert!(
            (mean / s.mean_mev() - 1.0).abs() < 0.005,
            "{mean} vs {}",
            s.mean_mev()
        );
        let frac = above as f64 / n as f64;
        assert!(
            (frac - s.fraction_above(0.5)).abs() < 0.004,
            "{frac} vs {}",
            s.fraction_above(0.5)
        );
    }

    #[test]
    fn named_emitters_have_their_names_and_spectra() {
        assert_eq!(BETA_EMITTERS.len(), BETA_EMITTER_NAMES.len());
        for (e, name) in BETA_EMITTERS.iter().zip(BETA_EMITTER_NAMES) {
            assert_eq!(e.name, *name);
            assert_eq!(beta_emitter(&name.to_lowercase()), Some(e));
            let s = EnergySpectrum::beta(e.endpoint_mev, e.daughter_z, e.shape).unwrap();
            assert!(s.mean_mev() > 0.2 * e.endpoint_mev && s.mean_mev() < 0.5 * e.endpoint_mev);
            assert!((s.probability_between(0.0, e.endpoint_mev) - 1.0).abs() < 1e-12);
        }
        // Sr-90's evaluated mean energy is 195.8 keV (unique first-forbidden, Z = 39).
        let sr = beta_emitter("Sr-90").unwrap();
        let s = EnergySpectrum::beta(sr.endpoint_mev, sr.daughter_z, sr.shape).unwrap();
        assert!(
            (s.mean_mev() / 0.1958 - 1.0).abs() < 0.05,
            "{}",
            s.mean_mev()
        );
        assert!(beta_emitter("U-235").is_none());
    }

    #[test]
    fn bad_input_gives_none() {
        assert!(EnergySpectrum::beta(0.0, 16.0, BetaShape::Allowed).is_none());
        assert!(EnergySpectrum::beta(f64::NAN, 16.0, BetaShape::Allowed).is_none());
        assert!(EnergySpectrum::compton(-1.0).is_none());
        assert_eq!(klein_nishina_dsigma_dt(1.0, 5.0), 0.0);
    }
}
