//! Particle tracks from a file: the steps another simulator took (a Geant4 stepping action, say), read
//! from CSV or JSON Lines and turned into the physics crate's [`TrackSegment`]s, the type the scene's own
//! tracker produces (docs/track-files.md).
//!
//! ```text
//! # event,track,particle,x,y,z,energy,time
//! 0,1,e-,0,0,0,2.0,0
//! 0,1,e-,0,0,0.25,1.55,0.0087
//! 0,1,e-,0.01,0,0.48,1.07,0.0166
//! ```
//! One row per step point: the event id (an optional first column), the track id, the particle, the
//! position in scene units, the kinetic energy there in MeV and the time in ns. Consecutive rows with
//! the same event and track ids are one track; a track of N rows is N - 1 straight steps, the energy
//! falling from one row's value to the next. A change of either id starts a new track (track ids may
//! repeat later, as Geant4's do from one event to the next). The JSON Lines form has one object per line
//! with the keys `event` (optional), `track`, `particle`, `x`, `y`, `z`, `energy`, `time`, read by
//! serde_json into a derived row type whose values stay JSON text until they are read like CSV fields.
//!
//! The light's `rate` is events per second: the file's light is divided by its number of distinct event
//! ids, and a file without the event column is one event (docs/track-files.md says why).
//!
//! Steps are cut where they cross a boundary between the scene's media, exactly as the tracker cuts its
//! own, with energy and time interpolated linearly along the step; a step that reaches an opaque
//! surface or leaves the scene ends its track there.

use super::slowing::{scene_segment, SlowingTracks};
use super::substances::{SceneSubstances, Tracker};
use super::tracks::TrackSet;
use cherenkov_geometry::Geometry;
use cherenkov_physics::constants::SPEED_OF_LIGHT_CM_PER_NS;
use cherenkov_physics::vector::{add_scaled, length, normalize, scale, Vec3};
use cherenkov_physics::{Particle, SubstanceLookup, TrackSegment};
use std::fmt::Write as _;

/// The column names of a track file, in CSV order.
pub const COLUMNS: [&str; 7] = ["track", "particle", "x", "y", "z", "energy", "time"];

/// The optional event column, first in CSV order when present.
pub const EVENT_COLUMN: &str = "event";

/// The columns of a file with events: [`EVENT_COLUMN`], then [`COLUMNS`].
pub const COLUMNS_WITH_EVENT: [&str; 8] = [
    EVENT_COLUMN,
    "track",
    "particle",
    "x",
    "y",
    "z",
    "energy",
    "time",
];

/// One row of a track file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackStep {
    /// The event id the row belongs to (0 in a file without the event column: one event).
    pub event: i64,
    /// The track id the row belongs to.
    pub track: i64,
    /// The particle.
    pub particle: Particle,
    /// Position, scene units.
    pub position: Vec3,
    /// Kinetic energy at this point, MeV.
    pub kinetic_energy_mev: f64,
    /// Time, ns.
    pub time_ns: f64,
    /// The 1-based line of the file the row came from.
    pub line: usize,
}

/// A bad track file: the line and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TrackFileError {
    /// 1-based line number (0 for the file as a whole).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for TrackFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

impl std::error::Error for TrackFileError {}

/// One track read from a file, cut into segments in the lookup's media (lengths in cm).
#[derive(Clone, Debug, PartialEq)]
pub struct FileTrack {
    /// The event it belongs to.
    pub event: i64,
    /// The id the file gave it.
    pub id: i64,
    /// Its particle.
    pub particle: Particle,
    /// Its segments.
    pub segments: Vec<TrackSegment>,
}

/// The file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrackFormat {
    /// Comma-separated values, an optional header row, `#` comments.
    Csv,
    /// One JSON object per line.
    JsonLines,
}

impl TrackFormat {
    /// The format a file name implies: `.jsonl`, `.ndjson` and `.json` are JSON Lines, anything else CSV.
    pub fn of_path(path: &std::path::Path) -> TrackFormat {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if ["jsonl", "ndjson", "json"].contains(&e.to_ascii_lowercase().as_str()) => {
                TrackFormat::JsonLines
            }
            _ => TrackFormat::Csv,
        }
    }
}

