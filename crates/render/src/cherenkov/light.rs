//! The Cherenkov light: photons emitted along particle tracks (the paper's light source;
//! docs/cherenkov-light.md, "Emission").
//!
//! Default (`"string sampling" "yield"`): a photon of the iteration's first wavelength lambda picks a
//! medium in proportion to its track length times the Frank-Tamm yield d2N/(dx dlambda) there, a segment
//! of that medium by length (straight tracks keep beta, so the yield per length is the medium's), a point
//! uniform along it and a direction on the cone cos theta = 1/(beta n(lambda)) with uniform azimuth. Every
//! choice is proportional to the emitted power, so every photon carries the light's whole spectral power
//! at lambda: rate / M x (sum over segments of length x d2N/(dx dlambda)) x h c / lambda, times `scale`.
//!
//! Paper (`"string sampling" "paper"`): a point uniform over all track length (pdf 1 / L), a cone
//! direction where the particle is superluminal at lambda and an isotropic one where it is not, weighed by
//! the paper's mixture pdf p(S)/(2 pi) + (1 - p(S))/(4 pi) with p(S) the superluminal fraction of the
//! length, and the magnitude of the Frank-Tamm expression as the power also below threshold. Where the
//! paper's assumptions hold (one constant index, superluminal everywhere) both modes are the same
//! estimator of the same light.
//!
//! Units: the light's spectral power is in W/nm divided by `metersperunit`^2, so that SPPM's density
//! estimate over areas in scene units yields spectral radiance in W m^-2 sr^-1 nm^-1.

use super::connection::{ConnectionInput, EmittingSegment};
use super::slowing::SlowingTracks;
use super::substances::SceneSubstances;
use super::track_file::TrackFileContents;
use super::tracks::TrackSet;
use super::{CherenkovLightDesc, Sampling, Subluminal};
use cherenkov_core::math::{Frame, Vec2, Vec3, INV_2PI, INV_4PI, PI};
use cherenkov_core::ray::Ray;
use cherenkov_core::sampling::sample_uniform_sphere;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_physics::constants::{FINE_STRUCTURE, HC_EV_NM, NM_PER_CM};
use cherenkov_physics::{csda, frank_tamm, Band, BandGrid, Particle, RefractiveIndex, Substance};
use std::sync::Arc;

use crate::light::LightLeSample;

/// Joules per electronvolt (exact, SI 2019).
const JOULE_PER_EV: f64 = 1.602_176_634e-19;
/// Media whose emission a photon keeps on the stack while choosing where it is emitted (more are
/// evaluated again, with the same result).
const INLINE_MEDIA: usize = 8;

/// A medium that tracks of this light cross, with their total length in it.
#[derive(Clone, Debug)]
struct TrackSubstance {
    /// The medium's index in the scene's media.
    medium: u32,
    index: RefractiveIndex,
    name: String,
    /// Range of this medium's segments in the track set.
    range: std::ops::Range<u32>,
    /// Total length in scene units.
    length: f64,
}

#[derive(Debug)]
struct Inner {
    tracks: TrackSet,
    media: Vec<TrackSubstance>,
    charge_e: f64,
    /// Rest energy of the light's particle, MeV.
    mass_mev: f64,
    beta: f64,
    kinetic_energy_mev: f64,
    particle: &'static str,
    /// The particle itself (mass and charge, for ranges).
    kind: Particle,
    sampling: Sampling,
    subluminal: Subluminal,
    /// Particles per second each track stands for; for a track file, events per second each event
    /// stands for (rate / events: every track of an event gets the event's rate).
    rate_per_track: f64,
    /// scale / metersperunit^2.
    power_factor: f64,
    cm_per_unit: f64,
    /// Mean spectral power over 360-830 nm, W/nm (scaled).
    mean_power: f32,
    /// Tracks whose particles slow down (random walk, track files): they emit instead of `media`.
    slowing: Option<SlowingTracks>,
    /// What the track file holds, for a light of one.
    file: Option<TrackFileContents>,
    /// The smallest and largest index over 360-830 nm per scene medium (slowing tracks' reports).
    n_range: Vec<(f64, f64)>,
    /// The energy spectrum's name and mean, MeV (reports).
    spectrum: Option<(String, f64)>,
    /// Random-walk transport.
    walked: bool,
}

