//! The entry points of cherenkov's fuzz targets, and a small deterministic mutator that replays the
//! committed seeds and crash regressions through the same entry points on stable Rust (the crates'
//! `tests/fuzz_replay.rs` include these files; docs/validation.md, Fuzzing).

pub mod render;
pub mod replay;
pub mod scene;
