//! The film: per-pixel running sums in f64 over the crop window, resolved to an [`Image`].
//!
//! ```text
//! Film "rgb" "integer xresolution" [ 256 ] "integer yresolution" [ 256 ]
//!     "float cropwindow" [ 0.0625 0.4375 0.625 1.0 ]
//! ```
//!
//! Each pixel keeps the filter-weighted sum of linear-sRGB samples, the sum of the weights, and a
//! separate unweighted splat sum (photons, light tracing). Samples are importance-sampled from the
//! filter (see [`crate::filter`]), so every sample belongs to exactly one pixel and disjoint rows can be
//! filled in parallel. Sums are fixed-point integers ([`PixelSum`]: each sample rounded once to a
//! multiple of 2^-64, then added exactly), so a render split over threads, processes or machines and
//! merged in any order resolves to the same bits as one uninterrupted render.

use crate::image::Image;
use cherenkov_scene::description::FilmDesc;

/// Half-open pixel rectangle [x0, x1) x [y0, y1) in full-image pixel coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PixelBounds {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelBounds {
    /// pbrt's pixel bounds of a crop window [x0 x1 y0 y1] (NDC, y down): ceil(NDC * resolution) on
    /// both ends, after sorting and clamping the window to [0, 1] as pbrt does.
    pub fn from_crop(x_resolution: u32, y_resolution: u32, crop: [f32; 4]) -> PixelBounds {
        let c = |v: f32| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
        let (ax, bx) = (c(crop[0]), c(crop[1]));
        let (ay, by) = (c(crop[2]), c(crop[3]));
        let (cx0, cx1) = (ax.min(bx), ax.max(bx));
        let (cy0, cy1) = (ay.min(by), ay.max(by));
        // In f32, as pbrt computes it: 5 * 0.2f rounds to exactly 1, so its ceiling is 1, not 2.
        let px = |v: f32, res: u32| (res as f32 * v).ceil() as u32;
        PixelBounds {
            x0: px(cx0, x_resolution),
            x1: px(cx1, x_resolution),
            y0: px(cy0, y_resolution),
            y1: px(cy1, y_resolution),
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.x1.saturating_sub(self.x0)
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.y1.saturating_sub(self.y0)
    }

    /// Number of pixels.
    pub fn area(&self) -> usize {
        self.width() as usize * self.height() as usize
    }

    /// True if pixel (x, y) lies inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x0 && x < self.x1 && y >= self.y0 && y < self.y1
    }

    /// Row-major index of absolute pixel (x, y) within these bounds, if inside.
    #[inline]
    pub fn index_of(&self, x: u32, y: u32) -> Option<usize> {
        if !self.contains(x, y) {
            return None;
        }
        Some((y - self.y0) as usize * self.width() as usize + (x - self.x0) as usize)
    }
}

/// Binary digits after the point of the fixed-point sums: a sum of `n` holds the value n * 2^-64.
pub const FIXED_FRACTION_BITS: u32 = 64;

/// Largest magnitude one sample (weight * value), weight or splat may have; larger ones are
/// rejected like non-finite ones. 2^40 in fixed point is 2^104, so 2^23 such samples (8 million)
/// still fit an i128 sum.
pub const MAX_SAMPLE_MAGNITUDE: f64 = (1u64 << 40) as f64;

/// 2^FIXED_FRACTION_BITS as an f64 (exact).
const FIXED_ONE: f64 = (1u128 << FIXED_FRACTION_BITS) as f64;

