//! The short fuzzing run on stable Rust: the track-file and partial-file readers' committed fuzz
//! seeds and crash regressions (`fuzz/seeds`, `fuzz/regressions`), and 20,000 fixed-seed
//! mutations of them, through the cargo-fuzz targets' own entry points; none may panic.
//! docs/validation.md (Fuzzing) says how to run the real fuzzers.

#[path = "../../../fuzz/src/render.rs"]
mod render;
#[path = "../../../fuzz/src/replay.rs"]
mod replay;

#[test]
fn track_file_fuzz_inputs_never_panic() {
    let fuzz = replay::fuzz_dir(env!("CARGO_MANIFEST_DIR"));
    let seen = replay::replay(&fuzz, "track_file", render::track_file, 20_000);
    println!("track_file: {seen:?}");
    assert!(seen.accepted > seen.committed / 2, "{seen:?}");
    assert!(seen.accepted < seen.committed + seen.mutated, "{seen:?}");
}

#[test]
fn partial_fuzz_inputs_never_panic() {
    let fuzz = replay::fuzz_dir(env!("CARGO_MANIFEST_DIR"));
    let seen = replay::replay(&fuzz, "partial", render::partial, 20_000);
    println!("partial: {seen:?}");
    assert!(seen.accepted > seen.committed / 2, "{seen:?}");
    assert!(seen.accepted < seen.committed + seen.mutated, "{seen:?}");
}
