//! `LightSource "cherenkov"` and `AreaLightSource "cherenkov"` (docs/cherenkov-light.md, "Scene
//! syntax"): the parameter table, and the typed [`CherenkovLightDesc`] read from it.
//!
//! ```text
//! LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
//!     "point3 from" [ 0 0 0 ] "point3 to" [ 0 0 1 ] "integer particles" [ 1000 ] "float rate" [ 1e10 ]
//! ```
//! Every parameter is one entry of [`PARAMETERS`]: its name, type, default, accepted values, the lights
//! that read it, and its documentation (docs/cherenkov-light.md shows the table [`markdown_table`] makes;
//! a test keeps the two equal). A value outside what a parameter accepts is a [`SceneError`] at the
//! parameter; a parameter the light does not read is reported like any other light's (a warning,
//! an error under `--strict`); values that cannot be honoured together are warnings saying what is used.

use crate::description::{Loc, ParamValue, Warning};
use crate::error::SceneError;
use crate::params::Params;
use cherenkov_physics::source_spectra::{beta_emitter, BetaShape, BETA_EMITTER_NAMES};
use cherenkov_physics::{Particle, PARTICLE_NAMES};
use std::path::{Path, PathBuf};

/// How emission points are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// A segment in proportion to its photon yield at the photon's wavelength, a point along it.
    Yield,
    /// The paper: a point uniform over the whole track length, the mixture direction pdf.
    Paper,
}

/// What a particle below the Cherenkov threshold emits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Subluminal {
    /// Nothing (physics).
    None,
    /// Isotropic light of the magnitude of the Frank-Tamm expression (the paper's behaviour).
    Isotropic,
}

/// How particles move through the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    /// Constant beta on straight lines (the paper).
    Straight,
    /// The physics crate's random walk: continuous energy loss and Highland scattering.
    RandomWalk,
}

/// Directions of particles leaving a surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SurfaceDirection {
    /// Cosine-weighted about the outward normal.
    Cosine,
    /// Uniform over the outward hemisphere.
    Uniform,
    /// Uniform over the whole sphere: a source on the surface that sends particles both ways (half of
    /// them into the shape, where an opaque shape absorbs them).
    Isotropic,
}

/// The kinetic energies of a light's particles: one, or a spectrum sampled per track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EnergySpectrumDesc {
    /// Every particle has the light's `kinetic_energy_mev`.
    Mono,
    /// A beta spectrum (electrons, or positrons for beta+ decay).
    Beta {
        /// Endpoint, MeV.
        endpoint_mev: f64,
        /// Charge of the daughter nucleus (positive; the sign follows the particle).
        daughter_z: f64,
        /// Allowed or unique first-forbidden.
        shape: BetaShape,
    },
    /// Compton electrons knocked out by gammas of one energy (Klein-Nishina).
    Compton {
        /// The gammas' energy, MeV.
        gamma_mev: f64,
    },
}

/// A Cherenkov light as the scene describes it, every parameter read and checked (lengths in scene
/// units). A beam (`LightSource`) leaves `from` towards `to`; a surface light (`AreaLightSource`)
/// leaves its shape in `direction`; the fields of the other kind keep their defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct CherenkovLightDesc {
    /// The particle species (mass and charge).
    pub particle: Particle,
    /// Kinetic energy, MeV (every particle's with a `Mono` spectrum).
    pub kinetic_energy_mev: f64,
    /// The particles' energies: one, or a spectrum drawn from per track.
    pub spectrum: EnergySpectrumDesc,
    /// Beam origin (light space).
    pub from: [f64; 3],
    /// The point the beam heads for (light space).
    pub to: [f64; 3],
    /// Beam half-angle, degrees.
    pub spread_deg: f64,
    /// Tracks sampled (M).
    pub particles: u32,
    /// Particles per second.
    pub rate_per_s: f64,
    /// Longest track, scene units.
    pub max_length: f64,
    /// Metres per scene unit.
    pub meters_per_unit: f64,
    /// Subluminal behaviour.
    pub subluminal: Subluminal,
    /// Emission sampling.
    pub sampling: Sampling,
    /// Multiplier of the emitted power.
    pub scale: f64,
    /// Seed of the track sampling.
    pub seed: u64,
    /// Directions of surface emitters.
    pub direction: SurfaceDirection,
    /// How the particles move.
    pub transport: Transport,
    /// A track file to render instead of tracing particles (docs/track-files.md), resolved against the
    /// directory of the scene file that names it.
    pub tracks: Option<PathBuf>,
    /// Where warnings about the light's tracks point: its `"string transport"`, the parameter to
    /// change, or else the light's directive.
    pub transport_loc: Loc,
}

impl CherenkovLightDesc {
    /// Speed of the particle in units of c.
    pub fn beta(&self) -> f64 {
        self.particle.beta_at(self.kinetic_energy_mev)
    }
}

/// The lights that read a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Emitters {
    /// `LightSource "cherenkov"` only.
    Beam,
    /// `AreaLightSource "cherenkov"` only.
    Surface,
    /// Both.
    Both,
}