/// A light made of particle tracks; cheap to clone (the tracks are shared).
#[derive(Clone, Debug)]
pub struct CherenkovLight {
    inner: Arc<Inner>,
}

/// What `cherenkov info` reports about a Cherenkov light's tracks.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackReport {
    /// Particle name.
    pub particle: &'static str,
    /// Kinetic energy, MeV.
    pub kinetic_energy_mev: f64,
    /// Speed, units of c.
    pub beta: f64,
    /// Tracks traced.
    pub tracks: u32,
    /// Segments stored.
    pub segments: usize,
    /// Total track length, m.
    pub total_length_m: f64,
    /// Length where the particle is above threshold somewhere in 360-830 nm, m.
    pub superluminal_length_m: f64,
    /// Photons per second emitted over 360-830 nm (before `scale`).
    pub photons_per_s: f64,
    /// The smallest and largest Cherenkov angle over the media and 360-830 nm, degrees.
    pub angle_range_deg: Option<(f64, f64)>,
    /// (medium name, length in m) per medium crossed.
    pub media: Vec<(String, f64)>,
    /// Slowing tracks (random walk, track files): what they really hold, `None` for straight tracks.
    /// With it, `superluminal_length_m` and `angle_range_deg` follow the betas along the steps, and
    /// `particle`, `kinetic_energy_mev` and `beta` are the light's parameters only (unused by a file).
    pub slowing: Option<SlowingReport>,
}

/// What `cherenkov info` reports about slowing tracks.
#[derive(Clone, Debug, PartialEq)]
pub struct SlowingReport {
    /// Whether the tracks came from a track file (else a random walk of the light's particle).
    pub from_file: bool,
    /// Tracks per particle name.
    pub particles: Vec<(&'static str, usize)>,
    /// Events: the file's distinct event ids, or one per particle of a random walk. `rate` is events
    /// per second.
    pub events: usize,
    /// The lowest and highest kinetic energy along the steps (emitting steps of a random walk), MeV.
    pub energy_range_mev: Option<(f64, f64)>,
    /// Photons over 360-830 nm per event (before `scale`).
    pub photons_per_event: f64,
    /// For a light with an energy spectrum: its name and mean kinetic energy, MeV.
    pub spectrum: Option<(String, f64)>,
    /// Whether the particles were walked (else straight tracks, each at its own energy).
    pub walked: bool,
}

impl CherenkovLight {
    /// The light of `tracks` traced with `params` through `media`.
    pub fn new(
        params: &CherenkovLightDesc,
        tracks: TrackSet,
        media: &SceneSubstances,
    ) -> CherenkovLight {
        Self::with_slowing(params, tracks, None, media)
    }

    /// The light of the tracks of a track file: `tracks` and `slowing` as [`track_file::load`] gives
    /// them, with the file's `contents`; `rate` is events per second.
    ///
    /// [`track_file::load`]: super::track_file::load
    pub fn from_track_file(
        params: &CherenkovLightDesc,
        tracks: TrackSet,
        slowing: SlowingTracks,
        contents: TrackFileContents,
        media: &SceneSubstances,
    ) -> CherenkovLight {
        Self::build(params, tracks, Some(slowing), Some(contents), media)
    }

    /// The light of `tracks`, emitted by `slowing` where the particles slow down (slowing.rs).
    pub fn with_slowing(
        params: &CherenkovLightDesc,
        tracks: TrackSet,
        slowing: Option<SlowingTracks>,
        media: &SceneSubstances,
    ) -> CherenkovLight {
        Self::build(params, tracks, slowing, None, media)
    }

