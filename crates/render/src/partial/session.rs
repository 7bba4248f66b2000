//! Rendering a set of SPPM iterations with pauses: every few iterations or seconds the caller gets the
//! film and the set of iterations it holds (to write a checkpoint or a running image), and a stop
//! request (Ctrl-C, SIGTERM) ends the session after the current iteration.
//!
//! Each contiguous range is one [`render_sppm`] call that stops when a pause is due, so the film
//! receives the same additions in the same order as one uninterrupted call.

use super::iterations::IterationSet;
use crate::integrator::sppm::{
    render_sppm, render_sppm_transient, SppmProgress, SppmSettings, TransientSetup,
};
use crate::scene::RenderScene;
use cherenkov_film::{Film, TransientFilm};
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
    /// A transient render's per pixel and bin sums, holding the same iterations.
    pub time: Option<&'a TransientFilm>,
}

impl<'a> PauseState<'a> {
    /// The partial file of this state (docs/partial-format.md): what a checkpoint or a shard writes.
    pub fn partial(
        &self,
        identity: &'a super::RenderIdentity,
        settings: &SppmSettings,
    ) -> super::PartialView<'a> {
        super::PartialView {
            identity,
            seed: settings.seed,
            total_iterations: settings.iterations,
            photons_per_iteration: settings.photons_per_iteration.max(1),
            photons: self.photons,
            iterations: self.done,
            rejected: self.film.rejected_samples(),
            render_seconds: self.seconds,
            full: self.film.full_resolution(),
            bounds: self.film.bounds(),
            sums: self.film.sums(),
            time: self.time,
        }
    }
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
    /// A transient render (docs/transient.md): its setup and its per pixel and bin sums, which
    /// receive the same iterations as `film`; `None` for a steady-state render.
    pub time: Option<(TransientSetup, TransientFilm)>,
}

impl SessionState {
    /// The state as a pause sees it.
    pub fn pause_state(&self) -> PauseState<'_> {
        PauseState {
            film: &self.film,
            done: &self.done,
            photons: self.photons,
            seconds: self.seconds,
            time: self.time.as_ref().map(|(_, t)| t),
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
            let out = match &mut state.time {
                None => render_sppm(scene, &s, next..range.end, &mut state.film, &report, &stop),
                Some((setup, tf)) => render_sppm_transient(
                    scene,
                    &s,
                    setup,
                    next..range.end,
                    (&mut state.film, tf),
                    &report,
                    &stop,
                )?,
            };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::sppm::RadiusUpdate;
    use std::sync::atomic::AtomicBool;

    fn scene() -> RenderScene {
        let text = "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 40\n\
                    Film \"rgb\" \"integer xresolution\" 8 \"integer yresolution\" 8\n\
                    WorldBegin\nLightSource \"point\" \"point3 from\" [0 2 3] \"rgb I\" [5 5 5]\n\
                    Material \"diffuse\"\nShape \"sphere\" \"float radius\" 1\n\
                    Shape \"trianglemesh\" \"point3 P\" [-5 -1 -5 5 -1 -5 5 -1 5 -5 -1 5]\n\
                    \"integer indices\" [0 1 2 0 2 3]\n";
        let desc = cherenkov_scene::parse_str(text, "<session test>", std::path::Path::new("."))
            .expect("parses");
        RenderScene::build(&desc).expect("builds")
    }

    fn settings() -> SppmSettings {
        SppmSettings {
            iterations: 7,
            photons_per_iteration: 500,
            radius: Some(0.2),
            alpha: 2.0 / 3.0,
            max_depth: 4,
            seed: 1,
            radius_update: RadiusUpdate::Global,
            time_limit: None,
            cherenkov: Default::default(),
            cherenkov_direct: true,
        }
    }

    fn fresh(scene: &RenderScene) -> SessionState {
        SessionState {
            film: Film::new(&scene.film),
            done: IterationSet::new(),
            photons: 0,
            seconds: 0.0,
            time: None,
        }
    }

    #[test]
    fn pauses_split_the_render_without_changing_it() {
        let scene = scene();
        let s = settings();
        let mut whole = Film::new(&scene.film);
        render_sppm(&scene, &s, 0..7, &mut whole, &|_| {}, &|| false);
        assert!(
            whole.sums().iter().any(|p| p.rgb[0] > 0),
            "the test scene is lit"
        );
        let mut state = fresh(&scene);
        let mut seen = Vec::new();
        let pauses = Pauses {
            every_iterations: Some(3),
            every: None,
        };
        let end = render_session(
            &scene,
            &s,
            &IterationSet::from_ranges([0..2, 3..7]),
            &mut state,
            pauses,
            &|_| {},
            &|| false,
            &mut |st| {
                seen.push(st.done.to_string());
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(seen, ["0..2, 3..4", "0..2, 3..7"]);
        assert_eq!(
            (end.rendered, end.stopped, end.timed_out),
            (6, false, false)
        );
        assert_eq!(state.photons, 6 * 500);
        // Iteration 2 is missing; adding it makes the whole render, bit for bit.
        let mut rest = fresh(&scene);
        let pauses = Pauses::default();
        render_session(
            &scene,
            &s,
            &IterationSet::from_range(0..7),
            &mut rest,
            pauses,
            &|_| {},
            &|| false,
            &mut |_| Ok(()),
        )
        .unwrap();
        assert_eq!(rest.film.sums(), whole.sums());
        let mut two = fresh(&scene);
        two.done = state.done.clone();
        two.film = state.film.clone();
        let end = render_session(
            &scene,
            &s,
            &IterationSet::from_range(0..7),
            &mut two,
            pauses,
            &|_| {},
            &|| false,
            &mut |_| Ok(()),
        )
        .unwrap();
        assert_eq!(end.rendered, 1);
        assert_eq!(two.film.sums(), whole.sums());
    }

    #[test]
    fn a_stop_request_ends_the_session_after_whole_iterations() {
        let scene = scene();
        let stop = AtomicBool::new(false);
        let mut state = fresh(&scene);
        let end = render_session(
            &scene,
            &settings(),
            &IterationSet::from_range(0..7),
            &mut state,
            Pauses {
                every_iterations: Some(2),
                every: None,
            },
            &|_| {},
            &|| stop.load(Ordering::Relaxed),
            &mut |_| {
                stop.store(true, Ordering::Relaxed);
                Ok(())
            },
        )
        .unwrap();
        assert!(end.stopped);
        assert_eq!(state.done, IterationSet::from_range(0..2));
        // An error at a pause ends the session with that error.
        let mut state = fresh(&scene);
        let e = render_session(
            &scene,
            &settings(),
            &IterationSet::from_range(0..7),
            &mut state,
            Pauses {
                every_iterations: Some(1),
                every: None,
            },
            &|_| {},
            &|| false,
            &mut |_| Err("disk full".to_string()),
        )
        .unwrap_err();
        assert_eq!(e, "disk full");
    }
}
