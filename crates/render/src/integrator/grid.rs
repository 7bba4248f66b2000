//! Uniform hashed grid of SPPM visible points, rebuilt each iteration by a counting sort into flat
//! arrays (no per-cell allocation). A cell is as wide as the search diameter and every visible point is
//! entered into each cell its search sphere overlaps, so a photon looks up exactly one cell.
//!
//! The build is parallel: blocks of points find their cells and buckets (each point once per
//! bucket, even where two of its cells share one) into reused per-block lists, one per range of
//! buckets; the counting sort gives each range (about one per thread) to one task, which makes its
//! counts and entries from that range's lists in block order. The grid is a function of the points
//! only, the same for every thread count.

use cherenkov_core::math::Vec3;
use rayon::prelude::*;

/// Points per parallel block of the build: fixed, so the grid never depends on the thread count.
const GRID_POINTS_PER_BLOCK: usize = 4096;

/// At most this many ranges of buckets share the counting sort (about one per thread).
const MAX_SORT_TASKS: usize = 8;

/// Visible-point indices bucketed by hashed grid cell.
#[derive(Debug, Default)]
pub struct VisiblePointGrid {
    lo: Vec3,
    hi: Vec3,
    inv_cell: f32,
    res: [i32; 3],
    /// The table has `1 << (32 - shift)` buckets (a power of two: Fibonacci hashing, no division).
    shift: u32,
    /// `starts[h]..starts[h + 1]` indexes `entries` for bucket h.
    starts: Vec<u32>,
    entries: Vec<u32>,
    /// Scratch cursor per bucket for the counting sort (kept to reuse its allocation).
    fill: Vec<u32>,
    /// Scratch per block of points: its (bucket, point) pairs in point order, one list per range
    /// of buckets (reused).
    blocks: Vec<Vec<Vec<(u32, u32)>>>,
}

/// Bucket of a cell in a table of `1 << (32 - shift)` buckets: the cell's coordinates mixed by
/// large primes, then Fibonacci hashing (the top bits of a multiplication by 2^32 / phi).
#[inline]
fn hash_cell(c: [i32; 3], shift: u32) -> usize {
    let h = (c[0] as u32).wrapping_mul(73_856_093)
        ^ (c[1] as u32).wrapping_mul(19_349_663)
        ^ (c[2] as u32).wrapping_mul(83_492_791);
    (h.wrapping_mul(0x9E37_79B9) >> shift) as usize
}

/// True if the radius makes a point part of the grid.
#[inline]
fn usable(r: f32) -> bool {
    r > 0.0 && r.is_finite()
}

impl VisiblePointGrid {
    /// Builds the grid over points `p` with per-point search radius `radius`.
    /// Points whose radius is zero or not finite are left out.
    pub fn build(points: &[Vec3], radius: &[f32]) -> VisiblePointGrid {
        let mut g = VisiblePointGrid::default();
        g.rebuild(points.len(), |i| (points[i], radius[i]));
        g
    }

