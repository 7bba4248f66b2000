//! The Trowbridge-Reitz (GGX) microfacet distribution with visible-normal sampling (Heitz 2018), as in
//! pbrt-v4's `TrowbridgeReitzDistribution`, and the roughness-to-alpha remappings of pbrt-v3 and v4.

use cherenkov_core::math::{Vec2, Vec3, PI};

/// Anisotropic Trowbridge-Reitz distribution of microfacet normals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrowbridgeReitz {
    /// Width along the first tangent.
    pub alpha_x: f32,
    /// Width along the second tangent.
    pub alpha_y: f32,
}

/// pbrt-v4's remapping of a perceptual roughness to alpha: sqrt(r).
#[inline]
pub fn roughness_to_alpha_v4(r: f32) -> f32 {
    r.max(0.0).sqrt()
}

/// pbrt-v3's remapping of a perceptual roughness to alpha (a quartic in ln r).
#[inline]
pub fn roughness_to_alpha_v3(r: f32) -> f32 {
    let x = r.max(1e-3).ln();
    1.62142
        + 0.819_955 * x
        + 0.1734 * x * x
        + 0.017_120_1 * x * x * x
        + 0.000_640_711 * x * x * x * x
}

impl TrowbridgeReitz {
    /// A distribution with the given widths (clamped to be non-negative and finite).
    pub fn new(alpha_x: f32, alpha_y: f32) -> TrowbridgeReitz {
        let fix = |a: f32| if a.is_finite() { a.max(0.0) } else { 0.0 };
        let mut d = TrowbridgeReitz {
            alpha_x: fix(alpha_x),
            alpha_y: fix(alpha_y),
        };
        if !d.effectively_smooth() {
            // One axis rough, the other zero: keep the formulas finite (pbrt-v4 does the same).
            d.alpha_x = d.alpha_x.max(1e-4);
            d.alpha_y = d.alpha_y.max(1e-4);
        }
        d
    }

    /// Too narrow to sample as a lobe: treat as a perfect specular surface.
    #[inline]
    pub fn effectively_smooth(&self) -> bool {
        self.alpha_x.max(self.alpha_y) < 1e-3
    }

    /// Density of microfacet normals `wm` (projected area).
    #[inline]
    pub fn d(&self, wm: Vec3) -> f32 {
        let cos2 = wm.z * wm.z;
        let sin2 = (1.0 - cos2).max(0.0);
        let tan2 = sin2 / cos2;
        if !tan2.is_finite() {
            return 0.0;
        }
        let cos4 = cos2 * cos2;
        if cos4 < 1e-16 {
            return 0.0;
        }
        let (cos2_phi, sin2_phi) = if sin2 > 0.0 {
            (wm.x * wm.x / sin2, wm.y * wm.y / sin2)
        } else {
            (1.0, 0.0)
        };
        let e = tan2
            * (cos2_phi / (self.alpha_x * self.alpha_x) + sin2_phi / (self.alpha_y * self.alpha_y));
        1.0 / (PI * self.alpha_x * self.alpha_y * cos4 * (1.0 + e) * (1.0 + e))
    }

    /// Smith's Lambda for direction `w`.
    #[inline]
    pub fn lambda(&self, w: Vec3) -> f32 {
        let cos2 = w.z * w.z;
        let sin2 = (1.0 - cos2).max(0.0);
        let tan2 = sin2 / cos2;
        if !tan2.is_finite() {
            return 0.0;
        }
        let (cos2_phi, sin2_phi) = if sin2 > 0.0 {
            (w.x * w.x / sin2, w.y * w.y / sin2)
        } else {
            (1.0, 0.0)
        };
        let alpha2 =
            cos2_phi * self.alpha_x * self.alpha_x + sin2_phi * self.alpha_y * self.alpha_y;
        ((1.0 + alpha2 * tan2).sqrt() - 1.0) / 2.0
    }

    /// Masking G1.
    #[inline]
    pub fn g1(&self, w: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(w))
    }

    /// Height-correlated masking-shadowing G.
    #[inline]
    pub fn g(&self, wo: Vec3, wi: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(wo) + self.lambda(wi))
    }

    /// Density of visible normals from `w`: G1(w) / |cos w| D(wm) |w . wm|.
    #[inline]
    pub fn d_visible(&self, w: Vec3, wm: Vec3) -> f32 {
        let c = w.z.abs();
        if c == 0.0 {
            return 0.0;
        }
        self.g1(w) / c * self.d(wm) * w.dot(wm).abs()
    }

    /// Density of [`sample_wm`](Self::sample_wm).
    #[inline]
    pub fn pdf(&self, w: Vec3, wm: Vec3) -> f32 {
        self.d_visible(w, wm)
    }

    /// Samples a visible normal seen from `w`.
    pub fn sample_wm(&self, w: Vec3, u: Vec2) -> Vec3 {
        let mut wh = Vec3::new(self.alpha_x * w.x, self.alpha_y * w.y, w.z).normalize_or_zero();
        if wh == Vec3::ZERO {
            return Vec3::Z;
        }
        if wh.z < 0.0 {
            wh = -wh;
        }
        let t1 = if wh.z < 0.99999 {
            Vec3::Z.cross(wh).normalize()
        } else {
            Vec3::X
        };
        let t2 = wh.cross(t1);
        let r = u.x.sqrt();
        let phi = 2.0 * PI * u.y;
        let mut p = Vec2::new(r * phi.cos(), r * phi.sin());
        let h = (1.0 - p.x * p.x).max(0.0).sqrt();
        let s = (1.0 + wh.z) / 2.0;
        p.y = (1.0 - s) * h + s * p.y;
        let pz = (1.0 - p.length_squared()).max(0.0).sqrt();
        let nh = t1 * p.x + t2 * p.y + wh * pz;
        Vec3::new(self.alpha_x * nh.x, self.alpha_y * nh.y, nh.z.max(1e-6)).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cherenkov_core::rng::Pcg32;

    #[test]
    fn d_is_normalised_over_projected_area() {
        // Integral of D(wm) cos(theta_m) over the hemisphere is 1.
        for a in [0.2f32, 0.5, 0.9] {
            let tr = TrowbridgeReitz::new(a, a * 0.7);
            let mut rng = Pcg32::new(3, 1);
            let n = 400_000;
            let mut sum = 0.0f64;
            for _ in 0..n {
                let w = cherenkov_core::sampling::sample_cosine_hemisphere(Vec2::new(
                    rng.next_f32(),
                    rng.next_f32(),
                ));
                // pdf cos/pi: estimator D cos / (cos/pi) = D pi.
                sum += (tr.d(w) * PI) as f64;
            }
            let m = sum / n as f64;
            assert!((m - 1.0).abs() < 0.03, "alpha {a}: {m}");
        }
    }

    #[test]
    fn one_smooth_axis_stays_finite() {
        let tr = TrowbridgeReitz::new(0.3, 0.0);
        let w = Vec3::new(0.3, 0.4, 0.866).normalize();
        assert!(tr.d(w).is_finite() && tr.lambda(w).is_finite());
        let wm = tr.sample_wm(w, Vec2::new(0.3, 0.7));
        assert!(wm.is_finite() && tr.pdf(w, wm).is_finite());
    }

    #[test]
    fn remaps_are_monotonic_and_known() {
        assert!((roughness_to_alpha_v4(0.25) - 0.5).abs() < 1e-6);
        let a = roughness_to_alpha_v3(0.1);
        assert!(a > 0.0 && a < 1.0);
        assert!(roughness_to_alpha_v3(0.01) < roughness_to_alpha_v3(0.1));
    }
}
