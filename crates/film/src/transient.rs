//! The transient film: per pixel and time bin, the sums of linear-sRGB samples in the film's fixed
//! point (docs/transient.md).
//!
//! ```text
//! Film "rgb" "float timestart" [ 0 ] "float timebin" [ 0.05 ] "integer timebins" [ 64 ]
//!     "string timeunit" "ns"          # or "m": optical path length in metres (t = l / c)
//! ```
//!
//! A transient render adds one steady-state sample per pixel and iteration to the ordinary [`Film`]
//! (its weight sums are shared) and, beside it, the same estimate split over time bins here: bin k
//! holds the light that reached the sensor in [start + k width, start + (k + 1) width). Every value is
//! rounded once to a multiple of 2^-64 and added as an `i128`, as the film does, so transient shards,
//! checkpoints and threads merge bit-identically. Memory: 48 bytes per pixel and bin (three `i128`).

use crate::film::{fixed_to_f64, to_fixed, Film, PixelBounds};
use crate::image::Image;

/// The speed of light in vacuum, metres per nanosecond (exact).
pub const C_M_PER_NS: f64 = 0.299_792_458;

/// Time bins: `count` bins of `width_ns` from `start_ns`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeBins {
    /// Start of the first bin, ns.
    pub start_ns: f64,
    /// Width of a bin, ns (positive).
    pub width_ns: f64,
    /// Number of bins (at least 1).
    pub count: u32,
}

impl TimeBins {
    /// Bins checked for sense: a finite start, a positive finite width and 1 to 100000 bins.
    pub fn new(start_ns: f64, width_ns: f64, count: u32) -> Result<TimeBins, String> {
        if !start_ns.is_finite() {
            return Err(format!("time bins: start {start_ns} is not finite"));
        }
        if !(width_ns > 0.0 && width_ns.is_finite()) {
            return Err(format!("time bins: width {width_ns} ns must be positive"));
        }
        if count == 0 || count > MAX_TIME_BINS {
            return Err(format!(
                "time bins: {count} bins (expected 1 to {MAX_TIME_BINS})"
            ));
        }
        Ok(TimeBins {
            start_ns,
            width_ns,
            count,
        })
    }

    /// `count` bins covering [t0, t1) ns.
    pub fn over(t0: f64, t1: f64, count: u32) -> Result<TimeBins, String> {
        if t1.is_nan() || t0.is_nan() || t1 <= t0 {
            return Err(format!(
                "time range {t0}:{t1}: the end must be after the start"
            ));
        }
        TimeBins::new(t0, (t1 - t0) / count.max(1) as f64, count)
    }

    /// Bins given in optical path length (metres, as mitransient does): t = l / c.
    pub fn from_path_length_m(start_m: f64, width_m: f64, count: u32) -> Result<TimeBins, String> {
        TimeBins::new(start_m / C_M_PER_NS, width_m / C_M_PER_NS, count)
    }

    /// End of the last bin, ns.
    pub fn end_ns(&self) -> f64 {
        self.start_ns + self.width_ns * self.count as f64
    }

    /// Start of bin `k`, ns.
    pub fn bin_start(&self, k: u32) -> f64 {
        self.start_ns + self.width_ns * k as f64
    }

    /// The bin holding time `t` (ns), if any.
    #[inline]
    pub fn bin_of(&self, t: f64) -> Option<u32> {
        let x = (t - self.start_ns) / self.width_ns;
        (x >= 0.0 && x < self.count as f64).then(|| (x as u32).min(self.count - 1))
    }

    /// Calls `f(bin, fraction)` for every bin a box kernel of half-width `h` (ns) around `t` overlaps,
    /// with the fraction of the kernel inside it (the fractions of a kernel inside the range sum to
    /// one). `h <= 0` is a histogram: the whole weight to the bin of `t`.
    #[inline]
    pub fn spread(&self, t: f64, h: f64, mut f: impl FnMut(u32, f64)) {
        if h.is_nan() || h <= 0.0 {
            if let Some(k) = self.bin_of(t) {
                f(k, 1.0);
            }
            return;
        }
        let (a, b) = (
            (t - h - self.start_ns) / self.width_ns,
            (t + h - self.start_ns) / self.width_ns,
        );
        if !(b > 0.0 && a < self.count as f64) {
            return;
        }
        let k0 = a.max(0.0) as u32;
        let k1 = (b.ceil() as u32).min(self.count);
        let inv = 1.0 / (b - a);
        for k in k0..k1 {
            let lo = a.max(k as f64);
            let hi = b.min(k as f64 + 1.0);
            if hi > lo {
                f(k, (hi - lo) * inv);
            }
        }
    }

