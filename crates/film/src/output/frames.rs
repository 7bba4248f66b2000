//! The files of a transient render (docs/transient.md): for an output `DIR/t.EXT`, the steady image
//! `t.EXT`, one frame per time bin `t_0000.EXT`, `t_0001.EXT`, ..., the streak image `t_streak.EXT`
//! (one image row against time), and for PNG output an animated PNG `t_anim.png` of the frames.
//!
//! EXR frames hold each bin's share of the steady image (the frames add up to it); divide by the
//! bin width for radiance per ns. PNG frames, the animation and the PNG streak share one scale: the
//! 99.5th percentile of the frames' luminance maps to 1 (times 2^exposure), so the front is visible
//! however thin the bins are.

use super::atomic::write_atomically;
use super::gamut::Gamut;
use super::png_file::{into_gamut, to_srgb8};
use crate::film::Film;
use crate::image::Image;
use crate::transient::TransientFilm;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// `DIR/stem_suffix.ext` beside `path` (`DIR/stem.ext`).
pub fn sibling(path: &Path, suffix: &str, ext: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(|| "frame".into(), |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}_{suffix}.{ext}"))
}

/// The linear scale that maps the 99.5th percentile of the luminance over `frames` to 1 (1 when all
/// are black).
pub fn frames_scale(frames: &[Image]) -> f32 {
    let mut l: Vec<f32> = frames
        .iter()
        .flat_map(|f| f.pixels.iter())
        .map(|p| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2])
        .filter(|v| *v > 0.0 && v.is_finite())
        .collect();
    if l.is_empty() {
        return 1.0;
    }
    l.sort_by(|a, b| a.total_cmp(b));
    let p = l[((l.len() - 1) as f64 * 0.995) as usize];
    if p > 0.0 {
        1.0 / p
    } else {
        1.0
    }
}

