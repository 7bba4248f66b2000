//! Participating media: what fills the space between surfaces (fog, smoke, water).
//!
//! A [`Medium`] has spectral absorption and scattering coefficients (`sigma_a`, `sigma_s`, per scene
//! unit, evaluated at a path's four hero wavelengths) and a phase function ([`phase`]). It is either
//! homogeneous ([`homogeneous`], closed-form free flights) or a density grid ([`grid`], delta and
//! ratio tracking against a majorant grid, [`majorant`]).
//!
//! Rays carry the id of the medium they travel in (a [`MediumId`]: an index into
//! `RenderScene::media`, or [`VACUUM`]). A surface with a [`MediumInterface`] that is a transition
//! (inside differs from outside) puts a ray leaving it into the medium of the side it leaves to (the
//! geometric normal points outside); other surfaces keep the ray's medium (pbrt's rule). The scene's
//! side of this (interfaces per primitive, the camera's medium, transmittance of shadow rays through
//! media and interfaces) is in [`scene_media`].
//!
//! Spectral MIS (pbrt-v4's volpath): distances are sampled with the hero wavelength's coefficients
//! (slot 0). A path keeps, beside its throughput `beta`, the ratios `r_u` (per wavelength, the density
//! of the path's unidirectional sampling with that wavelength as hero, over the density actually used)
//! and `r_l` (the same for a path ending by light sampling). An estimate is divided by the average of
//! `r_u` (plus `r_l` where light sampling competes): chromatic media then do not collapse the other
//! wavelengths. [`PathWeights`] holds the three and [`sample_interaction`] updates them.
//!
//! Absorption is a weight, not a termination: at a real collision the path always scatters and its
//! throughput takes `sigma_s / sigma_t`; Russian roulette ends paths that carry little.

pub mod build;
pub mod grid;
pub mod homogeneous;
pub mod majorant;
pub mod phase;
pub mod presets;
pub mod scene_media;

pub use build::build_media;
pub use grid::GridMedium;
pub use homogeneous::HomogeneousMedium;
pub use phase::{PhaseFunction, PhaseSample};
pub use scene_media::{Crossing, MediumInterface};

use crate::sampler::Sampler;
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::Vec3;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_shading::Spectrum;

/// Which medium a ray travels in: an index into `RenderScene::media`, or [`VACUUM`].
pub type MediumId = u32;

/// No medium: light travels unattenuated.
pub const VACUUM: MediumId = NONE;

/// How a medium's phase function is made from its description.
#[derive(Clone, Debug)]
pub enum PhaseDesc {
    /// Henyey-Greenstein with asymmetry `g`.
    HenyeyGreenstein(f32),
    /// Pure water's molecular phase function, mixed with a Henyey-Greenstein lobe of asymmetry `g`
    /// for the part `particle_sigma_s` of sigma_s (turbidity; may be zero).
    Water {
        /// The particles' scattering coefficient (already included in the total sigma_s).
        particle_sigma_s: Spectrum,
        /// Asymmetry of the particle lobe.
        g: f32,
    },
}

/// A medium's coefficients per unit density: spectra and a common scale.
#[derive(Clone, Debug)]
pub struct Coefficients {
    /// Absorption coefficient (per scene unit, before `scale`).
    pub sigma_a: Spectrum,
    /// Scattering coefficient (per scene unit, before `scale`).
    pub sigma_s: Spectrum,
    /// Multiplies both (pbrt's `scale`).
    pub scale: f32,
    /// The phase function.
    pub phase: PhaseDesc,
}

impl Coefficients {
    /// The coefficients at density `density` and the path's wavelengths.
    #[inline]
    pub fn properties(&self, w: &SampledWavelengths, density: f32) -> MediumProperties {
        let k = self.scale * density;
        let sigma_s = self.sigma_s.sample(w).map(|v| v.max(0.0));
        let phase = match &self.phase {
            PhaseDesc::HenyeyGreenstein(g) => PhaseFunction::HenyeyGreenstein(*g),
            PhaseDesc::Water {
                particle_sigma_s,
                g,
            } => {
                let p = particle_sigma_s.sample(w);
                let mut share = SampledSpectrum::zero();
                for i in 0..share.0.len() {
                    if sigma_s[i] > 0.0 {
                        share[i] = (p[i] / sigma_s[i]).clamp(0.0, 1.0);
                    }
                }
                PhaseFunction::Water {
                    particles: share,
                    g: *g,
                }
            }
        };
        MediumProperties {
            sigma_a: self.sigma_a.sample(w).map(|v| v.max(0.0)) * k,
            sigma_s: sigma_s * k,
            phase,
        }
    }
}