    fn build(
        params: &CherenkovLightDesc,
        tracks: TrackSet,
        slowing: Option<SlowingTracks>,
        file: Option<TrackFileContents>,
        media: &SceneSubstances,
    ) -> CherenkovLight {
        let track_media = tracks
            .media
            .iter()
            .map(|(m, range, length)| TrackSubstance {
                medium: *m,
                index: media.indices[*m as usize].clone(),
                name: media.names[*m as usize].clone(),
                range: range.clone(),
                length: *length,
            })
            .collect();
        let mpu = params.meters_per_unit;
        let per = file.as_ref().map_or(tracks.tracks as usize, |f| f.events);
        let grid = BandGrid::VISIBLE;
        let band = grid.band;
        let n_range = match slowing {
            Some(_) => media
                .indices
                .iter()
                .map(|n| {
                    let min = grid.points().map(|l| n.n(l)).fold(f64::INFINITY, f64::min);
                    (min, n.max_n_in(band.from_nm, band.to_nm))
                })
                .collect(),
            None => Vec::new(),
        };
        let mut inner = Inner {
            rate_per_track: params.rate_per_s / per.max(1) as f64,
            tracks,
            media: track_media,
            charge_e: params.particle.charge_e,
            mass_mev: params.particle.mass_mev,
            beta: params.beta(),
            kinetic_energy_mev: params.kinetic_energy_mev,
            particle: params.particle.name(),
            kind: params.particle,
            sampling: params.sampling,
            subluminal: params.subluminal,
            power_factor: params.scale / (mpu * mpu),
            cm_per_unit: mpu * 100.0,
            mean_power: 0.0,
            slowing,
            file,
            n_range,
            spectrum: super::tracks::energy_spectrum(params).map(|t| {
                let name = match params.spectrum {
                    super::EnergySpectrumDesc::Beta { endpoint_mev, .. } => {
                        format!("beta spectrum (endpoint {endpoint_mev} MeV)")
                    }
                    super::EnergySpectrumDesc::Compton { gamma_mev } => {
                        format!("Compton electrons of {gamma_mev} MeV gammas")
                    }
                    super::EnergySpectrumDesc::Mono => String::new(),
                };
                (name, t.mean_mev())
            }),
            walked: params.transport == super::Transport::RandomWalk,
        };
        let mean = grid
            .midpoints()
            .map(|l| inner.spectral_power(l))
            .sum::<f64>()
            / grid.steps as f64;
        inner.mean_power = mean as f32;
        CherenkovLight {
            inner: Arc::new(inner),
        }
    }

    /// Photons per second per nm emitted at `wavelength_nm` (before `scale`).
    pub fn spectral_photon_rate(&self, wavelength_nm: f64) -> f64 {
        self.inner.spectral_photon_rate(wavelength_nm)
    }

    /// The spectral power at `wavelength_nm` that photons carry: W/nm x scale / metersperunit^2.
    pub fn spectral_power(&self, wavelength_nm: f64) -> f64 {
        self.inner.spectral_power(wavelength_nm)
    }

    /// Mean power over 360-830 nm (for choosing among lights).
    pub fn power(&self) -> f32 {
        self.inner.mean_power
    }

    /// Mean power at the wavelengths `w`.
    pub fn power_at(&self, w: &SampledWavelengths) -> f32 {
        let sum: f64 = w
            .lambda
            .iter()
            .map(|&l| self.inner.spectral_power(l as f64))
            .sum();
        (sum / w.lambda.len() as f64) as f32
    }

