//! pbrt-v3's BSDF made of several BxDF lobes, with its sampling rule: choose one lobe uniformly, sample
//! it, and (for a non-delta lobe) sum the values and average the densities of all lobes. pbrt-v3's
//! `plastic`, `substrate`, `uber` and `translucent` materials are built from these lobes exactly.

use super::fresnel::{fr_dielectric, fr_schlick, refract};
use super::microfacet::TrowbridgeReitz;
use super::{abs_cos_theta, cos_theta, same_hemisphere, BsdfFlags, BsdfSample, TransportMode};
use cherenkov_core::math::{reflect, sqr, Vec2, Vec3, INV_PI, PI};
use cherenkov_core::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use cherenkov_core::spectrum::SampledSpectrum;

/// Most lobes one [`Lobes`] holds.
pub const MAX_LOBES: usize = 5;

/// The Fresnel term of a pbrt-v3 lobe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LobeFresnel {
    /// Dielectric Fresnel with pbrt-v3's (eta_i, eta_t) pair, eta_i on the +z side.
    Dielectric {
        /// Index on the side of +z.
        eta_i: f32,
        /// Index on the side of -z.
        eta_t: f32,
    },
    /// No Fresnel factor (1).
    One,
}

impl LobeFresnel {
    #[inline]
    fn eval(&self, cos_i: f32) -> f32 {
        match self {
            LobeFresnel::Dielectric { eta_i, eta_t } => fr_dielectric(cos_i, eta_t / eta_i),
            LobeFresnel::One => 1.0,
        }
    }
}

/// One lobe.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lobe {
    /// Lambertian reflection.
    Lambert(SampledSpectrum),
    /// Lambertian transmission.
    LambertTransmission(SampledSpectrum),
    /// Torrance-Sparrow microfacet reflection.
    MicrofacetReflection {
        /// Scale.
        r: SampledSpectrum,
        /// Distribution.
        distrib: TrowbridgeReitz,
        /// Fresnel term.
        fresnel: LobeFresnel,
    },
    /// Walter et al. microfacet transmission through an interface of relative index `eta` (-z over +z).
    MicrofacetTransmission {
        /// Scale.
        t: SampledSpectrum,
        /// Distribution.
        distrib: TrowbridgeReitz,
        /// Relative index.
        eta: f32,
    },
    /// Perfect mirror reflection.
    SpecularReflection {
        /// Scale.
        r: SampledSpectrum,
        /// Fresnel term.
        fresnel: LobeFresnel,
    },
    /// Perfect refraction (eta 1: straight through).
    SpecularTransmission {
        /// Scale.
        t: SampledSpectrum,
        /// Relative index (-z over +z).
        eta: f32,
    },
    /// Ashikhmin-Shirley's FresnelBlend: diffuse `rd` under a glossy coat of normal reflectance `rs`.
    FresnelBlend {
        /// Diffuse reflectance.
        rd: SampledSpectrum,
        /// Specular reflectance at normal incidence.
        rs: SampledSpectrum,
        /// Distribution of the coat.
        distrib: TrowbridgeReitz,
    },
}

#[inline]
fn pow5(v: f32) -> f32 {
    (v * v) * (v * v) * v
}

fn wo_side(wm: Vec3, wo: Vec3) -> Vec3 {
    if wo.z < 0.0 {
        -wm
    } else {
        wm
    }
}

impl Lobe {
    /// Lobe type.
    pub fn flags(&self) -> BsdfFlags {
        match self {
            Lobe::Lambert(_) => BsdfFlags::DIFFUSE_REFLECTION,
            Lobe::LambertTransmission(_) => BsdfFlags::DIFFUSE_TRANSMISSION,
            Lobe::MicrofacetReflection { .. } | Lobe::FresnelBlend { .. } => {
                BsdfFlags::GLOSSY_REFLECTION
            }
            Lobe::MicrofacetTransmission { .. } => BsdfFlags::GLOSSY_TRANSMISSION,
            Lobe::SpecularReflection { .. } => BsdfFlags::SPECULAR_REFLECTION,
            Lobe::SpecularTransmission { .. } => BsdfFlags::SPECULAR_TRANSMISSION,
        }
    }

