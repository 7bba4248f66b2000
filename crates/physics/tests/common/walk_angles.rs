//! Angular statistics of random walks of electrons in water, shared by the convergence test
//! (`tests/walk_convergence.rs`) and the program that prints the table of docs/validation.md
//! (`examples/walk_convergence.rs`).
//!
//! Electrons start at the origin along +z and walk to the Cherenkov threshold of water (the renderer's
//! cutoff). Every step emits its photons over 360-830 nm (the mean of the band yields at its ends times
//! its length) on the cone of its mid-step beta at n(450 nm) about its direction; the histogram bins the
//! angle between a photon and +z in 10-degree bins, the azimuth about the step integrated exactly, and is
//! normalised per track before averaging over tracks (so a track is one sample and the standard errors
//! are those of independent samples).

#![allow(dead_code)]

use cherenkov_physics::vector::Vec3;
use cherenkov_physics::{
    transport, Band, Material, Particle, SplitMix64, Substance, SubstanceLookup, TrackSegment,
    TransportSettings, YieldTable,
};
use std::f64::consts::PI;

/// Histogram bin width, degrees.
pub const BIN_DEG: f64 = 10.0;
/// Histogram bins over 0-180 degrees.
pub const BINS: usize = 18;

struct Pool(Material);

impl SubstanceLookup for Pool {
    fn medium_at(&self, _: Vec3) -> Option<usize> {
        Some(0)
    }
    fn distance_to_boundary_cm(&self, _: Vec3, _: Vec3) -> f64 {
        f64::INFINITY
    }
    fn material(&self, _: usize) -> &Material {
        &self.0
    }
}

/// What a set of walks at one step scale gives.
pub struct WalkStats {
    /// The factor the default step limits were multiplied by.
    pub scale: f64,
    /// Mean steps per track.
    pub steps: f64,
    /// rms angle between the direction at threshold and +z, rad.
    pub rms_deflection_rad: f64,
    /// Standard error of the rms deflection, rad.
    pub rms_deflection_se_rad: f64,
    /// Share of the photons emitted along +z exactly (a first step with no deflection).
    pub undeflected: f64,
    /// Mean photon share per bin.
    pub hist: [f64; BINS],
    /// Standard error of each share.
    pub hist_se: [f64; BINS],
}

/// Adds to `hist`, with weight `w`, the shares of the photons of a step at angle `alpha` to +z on a cone
/// of half-angle `theta` that leave in each bin.
fn add_cone(hist: &mut [f64; BINS], alpha: f64, theta: f64, w: f64) {
    let (ca, sa, ct, st) = (alpha.cos(), alpha.sin(), theta.cos(), theta.sin());
    // The azimuth in [0, pi] about the step at which a photon's angle to +z is psi.
    let phi = |psi: f64| {
        if sa * st < 1e-12 {
            return if psi.cos() >= ca * ct { PI } else { 0.0 };
        }
        ((ca * ct - psi.cos()) / (sa * st)).clamp(-1.0, 1.0).acos()
    };
    let mut prev = phi(0.0);
    for (b, h) in hist.iter_mut().enumerate() {
        let next = phi(((b + 1) as f64 * BIN_DEG).to_radians());
        *h += w * (prev - next).abs() / PI;
        prev = next;
    }
}

/// Walks `tracks` electrons of `energy_mev` with the default limits times `scale`, from `seed`.
pub fn measure(energy_mev: f64, scale: f64, tracks: usize, seed: u64) -> WalkStats {
    let water = Substance::named("water").expect("water is a named medium");
    let pool = Pool(water.material.clone());
    let band = Band::VISIBLE;
    let e = Particle::ELECTRON;
    let n = water.refractive_index.n(450.0);
    let cutoff =
        e.threshold_kinetic_energy_mev(water.refractive_index.max_n_in(band.from_nm, band.to_nm));
    let settings = TransportSettings::random_walk(cutoff).with_step_scale(scale);
    let yields = YieldTable::new(-1.0, &water.refractive_index, band);
    let mut rng = SplitMix64::new(seed);
    let mut segs: Vec<TrackSegment> = Vec::new();
    let (mut steps, mut dev2, mut dev4, mut undeflected, mut total) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut sum, mut sum2) = ([0.0; BINS], [0.0; BINS]);
    for _ in 0..tracks {
        transport(
            &e,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            energy_mev,
            &pool,
            &settings,
            &mut rng,
            &mut segs,
        )
        .expect("a valid start");
        steps += segs.len() as f64;
        let last = segs.last().expect("at least one step").direction;
        let a2 = last[2].clamp(-1.0, 1.0).acos().powi(2);
        dev2 += a2;
        dev4 += a2 * a2;
        let mut hist = [0.0; BINS];
        let mut photons = 0.0;
        for s in &segs {
            let w = s.mean_photons(
                yields.photons_per_cm(s.beta_start),
                yields.photons_per_cm(s.beta_end),
            );
            if w.is_nan() || w <= 0.0 {
                continue;
            }
            photons += w;
            if s.direction == [0.0, 0.0, 1.0] {
                undeflected += w;
            }
            let beta = 0.5 * (s.beta_start + s.beta_end);
            let theta = (1.0 / (beta * n)).min(1.0).acos();
            add_cone(&mut hist, s.direction[2].clamp(-1.0, 1.0).acos(), theta, w);
        }
        total += photons;
        for b in 0..BINS {
            let f = hist[b] / photons.max(1e-300);
            sum[b] += f;
            sum2[b] += f * f;
        }
    }
    let k = tracks as f64;
    let (mut hist, mut hist_se) = ([0.0; BINS], [0.0; BINS]);
    for b in 0..BINS {
        hist[b] = sum[b] / k;
        hist_se[b] = ((sum2[b] / k - hist[b] * hist[b]).max(0.0) / (k - 1.0)).sqrt();
    }
    let (m2, m4) = (dev2 / k, dev4 / k);
    WalkStats {
        scale,
        steps: steps / k,
        rms_deflection_rad: m2.sqrt(),
        // The rms is sqrt(mean of a^2): its error is that of the mean over 2 sqrt(mean).
        rms_deflection_se_rad: ((m4 - m2 * m2).max(0.0) / (k - 1.0)).sqrt() / (2.0 * m2.sqrt()),
        undeflected: undeflected / total.max(1e-300),
        hist,
        hist_se,
    }
}

/// The total-variation distance between two histograms of shares: half the sum of the absolute
/// differences, the largest difference in the share of photons any set of bins can show.
pub fn total_variation(a: &WalkStats, b: &WalkStats) -> f64 {
    0.5 * a
        .hist
        .iter()
        .zip(&b.hist)
        .map(|(x, y)| (x - y).abs())
        .sum::<f64>()
}

/// The total-variation distance that statistical noise alone gives between two independent sets like
/// `a` and `b` (the expected sum of |N(0, se_a^2 + se_b^2)| over bins, halved).
pub fn noise_total_variation(a: &WalkStats, b: &WalkStats) -> f64 {
    0.5 * a
        .hist_se
        .iter()
        .zip(&b.hist_se)
        .map(|(x, y)| (x * x + y * y).sqrt() * (2.0 / PI).sqrt())
        .sum::<f64>()
}
