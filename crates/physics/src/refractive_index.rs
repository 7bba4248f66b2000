//! Refractive index n(lambda) of the media a charged particle crosses.
//!
//! All wavelengths are vacuum wavelengths in nanometres; the dispersion formulas themselves are written, as
//! in their sources, with the wavelength `l` in micrometres. Models:
//!
//! - constant n (no dispersion);
//! - Sellmeier, form A: n^2 - 1 = sum B_i l^2 / (l^2 - C_i), C_i in um^2;
//! - Sellmeier, form B: n^2 - 1 = sum B_i l^2 / (l^2 - C_i^2), C_i in um;
//! - Cauchy: n = A_0 + A_1 / l^2 + A_2 / l^4 + ...;
//! - a table of (wavelength, n) pairs, linearly interpolated;
//! - the named media of `shared/physics/REFERENCE.md`: water (Daimon & Masumura 2007), heavy water
//!   (Kedenburg et al. 2012), N-BK7 (Schott), fused silica (Malitson 1965), PMMA (Beadie et al. 2015) and
//!   air (Ciddor 1996).
//!
//! **Outside the valid range** of a model, [`RefractiveIndex::n`] clamps the wavelength to the nearest
//! valid one: n is continued as a constant beyond each end. A measured fit extrapolated past its data can
//! go badly wrong (Sellmeier poles, the negative terms of the PMMA fit), whereas a constant continuation is
//! always physical and keeps the Cherenkov angle defined. Callers that must refuse such wavelengths (the
//! `spectrum` command does) compare against [`RefractiveIndex::valid_range_nm`].

use crate::constants::NM_PER_UM;

/// The names accepted by [`RefractiveIndex::named`] in their canonical spelling.
pub const NAMED_MEDIA: &[&str] = &[
    "water",
    "heavy-water",
    "glass-BK7",
    "fused-silica",
    "pmma",
    "air",
];

/// Which of the two common Sellmeier conventions the C coefficients follow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SellmeierForm {
    /// n^2 - 1 = sum B l^2 / (l^2 - C), C in um^2 (Schott, Daimon & Masumura).
    A,
    /// n^2 - 1 = sum B l^2 / (l^2 - C^2), C in um (Malitson).
    B,
}

/// One Sellmeier term: oscillator strength B and resonance C (um^2 in form A, um in form B).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SellmeierTerm {
    /// Dimensionless strength B_i.
    pub b: f64,
    /// Resonance C_i: um^2 in form A, um in form B.
    pub c: f64,
}

/// A refractive-index model n(lambda) with its range of validity.
#[derive(Clone, Debug, PartialEq)]
pub enum RefractiveIndex {
    /// The same n at every wavelength; valid everywhere.
    Constant(f64),
    /// A Sellmeier fit in form A or B.
    Sellmeier {
        /// Convention of the C coefficients.
        form: SellmeierForm,
        /// The terms of the sum.
        terms: Vec<SellmeierTerm>,
        /// Wavelengths (nm) over which the fit holds.
        valid_nm: (f64, f64),
    },
    /// Cauchy's series n = sum A_k / l^(2k), l in um.
    Cauchy {
        /// A_0, A_1, ... (A_k in um^(2k)).
        coefficients: Vec<f64>,
        /// Wavelengths (nm) over which the fit holds.
        valid_nm: (f64, f64),
    },
    /// Measured (wavelength nm, n) pairs, increasing in wavelength, interpolated linearly.
    Tabulated {
        /// Wavelengths in nm, strictly increasing.
        wavelengths_nm: Vec<f64>,
        /// n at each wavelength.
        n: Vec<f64>,
    },
    /// PMMA (acrylic) at 20 C, Beadie et al., Appl. Opt. 54, F139 (2015); valid 420-1620 nm.
    Pmma,
    /// Standard air (15 C, 101.325 kPa, 450 ppm CO2), Ciddor, Appl. Opt. 35, 1566 (1996); valid 230-1690 nm.
    Air,
}

