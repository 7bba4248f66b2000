//! The photon pass: photons traced from the lights in fixed chunks, in parallel, their deposits at the
//! visible points reduced in chunk order (so the sums never depend on the thread count).

use super::camera::VisiblePoints;
use super::wavelengths::{bsdf_at, keep_hero_wavelength, photon_hero_slot};
use super::{CherenkovEstimator, Iteration};
use crate::light::LightSampler;
use cherenkov_core::math::Vec3;
use cherenkov_core::ray::spawn_ray;
use cherenkov_core::spectrum::{SampledSpectrum, N_WAVELENGTHS};
use cherenkov_core::SurfaceHit;
use cherenkov_shading::TransportMode;
use rayon::prelude::*;

/// Photons per parallel work chunk: fixed, so results never depend on the thread count (nor on
/// this value: photon j's random stream is keyed by j and its deposits are added in photon order).
/// Small enough that a wave of chunks splits evenly over the threads.
pub(super) const PHOTON_CHUNK: u64 = 512;
/// Chunks traced before their deposits are reduced (bounds the memory of deposit lists). A wave is
/// added up while the next one is traced, so the serial reduction hides behind the tracing except
/// for the last wave of an iteration.
pub(super) const CHUNKS_PER_WAVE: u64 = 32;

/// Pixels per task when the per-pixel sums are cleared.
const CLEAR_CHUNK: usize = 16_384;

/// Traces photons `photons` and appends their deposits (visible point, flux) in order.
fn trace_photons(
    ctx: &Iteration,
    photons: std::ops::Range<u64>,
    vis: &VisiblePoints,
    light_sampler: &LightSampler,
    connected_lights: &[bool],
    deposits: &mut Vec<(u32, SampledSpectrum)>,
    times: &mut Vec<f32>,
) {
    let Iteration {
        scene,
        settings,
        w,
        index: iteration,
        ..
    } = *ctx;
    for j in photons {
        let hero = photon_hero_slot(j);
        let mut sampler = super::photon_sampler(settings.seed, iteration, j);
        let Some((li, pmf)) = light_sampler.sample(sampler.get_1d()) else {
            return;
        };
        let light = &scene.lights[li];
        // A Cherenkov light whose direct light the camera pass connects to deposits from the
        // second hit on, or not at all with the connection alone.
        let connected = !light.reachable_by_nee()
            && settings.cherenkov.connects()
            && connected_lights.get(li).copied().unwrap_or(false);
        if connected && settings.cherenkov == CherenkovEstimator::Connection {
            continue;
        }
        // The photon carries the iteration's wavelengths rotated to its hero slot; its throughput is
        // rotated back (`unrotated`) where it meets a visible point.
        let wr = w.rotated(hero);
        let w = &wr;
        let (u1, u2) = (sampler.get_2d(), sampler.get_2d());
        // A transient render keeps the photon's clock (emission time, medium; time.rs).
        let (le, mut clock) = match (ctx.time, light) {
            (Some(_), crate::light::Light::Cherenkov(c)) => {
                let Some((le, seg)) = c.sample_le_segment(u1, u2, w) else {
                    continue;
                };
                let t = c.emission_time_ns(seg, le.ray.o);
                let clock = match c.emission_index(seg) {
                    Some(index) => super::time::Clock::inside(t, w.lambda[0], index),
                    None => super::time::Clock::new(t, w.lambda[0]),
                };
                (le, Some(clock))
            }
            (time, _) => {
                let Some(le) = light.sample_le(&scene.geometry, u1, u2, w) else {
                    continue;
                };
                (le, time.map(|_| super::time::Clock::new(0.0, w.lambda[0])))
            }
        };
        let denom = pmf * le.pdf_pos * le.pdf_dir;
        if !(denom > 0.0) || le.l.is_black() {
            continue;
        }
        let cos = if le.n == Vec3::ZERO {
            1.0
        } else {
            le.n.dot(le.ray.d.normalize()).abs()
        };
        let mut beta = le.l * (cos / denom);
        let first_deposit = if light.reachable_by_nee() || connected {
            2
        } else {
            1
        };
        let mut ray = le.ray;
        let mut hits = 0u32;
        // A photon whose direction depends on its wavelength (a Cherenkov cone) carries the first only.
        let mut single = light.emits_one_wavelength();
        if single {
            keep_hero_wavelength(&mut beta);
        }
        while let Some(hit) = scene.intersect_surface(&ray) {
            hits += 1;
            let wi = -ray.d.normalize();
            if let (Some(c), Some(setup)) = (clock.as_mut(), ctx.time) {
                c.leg(setup, ray.o, hit.p);
            }
            // With the connection and photons both, the first hit nearer than `near` to the
            // emitting point is the photons' (the connection skips it).
            let near_first =
                connected && hits == 1 && (hit.p - le.ray.o).length_squared() < ctx.near * ctx.near;
            // The photon's throughput in the iteration's wavelength order, as it arrived (before
            // a dispersive surface keeps one wavelength).
            let flux = beta.unrotated(hero);
            let u = sampler.get_1d();
            let bsdf = bsdf_at(scene, &hit, w, &mut single, &mut beta, u);
            // Visible points lie on surfaces with a non-specular part only: a photon on a purely
            // specular surface (glass, a mirror) is not light arriving at any of them, even within
            // the radius of one (a water surface 2 mm above a floor counted its photons on the floor).
            if (hits >= first_deposit || near_first) && bsdf.flags().has_non_specular() {
                deposit(ctx, vis, &hit, wi, hits, flux, deposits);
                if let Some(c) = &clock {
                    times.resize(deposits.len(), c.t as f32);
                }
            }
            if hits >= settings.max_depth {
                break;
            }
            let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
            let Some(bs) = bsdf.sample_f(wi, uc, u2, TransportMode::Importance) else {
                break;
            };
            if !(bs.pdf > 0.0) || bs.f.is_black() {
                break;
            }
            let new_beta = beta * bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
            // Russian roulette on the change in throughput (pbrt-v3's rule).
            let old = beta.max_value();
            if !(old > 0.0) {
                break;
            }
            let q = (1.0 - new_beta.max_value() / old).max(0.0);
            if sampler.get_1d() < q {
                break;
            }
            beta = new_beta / (1.0 - q);
            if beta.has_non_finite() || beta.is_black() {
                break;
            }
            if let (Some(c), Some(setup)) = (clock.as_mut(), ctx.time) {
                c.bounce(setup, &hit, wi, bs.wi);
            }
            ray = spawn_ray(hit.p, hit.ng, bs.wi);
        }
    }
}

