//! Drives the path tracer over the film: passes of samples, rows in parallel, deterministic.
//!
//! A render is a sequence of passes; pass k adds samples [k*s, (k+1)*s) to every pixel. Within a pass,
//! bands of rows run in parallel and each pixel is written by exactly one task, with samples keyed by
//! (seed, pixel, sample index): the image is bit-identical whatever the thread count. A time limit
//! stops after the last whole pass.

use crate::integrator::path::{li, PathStats};
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use cherenkov_core::math::Vec2;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_film::Film;
use rayon::prelude::*;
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
    let start = Instant::now();
    let mut film = Film::new(&scene.film);
    let rays = AtomicU64::new(0);
    let shadow_rays = AtomicU64::new(0);
    let per_pass = pass_size(settings.spp);
    let mut done = 0u32;
    let mut last_pass = Duration::ZERO;
    let direct = settings.cherenkov_direct && crate::cherenkov::direct_view::available(scene);
    let traced = scene.cherenkov_light_traced();
    let viewed = direct || traced;
    let mut views =
        vec![vec![[0.0f32; 3]; if viewed { film.bounds().area() } else { 0 }]; per_pass as usize];
    let bounds = film.bounds();
    while done < settings.spp {
        let pass_start = Instant::now();
        if done > 0 && should_stop() {
            break;
        }
        if let Some(limit) = settings.time_limit {
            // Stop if the next pass would most likely end past the limit.
            if done > 0 && start.elapsed() + last_pass > limit {
                break;
            }
        }
        let n = per_pass.min(settings.spp - done);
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
                );
            }
        }
        let views = &views;
        film.rows_mut(4).into_par_iter().for_each(|mut band| {
            let b = band.bounds();
            let mut stats = PathStats::default();
            for y in b.y0..b.y1 {
                for x in b.x0..b.x1 {
                    for s in first..first + n {
                        let mut sampler = Sampler::for_pixel(settings.seed, x, y, s as u64);
                        let mut w = SampledWavelengths::sample_visible(sampler.get_1d());
                        let fs = scene.filter.sample(sampler.get_2d());
                        let p_raster = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) + fs.offset;
                        let ray = scene.camera.generate_ray(p_raster, sampler.get_2d());
                        let l = li(
                            scene,
                            ray,
                            &mut w,
                            &mut sampler,
                            settings.max_depth,
                            &mut stats,
                        );
                        let mut rgb = crate::color::to_linear_srgb(l, &w);
                        if viewed {
                            if let Some(i) = bounds.index_of(x, y) {
                                let v = views[(s - first) as usize][i];
                                rgb = std::array::from_fn(|c| rgb[c] + v[c]);
                            }
                        }
                        band.add_sample(x, y, rgb, fs.weight);
                    }
                }
            }
            rays.fetch_add(stats.rays, Ordering::Relaxed);
            shadow_rays.fetch_add(stats.shadow_rays, Ordering::Relaxed);
        });
        done += n;
        last_pass = pass_start.elapsed();
        progress(Progress {
            spp_done: done,
            spp_total: settings.spp,
            rays: rays.load(Ordering::Relaxed) + shadow_rays.load(Ordering::Relaxed),
            elapsed: start.elapsed(),
        });
    }
    PathOutput {
        film,
        spp_done: done,
        rays: rays.into_inner(),
        shadow_rays: shadow_rays.into_inner(),
        elapsed: start.elapsed(),
    }
}
