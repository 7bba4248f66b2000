//! The short fuzzing run on stable Rust: the scene parser's and the PLY reader's committed fuzz
//! seeds and crash regressions (`fuzz/seeds`, `fuzz/regressions`), and 20,000 fixed-seed
//! mutations of them, through the cargo-fuzz targets' own entry points; none may panic.
//! docs/validation.md (Fuzzing) says how to run the real fuzzers.

#[path = "../../../fuzz/src/replay.rs"]
mod replay;
#[path = "../../../fuzz/src/scene.rs"]
mod scene;

#[test]
fn scene_parser_fuzz_inputs_never_panic() {
    let fuzz = replay::fuzz_dir(env!("CARGO_MANIFEST_DIR"));
    let seen = replay::replay(&fuzz, "scene_parser", scene::scene_parser, 20_000);
    println!("scene_parser: {seen:?}");
    // The seeds are real scenes: they parse, and some mutations still do.
    assert!(seen.accepted > seen.committed / 2, "{seen:?}");
    assert!(seen.accepted < seen.committed + seen.mutated, "{seen:?}");
}

#[test]
fn ply_fuzz_inputs_never_panic() {
    let fuzz = replay::fuzz_dir(env!("CARGO_MANIFEST_DIR"));
    let seen = replay::replay(&fuzz, "ply", scene::ply, 20_000);
    println!("ply: {seen:?}");
    assert!(seen.accepted > seen.committed / 2, "{seen:?}");
    assert!(seen.accepted < seen.committed + seen.mutated, "{seen:?}");
}
