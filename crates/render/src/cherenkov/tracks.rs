//! Particle tracks, made once at scene build: M particles per emitter, seeded and deterministic, traced by
//! the physics crate's transport through the scene's media ([`super::media`]), stored compactly.
//!
//! A light with an energy spectrum (`"string spectrum"`, docs/cherenkov-light.md) draws each particle's
//! kinetic energy from it, from a stream of its own keyed by (seed, emitter, particle), so the energies
//! do not depend on the thread count and the directions are those of a light of one energy; a
//! particle below threshold is traced (or walked) like any other, emits nothing and counts in the rate.
//!
//! A track is cut into segments, one per medium crossed (straight transport keeps beta constant). The
//! segments of one light are grouped by medium and carry a cumulative length table, so that an emitted
//! photon picks its segment by one binary search, with no allocation.

use super::slowing::{walk_settings, SlowingTracks};
use super::substances::{SceneSubstances, Tracker};
use super::{CherenkovLightDesc, EnergySpectrumDesc, SurfaceDirection, Transport};
use cherenkov_core::math::{Frame, Vec2, Vec3};
use cherenkov_core::ray::offset_origin;
use cherenkov_core::rng::Pcg32;
use cherenkov_core::sampling::{
    sample_cosine_hemisphere, sample_uniform_cone, sample_uniform_hemisphere, sample_uniform_sphere,
};
use cherenkov_geometry::Geometry;
use cherenkov_physics::source_spectra::EnergySpectrum;
use cherenkov_physics::{transport, TrackSegment, TransportSettings};
use std::ops::Range;

/// A straight piece of track in one medium, in scene units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start point.
    pub start: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// Length.
    pub length: f32,
    /// Substance index (into [`SceneSubstances::indices`]).
    pub medium: u32,
    /// Time the particle reaches the start, ns after it left its origin (docs/transient.md).
    pub time_ns: f32,
}

/// Where particles start.
pub enum Source<'a> {
    /// A beam from a point into a cone of directions (world space).
    Beam {
        /// Origin.
        from: Vec3,
        /// Unit axis.
        axis: Vec3,
    },
    /// The surface of the primitives `prims`, leaving along the outward normal.
    Surface {
        /// The shape's primitives.
        prims: Range<u32>,
        /// The geometry to sample them on.
        geometry: &'a Geometry,
    },
}

/// All tracks of one light, segments grouped by medium.
#[derive(Clone, Debug, Default)]
pub struct TrackSet {
    /// Segments, those of one medium contiguous.
    pub segments: Vec<Segment>,
    /// `cumulative[i]`: total length of segments 0..=i, scene units.
    pub cumulative: Vec<f64>,
    /// Per medium present: (medium index, its range of segments, its total length in scene units).
    pub media: Vec<(u32, Range<u32>, f64)>,
    /// Tracks traced.
    pub tracks: u32,
    /// Total length, scene units.
    pub total_length: f64,
}

impl TrackSet {
    /// Groups `segments` by medium and tabulates their cumulative length.
    pub fn from_segments(mut segments: Vec<Segment>, tracks: u32) -> TrackSet {
        segments.retain(|s| s.length > 0.0 && s.length.is_finite());
        segments.sort_by_key(|s| s.medium);
        let mut cumulative = Vec::with_capacity(segments.len());
        let mut media: Vec<(u32, Range<u32>, f64)> = Vec::new();
        let mut sum = 0.0f64;
        for (i, s) in segments.iter().enumerate() {
            sum += s.length as f64;
            cumulative.push(sum);
            match media.last_mut() {
                Some(m) if m.0 == s.medium => {
                    m.1.end = i as u32 + 1;
                    m.2 += s.length as f64;
                }
                _ => media.push((s.medium, i as u32..i as u32 + 1, s.length as f64)),
            }
        }
        TrackSet {
            segments,
            cumulative,
            media,
            tracks,
            total_length: sum,
        }
    }

