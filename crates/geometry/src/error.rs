//! The error a scene's geometry can fail with.

use cherenkov_scene::Loc;

/// A shape, instance or transform the geometry cannot be built from, with where it was declared.
#[derive(Clone, Debug, PartialEq)]
pub struct GeometryError {
    /// Where the offending `Shape` or `ObjectInstance` was.
    pub loc: Loc,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for GeometryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)
    }
}

impl std::error::Error for GeometryError {}
