//! Time-resolved SPPM (docs/transient.md): the camera sub-path keeps its travel time to the visible
//! point, a photon its emission time plus its travel time, and a deposit lands in the time bins of
//! their sum (the time at the sensor), or of the photon's time alone (unwarped: the time at the
//! visible point), spread by a box kernel whose half-width shrinks with the search radius.
//!
//! Light travels each straight leg at the group velocity c / n_g(lambda) of the dielectric it is in
//! (`RefractiveIndex::group_index`). Which dielectric: a path starts in vacuum (a Cherenkov photon in
//! the medium of its emitting segment, the camera in the closed dielectric around it, if any) and toggles between vacuum and a dielectric's medium at every
//! transmission through a dielectric surface, so nested dielectrics are not followed (a leg inside
//! glass inside water counts as glass, the leg after it as vacuum).

use super::camera::VisiblePoint;
use crate::scene::RenderScene;
pub(super) use crate::transient::Clock;
pub use crate::transient::TransientSetup;
use crate::transient::ViewTimes;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_film::{TimeBins, TransientFilm};
use rayon::prelude::*;

/// Per pixel and bin, the photon flux of an iteration, and the deposit times of a wave of chunks.
pub(super) struct TimeSums {
    /// Per pixel, per bin: flux in the iteration's wavelength order.
    pub(super) phi: Vec<[f64; N_WAVELENGTHS]>,
}

impl TimeSums {
    /// Sums for `npix` pixels of `bins` bins.
    pub(super) fn new(npix: usize, bins: &TimeBins) -> Self {
        TimeSums {
            phi: vec![[0.0; N_WAVELENGTHS]; npix * bins.count as usize],
        }
    }
}

/// One chunk's deposits: (visible point, flux).
type DepositList = Vec<(u32, SampledSpectrum)>;

/// Adds the deposits of one wave (`lists`, with their photon times in `times`) to the
/// per-bin sums: at visible point v with camera time t_v, a deposit of photon time t counts at
/// t + t_v (t unwarped), spread by the kernel of half-width `h` ns.
pub(super) fn reduce_wave(
    setup: &TransientSetup,
    h: f64,
    vps: &[Option<VisiblePoint>],
    (lists, times): (&[DepositList], &[Vec<f32>]),
    out: &mut TimeSums,
) {
    let nb = setup.bins.count as usize;
    for (list, times) in lists.iter().zip(times) {
        for ((v, f), t) in list.iter().zip(times) {
            let v = *v as usize;
            let cam = if setup.unwarped {
                0.0
            } else {
                vps[v].as_ref().map_or(0.0, |p| p.time as f64)
            };
            setup.bins.spread(*t as f64 + cam, h, |k, frac| {
                let acc = &mut out.phi[v * nb + k as usize];
                for c in 0..N_WAVELENGTHS {
                    acc[c] += f[c] as f64 * frac;
                }
            });
        }
    }
}

/// Adds the iteration's transient estimate to `film`: per pixel and bin, the bin's photon flux
/// times the camera throughput and `scale` (as the steady estimate), converted to colour; the
/// direct light (`lds` at the iteration's wavelengths plus `direct_rgb`) in the bin of the visible
/// point's camera time (time 0 unwarped or without a visible point), and the direct view's splats
/// (`views`) in the bins of their own times.
pub(super) fn add_transient_estimate(
    setup: &TransientSetup,
    film: &mut TransientFilm,
    w: &SampledWavelengths,
    (lds, direct_rgb, views): (&[SampledSpectrum], &[[f32; 3]], &ViewTimes),
    vps: &[Option<VisiblePoint>],
    sums: &TimeSums,
    scale: f32,
) {
    let nb = setup.bins.count as usize;
    let rejected: u64 = film
        .sums_mut()
        .par_chunks_mut(nb)
        .enumerate()
        .with_min_len(64)
        .map(|(i, pixel)| {
            let mut rejected = 0u64;
            let vp = vps[i].as_ref();
            let direct_at = if setup.unwarped {
                0.0
            } else {
                vp.map_or(0.0, |p| p.time as f64)
            };
            let mut direct = crate::color::to_linear_srgb(lds[i], w);
            for (d, e) in direct.iter_mut().zip(direct_rgb[i]) {
                *d += e;
            }
            let direct_bin = setup.bins.bin_of(direct_at).map(|k| k as usize);
            for (k, (sum, phi)) in pixel.iter_mut().zip(&sums.phi[i * nb..]).enumerate() {
                let mut rgb = [0.0f32; 3];
                let mut any = false;
                if let Some(vp) = vp {
                    if phi.iter().any(|v| *v != 0.0) {
                        let mut ind = SampledSpectrum::zero();
                        for c in 0..N_WAVELENGTHS {
                            ind[c] = phi[c] as f32;
                        }
                        ind *= vp.beta;
                        rgb = crate::color::to_linear_srgb(ind * scale, w);
                        any = true;
                    }
                }
                if direct_bin == Some(k) && direct.iter().any(|v| *v != 0.0) {
                    for (a, d) in rgb.iter_mut().zip(direct) {
                        *a += d;
                    }
                    any = true;
                }
                if any && !TransientFilm::add_into(sum, rgb) {
                    rejected += 1;
                }
            }
            for v in views.of(i) {
                if let Some(k) = setup.bins.bin_of(v.t_ns) {
                    if !TransientFilm::add_into(&mut pixel[k as usize], v.rgb) {
                        rejected += 1;
                    }
                }
            }
            rejected
        })
        .sum();
    film.add_rejected(rejected);
}

/// Why a transient render of `scene` with `settings` cannot be made, if it cannot.
pub(super) fn check(
    scene: &RenderScene,
    settings: &super::SppmSettings,
    setup: &TransientSetup,
    film: &cherenkov_film::Film,
    transient: &TransientFilm,
) -> Result<(), String> {
    if scene.has_media() {
        return Err("time-resolved rendering does not support participating media yet".into());
    }
    if settings.radius_update == super::RadiusUpdate::Pixel {
        return Err(
            "time-resolved rendering needs the global radius schedule (radiusupdate \"global\")"
                .into(),
        );
    }
    if settings.cherenkov.connects() {
        return Err(format!(
            "time-resolved rendering renders Cherenkov light by photons: cherenkovestimator '{}' is not supported (use photons)",
            settings.cherenkov.name()
        ));
    }
    cherenkov_film::transient::check_transient_size(film.bounds().area(), setup.bins.count)?;
    if transient.bounds() != film.bounds() || transient.bins() != setup.bins {
        return Err("the transient film does not match the film or the time bins".into());
    }
    Ok(())
}
