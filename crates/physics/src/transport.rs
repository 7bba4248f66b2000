//! Stepping a charged particle through media supplied by the caller, producing track segments.
//!
//! The caller describes the world through [`SubstanceLookup`]: which medium is at a point and how far it is
//! to the next boundary along a ray. Two modes:
//!
//! - [`TransportMode::Straight`]: constant beta on a straight line (the paper), one segment per medium
//!   crossed, until the maximum length or the edge of the world.
//! - [`TransportMode::RandomWalk`]: continuous energy loss from the total stopping power and a Highland
//!   deflection after every step, down to the cutoff energy. Steps are limited as Geant4 limits those of
//!   electrons (docs/track-files.md, "Random-walk transport"):
//!   - the energy-loss step function of `G4VEnergyLossProcess`: with R the CSDA range, a step is at most
//!     `range_fraction` R + `final_range_cm` (1 - `range_fraction`) (2 - `final_range_cm` / R) while
//!     R > `final_range_cm`, and R below it;
//!   - the range factor of Urban's multiple-scattering model (`G4UrbanMsc`, "UseSafety"): at most
//!     `msc_range_factor` times the range the particle had when it entered its current medium;
//!   - Geant4's Cherenkov limit (`G4Cerenkov`): beta falls by at most `max_beta_change` in a step;
//!   - a floor: no step is shorter than `min_step_x0` radiation lengths (Highland's formula holds from
//!     1e-3 X0), unless a boundary, the length limit or the cutoff energy comes first;
//!   - no step crosses a boundary.
//!
//!   A step that ends at an energy (the beta limit, the cutoff) has its length integrated from 1/S; any
//!   other gets its final energy by Runge-Kutta. Deflections use the increment of Highland's variance at
//!   the thickness accumulated along the track ([`crate::scattering::highland_theta0_step_rad`]), so the
//!   spread of a walk converges as the steps shrink.
//!
//! Boundaries: a step ends exactly on a boundary; the next medium is looked up a small `boundary_nudge_cm`
//! beyond it along the direction, so the lookup never has to decide which side a boundary point is on.
//! Lengths are in cm, times in ns.

use crate::constants::SPEED_OF_LIGHT_CM_PER_NS;
use crate::csda::range_cm;
use crate::material::Material;
use crate::particle::Particle;
use crate::quadrature::gauss_legendre_8;
use crate::rng::UniformSource;
use crate::scattering::{deflect, highland_theta0_step_rad};
use crate::stopping_power::{kinetic_energy_after_mev, total_mev_per_cm};
use crate::vector::{add_scaled, normalize, Vec3};

/// The world as the particle sees it, supplied by the caller.
pub trait SubstanceLookup {
    /// The medium at `point_cm` as an index the caller understands, or `None` outside the world (the track
    /// ends there).
    fn medium_at(&self, point_cm: Vec3) -> Option<usize>;
    /// The distance in cm from `point_cm` along the unit `direction` to the next boundary between media,
    /// `f64::INFINITY` if there is none.
    fn distance_to_boundary_cm(&self, point_cm: Vec3, direction: Vec3) -> f64;
    /// The energy-loss properties of medium `medium` (only called in random-walk mode).
    fn material(&self, medium: usize) -> &Material;
    /// Whether the world ended the track by absorbing the particle (an opaque surface) rather than by
    /// its edge; asked after [`SubstanceLookup::medium_at`] returned `None`. By default never.
    fn absorbed(&self) -> bool {
        false
    }
}

/// How the particle moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    /// Constant beta, straight line.
    Straight,
    /// Continuous energy loss and Highland deflections.
    RandomWalk,
}

