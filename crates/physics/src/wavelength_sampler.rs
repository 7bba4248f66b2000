//! Importance sampling of the Cherenkov photon wavelength, with the sampler's exact pdf.
//!
//! The photon spectrum is proportional to lambda^-2 sin^2 theta(lambda), sin^2 theta = 1 - 1/(beta n)^2.
//! In u = 1/lambda the lambda^-2 factor disappears (d2N/dx du = 2 pi alpha z^2 sin^2 theta), so the sampler
//! tabulates s(u) = sin^2 theta at nodes uniform in u (one interval for a constant index, 256 for a
//! dispersive one, plus the exact threshold crossings as extra nodes) and samples the piecewise-linear
//! interpolant of s in u by inverting its piecewise-quadratic CDF: a binary search and a square root per
//! sample, no rejection. The wavelength is lambda = 1/u and its pdf, exactly that of the sampler, is
//! p(lambda) = s_lin(1/lambda) / (integral of s_lin du) / lambda^2 per nm.
//!
//! For a constant index this is exactly the Frank-Tamm spectrum. For a dispersive one s_lin differs from
//! sin^2 theta by the interpolation error (relative 1e-7 for water over 300-700 nm); a renderer that wants
//! the exact Frank-Tamm weight divides [`crate::frank_tamm::photons_per_cm_per_nm`] by [`WavelengthSampler::pdf`].

use crate::band::Band;
use crate::frank_tamm::sin2_theta;
use crate::quadrature::bisect;
use crate::refractive_index::RefractiveIndex;

/// Intervals of the table for a dispersive index.
pub const DISPERSIVE_INTERVALS: usize = 256;

/// A tabulated inverse-CDF sampler of the Cherenkov wavelength for one (beta, medium, band).
#[derive(Clone, Debug)]
pub struct WavelengthSampler {
    /// Nodes in u = 1/lambda (1/nm), increasing.
    u: Vec<f64>,
    /// sin^2 theta at each node.
    s: Vec<f64>,
    /// Cumulative integral of the interpolant up to each node (cdf[0] = 0).
    cdf: Vec<f64>,
    /// Guide table: `guide[k]` is the interval holding the CDF value k / GUIDE_CELLS, so a sample starts
    /// its search there and moves on only a step or two.
    guide: Vec<u32>,
    band: Band,
}

/// Cells of the guide table.
const GUIDE_CELLS: usize = 256;

impl WavelengthSampler {
    /// The sampler for speed `beta` in `index` over `band`, or `None` if nothing is emitted in the band.
    pub fn new(beta: f64, index: &RefractiveIndex, band: Band) -> Option<WavelengthSampler> {
        let intervals = if index.is_dispersive() {
            DISPERSIVE_INTERVALS
        } else {
            1
        };
        Self::with_intervals(beta, index, band, intervals)
    }

    /// As [`WavelengthSampler::new`] with a chosen number of uniform intervals in 1/lambda.
    pub fn with_intervals(
        beta: f64,
        index: &RefractiveIndex,
        band: Band,
        intervals: usize,
    ) -> Option<WavelengthSampler> {
        let intervals = intervals.max(1);
        let (u_lo, u_hi) = (1.0 / band.to_nm, 1.0 / band.from_nm);
        let g = |u: f64| beta * index.n(1.0 / u) - 1.0;
        let mut u = Vec::with_capacity(intervals + 8);
        for i in 0..=intervals {
            let ui = if i == intervals {
                u_hi
            } else {
                u_lo + (u_hi - u_lo) * i as f64 / intervals as f64
            };
            if let Some(&prev) = u.last() {
                if (g(prev) > 0.0) != (g(ui) > 0.0) {
                    u.push(bisect(g, prev, ui));
                }
            }
            u.push(ui);
        }
        let s: Vec<f64> = u
            .iter()
            .map(|&ui| sin2_theta(beta, index.n(1.0 / ui)))
            .collect();
        let mut cdf = Vec::with_capacity(u.len());
        cdf.push(0.0);
        for i in 1..u.len() {
            let area = 0.5 * (s[i - 1] + s[i]) * (u[i] - u[i - 1]);
            cdf.push(cdf[i - 1] + area);
        }
        let total = *cdf.last()?;
        if !(total > 0.0 && total.is_finite()) {
            return None;
        }
        let guide = (0..GUIDE_CELLS)
            .map(|k| {
                let target = total * k as f64 / GUIDE_CELLS as f64;
                (cdf.partition_point(|&c| c <= target)
                    .clamp(1, cdf.len() - 1)
                    - 1) as u32
            })
            .collect();
        Some(WavelengthSampler {
            u,
            s,
            cdf,
            guide,
            band,
        })
    }

    /// The band the sampler covers.
    pub fn band(&self) -> Band {
        self.band
    }

    /// The integral of the interpolated sin^2 theta over u = 1/lambda (1/nm): the band yield divided by
    /// 2 pi alpha z^2 (per nm of path).
    pub fn normalisation(&self) -> f64 {
        self.cdf[self.cdf.len() - 1]
    }

