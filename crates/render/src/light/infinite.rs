//! Infinite (environment) light: constant radiance, or an equirectangular image with importance
//! sampling (pbrt-v3's `LightSource "infinite" "string mapname"` convention: theta = acos(z) down the
//! image, phi = atan2(y, x) across it, in light space).

use super::{LightContext, LightLeSample, LightLiSample};
use crate::distribution::Distribution2D;
use cherenkov_core::math::{Frame, Mat3, Vec2, Vec3, INV_PI, PI};
use cherenkov_core::ray::Ray;
use cherenkov_core::sampling::{sample_disk_concentric, sample_uniform_sphere, UNIFORM_SPHERE_PDF};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_shading::spectrum::illuminant::d65;
use cherenkov_shading::spectrum::rgb2spec::{SigmoidPolynomial, SigmoidTable};
use cherenkov_shading::Spectrum;

/// An environment image in light space, with its sampling distribution.
#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    width: u32,
    height: u32,
    texels: Vec<[f32; 3]>,
    /// Each texel's RGB illuminant spectrum, upsampled once at load: (sigmoid polynomial, scale).
    spectra: Vec<(SigmoidPolynomial, f32)>,
    distribution: Distribution2D,
}

impl EnvironmentMap {
    /// Builds from linear RGB texels (row 0 = theta 0, i.e. light-space +z).
    pub fn new(width: u32, height: u32, texels: Vec<[f32; 3]>) -> EnvironmentMap {
        let (w, h) = (width as usize, height as usize);
        let mut weights = vec![0.0f32; w * h];
        for y in 0..h {
            let sin_theta = (PI * (y as f32 + 0.5) / h as f32).sin();
            for x in 0..w {
                let t = texels[y * w + x];
                // Blur-free importance: the texel's brightness (max keeps saturated colours sampled).
                weights[y * w + x] = t[0].max(t[1]).max(t[2]).max(0.0) * sin_theta;
            }
        }
        let table = SigmoidTable::get();
        let spectra = texels
            .iter()
            .map(|t| {
                let m = t[0].max(t[1]).max(t[2]);
                if m > 0.0 && m.is_finite() {
                    (table.lookup(t.map(|v| (v / (2.0 * m)).max(0.0))), 2.0 * m)
                } else {
                    (SigmoidPolynomial::BLACK, 0.0)
                }
            })
            .collect();
        EnvironmentMap {
            width,
            height,
            texels,
            spectra,
            distribution: Distribution2D::new(&weights, w, h),
        }
    }

    /// Nearest-texel radiance at (u, v) in [0,1)^2, at the path's wavelengths.
    #[inline]
    fn radiance(&self, uv: Vec2, lambda: &SampledWavelengths) -> SampledSpectrum {
        let x = ((uv.x * self.width as f32) as i64).rem_euclid(self.width as i64) as usize;
        let y = ((uv.y * self.height as f32) as i64).clamp(0, self.height as i64 - 1) as usize;
        let (poly, scale) = &self.spectra[y * self.width as usize + x];
        SampledSpectrum(lambda.lambda.map(|l| scale * poly.eval(l) * d65(l)))
    }

    /// Mean RGB weighted by solid angle.
    fn mean_rgb(&self) -> [f32; 3] {
        let (w, h) = (self.width as usize, self.height as usize);
        let mut acc = [0.0f64; 3];
        let mut total = 0.0f64;
        for y in 0..h {
            let s = (PI * (y as f32 + 0.5) / h as f32).sin() as f64;
            for x in 0..w {
                let t = self.texels[y * w + x];
                for c in 0..3 {
                    acc[c] += t[c] as f64 * s;
                }
                total += s;
            }
        }
        let t = total.max(1e-30);
        [
            (acc[0] / t) as f32,
            (acc[1] / t) as f32,
            (acc[2] / t) as f32,
        ]
    }
}

/// Light from every direction at infinity.
#[derive(Clone, Debug)]
pub struct InfiniteLight {
    /// Constant radiance (used when there is no image).
    constant: Option<Spectrum>,
    /// Environment image.
    map: Option<EnvironmentMap>,
    /// Multiplier.
    scale: f32,
    light_to_world: Mat3,
    world_to_light: Mat3,
    scene_center: Vec3,
    scene_radius: f32,
}