/// Limits and choices of a transport.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransportSettings {
    /// Straight or random walk.
    pub mode: TransportMode,
    /// The longest track, cm.
    pub max_length_cm: f64,
    /// Random walk: the walk ends when the kinetic energy reaches this, MeV.
    pub cutoff_kinetic_energy_mev: f64,
    /// Random walk: the largest relative fall of beta in one step (Geant4's Cherenkov step limit).
    pub max_beta_change: f64,
    /// Random walk: the fraction of the CSDA range a step may take while the range exceeds
    /// `final_range_cm` (Geant4's dRoverRange).
    pub range_fraction: f64,
    /// Random walk: the range below which a step may take all of it (Geant4's finalRange), cm.
    pub final_range_cm: f64,
    /// Random walk: the largest step as a fraction of the range on entering the current medium (the
    /// range factor of Geant4's Urban multiple-scattering model).
    pub msc_range_factor: f64,
    /// Random walk: the shortest step in radiation lengths, unless a boundary, the length limit or the
    /// cutoff energy ends it first.
    pub min_step_x0: f64,
    /// Whether random-walk steps deflect the particle (Highland); off gives a straight slowing-down track.
    pub scatter: bool,
    /// How far beyond a boundary the next medium is looked up, cm.
    pub boundary_nudge_cm: f64,
    /// The most segments a track may have.
    pub max_segments: usize,
}

impl TransportSettings {
    /// Straight transport up to `max_length_cm`.
    pub fn straight(max_length_cm: f64) -> TransportSettings {
        TransportSettings {
            mode: TransportMode::Straight,
            max_length_cm,
            ..Self::random_walk(0.0)
        }
    }

    /// Random-walk transport down to `cutoff_kinetic_energy_mev`, with Geant4's step limits for
    /// electrons: dRoverRange 0.2 and finalRange 0.1 mm (the energy-loss step function of Geant4's
    /// accurate electromagnetic physics), a multiple-scattering range factor of 0.04 (Urban's default), a
    /// beta change of at most 10 % (`G4Cerenkov`) and a floor of 1e-3 radiation lengths (where Highland's
    /// formula starts to hold).
    pub fn random_walk(cutoff_kinetic_energy_mev: f64) -> TransportSettings {
        TransportSettings {
            mode: TransportMode::RandomWalk,
            max_length_cm: 1e30,
            cutoff_kinetic_energy_mev,
            max_beta_change: 0.1,
            range_fraction: 0.2,
            final_range_cm: 0.01,
            msc_range_factor: 0.04,
            min_step_x0: 1e-3,
            scatter: true,
            boundary_nudge_cm: 1e-7,
            max_segments: 100_000,
        }
    }

    /// These settings with every random-walk step limit (range fraction, final range, range factor, beta
    /// change and floor) multiplied by `factor`: `0.5` halves the steps, for convergence studies.
    pub fn with_step_scale(mut self, factor: f64) -> TransportSettings {
        self.range_fraction *= factor;
        self.final_range_cm *= factor;
        self.msc_range_factor *= factor;
        self.max_beta_change *= factor;
        self.min_step_x0 *= factor;
        self
    }
}

/// A straight piece of a track inside one medium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackSegment {
    /// Where the segment starts, cm.
    pub start_cm: Vec3,
    /// Its unit direction.
    pub direction: Vec3,
    /// Its length, cm.
    pub length_cm: f64,
    /// The medium it lies in (the lookup's index).
    pub medium: usize,
    /// beta at the start.
    pub beta_start: f64,
    /// beta at the end.
    pub beta_end: f64,
    /// Kinetic energy at the start, MeV.
    pub kinetic_energy_start_mev: f64,
    /// Kinetic energy at the end, MeV.
    pub kinetic_energy_end_mev: f64,
    /// Time at the start, ns after the particle left its origin.
    pub time_start_ns: f64,
}

impl TrackSegment {
    /// The point where the segment ends, cm.
    pub fn end_cm(&self) -> Vec3 {
        add_scaled(self.start_cm, self.direction, self.length_cm)
    }

    /// The mean number of photons over a band emitted along the segment, given dN/dx at beta_start and
    /// beta_end (photons per cm): their mean times the length, as Geant4 does.
    pub fn mean_photons(&self, photons_per_cm_start: f64, photons_per_cm_end: f64) -> f64 {
        0.5 * (photons_per_cm_start + photons_per_cm_end) * self.length_cm
    }

