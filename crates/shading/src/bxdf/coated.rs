//! A dielectric coating over a diffuse base, for pbrt-v4's `coateddiffuse` (which pbrt evaluates by a
//! stochastic random walk between the layers). This is a deterministic approximation in the style of
//! Weidlich & Wilkie 2007 / Mitsuba's `plastic`: a smooth or rough dielectric reflection lobe on top,
//! plus the base seen through the coating,
//! `f_d = (1 - F(wo)) (1 - F(wi)) R / (pi eta^2 (1 - R F_dr,int))`,
//! where F_dr,int is the coating's hemispherical internal reflectance. The coating does not absorb
//! (pbrt-v4's default albedo 0), so its thickness does not matter.

use super::fresnel::fr_dielectric;
use super::microfacet::TrowbridgeReitz;
use super::{abs_cos_theta, same_hemisphere, BsdfFlags, BsdfSample};
use cherenkov_core::math::{reflect, Vec2, Vec3, INV_PI};
use cherenkov_core::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use cherenkov_core::spectrum::SampledSpectrum;

/// Hemispherical (cosine-weighted) average of the Fresnel reflectance from outside, `eta` = inside/outside.
pub fn diffuse_fresnel_external(eta: f32) -> f32 {
    // Integral of F(mu) 2 mu d mu = integral of F(sqrt(x)) dx over [0, 1]; midpoint rule.
    let n = 64;
    (0..n)
        .map(|i| fr_dielectric(((i as f32 + 0.5) / n as f32).sqrt(), eta))
        .sum::<f32>()
        / n as f32
}

/// A coated diffuse surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoatedDiffuseBxdf {
    /// Base albedo.
    pub r: SampledSpectrum,
    /// Coating index (> 1).
    pub eta: f32,
    /// Coating roughness.
    pub distrib: TrowbridgeReitz,
    /// Internal diffuse reflectance of the coating.
    fdr_int: f32,
}

impl CoatedDiffuseBxdf {
    /// A coating of index `eta` (clamped to > 1) over albedo `r`.
    pub fn new(r: SampledSpectrum, eta: f32, distrib: TrowbridgeReitz) -> CoatedDiffuseBxdf {
        let eta = if eta.is_finite() {
            eta.max(1.0001)
        } else {
            1.5
        };
        let fdr_ext = diffuse_fresnel_external(eta);
        let fdr_int = 1.0 - (1.0 - fdr_ext) / (eta * eta);
        CoatedDiffuseBxdf {
            r: r.map(|v| v.clamp(0.0, 1.0)),
            eta,
            distrib,
            fdr_int,
        }
    }

    fn smooth(&self) -> bool {
        self.distrib.effectively_smooth()
    }

    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        let coat = if self.smooth() {
            BsdfFlags::SPECULAR_REFLECTION
        } else {
            BsdfFlags::GLOSSY_REFLECTION
        };
        if self.r.is_black() {
            coat
        } else {
            coat | BsdfFlags::DIFFUSE_REFLECTION
        }
    }

    fn spec_prob(&self, cos_o: f32) -> f32 {
        if self.r.is_black() {
            return 1.0;
        }
        let f = fr_dielectric(cos_o, self.eta);
        let d = (1.0 - f) * self.r.average();
        (f / (f + d)).clamp(0.1, 0.9)
    }

    fn diffuse(&self, co: f32, ci: f32) -> SampledSpectrum {
        let t = (1.0 - fr_dielectric(co, self.eta)) * (1.0 - fr_dielectric(ci, self.eta))
            / (self.eta * self.eta)
            * INV_PI;
        self.r.map(|r| r / (1.0 - r * self.fdr_int)) * t
    }

    fn glossy(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (co, ci) = (abs_cos_theta(wo), abs_cos_theta(wi));
        let wm = wo + wi;
        if co == 0.0 || ci == 0.0 || wm.length_squared() == 0.0 {
            return 0.0;
        }
        let wm = wm.normalize();
        let f = fr_dielectric(wo.dot(wm).abs(), self.eta);
        self.distrib.d(wm) * self.distrib.g(wo, wi) * f / (4.0 * ci * co)
    }

    fn glossy_pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let wm = (wo + wi).normalize_or_zero();
        if wm == Vec3::ZERO {
            return 0.0;
        }
        let wm = if wm.z < 0.0 { -wm } else { wm };
        self.distrib.pdf(wo, wm) / (4.0 * wo.dot(wm).abs())
    }

    /// Value (the delta coat of a smooth coating excluded).
    pub fn f(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        if !same_hemisphere(wo, wi) {
            return SampledSpectrum::zero();
        }
        let (co, ci) = (abs_cos_theta(wo), abs_cos_theta(wi));
        let d = self.diffuse(co, ci);
        if self.smooth() {
            d
        } else {
            d + SampledSpectrum::splat(self.glossy(wo, wi))
        }
    }

    /// Density (the delta coat of a smooth coating excluded).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !same_hemisphere(wo, wi) {
            return 0.0;
        }
        let ps = self.spec_prob(abs_cos_theta(wo));
        let pd = (1.0 - ps) * cosine_hemisphere_pdf(abs_cos_theta(wi));
        if self.smooth() {
            pd
        } else {
            pd + ps * self.glossy_pdf(wo, wi)
        }
    }

    /// Samples the coat or the base.
    pub fn sample_f(&self, wo: Vec3, uc: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let co = abs_cos_theta(wo);
        let ps = self.spec_prob(co);
        if uc < ps {
            if self.smooth() {
                let wi = Vec3::new(-wo.x, -wo.y, wo.z);
                let f = fr_dielectric(co, self.eta) / co;
                return Some(BsdfSample::new(
                    SampledSpectrum::splat(f),
                    wi,
                    ps,
                    BsdfFlags::SPECULAR_REFLECTION,
                ));
            }
            let mut wm = self.distrib.sample_wm(wo, u);
            if wo.z < 0.0 {
                wm = -wm;
            }
            let wi = reflect(wo, wm);
            if !same_hemisphere(wo, wi) {
                return None;
            }
            let pdf = self.pdf(wo, wi);
            if pdf.is_nan() || pdf <= 0.0 {
                return None;
            }
            return Some(BsdfSample::new(
                self.f(wo, wi),
                wi,
                pdf,
                BsdfFlags::GLOSSY_REFLECTION,
            ));
        }
        let mut wi = sample_cosine_hemisphere(u);
        if wo.z < 0.0 {
            wi.z = -wi.z;
        }
        let pdf = self.pdf(wo, wi);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        Some(BsdfSample::new(
            self.f(wo, wi),
            wi,
            pdf,
            BsdfFlags::DIFFUSE_REFLECTION,
        ))
    }
}
