//! Helpers of the partial-render tests: the binary, a tiny scene, scratch directories, pixel bits.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `cherenkov` binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_cherenkov");

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The Cornell box with a glass sphere, rendered with SPPM.
pub fn cornell() -> PathBuf {
    repo_root().join("crates/scene/tests/data/cornell-box/cornell-glass-sppm-256.pbrt")
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cherenkov-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Flags of a small, fast render of the Cornell box (32x32, few photons).
pub fn small(iterations: u32) -> Vec<String> {
    [
        "--integrator",
        "sppm",
        "--resolution",
        "32x32",
        "--photons",
        "3000",
        "--seed",
        "7",
        "-q",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain(["--iterations".to_string(), iterations.to_string()])
    .collect()
}

/// Runs the binary with `args` in `dir`.
pub fn run(dir: &Path, args: &[String]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

/// Runs `cherenkov render SCENE <flags> <extra>` and asserts success.
pub fn render(dir: &Path, flags: &[String], extra: &[&str]) -> Output {
    let mut args = vec!["render".to_string(), cornell().display().to_string()];
    args.extend(flags.iter().cloned());
    args.extend(extra.iter().map(|s| s.to_string()));
    let out = run(dir, &args);
    assert!(
        out.status.success(),
        "render {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs `cherenkov merge <args>`.
pub fn merge(dir: &Path, args: &[&str]) -> Output {
    let mut a = vec!["merge".to_string()];
    a.extend(args.iter().map(|s| s.to_string()));
    run(dir, &a)
}

/// Standard error as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The pixel bits of an EXR file.
pub fn exr_bits(path: &Path) -> Vec<u32> {
    let img = cherenkov_film::read_exr(path).unwrap_or_else(|e| panic!("{e}"));
    img.pixels
        .iter()
        .flat_map(|p| p.map(f32::to_bits))
        .collect()
}

/// The sums of a partial file.
pub fn sums(path: &Path) -> Vec<cherenkov_film::PixelSum> {
    cherenkov_render::partial::Partial::read(path)
        .unwrap_or_else(|e| panic!("{e}"))
        .sums
}

/// `flags` with the value of `name` replaced by `value`.
pub fn with(flags: &[String], name: &str, value: &str) -> Vec<String> {
    let mut f = flags.to_vec();
    let at = f.iter().position(|a| a == name).expect("flag present") + 1;
    f[at] = value.to_string();
    f
}
