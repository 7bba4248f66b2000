//! What energy loss needs to know about a medium: density, mean excitation energy, Z/A, radiation length,
//! the bremsstrahlung charge factor and the density-effect parameters.
//!
//! Values for the named media (same names as [`crate::RefractiveIndex::named`]):
//!
//! | medium | rho g/cm^3 | I eV | Z/A | X0 g/cm^2 | density effect | source |
//! |---|---|---|---|---|---|---|
//! | water | 1.000 | 75.0 | 0.55509 | 36.08 | tabulated | ESTAR, PDG, Sternheimer et al. 1984 |
//! | heavy water | 1.1056 | 75.0 | 0.49931 | 40.11 | general rule | I as for H2O; X0 from H, O by Bragg's rule with A(D) |
//! | N-BK7 | 2.51 | 134.0 | 0.49707 | 28.17 | general rule | Schott density; I, Z/A, X0 of borosilicate glass (PDG "Pyrex") |
//! | fused silica | 2.20 | 139.2 | 0.49930 | 27.05 | general rule | PDG SiO2, at the density of fused silica |
//! | PMMA | 1.19 | 74.0 | 0.53937 | 40.55 | tabulated | PDG, Sternheimer et al. 1984 |
//! | air (dry, 1 atm) | 1.205e-3 | 85.7 | 0.49919 | 36.62 | tabulated | PDG, Sternheimer et al. 1984 |
//!
//! N-BK7's exact composition (it contains barium and potassium oxides) is not public in full; borosilicate
//! glass is the closest composition with published energy-loss data, which is good to a few percent.

use crate::density_effect::DensityEffect;

/// Energy-loss properties of a medium.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// A short name for messages.
    pub name: String,
    /// Mass density in g/cm^3.
    pub density_g_cm3: f64,
    /// Mean excitation energy I in eV.
    pub mean_excitation_ev: f64,
    /// Ratio of atomic number to mass number, mol/g (electrons per unit mass over Avogadro's number).
    pub z_over_a: f64,
    /// Radiation length X0 in g/cm^2.
    pub radiation_length_g_cm2: f64,
    /// sum_i w_i Z_i (Z_i + 1) / A_i in mol/g: the charge factor of electron bremsstrahlung.
    pub bremsstrahlung_z2_over_a: f64,
    /// Sternheimer's density-effect parameters.
    pub density_effect: DensityEffect,
}

impl Material {
    /// The energy-loss properties of a named medium ("water", "heavy-water", "glass-BK7" / "N-BK7" /
    /// "bk7", "fused-silica", "pmma", "air"; case ignored), or `None`.
    pub fn named(name: &str) -> Option<Material> {
        let key = name.trim().to_ascii_lowercase().replace('_', "-");
        let table = |c_bar, x0, x1, a, k| DensityEffect {
            c_bar,
            x0,
            x1,
            a,
            k,
            delta0: 0.0,
        };
        let m =
            |name: &str, rho: f64, i: f64, za: f64, x0: f64, bz: f64, de: Option<DensityEffect>| {
                Material {
                    name: name.to_string(),
                    density_g_cm3: rho,
                    mean_excitation_ev: i,
                    z_over_a: za,
                    radiation_length_g_cm2: x0,
                    bremsstrahlung_z2_over_a: bz,
                    density_effect: de.unwrap_or_else(|| DensityEffect::general(i, rho, za, false)),
                }
            };
        // Bremsstrahlung factors from the compositions: H2O 76/18.015, D2O 76/20.028,
        // SiO2 354/60.084, PMMA (C5H8O2) 370/100.12, air by mass N 0.755 O 0.232 Ar 0.013,
        // borosilicate glass by mass B 0.040 O 0.540 Na 0.028 Al 0.012 Si 0.377 K 0.003.
        Some(match key.as_str() {
            "water" | "h2o" => m(
                "water",
                1.0,
                75.0,
                0.55509,
                36.08,
                4.2187,
                Some(table(3.5017, 0.2400, 2.8004, 0.09116, 3.4773)),
            ),
            "heavy-water" | "d2o" => m("heavy-water", 1.1056, 75.0, 0.49931, 40.11, 3.7947, None),
            "glass-bk7" | "n-bk7" | "bk7" => {
                m("glass-BK7", 2.51, 134.0, 0.49707, 28.17, 5.63, None)
            }
            "fused-silica" | "silica" => {
                m("fused-silica", 2.20, 139.2, 0.49930, 27.05, 5.8917, None)
            }
            "pmma" | "acrylic" => m(
                "pmma",
                1.19,
                74.0,
                0.53937,
                40.55,
                3.6956,
                Some(table(3.3297, 0.1824, 2.6681, 0.11433, 3.3836)),
            ),
            "air" => m(
                "air",
                1.205e-3,
                85.7,
                0.49919,
                36.62,
                4.174,
                Some(table(10.5961, 1.7418, 4.2759, 0.10914, 3.3994)),
            ),
            _ => return None,
        })
    }

    /// Radiation length in cm (X0 / rho).
    pub fn radiation_length_cm(&self) -> f64 {
        self.radiation_length_g_cm2 / self.density_g_cm3
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NAMED_MEDIA;

    #[test]
    fn every_named_medium_has_energy_loss_data() {
        for name in NAMED_MEDIA {
            let m = Material::named(name).unwrap();
            assert!(m.density_g_cm3 > 0.0 && m.mean_excitation_ev > 0.0 && m.z_over_a > 0.4);
            assert!(m.radiation_length_cm() > 0.0);
        }
        assert!((Material::named("water").unwrap().radiation_length_cm() - 36.08).abs() < 1e-12);
        assert!(Material::named("vacuum").is_none());
    }
}