/// Deposits a photon of throughput `flux` (in the iteration's wavelength order), arrived from `wi` at
/// `hit` as its `hits`-th hit, at every visible point whose search sphere holds the hit.
#[inline]
pub(super) fn deposit(
    ctx: &Iteration,
    vis: &VisiblePoints,
    hit: &SurfaceHit,
    wi: Vec3,
    hits: u32,
    flux: SampledSpectrum,
    deposits: &mut Vec<(u32, SampledSpectrum)>,
) {
    let (vps, grid, keys, spheres) = (&vis.vps, &vis.grid, &vis.keys, &vis.spheres);
    let max_depth = ctx.settings.max_depth;
    let n_face = if hit.ng.dot(wi) >= 0.0 {
        hit.ng
    } else {
        -hit.ng
    };
    for &v in grid.candidates(hit.p) {
        let s = spheres[v as usize];
        if (Vec3::new(s[0], s[1], s[2]) - hit.p).length_squared() > s[3] {
            continue;
        }
        let k = &keys[v as usize];
        // Photons from the far side count only where the BSDF transmits.
        if (!k.transmits && k.n_face.dot(n_face) <= 0.0) || hits + k.depth > max_depth + 1 {
            continue;
        }
        let f = if k.lambertian {
            // What Bsdf::f does for a Lambertian lobe: both directions on the camera's side
            // of the shading and the geometric normal.
            if wi.dot(k.ns_face) > 0.0 && wi.dot(k.n_face) > 0.0 {
                k.f
            } else {
                SampledSpectrum::zero()
            }
        } else {
            let Some(vp) = &vps[v as usize] else { continue };
            vp.bsdf(ctx.scene, ctx.w)
                .f(vp.wo, wi, TransportMode::Radiance)
        };
        if !f.is_black() {
            deposits.push((v, flux * f));
        }
    }
}

/// Per-pixel photon sums of one iteration, and the deposit lists of one wave of chunks: allocated once
/// per render and refilled by every iteration.
pub(super) struct PhotonSums {
    /// Per pixel, the flux arriving at its visible point (times the BSDF), in the iteration's
    /// wavelength order.
    pub(super) phi: Vec<[f64; N_WAVELENGTHS]>,
    /// Per pixel, the photons that arrived (only for pbrt-v3's per-pixel radius update; else empty).
    pub(super) counts: Vec<u32>,
    /// Deposit lists, one per chunk of two waves (the surface photon pass traces one wave while it
    /// adds up the other; the volume pass uses the first wave's).
    pub(super) lists: Vec<Vec<(u32, SampledSpectrum)>>,
    /// A transient render's photon time of each deposit, ns (time.rs); empty otherwise.
    pub(super) times: Vec<Vec<f32>>,
}

