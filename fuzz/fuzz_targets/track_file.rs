//! cargo-fuzz target `track_file`: [`cherenkov_fuzz::render::track_file`] on every input (docs/validation.md, Fuzzing).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cherenkov_fuzz::render::track_file(data);
});