fn err(line: usize, message: impl Into<String>) -> TrackFileError {
    TrackFileError {
        line,
        message: message.into(),
    }
}

/// Parses the text of a track file. Whether it has the event column is fixed by its header or, without
/// one, by its first row; every row must then have it or none may.
pub fn parse(text: &str, format: TrackFormat) -> Result<Vec<TrackStep>, TrackFileError> {
    let mut steps = Vec::new();
    // Whether the file has the event column, once known.
    let mut with_event: Option<bool> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let row = raw.trim();
        if row.is_empty() || row.starts_with('#') {
            continue;
        }
        let (fields, event) = match format {
            TrackFormat::Csv => {
                let mut f: Vec<&str> = row.split(',').map(str::trim).collect();
                let first = f.first().copied();
                if with_event.is_none() && (first == Some("track") || first == Some(EVENT_COLUMN)) {
                    with_event = Some(if f == COLUMNS {
                        false
                    } else if f == COLUMNS_WITH_EVENT {
                        true
                    } else {
                        return Err(err(
                            line,
                            format!(
                                "the header must be {} or {}",
                                COLUMNS.join(","),
                                COLUMNS_WITH_EVENT.join(",")
                            ),
                        ));
                    });
                    continue;
                }
                let has = *with_event.get_or_insert(f.len() == COLUMNS_WITH_EVENT.len());
                let want = if has {
                    COLUMNS_WITH_EVENT.len()
                } else {
                    COLUMNS.len()
                };
                if f.len() != want {
                    let what = if steps.is_empty() {
                        format!(
                            "expected {} fields ({} with the event column first)",
                            COLUMNS.len(),
                            COLUMNS_WITH_EVENT.len()
                        )
                    } else {
                        format!("expected {want} fields as in the rows before")
                    };
                    return Err(err(line, format!("{what}, found {}", f.len())));
                }
                let event = has.then(|| f.remove(0).to_string());
                (f.iter().map(|s| s.to_string()).collect::<Vec<_>>(), event)
            }
            TrackFormat::JsonLines => {
                let (fields, event) = json_fields(raw).map_err(|m| err(line, m))?;
                let has = *with_event.get_or_insert(event.is_some());
                if has != event.is_some() {
                    let m = if has {
                        "missing key \"event\" (the first row has one)"
                    } else {
                        "key \"event\" given, but the first row has none"
                    };
                    return Err(err(line, m));
                }
                (fields, event)
            }
        };
        steps.push(step(&fields, event.as_deref(), line)?);
    }
    Ok(steps)
}

/// The number of distinct event ids of `steps`: the events a file holds (1 for a file without the
/// event column, 0 for one without rows).
pub fn event_count(steps: &[TrackStep]) -> usize {
    let mut ids: Vec<i64> = steps.iter().map(|s| s.event).collect();
    ids.sort_unstable();
    ids.dedup();
    ids.len()
}

/// Reads a track file, its format from its name.
pub fn read(path: &std::path::Path) -> Result<Vec<TrackStep>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse(&text, TrackFormat::of_path(path)).map_err(|e| format!("{}: {e}", path.display()))
}

/// What a track file holds, for the light's rate (events per second) and for `cherenkov info`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackFileContents {
    /// Distinct event ids in the file (1 without the event column): the light's `rate` is events per
    /// second, so each event's light is rate / events.
    pub events: usize,
    /// Tracks per particle name, in the order the particles first appear.
    pub particles: Vec<(&'static str, usize)>,
    /// The lowest and highest kinetic energy along the steps inside the scene, MeV; `None` if no step is.
    pub energy_range_mev: Option<(f64, f64)>,
}