    /// An emission point as a fraction of the length in [0, 1], drawn from the density that runs linearly
    /// from `yield_start` to `yield_end` (both >= 0, not both 0), with its pdf per unit fraction; uniform
    /// for equal yields.
    pub fn sample_fraction(yield_start: f64, yield_end: f64, xi: f64) -> (f64, f64) {
        let (a, b) = (yield_start.max(0.0), yield_end.max(0.0));
        let mean = 0.5 * (a + b);
        if mean <= 0.0 {
            return (xi.clamp(0.0, 1.0), 1.0);
        }
        // Solve (a t + (b - a) t^2 / 2) / mean = xi in the form without cancellation.
        let c = xi.clamp(0.0, 1.0) * mean;
        let d = b - a;
        let denom = a + (a * a + 2.0 * d * c).max(0.0).sqrt();
        let t = if denom > 0.0 {
            (2.0 * c / denom).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (t, (a + d * t) / mean)
    }
}

/// Why a track ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrackEnd {
    /// It reached the maximum length.
    MaxLength,
    /// It left the world (the lookup returned no medium).
    LeftWorld,
    /// Random walk: it slowed to the cutoff energy.
    Stopped,
    /// The world absorbed it ([`SubstanceLookup::absorbed`]).
    Absorbed,
    /// It reached the segment limit.
    SegmentLimit,
}

/// Why a transport could not start.
#[derive(Clone, Debug, PartialEq)]
pub enum TransportError {
    /// The start direction is zero or not finite.
    BadDirection,
    /// The kinetic energy is negative or not finite.
    BadEnergy,
    /// The maximum length is not positive and finite.
    BadLength,
}

impl std::fmt::Display for TransportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::BadDirection => "the particle direction must be a non-zero finite vector",
            Self::BadEnergy => "the kinetic energy must be zero or more MeV",
            Self::BadLength => "the maximum track length must be positive and finite",
        })
    }
}

impl std::error::Error for TransportError {}

