//! The parameters of `LightSource "cherenkov"` and `AreaLightSource "cherenkov"` (docs/cherenkov-light.md,
//! "Scene syntax"), read from the scene description's raw parameter list, with defaults and validation.
//!
//! ```text
//! LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
//!     "point3 from" [ 0 0 0 ] "point3 to" [ 0 0 1 ] "float spread" [ 0 ] "integer particles" [ 1000 ]
//!     "float rate" [ 1e10 ] "string transport" "straight" "float maxlength" [ 1e30 ]
//!     "float metersperunit" [ 1 ] "string subluminal" "none" "string sampling" "yield" "float scale" [ 1 ]
//! ```
//! Unknown parameters and values that cannot be honoured become warnings; values that make no sense
//! (an unknown particle, a negative energy, no particles) are errors naming the parameter's location.

use cherenkov_physics::{Particle, PARTICLE_NAMES};
use cherenkov_scene::{ParamList, ParamValue};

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
}

/// Everything a Cherenkov emitter is configured with (lengths in scene units).
#[derive(Clone, Debug)]
pub struct EmitterParams {
    /// The particle species (mass and charge).
    pub particle: Particle,
    /// Kinetic energy, MeV.
    pub kinetic_energy_mev: f64,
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
    pub tracks: Option<std::path::PathBuf>,
}

const KNOWN: &[&str] = &[
    "particle",
    "mass",
    "charge",
    "energy",
    "beta",
    "from",
    "to",
    "spread",
    "particles",
    "rate",
    "transport",
    "tracks",
    "maxlength",
    "metersperunit",
    "subluminal",
    "sampling",
    "scale",
    "seed",
    "direction",
];

fn at(p: &ParamList, name: &str) -> String {
    p.get(name).map_or_else(
        || format!("\"{name}\""),
        |q| format!("{}: \"{name}\"", q.loc),
    )
}

/// A string parameter that must be one of `options` (the first is the default when it is absent).
fn choice<T: Copy>(p: &ParamList, name: &str, options: &[(&str, T)]) -> Result<T, String> {
    let value = p.string(name).unwrap_or(options[0].0);
    match options.iter().find(|(k, _)| *k == value) {
        Some((_, v)) => Ok(*v),
        None => {
            let expected: Vec<&str> = options.iter().map(|(k, _)| *k).collect();
            Err(format!(
                "{}: unknown {name} '{value}' (expected {})",
                at(p, name),
                expected.join(" or ")
            ))
        }
    }
}

fn positive(p: &ParamList, name: &str, default: f64) -> Result<f64, String> {
    match p.float(name) {
        None => Ok(default),
        Some(v) if v > 0.0 && v.is_finite() => Ok(v),
        Some(v) => Err(format!(
            "{} must be positive and finite, got {v}",
            at(p, name)
        )),
    }
}

fn vec3_or(p: &ParamList, name: &str, default: [f64; 3]) -> [f64; 3] {
    match p.get(name).map(|q| &q.value) {
        Some(ParamValue::Vec3(v)) => v.first().copied().unwrap_or(default),
        Some(ParamValue::Float(v)) if v.len() >= 3 => [v[0], v[1], v[2]],
        _ => default,
    }
}

