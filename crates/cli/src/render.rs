//! `cherenkov render`: render a scene file (or the built-in example) to EXR and/or PNG.
//!
//! Flags override the scene's own settings. Errors print `file:line:col: ...`, exit non-zero and write
//! nothing. Images are written atomically, so an interrupted render never leaves half a file.
//!
//! SPPM renders can be split and interrupted (see `cherenkov_render::partial`): `--shard K/N` renders
//! the K-th of N iteration sets, an output ending in `.partial` receives the film's exact sums,
//! `--checkpoint FILE` rewrites such a file every `--checkpoint-every` iterations or seconds and on
//! Ctrl-C / SIGTERM (then exits 0), and `--resume FILE` continues from one.

use cherenkov_film::TransientFilm;
use cherenkov_film::{Film, Image};
use cherenkov_render::integrator::sppm::{
    CherenkovEstimator, RadiusUpdate, SppmProgress, SppmSettings, TransientSetup,
};
use cherenkov_render::partial::{
    render_session, scene_hash, sppm_settings_text, IterationSet, Partial, PauseState, Pauses,
    RenderIdentity, SessionState, Shard, ShardMode,
};
use cherenkov_render::render::{
    render_path_samples, render_path_transient, PathSettings, Progress,
};
use cherenkov_render::scene::RenderScene;
use cherenkov_render::settings::{IntegratorSettings, Overrides, RenderSettings};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The built-in example scene, rendered when no scene is given.
const EXAMPLE_SCENE: &str = include_str!("../scenes/example.pbrt");

/// Arguments of `cherenkov render`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scene file (pbrt-v3 or pbrt-v4 syntax); the built-in example when omitted.
    pub scene: Option<PathBuf>,
    /// Output image(s): .exr (linear float) and/or .png (8-bit sRGB); repeatable.
    #[arg(short = 'o', long = "output")]
    pub outputs: Vec<PathBuf>,
    /// Integrator: path or sppm (default: the scene's).
    #[arg(long)]
    pub integrator: Option<String>,
    /// Samples per pixel (path tracer).
    #[arg(long)]
    pub spp: Option<u32>,
    /// SPPM iterations.
    #[arg(long)]
    pub iterations: Option<u32>,
    /// SPPM photons per iteration.
    #[arg(long)]
    pub photons: Option<u64>,
    /// SPPM initial radius (scene units).
    #[arg(long)]
    pub radius: Option<f32>,
    /// Maximum path depth (bounces).
    #[arg(long)]
    pub maxdepth: Option<u32>,
    /// SPPM: how Cherenkov lights are rendered: photons (only), connection (direct light by
    /// connecting to the cones, only) or both (connection for the direct light, photons for the
    /// rest). Default: the scene's "string cherenkovestimator", else photons.
    #[arg(long, value_parser = CherenkovEstimator::parse)]
    pub cherenkov: Option<CherenkovEstimator>,
    /// Whether the camera sees Cherenkov tracks directly (light traced from the cones to a pinhole
    /// camera, both integrators): on or off. Default: the scene's "string cherenkovdirect", else on.
    #[arg(long, value_parser = cherenkov_render::settings::parse_on_off)]
    pub cherenkov_direct: Option<bool>,
    /// Seed of all random numbers.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Image resolution, WxH.
    #[arg(long, value_parser = parse_resolution)]
    pub resolution: Option<(u32, u32)>,
    /// Stop after the last whole pass or iteration that fits in this many seconds.
    #[arg(long = "time-limit")]
    pub time_limit: Option<f64>,
    /// Exposure for PNG output, in stops.
    #[arg(long, default_value_t = 0.0)]
    pub exposure: f32,
    /// Colour space of EXR output: srgb (linear, the default), rec2020 (linear) or acescg; marked in
    /// the header. PNG is always sRGB (docs/architecture.md, "Colour").
    #[arg(long, default_value = "srgb", value_parser = cherenkov_film::Gamut::parse)]
    pub gamut: cherenkov_film::Gamut,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Render only shard K of N (0 <= K < N) of the SPPM iterations; pair with `-o FILE.partial`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// How shards split the iterations: contiguous blocks or interleaved (i mod N = K).
    #[arg(long = "shard-mode", value_enum, default_value_t = ShardModeArg::Contiguous)]
    pub shard_mode: ShardModeArg,
    /// Keep a checkpoint (a partial file) here, rewritten atomically as the render goes and on
    /// Ctrl-C / SIGTERM, after which the render exits 0.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Checkpoint cadence: a number of iterations (`10`) or a time (`90s`, `15m`, `2h`); default 10m.
    #[arg(
        long = "checkpoint-every",
        value_name = "N|TIME",
        value_parser = parse_cadence,
        requires = "checkpoint"
    )]
    pub checkpoint_every: Option<Cadence>,
    /// Continue from this checkpoint or partial file (same scene and settings).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Time-resolved rendering (SPPM or the path tracer, scenes without participating media;
    /// docs/transient.md): this many time bins over --time-range;
    /// each image output `DIR/t.EXT` then also gets one frame per bin (`t_0000.EXT`, ...), a streak
    /// image (`t_streak.EXT`) and, for PNG, an animation (`t_anim.png`).
    #[arg(long = "time-bins", value_name = "N", requires = "time_range")]
    pub time_bins: Option<u32>,
    /// The time range of the bins, T0:T1 in ns after the first particle left its origin, or in
    /// optical path length with a unit: `0:3m` (t = l / c, as mitransient counts).
    #[arg(long = "time-range", value_name = "T0:T1", requires = "time_bins")]
    pub time_range: Option<String>,
    /// Time-resolved: bin the light by its time at the visible point (mitransient's unwarped view)
    /// instead of at the sensor.
    #[arg(long = "time-unwarped", requires = "time_bins")]
    pub time_unwarped: bool,
    /// Time-resolved: the image row of the streak image (default: the middle row).
    #[arg(long = "streak-row", requires = "time_bins")]
    pub streak_row: Option<u32>,
    /// Treat every warning (of the scene file and of the render setup) as an error: print them,
    /// render nothing, write nothing and exit non-zero.
    #[arg(long)]
    pub strict: bool,
}

