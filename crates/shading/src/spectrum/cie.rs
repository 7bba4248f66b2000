//! The CIE 1931 colour matching functions as functions of wavelength, and Monte Carlo conversion of
//! sampled spectra to XYZ (pbrt-v4's `SampledSpectrum::ToXYZ`).

use super::cie_data::{CIE_X, CIE_Y, CIE_Z};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};

/// First wavelength of the tables, nm.
pub const CIE_LAMBDA_MIN: f32 = 360.0;
/// Last wavelength of the tables, nm.
pub const CIE_LAMBDA_MAX: f32 = 830.0;
/// Samples per table (1 nm spacing).
pub const CIE_SAMPLES: usize = 471;
/// Sum of the y-bar table at 1 nm (the integral of y-bar in nm): the normalisation that maps an
/// illuminant of unit luminance to Y = 1.
pub const CIE_Y_INTEGRAL: f32 = 106.856_92;

/// (x-bar, y-bar, z-bar) at `lambda_nm`, linearly interpolated; zero outside 360-830 nm.
#[inline]
pub fn cie_xyz(lambda_nm: f32) -> [f32; 3] {
    if !(CIE_LAMBDA_MIN..=CIE_LAMBDA_MAX).contains(&lambda_nm) {
        return [0.0; 3];
    }
    let x = lambda_nm - CIE_LAMBDA_MIN;
    let i = (x as usize).min(CIE_SAMPLES - 2);
    let t = x - i as f32;
    let lerp = |tab: &[f32; CIE_SAMPLES]| tab[i] + t * (tab[i + 1] - tab[i]);
    [lerp(&CIE_X), lerp(&CIE_Y), lerp(&CIE_Z)]
}

/// y-bar alone at `lambda_nm`.
#[inline]
pub fn cie_y(lambda_nm: f32) -> f32 {
    cie_xyz(lambda_nm)[1]
}

/// The raw tables (x-bar, y-bar, z-bar at 360 + i nm).
pub fn cie_tables() -> (
    &'static [f32; 471],
    &'static [f32; 471],
    &'static [f32; 471],
) {
    (&CIE_X, &CIE_Y, &CIE_Z)
}

/// Monte Carlo estimate of XYZ from spectral values at the path's wavelengths: the mean over i of
/// cmf(lambda_i) l_i / pdf_i, divided by [`CIE_Y_INTEGRAL`]. Terminated wavelengths (pdf 0) count as 0.
pub fn sampled_to_xyz(l: SampledSpectrum, w: &SampledWavelengths) -> [f32; 3] {
    SampledToXyz::new(w).xyz(l)
}

/// [`sampled_to_xyz`] at fixed wavelengths, with the colour-matching functions looked up once: SPPM
/// converts every pixel of an iteration at the iteration's wavelengths. The same arithmetic, so the
/// same bits.
#[derive(Clone, Copy, Debug)]
pub struct SampledToXyz {
    /// x-bar, y-bar, z-bar at each wavelength.
    cmf: [[f32; 3]; N_WAVELENGTHS],
    /// The wavelengths' sampling densities (0 for a dropped wavelength).
    pdf: [f32; N_WAVELENGTHS],
}

impl SampledToXyz {
    /// The conversion at `w`.
    pub fn new(w: &SampledWavelengths) -> Self {
        SampledToXyz {
            cmf: std::array::from_fn(|i| {
                if w.pdf[i] == 0.0 {
                    [0.0; 3]
                } else {
                    cie_xyz(w.lambda[i])
                }
            }),
            pdf: w.pdf,
        }
    }

    /// XYZ of `l` (sampled at the wavelengths this was made for).
    #[inline]
    pub fn xyz(&self, l: SampledSpectrum) -> [f32; 3] {
        let mut xyz = [0.0f32; 3];
        for i in 0..N_WAVELENGTHS {
            if self.pdf[i] == 0.0 {
                continue;
            }
            let c = self.cmf[i];
            let v = l.0[i] / self.pdf[i];
            for k in 0..3 {
                xyz[k] += c[k] * v;
            }
        }
        let s = 1.0 / (N_WAVELENGTHS as f32 * CIE_Y_INTEGRAL);
        xyz.map(|v| v * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_integrate_to_the_known_values() {
        let (x, y, z) = cie_tables();
        let sx: f64 = x.iter().map(|&v| v as f64).sum();
        let sy: f64 = y.iter().map(|&v| v as f64).sum();
        let sz: f64 = z.iter().map(|&v| v as f64).sum();
        // CIE 15: the three integrals are equal to within the tables' rounding (equal-energy white).
        assert!((sy - 106.856_895).abs() < 1e-3, "{sy}");
        assert!((sy - CIE_Y_INTEGRAL as f64).abs() < 1e-4, "{sy}");
        assert!(
            (sx - sy).abs() < 0.05 && (sz - sy).abs() < 0.05,
            "{sx} {sy} {sz}"
        );
    }

    #[test]
    fn interpolation_hits_the_samples_and_peaks() {
        assert!((cie_y(555.0) - 1.0).abs() < 1e-3);
        assert_eq!(cie_xyz(359.0), [0.0; 3]);
        assert_eq!(cie_xyz(831.0), [0.0; 3]);
        let mid = cie_y(555.5);
        assert!(mid > 0.99 && mid <= 1.0);
        assert!(cie_xyz(830.0)[0] > 0.0);
    }
}
