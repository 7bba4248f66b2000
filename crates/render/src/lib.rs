//! cherenkov's spectral renderer.
//!
//! Data flows one way (see DESIGN.md): scene description -> built scene (BVH, materials, lights,
//! camera) -> integrator -> film -> image files. The shared vocabulary of every stage lives in
//! [`math`], [`ray`], [`rng`], [`sampling`] and [`spectrum`].

pub mod math;
pub mod ray;
pub mod rng;
pub mod sampling;
pub mod spectrum;
