//! Distant (directional) light (`LightSource "distant"`): parallel rays from one direction.

use super::{LightContext, LightLeSample, LightLiSample};
use cherenkov_core::math::{Frame, Vec2, Vec3, PI};
use cherenkov_core::ray::Ray;
use cherenkov_core::sampling::sample_disk_concentric;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_shading::Spectrum;

/// Radiance `l * scale` arriving along `-w_light` everywhere.
#[derive(Clone, Debug)]
pub struct DistantLight {
    /// Unit direction from the scene towards the light.
    pub w_light: Vec3,
    /// Radiance spectrum.
    pub l: Spectrum,
    /// Multiplier.
    pub scale: f32,
    scene_center: Vec3,
    scene_radius: f32,
}

impl DistantLight {
    /// A distant light shining along `-w_light`.
    pub fn new(w_light: Vec3, l: Spectrum, scale: f32) -> DistantLight {
        DistantLight {
            w_light: w_light.normalize(),
            l,
            scale,
            scene_center: Vec3::ZERO,
            scene_radius: 1.0,
        }
    }

    pub(super) fn set_scene_sphere(&mut self, center: Vec3, radius: f32) {
        self.scene_center = center;
        self.scene_radius = radius.max(1e-3);
    }

    pub(super) fn sample_li(
        &self,
        ctx: &LightContext,
        lambda: &SampledWavelengths,
    ) -> Option<LightLiSample> {
        let p_light = ctx.p + self.w_light * (2.0 * self.scene_radius);
        Some(LightLiSample {
            l: self.l.sample(lambda) * self.scale,
            wi: self.w_light,
            pdf: 1.0,
            p_light,
            n_light: Vec3::ZERO,
            delta: true,
        })
    }

    pub(super) fn sample_le(&self, u: Vec2, lambda: &SampledWavelengths) -> Option<LightLeSample> {
        let frame = Frame::from_normal(self.w_light);
        let d = sample_disk_concentric(u);
        let p_disk = self.scene_center + (frame.s * d.x + frame.t * d.y) * self.scene_radius;
        let o = p_disk + self.w_light * self.scene_radius;
        Some(LightLeSample {
            ray: Ray::new(o, -self.w_light),
            l: self.l.sample(lambda) * self.scale,
            n: Vec3::ZERO,
            pdf_pos: 1.0 / (PI * self.scene_radius * self.scene_radius),
            pdf_dir: 1.0,
        })
    }

    pub(super) fn power(&self) -> f32 {
        self.scale * self.l.mean() * PI * self.scene_radius * self.scene_radius
    }
}