    /// The track report.
    pub fn report(&self) -> TrackReport {
        let s = &self.inner;
        let m_per_unit = s.cm_per_unit / 100.0;
        let band = Band::VISIBLE;
        let mut superluminal = 0.0;
        let mut photons = 0.0;
        let mut angles: Option<(f64, f64)> = None;
        let slowing = s.slowing.as_ref().map(|slow| {
            photons = slow.band_photons();
            (superluminal, angles) = s.slowing_lengths_and_angles(slow);
            let (particles, events, energy_range_mev) = match &s.file {
                Some(f) => (f.particles.clone(), f.events, f.energy_range_mev),
                None => (
                    vec![(s.particle, s.tracks.tracks as usize)],
                    s.tracks.tracks as usize,
                    s.walk_energy_range(slow),
                ),
            };
            SlowingReport {
                from_file: s.file.is_some(),
                particles,
                events,
                energy_range_mev,
                photons_per_event: photons / events.max(1) as f64,
                spectrum: s.spectrum.clone(),
                walked: s.walked,
            }
        });
        // Straight tracks keep the light's beta.
        for m in s.media.iter().filter(|_| s.slowing.is_none()) {
            let n_max = m.index.max_n_in(band.from_nm, band.to_nm);
            if s.beta * n_max > 1.0 {
                superluminal += m.length;
            }
            photons += frank_tamm::photons_per_cm(s.charge_e, s.beta, &m.index, band)
                * m.length
                * s.cm_per_unit;
            for l in BandGrid::VISIBLE.points() {
                if let Some(a) = frank_tamm::angle_rad(s.beta, m.index.n(l)) {
                    let a = a.to_degrees();
                    angles = Some(angles.map_or((a, a), |(lo, hi)| (lo.min(a), hi.max(a))));
                }
            }
        }
        TrackReport {
            particle: s.particle,
            kinetic_energy_mev: s.kinetic_energy_mev,
            beta: s.beta,
            tracks: s.tracks.tracks,
            segments: s.tracks.segments.len(),
            total_length_m: s.tracks.total_length * m_per_unit,
            superluminal_length_m: superluminal * m_per_unit,
            photons_per_s: photons * s.rate_per_track,
            angle_range_deg: angles,
            media: s
                .media
                .iter()
                .map(|m| (m.name.clone(), m.length * m_per_unit))
                .collect(),
            slowing,
        }
    }

    /// Emits a photon of the first wavelength of `w` (the others carry nothing: the direction depends on
    /// the wavelength); the pdfs of the choices are folded into `l` except in paper mode.
    #[inline]
    pub fn sample_le(&self, u1: Vec2, u2: Vec2, w: &SampledWavelengths) -> Option<LightLeSample> {
        self.sample_le_segment(u1, u2, w).map(|(le, _)| le)
    }

