//! Emission along tracks whose particles slow down (random-walk transport, tracks from files): beta
//! changes along every segment, so the yield and the cone angle change along it.
//!
//! ```text
//! LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ] "string transport" "randomwalk"
//! ```
//! On a segment from beta_0 to beta_1 the photons of wavelength lambda are emitted with a density along
//! it that runs linearly between the Frank-Tamm yields d2N/(dx dlambda) at its two ends, as Geant4's
//! `G4Cerenkov` does; where beta crosses the threshold 1/n(lambda) inside the segment the density runs
//! linearly down to zero at the crossing (beta taken linear along the segment) and is zero beyond it, so
//! no photon leaves from below threshold. The cone angle is that of the local beta at the emission point,
//! cos theta = 1/(beta n(lambda)).
//!
//! Sampling a photon of wavelength lambda: a segment in proportion to its band photons (the mean of the
//! band yields at its ends times its length, a table built once and independent of lambda), a point from
//! the linear density at lambda, a direction on the local cone. The photon carries the segment's photons
//! per nm at lambda divided by the probability of the segment, so the estimate of the emitted light is
//! unbiased at every wavelength.

use super::tracks::Segment;
use cherenkov_core::math::{Frame, Vec2, Vec3, PI};
use cherenkov_physics::{
    frank_tamm, Band, Particle, RefractiveIndex, TrackSegment, TransportSettings,
};

/// A segment of a slowing track in scene units, with beta at both ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlowSegment {
    /// Start point.
    pub start: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// Length, scene units.
    pub length: f32,
    /// Substance index (into the light's indices).
    pub medium: u32,
    /// Charge of the particle, elementary charges.
    pub charge_e: f64,
    /// beta at the start.
    pub beta_start: f64,
    /// beta at the end.
    pub beta_end: f64,
    /// Time the particle reaches the start, ns (docs/transient.md).
    pub time_ns: f64,
    /// How the particle scatters along the segment (the emission's cone axis, [`Scatter`]).
    pub scatter: Scatter,
}

/// How the particle scatters along a segment: the physics crate's `cone_spread::StepBridge` in
/// scene units. The cone's axis runs from the previous step's direction to the next one's through
/// the segment's own at its middle, spread by a Brownian bridge of the widths of the deflections
/// between the steps' middles (docs/cherenkov-light.md, "The spread of a step's cone"). Zero widths
/// and the segment's own direction as both neighbours: a sharp cone about the segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scatter {
    /// The previous step's direction (unit).
    pub prev_dir: Vec3,
    /// The previous step's length, scene units.
    pub prev_len: f32,
    /// The next step's direction (unit).
    pub next_dir: Vec3,
    /// The next step's length, scene units.
    pub next_len: f32,
    /// Projected width of the deflection from the previous step's middle to this one's, radians.
    pub width_in: f32,
    /// From this step's middle to the next one's.
    pub width_out: f32,
}

impl Scatter {
    /// No scattering: the axis is the segment's direction.
    pub const NONE: Scatter = Scatter {
        prev_dir: Vec3::ZERO,
        prev_len: 0.0,
        next_dir: Vec3::ZERO,
        next_len: 0.0,
        width_in: 0.0,
        width_out: 0.0,
    };

    /// True if the cone's axis is the segment's direction everywhere.
    pub fn is_sharp(&self) -> bool {
        self.prev_dir == Vec3::ZERO
    }

    /// The bridge of a segment of direction `dir` and length `length` (f64, scene units).
    pub fn bridge(&self, dir: Vec3, length: f32) -> cherenkov_physics::cone_spread::StepBridge {
        use cherenkov_physics::cone_spread::StepBridge;
        let v = |a: Vec3| [a.x as f64, a.y as f64, a.z as f64];
        if self.is_sharp() {
            return StepBridge::sharp(v(dir), length as f64);
        }
        StepBridge {
            dir: v(dir),
            length: length as f64,
            prev: (v(self.prev_dir), self.prev_len as f64),
            next: (v(self.next_dir), self.next_len as f64),
            width_in: self.width_in as f64,
            width_out: self.width_out as f64,
        }
    }

