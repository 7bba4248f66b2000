//! [`Bsdf`]: a BxDF with the shading frame of the hit, in world space. It refuses directions whose side
//! of the geometric normal contradicts the lobe (reflection with `wi` behind the surface, transmission
//! with `wi` in front), as pbrt does, so interpolated normals cannot leak light through a surface.

use crate::bxdf::conductor::ConductorBxdf;
use crate::bxdf::dielectric::{DielectricBxdf, ThinDielectricBxdf};
use crate::bxdf::diffuse::{DiffuseBxdf, DiffuseTransmissionBxdf};
use crate::bxdf::layered::CoatedDiffuseBxdf;
use crate::bxdf::lobes::{Lobe, Lobes};
use crate::bxdf::microfacet::TrowbridgeReitz;
use crate::bxdf::{BsdfFlags, BsdfSample, TransportMode};
use cherenkov_core::math::{Frame, Vec2, Vec3};
use cherenkov_core::spectrum::SampledSpectrum;
use cherenkov_core::SurfaceHit;

/// The closed set of BxDFs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bxdf {
    /// Lambertian.
    Diffuse(DiffuseBxdf),
    /// Diffuse reflection and transmission.
    DiffuseTransmission(DiffuseTransmissionBxdf),
    /// Smooth or rough conductor (also the mirror).
    Conductor(ConductorBxdf),
    /// Smooth or rough dielectric interface.
    Dielectric(DielectricBxdf),
    /// Thin dielectric sheet.
    ThinDielectric(ThinDielectricBxdf),
    /// Dielectric coat over a diffuse base (stochastic layered evaluation).
    CoatedDiffuse(CoatedDiffuseBxdf),
    /// pbrt-v3 multi-lobe BSDF (plastic, substrate, uber, translucent).
    Lobes(Lobes),
}

impl Bxdf {
    /// The narrowest glossy microfacet lobe's alpha (larger of its two), if it has one that is not
    /// effectively smooth: how sharp a glossy highlight is, for integrators that must decide whether a
    /// density estimate can resolve it.
    pub fn sharpest_glossy_alpha(&self) -> Option<f32> {
        let glossy =
            |d: &TrowbridgeReitz| (!d.effectively_smooth()).then_some(d.alpha_x.max(d.alpha_y));
        match self {
            Bxdf::Diffuse(_) | Bxdf::DiffuseTransmission(_) | Bxdf::ThinDielectric(_) => None,
            Bxdf::Conductor(b) => glossy(&b.distrib),
            Bxdf::Dielectric(b) => glossy(&b.distrib),
            Bxdf::CoatedDiffuse(b) => glossy(&b.top.distrib),
            Bxdf::Lobes(b) => b
                .lobes()
                .iter()
                .filter_map(|l| match l {
                    Lobe::MicrofacetReflection { distrib, .. }
                    | Lobe::MicrofacetTransmission { distrib, .. }
                    | Lobe::FresnelBlend { distrib, .. } => glossy(distrib),
                    _ => None,
                })
                .reduce(f32::min),
        }
    }

    /// Value in the local frame.
    pub fn f(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> SampledSpectrum {
        match self {
            Bxdf::Diffuse(b) => b.f(wo, wi),
            Bxdf::DiffuseTransmission(b) => b.f(wo, wi),
            Bxdf::Conductor(b) => b.f(wo, wi),
            Bxdf::Dielectric(b) => b.f(wo, wi, mode),
            Bxdf::ThinDielectric(_) => SampledSpectrum::zero(),
            Bxdf::CoatedDiffuse(b) => b.f(wo, wi, mode),
            Bxdf::Lobes(b) => b.f(wo, wi, mode),
        }
    }

    /// Sample in the local frame.
    pub fn sample_f(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        match self {
            Bxdf::Diffuse(b) => b.sample_f(wo, u),
            Bxdf::DiffuseTransmission(b) => b.sample_f(wo, uc, u),
            Bxdf::Conductor(b) => b.sample_f(wo, u),
            Bxdf::Dielectric(b) => b.sample_f(wo, uc, u, mode),
            Bxdf::ThinDielectric(b) => b.sample_f(wo, uc),
            Bxdf::CoatedDiffuse(b) => b.sample_f(wo, uc, u, mode),
            Bxdf::Lobes(b) => b.sample_f(wo, uc, u, mode),
        }
    }

    /// Density in the local frame.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        match self {
            Bxdf::Diffuse(b) => b.pdf(wo, wi),
            Bxdf::DiffuseTransmission(b) => b.pdf(wo, wi),
            Bxdf::Conductor(b) => b.pdf(wo, wi),
            Bxdf::Dielectric(b) => b.pdf(wo, wi),
            Bxdf::ThinDielectric(_) => 0.0,
            Bxdf::CoatedDiffuse(b) => b.pdf(wo, wi, mode),
            Bxdf::Lobes(b) => b.pdf(wo, wi),
        }
    }

    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        match self {
            Bxdf::Diffuse(b) => b.flags(),
            Bxdf::DiffuseTransmission(b) => b.flags(),
            Bxdf::Conductor(b) => b.flags(),
            Bxdf::Dielectric(b) => b.flags(),
            Bxdf::ThinDielectric(b) => b.flags(),
            Bxdf::CoatedDiffuse(b) => b.flags(),
            Bxdf::Lobes(b) => b.flags(),
        }
    }
}

