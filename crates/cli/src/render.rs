//! `cherenkov render`: render a scene file (or the built-in example) to EXR and/or PNG.
//!
//! Flags override the scene's own settings. Errors print `file:line:col: ...`, exit non-zero and write
//! nothing. Images are written atomically, so an interrupted render never leaves half a file.

use cherenkov_film::Image;
use cherenkov_render::integrator::sppm::{
    render_sppm, RadiusUpdate, SppmProgress, SppmSettings, SppmStats,
};
use cherenkov_render::render::{render_path, PathSettings, Progress};
use cherenkov_render::scene::RenderScene;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Duration;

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
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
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
    if w == 0 || h == 0 || w > 65536 || h > 65536 {
        return Err(format!("resolution out of range: '{s}'"));
    }
    Ok((w, h))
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
    if !args.quiet {
        for w in &scene.warnings {
            eprintln!("warning: {}: {}", w.loc, w.message);
        }
    }
    if let Some((w, h)) = args.resolution {
        scene.film.x_resolution = w;
        scene.film.y_resolution = h;
    }
    let integrator = args
        .integrator
        .clone()
        .unwrap_or_else(|| scene.integrator.name.clone());
    let integrator = match integrator.as_str() {
        "path" | "volpath" | "bdpt" | "mlt" | "ambientocclusion" | "directlighting" | "whitted" => {
            if integrator != "path" && args.integrator.is_none() && !args.quiet {
                eprintln!("warning: integrator \"{integrator}\" is rendered with the path tracer");
            }
            "path"
        }
        "sppm" => "sppm",
        other => {
            return Err(format!(
                "unknown integrator '{other}' (expected path or sppm)"
            ))
        }
    };
    let outputs = output_paths(args, &scene);
    for o in &outputs {
        match o
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
        {
            Some(e) if e == "exr" || e == "png" => {}
            _ => return Err(format!("{}: output must end in .exr or .png", o.display())),
        }
    }

    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build_global()
            .map_err(|e| format!("cannot set up {n} threads: {e}"))?;
    }

    let built = RenderScene::build(&scene)?;
    if !args.quiet {
        for w in &built.warnings {
            eprintln!("warning: {w}");
        }
    }
    let (image, metadata, summary, rejected) = if integrator == "sppm" {
        render_sppm_cmd(args, &scene, &built, &scene_name, &outputs)?
    } else {
        render_path_cmd(args, &scene, &built, &scene_name)
    };
    for o in &outputs {
        let meta: Vec<(&str, String)> = metadata.iter().map(|(k, v)| (*k, v.clone())).collect();
        cherenkov_film::write_image(o, &image, args.exposure, &meta)?;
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

fn render_path_cmd(
    args: &Args,
    scene: &cherenkov_scene::Scene,
    built: &RenderScene,
    scene_name: &str,
) -> Rendered {
    let settings = PathSettings {
        spp: args.spp.unwrap_or(scene.sampler.pixel_samples).max(1),
        max_depth: args.maxdepth.unwrap_or(scene.integrator.max_depth),
        seed: args.seed,
        time_limit: args.time_limit.map(Duration::from_secs_f64),
    };
    let bar = progress_bar(args.quiet, settings.spp as u64, "spp");
    let report = |p: Progress| {
        bar.set_position(p.spp_done as u64);
        let secs = p.elapsed.as_secs_f64().max(1e-9);
        bar.set_message(format!("{:.2} Mrays/s", p.rays as f64 / secs / 1e6));
    };
    let out = render_path(built, &settings, &report);
    bar.finish_and_clear();
    let secs = out.elapsed.as_secs_f64();
    let total_rays = out.rays + out.shadow_rays;
    let mut metadata = common_metadata(scene_name, "path", settings.seed, settings.max_depth, secs);
    metadata.push(("samples", out.spp_done.to_string()));
    let summary = format!(
        "{} spp, {secs:.2} s, {:.2} Mrays/s ({total_rays} rays)",
        out.spp_done,
        total_rays as f64 / secs.max(1e-9) / 1e6
    );
    (
        out.film.image(0.0),
        metadata,
        summary,
        out.film.rejected_samples(),
    )
}

fn render_sppm_cmd(
    args: &Args,
    scene: &cherenkov_scene::Scene,
    built: &RenderScene,
    scene_name: &str,
    outputs: &[PathBuf],
) -> Result<Rendered, String> {
    let p = &scene.integrator.params;
    let iterations = args
        .iterations
        .or(args.spp)
        .or_else(|| {
            p.int("iterations")
                .or_else(|| p.int("numiterations"))
                .map(|v| v.max(1) as u32)
        })
        .unwrap_or(scene.sampler.pixel_samples.max(1));
    let photons = args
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
        radius: args.radius.or_else(|| p.float("radius").map(|r| r as f32)),
        alpha,
        max_depth: args.maxdepth.unwrap_or(scene.integrator.max_depth),
        seed: args.seed,
        radius_update,
        time_limit: args.time_limit.map(Duration::from_secs_f64),
    };
    let write_every = p
        .int("imagewritefrequency")
        .filter(|&v| v > 0)
        .map(|v| v as u32);
    let bar = progress_bar(args.quiet, iterations as u64, "iterations");
    // Iterations finished in earlier blocks (imagewritefrequency renders in blocks).
    let offset = AtomicU32::new(0);
    let report = |pr: SppmProgress| {
        let total_done = offset.load(Ordering::Relaxed) + pr.iterations_done;
        bar.set_position(total_done as u64);
        let secs = pr.elapsed.as_secs_f64().max(1e-9);
        bar.set_message(format!(
            "{} photons, {:.0} photons/s",
            total_done as u64 * photons,
            pr.photons as f64 / secs
        ));
    };
    let mut film = cherenkov_film::Film::new(&built.film);
    let mut stats: Option<SppmStats> = None;
    let mut next = 0u32;
    let start = std::time::Instant::now();
    // With imagewritefrequency, render in blocks and write the running image after each block.
    let block = write_every.unwrap_or(iterations).max(1);
    while next < iterations {
        let end = (next + block).min(iterations);
        let mut s = settings.clone();
        s.time_limit = settings
            .time_limit
            .map(|t| t.saturating_sub(start.elapsed()));
        let out = render_sppm(built, &s, next..end, &mut film, &report, &|| false);
        let stopped_early = out.iterations.end < end;
        next = out.iterations.end;
        offset.store(next, Ordering::Relaxed);
        stats = Some(match stats.take() {
            None => out,
            Some(mut acc) => {
                acc.iterations = acc.iterations.start..out.iterations.end;
                acc.photons += out.photons;
                acc.camera_time += out.camera_time;
                acc.photon_time += out.photon_time;
                acc.grid_entries = acc.grid_entries.max(out.grid_entries);
                acc
            }
        });
        if write_every.is_some() && next < iterations && !stopped_early {
            for o in outputs {
                cherenkov_film::write_image(o, &film.image(0.0), args.exposure, &[])?;
            }
        }
        if stopped_early {
            break;
        }
    }
    bar.finish_and_clear();
    let out = stats.ok_or("no iterations to render")?;
    let secs = start.elapsed().as_secs_f64();
    let mut metadata = common_metadata(scene_name, "sppm", settings.seed, settings.max_depth, secs);
    let done = out.iterations.end - out.iterations.start;
    metadata.push(("iterations", done.to_string()));
    metadata.push(("photonsPerIteration", photons.to_string()));
    metadata.push(("initialRadius", out.initial_radius.to_string()));
    let summary = format!(
        "{done} iterations x {photons} photons, radius {:.4}, {secs:.2} s, {:.0} photons/s (camera {:.2} s, photons {:.2} s)",
        out.initial_radius,
        out.photons as f64 / secs.max(1e-9),
        out.camera_time.as_secs_f64(),
        out.photon_time.as_secs_f64()
    );
    let rejected = film.rejected_samples();
    Ok((film.image(0.0), metadata, summary, rejected))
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