impl PhotonSums {
    /// Sums for `npix` pixels, with photon counts if `count_photons`.
    pub(super) fn new(npix: usize, count_photons: bool) -> Self {
        PhotonSums {
            phi: vec![[0.0f64; N_WAVELENGTHS]; npix],
            counts: vec![0u32; if count_photons { npix } else { 0 }],
            lists: (0..2 * CHUNKS_PER_WAVE).map(|_| Vec::new()).collect(),
            times: (0..2 * CHUNKS_PER_WAVE).map(|_| Vec::new()).collect(),
        }
    }
}

/// Photon pass: traces the iteration's `photons` photons in chunks of [`PHOTON_CHUNK`], a wave of
/// [`CHUNKS_PER_WAVE`] chunks in parallel, and adds their deposits to `sums` in chunk order.
pub(super) fn photon_pass(
    ctx: &Iteration,
    photons: u64,
    vis: &VisiblePoints,
    sums: &mut PhotonSums,
    mut time_sums: Option<&mut super::time::TimeSums>,
) {
    let light_sampler =
        LightSampler::for_wavelengths(&ctx.scene.lights, &ctx.scene.geometry, ctx.w);
    // Per light: a Cherenkov light the camera pass connects to (empty with photons only).
    let connected: Vec<bool> = if ctx.settings.cherenkov.connects() {
        let nee = ctx.scene.nee_lights();
        nee.connectors.iter().map(|c| c.is_some()).collect()
    } else {
        Vec::new()
    };
    if let Some(t) = time_sums.as_deref_mut() {
        t.phi.fill([0.0; N_WAVELENGTHS]);
    }
    let PhotonSums {
        phi,
        counts,
        lists,
        times,
    } = sums;
    // Cleared in parallel: at 512x512 the sums are 8 MB.
    phi.par_chunks_mut(CLEAR_CHUNK)
        .for_each(|c| c.fill([0.0; N_WAVELENGTHS]));
    counts.par_chunks_mut(CLEAR_CHUNK).for_each(|c| c.fill(0));
    let chunks = photons.div_ceil(PHOTON_CHUNK);
    type Wave<'a> = (&'a mut [Vec<(u32, SampledSpectrum)>], &'a mut [Vec<f32>]);
    let trace_wave = |c0: u64, (wave, wave_times): Wave| {
        let c1 = (c0 + CHUNKS_PER_WAVE).min(chunks);
        let n = (c1 - c0) as usize;
        let (wave, wave_times) = (&mut wave[..n], &mut wave_times[..n]);
        wave.par_iter_mut()
            .zip(wave_times.par_iter_mut())
            .enumerate()
            .with_max_len(1)
            .for_each(|(k, (deposits, times))| {
                let first = (c0 + k as u64) * PHOTON_CHUNK;
                let count = PHOTON_CHUNK.min(photons - first);
                deposits.clear();
                times.clear();
                trace_photons(
                    ctx,
                    first..first + count,
                    vis,
                    &light_sampler,
                    &connected,
                    deposits,
                    times,
                );
            });
        n
    };
    // Two sets of lists: while one wave is traced in parallel, the previous one is added up (on
    // the thread that joins), in chunk order, so the sums are those of one wave after the other.
    let (mut ready, mut next) = lists.split_at_mut(CHUNKS_PER_WAVE as usize);
    let (mut ready_t, mut next_t) = times.split_at_mut(CHUNKS_PER_WAVE as usize);
    let mut filled = if chunks > 0 {
        trace_wave(0, (ready, ready_t))
    } else {
        0
    };
    let mut c0 = CHUNKS_PER_WAVE;
    while filled > 0 {
        let mut reduce = || {
            for list in &ready[..filled] {
                for (v, f) in list {
                    let acc = &mut phi[*v as usize];
                    for k in 0..N_WAVELENGTHS {
                        acc[k] += f[k] as f64;
                    }
                    if let Some(c) = counts.get_mut(*v as usize) {
                        *c += 1;
                    }
                }
            }
            if let (Some(t), Some(setup)) = (time_sums.as_deref_mut(), ctx.time) {
                let (h, vps) = (ctx.time_kernel_ns, &vis.vps);
                super::time::reduce_wave(setup, h, vps, (&ready[..filled], &ready_t[..filled]), t);
            }
        };
        let traced = if c0 < chunks {
            rayon::join(reduce, || trace_wave(c0, (next, next_t))).1
        } else {
            reduce();
            0
        };
        std::mem::swap(&mut ready, &mut next);
        std::mem::swap(&mut ready_t, &mut next_t);
        filled = traced;
        c0 += CHUNKS_PER_WAVE;
    }
}
