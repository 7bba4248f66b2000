//! A few wavelengths per path (hero wavelengths) and the spectral values carried at them.
//!
//! A path carries [`N_WAVELENGTHS`] wavelengths: one sampled, the others rotated evenly over
//! [`LAMBDA_MIN`, `LAMBDA_MAX`] (Wilkie et al. 2014, "Hero wavelength spectral sampling"). When an event's
//! direction depends on the wavelength (dispersion, the Cherenkov cone) the path keeps only the first
//! one: [`SampledWavelengths::terminate_secondary`].

use std::ops::{Add, AddAssign, Div, DivAssign, Index, IndexMut, Mul, MulAssign, Sub};

/// Wavelengths carried per path.
pub const N_WAVELENGTHS: usize = 4;
/// Shortest wavelength rendered, nm.
pub const LAMBDA_MIN: f32 = 360.0;
/// Longest wavelength rendered, nm. [`LAMBDA_MIN`, `LAMBDA_MAX`] is the visible band; the physics
/// crate's `Band::VISIBLE` and `BandGrid::VISIBLE` (5 nm steps) are the same band (checked by a test of
/// the render crate, which sees both).
pub const LAMBDA_MAX: f32 = 830.0;

/// Spectral values at the path's wavelengths (radiance, throughput, reflectance...).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SampledSpectrum(pub [f32; N_WAVELENGTHS]);

impl SampledSpectrum {
    /// The same value at every wavelength.
    #[inline]
    pub const fn splat(v: f32) -> Self {
        SampledSpectrum([v; N_WAVELENGTHS])
    }
    /// All zeros.
    #[inline]
    pub const fn zero() -> Self {
        Self::splat(0.0)
    }
    /// All ones.
    #[inline]
    pub const fn one() -> Self {
        Self::splat(1.0)
    }
    /// True if every value is zero.
    #[inline]
    pub fn is_black(&self) -> bool {
        self.0.iter().all(|&v| v == 0.0)
    }
    /// Largest value.
    #[inline]
    pub fn max_value(&self) -> f32 {
        self.0.iter().copied().fold(f32::NEG_INFINITY, f32::max)
    }
    /// Mean over the wavelengths.
    #[inline]
    pub fn average(&self) -> f32 {
        self.0.iter().sum::<f32>() / N_WAVELENGTHS as f32
    }
    /// True if any value is NaN or infinite.
    #[inline]
    pub fn has_non_finite(&self) -> bool {
        self.0.iter().any(|v| !v.is_finite())
    }
    /// Applies `f` to every value.
    #[inline]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Self {
        SampledSpectrum(self.0.map(f))
    }
    /// Division that yields 0 where the divisor is 0 (for throughput / pdf ratios).
    #[inline]
    pub fn safe_div(self, d: SampledSpectrum) -> Self {
        let mut r = self;
        for i in 0..N_WAVELENGTHS {
            r.0[i] = if d.0[i] != 0.0 {
                self.0[i] / d.0[i]
            } else {
                0.0
            };
        }
        r
    }
    /// exp(-x) per wavelength (transmittance from optical depth).
    #[inline]
    pub fn exp_neg(self) -> Self {
        self.map(|v| (-v).exp())
    }
    /// Undoes [`SampledWavelengths::rotated`]: values carried at wavelengths rotated by `k` slots, put
    /// back in the unrotated order (slot `(i + k) % N` of the result is slot `i` of `self`).
    #[inline]
    pub fn unrotated(self, k: usize) -> Self {
        let mut r = SampledSpectrum::zero();
        for i in 0..N_WAVELENGTHS {
            r.0[(i + k) % N_WAVELENGTHS] = self.0[i];
        }
        r
    }
}

