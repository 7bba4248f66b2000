//! Lights: the closed set of emitters, dispatched by `match` in one place.
//!
//! Every light answers three questions: how much light reaches a point from it ([`Light::sample_li`],
//! for next-event estimation), how it emits photons ([`Light::sample_le`], for SPPM), and how much power
//! it has ([`Light::power`], for choosing among lights). Whether next-event estimation can reach a light
//! is a property of the light ([`Light::reachable_by_nee`]): SPPM deposits photons of reachable lights
//! from their second bounce on and those of other lights (a Cherenkov cone) from their first hit.
//!
//! How the integrators light a point from these lights (light choice, next-event estimation, MIS
//! weights) is in [`sampling`], shared by the path tracer and SPPM.

mod area;
mod distant;
mod infinite;
mod point;
pub mod sampling;
mod spot;

pub use area::AreaLight;
pub use distant::DistantLight;
pub use infinite::EnvironmentMap;
pub use infinite::InfiniteLight;
pub use point::PointLight;
pub use sampling::LightSampler;
pub use spot::SpotLight;

use crate::cherenkov::CherenkovLight;
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_geometry::Geometry;

/// The point a light is sampled from.
#[derive(Clone, Copy, Debug)]
pub struct LightContext {
    /// Receiving point.
    pub p: Vec3,
    /// Geometric normal at the receiver (for offsetting shadow rays).
    pub ng: Vec3,
}

/// Radiance arriving at a point from a sampled point of a light.
#[derive(Clone, Copy, Debug)]
pub struct LightLiSample {
    /// Emitted radiance (already divided by nothing: the caller divides by `pdf`).
    pub l: SampledSpectrum,
    /// Unit direction from the receiver to the light.
    pub wi: Vec3,
    /// Density of `wi` in solid angle (for delta lights: 1, and `delta` is set).
    pub pdf: f32,
    /// The point on the light (for the shadow ray); for lights at infinity a point beyond the scene.
    pub p_light: Vec3,
    /// Normal at the light point (zero for point-like and infinite lights).
    pub n_light: Vec3,
    /// The light is a delta distribution (point, spot, distant): no MIS with BSDF sampling.
    pub delta: bool,
}

/// A photon leaving a light.
#[derive(Clone, Copy, Debug)]
pub struct LightLeSample {
    /// The photon's ray.
    pub ray: Ray,
    /// Emitted radiance (or intensity for point-like lights) along the ray.
    pub l: SampledSpectrum,
    /// Normal at the origin (zero for point-like lights); the photon's weight carries |cos| with it.
    pub n: Vec3,
    /// Density of the origin (area measure; 1 for point-like lights).
    pub pdf_pos: f32,
    /// Density of the direction (solid angle).
    pub pdf_dir: f32,
}

/// Every kind of light.
#[derive(Clone, Debug)]
pub enum Light {
    /// Diffuse emitter on one primitive.
    Area(AreaLight),
    /// Isotropic point.
    Point(PointLight),
    /// Spot with smooth falloff.
    Spot(SpotLight),
    /// Parallel light from one direction.
    Distant(DistantLight),
    /// Environment: constant or image, around the scene.
    Infinite(InfiniteLight),
    /// Charged-particle tracks emitting Cherenkov light (photon mapping only).
    Cherenkov(CherenkovLight),
}

impl Light {
    /// Samples incident radiance at `ctx` from this light.
    #[inline]
    pub fn sample_li(
        &self,
        geometry: &Geometry,
        ctx: &LightContext,
        u: Vec2,
        w: &SampledWavelengths,
    ) -> Option<LightLiSample> {
        match self {
            Light::Area(l) => l.sample_li(geometry, ctx, u, w),
            Light::Point(l) => l.sample_li(ctx, w),
            Light::Spot(l) => l.sample_li(ctx, w),
            Light::Distant(l) => l.sample_li(ctx, w),
            Light::Infinite(l) => l.sample_li(ctx, u, w),
            Light::Cherenkov(_) => None,
        }
    }

