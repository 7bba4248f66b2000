//! Partial files and images from Python: `merge` adds partials with the render crate's `Merger`
//! (crates/render/src/partial/merge.rs, the exact merge of `cherenkov merge`), `read_exr` and
//! `write_image` are the film crate's EXR reader and EXR/PNG writers.

use crate::errors::{partial_error, warn_all};
use crate::run::{image_array, metadata_dict};
use crate::scene::is_partial_path;
use cherenkov_film::Image;
use cherenkov_render::partial::{missing_iterations, Merger, Partial, PartialView};
use numpy::{PyArray3, PyReadonlyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// Adds the partial files `parts` (shards, checkpoints) into one image, as `cherenkov merge` does,
/// and writes it to each of `outputs` (.exr, .png or .partial). Parts of another scene or other
/// settings, overlapping parts and damaged files are refused before anything is written. Iterations
/// no part holds are a warning, or an error with `complete`.
#[pyfunction]
#[pyo3(signature = (parts, outputs = Vec::new(), complete = false, exposure = 0.0))]
pub fn merge<'py>(
    py: Python<'py>,
    parts: Vec<PathBuf>,
    outputs: Vec<PathBuf>,
    complete: bool,
    exposure: f32,
) -> PyResult<(Bound<'py, PyArray3<f32>>, Bound<'py, PyDict>)> {
    for o in &outputs {
        let ext = o
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        if !matches!(ext.as_deref(), Some("exr" | "png" | "partial")) {
            return Err(PyValueError::new_err(format!(
                "{}: output must end in .exr, .png or .partial",
                o.display()
            )));
        }
        if parts.iter().any(|p| p == o) {
            return Err(PyValueError::new_err(format!(
                "{}: is both an input and an output",
                o.display()
            )));
        }
    }
    let merged = py.allow_threads(|| {
        let mut merger = Merger::new();
        for path in &parts {
            merger.add(&path.display().to_string(), Partial::read(path)?)?;
        }
        let count = merger.parts();
        merger.finish().map(|(m, film)| (m, film, count))
    });
    let (merged, film, count) = merged.map_err(partial_error)?;
    let missing = missing_iterations(&merged);
    if !missing.is_empty() {
        let msg = format!(
            "iterations {missing} of 0..{} are in no partial ({} of {} missing)",
            merged.total_iterations,
            missing.len(),
            merged.total_iterations
        );
        if complete {
            return Err(partial_error(msg));
        }
        warn_all(
            py,
            &[format!(
                "{msg}; the image has the other {}",
                merged.iterations.len()
            )],
        )?;
    }
    let image = film.image(0.0);
    let metadata = vec![
        ("iterations", merged.iterations.len().to_string()),
        ("iterationSet", merged.iterations.to_string()),
        ("photons", merged.photons.to_string()),
        ("seed", merged.seed.to_string()),
        ("partials", count.to_string()),
        (
            "renderer",
            format!("cherenkov {}", env!("CARGO_PKG_VERSION")),
        ),
    ];
    for o in &outputs {
        if is_partial_path(o) {
            PartialView {
                sums: film.sums(),
                ..merged.view()
            }
            .write(o)
            .map_err(partial_error)?;
        } else {
            cherenkov_film::write_image(o, &image, exposure, &metadata).map_err(partial_error)?;
        }
    }
    if film.rejected_samples() > 0 {
        warn_all(
            py,
            &[format!(
                "{} non-finite samples were discarded",
                film.rejected_samples()
            )],
        )?;
    }
    Ok((image_array(py, &image)?, metadata_dict(py, &metadata)?))
}

/// What a partial file holds: its iterations, photons, seed, size and render time.
#[pyfunction]
pub fn partial_info<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let p = Partial::read(&path).map_err(partial_error)?;
    let d = PyDict::new(py);
    d.set_item("iterations", p.iterations.to_string())?;
    d.set_item("iterations_done", p.iterations.len())?;
    d.set_item("total_iterations", p.total_iterations)?;
    d.set_item("photons", p.photons)?;
    d.set_item("photons_per_iteration", p.photons_per_iteration)?;
    d.set_item("seed", p.seed)?;
    d.set_item("resolution", p.full)?;
    d.set_item("render_seconds", p.render_seconds)?;
    d.set_item("summary", p.summary())?;
    Ok(d)
}

/// Reads an RGB EXR (half or float samples) with the film crate's reader: the data window's pixels
/// as an HxWx3 float32 array.
#[pyfunction]
pub fn read_exr<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let image = cherenkov_film::output::exr_file::read_exr(&path).map_err(PyValueError::new_err)?;
    image_array(py, &image)
}

/// Writes an HxWx3 float32 linear-RGB image as `cherenkov render` writes its outputs: `.exr` (32-bit
/// float, `metadata` as string attributes) or `.png` (8-bit sRGB after `exposure` stops), atomically.
#[pyfunction]
#[pyo3(signature = (path, image, metadata = None, exposure = 0.0))]
pub fn write_image(
    path: PathBuf,
    image: PyReadonlyArray3<'_, f32>,
    metadata: Option<Vec<(String, String)>>,
    exposure: f32,
) -> PyResult<()> {
    let a = image.as_array();
    let (h, w, c) = a.dim();
    if c != 3 || h == 0 || w == 0 {
        return Err(PyValueError::new_err(format!(
            "image: expected shape (height, width, 3) with height, width > 0, found ({h}, {w}, {c})"
        )));
    }
    let (width, height) = match (u32::try_from(w), u32::try_from(h)) {
        (Ok(w), Ok(h)) => (w, h),
        _ => return Err(PyValueError::new_err("image: too large")),
    };
    let mut img = Image::new(width, height);
    for ((y, x, k), v) in a.indexed_iter() {
        img.pixels[y * w + x][k] = *v;
    }
    let meta = metadata.unwrap_or_default();
    let meta: Vec<(&str, String)> = meta.iter().map(|(k, v)| (k.as_str(), v.clone())).collect();
    cherenkov_film::write_image(&path, &img, exposure, &meta).map_err(PyValueError::new_err)
}