macro_rules! spectrum_binop {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $op:tt) => {
        impl $tr for SampledSpectrum {
            type Output = SampledSpectrum;
            #[inline]
            fn $f(self, o: SampledSpectrum) -> SampledSpectrum {
                let mut r = self;
                for i in 0..N_WAVELENGTHS {
                    r.0[i] = self.0[i] $op o.0[i];
                }
                r
            }
        }
        impl $tr<f32> for SampledSpectrum {
            type Output = SampledSpectrum;
            #[inline]
            fn $f(self, o: f32) -> SampledSpectrum {
                self.map(|v| v $op o)
            }
        }
        impl $tra for SampledSpectrum {
            #[inline]
            fn $fa(&mut self, o: SampledSpectrum) {
                *self = *self $op o;
            }
        }
        impl $tra<f32> for SampledSpectrum {
            #[inline]
            fn $fa(&mut self, o: f32) {
                *self = *self $op o;
            }
        }
    };
}
spectrum_binop!(Add, add, AddAssign, add_assign, +);
spectrum_binop!(Mul, mul, MulAssign, mul_assign, *);
spectrum_binop!(Div, div, DivAssign, div_assign, /);

impl Sub for SampledSpectrum {
    type Output = SampledSpectrum;
    #[inline]
    fn sub(self, o: SampledSpectrum) -> SampledSpectrum {
        let mut r = self;
        for i in 0..N_WAVELENGTHS {
            r.0[i] = self.0[i] - o.0[i];
        }
        r
    }
}

impl Mul<SampledSpectrum> for f32 {
    type Output = SampledSpectrum;
    #[inline]
    fn mul(self, s: SampledSpectrum) -> SampledSpectrum {
        s * self
    }
}

impl Index<usize> for SampledSpectrum {
    type Output = f32;
    #[inline]
    fn index(&self, i: usize) -> &f32 {
        &self.0[i]
    }
}

impl IndexMut<usize> for SampledSpectrum {
    #[inline]
    fn index_mut(&mut self, i: usize) -> &mut f32 {
        &mut self.0[i]
    }
}

/// The wavelengths (nm) a path carries and the density each was sampled with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledWavelengths {
    /// Wavelengths in nm.
    pub lambda: [f32; N_WAVELENGTHS],
    /// Sampling density of each wavelength, per nm (0 once terminated).
    pub pdf: [f32; N_WAVELENGTHS],
}

impl SampledWavelengths {
    /// Hero wavelengths uniform over [lo, hi]: the first at `lo + u (hi - lo)`, the rest rotated evenly.
    pub fn sample_uniform(u: f32, lo: f32, hi: f32) -> Self {
        let span = hi - lo;
        let mut lambda = [0.0; N_WAVELENGTHS];
        lambda[0] = lo + u * span;
        let delta = span / N_WAVELENGTHS as f32;
        for i in 1..N_WAVELENGTHS {
            let mut l = lambda[i - 1] + delta;
            if l > hi {
                l = lo + (l - hi);
            }
            lambda[i] = l;
        }
        SampledWavelengths {
            lambda,
            pdf: [1.0 / span; N_WAVELENGTHS],
        }
    }

    /// Wavelengths importance-sampled by the visual response (pbrt-v4's `SampleVisibleWavelengths`:
    /// density proportional to 1/cosh^2(0.0072 (lambda - 538)) over 360-830 nm), stratified by rotating `u`.
    pub fn sample_visible(u: f32) -> Self {
        let mut lambda = [0.0; N_WAVELENGTHS];
        let mut pdf = [0.0; N_WAVELENGTHS];
        for i in 0..N_WAVELENGTHS {
            let mut up = u + i as f32 / N_WAVELENGTHS as f32;
            if up >= 1.0 {
                up -= 1.0;
            }
            lambda[i] = sample_visible_wavelength(up);
            pdf[i] = visible_wavelength_pdf(lambda[i]);
        }
        SampledWavelengths { lambda, pdf }
    }

