//! Turning spectra into colours and RGB inputs into spectra, where the renderer needs it in hot loops.

use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, LAMBDA_MAX, LAMBDA_MIN};
use cherenkov_shading::{sampled_to_xyz, xyz_to_linear_srgb, Spectrum};

/// Linear sRGB of a path's spectral estimate (already divided by nothing: the wavelength pdfs are
/// applied inside the XYZ estimate).
#[inline]
pub fn to_linear_srgb(l: SampledSpectrum, w: &SampledWavelengths) -> [f32; 3] {
    xyz_to_linear_srgb(sampled_to_xyz(l, w))
}

/// Luminance (CIE Y, normalised so that the D65-based RGB white (1,1,1) has Y = 1) of a spectrum,
/// integrated with 1 nm steps over the visible band ([`LAMBDA_MIN`], [`LAMBDA_MAX`]: 360-830 nm).
pub fn photometric(s: &Spectrum) -> f32 {
    let mut y = 0.0f64;
    let steps = (LAMBDA_MAX - LAMBDA_MIN) as usize / cherenkov_core::spectrum::N_WAVELENGTHS;
    for i in 0..steps {
        let u = (i as f32 + 0.5) / steps as f32;
        let w = SampledWavelengths::sample_uniform(u, LAMBDA_MIN, LAMBDA_MAX);
        y += sampled_to_xyz(s.sample(&w), &w)[1] as f64;
    }
    (y / steps as f64) as f32
}
