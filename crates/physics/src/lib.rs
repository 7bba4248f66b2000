//! Cherenkov physics: particles, media, the Frank-Tamm formula, energy loss and transport.
//!
//! This crate knows nothing of rendering; the renderer depends on it, never the reverse.

pub mod constants;
pub mod refractive_index;

pub use refractive_index::{
    RefractiveIndex, RefractiveIndexError, SellmeierForm, SellmeierTerm, NAMED_MEDIA,
};