/// A medium's coefficients at one point and the path's wavelengths.
#[derive(Clone, Copy, Debug)]
pub struct MediumProperties {
    /// Absorption coefficient per scene unit.
    pub sigma_a: SampledSpectrum,
    /// Scattering coefficient per scene unit.
    pub sigma_s: SampledSpectrum,
    /// The phase function there.
    pub phase: PhaseFunction,
}

impl MediumProperties {
    /// The same with both coefficients times `k` (a density).
    #[inline]
    pub fn scaled(&self, k: f32) -> MediumProperties {
        MediumProperties {
            sigma_a: self.sigma_a * k,
            sigma_s: self.sigma_s * k,
            phase: self.phase,
        }
    }

    /// sigma_a + sigma_s.
    #[inline]
    pub fn sigma_t(&self) -> SampledSpectrum {
        self.sigma_a + self.sigma_s
    }
}

/// A tentative collision proposed by a medium's tracking.
#[derive(Clone, Copy, Debug)]
pub struct Collision {
    /// Distance along the (unit) ray.
    pub t: f32,
    /// The point.
    pub p: Vec3,
    /// The medium's coefficients there.
    pub props: MediumProperties,
    /// The majorant the distance was sampled with (sigma_t for a homogeneous medium).
    pub sigma_maj: SampledSpectrum,
    /// Majorant transmittance from the previous collision (or the ray's start) to this one.
    pub t_maj: SampledSpectrum,
}

/// A participating medium.
#[derive(Clone, Debug)]
pub enum Medium {
    /// The same coefficients everywhere.
    Homogeneous(HomogeneousMedium),
    /// A density grid.
    Grid(GridMedium),
}

impl Medium {
    /// Walks the collisions (real and null) of the ray `o + t d`, unit `d`, t in (0, t_max), each
    /// sampled by the hero wavelength's majorant; `f(collision, sampler)` returns whether to go on.
    /// Returns the majorant transmittance from the last collision (or `o`) to `t_max`, or ones if `f`
    /// stopped the walk. pbrt-v4's `SampleT_maj`.
    #[inline]
    pub fn track(
        &self,
        o: Vec3,
        d: Vec3,
        t_max: f32,
        w: &SampledWavelengths,
        sampler: &mut Sampler,
        f: impl FnMut(&Collision, &mut Sampler) -> bool,
    ) -> SampledSpectrum {
        match self {
            Medium::Homogeneous(m) => m.track(o, d, t_max, w, sampler, f),
            Medium::Grid(m) => m.track(o, d, t_max, w, sampler, f),
        }
    }

    /// The coefficients at world point `p`.
    pub fn properties_at(&self, p: Vec3, w: &SampledWavelengths) -> MediumProperties {
        match self {
            Medium::Homogeneous(m) => m.properties(w),
            Medium::Grid(m) => m.properties_at(p, w),
        }
    }

    /// True for a homogeneous medium (transmittance in closed form).
    pub fn is_homogeneous(&self) -> bool {
        matches!(self, Medium::Homogeneous(_))
    }
}

/// A path's throughput and its spectral-MIS ratios (see the module comment).
#[derive(Clone, Copy, Debug)]
pub struct PathWeights {
    /// Throughput.
    pub beta: SampledSpectrum,
    /// Unidirectional-sampling density ratios per wavelength.
    pub r_u: SampledSpectrum,
    /// Light-sampling density ratios per wavelength.
    pub r_l: SampledSpectrum,
}

impl PathWeights {
    /// A new path: throughput one, all ratios one.
    pub fn new() -> PathWeights {
        PathWeights {
            beta: SampledSpectrum::one(),
            r_u: SampledSpectrum::one(),
            r_l: SampledSpectrum::one(),
        }
    }

    /// `true` once nothing can be carried any more.
    #[inline]
    pub fn is_dead(&self) -> bool {
        self.beta.is_black() || self.r_u.is_black() || self.beta.has_non_finite()
    }
}

impl Default for PathWeights {
    fn default() -> Self {
        PathWeights::new()
    }
}