/// Spherical (u, v) of a light-space direction.
#[inline]
fn direction_to_uv(w: Vec3) -> Vec2 {
    let theta = w.z.clamp(-1.0, 1.0).acos();
    let mut phi = w.y.atan2(w.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    Vec2::new(phi * 0.5 * INV_PI, theta * INV_PI)
}

#[inline]
fn uv_to_direction(uv: Vec2) -> (Vec3, f32) {
    let theta = uv.y * PI;
    let phi = uv.x * 2.0 * PI;
    let (st, ct) = theta.sin_cos();
    (Vec3::new(st * phi.cos(), st * phi.sin(), ct), st)
}

impl InfiniteLight {
    /// A uniform environment of radiance `l * scale`.
    pub fn constant(l: Spectrum, scale: f32) -> InfiniteLight {
        InfiniteLight {
            constant: Some(l),
            map: None,
            scale,
            light_to_world: Mat3::IDENTITY,
            world_to_light: Mat3::IDENTITY,
            scene_center: Vec3::ZERO,
            scene_radius: 1.0,
        }
    }

    /// An environment image with rotation `light_to_world`.
    pub fn image(map: EnvironmentMap, scale: f32, light_to_world: Mat3) -> InfiniteLight {
        let world_to_light = light_to_world.inverse();
        InfiniteLight {
            constant: None,
            map: Some(map),
            scale,
            light_to_world,
            world_to_light,
            scene_center: Vec3::ZERO,
            scene_radius: 1.0,
        }
    }

    pub(super) fn set_scene_sphere(&mut self, center: Vec3, radius: f32) {
        self.scene_center = center;
        self.scene_radius = radius.max(1e-3);
    }

    /// Radiance arriving along world direction `-dir` (i.e. seen looking along `dir`).
    #[inline]
    pub fn le(&self, dir: Vec3, lambda: &SampledWavelengths) -> SampledSpectrum {
        if let Some(c) = &self.constant {
            return c.sample(lambda) * self.scale;
        }
        match &self.map {
            Some(map) => {
                let wl = (self.world_to_light * dir).normalize_or_zero();
                map.radiance(direction_to_uv(wl), lambda) * self.scale
            }
            None => SampledSpectrum::zero(),
        }
    }

    pub(super) fn sample_li(
        &self,
        ctx: &LightContext,
        u: Vec2,
        lambda: &SampledWavelengths,
    ) -> Option<LightLiSample> {
        let (wi, pdf) = match &self.map {
            Some(map) => {
                let (uv, map_pdf) = map.distribution.sample(u);
                let (wl, sin_theta) = uv_to_direction(uv);
                if map_pdf <= 0.0 || sin_theta <= 0.0 {
                    return None;
                }
                (
                    self.light_to_world * wl,
                    map_pdf / (2.0 * PI * PI * sin_theta),
                )
            }
            None => (sample_uniform_sphere(u), UNIFORM_SPHERE_PDF),
        };
        let wi = wi.normalize_or_zero();
        if wi == Vec3::ZERO || !pdf.is_finite() {
            return None;
        }
        Some(LightLiSample {
            l: self.le(wi, lambda),
            wi,
            pdf,
            p_light: ctx.p + wi * (2.0 * self.scene_radius),
            n_light: Vec3::ZERO,
            delta: false,
        })
    }

    /// Solid-angle density of [`sample_li`](Self::sample_li) choosing world direction `wi`.
    pub fn pdf_li(&self, wi: Vec3) -> f32 {
        match &self.map {
            Some(map) => {
                let wl = (self.world_to_light * wi).normalize_or_zero();
                let uv = direction_to_uv(wl);
                let (_, sin_theta) = uv_to_direction(uv);
                if sin_theta <= 0.0 {
                    return 0.0;
                }
                map.distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
            }
            None => UNIFORM_SPHERE_PDF,
        }
    }

    pub(super) fn sample_le(
        &self,
        u1: Vec2,
        u2: Vec2,
        lambda: &SampledWavelengths,
    ) -> Option<LightLeSample> {
        // Direction towards the scene is -w where w is sampled like sample_li; the origin on a disk
        // perpendicular to it, outside the scene's bounding sphere.
        let ctx = LightContext {
            p: self.scene_center,
            ng: Vec3::Z,
        };
        let s = self.sample_li(&ctx, u1, lambda)?;
        let frame = Frame::from_normal(-s.wi);
        let d = sample_disk_concentric(u2);
        let r = self.scene_radius;
        let o = self.scene_center + (frame.s * d.x + frame.t * d.y) * r + s.wi * r;
        Some(LightLeSample {
            ray: Ray::new(o, -s.wi),
            l: s.l,
            n: Vec3::ZERO,
            pdf_pos: 1.0 / (PI * r * r),
            pdf_dir: s.pdf,
        })
    }

    pub(super) fn power(&self) -> f32 {
        let mean = match (&self.constant, &self.map) {
            (Some(c), _) => c.mean(),
            (None, Some(m)) => {
                let rgb = m.mean_rgb();
                (rgb[0] + rgb[1] + rgb[2]) / 3.0
            }
            (None, None) => 0.0,
        };
        4.0 * PI * PI * self.scene_radius * self.scene_radius * self.scale * mean
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;
    use cherenkov_core::sampling::sample_uniform_sphere;

    fn test_map() -> InfiniteLight {
        // A sky with a bright patch, rotated so the map's pole is not the world's.
        let (w, h) = (32u32, 16u32);
        let texels = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let v = if (10..14).contains(&x) && (3..6).contains(&y) {
                    50.0
                } else {
                    0.2 + (x as f32 * 0.37).sin().abs()
                };
                [v, 0.5 * v, 0.25 * v]
            })
            .collect();
        let rot = Mat3::from_rotation_x(1.1) * Mat3::from_rotation_z(0.4);
        InfiniteLight::image(EnvironmentMap::new(w, h, texels), 1.0, rot)
    }

    #[test]
    fn image_light_pdf_integrates_to_one_and_matches_its_samples() {
        let light = test_map();
        let mut rng = Pcg32::new(11, 3);
        let n = 400_000;
        let mut integral = 0.0f64;
        for _ in 0..n {
            let d = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            integral += light.pdf_li(d) as f64 / UNIFORM_SPHERE_PDF as f64;
        }
        integral /= n as f64;
        assert!(
            (integral - 1.0).abs() < 0.01,
            "pdf integrates to {integral}"
        );
        let ctx = LightContext {
            p: Vec3::ZERO,
            ng: Vec3::Z,
        };
        let w = SampledWavelengths::sample_uniform(0.5, 360.0, 830.0);
        for _ in 0..2000 {
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            let Some(s) = light.sample_li(&ctx, u, &w) else {
                continue;
            };
            let p = light.pdf_li(s.wi);
            assert!(
                (s.pdf - p).abs() <= 2e-3 * p.max(1e-3),
                "sampled pdf {} vs pdf_li {p}",
                s.pdf
            );
        }
    }

    #[test]
    fn image_light_radiance_estimate_is_unbiased() {
        // E[L / pdf] over sample_li equals the integral of L over the sphere (uniform estimate).
        let light = test_map();
        let w = SampledWavelengths::sample_uniform(0.3, 360.0, 830.0);
        let ctx = LightContext {
            p: Vec3::ZERO,
            ng: Vec3::Z,
        };
        let mut rng = Pcg32::new(5, 8);
        let n = 200_000;
        let (mut importance, mut uniform) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            if let Some(s) = light.sample_li(&ctx, u, &w) {
                importance += (s.l[0] / s.pdf) as f64;
            }
            let d = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            uniform += (light.le(d, &w)[0] / UNIFORM_SPHERE_PDF) as f64;
        }
        let (a, b) = (importance / n as f64, uniform / n as f64);
        assert!((a / b - 1.0).abs() < 0.03, "importance {a} vs uniform {b}");
    }

    #[test]
    fn uv_mapping_round_trips() {
        for &(x, y, z) in &[
            (0.3f32, 0.4f32, 0.866f32),
            (-0.5, 0.1, -0.86),
            (0.0, -1.0, 0.0),
        ] {
            let w = Vec3::new(x, y, z).normalize();
            let (back, _) = uv_to_direction(direction_to_uv(w));
            assert!((back - w).length() < 1e-4, "{w} {back}");
        }
    }
}
