//! Phase functions: Henyey-Greenstein, pure water's (Morel 1974: proportional to 1 + 0.835 cos^2),
//! and the mixture of the two that turbid water has.
//!
//! Conventions (as for BSDFs): `wo` points from the scattering point back along the path (towards the
//! camera in radiance transport), `wi` points away from it towards where light comes from. The
//! scattering angle theta is the angle between the propagation direction `-wo` and `wi`, so
//! `cos theta = -wo . wi`; `g > 0` scatters forwards. Values are per steradian and integrate to 1 over
//! the sphere of `wi`.

use cherenkov_core::math::{Frame, Vec2, Vec3, INV_4PI, PI};
use cherenkov_core::spectrum::SampledSpectrum;

/// The coefficient of cos^2 in pure water's phase function (Morel 1974).
pub const WATER_PHASE_B: f32 = 0.835;

/// A phase function at one point of a medium (cheap to copy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PhaseFunction {
    /// Henyey-Greenstein with asymmetry `g` in (-1, 1).
    HenyeyGreenstein(f32),
    /// Pure water's molecular scattering, `(1 + 0.835 cos^2 theta)` normalised, mixed per wavelength
    /// with particle scattering (Henyey-Greenstein of asymmetry `g`) in the share `particles` of the
    /// scattering coefficient (zero for clear water).
    Water {
        /// Per wavelength, the particles' share of sigma_s (in [0, 1]).
        particles: SampledSpectrum,
        /// Asymmetry of the particles' Henyey-Greenstein lobe.
        g: f32,
    },
}

/// A direction sampled from a phase function.
#[derive(Clone, Copy, Debug)]
pub struct PhaseSample {
    /// The sampled direction (unit).
    pub wi: Vec3,
    /// The phase function's value for (wo, wi) at each of the path's wavelengths.
    pub p: SampledSpectrum,
    /// The density (per steradian) with which `wi` was sampled.
    pub pdf: f32,
}

/// Henyey-Greenstein density of the scattering angle's cosine `cos_theta`, per steradian.
#[inline]
pub fn henyey_greenstein(cos_theta: f32, g: f32) -> f32 {
    let d = 1.0 + g * g - 2.0 * g * cos_theta;
    INV_4PI * (1.0 - g * g) / (d * d.max(1e-12).sqrt()).max(1e-12)
}

/// Inverts the Henyey-Greenstein distribution of the scattering cosine at `u` in [0, 1).
#[inline]
fn sample_hg_cos(u: f32, g: f32) -> f32 {
    if g.abs() < 1e-3 {
        return 1.0 - 2.0 * u;
    }
    let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u);
    ((1.0 + g * g - s * s) / (2.0 * g)).clamp(-1.0, 1.0)
}

/// Pure water's phase function of the scattering cosine, per steradian:
/// `(1 + b cos^2) / (4 pi (1 + b / 3))` with b = 0.835.
#[inline]
pub fn water_phase(cos_theta: f32) -> f32 {
    let b = WATER_PHASE_B;
    (1.0 + b * cos_theta * cos_theta) * INV_4PI / (1.0 + b / 3.0)
}

/// Inverts the cumulative distribution of [`water_phase`] in the scattering cosine mu:
/// `F(mu) = ((mu + 1) + b (mu^3 + 1) / 3) / (2 (1 + b / 3))`, a cubic with one real root (Cardano).
#[inline]
fn sample_water_cos(u: f32) -> f32 {
    let b = WATER_PHASE_B as f64;
    // mu^3 + p mu + q = 0 with p = 3 / b, q = (3 / b)(1 + b / 3)(1 - 2u).
    let p = 3.0 / b;
    let q = p * (1.0 + b / 3.0) * (1.0 - 2.0 * u as f64);
    let disc = (q * q / 4.0 + p * p * p / 27.0).sqrt();
    let mu = (-q / 2.0 + disc).cbrt() + (-q / 2.0 - disc).cbrt();
    (mu as f32).clamp(-1.0, 1.0)
}

/// The direction at scattering cosine `cos_theta` and azimuth `2 pi u` around the propagation
/// direction `-wo`.
#[inline]
fn direction(wo: Vec3, cos_theta: f32, u: f32) -> Vec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u;
    Frame::from_normal(-wo).from_local(Vec3::new(
        sin_theta * phi.cos(),
        sin_theta * phi.sin(),
        cos_theta,
    ))
}

impl PhaseFunction {
    /// Value for the pair (wo, wi) at each wavelength.
    #[inline]
    pub fn p(&self, wo: Vec3, wi: Vec3) -> SampledSpectrum {
        let c = -wo.dot(wi);
        match *self {
            PhaseFunction::HenyeyGreenstein(g) => SampledSpectrum::splat(henyey_greenstein(c, g)),
            PhaseFunction::Water { particles, g } => {
                let (w, h) = (water_phase(c), henyey_greenstein(c, g));
                particles.map(|f| w + f * (h - w))
            }
        }
    }

