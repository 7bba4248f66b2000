//! Diffuse area light on one primitive (pbrt's `AreaLightSource "diffuse"`).

use super::{LightContext, LightLeSample, LightLiSample};
use cherenkov_core::math::{Frame, Vec2, Vec3, PI};
use cherenkov_core::ray::{offset_origin, Ray};
use cherenkov_core::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_geometry::Geometry;
use cherenkov_shading::Spectrum;

/// Uniform diffuse emission from one primitive, on the side of its geometric normal (or both sides).
#[derive(Clone, Debug)]
pub struct AreaLight {
    /// Global primitive id.
    pub prim: u32,
    /// Emitted radiance spectrum (already normalised, see the scene builder).
    pub l: Spectrum,
    /// Multiplier.
    pub scale: f32,
    /// Emits from both faces.
    pub two_sided: bool,
}

impl AreaLight {
    /// Radiance leaving a point with normal `n` towards `w`.
    #[inline]
    pub fn l(&self, n: Vec3, w_out: Vec3, lambda: &SampledWavelengths) -> SampledSpectrum {
        if !self.two_sided && n.dot(w_out) < 0.0 {
            return SampledSpectrum::zero();
        }
        self.l.sample(lambda) * self.scale
    }

    pub(super) fn sample_li(
        &self,
        geometry: &Geometry,
        ctx: &LightContext,
        u: Vec2,
        lambda: &SampledWavelengths,
    ) -> Option<LightLiSample> {
        let s = geometry.sample_toward(self.prim, ctx.p, u)?;
        if !(s.pdf_solid_angle > 0.0) || !s.pdf_solid_angle.is_finite() {
            return None;
        }
        let l = self.l(s.n, -s.wi, lambda);
        if l.is_black() {
            return None;
        }
        Some(LightLiSample {
            l,
            wi: s.wi,
            pdf: s.pdf_solid_angle,
            p_light: s.p,
            n_light: s.n,
            delta: false,
        })
    }

    pub(super) fn sample_le(
        &self,
        geometry: &Geometry,
        u1: Vec2,
        u2: Vec2,
        lambda: &SampledWavelengths,
    ) -> Option<LightLeSample> {
        let s = geometry.sample_area(self.prim, u1);
        // A two-sided light picks its face with the first coordinate, which is then reused.
        let (ux, side, dir_pdf_scale) = if !self.two_sided {
            (u2.x, 1.0f32, 1.0f32)
        } else if u2.x < 0.5 {
            (u2.x * 2.0, 1.0, 0.5)
        } else {
            ((u2.x - 0.5) * 2.0, -1.0, 0.5)
        };
        let local_u = Vec2::new(ux.min(1.0 - f32::EPSILON), u2.y);
        let wl = sample_cosine_hemisphere(local_u);
        let n = s.n * side;
        let frame = Frame::from_normal(n);
        let d = frame.from_local(wl);
        let pdf_dir = cosine_hemisphere_pdf(wl.z) * dir_pdf_scale;
        if pdf_dir <= 0.0 {
            return None;
        }
        let l = self.l(n, d, lambda);
        let o = offset_origin(s.p, s.n, d);
        Some(LightLeSample {
            ray: Ray::new(o, d),
            l,
            n,
            pdf_pos: s.pdf_area,
            pdf_dir,
        })
    }

    pub(super) fn power(&self, geometry: &Geometry) -> f32 {
        let sides = if self.two_sided { 2.0 } else { 1.0 };
        self.l.mean() * self.scale * geometry.primitive_area(self.prim) * PI * sides
    }
}
