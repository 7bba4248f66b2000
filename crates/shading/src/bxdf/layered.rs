//! pbrt-v4's `coateddiffuse`: a dielectric coating (smooth or rough) over a Lambertian base, separated
//! by a non-scattering layer of the given thickness whose unit extinction attenuates by
//! exp(-thickness / |cos|) per crossing. Evaluated as pbrt-v4's `LayeredBxDF` does (Jakob et al.'s
//! stochastic random walk between the two interfaces, with next-event estimation and MIS), the walk's
//! random numbers hashed from the directions so that `f` and `pdf` are deterministic functions.
//! `sample_f` returns a path's throughput with a density that is only proportional
//! (`pdf_is_proportional`); `pdf` is an estimate mixed with a uniform density, as in pbrt-v4.

use super::dielectric::{DielectricBxdf, Restrict};
use super::diffuse::DiffuseBxdf;
use super::{abs_cos_theta, same_hemisphere, BsdfFlags, BsdfSample, TransportMode};
use cherenkov_core::math::{Vec2, Vec3, INV_4PI};
use cherenkov_core::rng::Pcg32;
use cherenkov_core::sampling::power_heuristic;
use cherenkov_core::spectrum::SampledSpectrum;

/// Longest random walk between the layers (pbrt-v4's default `maxdepth`).
const MAX_DEPTH: usize = 10;

/// Coated diffuse surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoatedDiffuseBxdf {
    /// The coating.
    pub top: DielectricBxdf,
    /// The base.
    pub bottom: DiffuseBxdf,
    /// Layer thickness (optical depth at normal incidence).
    pub thickness: f32,
}

fn tr(thickness: f32, w: Vec3) -> f32 {
    if w.z == 0.0 {
        return 0.0;
    }
    (-(thickness / w.z).abs()).exp()
}

fn dir_bits(w: Vec3) -> u64 {
    ((w.x.to_bits() as u64) << 32) ^ ((w.y.to_bits() as u64) << 16) ^ w.z.to_bits() as u64
}

fn flip(mode: TransportMode) -> TransportMode {
    match mode {
        TransportMode::Radiance => TransportMode::Importance,
        TransportMode::Importance => TransportMode::Radiance,
    }
}

struct Rand(Pcg32);

impl Rand {
    fn new(a: u64, b: u64) -> Rand {
        Rand(Pcg32::from_key(&[a, b]))
    }
    fn f(&mut self) -> f32 {
        self.0.next_f32()
    }
    fn u2(&mut self) -> Vec2 {
        Vec2::new(self.f(), self.f())
    }
}

/// The sample if it carries anything.
fn usable(s: Option<BsdfSample>) -> Option<BsdfSample> {
    s.filter(|b| !b.f.is_black() && b.pdf > 0.0 && b.wi.z != 0.0)
}

impl CoatedDiffuseBxdf {
    /// A coating of relative index `eta` and roughness `distrib` over albedo `r`, `thickness` thick.
    pub fn new(
        r: SampledSpectrum,
        eta: f32,
        distrib: super::microfacet::TrowbridgeReitz,
        thickness: f32,
    ) -> CoatedDiffuseBxdf {
        let eta = if eta.is_finite() && eta > 0.0 {
            eta
        } else {
            1.5
        };
        CoatedDiffuseBxdf {
            top: DielectricBxdf { eta, distrib },
            bottom: DiffuseBxdf {
                r: r.map(|v| v.clamp(0.0, 1.0)),
            },
            thickness: if thickness.is_finite() {
                thickness.max(f32::MIN_POSITIVE)
            } else {
                0.01
            },
        }
    }

    fn top_specular(&self) -> bool {
        self.top.flags().is_specular()
    }

    /// Lobes present (pbrt-v4's `LayeredBxDF::Flags`).
    pub fn flags(&self) -> BsdfFlags {
        let mut f = BsdfFlags::REFLECTION;
        if self.top_specular() {
            f = f | BsdfFlags::SPECULAR;
        }
        if !self.bottom.r.is_black() {
            f = f | BsdfFlags::DIFFUSE;
        } else if !self.top_specular() {
            f = f | BsdfFlags::GLOSSY;
        }
        f
    }

