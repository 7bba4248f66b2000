//! The spectrum plot: d2N/(dx dlambda) against wavelength on the left axis and the Cherenkov angle on a
//! right axis, drawn pixel by pixel into an RGB image and written as PNG (the paper's figure 3, for any
//! particle and medium).

use super::font::glyph;
use std::io::BufWriter;
use std::path::Path;

const WIDTH: usize = 960;
const HEIGHT: usize = 600;
const LEFT: usize = 110;
const RIGHT: usize = 110;
const TOP: usize = 70;
const BOTTOM: usize = 80;
const WHITE: [u8; 3] = [255, 255, 255];
const BLACK: [u8; 3] = [0, 0, 0];
const GRID: [u8; 3] = [225, 225, 225];
const BLUE: [u8; 3] = [30, 80, 220];
const RED: [u8; 3] = [210, 40, 40];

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

struct Canvas {
    pixels: Vec<u8>,
}

impl Canvas {
    fn new() -> Canvas {
        Canvas {
            pixels: WHITE
                .iter()
                .copied()
                .cycle()
                .take(WIDTH * HEIGHT * 3)
                .collect(),
        }
    }

    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if (0..WIDTH as i64).contains(&x) && (0..HEIGHT as i64).contains(&y) {
            let i = (y as usize * WIDTH + x as usize) * 3;
            self.pixels[i..i + 3].copy_from_slice(&c);
        }
    }

    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: [u8; 3]) {
        for y in y0.min(y1)..=y0.max(y1) {
            for x in x0.min(x1)..=x0.max(x1) {
                self.set(x, y, c);
            }
        }
    }

    /// A line `thickness` pixels wide, by stepping one pixel at a time along its longer extent.
    fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), thickness: i64, c: [u8; 3]) {
        let steps = (x1 - x0).abs().max((y1 - y0).abs()).ceil().max(1.0) as i64;
        for i in 0..=steps {
            let t = i as f64 / steps as f64;
            let (x, y) = (
                (x0 + (x1 - x0) * t).round() as i64,
                (y0 + (y1 - y0) * t).round() as i64,
            );
            let h = thickness / 2;
            self.rect(
                x - h,
                y - h,
                x - h + thickness - 1,
                y - h + thickness - 1,
                c,
            );
        }
    }

    /// Text with its top-left corner at (x, y), each font pixel drawn as `scale` x `scale`.
    fn text(&mut self, x: i64, y: i64, s: &str, scale: i64, c: [u8; 3]) {
        for (k, ch) in s.chars().enumerate() {
            let Some(g) = glyph(ch) else { continue };
            let ox = x + k as i64 * 6 * scale;
            for (row, bits) in g.iter().enumerate() {
                for col in 0..5 {
                    if bits & (1 << (4 - col)) != 0 {
                        let (px, py) = (ox + col * scale, y + row as i64 * scale);
                        self.rect(px, py, px + scale - 1, py + scale - 1, c);
                    }
                }
            }
        }
    }
}

/// The width in pixels of `s` drawn at `scale`.
fn text_width(s: &str, scale: i64) -> i64 {
    s.chars().count() as i64 * 6 * scale - scale
}

/// About `target` round tick values (1, 2 or 5 times a power of ten) covering [lo, hi].
fn ticks(lo: f64, hi: f64, target: usize) -> (f64, f64, f64) {
    let span = (hi - lo).max(1e-12);
    let raw = span / target as f64;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p);
    ((lo / step).floor() * step, (hi / step).ceil() * step, step)
}

/// A tick label with as many decimals as the step needs.
fn label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    format!("{v:.decimals$}")
}