/// The values a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Accepts {
    /// Any value of its type.
    Any,
    /// A number above 0.
    Positive,
    /// A number of 0 or more.
    NonNegative,
    /// A number within `[lo, hi]`.
    Within(f64, f64),
    /// One of these words.
    OneOf(&'static [&'static str]),
    /// A number of 0 or more and below 1.
    BelowOne,
    /// A number other than 0.
    NonZero,
    /// A particle name ([`PARTICLE_NAMES`], with the physics crate's aliases).
    ParticleName,
    /// A file name.
    FileName,
}

/// A parameter's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DefaultValue {
    /// None: the parameter is off when absent.
    Absent,
    /// A number.
    Float(f64),
    /// An integer, per kind of light.
    Int {
        /// For `LightSource`.
        beam: i64,
        /// For `AreaLightSource`.
        surface: i64,
    },
    /// A word.
    Word(&'static str),
    /// A point.
    Point([f64; 3]),
}

/// One parameter of the Cherenkov light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Its name.
    pub name: &'static str,
    /// Its type as written in the scene (`float`, `integer`, `string`, `point3`).
    pub ty: &'static str,
    /// Its default.
    pub default: DefaultValue,
    /// The values it accepts.
    pub accepts: Accepts,
    /// The lights that read it.
    pub emitters: Emitters,
    /// Whether a light with a track file uses it (otherwise it warns that it is not used).
    pub with_tracks: bool,
    /// What it means, with units.
    pub doc: &'static str,
}

use Accepts::{NonNegative, OneOf, Positive, Within};
use Emitters::{Beam, Both, Surface};

