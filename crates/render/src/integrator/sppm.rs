//! Spectral stochastic progressive photon mapping (Hachisuka & Jensen 2009) whose iterations merge
//! exactly.
//!
//! Iteration i is a pure function of (scene, settings, seed, i):
//! - its wavelengths: four wavelengths stratified over iterations ([`iteration_wavelengths`]), shared
//!   by the camera pass and the photon pass, so a photon and the visible point it lands on agree on
//!   lambda. A wavelength-dependent event (dispersion, a Cherenkov cone) keeps one wavelength and
//!   scales its throughput by 4 instead of changing the iteration's pdfs, so earlier contributions keep
//!   all four. The camera sub-path keeps slot 0; photon j keeps slot j mod 4 ([`photon_hero_slot`]:
//!   it traces the wavelengths rotated to that slot). Where both sub-paths kept one wavelength they
//!   meet only if they kept the same slot (a quarter of such photons), and then with 4 x 4: the mean
//!   over photons is the unbiased 4 x (camera x photon) at slot 0, the estimate of one path that
//!   kept one wavelength (docs/sppm.md, "Wavelengths");
//! - its radius: Knaus & Zwicker's global schedule ([`super::radius`]);
//! - its random numbers: streams keyed by (seed, i, pixel) and (seed, i, photon).
//!
//! The film receives one sample of weight 1 per pixel and iteration (the iteration's estimate), so a
//! render of iterations [a, b) is a sum that adds exactly to any other range (up to float summation
//! order of the film's f64 sums). pbrt-v3's per-pixel radius update is kept as an option
//! ([`RadiusUpdate::Pixel`]) for comparison with pbrt; it ties iterations together and cannot be split.
//!
//! Visible points are made at the first vertex of the camera path whose BSDF has a non-specular part
//! (diffuse or glossy): glossy surfaces make visible points too, so an all-glossy scene (pbrt-v3's SPPM
//! aborts on the coffee scene) renders; the density estimate uses the full BSDF there.
//!
//! `max_depth` counts bounces of the whole light path, as the path tracer does: a photon's j-th hit
//! may deposit at a visible point made at camera vertex d only if j + d - 1 <= max_depth, and direct
//! light at visible points (next-event estimation with MIS over light and BSDF sampling) counts as
//! d bounces. So SPPM and the path tracer converge to the same image, through glass too. (pbrt-v3's SPPM
//! caps the camera and photon sub-paths separately, which lets paths through the glass sphere grow
//! longer than its path tracer's; see docs.)
//!
//! Photons of lights that next-event estimation reaches deposit from their second hit on; photons of
//! other lights ([`crate::light::Light::reachable_by_nee`] false) from their first hit.

use super::grid::VisiblePointGrid;
use super::radius::radius_squared;
use crate::light::sampling::{estimate_direct, ShadingPoint};
use crate::light::{Light, LightSampler};
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Vec2, Vec3, PI};
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_core::rng::hash_key;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_core::SurfaceHit;
use cherenkov_film::Film;
use cherenkov_shading::{Bsdf, TransportMode};
use rayon::prelude::*;
use std::ops::Range;
use std::time::{Duration, Instant};

/// How the search radius shrinks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadiusUpdate {
    /// One radius per iteration (Knaus & Zwicker 2011): mergeable.
    Global,
    /// pbrt-v3's per-pixel update from photon statistics: not mergeable.
    Pixel,
}

/// SPPM settings (pbrt's `Integrator "sppm"` parameters plus ours).
#[derive(Clone, Debug)]
pub struct SppmSettings {
    /// Total iterations of the render (the radius schedule and shard ranges refer to these).
    pub iterations: u32,
    /// Photons traced per iteration.
    pub photons_per_iteration: u64,
    /// Initial radius; `None` picks one from the pixel footprint ([`auto_radius`]).
    pub radius: Option<f32>,
    /// Radius shrink parameter (Knaus & Zwicker alpha; pbrt's gamma = 2/3 by default).
    pub alpha: f64,
    /// Bounces of the whole light path.
    pub max_depth: u32,
    /// Seed.
    pub seed: u64,
    /// Radius schedule.
    pub radius_update: RadiusUpdate,
    /// Stop after the last whole iteration that ends within this time.
    pub time_limit: Option<Duration>,
}

