//! `cherenkov spectrum`.

use std::process::ExitCode;

/// Arguments of `cherenkov spectrum`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `cherenkov spectrum`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("cherenkov spectrum: not built yet");
    ExitCode::FAILURE
}
