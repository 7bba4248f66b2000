//! cargo-fuzz target `partial`: [`cherenkov_fuzz::render::partial`] on every input (docs/validation.md, Fuzzing).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cherenkov_fuzz::render::partial(data);
});
