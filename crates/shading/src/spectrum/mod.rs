//! Spectra and colour science: CIE matching functions, illuminants, RGB upsampling, named spectra and
//! the [`Spectrum`] function type.

pub mod cie;
mod cie_data;
pub mod color;
mod d65_data;
pub mod function;
pub mod glass;
pub mod illuminant;
mod metals_data;
pub mod rgb2spec;

pub use cie::{cie_xyz, sampled_to_xyz, SampledToXyz, CIE_Y_INTEGRAL};
pub use color::{linear_srgb_to_xyz, luminance, xyz_to_linear_srgb};
pub use function::{Spectrum, SpectrumUsage};
