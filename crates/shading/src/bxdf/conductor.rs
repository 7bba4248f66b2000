//! Conductors (pbrt-v4 `ConductorBxDF`): a smooth or Trowbridge-Reitz rough surface with complex
//! Fresnel reflectance from eta and k per wavelength. A mirror is a smooth conductor whose Fresnel term is
//! replaced by a fixed reflectance.

use super::fresnel::fr_complex;
use super::microfacet::TrowbridgeReitz;
use super::{abs_cos_theta, same_hemisphere, BsdfFlags, BsdfSample};
use cherenkov_core::math::{reflect, Vec2, Vec3};
use cherenkov_core::spectrum::{SampledSpectrum, N_WAVELENGTHS};

/// Where a conductor's reflectance comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConductorFresnel {
    /// Complex index (eta, k) per wavelength.
    Complex {
        /// Real part.
        eta: SampledSpectrum,
        /// Imaginary part.
        k: SampledSpectrum,
    },
    /// A fixed reflectance at every angle (pbrt-v3 `mirror`, FresnelNoOp times Kr).
    Constant(SampledSpectrum),
}

impl ConductorFresnel {
    /// Reflectance at `cos_theta`.
    #[inline]
    pub fn eval(&self, cos_theta: f32) -> SampledSpectrum {
        match self {
            ConductorFresnel::Complex { eta, k } => {
                let mut r = [0.0; N_WAVELENGTHS];
                for (i, ri) in r.iter_mut().enumerate() {
                    *ri = fr_complex(cos_theta.abs(), eta[i], k[i]);
                }
                SampledSpectrum(r)
            }
            ConductorFresnel::Constant(r) => *r,
        }
    }
}

/// A conducting surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConductorBxdf {
    /// Microfacet distribution (effectively smooth = perfect mirror).
    pub distrib: TrowbridgeReitz,
    /// Reflectance.
    pub fresnel: ConductorFresnel,
}

impl ConductorBxdf {
    /// Value for a pair of local directions (0 when smooth).
    pub fn f(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        if !same_hemisphere(wo, wi) || self.distrib.effectively_smooth() {
            return SampledSpectrum::zero();
        }
        let (co, ci) = (abs_cos_theta(wo), abs_cos_theta(wi));
        if ci == 0.0 || co == 0.0 {
            return SampledSpectrum::zero();
        }
        let wm = wi + wo;
        if wm.length_squared() == 0.0 {
            return SampledSpectrum::zero();
        }
        let wm = wm.normalize();
        let f = self.fresnel.eval(wo.dot(wm).abs());
        f * (self.distrib.d(wm) * self.distrib.g(wo, wi) / (4.0 * ci * co))
    }

    /// Samples the mirror direction or a visible microfacet normal.
    pub fn sample_f(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        if self.distrib.effectively_smooth() {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            let c = abs_cos_theta(wi);
            let f = self.fresnel.eval(c) * (1.0 / c);
            return Some(BsdfSample::new(f, wi, 1.0, BsdfFlags::SPECULAR_REFLECTION));
        }
        let wm = self.distrib.sample_wm(wo, u);
        let wi = reflect(wo, wm);
        if !same_hemisphere(wo, wi) {
            return None;
        }
        let pdf = self.distrib.pdf(wo, wm) / (4.0 * wo.dot(wm).abs());
        let (co, ci) = (abs_cos_theta(wo), abs_cos_theta(wi));
        if ci == 0.0 || co == 0.0 || (pdf.is_nan() || pdf <= 0.0) {
            return None;
        }
        let f = self.fresnel.eval(wo.dot(wm).abs())
            * (self.distrib.d(wm) * self.distrib.g(wo, wi) / (4.0 * ci * co));
        Some(BsdfSample::new(f, wi, pdf, BsdfFlags::GLOSSY_REFLECTION))
    }

    /// Density of [`sample_f`](Self::sample_f) (0 when smooth).
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if !same_hemisphere(wo, wi) || self.distrib.effectively_smooth() {
            return 0.0;
        }
        let wm = wo + wi;
        if wm.length_squared() == 0.0 {
            return 0.0;
        }
        let wm = wm.normalize();
        let wm = if wm.z < 0.0 { -wm } else { wm };
        self.distrib.pdf(wo, wm) / (4.0 * wo.dot(wm).abs())
    }

    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        if self.distrib.effectively_smooth() {
            BsdfFlags::SPECULAR_REFLECTION
        } else {
            BsdfFlags::GLOSSY_REFLECTION
        }
    }
}