    /// The largest angle between the cone's axis and `dir` (the physics crate's
    /// `cone_spread::max_deviation_rad`), zero for a sharp cone.
    pub fn max_deviation(&self, dir: Vec3, length: f32) -> f64 {
        if self.is_sharp() {
            return 0.0;
        }
        cherenkov_physics::cone_spread::max_deviation_rad(&self.bridge(dir, length))
    }
}

/// Where along a segment light of one wavelength leaves and how much: the density runs linearly from
/// `yield_from` at fraction `from` to `yield_to` at fraction `to` (photons per cm per nm) and is zero
/// outside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emission {
    /// Start of the emitting part, as a fraction of the segment.
    pub from: f64,
    /// End of the emitting part.
    pub to: f64,
    /// d2N/(dx dlambda) at `from`, photons per cm per nm.
    pub yield_from: f64,
    /// d2N/(dx dlambda) at `to`.
    pub yield_to: f64,
}

/// One emitted photon: where, which way, and its weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlowPhoton {
    /// Emission point, scene units.
    pub origin: Vec3,
    /// Unit direction.
    pub direction: Vec3,
    /// cos of the angle to the particle's direction.
    pub cos_theta: f32,
    /// beta at the emission point.
    pub beta: f64,
    /// Photons per nm of all tracks that this sample stands for (the segment's photons per nm at the
    /// wavelength over the probability of choosing it).
    pub photons_per_nm: f64,
    /// Index of the segment it was emitted from (into [`SlowingTracks::segments`]).
    pub segment: usize,
}

/// Random-walk settings for `particle` in a scene whose media have `indices`: Geant4's step limits, the
/// walk ending at the threshold of the largest index over 360-830 nm (below it no medium emits), tracks
/// at most `max_length_cm` long, boundaries looked up `nudge_cm` beyond.
pub fn walk_settings(
    particle: &Particle,
    indices: &[RefractiveIndex],
    max_length_cm: f64,
    nudge_cm: f64,
) -> TransportSettings {
    let band = Band::VISIBLE;
    let n_max = indices
        .iter()
        .map(|i| i.max_n_in(band.from_nm, band.to_nm))
        .fold(1.0, f64::max);
    let mut settings = TransportSettings::random_walk(particle.threshold_kinetic_energy_mev(n_max));
    settings.max_length_cm = max_length_cm;
    settings.boundary_nudge_cm = nudge_cm;
    settings
}

/// A segment of the physics crate (cm) as a scene segment (scene units of `cm_per_unit` cm).
pub fn scene_segment(s: &TrackSegment, cm_per_unit: f64) -> Segment {
    let inv = 1.0 / cm_per_unit;
    let v =
        |p: [f64; 3], k: f64| Vec3::new((p[0] * k) as f32, (p[1] * k) as f32, (p[2] * k) as f32);
    Segment {
        start: v(s.start_cm, inv),
        dir: v(s.direction, 1.0),
        length: (s.length_cm * inv) as f32,
        medium: s.medium as u32,
        time_ns: s.time_start_ns as f32,
    }
}

/// The emitting part of a segment from `beta_start` to `beta_end` in index `n` at `wavelength_nm`, or
/// `None` if it is below threshold throughout.
pub fn emission(
    charge_e: f64,
    beta_start: f64,
    beta_end: f64,
    n: f64,
    wavelength_nm: f64,
) -> Option<Emission> {
    let threshold = 1.0 / n;
    let ft = |b: f64| frank_tamm::photons_per_cm_per_nm_at_n(charge_e, b, n, wavelength_nm);
    let (above_start, above_end) = (beta_start > threshold, beta_end > threshold);
    let crossing = || ((beta_start - threshold) / (beta_start - beta_end)).clamp(0.0, 1.0);
    let e = match (above_start, above_end) {
        (true, true) => Emission {
            from: 0.0,
            to: 1.0,
            yield_from: ft(beta_start),
            yield_to: ft(beta_end),
        },
        (true, false) => Emission {
            from: 0.0,
            to: crossing(),
            yield_from: ft(beta_start),
            yield_to: 0.0,
        },
        (false, true) => Emission {
            from: crossing(),
            to: 1.0,
            yield_from: 0.0,
            yield_to: ft(beta_end),
        },
        (false, false) => return None,
    };
    (e.to > e.from && e.yield_from + e.yield_to > 0.0).then_some(e)
}