/// A value in [-MAX_SAMPLE_MAGNITUDE, MAX_SAMPLE_MAGNITUDE] to fixed point: `(v * 2^64).round()`
/// (nearest, ties away from zero). Computed on the magnitude as floor(|v|) * 2^64 plus the rounded
/// fraction, both exact in f64 and converted by single machine instructions (a float-to-i128 cast is
/// a slow library call).
#[inline]
pub(crate) fn to_fixed(v: f64) -> Option<i128> {
    let a = v.abs();
    if a.is_nan() || a > MAX_SAMPLE_MAGNITUDE {
        return None;
    }
    let whole = a.floor();
    // a - floor(a) is exact for a >= 0, and so is its product with 2^64; the result is in [0, 2^64].
    let frac = ((a - whole) * FIXED_ONE).round();
    let mag = ((whole as u64 as i128) << FIXED_FRACTION_BITS) + frac as u128 as i128;
    Some(if v.is_sign_negative() { -mag } else { mag })
}

/// A fixed-point sum back to f64 (rounded to nearest).
#[inline]
pub fn fixed_to_f64(v: i128) -> f64 {
    v as f64 / FIXED_ONE
}

/// The running sums of one pixel, in fixed point with [`FIXED_FRACTION_BITS`] fraction bits.
///
/// Each sample is rounded once to a multiple of 2^-64 and the sums are integers, so addition is
/// associative: a render split into any pieces and merged in any order has the very same bits as one
/// uninterrupted render. Sums add with wrapping arithmetic (still associative), so an intermediate
/// overflow is harmless as long as the final sum fits, which [`MAX_SAMPLE_MAGNITUDE`] guarantees for
/// 2^23 samples at the largest magnitude.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct PixelSum {
    /// Sum of weight * rgb, in units of 2^-FIXED_FRACTION_BITS.
    pub rgb: [i128; 3],
    /// Sum of weights, in units of 2^-FIXED_FRACTION_BITS.
    pub weight: i128,
    /// Unweighted splat sum, in units of 2^-FIXED_FRACTION_BITS.
    pub splat: [i128; 3],
}

impl PixelSum {
    #[inline]
    fn add_sample(&mut self, rgb: [f32; 3], weight: f32) -> bool {
        let w = f64::from(weight);
        // f32 * f32 is exact in f64, so each term is rounded once, by to_fixed.
        let (Some(r), Some(g), Some(b), Some(wf)) = (
            to_fixed(w * f64::from(rgb[0])),
            to_fixed(w * f64::from(rgb[1])),
            to_fixed(w * f64::from(rgb[2])),
            to_fixed(w),
        ) else {
            return false;
        };
        for (sum, v) in self.rgb.iter_mut().zip([r, g, b]) {
            *sum = sum.wrapping_add(v);
        }
        self.weight = self.weight.wrapping_add(wf);
        true
    }

    #[inline]
    fn add_splat(&mut self, rgb: [f32; 3]) -> bool {
        let (Some(r), Some(g), Some(b)) = (
            to_fixed(f64::from(rgb[0])),
            to_fixed(f64::from(rgb[1])),
            to_fixed(f64::from(rgb[2])),
        ) else {
            return false;
        };
        for (sum, v) in self.splat.iter_mut().zip([r, g, b]) {
            *sum = sum.wrapping_add(v);
        }
        true
    }

    fn merge(&mut self, o: &PixelSum) {
        for c in 0..3 {
            self.rgb[c] = self.rgb[c].wrapping_add(o.rgb[c]);
            self.splat[c] = self.splat[c].wrapping_add(o.splat[c]);
        }
        self.weight = self.weight.wrapping_add(o.weight);
    }

    /// The weighted sum of each channel as f64.
    pub fn rgb_f64(&self) -> [f64; 3] {
        self.rgb.map(fixed_to_f64)
    }

    /// The sum of weights as f64.
    pub fn weight_f64(&self) -> f64 {
        fixed_to_f64(self.weight)
    }

    /// The splat sum of each channel as f64.
    pub fn splat_f64(&self) -> [f64; 3] {
        self.splat.map(fixed_to_f64)
    }