/// Progress of an SPPM render.
#[derive(Clone, Copy, Debug)]
pub struct SppmProgress {
    /// Iterations finished in this run.
    pub iterations_done: u32,
    /// Iterations this run was asked for.
    pub iterations_total: u32,
    /// Photons traced so far in this run.
    pub photons: u64,
    /// Time since the start.
    pub elapsed: Duration,
}

/// What rendering a range of iterations did (the image went into the caller's film).
#[derive(Clone, Debug)]
pub struct SppmStats {
    /// The iterations actually rendered.
    pub iterations: Range<u32>,
    /// Photons traced.
    pub photons: u64,
    /// The initial radius used.
    pub initial_radius: f32,
    /// Time in camera passes.
    pub camera_time: Duration,
    /// Time in photon passes (tracing and deposit).
    pub photon_time: Duration,
    /// Peak number of visible-point grid entries (memory: 4 bytes each).
    pub grid_entries: usize,
}

/// A camera path's first non-specular vertex.
#[derive(Clone, Debug)]
struct VisiblePoint {
    p: Vec3,
    /// Geometric normal facing the camera side.
    n_face: Vec3,
    wo: Vec3,
    bsdf: Bsdf,
    beta: SampledSpectrum,
    /// Camera-path vertex index of this point (1 = first hit).
    depth: u32,
}

/// What a photon needs to know of a visible point before evaluating its BSDF: compact (64 bytes), so
/// the candidate loop of the photon pass touches little memory. Most visible points are Lambertian,
/// and for them the key holds the BSDF's value too, so the full visible point is never touched.
#[derive(Clone, Copy, Debug)]
struct VisiblePointKey {
    p: Vec3,
    /// Squared search radius; 0 where the pixel has no visible point.
    r2: f32,
    n_face: Vec3,
    depth: u32,
    /// Shading normal turned to the camera's side (Lambertian points only).
    ns_face: Vec3,
    /// The BSDF is Lambertian with value `f`.
    lambertian: bool,
    /// The BSDF transmits: photons arriving from the far side of the surface count.
    transmits: bool,
    f: SampledSpectrum,
}

/// The key of a pixel without a visible point: photons never deposit there.
const NO_VISIBLE_POINT: VisiblePointKey = VisiblePointKey {
    p: Vec3::ZERO,
    r2: 0.0,
    n_face: Vec3::ZERO,
    depth: u32::MAX / 2,
    ns_face: Vec3::ZERO,
    lambertian: false,
    transmits: false,
    f: SampledSpectrum::zero(),
};

/// The iteration's wavelengths, stratified over iterations. The four wavelengths of iteration i sit a
/// quarter of the visible distribution apart (cumulative probabilities `u + k/4`). The 32 bits of `u`
/// are: on top, which quarter the first wavelength falls in (the sum of i's base-4 digits mod 4), then
/// the base-2 radical inverse of i; all XOR-scrambled by a hash of the seed (a digit scramble keeps the
/// stratification, unlike an additive shift). Over iterations 0..4^m the first wavelengths (what a path
/// that keeps one wavelength sees) hit each of 4^m equal-probability strata once, and all wavelengths
/// together each of 4^(m+1) strata once. A pure function of (seed, i): shards and resumes draw the same
/// wavelengths.
pub fn iteration_wavelengths(seed: u64, iteration: u32) -> SampledWavelengths {
    let mut digits = 0u32;
    let mut rest = iteration;
    while rest > 0 {
        digits += rest & 3;
        rest >>= 2;
    }
    let bits = ((digits & 3) << 30) | (iteration.reverse_bits() >> 2);
    let scramble = (hash_key(&[seed, 0x5350_504d]) >> 32) as u32;
    let u = (bits ^ scramble) as f64 / 4_294_967_296.0;
    // The f32 rounding of u may reach 1.0; keep it in [0, 1).
    let u = (u as f32).min(1.0 - f32::EPSILON / 2.0);
    SampledWavelengths::sample_visible(u)
}

