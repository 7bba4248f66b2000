//! Loading environment images: PFM (pbrt-v3 scenes use it) here, everything else via the shading crate.

use std::path::Path;

/// Loads an environment image as (width, height, linear RGB texels with row 0 at the top).
pub fn load(path: &Path) -> Result<(u32, u32, Vec<[f32; 3]>), String> {
    let is_pfm = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("pfm"));
    if is_pfm {
        let bytes =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        return parse_pfm(&bytes).map_err(|e| format!("{}: {e}", path.display()));
    }
    let img = cherenkov_shading::load_image(path)?;
    Ok((img.width, img.height, img.pixels))
}

/// Parses a Portable Float Map: `PF` (RGB) or `Pf` (grey), width height, scale (negative = little
/// endian), then rows of f32 from the bottom row up.
pub fn parse_pfm(bytes: &[u8]) -> Result<(u32, u32, Vec<[f32; 3]>), String> {
    let mut pos = 0usize;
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
        let t = String::from_utf8_lossy(&bytes[start..pos]).into_owned();
        Ok(t)
    };
    let magic = token()?;
    let channels = match magic.as_str() {
        "PF" => 3usize,
        "Pf" => 1usize,
        other => return Err(format!("expected PFM magic 'PF' or 'Pf', found '{other}'")),
    };
    let w: u32 = token()?.parse().map_err(|_| "bad PFM width".to_string())?;
    let h: u32 = token()?.parse().map_err(|_| "bad PFM height".to_string())?;
    let scale: f32 = token()?.parse().map_err(|_| "bad PFM scale".to_string())?;
    // Exactly one whitespace byte follows the scale.
    let data_start = pos + 1;
    let n = (w as usize)
        .checked_mul(h as usize)
        .and_then(|p| p.checked_mul(channels * 4))
        .ok_or("PFM size overflows")?;
    if w == 0 || h == 0 || bytes.len() < data_start + n {
        return Err(format!("PFM data truncated: {}x{} needs {} bytes", w, h, n));
    }
    let little = scale < 0.0;
    let data = &bytes[data_start..data_start + n];
    let read = |i: usize| -> f32 {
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
            v.max(0.0)
        } else {
            0.0
        }
    };
    let mut pixels = vec![[0.0f32; 3]; (w * h) as usize];
    for y in 0..h as usize {
        let src_row = h as usize - 1 - y;
        for x in 0..w as usize {
            let i = (src_row * w as usize + x) * channels;
            pixels[y * w as usize + x] = if channels == 3 {
                [read(i), read(i + 1), read(i + 2)]
            } else {
                [read(i); 3]
            };
        }
    }
    Ok((w, h, pixels))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pfm_round_trip_flips_rows() {
        let mut bytes = b"PF\n2 2\n-1.0\n".to_vec();
        for v in [
            1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0,
        ] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let (w, h, px) = parse_pfm(&bytes).unwrap();
        assert_eq!((w, h), (2, 2));
        // The file's first row is the bottom row.
        assert_eq!(px[2], [1.0, 2.0, 3.0]);
        assert_eq!(px[0], [7.0, 8.0, 9.0]);
    }

    #[test]
    fn truncated_pfm_is_an_error() {
        assert!(parse_pfm(b"PF\n4 4\n-1.0\n\0\0").is_err());
        assert!(parse_pfm(b"P6\n").is_err());
        assert!(parse_pfm(b"PF\n99999999 99999999\n-1\n").is_err());
    }
}
