//! Spectra and colour, textures, materials and BSDFs.
//!
//! Everything spectral about surfaces: RGB inputs of pbrt scenes become spectra here (Jakob-Hanika
//! upsampling, [`spectrum`]), textures are looked up here ([`texture`]), and materials turn a surface hit
//! into a [`Bsdf`] evaluated at the path's wavelengths ([`material`], [`bxdf`]).

#![warn(missing_docs)]

pub mod bsdf;
pub mod bxdf;
pub mod image;
pub mod material;
pub mod spectrum;
pub mod texture;

pub use bsdf::Bsdf;
pub use bxdf::{BsdfFlags, BsdfSample, TransportMode};
pub use image::{load_image, RgbImage};
pub use material::Materials;
pub use spectrum::{
    linear_srgb_to_xyz, luminance, sampled_to_xyz, xyz_to_linear_srgb, SampledToXyz, Spectrum,
    SpectrumUsage,
};
pub use texture::{rgb_to_sampled, Textures};
