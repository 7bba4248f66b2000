//! pbrt-v3 / pbrt-v4 scene input: tokenizer, parser and the plain-data scene description.
//!
//! ```text
//! Camera "perspective" "float fov" [ 40 ]
//! WorldBegin
//! Material "dielectric" "spectrum eta" "water"
//! Shape "sphere" "float radius" [ 1 ]
//! ```
//! [`parse_file`] and [`parse_str`] read such text into a [`Scene`]: shapes with their transforms and
//! material indices, materials in one vocabulary for both pbrt versions, lights, camera and settings.
//! As in pbrt-v4, malformed input is a [`SceneError`] (`file:line:col: expected ..., found ...`):
//! syntax and structural errors, unknown directives, directives in the wrong block, out-of-range
//! values, sizes beyond [`limits`], and input that is not text. What can be read in a known way with
//! something left out (an unknown parameter, an unsupported shape or material type) is a [`Warning`]
//! in [`Scene::warnings`] saying what is used instead. docs/scene-input.md has the whole list.

#![warn(missing_docs)]

mod args;
mod camera;
pub mod cherenkov_light;
pub mod description;
mod error;
mod lexer;
mod lights;
pub mod limits;
mod materials;
mod obj;
mod params;
mod parser;
mod ply;
mod shapes;
pub mod spectra;
mod state;
mod subdiv;
mod textures;
mod transform;
mod values;

pub use description::*;
pub use error::SceneError;

use std::path::Path;

/// Reads the scene file at `path` (and everything it includes).
pub fn parse_file(path: &Path) -> Result<Scene, SceneError> {
    let name = path.display().to_string();
    let (canon, text) = parser::read_scene_file(path).map_err(|m| {
        SceneError::new(
            Loc {
                file: name.as_str().into(),
                line: 1,
                col: 1,
            },
            m,
        )
    })?;
    let base = path.parent().unwrap_or(Path::new(""));
    let mut p = parser::Parser::new();
    p.run(&text, name.into(), base, Some(canon))?;
    p.finish()
}

/// Reads scene text; `name` is used in locations, `base_dir` resolves relative file names.
pub fn parse_str(text: &str, name: &str, base_dir: &Path) -> Result<Scene, SceneError> {
    let mut p = parser::Parser::new();
    p.run(text.as_bytes(), name.into(), base_dir, None)?;
    p.finish()
}

/// Reads PLY data (ASCII or binary, gzipped or not) into a mesh; `name` is used in error locations.
pub fn parse_ply_bytes(bytes: &[u8], name: &str) -> Result<Mesh, SceneError> {
    ply::parse_bytes(bytes).map_err(|e| e.at(Path::new(name), &Loc::default()))
}

impl Scene {
    /// Total triangle count of the world's meshes (not counting instances).
    pub fn triangle_count(&self) -> usize {
        self.shapes
            .iter()
            .map(|s| match &s.kind {
                ShapeKind::Mesh(m) => m.indices.len() / 3,
                _ => 0,
            })
            .sum()
    }
}
