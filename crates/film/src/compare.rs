//! Image comparison by block means: the metric the pbrt reference renders are documented with
//! (shared references README, `tools/blockerr.py`).
//!
//! Split both images into BxB blocks, take each block's mean per channel, and form
//! rel = |mean_a - mean_b| / mean_b; report the mean, median, 95th percentile and maximum over
//! blocks x channels. Blocks whose reference mean is at most `dark` times the mean of all reference
//! block means are skipped (1e-3, as in the script, which also skips blocks with a zero mean).
//! Partial blocks at the right and bottom edges are left out. The same is done on luminance
//! Y = 0.2126 R + 0.7152 G + 0.0722 B. Image-mean ratios are mean(a) / mean(b) over the blocks.

use crate::image::Image;

/// Dark-block threshold of `blockerr.py`, relative to the reference's mean block value.
pub const DARK_THRESHOLD: f64 = 1e-3;

/// Rec. 709 / sRGB luminance weights.
pub const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// Summary of relative errors over the compared blocks (NaN when no block qualified).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorStats {
    /// Mean relative error.
    pub mean: f64,
    /// Median (linear interpolation between order statistics, as numpy).
    pub median: f64,
    /// 95th percentile (as numpy's default).
    pub p95: f64,
    /// Largest relative error.
    pub max: f64,
    /// Number of values the statistics are over.
    pub count: usize,
    /// Mean of the test's block means over the reference's (all blocks, dark ones too).
    pub mean_ratio: f64,
}

/// Block-mean relative error of a test image against a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockError {
    /// Mean over blocks x RGB channels.
    pub mean: f64,
    /// Median over blocks x channels.
    pub median: f64,
    /// 95th percentile over blocks x channels.
    pub p95: f64,
    /// Maximum over blocks x channels.
    pub max: f64,
    /// Block x channel values used.
    pub count: usize,
    /// mean(a) / mean(b) over all channels.
    pub image_mean_ratio: f64,
    /// mean(a) / mean(b) per channel.
    pub channel_mean_ratios: [f64; 3],
    /// The same statistics on luminance.
    pub luminance: ErrorStats,
    /// False when the images differ in size (then only their common top-left part is compared).
    pub same_size: bool,
}

/// Block means of the common region, per channel, plus a luminance plane: (rgb means, luminance).
fn block_means(img: &Image, w: u32, h: u32, block: u32) -> (Vec<[f64; 3]>, Vec<f64>) {
    let (bw, bh) = (w / block, h / block);
    let mut rgb = vec![[0.0f64; 3]; bw as usize * bh as usize];
    let inv = 1.0 / (f64::from(block) * f64::from(block));
    for by in 0..bh {
        for bx in 0..bw {
            let mut s = [0.0f64; 3];
            for y in by * block..(by + 1) * block {
                let row = y as usize * img.width as usize;
                for x in bx * block..(bx + 1) * block {
                    let p = img.pixels[row + x as usize];
                    for c in 0..3 {
                        s[c] += f64::from(p[c]);
                    }
                }
            }
            rgb[(by * bw + bx) as usize] = s.map(|v| v * inv);
        }
    }
    let lum = rgb
        .iter()
        .map(|m| LUMINANCE[0] * m[0] + LUMINANCE[1] * m[1] + LUMINANCE[2] * m[2])
        .collect();
    (rgb, lum)
}

/// numpy's default percentile (linear interpolation) of sorted values.
fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q / 100.0;
    let i = h.floor() as usize;
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + (h - i as f64) * (sorted[j] - sorted[i])
}

fn ratio(a: f64, b: f64) -> f64 {
    if b != 0.0 {
        a / b
    } else {
        f64::NAN
    }
}

/// Statistics of |a - b| / b over pairs whose reference value exceeds `dark` times the mean of `b`.
fn stats(pairs: impl Iterator<Item = (f64, f64)> + Clone, dark: f64) -> ErrorStats {
    let (mut sa, mut sb, mut n) = (0.0f64, 0.0f64, 0usize);
    for (a, b) in pairs.clone() {
        sa += a;
        sb += b;
        n += 1;
    }
    let threshold = dark * sb / n.max(1) as f64;
    let mut rel: Vec<f64> = pairs
        .filter(|&(_, b)| b > threshold && b > 0.0)
        .map(|(a, b)| (a - b).abs() / b)
        .filter(|r| !r.is_nan())
        .collect();
    rel.sort_by(f64::total_cmp);
    let mean = if rel.is_empty() {
        f64::NAN
    } else {
        rel.iter().sum::<f64>() / rel.len() as f64
    };
    ErrorStats {
        mean,
        median: percentile(&rel, 50.0),
        p95: percentile(&rel, 95.0),
        max: rel.last().copied().unwrap_or(f64::NAN),
        count: rel.len(),
        mean_ratio: ratio(sa, sb),
    }
}