const PARTICLE: ParamSpec = ParamSpec {
    name: "particle",
    ty: "string",
    default: DefaultValue::Word("electron"),
    accepts: Accepts::ParticleName,
    emitters: Both,
    with_tracks: false,
    doc: "the particle species; or a custom particle by `mass` and `charge`",
};
const MASS: ParamSpec = ParamSpec {
    name: "mass",
    ty: "float",
    default: DefaultValue::Absent,
    accepts: Positive,
    emitters: Both,
    with_tracks: false,
    doc: "rest energy of a custom particle, MeV (with `charge`)",
};
const CHARGE: ParamSpec = ParamSpec {
    name: "charge",
    ty: "float",
    default: DefaultValue::Absent,
    accepts: Accepts::NonZero,
    emitters: Both,
    with_tracks: false,
    doc: "charge of a custom particle, elementary charges (with `mass`)",
};
const ENERGY: ParamSpec = ParamSpec {
    name: "energy",
    ty: "float",
    default: DefaultValue::Float(2.0),
    accepts: NonNegative,
    emitters: Both,
    with_tracks: false,
    doc: "kinetic energy, MeV",
};
const BETA: ParamSpec = ParamSpec {
    name: "beta",
    ty: "float",
    default: DefaultValue::Absent,
    accepts: Accepts::BelowOne,
    emitters: Both,
    with_tracks: false,
    doc: "speed in units of c, instead of `energy`",
};
const SPECTRUM: ParamSpec = ParamSpec {
    name: "spectrum",
    ty: "string",
    default: DefaultValue::Word("mono"),
    accepts: OneOf(&["mono", "beta", "compton"]),
    emitters: Both,
    with_tracks: false,
    doc: "kinetic energies: all `energy`, a beta spectrum (`nuclide`, or `endpoint` and `daughterz`), or the Compton electrons of gammas of `gammaenergy`; drawn per track",
};
const NUCLIDE: ParamSpec = ParamSpec {
    name: "nuclide",
    ty: "string",
    default: DefaultValue::Absent,
    accepts: OneOf(BETA_EMITTER_NAMES),
    emitters: Both,
    with_tracks: false,
    doc: "the beta emitter of a `beta` spectrum (main branch: its endpoint, daughter and shape)",
};
const ENDPOINT: ParamSpec = ParamSpec {
    name: "endpoint",
    ty: "float",
    default: DefaultValue::Absent,
    accepts: Positive,
    emitters: Both,
    with_tracks: false,
    doc: "endpoint of a `beta` spectrum of allowed shape, MeV (instead of `nuclide`)",
};
const DAUGHTERZ: ParamSpec = ParamSpec {
    name: "daughterz",
    ty: "integer",
    default: DefaultValue::Int {
        beam: 0,
        surface: 0,
    },
    accepts: Within(0.0, 118.0),
    emitters: Both,
    with_tracks: false,
    doc: "charge of the daughter nucleus with `endpoint`, for the Fermi function (0: none)",
};
const GAMMAENERGY: ParamSpec = ParamSpec {
    name: "gammaenergy",
    ty: "float",
    default: DefaultValue::Absent,
    accepts: Positive,
    emitters: Both,
    with_tracks: false,
    doc: "energy of the gammas of a `compton` spectrum, MeV",
};
const FROM: ParamSpec = ParamSpec {
    name: "from",
    ty: "point3",
    default: DefaultValue::Point([0.0; 3]),
    accepts: Accepts::Any,
    emitters: Beam,
    with_tracks: false,
    doc: "beam origin (light space)",
};
const TO: ParamSpec = ParamSpec {
    name: "to",
    ty: "point3",
    default: DefaultValue::Point([0.0, 0.0, 1.0]),
    accepts: Accepts::Any,
    emitters: Beam,
    with_tracks: false,
    doc: "the point the beam heads for (light space)",
};
const SPREAD: ParamSpec = ParamSpec {
    name: "spread",
    ty: "float",
    default: DefaultValue::Float(0.0),
    accepts: Within(0.0, 180.0),
    emitters: Beam,
    with_tracks: false,
    doc: "beam half-angle, degrees (0 a pencil beam, 180 isotropic)",
};
const PARTICLES: ParamSpec = ParamSpec {
    name: "particles",
    ty: "integer",
    default: DefaultValue::Int {
        beam: 1000,
        surface: 200,
    },
    accepts: Within(1.0, 5e7),
    emitters: Both,
    with_tracks: false,
    doc: "tracks sampled (M in the paper)",
};
const RATE: ParamSpec = ParamSpec {
    name: "rate",
    ty: "float",
    default: DefaultValue::Float(1e10),
    accepts: Positive,
    emitters: Both,
    with_tracks: true,
    doc: "particles (or a track file's events) per second: the light's absolute scale",
};
const TRANSPORT: ParamSpec = ParamSpec {
    name: "transport",
    ty: "string",
    default: DefaultValue::Word("straight"),
    accepts: OneOf(&["straight", "randomwalk"]),
    emitters: Both,
    with_tracks: false,
    doc:
        "straight lines at constant beta (the paper), or a random walk that slows down and scatters",
};
const TRACKS: ParamSpec = ParamSpec {
    name: "tracks",
    ty: "string",
    default: DefaultValue::Absent,
    accepts: Accepts::FileName,
    emitters: Beam,
    with_tracks: true,
    doc: "a track file to render instead of tracing particles, relative to the scene file",
};
const MAXLENGTH: ParamSpec = ParamSpec {
    name: "maxlength",
    ty: "float",
    default: DefaultValue::Float(1e30),
    accepts: Positive,
    emitters: Both,
    with_tracks: true,
    doc: "longest track, scene units",
};
const METERSPERUNIT: ParamSpec = ParamSpec {
    name: "metersperunit",
    ty: "float",
    default: DefaultValue::Float(1.0),
    accepts: Positive,
    emitters: Both,
    with_tracks: true,
    doc: "metres per scene unit, for yields per metre",
};
const SUBLUMINAL: ParamSpec = ParamSpec { name: "subluminal", ty: "string", default: DefaultValue::Word("none"), accepts: OneOf(&["none", "isotropic"]), emitters: Both, with_tracks: true, doc: "what a particle below threshold emits: nothing, or isotropic light (the paper; the default with paper sampling)" };
const SAMPLING: ParamSpec = ParamSpec {
    name: "sampling",
    ty: "string",
    default: DefaultValue::Word("yield"),
    accepts: OneOf(&["yield", "paper"]),
    emitters: Both,
    with_tracks: true,
    doc: "emission points by photon yield, or uniform along the track (the paper)",
};
const SCALE: ParamSpec = ParamSpec {
    name: "scale",
    ty: "float",
    default: DefaultValue::Float(1.0),
    accepts: NonNegative,
    emitters: Both,
    with_tracks: true,
    doc: "multiplier of the emitted power",
};
const SEED: ParamSpec = ParamSpec {
    name: "seed",
    ty: "integer",
    default: DefaultValue::Int {
        beam: 0,
        surface: 0,
    },
    accepts: Accepts::Any,
    emitters: Both,
    with_tracks: false,
    doc: "seed of the track sampling (the CLI's `--seed` does not change the tracks)",
};
const DIRECTION: ParamSpec = ParamSpec { name: "direction", ty: "string", default: DefaultValue::Word("cosine"), accepts: OneOf(&["cosine", "uniform", "isotropic"]), emitters: Surface, with_tracks: true, doc: "directions of particles leaving the surface: cosine-weighted or uniform over the outward hemisphere, or uniform over the sphere (half into the shape)" };

/// Every parameter of the Cherenkov light, in the order docs/cherenkov-light.md lists them.
pub const PARAMETERS: &[ParamSpec] = &[
    PARTICLE,
    MASS,
    CHARGE,
    ENERGY,
    BETA,
    SPECTRUM,
    NUCLIDE,
    ENDPOINT,
    DAUGHTERZ,
    GAMMAENERGY,
    FROM,
    TO,
    SPREAD,
    PARTICLES,
    RATE,
    TRANSPORT,
    TRACKS,
    MAXLENGTH,
    METERSPERUNIT,
    SUBLUMINAL,
    SAMPLING,
    SCALE,
    SEED,
    DIRECTION,
];

/// A number as the docs write it: `1e30` for large ones, `2`, `0.5` otherwise.
fn number(v: f64) -> String {
    if v.abs() >= 1e6 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl std::fmt::Display for Accepts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Accepts::Any => write!(f, "any"),
            Positive => write!(f, "> 0"),
            NonNegative => write!(f, ">= 0"),
            Within(lo, hi) => write!(f, "[{}, {}]", number(*lo), number(*hi)),
            OneOf(words) => write!(f, "{}", words.join(", ")),
            Accepts::BelowOne => write!(f, "[0, 1)"),
            Accepts::NonZero => write!(f, "!= 0"),
            Accepts::ParticleName => write!(f, "{}", PARTICLE_NAMES.join(", ")),
            Accepts::FileName => write!(f, "a file name"),
        }
    }
}

