//! Dielectric interfaces (pbrt-v4 `DielectricBxDF`, smooth or Trowbridge-Reitz rough) and thin
//! dielectric sheets (`ThinDielectricBxDF`). `eta` is the index inside (below the surface, -z) over the
//! index outside; the caller picks one wavelength's eta and, if it varies, terminates the others.

use super::fresnel::{fr_dielectric, refract};
use super::microfacet::TrowbridgeReitz;
use super::{abs_cos_theta, cos_theta, same_hemisphere, BsdfFlags, BsdfSample, TransportMode};
use cherenkov_core::math::{reflect, sqr, Vec2, Vec3};
use cherenkov_core::spectrum::SampledSpectrum;

/// Which of reflection and transmission a sampling routine may choose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Restrict {
    /// Either.
    Both,
    /// Reflection only.
    Reflection,
    /// Transmission only.
    Transmission,
}

impl Restrict {
    /// The (reflection, transmission) sampling weights for Fresnel reflectance `f`.
    #[inline]
    pub fn apply(self, f: f32) -> (f32, f32) {
        match self {
            Restrict::Both => (f, 1.0 - f),
            Restrict::Reflection => (f, 0.0),
            Restrict::Transmission => (0.0, 1.0 - f),
        }
    }
}

/// Interface between two dielectrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DielectricBxdf {
    /// Relative index of refraction (inside / outside).
    pub eta: f32,
    /// Microfacet distribution (effectively smooth = specular).
    pub distrib: TrowbridgeReitz,
}

fn face_forward_z(v: Vec3) -> Vec3 {
    if v.z < 0.0 {
        -v
    } else {
        v
    }
}

