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
//! other lights ([`crate::light::Light::reachable_by_nee`] false) from their first hit, unless the
//! direct light connects to their cones ([`CherenkovEstimator`]): then from their second, or (connection
//! only) they are not traced.

mod beam_grid;
mod camera;
mod estimate;
mod photons;
mod time;
pub(crate) mod volume;
mod wavelengths;

pub use camera::SHARP_GLOSSY_ALPHA;
pub use time::TransientSetup;
pub use volume::VOLUME_RADIUS_FACTOR;
pub use wavelengths::{iteration_wavelengths, photon_hero_slot};

use super::radius::radius_squared;
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use camera::{camera_pass, VisiblePoints};
use cherenkov_core::math::Vec2;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_film::{Film, PixelBounds, TransientFilm};
use estimate::{
    add_global_estimate, add_pixel_estimate, density_scale, update_pixel_radii, PixelRadius,
};
use photons::{photon_pass, PhotonSums};
use std::ops::Range;
use std::time::{Duration, Instant};
use volume::VolumeState;

/// How the search radius shrinks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RadiusUpdate {
    /// One radius per iteration (Knaus & Zwicker 2011): mergeable.
    Global,
    /// pbrt-v3's per-pixel update from photon statistics: not mergeable.
    Pixel,
}

/// How SPPM renders the light of Cherenkov lights (`"string cherenkovestimator"`, `--cherenkov`;
/// docs/cherenkov-light.md, "Connecting to the cone").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CherenkovEstimator {
    /// Photons only: they deposit from their first hit.
    #[default]
    Photons,
    /// The direct light at visible points by connecting to the cones, nothing else (no Cherenkov
    /// photons are traced): the light's first bounce only.
    Connection,
    /// The direct light by the connection and the rest by photons, which then deposit from their
    /// second hit on (their first hit is the connection's light), so nothing counts twice. Within
    /// the render's initial radius of the emitting point the direct light is the photons' (their
    /// first hit deposits there, the connection skips it): the connection's irradiance grows as
    /// 1/rho near a track, with a variance that does not converge, where photons blur it.
    Both,
}

impl CherenkovEstimator {
    /// The estimator named `photons`, `connection` or `both`.
    pub fn parse(name: &str) -> Result<CherenkovEstimator, String> {
        match name {
            "photons" => Ok(CherenkovEstimator::Photons),
            "connection" => Ok(CherenkovEstimator::Connection),
            "both" => Ok(CherenkovEstimator::Both),
            other => Err(format!(
                "unknown cherenkovestimator '{other}' (expected photons, connection or both)"
            )),
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            CherenkovEstimator::Photons => "photons",
            CherenkovEstimator::Connection => "connection",
            CherenkovEstimator::Both => "both",
        }
    }

    /// True if the direct light at visible points connects to Cherenkov cones.
    pub fn connects(self) -> bool {
        self != CherenkovEstimator::Photons
    }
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
    /// How Cherenkov lights are rendered.
    pub cherenkov: CherenkovEstimator,
    /// Whether the camera sees Cherenkov tracks directly (light traced from the cones to the
    /// pinhole, `crate::cherenkov::direct_view`; `"string cherenkovdirect"`, `--cherenkov-direct`).
    pub cherenkov_direct: bool,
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

/// Initial radius from the pixel footprint: three times the median footprint of a pixel at the first
/// surface seen, over a sparse grid of pixels (a function of the scene and the film only).
pub fn auto_radius(scene: &RenderScene) -> f32 {
    let (w, h) = (
        scene.film.x_resolution.max(1),
        scene.film.y_resolution.max(1),
    );
    let step = (w.max(h) / AUTO_RADIUS_SAMPLES).max(1);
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
        return (scene.scene_radius * AUTO_RADIUS_OF_SCENE).max(AUTO_RADIUS_MIN);
    }
    footprints.sort_by(|a, b| a.total_cmp(b));
    AUTO_RADIUS_FOOTPRINTS * footprints[footprints.len() / 2]
}

/// Last word of the random-number key of a pixel's camera path, (seed, iteration, pixel, this): keeps
/// the camera streams apart from the photon streams.
const CAMERA_STREAM: u64 = 1;
/// Last word of the random-number key of a photon, (seed, iteration, photon index, this).
const PHOTON_STREAM: u64 = 2;

/// Dimensions of a camera path drawn from its pixel's Sobol point: dimensions 1..8 of the set, the
/// film, the lens and the first surface's choices; later ones are independent numbers.
const CAMERA_SOBOL_DIMS: (u32, u32) = (1, 8);