impl std::fmt::Display for DefaultValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DefaultValue::Absent => write!(f, "none"),
            DefaultValue::Float(v) => write!(f, "{}", number(*v)),
            DefaultValue::Int { beam, surface } if beam != surface => {
                write!(f, "{beam} ({surface} on a surface)")
            }
            DefaultValue::Int { beam, .. } => write!(f, "{beam}"),
            DefaultValue::Word(w) => write!(f, "\"{w}\""),
            DefaultValue::Point(p) => {
                write!(f, "{} {} {}", number(p[0]), number(p[1]), number(p[2]))
            }
        }
    }
}

/// The parameter table in Markdown, as docs/cherenkov-light.md shows it.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| parameter | default | accepts | lights | with a track file | meaning |\n|---|---|---|---|---|---|\n",
    );
    for s in PARAMETERS {
        let lights = match s.emitters {
            Beam => "LightSource",
            Surface => "AreaLightSource",
            Both => "both",
        };
        let tracks = match (s.emitters, s.with_tracks) {
            (Surface, _) => "-",
            (_, true) => "used",
            (_, false) => "not used (warns)",
        };
        out += &format!(
            "| `\"{} {}\"` | {} | {} | {lights} | {tracks} | {} |\n",
            s.ty, s.name, s.default, s.accepts, s.doc
        );
    }
    out
}

/// Reading one parameter of a light: the parameters, the warnings, whether it is a surface light.
struct Reader<'a> {
    p: &'a mut Params,
    w: &'a mut Vec<Warning>,
    surface: bool,
}

impl Reader<'_> {
    fn loc(&self, s: &ParamSpec) -> Loc {
        self.p.loc(s.name).unwrap_or_default()
    }

    fn given(&self, s: &ParamSpec) -> bool {
        self.p.peek(s.name).is_some()
    }

    fn error(&self, s: &ParamSpec, message: String) -> SceneError {
        SceneError::new(self.loc(s), message)
    }

    /// The number `s` if the scene gives it, checked against what it accepts.
    fn float_given(&mut self, s: &ParamSpec) -> Result<Option<f64>, SceneError> {
        let Some(v) = self.p.float(s.name, self.w) else {
            return Ok(None);
        };
        let (ok, rule) = match s.accepts {
            Positive => (
                v > 0.0 && v.is_finite(),
                "must be positive and finite".to_string(),
            ),
            NonNegative => (v >= 0.0 && v.is_finite(), "must be >= 0".to_string()),
            Within(lo, hi) => (
                (lo..=hi).contains(&v),
                format!("must be within {}", s.accepts),
            ),
            _ => (true, String::new()),
        };
        if ok {
            Ok(Some(v))
        } else {
            Err(self.error(s, format!("\"{}\" {rule}, got {v}", s.name)))
        }
    }

    /// The number `s`, or its default.
    fn float(&mut self, s: &ParamSpec) -> Result<f64, SceneError> {
        let DefaultValue::Float(default) = s.default else {
            unreachable!("numbers with a default have a number as default")
        };
        Ok(self.float_given(s)?.unwrap_or(default))
    }

    /// The integer `s`, or its default for this kind of light.
    fn int(&mut self, s: &ParamSpec) -> Result<i64, SceneError> {
        let DefaultValue::Int { beam, surface } = s.default else {
            unreachable!("integer parameters have integer defaults")
        };
        let Some(v) = self.p.int(s.name, self.w) else {
            return Ok(if self.surface { surface } else { beam });
        };
        match s.accepts {
            Within(lo, hi) if !(lo..=hi).contains(&(v as f64)) => Err(self.error(
                s,
                format!("\"{}\" must be within {}, got {v}", s.name, s.accepts),
            )),
            _ => Ok(v),
        }
    }

    /// The word of `s` (its default when absent) as one of `values`, in the order of `OneOf`.
    fn choice<T: Copy>(&mut self, s: &ParamSpec, values: &[T]) -> Result<T, SceneError> {
        let (OneOf(words), DefaultValue::Word(default)) = (s.accepts, s.default) else {
            unreachable!("choices are words with a default word")
        };
        let value = self.p.string(s.name, self.w);
        let value = value.as_deref().unwrap_or(default);
        match words.iter().position(|k| *k == value) {
            Some(i) => Ok(values[i]),
            None => Err(self.error(
                s,
                format!(
                    "unknown {} '{value}' (expected {})",
                    s.name,
                    words.join(" or ")
                ),
            )),
        }
    }

    /// The point `s` (a `point3`, or three or more floats), or its default.
    fn point(&mut self, s: &ParamSpec) -> [f64; 3] {
        let DefaultValue::Point(default) = s.default else {
            unreachable!("points have point defaults")
        };
        if let Some(ParamValue::Float(v)) = self.p.peek(s.name).map(|q| &q.value) {
            if v.len() >= 3 {
                let v = [v[0], v[1], v[2]];
                self.p.ignore(&[s.name]);
                return v;
            }
        }
        self.p.vec3(s.name, self.w).unwrap_or(default)
    }

    /// The word the scene gives for `s`, if it gives one.
    fn word_given(&self, s: &ParamSpec) -> Option<&str> {
        match &self.p.peek(s.name)?.value {
            ParamValue::String(v) => v.first().map(String::as_str),
            _ => None,
        }
    }

    fn warn(&mut self, loc: Loc, message: String) {
        self.w.push(Warning { loc, message });
    }
}

