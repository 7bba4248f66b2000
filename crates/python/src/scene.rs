//! `_Scene`: a parsed scene (a file, text, or the command's built-in example) with Cherenkov tracks
//! added from arrays, rendered as `cherenkov render` renders it.
//!
//! Overrides are the command's flags by name (`spp`, `iterations`, `photons`, `radius`, `maxdepth`,
//! `seed`, `threads`, `integrator`, `resolution`, `time_limit`, `strict`) and reach the renderer through
//! the same `RenderSettings::from_scene` (crates/render/src/settings.rs), so the same scene and seed
//! give the command's pixels to the bit. The metadata are the command's EXR header attributes.

use crate::errors::{partial_error, scene_error, warn_all, TrackError};
use crate::run::{frames_array, image_array, metadata_dict, run_released, Progress, Ticker};
use crate::tracks::{self, Columns};
use cherenkov_film::Film;
use cherenkov_render::integrator::sppm::RadiusUpdate;
use cherenkov_render::partial::{
    render_session, scene_hash, sppm_settings_text, IterationSet, Pauses, RenderIdentity,
    SessionState, Shard, ShardMode,
};
use cherenkov_render::scene::RenderScene;
use cherenkov_render::settings::{
    render, render_transient, IntegratorSettings, Overrides, RenderProgress, RenderSettings,
    RenderStats,
};
use numpy::{PyArray3, PyArray4, PyReadonlyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// The command's built-in example scene (`cherenkov render` without a scene).
const EXAMPLE_SCENE: &str = include_str!("../../cli/scenes/example.pbrt");
/// The name the command gives the built-in example.
const EXAMPLE_NAME: &str = "<built-in example>";
/// The file name track rows added from Python are located in.
const TRACKS_SOURCE: &str = "<tracks added from Python>";

/// The overrides a render accepts, by the command's flag names.
const OVERRIDE_NAMES: [&str; 14] = [
    "integrator",
    "cherenkov",
    "cherenkov_direct",
    "spp",
    "iterations",
    "photons",
    "radius",
    "maxdepth",
    "seed",
    "threads",
    "resolution",
    "time_limit",
    "strict",
    "progress",
];

/// The overrides of one render, read from keyword arguments.
struct Flags {
    overrides: Overrides,
    resolution: Option<(u32, u32)>,
    strict: bool,
    progress: Progress,
    /// The render is time-resolved (`render_transient`): a film's time bins are rendered, not
    /// warned about.
    time_resolved: bool,
}

/// A count in `1..=max`, named as the command's flag in errors.
fn count(name: &str, v: &Bound<'_, PyAny>, max: u64) -> PyResult<u64> {
    let n: i64 = v
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{name}: expected an integer")))?;
    if n < 1 || n as u64 > max {
        return Err(PyValueError::new_err(format!(
            "{name}: expected 1..={max}, found {n} (docs/scene-input.md, \"Limits\")"
        )));
    }
    Ok(n as u64)
}

/// `(w, h)` or `"WxH"`.
fn resolution(v: &Bound<'_, PyAny>) -> PyResult<(u32, u32)> {
    let (w, h): (i64, i64) = if v.is_instance_of::<PyString>() {
        let s: String = v.extract()?;
        let bad = || PyValueError::new_err(format!("resolution: expected WxH, found '{s}'"));
        let (a, b) = s.split_once(['x', 'X']).ok_or_else(bad)?;
        (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        )
    } else {
        v.extract()
            .map_err(|_| PyTypeError::new_err("resolution: expected (width, height) or \"WxH\""))?
    };
    if w < 1 || h < 1 || w > u32::MAX as i64 || h > u32::MAX as i64 {
        return Err(PyValueError::new_err(format!(
            "resolution: expected a positive width and height, found {w}x{h}"
        )));
    }
    let (w, h) = (w as u32, h as u32);
    cherenkov_scene::limits::check_film_size(w, h, [0.0, 1.0, 0.0, 1.0])
        .map_err(|m| PyValueError::new_err(format!("resolution: {m}")))?;
    Ok((w, h))
}

impl Flags {
    /// From `kwargs`; an unknown name is a `TypeError` listing the known ones.
    fn from_kwargs(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Flags> {
        use cherenkov_scene::limits::{
            MAX_ITERATIONS, MAX_PHOTONS_PER_ITERATION, MAX_PIXEL_SAMPLES,
        };
        let mut f = Flags {
            overrides: Overrides {
                seed: Some(0),
                ..Default::default()
            },
            resolution: None,
            strict: false,
            progress: Progress::Bar,
            time_resolved: false,
        };
        let Some(kwargs) = kwargs else {
            return Ok(f);
        };
        for (k, v) in kwargs.iter() {
            let key: String = k.extract()?;
            if v.is_none() {
                if key == "progress" {
                    f.progress = Progress::Off;
                }
                continue;
            }
            let o = &mut f.overrides;
            match key.as_str() {
                "integrator" => o.integrator = Some(v.extract()?),
                "cherenkov" => {
                    let name: String = v.extract()?;
                    o.cherenkov = Some(
                        cherenkov_render::integrator::sppm::CherenkovEstimator::parse(&name)
                            .map_err(|e| PyValueError::new_err(format!("cherenkov: {e}")))?,
                    );
                }
                "cherenkov_direct" => {
                    // `--cherenkov-direct on|off`, or a bool.
                    o.cherenkov_direct = Some(match v.extract::<String>() {
                        Ok(s) if s == "on" => true,
                        Ok(s) if s == "off" => false,
                        Ok(s) => {
                            return Err(PyValueError::new_err(format!(
                                "cherenkov_direct: expected 'on', 'off' or a bool, found '{s}'"
                            )))
                        }
                        Err(_) => v.is_truthy()?,
                    });
                }
                "spp" => o.spp = Some(count("spp", &v, MAX_PIXEL_SAMPLES.into())? as u32),
                "iterations" => {
                    o.iterations = Some(count("iterations", &v, MAX_ITERATIONS.into())? as u32)
                }
                "photons" => o.photons = Some(count("photons", &v, MAX_PHOTONS_PER_ITERATION)?),
                "radius" => o.radius = Some(v.extract()?),
                "maxdepth" => {
                    let d: i64 = v.extract()?;
                    o.max_depth = Some(u32::try_from(d).map_err(|_| {
                        PyValueError::new_err(format!("maxdepth: expected 0 or more, found {d}"))
                    })?);
                }
                "seed" => {
                    let s: i128 = v.extract()?;
                    o.seed = Some(u64::try_from(s).map_err(|_| {
                        PyValueError::new_err(format!("seed: expected 0..=2^64-1, found {s}"))
                    })?);
                }
                "threads" => o.threads = Some(count("threads", &v, 1 << 16)? as usize),
                "time_limit" => {
                    let t: f64 = v.extract()?;
                    if !(t > 0.0 && t < 1e9) {
                        return Err(PyValueError::new_err(format!(
                            "time_limit: expected seconds > 0, found {t}"
                        )));
                    }
                    o.time_limit = Some(Duration::from_secs_f64(t));
                }
                "resolution" => f.resolution = Some(resolution(&v)?),
                "strict" => f.strict = v.is_truthy()?,
                "progress" => f.progress = Progress::from_arg(&v)?,
                other => {
                    return Err(PyTypeError::new_err(format!(
                        "unknown render option '{other}' (the options are {})",
                        OVERRIDE_NAMES.join(", ")
                    )))
                }
            }
        }
        Ok(f)
    }
}

/// What `render_transient` returns: (frames, steady image, metadata).
type TransientResult<'py> = (
    Bound<'py, PyArray4<f32>>,
    Bound<'py, PyArray3<f32>>,
    Bound<'py, PyDict>,
);

/// A scene ready to render: the description with the overrides applied, the settings, the built
/// scene and what identifies it for partial files.
struct Prepared {
    settings: RenderSettings,
    built: RenderScene,
    source_hash: Option<[u8; 32]>,
}

/// A scene as `cherenkov render` reads it, with tracks added from Python.
#[pyclass(module = "cherenkov._cherenkov", name = "_Scene")]
pub struct Scene {
    desc: cherenkov_scene::Scene,
    name: String,
    /// Track files written for [`Scene::add_tracks`], removed with the scene.
    temp_files: Vec<PathBuf>,
}

impl Drop for Scene {
    fn drop(&mut self) {
        for f in &self.temp_files {
            // Nothing to do about a file already gone, or a directory other scenes still use.
            let _ = std::fs::remove_file(f);
            if let Some(dir) = f.parent() {
                let _ = std::fs::remove_dir(dir);
            }
        }
    }
}

/// Numbers the track files of this process.
static TRACK_FILES: AtomicU64 = AtomicU64::new(0);

impl Scene {
    fn new(desc: cherenkov_scene::Scene, name: String) -> Scene {
        Scene {
            desc,
            name,
            temp_files: Vec::new(),
        }
    }

    /// The overrides applied, the settings chosen and the scene built (with the GIL released), with
    /// the command's checks; warnings are issued as Python warnings (errors with `strict`).
    fn prepare(&self, py: Python<'_>, flags: &Flags, partial_mode: bool) -> PyResult<Prepared> {
        let mut scene = self.desc.clone();
        let mut warnings: Vec<String> = scene
            .warnings
            .iter()
            .map(|w| format!("{}: {}", w.loc, w.message))
            .collect();
        // The scene as parsed; the overrides are settings, hashed separately.
        let source_hash = partial_mode.then(|| scene_hash(&scene));
        if let Some((w, h)) = flags.resolution {
            scene.film.x_resolution = w;
            scene.film.y_resolution = h;
            cherenkov_scene::limits::check_film_size(w, h, scene.film.crop_window)
                .map_err(|m| PyValueError::new_err(format!("resolution: {m}")))?;
        }
        let settings = RenderSettings::from_scene(&scene, &flags.overrides).map_err(scene_error)?;
        warnings.extend(settings.warnings.iter().cloned());
        match &scene.film.time {
            // Not silent: `render` gives the steady image of a time-resolved film.
            Some(t) if !flags.time_resolved => warnings.push(format!(
                "the film has {} time bins (docs/transient.md): `render` gives the steady image, \
                 `render_transient` the frames",
                t.bins
            )),
            _ => {}
        }
        let integrator = settings.integrator.name();
        if partial_mode && integrator != "sppm" {
            return Err(scene_error(
                "shards and partial files need the SPPM integrator (integrator=\"sppm\"): the path \
                 tracer cannot be split yet",
            ));
        }
        let built = py.allow_threads(|| RenderScene::build(&scene));
        if let Ok(b) = &built {
            warnings.extend(b.warnings.iter().cloned());
            warnings.extend(b.integrator_warnings(integrator));
        }
        if flags.strict && !warnings.is_empty() {
            return Err(scene_error(format!(
                "{} warning(s), and strict=True makes warnings errors:\n  {}",
                warnings.len(),
                warnings.join("\n  ")
            )));
        }
        warn_all(py, &warnings)?;
        Ok(Prepared {
            settings,
            built: built.map_err(scene_error)?,
            source_hash,
        })
    }

    /// The metadata every render has, as the command writes them.
    fn common_metadata(
        &self,
        integrator: &str,
        seed: u64,
        max_depth: u32,
        secs: f64,
    ) -> Vec<(&'static str, String)> {
        vec![
            ("scene", self.name.clone()),
            ("integrator", integrator.to_string()),
            ("maxdepth", max_depth.to_string()),
            ("seed", seed.to_string()),
            ("renderTimeSeconds", format!("{secs:.3}")),
            (
                "renderer",
                format!("cherenkov {}", env!("CARGO_PKG_VERSION")),
            ),
        ]
    }
}

/// The Ticker's total and unit for `settings`.
fn steps_of(settings: &RenderSettings) -> (u64, &'static str) {
    match &settings.integrator {
        IntegratorSettings::Path(s) => (s.spp.into(), "spp"),
        IntegratorSettings::Sppm(s) => (s.iterations.into(), "iterations"),
    }
}

/// The bar's message for `p`.
fn tick(ticker: &Ticker, p: RenderProgress) {
    match p {
        RenderProgress::Path(p) => ticker.tick(p.spp_done.into(), || {
            let secs = p.elapsed.as_secs_f64().max(1e-9);
            format!("{:.2} Mrays/s", p.rays as f64 / secs / 1e6)
        }),
        RenderProgress::Sppm(p) => ticker.tick(p.iterations_done.into(), || {
            let secs = p.elapsed.as_secs_f64().max(1e-9);
            format!(
                "{} photons, {:.0} photons/s",
                p.photons,
                p.photons as f64 / secs
            )
        }),
    }
}

#[pymethods]
impl Scene {
    /// Reads a scene file (pbrt-v3 or pbrt-v4 syntax).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Scene> {
        let desc = cherenkov_scene::parse_file(&path).map_err(|e| scene_error(e.to_string()))?;
        Ok(Scene::new(desc, path.display().to_string()))
    }

    /// Reads a scene from text; `name` is the file name in its errors and metadata, `base_dir`
    /// where its relative file names (meshes, `Include`) are found; track files are found relative to
    /// the directory of `name`, as a file's are relative to the file.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", base_dir = None))]
    fn from_text(text: &str, name: &str, base_dir: Option<PathBuf>) -> PyResult<Scene> {
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let desc = cherenkov_scene::parse_str(text, name, &base)
            .map_err(|e| scene_error(e.to_string()))?;
        Ok(Scene::new(desc, name.to_string()))
    }

    /// The command's built-in example (the scene `cherenkov render` renders without one).
    #[staticmethod]
    fn builtin() -> PyResult<Scene> {
        let desc = cherenkov_scene::parse_str(EXAMPLE_SCENE, EXAMPLE_NAME, Path::new("."))
            .map_err(|e| scene_error(e.to_string()))?;
        Ok(Scene::new(desc, EXAMPLE_NAME.to_string()))
    }

    /// The scene's name in metadata: the path as given, the text's name, or `<built-in example>`.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// The film's (width, height) in pixels.
    #[getter]
    fn resolution(&self) -> (u32, u32) {
        (self.desc.film.x_resolution, self.desc.film.y_resolution)
    }

    /// The scene file's integrator name.
    #[getter]
    fn integrator(&self) -> String {
        self.desc.integrator.name.clone()
    }

    /// The number of lights, the Cherenkov lights of added tracks included.
    #[getter]
    fn light_count(&self) -> usize {
        self.desc.lights.len()
    }

    /// The parser's warnings, `file:line:column: message`.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.desc
            .warnings
            .iter()
            .map(|w| format!("{}: {}", w.loc, w.message))
            .collect()
    }

    /// Adds a `LightSource "cherenkov"` whose tracks are the rows of these columns (the track-file
    /// columns, docs/track-files.md), checked as a track file's rows are; returns the number of tracks.
    #[pyo3(signature = (track, particle, x, y, z, energy, time, event = None, rate = None, meters_per_unit = None))]
    #[allow(clippy::too_many_arguments)]
    fn add_tracks(
        &mut self,
        track: PyReadonlyArray1<'_, i64>,
        particle: Vec<String>,
        x: PyReadonlyArray1<'_, f64>,
        y: PyReadonlyArray1<'_, f64>,
        z: PyReadonlyArray1<'_, f64>,
        energy: PyReadonlyArray1<'_, f64>,
        time: PyReadonlyArray1<'_, f64>,
        event: Option<PyReadonlyArray1<'_, i64>>,
        rate: Option<f64>,
        meters_per_unit: Option<f64>,
    ) -> PyResult<usize> {
        let columns = Columns {
            event: event.as_ref().map(|e| e.as_array()),
            track: track.as_array(),
            particle: &particle,
            x: x.as_array(),
            y: y.as_array(),
            z: z.as_array(),
            energy: energy.as_array(),
            time: time.as_array(),
        };
        let (steps, track_count) = tracks::steps_from_columns(&columns)?;
        let mut params = String::new();
        for (name, v) in [("rate", rate), ("metersperunit", meters_per_unit)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return Err(TrackError::new_err(format!(
                        "{name} must be finite, found {v}"
                    )));
                }
                params.push_str(&format!(" \"float {name}\" [ {v:?} ]"));
            }
        }
        let dir = std::env::temp_dir().join(format!("cherenkov-python-{}", std::process::id()));
        std::fs::create_dir_all(&dir)
            .map_err(|e| scene_error(format!("{}: {e}", dir.display())))?;
        let k = TRACK_FILES.fetch_add(1, Ordering::Relaxed);
        let path = dir.join(format!("tracks-{k}.csv"));
        let shown = path.display().to_string();
        if shown.contains('"') || shown.contains('\\') {
            return Err(scene_error(format!(
                "{shown}: the temporary directory's name cannot be written in a scene"
            )));
        }
        let text = cherenkov_render::cherenkov::track_file::write(
            &steps,
            cherenkov_render::cherenkov::track_file::TrackFormat::Csv,
        );
        std::fs::write(&path, text).map_err(|e| scene_error(format!("{shown}: {e}")))?;
        self.temp_files.push(path);
        let snippet = format!(
            "WorldBegin\nLightSource \"cherenkov\" \"string tracks\" \"{shown}\"{params}\n"
        );
        let light = cherenkov_scene::parse_str(&snippet, TRACKS_SOURCE, Path::new("."))
            .map_err(|e| scene_error(e.to_string()))?
            .lights;
        self.desc.lights.extend(light);
        Ok(track_count)
    }

    /// Renders the whole image: (HxWx3 float32 array, metadata dict).
    #[pyo3(signature = (**kwargs))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<(Bound<'py, PyArray3<f32>>, Bound<'py, PyDict>)> {
        let flags = Flags::from_kwargs(kwargs)?;
        let p = self.prepare(py, &flags, false)?;
        let (total, unit) = steps_of(&p.settings);
        let ticker = Ticker::new(&flags.progress, total, unit);
        let start = Instant::now();
        let settings = &p.settings;
        let built = &p.built;
        let out = run_released(py, &flags.progress, &ticker, || {
            render(built, settings, &|pr| tick(&ticker, pr), &|| {
                ticker.should_stop()
            })
        })?;
        let secs = start.elapsed().as_secs_f64();
        let (film, stats) = out.map_err(scene_error)?;
        let metadata = match (&settings.integrator, &stats) {
            (
                IntegratorSettings::Path(s),
                RenderStats::Path {
                    spp_done, elapsed, ..
                },
            ) => {
                let mut m =
                    self.common_metadata("path", s.seed, s.max_depth, elapsed.as_secs_f64());
                m.push(("samples", spp_done.to_string()));
                m
            }
            (IntegratorSettings::Sppm(s), RenderStats::Sppm(st)) => {
                let mut m = self.common_metadata("sppm", s.seed, s.max_depth, secs);
                m.push(("iterations", st.iterations.len().to_string()));
                m.push(("photonsPerIteration", s.photons_per_iteration.to_string()));
                if !st.iterations.is_empty() {
                    m.push(("initialRadius", st.initial_radius.to_string()));
                }
                m
            }
            _ => self.common_metadata(settings.integrator.name(), 0, 0, secs),
        };
        finish(py, &film, &metadata)
    }

    /// Renders the whole image in time (docs/transient.md): (frames, steady image, metadata), the
    /// frames a float32 array of shape (bins, height, width, 3) whose sum over the bins is the
    /// steady image (to the film's rounding). The bins are `time_bins` over `time_range` (t0, t1)
    /// in ns, else the film's ("integer timebins"); `time_unwarped` takes the time at the first
    /// scene point the camera sees instead of at the sensor.
    #[pyo3(signature = (time_bins = None, time_range = None, time_unwarped = false, **kwargs))]
    fn render_transient<'py>(
        &self,
        py: Python<'py>,
        time_bins: Option<u32>,
        time_range: Option<(f64, f64)>,
        time_unwarped: bool,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<TransientResult<'py>> {
        let film_time = self.desc.film.time.as_ref();
        let bins = match (time_bins, time_range) {
            (Some(n), Some((t0, t1))) => cherenkov_film::TimeBins::over(t0, t1, n),
            (None, None) => match film_time {
                Some(t) => cherenkov_film::TimeBins::new(t.start_ns, t.bin_ns, t.bins),
                None => Err(
                    "no time bins: give time_bins and time_range (ns), or render a \
                             film with \"integer timebins\" (docs/transient.md)"
                        .to_string(),
                ),
            },
            _ => Err("time_bins and time_range go together".to_string()),
        }
        .map_err(|e| PyValueError::new_err(format!("time bins: {e}")))?;
        let unwarped = time_unwarped || film_time.is_some_and(|t| t.unwarped);
        let mut flags = Flags::from_kwargs(kwargs)?;
        flags.time_resolved = true;
        let p = self.prepare(py, &flags, false)?;
        let (total, unit) = steps_of(&p.settings);
        let ticker = Ticker::new(&flags.progress, total, unit);
        let start = Instant::now();
        let (settings, built, desc) = (&p.settings, &p.built, &self.desc);
        let out = run_released(py, &flags.progress, &ticker, || {
            render_transient(
                desc,
                built,
                settings,
                (bins, unwarped),
                &|pr| tick(&ticker, pr),
                &|| ticker.should_stop(),
            )
        })?;
        let secs = start.elapsed().as_secs_f64();
        let r = out.map_err(scene_error)?;
        let (seed, max_depth) = match &settings.integrator {
            IntegratorSettings::Path(s) => (s.seed, s.max_depth),
            IntegratorSettings::Sppm(s) => (s.seed, s.max_depth),
        };
        let mut m = self.common_metadata(settings.integrator.name(), seed, max_depth, secs);
        m.push(("timeStart", bins.start_ns.to_string()));
        m.push(("timeBinWidth", bins.width_ns.to_string()));
        m.push(("timeBins", bins.count.to_string()));
        let convention = if r.setup.unwarped {
            "unwarped"
        } else {
            "sensor"
        };
        m.push(("timeConvention", convention.to_string()));
        let frames: Vec<_> = (0..bins.count)
            .map(|k| r.transient.frame(k, &r.film))
            .collect();
        let frames = frames_array(py, &frames)?;
        let (steady, meta) = finish(py, &r.film, &m)?;
        Ok((frames, steady, meta))
    }

    /// Renders shard `shard` ("K/N") of the SPPM iterations into the partial file `output`, as
    /// `cherenkov render --shard K/N -o OUTPUT.partial`; returns what the file holds.
    #[pyo3(signature = (output, shard, shard_mode = "contiguous", **kwargs))]
    fn render_shard<'py>(
        &self,
        py: Python<'py>,
        output: PathBuf,
        shard: &str,
        shard_mode: &str,
        kwargs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !is_partial_path(&output) {
            return Err(PyValueError::new_err(format!(
                "{}: a shard's output must end in .partial",
                output.display()
            )));
        }
        let mode = match shard_mode {
            "contiguous" => ShardMode::Contiguous,
            "interleaved" => ShardMode::Interleaved,
            other => {
                return Err(PyValueError::new_err(format!(
                    "shard_mode: expected contiguous or interleaved, found '{other}'"
                )))
            }
        };
        let flags = Flags::from_kwargs(kwargs)?;
        let p = self.prepare(py, &flags, true)?;
        let IntegratorSettings::Sppm(settings) = &p.settings.integrator else {
            return Err(scene_error("shards need the SPPM integrator"));
        };
        if settings.radius_update == RadiusUpdate::Pixel {
            return Err(scene_error(
                "radiusupdate \"pixel\" ties every iteration to the ones before it, so it cannot \
                 be sharded; use radiusupdate \"global\"",
            ));
        }
        let target = Shard::parse(shard, mode)
            .map_err(PyValueError::new_err)?
            .iterations(settings.iterations);
        let film = Film::new(&p.built.film);
        let identity = RenderIdentity {
            scene_hash: p.source_hash.unwrap_or_default(),
            settings: sppm_settings_text(settings, film.full_resolution(), film.bounds()),
        };
        let mut state = SessionState {
            film,
            done: IterationSet::new(),
            photons: 0,
            seconds: 0.0,
            time: None,
        };
        let ticker = Ticker::new(&flags.progress, target.len(), "iterations");
        let built = &p.built;
        let state_ref = &mut state;
        let target_ref = &target;
        let end = run_released(py, &flags.progress, &ticker, || {
            render_session(
                built,
                settings,
                target_ref,
                state_ref,
                Pauses::default(),
                &|pr| tick(&ticker, RenderProgress::Sppm(pr)),
                &|| ticker.should_stop(),
                &mut |_| Ok(()),
            )
        })?
        .map_err(scene_error)?;
        if end.stopped {
            return Err(scene_error("the shard's render was stopped"));
        }
        state
            .pause_state()
            .partial(&identity, settings)
            .write(&output)
            .map_err(partial_error)?;
        let d = PyDict::new(py);
        d.set_item("path", output.display().to_string())?;
        d.set_item("iterations", state.done.to_string())?;
        d.set_item("iterations_done", state.done.len())?;
        d.set_item("total_iterations", settings.iterations)?;
        d.set_item("photons", state.photons)?;
        d.set_item("render_seconds", state.seconds)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "<cherenkov.Scene {:?}: {}x{}, {} lights, integrator {}>",
            self.name,
            self.desc.film.x_resolution,
            self.desc.film.y_resolution,
            self.desc.lights.len(),
            self.desc.integrator.name
        )
    }
}

/// True if `path` names a partial file (by its extension, as the command tells them).
pub fn is_partial_path(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("partial"))
}

/// The image and metadata of a finished film, warning of discarded samples as the command does.
pub fn finish<'py>(
    py: Python<'py>,
    film: &Film,
    metadata: &[(&str, String)],
) -> PyResult<(Bound<'py, PyArray3<f32>>, Bound<'py, PyDict>)> {
    let rejected = film.rejected_samples();
    if rejected > 0 {
        warn_all(
            py,
            &[format!("{rejected} non-finite samples were discarded")],
        )?;
    }
    let image = image_array(py, &film.image(0.0))?;
    Ok((image, metadata_dict(py, metadata)?))
}
