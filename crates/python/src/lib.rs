//! `cherenkov._cherenkov`, the native part of the `cherenkov` Python module (docs/python.md).
//!
//! The Python package (`python/cherenkov/`) wraps these functions and classes with argument handling
//! (pandas DataFrames, broadcasting, tqdm); everything that renders, reads or checks is here, built
//! from the same crates as the `cherenkov` command, so a render from Python is the command's render:
//!
//! - [`scene`]: `_Scene` (a parsed scene with tracks added), its whole-image and shard renders;
//! - [`run`]: rendering with the GIL released, progress, Ctrl-C, the image as a numpy array;
//! - [`tracks`]: track-file columns from numpy arrays, checked as the file reader checks its rows;
//! - [`partial`]: merging partial files, reading and writing images;
//! - [`physics`]: the physics crate's numbers over numpy arrays.

use pyo3::prelude::*;

pub mod errors;
pub mod partial;
pub mod physics;
pub mod run;
pub mod scene;
pub mod tracks;

/// The module `cherenkov._cherenkov`.
#[pymodule]
fn _cherenkov(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SceneError", py.get_type::<errors::SceneError>())?;
    m.add("TrackError", py.get_type::<errors::TrackError>())?;
    m.add("PartialError", py.get_type::<errors::PartialError>())?;
    m.add(
        "CherenkovWarning",
        py.get_type::<errors::CherenkovWarning>(),
    )?;
    m.add_class::<scene::Scene>()?;
    m.add_function(wrap_pyfunction!(partial::merge, m)?)?;
    m.add_function(wrap_pyfunction!(partial::read_exr, m)?)?;
    m.add_function(wrap_pyfunction!(partial::write_image, m)?)?;
    m.add_function(wrap_pyfunction!(partial::partial_info, m)?)?;
    m.add_function(wrap_pyfunction!(tracks::read_tracks, m)?)?;
    physics::register(m)?;
    Ok(())
}
