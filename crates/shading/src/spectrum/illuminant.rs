//! Standard illuminants: D65 (tabulated) and A (Planck's law at 2856 K as CIE 15 defines it), both also
//! normalised to unit luminance (Y = 1), as pbrt-v4's named `stdillum-*` spectra are.

use super::cie::{cie_y, CIE_LAMBDA_MAX, CIE_LAMBDA_MIN, CIE_Y_INTEGRAL};
use super::d65_data::{D65, D65_LAMBDA_MIN, D65_STEP};
use std::sync::OnceLock;

/// Relative spectral power of D65 (100 at 560 nm), linearly interpolated; zero outside 300-830 nm.
pub fn d65_raw(lambda_nm: f32) -> f32 {
    let x = (lambda_nm - D65_LAMBDA_MIN) / D65_STEP;
    if !(0.0..=(D65.len() - 1) as f32).contains(&x) {
        return 0.0;
    }
    let i = (x as usize).min(D65.len() - 2);
    let t = x - i as f32;
    D65[i] + t * (D65[i + 1] - D65[i])
}

/// Relative spectral power of CIE illuminant A (100 at 560 nm), CIE 15:2004 equation 3.1.
pub fn illuminant_a_raw(lambda_nm: f32) -> f32 {
    let l = lambda_nm as f64;
    let c2: f64 = 1.435e7;
    let t: f64 = 2848.0;
    (100.0 * (560.0 / l).powi(5) * ((c2 / (t * 560.0)).exp() - 1.0) / ((c2 / (t * l)).exp() - 1.0))
        as f32
}

/// Y (normalised by the integral of y-bar) of a spectrum given as a function, summed at 1 nm.
pub fn luminance_of(f: impl Fn(f32) -> f32) -> f32 {
    let mut y = 0.0f64;
    let mut l = CIE_LAMBDA_MIN;
    while l <= CIE_LAMBDA_MAX {
        y += (cie_y(l) * f(l)) as f64;
        l += 1.0;
    }
    (y / CIE_Y_INTEGRAL as f64) as f32
}

/// 1 / Y of the raw D65 table: [`d65`] is `d65_raw` times this.
pub fn d65_scale() -> f32 {
    static S: OnceLock<f32> = OnceLock::new();
    *S.get_or_init(|| 1.0 / luminance_of(d65_raw))
}

fn a_scale() -> f32 {
    static S: OnceLock<f32> = OnceLock::new();
    *S.get_or_init(|| 1.0 / luminance_of(illuminant_a_raw))
}

/// D65 scaled to Y = 1.
#[inline]
pub fn d65(lambda_nm: f32) -> f32 {
    d65_raw(lambda_nm) * d65_scale()
}

/// Illuminant A scaled to Y = 1.
#[inline]
pub fn illuminant_a(lambda_nm: f32) -> f32 {
    illuminant_a_raw(lambda_nm) * a_scale()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_matches_spot_values_and_normalises() {
        assert!((d65_raw(560.0) - 100.0).abs() < 1e-3);
        assert!((d65_raw(300.0) - 0.0341).abs() < 1e-4);
        assert!((d65_raw(460.0) - 117.812).abs() < 1e-2);
        assert!((luminance_of(d65) - 1.0).abs() < 1e-5);
        assert!((illuminant_a_raw(560.0) - 100.0).abs() < 1e-3);
        assert!((luminance_of(illuminant_a) - 1.0).abs() < 1e-5);
    }
}