    /// sum / weight + splat * splat_scale, with anything non-finite (or a zero weight) giving 0.
    fn resolve(&self, splat_scale: f64) -> [f32; 3] {
        let weight = self.weight_f64();
        let (rgb, splat) = (self.rgb_f64(), self.splat_f64());
        std::array::from_fn(|c| {
            let mut v = if self.weight != 0 {
                rgb[c] / weight
            } else {
                0.0
            };
            if !v.is_finite() {
                v = 0.0;
            }
            let s = splat[c] * splat_scale;
            if s.is_finite() {
                v += s;
            }
            let v = v as f32;
            if v.is_finite() {
                v
            } else {
                0.0
            }
        })
    }
}

/// Accumulates samples for the pixels of a crop window.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    full: (u32, u32),
    bounds: PixelBounds,
    pixels: Vec<PixelSum>,
    /// Rejected (non-finite) samples, per row of the crop window.
    rejected: Vec<u64>,
}

impl Film {
    /// A film for the scene's resolution and crop window.
    pub fn new(film: &FilmDesc) -> Film {
        let bounds = PixelBounds::from_crop(film.x_resolution, film.y_resolution, film.crop_window);
        Film::with_bounds((film.x_resolution, film.y_resolution), bounds)
    }

    /// A film of full resolution `full` holding the pixels of `bounds` (clipped to the image).
    pub fn with_bounds(full: (u32, u32), bounds: PixelBounds) -> Film {
        let bounds = PixelBounds {
            x0: bounds.x0.min(full.0),
            y0: bounds.y0.min(full.1),
            x1: bounds.x1.min(full.0).max(bounds.x0.min(full.0)),
            y1: bounds.y1.min(full.1).max(bounds.y0.min(full.1)),
        };
        Film {
            full,
            bounds,
            pixels: vec![PixelSum::default(); bounds.area()],
            rejected: vec![0; bounds.height() as usize],
        }
    }

    /// The pixels this film holds.
    pub fn bounds(&self) -> PixelBounds {
        self.bounds
    }

    /// Resolution of the whole image (the crop window is part of it).
    pub fn full_resolution(&self) -> (u32, u32) {
        self.full
    }

    #[inline]
    fn index(&self, x: u32, y: u32) -> Option<usize> {
        self.bounds.index_of(x, y)
    }

