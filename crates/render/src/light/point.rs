//! Isotropic point light (pbrt's `LightSource "point"`).

use super::{LightContext, LightLeSample, LightLiSample};
use cherenkov_core::math::{Vec2, Vec3, PI};
use cherenkov_core::ray::Ray;
use cherenkov_core::sampling::{sample_uniform_sphere, UNIFORM_SPHERE_PDF};
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_shading::Spectrum;

/// Emits intensity `i * scale` in every direction from `position`.
#[derive(Clone, Debug)]
pub struct PointLight {
    /// World position.
    pub position: Vec3,
    /// Intensity spectrum.
    pub i: Spectrum,
    /// Multiplier.
    pub scale: f32,
}

impl PointLight {
    pub(super) fn sample_li(
        &self,
        ctx: &LightContext,
        lambda: &SampledWavelengths,
    ) -> Option<LightLiSample> {
        let d = self.position - ctx.p;
        let dist2 = d.length_squared();
        if !(dist2 > 0.0) {
            return None;
        }
        let l = self.i.sample(lambda) * (self.scale / dist2);
        Some(LightLiSample {
            l,
            wi: d / dist2.sqrt(),
            pdf: 1.0,
            p_light: self.position,
            n_light: Vec3::ZERO,
            delta: true,
        })
    }

    pub(super) fn sample_le(&self, u: Vec2, lambda: &SampledWavelengths) -> Option<LightLeSample> {
        let d = sample_uniform_sphere(u);
        Some(LightLeSample {
            ray: Ray::new(self.position, d),
            l: self.i.sample(lambda) * self.scale,
            n: Vec3::ZERO,
            pdf_pos: 1.0,
            pdf_dir: UNIFORM_SPHERE_PDF,
        })
    }

    pub(super) fn power(&self) -> f32 {
        4.0 * PI * self.scale * self.i.mean()
    }
}