    /// The segment whose share of the cumulative length holds `target` (scene units from the start of
    /// the table), searched within `range`.
    #[inline]
    pub fn find(&self, range: Range<u32>, target: f64) -> usize {
        let (a, b) = (range.start as usize, range.end as usize);
        let i = a + self.cumulative[a..b].partition_point(|&c| c <= target);
        i.min(b.saturating_sub(1))
    }

    /// Total length before segment `i`.
    #[inline]
    pub fn before(&self, i: usize) -> f64 {
        if i == 0 {
            0.0
        } else {
            self.cumulative[i - 1]
        }
    }
}

/// The tabulated spectrum a light draws its particles' energies from; `None` for one energy (and for
/// a spectrum the physics crate cannot tabulate, which the scene crate's checks rule out).
pub fn energy_spectrum(params: &CherenkovLightDesc) -> Option<EnergySpectrum> {
    match params.spectrum {
        EnergySpectrumDesc::Mono => None,
        EnergySpectrumDesc::Beta {
            endpoint_mev,
            daughter_z,
            shape,
        } => {
            // Beta+ decay: the daughter repels the positron.
            let z = daughter_z * -params.particle.charge_e.signum();
            EnergySpectrum::beta(endpoint_mev, z, shape)
        }
        EnergySpectrumDesc::Compton { gamma_mev } => EnergySpectrum::compton(gamma_mev),
    }
}

/// The kinetic energy of particle `k` of an emitter keyed by `key`: drawn from `spectrum` by a stream
/// of its own, else the light's one energy.
pub fn particle_energy(
    params: &CherenkovLightDesc,
    spectrum: Option<&EnergySpectrum>,
    key: u64,
    k: u32,
) -> f64 {
    match spectrum {
        Some(spectrum) => {
            let mut rng = Pcg32::from_key(&[params.seed, key, k as u64, 0x454e_5247]);
            spectrum.sample(&mut || rng.next_f64())
        }
        None => params.kinetic_energy_mev,
    }
}

fn uniform2(rng: &mut Pcg32) -> Vec2 {
    Vec2::new(rng.next_f32(), rng.next_f32())
}