/// The hero slot of photon `j`: photons rotate the iteration's wavelengths so that a photon whose
/// direction depends on its wavelength (dispersion, a Cherenkov cone) keeps slot `j mod 4`, and the
/// photons of one iteration carry all four wavelengths, not one.
#[inline]
pub fn photon_hero_slot(j: u64) -> usize {
    (j % N_WAVELENGTHS as u64) as usize
}

/// Initial radius from the pixel footprint: three times the median footprint of a pixel at the first
/// surface seen, over a sparse grid of pixels (a function of the scene and the film only).
pub fn auto_radius(scene: &RenderScene) -> f32 {
    let (w, h) = (
        scene.film.x_resolution.max(1),
        scene.film.y_resolution.max(1),
    );
    let step = (w.max(h) / 32).max(1);
    let mut footprints = Vec::new();
    for y in (0..h).step_by(step as usize) {
        for x in (0..w).step_by(step as usize) {
            let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let r0 = scene.camera.generate_ray(c, Vec2::splat(0.5));
            let r1 = scene.camera.generate_ray(c + Vec2::X, Vec2::splat(0.5));
            if let Some(hit) = scene.intersect(&r0) {
                let angle =
                    r0.d.normalize()
                        .dot(r1.d.normalize())
                        .clamp(-1.0, 1.0)
                        .acos();
                let dist = (hit.p - r0.o).length();
                let f = dist * angle.max((r0.o - r1.o).length() / dist.max(1e-6));
                if f.is_finite() && f > 0.0 {
                    footprints.push(f);
                }
            }
        }
    }
    if footprints.is_empty() {
        return (scene.scene_radius * 1e-3).max(1e-4);
    }
    footprints.sort_by(|a, b| a.total_cmp(b));
    3.0 * footprints[footprints.len() / 2]
}

/// Applies "keep only the first wavelength" to a throughput, once.
#[inline]
fn keep_hero_wavelength(beta: &mut SampledSpectrum) {
    beta[0] *= N_WAVELENGTHS as f32;
    for i in 1..N_WAVELENGTHS {
        beta[i] = 0.0;
    }
}

/// Evaluates the BSDF at a hit with a private copy of the wavelengths; if the material chose one
/// wavelength (dispersion), the throughput keeps only it.
#[inline]
fn bsdf_at(
    scene: &RenderScene,
    hit: &SurfaceHit,
    w: &SampledWavelengths,
    single: &mut bool,
    beta: &mut SampledSpectrum,
    u: f32,
) -> Bsdf {
    let mut wl = *w;
    let bsdf = scene.materials.bsdf(hit.material, hit, &mut wl, u);
    if !*single && wl.secondary_terminated() {
        *single = true;
        keep_hero_wavelength(beta);
    }
    bsdf
}

/// Glossy lobes narrower than this (microfacet alpha) make no visible point: photons would have to arrive
/// inside the lobe to be seen there, which they practically never do (a `substrate` floor of alpha 0.001
/// came out 15-24 % too dark), so the camera path samples them instead.
pub const SHARP_GLOSSY_ALPHA: f32 = 0.01;

