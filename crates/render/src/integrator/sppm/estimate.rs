//! The per-pixel estimate of an iteration: direct light plus the photon density at the visible point,
//! with the iteration's global radius (added to the film every iteration), or with pbrt-v3's per-pixel
//! radius update (accumulated over the iterations and added once at the end).

use super::camera::VisiblePoint;
use super::photons::PhotonSums;
use cherenkov_core::math::PI;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_film::Film;
use rayon::prelude::*;

/// Rows per parallel task of the per-pixel estimate (colour conversion and film sample): a few
/// hundred flops a pixel, so tasks of a few rows keep rayon's scheduling cost small. Any value gives
/// the same image.
const ESTIMATE_ROWS_PER_TASK: u32 = 4;

/// Per-pixel state of pbrt-v3's radius update.
#[derive(Clone, Copy, Debug)]
pub(super) struct PixelRadius {
    r: f32,
    n: f64,
    tau: [f64; 3],
    ld: [f64; 3],
}

impl PixelRadius {
    /// A pixel before its first iteration, with radius `r0`.
    pub(super) fn new(r0: f32) -> Self {
        PixelRadius {
            r: r0,
            n: 0.0,
            tau: [0.0; 3],
            ld: [0.0; 3],
        }
    }

    /// The squared search radius of the pixel's next iteration.
    pub(super) fn r2(&self) -> f32 {
        self.r * self.r
    }
}

/// The flux arriving at pixel `i`'s visible point times its camera throughput (zero without one).
fn indirect(
    vps: &[Option<VisiblePoint>],
    phi: &[[f64; N_WAVELENGTHS]],
    i: usize,
) -> SampledSpectrum {
    let mut indirect = SampledSpectrum::zero();
    if let Some(vp) = &vps[i] {
        for k in 0..N_WAVELENGTHS {
            indirect[k] = phi[i][k] as f32;
        }
        indirect *= vp.beta;
    }
    indirect
}

/// The factor from a pixel's photon flux sum to its radiance estimate: 1 / (photons pi r^2).
pub(super) fn density_scale(photons: u64, r2: f32) -> f32 {
    let inv_area_photons = 1.0 / (photons as f64 * PI as f64);
    (inv_area_photons / r2 as f64) as f32
}

/// Adds the iteration's estimate (flux sums times `scale`, [`density_scale`]) to `film`, one sample
/// of weight 1 per pixel, bands of rows in parallel (each pixel is written by one task, and the
/// film's fixed-point sums do not depend on the order). The direct light is `lds` (at the
/// iteration's wavelengths) plus `direct_rgb` (already in colour).
pub(super) fn add_global_estimate(
    film: &mut Film,
    w: &SampledWavelengths,
    (lds, direct_rgb): (&[SampledSpectrum], &[[f32; 3]]),
    vps: &[Option<VisiblePoint>],
    sums: &PhotonSums,
    scale: f32,
) {
    let b = film.bounds();
    let width = (b.x1 - b.x0) as usize;
    let to_xyz = cherenkov_shading::SampledToXyz::new(w);
    film.rows_mut(ESTIMATE_ROWS_PER_TASK)
        .into_par_iter()
        .with_max_len(1)
        .for_each(|mut band| {
            let bb = band.bounds();
            for y in bb.y0..bb.y1 {
                for x in bb.x0..bb.x1 {
                    let i = (y - b.y0) as usize * width + (x - b.x0) as usize;
                    let c = cherenkov_shading::xyz_to_linear_srgb(
                        to_xyz.xyz(lds[i] + indirect(vps, &sums.phi, i) * scale),
                    );
                    band.add_sample(x, y, std::array::from_fn(|k| c[k] + direct_rgb[i][k]), 1.0);
                }
            }
        });
}

/// pbrt-v3's update: accumulates each pixel's direct light, shrinks its radius by its photon count
/// and rescales its flux sum.
pub(super) fn update_pixel_radii(
    states: &mut [PixelRadius],
    w: &SampledWavelengths,
    (lds, direct_rgb): (&[SampledSpectrum], &[[f32; 3]]),
    vps: &[Option<VisiblePoint>],
    sums: &PhotonSums,
    alpha: f64,
) {
    for (i, s) in states.iter_mut().enumerate() {
        let c = crate::color::to_linear_srgb(lds[i], w);
        let ld: [f32; 3] = std::array::from_fn(|k| c[k] + direct_rgb[i][k]);
        let tau_i = crate::color::to_linear_srgb(indirect(vps, &sums.phi, i), w);
        for (acc, v) in s.ld.iter_mut().zip(ld) {
            *acc += v as f64;
        }
        let m = sums.counts[i] as f64;
        if m > 0.0 {
            let n_new = s.n + alpha * m;
            let r_new = s.r * ((n_new / (s.n + m)).sqrt() as f32);
            let shrink = (r_new as f64 * r_new as f64) / (s.r as f64 * s.r as f64);
            for (acc, v) in s.tau.iter_mut().zip(tau_i) {
                *acc = (*acc + v as f64) * shrink;
            }
            s.n = n_new;
            s.r = r_new;
        }
    }
}

/// Adds the per-pixel-radius estimate of `iters` iterations of `photons` photons each to `film`, one
/// sample per pixel of weight `iters` (so merged films weigh renders by their iteration counts).
pub(super) fn add_pixel_estimate(
    film: &mut Film,
    states: &[PixelRadius],
    iters: f64,
    photons: u64,
) {
    let b = film.bounds();
    for (i, s) in states.iter().enumerate() {
        let (x, y) = super::pixel_at(b, i);
        let area = PI as f64 * s.r as f64 * s.r as f64;
        let rgb: [f32; 3] = std::array::from_fn(|c| {
            (s.ld[c] / iters + s.tau[c] / (iters * photons as f64 * area)) as f32
        });
        film.add_sample(x, y, rgb, iters as f32);
    }
}