/// Writes `frames` as an animated PNG (APNG, played in a loop at `fps` frames per second), each
/// pixel scaled by `scale` and encoded as 8-bit sRGB like [`super::png_file::write_png`].
pub fn write_apng(path: &Path, frames: &[Image], scale: f32, fps: u16) -> Result<(), String> {
    let Some(first) = frames.first() else {
        return Err(format!("{}: no frames", path.display()));
    };
    let (w, h) = (first.width, first.height);
    if w == 0
        || h == 0
        || frames
            .iter()
            .any(|f| (f.width, f.height) != (w, h) || !f.is_consistent())
    {
        return Err(format!(
            "{}: frames must be non-empty and of one size",
            path.display()
        ));
    }
    let err = |e: png::EncodingError| format!("writing {}: {e}", path.display());
    write_atomically(path, |file| {
        let mut encoder = png::Encoder::new(BufWriter::new(file), w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        encoder.set_animated(frames.len() as u32, 0).map_err(err)?;
        encoder.set_frame_delay(1, fps.max(1)).map_err(err)?;
        let mut writer = encoder.write_header().map_err(err)?;
        for f in frames {
            let bytes: Vec<u8> = f
                .pixels
                .iter()
                .flat_map(|p| into_gamut(p.map(|v| v * scale)).map(to_srgb8))
                .collect();
            writer.write_image_data(&bytes).map_err(err)?;
        }
        writer.finish().map_err(err)
    })
}

/// What [`write_transient`] wrote.
#[derive(Clone, Debug, Default)]
pub struct TransientFiles {
    /// Every file written, in order.
    pub paths: Vec<PathBuf>,
}

/// Writes the frames, the streak image of image row `streak_row` (absolute) and, for PNG, the
/// animation of `transient` beside `path` (the steady image itself is the caller's), with
/// `metadata` in each EXR.
pub fn write_transient(
    path: &Path,
    transient: &TransientFilm,
    film: &Film,
    streak_row: u32,
    exposure_stops: f32,
    metadata: &[(&str, String)],
    gamut: Gamut,
) -> Result<TransientFiles, String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let bins = transient.bins();
    let frames: Vec<Image> = (0..bins.count).map(|k| transient.frame(k, film)).collect();
    let streak = transient.streak(streak_row, film);
    let mut out = TransientFiles::default();
    let digits = (bins.count.max(1) as f64).log10().floor() as usize + 1;
    let digits = digits.max(4);
    if ext == "png" {
        let scale = frames_scale(&frames)
            * if exposure_stops.is_finite() {
                exposure_stops.exp2()
            } else {
                1.0
            };
        let stops = scale.log2();
        for (k, f) in frames.iter().enumerate() {
            let p = sibling(path, &format!("{k:0digits$}"), "png");
            super::png_file::write_png(&p, f, stops)?;
            out.paths.push(p);
        }
        let p = sibling(path, "streak", "png");
        super::png_file::write_png(&p, &streak, stops)?;
        out.paths.push(p);
        let p = sibling(path, "anim", "png");
        write_apng(&p, &frames, scale, 12)?;
        out.paths.push(p);
    } else {
        for (k, f) in frames.iter().enumerate() {
            let p = sibling(path, &format!("{k:0digits$}"), &ext);
            let mut meta: Vec<(&str, String)> = metadata.to_vec();
            meta.push(("timeStartNs", format!("{:?}", bins.bin_start(k as u32))));
            meta.push(("timeBinNs", format!("{:?}", bins.width_ns)));
            super::write_image_in(&p, f, exposure_stops, &meta, gamut)?;
            out.paths.push(p);
        }
        let p = sibling(path, "streak", &ext);
        let mut meta: Vec<(&str, String)> = metadata.to_vec();
        meta.push(("streakRow", streak_row.to_string()));
        meta.push(("timeStartNs", format!("{:?}", bins.start_ns)));
        meta.push(("timeBinNs", format!("{:?}", bins.width_ns)));
        super::write_image_in(&p, &streak, exposure_stops, &meta, gamut)?;
        out.paths.push(p);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::PixelBounds;
    use crate::transient::TimeBins;

    #[test]
    fn writes_frames_a_streak_and_an_animation() {
        let dir = std::env::temp_dir().join(format!("cherenkov-frames-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bounds = PixelBounds {
            x0: 0,
            y0: 0,
            x1: 3,
            y1: 2,
        };
        let mut film = Film::with_bounds((3, 2), bounds);
        let mut tf = TransientFilm::new(bounds, TimeBins::new(0.0, 1.0, 3).unwrap());
        for i in 0..6u32 {
            film.add_sample(i % 3, i / 3, [1.0; 3], 1.0);
            tf.add(i as usize, i % 3, [0.5, 0.25, 1.0]);
        }
        let png =
            write_transient(&dir.join("t.png"), &tf, &film, 1, 0.0, &[], Gamut::Srgb).unwrap();
        let names: Vec<String> = png
            .paths
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "t_0000.png",
                "t_0001.png",
                "t_0002.png",
                "t_streak.png",
                "t_anim.png"
            ]
        );
        // The animation decodes as three frames.
        let decoder = png::Decoder::new(std::io::BufReader::new(
            std::fs::File::open(dir.join("t_anim.png")).unwrap(),
        ));
        let reader = decoder.read_info().unwrap();
        assert_eq!(
            reader.info().animation_control().map(|a| a.num_frames),
            Some(3)
        );
        let exr =
            write_transient(&dir.join("t.exr"), &tf, &film, 1, 0.0, &[], Gamut::Srgb).unwrap();
        assert_eq!(exr.paths.len(), 4);
        let streak = crate::read_exr(&dir.join("t_streak.exr")).unwrap();
        assert_eq!((streak.width, streak.height), (3, 3));
        // Row 1's pixel x = 1 is in bin 1 (time runs down the streak image).
        assert_eq!(streak.get(1, 1), Some([0.5, 0.25, 1.0]));
        assert_eq!(streak.get(1, 0), Some([0.0; 3]));
        std::fs::remove_dir_all(&dir).ok();
    }
}
