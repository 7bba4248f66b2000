//! Spectral core: sampled wavelengths and spectra carried along paths.
//!
//! Colour science (CIE matching functions, RGB upsampling, named spectra) lives in sibling modules.

pub mod sampled;

pub use sampled::{SampledSpectrum, SampledWavelengths, LAMBDA_MAX, LAMBDA_MIN, N_WAVELENGTHS};