/// The mean of `r` over the wavelengths that are still carried: all four, or only the hero once
/// `terminate_secondary` has run (then no other wavelength could have been the hero of this path).
#[inline]
pub fn mis_mean(r: SampledSpectrum, w: &SampledWavelengths) -> f32 {
    if w.secondary_terminated() {
        r[0]
    } else {
        r.average()
    }
}

/// What a ray found in a medium before `t_max`.
#[derive(Clone, Copy, Debug)]
pub enum MediumEvent {
    /// It scattered at `p` (distance `t`) with this phase function; the weights include the
    /// collision, not yet the phase function.
    Scattered {
        /// The point.
        p: Vec3,
        /// Distance along the unit ray.
        t: f32,
        /// The phase function there.
        phase: PhaseFunction,
    },
    /// It reached `t_max`; the weights include the transmittance.
    Passed,
}

/// Samples where a ray `o + t d` (unit `d`) in `medium` scatters before `t_max`, updating `pw` as
/// pbrt-v4's volpath does, except that absorption is a weight. In a grid, at a tentative collision
/// the path takes a real collision with probability sigma_t / sigma_maj (hero wavelength) and then
/// scatters (throughput times sigma_s / sigma_t), or passes a null collision. In a homogeneous
/// medium the distance is sampled by sigma_s and absorption is exp(-sigma_a t) in closed form. A
/// caller checks [`PathWeights::is_dead`] after either outcome.
#[inline]
pub fn sample_interaction(
    medium: &Medium,
    o: Vec3,
    d: Vec3,
    t_max: f32,
    w: &SampledWavelengths,
    sampler: &mut Sampler,
    pw: &mut PathWeights,
) -> MediumEvent {
    if let Medium::Homogeneous(h) = medium {
        return homogeneous_interaction(h, (o, d, t_max), w, sampler, pw);
    }
    let mut event = MediumEvent::Passed;
    let t_maj = medium.track(o, d, t_max, w, sampler, |c, s| {
        let sigma_t = c.props.sigma_t();
        let sigma_n = (c.sigma_maj - sigma_t).map(|v| v.max(0.0));
        let p_real = (sigma_t[0] / c.sigma_maj[0]).min(1.0);
        let u = if p_real < 1.0 { s.get_1d() } else { 0.0 };
        if u < p_real {
            let pdf = c.t_maj[0] * sigma_t[0];
            pw.beta *= c.t_maj * c.props.sigma_s / pdf;
            pw.r_u *= c.t_maj * sigma_t / pdf;
            event = MediumEvent::Scattered {
                p: c.p,
                t: c.t,
                phase: c.props.phase,
            };
            false
        } else {
            let pdf = c.t_maj[0] * sigma_n[0];
            if !(pdf > 0.0) {
                pw.beta = SampledSpectrum::zero();
                return false;
            }
            pw.beta *= c.t_maj * sigma_n / pdf;
            pw.r_u *= c.t_maj * sigma_n / pdf;
            pw.r_l *= c.t_maj * c.sigma_maj / pdf;
            !pw.is_dead()
        }
    });
    if let MediumEvent::Passed = event {
        if pw.is_dead() {
            return event;
        }
        // The hero's probability of no further collision is t_maj[0].
        let t0 = t_maj[0];
        if !(t0 > 0.0) {
            pw.beta = SampledSpectrum::zero();
            return event;
        }
        pw.beta *= t_maj / t0;
        pw.r_u *= t_maj / t0;
        pw.r_l *= t_maj / t0;
    }
    event
}

