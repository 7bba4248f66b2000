//! Rendering a set of SPPM iterations with pauses: every few iterations or seconds the caller gets the
//! film and the set of iterations it holds (to write a checkpoint or a running image), and a stop
//! request (Ctrl-C, SIGTERM) ends the session after the current iteration.
//!
//! Each contiguous range is one [`render_sppm`] call that stops when a pause is due, so the film
//! receives the same additions in the same order as one uninterrupted call.

use super::iterations::IterationSet;
use crate::integrator::sppm::{render_sppm, SppmProgress, SppmSettings};
use crate::scene::RenderScene;
use cherenkov_film::Film;
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

/// When a session pauses to hand its state to the caller.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Pauses {
    /// After this many iterations since the last pause.
    pub every_iterations: Option<u32>,
    /// After this much time since the last pause.
    pub every: Option<Duration>,
}

/// What the caller sees at a pause.
#[derive(Debug)]
pub struct PauseState<'a> {
    /// The film, holding the sums of `done`.
    pub film: &'a Film,
    /// Every iteration the film holds (earlier runs included).
    pub done: &'a IterationSet,
    /// Photons traced for the film (earlier runs included).
    pub photons: u64,
    /// Render time for the film (earlier runs included).
    pub seconds: f64,
}

/// How a session ended.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionEnd {
    /// Iterations rendered in this session.
    pub rendered: u64,
    /// A stop was requested before all iterations were rendered.
    pub stopped: bool,
    /// The settings' time limit ended the session early.
    pub timed_out: bool,
    /// The initial radius used (`None` if nothing was rendered).
    pub initial_radius: Option<f32>,
}

/// Where a session starts: the film and what it already holds.
#[derive(Debug)]
pub struct SessionState {
    /// The film (the sums of `done`).
    pub film: Film,
    /// Iterations the film holds.
    pub done: IterationSet,
    /// Photons traced for the film.
    pub photons: u64,
    /// Render time for the film.
    pub seconds: f64,
}

impl SessionState {
    /// The state as a pause sees it.
    pub fn pause_state(&self) -> PauseState<'_> {
        PauseState {
            film: &self.film,
            done: &self.done,
            photons: self.photons,
            seconds: self.seconds,
        }
    }
}

/// Renders the iterations of `todo` not yet in `state.done`, in increasing order, into `state`.
/// `progress` hears the iterations and photons of this session so far, over all its calls.
/// `on_pause` runs at every pause and once at the end (unless nothing was rendered); its error ends
/// the session. `settings.time_limit` counts from the start of the session.
#[allow(clippy::too_many_arguments)]
pub fn render_session(
    scene: &RenderScene,
    settings: &SppmSettings,
    todo: &IterationSet,
    state: &mut SessionState,
    pauses: Pauses,
    progress: &(dyn Fn(SppmProgress) + Sync),
    should_stop: &(dyn Fn() -> bool + Sync),
    on_pause: &mut dyn FnMut(&PauseState) -> Result<(), String>,
) -> Result<SessionEnd, String> {
    let start = Instant::now();
    let remaining = todo.difference(&state.done);
    let total = remaining.len() as u32;
    let photons_at_start = state.photons;
    let mut end = SessionEnd {
        rendered: 0,
        stopped: false,
        timed_out: false,
        initial_radius: None,
    };
    let mut last_pause = Instant::now();
    let mut since_pause = 0u32;
    let mut pending = false;
    'ranges: for range in remaining.ranges() {
        let mut next = range.start;
        while next < range.end {
            if should_stop() {
                end.stopped = true;
                break 'ranges;
            }
            let mut s = settings.clone();
            if let Some(limit) = settings.time_limit {
                let left = limit.saturating_sub(start.elapsed());
                if left.is_zero() {
                    end.timed_out = true;
                    break 'ranges;
                }
                s.time_limit = Some(left);
            }
            // Iterations done in this call, for deciding when the next pause is due.
            let in_call = AtomicU32::new(0);
            let budget = pauses
                .every_iterations
                .map(|k| k.max(1).saturating_sub(since_pause).max(1));
            let pause_at = pauses.every.map(|d| last_pause + d);
            let (rendered_before, photons_before) =
                (end.rendered as u32, state.photons - photons_at_start);
            let report = |p: SppmProgress| {
                in_call.store(p.iterations_done, Ordering::Relaxed);
                progress(SppmProgress {
                    iterations_done: rendered_before + p.iterations_done,
                    iterations_total: total,
                    photons: photons_before + p.photons,
                    elapsed: start.elapsed(),
                });
            };
            let stop = || {
                should_stop()
                    || budget.is_some_and(|b| in_call.load(Ordering::Relaxed) >= b)
                    || pause_at.is_some_and(|t| Instant::now() >= t)
            };
            let call_start = Instant::now();
            let out = render_sppm(scene, &s, next..range.end, &mut state.film, &report, &stop);
            let n = out.iterations.end - out.iterations.start;
            state.done.insert(out.iterations.clone());
            state.photons += out.photons;
            state.seconds += call_start.elapsed().as_secs_f64();
            end.rendered += u64::from(n);
            end.initial_radius = Some(out.initial_radius);
            since_pause += n;
            pending |= n > 0;
            let due = pauses
                .every_iterations
                .is_some_and(|k| since_pause >= k.max(1))
                || pause_at.is_some_and(|t| Instant::now() >= t);
            if due {
                if pending {
                    on_pause(&state.pause_state())?;
                }
                pending = false;
                since_pause = 0;
                last_pause = Instant::now();
            }
            next = out.iterations.end;
            if next < range.end && !due {
                // Ended early, and not for a pause: a stop request or the time limit.
                if should_stop() {
                    end.stopped = true;
                } else {
                    end.timed_out = true;
                }
                break 'ranges;
            }
        }
    }
    if pending {
        on_pause(&state.pause_state())?;
    }
    Ok(end)
}