/// Camera pass for one pixel: the direct estimate and the visible point, if any.
fn camera_path(
    scene: &RenderScene,
    settings: &SppmSettings,
    w: &SampledWavelengths,
    iteration: u32,
    x: u32,
    y: u32,
) -> (SampledSpectrum, Option<VisiblePoint>) {
    let mut sampler = Sampler::for_key(&[
        settings.seed,
        iteration as u64,
        ((y as u64) << 32) | x as u64,
        1,
    ]);
    let fs = scene.filter.sample(sampler.get_2d());
    let p_raster = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) + fs.offset;
    let mut ray: Ray = scene.camera.generate_ray(p_raster, sampler.get_2d());
    let mut beta = SampledSpectrum::splat(fs.weight);
    let mut ld = SampledSpectrum::zero();
    let mut single = false;
    let mut depth = 0u32;
    let mut specular = true;
    loop {
        let Some(hit) = scene.intersect_surface(&ray) else {
            // After a specular chain the full emission counts; after a sharp glossy bounce its
            // direct light (MIS over light and BSDF samples) already holds it.
            if specular {
                for &i in &scene.infinite_lights {
                    ld += beta * scene.lights[i].le_escaped(ray.d, w);
                }
            }
            break;
        };
        let wo = -ray.d.normalize();
        if hit.light != NONE && specular {
            if let Light::Area(area) = &scene.lights[hit.light as usize] {
                ld += beta * area.l(hit.ng, wo, w);
            }
        }
        if depth == settings.max_depth {
            break;
        }
        depth += 1;
        let u = sampler.get_1d();
        let bsdf = bsdf_at(scene, &hit, w, &mut single, &mut beta, u);
        // A glossy lobe too sharp for a density estimate to resolve is followed like a specular one
        // (after its direct light), as pbrt-v3's SPPM follows glossy surfaces; at the last bounce
        // the visible point is made anyway.
        let sharp = depth < settings.max_depth
            && bsdf
                .sharpest_glossy_alpha()
                .is_some_and(|a| a < SHARP_GLOSSY_ALPHA);
        let sp = ShadingPoint {
            hit: &hit,
            wo,
            bsdf: &bsdf,
        };
        if sharp {
            ld += beta * estimate_direct(scene, &sp, w, &mut sampler);
        } else if bsdf.flags().has_non_specular() {
            ld += beta * estimate_direct(scene, &sp, w, &mut sampler);
            let n_face = if hit.ng.dot(wo) >= 0.0 {
                hit.ng
            } else {
                -hit.ng
            };
            return (
                ld,
                Some(VisiblePoint {
                    p: hit.p,
                    n_face,
                    wo,
                    bsdf,
                    beta,
                    depth,
                }),
            );
        }
        let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
        let Some(bs) = bsdf.sample_f(wo, uc, u2, TransportMode::Radiance) else {
            break;
        };
        if !(bs.pdf > 0.0) || bs.f.is_black() {
            break;
        }
        beta *= bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
        if beta.has_non_finite() || beta.is_black() {
            break;
        }
        specular = bs.flags.is_specular();
        ray = spawn_ray(hit.p, hit.ng, bs.wi);
    }
    (ld, None)
}

/// Photons per parallel work chunk: fixed, so results never depend on the thread count.
const PHOTON_CHUNK: u64 = 4096;
/// Chunks traced before their deposits are reduced (bounds the memory of deposit lists).
const CHUNKS_PER_WAVE: u64 = 16;

/// Traces photons [first, first + count) and returns their deposits (visible point, flux) in order.
#[allow(clippy::too_many_arguments)]
fn trace_photons(
    scene: &RenderScene,
    settings: &SppmSettings,
    w: &SampledWavelengths,
    iteration: u32,
    first: u64,
    count: u64,
    vps: &[Option<VisiblePoint>],
    grid: &VisiblePointGrid,
    keys: &[VisiblePointKey],
    deposits: &mut Vec<(u32, SampledSpectrum)>,
    light_sampler: &LightSampler,
) {
    for j in first..first + count {
        let mut sampler = Sampler::for_key(&[settings.seed, iteration as u64, j, 2]);
        let Some((li, pmf)) = light_sampler.sample(sampler.get_1d()) else {
            return;
        };
        let light = &scene.lights[li];
        // The photon carries the iteration's wavelengths rotated to its hero slot; its throughput is
        // rotated back (`unrotated`) where it meets a visible point.
        let hero = photon_hero_slot(j);
        let wr = w.rotated(hero);
        let w = &wr;
        let (u1, u2) = (sampler.get_2d(), sampler.get_2d());
        let Some(le) = light.sample_le(&scene.geometry, u1, u2, w) else {
            continue;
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
        let first_deposit = if light.reachable_by_nee() { 2 } else { 1 };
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
            if hits >= first_deposit {
                let n_face = if hit.ng.dot(wi) >= 0.0 {
                    hit.ng
                } else {
                    -hit.ng
                };
                // The photon's throughput in the iteration's wavelength order.
                let flux = beta.unrotated(hero);
                for &v in grid.candidates(hit.p) {
                    let k = &keys[v as usize];
                    // Photons from the far side count only where the BSDF transmits.
                    if (k.p - hit.p).length_squared() > k.r2
                        || (!k.transmits && k.n_face.dot(n_face) <= 0.0)
                        || hits + k.depth > settings.max_depth + 1
                    {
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
                        vp.bsdf.f(vp.wo, wi, TransportMode::Radiance)
                    };
                    if !f.is_black() {
                        deposits.push((v, flux * f));
                    }
                }
            }
            if hits >= settings.max_depth {
                break;
            }
            let u = sampler.get_1d();
            let bsdf = bsdf_at(scene, &hit, w, &mut single, &mut beta, u);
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
            ray = spawn_ray(hit.p, hit.ng, bs.wi);
        }
    }
}

