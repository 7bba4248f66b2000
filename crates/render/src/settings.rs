//! Render settings in one typed place, and `render(scene, settings)`.
//!
//! A scene file carries its own settings (`Integrator`, `Sampler "pixelsamples"`, SPPM parameters);
//! [`RenderSettings::from_scene`] reads them and applies [`Overrides`] (the CLI's flags, a library
//! user's fields), so the CLI, the examples and a Python module choose the integrator and its
//! parameters the same way. [`render`] renders a whole image with them; renders split into shards or
//! checkpoints drive [`crate::integrator::sppm::render_sppm`] over iteration ranges with the same
//! [`SppmSettings`] (docs/architecture.md).
//!
//! ```text
//! let desc = cherenkov_scene::parse_file(path)?;
//! let scene = RenderScene::build(&desc)?;
//! let settings = RenderSettings::from_scene(&desc, &Overrides { spp: Some(64), ..Default::default() })?;
//! let (film, stats) = render(&scene, &settings, &|_| {}, &|| false)?;
//! ```

use crate::integrator::sppm::{
    render_sppm, render_sppm_transient, CherenkovEstimator, RadiusUpdate, SppmProgress,
    SppmSettings, SppmStats,
};
use crate::render::{render_path_transient, render_path_until, PathSettings, Progress};
use crate::scene::RenderScene;
use crate::transient::TransientSetup;
use cherenkov_film::{Film, TimeBins, TransientFilm};
use cherenkov_scene::Scene;
use std::time::Duration;

/// Settings a caller sets over the scene's own; `None` keeps the scene's.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// `path` or `sppm` (pbrt's other integrator names render with the path tracer).
    pub integrator: Option<String>,
    /// Samples per pixel (path tracer; SPPM takes it as iterations when `iterations` is unset).
    pub spp: Option<u32>,
    /// SPPM iterations.
    pub iterations: Option<u32>,
    /// SPPM photons per iteration.
    pub photons: Option<u64>,
    /// SPPM initial radius, scene units.
    pub radius: Option<f32>,
    /// Maximum number of bounces.
    pub max_depth: Option<u32>,
    /// Seed of every random stream (0 when unset).
    pub seed: Option<u64>,
    /// Stop after the last whole pass or iteration that fits in this time.
    pub time_limit: Option<Duration>,
    /// Worker threads (all cores when unset); never changes the image.
    pub threads: Option<usize>,
    /// SPPM: how Cherenkov lights are rendered (`--cherenkov photons|connection|both`).
    pub cherenkov: Option<CherenkovEstimator>,
    /// Whether the camera sees Cherenkov tracks directly (`--cherenkov-direct on|off`; both
    /// integrators).
    pub cherenkov_direct: Option<bool>,
}

/// An integrator with its parameters.
#[derive(Clone, Debug)]
pub enum IntegratorSettings {
    /// The spectral path tracer.
    Path(PathSettings),
    /// Stochastic progressive photon mapping.
    Sppm(SppmSettings),
}

impl IntegratorSettings {
    /// `path` or `sppm`.
    pub fn name(&self) -> &'static str {
        match self {
            IntegratorSettings::Path(_) => "path",
            IntegratorSettings::Sppm(_) => "sppm",
        }
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        match self {
            IntegratorSettings::Path(s) => s.seed,
            IntegratorSettings::Sppm(s) => s.seed,
        }
    }

    /// Maximum number of bounces.
    pub fn max_depth(&self) -> u32 {
        match self {
            IntegratorSettings::Path(s) => s.max_depth,
            IntegratorSettings::Sppm(s) => s.max_depth,
        }
    }
}

/// Everything that decides how a scene is rendered.
#[derive(Clone, Debug)]
pub struct RenderSettings {
    /// The integrator and its parameters.
    pub integrator: IntegratorSettings,
    /// Worker threads (all cores when `None`).
    pub threads: Option<usize>,
    /// SPPM: write the running image every this many iterations (pbrt's `imagewritefrequency`).
    pub image_write_every: Option<u32>,
    /// Located remarks on the choice (an integrator of the file rendered with another).
    pub warnings: Vec<String>,
}

/// What a render reports while it runs.
#[derive(Clone, Copy, Debug)]
pub enum RenderProgress {
    /// A path-traced pass finished.
    Path(Progress),
    /// An SPPM iteration finished.
    Sppm(SppmProgress),
}

/// What a finished render did.
#[derive(Clone, Debug)]
pub enum RenderStats {
    /// Path tracer: samples per pixel taken, rays traced, wall time.
    Path {
        /// Samples per pixel actually taken.
        spp_done: u32,
        /// Closest-hit rays.
        rays: u64,
        /// Shadow rays.
        shadow_rays: u64,
        /// Wall time.
        elapsed: Duration,
    },
    /// SPPM's statistics.
    Sppm(SppmStats),
}