/// Transports `particle` from `start_cm` along `direction` at `kinetic_energy_mev`, appending segments to
/// `segments` (cleared first), and says why the track ended. `rng` is used in random-walk mode only.
#[allow(clippy::too_many_arguments)]
pub fn transport(
    particle: &Particle,
    start_cm: Vec3,
    direction: Vec3,
    kinetic_energy_mev: f64,
    lookup: &impl SubstanceLookup,
    settings: &TransportSettings,
    rng: &mut impl UniformSource,
    segments: &mut Vec<TrackSegment>,
) -> Result<TrackEnd, TransportError> {
    segments.clear();
    let mut dir = normalize(direction).ok_or(TransportError::BadDirection)?;
    let k0 = particle
        .at_kinetic_energy(kinetic_energy_mev)
        .map_err(|_| TransportError::BadEnergy)?;
    if !(settings.max_length_cm > 0.0 && settings.max_length_cm.is_finite()) {
        return Err(TransportError::BadLength);
    }
    let mut p = start_cm;
    let mut t = k0.kinetic_energy_mev;
    let mut beta = k0.beta;
    let mut time_ns = 0.0;
    let mut travelled = 0.0;
    let walk = settings.mode == TransportMode::RandomWalk;
    // Random walk: the medium the range below was computed in, the CSDA range left and the range on
    // entering that medium, cm; the radiation lengths crossed so far and those the deflections so far
    // stand for; the next step as planned at the end of the last one (medium, length, final energy).
    let mut range_medium = usize::MAX;
    let (mut range_left, mut range_entry) = (0.0, 0.0);
    let (mut crossed_x0, mut deflected_x0) = (0.0, 0.0);
    let mut plan: Option<(usize, f64, f64)> = None;
    loop {
        if walk && t <= settings.cutoff_kinetic_energy_mev {
            return Ok(TrackEnd::Stopped);
        }
        let left = settings.max_length_cm - travelled;
        if left <= 0.0 {
            return Ok(TrackEnd::MaxLength);
        }
        if segments.len() >= settings.max_segments {
            return Ok(TrackEnd::SegmentLimit);
        }
        let nudge = settings.boundary_nudge_cm;
        let probe = add_scaled(p, dir, nudge);
        let Some(medium) = lookup.medium_at(probe) else {
            return Ok(if lookup.absorbed() {
                TrackEnd::Absorbed
            } else {
                TrackEnd::LeftWorld
            });
        };
        let mut planned = (0.0, t);
        if walk {
            let material = lookup.material(medium);
            if medium != range_medium {
                range_medium = medium;
                range_entry = range_cm(material, particle, t);
                range_left = range_entry;
            }
            planned = match plan {
                Some((m, length, t_end)) if m == medium => (length, t_end),
                _ => walk_step(
                    particle,
                    material,
                    t,
                    beta,
                    range_left,
                    range_entry,
                    settings,
                ),
            };
            if segments.is_empty() && settings.scatter {
                // The direction along a step is the particle's mean direction over it: before the
                // first step, the deflection of its first half.
                let target = 0.5 * planned.0 / material.radiation_length_cm();
                dir = scatter(particle, t, 0.0, target, dir, rng)?;
                deflected_x0 = target;
            }
        }
        let to_boundary = nudge + lookup.distance_to_boundary_cm(probe, dir).max(0.0);
        let (length, t_end) = if walk {
            let max_length = to_boundary.min(left);
            let step = if planned.0 <= max_length {
                planned
            } else {
                let material = lookup.material(medium);
                (
                    max_length,
                    kinetic_energy_after_mev(material, particle, t, max_length),
                )
            };
            range_left -= step.0;
            step
        } else {
            (to_boundary.min(left), t)
        };
        let beta_end = if walk { particle.beta_at(t_end) } else { beta };
        segments.push(TrackSegment {
            start_cm: p,
            direction: dir,
            length_cm: length,
            medium,
            beta_start: beta,
            beta_end,
            kinetic_energy_start_mev: t,
            kinetic_energy_end_mev: t_end,
            time_start_ns: time_ns,
        });
        // Time by the trapezoid rule in 1/beta.
        let inv_beta = 0.5 * (1.0 / beta + 1.0 / beta_end.max(1e-6));
        time_ns += length * inv_beta / SPEED_OF_LIGHT_CM_PER_NS;
        travelled += length;
        p = add_scaled(p, dir, length);
        plan = None;
        if walk && t_end > settings.cutoff_kinetic_energy_mev {
            let material = lookup.material(medium);
            let next = walk_step(
                particle,
                material,
                t_end,
                beta_end,
                range_left,
                range_entry,
                settings,
            );
            plan = Some((medium, next.0, next.1));
            if settings.scatter {
                // From the middle of this step to the middle of the next as planned (a boundary or the
                // length limit may cut the next one short; the thickness the deflections stand for is
                // kept, so the total stays Highland's for the path).
                crossed_x0 += length / material.radiation_length_cm();
                let target =
                    (crossed_x0 + 0.5 * next.0 / material.radiation_length_cm()).max(deflected_x0);
                dir = scatter(particle, t_end, deflected_x0, target, dir, rng)?;
                deflected_x0 = target;
            }
        }
        t = t_end;
        beta = beta_end;
    }
}

/// `dir` deflected at kinetic energy `t` for the radiation lengths from `from_x0` to `to_x0` of the track.
fn scatter(
    particle: &Particle,
    t: f64,
    from_x0: f64,
    to_x0: f64,
    dir: Vec3,
    rng: &mut impl UniformSource,
) -> Result<Vec3, TransportError> {
    let k = particle
        .at_kinetic_energy(t)
        .map_err(|_| TransportError::BadEnergy)?;
    let theta0 = highland_theta0_step_rad(
        k.momentum_mev,
        k.beta,
        particle.charge_e,
        from_x0,
        to_x0 - from_x0,
    );
    let (a, b) = (rng.uniform(), rng.uniform());
    Ok(deflect(dir, theta0, a, b))
}