/// [`sample_interaction`] in a homogeneous medium: the distance is sampled by the hero's sigma_s
/// alone and absorption is the closed-form weight exp(-sigma_a t), so a weakly scattering,
/// strongly absorbing medium (water in the red) costs no collisions and no noise for the light that
/// crosses it. The ratios follow: r_u takes the sigma_s-sampling densities; r_l only the hero's
/// pass probability, since shadow rays take the transmittance in closed form ([`transmittance`]).
fn homogeneous_interaction(
    m: &HomogeneousMedium,
    (o, d, t_max): (Vec3, Vec3, f32),
    w: &SampledWavelengths,
    sampler: &mut Sampler,
    pw: &mut PathWeights,
) -> MediumEvent {
    let props = m.properties(w);
    let (sigma_s, sigma_t) = (props.sigma_s, props.sigma_t());
    if sigma_s[0] > 0.0 {
        let t = -(1.0 - sampler.get_1d()).ln() / sigma_s[0];
        if t < t_max {
            let pdf = sigma_s[0] * (-sigma_s[0] * t).exp();
            if !(pdf > 0.0) {
                pw.beta = SampledSpectrum::zero();
                return MediumEvent::Passed;
            }
            pw.beta *= homogeneous::beer(sigma_t, t) * sigma_s / pdf;
            pw.r_u *= homogeneous::beer(sigma_s, t) * sigma_s / pdf;
            return MediumEvent::Scattered {
                p: o + d * t,
                t,
                phase: props.phase,
            };
        }
    }
    let s0 = homogeneous::beer(sigma_s, t_max)[0];
    if !(s0 > 0.0) {
        pw.beta = SampledSpectrum::zero();
        return MediumEvent::Passed;
    }
    pw.beta *= homogeneous::beer(sigma_t, t_max) / s0;
    pw.r_u *= homogeneous::beer(sigma_s, t_max) / s0;
    pw.r_l /= s0;
    MediumEvent::Passed
}

/// A shadow ray's transmittance estimate and the spectral-MIS ratios of the two ways of reaching
/// its light: by light sampling (`r_l`) and by unidirectional sampling (`r_u`), as in pbrt-v4's
/// `SampleLd`.
#[derive(Clone, Copy, Debug)]
pub struct ShadowWeights {
    /// Transmittance estimate.
    pub tr: SampledSpectrum,
    /// Unidirectional-sampling density ratios.
    pub r_u: SampledSpectrum,
    /// Light-sampling density ratios.
    pub r_l: SampledSpectrum,
}

impl ShadowWeights {
    /// Nothing crossed yet: all ones.
    pub fn new() -> ShadowWeights {
        ShadowWeights {
            tr: SampledSpectrum::one(),
            r_u: SampledSpectrum::one(),
            r_l: SampledSpectrum::one(),
        }
    }
}

impl Default for ShadowWeights {
    fn default() -> Self {
        ShadowWeights::new()
    }
}

/// Transmittance of a shadow segment `o + t d` (unit `d`, t in (0, t_max)) in `medium`, multiplied
/// into `sw`. Homogeneous media give `exp(-sigma_t t_max)` exactly (and `r_u` takes
/// `exp(-sigma_s t_max)`: [`sample_interaction`] passes with that probability there); grids use
/// ratio tracking against the majorant with Russian roulette on small values. Returns false once the
/// transmittance is zero.
pub fn transmittance(
    medium: &Medium,
    (o, d, t_max): (Vec3, Vec3, f32),
    w: &SampledWavelengths,
    sampler: &mut Sampler,
    sw: &mut ShadowWeights,
) -> bool {
    if let Medium::Homogeneous(m) = medium {
        let props = m.properties(w);
        sw.tr *= homogeneous::beer(props.sigma_t(), t_max);
        // Unidirectional sampling (sigma_s free flights) passes with probability exp(-sigma_s d).
        sw.r_u *= homogeneous::beer(props.sigma_s, t_max);
        return !sw.tr.is_black();
    }
    let t_maj = medium.track(o, d, t_max, w, sampler, |c, s| {
        let sigma_n = (c.sigma_maj - c.props.sigma_t()).map(|v| v.max(0.0));
        let pdf = c.t_maj[0] * c.sigma_maj[0];
        sw.tr *= c.t_maj * sigma_n / pdf;
        sw.r_l *= c.t_maj * c.sigma_maj / pdf;
        sw.r_u *= c.t_maj * sigma_n / pdf;
        let estimate = sw.tr / mis_mean(sw.r_l + sw.r_u, w);
        if estimate.max_value() < 0.05 {
            if s.get_1d() < 0.75 {
                sw.tr = SampledSpectrum::zero();
            } else {
                sw.tr /= 0.25;
            }
        }
        !sw.tr.is_black()
    });
    let t0 = t_maj[0];
    if !(t0 > 0.0) {
        sw.tr = SampledSpectrum::zero();
        return false;
    }
    sw.tr *= t_maj / t0;
    sw.r_l *= t_maj / t0;
    sw.r_u *= t_maj / t0;
    !sw.tr.is_black() && !sw.tr.has_non_finite()
}
