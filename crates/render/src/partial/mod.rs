//! Renders that survive interruption and spread over many machines.
//!
//! SPPM iteration i is a pure function of (scene, settings, seed, i) and the film's sums are exact
//! integers, so a render is the sum of its iterations in any grouping. A [`format::Partial`] holds the
//! sums of a set of iterations with the scene hash and the settings that identify the render
//! ([`identity`]); `cherenkov render --shard K/N` writes one, `--checkpoint` rewrites one as it goes
//! ([`session`]), and `cherenkov merge` adds them ([`merge`]) into the same bits as one uninterrupted
//! render. The file layout is in `docs/partial-format.md`.

pub mod format;
pub mod identity;
pub mod iterations;
pub mod merge;
pub mod session;

pub use format::{Partial, PartialView, FORMAT_VERSION, MAGIC};
pub use identity::{scene_hash, sppm_settings_text, RenderIdentity};
pub use iterations::{IterationSet, Shard, ShardMode};
pub use merge::{merge_partials, missing_iterations, Merger};
pub use session::{render_session, PauseState, Pauses, SessionEnd, SessionState};
