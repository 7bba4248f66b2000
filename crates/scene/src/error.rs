//! The error of a scene that cannot be read: where, what was expected, what was found.

use crate::description::Loc;

/// A fatal problem in a scene file, displayed as `file:line:col: message`.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    /// Where it happened.
    pub loc: Loc,
    /// What was expected and what was found.
    pub message: String,
}

impl SceneError {
    /// An error at `loc`.
    pub fn new(loc: Loc, message: impl Into<String>) -> Self {
        SceneError {
            loc,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.loc, self.message)
    }
}

impl std::error::Error for SceneError {}