/// `--shard-mode` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShardModeArg {
    /// Shard K renders iterations [K I / N, (K + 1) I / N).
    Contiguous,
    /// Shard K renders the iterations i with i mod N = K.
    Interleaved,
}

/// How often checkpoints are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cadence {
    /// Every this many iterations.
    Iterations(u32),
    /// Every this much time.
    Time(Duration),
}

fn parse_cadence(s: &str) -> Result<Cadence, String> {
    let t = s.trim();
    let split = t
        .find(|c: char| !c.is_ascii_digit() && c != '.')
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let bad =
        || format!("expected a number of iterations or a time like 30s, 10m, 1h; found '{s}'");
    if unit.is_empty() {
        let n: u32 = num.parse().map_err(|_| bad())?;
        if n == 0 {
            return Err("checkpoint every 0 iterations: use 1 or more".to_string());
        }
        return Ok(Cadence::Iterations(n));
    }
    let v: f64 = num.parse().map_err(|_| bad())?;
    let secs = match unit {
        "s" => v,
        "m" => v * 60.0,
        "h" => v * 3600.0,
        _ => return Err(bad()),
    };
    if !(secs > 0.0 && secs < 1e9) {
        return Err(bad());
    }
    Ok(Cadence::Time(Duration::from_secs_f64(secs)))
}

/// The time bins of `--time-bins N --time-range T0:T1` (ns, or metres of optical path with `m`).
pub fn parse_time_bins(count: u32, range: &str) -> Result<cherenkov_film::TimeBins, String> {
    let (a, b) = range
        .split_once(':')
        .ok_or_else(|| format!("--time-range: expected T0:T1, found '{range}'"))?;
    let metres = b.trim().ends_with('m') && !b.trim().ends_with("nm");
    let num = |v: &str| -> Result<f64, String> {
        let v = v.trim().trim_end_matches("ns").trim_end_matches('m');
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("--time-range: bad number '{v}' in '{range}'"))
    };
    let (t0, t1) = (num(a)?, num(b)?);
    let (t0, t1) = if metres {
        let c = cherenkov_film::transient::C_M_PER_NS;
        (t0 / c, t1 / c)
    } else {
        (t0, t1)
    };
    cherenkov_film::TimeBins::over(t0, t1, count)
        .map_err(|e| format!("--time-bins/--time-range: {e}"))
}

/// True if `path` names a partial file.
pub fn is_partial_path(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("partial"))
}

