//! Per-sample random streams keyed by (seed, pixel, sample index): the numbers a sample sees never
//! depend on the thread that draws them.
//!
//! A sampler may take its first dimensions from a low-discrepancy set instead
//! ([`Sampler::sobol`]): point `index` of an Owen-scrambled Sobol sequence (Burley 2020, hash-based
//! nested scrambling) whose scramble is keyed like the random streams, so the numbers stay a pure
//! function of the key. SPPM draws its camera samples this way (one set per pixel over the
//! iterations), as pbrt-v3's SPPM draws them from a Halton sequence (docs/sppm.md,
//! "Low-discrepancy samples"). The path tracer and the photons use independent streams.

use cherenkov_core::math::Vec2;
use cherenkov_core::rng::{hash_key, Pcg32};

/// Points in one Sobol set: the longest sequence the scrambled construction supports. Longer runs
/// are split into sets of this many points, each with a scramble of its own.
pub const SOBOL_SET_LEN: u64 = 1 << 16;

/// The most dimensions a sampler takes from its Sobol set; later ones come from its random stream.
pub const SOBOL_MAX_DIMS: u32 = sobol_burley::NUM_DIMENSIONS;

/// The low-discrepancy part of a sampler: point `index` of the set scrambled by `seed`, of which
/// dimensions `next..dims` are still to be drawn, four at a time.
#[derive(Clone, Debug)]
struct SobolPoint {
    index: u32,
    seed: u32,
    next: u32,
    dims: u32,
    four: [f32; 4],
}

/// Uniform samples for one camera sample (or one photon path): independent numbers from a keyed
/// random stream, optionally after a prefix of low-discrepancy dimensions.
#[derive(Clone, Debug)]
pub struct Sampler {
    rng: Pcg32,
    sobol: Option<SobolPoint>,
}

impl Sampler {
    /// The stream for sample `index` of pixel (x, y), under `seed`.
    #[inline]
    pub fn for_pixel(seed: u64, x: u32, y: u32, index: u64) -> Sampler {
        Sampler {
            rng: Pcg32::from_key(&[seed, ((y as u64) << 32) | x as u64, index]),
            sobol: None,
        }
    }

    /// A stream for an arbitrary key (photon paths, particle tracks).
    #[inline]
    pub fn for_key(key: &[u64]) -> Sampler {
        Sampler {
            rng: Pcg32::from_key(key),
            sobol: None,
        }
    }

    /// Point `index` of a low-discrepancy sequence keyed by `set_key`: its dimensions `first..dims`
    /// (`dims` at most [`SOBOL_MAX_DIMS`]) from an Owen-scrambled Sobol set, then numbers from the
    /// random stream keyed by `key`. Indices are split into sets of [`SOBOL_SET_LEN`] points, each
    /// scrambled by a hash of `set_key` and its number: the points of one set are stratified
    /// together, different sets are independent. Skipping dimension 0 (`first = 1`) leaves the
    /// base-2 radical inverse of the index to what else is stratified by it (SPPM's wavelengths per
    /// iteration), so the two are paired as a (0, 2)-sequence's first two dimensions are.
    #[inline]
    pub fn sobol(set_key: &[u64], index: u64, (first, dims): (u32, u32), key: &[u64]) -> Sampler {
        let set = index / SOBOL_SET_LEN;
        let seed = (hash_key(&[hash_key(set_key), set]) >> 32) as u32;
        let index = (index % SOBOL_SET_LEN) as u32;
        let dims = dims.min(SOBOL_MAX_DIMS);
        let next = first.min(dims);
        // A start inside a set of four dimensions draws that set now.
        let four = if next % 4 != 0 {
            sobol_burley::sample_4d(index, next / 4, seed)
        } else {
            [0.0; 4]
        };
        Sampler {
            rng: Pcg32::from_key(key),
            sobol: Some(SobolPoint {
                index,
                seed,
                next,
                dims,
                four,
            }),
        }
    }