/// Per-pixel state of pbrt-v3's radius update.
#[derive(Clone, Copy, Debug)]
struct PixelRadius {
    r: f32,
    n: f64,
    tau: [f64; 3],
    ld: [f64; 3],
}

/// Renders iterations `range` (clipped to `settings.iterations`) of SPPM into `film`, adding one
/// sample of weight 1 per pixel and iteration, in iteration order. `should_stop` is asked between
/// iterations (Ctrl-C, a time budget): the iterations before it are complete, the rest are not started.
pub fn render_sppm(
    scene: &RenderScene,
    settings: &SppmSettings,
    range: Range<u32>,
    film: &mut Film,
    progress: &(dyn Fn(SppmProgress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> SppmStats {
    let start = Instant::now();
    let b = film.bounds();
    let (bw, bh) = (b.x1 - b.x0, b.y1 - b.y0);
    let npix = bw as usize * bh as usize;
    let r0 = settings
        .radius
        .filter(|r| *r > 0.0 && r.is_finite())
        .unwrap_or_else(|| auto_radius(scene));
    let range = range.start.min(settings.iterations)..range.end.min(settings.iterations);
    let mut pixel_state = vec![
        PixelRadius {
            r: r0,
            n: 0.0,
            tau: [0.0; 3],
            ld: [0.0; 3]
        };
        npix
    ];
    let mut photons = 0u64;
    let (mut camera_time, mut photon_time) = (Duration::ZERO, Duration::ZERO);
    let mut grid_entries = 0usize;
    let mut done = range.start;
    let mut last_iteration = Duration::ZERO;
    let photons_per = settings.photons_per_iteration.max(1);

    // Buffers reused by every iteration (no per-iteration allocation or page faults).
    let mut lds = vec![SampledSpectrum::zero(); npix];
    let mut vps: Vec<Option<VisiblePoint>> = vec![None; npix];
    let mut keys = vec![NO_VISIBLE_POINT; npix];
    let mut grid = VisiblePointGrid::default();
    let mut phi = vec![[0.0f64; N_WAVELENGTHS]; npix];
    // Photon counts per pixel are only needed by pbrt-v3's per-pixel radius update.
    let mut counts = vec![
        0u32;
        if settings.radius_update == RadiusUpdate::Pixel {
            npix
        } else {
            0
        }
    ];
    let mut rgb = vec![[0.0f32; 3]; npix];
    let mut lists: Vec<Vec<(u32, SampledSpectrum)>> =
        (0..CHUNKS_PER_WAVE).map(|_| Vec::new()).collect();

    for it in range.clone() {
        if should_stop() {
            break;
        }
        if let Some(limit) = settings.time_limit {
            if it > range.start && start.elapsed() + last_iteration > limit {
                break;
            }
        }
        let it_start = Instant::now();
        let w = iteration_wavelengths(settings.seed, it);
        let photon_lights = LightSampler::for_wavelengths(&scene.lights, &scene.geometry, &w);
        let global_r2 = radius_squared(r0 as f64, settings.alpha, it) as f32;

        // Camera pass, rows in parallel, collected in pixel order.
        let t0 = Instant::now();
        lds.par_iter_mut()
            .zip(vps.par_iter_mut())
            .enumerate()
            .with_min_len(64)
            .for_each(|(i, (ld, vp))| {
                let (x, y) = (b.x0 + (i as u32 % bw), b.y0 + (i as u32 / bw));
                (*ld, *vp) = camera_path(scene, settings, &w, it, x, y);
            });
        camera_time += t0.elapsed();

        // Grid over the visible points.
        let t1 = Instant::now();
        for (i, (k, v)) in keys.iter_mut().zip(&vps).enumerate() {
            *k = match v {
                Some(v) => {
                    let lambert = v.bsdf.lambertian();
                    let (f, ns) = lambert.unwrap_or((SampledSpectrum::zero(), Vec3::ZERO));
                    // Lambertian only if the shading normal's and the geometric normal's sides agree
                    // for wo (otherwise the general path decides).
                    let ns_face = if ns.dot(v.wo) >= 0.0 { ns } else { -ns };
                    let lambertian =
                        lambert.is_some() && v.bsdf.geometric_normal().dot(v.wo) != 0.0;
                    VisiblePointKey {
                        p: v.p,
                        r2: match settings.radius_update {
                            RadiusUpdate::Global => global_r2,
                            RadiusUpdate::Pixel => pixel_state[i].r * pixel_state[i].r,
                        },
                        n_face: v.n_face,
                        depth: v.depth,
                        ns_face,
                        lambertian,
                        transmits: v.bsdf.flags().is_transmissive(),
                        f,
                    }
                }
                None => NO_VISIBLE_POINT,
            };
        }
        grid.rebuild(npix, |i| (keys[i].p, keys[i].r2.sqrt()));
        grid_entries = grid_entries.max(grid.entry_count());

        // Photon pass: fixed chunks, traced in parallel, reduced in chunk order.
        phi.fill([0.0; N_WAVELENGTHS]);
        counts.fill(0);
        let chunks = photons_per.div_ceil(PHOTON_CHUNK);
        let mut c0 = 0u64;
        while c0 < chunks {
            let c1 = (c0 + CHUNKS_PER_WAVE).min(chunks);
            let wave = &mut lists[..(c1 - c0) as usize];
            wave.par_iter_mut().enumerate().for_each(|(k, deposits)| {
                let first = (c0 + k as u64) * PHOTON_CHUNK;
                let count = PHOTON_CHUNK.min(photons_per - first);
                deposits.clear();
                trace_photons(
                    scene,
                    settings,
                    &w,
                    it,
                    first,
                    count,
                    &vps,
                    &grid,
                    &keys,
                    deposits,
                    &photon_lights,
                );
            });
            for list in &lists[..(c1 - c0) as usize] {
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
            c0 = c1;
        }
        photons += photons_per;
        photon_time += t1.elapsed();

        // This iteration's estimate per pixel.
        let inv_area_photons = 1.0 / (photons_per as f64 * PI as f64);
        let indirect_of = |i: usize| {
            let mut indirect = SampledSpectrum::zero();
            if let Some(vp) = &vps[i] {
                for k in 0..N_WAVELENGTHS {
                    indirect[k] = phi[i][k] as f32;
                }
                indirect *= vp.beta;
            }
            indirect
        };
        if settings.radius_update == RadiusUpdate::Global {
            // Colour conversion in parallel; the film receives the samples in pixel order.
            let scale = (inv_area_photons / global_r2 as f64) as f32;
            rgb.par_iter_mut()
                .enumerate()
                .with_min_len(256)
                .for_each(|(i, out)| {
                    *out = crate::color::to_linear_srgb(lds[i] + indirect_of(i) * scale, &w);
                });
            for (i, c) in rgb.iter().enumerate() {
                let (x, y) = (b.x0 + (i as u32 % bw), b.y0 + (i as u32 / bw));
                film.add_sample(x, y, *c, 1.0);
            }
        }
        if settings.radius_update == RadiusUpdate::Pixel {
            // pbrt-v3's update: shrink each pixel's radius by its photon count, rescale its flux sum.
            for (i, s) in pixel_state.iter_mut().enumerate() {
                let ld = crate::color::to_linear_srgb(lds[i], &w);
                let tau_i = crate::color::to_linear_srgb(indirect_of(i), &w);
                for (acc, v) in s.ld.iter_mut().zip(ld) {
                    *acc += v as f64;
                }
                let m = counts[i] as f64;
                if m > 0.0 {
                    let n_new = s.n + settings.alpha * m;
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
        done = it + 1;
        last_iteration = it_start.elapsed();
        progress(SppmProgress {
            iterations_done: done - range.start,
            iterations_total: range.end - range.start,
            photons,
            elapsed: start.elapsed(),
        });
    }

    if settings.radius_update == RadiusUpdate::Pixel {
        let iters = (done - range.start).max(1) as f64;
        for (i, s) in pixel_state.iter().enumerate() {
            let (x, y) = (b.x0 + (i as u32 % bw), b.y0 + (i as u32 / bw));
            let area = PI as f64 * s.r as f64 * s.r as f64;
            let rgb: [f32; 3] = std::array::from_fn(|c| {
                (s.ld[c] / iters + s.tau[c] / (iters * photons_per as f64 * area)) as f32
            });
            // Weight = iterations, so merged films weigh renders by their iteration counts.
            film.add_sample(x, y, rgb, iters as f32);
        }
    }

    SppmStats {
        iterations: range.start..done,
        photons,
        initial_radius: r0,
        camera_time,
        photon_time,
        grid_entries,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cumulative probability of a wavelength under the visible distribution (inverse of its sampler).
    fn visible_cdf(lambda: f32) -> f64 {
        (0.856_910_6 - ((538.0 - lambda as f64) / 138.888_89).tanh()) / 1.827_502
    }

    fn strata_hit(values: &[f64], n: usize) -> Vec<u32> {
        let mut hit = vec![0u32; n];
        for &v in values {
            hit[((v * n as f64).floor() as usize).min(n - 1)] += 1;
        }
        hit
    }

    #[test]
    fn iteration_wavelengths_are_stratified() {
        for seed in [0u64, 7, 12345] {
            for m in 1..=3u32 {
                let iters = 4u32.pow(m);
                let ws: Vec<SampledWavelengths> =
                    (0..iters).map(|i| iteration_wavelengths(seed, i)).collect();
                // The wavelength a dispersive path keeps (slot 0): one per stratum of 4^m.
                let first: Vec<f64> = ws.iter().map(|w| visible_cdf(w.lambda[0])).collect();
                let hit = strata_hit(&first, iters as usize);
                assert!(
                    hit.iter().all(|&h| h == 1),
                    "seed {seed}, {iters} iterations: first wavelengths per stratum {hit:?}"
                );
                // All four: one per stratum of 4^(m+1).
                let all: Vec<f64> = ws
                    .iter()
                    .flat_map(|w| w.lambda.iter().map(|&l| visible_cdf(l)))
                    .collect();
                let hit = strata_hit(&all, 4 * iters as usize);
                assert!(
                    hit.iter().all(|&h| h == 1),
                    "seed {seed}, {iters} iterations: wavelengths per stratum {hit:?}"
                );
            }
        }
    }

    #[test]
    fn iteration_wavelengths_depend_only_on_seed_and_iteration() {
        assert_eq!(iteration_wavelengths(3, 17), iteration_wavelengths(3, 17));
        assert_ne!(iteration_wavelengths(3, 17), iteration_wavelengths(4, 17));
        assert_ne!(iteration_wavelengths(3, 17), iteration_wavelengths(3, 18));
    }

    #[test]
    fn photon_hero_slots_cycle_through_all_wavelengths() {
        let slots: Vec<usize> = (0..8).map(photon_hero_slot).collect();
        assert_eq!(slots, [0, 1, 2, 3, 0, 1, 2, 3]);
    }
}
