//! Bounds on the sizes a scene may ask for, so an absurd value is a located error before anything
//! is allocated instead of an allocation abort or an overflow (docs/scene-input.md, "Limits").

/// Largest number of samples per pixel: the film's fixed-point sums are exact up to 2^23 samples of
/// the largest magnitude per pixel (`cherenkov_film::MAX_SAMPLE_MAGNITUDE`).
pub const MAX_PIXEL_SAMPLES: u32 = 1 << 23;

/// Largest number of SPPM iterations (each adds one estimate to every pixel, like a sample).
pub const MAX_ITERATIONS: u32 = 1 << 23;

/// Largest number of SPPM photons per iteration (photon counts over all iterations stay below 2^63).
pub const MAX_PHOTONS_PER_ITERATION: u64 = 1 << 40;

/// Largest number of pixels a render may hold (its crop window): 2^25, e.g. 8192 x 4096, more than
/// 8K UHD. The film alone needs [`FILM_BYTES_PER_PIXEL`] a pixel, SPPM several times more.
pub const MAX_FILM_PIXELS: u64 = 1 << 25;

/// Bytes a pixel of the film takes: its exact fixed-point sums (seven `i128`) and the final image's
/// three `f32`.
pub const FILM_BYTES_PER_PIXEL: u64 = 7 * 16 + 3 * 4;

/// The pixels of the crop window `crop` of an `x` by `y` image (pbrt's rounding: `ceil(x * c)`).
pub fn crop_pixels(x: u32, y: u32, crop: [f32; 4]) -> u64 {
    let span = |n: u32, a: f32, b: f32| {
        let n = f64::from(n);
        ((n * f64::from(b)).ceil() - (n * f64::from(a)).ceil()).max(0.0) as u64
    };
    span(x, crop[0], crop[1]) * span(y, crop[2], crop[3])
}

/// `Ok` when an `x` by `y` film with crop window `crop` fits [`MAX_FILM_PIXELS`]; otherwise what it
/// would need, as "expected ..., found ..." text.
pub fn check_film_size(x: u32, y: u32, crop: [f32; 4]) -> Result<(), String> {
    let pixels = crop_pixels(x, y, crop);
    if pixels <= MAX_FILM_PIXELS {
        return Ok(());
    }
    let bytes = pixels * FILM_BYTES_PER_PIXEL;
    Err(format!(
        "expected a film of at most {MAX_FILM_PIXELS} pixels (e.g. 8192 x 4096), found {x} x {y} \
         ({pixels} pixels rendered), which would need {bytes} bytes ({:.1} GiB) for the film alone",
        bytes as f64 / (1u64 << 30) as f64
    ))
}
