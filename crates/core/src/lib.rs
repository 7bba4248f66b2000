//! Shared vocabulary of cherenkov's renderer crates: vectors and frames, rays, random numbers,
//! sampling warps, sampled spectra and the surface hit record.
//!
//! Every renderer crate (geometry, shading, film, render) speaks these types and nothing else of each
//! other's, so each can be built and tested alone.

pub mod interaction;
pub mod math;
pub mod ray;
pub mod rng;
pub mod sampling;
pub mod spectrum;

pub use interaction::SurfaceHit;
