//! Drives the path tracer over the film: passes of samples, rows in parallel, deterministic.
//!
//! A render is a sequence of passes; pass k adds samples [k*s, (k+1)*s) to every pixel. Within a pass,
//! bands of rows run in parallel and each pixel is written by exactly one task, with samples keyed by
//! (seed, pixel, sample index): the image is bit-identical whatever the thread count. A time limit
//! stops after the last whole pass.

use crate::integrator::path::{li, li_timed, PathStats};
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use crate::transient::{PathTime, TransientSetup, ViewArrival, ViewTimes};
use cherenkov_core::math::Vec2;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_film::{Film, TransientFilm};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Settings of a path-traced render.
#[derive(Clone, Debug)]
pub struct PathSettings {
    /// Samples per pixel.
    pub spp: u32,
    /// Maximum number of bounces.
    pub max_depth: u32,
    /// Seed of every random stream.
    pub seed: u64,
    /// Stop after the last whole pass that ends within this time.
    pub time_limit: Option<Duration>,
    /// Whether the camera sees Cherenkov tracks directly (`crate::cherenkov::direct_view`).
    pub cherenkov_direct: bool,
}

/// What the caller hears while a render runs.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Samples per pixel done.
    pub spp_done: u32,
    /// Samples per pixel asked for.
    pub spp_total: u32,
    /// Rays traced so far (closest hit + shadow).
    pub rays: u64,
    /// Time since the start.
    pub elapsed: Duration,
}

/// A finished render.
#[derive(Debug)]
pub struct PathOutput {
    /// The accumulated film.
    pub film: Film,
    /// Samples per pixel actually taken.
    pub spp_done: u32,
    /// Closest-hit rays traced.
    pub rays: u64,
    /// Shadow rays traced.
    pub shadow_rays: u64,
    /// Wall time.
    pub elapsed: Duration,
}

/// Samples per pixel in one pass: small enough for progress and time limits, big enough to amortise.
fn pass_size(spp: u32) -> u32 {
    spp.clamp(1, 4)
}

/// Renders `scene` with the path tracer.
pub fn render_path(
    scene: &RenderScene,
    settings: &PathSettings,
    progress: &(dyn Fn(Progress) + Sync),
) -> PathOutput {
    render_path_until(scene, settings, progress, &|| false)
}

