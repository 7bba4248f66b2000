//! pbrt-v3 / pbrt-v4 scene input: tokenizer, parser and the plain-data scene description.

pub mod description;

pub use description::*;