impl EmitterParams {
    /// Reads the parameters; `surface` is true for `AreaLightSource` (where `direction` applies and the
    /// beam parameters do not). Warnings go to `warnings`.
    pub fn parse(
        p: &ParamList,
        surface: bool,
        warnings: &mut Vec<String>,
    ) -> Result<EmitterParams, String> {
        for q in &p.0 {
            let beam_only = matches!(q.name.as_str(), "from" | "to" | "spread");
            if !KNOWN.contains(&q.name.as_str())
                || (surface && beam_only)
                || (!surface && q.name == "direction")
            {
                warnings.push(format!(
                    "{}: cherenkov light: parameter \"{}\" is not used",
                    q.loc, q.name
                ));
            }
        }
        let particle = match (p.float("mass"), p.float("charge")) {
            (Some(m), Some(z)) => {
                Particle::custom(m, z).map_err(|e| format!("{}: {e}", at(p, "mass")))?
            }
            (Some(_), None) | (None, Some(_)) => {
                return Err(format!(
                    "{}: a custom particle needs both \"float mass\" and \"float charge\"",
                    at(
                        p,
                        if p.get("mass").is_some() {
                            "mass"
                        } else {
                            "charge"
                        }
                    )
                ))
            }
            (None, None) => {
                let name = p.string("particle").unwrap_or("electron");
                Particle::named(name).ok_or_else(|| {
                    format!(
                        "{}: unknown particle '{name}' (expected one of {})",
                        at(p, "particle"),
                        PARTICLE_NAMES.join(", ")
                    )
                })?
            }
        };
        let kinetic_energy_mev = match (p.float("energy"), p.float("beta")) {
            (Some(_), Some(_)) => {
                return Err(format!(
                    "{}: give \"energy\" or \"beta\", not both",
                    at(p, "beta")
                ))
            }
            (None, Some(b)) => {
                particle
                    .at_beta(b)
                    .map_err(|e| format!("{}: {e}", at(p, "beta")))?
                    .kinetic_energy_mev
            }
            (e, None) => {
                let e = e.unwrap_or(2.0);
                particle
                    .at_kinetic_energy(e)
                    .map_err(|err| format!("{}: {err}", at(p, "energy")))?
                    .kinetic_energy_mev
            }
        };
        let spread_deg = p.float("spread").unwrap_or(0.0);
        if !(0.0..=180.0).contains(&spread_deg) {
            return Err(format!(
                "{} must be within [0, 180] degrees, got {spread_deg}",
                at(p, "spread")
            ));
        }
        let particles = match p.int("particles") {
            None => {
                if surface {
                    200
                } else {
                    1000
                }
            }
            Some(n) if (1..=50_000_000).contains(&n) => n as u32,
            Some(n) => {
                return Err(format!(
                    "{} must be within [1, 5e7], got {n}",
                    at(p, "particles")
                ))
            }
        };
        let transport = choice(
            p,
            "transport",
            &[
                ("straight", Transport::Straight),
                ("randomwalk", Transport::RandomWalk),
            ],
        )?;
        let tracks =
            match p.get("tracks") {
                None => None,
                Some(_) if surface => {
                    return Err(format!(
                    "{}: a track file belongs to LightSource \"cherenkov\", not to an area light",
                    at(p, "tracks")
                ))
                }
                Some(_) => Some(super::track_file::named_path(p).ok_or_else(|| {
                    format!("{}: \"tracks\" must be a file name", at(p, "tracks"))
                })?),
            };
        let sampling = choice(
            p,
            "sampling",
            &[("yield", Sampling::Yield), ("paper", Sampling::Paper)],
        )?;
        let subluminal = match p.string("subluminal") {
            None if sampling == Sampling::Paper => Subluminal::Isotropic,
            None | Some("none") => Subluminal::None,
            Some("isotropic") => Subluminal::Isotropic,
            Some(other) => {
                return Err(format!(
                    "{}: unknown subluminal '{other}' (expected none or isotropic)",
                    at(p, "subluminal")
                ))
            }
        };
        let subluminal = if sampling == Sampling::Paper && subluminal == Subluminal::None {
            warnings.push(format!(
                "{}: paper sampling implies \"subluminal\" \"isotropic\"",
                at(p, "subluminal")
            ));
            Subluminal::Isotropic
        } else {
            subluminal
        };
        let direction = choice(
            p,
            "direction",
            &[
                ("cosine", SurfaceDirection::Cosine),
                ("uniform", SurfaceDirection::Uniform),
            ],
        )?;
        let scale = match p.float("scale") {
            None => 1.0,
            Some(s) if s >= 0.0 && s.is_finite() => s,
            Some(s) => return Err(format!("{} must be >= 0, got {s}", at(p, "scale"))),
        };
        let seed = p.int("seed").unwrap_or(0) as u64;
        if tracks.is_some() {
            let beam = [
                "particle",
                "mass",
                "charge",
                "energy",
                "beta",
                "from",
                "to",
                "spread",
                "particles",
                "transport",
                "seed",
            ];
            for q in p.0.iter().filter(|q| beam.contains(&q.name.as_str())) {
                warnings.push(format!(
                    "{}: cherenkov light: \"{}\" is not used with a track file",
                    q.loc, q.name
                ));
            }
        }
        let slowing = transport == Transport::RandomWalk || tracks.is_some();
        let sampling = if slowing && sampling == Sampling::Paper {
            warnings.push(format!(
                "{}: paper sampling assumes straight tracks; slowing tracks use yield sampling",
                at(p, "sampling")
            ));
            Sampling::Yield
        } else {
            sampling
        };
        let subluminal = if slowing && subluminal == Subluminal::Isotropic {
            // Isotropic light only comes by itself with paper sampling, already warned about.
            if p.get("subluminal").is_some() {
                warnings.push(format!(
                    "{}: slowing tracks emit nothing below threshold",
                    at(p, "subluminal")
                ));
            }
            Subluminal::None
        } else {
            subluminal
        };
        Ok(EmitterParams {
            particle,
            kinetic_energy_mev,
            from: vec3_or(p, "from", [0.0; 3]),
            to: vec3_or(p, "to", [0.0, 0.0, 1.0]),
            spread_deg,
            particles,
            rate_per_s: positive(p, "rate", 1e10)?,
            max_length: positive(p, "maxlength", 1e30)?.min(1e30),
            meters_per_unit: positive(p, "metersperunit", 1.0)?,
            subluminal,
            sampling,
            scale,
            seed,
            direction,
            transport,
            tracks,
        })
    }