impl TrackFileContents {
    /// The contents of `tracks` (cut into the scene) read from rows holding `events` events.
    pub fn of(tracks: &[FileTrack], events: usize) -> TrackFileContents {
        let mut particles: Vec<(&'static str, usize)> = Vec::new();
        let mut range: Option<(f64, f64)> = None;
        for t in tracks {
            match particles.iter_mut().find(|p| p.0 == t.particle.name()) {
                Some(p) => p.1 += 1,
                None => particles.push((t.particle.name(), 1)),
            }
            for s in &t.segments {
                for e in [s.kinetic_energy_start_mev, s.kinetic_energy_end_mev] {
                    range = Some(range.map_or((e, e), |(lo, hi)| (lo.min(e), hi.max(e))));
                }
            }
        }
        TrackFileContents {
            events,
            particles,
            energy_range_mev: range,
        }
    }
}

/// The tracks of the file at `path`, its positions mapped to the world by `transform`, cut into the
/// scene's media (lengths of `cm_per_unit` cm per scene unit): as scene segments, as emitting slowing
/// tracks (one per track of the file), and what the file holds.
pub fn load(
    path: &std::path::Path,
    transform: &cherenkov_scene::Transform,
    media: &SceneSubstances,
    geometry: &Geometry,
    cm_per_unit: f64,
) -> Result<(TrackSet, SlowingTracks, TrackFileContents), String> {
    let mut steps = read(path)?;
    let events = event_count(&steps);
    for s in &mut steps {
        s.position = transform.point(s.position);
    }
    let tracker = Tracker::new(media, geometry, cm_per_unit);
    let nudge_cm = media.nudge as f64 * cm_per_unit;
    let tracks = tracks_from_steps(&steps, &tracker, Tracker::reset, cm_per_unit, nudge_cm)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut slowing = SlowingTracks::for_substances(media, cm_per_unit);
    let mut segments = Vec::new();
    for t in &tracks {
        slowing.push_track(&t.segments, t.particle.charge_e);
        segments.extend(t.segments.iter().map(|s| scene_segment(s, cm_per_unit)));
    }
    Ok((
        TrackSet::from_segments(segments, tracks.len() as u32),
        slowing,
        TrackFileContents::of(&tracks, events),
    ))
}

/// A row from its seven fields in [`COLUMNS`] order and its event id, if the file has them.
fn step(f: &[String], event: Option<&str>, line: usize) -> Result<TrackStep, TrackFileError> {
    let event: i64 = match event {
        None => 0,
        Some(e) => e
            .parse()
            .map_err(|_| err(line, format!("event id '{e}' is not an integer")))?,
    };
    let track: i64 = f[0]
        .parse()
        .map_err(|_| err(line, format!("track id '{}' is not an integer", f[0])))?;
    if Particle::named(&f[1]).is_none() {
        return Err(err(line, format!("unknown particle '{}'", f[1])));
    }
    let num = |k: usize| -> Result<f64, TrackFileError> {
        f[k].parse::<f64>().map_err(|_| {
            err(
                line,
                format!("{} '{}' is not a finite number", COLUMNS[k], f[k]),
            )
        })
    };
    let values = [num(2)?, num(3)?, num(4)?, num(5)?, num(6)?];
    checked_step(event, track, &f[1], values, line)
}

/// A row from values already read, checked as every row of a track file is (a known particle name,
/// finite numbers, a kinetic energy >= 0): the entry point for tracks held in memory (the Python
/// module's arrays). `values` are x, y, z (scene units), the kinetic energy (MeV) and the time (ns);
/// `line` is where the row came from, 1-based: a file's line or a table's row.
pub fn checked_step(
    event: i64,
    track: i64,
    particle: &str,
    values: [f64; 5],
    line: usize,
) -> Result<TrackStep, TrackFileError> {
    let particle = Particle::named(particle)
        .ok_or_else(|| err(line, format!("unknown particle '{particle}'")))?;
    for (k, v) in values.iter().enumerate() {
        if !v.is_finite() {
            return Err(err(
                line,
                format!("{} '{v}' is not a finite number", COLUMNS[k + 2]),
            ));
        }
    }
    let [x, y, z, kinetic_energy_mev, time_ns] = values;
    if kinetic_energy_mev < 0.0 {
        return Err(err(
            line,
            format!("energy {kinetic_energy_mev} MeV is negative"),
        ));
    }
    Ok(TrackStep {
        event,
        track,
        particle,
        position: [x, y, z],
        kinetic_energy_mev,
        time_ns,
        line,
    })
}

/// One line of a JSON Lines track file as serde reads it: every key optional here (a missing one is
/// reported by [`json_fields`], naming the first in [`COLUMNS`] order), unknown and repeated keys
/// refused by serde. Values are kept as their JSON text and read like CSV fields, so a number means
/// the same in both formats, to the bit.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonRow<'a> {
    #[serde(default, borrow)]
    event: JsonValue<'a>,
    #[serde(default, borrow)]
    track: JsonValue<'a>,
    #[serde(default, borrow)]
    particle: JsonValue<'a>,
    #[serde(default, borrow)]
    x: JsonValue<'a>,
    #[serde(default, borrow)]
    y: JsonValue<'a>,
    #[serde(default, borrow)]
    z: JsonValue<'a>,
    #[serde(default, borrow)]
    energy: JsonValue<'a>,
    #[serde(default, borrow)]
    time: JsonValue<'a>,
}