/// A BxDF placed on a surface: shading frame, geometric normal and the BxDF. Plain data, no allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bsdf {
    frame: Frame,
    ng: Vec3,
    bxdf: Bxdf,
}

impl Bsdf {
    /// The BxDF `bxdf` in the shading frame of `hit`.
    pub fn new(hit: &SurfaceHit, bxdf: Bxdf) -> Bsdf {
        Bsdf {
            frame: hit.shading_frame(),
            ng: hit.ng,
            bxdf,
        }
    }

    /// A BxDF in an explicit frame with geometric normal `ng` (tests, media boundaries).
    pub fn from_frame(frame: Frame, ng: Vec3, bxdf: Bxdf) -> Bsdf {
        Bsdf { frame, ng, bxdf }
    }

    /// The shading frame.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The BxDF.
    pub fn bxdf(&self) -> &Bxdf {
        &self.bxdf
    }

    /// World -> local.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        self.frame.to_local(v)
    }

    /// Local -> world.
    #[inline]
    pub fn from_local(&self, v: Vec3) -> Vec3 {
        self.frame.from_local(v)
    }

    /// True when the geometric normal and the shading frame agree on reflection vs transmission.
    #[inline]
    fn sides_agree(&self, wo: Vec3, wi: Vec3, wo_l: Vec3, wi_l: Vec3) -> bool {
        let geom_reflect = wo.dot(self.ng) * wi.dot(self.ng) > 0.0;
        let shading_reflect = wo_l.z * wi_l.z > 0.0;
        geom_reflect == shading_reflect
    }

    /// For a purely Lambertian BSDF: its value r / pi and the shading normal, so a caller that evaluates
    /// it for many directions (an SPPM visible point) can skip the general path. `None` otherwise.
    pub fn lambertian(&self) -> Option<(SampledSpectrum, Vec3)> {
        match &self.bxdf {
            Bxdf::Diffuse(b) => Some((b.r * cherenkov_core::math::INV_PI, self.frame.n)),
            _ => None,
        }
    }

    /// The geometric normal this BSDF guards light leaks with.
    pub fn geometric_normal(&self) -> Vec3 {
        self.ng
    }

    /// BSDF value for world-space `wo`, `wi` (both pointing away); no cosine; 0 for delta lobes.
    pub fn f(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> SampledSpectrum {
        let (wo_l, wi_l) = (self.to_local(wo), self.to_local(wi));
        if wo_l.z == 0.0 || !self.sides_agree(wo, wi, wo_l, wi_l) {
            return SampledSpectrum::zero();
        }
        let f = self.bxdf.f(wo_l, wi_l, mode);
        if f.has_non_finite() {
            SampledSpectrum::zero()
        } else {
            f
        }
    }

    /// Samples an incident direction; `uc` picks a lobe, `u` the direction.
    pub fn sample_f(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let wo_l = self.to_local(wo);
        if wo_l.z == 0.0 || !self.bxdf.flags().is_non_zero() {
            return None;
        }
        let mut s = self.bxdf.sample_f(wo_l, uc, u, mode)?;
        if s.f.is_black()
            || (s.pdf.is_nan() || s.pdf <= 0.0)
            || s.wi.z == 0.0
            || s.f.has_non_finite()
            || !s.pdf.is_finite()
        {
            return None;
        }
        let wi_l = s.wi;
        s.wi = self.from_local(wi_l);
        if !self.sides_agree(wo, s.wi, wo_l, wi_l) {
            return None;
        }
        Some(s)
    }

    /// Density of [`sample_f`](Self::sample_f) for a world-space pair; 0 for delta lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        let (wo_l, wi_l) = (self.to_local(wo), self.to_local(wi));
        if wo_l.z == 0.0 || !self.sides_agree(wo, wi, wo_l, wi_l) {
            return 0.0;
        }
        let p = self.bxdf.pdf(wo_l, wi_l, mode);
        if p.is_finite() {
            p.max(0.0)
        } else {
            0.0
        }
    }

    /// Lobes present.
    pub fn flags(&self) -> BsdfFlags {
        self.bxdf.flags()
    }

    /// See [`Bxdf::sharpest_glossy_alpha`].
    pub fn sharpest_glossy_alpha(&self) -> Option<f32> {
        self.bxdf.sharpest_glossy_alpha()
    }
}