/// Why a refractive-index model could not be built from the numbers given.
#[derive(Clone, Debug, PartialEq)]
pub enum RefractiveIndexError {
    /// A table needs at least one entry and as many n values as wavelengths.
    BadTableShape,
    /// Table wavelengths must be finite, positive and strictly increasing.
    UnsortedWavelengths,
    /// An n value or coefficient is not finite, or n is not positive.
    BadValue,
    /// The valid range is empty, negative or not finite.
    BadRange,
}

impl std::fmt::Display for RefractiveIndexError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::BadTableShape => {
                "a refractive-index table needs at least one (wavelength, n) pair"
            }
            Self::UnsortedWavelengths => {
                "table wavelengths must be positive and strictly increasing"
            }
            Self::BadValue => "refractive indices and coefficients must be finite and n positive",
            Self::BadRange => "the valid wavelength range must be positive, finite and non-empty",
        })
    }
}

impl std::error::Error for RefractiveIndexError {}

fn check_range(valid_nm: (f64, f64)) -> Result<(), RefractiveIndexError> {
    let (lo, hi) = valid_nm;
    if lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo {
        Ok(())
    } else {
        Err(RefractiveIndexError::BadRange)
    }
}

impl RefractiveIndex {
    /// A named medium of REFERENCE.md: "water", "heavy-water", "glass-BK7" (also "N-BK7", "bk7"),
    /// "fused-silica", "pmma", "air"; case is ignored. `None` for any other name.
    pub fn named(name: &str) -> Option<RefractiveIndex> {
        let key = name.trim().to_ascii_lowercase().replace('_', "-");
        let a = |terms: &[(f64, f64)], valid_nm| RefractiveIndex::Sellmeier {
            form: SellmeierForm::A,
            terms: terms.iter().map(|&(b, c)| SellmeierTerm { b, c }).collect(),
            valid_nm,
        };
        match key.as_str() {
            // Daimon & Masumura, Appl. Opt. 46, 3811 (2007), 20 C.
            "water" | "h2o" => Some(a(
                &[
                    (5.684027565e-1, 5.101829712e-3),
                    (1.726177391e-1, 1.821153936e-2),
                    (2.086189578e-2, 2.620722293e-2),
                    (1.130748688e-1, 1.069792721e1),
                ],
                (182.0, 1129.0),
            )),
            // Kedenburg et al., Opt. Mater. Express 2, 1588 (2012), 20 C.
            "heavy-water" | "d2o" => Some(a(
                &[(-0.30637, -47.26686), (0.74659, 0.00893)],
                (500.0, 1600.0),
            )),
            // Schott optical glass catalogue.
            "glass-bk7" | "n-bk7" | "bk7" => Some(a(
                &[
                    (1.03961212, 0.00600069867),
                    (0.231792344, 0.0200179144),
                    (1.01046945, 103.560653),
                ],
                (300.0, 2500.0),
            )),
            // Malitson, JOSA 55, 1205 (1965).
            "fused-silica" | "silica" => Some(RefractiveIndex::Sellmeier {
                form: SellmeierForm::B,
                terms: [
                    (0.6961663, 0.0684043),
                    (0.4079426, 0.1162414),
                    (0.8974794, 9.896161),
                ]
                .iter()
                .map(|&(b, c)| SellmeierTerm { b, c })
                .collect(),
                valid_nm: (210.0, 3710.0),
            }),
            "pmma" | "acrylic" => Some(RefractiveIndex::Pmma),
            "air" => Some(RefractiveIndex::Air),
            _ => None,
        }
    }

    /// A medium of constant refractive index n (no dispersion).
    pub fn constant(n: f64) -> RefractiveIndex {
        RefractiveIndex::Constant(n)
    }

