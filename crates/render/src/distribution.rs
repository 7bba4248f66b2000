//! Piecewise-constant distributions in one and two dimensions, for choosing lights by power and
//! environment-map texels by brightness.

use cherenkov_core::math::Vec2;

/// A discrete or piecewise-constant distribution over [0, 1) with `n` equal cells.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    func: Vec<f32>,
    cdf: Vec<f64>,
    total: f64,
}

impl Distribution1D {
    /// Builds from non-negative weights; all-zero (or empty) weights become uniform.
    pub fn new(weights: &[f32]) -> Distribution1D {
        let mut func: Vec<f32> = weights
            .iter()
            .map(|&w| if w.is_finite() && w > 0.0 { w } else { 0.0 })
            .collect();
        if func.is_empty() {
            func.push(1.0);
        }
        let mut total: f64 = func.iter().map(|&w| w as f64).sum();
        if total <= 0.0 {
            func.iter_mut().for_each(|w| *w = 1.0);
            total = func.len() as f64;
        }
        let mut cdf = Vec::with_capacity(func.len() + 1);
        cdf.push(0.0);
        let mut acc = 0.0f64;
        for &w in &func {
            acc += w as f64;
            cdf.push(acc / total);
        }
        *cdf.last_mut().expect("non-empty") = 1.0;
        Distribution1D { func, cdf, total }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Always false (an empty input becomes one uniform cell).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Sum of the (cleaned) weights.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Probability of choosing cell `i` as a discrete distribution.
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        match self.func.get(i) {
            Some(&w) => (w as f64 / self.total) as f32,
            None => 0.0,
        }
    }

    /// Chooses a cell: (index, pmf, u remapped to [0,1) within the cell).
    #[inline]
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let u64 = u as f64;
        // First index whose cdf[i+1] > u.
        let mut lo = 0usize;
        let mut hi = self.func.len() - 1;
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.cdf[mid + 1] <= u64 {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        // Skip zero-weight cells that the search may land on at their boundary.
        while self.func[lo] == 0.0 && lo + 1 < self.func.len() {
            lo += 1;
        }
        let width = self.cdf[lo + 1] - self.cdf[lo];
        let remapped = if width > 0.0 {
            (((u64 - self.cdf[lo]) / width) as f32).clamp(0.0, 1.0 - f32::EPSILON)
        } else {
            0.5
        };
        (lo, self.pmf(lo), remapped)
    }

    /// Samples a continuous value in [0, 1): (x, density at x, cell index).
    #[inline]
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let (i, pmf, du) = self.sample_discrete(u);
        let n = self.func.len() as f32;
        let x = ((i as f32 + du) / n).min(1.0 - f32::EPSILON);
        (x, pmf * n, i)
    }

    /// Density of `sample_continuous` at x in [0, 1).
    #[inline]
    pub fn pdf_continuous(&self, x: f32) -> f32 {
        let n = self.func.len();
        let i = ((x * n as f32) as usize).min(n - 1);
        self.pmf(i) * n as f32
    }
}

/// A piecewise-constant density over the unit square, by rows (v) then columns (u).
#[derive(Clone, Debug)]
pub struct Distribution2D {
    rows: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// Builds from `width * height` non-negative weights, row-major, row 0 at v = 0.
    pub fn new(weights: &[f32], width: usize, height: usize) -> Distribution2D {
        let rows: Vec<Distribution1D> = (0..height)
            .map(|y| Distribution1D::new(&weights[y * width..(y + 1) * width]))
            .collect();
        let row_sums: Vec<f32> = (0..height)
            .map(|y| {
                weights[y * width..(y + 1) * width]
                    .iter()
                    .map(|&w| w.max(0.0))
                    .sum()
            })
            .collect();
        Distribution2D {
            rows,
            marginal: Distribution1D::new(&row_sums),
        }
    }

    /// Samples (u, v) in the unit square with its density.
    #[inline]
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, row) = self.marginal.sample_continuous(u.y);
        let (x, pdf_u, _) = self.rows[row].sample_continuous(u.x);
        (Vec2::new(x, v), pdf_v * pdf_u)
    }

    /// Density at (u, v).
    #[inline]
    pub fn pdf(&self, p: Vec2) -> f32 {
        let h = self.rows.len();
        let row = ((p.y * h as f32) as usize).min(h - 1);
        self.marginal.pdf_continuous(p.y) * self.rows[row].pdf_continuous(p.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    #[test]
    fn discrete_sampling_follows_weights() {
        let d = Distribution1D::new(&[1.0, 0.0, 3.0, 4.0]);
        let mut counts = [0usize; 4];
        let mut r = Pcg32::new(3, 3);
        let n = 200_000;
        for _ in 0..n {
            let (i, pmf, du) = d.sample_discrete(r.next_f32());
            assert!((0.0..1.0).contains(&du));
            assert!((pmf - d.pmf(i)).abs() < 1e-7);
            counts[i] += 1;
        }
        assert_eq!(counts[1], 0);
        for (i, &c) in counts.iter().enumerate() {
            let expected = d.pmf(i) as f64 * n as f64;
            assert!(
                (c as f64 - expected).abs() < 4.0 * expected.sqrt() + 1.0,
                "{i} {c} {expected}"
            );
        }
    }

    #[test]
    fn zero_weights_become_uniform() {
        let d = Distribution1D::new(&[0.0, 0.0]);
        assert_eq!(d.pmf(0), 0.5);
        let e = Distribution1D::new(&[]);
        assert_eq!(e.len(), 1);
    }

    #[test]
    fn two_d_density_integrates_to_one_and_matches_samples() {
        let (w, h) = (8, 4);
        let weights: Vec<f32> = (0..w * h).map(|i| ((i * 7) % 5) as f32).collect();
        let d = Distribution2D::new(&weights, w, h);
        let mut integral = 0.0f64;
        for y in 0..h {
            for x in 0..w {
                let p = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
                integral += d.pdf(p) as f64 / (w * h) as f64;
            }
        }
        assert!((integral - 1.0).abs() < 1e-5);
        let mut r = Pcg32::new(9, 1);
        for _ in 0..1000 {
            let (p, pdf) = d.sample(Vec2::new(r.next_f32(), r.next_f32()));
            assert!((pdf - d.pdf(p)).abs() <= 1e-3 * pdf.max(1.0));
        }
    }
}
