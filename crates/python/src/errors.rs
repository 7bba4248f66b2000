//! The module's exceptions and its warning category.

use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use std::ffi::CString;

pyo3::create_exception!(
    cherenkov,
    SceneError,
    PyValueError,
    "A scene that cannot be read, built or rendered; the message starts with file:line:column."
);
pyo3::create_exception!(
    cherenkov,
    TrackError,
    PyValueError,
    "Bad track rows: the message names the row (0-based, attribute `row`) or file:line."
);
pyo3::create_exception!(
    cherenkov,
    PartialError,
    PyValueError,
    "A partial file that cannot be read, merged or written; the message names the file."
);
pyo3::create_exception!(
    cherenkov,
    CherenkovWarning,
    PyUserWarning,
    "A warning of the scene file or of the render setup (the command prints them as `warning: ...`)."
);

/// A [`SceneError`] with `message`.
pub fn scene_error(message: impl Into<String>) -> PyErr {
    SceneError::new_err(message.into())
}

/// A [`PartialError`] with `message`.
pub fn partial_error(message: impl Into<String>) -> PyErr {
    PartialError::new_err(message.into())
}

/// Issues each of `warnings` as a [`CherenkovWarning`].
pub fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    let category = py.get_type::<CherenkovWarning>();
    for w in warnings {
        // A NUL inside a message would end the C string: drop them.
        let text = CString::new(w.replace('\0', "")).unwrap_or_default();
        PyErr::warn(py, &category, &text, 3)?;
    }
    Ok(())
}
