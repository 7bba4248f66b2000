//! Image files: EXR and PNG, written atomically, and the choice between them by extension.

pub mod atomic;
pub mod exr_file;
pub mod frames;
pub mod gamut;
pub mod png_file;

use crate::image::Image;
use gamut::Gamut;
use std::path::Path;

/// Writes `image` in the format its extension names: `.exr` (32-bit float with `metadata` as string
/// attributes) or `.png` (8-bit sRGB with `exposure_stops`).
pub fn write_image(
    path: &Path,
    image: &Image,
    exposure_stops: f32,
    metadata: &[(&str, String)],
) -> Result<(), String> {
    write_image_in(path, image, exposure_stops, metadata, Gamut::Srgb)
}

/// As [`write_image`], an EXR in `gamut` (the PNG is sRGB whatever the gamut: its out-of-gamut colours
/// are mapped as [`png_file::into_gamut`] says).
pub fn write_image_in(
    path: &Path,
    image: &Image,
    exposure_stops: f32,
    metadata: &[(&str, String)],
    gamut: Gamut,
) -> Result<(), String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("exr") => {
            let window = ((0, 0), (image.width, image.height));
            exr_file::write_exr_in(path, image, window, metadata, gamut)
        }
        Some("png") => png_file::write_png(path, image, exposure_stops),
        Some(other) => Err(format!(
            "{}: unknown image format '.{other}' (use .exr or .png)",
            path.display()
        )),
        None => Err(format!(
            "{}: no file extension (use .exr or .png)",
            path.display()
        )),
    }
}

/// As [`write_image`] for a crop of a larger image: an EXR places the pixels as the data window at
/// `origin` inside a display window of size `full` (as pbrt writes crop renders); a PNG holds the crop.
pub fn write_image_window(
    path: &Path,
    image: &Image,
    origin: (u32, u32),
    full: (u32, u32),
    exposure_stops: f32,
    metadata: &[(&str, String)],
) -> Result<(), String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if ext.as_deref() == Some("exr") {
        exr_file::write_exr_window(path, image, origin, full, metadata)
    } else {
        write_image(path, image, exposure_stops, metadata)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chooses_by_extension() {
        let dir = std::env::temp_dir().join(format!("cherenkov-film-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let img = Image::new(2, 2);
        write_image(&dir.join("a.EXR"), &img, 0.0, &[]).unwrap();
        assert_eq!(exr_file::read_exr(&dir.join("a.EXR")).unwrap(), img);
        write_image(&dir.join("a.png"), &img, 0.0, &[]).unwrap();
        assert!(std::fs::read(dir.join("a.png"))
            .unwrap()
            .starts_with(b"\x89PNG"));
        let e = write_image(&dir.join("a.tga"), &img, 0.0, &[]).unwrap_err();
        assert!(e.contains(".tga"), "{e}");
        assert!(write_image(&dir.join("noext"), &img, 0.0, &[]).is_err());
        write_image_window(&dir.join("w.exr"), &img, (3, 1), (8, 8), 0.0, &[]).unwrap();
        let back = exr_file::read_exr_window(&dir.join("w.exr")).unwrap();
        assert_eq!((back.x0, back.y0, back.display), (3, 1, (8, 8)));
        assert!(write_image_window(&dir.join("w.jpg"), &img, (3, 1), (8, 8), 0.0, &[]).is_err());
    }
}