    /// Solid-angle density with which [`sample_li`](Self::sample_li) would produce direction `wi` from
    /// `ctx`, given the light point `p_light` / normal `n_light` the direction reaches (area lights) .
    #[inline]
    pub fn pdf_li(
        &self,
        geometry: &Geometry,
        ctx: &LightContext,
        wi: Vec3,
        p_light: Vec3,
        n_light: Vec3,
    ) -> f32 {
        match self {
            Light::Area(l) => geometry.pdf_toward(l.prim, ctx.p, p_light, n_light),
            Light::Infinite(l) => l.pdf_li(wi),
            Light::Point(_) | Light::Spot(_) | Light::Distant(_) | Light::Cherenkov(_) => 0.0,
        }
    }

    /// Emits a photon.
    #[inline]
    pub fn sample_le(
        &self,
        geometry: &Geometry,
        u1: Vec2,
        u2: Vec2,
        w: &SampledWavelengths,
    ) -> Option<LightLeSample> {
        match self {
            Light::Area(l) => l.sample_le(geometry, u1, u2, w),
            Light::Point(l) => l.sample_le(u1, w),
            Light::Spot(l) => l.sample_le(u1, w),
            Light::Distant(l) => l.sample_le(u1, w),
            Light::Infinite(l) => l.sample_le(u1, u2, w),
            Light::Cherenkov(l) => l.sample_le(u1, u2, w),
        }
    }

    /// Total emitted power (mean over 360-830 nm, arbitrary but consistent units), for light selection
    /// by next-event estimation: zero for a Cherenkov light, which it cannot reach, so that it never
    /// spends a sample there (photon emission chooses by [`Light::power_at`]).
    pub fn power(&self, geometry: &Geometry) -> f32 {
        match self {
            Light::Area(l) => l.power(geometry),
            Light::Point(l) => l.power(),
            Light::Spot(l) => l.power(),
            Light::Distant(l) => l.power(),
            Light::Infinite(l) => l.power(),
            Light::Cherenkov(_) => 0.0,
        }
    }

    /// Power at the given wavelengths (photon emission chooses lights with it each SPPM iteration; a
    /// light whose spectrum matters for the choice, such as a Cherenkov light, overrides the mean).
    pub fn power_at(&self, geometry: &Geometry, w: &SampledWavelengths) -> f32 {
        match self {
            Light::Cherenkov(l) => l.power_at(w),
            _ => self.power(geometry),
        }
    }

    /// True if next-event estimation can sample this light from a point (every light but a Cherenkov
    /// light, whose cone no point sampling can find).
    pub fn reachable_by_nee(&self) -> bool {
        !matches!(self, Light::Cherenkov(_))
    }

    /// True if the photons of this light carry only the first wavelength (their direction depends on
    /// it, as on a Cherenkov cone): `sample_le` returns the true value at that wavelength in `l[0]` and
    /// the photon pass keeps it alone, as for a dispersive event.
    pub fn emits_one_wavelength(&self) -> bool {
        matches!(self, Light::Cherenkov(_))
    }

    /// True if the light sits at infinity (its radiance is found by rays that escape the scene).
    pub fn is_infinite(&self) -> bool {
        matches!(self, Light::Infinite(_))
    }

    /// Radiance of an infinite light along an escaping ray direction (zero for other lights).
    #[inline]
    pub fn le_escaped(&self, dir: Vec3, w: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Light::Infinite(l) => l.le(dir, w),
            _ => SampledSpectrum::zero(),
        }
    }

    /// Lets lights that depend on the scene's extent (distant, infinite) learn it.
    pub fn preprocess(&mut self, center: Vec3, radius: f32) {
        match self {
            Light::Distant(l) => l.set_scene_sphere(center, radius),
            Light::Infinite(l) => l.set_scene_sphere(center, radius),
            _ => {}
        }
    }
}