/// The JSON text of one value of a [`JsonRow`] (`null` included), `None` when its key is absent.
#[derive(Clone, Copy, Default)]
struct JsonValue<'a>(Option<&'a serde_json::value::RawValue>);

impl<'de: 'a, 'a> serde::Deserialize<'de> for JsonValue<'a> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        <&'a serde_json::value::RawValue>::deserialize(d).map(|v| JsonValue(Some(v)))
    }
}

impl JsonValue<'_> {
    /// The value as field text: a string's contents, any other value's JSON text.
    fn text(self) -> Option<Result<String, String>> {
        let raw = self.0?.get();
        Some(if raw.starts_with('"') {
            serde_json::from_str::<String>(raw).map_err(|e| e.to_string())
        } else {
            Ok(raw.to_string())
        })
    }
}

/// The values of the seven keys of the JSON object on `row`, as text in [`COLUMNS`] order, and that
/// of the optional `event` key.
fn json_fields(row: &str) -> Result<(Vec<String>, Option<String>), String> {
    if !row.trim_start().starts_with('{') {
        // serde would also read a struct from an array of its values: refused here.
        return Err("expected one JSON object {...}".into());
    }
    let r: JsonRow = serde_json::from_str(row).map_err(|e| json_error(&e, row))?;
    let values = [r.track, r.particle, r.x, r.y, r.z, r.energy, r.time];
    let mut fields = Vec::with_capacity(COLUMNS.len());
    for (v, c) in values.into_iter().zip(COLUMNS) {
        fields.push(v.text().ok_or_else(|| format!("missing key \"{c}\""))??);
    }
    Ok((fields, r.event.text().transpose()?))
}

/// What a serde_json error on the line `row` says, in the words of the CSV errors, with the column
/// (in characters) where serde stopped.
fn json_error(e: &serde_json::Error, row: &str) -> String {
    let full = e.to_string();
    let at = format!(" at line {} column {}", e.line(), e.column());
    let what = full.strip_suffix(&at).unwrap_or(&full);
    let key = |prefix: &str| {
        what.strip_prefix(prefix)
            .and_then(|r| r.split('`').next())
            .map(str::to_string)
    };
    let what = if let Some(k) = key("duplicate field `") {
        format!("key \"{k}\" given twice")
    } else if let Some(k) = key("unknown field `") {
        format!(
            "unknown key \"{k}\" (the keys are {})",
            COLUMNS_WITH_EVENT.join(", ")
        )
    } else if e.classify() == serde_json::error::Category::Eof {
        format!("unterminated JSON ({what})")
    } else {
        what.to_string()
    };
    // serde counts columns in bytes.
    let byte = e.column().saturating_sub(1).min(row.len());
    match row.get(..byte) {
        Some(before) if e.column() > 0 => {
            format!("{what} at column {}", before.chars().count() + 1)
        }
        _ => what,
    }
}