    /// Stochastic estimate of the BSDF (deterministic for a given pair of directions).
    pub fn f(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> SampledSpectrum {
        let (mut wo, mut wi) = (wo, wi);
        if wo.z < 0.0 {
            wo = -wo;
            wi = -wi;
        }
        // The base does not transmit: light only leaves on the side it came from.
        if !same_hemisphere(wo, wi) {
            return SampledSpectrum::zero();
        }
        let thickness = self.thickness;
        let mut f = self.top.f(wo, wi, mode);
        let mut rng = Rand::new(dir_bits(wo), dir_bits(wi));
        let uc = rng.f();
        let Some(wos) =
            usable(
                self.top
                    .sample_f_restricted(wo, uc, rng.u2(), mode, Restrict::Transmission),
            )
        else {
            return f;
        };
        let uc = rng.f();
        let Some(wis) = usable(self.top.sample_f_restricted(
            wi,
            uc,
            rng.u2(),
            flip(mode),
            Restrict::Transmission,
        )) else {
            return f;
        };
        let mut beta = wos.f * (abs_cos_theta(wos.wi) / wos.pdf);
        let mut z = thickness;
        let mut w = wos.wi;
        let exit_z = thickness;
        for depth in 0..MAX_DEPTH {
            if depth > 3 && beta.max_value() < 0.25 {
                let q = (1.0 - beta.max_value()).max(0.0);
                if rng.f() < q {
                    break;
                }
                beta /= 1.0 - q;
            }
            z = if z == thickness { 0.0 } else { thickness };
            beta *= tr(thickness, w);
            if z == exit_z {
                // Internal reflection at the coating.
                let uc = rng.f();
                let bs = self
                    .top
                    .sample_f_restricted(-w, uc, rng.u2(), mode, Restrict::Reflection);
                let Some(bs) = usable(bs) else {
                    break;
                };
                beta *= bs.f * (abs_cos_theta(bs.wi) / bs.pdf);
                w = bs.wi;
            } else {
                // At the diffuse base: next-event estimation through the coating towards wi.
                let wt = if self.top_specular() {
                    1.0
                } else {
                    power_heuristic(wis.pdf, self.bottom.pdf(-w, -wis.wi))
                };
                f += beta
                    * self.bottom.f(-w, -wis.wi)
                    * wis.f
                    * (abs_cos_theta(wis.wi) * wt * tr(thickness, wis.wi) / wis.pdf);
                let Some(bs) = usable(self.bottom.sample_f(-w, rng.u2())) else {
                    break;
                };
                beta *= bs.f * (abs_cos_theta(bs.wi) / bs.pdf);
                w = bs.wi;
                if !self.top_specular() {
                    let f_exit = self.top.f(-w, wi, mode);
                    if !f_exit.is_black() {
                        let exit_pdf = self.top.pdf_restricted(-w, wi, Restrict::Transmission);
                        let wt = power_heuristic(bs.pdf, exit_pdf);
                        f += beta * f_exit * (tr(thickness, bs.wi) * wt);
                    }
                }
            }
        }
        f
    }

    /// Samples the coating and, for light that enters it, a random walk between the layers.
    pub fn sample_f(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        let flip_wi = wo.z < 0.0;
        let wo = if flip_wi { -wo } else { wo };
        let bs = self.top.sample_f(wo, uc, u, mode)?;
        if bs.f.is_black() || bs.pdf <= 0.0 || bs.wi.z == 0.0 {
            return None;
        }
        if bs.flags.is_reflective() {
            let mut bs = bs;
            if flip_wi {
                bs.wi = -bs.wi;
            }
            bs.pdf_is_proportional = true;
            return Some(bs);
        }
        let mut w = bs.wi;
        let mut specular_path = bs.flags.is_specular();
        let mut rng = Rand::new(
            dir_bits(wo),
            (uc.to_bits() as u64) << 32 ^ dir_bits(Vec3::new(u.x, u.y, 0.0)),
        );
        let mut f = bs.f * abs_cos_theta(bs.wi);
        let mut pdf = bs.pdf;
        let thickness = self.thickness;
        let mut z = thickness;
        for depth in 0..MAX_DEPTH {
            let rr_beta = f.max_value() / pdf;
            if depth > 3 && rr_beta < 0.25 {
                let q = (1.0 - rr_beta).max(0.0);
                if rng.f() < q {
                    return None;
                }
                pdf *= 1.0 - q;
            }
            if w.z == 0.0 {
                return None;
            }
            z = if z == thickness { 0.0 } else { thickness };
            f *= tr(thickness, w);
            let uc = rng.f();
            let u = rng.u2();
            let s = if z == 0.0 {
                self.bottom.sample_f(-w, u)
            } else {
                self.top.sample_f(-w, uc, u, mode)
            };
            let s = usable(s)?;
            f *= s.f;
            pdf *= s.pdf;
            specular_path &= s.flags.is_specular();
            w = s.wi;
            if s.flags.is_transmissive() {
                let mut flags = if same_hemisphere(wo, w) {
                    BsdfFlags::REFLECTION
                } else {
                    BsdfFlags::TRANSMISSION
                };
                flags = flags
                    | if specular_path {
                        BsdfFlags::SPECULAR
                    } else {
                        BsdfFlags::GLOSSY
                    };
                if flip_wi {
                    w = -w;
                }
                return Some(BsdfSample {
                    f,
                    wi: w,
                    pdf,
                    flags,
                    eta: 1.0,
                    pdf_is_proportional: true,
                });
            }
            f *= abs_cos_theta(s.wi);
        }
        None
    }

    /// Estimate of the sampling density, mixed with a uniform one (pbrt-v4's `LayeredBxDF::PDF`).
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        let (mut wo, mut wi) = (wo, wi);
        if wo.z < 0.0 {
            wo = -wo;
            wi = -wi;
        }
        let mut rng = Rand::new(dir_bits(wi), dir_bits(wo));
        let mut pdf_sum = 0.0;
        if same_hemisphere(wo, wi) {
            pdf_sum += self.top.pdf_restricted(wo, wi, Restrict::Reflection);
            let (uc, u) = (rng.f(), rng.u2());
            let wos = self
                .top
                .sample_f_restricted(wo, uc, u, mode, Restrict::Transmission);
            let (uc, u) = (rng.f(), rng.u2());
            let wis = self
                .top
                .sample_f_restricted(wi, uc, u, flip(mode), Restrict::Transmission);
            if let (Some(wos), Some(wis)) = (usable(wos), usable(wis)) {
                {
                    if self.top_specular() {
                        pdf_sum += self.bottom.pdf(-wos.wi, -wis.wi);
                    } else if let Some(rs) = self.bottom.sample_f(-wos.wi, rng.u2()) {
                        let r_pdf = self.bottom.pdf(-wos.wi, -wis.wi);
                        pdf_sum += power_heuristic(wis.pdf, r_pdf) * r_pdf;
                        let t_pdf = self.top.pdf(-rs.wi, wi);
                        pdf_sum += power_heuristic(rs.pdf, t_pdf) * t_pdf;
                    }
                }
            }
        }
        0.9 * pdf_sum + 0.1 * INV_4PI
    }
}