/// The sampler of photon `j` of iteration `iteration`: an independent stream. Photons drawn from
/// Sobol sets (one per iteration and hero slot) were tried: on the glass Cornell box they left the
/// error where it was (7.49 % -> 7.50 % pixels, four seeds), on the example they took it from
/// 7.39 % to 7.16 % for 4 % more instructions per photon (docs/sppm.md, "Low-discrepancy samples").
#[inline]
pub(crate) fn photon_sampler(seed: u64, iteration: u32, j: u64) -> Sampler {
    Sampler::for_key(&[seed, iteration as u64, j, PHOTON_STREAM])
}

/// The sampler of pixel (x, y) in the camera pass of iteration `iteration`: point `iteration` of
/// the pixel's Sobol set, so a pixel's samples are stratified over the iterations (its film
/// positions, and its choices at the surfaces it sees through), as a sampler stratifies a path
/// tracer's samples of one pixel. The set starts at its dimension 1: dimension 0, the radical
/// inverse of the iteration, is what the iteration's wavelengths are stratified by.
#[inline]
pub(crate) fn camera_sampler(seed: u64, iteration: u32, x: u32, y: u32) -> Sampler {
    let pixel = ((y as u64) << 32) | x as u64;
    Sampler::sobol(
        &[seed, pixel, CAMERA_STREAM],
        iteration as u64,
        CAMERA_SOBOL_DIMS,
        &[seed, iteration as u64, pixel, CAMERA_STREAM],
    )
}

/// [`auto_radius`] looks at a grid of at most this many pixels along the film's longer side.
const AUTO_RADIUS_SAMPLES: u32 = 32;
/// [`auto_radius`]'s radius in pixel footprints (of the median footprint).
const AUTO_RADIUS_FOOTPRINTS: f32 = 3.0;
/// [`auto_radius`] where no pixel sees a surface: this fraction of the scene's radius, but at least
/// [`AUTO_RADIUS_MIN`].
const AUTO_RADIUS_OF_SCENE: f32 = 1e-3;
/// Smallest radius [`auto_radius`] returns where no pixel sees a surface.
const AUTO_RADIUS_MIN: f32 = 1e-4;

/// What every pass of one iteration reads: the scene, the settings, the iteration and its wavelengths.
#[derive(Clone, Copy)]
struct Iteration<'a> {
    scene: &'a RenderScene,
    settings: &'a SppmSettings,
    index: u32,
    w: &'a SampledWavelengths,
    /// With the connection to Cherenkov cones and photons both: receivers nearer than this to the
    /// emitting point get their direct light from photons, the others from the connection (the
    /// render's initial radius; [`CherenkovEstimator::Both`]).
    near: f32,
    /// A transient render's setup (time.rs), `None` for a steady-state one.
    time: Option<&'a TransientSetup>,
    /// A transient render's time-kernel half-width this iteration, ns.
    time_kernel_ns: f64,
}

/// The pixel at row-major index `i` of `b`.
#[inline]
fn pixel_at(b: PixelBounds, i: usize) -> (u32, u32) {
    let bw = b.x1 - b.x0;
    (b.x0 + (i as u32 % bw), b.y0 + (i as u32 / bw))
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
    render_iterations(scene, settings, None, range, film, progress, should_stop)
}