impl Emission {
    /// Photons per nm along a segment `length_cm` long.
    pub fn photons_per_nm(&self, length_cm: f64) -> f64 {
        0.5 * (self.yield_from + self.yield_to) * (self.to - self.from) * length_cm
    }

    /// A fraction of the segment drawn from the linear density, from `xi` in [0, 1).
    pub fn sample(&self, xi: f64) -> f64 {
        let (t, _) = TrackSegment::sample_fraction(self.yield_from, self.yield_to, xi);
        self.from + t * (self.to - self.from)
    }
}

/// A bridge of the physics crate (lengths in cm) as a [`Scatter`] in scene units (`inv` scene units
/// per cm); sharp if it has no width.
fn scatter_of(b: &cherenkov_physics::cone_spread::StepBridge, inv: f64) -> Scatter {
    if !(b.width_in > 0.0 || b.width_out > 0.0) {
        return Scatter::NONE;
    }
    let v = |a: [f64; 3]| Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32).normalize_or_zero();
    Scatter {
        prev_dir: v(b.prev.0),
        prev_len: (b.prev.1 * inv) as f32,
        next_dir: v(b.next.0),
        next_len: (b.next.1 * inv) as f32,
        width_in: b.width_in as f32,
        width_out: b.width_out as f32,
    }
}

/// The slowing tracks of one light, with the table that picks a segment.
#[derive(Clone, Debug, Default)]
pub struct SlowingTracks {
    /// The segments.
    pub segments: Vec<SlowSegment>,
    /// `cumulative[i]`: band photons of segments 0..=i.
    cumulative: Vec<f64>,
    /// Refractive index per medium.
    indices: Vec<RefractiveIndex>,
    /// cm per scene unit.
    cm_per_unit: f64,
    /// Tracks these segments came from.
    pub tracks: u32,
    /// Total length, scene units.
    pub total_length: f64,
    /// Radiation length per medium, cm (empty: no spread; [`SlowingTracks::for_substances`]).
    radiation_lengths_cm: Vec<f64>,
    /// Scratch for the bridges of one track's steps.
    bridges: Vec<cherenkov_physics::cone_spread::StepBridge>,
}

impl SlowingTracks {
    /// No tracks yet, in media of `indices` and scene units of `cm_per_unit` cm.
    pub fn new(indices: &[RefractiveIndex], cm_per_unit: f64) -> SlowingTracks {
        SlowingTracks {
            indices: indices.to_vec(),
            cm_per_unit,
            ..SlowingTracks::default()
        }
    }

    /// No tracks yet, in the media of `media` (their indices, and their radiation lengths for the
    /// spread of each step's cone), scene units of `cm_per_unit` cm.
    pub fn for_substances(media: &super::substances::SceneSubstances, cm_per_unit: f64) -> Self {
        SlowingTracks {
            radiation_lengths_cm: media.radiation_lengths_cm(),
            ..SlowingTracks::new(&media.indices, cm_per_unit)
        }
    }

