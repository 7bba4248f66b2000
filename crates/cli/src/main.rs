//! The `cherenkov` command line: render scenes, inspect them, and print Cherenkov spectra.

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
    /// Print version information.
    Version,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Version => {
            println!("cherenkov {}", env!("CARGO_PKG_VERSION"));
            ExitCode::SUCCESS
        }
    }
}
