//! A uniform grid over an iteration's volume photons for camera-segment queries (the point x beam
//! estimate of `volume.rs`). Built once per iteration by a counting sort into flat arrays (no per-cell
//! allocation); every photon is entered into each cell its search ball overlaps, and a segment walks
//! the cells it crosses (3D DDA). A photon is counted in the cell whose stretch of the segment holds
//! the photon's projection on the segment, so each photon is found once, in segment order.

use cherenkov_core::math::Vec3;

/// At most this many cells per photon in the grid (bounds the memory of sparse photon clouds).
const CELLS_PER_PHOTON: usize = 8;

/// Photon indices bucketed by grid cell.
#[derive(Debug, Default)]
pub(super) struct PhotonGrid {
    lo: Vec3,
    hi: Vec3,
    cell: f32,
    inv_cell: f32,
    res: [i32; 3],
    /// `starts[c]..starts[c + 1]` indexes `entries` for cell c (x fastest).
    starts: Vec<u32>,
    entries: Vec<u32>,
    fill: Vec<u32>,
}

impl PhotonGrid {
    /// Rebuilds the grid over `n` points `point(i)`, each with search radius `r`, reusing the
    /// allocations. Entries of a cell are in increasing photon order.
    pub(super) fn rebuild(&mut self, n: usize, r: f32, point: impl Fn(usize) -> Vec3) {
        self.entries.clear();
        self.starts.clear();
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for i in 0..n {
            let p = point(i);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        if n == 0 || !(r > 0.0 && r.is_finite()) || !(lo.is_finite() && hi.is_finite()) {
            self.res = [0; 3];
            return;
        }
        self.lo = lo - Vec3::splat(r);
        self.hi = hi + Vec3::splat(r);
        let ext = self.hi - self.lo;
        // Cells as wide as the search diameter, coarser if there would be too many.
        let max_cells = (n * CELLS_PER_PHOTON).max(1) as f64;
        let mut cell = 2.0 * r;
        let cells = |c: f32| {
            (ext.x / c).ceil().max(1.0) as f64
                * (ext.y / c).ceil().max(1.0) as f64
                * (ext.z / c).ceil().max(1.0) as f64
        };
        if cells(cell) > max_cells {
            cell = (ext.x as f64 * ext.y as f64 * ext.z as f64 / max_cells).cbrt() as f32;
            while cells(cell) > max_cells {
                cell *= 1.25;
            }
            cell = cell.max(2.0 * r);
        }
        self.cell = cell;
        self.inv_cell = 1.0 / cell;
        self.res = [
            ((ext.x * self.inv_cell).ceil() as i32).max(1),
            ((ext.y * self.inv_cell).ceil() as i32).max(1),
            ((ext.z * self.inv_cell).ceil() as i32).max(1),
        ];
        let ncells = self.res.iter().map(|&v| v as usize).product::<usize>();
        let mut starts = std::mem::take(&mut self.starts);
        starts.resize(ncells + 1, 0);
        for i in 0..n {
            self.visit_cells(point(i), r, |c| starts[c + 1] += 1);
        }
        for c in 0..ncells {
            starts[c + 1] += starts[c];
        }
        let mut fill = std::mem::take(&mut self.fill);
        fill.clear();
        fill.extend_from_slice(&starts[..ncells]);
        let mut entries = std::mem::take(&mut self.entries);
        entries.resize(starts[ncells] as usize, 0);
        for i in 0..n {
            self.visit_cells(point(i), r, |c| {
                entries[fill[c] as usize] = i as u32;
                fill[c] += 1;
            });
        }
        self.starts = starts;
        self.entries = entries;
        self.fill = fill;
    }

    /// Calls `f` with the index of every cell the box of half-width `r` around `p` overlaps.
    fn visit_cells(&self, p: Vec3, r: f32, mut f: impl FnMut(usize)) {
        let a = self.cell_of(p - Vec3::splat(r));
        let b = self.cell_of(p + Vec3::splat(r));
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    f(self.index([x, y, z]));
                }
            }
        }
    }

    #[inline]
    fn index(&self, c: [i32; 3]) -> usize {
        (c[0] + self.res[0] * (c[1] + self.res[1] * c[2])) as usize
    }

    /// Cell coordinates of a point, clamped to the grid.
    #[inline]
    fn cell_of(&self, p: Vec3) -> [i32; 3] {
        let c = (p - self.lo) * self.inv_cell;
        [
            (c.x.max(0.0) as i32).min(self.res[0] - 1),
            (c.y.max(0.0) as i32).min(self.res[1] - 1),
            (c.z.max(0.0) as i32).min(self.res[2] - 1),
        ]
    }

    /// Number of (cell, photon) entries.
    pub(super) fn entry_count(&self) -> usize {
        self.entries.len()
    }

    /// Walks the cells the segment `o + t d` (unit `d`, t in [0, t_max]) crosses, in order, and calls
    /// `f(photon, t_lo, t_hi)` for every photon entered in a cell, with the cell's stretch
    /// `[t_lo, t_hi)` of the segment: the caller counts a photon only if its projection falls in
    /// that stretch (then each photon is counted at most once per segment).
    pub(super) fn walk(&self, o: Vec3, d: Vec3, t_max: f32, mut f: impl FnMut(u32, f32, f32)) {
        if self.entries.is_empty() {
            return;
        }
        // Clip to the grid's box (slabs).
        let (mut t0, mut t1) = (0.0f32, t_max);
        for a in 0..3 {
            let inv = 1.0 / d[a];
            let mut ta = (self.lo[a] - o[a]) * inv;
            let mut tb = (self.hi[a] - o[a]) * inv;
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            // NaN (d[a] = 0 with o on the slab's plane) leaves the range unchanged.
            if ta > t0 {
                t0 = ta;
            }
            if tb < t1 {
                t1 = tb;
            }
            if t0 > t1 {
                return;
            }
        }
        let mut c = self.cell_of(o + d * t0);
        let mut step = [0i32; 3];
        let mut t_next = [f32::INFINITY; 3];
        let mut t_delta = [f32::INFINITY; 3];
        for a in 0..3 {
            if d[a] > 0.0 {
                step[a] = 1;
                let edge = self.lo[a] + (c[a] + 1) as f32 * self.cell;
                t_next[a] = (edge - o[a]) / d[a];
                t_delta[a] = self.cell / d[a];
            } else if d[a] < 0.0 {
                step[a] = -1;
                let edge = self.lo[a] + c[a] as f32 * self.cell;
                t_next[a] = (edge - o[a]) / d[a];
                t_delta[a] = -self.cell / d[a];
            }
        }
        // The first stretch is open below (a projection rounded just before the box counts).
        let mut t_lo = f32::NEG_INFINITY;
        loop {
            let a = if t_next[0] <= t_next[1] && t_next[0] <= t_next[2] {
                0
            } else if t_next[1] <= t_next[2] {
                1
            } else {
                2
            };
            let last = t_next[a] >= t1;
            // The last stretch is closed (t_max itself counts).
            let t_hi = if last { f32::INFINITY } else { t_next[a] };
            let k = self.index(c);
            for &i in &self.entries[self.starts[k] as usize..self.starts[k + 1] as usize] {
                f(i, t_lo, t_hi);
            }
            if last {
                return;
            }
            c[a] += step[a];
            if c[a] < 0 || c[a] >= self.res[a] {
                return;
            }
            t_lo = t_next[a];
            t_next[a] += t_delta[a];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    /// Photons within r of a segment, found by brute force, are exactly the walk's (each once).
    #[test]
    fn walk_finds_each_photon_near_a_segment_once() {
        let mut rng = Pcg32::new(3, 9);
        let n = 3000;
        let pts: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32() * 0.5, rng.next_f32()))
            .collect();
        for r in [0.01f32, 0.05, 0.2] {
            let mut g = PhotonGrid::default();
            g.rebuild(n, r, |i| pts[i]);
            for _ in 0..300 {
                let o = Vec3::new(
                    rng.next_f32() * 1.4 - 0.2,
                    rng.next_f32() * 0.9 - 0.2,
                    rng.next_f32() * 1.4 - 0.2,
                );
                let d = Vec3::new(
                    rng.next_f32() - 0.5,
                    rng.next_f32() - 0.5,
                    rng.next_f32() - 0.5,
                )
                .normalize();
                let t_max = if rng.next_f32() < 0.2 {
                    f32::INFINITY
                } else {
                    rng.next_f32() * 1.5
                };
                let near = |p: Vec3| {
                    let t = (p - o).dot(d);
                    (0.0..=t_max).contains(&t) && (p - o - d * t).length_squared() < r * r
                };
                let brute: Vec<u32> = (0..n as u32).filter(|&i| near(pts[i as usize])).collect();
                let mut found = Vec::new();
                g.walk(o, d, t_max, |i, lo, hi| {
                    let p = pts[i as usize];
                    let t = (p - o).dot(d);
                    if t >= lo && t < hi && near(p) {
                        found.push(i);
                    }
                });
                found.sort_unstable();
                assert_eq!(found, brute, "r {r}");
            }
        }
    }

    #[test]
    fn empty_grid_walks_nothing() {
        let mut g = PhotonGrid::default();
        g.rebuild(0, 0.1, |_| Vec3::ZERO);
        let mut k = 0;
        g.walk(Vec3::ZERO, Vec3::X, 1.0, |_, _, _| k += 1);
        assert_eq!(k, 0);
    }
}