    /// As [`build`](Self::build) over `n` points given by `point(i) = (position, radius)`, reusing this
    /// grid's allocations.
    pub fn rebuild(&mut self, n: usize, point: impl Fn(usize) -> (Vec3, f32) + Sync) {
        let empty = (
            Vec3::splat(f32::INFINITY),
            Vec3::splat(f32::NEG_INFINITY),
            0.0f32,
        );
        // Bounds: min and max are exact, so any split of the reduction gives the same bits.
        let (lo, hi, max_r) = (0..n)
            .into_par_iter()
            .with_min_len(GRID_POINTS_PER_BLOCK)
            .fold(
                || empty,
                |(lo, hi, m), i| {
                    let (p, r) = point(i);
                    if usable(r) {
                        (
                            lo.min(p - Vec3::splat(r)),
                            hi.max(p + Vec3::splat(r)),
                            m.max(r),
                        )
                    } else {
                        (lo, hi, m)
                    }
                },
            )
            .reduce(|| empty, |a, b| (a.0.min(b.0), a.1.max(b.1), a.2.max(b.2)));
        if !(max_r > 0.0) {
            self.entries.clear();
            self.starts.clear();
            self.starts.extend([0, 0]);
            return;
        }
        self.lo = lo;
        self.hi = hi;
        self.inv_cell = 1.0 / (2.0 * max_r);
        let ext = hi - lo;
        self.res = [
            ((ext.x * self.inv_cell).ceil() as i32).clamp(1, 1 << 20),
            ((ext.y * self.inv_cell).ceil() as i32).clamp(1, 1 << 20),
            ((ext.z * self.inv_cell).ceil() as i32).clamp(1, 1 << 20),
        ];
        // About one bucket per point, rounded up to a power of two.
        let bits = n.max(2).next_power_of_two().trailing_zeros().min(31);
        self.shift = 32 - bits;
        let buckets = 1usize << bits;

        // The buckets in `ranges` contiguous ranges (the threads rounded up to a power of two, at
        // most MAX_SORT_TASKS), each sorted by one task: bucket h is in range h >> range_shift.
        let ranges = rayon::current_num_threads()
            .clamp(1, MAX_SORT_TASKS)
            .next_power_of_two()
            .min(buckets);
        let range_shift = bits - ranges.trailing_zeros();
        let per_range = buckets >> ranges.trailing_zeros();

        // Parallel: each block's (bucket, point) pairs, one list per range of buckets.
        let nblocks = n.div_ceil(GRID_POINTS_PER_BLOCK);
        let mut blocks = std::mem::take(&mut self.blocks);
        blocks.resize_with(nblocks.max(blocks.len()), Vec::new);
        let grid = &*self;
        blocks[..nblocks]
            .par_iter_mut()
            .enumerate()
            .with_max_len(1)
            .for_each(|(b, lists)| {
                lists.truncate(ranges);
                lists.resize_with(ranges, Vec::new);
                lists.iter_mut().for_each(Vec::clear);
                let first = b * GRID_POINTS_PER_BLOCK;
                for i in first..(first + GRID_POINTS_PER_BLOCK).min(n) {
                    let (p, r) = point(i);
                    if usable(r) {
                        grid.visit_buckets(p, r, |h| {
                            lists[h >> range_shift].push((h as u32, i as u32));
                        });
                    }
                }
            });

        // Counting sort over the pairs, a range of buckets per task: bucket h's entries are its
        // pairs in block order (the same entries for any number of ranges).
        let blocks_used = &blocks[..nblocks];
        // Every count is zeroed by its task and every entry written by the placing below, so the
        // arrays keep their length from the last build (no serial clearing of megabytes).
        self.starts.resize(buckets + 1, 0);
        self.starts[0] = 0;
        self.starts[1..]
            .par_chunks_mut(per_range)
            .enumerate()
            .for_each(|(k, counts)| {
                counts.fill(0);
                let lo = k * per_range;
                for lists in blocks_used {
                    for &(h, _) in &lists[k] {
                        counts[h as usize - lo] += 1;
                    }
                }
            });
        let starts = &mut self.starts;
        for h in 0..buckets {
            starts[h + 1] += starts[h];
        }
        let total = starts[buckets] as usize;
        let starts = &self.starts;
        let fill = &mut self.fill;
        fill.resize(buckets, 0);
        let entries = &mut self.entries;
        entries.resize(total, 0);
        // Each range's entries: the slice from its first bucket's start to the next range's.
        let mut rest: &mut [u32] = entries;
        let mut parts = Vec::with_capacity(ranges);
        for (k, cursors) in fill.chunks_mut(per_range).enumerate() {
            let (lo, hi) = (k * per_range, (k + 1) * per_range);
            let len = (starts[hi] - starts[lo]) as usize;
            let (part, tail) = std::mem::take(&mut rest).split_at_mut(len);
            rest = tail;
            parts.push((k, starts[lo], cursors, part));
        }
        parts.into_par_iter().for_each(|(k, base, cursors, part)| {
            let lo = k * per_range;
            cursors.copy_from_slice(&starts[lo..lo + cursors.len()]);
            for lists in blocks_used {
                for &(h, i) in &lists[k] {
                    let f = &mut cursors[h as usize - lo];
                    part[(*f - base) as usize] = i;
                    *f += 1;
                }
            }
        });
        self.blocks = blocks;
    }