/// Compares `a` (test) against `b` (reference) with blocks of `block` pixels (0 is taken as 1) and a
/// dark-block threshold `dark` relative to the reference's mean block value.
pub fn block_mean_rel_error_with(a: &Image, b: &Image, block: u32, dark: f64) -> BlockError {
    let block = block.max(1);
    let same_size = a.width == b.width && a.height == b.height;
    let consistent = a.is_consistent() && b.is_consistent();
    let (w, h) = if consistent {
        (a.width.min(b.width), a.height.min(b.height))
    } else {
        (0, 0)
    };
    let (ma, la) = block_means(a, w, h, block);
    let (mb, lb) = block_means(b, w, h, block);
    let rgb_pairs = ma
        .iter()
        .zip(&mb)
        .flat_map(|(x, y)| (0..3).map(move |c| (x[c], y[c])));
    let rgb = stats(rgb_pairs, dark);
    let mut channel_mean_ratios = [0.0f64; 3];
    for (c, r) in channel_mean_ratios.iter_mut().enumerate() {
        let sa: f64 = ma.iter().map(|m| m[c]).sum();
        let sb: f64 = mb.iter().map(|m| m[c]).sum();
        *r = ratio(sa, sb);
    }
    let luminance = stats(la.iter().copied().zip(lb.iter().copied()), dark);
    BlockError {
        mean: rgb.mean,
        median: rgb.median,
        p95: rgb.p95,
        max: rgb.max,
        count: rgb.count,
        image_mean_ratio: rgb.mean_ratio,
        channel_mean_ratios,
        luminance,
        same_size: same_size && consistent,
    }
}

/// Compares `a` (test) against `b` (reference) with blocks of `block` pixels, as `blockerr.py`.
pub fn block_mean_rel_error(a: &Image, b: &Image, block: u32) -> BlockError {
    block_mean_rel_error_with(a, b, block, DARK_THRESHOLD)
}

/// Mean relative error of the block means of luminance (NaN if no block qualified).
pub fn luminance_block_error(a: &Image, b: &Image, block: u32) -> f64 {
    block_mean_rel_error(a, b, block).luminance.mean
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(w: u32, h: u32, v: [f32; 3]) -> Image {
        Image {
            width: w,
            height: h,
            pixels: vec![v; (w * h) as usize],
        }
    }

    #[test]
    fn identical_images_have_zero_error() {
        let a = flat(32, 32, [0.5, 0.25, 1.0]);
        let e = block_mean_rel_error(&a, &a, 16);
        assert_eq!((e.mean, e.max, e.count), (0.0, 0.0, 12));
        assert_eq!(e.image_mean_ratio, 1.0);
        assert!(e.same_size);
    }

    #[test]
    fn known_errors_and_percentiles() {
        // Reference 1 everywhere; test 1.1 in the left block, 0.8 in the right block (green only 1).
        let b = flat(32, 16, [1.0; 3]);
        let mut a = b.clone();
        for y in 0..16 {
            for x in 0..32 {
                a.pixels[(y * 32 + x) as usize] = if x < 16 {
                    [1.1, 1.0, 1.1]
                } else {
                    [0.8, 1.0, 0.8]
                };
            }
        }
        let e = block_mean_rel_error(&a, &b, 16);
        // rel values: 0.1, 0, 0.1, 0.2, 0, 0.2
        assert!((e.mean - 0.1).abs() < 1e-6);
        assert!((e.max - 0.2).abs() < 1e-6);
        assert!((e.median - 0.1).abs() < 1e-6);
        // numpy: sorted [0,0,.1,.1,.2,.2], h = 4.75 -> 0.2
        assert!((e.p95 - 0.2).abs() < 1e-6);
        assert!((e.channel_mean_ratios[0] - 0.95).abs() < 1e-6);
        assert!((e.channel_mean_ratios[1] - 1.0).abs() < 1e-12);
        let ly = |r: f64, g: f64, bl: f64| 0.2126 * r + 0.7152 * g + 0.0722 * bl;
        let want = ((ly(1.1, 1.0, 1.1) - 1.0).abs() + (ly(0.8, 1.0, 0.8) - 1.0).abs()) / 2.0;
        assert!((luminance_block_error(&a, &b, 16) - want).abs() < 1e-6);
    }

    #[test]
    fn dark_blocks_are_skipped() {
        let mut b = flat(32, 16, [1.0; 3]);
        for y in 0..16 {
            for x in 16..32 {
                b.pixels[(y * 32 + x) as usize] = [0.0; 3];
            }
        }
        let a = flat(32, 16, [1.0; 3]);
        let e = block_mean_rel_error(&a, &b, 16);
        assert_eq!((e.count, e.mean), (3, 0.0));
        assert_eq!(e.luminance.count, 1);
    }

    #[test]
    fn mismatched_or_broken_input_does_not_panic() {
        let a = flat(40, 20, [1.0; 3]);
        let b = flat(32, 16, [2.0; 3]);
        let e = block_mean_rel_error(&a, &b, 0);
        assert!(!e.same_size);
        assert!((e.mean - 0.5).abs() < 1e-12);
        let broken = Image {
            width: 8,
            height: 8,
            pixels: vec![],
        };
        let e = block_mean_rel_error(&broken, &b, 4);
        assert_eq!(e.count, 0);
        assert!(e.mean.is_nan() && !e.same_size);
        let e = block_mean_rel_error(&flat(4, 4, [1.0; 3]), &flat(4, 4, [1.0; 3]), 16);
        assert_eq!(e.count, 0);
    }
}