    /// A Sellmeier model from (B, C) pairs in the given form, valid over `valid_nm`.
    pub fn sellmeier(
        form: SellmeierForm,
        coefficients: &[(f64, f64)],
        valid_nm: (f64, f64),
    ) -> Result<RefractiveIndex, RefractiveIndexError> {
        check_range(valid_nm)?;
        if coefficients
            .iter()
            .any(|&(b, c)| !b.is_finite() || !c.is_finite())
        {
            return Err(RefractiveIndexError::BadValue);
        }
        Ok(RefractiveIndex::Sellmeier {
            form,
            terms: coefficients
                .iter()
                .map(|&(b, c)| SellmeierTerm { b, c })
                .collect(),
            valid_nm,
        })
    }

    /// A Cauchy model n = A_0 + A_1 / l^2 + A_2 / l^4 + ... (l in um), valid over `valid_nm`.
    pub fn cauchy(
        coefficients: &[f64],
        valid_nm: (f64, f64),
    ) -> Result<RefractiveIndex, RefractiveIndexError> {
        check_range(valid_nm)?;
        if coefficients.is_empty() || coefficients.iter().any(|c| !c.is_finite()) {
            return Err(RefractiveIndexError::BadValue);
        }
        Ok(RefractiveIndex::Cauchy {
            coefficients: coefficients.to_vec(),
            valid_nm,
        })
    }

    /// A tabulated model from (wavelength nm, n) pairs, strictly increasing in wavelength.
    pub fn tabulated(pairs: &[(f64, f64)]) -> Result<RefractiveIndex, RefractiveIndexError> {
        if pairs.is_empty() {
            return Err(RefractiveIndexError::BadTableShape);
        }
        if pairs
            .iter()
            .any(|&(w, n)| !w.is_finite() || w <= 0.0 || !n.is_finite() || n <= 0.0)
        {
            return Err(if pairs.iter().any(|&(_, n)| !n.is_finite() || n <= 0.0) {
                RefractiveIndexError::BadValue
            } else {
                RefractiveIndexError::UnsortedWavelengths
            });
        }
        if pairs.windows(2).any(|p| p[1].0 <= p[0].0) {
            return Err(RefractiveIndexError::UnsortedWavelengths);
        }
        Ok(RefractiveIndex::Tabulated {
            wavelengths_nm: pairs.iter().map(|p| p.0).collect(),
            n: pairs.iter().map(|p| p.1).collect(),
        })
    }

    /// n at the vacuum wavelength `wavelength_nm`; outside the valid range the wavelength is clamped to the
    /// nearest valid one (see the module documentation). A NaN wavelength gives NaN.
    pub fn n(&self, wavelength_nm: f64) -> f64 {
        let (lo, hi) = self.valid_range_nm();
        let w_nm = if wavelength_nm < lo {
            lo
        } else if wavelength_nm > hi {
            hi
        } else {
            wavelength_nm
        };
        let l = w_nm / NM_PER_UM;
        let l2 = l * l;
        match self {
            RefractiveIndex::Constant(n) => *n,
            RefractiveIndex::Sellmeier { form, terms, .. } => {
                let sum: f64 = terms
                    .iter()
                    .map(|t| {
                        let c = match form {
                            SellmeierForm::A => t.c,
                            SellmeierForm::B => t.c * t.c,
                        };
                        t.b * l2 / (l2 - c)
                    })
                    .sum();
                (1.0 + sum).max(0.0).sqrt()
            }
            RefractiveIndex::Cauchy { coefficients, .. } => {
                let inv_l2 = 1.0 / l2;
                coefficients
                    .iter()
                    .rev()
                    .fold(0.0, |acc, a| acc * inv_l2 + a)
            }
            RefractiveIndex::Tabulated { wavelengths_nm, n } => {
                interpolate(wavelengths_nm, n, w_nm)
            }
            RefractiveIndex::Pmma => {
                let l4 = l2 * l2;
                let il2 = 1.0 / l2;
                let n2 = 2.1778 + 6.1209e-3 * l2 - 1.5004e-3 * l4
                    + il2 * (2.3678e-2 + il2 * (-4.2137e-3 + il2 * (7.3417e-4 + il2 * -4.5042e-5)));
                n2.max(0.0).sqrt()
            }
            RefractiveIndex::Air => {
                let s = 1.0 / l2;
                1.0 + 0.05792105 / (238.0185 - s) + 0.00167917 / (57.362 - s)
            }
        }
    }