impl RenderSettings {
    /// The scene's settings with `o` applied over them; errors name the scene's `Integrator` line.
    pub fn from_scene(scene: &Scene, o: &Overrides) -> Result<RenderSettings, String> {
        let mut warnings = Vec::new();
        let name = o
            .integrator
            .clone()
            .unwrap_or_else(|| scene.integrator.name.clone());
        let seed = o.seed.unwrap_or(0);
        let max_depth = o.max_depth.unwrap_or(scene.integrator.max_depth);
        let cherenkov_direct = match o.cherenkov_direct {
            Some(on) => on,
            None => cherenkov_direct_of(scene)?,
        };
        let (integrator, image_write_every) = match name.as_str() {
            "path" | "volpath" | "bdpt" | "mlt" | "ambientocclusion" | "directlighting"
            | "whitted" => {
                if name != "path" && o.integrator.is_none() {
                    warnings.push(format!(
                        "{}: integrator \"{name}\" is rendered with the path tracer",
                        scene.integrator.loc
                    ));
                }
                let s = PathSettings {
                    spp: o.spp.unwrap_or(scene.sampler.pixel_samples).max(1),
                    max_depth,
                    seed,
                    time_limit: o.time_limit,
                    cherenkov_direct,
                };
                (IntegratorSettings::Path(s), None)
            }
            "sppm" => {
                let (mut s, every) = sppm_from_scene(scene, o, seed, max_depth)?;
                s.cherenkov_direct = cherenkov_direct;
                if !scene.media.is_empty() && s.cherenkov != CherenkovEstimator::Photons {
                    warnings.push(format!(
                        "{}: cherenkov estimator \"{}\" is not available in scenes with participating \
                         media yet; their Cherenkov light is rendered with photons",
                        scene.integrator.loc,
                        s.cherenkov.name()
                    ));
                    s.cherenkov = CherenkovEstimator::Photons;
                }
                (IntegratorSettings::Sppm(s), every)
            }
            other => {
                return Err(format!(
                    "unknown integrator '{other}' (expected path or sppm)"
                ))
            }
        };
        Ok(RenderSettings {
            integrator,
            threads: o.threads,
            image_write_every,
            warnings,
        })
    }
}

/// The integrator's `"string cherenkovdirect"`: `on` (the default) or `off`.
fn cherenkov_direct_of(scene: &Scene) -> Result<bool, String> {
    let p = &scene.integrator.params;
    let Some(q) = p.get("cherenkovdirect") else {
        return Ok(true);
    };
    parse_on_off(p.string("cherenkovdirect").unwrap_or(""))
        .map_err(|e| format!("{}: cherenkovdirect: {e}", q.loc))
}

/// `on` or `off` (the values of `"string cherenkovdirect"` and `--cherenkov-direct`).
pub fn parse_on_off(word: &str) -> Result<bool, String> {
    match word {
        "on" => Ok(true),
        "off" => Ok(false),
        other => Err(format!("expected on or off, found '{other}'")),
    }
}

/// SPPM settings from the scene's `Integrator "sppm"` parameters and the overrides, and its
/// `imagewritefrequency`.
fn sppm_from_scene(
    scene: &Scene,
    o: &Overrides,
    seed: u64,
    max_depth: u32,
) -> Result<(SppmSettings, Option<u32>), String> {
    let p = &scene.integrator.params;
    let iterations = o
        .iterations
        .or(o.spp)
        .or_else(|| {
            p.int("iterations")
                .or_else(|| p.int("numiterations"))
                .map(|v| v.clamp(1, u32::MAX as i64) as u32)
        })
        .unwrap_or(scene.sampler.pixel_samples.max(1));
    let photons = o
        .photons
        .or_else(|| {
            p.int("photonsperiteration")
                .filter(|&v| v > 0)
                .map(|v| v as u64)
        })
        .unwrap_or((scene.film.x_resolution as u64 * scene.film.y_resolution as u64).max(1));
    let radius_update = match p.string("radiusupdate").unwrap_or("global") {
        "global" => RadiusUpdate::Global,
        "pixel" => RadiusUpdate::Pixel,
        other => {
            return Err(format!(
                "{}: unknown radiusupdate '{other}' (expected global or pixel)",
                scene.integrator.loc
            ))
        }
    };
    let cherenkov = match o.cherenkov {
        Some(e) => e,
        None => match p.get("cherenkovestimator") {
            Some(q) => {
                let name = p.string("cherenkovestimator").unwrap_or("");
                CherenkovEstimator::parse(name).map_err(|e| format!("{}: {e}", q.loc))?
            }
            None => CherenkovEstimator::default(),
        },
    };
    let alpha = p.float("alpha").unwrap_or(2.0 / 3.0);
    if !(alpha > 0.0 && alpha <= 1.0) {
        return Err(format!(
            "{}: alpha must be in (0, 1], found {alpha}",
            scene.integrator.loc
        ));
    }
    let settings = SppmSettings {
        iterations,
        photons_per_iteration: photons,
        radius: o.radius.or_else(|| p.float("radius").map(|r| r as f32)),
        alpha,
        max_depth,
        seed,
        radius_update,
        time_limit: o.time_limit,
        cherenkov,
        cherenkov_direct: true,
    };
    let write_every = p
        .int("imagewritefrequency")
        .filter(|&v| v > 0)
        .map(|v| v.min(u32::MAX as i64) as u32);
    Ok((settings, write_every))
}

