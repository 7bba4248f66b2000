//! Phase functions: Henyey-Greenstein, pure water's (Morel 1974: proportional to 1 + 0.835 cos^2),
//! and the mixture of the two that turbid water has.
//!
//! Conventions (as for BSDFs): `wo` points from the scattering point back along the path (towards the
//! camera in radiance transport), `wi` points away from it towards where light comes from. The
//! scattering angle theta is the angle between the propagation direction `-wo` and `wi`, so
//! `cos theta = -wo . wi`; `g > 0` scatters forwards. Values are per steradian and integrate to 1 over
//! the sphere of `wi`.

use cherenkov_core::math::{Frame, Vec2, Vec3, INV_4PI, PI};
use cherenkov_core::spectrum::SampledSpectrum;

/// The coefficient of cos^2 in pure water's phase function (Morel 1974).
pub const WATER_PHASE_B: f32 = 0.835;

/// A phase function at one point of a medium (cheap to copy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PhaseFunction {
    /// Henyey-Greenstein with asymmetry `g` in (-1, 1).
    HenyeyGreenstein(f32),
    /// Pure water's molecular scattering, `(1 + 0.835 cos^2 theta)` normalised, mixed per wavelength
    /// with particle scattering (Henyey-Greenstein of asymmetry `g`) in the share `particles` of the
    /// scattering coefficient (zero for clear water).
    Water {
        /// Per wavelength, the particles' share of sigma_s (in [0, 1]).
        particles: SampledSpectrum,
        /// Asymmetry of the particles' Henyey-Greenstein lobe.
        g: f32,
    },
}

/// A direction sampled from a phase function.
#[derive(Clone, Copy, Debug)]
pub struct PhaseSample {
    /// The sampled direction (unit).
    pub wi: Vec3,
    /// The phase function's value for (wo, wi) at each of the path's wavelengths.
    pub p: SampledSpectrum,
    /// The density (per steradian) with which `wi` was sampled.
    pub pdf: f32,
}

/// Henyey-Greenstein density of the scattering angle's cosine `cos_theta`, per steradian.
#[inline]
pub fn henyey_greenstein(cos_theta: f32, g: f32) -> f32 {
    let d = 1.0 + g * g - 2.0 * g * cos_theta;
    INV_4PI * (1.0 - g * g) / (d * d.max(1e-12).sqrt()).max(1e-12)
}

/// Inverts the Henyey-Greenstein distribution of the scattering cosine at `u` in [0, 1).
#[inline]
fn sample_hg_cos(u: f32, g: f32) -> f32 {
    if g.abs() < 1e-3 {
        return 1.0 - 2.0 * u;
    }
    let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
    ((1.0 + g * g - s * s) / (2.0 * g)).clamp(-1.0, 1.0)
}

/// Pure water's phase function of the scattering cosine, per steradian:
/// `(1 + b cos^2) / (4 pi (1 + b / 3))` with b = 0.835.
#[inline]
pub fn water_phase(cos_theta: f32) -> f32 {
    let b = WATER_PHASE_B;
    (1.0 + b * cos_theta * cos_theta) * INV_4PI / (1.0 + b / 3.0)
}

/// Inverts the cumulative distribution of [`water_phase`] in the scattering cosine mu:
/// `F(mu) = ((mu + 1) + b (mu^3 + 1) / 3) / (2 (1 + b / 3))`, a cubic with one real root (Cardano).
#[inline]
fn sample_water_cos(u: f32) -> f32 {
    let b = WATER_PHASE_B as f64;
    // mu^3 + p mu + q = 0 with p = 3 / b, q = (3 / b)(1 + b / 3)(1 - 2u).
    let p = 3.0 / b;
    let q = p * (1.0 + b / 3.0) * (1.0 - 2.0 * u as f64);
    let disc = (q * q / 4.0 + p * p * p / 27.0).sqrt();
    let mu = (-q / 2.0 + disc).cbrt() + (-q / 2.0 - disc).cbrt();
    (mu as f32).clamp(-1.0, 1.0)
}

/// The direction at scattering cosine `cos_theta` and azimuth `2 pi u` around the propagation
/// direction `-wo`.
#[inline]
fn direction(wo: Vec3, cos_theta: f32, u: f32) -> Vec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u;
    Frame::from_normal(-wo).from_local(Vec3::new(
        sin_theta * phi.cos(),
        sin_theta * phi.sin(),
        cos_theta,
    ))
}

impl PhaseFunction {
    /// Value for the pair (wo, wi) at each wavelength.
    #[inline]
    pub fn p(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        let c = -wo.dot(wi);
        match *self {
            PhaseFunction::HenyeyGreenstein(g) => SampledSpectrum::splat(henyey_greenstein(c, g)),
            PhaseFunction::Water { particles, g } => {
                let (w, h) = (water_phase(c), henyey_greenstein(c, g));
                particles.map(|f| w + f * (h - w))
            }
        }
    }

    /// Density with which [`sample`](Self::sample) produces `wi` (the hero wavelength's mixture for
    /// turbid water).
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let c = -wo.dot(wi);
        match *self {
            PhaseFunction::HenyeyGreenstein(g) => henyey_greenstein(c, g),
            PhaseFunction::Water { particles, g } => {
                let f = particles[0];
                (1.0 - f) * water_phase(c) + f * henyey_greenstein(c, g)
            }
        }
    }

    /// Samples `wi` exactly proportional to the phase function (at the hero wavelength for turbid
    /// water: the lobe is chosen with `u.x`, then `u.x` is reused).
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> PhaseSample {
        let wi = match *self {
            PhaseFunction::HenyeyGreenstein(g) => direction(wo, sample_hg_cos(u.x, g), u.y),
            PhaseFunction::Water { particles, g } => {
                let f = particles[0];
                let c = if u.x < f {
                    sample_hg_cos((u.x / f).min(1.0 - f32::EPSILON), g)
                } else {
                    let f1 = 1.0 - f;
                    sample_water_cos(((u.x - f) / f1).min(1.0 - f32::EPSILON))
                };
                direction(wo, c, u.y)
            }
        };
        PhaseSample {
            wi,
            p: self.p(wo, wi),
            pdf: self.pdf(wo, wi),
        }
    }

    /// Mean cosine of the scattering angle at the hero wavelength (0.0 for pure water).
    pub fn mean_cosine(&self) -> f32 {
        match *self {
            PhaseFunction::HenyeyGreenstein(g) => g,
            PhaseFunction::Water { particles, g } => particles[0] * g,
        }
    }
}