impl DielectricBxdf {
    fn is_specular(&self) -> bool {
        self.eta == 1.0 || self.distrib.effectively_smooth()
    }

    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        let base = if self.eta == 1.0 {
            BsdfFlags::TRANSMISSION
        } else {
            BsdfFlags(BsdfFlags::REFLECTION.0 | BsdfFlags::TRANSMISSION.0)
        };
        base | if self.is_specular() {
            BsdfFlags::SPECULAR
        } else {
            BsdfFlags::GLOSSY
        }
    }

    /// Generalised half vector and relative eta for a pair, or None for degenerate configurations.
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, f32, bool)> {
        let (co, ci) = (cos_theta(wo), cos_theta(wi));
        let reflect = co * ci > 0.0;
        let etap = if reflect {
            1.0
        } else if co > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let wm = wi * etap + wo;
        if ci == 0.0 || co == 0.0 || wm.length_squared() == 0.0 {
            return None;
        }
        let wm = face_forward_z(wm.normalize());
        // Discard back-facing microfacets.
        if wm.dot(wi) * ci < 0.0 || wm.dot(wo) * co < 0.0 {
            return None;
        }
        Some((wm, etap, reflect))
    }

    /// Value for a pair of local directions (0 when specular).
    pub fn f(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> SampledSpectrum {
        if self.is_specular() {
            return SampledSpectrum::zero();
        }
        let Some((wm, etap, reflect)) = self.half_vector(wo, wi) else {
            return SampledSpectrum::zero();
        };
        let f = fr_dielectric(wo.dot(wm), self.eta);
        let d = &self.distrib;
        if reflect {
            SampledSpectrum::splat(
                d.d(wm) * d.g(wo, wi) * f / (4.0 * cos_theta(wi) * cos_theta(wo)).abs(),
            )
        } else {
            let denom = sqr(wi.dot(wm) + wo.dot(wm) / etap) * cos_theta(wi) * cos_theta(wo);
            let mut ft =
                d.d(wm) * (1.0 - f) * d.g(wo, wi) * (wi.dot(wm) * wo.dot(wm) / denom).abs();
            if mode == TransportMode::Radiance {
                ft /= sqr(etap);
            }
            SampledSpectrum::splat(ft)
        }
    }

    /// Samples reflection or refraction in proportion to the Fresnel terms.
    pub fn sample_f(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        self.sample_f_restricted(wo, uc, u, mode, Restrict::Both)
    }

    /// [`sample_f`](Self::sample_f) limited to reflection or transmission (pbrt-v4's
    /// `BxDFReflTransFlags`), as layered BSDFs need.
    pub fn sample_f_restricted(
        &self,
        wo: Vec3,
        uc: f32,
        u: Vec2,
        mode: TransportMode,
        restrict: Restrict,
    ) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        if self.is_specular() {
            let (r, t) = restrict.apply(fr_dielectric(cos_theta(wo), self.eta));
            if r + t <= 0.0 {
                return None;
            }
            if uc < r / (r + t) {
                let wi = Vec3::new(-wo.x, -wo.y, wo.z);
                let fr = SampledSpectrum::splat(r / abs_cos_theta(wi));
                return Some(BsdfSample::new(
                    fr,
                    wi,
                    r / (r + t),
                    BsdfFlags::SPECULAR_REFLECTION,
                ));
            }
            let (wi, etap) = refract(wo, Vec3::Z, self.eta)?;
            if wi.z == 0.0 {
                return None;
            }
            let mut ft = t / abs_cos_theta(wi);
            if mode == TransportMode::Radiance {
                ft /= sqr(etap);
            }
            let mut s = BsdfSample::new(
                SampledSpectrum::splat(ft),
                wi,
                t / (r + t),
                BsdfFlags::SPECULAR_TRANSMISSION,
            );
            s.eta = etap;
            return Some(s);
        }
        let d = &self.distrib;
        let wm = d.sample_wm(wo, u);
        let (r, t) = restrict.apply(fr_dielectric(wo.dot(wm), self.eta));
        if r + t <= 0.0 {
            return None;
        }
        if uc < r / (r + t) {
            let wi = reflect(wo, wm);
            if !same_hemisphere(wo, wi) {
                return None;
            }
            let pdf = d.pdf(wo, wm) / (4.0 * wo.dot(wm).abs()) * r / (r + t);
            let f = d.d(wm) * d.g(wo, wi) * r / (4.0 * cos_theta(wi) * cos_theta(wo)).abs();
            if (pdf.is_nan() || pdf <= 0.0) || !f.is_finite() {
                return None;
            }
            Some(BsdfSample::new(
                SampledSpectrum::splat(f),
                wi,
                pdf,
                BsdfFlags::GLOSSY_REFLECTION,
            ))
        } else {
            let (wi, etap) = refract(wo, wm, self.eta)?;
            if same_hemisphere(wo, wi) || wi.z == 0.0 {
                return None;
            }
            let denom = sqr(wi.dot(wm) + wo.dot(wm) / etap);
            let dwm_dwi = wi.dot(wm).abs() / denom;
            let pdf = d.pdf(wo, wm) * dwm_dwi * t / (r + t);
            let mut ft = t
                * d.d(wm)
                * d.g(wo, wi)
                * (wi.dot(wm) * wo.dot(wm) / (cos_theta(wi) * cos_theta(wo) * denom)).abs();
            if mode == TransportMode::Radiance {
                ft /= sqr(etap);
            }
            if (pdf.is_nan() || pdf <= 0.0) || !ft.is_finite() {
                return None;
            }
            let mut s = BsdfSample::new(
                SampledSpectrum::splat(ft),
                wi,
                pdf,
                BsdfFlags::GLOSSY_TRANSMISSION,
            );
            s.eta = etap;
            Some(s)
        }
    }

    /// Density of [`sample_f`](Self::sample_f) (0 when specular).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.pdf_restricted(wo, wi, Restrict::Both)
    }

    /// Density of [`sample_f_restricted`](Self::sample_f_restricted).
    pub fn pdf_restricted(&self, wo: Vec3, wi: Vec3, restrict: Restrict) -> f32 {
        if self.is_specular() {
            return 0.0;
        }
        let Some((wm, etap, reflect)) = self.half_vector(wo, wi) else {
            return 0.0;
        };
        let (r, t) = restrict.apply(fr_dielectric(wo.dot(wm), self.eta));
        if r + t <= 0.0 {
            return 0.0;
        }
        let d = &self.distrib;
        if reflect {
            d.pdf(wo, wm) / (4.0 * wo.dot(wm).abs()) * r / (r + t)
        } else {
            let denom = sqr(wi.dot(wm) + wo.dot(wm) / etap);
            let dwm_dwi = wi.dot(wm).abs() / denom;
            d.pdf(wo, wm) * dwm_dwi * t / (r + t)
        }
    }
}

/// A thin dielectric sheet: light reflects or passes straight through, summing internal bounces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThinDielectricBxdf {
    /// Index of the sheet relative to the outside.
    pub eta: f32,
}

impl ThinDielectricBxdf {
    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags(BsdfFlags::SPECULAR_REFLECTION.0 | BsdfFlags::SPECULAR_TRANSMISSION.0)
    }

    /// Samples reflection or straight transmission.
    pub fn sample_f(&self, wo: Vec3, uc: f32) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let mut r = fr_dielectric(abs_cos_theta(wo), self.eta);
        let mut t = 1.0 - r;
        if r < 1.0 {
            r += sqr(t) * r / (1.0 - sqr(r));
            t = 1.0 - r;
        }
        let c = abs_cos_theta(wo);
        if uc < r / (r + t) {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            Some(BsdfSample::new(
                SampledSpectrum::splat(r / c),
                wi,
                r / (r + t),
                BsdfFlags::SPECULAR_REFLECTION,
            ))
        } else {
            Some(BsdfSample::new(
                SampledSpectrum::splat(t / c),
                -wo,
                t / (r + t),
                BsdfFlags::SPECULAR_TRANSMISSION,
            ))
        }
    }
}