    fn f(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> SampledSpectrum {
        let zero = SampledSpectrum::zero();
        match *self {
            Lobe::Lambert(r) => r * INV_PI,
            Lobe::LambertTransmission(t) => t * INV_PI,
            Lobe::MicrofacetReflection {
                r,
                distrib,
                fresnel,
            } => {
                let (co, ci) = (abs_cos_theta(wo), abs_cos_theta(wi));
                let wh = wi + wo;
                if co == 0.0 || ci == 0.0 || wh.length_squared() == 0.0 {
                    return zero;
                }
                let wh = wh.normalize();
                let whf = if wh.z < 0.0 { -wh } else { wh };
                let f = fresnel.eval(wi.dot(whf));
                r * (distrib.d(wh) * distrib.g(wo, wi) * f / (4.0 * ci * co))
            }
            Lobe::MicrofacetTransmission { t, distrib, eta } => {
                let (co, ci) = (cos_theta(wo), cos_theta(wi));
                if co == 0.0 || ci == 0.0 {
                    return zero;
                }
                let e = if co > 0.0 { eta } else { 1.0 / eta };
                let wh = (wo + wi * e).normalize_or_zero();
                if wh == Vec3::ZERO {
                    return zero;
                }
                let wh = if wh.z < 0.0 { -wh } else { wh };
                if wo.dot(wh) * wi.dot(wh) > 0.0 {
                    return zero;
                }
                let f = fr_dielectric(wo.dot(wh), eta);
                let sqrt_denom = wo.dot(wh) + e * wi.dot(wh);
                let factor = if mode == TransportMode::Radiance {
                    1.0 / e
                } else {
                    1.0
                };
                let v = distrib.d(wh)
                    * distrib.g(wo, wi)
                    * e
                    * e
                    * wi.dot(wh).abs()
                    * wo.dot(wh).abs()
                    * factor
                    * factor
                    / (ci * co * sqrt_denom * sqrt_denom);
                t * ((1.0 - f) * v.abs())
            }
            Lobe::SpecularReflection { .. } | Lobe::SpecularTransmission { .. } => zero,
            Lobe::FresnelBlend { rd, rs, distrib } => {
                let (co, ci) = (abs_cos_theta(wo), abs_cos_theta(wi));
                let diffuse = rd
                    * (SampledSpectrum::one() - rs)
                    * ((28.0 / (23.0 * PI))
                        * (1.0 - pow5(1.0 - 0.5 * ci))
                        * (1.0 - pow5(1.0 - 0.5 * co)));
                let wh = wi + wo;
                if wh.length_squared() == 0.0 {
                    return zero;
                }
                let wh = wh.normalize();
                let dot = wi.dot(wh).abs();
                let mut spec = SampledSpectrum::zero();
                let denom = 4.0 * dot * ci.max(co);
                if denom > 0.0 {
                    let dd = distrib.d(wh) / denom;
                    for i in 0..spec.0.len() {
                        spec.0[i] = dd * fr_schlick(rs.0[i], dot);
                    }
                }
                diffuse + spec
            }
        }
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        match *self {
            Lobe::Lambert(_) => {
                if same_hemisphere(wo, wi) {
                    cosine_hemisphere_pdf(abs_cos_theta(wi))
                } else {
                    0.0
                }
            }
            Lobe::LambertTransmission(_) => {
                if same_hemisphere(wo, wi) {
                    0.0
                } else {
                    cosine_hemisphere_pdf(abs_cos_theta(wi))
                }
            }
            Lobe::MicrofacetReflection { distrib, .. } => {
                if !same_hemisphere(wo, wi) {
                    return 0.0;
                }
                let wh = (wo + wi).normalize_or_zero();
                if wh == Vec3::ZERO {
                    return 0.0;
                }
                distrib.pdf(wo, wh) / (4.0 * wo.dot(wh).abs())
            }
            Lobe::MicrofacetTransmission { distrib, eta, .. } => {
                if same_hemisphere(wo, wi) {
                    return 0.0;
                }
                let e = if cos_theta(wo) > 0.0 { eta } else { 1.0 / eta };
                let wh = (wo + wi * e).normalize_or_zero();
                // Only microfacets visible from wo can be sampled.
                if wh == Vec3::ZERO
                    || wo.dot(wh) * wi.dot(wh) > 0.0
                    || wo.dot(wo_side(wh, wo)) <= 0.0
                {
                    return 0.0;
                }
                let sqrt_denom = wo.dot(wh) + e * wi.dot(wh);
                let dwh_dwi = (e * e * wi.dot(wh) / (sqrt_denom * sqrt_denom)).abs();
                distrib.pdf(wo, wh) * dwh_dwi
            }
            Lobe::SpecularReflection { .. } | Lobe::SpecularTransmission { .. } => 0.0,
            Lobe::FresnelBlend { distrib, .. } => {
                if !same_hemisphere(wo, wi) {
                    return 0.0;
                }
                let wh = (wo + wi).normalize_or_zero();
                if wh == Vec3::ZERO {
                    return 0.0;
                }
                let pdf_wh = distrib.pdf(wo, wh);
                0.5 * (cosine_hemisphere_pdf(abs_cos_theta(wi)) + pdf_wh / (4.0 * wo.dot(wh).abs()))
            }
        }
    }

    /// Samples this lobe alone (f of this lobe only).
    fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let cosine = |wo: Vec3| {
            let mut wi = sample_cosine_hemisphere(u);
            if wo.z < 0.0 {
                wi.z = -wi.z;
            }
            wi
        };
        let (wi, eta) = match *self {
            Lobe::Lambert(_) => (cosine(wo), 1.0),
            Lobe::LambertTransmission(_) => (-cosine(wo) * Vec3::new(-1.0, -1.0, 1.0), 1.0),
            Lobe::MicrofacetReflection { distrib, .. } => {
                let wh = wo_side(distrib.sample_wm(wo, u), wo);
                if wo.dot(wh) < 0.0 {
                    return None;
                }
                (reflect(wo, wh), 1.0)
            }
            Lobe::MicrofacetTransmission { distrib, eta, .. } => {
                // Refract about the +z-facing normal: `eta` is the index below over the index above.
                let wh = distrib.sample_wm(wo, u);
                if wo.dot(wo_side(wh, wo)) < 0.0 {
                    return None;
                }
                let (wi, etap) = refract(wo, wh, eta)?;
                (wi, etap)
            }
            Lobe::SpecularReflection { r, fresnel } => {
                let wi = Vec3::new(-wo.x, -wo.y, wo.z);
                let c = abs_cos_theta(wi);
                if c == 0.0 {
                    return None;
                }
                let f = r * (fresnel.eval(cos_theta(wi)) / c);
                return Some(BsdfSample::new(f, wi, 1.0, self.flags()));
            }
            Lobe::SpecularTransmission { t, eta } => {
                let (wi, etap) = refract(wo, Vec3::Z, eta)?;
                let c = abs_cos_theta(wi);
                if c == 0.0 {
                    return None;
                }
                let mut ft = t * ((1.0 - fr_dielectric(cos_theta(wo), eta)) / c);
                if mode == TransportMode::Radiance {
                    ft *= 1.0 / sqr(etap);
                }
                let mut s = BsdfSample::new(ft, wi, 1.0, self.flags());
                s.eta = etap;
                return Some(s);
            }
            Lobe::FresnelBlend { distrib, .. } => {
                if uc < 0.5 {
                    (cosine(wo), 1.0)
                } else {
                    let wh = wo_side(distrib.sample_wm(wo, u), wo);
                    let wi = reflect(wo, wh);
                    if !same_hemisphere(wo, wi) {
                        return None;
                    }
                    (wi, 1.0)
                }
            }
        };
        let pdf = self.pdf(wo, wi);
        if (pdf.is_nan() || pdf <= 0.0) || wi.z == 0.0 {
            return None;
        }
        let mut s = BsdfSample::new(self.f(wo, wi, mode), wi, pdf, self.flags());
        s.eta = eta;
        Some(s)
    }
}

