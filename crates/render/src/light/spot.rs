//! Spot light with pbrt-v4's smooth falloff (`LightSource "spot"`).

use super::{LightContext, LightLeSample, LightLiSample};
use cherenkov_core::math::{Frame, Vec2, Vec3, PI};
use cherenkov_core::ray::Ray;
use cherenkov_core::sampling::sample_uniform_cone;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_shading::Spectrum;

/// A point light whose intensity falls from full inside `cos_falloff_start` to zero at `cos_total_width`.
#[derive(Clone, Debug)]
pub struct SpotLight {
    /// World position.
    pub position: Vec3,
    /// Frame whose +z is the spot's axis.
    pub frame: Frame,
    /// Intensity spectrum.
    pub i: Spectrum,
    /// Multiplier.
    pub scale: f32,
    /// cos of the angle where the falloff starts.
    pub cos_falloff_start: f32,
    /// cos of the total cone angle.
    pub cos_total_width: f32,
}

fn smooth_step(x: f32, a: f32, b: f32) -> f32 {
    if a == b {
        return if x < a { 0.0 } else { 1.0 };
    }
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl SpotLight {
    /// Relative intensity towards local direction with cos(theta) = `cos_theta`.
    fn falloff(&self, cos_theta: f32) -> f32 {
        smooth_step(cos_theta, self.cos_total_width, self.cos_falloff_start)
    }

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
        let wi = d / dist2.sqrt();
        let f = self.falloff(self.frame.n.dot(-wi));
        if f <= 0.0 {
            return None;
        }
        Some(LightLiSample {
            l: self.i.sample(lambda) * (self.scale * f / dist2),
            wi,
            pdf: 1.0,
            p_light: self.position,
            n_light: Vec3::ZERO,
            delta: true,
        })
    }

    pub(super) fn sample_le(&self, u: Vec2, lambda: &SampledWavelengths) -> Option<LightLeSample> {
        let wl = sample_uniform_cone(u, self.cos_total_width);
        let pdf_dir = 1.0 / (2.0 * PI * (1.0 - self.cos_total_width));
        let f = self.falloff(wl.z);
        if f <= 0.0 || !pdf_dir.is_finite() {
            return None;
        }
        Some(LightLeSample {
            ray: Ray::new(self.position, self.frame.from_local(wl)),
            l: self.i.sample(lambda) * (self.scale * f),
            n: Vec3::ZERO,
            pdf_pos: 1.0,
            pdf_dir,
        })
    }

    pub(super) fn power(&self) -> f32 {
        // Integral of the falloff over the sphere: full cone plus the smoothstep band (pbrt-v4).
        self.scale
            * self.i.mean()
            * 2.0
            * PI
            * ((1.0 - self.cos_falloff_start)
                + (self.cos_falloff_start - self.cos_total_width) / 2.0)
    }
}
