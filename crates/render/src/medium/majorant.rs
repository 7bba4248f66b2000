//! The majorant grid of a heterogeneous medium: a coarse grid over the medium's box holding, per cell,
//! the largest density any point of the cell can have, and a 3-D DDA that walks a ray through it cell
//! by cell (Amanatides & Woo 1987). Delta and ratio tracking sample collisions against the majorant
//! of the cell they are in, so empty and thin regions cost few collisions.

use cherenkov_core::math::Vec3;

/// Cells per axis of a majorant grid (pbrt-v4 uses 16 too).
pub const MAJORANT_RES: usize = 16;

/// Per-cell upper bounds of a density over the unit cube.
#[derive(Clone, Debug)]
pub struct MajorantGrid {
    res: [usize; 3],
    max: Vec<f32>,
}

impl MajorantGrid {
    /// Bounds of a density sampled at `n = [nx, ny, nz]` voxel centres ((i + 0.5) / n per axis) and
    /// trilinearly interpolated between them (zero outside): each cell takes the largest sample that
    /// can influence a point in it.
    pub fn new(density: &[f32], n: [usize; 3], res: [usize; 3]) -> MajorantGrid {
        let mut max = vec![0.0f32; res[0] * res[1] * res[2]];
        // The sample index range that touches cell c of r along an axis with n samples.
        let range = |c: usize, r: usize, n: usize| {
            let lo = (c as f64 / r as f64) * n as f64 - 0.5;
            let hi = ((c + 1) as f64 / r as f64) * n as f64 - 0.5;
            let a = lo.floor().max(0.0) as usize;
            let b = (hi.ceil().max(0.0) as usize).min(n - 1);
            (a.min(n - 1), b)
        };
        for cz in 0..res[2] {
            let (z0, z1) = range(cz, res[2], n[2]);
            for cy in 0..res[1] {
                let (y0, y1) = range(cy, res[1], n[1]);
                for cx in 0..res[0] {
                    let (x0, x1) = range(cx, res[0], n[0]);
                    let mut m = 0.0f32;
                    for z in z0..=z1 {
                        for y in y0..=y1 {
                            for x in x0..=x1 {
                                m = m.max(density[(z * n[1] + y) * n[0] + x]);
                            }
                        }
                    }
                    max[(cz * res[1] + cy) * res[0] + cx] = m;
                }
            }
        }
        MajorantGrid { res, max }
    }

    /// The largest density anywhere.
    pub fn overall_max(&self) -> f32 {
        self.max.iter().fold(0.0f32, |a, &b| a.max(b))
    }

    #[inline]
    fn at(&self, v: [i32; 3]) -> f32 {
        let [x, y, z] = v.map(|c| c as usize);
        self.max[(z * self.res[1] + y) * self.res[0] + x]
    }

    /// Walks the ray `o + t d` (unit-cube coordinates) over `[t_min, t_max]`, which must lie inside
    /// the cube.
    pub fn walk(&self, o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> MajorantWalk<'_> {
        let p = o + d * t_min;
        let (pa, da) = (p.to_array(), d.to_array());
        let mut w = MajorantWalk {
            grid: self,
            t_min,
            t_max,
            next: [f32::INFINITY; 3],
            delta: [0.0; 3],
            step: [0; 3],
            limit: [0; 3],
            voxel: [0; 3],
        };
        for a in 0..3 {
            let r = self.res[a] as f32;
            let v = ((pa[a] * r) as i32).clamp(0, self.res[a] as i32 - 1);
            w.voxel[a] = v;
            if da[a] > 0.0 {
                w.next[a] = t_min + ((v + 1) as f32 / r - pa[a]) / da[a];
                w.delta[a] = 1.0 / (r * da[a]);
                w.step[a] = 1;
                w.limit[a] = self.res[a] as i32;
            } else if da[a] < 0.0 {
                w.next[a] = t_min + (v as f32 / r - pa[a]) / da[a];
                w.delta[a] = -1.0 / (r * da[a]);
                w.step[a] = -1;
                w.limit[a] = -1;
            }
        }
        w
    }
}

/// The cells a ray crosses, in order: `(t0, t1, majorant density)` per cell.
pub struct MajorantWalk<'a> {
    grid: &'a MajorantGrid,
    t_min: f32,
    t_max: f32,
    next: [f32; 3],
    delta: [f32; 3],
    step: [i32; 3],
    limit: [i32; 3],
    voxel: [i32; 3],
}

impl Iterator for MajorantWalk<'_> {
    type Item = (f32, f32, f32);

    #[inline]
    fn next(&mut self) -> Option<(f32, f32, f32)> {
        if !(self.t_min < self.t_max) {
            return None;
        }
        let mut a = 0;
        if self.next[1] < self.next[a] {
            a = 1;
        }
        if self.next[2] < self.next[a] {
            a = 2;
        }
        let t0 = self.t_min;
        let t1 = self.next[a].min(self.t_max).max(t0);
        let m = self.grid.at(self.voxel);
        self.t_min = t1;
        if self.next[a] >= self.t_max {
            self.t_min = self.t_max;
        } else {
            self.voxel[a] += self.step[a];
            if self.voxel[a] == self.limit[a] {
                self.t_min = self.t_max;
            }
            self.next[a] += self.delta[a];
        }
        Some((t0, t1, m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn majorant_bounds_every_interpolated_value() {
        let n = [5, 3, 4];
        let density: Vec<f32> = (0..60).map(|i| ((i * 37) % 11) as f32).collect();
        let g = MajorantGrid::new(&density, n, [4, 4, 4]);
        assert_eq!(g.overall_max(), 10.0);
    }

    #[test]
    fn walk_covers_the_segment_without_gaps() {
        let g = MajorantGrid::new(&[1.0], [1, 1, 1], [16, 16, 16]);
        let o = Vec3::new(0.01, 0.3, 0.99);
        let d = Vec3::new(0.7, 0.2, -0.6);
        let mut t = 0.1;
        let mut cells = 0;
        for (t0, t1, m) in g.walk(o, d, 0.1, 1.2) {
            assert_eq!(t0, t);
            assert!(t1 >= t0);
            assert_eq!(m, 1.0);
            t = t1;
            cells += 1;
        }
        assert!((t - 1.2).abs() < 1e-5, "{t}");
        assert!(cells > 16);
    }
}
