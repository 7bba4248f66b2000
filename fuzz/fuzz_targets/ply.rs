//! cargo-fuzz target `ply`: [`cherenkov_fuzz::scene::ply`] on every input (docs/validation.md, Fuzzing).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cherenkov_fuzz::scene::ply(data);
});