    /// One uniform number in [0, 1).
    #[inline]
    pub fn get_1d(&mut self) -> f32 {
        if let Some(s) = &mut self.sobol {
            if s.next < s.dims {
                let k = (s.next % 4) as usize;
                if k == 0 {
                    s.four = sobol_burley::sample_4d(s.index, s.next / 4, s.seed);
                }
                s.next += 1;
                return s.four[k];
            }
        }
        self.rng.next_f32()
    }

    /// Two uniform numbers in [0, 1)^2.
    #[inline]
    pub fn get_2d(&mut self) -> Vec2 {
        let a = self.get_1d();
        let b = self.get_1d();
        Vec2::new(a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of a set falling in each of `n` x `n` equal cells of dimensions (a, b).
    fn cell_counts(points: &[Vec<f32>], (a, b): (usize, usize), n: usize) -> Vec<u32> {
        let mut counts = vec![0u32; n * n];
        for p in points {
            let (i, j) = ((p[a] * n as f32) as usize, (p[b] * n as f32) as usize);
            counts[j.min(n - 1) * n + i.min(n - 1)] += 1;
        }
        counts
    }

    fn draw(set_key: &[u64], index: u64, dims: usize) -> Vec<f32> {
        let mut s = Sampler::sobol(set_key, index, (0, dims as u32), &[index, 99]);
        (0..dims).map(|_| s.get_1d()).collect()
    }

    #[test]
    fn sobol_points_are_stratified_in_pairs_of_dimensions() {
        // 1024 points: each of 32 x 32 cells of the first two dimensions holds exactly one (a
        // (0, m, 2)-net), and every 1-D projection of the first 8 one per 1/1024 stratum.
        let points: Vec<Vec<f32>> = (0..1024).map(|i| draw(&[7, 3], i, 8)).collect();
        assert!(cell_counts(&points, (0, 1), 32).iter().all(|&c| c == 1));
        for d in 0..8 {
            let mut hit = vec![0u32; 1024];
            for p in &points {
                hit[(p[d] * 1024.0) as usize] += 1;
            }
            assert!(hit.iter().all(|&h| h == 1), "dimension {d}");
        }
        // Independent random numbers leave many cells empty (about 1024 / e): the test can fail.
        let random: Vec<Vec<f32>> = (0..1024)
            .map(|i| {
                let mut s = Sampler::for_key(&[i, 5]);
                vec![s.get_1d(), s.get_1d()]
            })
            .collect();
        let empty = cell_counts(&random, (0, 1), 32)
            .iter()
            .filter(|&&c| c == 0)
            .count();
        assert!(empty > 300, "{empty} empty cells");
    }

    #[test]
    fn sobol_sets_differ_by_key_and_continue_from_the_random_stream() {
        assert_eq!(draw(&[1], 5, 4), draw(&[1], 5, 4));
        assert_ne!(draw(&[1], 5, 4), draw(&[2], 5, 4));
        // Past its dimensions, a sampler draws its random stream.
        let mut s = Sampler::sobol(&[1], 5, (0, 2), &[42]);
        let (_, _) = (s.get_1d(), s.get_1d());
        let mut r = Sampler::for_key(&[42]);
        assert_eq!(s.get_2d(), r.get_2d());
        // Index 2^16 starts a new set with its own scramble, not point 0 again.
        assert_ne!(draw(&[1], 0, 4), draw(&[1], SOBOL_SET_LEN, 4));
        // Starting at dimension 1 gives the same numbers as dimensions 1.. of the full point.
        let full = draw(&[4], 9, 8);
        let mut from1 = Sampler::sobol(&[4], 9, (1, 8), &[9, 99]);
        assert_eq!(
            (1..8).map(|_| from1.get_1d()).collect::<Vec<_>>(),
            full[1..]
        );
        // Every value is in [0, 1).
        for i in 0..4096 {
            assert!(draw(&[3], i, 16).iter().all(|&v| (0.0..1.0).contains(&v)));
        }
    }
}
