//! `cherenkov merge`: add partial renders (shards, checkpoints) and write the images.
//!
//! Every partial is read and checked before anything is written: parts of another scene, other
//! settings, another format version, damaged files and overlapping iterations are refused with a
//! message naming the file, exit non-zero, and no output is touched. Iterations no part covers are
//! reported (and refused with `--complete`).

use crate::render::is_partial_path;
use cherenkov_render::partial::{missing_iterations, Merger, Partial, PartialView};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `cherenkov merge`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Partial files written by `render --shard` or `--checkpoint`.
    #[arg(required = true, value_name = "PARTIAL")]
    pub partials: Vec<PathBuf>,
    /// Output: .exr (linear float), .png (8-bit sRGB) and/or .partial (the merged sums); repeatable.
    #[arg(short = 'o', long = "output", required = true)]
    pub outputs: Vec<PathBuf>,
    /// Refuse (and write nothing) if some iterations of the render are in no partial.
    #[arg(long)]
    pub complete: bool,
    /// Exposure for PNG output, in stops.
    #[arg(long, default_value_t = 0.0)]
    pub exposure: f32,
    /// Colour space of EXR output: srgb (linear, the default), rec2020 (linear) or acescg; marked in
    /// the header. PNG is always sRGB (docs/architecture.md, "Colour").
    #[arg(long, default_value = "srgb", value_parser = cherenkov_film::Gamut::parse)]
    pub gamut: cherenkov_film::Gamut,
    /// Print only errors and warnings.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Runs `cherenkov merge`.
pub fn run(args: Args) -> ExitCode {
    match merge(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            eprintln!("nothing was written");
            ExitCode::FAILURE
        }
    }
}

fn merge(args: &Args) -> Result<(), String> {
    for o in &args.outputs {
        let ext = o
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        if !matches!(ext.as_deref(), Some("exr" | "png" | "partial")) {
            return Err(format!(
                "{}: output must end in .exr, .png or .partial",
                o.display()
            ));
        }
        if args.partials.iter().any(|p| p == o) {
            return Err(format!("{}: is both an input and an output", o.display()));
        }
    }
    // One file at a time: memory holds the sum and the part being added, whatever the count.
    let mut merger = Merger::new();
    for path in &args.partials {
        merger.add(&path.display().to_string(), Partial::read(path)?)?;
    }
    let parts = merger.parts();
    let (merged, film) = merger.finish()?;
    let missing = missing_iterations(&merged);
    if !missing.is_empty() {
        let msg = format!(
            "iterations {missing} of 0..{} are in no partial ({} of {} missing)",
            merged.total_iterations,
            missing.len(),
            merged.total_iterations
        );
        if args.complete {
            return Err(msg);
        }
        eprintln!(
            "warning: {msg}; the image has the other {}",
            merged.iterations.len()
        );
    }
    let image = film.image(0.0);
    let metadata = [
        ("iterations", merged.iterations.len().to_string()),
        ("iterationSet", merged.iterations.to_string()),
        ("photons", merged.photons.to_string()),
        ("seed", merged.seed.to_string()),
        ("partials", parts.to_string()),
        (
            "renderer",
            format!("cherenkov {}", env!("CARGO_PKG_VERSION")),
        ),
    ];
    for o in &args.outputs {
        if is_partial_path(o) {
            PartialView {
                sums: film.sums(),
                ..merged.view()
            }
            .write(o)?;
        } else {
            let meta: Vec<(&str, String)> = metadata.iter().map(|(k, v)| (*k, v.clone())).collect();
            cherenkov_film::write_image_in(o, &image, args.exposure, &meta, args.gamut)?;
            // A transient render's frames, streak image (middle row) and animation beside it.
            if let Some(tf) = &merged.time {
                let row = (film.bounds().y0 + film.bounds().y1) / 2;
                cherenkov_film::output::frames::write_transient(
                    o,
                    tf,
                    &film,
                    row,
                    args.exposure,
                    &meta,
                    args.gamut,
                )?;
            }
        }
    }
    if !args.quiet {
        eprintln!(
            "merged {} partials: {}x{} px, iterations {} of {}, {} photons, {:.2} s of rendering; wrote {}",
            parts,
            image.width,
            image.height,
            merged.iterations,
            merged.total_iterations,
            merged.photons,
            merged.render_seconds,
            args.outputs
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
        if film.rejected_samples() > 0 {
            eprintln!(
                "warning: {} non-finite samples were discarded",
                film.rejected_samples()
            );
        }
    }
    Ok(())
}
