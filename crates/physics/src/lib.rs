//! Cherenkov physics: particles, media, the Frank-Tamm formula, energy loss and transport.
//!
//! This crate knows nothing of rendering; the renderer depends on it, never the reverse.
