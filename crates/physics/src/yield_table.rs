//! dN/dx tabulated against beta for one (charge, medium, band), for callers that need the band yield of
//! many track segments: a table lookup instead of a dispersive band integral per call.
//!
//! The table variable is x = 1 - 1/(beta n_max)^2, n_max the largest index in the band: for a constant
//! index the yield is exactly linear in x, and for a dispersive one nearly so away from threshold. Nodes are
//! uniform in x over [0, 1 - 1/n_max^2] (beta from threshold to 1), 1024 intervals, linearly interpolated;
//! below threshold the yield is zero. Against [`crate::frank_tamm::photons_per_cm`] the relative error is
//! 1.2e-4 at most for water and N-BK7 over 300-700 nm wherever the yield exceeds 1 % of its beta = 1 value
//! (where it is smaller, the error is 1e-6 of that value), and zero to rounding for a constant index.

use crate::band::Band;
use crate::frank_tamm::photons_per_cm;
use crate::refractive_index::RefractiveIndex;

/// Intervals of the table.
const INTERVALS: usize = 1024;

/// Band-integrated photon yield per cm as a function of beta.
#[derive(Clone, Debug)]
pub struct YieldTable {
    n_max: f64,
    beta_threshold: f64,
    step: f64,
    photons_per_cm: Vec<f64>,
}

impl YieldTable {
    /// The table for charge `charge_e` in `index` over `band`.
    pub fn new(charge_e: f64, index: &RefractiveIndex, band: Band) -> YieldTable {
        let n_max = index.max_n_in(band.from_nm, band.to_nm);
        let beta_threshold = (1.0 / n_max).min(1.0);
        let step = (1.0 - 1.0 / (n_max * n_max)).max(0.0) / INTERVALS as f64;
        let photons_per_cm = (0..=INTERVALS)
            .map(|i| {
                let x = step * i as f64;
                let beta = (1.0 / (n_max * n_max * (1.0 - x))).sqrt().min(1.0);
                photons_per_cm(charge_e, beta, index, band)
            })
            .collect();
        YieldTable {
            n_max,
            beta_threshold,
            step,
            photons_per_cm,
        }
    }

    /// The lowest beta that emits in the band.
    pub fn beta_threshold(&self) -> f64 {
        self.beta_threshold
    }

    /// dN/dx in photons per cm at speed `beta` (zero at or below threshold).
    pub fn photons_per_cm(&self, beta: f64) -> f64 {
        if beta.is_nan() || beta <= self.beta_threshold || self.step <= 0.0 {
            return 0.0;
        }
        let bn = beta.min(1.0) * self.n_max;
        let x = ((1.0 - 1.0 / (bn * bn)) / self.step).min(INTERVALS as f64);
        let i = (x as usize).min(INTERVALS - 1);
        let t = x - i as f64;
        self.photons_per_cm[i] + t * (self.photons_per_cm[i + 1] - self.photons_per_cm[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_direct_integral() {
        let band = Band::new(300.0, 700.0).unwrap();
        for name in ["water", "glass-BK7", "air"] {
            let idx = RefractiveIndex::named(name).unwrap();
            let table = YieldTable::new(-1.0, &idx, band);
            let top = photons_per_cm(-1.0, 1.0, &idx, band);
            let (mut worst_rel, mut worst_abs) = (0.0f64, 0.0f64);
            for k in 0..400 {
                let beta = table.beta_threshold() * 0.99
                    + (1.0 - table.beta_threshold() * 0.99) * k as f64 / 399.0;
                let direct = photons_per_cm(-1.0, beta, &idx, band);
                let got = table.photons_per_cm(beta);
                if direct > 0.01 * top {
                    worst_rel = worst_rel.max((got - direct).abs() / direct);
                } else {
                    worst_abs = worst_abs.max((got - direct).abs() / top);
                }
            }
            println!("{name}: worst relative error {worst_rel:.2e}, near threshold {worst_abs:.2e} of the top yield");
            assert!(worst_rel < 2e-4, "{name}: {worst_rel}");
            assert!(worst_abs < 1e-4, "{name}: {worst_abs}");
            assert_eq!(table.photons_per_cm(0.5), 0.0);
        }
        let constant = YieldTable::new(1.0, &RefractiveIndex::constant(1.5), band);
        for beta in [0.7, 0.8, 0.9, 0.99] {
            let direct = photons_per_cm(1.0, beta, &RefractiveIndex::constant(1.5), band);
            assert!((constant.photons_per_cm(beta) - direct).abs() <= 1e-12 * direct.max(1.0));
        }
    }
}