/// Reads a Cherenkov light's parameters from `p` (marking those it reads; the parser reports the rest);
/// `surface` is true for `AreaLightSource`, `loc` is the directive's.
pub(crate) fn read(
    p: &mut Params,
    surface: bool,
    loc: &Loc,
    w: &mut Vec<Warning>,
) -> Result<CherenkovLightDesc, SceneError> {
    let mut r = Reader { p, w, surface };
    let particle = particle(&mut r)?;
    let kinetic_energy_mev = kinetic_energy(&mut r, &particle)?;
    let spectrum = energy_spectrum(&mut r, &particle)?;
    let (from, to, spread_deg) = if surface {
        ([0.0; 3], [0.0, 0.0, 1.0], 0.0)
    } else {
        (r.point(&FROM), r.point(&TO), r.float(&SPREAD)?)
    };
    let particles = r.int(&PARTICLES)? as u32;
    let transport = r.choice(&TRANSPORT, &[Transport::Straight, Transport::RandomWalk])?;
    let tracks = track_file(&mut r)?;
    let (sampling, subluminal) = emission(&mut r)?;
    let direction = if surface {
        r.choice(
            &DIRECTION,
            &[
                SurfaceDirection::Cosine,
                SurfaceDirection::Uniform,
                SurfaceDirection::Isotropic,
            ],
        )?
    } else {
        SurfaceDirection::Cosine
    };
    let mut desc = CherenkovLightDesc {
        particle,
        kinetic_energy_mev,
        spectrum,
        from,
        to,
        spread_deg,
        particles,
        rate_per_s: r.float(&RATE)?,
        max_length: r.float(&MAXLENGTH)?.min(1e30),
        meters_per_unit: r.float(&METERSPERUNIT)?,
        subluminal,
        sampling,
        scale: r.float(&SCALE)?,
        seed: r.int(&SEED)? as u64,
        direction,
        transport,
        tracks,
        transport_loc: r.p.loc(TRANSPORT.name).unwrap_or_else(|| loc.clone()),
    };
    if desc.tracks.is_some() {
        for s in PARAMETERS.iter().filter(|s| !s.with_tracks) {
            if let Some(loc) = r.p.loc(s.name) {
                let message = format!(
                    "cherenkov light: \"{}\" is not used with a track file",
                    s.name
                );
                r.warn(loc, message);
            }
        }
    }
    slowing_tracks(&mut r, &mut desc);
    Ok(desc)
}

/// The particle: named, or custom by mass and charge.
fn particle(r: &mut Reader) -> Result<Particle, SceneError> {
    let name = r.p.string(PARTICLE.name, r.w);
    let (mass, charge) = (r.p.float(MASS.name, r.w), r.p.float(CHARGE.name, r.w));
    match (mass, charge) {
        (Some(m), Some(z)) => Particle::custom(m, z).map_err(|e| r.error(&MASS, e.to_string())),
        (Some(_), None) | (None, Some(_)) => {
            let at = if mass.is_some() { &MASS } else { &CHARGE };
            Err(r.error(
                at,
                "a custom particle needs both \"float mass\" and \"float charge\"".to_string(),
            ))
        }
        (None, None) => {
            let DefaultValue::Word(default) = PARTICLE.default else {
                unreachable!("the particle's default is a name")
            };
            let name = name.as_deref().unwrap_or(default);
            Particle::named(name).ok_or_else(|| {
                r.error(
                    &PARTICLE,
                    format!(
                        "unknown particle '{name}' (expected one of {})",
                        PARTICLE_NAMES.join(", ")
                    ),
                )
            })
        }
    }
}

/// The kinetic energy, MeV: `energy` or `beta`, not both.
fn kinetic_energy(r: &mut Reader, particle: &Particle) -> Result<f64, SceneError> {
    let (energy, beta) = (r.p.float(ENERGY.name, r.w), r.p.float(BETA.name, r.w));
    let kinematics = match (energy, beta) {
        (Some(_), Some(_)) => {
            return Err(r.error(&BETA, "give \"energy\" or \"beta\", not both".to_string()))
        }
        (None, Some(b)) => particle.at_beta(b).map_err(|e| (&BETA, e)),
        (e, None) => {
            let DefaultValue::Float(default) = ENERGY.default else {
                unreachable!("the energy's default is a number")
            };
            particle
                .at_kinetic_energy(e.unwrap_or(default))
                .map_err(|e| (&ENERGY, e))
        }
    };
    kinematics
        .map(|k| k.kinetic_energy_mev)
        .map_err(|(s, e)| r.error(s, e.to_string()))
}