/// A time-resolved render's result ([`render_transient`]): the steady film, the time bins' film and
/// the setup they were made with.
pub struct TransientRender {
    /// The steady image (what [`render`] gives, bit for bit).
    pub film: Film,
    /// Per pixel and time bin, the light that arrived then.
    pub transient: TransientFilm,
    /// The bins and the time convention.
    pub setup: TransientSetup,
    /// The integrator's statistics.
    pub stats: RenderStats,
}

/// Renders the whole image of `scene` (described by `desc`) in time (docs/transient.md): `bins` at
/// the sensor, or at the first scene point the camera sees with `unwarped`, with either integrator.
/// Refused (an error, before anything is allocated) for what the integrators cannot render in time
/// and for more pixel-bins than the film accepts.
pub fn render_transient(
    desc: &Scene,
    scene: &RenderScene,
    settings: &RenderSettings,
    (bins, unwarped): (TimeBins, bool),
    progress: &(dyn Fn(RenderProgress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> Result<TransientRender, String> {
    let setup = TransientSetup::new(desc, scene, bins, unwarped);
    let mut film = Film::new(&scene.film);
    cherenkov_film::transient::check_transient_size(film.bounds().area(), bins.count)?;
    let mut transient = TransientFilm::new(film.bounds(), bins);
    let mut run = || -> Result<RenderStats, String> {
        match &settings.integrator {
            IntegratorSettings::Path(s) => {
                let out = render_path_transient(
                    scene,
                    s,
                    &setup,
                    0..s.spp,
                    (&mut film, &mut transient),
                    &|p| progress(RenderProgress::Path(p)),
                    should_stop,
                )?;
                Ok(RenderStats::Path {
                    spp_done: out.spp_done,
                    rays: out.rays,
                    shadow_rays: out.shadow_rays,
                    elapsed: out.elapsed,
                })
            }
            IntegratorSettings::Sppm(s) => render_sppm_transient(
                scene,
                s,
                &setup,
                0..s.iterations,
                (&mut film, &mut transient),
                &|p| progress(RenderProgress::Sppm(p)),
                should_stop,
            )
            .map(RenderStats::Sppm),
        }
    };
    let stats = match settings.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| format!("cannot set up {n} threads: {e}"))?
            .install(run)?,
        None => run()?,
    };
    Ok(TransientRender {
        film,
        transient,
        setup,
        stats,
    })
}

/// Renders the whole image of `scene` with `settings` into a new film. `should_stop` is asked between
/// SPPM iterations and between path-traced passes (the film then holds those finished).
pub fn render(
    scene: &RenderScene,
    settings: &RenderSettings,
    progress: &(dyn Fn(RenderProgress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
) -> Result<(Film, RenderStats), String> {
    let run = || match &settings.integrator {
        IntegratorSettings::Path(s) => {
            let out = render_path_until(
                scene,
                s,
                &|p| progress(RenderProgress::Path(p)),
                should_stop,
            );
            let stats = RenderStats::Path {
                spp_done: out.spp_done,
                rays: out.rays,
                shadow_rays: out.shadow_rays,
                elapsed: out.elapsed,
            };
            (out.film, stats)
        }
        IntegratorSettings::Sppm(s) => {
            let mut film = Film::new(&scene.film);
            let stats = render_sppm(
                scene,
                s,
                0..s.iterations,
                &mut film,
                &|p| progress(RenderProgress::Sppm(p)),
                should_stop,
            );
            (film, RenderStats::Sppm(stats))
        }
    };
    match settings.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
            .map_err(|e| format!("cannot set up {n} threads: {e}"))
            .map(|pool| pool.install(run)),
        None => Ok(run()),
    }
}
