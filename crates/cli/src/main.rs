//! The `cherenkov` command line: render scenes, inspect them, and print Cherenkov spectra.

mod info;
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
    /// Parse a scene and print what it holds.
    Info(info::Args),
    /// Print the Cherenkov spectrum of a particle in a medium.
    Spectrum(spectrum::Args),
}

fn main() -> ExitCode {
    match Cli::parse().command {
        Command::Render(a) => render::run(a),
        Command::Info(a) => info::run(a),
        Command::Spectrum(a) => spectrum::run(a),
    }
}
