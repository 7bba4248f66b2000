//! The density-effect correction delta of the stopping power (Sternheimer's parametrisation).
//!
//! A fast particle polarises the medium, which screens its field and lowers the collision loss at high
//! energy. Sternheimer writes the correction as a function of x = log10(beta gamma) = log10(p / (m c)):
//!
//! ```text
//! delta = delta0 10^(2 (x - x0))            x <  x0  (zero for insulators, delta0 = 0)
//! delta = 2 ln(10) x - C + a (x1 - x)^k     x0 <= x < x1
//! delta = 2 ln(10) x - C                     x >= x1
//! ```
//!
//! Parameters for many materials are tabulated by Sternheimer, Berger & Seltzer, At. Data Nucl. Data
//! Tables 30, 261 (1984) (reproduced in the PDG's atomic and nuclear properties tables); for any other
//! material [`DensityEffect::general`] derives them from the mean excitation energy and the plasma energy by
//! the general rules of Sternheimer & Peierls, Phys. Rev. B 3, 3681 (1971).

/// Sternheimer's density-effect parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityEffect {
    /// C (often written -C in tables), dimensionless.
    pub c_bar: f64,
    /// Lower limit x0 of the intermediate region.
    pub x0: f64,
    /// Upper limit x1 of the intermediate region.
    pub x1: f64,
    /// Coefficient a of the intermediate region.
    pub a: f64,
    /// Exponent k (m in some tables) of the intermediate region.
    pub k: f64,
    /// Low-energy value delta0 for conductors (0 for insulators).
    pub delta0: f64,
}

/// Plasma energy hbar omega_p in eV for an electron density given by density (g/cm^3) times Z/A:
/// 28.816 sqrt(rho Z/A) eV (PDG).
pub fn plasma_energy_ev(density_g_cm3: f64, z_over_a: f64) -> f64 {
    28.816 * (density_g_cm3 * z_over_a).sqrt()
}

impl DensityEffect {
    /// Sternheimer & Peierls' general parameters from the mean excitation energy I (eV), the density and
    /// Z/A; `gas` selects the rules for gases.
    pub fn general(
        mean_excitation_ev: f64,
        density_g_cm3: f64,
        z_over_a: f64,
        gas: bool,
    ) -> DensityEffect {
        let c_bar =
            1.0 + 2.0 * (mean_excitation_ev / plasma_energy_ev(density_g_cm3, z_over_a)).ln();
        let (x0, x1) = if gas {
            match c_bar {
                c if c < 10.0 => (1.6, 4.0),
                c if c < 10.5 => (1.7, 4.0),
                c if c < 11.0 => (1.8, 4.0),
                c if c < 11.5 => (1.9, 4.0),
                c if c < 12.25 => (2.0, 4.0),
                c if c < 13.804 => (2.0, 5.0),
                c => (0.326 * c - 2.5, 5.0),
            }
        } else if mean_excitation_ev < 100.0 {
            (
                if c_bar < 3.681 {
                    0.2
                } else {
                    0.326 * c_bar - 1.0
                },
                2.0,
            )
        } else {
            (
                if c_bar < 5.215 {
                    0.2
                } else {
                    0.326 * c_bar - 1.5
                },
                3.0,
            )
        };
        let k = 3.0;
        let a = (c_bar - 2.0 * std::f64::consts::LN_10 * x0) / (x1 - x0).powf(k);
        DensityEffect {
            c_bar,
            x0,
            x1,
            a,
            k,
            delta0: 0.0,
        }
    }

    /// delta at x = log10(beta gamma).
    pub fn delta(&self, x: f64) -> f64 {
        let two_ln10 = 2.0 * std::f64::consts::LN_10;
        if x < self.x0 {
            self.delta0 * 10f64.powf(2.0 * (x - self.x0))
        } else if x < self.x1 {
            (two_ln10 * x - self.c_bar + self.a * (self.x1 - x).powf(self.k)).max(0.0)
        } else {
            two_ln10 * x - self.c_bar
        }
    }

    /// delta for a particle of momentum `momentum_mev` (p c) and rest energy `mass_mev`.
    pub fn delta_at(&self, momentum_mev: f64, mass_mev: f64) -> f64 {
        if momentum_mev <= 0.0 {
            return 0.0;
        }
        self.delta((momentum_mev / mass_mev).log10())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn general_rule_reproduces_water_c_bar() {
        // Sternheimer 1984 gives C = 3.5017 for water with I = 75 eV.
        let d = DensityEffect::general(75.0, 1.0, 0.55509, false);
        assert!((d.c_bar - 3.5017).abs() < 2e-3, "{}", d.c_bar);
    }

    #[test]
    fn delta_is_continuous_and_grows() {
        let d = DensityEffect::general(75.0, 1.0, 0.55509, false);
        let e = 1e-9;
        assert!((d.delta(d.x1 - e) - d.delta(d.x1 + e)).abs() < 1e-6);
        assert!(d.delta(d.x0 - e).abs() < 1e-6);
        assert!(d.delta(3.0) > d.delta(1.0));
        assert_eq!(d.delta(-1.0), 0.0);
    }
}
