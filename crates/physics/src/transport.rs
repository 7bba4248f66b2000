//! Stepping a charged particle through media supplied by the caller, producing track segments.
//!
//! The caller describes the world through [`MediumLookup`]: which medium is at a point and how far it is
//! to the next boundary along a ray. Two modes:
//!
//! - [`TransportMode::Straight`]: constant beta on a straight line (the paper), one segment per medium
//!   crossed, until the maximum length or the edge of the world.
//! - [`TransportMode::RandomWalk`]: continuous energy loss from the total stopping power, a Highland
//!   deflection after every step, and steps limited so that beta falls by at most `max_beta_change`
//!   (Geant4's 10 %), the kinetic energy by at most `max_energy_loss_fraction`, and no step crosses a
//!   boundary. A step limited by energy loss has its length integrated exactly from 1/S; a step cut by a
//!   boundary or the length limit gets its final energy by Runge-Kutta. The walk ends at the cutoff energy.
//!
//! Boundaries: a step ends exactly on a boundary; the next medium is looked up a small `boundary_nudge_cm`
//! beyond it along the direction, so the lookup never has to decide which side a boundary point is on.
//! Lengths are in cm, times in ns.

use crate::constants::SPEED_OF_LIGHT_CM_PER_NS;
use crate::material::Material;
use crate::particle::Particle;
use crate::quadrature::gauss_legendre_8;
use crate::rng::UniformSource;
use crate::scattering::{deflect, highland_theta0_rad};
use crate::stopping_power::{kinetic_energy_after_mev, total_mev_per_cm};
use crate::vector::{add_scaled, normalize, Vec3};

/// The world as the particle sees it, supplied by the caller.
pub trait MediumLookup {
    /// The medium at `point_cm` as an index the caller understands, or `None` outside the world (the track
    /// ends there).
    fn medium_at(&self, point_cm: Vec3) -> Option<usize>;
    /// The distance in cm from `point_cm` along the unit `direction` to the next boundary between media,
    /// `f64::INFINITY` if there is none.
    fn distance_to_boundary_cm(&self, point_cm: Vec3, direction: Vec3) -> f64;
    /// The energy-loss properties of medium `medium` (only called in random-walk mode).
    fn material(&self, medium: usize) -> &Material;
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
    /// Random walk: the largest relative fall of beta in one step.
    pub max_beta_change: f64,
    /// Random walk: the largest fraction of the kinetic energy lost in one step.
    pub max_energy_loss_fraction: f64,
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

    /// Random-walk transport down to `cutoff_kinetic_energy_mev`, with Geant4-like step limits.
    pub fn random_walk(cutoff_kinetic_energy_mev: f64) -> TransportSettings {
        TransportSettings {
            mode: TransportMode::RandomWalk,
            max_length_cm: 1e30,
            cutoff_kinetic_energy_mev,
            max_beta_change: 0.1,
            max_energy_loss_fraction: 0.2,
            scatter: true,
            boundary_nudge_cm: 1e-7,
            max_segments: 100_000,
        }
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
    lookup: &impl MediumLookup,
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
            return Ok(TrackEnd::LeftWorld);
        };
        let to_boundary = nudge + lookup.distance_to_boundary_cm(probe, dir).max(0.0);
        let (length, t_end) = if walk {
            walk_step(
                particle,
                lookup.material(medium),
                t,
                beta,
                to_boundary.min(left),
                settings,
            )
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
        if walk && settings.scatter && length > 0.0 {
            let mid = particle
                .at_kinetic_energy(0.5 * (t + t_end))
                .map_err(|_| TransportError::BadEnergy)?;
            let x0 = lookup.material(medium).radiation_length_cm();
            let theta0 =
                highland_theta0_rad(mid.momentum_mev, mid.beta, particle.charge_e, length, x0);
            let (a, b) = (rng.uniform(), rng.uniform());
            dir = deflect(dir, theta0, a, b);
        }
        t = t_end;
        beta = beta_end;
    }
}

/// One random-walk step from kinetic energy `t` (speed `beta`), at most `max_length` long: its length and
/// the kinetic energy at its end.
fn walk_step(
    particle: &Particle,
    material: &Material,
    t: f64,
    beta: f64,
    max_length: f64,
    s: &TransportSettings,
) -> (f64, f64) {
    let cutoff = s.cutoff_kinetic_energy_mev.max(0.0);
    let beta_floor = beta * (1.0 - s.max_beta_change.clamp(1e-6, 1.0));
    let t_beta = particle
        .at_beta(beta_floor)
        .map_or(0.0, |k| k.kinetic_energy_mev);
    let t_frac = t * (1.0 - s.max_energy_loss_fraction.clamp(1e-6, 1.0));
    let t_target = t_beta.max(t_frac).max(cutoff);
    // Path to lose (t - t_target) exactly: the integral of dT / S(T).
    let mut inv_s = |e: f64| 1.0 / total_mev_per_cm(material, particle, e);
    let energy_limited = gauss_legendre_8(&mut inv_s, t_target, t);
    if energy_limited <= max_length {
        (energy_limited, t_target)
    } else {
        (
            max_length,
            kinetic_energy_after_mev(material, particle, t, max_length),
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

    impl MediumLookup for Slabs {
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
        for s in &segs {
            assert!(s.beta_end >= 0.9 * s.beta_start * (1.0 - 1e-9));
            assert!(s.kinetic_energy_end_mev >= 0.8 * s.kinetic_energy_start_mev * (1.0 - 1e-9));
            // No segment straddles z = 10.
            let (a, b) = (s.start_cm[2], s.end_cm()[2]);
            assert!(!(a < 10.0 - 1e-6 && b > 10.0 + 1e-6));
        }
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
