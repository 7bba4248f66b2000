//! Running a render from Python: the work on a thread of its own with the GIL released, while the
//! calling thread watches for Ctrl-C (`Python::check_signals`) and reports progress; the image and
//! its metadata as Python objects.
//!
//! A Ctrl-C (or an exception raised by a progress callback) asks the render to stop after the pass or
//! iteration under way, waits for its threads, and then raises: nothing is left running.

use cherenkov_film::Image;
use indicatif::{ProgressBar, ProgressStyle};
use numpy::ndarray::{Array3, Array4};
use numpy::{IntoPyArray, PyArray3, PyArray4};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Duration;

/// How a render shows its progress.
pub enum Progress {
    /// Not at all.
    Off,
    /// The command's progress bar, on standard error.
    Bar,
    /// A Python callable taking (done, total), called on the calling thread with the GIL held.
    Callback(Py<PyAny>),
}

impl Progress {
    /// From the `progress` argument: a callable, or true (the bar) or false (nothing).
    pub fn from_arg(arg: &Bound<'_, PyAny>) -> PyResult<Progress> {
        if arg.is_callable() {
            return Ok(Progress::Callback(arg.clone().unbind()));
        }
        Ok(if arg.is_truthy()? {
            Progress::Bar
        } else {
            Progress::Off
        })
    }
}

/// What the render has done, read by the watching thread.
pub struct Ticker {
    /// Passes or iterations finished.
    pub done: AtomicU64,
    /// Passes or iterations asked for.
    pub total: u64,
    /// The stop request: set on Ctrl-C, read by the render between passes or iterations.
    pub stop: AtomicBool,
    bar: ProgressBar,
}

impl Ticker {
    /// A ticker for `total` steps of `unit` (`spp`, `iterations`), with the bar if `progress` asks.
    pub fn new(progress: &Progress, total: u64, unit: &str) -> Ticker {
        let bar = match progress {
            Progress::Bar => {
                let b = ProgressBar::new(total);
                let template = format!(
                    "{{bar:40}} {{pos}}/{{len}} {unit}  {{msg}}  elapsed {{elapsed}}  eta {{eta}}"
                );
                b.set_style(
                    ProgressStyle::with_template(&template)
                        .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                b
            }
            _ => ProgressBar::hidden(),
        };
        Ticker {
            done: AtomicU64::new(0),
            total,
            stop: AtomicBool::new(false),
            bar,
        }
    }

    /// Records `done` steps, with a message for the bar.
    pub fn tick(&self, done: u64, message: impl FnOnce() -> String) {
        self.done.store(done, Ordering::Relaxed);
        if !self.bar.is_hidden() {
            self.bar.set_position(done);
            self.bar.set_message(message());
        }
    }

    /// Whether a stop was asked for.
    pub fn should_stop(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// Runs `work` on a thread of its own with the GIL released. Meanwhile the calling thread checks for
/// signals (a `KeyboardInterrupt` sets the ticker's stop flag, then is raised once `work` has
/// returned) and calls a progress callback when the count moves.
pub fn run_released<T: Send>(
    py: Python<'_>,
    progress: &Progress,
    ticker: &Ticker,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let callback = match progress {
        Progress::Callback(c) => Some(c),
        _ => None,
    };
    let mut failure: Option<PyErr> = None;
    let mut reported = u64::MAX;
    let joined = py.allow_threads(|| {
        std::thread::scope(|s| {
            let handle = s.spawn(work);
            // Short waits first: a tiny render returns at once.
            let mut wait = Duration::from_micros(200);
            loop {
                let finished = handle.is_finished();
                Python::with_gil(|py| {
                    if failure.is_none() {
                        if let Err(e) = py.check_signals() {
                            ticker.stop.store(true, Ordering::Relaxed);
                            failure = Some(e);
                        }
                    }
                    let done = ticker.done.load(Ordering::Relaxed);
                    if let (Some(cb), None, true) = (callback, &failure, done != reported) {
                        reported = done;
                        if let Err(e) = cb.call1(py, (done, ticker.total)) {
                            ticker.stop.store(true, Ordering::Relaxed);
                            failure = Some(e);
                        }
                    }
                });
                if finished {
                    break;
                }
                std::thread::sleep(wait);
                wait = (wait * 2).min(Duration::from_millis(50));
            }
            handle.join()
        })
    });
    ticker.bar.finish_and_clear();
    let out = joined.map_err(|panic| {
        let what = panic
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| panic.downcast_ref::<&str>().copied())
            .unwrap_or("unknown cause");
        PyRuntimeError::new_err(format!("the render failed inside the renderer: {what}"))
    })?;
    match failure {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

/// `image` as a numpy float32 array of shape (height, width, 3): linear RGB, row 0 at the top, as
/// the EXR holds it.
pub fn image_array<'py>(py: Python<'py>, image: &Image) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let flat: Vec<f32> = image.pixels.iter().flatten().copied().collect();
    let shape = (image.height as usize, image.width as usize, 3);
    let array = Array3::from_shape_vec(shape, flat).map_err(|e| {
        PyRuntimeError::new_err(format!(
            "image of {}x{} with {} pixels: {e}",
            image.width,
            image.height,
            image.pixels.len()
        ))
    })?;
    Ok(array.into_pyarray(py))
}

/// Frames of one size as a numpy float32 array of shape (frames, height, width, 3).
pub fn frames_array<'py>(py: Python<'py>, frames: &[Image]) -> PyResult<Bound<'py, PyArray4<f32>>> {
    let (w, h) = frames
        .first()
        .map_or((0, 0), |f| (f.width as usize, f.height as usize));
    let flat: Vec<f32> = frames
        .iter()
        .flat_map(|f| f.pixels.iter().flatten().copied())
        .collect();
    let array = Array4::from_shape_vec((frames.len(), h, w, 3), flat)
        .map_err(|e| PyRuntimeError::new_err(format!("{} frames of {w}x{h}: {e}", frames.len())))?;
    Ok(array.into_pyarray(py))
}

/// The metadata as a dict of strings (as the EXR's header holds them).
pub fn metadata_dict<'py>(
    py: Python<'py>,
    metadata: &[(&str, String)],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in metadata {
        d.set_item(*k, v)?;
    }
    Ok(d)
}