    /// Adds the track of a particle of charge `charge_e` made of `segments` (lengths in cm, media
    /// indexing the light's indices). Segments in unknown media, of no length or below threshold
    /// throughout the visible band are dropped.
    pub fn push_track(&mut self, segments: &[TrackSegment], charge_e: f64) {
        let band = Band::VISIBLE;
        let inv = 1.0 / self.cm_per_unit;
        self.tracks += 1;
        let mut sum = self.band_photons();
        let x0 = &self.radiation_lengths_cm;
        cherenkov_physics::cone_spread::track_bridges(
            segments,
            charge_e,
            |m| x0.get(m).copied(),
            &mut self.bridges,
        );
        for (k, s) in segments.iter().enumerate() {
            let Some(index) = self.indices.get(s.medium) else {
                continue;
            };
            let photons = s.mean_photons(
                frank_tamm::photons_per_cm(charge_e, s.beta_start, index, band),
                frank_tamm::photons_per_cm(charge_e, s.beta_end, index, band),
            );
            let length = (s.length_cm * inv) as f32;
            if !(length > 0.0 && length.is_finite()) {
                continue;
            }
            self.total_length += length as f64;
            // A segment crossing threshold has one end above it, so a positive band yield.
            if !(photons > 0.0 && photons.is_finite()) {
                continue;
            }
            sum += photons;
            self.cumulative.push(sum);
            let scene = scene_segment(s, self.cm_per_unit);
            self.segments.push(SlowSegment {
                start: scene.start,
                dir: scene.dir.normalize_or_zero(),
                length,
                medium: scene.medium,
                charge_e,
                beta_start: s.beta_start,
                beta_end: s.beta_end,
                time_ns: s.time_start_ns,
                scatter: self
                    .bridges
                    .get(k)
                    .map_or(Scatter::NONE, |b| scatter_of(b, inv)),
            });
        }
    }

    /// Refractive index per scene medium (what the segments' `medium` indexes).
    pub fn indices(&self) -> &[RefractiveIndex] {
        &self.indices
    }

    /// cm per scene unit.
    pub fn cm_per_unit(&self) -> f64 {
        self.cm_per_unit
    }

    /// Whether any segment emits.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// The emitting part of segment `s` at `wavelength_nm`.
    #[inline]
    fn emission_of(&self, s: &SlowSegment, wavelength_nm: f64) -> Option<Emission> {
        let n = self.indices[s.medium as usize].n(wavelength_nm);
        emission(s.charge_e, s.beta_start, s.beta_end, n, wavelength_nm)
    }

    /// Photons per nm at `wavelength_nm` emitted by all tracks together.
    pub fn photons_per_nm(&self, wavelength_nm: f64) -> f64 {
        self.segments
            .iter()
            .filter_map(|s| {
                self.emission_of(s, wavelength_nm)
                    .map(|e| e.photons_per_nm(s.length as f64 * self.cm_per_unit))
            })
            .sum()
    }

    /// Photons over the visible band emitted by all tracks together (the segment table's total).
    pub fn band_photons(&self) -> f64 {
        self.cumulative.last().copied().unwrap_or(0.0)
    }

