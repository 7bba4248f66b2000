//! Integrators: the unidirectional path tracer (the reference) and spectral SPPM.

pub mod grid;
pub mod path;
pub mod radius;
pub mod sppm;
pub mod volpath;