    /// Density with which [`sample`](Self::sample) produces `wi` (the hero wavelength's mixture for
    /// turbid water).
    #[inline]
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let c = -wo.dot(wi);
        match *self {
            PhaseFunction::HenyeyGreenstein(g) => henyey_greenstein(c, g),
            PhaseFunction::Water { particles, g } => {
                let f = particles[0];
                (1.0 - f) * water_phase(c) + f * henyey_greenstein(c, g)
            }
        }
    }

    /// Samples `wi` exactly proportional to the phase function (at the hero wavelength for turbid
    /// water: the lobe is chosen with `u.x`, then `u.x` is reused).
    #[inline]
    pub fn sample(&self, wo: Vec3, u: Vec2) -> PhaseSample {
        let wi = match *self {
            PhaseFunction::HenyeyGreenstein(g) => direction(wo, sample_hg_cos(u.x, g), u.y),
            PhaseFunction::Water { particles, g } => {
                let f = particles[0];
                let c = if u.x < f {
                    sample_hg_cos((u.x / f).min(1.0 - f32::EPSILON), g)
                } else {
                    let f1 = 1.0 - f;
                    sample_water_cos(((u.x - f) / f1).min(1.0 - f32::EPSILON))
                };
                direction(wo, c, u.y)
            }
        };
        PhaseSample {
            wi,
            p: self.p(wo, wi),
            pdf: self.pdf(wo, wi),
        }
    }

    /// Mean cosine of the scattering angle at the hero wavelength (0.0 for pure water).
    pub fn mean_cosine(&self) -> f32 {
        match *self {
            PhaseFunction::HenyeyGreenstein(g) => g,
            PhaseFunction::Water { particles, g } => particles[0] * g,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    /// 2 pi times the integral of `p(mu)` over `[a, b]` (Simpson, 64 panels).
    fn integral(p: &dyn Fn(f32) -> f32, a: f32, b: f32) -> f64 {
        let n = 64;
        let h = (b - a) as f64 / n as f64;
        let mut s = 0.0;
        for i in 0..=n {
            let x = a as f64 + i as f64 * h;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += w * p(x as f32) as f64;
        }
        2.0 * std::f64::consts::PI * s * h / 3.0
    }

    fn phases() -> Vec<PhaseFunction> {
        vec![
            PhaseFunction::HenyeyGreenstein(0.0),
            PhaseFunction::HenyeyGreenstein(0.3),
            PhaseFunction::HenyeyGreenstein(-0.7),
            PhaseFunction::HenyeyGreenstein(0.95),
            PhaseFunction::Water {
                particles: SampledSpectrum::zero(),
                g: 0.924,
            },
            PhaseFunction::Water {
                particles: SampledSpectrum([0.4, 0.1, 0.0, 1.0]),
                g: 0.9,
            },
        ]
    }

    #[test]
    fn pdfs_integrate_to_one_over_the_sphere() {
        let wo = Vec3::new(0.3, -0.5, 0.81).normalize();
        let frame = Frame::from_normal(-wo);
        for ph in phases() {
            let p = |mu: f32| {
                let s = (1.0 - mu * mu).max(0.0).sqrt();
                ph.pdf(wo, frame.from_local(Vec3::new(s, 0.0, mu)))
            };
            // Finer near mu = 1, where a forward lobe is narrow.
            let total = integral(&p, -1.0, 0.9) + integral(&p, 0.9, 0.99) + integral(&p, 0.99, 1.0);
            assert!((total - 1.0).abs() < 2e-3, "{ph:?}: {total}");
        }
    }

    #[test]
    fn samples_follow_the_pdf_chi_square() {
        // 32 bins of the scattering cosine, equal width; 200k samples; chi-square with 31 degrees of
        // freedom stays below 61.1 with probability 0.999 when the sampler is right.
        let wo = Vec3::new(-0.2, 0.9, 0.1).normalize();
        let frame = Frame::from_normal(-wo);
        let bins = 32;
        let n = 200_000;
        for ph in phases() {
            let mut counts = vec![0u32; bins];
            let mut rng = Pcg32::new(17, 3);
            for _ in 0..n {
                let s = ph.sample(wo, Vec2::new(rng.next_f32(), rng.next_f32()));
                assert!((s.wi.length() - 1.0).abs() < 1e-4);
                assert!((s.pdf - ph.pdf(wo, s.wi)).abs() <= 1e-4 * s.pdf.max(1.0));
                let mu = -wo.dot(s.wi);
                let b = (((mu + 1.0) * 0.5 * bins as f32) as usize).min(bins - 1);
                counts[b] += 1;
            }
            let p = |mu: f32| {
                let s = (1.0 - mu * mu).max(0.0).sqrt();
                ph.pdf(wo, frame.from_local(Vec3::new(s, 0.0, mu)))
            };
            let mut chi2 = 0.0;
            for (b, &c) in counts.iter().enumerate() {
                let lo = -1.0 + 2.0 * b as f32 / bins as f32;
                let hi = -1.0 + 2.0 * (b + 1) as f32 / bins as f32;
                let expected = integral(&p, lo, hi) * n as f64;
                chi2 += (c as f64 - expected).powi(2) / expected;
            }
            assert!(chi2 < 61.1, "{ph:?}: chi-square {chi2}");
        }
    }

    #[test]
    fn hg_value_equals_its_pdf_and_water_mixes_per_wavelength() {
        let wo = Vec3::Z;
        let wi = Vec3::new(0.6, 0.0, -0.8);
        let hg = PhaseFunction::HenyeyGreenstein(0.5);
        assert_eq!(hg.p(wo, wi)[2], hg.pdf(wo, wi));
        // Forward scattering (wi = -wo) is where g > 0 peaks.
        assert!(hg.pdf(wo, -wo) > hg.pdf(wo, wo) * 10.0);
        let mixed = PhaseFunction::Water {
            particles: SampledSpectrum([0.0, 1.0, 0.5, 0.0]),
            g: 0.5,
        };
        let v = mixed.p(wo, wi);
        let c = -wo.dot(wi);
        assert!((v[0] - water_phase(c)).abs() < 1e-7);
        assert!((v[1] - henyey_greenstein(c, 0.5)).abs() < 1e-7);
        assert!((v[2] - 0.5 * (water_phase(c) + henyey_greenstein(c, 0.5))).abs() < 1e-7);
    }
}
