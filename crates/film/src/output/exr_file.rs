//! OpenEXR output (32-bit float RGB with string attributes) and input (16- or 32-bit RGB).
//!
//! pbrt's reference renders are half-float RGB EXRs; crop renders store only the crop's pixels, with
//! the data window placed inside the full-resolution display window. Both are read here.

use super::atomic::write_atomically;
use super::gamut::Gamut;
use crate::image::Image;
use exr::meta::attribute::{AttributeValue, Chromaticities, IntegerBounds, Text};
use exr::meta::header::{ImageAttributes, LayerAttributes};
use exr::prelude::traits::{ReadChannels, ReadLayers, WritableImage};
use exr::prelude::{Encoding, Layer, SpecificChannels, Vec2};
use std::io::BufWriter;
use std::path::Path;

/// An EXR file's pixels and where they sit in the full image.
#[derive(Clone, Debug, PartialEq)]
pub struct ExrImage {
    /// The pixels of the data window.
    pub image: Image,
    /// Column of the data window's first pixel, relative to the display window.
    pub x0: i32,
    /// Row of the data window's first pixel, relative to the display window.
    pub y0: i32,
    /// Size of the display window (the full image), in pixels.
    pub display: (u32, u32),
}

/// Text for an attribute: characters outside Latin-1 (which EXR text cannot hold) become '?'.
fn text(s: &str) -> Text {
    let latin: String = s
        .chars()
        .map(|c| if (c as u32) < 256 { c } else { '?' })
        .collect();
    Text::new_or_none(latin).unwrap_or_default()
}

/// Writes `image` as a 32-bit float RGB EXR, atomically, with string attributes.
pub fn write_exr(path: &Path, image: &Image, metadata: &[(&str, String)]) -> Result<(), String> {
    write_exr_window(path, image, (0, 0), (image.width, image.height), metadata)
}

/// Writes `image` as the data window at `origin` of a display window of size `full` (a crop render),
/// 32-bit float RGB, atomically, with string attributes.
pub fn write_exr_window(
    path: &Path,
    image: &Image,
    origin: (u32, u32),
    full: (u32, u32),
    metadata: &[(&str, String)],
) -> Result<(), String> {
    write_exr_in(path, image, (origin, full), metadata, Gamut::Srgb)
}

/// As [`write_exr_window`] (`window` = (origin, full size)) with the pixels converted from the film's
/// linear sRGB to `gamut`; the header's `chromaticities` attribute names the gamut's primaries and
/// white (written for a gamut other than sRGB, whose primaries are EXR's default).
pub fn write_exr_in(
    path: &Path,
    image: &Image,
    (origin, full): ((u32, u32), (u32, u32)),
    metadata: &[(&str, String)],
    gamut: Gamut,
) -> Result<(), String> {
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
        return Err(format!("{}: an EXR cannot be empty", path.display()));
    }
    let to_i32 =
        |v: u32| i32::try_from(v).map_err(|_| format!("{}: size {v} too large", path.display()));
    let (x0, y0) = (to_i32(origin.0)?, to_i32(origin.1)?);
    let full = (full.0.max(1) as usize, full.1.max(1) as usize);
    let mut attributes = LayerAttributes {
        layer_position: Vec2(x0, y0),
        software_name: Some(text("cherenkov")),
        ..Default::default()
    };
    for (key, value) in metadata {
        attributes
            .other
            .insert(text(key), AttributeValue::Text(text(value)));
    }
    if gamut != Gamut::Srgb {
        attributes
            .other
            .insert(text("gamut"), AttributeValue::Text(text(gamut.name())));
    }
    let width = image.width as usize;
    let pixels = &image.pixels;
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let [r, g, b] = gamut.convert(pixels[p.y() * width + p.x()]);
        (r, g, b)
    });
    let layer = Layer::new(
        (width, image.height as usize),
        attributes,
        Encoding::SMALL_LOSSLESS,
        channels,
    );
    let display = IntegerBounds::new((0, 0), full);
    let mut image_attributes = ImageAttributes::new(display);
    if gamut != Gamut::Srgb {
        let [r, g, b, w] = gamut.chromaticities().map(|[x, y]| Vec2(x, y));
        image_attributes.chromaticities = Some(Chromaticities {
            red: r,
            green: g,
            blue: b,
            white: w,
        });
    }
    let exr_image = exr::image::Image::new(image_attributes, layer);
    write_atomically(path, |file| {
        exr_image
            .write()
            .to_buffered(BufWriter::new(file))
            .map_err(|e| format!("writing EXR: {e}"))
    })
}

/// Reads an RGB EXR (half or float samples) with its data window and display window.
pub fn read_exr_window(path: &Path) -> Result<ExrImage, String> {
    let read = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .rgb_channels(
            |size: Vec2<usize>, _| (size.width(), vec![[0.0f32; 3]; size.area()]),
            |(w, px): &mut (usize, Vec<[f32; 3]>), p: Vec2<usize>, (r, g, b): (f32, f32, f32)| {
                px[p.y() * *w + p.x()] = [r, g, b];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let layer = &read.layer_data;
    let (_, pixels) = &layer.channel_data.pixels;
    let display = read.attributes.display_window;
    let pos = layer.attributes.layer_position;
    let image = Image {
        width: layer.size.width() as u32,
        height: layer.size.height() as u32,
        pixels: pixels.clone(),
    };
    Ok(ExrImage {
        image,
        x0: pos.x() - display.position.x(),
        y0: pos.y() - display.position.y(),
        display: (display.size.width() as u32, display.size.height() as u32),
    })
}

/// Reads an RGB EXR (half or float samples): the pixels of its data window.
pub fn read_exr(path: &Path) -> Result<Image, String> {
    read_exr_window(path).map(|e| e.image)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("cherenkov-film-exr-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    fn gradient(w: u32, h: u32) -> Image {
        let mut img = Image::new(w, h);
        for y in 0..h {
            for x in 0..w {
                img.pixels[(y * w + x) as usize] = [x as f32 * 0.37, y as f32 + 1e-3, 1.0 / 3.0];
            }
        }
        img
    }

    #[test]
    fn float_roundtrip_is_exact_with_window() {
        let img = gradient(5, 3);
        let path = scratch("crop.exr");
        let meta = [
            ("scene", "cornell".to_string()),
            ("samples", "64".to_string()),
        ];
        write_exr_window(&path, &img, (2, 4), (10, 8), &meta).unwrap();
        let back = read_exr_window(&path).unwrap();
        assert_eq!(back.image, img);
        assert_eq!((back.x0, back.y0, back.display), (2, 4, (10, 8)));
        write_exr(&path, &img, &[("note", "\u{3bb} in nm".to_string())]).unwrap();
        assert_eq!(read_exr(&path).unwrap(), img);
    }

    #[test]
    fn bad_images_and_files_are_errors() {
        let path = scratch("bad.exr");
        assert!(write_exr(&path, &Image::new(0, 0), &[]).is_err());
        let broken = Image {
            width: 2,
            height: 2,
            pixels: vec![[0.0; 3]],
        };
        assert!(write_exr(&path, &broken, &[]).is_err());
        std::fs::write(&path, b"not an exr").unwrap();
        assert!(read_exr(&path).is_err());
        assert!(read_exr(&scratch("missing.exr")).is_err());
    }
}
