//! `cherenkov render`.

use std::process::ExitCode;

/// Arguments of `cherenkov render`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `cherenkov render`.
pub fn run(_args: Args) -> ExitCode {
    eprintln!("cherenkov render: not built yet");
    ExitCode::FAILURE
}