    /// The settings-text form: `start_ns,width_ns,count` with floats written to read back exactly.
    pub fn describe(&self) -> String {
        format!("{:?},{:?},{}", self.start_ns, self.width_ns, self.count)
    }
}

/// Most time bins a film may have.
pub const MAX_TIME_BINS: u32 = 100_000;

/// Most pixel-bins (pixels x bins) a transient render may hold: 2^27, at 80 bytes each while
/// rendering (48 in the film, 32 of per-iteration photon sums) about 10.7 GB.
pub const MAX_PIXEL_BINS: u64 = 1 << 27;

/// Refuses a transient film of `pixels` x `bins` beyond [`MAX_PIXEL_BINS`], before anything is
/// allocated.
pub fn check_transient_size(pixels: usize, bins: u32) -> Result<(), String> {
    let n = pixels as u64 * u64::from(bins);
    if n > MAX_PIXEL_BINS {
        return Err(format!(
            "{pixels} pixels x {bins} time bins = {n} pixel-bins exceed the limit of {MAX_PIXEL_BINS} \
             ({} GB while rendering, 80 bytes each); use fewer bins, a smaller image or a crop window",
            (n * 80) >> 30
        ));
    }
    Ok(())
}

/// The per-pixel, per-bin sums of a transient render over the pixels of a crop window.
#[derive(Clone, Debug, PartialEq)]
pub struct TransientFilm {
    bins: TimeBins,
    bounds: PixelBounds,
    /// Per pixel (row-major over the bounds), per bin: sum of rgb in units of 2^-64.
    sums: Vec<[i128; 3]>,
    rejected: u64,
}

impl TransientFilm {
    /// An empty transient film over `bounds`.
    pub fn new(bounds: PixelBounds, bins: TimeBins) -> TransientFilm {
        TransientFilm {
            bins,
            bounds,
            sums: vec![[0; 3]; bounds.area() * bins.count as usize],
            rejected: 0,
        }
    }

    /// Rebuilds a film from its sums ([`TransientFilm::sums`] order).
    pub fn from_sums(
        bounds: PixelBounds,
        bins: TimeBins,
        sums: Vec<[i128; 3]>,
        rejected: u64,
    ) -> Result<TransientFilm, String> {
        if sums.len() != bounds.area() * bins.count as usize {
            return Err(format!(
                "{} transient sums do not fit {} pixels x {} bins",
                sums.len(),
                bounds.area(),
                bins.count
            ));
        }
        Ok(TransientFilm {
            bins,
            bounds,
            sums,
            rejected,
        })
    }

    /// The time bins.
    pub fn bins(&self) -> TimeBins {
        self.bins
    }

    /// The pixels held.
    pub fn bounds(&self) -> PixelBounds {
        self.bounds
    }

    /// The sums, pixel by pixel (row-major over the bounds), bins of one pixel contiguous.
    pub fn sums(&self) -> &[[i128; 3]] {
        &self.sums
    }

    /// Values dropped for being non-finite or too large.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Bytes of sums per pixel and bin.
    pub const BYTES_PER_PIXEL_BIN: usize = 48;

    /// Adds `rgb` (one iteration's estimate of the light in `bin`) to pixel `i` (row-major index
    /// over the bounds). Non-finite or too large values are dropped and counted.
    #[inline]
    pub fn add(&mut self, i: usize, bin: u32, rgb: [f32; 3]) {
        let (Some(r), Some(g), Some(b)) = (
            to_fixed(f64::from(rgb[0])),
            to_fixed(f64::from(rgb[1])),
            to_fixed(f64::from(rgb[2])),
        ) else {
            self.rejected += 1;
            return;
        };
        if let Some(s) = self
            .sums
            .get_mut(i * self.bins.count as usize + bin as usize)
        {
            s[0] = s[0].wrapping_add(r);
            s[1] = s[1].wrapping_add(g);
            s[2] = s[2].wrapping_add(b);
        }
    }

