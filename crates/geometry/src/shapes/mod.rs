//! The geometry of the primitive kinds: triangles and pbrt's analytic shapes.

pub(crate) mod quadric;
pub(crate) mod triangle;