/// Up to [`MAX_LOBES`] lobes with pbrt-v3's combination rules.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lobes {
    lobes: [Lobe; MAX_LOBES],
    n: usize,
}

impl Default for Lobes {
    fn default() -> Self {
        Lobes {
            lobes: [Lobe::Lambert(SampledSpectrum::zero()); MAX_LOBES],
            n: 0,
        }
    }
}

impl Lobes {
    /// Adds a lobe (ignored once full, or if it is black).
    pub fn push(&mut self, lobe: Lobe) {
        let black = match lobe {
            Lobe::Lambert(s) | Lobe::LambertTransmission(s) => s.is_black(),
            Lobe::MicrofacetReflection { r, .. } | Lobe::SpecularReflection { r, .. } => {
                r.is_black()
            }
            Lobe::MicrofacetTransmission { t, .. } | Lobe::SpecularTransmission { t, .. } => {
                t.is_black()
            }
            Lobe::FresnelBlend { rd, rs, .. } => rd.is_black() && rs.is_black(),
        };
        if !black && self.n < MAX_LOBES {
            self.lobes[self.n] = lobe;
            self.n += 1;
        }
    }

    /// The lobes present.
    pub fn lobes(&self) -> &[Lobe] {
        &self.lobes[..self.n]
    }

    /// Union of the lobes' types.
    pub fn flags(&self) -> BsdfFlags {
        self.lobes()
            .iter()
            .fold(BsdfFlags::NONE, |f, l| f | l.flags())
    }

    /// Sum of the reflection lobes (same side) or the transmission lobes (opposite sides).
    pub fn f(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> SampledSpectrum {
        let want = if same_hemisphere(wo, wi) {
            BsdfFlags::REFLECTION
        } else {
            BsdfFlags::TRANSMISSION
        };
        let mut f = SampledSpectrum::zero();
        for l in self.lobes() {
            if l.flags().intersects(want) {
                f += l.f(wo, wi, mode);
            }
        }
        f
    }

    /// Mean of the lobes' densities.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.n == 0 {
            return 0.0;
        }
        self.lobes().iter().map(|l| l.pdf(wo, wi)).sum::<f32>() / self.n as f32
    }

    /// Chooses a lobe with `uc`, samples it, and combines as pbrt-v3 does.
    pub fn sample_f(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if self.n == 0 || wo.z == 0.0 {
            return None;
        }
        let x = uc * self.n as f32;
        let k = (x as usize).min(self.n - 1);
        let uc2 = (x - k as f32).clamp(0.0, 0.999_999_94);
        let mut s = self.lobes[k].sample(wo, uc2, u, mode)?;
        if s.flags.is_specular() {
            s.pdf /= self.n as f32;
            return Some(s);
        }
        s.pdf = self.pdf(wo, s.wi);
        s.f = self.f(wo, s.wi, mode);
        Some(s)
    }
}