    /// [`sample_le`](Self::sample_le), with the index of the emitting segment in the order of
    /// [`emitting_segments`](Self::emitting_segments) (SPPM in media starts the photon in that
    /// segment's participating medium).
    #[inline]
    pub fn sample_le_segment(
        &self,
        u1: Vec2,
        u2: Vec2,
        w: &SampledWavelengths,
    ) -> Option<(LightLeSample, usize)> {
        let s = &self.inner;
        let lambda = w.lambda[0] as f64;
        if let Some(slow) = &s.slowing {
            let p = slow.sample(lambda, u1, u2)?;
            let value = p.photons_per_nm * s.rate_per_track * HC_EV_NM / lambda * JOULE_PER_EV;
            let mut l = SampledSpectrum::zero();
            l[0] = (value * s.power_factor) as f32;
            return (l[0] > 0.0 && l[0].is_finite()).then(|| {
                let le = LightLeSample {
                    ray: Ray::new(p.origin, p.direction),
                    l,
                    n: Vec3::ZERO,
                    pdf_pos: 1.0,
                    pdf_dir: 1.0,
                };
                (le, p.segment)
            });
        }
        // The emitting segment, the photon's value and pdfs, whether it leaves on the cone, and the
        // refractive index at the segment when already known.
        let (seg, value, pdf_pos, pdf_dir, cone, n_known) = match s.sampling {
            Sampling::Yield => {
                // Each medium's emission (its refractive index is the costly part) is evaluated
                // once per photon, kept on the stack for the usual few media.
                let mut em = [(0.0f64, true, 1.0f64); INLINE_MEDIA];
                let inline = s.media.len() <= INLINE_MEDIA;
                let mut total = 0.0f64;
                for (i, m) in s.media.iter().enumerate() {
                    let e = s.emission_n(m, lambda);
                    if inline {
                        em[i] = e;
                    }
                    total += m.length * e.0;
                }
                if !(total > 0.0) {
                    return None;
                }
                let emission_of = |i: usize| {
                    if inline {
                        em[i]
                    } else {
                        s.emission_n(&s.media[i], lambda)
                    }
                };
                let mut target = u1.x as f64 * total;
                let mut chosen = s.media.len() - 1;
                for (i, m) in s.media.iter().enumerate() {
                    let e = m.length * emission_of(i).0;
                    if target < e || i + 1 == s.media.len() {
                        chosen = i;
                        target = if e > 0.0 { target / e } else { 0.0 };
                        break;
                    }
                    target -= e;
                }
                let m = &s.media[chosen];
                let (_, cone, _) = emission_of(chosen);
                let base = s.tracks.before(m.range.start as usize);
                let seg = s
                    .tracks
                    .find(m.range.clone(), base + target.clamp(0.0, 1.0) * m.length);
                let value = total * s.rate_per_track * HC_EV_NM / lambda * JOULE_PER_EV;
                let n = s
                    .media
                    .iter()
                    .position(|m| m.range.contains(&(seg as u32)))
                    .map(|i| emission_of(i).2);
                (seg, value, 1.0f32, 1.0f32, cone, n)
            }
            Sampling::Paper => {
                let total = s.tracks.total_length;
                if !(total > 0.0) {
                    return None;
                }
                let seg = s
                    .tracks
                    .find(0..s.tracks.segments.len() as u32, u1.x as f64 * total);
                let m = s.media.iter().find(|m| m.range.contains(&(seg as u32)))?;
                let (e, cone) = s.emission(m, lambda);
                if !(e > 0.0) {
                    return None;
                }
                let superluminal: f64 = s
                    .media
                    .iter()
                    .filter(|m| s.beta * m.index.n(lambda) > 1.0)
                    .map(|m| m.length)
                    .sum();
                let p_s = superluminal / total;
                let pdf_dir = p_s * INV_2PI as f64 + (1.0 - p_s) * INV_4PI as f64;
                let per_dir = if cone { INV_2PI } else { INV_4PI } as f64;
                let value = e * per_dir * s.rate_per_track * HC_EV_NM / lambda * JOULE_PER_EV;
                (seg, value, (1.0 / total) as f32, pdf_dir as f32, cone, None)
            }
        };
        let segment = &s.tracks.segments[seg];
        let o = segment.start + segment.dir * (u1.y * segment.length);
        let d = if cone {
            let n = n_known.unwrap_or_else(|| {
                s.media
                    .iter()
                    .find(|m| m.range.contains(&(seg as u32)))
                    .map_or(1.0, |m| m.index.n(lambda))
            });
            let cos = (1.0 / (s.beta * n)).min(1.0) as f32;
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let phi = 2.0 * PI * u2.x;
            Frame::from_normal(segment.dir).from_local(Vec3::new(
                sin * phi.cos(),
                sin * phi.sin(),
                cos,
            ))
        } else {
            sample_uniform_sphere(u2)
        };
        let mut l = SampledSpectrum::zero();
        l[0] = (value * s.power_factor) as f32;
        if !(l[0] > 0.0 && l[0].is_finite()) {
            return None;
        }
        let le = LightLeSample {
            ray: Ray::new(o, d),
            l,
            n: Vec3::ZERO,
            pdf_pos,
            pdf_dir,
        };
        Some((le, seg))
    }

