//! Physical constants, CODATA 2018 (NIST, <https://physics.nist.gov/cuu/Constants/>), and the few
//! derived values the rest of the crate uses. Masses are rest energies in MeV.

/// Fine-structure constant alpha (dimensionless), CODATA 2018.
pub const FINE_STRUCTURE: f64 = 7.297_352_569_3e-3;
/// Reduced Planck constant times the speed of light, hbar c, in eV nm (CODATA 2018).
pub const HBAR_C_EV_NM: f64 = 197.326_980_4;
/// Planck constant times the speed of light, h c, in eV nm (CODATA 2018).
pub const HC_EV_NM: f64 = 1_239.841_98;
/// Speed of light in vacuum, in cm per ns (exact: 299 792 458 m/s).
pub const SPEED_OF_LIGHT_CM_PER_NS: f64 = 29.979_245_8;
/// Electron rest energy m_e c^2 in MeV (CODATA 2018).
pub const ELECTRON_MASS_MEV: f64 = 0.510_998_95;
/// Muon rest energy in MeV (CODATA 2018).
pub const MUON_MASS_MEV: f64 = 105.658_375_5;
/// Charged pion rest energy in MeV (PDG 2020, the value given with CODATA 2018 in REFERENCE.md).
pub const CHARGED_PION_MASS_MEV: f64 = 139.570_39;
/// Proton rest energy in MeV (CODATA 2018).
pub const PROTON_MASS_MEV: f64 = 938.272_088_16;
/// Alpha-particle rest energy in MeV (CODATA 2018).
pub const ALPHA_MASS_MEV: f64 = 3_727.379_406_6;
/// Classical electron radius r_e in cm (CODATA 2018).
pub const CLASSICAL_ELECTRON_RADIUS_CM: f64 = 2.817_940_326_2e-13;
/// Avogadro constant in 1/mol (exact since 2019).
pub const AVOGADRO_PER_MOL: f64 = 6.022_140_76e23;
/// The Bethe-formula prefactor K = 4 pi N_A r_e^2 m_e c^2, in MeV cm^2 / mol (PDG: 0.307075).
pub const BETHE_K_MEV_CM2_PER_MOL: f64 = 4.0
    * std::f64::consts::PI
    * AVOGADRO_PER_MOL
    * CLASSICAL_ELECTRON_RADIUS_CM
    * CLASSICAL_ELECTRON_RADIUS_CM
    * ELECTRON_MASS_MEV;
/// Highland's multiple-scattering scale, 13.6 MeV (PDG review of particle physics, section on passage of
/// particles through matter).
pub const HIGHLAND_SCALE_MEV: f64 = 13.6;
/// Nanometres per centimetre, for converting Frank-Tamm yields per nm of path to per cm.
pub const NM_PER_CM: f64 = 1.0e7;
/// Nanometres per micrometre: refractive-index formulas take wavelengths in micrometres.
pub const NM_PER_UM: f64 = 1.0e3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bethe_prefactor_matches_pdg() {
        assert!((BETHE_K_MEV_CM2_PER_MOL - 0.307_075).abs() < 1e-6);
    }

    #[test]
    fn hbar_c_and_h_c_agree() {
        let ratio = HC_EV_NM / HBAR_C_EV_NM;
        assert!((ratio - 2.0 * std::f64::consts::PI).abs() < 1e-7);
    }

    #[test]
    fn geant4_frank_tamm_constant() {
        // alpha / (hbar c) in photons per eV per cm: 369.81 (REFERENCE.md).
        let per_ev_cm = FINE_STRUCTURE / HBAR_C_EV_NM * NM_PER_CM;
        assert!((per_ev_cm - 369.81).abs() < 0.01);
    }
}
