//! The spectrum figure: d²N/(dx dλ) against wavelength on the left axis and the Cherenkov angle θ on a
//! right axis (the paper's figure 3, for any particle and medium), drawn with `plotters` as SVG or PNG,
//! whichever the file's extension names.
//!
//! Text is set in DejaVu Sans, bundled in `crates/cli/assets/fonts/` (its licence and origin beside it)
//! and rasterised by `ab_glyph`, so the figure looks the same on a machine without system fonts. The
//! SVG keeps its text as text; the PNG is an 8-bit RGB image written by the `png` crate.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::io::BufWriter;
use std::path::Path;
use std::sync::Once;

/// Size of the figure, pixels (SVG user units).
pub const SIZE: (u32, u32) = (960, 600);
/// The font every text of the figure is set in.
const FONT: &str = "sans-serif";
/// DejaVu Sans 2.37 (crates/cli/assets/fonts/README.md).
const DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
const BLUE: RGBColor = RGBColor(30, 80, 220);
const RED: RGBColor = RGBColor(210, 40, 40);
const GRID: RGBColor = RGBColor(225, 225, 225);

/// The curves to draw: wavelengths (nm), photons per cm per nm, and the angle (degrees, `None` below
/// threshold) at each.
pub struct Curves<'a> {
    /// Title line above the plot.
    pub title: &'a str,
    /// Sample wavelengths, increasing.
    pub wavelengths_nm: &'a [f64],
    /// d2N/(dx dlambda) at each wavelength, photons per cm per nm.
    pub photons_per_cm_per_nm: &'a [f64],
    /// The Cherenkov angle at each wavelength, degrees.
    pub angle_deg: &'a [Option<f64>],
}

/// The formats the figure is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics, text as text.
    Svg,
    /// 8-bit RGB PNG.
    Png,
}

impl Format {
    /// The format `path`'s extension names (`.svg` or `.png`, any case).
    pub fn of(path: &Path) -> Result<Format, String> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        match ext.to_ascii_lowercase().as_str() {
            "svg" => Ok(Format::Svg),
            "png" => Ok(Format::Png),
            _ => Err(format!(
                "--plot {}: expected a .svg or .png file name",
                path.display()
            )),
        }
    }
}

/// Draws the curves and writes them to `path`, as SVG or PNG by its extension.
pub fn write(curves: &Curves<'_>, path: &Path) -> Result<(), String> {
    let format = Format::of(path)?;
    static FONT_ONCE: Once = Once::new();
    FONT_ONCE.call_once(|| {
        // The bundled bytes are a valid font (a unit test draws with them).
        let _ = register_font(FONT, FontStyle::Normal, DEJAVU_SANS);
    });
    match format {
        Format::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
                draw(&root, curves)?;
                root.present().map_err(|e| e.to_string())?;
            }
            std::fs::write(path, text).map_err(|e| format!("cannot create {}: {e}", path.display()))
        }
        Format::Png => {
            let mut rgb = vec![0u8; SIZE.0 as usize * SIZE.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
                draw(&root, curves)?;
                root.present().map_err(|e| e.to_string())?;
            }
            write_png(&rgb, path)
        }
    }
}

/// The lowest and highest of `values`, or `None` when there are none.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The axis ranges: wavelength, photons (from 0, with headroom) and angle (padded; 0-1 without light).
fn ranges(c: &Curves<'_>) -> ((f64, f64), (f64, f64), (f64, f64)) {
    let x = (
        c.wavelengths_nm[0],
        c.wavelengths_nm[c.wavelengths_nm.len() - 1],
    );
    let y_max = c.photons_per_cm_per_nm.iter().copied().fold(0.0, f64::max);
    let y = (0.0, if y_max > 0.0 { y_max * 1.08 } else { 1.0 });
    let a = match extent(c.angle_deg.iter().flatten().copied()) {
        None => (0.0, 1.0),
        Some((lo, hi)) => {
            let pad = ((hi - lo) * 0.1).max(0.05);
            ((lo - pad).max(0.0), hi + pad)
        }
    };
    (x, y, a)
}