    /// The group index n_g = n - lambda dn/dlambda at the vacuum wavelength `wavelength_nm`: light
    /// pulses travel at c / n_g (time-resolved rendering, docs/transient.md), while the phase index
    /// [`n`](Self::n) sets the Cherenkov angle. The derivative is analytic for the Sellmeier and
    /// Cauchy fits and the table's slope for a table (one-sided at a node); PMMA and air use a central
    /// difference. Outside the valid range, where `n` is clamped, n_g = n.
    pub fn group_index(&self, wavelength_nm: f64) -> f64 {
        let n = self.n(wavelength_nm);
        let (lo, hi) = self.valid_range_nm();
        if !(wavelength_nm >= lo && wavelength_nm <= hi) {
            return n;
        }
        let l = wavelength_nm / NM_PER_UM;
        let l2 = l * l;
        // lambda dn/dlambda (dimensionless, the same in um and nm).
        let l_dn = match self {
            RefractiveIndex::Constant(_) => 0.0,
            RefractiveIndex::Sellmeier { form, terms, .. } => {
                // d(n^2)/dl = sum -2 B l C / (l^2 - C)^2, so l dn/dl = l^2 sum(-B C / (l^2 - C)^2) / n.
                let s: f64 = terms
                    .iter()
                    .map(|t| {
                        let c = match form {
                            SellmeierForm::A => t.c,
                            SellmeierForm::B => t.c * t.c,
                        };
                        -t.b * c / ((l2 - c) * (l2 - c))
                    })
                    .sum();
                if n > 0.0 {
                    l2 * s / n
                } else {
                    0.0
                }
            }
            RefractiveIndex::Cauchy { coefficients, .. } => coefficients
                .iter()
                .enumerate()
                .map(|(k, a)| -2.0 * k as f64 * a * l2.powi(-(k as i32)))
                .sum(),
            RefractiveIndex::Tabulated { wavelengths_nm, n } => {
                if wavelengths_nm.len() < 2 {
                    0.0
                } else {
                    let i = wavelengths_nm
                        .partition_point(|&v| v <= wavelength_nm)
                        .clamp(1, wavelengths_nm.len() - 1);
                    let slope = (n[i] - n[i - 1]) / (wavelengths_nm[i] - wavelengths_nm[i - 1]);
                    wavelength_nm * slope
                }
            }
            RefractiveIndex::Pmma | RefractiveIndex::Air => {
                let h = 1e-3;
                let (a, b) = ((wavelength_nm - h).max(lo), (wavelength_nm + h).min(hi));
                wavelength_nm * (self.n(b) - self.n(a)) / (b - a)
            }
        };
        n - l_dn
    }

    /// Whether n depends on wavelength (false for a constant or a single-entry or flat table).
    pub fn is_dispersive(&self) -> bool {
        match self {
            RefractiveIndex::Constant(_) => false,
            RefractiveIndex::Tabulated { n, .. } => n.windows(2).any(|p| p[0] != p[1]),
            RefractiveIndex::Cauchy { coefficients, .. } => {
                coefficients.iter().skip(1).any(|&c| c != 0.0)
            }
            RefractiveIndex::Sellmeier { terms, .. } => terms.iter().any(|t| t.b != 0.0),
            RefractiveIndex::Pmma | RefractiveIndex::Air => true,
        }
    }

    /// The vacuum wavelengths (nm) over which the model holds: (0, infinity) for a constant, the table's
    /// span for a table.
    pub fn valid_range_nm(&self) -> (f64, f64) {
        match self {
            RefractiveIndex::Constant(_) => (0.0, f64::INFINITY),
            RefractiveIndex::Sellmeier { valid_nm, .. }
            | RefractiveIndex::Cauchy { valid_nm, .. } => *valid_nm,
            RefractiveIndex::Tabulated { wavelengths_nm, .. } => {
                (wavelengths_nm[0], wavelengths_nm[wavelengths_nm.len() - 1])
            }
            RefractiveIndex::Pmma => (420.0, 1620.0),
            RefractiveIndex::Air => (230.0, 1690.0),
        }
    }

