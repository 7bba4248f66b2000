//! Optical glasses pbrt-v4 names (`glass-BK7`, `glass-BAF10`, `glass-FK51A`, `glass-LASF9`, `glass-F5`,
//! `glass-F10`, `glass-F11`), as three-term Sellmeier fits n^2 = 1 + sum B l^2 / (l^2 - C), l in um.
//!
//! Coefficients: SCHOTT optical glass data sheets (N-BK7, N-BAF10, N-FK51A, N-LASF9, N-SF5, N-SF10,
//! N-SF11), the glasses behind pbrt-v4's tables of the same names.

#![allow(clippy::excessive_precision)]

/// Sellmeier coefficients (B1..B3, C1..C3 in um^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sellmeier {
    /// Strengths.
    pub b: [f32; 3],
    /// Resonances, um^2.
    pub c: [f32; 3],
}

impl Sellmeier {
    /// Index of refraction at `lambda_nm`.
    #[inline]
    pub fn n(&self, lambda_nm: f32) -> f32 {
        let l2 = (lambda_nm * 1e-3) * (lambda_nm * 1e-3);
        let mut n2 = 1.0;
        for i in 0..3 {
            n2 += self.b[i] * l2 / (l2 - self.c[i]);
        }
        n2.max(1.0).sqrt()
    }
}

/// The glass called `name` (pbrt-v4 spelling, case-insensitive), if known.
pub fn named_glass(name: &str) -> Option<Sellmeier> {
    let s = |b: [f32; 3], c: [f32; 3]| Some(Sellmeier { b, c });
    match name.to_ascii_lowercase().as_str() {
        "glass-bk7" => s(
            [1.039_612_1, 0.231_792_34, 1.010_469_5],
            [0.006_000_698_7, 0.020_017_914, 103.560_65],
        ),
        "glass-baf10" => s(
            [1.585_149_5, 0.143_559_39, 1.085_212_7],
            [0.009_266_812_8, 0.042_448_98, 105.613_57],
        ),
        "glass-fk51a" => s(
            [0.971_247_8, 0.216_901_42, 0.904_651_7],
            [0.004_723_02, 0.015_357_561, 168.681_33],
        ),
        "glass-lasf9" => s(
            [2.000_295_5, 0.298_926_89, 1.806_918_4],
            [0.012_142_602, 0.053_873_624, 156.530_83],
        ),
        "glass-f5" | "glass-sf5" => s(
            [1.524_818_9, 0.187_085_53, 1.427_290_2],
            [0.011_254_756, 0.058_899_54, 129.141_68],
        ),
        "glass-f10" | "glass-sf10" => s(
            [1.621_539, 0.256_287_84, 1.644_475_5],
            [0.012_224_146, 0.059_573_678, 147.468_79],
        ),
        "glass-f11" | "glass-sf11" => s(
            [1.737_597, 0.313_747_35, 1.898_781],
            [0.013_188_707, 0.062_306_814, 155.236_29],
        ),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d_line_indices_match_the_catalogue() {
        // n_d at 587.56 nm from the SCHOTT catalogue.
        for (name, nd) in [
            ("glass-BK7", 1.5168),
            ("glass-BAF10", 1.67003),
            ("glass-FK51A", 1.48656),
            ("glass-LASF9", 1.85025),
            ("glass-F5", 1.67271),
            ("glass-F10", 1.72828),
            ("glass-F11", 1.78472),
        ] {
            let n = named_glass(name).unwrap().n(587.56);
            assert!((n - nd).abs() < 2e-4, "{name}: {n}");
        }
        assert!(named_glass("glass-unobtainium").is_none());
    }
}
