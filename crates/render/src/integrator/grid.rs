//! Uniform hashed grid of SPPM visible points, rebuilt each iteration by a counting sort into flat
//! arrays (no per-cell allocation). A cell is as wide as the search diameter and every visible point is
//! entered into each cell its search sphere overlaps, so a photon looks up exactly one cell.

use cherenkov_core::math::Vec3;

/// Visible-point indices bucketed by hashed grid cell.
#[derive(Debug, Default)]
pub struct VisiblePointGrid {
    lo: Vec3,
    hi: Vec3,
    inv_cell: f32,
    res: [i32; 3],
    /// `starts[h]..starts[h + 1]` indexes `entries` for bucket h.
    starts: Vec<u32>,
    entries: Vec<u32>,
    /// Scratch cursor per bucket for the counting sort (kept to reuse its allocation).
    fill: Vec<u32>,
}

#[inline]
fn hash_cell(c: [i32; 3], buckets: usize) -> usize {
    let h = (c[0] as u32).wrapping_mul(73_856_093)
        ^ (c[1] as u32).wrapping_mul(19_349_663)
        ^ (c[2] as u32).wrapping_mul(83_492_791);
    h as usize % buckets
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
    pub fn rebuild(&mut self, n: usize, point: impl Fn(usize) -> (Vec3, f32)) {
        let items = || (0..n).map(&point);
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let mut max_r = 0.0f32;
        for (p, r) in items() {
            if r > 0.0 && r.is_finite() {
                lo = lo.min(p - Vec3::splat(r));
                hi = hi.max(p + Vec3::splat(r));
                max_r = max_r.max(r);
            }
        }
        self.entries.clear();
        self.starts.clear();
        if !(max_r > 0.0) {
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
        let buckets = n.max(1);
        // Pass 1: count entries per bucket (in `starts`); prefix sum; pass 2: fill (counting sort).
        self.starts.resize(buckets + 1, 0);
        let mut starts = std::mem::take(&mut self.starts);
        for (p, r) in items() {
            if r > 0.0 && r.is_finite() {
                self.visit_cells(p, r, |c| starts[hash_cell(c, buckets) + 1] += 1);
            }
        }
        for h in 0..buckets {
            starts[h + 1] += starts[h];
        }
        let total = starts[buckets] as usize;
        let mut fill = std::mem::take(&mut self.fill);
        fill.clear();
        fill.extend_from_slice(&starts[..buckets]);
        let mut entries = std::mem::take(&mut self.entries);
        entries.resize(total, 0);
        for (i, (p, r)) in items().enumerate() {
            if r > 0.0 && r.is_finite() {
                self.visit_cells(p, r, |c| {
                    let h = hash_cell(c, buckets);
                    entries[fill[h] as usize] = i as u32;
                    fill[h] += 1;
                });
            }
        }
        self.starts = starts;
        self.entries = entries;
        self.fill = fill;
    }

    /// Calls `f` for every cell overlapped by the box around `p` of half-width `r`.
    fn visit_cells(&self, p: Vec3, r: f32, mut f: impl FnMut([i32; 3])) {
        let a = self.cell_of(p - Vec3::splat(r));
        let b = self.cell_of(p + Vec3::splat(r));
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    f([x, y, z]);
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
    #[inline]
    pub fn candidates(&self, p: Vec3) -> &[u32] {
        if self.entries.is_empty() || !(p.cmpge(self.lo).all() && p.cmple(self.hi).all()) {
            return &[];
        }
        let buckets = self.starts.len() - 1;
        let h = hash_cell(self.cell_of(p), buckets);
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
    fn empty_grid_has_no_candidates() {
        let g = VisiblePointGrid::build(&[Vec3::ZERO], &[0.0]);
        assert!(g.candidates(Vec3::ZERO).is_empty());
    }
}