fn parse_resolution(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WxH, found '{s}'"))?;
    let w: u32 = w
        .trim()
        .parse()
        .map_err(|_| format!("bad width in '{s}'"))?;
    let h: u32 = h
        .trim()
        .parse()
        .map_err(|_| format!("bad height in '{s}'"))?;
    if w == 0 || h == 0 {
        return Err(format!("expected a positive width and height, found '{s}'"));
    }
    cherenkov_scene::limits::check_film_size(w, h, [0.0, 1.0, 0.0, 1.0])?;
    Ok((w, h))
}

/// Checks that a count given by a flag is in `1..=max`.
fn check_count(flag: &str, value: Option<u64>, max: u64) -> Result<(), String> {
    match value {
        Some(v) if v == 0 || v > max => Err(format!(
            "--{flag}: expected 1..={max}, found {v} (docs/scene-input.md, \"Limits\")"
        )),
        _ => Ok(()),
    }
}

/// With `--strict`, any warning is an error: all of them are given, one per line.
fn strict_check(strict: bool, warnings: &[String]) -> Result<(), String> {
    if !strict || warnings.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} warning(s), and --strict makes warnings errors:\n  {}",
        warnings.len(),
        warnings.join("\n  ")
    ))
}

/// Runs `cherenkov render`.
pub fn run(args: Args) -> ExitCode {
    match render(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn render(args: &Args) -> Result<(), String> {
    use cherenkov_scene::limits::{MAX_ITERATIONS, MAX_PHOTONS_PER_ITERATION, MAX_PIXEL_SAMPLES};
    check_count("spp", args.spp.map(u64::from), u64::from(MAX_PIXEL_SAMPLES))?;
    check_count(
        "iterations",
        args.iterations.map(u64::from),
        u64::from(MAX_ITERATIONS),
    )?;
    check_count("photons", args.photons, MAX_PHOTONS_PER_ITERATION)?;
    let (mut scene, scene_name) = match &args.scene {
        Some(path) => (
            cherenkov_scene::parse_file(path).map_err(|e| e.to_string())?,
            path.display().to_string(),
        ),
        None => (
            cherenkov_scene::parse_str(EXAMPLE_SCENE, "<built-in example>", Path::new("."))
                .map_err(|e| e.to_string())?,
            "<built-in example>".to_string(),
        ),
    };
    let mut warnings: Vec<String> = scene
        .warnings
        .iter()
        .map(|w| format!("{}: {}", w.loc, w.message))
        .collect();
    let partial_mode = args.shard.is_some()
        || args.checkpoint.is_some()
        || args.resume.is_some()
        || args.outputs.iter().any(|o| is_partial_path(o));
    // The scene as parsed; the overrides below are settings, hashed separately.
    let source_hash = partial_mode.then(|| scene_hash(&scene));
    if let Some((w, h)) = args.resolution {
        scene.film.x_resolution = w;
        scene.film.y_resolution = h;
        // The scene's crop window of the new size.
        cherenkov_scene::limits::check_film_size(w, h, scene.film.crop_window)
            .map_err(|m| format!("--resolution: {m}"))?;
    }
    let overrides = Overrides {
        integrator: args.integrator.clone(),
        spp: args.spp,
        iterations: args.iterations,
        photons: args.photons,
        radius: args.radius,
        max_depth: args.maxdepth,
        seed: Some(args.seed),
        time_limit: args.time_limit.map(Duration::from_secs_f64),
        threads: args.threads,
        cherenkov: args.cherenkov,
        cherenkov_direct: args.cherenkov_direct,
    };
    let settings = RenderSettings::from_scene(&scene, &overrides)?;
    warnings.extend(settings.warnings.iter().cloned());
    let integrator = settings.integrator.name();
    let outputs = output_paths(args, &scene);
    for o in &outputs {
        match o
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
        {
            Some(e) if e == "exr" || e == "png" || e == "partial" => {}
            _ => {
                return Err(format!(
                    "{}: output must end in .exr, .png or .partial",
                    o.display()
                ))
            }
        }
    }
    if partial_mode && integrator != "sppm" {
        return Err(
            "--shard, --checkpoint, --resume and .partial outputs need the SPPM integrator \
             (--integrator sppm): the path tracer cannot be split yet"
                .to_string(),
        );
    }

    if let Some(n) = settings.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build_global()
            .map_err(|e| format!("cannot set up {n} threads: {e}"))?;
    }

    let built = RenderScene::build(&scene);
    if let Ok(b) = &built {
        warnings.extend(b.warnings.iter().cloned());
        warnings.extend(b.integrator_warnings(integrator));
    }
    strict_check(args.strict, &warnings)?;
    if !args.quiet {
        for w in &warnings {
            eprintln!("warning: {w}");
        }
    }
    let built = built?;
    // The flags' time bins, else the film's ("integer timebins"; docs/transient.md).
    let film_time = scene.film.time.clone();
    let time = match (args.time_bins, &args.time_range) {
        (Some(n), Some(r)) => Some(parse_time_bins(n, r)?),
        _ => film_time
            .as_ref()
            .map(|t| cherenkov_film::TimeBins::new(t.start_ns, t.bin_ns, t.bins))
            .transpose()
            .map_err(|e| format!("{}: {e}", scene.film.loc))?,
    };
    let unwarped = args.time_unwarped || film_time.is_some_and(|t| t.unwarped);
    let time = time.map(|b| (b, unwarped));
    let (image, metadata, summary, rejected) = match &settings.integrator {
        IntegratorSettings::Sppm(s) => {
            let job = SppmJob {
                desc: &scene,
                time,
                settings: s,
                write_every: settings.image_write_every,
                scene_name: &scene_name,
                outputs: &outputs,
                source_hash,
            };
            match render_sppm_cmd(args, &built, &job)? {
                Some(r) => r,
                // Interrupted: the checkpoint is written and the message printed.
                None => return Ok(()),
            }
        }
        IntegratorSettings::Path(s) => {
            let job = PathJob {
                desc: &scene,
                time,
                settings: s,
                scene_name: &scene_name,
                outputs: &outputs,
            };
            render_path_cmd(args, &built, &job)?
        }
    };
    for o in outputs.iter().filter(|o| !is_partial_path(o)) {
        let meta: Vec<(&str, String)> = metadata.iter().map(|(k, v)| (*k, v.clone())).collect();
        cherenkov_film::write_image_in(o, &image, args.exposure, &meta, args.gamut)?;
    }
    if !args.quiet {
        eprintln!(
            "{scene_name}: {}x{} px, {summary}, wrote {}",
            image.width,
            image.height,
            outputs
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
        if rejected > 0 {
            eprintln!("warning: {rejected} non-finite samples were discarded");
        }
    }
    Ok(())
}

type Rendered = (Image, Vec<(&'static str, String)>, String, u64);

fn progress_bar(quiet: bool, len: u64, unit: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::new(len);
    let template =
        format!("{{bar:40}} {{pos}}/{{len}} {unit}  {{msg}}  elapsed {{elapsed}}  eta {{eta}}");
    b.set_style(
        ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    b
}

fn common_metadata(
    scene_name: &str,
    integrator: &str,
    seed: u64,
    max_depth: u32,
    secs: f64,
) -> Vec<(&'static str, String)> {
    vec![
        ("scene", scene_name.to_string()),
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

/// A path-traced render as the CLI runs it: the settings, the time bins and where the frames go.
struct PathJob<'a> {
    desc: &'a cherenkov_scene::Scene,
    time: Option<(cherenkov_film::TimeBins, bool)>,
    settings: &'a PathSettings,
    scene_name: &'a str,
    outputs: &'a [PathBuf],
}

fn render_path_cmd(args: &Args, built: &RenderScene, job: &PathJob) -> Result<Rendered, String> {
    let PathJob {
        desc,
        time,
        settings,
        scene_name,
        outputs,
    } = *job;
    let bar = progress_bar(args.quiet, settings.spp as u64, "spp");
    let report = |p: Progress| {
        bar.set_position(p.spp_done as u64);
        let secs = p.elapsed.as_secs_f64().max(1e-9);
        bar.set_message(format!("{:.2} Mrays/s", p.rays as f64 / secs / 1e6));
    };
    let mut film = Film::new(&built.film);
    let mut transient = None;
    let run = match time {
        Some((bins, unwarped)) => {
            let setup = TransientSetup::new(desc, built, bins, unwarped);
            cherenkov_film::transient::check_transient_size(film.bounds().area(), bins.count)?;
            let mut tf = TransientFilm::new(film.bounds(), bins);
            let run = render_path_transient(
                built,
                settings,
                &setup,
                0..settings.spp,
                (&mut film, &mut tf),
                &report,
                &|| false,
            )?;
            transient = Some((setup, tf));
            run
        }
        None => render_path_samples(
            built,
            settings,
            0..settings.spp,
            &mut film,
            &report,
            &|| false,
        ),
    };
    bar.finish_and_clear();
    let secs = run.elapsed.as_secs_f64();
    let total_rays = run.rays + run.shadow_rays;
    let mut metadata = common_metadata(scene_name, "path", settings.seed, settings.max_depth, secs);
    metadata.push(("samples", run.spp_done.to_string()));
    let mut summary = format!(
        "{} spp, {secs:.2} s, {:.2} Mrays/s ({total_rays} rays)",
        run.spp_done,
        total_rays as f64 / secs.max(1e-9) / 1e6
    );
    if let Some((setup, tf)) = &transient {
        summary += &write_frames(args, outputs, (setup, tf), &film, &metadata)?;
    }
    Ok((film.image(0.0), metadata, summary, film.rejected_samples()))
}

/// Writes the frames, streak image and animation of a transient render beside every image output
/// (docs/transient.md) and returns the summary's time part.
fn write_frames(
    args: &Args,
    outputs: &[PathBuf],
    (setup, tf): (&TransientSetup, &TransientFilm),
    film: &Film,
    metadata: &[(&'static str, String)],
) -> Result<String, String> {
    let b = setup.bins;
    let row = args
        .streak_row
        .unwrap_or((film.bounds().y0 + film.bounds().y1) / 2);
    let mut meta = metadata.to_vec();
    meta.push((
        "timeConvention",
        if setup.unwarped { "unwarped" } else { "sensor" }.to_string(),
    ));
    let mut written = 0usize;
    for o in outputs.iter().filter(|o| !is_partial_path(o)) {
        let files = cherenkov_film::output::frames::write_transient(
            o,
            tf,
            film,
            row,
            args.exposure,
            &meta,
            args.gamut,
        )?;
        written += files.paths.len();
    }
    Ok(format!(
        ", {} time bins of {:.4} ns from {:.4} ns ({} frame files, {} MB of bins)",
        b.count,
        b.width_ns,
        b.start_ns,
        written,
        (tf.sums().len() * TransientFilm::BYTES_PER_PIXEL_BIN) >> 20
    ))
}

/// An SPPM render as the CLI runs it: the settings and where its parts go.
struct SppmJob<'a> {
    desc: &'a cherenkov_scene::Scene,
    time: Option<(cherenkov_film::TimeBins, bool)>,
    settings: &'a SppmSettings,
    write_every: Option<u32>,
    scene_name: &'a str,
    outputs: &'a [PathBuf],
    source_hash: Option<[u8; 32]>,
}

/// Sets a flag on the first Ctrl-C or SIGTERM; a second one ends the process at once.
fn stop_on_signals() -> Result<Arc<AtomicBool>, String> {
    let flag = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Registered first, so it sees the flag still unset on the first signal.
        signal_hook::flag::register_conditional_shutdown(sig, 130, Arc::clone(&flag))
            .map_err(|e| format!("cannot install a signal handler: {e}"))?;
        signal_hook::flag::register(sig, Arc::clone(&flag))
            .map_err(|e| format!("cannot install a signal handler: {e}"))?;
    }
    Ok(flag)
}

/// Renders SPPM; `None` if a signal stopped it (the checkpoint then holds the progress).
fn render_sppm_cmd(
    args: &Args,
    built: &RenderScene,
    job: &SppmJob,
) -> Result<Option<Rendered>, String> {
    let SppmJob {
        desc,
        time,
        settings,
        write_every,
        scene_name,
        outputs,
        source_hash,
    } = *job;
    let iterations = settings.iterations;
    let photons = settings.photons_per_iteration;
    let film = Film::new(&built.film);
    let setup = time.map(|(bins, unwarped)| TransientSetup::new(desc, built, bins, unwarped));
    let identity = match source_hash {
        Some(scene_hash) => {
            if settings.radius_update == RadiusUpdate::Pixel {
                return Err(
                    "radiusupdate \"pixel\" ties every iteration to the ones before it, so it cannot \
                     be sharded, checkpointed or resumed; use radiusupdate \"global\""
                        .to_string(),
                );
            }
            Some(RenderIdentity {
                scene_hash,
                settings: sppm_settings_text(settings, film.full_resolution(), film.bounds())
                    + &setup.as_ref().map_or(String::new(), |s| s.settings_lines()),
            })
        }
        None => None,
    };
    let mode = match args.shard_mode {
        ShardModeArg::Contiguous => ShardMode::Contiguous,
        ShardModeArg::Interleaved => ShardMode::Interleaved,
    };
    let target = match &args.shard {
        Some(s) => Shard::parse(s, mode)?.iterations(iterations),
        None => IterationSet::from_range(0..iterations),
    };
    if let Some(s) = &setup {
        cherenkov_film::transient::check_transient_size(film.bounds().area(), s.bins.count)?;
    }
    let time = setup.map(|s| {
        let tf = TransientFilm::new(film.bounds(), s.bins);
        (s, tf)
    });
    let mut state = SessionState {
        film,
        done: IterationSet::new(),
        photons: 0,
        seconds: 0.0,
        time,
    };
    if let (Some(path), Some(identity)) = (&args.resume, &identity) {
        let p = Partial::read(path)?;
        if !args.quiet {
            eprintln!("resuming from {}: {}", path.display(), p.summary());
        }
        if let Some(why) = identity.mismatch(&p.identity) {
            return Err(format!("{}: cannot resume from it: {why}", path.display()));
        }
        if !target.includes(&p.iterations) {
            return Err(format!(
                "{}: cannot resume from it: it holds iterations {} but this render covers {target}",
                path.display(),
                p.iterations
            ));
        }
        let time = match (state.time.take(), p.time.clone()) {
            (None, None) => None,
            (Some((setup, _)), Some(tf)) if tf.bins() == setup.bins => Some((setup, tf)),
            _ => {
                return Err(format!(
                    "{}: cannot resume from it: its time bins differ from this render's",
                    path.display()
                ))
            }
        };
        state = SessionState {
            done: p.iterations.clone(),
            photons: p.photons,
            seconds: p.render_seconds,
            film: p.into_film()?,
            time,
        };
    }

    let cadence = args.checkpoint.as_ref().map(|_| {
        args.checkpoint_every
            .unwrap_or(Cadence::Time(Duration::from_secs(600)))
    });
    let pauses = Pauses {
        every_iterations: [
            write_every,
            match cadence {
                Some(Cadence::Iterations(n)) => Some(n),
                _ => None,
            },
        ]
        .into_iter()
        .flatten()
        .min(),
        every: match cadence {
            Some(Cadence::Time(d)) => Some(d),
            _ => None,
        },
    };
    let stop_flag = match &args.checkpoint {
        Some(_) => Some(stop_on_signals()?),
        None => None,
    };
    let should_stop = || {
        stop_flag
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    };
    if let (Some(path), Some(cadence), false) = (&args.checkpoint, cadence, args.quiet) {
        let every = match cadence {
            Cadence::Iterations(n) => format!("{n} iterations"),
            Cadence::Time(d) => format!("{:.0} s", d.as_secs_f64()),
        };
        eprintln!(
            "checkpointing to {} every {every} and on Ctrl-C / SIGTERM",
            path.display()
        );
    }

    let todo_count = target.difference(&state.done).len();
    let bar = progress_bar(args.quiet, todo_count, "iterations");
    let report = |pr: SppmProgress| {
        bar.set_position(pr.iterations_done as u64);
        let secs = pr.elapsed.as_secs_f64().max(1e-9);
        bar.set_message(format!(
            "{} photons, {:.0} photons/s",
            pr.photons,
            pr.photons as f64 / secs
        ));
    };
    let start = Instant::now();
    let mut last_checkpoint = (Instant::now(), state.done.len());
    let mut last_image = state.done.len();
    let mut on_pause = |st: &PauseState| -> Result<(), String> {
        if let (Some(path), Some(identity), Some(cadence)) = (&args.checkpoint, &identity, cadence)
        {
            let due = match cadence {
                Cadence::Iterations(n) => st.done.len() >= last_checkpoint.1 + u64::from(n),
                Cadence::Time(d) => last_checkpoint.0.elapsed() >= d,
            };
            if due {
                st.partial(identity, settings).write(path)?;
                last_checkpoint = (Instant::now(), st.done.len());
            }
        }
        if let Some(n) = write_every {
            if st.done.len() >= last_image + u64::from(n) && !st.done.includes(&target) {
                for o in outputs.iter().filter(|o| !is_partial_path(o)) {
                    let image = st.film.image(0.0);
                    cherenkov_film::write_image_in(o, &image, args.exposure, &[], args.gamut)?;
                }
                last_image = st.done.len();
            }
        }
        Ok(())
    };
    let end = render_session(
        built,
        settings,
        &target,
        &mut state,
        pauses,
        &report,
        &should_stop,
        &mut on_pause,
    )?;
    bar.finish_and_clear();
    // The checkpoint ends up holding everything rendered, however the session ended.
    if let (Some(path), Some(identity)) = (&args.checkpoint, &identity) {
        state
            .pause_state()
            .partial(identity, settings)
            .write(path)?;
    }
    if end.stopped {
        if let Some(path) = &args.checkpoint {
            eprintln!(
                "interrupted: checkpoint {} holds iterations {} of {target}; continue with --resume {}",
                path.display(),
                state.done,
                path.display()
            );
        }
        return Ok(None);
    }
    if let Some(identity) = &identity {
        let partial = state.pause_state().partial(identity, settings);
        for o in outputs.iter().filter(|o| is_partial_path(o)) {
            partial.write(o)?;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    let mut metadata = common_metadata(scene_name, "sppm", settings.seed, settings.max_depth, secs);
    let done = state.done.len();
    metadata.push(("iterations", done.to_string()));
    metadata.push(("photonsPerIteration", photons.to_string()));
    let radius = end
        .initial_radius
        .map_or("none".to_string(), |r| format!("{r:.4}"));
    if let Some(r) = end.initial_radius {
        metadata.push(("initialRadius", r.to_string()));
    }
    let covered = if done == u64::from(iterations) {
        String::new()
    } else {
        format!(" (iterations {} of {iterations})", state.done)
    };
    let summary = format!(
        "{done} iterations{covered} x {photons} photons, radius {radius}, {secs:.2} s, {:.0} photons/s",
        (end.rendered * photons) as f64 / secs.max(1e-9),
    );
    let mut summary = summary;
    if let Some((setup, tf)) = &state.time {
        summary += &write_frames(args, outputs, (setup, tf), &state.film, &metadata)?;
    }
    let rejected = state.film.rejected_samples();
    Ok(Some((state.film.image(0.0), metadata, summary, rejected)))
}

/// Where the images go: `-o` paths, else the scene's Film filename, else `cherenkov.png` + `cherenkov.exr`.
fn output_paths(args: &Args, scene: &cherenkov_scene::Scene) -> Vec<PathBuf> {
    if !args.outputs.is_empty() {
        return args.outputs.clone();
    }
    if args.scene.is_some() {
        if let Some(name) = &scene.film.filename {
            let p = PathBuf::from(name);
            let stem = p.with_extension("");
            return vec![stem.with_extension("exr"), stem.with_extension("png")];
        }
        let stem = args
            .scene
            .as_ref()
            .and_then(|s| s.file_stem())
            .map(PathBuf::from);
        if let Some(stem) = stem {
            return vec![stem.with_extension("exr"), stem.with_extension("png")];
        }
    }
    vec![
        PathBuf::from("cherenkov.png"),
        PathBuf::from("cherenkov.exr"),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_film_size_limit_counts_the_film_as_it_is() {
        let film =
            std::mem::size_of::<cherenkov_film::PixelSum>() + std::mem::size_of::<[f32; 3]>();
        assert_eq!(cherenkov_scene::limits::FILM_BYTES_PER_PIXEL, film as u64);
    }

    #[test]
    fn cadences_are_iterations_or_times() {
        assert_eq!(parse_cadence("25"), Ok(Cadence::Iterations(25)));
        assert_eq!(
            parse_cadence("90s"),
            Ok(Cadence::Time(Duration::from_secs(90)))
        );
        assert_eq!(
            parse_cadence("1.5m"),
            Ok(Cadence::Time(Duration::from_secs(90)))
        );
        assert_eq!(
            parse_cadence("2h"),
            Ok(Cadence::Time(Duration::from_secs(7200)))
        );
        for bad in ["0", "", "s", "10 days", "-5m", "1e9h", "0s", "3x"] {
            assert!(parse_cadence(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn partial_outputs_are_told_by_extension() {
        assert!(is_partial_path(Path::new("a/part-3.partial")));
        assert!(is_partial_path(Path::new("X.PARTIAL")));
        assert!(!is_partial_path(Path::new("image.exr")));
        assert!(!is_partial_path(Path::new("partial")));
    }
}