/// Turns rows into tracks through the media of `lookup` (whose lengths are cm; rows are in scene units
/// of `cm_per_unit` cm), cutting steps at boundaries `nudge_cm` beyond which the next medium is looked
/// up. `reset` is called before each track (a stateful lookup forgets the previous one). A track is a
/// run of rows with the same event and track ids; one whose particle changes between rows is an error
/// naming the row.
pub fn tracks_from_steps<L: SubstanceLookup>(
    steps: &[TrackStep],
    lookup: &L,
    mut reset: impl FnMut(&L),
    cm_per_unit: f64,
    nudge_cm: f64,
) -> Result<Vec<FileTrack>, TrackFileError> {
    let mut tracks = Vec::new();
    let mut i = 0;
    while i < steps.len() {
        let first = &steps[i];
        let mut j = i + 1;
        while j < steps.len() && steps[j].track == first.track && steps[j].event == first.event {
            if steps[j].particle != first.particle {
                return Err(err(
                    steps[j].line,
                    format!("track {} changes particle", first.track),
                ));
            }
            j += 1;
        }
        reset(lookup);
        let mut segments = Vec::new();
        for w in steps[i..j].windows(2) {
            if !cut_step(&w[0], &w[1], lookup, cm_per_unit, nudge_cm, &mut segments) {
                break;
            }
        }
        tracks.push(FileTrack {
            event: first.event,
            id: first.track,
            particle: first.particle,
            segments,
        });
        i = j;
    }
    Ok(tracks)
}

/// Cuts the step from row `a` to row `b` at the boundaries of `lookup`, appending segments; false when
/// the track ends inside it.
fn cut_step(
    a: &TrackStep,
    b: &TrackStep,
    lookup: &impl SubstanceLookup,
    cm_per_unit: f64,
    nudge_cm: f64,
    out: &mut Vec<TrackSegment>,
) -> bool {
    let start = scale(a.position, cm_per_unit);
    let delta = [0, 1, 2].map(|k| (b.position[k] - a.position[k]) * cm_per_unit);
    let total = length(delta);
    let Some(dir) = normalize(delta) else {
        return true;
    };
    if !(total > 0.0 && total.is_finite()) {
        return true;
    }
    let energy_at = |s: f64| {
        let f = (s / total).clamp(0.0, 1.0);
        a.kinetic_energy_mev + f * (b.kinetic_energy_mev - a.kinetic_energy_mev)
    };
    let mut done = 0.0;
    while total - done > nudge_cm.max(total * 1e-12) {
        let p = add_scaled(start, dir, done);
        let Some(medium) = lookup.medium_at(add_scaled(p, dir, nudge_cm)) else {
            return false;
        };
        let to_boundary = nudge_cm
            + lookup
                .distance_to_boundary_cm(add_scaled(p, dir, nudge_cm), dir)
                .max(0.0);
        // A boundary within a nudge of the step's end is the end itself.
        let piece = if to_boundary >= total - done - nudge_cm {
            total - done
        } else {
            to_boundary
        };
        let (t0, t1) = (energy_at(done), energy_at(done + piece));
        out.push(TrackSegment {
            start_cm: p,
            direction: dir,
            length_cm: piece,
            medium,
            beta_start: a.particle.beta_at(t0),
            beta_end: a.particle.beta_at(t1),
            kinetic_energy_start_mev: t0,
            kinetic_energy_end_mev: t1,
            time_start_ns: a.time_ns + (b.time_ns - a.time_ns) * (done / total),
        });
        done += piece;
    }
    true
}

/// The time at the end of `s`, by the trapezoid rule in 1/beta (as the transport keeps time).
fn end_time_ns(s: &TrackSegment) -> f64 {
    let inv_beta = 0.5 * (1.0 / s.beta_start.max(1e-6) + 1.0 / s.beta_end.max(1e-6));
    s.time_start_ns + s.length_cm * inv_beta / SPEED_OF_LIGHT_CM_PER_NS
}