/// Draws the curves and writes them to `path` as an 8-bit RGB PNG.
pub fn write_png(curves: &Curves<'_>, path: &Path) -> Result<(), String> {
    let mut c = Canvas::new();
    let (x_lo, x_hi) = (
        curves.wavelengths_nm[0],
        curves.wavelengths_nm[curves.wavelengths_nm.len() - 1],
    );
    let y_max = curves
        .photons_per_cm_per_nm
        .iter()
        .copied()
        .fold(0.0, f64::max);
    let (_, y_top, y_step) = ticks(0.0, if y_max > 0.0 { y_max } else { 1.0 }, 6);
    let angles: Vec<f64> = curves.angle_deg.iter().flatten().copied().collect();
    let (a_min, a_max) = angles
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (a_lo, a_hi, a_step) = if angles.is_empty() {
        (0.0, 1.0, 0.2)
    } else {
        let pad = ((a_max - a_min) * 0.1).max(0.05);
        ticks((a_min - pad).max(0.0), a_max + pad, 6)
    };
    let (px0, px1) = (LEFT as f64, (WIDTH - RIGHT) as f64);
    let (py0, py1) = ((HEIGHT - BOTTOM) as f64, TOP as f64);
    let sx = |w: f64| px0 + (w - x_lo) / (x_hi - x_lo) * (px1 - px0);
    let sy = |v: f64| py0 + v / y_top * (py1 - py0);
    let sa = |a: f64| py0 + (a - a_lo) / (a_hi - a_lo) * (py1 - py0);

    // Grid and ticks: wavelength below, photons left, angle right.
    let (xt_lo, xt_hi, x_step) = ticks(x_lo, x_hi, 8);
    let mut w = xt_lo;
    while w <= xt_hi + 1e-9 {
        if w >= x_lo - 1e-9 && w <= x_hi + 1e-9 {
            let x = sx(w);
            c.line((x, py0), (x, py1), 1, GRID);
            c.line((x, py0), (x, py0 + 8.0), 2, BLACK);
            let s = label(w, x_step);
            c.text(
                x as i64 - text_width(&s, 2) / 2,
                py0 as i64 + 14,
                &s,
                2,
                BLACK,
            );
        }
        w += x_step;
    }
    let mut v = 0.0;
    while v <= y_top + 1e-12 {
        let y = sy(v);
        c.line((px0, y), (px1, y), 1, GRID);
        c.line((px0 - 8.0, y), (px0, y), 2, BLUE);
        let s = label(v, y_step);
        c.text(
            px0 as i64 - 14 - text_width(&s, 2),
            y as i64 - 7,
            &s,
            2,
            BLUE,
        );
        v += y_step;
    }
    let mut a = a_lo;
    while a <= a_hi + 1e-9 && !angles.is_empty() {
        let y = sa(a);
        c.line((px1, y), (px1 + 8.0, y), 2, RED);
        c.text(px1 as i64 + 14, y as i64 - 7, &label(a, a_step), 2, RED);
        a += a_step;
    }
    c.line((px0, py0), (px1, py0), 2, BLACK);
    c.line((px0, py0), (px0, py1), 2, BLUE);
    c.line((px1, py0), (px1, py1), 2, RED);
    c.line((px0, py1), (px1, py1), 1, BLACK);

    // Curves.
    let pts = curves
        .wavelengths_nm
        .iter()
        .zip(curves.photons_per_cm_per_nm);
    let mut prev: Option<(f64, f64)> = None;
    for (&w, &n) in pts {
        let p = (sx(w), sy(n));
        if let Some(q) = prev {
            c.line(q, p, 3, BLUE);
        }
        prev = Some(p);
    }
    let mut prev: Option<(f64, f64)> = None;
    for (&w, a) in curves.wavelengths_nm.iter().zip(curves.angle_deg) {
        match a {
            Some(a) => {
                let p = (sx(w), sa(*a));
                if let Some(q) = prev {
                    c.line(q, p, 3, RED);
                }
                prev = Some(p);
            }
            None => prev = None,
        }
    }

    // Labels.
    c.text(LEFT as i64, 20, curves.title, 2, BLACK);
    c.text(LEFT as i64, TOP as i64 - 24, "PHOTONS/CM/NM", 2, BLUE);
    let right = "ANGLE (DEG)";
    c.text(
        (WIDTH - RIGHT) as i64 - text_width(right, 2),
        TOP as i64 - 24,
        right,
        2,
        RED,
    );
    let xl = "WAVELENGTH (NM)";
    c.text(
        (WIDTH as i64 - text_width(xl, 2)) / 2,
        (HEIGHT - BOTTOM) as i64 + 44,
        xl,
        2,
        BLACK,
    );

    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), WIDTH as u32, HEIGHT as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder
        .write_header()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    writer
        .write_image_data(&c.pixels)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    writer
        .finish()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover() {
        let (lo, hi, step) = ticks(300.0, 700.0, 8);
        assert_eq!((lo, hi, step), (300.0, 700.0, 50.0));
        let (lo, hi, step) = ticks(0.0, 2.37, 6);
        assert!(lo <= 0.0 && hi >= 2.37 && (step - 0.5).abs() < 1e-12);
        assert_eq!(label(0.5, 0.5), "0.5");
        assert_eq!(label(300.0, 50.0), "300");
    }
}
