//! Optical properties of liquid water as a participating medium: the absorption coefficient of
//! pure water and its molecular scattering (coefficient and phase function), plus the scattering of
//! suspended particles for turbid water. Coefficients are per metre, wavelengths in vacuum nm.
//!
//! Sources:
//! - Absorption, 380-727.5 nm: R. M. Pope and E. S. Fry, "Absorption spectrum (380-700 nm) of pure
//!   water. II. Integrating cavity measurements", Appl. Opt. 36, 8710-8723 (1997), their table at
//!   2.5 nm steps (the table runs to 727.5 nm beyond the title's 700 nm).
//! - Absorption, 730-800 nm: R. C. Smith and K. S. Baker, "Optical properties of the clearest
//!   natural waters (200-800 nm)", Appl. Opt. 20, 177-184 (1981), Table 1 at 10 nm steps.
//! - Absorption outside 380-800 nm is **extrapolated**, not measured data: held at Pope & Fry's
//!   380 nm value below 380 nm, and at Smith & Baker's 800 nm value (2.07 per m) from 800 to 830 nm
//!   (measurements such as Kou, Labrie & Chylek 1993 put it near 3 per m at 830 nm; no value from
//!   them is used here). Light there is invisible (CIE y-bar below 1e-4 beyond 800 nm) and a metre of
//!   water removes 87 % of it anyway.
//! - Molecular scattering: A. Morel, "Optical properties of pure water and pure sea water", in
//!   Optical Aspects of Oceanography (Jerlov & Steemann Nielsen, eds., Academic Press 1974), as
//!   summarised by C. D. Mobley, Light and Water (Academic Press 1994), section 3.7: volume
//!   scattering at 90 degrees beta(90, lambda) = 4.72e-4 (400 / lambda)^4.32 per m per sr, total
//!   b(lambda) = 16.06 beta(90, lambda) (so b(500 nm) = 0.00289 per m), and the phase function
//!   proportional to 1 + 0.835 cos^2(theta).
//! - Particles (turbidity): a scattering coefficient given at 550 nm falling as 1 / lambda (the
//!   usual spectral shape of particle scattering, e.g. Mobley 1994, section 3.8) with a
//!   Henyey-Greenstein phase function of mean cosine 0.924 by default (the mean cosine of Petzold's
//!   average particle phase function, Mobley 1994, section 3.8).

/// First wavelength of [`POPE_FRY_1997`], nm.
pub const POPE_FRY_START_NM: f64 = 380.0;
/// Step of [`POPE_FRY_1997`], nm.
pub const POPE_FRY_STEP_NM: f64 = 2.5;

/// Pure-water absorption (per m) at 380, 382.5, ..., 727.5 nm (Pope & Fry 1997).
pub const POPE_FRY_1997: [f64; 140] = [
    0.01137, 0.01044, 0.00941, 0.00917, 0.00851, 0.00829, 0.00813, 0.00775, 0.00663, 0.00579,
    0.0053, 0.00503, 0.00473, 0.00452, 0.00444, 0.00442, 0.00454, 0.00474, 0.00478, 0.00482,
    0.00495, 0.00504, 0.0053, 0.0058, 0.00635, 0.00696, 0.00751, 0.0083, 0.00922, 0.00969, 0.00962,
    0.00957, 0.00979, 0.01005, 0.01011, 0.0102, 0.0106, 0.0109, 0.0114, 0.0121, 0.0127, 0.0131,
    0.0136, 0.0144, 0.015, 0.0162, 0.0173, 0.0191, 0.0204, 0.0228, 0.0256, 0.028, 0.0325, 0.0372,
    0.0396, 0.0399, 0.0409, 0.0416, 0.0417, 0.0428, 0.0434, 0.0447, 0.0452, 0.0466, 0.0474, 0.0489,
    0.0511, 0.0537, 0.0565, 0.0593, 0.0596, 0.0606, 0.0619, 0.064, 0.0642, 0.0672, 0.0695, 0.0733,
    0.0772, 0.0836, 0.0896, 0.0989, 0.11, 0.122, 0.1351, 0.1516, 0.1672, 0.1925, 0.2224, 0.247,
    0.2577, 0.2629, 0.2644, 0.2665, 0.2678, 0.2707, 0.2755, 0.281, 0.2834, 0.2904, 0.2916, 0.2995,
    0.3012, 0.3077, 0.3108, 0.322, 0.325, 0.335, 0.34, 0.358, 0.371, 0.393, 0.41, 0.424, 0.429,
    0.436, 0.439, 0.448, 0.448, 0.461, 0.465, 0.478, 0.486, 0.502, 0.516, 0.538, 0.559, 0.592,
    0.624, 0.663, 0.704, 0.756, 0.827, 0.914, 1.007, 1.119, 1.231, 1.356, 1.489, 1.678,
];

/// Pure-water absorption (per m) at 730, 740, ..., 800 nm (Smith & Baker 1981, Table 1).
pub const SMITH_BAKER_1981_NIR: [f64; 8] = [1.799, 2.38, 2.47, 2.55, 2.51, 2.36, 2.16, 2.07];

/// Coefficient of cos^2 in pure water's phase function (Morel 1974).
pub const MOLECULAR_PHASE_B: f64 = 0.835;

/// Mean cosine of the particle phase function used for turbid water by default (Petzold's average
/// particle phase function).
pub const PARTICLE_MEAN_COSINE: f64 = 0.924;

