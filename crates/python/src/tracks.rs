//! Track rows from numpy columns, checked by the track-file reader's own row check
//! (`track_file::checked_step`, crates/render/src/cherenkov/track_file.rs), and track files read into
//! columns.
//!
//! An error names the row, 0-based as numpy and pandas count them (the exception's `row` attribute);
//! the message is the file reader's.

use crate::errors::TrackError;
use cherenkov_render::cherenkov::track_file::{self, TrackStep};
use numpy::ndarray::ArrayView1;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The columns of a track table (docs/track-files.md): one value per row, or for `particle` one
/// name for every row.
pub struct Columns<'a> {
    /// Event ids (all 0 when absent: one event).
    pub event: Option<ArrayView1<'a, i64>>,
    /// Track ids.
    pub track: ArrayView1<'a, i64>,
    /// Particle names: one per row, or one for all rows.
    pub particle: &'a [String],
    /// Positions, scene units.
    pub x: ArrayView1<'a, f64>,
    /// Positions, scene units.
    pub y: ArrayView1<'a, f64>,
    /// Positions, scene units.
    pub z: ArrayView1<'a, f64>,
    /// Kinetic energies, MeV.
    pub energy: ArrayView1<'a, f64>,
    /// Times, ns.
    pub time: ArrayView1<'a, f64>,
}

/// A [`TrackError`] about row `row` (0-based).
fn row_error(py: Python<'_>, row: usize, message: &str) -> PyErr {
    let e = TrackError::new_err(format!("row {row}: {message}"));
    // Setting an attribute on a fresh exception object does not fail.
    let _ = e.value(py).setattr("row", row);
    e
}

/// The rows of `c`, and the number of tracks they make (a change of event or track id starts one).
pub fn steps_from_columns(c: &Columns<'_>) -> PyResult<(Vec<TrackStep>, usize)> {
    let n = c.track.len();
    let lengths = [
        ("event", c.event.as_ref().map_or(n, |e| e.len())),
        ("x", c.x.len()),
        ("y", c.y.len()),
        ("z", c.z.len()),
        ("energy", c.energy.len()),
        ("time", c.time.len()),
        (
            "particle",
            if c.particle.len() == 1 {
                n
            } else {
                c.particle.len()
            },
        ),
    ];
    for (name, len) in lengths {
        if len != n {
            return Err(TrackError::new_err(format!(
                "column '{name}' has {len} rows but 'track' has {n}: every column needs one value per row"
            )));
        }
    }
    if n == 0 {
        return Err(TrackError::new_err("no rows: there are no tracks to add"));
    }
    Python::with_gil(|py| {
        let mut steps = Vec::with_capacity(n);
        for i in 0..n {
            let particle = &c.particle[if c.particle.len() == 1 { 0 } else { i }];
            let values = [c.x[i], c.y[i], c.z[i], c.energy[i], c.time[i]];
            let event = c.event.as_ref().map_or(0, |e| e[i]);
            let step = track_file::checked_step(event, c.track[i], particle, values, i + 1)
                .map_err(|e| row_error(py, i, &e.message))?;
            steps.push(step);
        }
        // The reader's rule for tracks (track_file::tracks_from_steps): a run of rows with the same
        // event and track ids is one track, and keeps its particle.
        let mut tracks = 0;
        for i in 0..n {
            let new_track = i == 0
                || steps[i].track != steps[i - 1].track
                || steps[i].event != steps[i - 1].event;
            if new_track {
                tracks += 1;
            } else if steps[i].particle != steps[i - 1].particle {
                return Err(row_error(
                    py,
                    i,
                    &format!("track {} changes particle", steps[i].track),
                ));
            }
        }
        Ok((steps, tracks))
    })
}

/// Reads a track file (CSV or JSON Lines, by its extension) into columns: a dict of numpy arrays
/// `event`, `track` (int64), `x`, `y`, `z`, `energy`, `time` (float64), a list `particle` (canonical
/// names) and `line` (the file's 1-based lines).
#[pyfunction]
pub fn read_tracks<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let steps = track_file::read(&path).map_err(TrackError::new_err)?;
    let d = PyDict::new(py);
    let ints = |f: fn(&TrackStep) -> i64| steps.iter().map(f).collect::<Vec<i64>>();
    let floats = |f: fn(&TrackStep) -> f64| steps.iter().map(f).collect::<Vec<f64>>();
    d.set_item("event", ints(|s| s.event).into_pyarray(py))?;
    d.set_item("track", ints(|s| s.track).into_pyarray(py))?;
    d.set_item(
        "particle",
        steps.iter().map(|s| s.particle.name()).collect::<Vec<_>>(),
    )?;
    d.set_item("x", floats(|s| s.position[0]).into_pyarray(py))?;
    d.set_item("y", floats(|s| s.position[1]).into_pyarray(py))?;
    d.set_item("z", floats(|s| s.position[2]).into_pyarray(py))?;
    d.set_item("energy", floats(|s| s.kinetic_energy_mev).into_pyarray(py))?;
    d.set_item("time", floats(|s| s.time_ns).into_pyarray(py))?;
    d.set_item("line", ints(|s| s.line as i64).into_pyarray(py))?;
    Ok(d)
}