/// As [`render_path`], asking `should_stop` after every pass: the film then holds the passes finished
/// (at least one), as at a time limit.
pub fn render_path_until(
    scene: &RenderScene,
    settings: &PathSettings,
    progress: &(dyn Fn(Progress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> PathOutput {
    let mut film = Film::new(&scene.film);
    let run = render_samples(
        scene,
        settings,
        0..settings.spp,
        (&mut film, None),
        progress,
        should_stop,
    );
    PathOutput {
        film,
        spp_done: run.spp_done,
        rays: run.rays,
        shadow_rays: run.shadow_rays,
        elapsed: run.elapsed,
    }
}

/// What a render of a range of samples did.
#[derive(Clone, Copy, Debug)]
pub struct PathRun {
    /// Samples per pixel taken (from the start of the range).
    pub spp_done: u32,
    /// Closest-hit rays traced.
    pub rays: u64,
    /// Shadow rays traced.
    pub shadow_rays: u64,
    /// Wall time.
    pub elapsed: Duration,
}

/// Renders samples `range` (clipped to `settings.spp`) of every pixel into `film`. Sample s of a
/// pixel is the same whatever range it is rendered in, and the film's sums are exact, so films of
/// disjoint ranges merge ([`Film::try_merge`]) to the bits of one render of their union.
pub fn render_path_samples(
    scene: &RenderScene,
    settings: &PathSettings,
    range: Range<u32>,
    film: &mut Film,
    progress: &(dyn Fn(Progress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> PathRun {
    render_samples(scene, settings, range, (film, None), progress, should_stop)
}

/// [`render_path_samples`] that also splits every sample's light over the time bins of `setup` into
/// `transient` (docs/transient.md, "The path tracer in time"): each contribution at each wavelength
/// goes into the bin of its time, in the film's fixed point, so ranges, threads and merges give the
/// same bits; `film` receives exactly what [`render_path_samples`] gives it. Refused for scenes with
/// participating media (the volumetric path tracer renders no time yet).
pub fn render_path_transient(
    scene: &RenderScene,
    settings: &PathSettings,
    setup: &TransientSetup,
    range: Range<u32>,
    (film, transient): (&mut Film, &mut TransientFilm),
    progress: &(dyn Fn(Progress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> Result<PathRun, String> {
    check_transient(scene, setup, film, transient)?;
    Ok(render_samples(
        scene,
        settings,
        range,
        (film, Some((setup, transient))),
        progress,
        should_stop,
    ))
}

/// Why a path-traced transient render of `scene` cannot be made, if it cannot.
pub fn check_transient(
    scene: &RenderScene,
    setup: &TransientSetup,
    film: &Film,
    transient: &TransientFilm,
) -> Result<(), String> {
    if scene.has_media() {
        return Err(
            "time-resolved rendering does not support participating media yet (the volumetric \
             path tracer renders no time)"
                .into(),
        );
    }
    cherenkov_film::transient::check_transient_size(film.bounds().area(), setup.bins.count)?;
    if transient.bounds() != film.bounds() || transient.bins() != setup.bins {
        return Err("the transient film does not match the film or the time bins".into());
    }
    Ok(())
}

/// A transient render's setup and film.
type Timed<'a> = Option<(&'a TransientSetup, &'a mut TransientFilm)>;

/// Rows of a band of pixels.
const BAND_ROWS: u32 = 1;

fn render_samples(
    scene: &RenderScene,
    settings: &PathSettings,
    range: Range<u32>,
    (film, mut time): (&mut Film, Timed),
    progress: &(dyn Fn(Progress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> PathRun {
    let start = Instant::now();
    let rays = AtomicU64::new(0);
    let shadow_rays = AtomicU64::new(0);
    let rejected_bins = AtomicU64::new(0);
    let per_pass = pass_size(settings.spp);
    let range = range.start.min(settings.spp)..range.end.min(settings.spp);
    let mut done = range.start;
    let mut last_pass = Duration::ZERO;
    let direct = settings.cherenkov_direct && crate::cherenkov::direct_view::available(scene);
    let traced = scene.cherenkov_light_traced();
    let viewed = direct || traced;
    let setup = time.as_ref().map(|(s, _)| *s);
    let mut views =
        vec![vec![[0.0f32; 3]; if viewed { film.bounds().area() } else { 0 }]; per_pass as usize];
    // A transient render's timed view splats, per sample index of the pass.
    let mut view_times: Vec<ViewTimes> = (0..if viewed && setup.is_some() {
        per_pass
    } else {
        0
    })
        .map(|_| ViewTimes::default())
        .collect();
    let bounds = film.bounds();
    let npix = bounds.area();
    while done < range.end {
        let pass_start = Instant::now();
        if done > range.start && should_stop() {
            break;
        }
        if let Some(limit) = settings.time_limit {
            // Stop if the next pass would most likely end past the limit.
            if done > range.start && start.elapsed() + last_pass > limit {
                break;
            }
        }
        let n = per_pass.min(range.end - done);
        let first = done;
        // The tracks seen directly, one view pass per sample index, added to that sample of
        // every pixel.
        for (k, v) in views
            .iter_mut()
            .enumerate()
            .take(n as usize)
            .filter(|_| viewed)
        {
            v.fill([0.0; 3]);
            let mut vt = view_times.get_mut(k);
            if let Some(vt) = vt.as_deref_mut() {
                vt.clear();
            }
            let (w, h) = film.full_resolution();
            let pass = (first + k as u32) as u64;
            if direct {
                crate::cherenkov::direct_view::add_view(
                    scene,
                    settings.seed,
                    pass,
                    crate::cherenkov::direct_view::samples_per_pass(w, h),
                    film.bounds(),
                    v,
                    setup.zip(vt.as_deref_mut().map(|t| &mut t.list)),
                );
            }
            if traced {
                crate::cherenkov::light_trace::add_traced(
                    scene,
                    settings.seed,
                    pass,
                    crate::cherenkov::light_trace::PHOTONS_PER_PIXEL * w as u64 * h as u64,
                    film.bounds(),
                    settings.max_depth,
                    v,
                    setup.zip(vt.as_deref_mut().map(|t| &mut t.list)),
                );
            }
            if let Some(vt) = vt {
                vt.index(npix);
            }
        }
        let views = &views;
        let view_times = &view_times;
        let nb = setup.map_or(0, |s| s.bins.count as usize);
        let band_len = (BAND_ROWS * bounds.width()) as usize * nb;
        let bins: Vec<Option<&mut [[i128; 3]]>> = match time.as_mut() {
            Some((_, tf)) => tf
                .sums_mut()
                .chunks_mut(band_len.max(1))
                .map(Some)
                .collect(),
            None => Vec::new(),
        };
        let bands: Vec<_> = film
            .rows_mut(BAND_ROWS)
            .into_iter()
            .zip(bins.into_iter().chain(std::iter::repeat_with(|| None)))
            .collect();
        // One band per task: rayon's adaptive split otherwise hands each thread long runs of bands
        // that the other cannot steal from, and the pass waits for the slower run.
        bands
            .into_par_iter()
            .with_max_len(1)
            .for_each(|(mut band, mut band_bins)| {
                let b = band.bounds();
                let mut stats = PathStats::default();
                let mut clocks = setup.map(PathTime::new);
                let mut rejected = 0u64;
                for y in b.y0..b.y1 {
                    for x in b.x0..b.x1 {
                        for s in first..first + n {
                            let mut sampler = Sampler::for_pixel(settings.seed, x, y, s as u64);
                            let mut w = SampledWavelengths::sample_visible(sampler.get_1d());
                            let fs = scene.filter.sample(sampler.get_2d());
                            let p_raster = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) + fs.offset;
                            let ray = scene.camera.generate_ray(p_raster, sampler.get_2d());
                            let l = match clocks.as_mut() {
                                Some(c) => {
                                    c.start(&w);
                                    li_timed(
                                        scene,
                                        ray,
                                        &mut w,
                                        &mut sampler,
                                        settings.max_depth,
                                        &mut stats,
                                        Some(c),
                                    )
                                }
                                None => li(
                                    scene,
                                    ray,
                                    &mut w,
                                    &mut sampler,
                                    settings.max_depth,
                                    &mut stats,
                                ),
                            };
                            let mut rgb = crate::color::to_linear_srgb(l, &w);
                            if viewed {
                                if let Some(i) = bounds.index_of(x, y) {
                                    let v = views[(s - first) as usize][i];
                                    rgb = std::array::from_fn(|c| rgb[c] + v[c]);
                                }
                            }
                            band.add_sample(x, y, rgb, fs.weight);
                            if let (Some(c), Some(sums), Some(setup)) =
                                (clocks.as_ref(), band_bins.as_deref_mut(), setup)
                            {
                                let j = ((y - b.y0) * b.width() + (x - b.x0)) as usize * nb;
                                let pixel = &mut sums[j..j + nb];
                                let views = bounds
                                    .index_of(x, y)
                                    .and_then(|i| Some(view_times.get((s - first) as usize)?.of(i)))
                                    .unwrap_or(&[]);
                                rejected += add_timed(setup, pixel, (c, views), &w, fs.weight);
                            }
                        }
                    }
                }
                rays.fetch_add(stats.rays, Ordering::Relaxed);
                shadow_rays.fetch_add(stats.shadow_rays, Ordering::Relaxed);
                rejected_bins.fetch_add(rejected, Ordering::Relaxed);
            });
        done += n;
        last_pass = pass_start.elapsed();
        progress(Progress {
            spp_done: done - range.start,
            spp_total: range.end - range.start,
            rays: rays.load(Ordering::Relaxed) + shadow_rays.load(Ordering::Relaxed),
            elapsed: start.elapsed(),
        });
    }
    if let Some((_, tf)) = time.as_mut() {
        tf.add_rejected(rejected_bins.into_inner());
    }
    PathRun {
        spp_done: done - range.start,
        rays: rays.into_inner(),
        shadow_rays: shadow_rays.into_inner(),
        elapsed: start.elapsed(),
    }
}

/// Adds one sample's timed light to the bins of its pixel: each contribution of the camera path at
/// its wavelength, converted to colour with the sample's wavelengths `w`, and each view splat of
/// the pixel, in the bin of its time, times the filter weight as the film weighs the sample.
/// Returns the values refused (non-finite or too large).
fn add_timed(
    setup: &TransientSetup,
    pixel: &mut [[i128; 3]],
    (clocks, views): (&PathTime, &[ViewArrival]),
    w: &SampledWavelengths,
    weight: f32,
) -> u64 {
    let mut rejected = 0;
    for a in clocks.arrivals() {
        let Some(k) = setup.bins.bin_of(a.t_ns) else {
            continue;
        };
        let mut l = SampledSpectrum::zero();
        l[a.slot as usize] = a.value;
        let rgb = crate::color::to_linear_srgb(l, w);
        if !TransientFilm::add_weighted_into(&mut pixel[k as usize], rgb, weight) {
            rejected += 1;
        }
    }
    for v in views {
        let Some(k) = setup.bins.bin_of(v.t_ns) else {
            continue;
        };
        if !TransientFilm::add_weighted_into(&mut pixel[k as usize], v.rgb, weight) {
            rejected += 1;
        }
    }
    rejected
}