    /// The sums to fill in place (pixel by pixel, bins of one pixel contiguous), for parallel
    /// writers; values go in with [`TransientFilm::add_into`].
    pub fn sums_mut(&mut self) -> &mut [[i128; 3]] {
        &mut self.sums
    }

    /// Adds `rgb` to one pixel-bin sum of [`TransientFilm::sums_mut`]; false (nothing added) if a
    /// value is non-finite or too large.
    #[inline]
    pub fn add_into(sum: &mut [i128; 3], rgb: [f32; 3]) -> bool {
        // Weight 1 is exact in f64: the same bits as converting rgb alone.
        Self::add_weighted_into(sum, rgb, 1.0)
    }

    /// Adds `weight * rgb` to one pixel-bin sum, each product exact in f64 and rounded once to the
    /// fixed point, as [`Film::add_sample`] weighs a sample; false (nothing added) if a value is
    /// non-finite or too large.
    #[inline]
    pub fn add_weighted_into(sum: &mut [i128; 3], rgb: [f32; 3], weight: f32) -> bool {
        let w = f64::from(weight);
        let (Some(r), Some(g), Some(b)) = (
            to_fixed(w * f64::from(rgb[0])),
            to_fixed(w * f64::from(rgb[1])),
            to_fixed(w * f64::from(rgb[2])),
        ) else {
            return false;
        };
        sum[0] = sum[0].wrapping_add(r);
        sum[1] = sum[1].wrapping_add(g);
        sum[2] = sum[2].wrapping_add(b);
        true
    }

    /// Counts `n` more rejected values.
    pub fn add_rejected(&mut self, n: u64) {
        self.rejected += n;
    }

    /// Adds another transient film of the same bounds and bins, exactly.
    pub fn try_merge(&mut self, other: &TransientFilm) -> Result<(), String> {
        if other.bounds != self.bounds || other.bins != self.bins {
            return Err(format!(
                "cannot merge transient films of different extents or time bins: {:?} {:?} vs {:?} {:?}",
                self.bounds, self.bins, other.bounds, other.bins
            ));
        }
        for (a, b) in self.sums.iter_mut().zip(&other.sums) {
            for c in 0..3 {
                a[c] = a[c].wrapping_add(b[c]);
            }
        }
        self.rejected += other.rejected;
        Ok(())
    }