/// The longest step the range limits allow with `range_left` cm of CSDA range left and `range_entry` cm
/// on entering the medium: Geant4's energy-loss step function and Urban's range factor, at least the
/// floor in radiation lengths.
fn step_limit_cm(
    material: &Material,
    range_left: f64,
    range_entry: f64,
    s: &TransportSettings,
) -> f64 {
    let f = s.range_fraction.clamp(1e-6, 1.0);
    let r = range_left.max(0.0);
    let fin = s.final_range_cm.max(0.0);
    let energy_loss = if r > fin {
        f * r + fin * (1.0 - f) * (2.0 - fin / r)
    } else {
        r
    };
    let msc = s.msc_range_factor.max(0.0) * range_entry;
    let floor = s.min_step_x0.max(0.0) * material.radiation_length_cm();
    energy_loss.min(msc).max(floor)
}

/// The random-walk step from kinetic energy `t` (speed `beta`) that the step limits allow, before
/// boundaries and the length limit: its length and the kinetic energy at its end.
fn walk_step(
    particle: &Particle,
    material: &Material,
    t: f64,
    beta: f64,
    range_left: f64,
    range_entry: f64,
    s: &TransportSettings,
) -> (f64, f64) {
    let cutoff = s.cutoff_kinetic_energy_mev.max(0.0);
    let beta_floor = beta * (1.0 - s.max_beta_change.clamp(1e-6, 1.0));
    let t_beta = particle
        .at_beta(beta_floor)
        .map_or(0.0, |k| k.kinetic_energy_mev);
    let t_target = t_beta.max(cutoff);
    // Path to lose (t - t_target) exactly: the integral of dT / S(T).
    let mut inv_s = |e: f64| 1.0 / total_mev_per_cm(material, particle, e);
    let energy_limited = gauss_legendre_8(&mut inv_s, t_target, t);
    let limit = step_limit_cm(material, range_left, range_entry, s);
    if energy_limited <= limit {
        (energy_limited, t_target)
    } else {
        (
            limit,
            kinetic_energy_after_mev(material, particle, t, limit),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// Water for z < 10 cm, glass beyond, nothing past z = 20 cm.
    struct Slabs {
        materials: [Material; 2],
    }

    impl SubstanceLookup for Slabs {
        fn medium_at(&self, p: Vec3) -> Option<usize> {
            match p[2] {
                z if z < 10.0 => Some(0),
                z if z < 20.0 => Some(1),
                _ => None,
            }
        }
        fn distance_to_boundary_cm(&self, p: Vec3, d: Vec3) -> f64 {
            let planes = [10.0, 20.0];
            planes
                .iter()
                .map(|&z| (z - p[2]) / d[2])
                .filter(|&s| s > 0.0)
                .fold(f64::INFINITY, f64::min)
        }
        fn material(&self, m: usize) -> &Material {
            &self.materials[m]
        }
    }

    fn slabs() -> Slabs {
        Slabs {
            materials: [
                Material::named("water").unwrap(),
                Material::named("glass-BK7").unwrap(),
            ],
        }
    }

    #[test]
    fn straight_track_splits_at_boundaries() {
        let mut segs = Vec::new();
        let mut rng = SplitMix64::new(1);
        let set = TransportSettings::straight(100.0);
        let end = transport(
            &Particle::MUON,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            1000.0,
            &slabs(),
            &set,
            &mut rng,
            &mut segs,
        )
        .unwrap();
        assert_eq!(end, TrackEnd::LeftWorld);
        assert_eq!(segs.len(), 2);
        assert!((segs[0].length_cm - 10.0).abs() < 1e-9 && (segs[1].length_cm - 10.0).abs() < 1e-9);
        assert_eq!((segs[0].medium, segs[1].medium), (0, 1));
        assert_eq!(segs[0].beta_start, segs[1].beta_end);
        let expect_ns = 10.0 / (segs[0].beta_start * SPEED_OF_LIGHT_CM_PER_NS);
        assert!((segs[1].time_start_ns - expect_ns).abs() < 1e-9);
        let short = TransportSettings::straight(4.0);
        assert_eq!(
            transport(
                &Particle::MUON,
                [0.0; 3],
                [0.0, 0.0, 1.0],
                1000.0,
                &slabs(),
                &short,
                &mut rng,
                &mut segs
            )
            .unwrap(),
            TrackEnd::MaxLength
        );
        assert!((segs[0].length_cm - 4.0).abs() < 1e-12);
    }

    #[test]
    fn random_walk_respects_step_limits_and_boundaries() {
        let mut segs = Vec::new();
        let mut rng = SplitMix64::new(2);
        let set = TransportSettings::random_walk(0.01);
        let end = transport(
            &Particle::ELECTRON,
            [0.0, 0.0, 9.8],
            [0.0, 0.0, 1.0],
            5.0,
            &slabs(),
            &set,
            &mut rng,
            &mut segs,
        )
        .unwrap();
        assert_eq!(end, TrackEnd::Stopped);
        let w = slabs();
        let mut entry_range = 0.0;
        for (i, s) in segs.iter().enumerate() {
            let material = &w.materials[s.medium];
            if i == 0 || segs[i - 1].medium != s.medium {
                entry_range = range_cm(material, &Particle::ELECTRON, s.kinetic_energy_start_mev);
            }
            assert!(s.beta_end >= 0.9 * s.beta_start * (1.0 - 1e-9));
            // At most 4 % of the range on entering the medium, or the floor of 1e-3 X0.
            let floor = 1e-3 * material.radiation_length_cm();
            assert!(
                s.length_cm <= (0.04 * entry_range).max(floor) * (1.0 + 1e-9),
                "{i}: {} cm, range {entry_range} cm",
                s.length_cm
            );
            // Shorter than the floor only where a boundary, the beta limit or the cutoff ends the step.
            let (a, b) = (s.start_cm[2], s.end_cm()[2]);
            let on_boundary = (b - 10.0).abs() < 1e-6;
            let energy_limited = s.beta_end <= 0.9 * s.beta_start * (1.0 + 1e-9)
                || s.kinetic_energy_end_mev <= 0.01 * (1.0 + 1e-9);
            assert!(s.length_cm >= floor * (1.0 - 1e-9) || on_boundary || energy_limited);
            // No segment straddles z = 10.
            assert!(!(a < 10.0 - 1e-6 && b > 10.0 + 1e-6));
            assert!(!(b < 10.0 - 1e-6 && a > 10.0 + 1e-6));
        }
        // About 25 steps of 4 % of the range at least, where 20 % energy-loss steps took 15.
        assert!(segs.len() > 25, "{}", segs.len());
        assert!(segs.iter().any(|s| s.medium == 1));
    }

    #[test]
    fn linear_emission_density_inverts_its_cdf() {
        for (a, b) in [(1.0, 1.0), (3.0, 1.0), (0.0, 2.0), (2.0, 0.0)] {
            for xi in [0.0, 0.2, 0.5, 0.9, 1.0] {
                let (t, pdf) = TrackSegment::sample_fraction(a, b, xi);
                let mean = 0.5 * (a + b);
                let cdf = (a * t + 0.5 * (b - a) * t * t) / mean;
                assert!((cdf - xi).abs() < 1e-12, "{a} {b} {xi}");
                assert!((pdf - (a + (b - a) * t) / mean).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let mut segs = Vec::new();
        let mut rng = SplitMix64::new(3);
        let set = TransportSettings::straight(1.0);
        let w = slabs();
        assert_eq!(
            transport(
                &Particle::ELECTRON,
                [0.0; 3],
                [0.0; 3],
                1.0,
                &w,
                &set,
                &mut rng,
                &mut segs
            ),
            Err(TransportError::BadDirection)
        );
        assert_eq!(
            transport(
                &Particle::ELECTRON,
                [0.0; 3],
                [0.0, 0.0, 1.0],
                -1.0,
                &w,
                &set,
                &mut rng,
                &mut segs
            ),
            Err(TransportError::BadEnergy)
        );
        let inf = TransportSettings::straight(f64::INFINITY);
        assert_eq!(
            transport(
                &Particle::ELECTRON,
                [0.0; 3],
                [0.0, 0.0, 1.0],
                1.0,
                &w,
                &inf,
                &mut rng,
                &mut segs
            ),
            Err(TransportError::BadLength)
        );
    }
}