/// The rows of `tracks` (segment lengths in cm) in scene units of `cm_per_unit` cm: each segment's
/// start, then the end of the last. A custom particle has no name a reader accepts and is an error.
pub fn rows(tracks: &[FileTrack], cm_per_unit: f64) -> Result<Vec<TrackStep>, String> {
    let mut out = Vec::new();
    for t in tracks {
        if Particle::named(t.particle.name()).is_none() {
            return Err(format!(
                "track {}: a custom particle cannot be written",
                t.id
            ));
        }
        let mut row = |p: Vec3, e: f64, time: f64| {
            out.push(TrackStep {
                event: t.event,
                track: t.id,
                particle: t.particle,
                position: scale(p, 1.0 / cm_per_unit),
                kinetic_energy_mev: e,
                time_ns: time,
                line: 0,
            })
        };
        for s in &t.segments {
            row(s.start_cm, s.kinetic_energy_start_mev, s.time_start_ns);
        }
        if let Some(s) = t.segments.last() {
            row(s.end_cm(), s.kinetic_energy_end_mev, end_time_ns(s));
        }
    }
    Ok(out)
}

/// The text of a track file holding `steps`, with the event column (numbers written so that they read
/// back exactly).
pub fn write(steps: &[TrackStep], format: TrackFormat) -> String {
    let mut out = String::new();
    if format == TrackFormat::Csv {
        out.push_str(&COLUMNS_WITH_EVENT.join(","));
        out.push('\n');
    }
    for s in steps {
        let [x, y, z] = s.position;
        let name = s.particle.name();
        let (ev, id, e, t) = (s.event, s.track, s.kinetic_energy_mev, s.time_ns);
        // Writing to a String cannot fail.
        let _ = match format {
            TrackFormat::Csv => writeln!(out, "{ev},{id},{name},{x:?},{y:?},{z:?},{e:?},{t:?}"),
            TrackFormat::JsonLines => writeln!(
                out,
                "{{\"event\":{ev},\"track\":{id},\"particle\":\"{name}\",\"x\":{x:?},\"y\":{y:?},\"z\":{z:?},\"energy\":{e:?},\"time\":{t:?}}}"
            ),
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_and_json_lines_read_the_same_rows() {
        let csv = "# a comment\ntrack,particle,x,y,z,energy,time\n1,e-,0,0,0,2,0\n\n1,e-,0,0,1,1.5,0.04\n";
        let jsonl = "{\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2,\"time\":0}\n\
                     { \"time\": 0.04, \"energy\": 1.5, \"z\": 1, \"y\": 0, \"x\": 0, \"particle\": \"electron\", \"track\": 1 }\n";
        let a = parse(csv, TrackFormat::Csv).unwrap();
        let b = parse(jsonl, TrackFormat::JsonLines).unwrap();
        assert_eq!(a.len(), 2);
        assert_eq!((a[0].line, a[1].line), (3, 5));
        for (p, q) in a.iter().zip(&b) {
            assert_eq!(
                (
                    p.track,
                    p.particle,
                    p.position,
                    p.kinetic_energy_mev,
                    p.time_ns
                ),
                (
                    q.track,
                    q.particle,
                    q.position,
                    q.kinetic_energy_mev,
                    q.time_ns
                )
            );
        }
    }

    #[test]
    fn bad_rows_name_their_line() {
        let cases = [
            (
                "1,e-,0,0,0,2,0\n1,e-,0,0,x,1,0\n",
                TrackFormat::Csv,
                2,
                "z 'x'",
            ),
            ("1,e-,0,0,0,2\n", TrackFormat::Csv, 1, "expected 7 fields"),
            (
                "\n\n1,tachyon,0,0,0,2,0\n",
                TrackFormat::Csv,
                3,
                "unknown particle",
            ),
            ("1,e-,0,0,0,-2,0\n", TrackFormat::Csv, 1, "negative"),
            ("1.5,e-,0,0,0,2,0\n", TrackFormat::Csv, 1, "not an integer"),
            ("1,e-,0,0,0,inf,0\n", TrackFormat::Csv, 1, "finite"),
            ("track,x\n", TrackFormat::Csv, 1, "header"),
            (
                "{\"track\":1}\n",
                TrackFormat::JsonLines,
                1,
                "missing key \"particle\"",
            ),
            ("[1,2]\n", TrackFormat::JsonLines, 1, "JSON object"),
            (
                "{\"track\":1,\"track\":2}\n",
                TrackFormat::JsonLines,
                1,
                "twice",
            ),
            ("{\"colour\":1}\n", TrackFormat::JsonLines, 1, "unknown key"),
            ("{\"track\":1,}\n", TrackFormat::JsonLines, 1, "trailing"),
            ("{\"track:1}\n", TrackFormat::JsonLines, 1, "unterminated"),
        ];
        for (text, format, line, what) in cases {
            let e = parse(text, format).unwrap_err();
            assert_eq!(e.line, line, "{text}");
            assert!(e.to_string().contains(what), "{text}: {e}");
        }
    }

    #[test]
    fn the_event_column_is_optional_and_read_in_both_formats() {
        let csv =
            "event,track,particle,x,y,z,energy,time\n3,1,e-,0,0,0,2,0\n4,1,e-,0,0,1,1.5,0.04\n";
        let bare = "3,1,e-,0,0,0,2,0\n4,1,e-,0,0,1,1.5,0.04\n";
        let jsonl = "{\"event\":3,\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2,\"time\":0}\n\
                     {\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":1,\"energy\":1.5,\"time\":0.04,\"event\":4}\n";
        for (text, format) in [
            (csv, TrackFormat::Csv),
            (bare, TrackFormat::Csv),
            (jsonl, TrackFormat::JsonLines),
        ] {
            let rows = parse(text, format).unwrap();
            assert_eq!(
                rows.iter().map(|r| (r.event, r.track)).collect::<Vec<_>>(),
                [(3, 1), (4, 1)],
                "{text}"
            );
            assert_eq!(event_count(&rows), 2);
            // Written and read back, the events stay.
            let back = parse(&write(&rows, format), format).unwrap();
            assert_eq!(back.iter().map(|r| r.event).collect::<Vec<_>>(), [3, 4]);
        }
        // Without the column every row is in event 0: the file is one event.
        let plain = parse("1,e-,0,0,0,2,0\n2,e-,0,0,1,1.5,0\n", TrackFormat::Csv).unwrap();
        assert!(plain.iter().all(|r| r.event == 0));
        assert_eq!(event_count(&plain), 1);
        assert_eq!(event_count(&[]), 0);
    }

    #[test]
    fn rows_with_and_without_events_do_not_mix() {
        let cases = [
            (
                "1,1,e-,0,0,0,2,0\n1,e-,0,0,1,1,0\n",
                TrackFormat::Csv,
                2,
                "expected 8 fields as in the rows before, found 7",
            ),
            (
                "track,particle,x,y,z,energy,time\n1,1,e-,0,0,1,1,0\n",
                TrackFormat::Csv,
                2,
                "found 8",
            ),
            (
                "event,track,x\n",
                TrackFormat::Csv,
                1,
                "or event,track,particle",
            ),
            ("x,1,e-,0,0,0,2,0\n", TrackFormat::Csv, 1, "event id 'x'"),
            (
                "{\"event\":1,\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2,\"time\":0}\n\
                 {\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2,\"time\":0}\n",
                TrackFormat::JsonLines,
                2,
                "missing key \"event\"",
            ),
            (
                "{\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2,\"time\":0}\n\
                 {\"event\":1,\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2,\"time\":0}\n",
                TrackFormat::JsonLines,
                2,
                "the first row has none",
            ),
            (
                "{\"event\":1,\"event\":2}\n",
                TrackFormat::JsonLines,
                1,
                "twice",
            ),
            (
                "{\"event\":1.5,\"track\":1,\"particle\":\"e-\",\"x\":0,\"y\":0,\"z\":0,\"energy\":2,\"time\":0}\n",
                TrackFormat::JsonLines,
                1,
                "event id '1.5' is not an integer",
            ),
        ];
        for (text, format, line, what) in cases {
            let e = parse(text, format).unwrap_err();
            assert_eq!(e.line, line, "{text}");
            assert!(e.to_string().contains(what), "{text}: {e}");
        }
    }

    #[test]
    fn json_lines_are_json() {
        let row = |particle: &str, x: &str| {
            format!(
                "{{\"track\":1,\"particle\":{particle},\"x\":{x},\"y\":0,\"z\":0,\"energy\":2,\"time\":0}}\n"
            )
        };
        // Any JSON escape (the hand-written reader knew only \" \\ \/).
        let r = parse(&row("\"e\\u002d\"", "0.1"), TrackFormat::JsonLines).unwrap();
        assert_eq!(r[0].particle, Particle::named("e-").unwrap());
        // A number as a string, and a long one, read to the same bits as in CSV.
        let x = "0.30000000000000004441";
        let csv = parse(&format!("1,e-,{x},0,0,2,0\n"), TrackFormat::Csv).unwrap();
        for v in [x.to_string(), format!("\"{x}\"")] {
            let j = parse(&row("\"e-\"", &v), TrackFormat::JsonLines).unwrap();
            assert_eq!(
                j[0].position[0].to_bits(),
                csv[0].position[0].to_bits(),
                "{v}"
            );
        }
        // What is not JSON is refused, at its column (the hand-written reader took these).
        for (particle, x, column) in [("e-", "0", 23), ("\"e-\"", ".5", 32), ("\"e-\"", "01", 33)] {
            let e = parse(&format!("\n{}", row(particle, x)), TrackFormat::JsonLines).unwrap_err();
            assert_eq!(e.line, 2);
            assert!(
                e.message.ends_with(&format!("at column {column}")),
                "{x}: {e}"
            );
        }
        // An array of the values is not an object, though serde could read a struct from it.
        let e = parse("[1,\"e-\",0,0,0,2,0]\n", TrackFormat::JsonLines).unwrap_err();
        assert!(e.message.contains("JSON object"), "{e}");
    }

    #[test]
    fn rows_held_in_memory_are_checked_as_a_files_rows() {
        let file = parse("4,2,mu-,0.5,-1,2,900,0.25\n", TrackFormat::Csv).unwrap();
        let row = checked_step(4, 2, "mu-", [0.5, -1.0, 2.0, 900.0, 0.25], 1).unwrap();
        assert_eq!(file, vec![row]);
        for (values, particle, what) in [
            (
                [0.0, 0.0, 0.0, -2.0, 0.0],
                "e-",
                "energy -2 MeV is negative",
            ),
            (
                [0.0, f64::NAN, 0.0, 2.0, 0.0],
                "e-",
                "y 'NaN' is not a finite number",
            ),
            (
                [0.0, 0.0, 0.0, 2.0, f64::INFINITY],
                "e-",
                "time 'inf' is not a finite number",
            ),
            (
                [0.0, 0.0, 0.0, 2.0, 0.0],
                "tachyon",
                "unknown particle 'tachyon'",
            ),
        ] {
            let e = checked_step(0, 1, particle, values, 7).unwrap_err();
            assert_eq!((e.line, e.message.as_str()), (7, what));
        }
        // The file reader says the same of the same values.
        let e = parse("1,e-,0,0,0,inf,0\n", TrackFormat::Csv).unwrap_err();
        assert_eq!(e.message, "energy 'inf' is not a finite number");
    }

    #[test]
    fn format_follows_the_extension() {
        use std::path::Path;
        assert_eq!(
            TrackFormat::of_path(Path::new("a.JSONL")),
            TrackFormat::JsonLines
        );
        assert_eq!(TrackFormat::of_path(Path::new("a.csv")), TrackFormat::Csv);
        assert_eq!(TrackFormat::of_path(Path::new("a")), TrackFormat::Csv);
    }
}