    /// Adds a filter-weighted sample to pixel (x, y) (absolute coordinates). Samples with a
    /// non-finite value or weight are dropped and counted; pixels outside the bounds are ignored.
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, rgb: [f32; 3], weight: f32) {
        add_to(
            self.bounds,
            &mut self.pixels,
            &mut self.rejected,
            x,
            y,
            |p| p.add_sample(rgb, weight),
        );
    }

    /// Adds an unweighted splat to pixel (x, y); non-finite splats are dropped and counted.
    #[inline]
    pub fn add_splat(&mut self, x: u32, y: u32, rgb: [f32; 3]) {
        add_to(
            self.bounds,
            &mut self.pixels,
            &mut self.rejected,
            x,
            y,
            |p| p.add_splat(rgb),
        );
    }

    /// Adds another film's sums pixel by pixel, in a fixed order (so merging is deterministic). Films
    /// of the same bounds merge exactly; otherwise only the pixels both films hold are added, and the
    /// other film's rejected count is added whole.
    pub fn merge(&mut self, other: &Film) {
        if other.bounds == self.bounds {
            for (a, b) in self.pixels.iter_mut().zip(&other.pixels) {
                a.merge(b);
            }
            for (a, b) in self.rejected.iter_mut().zip(&other.rejected) {
                *a += b;
            }
            return;
        }
        for y in self.bounds.y0.max(other.bounds.y0)..self.bounds.y1.min(other.bounds.y1) {
            for x in self.bounds.x0.max(other.bounds.x0)..self.bounds.x1.min(other.bounds.x1) {
                if let (Some(i), Some(j)) = (self.index(x, y), other.index(x, y)) {
                    let o = other.pixels[j];
                    self.pixels[i].merge(&o);
                }
            }
        }
        if let Some(r) = self.rejected.first_mut() {
            *r += other.rejected_samples();
        }
    }

    /// As [`Film::merge`], but refuses films of a different resolution or bounds.
    pub fn try_merge(&mut self, other: &Film) -> Result<(), String> {
        if other.bounds != self.bounds || other.full != self.full {
            return Err(format!(
                "cannot merge films of different extents: {:?} {:?} vs {:?} {:?}",
                self.full, self.bounds, other.full, other.bounds
            ));
        }
        self.merge(other);
        Ok(())
    }

    /// The resolved crop-sized image: weighted mean plus `splat_scale` times the splat sum.
    /// Never contains NaN or infinity (a pixel without weight resolves to its splat alone).
    pub fn image(&self, splat_scale: f64) -> Image {
        Image {
            width: self.bounds.width(),
            height: self.bounds.height(),
            pixels: self.pixels.iter().map(|p| p.resolve(splat_scale)).collect(),
        }
    }

    /// Number of samples and splats dropped for being non-finite.
    pub fn rejected_samples(&self) -> u64 {
        self.rejected.iter().sum()
    }

    /// The raw sums, row by row over the bounds (for checkpoints and partial renders).
    pub fn sums(&self) -> &[PixelSum] {
        &self.pixels
    }

    /// Rebuilds a film from raw sums (as [`Film::sums`] returned them) and a rejected count.
    pub fn from_sums(
        full: (u32, u32),
        bounds: PixelBounds,
        sums: Vec<PixelSum>,
        rejected: u64,
    ) -> Result<Film, String> {
        let mut film = Film::with_bounds(full, bounds);
        if film.bounds != bounds || sums.len() != film.pixels.len() {
            return Err(format!(
                "{} sums do not fit bounds {bounds:?} of a {}x{} image",
                sums.len(),
                full.0,
                full.1
            ));
        }
        film.pixels = sums;
        if let Some(r) = film.rejected.first_mut() {
            *r = rejected;
        }
        Ok(film)
    }

    /// Splits the film into disjoint bands of `rows_per_band` rows (the last may be shorter), in
    /// top-to-bottom order, so that bands can be filled in parallel; a zero band height means 1.
    pub fn rows_mut(&mut self, rows_per_band: u32) -> Vec<FilmRows<'_>> {
        let rows = rows_per_band.max(1) as usize;
        let width = self.bounds.width() as usize;
        let bounds = self.bounds;
        let chunk = (rows * width).max(1);
        self.pixels
            .chunks_mut(chunk)
            .zip(self.rejected.chunks_mut(rows))
            .enumerate()
            .map(|(k, (pixels, rejected))| {
                let y0 = bounds.y0 + (k * rows) as u32;
                FilmRows {
                    bounds: PixelBounds {
                        x0: bounds.x0,
                        x1: bounds.x1,
                        y0,
                        y1: y0 + rejected.len() as u32,
                    },
                    pixels,
                    rejected,
                }
            })
            .collect()
    }
}

/// Applies `add` to pixel (x, y) of `pixels` (laid out over `bounds`); a refused value (non-finite)
/// is counted in its row's `rejected`. Pixels outside `bounds` are ignored.
#[inline]
fn add_to(
    bounds: PixelBounds,
    pixels: &mut [PixelSum],
    rejected: &mut [u64],
    x: u32,
    y: u32,
    add: impl FnOnce(&mut PixelSum) -> bool,
) {
    if let Some(i) = bounds.index_of(x, y) {
        if !add(&mut pixels[i]) {
            rejected[(y - bounds.y0) as usize] += 1;
        }
    }
}

/// A band of whole rows of a [`Film`], borrowed mutably so bands can be filled on different threads.
#[derive(Debug)]
pub struct FilmRows<'a> {
    bounds: PixelBounds,
    pixels: &'a mut [PixelSum],
    rejected: &'a mut [u64],
}

