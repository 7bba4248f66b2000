//! Bounds on the sizes a scene may ask for, so an absurd value is a located error before anything
//! is allocated instead of an allocation abort or an overflow (docs/scene-input.md, "Limits").

/// Largest film width or height, in pixels.
pub const MAX_RESOLUTION: u32 = 65_536;

/// Largest number of samples per pixel: the film's fixed-point sums are exact up to 2^23 samples of
/// the largest magnitude per pixel (`cherenkov_film::MAX_SAMPLE_MAGNITUDE`).
pub const MAX_PIXEL_SAMPLES: u32 = 1 << 23;

/// Largest number of SPPM iterations (each adds one estimate to every pixel, like a sample).
pub const MAX_ITERATIONS: u32 = 1 << 23;

/// Largest number of SPPM photons per iteration (photon counts over all iterations stay below 2^63).
pub const MAX_PHOTONS_PER_ITERATION: u64 = 1 << 40;
