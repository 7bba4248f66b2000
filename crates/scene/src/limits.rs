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
    // In u128: (2^32 - 1)^2 pixels times the bytes of one does not fit in u64.
    let bytes = u128::from(pixels) * u128::from(FILM_BYTES_PER_PIXEL);
    Err(format!(
        "expected a film of at most {MAX_FILM_PIXELS} pixels (e.g. 8192 x 4096), found {x} x {y} \
         ({pixels} pixels rendered), which would need {bytes} bytes ({:.1} GiB) for the film alone",
        bytes as f64 / (1u64 << 30) as f64
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn film_sizes_are_checked_without_overflow() {
        assert!(check_film_size(8192, 4096, [0.0, 1.0, 0.0, 1.0]).is_ok());
        assert!(check_film_size(8192, 4097, [0.0, 1.0, 0.0, 1.0]).is_err());
        let e = check_film_size(u32::MAX, u32::MAX, [0.0, 1.0, 0.0, 1.0]).unwrap_err();
        assert!(e.contains("would need"), "{e}");
        // Only the crop window is rendered.
        assert!(check_film_size(u32::MAX, u32::MAX, [0.0, 1e-9, 0.0, 1e-9]).is_ok());
        assert_eq!(crop_pixels(10, 10, [0.25, 0.75, 0.0, 0.5]), 5 * 5);
    }
}