/// The energy spectrum: `mono` (the default), `beta` from a nuclide or an endpoint, or `compton` from
/// a gamma energy. Parameters of another spectrum than the one chosen are warnings; a spectrum of
/// electrons for another particle is an error.
fn energy_spectrum(r: &mut Reader, particle: &Particle) -> Result<EnergySpectrumDesc, SceneError> {
    let kind = r.choice(&SPECTRUM, &[0u8, 1, 2])?;
    let nuclide = r.p.string(NUCLIDE.name, r.w);
    let endpoint = r.float_given(&ENDPOINT)?;
    let daughter_z = r.int(&DAUGHTERZ)? as f64;
    let gamma = r.float_given(&GAMMAENERGY)?;
    let unused = |r: &mut Reader, s: &ParamSpec, why: &str| {
        if let Some(loc) = r.p.loc(s.name) {
            r.warn(
                loc,
                format!("cherenkov light: \"{}\" is not used {why}", s.name),
            );
        }
    };
    let electron = particle.mass_mev == Particle::ELECTRON.mass_mev;
    let spectrum = match kind {
        0 => {
            for s in [&NUCLIDE, &ENDPOINT, &DAUGHTERZ, &GAMMAENERGY] {
                unused(r, s, "without \"string spectrum\"");
            }
            return Ok(EnergySpectrumDesc::Mono);
        }
        1 => {
            if !(electron && particle.charge_e.abs() == 1.0) {
                return Err(r.error(
                    &SPECTRUM,
                    "a beta spectrum is of electrons or positrons".to_string(),
                ));
            }
            unused(r, &GAMMAENERGY, "with a beta spectrum");
            match (nuclide, endpoint) {
                (Some(_), Some(_)) => {
                    return Err(r.error(
                        &ENDPOINT,
                        "give \"nuclide\" or \"endpoint\", not both".to_string(),
                    ))
                }
                (Some(name), None) => {
                    let Some(e) = beta_emitter(&name) else {
                        return Err(r.error(
                            &NUCLIDE,
                            format!(
                                "unknown nuclide '{name}' (expected one of {})",
                                BETA_EMITTER_NAMES.join(", ")
                            ),
                        ));
                    };
                    unused(r, &DAUGHTERZ, "with a nuclide");
                    EnergySpectrumDesc::Beta {
                        endpoint_mev: e.endpoint_mev,
                        daughter_z: e.daughter_z,
                        shape: e.shape,
                    }
                }
                (None, Some(endpoint_mev)) => EnergySpectrumDesc::Beta {
                    endpoint_mev,
                    daughter_z,
                    shape: BetaShape::Allowed,
                },
                (None, None) => {
                    return Err(r.error(
                        &SPECTRUM,
                        "a beta spectrum needs \"string nuclide\" or \"float endpoint\""
                            .to_string(),
                    ))
                }
            }
        }
        _ => {
            if !(electron && particle.charge_e == -1.0) {
                return Err(r.error(&SPECTRUM, "a Compton spectrum is of electrons".to_string()));
            }
            for s in [&NUCLIDE, &ENDPOINT, &DAUGHTERZ] {
                unused(r, s, "with a Compton spectrum");
            }
            let Some(gamma_mev) = gamma else {
                return Err(r.error(
                    &SPECTRUM,
                    "a Compton spectrum needs \"float gammaenergy\"".to_string(),
                ));
            };
            EnergySpectrumDesc::Compton { gamma_mev }
        }
    };
    for s in [&ENERGY, &BETA] {
        unused(r, s, "with an energy spectrum");
    }
    Ok(spectrum)
}

/// The track file of a beam, resolved against the directory of the scene file that names it; on a
/// surface light, an error.
fn track_file(r: &mut Reader) -> Result<Option<PathBuf>, SceneError> {
    let Some(q) = r.p.peek(TRACKS.name) else {
        return Ok(None);
    };
    if r.surface {
        return Err(r.error(
            &TRACKS,
            "a track file belongs to LightSource \"cherenkov\", not to an area light".to_string(),
        ));
    }
    let name = match &q.value {
        ParamValue::String(v) if !v.is_empty() => v[0].clone(),
        _ => return Err(r.error(&TRACKS, "\"tracks\" must be a file name".to_string())),
    };
    let path = match Path::new(&*q.loc.file).parent() {
        Some(dir) => dir.join(name),
        None => name.into(),
    };
    r.p.ignore(&[TRACKS.name]);
    Ok(Some(path))
}

/// The emission sampling and the subluminal behaviour; paper sampling implies isotropic light below
/// threshold.
fn emission(r: &mut Reader) -> Result<(Sampling, Subluminal), SceneError> {
    let sampling = r.choice(&SAMPLING, &[Sampling::Yield, Sampling::Paper])?;
    let subluminal = r.choice(&SUBLUMINAL, &[Subluminal::None, Subluminal::Isotropic])?;
    if sampling == Sampling::Paper && subluminal == Subluminal::None {
        // Without the parameter paper sampling is isotropic by default; asked for none, it warns.
        if r.word_given(&SUBLUMINAL) == Some("none") {
            let loc = r.loc(&SUBLUMINAL);
            r.warn(
                loc,
                "paper sampling implies \"subluminal\" \"isotropic\"".to_string(),
            );
        }
        return Ok((sampling, Subluminal::Isotropic));
    }
    Ok((sampling, subluminal))
}