    /// A wavelength (nm) from the uniform number `xi` in [0, 1), with its pdf per nm.
    pub fn sample(&self, xi: f64) -> (f64, f64) {
        let xi = xi.clamp(0.0, 1.0);
        let target = xi * self.normalisation();
        let cell = ((xi * GUIDE_CELLS as f64) as usize).min(GUIDE_CELLS - 1);
        let mut i = self.guide[cell] as usize;
        let last = self.cdf.len() - 2;
        while i < last && self.cdf[i + 1] <= target {
            i += 1;
        }
        let h = self.u[i + 1] - self.u[i];
        let (s0, s1) = (self.s[i], self.s[i + 1]);
        let c = (target - self.cdf[i]) / h;
        let d = s1 - s0;
        let denom = s0 + (s0 * s0 + 2.0 * d * c).max(0.0).sqrt();
        let t = if denom > 0.0 {
            (2.0 * c / denom).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let u = self.u[i] + t * h;
        let pdf = (s0 + d * t) / self.normalisation() * u * u;
        (1.0 / u, pdf)
    }

    /// The sampler's pdf per nm at `wavelength_nm` (zero outside the band).
    pub fn pdf(&self, wavelength_nm: f64) -> f64 {
        if !(self.band.from_nm..=self.band.to_nm).contains(&wavelength_nm) {
            return 0.0;
        }
        let u = 1.0 / wavelength_nm;
        let i = self
            .u
            .partition_point(|&x| x <= u)
            .clamp(1, self.u.len() - 1)
            - 1;
        let t = ((u - self.u[i]) / (self.u[i + 1] - self.u[i])).clamp(0.0, 1.0);
        let s = self.s[i] + (self.s[i + 1] - self.s[i]) * t;
        s / self.normalisation() * u * u
    }

    /// The probability that a sample falls in [a_nm, b_nm] (a <= b), exact for this sampler.
    pub fn probability_between(&self, a_nm: f64, b_nm: f64) -> f64 {
        let a = a_nm.clamp(self.band.from_nm, self.band.to_nm);
        let b = b_nm.clamp(self.band.from_nm, self.band.to_nm);
        (self.cdf_u(1.0 / a) - self.cdf_u(1.0 / b)).max(0.0)
    }

    /// The cumulative integral of the interpolant from u_lo to u, normalised.
    fn cdf_u(&self, u: f64) -> f64 {
        let i = self
            .u
            .partition_point(|&x| x <= u)
            .clamp(1, self.u.len() - 1)
            - 1;
        let h = self.u[i + 1] - self.u[i];
        let t = ((u - self.u[i]) / h).clamp(0.0, 1.0);
        let (s0, d) = (self.s[i], self.s[i + 1] - self.s[i]);
        (self.cdf[i] + h * (s0 * t + 0.5 * d * t * t)) / self.normalisation()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pdf_integrates_to_one_and_matches_sample() {
        let band = Band::new(300.0, 700.0).unwrap();
        let idx = RefractiveIndex::named("water").unwrap();
        let sampler = WavelengthSampler::new(0.98, &idx, band).unwrap();
        let integral = crate::quadrature::composite(|w| sampler.pdf(w), 300.0, 700.0, 400);
        assert!((integral - 1.0).abs() < 1e-9, "{integral}");
        for xi in [0.0, 0.1, 0.5, 0.9, 0.999] {
            let (w, p) = sampler.sample(xi);
            assert!((300.0..=700.0).contains(&w));
            assert!((p - sampler.pdf(w)).abs() < 1e-9 * p.max(1e-12));
            assert!((sampler.probability_between(w, 700.0) - xi).abs() < 1e-9);
        }
    }

    #[test]
    fn dispersive_pdf_is_frank_tamm_to_interpolation_accuracy() {
        let band = Band::new(300.0, 700.0).unwrap();
        let idx = RefractiveIndex::named("water").unwrap();
        let beta = 0.98;
        let sampler = WavelengthSampler::new(beta, &idx, band).unwrap();
        let total = crate::frank_tamm::photons_per_cm(1.0, beta, &idx, band);
        let mut worst = 0.0f64;
        for k in 0..=1000 {
            let w = 300.0 + 0.4 * k as f64;
            let exact = crate::frank_tamm::photons_per_cm_per_nm(1.0, beta, &idx, w) / total;
            worst = worst.max((sampler.pdf(w) / exact - 1.0).abs());
        }
        // Measured 8e-8 with 256 intervals.
        assert!(worst < 2e-7, "{worst}");
    }

    #[test]
    fn constant_index_is_exact_frank_tamm() {
        let band = Band::new(300.0, 700.0).unwrap();
        let sampler = WavelengthSampler::new(0.9, &RefractiveIndex::constant(1.5), band).unwrap();
        let c = 1.0 / (1.0 / 300.0 - 1.0 / 700.0);
        for w in [300.0, 450.0, 700.0] {
            assert!((sampler.pdf(w) - c / (w * w)).abs() < 1e-12 * c);
        }
    }

    #[test]
    fn no_sampler_below_threshold() {
        let band = Band::new(300.0, 700.0).unwrap();
        assert!(
            WavelengthSampler::new(0.7, &RefractiveIndex::named("water").unwrap(), band).is_none()
        );
    }
}
