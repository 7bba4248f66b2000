//! cargo-fuzz target `scene_parser`: [`cherenkov_fuzz::scene::scene_parser`] on every input (docs/validation.md, Fuzzing).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cherenkov_fuzz::scene::scene_parser(data);
});
