//! The `cherenkov` command line: render scenes (whole, in shards, with checkpoints), merge partial
//! renders, inspect scenes, and print Cherenkov spectra.

mod info;
mod merge;
mod render;
mod spectrum;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// cherenkov: a spectral renderer for Cherenkov radiation and ordinary pbrt scenes.
#[derive(Parser, Debug)]
#[command(name = "cherenkov", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene (the built-in example when none is given).
    Render(render::Args),
    /// Add partial renders (shards, checkpoints) and write the images.
    Merge(merge::Args),
    /// Parse a scene and print what it holds.
    Info(info::Args),
    /// Print the Cherenkov spectrum of a particle in a medium.
    Spectrum(spectrum::Args),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Render(a) => render::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Info(a) => info::run(a),
        Command::Spectrum(a) => spectrum::run(a),
    }
}