    /// Keeps only the first wavelength (a wavelength-dependent direction was chosen).
    pub fn terminate_secondary(&mut self) {
        if self.secondary_terminated() {
            return;
        }
        for i in 1..N_WAVELENGTHS {
            self.pdf[i] = 0.0;
        }
        self.pdf[0] /= N_WAVELENGTHS as f32;
    }

    /// The same wavelengths with slot `k` moved first (slot `i` of the result is slot `(i + k) % N` of
    /// `self`): a path that must keep one wavelength keeps the original slot `k`. Spectra computed with
    /// the rotated wavelengths go back to the original order with [`SampledSpectrum::unrotated`].
    #[inline]
    pub fn rotated(&self, k: usize) -> Self {
        let mut r = *self;
        for i in 0..N_WAVELENGTHS {
            r.lambda[i] = self.lambda[(i + k) % N_WAVELENGTHS];
            r.pdf[i] = self.pdf[(i + k) % N_WAVELENGTHS];
        }
        r
    }

    /// True once [`terminate_secondary`](Self::terminate_secondary) has run.
    pub fn secondary_terminated(&self) -> bool {
        self.pdf[1..].iter().all(|&p| p == 0.0)
    }

    /// The pdfs as a spectrum (divide a path's estimate by this, safely, before colour conversion).
    pub fn pdf_spectrum(&self) -> SampledSpectrum {
        SampledSpectrum(self.pdf)
    }
}

/// Samples one wavelength from pbrt-v4's visible distribution (see [`SampledWavelengths::sample_visible`]).
#[inline]
pub fn sample_visible_wavelength(u: f32) -> f32 {
    (538.0 - 138.888_89 * (0.856_910_6 - 1.827_502 * u).atanh()).clamp(LAMBDA_MIN, LAMBDA_MAX)
}

/// Density of [`sample_visible_wavelength`], per nm.
#[inline]
pub fn visible_wavelength_pdf(lambda: f32) -> f32 {
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return 0.0;
    }
    let c = (0.0072 * (lambda - 538.0)).cosh();
    0.003_939_804 / (c * c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_pdf_integrates_to_one() {
        let n = 47_000;
        let h = (LAMBDA_MAX - LAMBDA_MIN) as f64 / n as f64;
        let integral: f64 = (0..n)
            .map(|i| {
                visible_wavelength_pdf(LAMBDA_MIN + (i as f64 + 0.5) as f32 * h as f32) as f64 * h
            })
            .sum();
        assert!((integral - 1.0).abs() < 2e-3, "{integral}");
    }

    #[test]
    fn visible_sampling_spans_the_range() {
        assert!((sample_visible_wavelength(0.0) - LAMBDA_MIN).abs() < 1.0);
        assert!((sample_visible_wavelength(0.999_999) - LAMBDA_MAX).abs() < 1.0);
        let w = SampledWavelengths::sample_visible(0.3);
        assert!(w
            .lambda
            .iter()
            .all(|l| (LAMBDA_MIN..=LAMBDA_MAX).contains(l)));
    }

    #[test]
    fn rotation_round_trips_and_moves_the_hero() {
        let w = SampledWavelengths::sample_visible(0.1);
        for k in 0..N_WAVELENGTHS {
            let r = w.rotated(k);
            assert_eq!(r.lambda[0], w.lambda[k]);
            let s = SampledSpectrum(r.lambda);
            assert_eq!(s.unrotated(k).0, w.lambda);
        }
    }

    #[test]
    fn terminate_secondary_keeps_the_estimate_unbiased() {
        let mut w = SampledWavelengths::sample_uniform(0.25, LAMBDA_MIN, LAMBDA_MAX);
        let p0 = w.pdf[0];
        w.terminate_secondary();
        assert!(w.secondary_terminated());
        assert!((w.pdf[0] - p0 / 4.0).abs() < 1e-9);
        assert!(w
            .lambda
            .iter()
            .all(|l| (LAMBDA_MIN..=LAMBDA_MAX).contains(l)));
    }
}