impl FilmRows<'_> {
    /// The pixels of this band (absolute coordinates).
    pub fn bounds(&self) -> PixelBounds {
        self.bounds
    }

    /// As [`Film::add_sample`]; pixels outside this band are ignored.
    #[inline]
    pub fn add_sample(&mut self, x: u32, y: u32, rgb: [f32; 3], weight: f32) {
        add_to(self.bounds, self.pixels, self.rejected, x, y, |p| {
            p.add_sample(rgb, weight)
        });
    }

    /// As [`Film::add_splat`]; pixels outside this band are ignored.
    #[inline]
    pub fn add_splat(&mut self, x: u32, y: u32, rgb: [f32; 3]) {
        add_to(self.bounds, self.pixels, self.rejected, x, y, |p| {
            p.add_splat(rgb)
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_scene::description::Loc;

    fn desc(x: u32, y: u32, crop: [f32; 4]) -> FilmDesc {
        FilmDesc {
            x_resolution: x,
            y_resolution: y,
            crop_window: crop,
            filename: None,
            time: None,
            loc: Loc::default(),
        }
    }

    #[test]
    fn crop_window_rounds_like_pbrt() {
        // The reference crop render: EXR data window 16..111 x 160..255.
        let b = PixelBounds::from_crop(256, 256, [0.0625, 0.4375, 0.625, 1.0]);
        assert_eq!(
            b,
            PixelBounds {
                x0: 16,
                x1: 112,
                y0: 160,
                y1: 256
            }
        );
        // ceil on both ends: 0.1 * 25 = 2.5 -> 3, 0.5 * 25 = 12.5 -> 13.
        let b = PixelBounds::from_crop(25, 10, [0.5, 0.1, 0.0, 0.33]);
        assert_eq!((b.x0, b.x1, b.y0, b.y1), (3, 13, 0, 4));
        let b = PixelBounds::from_crop(10, 10, [-1.0, 2.0, f32::NAN, 1.0]);
        assert_eq!((b.x0, b.x1, b.y0, b.y1), (0, 10, 0, 10));
        let f = Film::new(&desc(256, 256, [0.0625, 0.4375, 0.625, 1.0]));
        assert_eq!(f.image(0.0).width, 96);
        assert_eq!(f.full_resolution(), (256, 256));
    }

    #[test]
    fn resolves_weighted_means_and_splats() {
        let mut f = Film::new(&desc(4, 3, [0.0, 1.0, 0.0, 1.0]));
        f.add_sample(1, 2, [1.0, 2.0, 3.0], 1.0);
        f.add_sample(1, 2, [3.0, 2.0, 1.0], 3.0);
        f.add_sample(1, 2, [f32::NAN, 0.0, 0.0], 1.0);
        f.add_sample(0, 0, [1.0, 1.0, 1.0], f32::INFINITY);
        f.add_splat(3, 0, [f32::INFINITY, 0.0, 0.0]);
        f.add_splat(3, 0, [4.0, 0.0, 2.0]);
        f.add_sample(9, 9, [1.0; 3], 1.0); // outside: ignored
        assert_eq!(f.rejected_samples(), 3);
        let img = f.image(0.5);
        assert_eq!(img.get(1, 2), Some([2.5, 2.0, 1.5]));
        assert_eq!(img.get(3, 0), Some([2.0, 0.0, 1.0]));
        assert_eq!(img.get(0, 0), Some([0.0; 3]));
    }

    #[test]
    fn resolved_image_is_always_finite() {
        let mut f = Film::new(&desc(2, 1, [0.0, 1.0, 0.0, 1.0]));
        f.add_sample(0, 0, [f32::MAX, f32::MAX, 1.0], 1.0);
        f.add_sample(0, 0, [1.0, 1.0, 1.0], -1.0); // weight sums to 0
        f.add_splat(1, 0, [f32::MAX; 3]);
        let img = f.image(1e300);
        assert!(img.pixels.iter().flatten().all(|v| v.is_finite()));
    }

    #[test]
    fn rows_fill_like_the_whole_film_and_merge_is_exact() {
        let d = desc(7, 5, [0.0, 1.0, 0.2, 1.0]);
        let mut whole = Film::new(&d);
        let mut banded = Film::new(&d);
        assert_eq!(whole.bounds().y0, 1);
        let value = |x: u32, y: u32| [x as f32 * 0.1, y as f32, 1.0 / (1 + x + y) as f32];
        for y in 1..5 {
            for x in 0..7 {
                whole.add_sample(x, y, value(x, y), 0.5);
            }
        }
        let mut bands = banded.rows_mut(3);
        assert_eq!(bands.len(), 2);
        assert_eq!(bands[1].bounds().y0, 4);
        for band in bands.iter_mut() {
            let b = band.bounds();
            for y in b.y0..b.y1 {
                for x in b.x0..b.x1 {
                    band.add_sample(x, y, value(x, y), 0.5);
                }
            }
            band.add_sample(0, 0, [f32::NAN; 3], 1.0); // row 0 is outside the crop
            band.add_splat(0, b.y0, [f32::NAN; 3]);
        }
        drop(bands);
        assert_eq!(banded.rejected_samples(), 2);
        assert_eq!(whole.image(1.0), banded.image(1.0));
        let mut sum = whole.clone();
        sum.try_merge(&banded).unwrap();
        assert_eq!(sum.sums()[3].weight_f64(), 1.0);
        assert_eq!(sum.image(1.0), whole.image(1.0));
        assert_eq!(sum.rejected_samples(), 2);
        let mut other = Film::new(&desc(7, 5, [0.0, 1.0, 0.0, 1.0]));
        assert!(sum.try_merge(&other).is_err());
        // Different bounds: only the shared pixels are added.
        other.add_sample(2, 0, [5.0; 3], 1.0);
        other.add_sample(2, 1, [5.0; 3], 1.0);
        let mut partial = whole.clone();
        partial.merge(&other);
        assert_eq!(partial.sums()[2].weight_f64(), 1.5);
        assert_eq!(partial.sums()[3], whole.sums()[3]);
        let rebuilt = Film::from_sums(
            sum.full_resolution(),
            sum.bounds(),
            sum.sums().to_vec(),
            sum.rejected_samples(),
        )
        .unwrap();
        assert_eq!(rebuilt.image(1.0), sum.image(1.0));
        assert_eq!(rebuilt.rejected_samples(), 2);
        assert!(Film::from_sums((7, 5), sum.bounds(), vec![], 0).is_err());
    }

    #[test]
    fn sums_are_exact_whatever_the_split_and_merge_order() {
        let d = desc(3, 2, [0.0, 1.0, 0.0, 1.0]);
        // Values spanning many binary orders, whose f64 sum depends on the order of additions.
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            let m = (rng >> 40) as f32 / (1u64 << 24) as f32;
            m * 2f32.powi((rng % 40) as i32 - 20)
        };
        let samples: Vec<[f32; 3]> = (0..600).map(|_| [next(), next(), next()]).collect();
        let fill = |range: std::ops::Range<usize>| {
            let mut f = Film::new(&d);
            for (i, s) in samples[range.clone()].iter().enumerate() {
                let k = range.start + i;
                f.add_sample((k % 3) as u32, (k / 3 % 2) as u32, *s, 1.0);
                f.add_splat((k % 3) as u32, 0, *s);
            }
            f
        };
        let whole = fill(0..600);
        for cuts in [
            vec![0, 600],
            vec![0, 1, 600],
            vec![0, 200, 400, 600],
            vec![0, 7, 8, 333, 599, 600],
        ] {
            let parts: Vec<Film> = cuts.windows(2).map(|c| fill(c[0]..c[1])).collect();
            let mut forward = Film::new(&d);
            for p in &parts {
                forward.try_merge(p).unwrap();
            }
            let mut backward = Film::new(&d);
            for p in parts.iter().rev() {
                backward.try_merge(p).unwrap();
            }
            assert_eq!(forward.sums(), whole.sums());
            assert_eq!(backward.sums(), whole.sums());
        }
        // The plain f64 sums of the same values do depend on the order: the test has teeth.
        let f64_sum =
            |it: &mut dyn Iterator<Item = &[f32; 3]>| it.fold(0.0f64, |a, s| a + f64::from(s[0]));
        assert_ne!(
            f64_sum(&mut samples.iter()).to_bits(),
            f64_sum(&mut samples.iter().rev()).to_bits()
        );
    }

    #[test]
    fn fast_fixed_point_conversion_equals_the_float_rounding() {
        // The same rounding through the slow float-to-i128 cast.
        let reference = |v: f64| (v * FIXED_ONE).round() as i128;
        let mut x = 0x1234_5678_9abc_def1u64;
        for i in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            // Random bit patterns within the accepted range, plus exact ties and tiny values.
            let v = match i % 4 {
                0 => f64::from_bits(x) % MAX_SAMPLE_MAGNITUDE,
                1 => (x >> 11) as f64 * 2f64.powi(-((x % 140) as i32)) * 0.5,
                2 => ((x % 1000) as f64 - 499.5) / FIXED_ONE,
                _ => -f64::from(f32::from_bits(x as u32 & 0x5fff_ffff)),
            };
            if v.is_finite() && v.abs() <= MAX_SAMPLE_MAGNITUDE {
                assert_eq!(to_fixed(v), Some(reference(v)), "{v:e}");
            } else {
                assert_eq!(to_fixed(v), None, "{v:e}");
            }
        }
        for v in [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            MAX_SAMPLE_MAGNITUDE,
            0.5 / FIXED_ONE,
        ] {
            assert_eq!(to_fixed(v), Some(reference(v)), "{v:e}");
        }
        for v in [
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            MAX_SAMPLE_MAGNITUDE * 1.0001,
        ] {
            assert_eq!(to_fixed(v), None);
        }
    }

    #[test]
    fn fixed_point_keeps_f32_samples_exactly_and_rejects_huge_ones() {
        let mut f = Film::new(&desc(2, 1, [0.0, 1.0, 0.0, 1.0]));
        let v = 1.234_567_8e-3f32;
        f.add_sample(0, 0, [v, 1e9, 1.0 / 3.0], 0.75);
        let s = f.sums()[0];
        assert_eq!(s.rgb_f64()[0], f64::from(v) * 0.75);
        assert_eq!(s.rgb_f64()[1], 0.75e9);
        assert_eq!(s.weight_f64(), 0.75);
        f.add_sample(1, 0, [2e12, 0.0, 0.0], 1.0);
        f.add_splat(1, 0, [0.0, -3e12, 0.0]);
        assert_eq!(f.rejected_samples(), 2);
        assert_eq!(f.sums()[1], PixelSum::default());
        // Wrapping sums are associative: an intermediate overflow cancels out.
        let big = PixelSum {
            weight: i128::MAX,
            ..PixelSum::default()
        };
        let mut a = big;
        a.merge(&big);
        a.merge(&PixelSum {
            weight: -i128::MAX,
            ..PixelSum::default()
        });
        assert_eq!(a.weight, i128::MAX);
    }

    #[test]
    fn empty_film_is_harmless() {
        let mut f = Film::new(&desc(0, 0, [0.0, 1.0, 0.0, 1.0]));
        f.add_sample(0, 0, [1.0; 3], 1.0);
        assert!(f.rows_mut(4).is_empty());
        let img = f.image(1.0);
        assert_eq!((img.width, img.height, img.pixels.len()), (0, 0, 0));
    }
}