/// [`render_sppm`] that also splits each iteration's estimate over the time bins of `setup` into
/// `transient` (docs/transient.md): `film` receives exactly what [`render_sppm`] gives it. Refused
/// for scenes with participating media, pbrt-v3's per-pixel radius and the Cherenkov connection
/// (whose direct light carries no time yet).
pub fn render_sppm_transient(
    scene: &RenderScene,
    settings: &SppmSettings,
    setup: &TransientSetup,
    range: Range<u32>,
    (film, transient): (&mut Film, &mut TransientFilm),
    progress: &(dyn Fn(SppmProgress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> Result<SppmStats, String> {
    time::check(scene, settings, setup, film, transient)?;
    let time = Some((setup, transient));
    Ok(render_iterations(
        scene,
        settings,
        time,
        range,
        film,
        progress,
        should_stop,
    ))
}

fn render_iterations(
    scene: &RenderScene,
    settings: &SppmSettings,
    mut time: Option<(&TransientSetup, &mut TransientFilm)>,
    range: Range<u32>,
    film: &mut Film,
    progress: &(dyn Fn(SppmProgress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> SppmStats {
    let start = Instant::now();
    let b = film.bounds();
    let npix = (b.x1 - b.x0) as usize * (b.y1 - b.y0) as usize;
    let r0 = settings
        .radius
        .filter(|r| *r > 0.0 && r.is_finite())
        .unwrap_or_else(|| auto_radius(scene));
    let range = range.start.min(settings.iterations)..range.end.min(settings.iterations);
    let per_pixel = settings.radius_update == RadiusUpdate::Pixel;
    let photons_per = settings.photons_per_iteration.max(1);
    let mut stats = SppmStats {
        iterations: range.start..range.start,
        photons: 0,
        initial_radius: r0,
        camera_time: Duration::ZERO,
        photon_time: Duration::ZERO,
        grid_entries: 0,
    };
    let mut last_iteration = Duration::ZERO;

    // Buffers reused by every iteration (no per-iteration allocation or page faults).
    let mut pixel_state = vec![PixelRadius::new(r0); npix];
    let mut lds = vec![SampledSpectrum::zero(); npix];
    let mut direct_rgb = vec![[0.0f32; 3]; npix];
    // A transient render's direct light without the direct view, and the view's timed splats
    // (docs/transient.md): the view goes into the bins of the tracks' times.
    let mut camera_direct = vec![[0.0f32; 3]; if time.is_some() { npix } else { 0 }];
    let mut view_times = crate::transient::ViewTimes::default();
    let mut vis = VisiblePoints::new(npix);
    let mut sums = PhotonSums::new(npix, per_pixel);
    let media = scene.has_media();
    let mut volume = VolumeState::new(scene, if media { npix } else { 0 });
    let mut time_sums = time
        .as_ref()
        .map(|(setup, _)| time::TimeSums::new(npix, &setup.bins));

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
        let ctx = Iteration {
            scene,
            settings,
            index: it,
            w: &w,
            near: if settings.cherenkov == CherenkovEstimator::Both {
                r0
            } else {
                0.0
            },
            time: time.as_ref().map(|(setup, _)| *setup),
            time_kernel_ns: 0.0,
        };
        let global_r2 = radius_squared(r0 as f64, settings.alpha, it) as f32;
        let ctx = Iteration {
            time_kernel_ns: ctx
                .time
                .map_or(0.0, |s| s.kernel_at((global_r2 as f64).sqrt(), r0 as f64)),
            ..ctx
        };

        let t0 = Instant::now();
        if media {
            volume::camera_pass(&ctx, b, &mut lds, &mut vis.vps, &mut volume);
        } else {
            camera_pass(&ctx, b, &mut lds, &mut direct_rgb, &mut vis.vps);
        }
        if settings.cherenkov_direct {
            // The tracks seen directly: new light, added to the iteration's sample of each pixel
            // (the camera pass leaves `direct_rgb` zero in media scenes).
            if media {
                direct_rgb.fill([0.0; 3]);
            }
            let (w, h) = film.full_resolution();
            let setup = time.as_ref().map(|(setup, _)| *setup);
            if setup.is_some() {
                camera_direct.copy_from_slice(&direct_rgb);
            }
            view_times.clear();
            crate::cherenkov::direct_view::add_view(
                scene,
                settings.seed,
                it as u64,
                crate::cherenkov::direct_view::samples_per_pass(w, h),
                b,
                &mut direct_rgb,
                setup.map(|s| (s, &mut view_times.list)),
            );
            view_times.index(npix);
        } else if time.is_some() {
            camera_direct.copy_from_slice(&direct_rgb);
        }
        stats.camera_time += t0.elapsed();

        let t1 = Instant::now();
        let entries = vis.rebuild(|i| {
            if per_pixel {
                pixel_state[i].r2()
            } else {
                global_r2
            }
        });
        stats.grid_entries = stats.grid_entries.max(entries);
        if media {
            volume::photon_pass(&ctx, photons_per, &vis, &mut sums, &mut volume);
            // The volume radius follows the global schedule in every radius mode (docs/sppm.md).
            let r2_volume = radius_squared((r0 * VOLUME_RADIUS_FACTOR) as f64, settings.alpha, it);
            volume::gather(
                &ctx,
                b,
                &mut volume,
                r2_volume as f32,
                photons_per,
                &mut lds,
            );
        } else {
            photon_pass(&ctx, photons_per, &vis, &mut sums, time_sums.as_mut());
        }
        stats.photons += photons_per;
        stats.photon_time += t1.elapsed();

        if per_pixel {
            update_pixel_radii(
                &mut pixel_state,
                &w,
                (&lds, &direct_rgb),
                &vis.vps,
                &sums,
                settings.alpha,
            );
        } else {
            let scale = density_scale(photons_per, global_r2);
            add_global_estimate(film, &w, (&lds, &direct_rgb), &vis.vps, &sums, scale);
            if let (Some((setup, transient)), Some(ts)) = (time.as_mut(), time_sums.as_ref()) {
                let direct = (&lds[..], &camera_direct[..], &view_times);
                time::add_transient_estimate(setup, transient, &w, direct, &vis.vps, ts, scale);
            }
        }
        stats.iterations.end = it + 1;
        last_iteration = it_start.elapsed();
        progress(SppmProgress {
            iterations_done: stats.iterations.len() as u32,
            iterations_total: range.end - range.start,
            photons: stats.photons,
            elapsed: start.elapsed(),
        });
    }

    if per_pixel {
        let iters = stats.iterations.len().max(1) as f64;
        add_pixel_estimate(film, &pixel_state, iters, photons_per);
    }
    stats
}