    /// Emits a photon of `wavelength_nm` from the uniform numbers `u1`, `u2`; `None` where the chosen
    /// segment emits nothing at this wavelength (the estimate is zero there).
    #[inline]
    pub fn sample(&self, wavelength_nm: f64, u1: Vec2, u2: Vec2) -> Option<SlowPhoton> {
        let total = self.band_photons();
        if !(total > 0.0) {
            return None;
        }
        let target = u1.x as f64 * total;
        let i = self
            .cumulative
            .partition_point(|&c| c <= target)
            .min(self.cumulative.len() - 1);
        let before = if i == 0 { 0.0 } else { self.cumulative[i - 1] };
        let probability = (self.cumulative[i] - before) / total;
        let s = &self.segments[i];
        let e = self.emission_of(s, wavelength_nm)?;
        let f = e.sample(u1.y as f64);
        let beta = s.beta_start + f * (s.beta_end - s.beta_start);
        let n = self.indices[s.medium as usize].n(wavelength_nm);
        let cos = (1.0 / (beta * n)).min(1.0) as f32;
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = 2.0 * PI * u2.x;
        let direction =
            Frame::from_normal(s.dir).from_local(Vec3::new(sin * phi.cos(), sin * phi.sin(), cos));
        Some(SlowPhoton {
            origin: s.start + s.dir * (f as f32 * s.length),
            direction,
            cos_theta: cos,
            beta,
            photons_per_nm: e.photons_per_nm(s.length as f64 * self.cm_per_unit) / probability,
            segment: i,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walks_end_at_the_highest_threshold() {
        let water = RefractiveIndex::named("water").unwrap();
        let glass = RefractiveIndex::named("glass-BK7").unwrap();
        let e = Particle::ELECTRON;
        let only_water = walk_settings(
            &e,
            &[RefractiveIndex::constant(1.0), water.clone()],
            5.0,
            1e-6,
        );
        let n = water.max_n_in(Band::VISIBLE.from_nm, Band::VISIBLE.to_nm);
        assert_eq!(
            only_water.cutoff_kinetic_energy_mev,
            e.threshold_kinetic_energy_mev(n)
        );
        assert_eq!(
            (only_water.max_length_cm, only_water.boundary_nudge_cm),
            (5.0, 1e-6)
        );
        let both = walk_settings(&e, &[water, glass], 5.0, 1e-6);
        assert!(both.cutoff_kinetic_energy_mev < only_water.cutoff_kinetic_energy_mev);
        let vacuum = walk_settings(&e, &[RefractiveIndex::constant(1.0)], 5.0, 1e-6);
        assert_eq!(vacuum.cutoff_kinetic_energy_mev, f64::INFINITY);
    }

    #[test]
    fn emission_stops_at_threshold() {
        let n = 1.33;
        let threshold = 1.0 / n;
        assert!(emission(-1.0, 0.7, 0.6, n, 400.0).is_none());
        let e = emission(-1.0, 0.9, 0.7, n, 400.0).unwrap();
        let crossing = (0.9 - threshold) / 0.2;
        assert!((e.to - crossing).abs() < 1e-12 && e.from == 0.0 && e.yield_to == 0.0);
        for xi in [0.0, 0.3, 0.999] {
            let f = e.sample(xi);
            assert!(f <= e.to && 0.9 + f * (0.7 - 0.9) >= threshold - 1e-12);
        }
        let rising = emission(-1.0, 0.7, 0.9, n, 400.0).unwrap();
        assert!((rising.from - (threshold - 0.7) / 0.2).abs() < 1e-12);
        let both = emission(-1.0, 0.99, 0.9, n, 400.0).unwrap();
        let mean = 0.5 * (both.yield_from + both.yield_to);
        assert!((both.photons_per_nm(2.0) - 2.0 * mean).abs() < 1e-12);
    }

    #[test]
    fn photon_weights_average_to_the_spectral_yield() {
        let index = RefractiveIndex::named("water").unwrap();
        let seg = |z: f64, b0: f64, b1: f64| TrackSegment {
            start_cm: [0.0, 0.0, z],
            direction: [0.0, 0.0, 1.0],
            length_cm: 0.1,
            medium: 0,
            beta_start: b0,
            beta_end: b1,
            kinetic_energy_start_mev: 0.0,
            kinetic_energy_end_mev: 0.0,
            time_start_ns: 0.0,
        };
        let segs = [
            seg(0.0, 0.98, 0.95),
            seg(0.1, 0.95, 0.8),
            seg(0.2, 0.8, 0.7),
        ];
        let mut t = SlowingTracks::new(&[index], 1.0);
        t.push_track(&segs, -1.0);
        assert_eq!(t.segments.len(), 3);
        for lambda in [380.0, 550.0, 800.0] {
            let want = t.photons_per_nm(lambda);
            let k = 4096;
            let mean: f64 = (0..k)
                .filter_map(|i| {
                    let u = Vec2::new((i as f32 + 0.5) / k as f32, 0.37);
                    t.sample(lambda, u, Vec2::new(0.1, 0.0))
                })
                .map(|p| p.photons_per_nm)
                .sum::<f64>()
                / k as f64;
            assert!((mean - want).abs() < 1e-3 * want, "{lambda}: {mean} {want}");
        }
    }
}