/// The figure on `root`: axes with units, the photon spectrum (left axis) and the angle (right axis),
/// the angle broken where the particle is below threshold.
fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &Curves<'_>) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("cannot draw the plot: {e}");
    root.fill(&WHITE).map_err(err)?;
    let ((x0, x1), (y0, y1), (a0, a1)) = ranges(c);
    let mut chart = ChartBuilder::on(root)
        .caption(c.title, (FONT, 24))
        .margin(16)
        .x_label_area_size(56)
        .y_label_area_size(84)
        .right_y_label_area_size(84)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?
        .set_secondary_coord(x0..x1, a0..a1);
    chart
        .configure_mesh()
        .max_light_lines(0)
        .bold_line_style(GRID)
        .x_label_formatter(&|w| format!("{w:.0}"))
        .x_desc("wavelength λ (nm)")
        .y_desc("d²N/dx dλ (photons cm⁻¹ nm⁻¹)")
        .axis_desc_style((FONT, 20))
        .label_style((FONT, 16))
        .y_label_style((FONT, 16).into_font().color(&BLUE))
        .draw()
        .map_err(err)?;
    chart
        .configure_secondary_axes()
        .y_desc("Cherenkov angle θ (°)")
        .axis_desc_style((FONT, 20).into_font().color(&RED))
        .label_style((FONT, 16).into_font().color(&RED))
        .draw()
        .map_err(err)?;
    let spectrum = c
        .wavelengths_nm
        .iter()
        .copied()
        .zip(c.photons_per_cm_per_nm.iter().copied());
    chart
        .draw_series(LineSeries::new(spectrum, BLUE.stroke_width(3)))
        .map_err(err)?;
    // One line per run of wavelengths above threshold.
    let points: Vec<Option<(f64, f64)>> = c
        .wavelengths_nm
        .iter()
        .zip(c.angle_deg)
        .map(|(&w, a)| a.map(|a| (w, a)))
        .collect();
    for run in points.split(Option::is_none).filter(|r| !r.is_empty()) {
        chart
            .draw_secondary_series(LineSeries::new(
                run.iter().flatten().copied(),
                RED.stroke_width(3),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// Writes an 8-bit RGB image of [`SIZE`] to `path` as PNG.
fn write_png(rgb: &[u8], path: &Path) -> Result<(), String> {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), SIZE.0, SIZE.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let cannot = |e: png::EncodingError| format!("cannot write {}: {e}", path.display());
    let mut writer = encoder.write_header().map_err(cannot)?;
    writer.write_image_data(rgb).map_err(cannot)?;
    writer.finish().map_err(cannot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_chooses_the_format() {
        assert_eq!(Format::of(Path::new("a/fig.SVG")), Ok(Format::Svg));
        assert_eq!(Format::of(Path::new("fig.png")), Ok(Format::Png));
        assert!(Format::of(Path::new("fig.pdf"))
            .unwrap_err()
            .contains(".svg or .png"));
        assert!(Format::of(Path::new("fig")).is_err());
    }

    #[test]
    fn the_bundled_font_draws_greek_and_superscripts() {
        use ab_glyph::Font;
        let font = ab_glyph::FontRef::try_from_slice(DEJAVU_SANS).expect("a valid font");
        for ch in "λθ°²⁻¹MeV".chars() {
            assert_ne!(font.glyph_id(ch).0, 0, "no glyph for {ch}");
        }
    }

    #[test]
    fn ranges_cover_the_curves_and_survive_no_light() {
        let w = [300.0, 500.0, 700.0];
        let c = Curves {
            title: "t",
            wavelengths_nm: &w,
            photons_per_cm_per_nm: &[0.0, 0.0, 0.0],
            angle_deg: &[None, None, None],
        };
        assert_eq!(ranges(&c), ((300.0, 700.0), (0.0, 1.0), (0.0, 1.0)));
        let c = Curves {
            photons_per_cm_per_nm: &[1.0, 2.0, 0.5],
            angle_deg: &[None, Some(40.0), Some(41.0)],
            ..c
        };
        let (_, (_, y1), (a0, a1)) = ranges(&c);
        assert!(y1 > 2.0 && a0 < 40.0 && a1 > 41.0);
    }
}