    /// Calls `f` once for every bucket holding a cell overlapped by the box around `p` of
    /// half-width `r` (a box at most one cell wide overlaps at most 8 cells; two of them may share
    /// a bucket, which must list the point once).
    #[inline]
    fn visit_buckets(&self, p: Vec3, r: f32, mut f: impl FnMut(usize)) {
        let a = self.cell_of(p - Vec3::splat(r));
        let b = self.cell_of(p + Vec3::splat(r));
        let mut seen = [usize::MAX; 8];
        let mut k = 0;
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    let h = hash_cell([x, y, z], self.shift);
                    if seen[..k].contains(&h) {
                        continue;
                    }
                    if k < seen.len() {
                        seen[k] = h;
                        k += 1;
                    }
                    f(h);
                }
            }
        }
    }

    /// Cell coordinates of a point, clamped to the grid.
    #[inline]
    fn cell_of(&self, p: Vec3) -> [i32; 3] {
        let c = (p - self.lo) * self.inv_cell;
        [
            (c.x as i32).clamp(0, self.res[0] - 1),
            (c.y as i32).clamp(0, self.res[1] - 1),
            (c.z as i32).clamp(0, self.res[2] - 1),
        ]
    }

    /// The visible points that may lie within their radius of `p` (a superset: check the distance).
    /// Each point is listed at most once.
    #[inline]
    pub fn candidates(&self, p: Vec3) -> &[u32] {
        if self.entries.is_empty() || !(p.cmpge(self.lo).all() && p.cmple(self.hi).all()) {
            return &[];
        }
        let h = hash_cell(self.cell_of(p), self.shift);
        &self.entries[self.starts[h] as usize..self.starts[h + 1] as usize]
    }

    /// Number of (cell, point) entries: memory used is 4 bytes each plus one start per bucket.
    pub fn entry_count(&self) -> usize {
        self.entries.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    #[test]
    fn grid_finds_every_point_within_its_radius() {
        let mut rng = Pcg32::new(5, 5);
        let n = 2000;
        let pts: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32() * 0.2))
            .collect();
        let radius: Vec<f32> = (0..n)
            .map(|i| if i % 97 == 0 { 0.0 } else { 0.03 })
            .collect();
        let grid = VisiblePointGrid::build(&pts, &radius);
        for _ in 0..2000 {
            let q = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32() * 0.2);
            let brute: Vec<u32> = (0..n as u32)
                .filter(|&i| {
                    radius[i as usize] > 0.0 && (pts[i as usize] - q).length() <= radius[i as usize]
                })
                .collect();
            let cands = grid.candidates(q);
            for b in brute {
                assert!(cands.contains(&b), "point {b} missed");
            }
        }
    }

    #[test]
    fn no_point_is_listed_twice() {
        // Few points, so few buckets: the cells of one point's box often share a bucket, and such a
        // point was listed (and its photons counted) once per cell.
        let mut rng = Pcg32::new(7, 9);
        for n in 1..40 {
            let pts: Vec<Vec3> = (0..n)
                .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()))
                .collect();
            let grid = VisiblePointGrid::build(&pts, &vec![0.05; n]);
            for p in &pts {
                let mut c = grid.candidates(*p).to_vec();
                let len = c.len();
                c.sort_unstable();
                c.dedup();
                assert_eq!(c.len(), len, "a point listed twice among {n}");
            }
        }
    }

    #[test]
    fn grid_is_the_same_for_any_thread_count() {
        // The counting sort splits the buckets into one range per thread: the entries must not
        // depend on the split.
        let mut rng = Pcg32::new(11, 3);
        let n = 20_000;
        let pts: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32() * 0.3))
            .collect();
        let radius: Vec<f32> = (0..n).map(|i| 0.004 + 0.002 * (i % 5) as f32).collect();
        let build = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("thread pool");
            let g = pool.install(|| VisiblePointGrid::build(&pts, &radius));
            (g.starts, g.entries)
        };
        let one = build(1);
        assert!(one.1.len() > n, "points overlap several cells");
        for threads in [2, 3, 5] {
            assert!(build(threads) == one, "grid differs with {threads} threads");
        }
    }

    #[test]
    fn a_rebuilt_grid_equals_a_fresh_one() {
        // The arrays keep their length between builds and are not cleared: a build after a larger
        // one, or after an empty one, must leave nothing of it behind.
        let mut rng = Pcg32::new(3, 8);
        let mut set = |n: usize, r: f32| -> (Vec<Vec3>, Vec<f32>) {
            let p = (0..n)
                .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()))
                .collect();
            (p, vec![r; n])
        };
        let (big, small, empty) = (set(30_000, 0.01), set(5_000, 0.02), set(10, 0.0));
        let mut g = VisiblePointGrid::default();
        for (p, r) in [&big, &small, &empty, &small, &big] {
            g.rebuild(p.len(), |i| (p[i], r[i]));
            let fresh = VisiblePointGrid::build(p, r);
            assert!(g.starts == fresh.starts && g.entries == fresh.entries);
        }
    }

    #[test]
    fn empty_grid_has_no_candidates() {
        let g = VisiblePointGrid::build(&[Vec3::ZERO], &[0.0]);
        assert!(g.candidates(Vec3::ZERO).is_empty());
    }
}