/// Slowing tracks (a random walk, a track file) and tracks of many energies (a spectrum: each straight
/// track keeps its own beta) use yield sampling and emit nothing below threshold.
fn slowing_tracks(r: &mut Reader, desc: &mut CherenkovLightDesc) {
    if desc.transport != Transport::RandomWalk
        && desc.tracks.is_none()
        && desc.spectrum == EnergySpectrumDesc::Mono
    {
        return;
    }
    if desc.sampling == Sampling::Paper {
        let loc = r.loc(&SAMPLING);
        r.warn(
            loc,
            "paper sampling assumes straight tracks of one energy; slowing tracks and energy spectra use yield sampling".to_string(),
        );
        desc.sampling = Sampling::Yield;
    }
    if desc.subluminal == Subluminal::Isotropic {
        // Isotropic light only comes by itself with paper sampling, already warned about.
        if r.given(&SUBLUMINAL) {
            let loc = r.loc(&SUBLUMINAL);
            r.warn(
                loc,
                "slowing tracks and energy spectra emit nothing below threshold".to_string(),
            );
        }
        desc.subluminal = Subluminal::None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::{AreaLightDesc, LightKind};
    use crate::parse_str;

    fn scene(text: &str) -> Result<crate::Scene, SceneError> {
        parse_str(&format!("WorldBegin\n{text}\n"), "c.pbrt", Path::new("."))
    }

    fn beam(params: &str) -> (CherenkovLightDesc, Vec<Warning>) {
        let s = scene(&format!("LightSource \"cherenkov\" {params}")).unwrap();
        match &s.lights[0].kind {
            LightKind::Cherenkov(d) => (d.clone(), s.warnings),
            _ => unreachable!("a cherenkov light"),
        }
    }

    #[test]
    fn defaults_and_paper_mode() {
        let (e, w) = beam("");
        assert_eq!((e.particles, e.kinetic_energy_mev), (1000, 2.0));
        assert_eq!(
            (e.sampling, e.subluminal),
            (Sampling::Yield, Subluminal::None)
        );
        assert_eq!(
            (e.rate_per_s, e.max_length, e.meters_per_unit),
            (1e10, 1e30, 1.0)
        );
        assert_eq!(
            (e.from, e.to, e.spread_deg),
            ([0.0; 3], [0.0, 0.0, 1.0], 0.0)
        );
        assert_eq!(e.particle, Particle::ELECTRON);
        assert!(w.is_empty(), "{w:?}");
        let (e, w) = beam("\"string sampling\" \"paper\"");
        assert_eq!(e.subluminal, Subluminal::Isotropic);
        assert!(w.is_empty(), "{w:?}");
        let (_, w) = beam("\"string sampling\" \"paper\" \"string subluminal\" \"none\"");
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].message.contains("implies"), "{w:?}");
        let (e, _) = beam("\"float beta\" [ 0.9 ]");
        assert!((e.beta() - 0.9).abs() < 1e-12);
        let s = scene("AreaLightSource \"cherenkov\"\nShape \"sphere\"").unwrap();
        let Some(AreaLightDesc::Cherenkov(e)) = &s.shapes[0].area_light else {
            panic!("a cherenkov area light")
        };
        assert_eq!(e.particles, 200);
        assert_eq!(e.transport_loc.line, 2);
    }

    #[test]
    fn bad_values_are_errors_at_the_parameter() {
        for bad in [
            "\"string particle\" \"tachyon\"",
            "\"float energy\" [ -1 ]",
            "\"integer particles\" [ 0 ]",
            "\"float spread\" [ 200 ]",
            "\"string sampling\" \"magic\"",
            "\"float mass\" [ 100 ]",
            "\"float beta\" 0.5 \"float energy\" 1",
            "\"float beta\" 1",
            "\"float rate\" 0",
            "\"float scale\" -1",
            "\"string transport\" \"teleport\"",
            "\"string tracks\" [ ]",
        ] {
            let e = scene(&format!(
                "LightSource \"cherenkov\" \"integer seed\" 1 {bad}"
            ))
            .unwrap_err();
            // The location of the parameter (after the directive's and the seed's 40 columns), once.
            assert_eq!((e.loc.line, e.loc.col), (2, 42), "{bad}: {e}");
            assert!(!e.message.contains("c.pbrt"), "{bad}: {e}");
        }
    }

    #[test]
    fn energy_spectra() {
        let (e, w) = beam("\"string spectrum\" \"beta\" \"string nuclide\" \"Y-90\"");
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(
            e.spectrum,
            EnergySpectrumDesc::Beta {
                endpoint_mev: 2.2788,
                daughter_z: 40.0,
                shape: BetaShape::UniqueFirstForbidden
            }
        );
        let (e, w) =
            beam("\"string spectrum\" \"beta\" \"float endpoint\" 1.5 \"integer daughterz\" 20");
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(
            e.spectrum,
            EnergySpectrumDesc::Beta {
                endpoint_mev: 1.5,
                daughter_z: 20.0,
                shape: BetaShape::Allowed
            }
        );
        let (e, w) =
            beam("\"string spectrum\" \"compton\" \"float gammaenergy\" 1.333 \"float energy\" 3");
        assert_eq!(e.spectrum, EnergySpectrumDesc::Compton { gamma_mev: 1.333 });
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].message.contains("\"energy\" is not used"), "{w:?}");
        // Straight tracks of many energies emit as slowing tracks do: nothing below threshold.
        let (e, w) = beam("\"string spectrum\" \"compton\" \"float gammaenergy\" 1 \"string subluminal\" \"isotropic\"");
        assert_eq!(e.subluminal, Subluminal::None);
        assert_eq!(w.len(), 1, "{w:?}");
        let (e, w) = beam("\"float gammaenergy\" 1");
        assert_eq!(e.spectrum, EnergySpectrumDesc::Mono);
        assert!(w[0].message.contains("without"), "{w:?}");
        let s = scene("AreaLightSource \"cherenkov\" \"string direction\" \"isotropic\" \"string spectrum\" \"beta\" \"string nuclide\" \"sr-90\"\nShape \"sphere\"").unwrap();
        let Some(AreaLightDesc::Cherenkov(e)) = &s.shapes[0].area_light else {
            panic!("a cherenkov area light")
        };
        assert_eq!(e.direction, SurfaceDirection::Isotropic);
        assert!(matches!(e.spectrum, EnergySpectrumDesc::Beta { .. }));
        for (bad, col) in [
            ("\"string spectrum\" \"beta\"", 42),
            ("\"string spectrum\" \"compton\"", 42),
            ("\"string spectrum\" \"beta\" \"string nuclide\" \"U-235\"", 67),
            ("\"string spectrum\" \"beta\" \"string nuclide\" \"Y-90\" \"float endpoint\" 2", 91),
            ("\"string spectrum\" \"beta\" \"float endpoint\" -2", 67),
            ("\"string spectrum\" \"compton\" \"float gammaenergy\" 0", 70),
            ("\"string spectrum\" \"gamma\"", 42),
            ("\"string spectrum\" \"compton\" \"float gammaenergy\" 1 \"string particle\" \"muon\"", 42),
        ] {
            let e = scene(&format!(
                "LightSource \"cherenkov\" \"integer seed\" 1 {bad}"
            ))
            .unwrap_err();
            assert_eq!((e.loc.line, e.loc.col), (2, col), "{bad}: {e}");
        }
    }

    #[test]
    fn unknown_and_unused_names_are_reported_like_any_light() {
        let (_, w) = beam("\"float colour\" [ 1 ] \"string direction\" \"uniform\"");
        assert_eq!(w.len(), 2, "{w:?}");
        for (w, name) in w.iter().zip(["colour", "direction"]) {
            assert!(
                w.message
                    .contains(&format!("{name}\" of LightSource \"cherenkov\"")),
                "{w:?}"
            );
        }
        let s = scene("AreaLightSource \"cherenkov\" \"float spread\" 200").unwrap();
        assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
        assert!(s.warnings[0]
            .message
            .contains("spread\" of AreaLightSource"));
    }

    #[test]
    fn every_default_is_accepted_and_every_choice_has_its_default() {
        for s in PARAMETERS {
            let ok = match (s.default, s.accepts) {
                (DefaultValue::Float(v), Positive) => v > 0.0,
                (DefaultValue::Float(v), NonNegative) => v >= 0.0,
                (DefaultValue::Float(v), Within(lo, hi)) => (lo..=hi).contains(&v),
                (DefaultValue::Int { beam, surface }, Within(lo, hi)) => {
                    (lo..=hi).contains(&(beam as f64)) && (lo..=hi).contains(&(surface as f64))
                }
                (DefaultValue::Word(w), OneOf(words)) => words.contains(&w),
                (DefaultValue::Word(w), Accepts::ParticleName) => Particle::named(w).is_some(),
                (DefaultValue::Point(_) | DefaultValue::Int { .. }, Accepts::Any) => true,
                (DefaultValue::Absent, _) => true,
                _ => false,
            };
            assert!(ok, "{s:?}");
            assert!(
                matches!(s.ty, "float" | "integer" | "string" | "point3"),
                "{s:?}"
            );
        }
        let mut names: Vec<_> = PARAMETERS.iter().map(|s| s.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), PARAMETERS.len());
    }

    #[test]
    fn the_docs_show_the_parameter_table() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/cherenkov-light.md");
        let doc = std::fs::read_to_string(&path).unwrap();
        let table = markdown_table();
        assert!(
            doc.contains(&table),
            "docs/cherenkov-light.md must show the table of crates/scene/src/cherenkov_light.rs:\n{table}"
        );
        let input = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-input.md");
        let input = std::fs::read_to_string(input).unwrap();
        assert!(input.contains("crates/scene/src/cherenkov_light.rs"));
        // docs/scene-input.md's table of checked values names every parameter with a range.
        for s in PARAMETERS.iter().filter(|s| s.accepts != Accepts::Any) {
            assert!(input.contains(&format!("`{}`", s.name)), "{}", s.name);
        }
    }
}
