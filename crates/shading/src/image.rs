//! Images for textures and environment maps: PNG, TGA, JPEG (8/16-bit, sRGB-decoded unless told they
//! are linear), OpenEXR and PFM (linear floats), all read into linear RGB with row 0 at the top.

use crate::spectrum::color::srgb_decode;
use std::path::Path;

/// A linear RGB image, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels.
    pub pixels: Vec<[f32; 3]>,
}

impl RgbImage {
    /// The pixel at (x, y), clamped to the image.
    #[inline]
    pub fn get(&self, x: i64, y: i64) -> [f32; 3] {
        if self.pixels.is_empty() {
            return [0.0; 3];
        }
        let x = x.clamp(0, self.width as i64 - 1) as usize;
        let y = y.clamp(0, self.height as i64 - 1) as usize;
        self.pixels[y * self.width as usize + x]
    }
}

/// Reads an image; 8- and 16-bit formats are taken as sRGB-encoded.
pub fn load_image(path: &Path) -> Result<RgbImage, String> {
    load_image_encoded(path, true)
}

/// Reads an image; `srgb` says whether integer formats are sRGB-encoded (false: linear). Float formats
/// (EXR, PFM) are always linear.
pub fn load_image_encoded(path: &Path, srgb: bool) -> Result<RgbImage, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    let img = match ext.as_str() {
        "exr" => load_exr(path),
        "pfm" => load_pfm(path),
        _ => load_integer(path, srgb),
    }?;
    if img.width == 0
        || img.height == 0
        || img.pixels.len() as u64 != u64::from(img.width) * u64::from(img.height)
    {
        return Err(format!("{}: empty or malformed image", path.display()));
    }
    Ok(img)
}

fn load_integer(path: &Path, srgb: bool) -> Result<RgbImage, String> {
    let dynimg = image::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let rgb = dynimg.to_rgb32f();
    let (width, height) = rgb.dimensions();
    let decode = |v: f32| if srgb { srgb_decode(v) } else { v };
    let pixels = rgb
        .pixels()
        .map(|p| [decode(p.0[0]), decode(p.0[1]), decode(p.0[2])])
        .collect();
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}

fn load_exr(path: &Path) -> Result<RgbImage, String> {
    use exr::prelude::*;
    let img = read_first_rgba_layer_from_file(
        path,
        |res: Vec2<usize>, _| {
            (
                res.width(),
                res.height(),
                vec![[0.0f32; 3]; res.width() * res.height()],
            )
        },
        |(w, _h, px): &mut (usize, usize, Vec<[f32; 3]>),
         pos: Vec2<usize>,
         (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r, g, b];
        },
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    let (w, h, pixels) = img.layer_data.channel_data.pixels;
    Ok(RgbImage {
        width: w as u32,
        height: h as u32,
        pixels,
    })
}

/// Parses a Portable Float Map (`PF` colour or `Pf` grey; negative scale = little-endian; rows stored
/// bottom to top).
pub fn parse_pfm(bytes: &[u8]) -> Result<RgbImage, String> {
    let mut pos = 0;
    let mut token = || -> Result<String, String> {
        while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        let start = pos;
        while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        if start == pos {
            return Err("truncated PFM header".into());
        }
        Ok(String::from_utf8_lossy(&bytes[start..pos]).into_owned())
    };
    let magic = token()?;
    let channels = match magic.as_str() {
        "PF" => 3,
        "Pf" => 1,
        _ => return Err("not a PFM file".into()),
    };
    let w: usize = token()?.parse().map_err(|_| "bad PFM width")?;
    let h: usize = token()?.parse().map_err(|_| "bad PFM height")?;
    let scale: f32 = token()?.parse().map_err(|_| "bad PFM scale")?;
    pos += 1; // the single whitespace after the scale
    let n = w
        .checked_mul(h)
        .and_then(|v| v.checked_mul(channels))
        .ok_or("PFM too large")?;
    // Sizes from the file, checked against its length without overflow (4 * 2^62 wraps to 0).
    let end = n.checked_mul(4).and_then(|b| b.checked_add(pos));
    let fits = matches!(end, Some(end) if end <= bytes.len());
    if w == 0 || h == 0 || !fits {
        return Err("truncated PFM data".into());
    }
    let (Ok(width), Ok(height)) = (u32::try_from(w), u32::try_from(h)) else {
        return Err("PFM too large".into());
    };
    let little = scale < 0.0;
    let data = &bytes[pos..pos + 4 * n];
    let val = |i: usize| {
        let b = [
            data[4 * i],
            data[4 * i + 1],
            data[4 * i + 2],
            data[4 * i + 3],
        ];
        let v = if little {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        };
        if v.is_finite() {
            v
        } else {
            0.0
        }
    };
    let mut pixels = vec![[0.0f32; 3]; w * h];
    for y in 0..h {
        let row = h - 1 - y;
        for x in 0..w {
            let i = (y * w + x) * channels;
            pixels[row * w + x] = if channels == 3 {
                [val(i), val(i + 1), val(i + 2)]
            } else {
                [val(i); 3]
            };
        }
    }
    Ok(RgbImage {
        width,
        height,
        pixels,
    })
}

fn load_pfm(path: &Path) -> Result<RgbImage, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_pfm(&bytes).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pfm_parses_and_flips_rows() {
        let mut b = b"PF\n2 2\n-1.0\n".to_vec();
        // Bottom row first: (1,0,0) (0,1,0); top row: (0,0,1) (1,1,1).
        for v in [1.0f32, 0., 0., 0., 1., 0., 0., 0., 1., 1., 1., 1.] {
            b.extend_from_slice(&v.to_le_bytes());
        }
        let img = parse_pfm(&b).unwrap();
        assert_eq!((img.width, img.height), (2, 2));
        assert_eq!(img.pixels[0], [0.0, 0.0, 1.0]);
        assert_eq!(img.pixels[2], [1.0, 0.0, 0.0]);
        assert!(parse_pfm(b"PF\n2 2\n-1.0\n").is_err());
        assert!(parse_pfm(b"P6\n").is_err());
        // Sizes whose byte count wraps (4 * 2^62 = 0 in 64 bits) or exceeds u32 are refused, not
        // allocated.
        assert!(parse_pfm(b"Pf\n4611686018427387904 1\n-1.0\n").is_err());
        assert!(parse_pfm(b"Pf\n1 4611686018427387904\n-1.0\n").is_err());
        assert!(parse_pfm(b"PF\n1537228672809129302 2\n-1.0\n").is_err());
    }

    #[test]
    fn missing_files_are_errors() {
        assert!(load_image(Path::new("/nonexistent/x.png")).is_err());
        assert!(load_image(Path::new("/nonexistent/x.exr")).is_err());
    }
}