/// Absorption coefficient of pure water at `lambda_nm`, per metre: Pope & Fry 1997 over
/// 380-727.5 nm, Smith & Baker 1981 over 730-800 nm (linear between table points), extrapolated as
/// constant beyond (see the module comment).
pub fn absorption_per_m(lambda_nm: f64) -> f64 {
    let pf_end = POPE_FRY_START_NM + POPE_FRY_STEP_NM * (POPE_FRY_1997.len() - 1) as f64;
    if lambda_nm.is_nan() || lambda_nm <= POPE_FRY_START_NM {
        return POPE_FRY_1997[0];
    }
    if lambda_nm <= pf_end {
        let x = (lambda_nm - POPE_FRY_START_NM) / POPE_FRY_STEP_NM;
        let i = (x.floor() as usize).min(POPE_FRY_1997.len() - 2);
        let t = x - i as f64;
        return POPE_FRY_1997[i] + t * (POPE_FRY_1997[i + 1] - POPE_FRY_1997[i]);
    }
    if lambda_nm < 730.0 {
        let t = (lambda_nm - pf_end) / (730.0 - pf_end);
        let a = POPE_FRY_1997[POPE_FRY_1997.len() - 1];
        return a + t * (SMITH_BAKER_1981_NIR[0] - a);
    }
    let last = SMITH_BAKER_1981_NIR.len() - 1;
    let x = (lambda_nm - 730.0) / 10.0;
    if x >= last as f64 {
        return SMITH_BAKER_1981_NIR[last];
    }
    let i = x.floor() as usize;
    let t = x - i as f64;
    SMITH_BAKER_1981_NIR[i] + t * (SMITH_BAKER_1981_NIR[i + 1] - SMITH_BAKER_1981_NIR[i])
}

/// Scattering coefficient of pure water at `lambda_nm`, per metre (Morel 1974):
/// `16.06 * 4.72e-4 * (400 / lambda)^4.32`.
pub fn molecular_scattering_per_m(lambda_nm: f64) -> f64 {
    16.06 * 4.72e-4 * (400.0 / lambda_nm).powf(4.32)
}

/// Pure water's phase function at scattering cosine `cos_theta`, per steradian:
/// `(1 + 0.835 cos^2) / (4 pi (1 + 0.835 / 3))`, normalised over the sphere.
pub fn molecular_phase(cos_theta: f64) -> f64 {
    let b = MOLECULAR_PHASE_B;
    (1.0 + b * cos_theta * cos_theta) / (4.0 * std::f64::consts::PI * (1.0 + b / 3.0))
}

/// Scattering coefficient of suspended particles at `lambda_nm`, per metre, for a coefficient of
/// `b550` per metre at 550 nm: `b550 * 550 / lambda`.
pub fn particle_scattering_per_m(lambda_nm: f64, b550: f64) -> f64 {
    b550 * 550.0 / lambda_nm
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_points_are_returned_exactly() {
        assert_eq!(absorption_per_m(380.0), 0.01137);
        assert_eq!(absorption_per_m(417.5), 0.00442);
        assert_eq!(absorption_per_m(700.0), 0.624);
        assert_eq!(absorption_per_m(727.5), 1.678);
        assert_eq!(absorption_per_m(750.0), 2.47);
        assert_eq!(absorption_per_m(800.0), 2.07);
        // Between points: linear.
        assert!((absorption_per_m(701.25) - 0.5 * (0.624 + 0.663)).abs() < 1e-12);
    }

    #[test]
    fn extrapolation_is_flat_beyond_the_data() {
        assert_eq!(absorption_per_m(360.0), 0.01137);
        assert_eq!(absorption_per_m(830.0), 2.07);
        assert!(absorption_per_m(728.75) > 1.678 && absorption_per_m(728.75) < 1.799);
    }

    #[test]
    fn absorption_is_least_in_the_blue() {
        let (mut best, mut at) = (f64::INFINITY, 0.0);
        for i in 0..=(450 * 4) {
            let l = 380.0 + i as f64 * 0.25;
            if absorption_per_m(l) < best {
                best = absorption_per_m(l);
                at = l;
            }
        }
        assert!((at - 417.5).abs() < 0.01, "{at}");
    }

    #[test]
    fn morel_scattering_at_500_nm_and_its_slope() {
        assert!((molecular_scattering_per_m(500.0) - 0.002891).abs() < 1e-6);
        let r = molecular_scattering_per_m(400.0) / molecular_scattering_per_m(800.0);
        assert!((r - 2f64.powf(4.32)).abs() < 1e-9);
    }

    #[test]
    fn molecular_phase_function_is_normalised() {
        // Integral over the sphere: 2 pi times the integral over mu in [-1, 1] (Simpson).
        let n = 1000;
        let h = 2.0 / n as f64;
        let mut s = 0.0;
        for i in 0..=n {
            let mu = -1.0 + i as f64 * h;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += w * molecular_phase(mu);
        }
        let total = 2.0 * std::f64::consts::PI * s * h / 3.0;
        assert!((total - 1.0).abs() < 1e-12, "{total}");
        // Morel's ratio of total to 90-degree scattering: 16.06.
        let ratio = 1.0 / molecular_phase(0.0);
        assert!((ratio - 16.06).abs() < 0.01, "{ratio}");
    }
}
