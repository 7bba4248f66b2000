//! Cameras, pixel filters, the film and image output.
//!
//! The data flow is: [`Camera::generate_ray`] for a raster position offset by [`Filter::sample`],
//! radiance into [`Film::add_sample`] with the filter weight, [`Film::image`] to resolve, then
//! [`write_image`] (EXR and PNG, atomic). [`compare`] holds the block-mean error metric used to check
//! renders against pbrt's references.

#![warn(missing_docs)]

pub mod camera;
pub mod compare;
pub mod film;
pub mod filter;
pub mod image;
pub mod output;
pub mod transient;

pub use camera::Camera;
pub use film::{Film, FilmRows, PixelBounds, PixelSum};
pub use filter::{Filter, FilterSample};
pub use image::Image;
pub use output::exr_file::{
    read_exr, read_exr_window, write_exr, write_exr_in, write_exr_window, ExrImage,
};
pub use output::gamut::Gamut;
pub use output::png_file::write_png;
pub use output::{write_image, write_image_in, write_image_window};
pub use transient::{TimeBins, TransientFilm};