/// Traces the particles of one emitter; `key` distinguishes emitters in the random streams. Random-walk
/// transport, and straight tracks of a spectrum's many energies (each keeps its own beta), also give the
/// slowing tracks that emit.
pub fn trace(
    params: &CherenkovLightDesc,
    source: &Source,
    media: &SceneSubstances,
    geometry: &Geometry,
    key: u64,
) -> (TrackSet, Option<SlowingTracks>) {
    let cm_per_unit = params.meters_per_unit * 100.0;
    let max_length_cm = params.max_length * cm_per_unit;
    let nudge_cm = media.nudge as f64 * cm_per_unit;
    let spectrum = energy_spectrum(params);
    let mut slowing = (params.transport == Transport::RandomWalk || spectrum.is_some())
        .then(|| SlowingTracks::for_substances(media, cm_per_unit));
    let settings = if params.transport == Transport::RandomWalk {
        walk_settings(&params.particle, &media.indices, max_length_cm, nudge_cm)
    } else {
        let mut s = TransportSettings::straight(max_length_cm);
        s.boundary_nudge_cm = nudge_cm;
        s
    };
    let tracker = Tracker::new(media, geometry, cm_per_unit);
    // Area-weighted choice of the primitive a surface particle leaves from.
    let areas: Vec<f64> = match source {
        Source::Surface { prims, geometry } => {
            let mut acc = 0.0;
            prims
                .clone()
                .map(|p| {
                    acc += geometry.primitive_area(p) as f64;
                    acc
                })
                .collect()
        }
        Source::Beam { .. } => Vec::new(),
    };
    let cos_spread = params.spread_deg.to_radians().cos() as f32;
    let mut out = Vec::new();
    let mut segs: Vec<TrackSegment> = Vec::new();
    let mut walk_rng = cherenkov_physics::SplitMix64::new(params.seed ^ key);
    for k in 0..params.particles {
        let mut rng = Pcg32::from_key(&[params.seed, key, k as u64, 0x4348_4b56]);
        let (start, dir) = match source {
            Source::Beam { from, axis } => {
                let local = sample_uniform_cone(uniform2(&mut rng), cos_spread);
                (*from, Frame::from_normal(*axis).from_local(local))
            }
            Source::Surface { prims, geometry } => {
                let total = areas.last().copied().unwrap_or(0.0);
                if !(total > 0.0) {
                    break;
                }
                let target = rng.next_f64() * total;
                let j = areas.partition_point(|&c| c <= target).min(areas.len() - 1);
                let s = geometry.sample_area(prims.start + j as u32, uniform2(&mut rng));
                if !(s.pdf_area > 0.0) || s.n == Vec3::ZERO {
                    continue;
                }
                let u = uniform2(&mut rng);
                let local = match params.direction {
                    SurfaceDirection::Cosine => sample_cosine_hemisphere(u),
                    SurfaceDirection::Uniform => sample_uniform_hemisphere(u),
                    SurfaceDirection::Isotropic => sample_uniform_sphere(u),
                };
                let d = Frame::from_normal(s.n).from_local(local);
                // Half of the isotropic particles go into the shape: an opaque one absorbs them
                // where they start (they count in the rate and emit nothing).
                if d.dot(s.n) < 0.0 && media.absorbs_at(prims.start + j as u32) {
                    continue;
                }
                (offset_origin(s.p, s.n, d), d)
            }
        };
        tracker.reset();
        let start_cm = [
            start.x as f64 * cm_per_unit,
            start.y as f64 * cm_per_unit,
            start.z as f64 * cm_per_unit,
        ];
        let dir_d = [dir.x as f64, dir.y as f64, dir.z as f64];
        if transport(
            &params.particle,
            start_cm,
            dir_d,
            particle_energy(params, spectrum.as_ref(), key, k),
            &tracker,
            &settings,
            &mut walk_rng,
            &mut segs,
        )
        .is_err()
        {
            continue;
        }
        if let Some(slow) = slowing.as_mut() {
            slow.push_track(&segs, params.particle.charge_e);
        }
        for s in &segs {
            let inv = 1.0 / cm_per_unit;
            out.push(Segment {
                start: Vec3::new(
                    (s.start_cm[0] * inv) as f32,
                    (s.start_cm[1] * inv) as f32,
                    (s.start_cm[2] * inv) as f32,
                ),
                dir: Vec3::new(
                    s.direction[0] as f32,
                    s.direction[1] as f32,
                    s.direction[2] as f32,
                ),
                length: (s.length_cm * inv) as f32,
                medium: s.medium as u32,
                time_ns: s.time_start_ns as f32,
            });
        }
    }
    (TrackSet::from_segments(out, params.particles), slowing)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(medium: u32, length: f32) -> Segment {
        Segment {
            start: Vec3::ZERO,
            dir: Vec3::X,
            length,
            medium,
            time_ns: 0.0,
        }
    }

    #[test]
    fn segments_are_grouped_by_medium_with_cumulative_lengths() {
        let set = TrackSet::from_segments(
            vec![
                seg(2, 1.0),
                seg(1, 2.0),
                seg(2, 3.0),
                seg(0, 0.0),
                seg(1, 4.0),
            ],
            2,
        );
        assert_eq!(set.segments.len(), 4);
        assert_eq!(set.total_length, 10.0);
        assert_eq!(set.media.len(), 2);
        assert_eq!((set.media[0].0, set.media[0].2), (1, 6.0));
        assert_eq!((set.media[1].0, set.media[1].1.clone()), (2, 2..4));
        assert_eq!(set.cumulative, vec![2.0, 6.0, 7.0, 10.0]);
        // Within medium 2 (segments 2 and 3, lengths 1 and 3, starting at 6).
        assert_eq!(set.find(2..4, 6.5), 2);
        assert_eq!(set.find(2..4, 7.5), 3);
        assert_eq!(set.find(2..4, 10.0), 3);
        assert_eq!(set.find(0..4, 0.0), 0);
        assert_eq!(set.before(2), 6.0);
    }
}
