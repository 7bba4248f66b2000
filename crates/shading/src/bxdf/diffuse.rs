//! Lambertian reflection (pbrt-v4 `DiffuseBxDF`) and diffuse reflection plus transmission
//! (`DiffuseTransmissionBxDF`).

use super::{abs_cos_theta, same_hemisphere, BsdfFlags, BsdfSample};
use cherenkov_core::math::{Vec2, Vec3, INV_PI};
use cherenkov_core::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use cherenkov_core::spectrum::SampledSpectrum;

/// Lambertian reflector with albedo `r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffuseBxdf {
    /// Albedo.
    pub r: SampledSpectrum,
}

impl DiffuseBxdf {
    /// Value for a pair of local directions.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        if !same_hemisphere(wo, wi) {
            return SampledSpectrum::zero();
        }
        self.r * INV_PI
    }

    /// Cosine-weighted sample on `wo`'s side.
    pub fn sample_f(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if self.r.is_black() {
            return None;
        }
        let mut wi = sample_cosine_hemisphere(u);
        if wo.z < 0.0 {
            wi.z = -wi.z;
        }
        let pdf = cosine_hemisphere_pdf(abs_cos_theta(wi));
        if pdf == 0.0 {
            return None;
        }
        Some(BsdfSample::new(
            self.r * INV_PI,
            wi,
            pdf,
            BsdfFlags::DIFFUSE_REFLECTION,
        ))
    }

    /// Density of [`sample_f`](Self::sample_f).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !same_hemisphere(wo, wi) || self.r.is_black() {
            return 0.0;
        }
        cosine_hemisphere_pdf(abs_cos_theta(wi))
    }

    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        if self.r.is_black() {
            BsdfFlags::NONE
        } else {
            BsdfFlags::DIFFUSE_REFLECTION
        }
    }
}

/// Diffuse reflection `r` on the side of `wo` and diffuse transmission `t` to the other side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffuseTransmissionBxdf {
    /// Reflectance.
    pub r: SampledSpectrum,
    /// Transmittance.
    pub t: SampledSpectrum,
}

impl DiffuseTransmissionBxdf {
    fn probs(&self) -> (f32, f32) {
        (self.r.max_value().max(0.0), self.t.max_value().max(0.0))
    }

    /// Value for a pair of local directions.
    pub fn f(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        if same_hemisphere(wo, wi) {
            self.r * INV_PI
        } else {
            self.t * INV_PI
        }
    }

    /// Chooses reflection or transmission in proportion to their largest values, then a cosine direction.
    pub fn sample_f(&self, wo: Vec3, uc: f32, u: Vec2) -> Option<BsdfSample> {
        let (pr, pt) = self.probs();
        if pr + pt == 0.0 {
            return None;
        }
        let mut wi = sample_cosine_hemisphere(u);
        let pdf_dir = cosine_hemisphere_pdf(abs_cos_theta(wi));
        if pdf_dir == 0.0 {
            return None;
        }
        if uc < pr / (pr + pt) {
            if wo.z < 0.0 {
                wi.z = -wi.z;
            }
            Some(BsdfSample::new(
                self.r * INV_PI,
                wi,
                pdf_dir * pr / (pr + pt),
                BsdfFlags::DIFFUSE_REFLECTION,
            ))
        } else {
            if wo.z > 0.0 {
                wi.z = -wi.z;
            }
            Some(BsdfSample::new(
                self.t * INV_PI,
                wi,
                pdf_dir * pt / (pr + pt),
                BsdfFlags::DIFFUSE_TRANSMISSION,
            ))
        }
    }

    /// Density of [`sample_f`](Self::sample_f).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (pr, pt) = self.probs();
        if pr + pt == 0.0 {
            return 0.0;
        }
        let p = cosine_hemisphere_pdf(abs_cos_theta(wi));
        if same_hemisphere(wo, wi) {
            p * pr / (pr + pt)
        } else {
            p * pt / (pr + pt)
        }
    }

    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        let mut f = BsdfFlags::NONE;
        if !self.r.is_black() {
            f = f | BsdfFlags::DIFFUSE_REFLECTION;
        }
        if !self.t.is_black() {
            f = f | BsdfFlags::DIFFUSE_TRANSMISSION;
        }
        f
    }
}