    /// Speed of the particle in units of c.
    pub fn beta(&self) -> f64 {
        self.particle.beta_at(self.kinetic_energy_mev)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_scene::parse_str;

    fn params(text: &str) -> ParamList {
        let text = format!("WorldBegin\nLightSource \"cherenkov\" {text}\n");
        let scene = parse_str(&text, "test.pbrt", std::path::Path::new(".")).unwrap();
        match &scene.lights[0].kind {
            cherenkov_scene::LightKind::Cherenkov(p) => p.clone(),
            _ => unreachable!("a cherenkov light"),
        }
    }

    #[test]
    fn defaults_and_paper_mode() {
        let mut w = Vec::new();
        let e = EmitterParams::parse(&params(""), false, &mut w).unwrap();
        assert_eq!(e.particles, 1000);
        assert_eq!(e.kinetic_energy_mev, 2.0);
        assert_eq!(e.sampling, Sampling::Yield);
        assert_eq!(e.subluminal, Subluminal::None);
        let e =
            EmitterParams::parse(&params("\"string sampling\" \"paper\""), false, &mut w).unwrap();
        assert_eq!(e.subluminal, Subluminal::Isotropic);
        assert!(w.is_empty());
        let e = EmitterParams::parse(&params("\"float beta\" [ 0.9 ]"), false, &mut w).unwrap();
        assert!((e.beta() - 0.9).abs() < 1e-12);
    }

    #[test]
    fn bad_values_are_errors_and_unknown_names_warnings() {
        let mut w = Vec::new();
        for bad in [
            "\"string particle\" \"tachyon\"",
            "\"float energy\" [ -1 ]",
            "\"integer particles\" [ 0 ]",
            "\"float spread\" [ 200 ]",
            "\"string sampling\" \"magic\"",
            "\"float mass\" [ 100 ]",
        ] {
            assert!(
                EmitterParams::parse(&params(bad), false, &mut w).is_err(),
                "{bad}"
            );
        }
        EmitterParams::parse(&params("\"float colour\" [ 1 ]"), false, &mut w).unwrap();
        assert_eq!(w.len(), 1);
    }
}
