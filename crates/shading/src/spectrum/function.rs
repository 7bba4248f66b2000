//! [`Spectrum`]: a function of wavelength built from a scene's spectrum description, knowing how it is
//! used (pbrt-v4's `RGBAlbedoSpectrum`, `RGBUnboundedSpectrum`, `RGBIlluminantSpectrum`, blackbody,
//! piecewise-linear and named spectra, plus our refractive indices).

use super::cie::{CIE_LAMBDA_MAX, CIE_LAMBDA_MIN};
use super::glass::{named_glass, Sellmeier};
use super::illuminant::{d65, d65_raw, d65_scale, illuminant_a, luminance_of};
use super::metals_data::*;
use super::rgb2spec::{fit_rgb_cached, SigmoidPolynomial};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_physics::RefractiveIndex;
use cherenkov_scene::SpectrumDesc;
use std::sync::Arc;

/// How a spectrum is used, which decides how RGB values become spectra.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumUsage {
    /// A reflectance or transmittance: RGB clamped to [0, 1], upsampled directly.
    Albedo,
    /// An unbounded quantity (eta, k, scattering coefficients): RGB scaled into range, upsampled, scaled back.
    Unbounded,
    /// Emission: as unbounded, times the colour space's illuminant (D65, unit luminance).
    Illuminant,
}

/// A spectral function of wavelength (nm).
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// The same value everywhere.
    Constant(f32),
    /// An RGB reflectance (sigmoid polynomial, values in [0, 1]).
    RgbAlbedo(SigmoidPolynomial),
    /// An unbounded RGB quantity: `scale * s(lambda)`.
    RgbUnbounded {
        /// Upsampled RGB / scale.
        poly: SigmoidPolynomial,
        /// Twice the largest component.
        scale: f32,
    },
    /// An RGB illuminant: `scale * s(lambda) * D65(lambda)` (D65 at unit luminance).
    RgbIlluminant {
        /// Upsampled RGB / scale.
        poly: SigmoidPolynomial,
        /// Twice the largest component.
        scale: f32,
    },
    /// Planck's law at `kelvin`, normalised to a peak of 1.
    Blackbody {
        /// Temperature, K.
        kelvin: f32,
        /// 1 / (peak spectral radiance).
        norm: f32,
    },
    /// Linear interpolation between (wavelength, value) samples; zero outside them.
    PiecewiseLinear {
        /// Wavelengths, nm, strictly increasing.
        lambda: Arc<[f32]>,
        /// Values.
        values: Arc<[f32]>,
    },
    /// CIE D65 at unit luminance (`stdillum-D65`).
    D65,
    /// CIE illuminant A at unit luminance (`stdillum-A`).
    IlluminantA,
    /// An optical glass's index of refraction (Sellmeier).
    Glass(Sellmeier),
    /// A medium's index of refraction from the physics crate (water, heavy water, fused silica, ...).
    Index(Arc<RefractiveIndex>),
}

/// Planck's spectral radiance (W sr^-1 m^-3) at `lambda_nm` and `kelvin` (CODATA 2018 constants).
pub fn planck(lambda_nm: f64, kelvin: f64) -> f64 {
    if kelvin <= 0.0 || lambda_nm <= 0.0 {
        return 0.0;
    }
    const C: f64 = 299_792_458.0;
    const H: f64 = 6.626_070_15e-34;
    const KB: f64 = 1.380_649e-23;
    let l = lambda_nm * 1e-9;
    2.0 * H * C * C / (l.powi(5) * ((H * C / (l * KB * kelvin)).exp() - 1.0))
}

impl Spectrum {
    /// Builds the spectrum a description denotes, for the given use.
    pub fn from_desc(desc: &SpectrumDesc, usage: SpectrumUsage) -> Result<Spectrum, String> {
        match desc {
            SpectrumDesc::Constant(v) => {
                if !v.is_finite() {
                    return Err(format!("spectrum value {v} is not finite"));
                }
                match usage {
                    // A grey light in pbrt is a grey RGB illuminant: D65 white, not equal energy.
                    SpectrumUsage::Illuminant => Ok(Spectrum::rgb([*v; 3], usage)),
                    _ => Ok(Spectrum::Constant(*v)),
                }
            }
            SpectrumDesc::Rgb(rgb) => {
                if rgb.iter().any(|v| !v.is_finite()) {
                    return Err(format!("rgb {rgb:?} is not finite"));
                }
                Ok(Spectrum::rgb(*rgb, usage))
            }
            SpectrumDesc::Blackbody { kelvin } => {
                if !(kelvin.is_finite() && *kelvin > 0.0) {
                    return Err(format!("blackbody temperature {kelvin} K must be positive"));
                }
                Ok(Spectrum::blackbody(*kelvin))
            }
            SpectrumDesc::Sampled(pairs) => Spectrum::piecewise_linear(pairs),
            SpectrumDesc::Named(name) => {
                Spectrum::named(name).ok_or_else(|| format!("unknown named spectrum \"{name}\""))
            }
        }
    }

