//! 8-bit sRGB PNG output of a linear float image: exposure, out-of-gamut colours brought into the
//! gamut ([`into_gamut`]), the sRGB transfer curve, clamping.

use super::atomic::write_atomically;
use crate::image::Image;
use std::io::BufWriter;
use std::path::Path;

/// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
#[inline]
pub fn srgb_encode(v: f32) -> f32 {
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear value to an 8-bit sRGB code: NaN and negatives give 0, values above 1 give 255.
#[inline]
pub fn to_srgb8(v: f32) -> u8 {
    if v.is_nan() || v <= 0.0 {
        return 0;
    }
    let e = srgb_encode(v.min(1.0));
    (255.0 * e + 0.5).clamp(0.0, 255.0) as u8
}

/// Brings a linear sRGB colour with negative components (outside the sRGB gamut: a Cherenkov
/// spectrum's violet is one) into the gamut by desaturating it toward its own luminance (Rec. 709
/// weights) just as far as needed for its smallest component to reach 0. Luminance and hue angle are
/// kept; a per-channel clip would instead brighten and shift it. A colour whose luminance is not
/// positive becomes black. Colours inside the gamut are returned unchanged; components above 1 are left
/// to the encoder's clip (highlights).
#[inline]
pub fn into_gamut(c: [f32; 3]) -> [f32; 3] {
    let min = c[0].min(c[1]).min(c[2]);
    if min >= 0.0 || min.is_nan() {
        return c;
    }
    let y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    if y <= 0.0 || y.is_nan() {
        return [0.0; 3];
    }
    let s = y / (y - min);
    c.map(|v| (y + s * (v - y)).max(0.0))
}

/// Writes `image` as an 8-bit sRGB PNG after scaling by 2^`exposure_stops`, atomically.
pub fn write_png(path: &Path, image: &Image, exposure_stops: f32) -> Result<(), String> {
    if !image.is_consistent() {
        return Err(format!(
            "{}: image of {}x{} has {} pixels",
            path.display(),
            image.width,
            image.height,
            image.pixels.len()
        ));
    }
    if image.width == 0 || image.height == 0 {
        return Err(format!("{}: a PNG cannot be empty", path.display()));
    }
    let scale = if exposure_stops.is_finite() {
        exposure_stops.exp2()
    } else {
        1.0
    };
    let bytes: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(|p| into_gamut(p.map(|v| v * scale)).map(to_srgb8))
        .collect();
    write_atomically(path, |file| {
        let mut encoder = png::Encoder::new(BufWriter::new(file), image.width, image.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder
            .write_header()
            .map_err(|e| format!("writing PNG: {e}"))?;
        writer
            .write_image_data(&bytes)
            .map_err(|e| format!("writing PNG: {e}"))?;
        writer.finish().map_err(|e| format!("writing PNG: {e}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transfer_curve_clamps_and_survives_nan() {
        assert_eq!(to_srgb8(f32::NAN), 0);
        // Out of gamut: desaturated toward its luminance until the negative component is 0.
        let violet = [0.30, -0.05, 1.20];
        let y = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let m = into_gamut(violet);
        assert!(m.iter().all(|&v| v >= 0.0) && m[1] < 1e-6, "{m:?}");
        assert!((y(m) - y(violet)).abs() < 1e-5, "{m:?}");
        assert!(m[2] > m[0] && m[0] > m[1], "hue order kept: {m:?}");
        assert_eq!(into_gamut([0.2, 0.5, 0.9]), [0.2, 0.5, 0.9]);
        assert_eq!(into_gamut([-0.5, -0.5, 0.1]), [0.0; 3]);
        assert_eq!(to_srgb8(-1.0), 0);
        assert_eq!(to_srgb8(f32::INFINITY), 255);
        assert_eq!(to_srgb8(7.0), 255);
        assert_eq!(to_srgb8(1.0), 255);
        // 0.5 linear is 0.7354 in sRGB: code 188.
        assert_eq!(to_srgb8(0.5), 188);
        assert_eq!(to_srgb8(0.002), 7); // linear segment: 12.92 * 0.002 * 255 = 6.6
    }

    #[test]
    fn writes_a_png_that_decodes() {
        let dir = std::env::temp_dir().join(format!("cherenkov-film-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.png");
        let img = Image {
            width: 2,
            height: 1,
            pixels: vec![[0.25, f32::NAN, 4.0], [0.125, 0.0, -3.0]],
        };
        write_png(&path, &img, 1.0).unwrap();
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (2, 1));
        // The second pixel's luminance is negative (0.25 red against -6 blue): black, not a clipped red.
        assert_eq!(&buf[..6], &[188, 0, 255, 0, 0, 0]);
        assert!(write_png(&path, &Image::new(0, 3), 0.0).is_err());
    }
}
