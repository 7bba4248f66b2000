//! `cherenkov info`.

use std::process::ExitCode;

/// Arguments of `cherenkov info`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `cherenkov info`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("cherenkov info: not built yet");
    ExitCode::FAILURE
}