    /// The time, ns, at which the particle passes `origin` on emitting segment `segment` (in the order
    /// of [`emitting_segments`](Self::emitting_segments)): the segment's start time plus the arc length
    /// over beta c, with 1/beta by the trapezoid rule between the segment's start and the point on a
    /// slowing segment (as the transport keeps time). 0 for an unknown segment (docs/transient.md).
    pub fn emission_time_ns(&self, segment: usize, origin: Vec3) -> f64 {
        use cherenkov_physics::constants::SPEED_OF_LIGHT_CM_PER_NS as C;
        let s = &self.inner;
        match &s.slowing {
            Some(slow) => slow.segments.get(segment).map_or(0.0, |g| {
                let len = (origin - g.start).length() as f64;
                let f = if g.length > 0.0 {
                    (len / g.length as f64).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let beta = g.beta_start + f * (g.beta_end - g.beta_start);
                let inv_beta = 0.5 * (1.0 / g.beta_start.max(1e-6) + 1.0 / beta.max(1e-6));
                g.time_ns + len * s.cm_per_unit * inv_beta / C
            }),
            None => s.tracks.segments.get(segment).map_or(0.0, |g| {
                let len = (origin - g.start).length() as f64;
                g.time_ns as f64 + len * s.cm_per_unit / (s.beta.max(1e-6) * C)
            }),
        }
    }

    /// The span of the particles' times over this light's emitting segments, ns (start of the
    /// earliest, end of the latest), or `None` without segments.
    pub fn time_span_ns(&self) -> Option<(f64, f64)> {
        let segs = self.emitting_segments();
        let mut span: Option<(f64, f64)> = None;
        for (k, (a, d, l)) in segs.iter().enumerate() {
            let t0 = self.emission_time_ns(k, *a);
            let t1 = self.emission_time_ns(k, *a + *d * *l);
            let (lo, hi) = span.unwrap_or((t0, t1));
            span = Some((lo.min(t0).min(t1), hi.max(t0).max(t1)));
        }
        span
    }

    /// The refractive index of the medium emitting segment `segment` lies in (its light travels at
    /// the group velocity of this index until it leaves the medium), `None` for an unknown segment.
    pub fn emission_index(&self, segment: usize) -> Option<&RefractiveIndex> {
        let s = &self.inner;
        match &s.slowing {
            Some(slow) => slow
                .segments
                .get(segment)
                .and_then(|g| slow.indices().get(g.medium as usize)),
            None => s
                .media
                .iter()
                .find(|m| m.range.contains(&(segment as u32)))
                .map(|m| &m.index),
        }
    }

    /// beta at the start and the end of emitting segment `segment`, `None` for an unknown one.
    pub fn segment_beta(&self, segment: usize) -> Option<(f64, f64)> {
        let s = &self.inner;
        match &s.slowing {
            Some(slow) => slow
                .segments
                .get(segment)
                .map(|g| (g.beta_start, g.beta_end)),
            None => (segment < s.tracks.segments.len()).then_some((s.beta, s.beta)),
        }
    }

    /// Metres per scene unit of this light.
    pub fn meters_per_unit(&self) -> f64 {
        self.inner.cm_per_unit / 100.0
    }

    /// The segments photons are emitted from, as (start, unit direction, length) in scene units, in
    /// the order of the indices [`sample_le_segment`](Self::sample_le_segment) returns: the slowing
    /// steps for random walks and track files, the straight tracks' segments otherwise.
    pub fn emitting_segments(&self) -> Vec<(Vec3, Vec3, f32)> {
        let s = &self.inner;
        match &s.slowing {
            Some(slow) => slow
                .segments
                .iter()
                .map(|g| (g.start, g.dir, g.length))
                .collect(),
            None => s
                .tracks
                .segments
                .iter()
                .map(|g| (g.start, g.dir, g.length))
                .collect(),
        }
    }
}

impl CherenkovLight {
    /// What connecting receivers to this light's cones needs (docs/cherenkov-light.md, "Connecting to
    /// the cone"): its segments that emit on the cone, the media's indices and the power per photon;
    /// `None` where part of the light is not on a cone (`"string subluminal" "isotropic"` with straight
    /// tracks below threshold somewhere in 360-830 nm), which photons alone then render.
    pub fn connection_input(&self) -> Option<ConnectionInput> {
        let s = &self.inner;
        let watts_nm = s.rate_per_track * HC_EV_NM * JOULE_PER_EV * s.power_factor;
        if let Some(slow) = &s.slowing {
            let segments = slow
                .segments
                .iter()
                .map(|g| EmittingSegment {
                    start: g.start,
                    dir: g.dir,
                    length: g.length,
                    medium: g.medium,
                    charge_e: g.charge_e,
                    beta_start: g.beta_start,
                    beta_end: g.beta_end,
                    scatter: g.scatter,
                })
                .collect();
            return Some(ConnectionInput {
                segments,
                indices: slow.indices().to_vec(),
                cm_per_unit: slow.cm_per_unit(),
                watts_nm,
            });
        }
        let band = Band::VISIBLE;
        let isotropic = s.subluminal == Subluminal::Isotropic
            && s.media.iter().any(|m| {
                let n_min = BandGrid::VISIBLE
                    .points()
                    .map(|l| m.index.n(l))
                    .fold(f64::INFINITY, f64::min)
                    .min(m.index.n(band.from_nm))
                    .min(m.index.n(band.to_nm));
                s.beta * n_min <= 1.0
            });
        if isotropic {
            return None;
        }
        let count = s.media.iter().map(|m| m.medium + 1).max().unwrap_or(0) as usize;
        let mut indices = vec![RefractiveIndex::constant(1.0); count];
        for m in &s.media {
            indices[m.medium as usize] = m.index.clone();
        }
        let segments = s
            .tracks
            .segments
            .iter()
            .map(|g| EmittingSegment {
                start: g.start,
                dir: g.dir,
                length: g.length,
                medium: g.medium,
                charge_e: s.charge_e,
                beta_start: s.beta,
                beta_end: s.beta,
                scatter: super::slowing::Scatter::NONE,
            })
            .collect();
        Some(ConnectionInput {
            segments,
            indices,
            cm_per_unit: s.cm_per_unit,
            watts_nm,
        })
    }
}

/// Where straight tracks outrun their particle: per medium, what [`CherenkovLight::range_excess`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct RangeExcess {
    /// The medium's name.
    pub medium: String,
    /// The energy-loss material its CSDA range was computed for.
    pub material: String,
    /// Mean superluminal length per track in the medium, cm.
    pub superluminal_cm: f64,
    /// The particle's CSDA range in the medium's material at its starting energy, cm.
    pub csda_range_cm: f64,
    /// Photons per track emitted over 360-830 nm in the medium at constant beta.
    pub photons_emitted: f64,
    /// Photons over 360-830 nm that the particle can emit in the medium while slowing to threshold.
    pub photons_possible: f64,
}

impl CherenkovLight {
    /// The media in which the straight tracks of this light (constant beta, the paper's model) run
    /// further above threshold per track than their particle's CSDA range there, with the photons they
    /// emit against those a particle slowing to threshold in that medium could; empty for slowing tracks.
    pub fn range_excess(&self, media: &SceneSubstances) -> Vec<RangeExcess> {
        let s = &self.inner;
        if s.slowing.is_some() {
            return Vec::new();
        }
        let band = Band::VISIBLE;
        let tracks = s.tracks.tracks.max(1) as f64;
        let particle = s.kind;
        let mut out = Vec::new();
        for m in &s.media {
            if !(s.beta * m.index.max_n_in(band.from_nm, band.to_nm) > 1.0) {
                continue;
            }
            let superluminal_cm = m.length * s.cm_per_unit / tracks;
            let material = media.material(m.medium as usize).clone();
            let csda_range_cm = csda::range_cm(&material, &particle, s.kinetic_energy_mev);
            if !(superluminal_cm > csda_range_cm) {
                continue;
            }
            let photons_emitted =
                frank_tamm::photons_per_cm(s.charge_e, s.beta, &m.index, band) * superluminal_cm;
            let medium = Substance {
                refractive_index: m.index.clone(),
                material,
            };
            out.push(RangeExcess {
                medium: m.name.clone(),
                material: medium.material.name.clone(),
                superluminal_cm,
                csda_range_cm,
                photons_emitted,
                photons_possible: csda::photons_to_threshold(
                    &medium,
                    &particle,
                    s.kinetic_energy_mev,
                    band,
                ),
            });
        }
        out
    }
}

impl Inner {
    /// The superluminal length (scene units; beta above 1 / n_max of its medium, beta linear along a
    /// step) and the range of Cherenkov angles (degrees) of slowing tracks from the betas along their
    /// steps: the widest cone is that of the fastest point at the largest index, and the cone closes
    /// (angle 0) wherever a step reaches threshold at some wavelength.
    fn slowing_lengths_and_angles(&self, slow: &SlowingTracks) -> (f64, Option<(f64, f64)>) {
        let mut length = 0.0;
        let mut angles: Option<(f64, f64)> = None;
        for seg in &slow.segments {
            let Some(&(n_min, n_max)) = self.n_range.get(seg.medium as usize) else {
                continue;
            };
            let (b0, b1) = (
                seg.beta_start.max(seg.beta_end),
                seg.beta_start.min(seg.beta_end),
            );
            let bt = 1.0 / n_max;
            let fraction = if b1 >= bt {
                1.0
            } else if b0 > bt {
                (b0 - bt) / (b0 - b1)
            } else {
                0.0
            };
            length += fraction * seg.length as f64;
            let Some(hi) = frank_tamm::angle_rad(b0, n_max) else {
                continue;
            };
            let lo = frank_tamm::angle_rad(b1, n_min).unwrap_or(0.0);
            let (lo, hi) = (lo.to_degrees(), hi.to_degrees());
            angles = Some(angles.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
        }
        (length, angles)
    }

    /// The kinetic energies along the emitting steps of a random walk of the light's particle, MeV.
    fn walk_energy_range(&self, slow: &SlowingTracks) -> Option<(f64, f64)> {
        let mass = self.mass_mev;
        let t = |beta: f64| {
            let b = beta.clamp(0.0, 1.0 - 1e-15);
            mass * (1.0 / (1.0 - b * b).sqrt() - 1.0)
        };
        slow.segments.iter().fold(None, |r, seg| {
            let (lo, hi) = (
                t(seg.beta_start.min(seg.beta_end)),
                t(seg.beta_start.max(seg.beta_end)),
            );
            Some(r.map_or((lo, hi), |(a, b): (f64, f64)| (a.min(lo), b.max(hi))))
        })
    }

    /// Photons per scene unit of track per nm at `lambda` in medium `m`, and whether they leave on the
    /// cone (else isotropically).
    #[inline]
    fn emission(&self, m: &TrackSubstance, lambda: f64) -> (f64, bool) {
        let (e, cone, _) = self.emission_n(m, lambda);
        (e, cone)
    }

    /// [`emission`](Self::emission) and the medium's refractive index at `lambda`.
    #[inline]
    fn emission_n(&self, m: &TrackSubstance, lambda: f64) -> (f64, bool, f64) {
        let n = m.index.n(lambda);
        let bn = self.beta * n;
        if bn > 1.0 {
            let per_cm =
                frank_tamm::photons_per_cm_per_nm_at_n(self.charge_e, self.beta, n, lambda);
            (per_cm * self.cm_per_unit, true, n)
        } else if self.subluminal == Subluminal::Isotropic && bn > 0.0 {
            let z2 = self.charge_e * self.charge_e;
            let per_cm = 2.0 * std::f64::consts::PI * FINE_STRUCTURE * z2 / (lambda * lambda)
                * (1.0 / (bn * bn) - 1.0)
                * NM_PER_CM;
            (per_cm * self.cm_per_unit, false, n)
        } else {
            (0.0, true, n)
        }
    }

    fn spectral_photon_rate(&self, lambda: f64) -> f64 {
        if let Some(slow) = &self.slowing {
            return slow.photons_per_nm(lambda) * self.rate_per_track;
        }
        let per_track: f64 = self
            .media
            .iter()
            .map(|m| m.length * self.emission(m, lambda).0)
            .sum();
        per_track * self.rate_per_track
    }

    fn spectral_power(&self, lambda: f64) -> f64 {
        self.spectral_photon_rate(lambda) * HC_EV_NM / lambda * JOULE_PER_EV * self.power_factor
    }
}