    /// An RGB value as a spectrum for the given use (pbrt-v4's RGB spectrum classes).
    pub fn rgb(rgb: [f32; 3], usage: SpectrumUsage) -> Spectrum {
        match usage {
            SpectrumUsage::Albedo => {
                let c = rgb.map(|v| v.clamp(0.0, 1.0));
                if c[0] == c[1] && c[1] == c[2] {
                    return Spectrum::Constant(c[0]);
                }
                Spectrum::RgbAlbedo(fit_rgb_cached(c))
            }
            SpectrumUsage::Unbounded | SpectrumUsage::Illuminant => {
                let m = rgb[0].max(rgb[1]).max(rgb[2]);
                let scale = 2.0 * m;
                let poly = if scale > 0.0 {
                    fit_rgb_cached(rgb.map(|v| (v / scale).max(0.0)))
                } else {
                    SigmoidPolynomial::BLACK
                };
                if usage == SpectrumUsage::Unbounded {
                    if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
                        return Spectrum::Constant(rgb[0].max(0.0));
                    }
                    Spectrum::RgbUnbounded { poly, scale }
                } else {
                    Spectrum::RgbIlluminant { poly, scale }
                }
            }
        }
    }

    /// A blackbody normalised to a peak of 1 (Wien's displacement law gives the peak).
    pub fn blackbody(kelvin: f32) -> Spectrum {
        let peak_nm = 2.897_771_955e6 / kelvin as f64;
        let norm = 1.0 / planck(peak_nm, kelvin as f64);
        Spectrum::Blackbody {
            kelvin,
            norm: norm as f32,
        }
    }

    /// A piecewise-linear spectrum from (wavelength nm, value) pairs.
    pub fn piecewise_linear(pairs: &[(f32, f32)]) -> Result<Spectrum, String> {
        if pairs.is_empty() {
            return Err("a sampled spectrum needs at least one (wavelength, value) pair".into());
        }
        if pairs.iter().any(|(l, v)| !l.is_finite() || !v.is_finite()) {
            return Err("a sampled spectrum has a non-finite wavelength or value".into());
        }
        if pairs.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err("sampled spectrum wavelengths must increase strictly".into());
        }
        if pairs.len() == 1 {
            return Ok(Spectrum::Constant(pairs[0].1));
        }
        Ok(Spectrum::PiecewiseLinear {
            lambda: pairs.iter().map(|p| p.0).collect(),
            values: pairs.iter().map(|p| p.1).collect(),
        })
    }

    fn table(lambda: &[f32], values: &[f32]) -> Spectrum {
        Spectrum::PiecewiseLinear {
            lambda: lambda.into(),
            values: values.into(),
        }
    }

    /// A named spectrum: pbrt-v4's metals (`metal-{Ag,Al,Au,Cu}-{eta,k}`), glasses (`glass-*`),
    /// illuminants (`stdillum-D65`, `stdillum-A`), and the media of the physics crate (`water`,
    /// `heavy-water`, `glass-BK7`, `fused-silica`, `pmma`, `air`).
    pub fn named(name: &str) -> Option<Spectrum> {
        if let Some(ri) = RefractiveIndex::named(name) {
            return Some(match ri {
                RefractiveIndex::Constant(n) => Spectrum::Constant(n as f32),
                ri => Spectrum::Index(Arc::new(ri)),
            });
        }
        if let Some(g) = named_glass(name) {
            return Some(Spectrum::Glass(g));
        }
        let t = |v: &[f32; 56]| Some(Spectrum::table(&METAL_LAMBDA, v));
        match name {
            "metal-Ag-eta" => t(&AG_ETA),
            "metal-Ag-k" => t(&AG_K),
            "metal-Al-eta" => t(&AL_ETA),
            "metal-Al-k" => t(&AL_K),
            "metal-Au-eta" => t(&AU_ETA),
            "metal-Au-k" => t(&AU_K),
            "metal-Cu-eta" => t(&CU_ETA),
            "metal-Cu-k" => t(&CU_K),
            "stdillum-D65" => Some(Spectrum::D65),
            "stdillum-A" => Some(Spectrum::IlluminantA),
            _ => None,
        }
    }

    /// Value at `lambda_nm`.
    pub fn eval(&self, lambda_nm: f32) -> f32 {
        match self {
            Spectrum::Constant(c) => *c,
            Spectrum::RgbAlbedo(p) => p.eval(lambda_nm),
            Spectrum::RgbUnbounded { poly, scale } => scale * poly.eval(lambda_nm),
            Spectrum::RgbIlluminant { poly, scale } => {
                scale * poly.eval(lambda_nm) * d65(lambda_nm)
            }
            Spectrum::Blackbody { kelvin, norm } => {
                (planck(lambda_nm as f64, *kelvin as f64) * *norm as f64) as f32
            }
            Spectrum::PiecewiseLinear { lambda, values } => {
                let n = lambda.len();
                if lambda_nm < lambda[0] || lambda_nm > lambda[n - 1] {
                    return 0.0;
                }
                let i = lambda.partition_point(|&l| l <= lambda_nm).clamp(1, n - 1) - 1;
                let t = (lambda_nm - lambda[i]) / (lambda[i + 1] - lambda[i]);
                values[i] + t * (values[i + 1] - values[i])
            }
            Spectrum::D65 => d65(lambda_nm),
            Spectrum::IlluminantA => illuminant_a(lambda_nm),
            Spectrum::Glass(g) => g.n(lambda_nm),
            Spectrum::Index(ri) => ri.n(lambda_nm as f64) as f32,
        }
    }

    /// Values at the path's wavelengths.
    /// One match, then the wavelengths in a loop the compiler can vectorise (the RGB kinds are
    /// what every reflectance and light of a pbrt scene is, sampled at every hit).
    #[inline]
    pub fn sample(&self, w: &SampledWavelengths) -> SampledSpectrum {
        let l = &w.lambda;
        SampledSpectrum(match self {
            Spectrum::Constant(c) => [*c; N_WAVELENGTHS],
            Spectrum::RgbAlbedo(p) => std::array::from_fn(|i| p.eval(l[i])),
            Spectrum::RgbUnbounded { poly, scale } => {
                std::array::from_fn(|i| scale * poly.eval(l[i]))
            }
            Spectrum::RgbIlluminant { poly, scale } => {
                let ds = d65_scale();
                std::array::from_fn(|i| scale * poly.eval(l[i]) * (d65_raw(l[i]) * ds))
            }
            _ => std::array::from_fn(|i| self.eval(l[i])),
        })
    }

    /// Mean value over 360-830 nm (1 nm steps).
    pub fn mean(&self) -> f32 {
        if let Spectrum::Constant(c) = self {
            return *c;
        }
        let mut sum = 0.0f64;
        let mut n = 0;
        let mut l = CIE_LAMBDA_MIN;
        while l <= CIE_LAMBDA_MAX {
            sum += self.eval(l) as f64;
            n += 1;
            l += 1.0;
        }
        (sum / n as f64) as f32
    }

    /// Largest value over 360-830 nm (1 nm steps).
    pub fn max_value(&self) -> f32 {
        match self {
            Spectrum::Constant(c) => *c,
            Spectrum::RgbAlbedo(p) => p.max_value(),
            _ => {
                let mut m = f32::NEG_INFINITY;
                let mut l = CIE_LAMBDA_MIN;
                while l <= CIE_LAMBDA_MAX {
                    m = m.max(self.eval(l));
                    l += 1.0;
                }
                m
            }
        }
    }

    /// True when the value does not depend on wavelength (a dielectric with this eta does not disperse).
    pub fn is_constant(&self) -> bool {
        match self {
            Spectrum::Constant(_) => true,
            Spectrum::RgbAlbedo(p) | Spectrum::RgbUnbounded { poly: p, .. } => {
                p.c[0] == 0.0 && p.c[1] == 0.0
            }
            Spectrum::PiecewiseLinear { values, .. } => values.windows(2).all(|w| w[0] == w[1]),
            Spectrum::Index(ri) => !ri.is_dispersive(),
            _ => false,
        }
    }

    /// Luminance Y of the spectrum (normalised by the integral of y-bar); for an RGB illuminant, that of
    /// its illuminant alone (1). Dividing a light's scale by this is pbrt-v4's photometric normalisation
    /// (`scale /= SpectrumToPhotometric(L)`).
    pub fn photometric_scale(&self) -> f32 {
        match self {
            Spectrum::RgbIlluminant { .. } | Spectrum::D65 | Spectrum::IlluminantA => 1.0,
            s => luminance_of(|l| s.eval(l)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::cie::sampled_to_xyz;
    use crate::spectrum::color::xyz_to_linear_srgb;

    #[test]
    fn white_rgb_illuminant_has_unit_luminance() {
        let s =
            Spectrum::from_desc(&SpectrumDesc::Rgb([1.0; 3]), SpectrumUsage::Illuminant).unwrap();
        assert!((luminance_of(|l| s.eval(l)) - 1.0).abs() < 1e-4);
        // Monte Carlo through sampled_to_xyz converges to the same.
        let n = 4000;
        let mut xyz = [0.0f32; 3];
        for i in 0..n {
            let w = SampledWavelengths::sample_visible((i as f32 + 0.5) / n as f32);
            let x = sampled_to_xyz(s.sample(&w), &w);
            for k in 0..3 {
                xyz[k] += x[k] / n as f32;
            }
        }
        let rgb = xyz_to_linear_srgb(xyz);
        for c in rgb {
            assert!((c - 1.0).abs() < 5e-3, "{rgb:?}");
        }
    }

    #[test]
    fn rgb_illuminants_reproduce_their_rgb() {
        // The Cornell box light, rgb L = (17, 12, 4): seen directly it must come out as that RGB.
        let s = Spectrum::rgb([17.0, 12.0, 4.0], SpectrumUsage::Illuminant);
        let mut xyz = [0.0f64; 3];
        let mut l = 360.0f32;
        while l <= 830.0 {
            let c = crate::spectrum::cie::cie_xyz(l);
            for k in 0..3 {
                xyz[k] += (c[k] * s.eval(l)) as f64;
            }
            l += 1.0;
        }
        let xyz = xyz.map(|v| (v / crate::spectrum::cie::CIE_Y_INTEGRAL as f64) as f32);
        let rgb = xyz_to_linear_srgb(xyz);
        for (got, want) in rgb.iter().zip([17.0f32, 12.0, 4.0]) {
            assert!((got - want).abs() < 2e-3 * want, "{rgb:?}");
        }
        assert_eq!(s.photometric_scale(), 1.0);
    }

    #[test]
    fn named_spectra_resolve() {
        for n in [
            "metal-Cu-eta",
            "metal-Au-k",
            "glass-BK7",
            "glass-F11",
            "stdillum-D65",
            "stdillum-A",
            "water",
            "heavy-water",
            "fused-silica",
            "pmma",
            "air",
        ] {
            let s = Spectrum::named(n).unwrap_or_else(|| panic!("{n}"));
            assert!(s.eval(550.0) > 0.0, "{n}");
        }
        assert!(Spectrum::named("nonsense").is_none());
        let cu = Spectrum::named("metal-Cu-eta").unwrap();
        assert!((cu.eval(298.757_05) - 1.400_313).abs() < 1e-5);
        let w = Spectrum::named("water").unwrap();
        assert!(!w.is_constant());
        assert!((w.eval(589.3) - 1.333).abs() < 2e-3);
    }

    #[test]
    fn blackbody_peaks_at_one() {
        let b = Spectrum::blackbody(6500.0);
        let peak = 2.897_771_955e6 / 6500.0;
        assert!((b.eval(peak as f32) - 1.0).abs() < 1e-5);
        assert!(b.eval(400.0) < 1.0 && b.eval(700.0) < 1.0);
        assert!(Spectrum::from_desc(
            &SpectrumDesc::Blackbody { kelvin: -1.0 },
            SpectrumUsage::Illuminant
        )
        .is_err());
    }

    #[test]
    fn piecewise_linear_interpolates_and_validates() {
        let s = Spectrum::piecewise_linear(&[(400.0, 1.0), (500.0, 3.0)]).unwrap();
        assert_eq!(s.eval(450.0), 2.0);
        assert_eq!(s.eval(399.0), 0.0);
        assert_eq!(s.eval(500.0), 3.0);
        assert!(Spectrum::piecewise_linear(&[(500.0, 1.0), (400.0, 1.0)]).is_err());
        assert!(Spectrum::piecewise_linear(&[]).is_err());
    }

    #[test]
    fn constants_are_constant_and_rgb_is_not() {
        assert!(Spectrum::Constant(1.5).is_constant());
        let r = Spectrum::rgb([0.8, 0.2, 0.1], SpectrumUsage::Albedo);
        assert!(!r.is_constant());
        assert!(r.mean() > 0.0 && r.max_value() <= 1.0);
        let u = Spectrum::rgb([3.0, 2.0, 1.0], SpectrumUsage::Unbounded);
        assert!(u.max_value() > 1.0);
    }
}