    /// The image of bin `k`: each pixel's bin sum divided by its weight in `film` (the steady-state
    /// film of the same render), as [`Film::image`] resolves a pixel.
    pub fn frame(&self, k: u32, film: &Film) -> Image {
        let (w, h) = (self.bounds.width(), self.bounds.height());
        let weights = film.sums();
        let nb = self.bins.count as usize;
        let pixels = (0..self.bounds.area())
            .map(|i| {
                let wt = weights.get(i).map_or(0.0, |p| p.weight_f64());
                let s = self.sums[i * nb + k.min(self.bins.count - 1) as usize];
                std::array::from_fn(|c| {
                    let v = if wt != 0.0 {
                        fixed_to_f64(s[c]) / wt
                    } else {
                        0.0
                    };
                    let v = v as f32;
                    if v.is_finite() {
                        v
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        Image {
            width: w,
            height: h,
            pixels,
        }
    }

    /// The sum over all bins of pixel `i`, in fixed point (for checks against the steady film).
    pub fn pixel_total(&self, i: usize) -> [i128; 3] {
        let nb = self.bins.count as usize;
        let mut t = [0i128; 3];
        for s in &self.sums[i * nb..(i + 1) * nb] {
            for c in 0..3 {
                t[c] = t[c].wrapping_add(s[c]);
            }
        }
        t
    }

    /// The streak image of image row `y` (absolute): one row per bin (time running down), one
    /// column per pixel of the row, as femto-photography shows a scan line against time.
    pub fn streak(&self, y: u32, film: &Film) -> Image {
        let w = self.bounds.width();
        let mut out = Image::new(w, self.bins.count);
        if y < self.bounds.y0 || y >= self.bounds.y1 {
            return out;
        }
        let weights = film.sums();
        let nb = self.bins.count as usize;
        for x in 0..w as usize {
            let i = (y - self.bounds.y0) as usize * w as usize + x;
            let wt = weights.get(i).map_or(0.0, |p| p.weight_f64());
            for k in 0..nb {
                let s = self.sums[i * nb + k];
                out.pixels[k * w as usize + x] = std::array::from_fn(|c| {
                    let v = if wt != 0.0 {
                        (fixed_to_f64(s[c]) / wt) as f32
                    } else {
                        0.0
                    };
                    if v.is_finite() {
                        v
                    } else {
                        0.0
                    }
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_and_kernel_fractions() {
        let b = TimeBins::new(1.0, 0.5, 4).unwrap();
        assert_eq!(b.bin_of(0.99), None);
        assert_eq!(b.bin_of(1.0), Some(0));
        assert_eq!(b.bin_of(2.74), Some(3));
        assert_eq!(b.bin_of(3.0), None);
        let mut got = Vec::new();
        b.spread(1.5, 0.25, |k, f| got.push((k, f)));
        assert_eq!(got, vec![(0, 0.5), (1, 0.5)]);
        let mut total = 0.0;
        b.spread(2.1, 0.3, |_, f| total += f);
        assert!((total - 1.0).abs() < 1e-12);
        // Half the kernel before the first bin is lost.
        let mut total = 0.0;
        b.spread(1.0, 0.2, |_, f| total += f);
        assert!((total - 0.5).abs() < 1e-12);
        assert!(TimeBins::new(0.0, 0.0, 4).is_err());
        assert!(TimeBins::new(0.0, 1.0, 0).is_err());
        assert!(TimeBins::over(2.0, 1.0, 4).is_err());
        assert!(check_transient_size(1 << 20, 128).is_ok());
        assert!(check_transient_size(1920 * 1080, 100_000)
            .unwrap_err()
            .contains("exceed the limit"));
        let m = TimeBins::from_path_length_m(0.0, C_M_PER_NS, 2).unwrap();
        assert!((m.width_ns - 1.0).abs() < 1e-15);
    }

    #[test]
    fn transient_sums_merge_exactly() {
        let bounds = PixelBounds {
            x0: 0,
            y0: 0,
            x1: 2,
            y1: 1,
        };
        let bins = TimeBins::new(0.0, 1.0, 3).unwrap();
        let mut a = TransientFilm::new(bounds, bins);
        let mut b = TransientFilm::new(bounds, bins);
        let mut whole = TransientFilm::new(bounds, bins);
        for (k, v) in [1e-7f32, 3.5, 1e9, 0.1].iter().enumerate() {
            let (i, bin) = (k % 2, (k % 3) as u32);
            whole.add(i, bin, [*v, -v, 2.0 * v]);
            if k < 2 { &mut a } else { &mut b }.add(i, bin, [*v, -v, 2.0 * v]);
        }
        a.add(0, 0, [f32::NAN, 0.0, 0.0]);
        assert_eq!(a.rejected(), 1);
        let mut ab = b.clone();
        ab.try_merge(&a).unwrap();
        assert_eq!(ab.sums(), whole.sums());
        let other = TransientFilm::new(bounds, TimeBins::new(0.0, 2.0, 3).unwrap());
        assert!(ab.try_merge(&other).is_err());
    }

    #[test]
    fn a_weighted_bin_value_is_what_the_film_adds_for_a_weighted_sample() {
        let desc = cherenkov_scene::description::FilmDesc {
            x_resolution: 1,
            y_resolution: 1,
            crop_window: [0.0, 1.0, 0.0, 1.0],
            filename: None,
            time: None,
            loc: Default::default(),
        };
        let mut film = Film::new(&desc);
        let (rgb, w) = ([0.1f32, 3.0e-7, 12.5], 0.3f32);
        film.add_sample(0, 0, rgb, w);
        let mut sum = [0i128; 3];
        assert!(TransientFilm::add_weighted_into(&mut sum, rgb, w));
        assert_eq!(sum, film.sums()[0].rgb);
        assert!(!TransientFilm::add_weighted_into(
            &mut sum,
            [f32::INFINITY, 0.0, 0.0],
            1.0
        ));
    }
}