    /// The largest n over the wavelength band [from_nm, to_nm] (checked on a fine grid plus the ends),
    /// which fixes the lowest beta that emits anywhere in the band.
    pub fn max_n_in(&self, from_nm: f64, to_nm: f64) -> f64 {
        if !self.is_dispersive() {
            return self.n(from_nm);
        }
        const STEPS: usize = 256;
        (0..=STEPS)
            .map(|i| self.n(from_nm + (to_nm - from_nm) * i as f64 / STEPS as f64))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Linear interpolation in a strictly increasing table; `x` is already inside [xs[0], xs[last]].
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if xs.len() == 1 {
        return ys[0];
    }
    let i = xs.partition_point(|&v| v <= x).clamp(1, xs.len() - 1);
    let (x0, x1, y0, y1) = (xs[i - 1], xs[i], ys[i - 1], ys[i]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn spot_values_from_reference() {
        let cases = [
            ("water", [1.343557, 1.334683, 1.330518]),
            ("glass-BK7", [1.530849, 1.518522, 1.513064]),
            ("fused-silica", [1.470116, 1.459911, 1.455292]),
        ];
        for (name, expect) in cases {
            let m = RefractiveIndex::named(name).unwrap();
            for (w, e) in [400.0, 550.0, 700.0].into_iter().zip(expect) {
                let n = m.n(w);
                assert!(close(n, e, 1e-6), "{name} at {w} nm: {n} vs {e}");
            }
        }
    }

    #[test]
    fn catalogue_d_line_values() {
        // nd (587.56 nm) of N-BK7 and fused silica; D2O at 589 nm (REFERENCE.md).
        assert!(close(
            RefractiveIndex::named("N-BK7").unwrap().n(587.56),
            1.5168,
            1e-4
        ));
        assert!(close(
            RefractiveIndex::named("fused-silica").unwrap().n(587.56),
            1.4585,
            1e-4
        ));
        assert!(close(
            RefractiveIndex::named("heavy-water").unwrap().n(589.0),
            1.3282,
            1e-4
        ));
        // PMMA about 1.4925 at 589 nm, air about 1.000277 at 589 nm.
        assert!(close(
            RefractiveIndex::named("pmma").unwrap().n(589.0),
            1.4925,
            1e-3
        ));
        assert!(close(
            RefractiveIndex::named("air").unwrap().n(589.0),
            1.000_277,
            2e-6
        ));
    }

    #[test]
    fn every_named_medium_resolves_and_aliases_agree() {
        for name in NAMED_MEDIA {
            let m = RefractiveIndex::named(name).unwrap();
            assert!(m.is_dispersive());
            let (lo, hi) = m.valid_range_nm();
            assert!(lo > 0.0 && hi > lo);
        }
        let bk7 = RefractiveIndex::named("glass-BK7");
        assert_eq!(bk7, RefractiveIndex::named("bk7"));
        assert_eq!(bk7, RefractiveIndex::named("N-BK7"));
        assert!(RefractiveIndex::named("unobtainium").is_none());
    }

    #[test]
    fn clamps_outside_valid_range() {
        let water = RefractiveIndex::named("water").unwrap();
        assert_eq!(water.n(100.0), water.n(182.0));
        assert_eq!(water.n(5000.0), water.n(1129.0));
        let pmma = RefractiveIndex::Pmma;
        assert_eq!(pmma.n(300.0), pmma.n(420.0));
    }

    #[test]
    fn constant_cauchy_and_table() {
        let c = RefractiveIndex::constant(1.33);
        assert_eq!(c.n(123.0), 1.33);
        assert!(!c.is_dispersive());
        let cauchy = RefractiveIndex::cauchy(&[1.5, 0.004], (300.0, 800.0)).unwrap();
        assert!(close(cauchy.n(500.0), 1.5 + 0.004 / 0.25, 1e-12));
        let t = RefractiveIndex::tabulated(&[(400.0, 1.34), (500.0, 1.33), (700.0, 1.32)]).unwrap();
        assert!(close(t.n(450.0), 1.335, 1e-12));
        assert!(close(t.n(600.0), 1.325, 1e-12));
        assert_eq!(t.n(300.0), 1.34);
        assert_eq!(t.n(900.0), 1.32);
        assert_eq!(t.valid_range_nm(), (400.0, 700.0));
        assert!(RefractiveIndex::tabulated(&[(500.0, 1.3), (400.0, 1.3)]).is_err());
        assert!(RefractiveIndex::tabulated(&[]).is_err());
        assert!(RefractiveIndex::tabulated(&[(500.0, f64::NAN)]).is_err());
    }

    #[test]
    fn sellmeier_forms_agree_when_c_is_squared() {
        let b = RefractiveIndex::named("fused-silica").unwrap();
        let terms = [
            (0.6961663, 0.0684043f64),
            (0.4079426, 0.1162414),
            (0.8974794, 9.896161),
        ];
        let squared: Vec<(f64, f64)> = terms.iter().map(|&(b, c)| (b, c * c)).collect();
        let a = RefractiveIndex::sellmeier(SellmeierForm::A, &squared, (210.0, 3710.0)).unwrap();
        for w in [250.0, 400.0, 633.0, 1550.0] {
            assert!(close(a.n(w), b.n(w), 1e-12));
        }
    }

    #[test]
    fn group_index_matches_a_finite_difference_and_known_values() {
        let fd = |m: &RefractiveIndex, w: f64| {
            let h = 0.01;
            m.n(w) - w * (m.n(w + h) - m.n(w - h)) / (2.0 * h)
        };
        for name in NAMED_MEDIA {
            let m = RefractiveIndex::named(name).unwrap();
            let (lo, hi) = m.valid_range_nm();
            for w in [430.0, 510.0, 589.0, 700.0, 800.0] {
                if w - 0.01 < lo || w + 0.01 > hi {
                    continue;
                }
                let (g, f) = (m.group_index(w), fd(&m, w));
                assert!(close(g, f, 1e-7), "{name} at {w} nm: {g} vs {f}");
                assert!(g > m.n(w), "{name}: normal dispersion has n_g > n");
            }
        }
        let cauchy = RefractiveIndex::cauchy(&[1.5, 0.004, 1e-4], (300.0, 900.0)).unwrap();
        assert!(close(cauchy.group_index(550.0), fd(&cauchy, 550.0), 1e-7));
        let table = RefractiveIndex::tabulated(&[(400.0, 1.40), (600.0, 1.38)]).unwrap();
        assert!(close(table.group_index(500.0), 1.39 + 500.0 * 1e-4, 1e-12));
        assert_eq!(RefractiveIndex::constant(1.5).group_index(500.0), 1.5);
        // Published group indices (refractiveindex.info, from the same fits): N-BK7 1.5414 at the
        // d line (587.6 nm); water 1.351 at 589 nm. Cross-check from the catalogue's Abbe number
        // alone (V_d = 64.17): the F-C secant slope scaled by lambda^-3 to 587.6 nm gives 1.541.
        let bk7 = RefractiveIndex::named("N-BK7").unwrap();
        assert!(
            close(bk7.group_index(587.56), 1.5414, 5e-4),
            "{}",
            bk7.group_index(587.56)
        );
        let water = RefractiveIndex::named("water").unwrap();
        assert!(
            close(water.group_index(589.0), 1.351, 1.5e-3),
            "{}",
            water.group_index(589.0)
        );
        // Outside the valid range n is clamped, so n_g = n there.
        assert_eq!(water.group_index(1500.0), water.n(1500.0));
    }
}
