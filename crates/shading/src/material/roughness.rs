//! Microfacet roughness parameters as written in scenes, and which pbrt version's remapping applies.

use crate::bxdf::microfacet::{roughness_to_alpha_v3, roughness_to_alpha_v4, TrowbridgeReitz};
use crate::texture::{TexInput, Textures};
use cherenkov_core::math::Vec2;
use cherenkov_scene::{MaterialKind, Roughness, Scene};

/// Whose `remaproughness` mapping to apply: pbrt-v3's quartic in ln(r) or pbrt-v4's sqrt(r).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoughnessConvention {
    /// pbrt-v3.
    V3,
    /// pbrt-v4.
    V4,
}

impl RoughnessConvention {
    /// Guesses the convention from the materials a scene uses: v3-only kinds (plastic, substrate, uber,
    /// translucent, mirror) mean v3, v4-only kinds (coateddiffuse, thindielectric, diffusetransmission)
    /// mean v4; otherwise v4.
    pub fn detect(scene: &Scene) -> RoughnessConvention {
        let mut v3 = false;
        for m in &scene.materials {
            match m.kind {
                MaterialKind::Plastic { .. }
                | MaterialKind::Substrate { .. }
                | MaterialKind::Uber { .. }
                | MaterialKind::Translucent { .. }
                | MaterialKind::Mirror { .. } => v3 = true,
                MaterialKind::CoatedDiffuse { .. }
                | MaterialKind::ThinDielectric { .. }
                | MaterialKind::DiffuseTransmission { .. } => return RoughnessConvention::V4,
                _ => {}
            }
        }
        if v3 {
            RoughnessConvention::V3
        } else {
            RoughnessConvention::V4
        }
    }

    /// alpha for a roughness value.
    pub fn alpha(self, r: f32, remap: bool) -> f32 {
        let r = if r.is_finite() { r.max(0.0) } else { 0.0 };
        if !remap {
            return r;
        }
        match self {
            RoughnessConvention::V3 => roughness_to_alpha_v3(r),
            RoughnessConvention::V4 => roughness_to_alpha_v4(r),
        }
    }
}

/// Roughness ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughnessParam {
    u: TexInput,
    v: TexInput,
    remap: bool,
    convention: RoughnessConvention,
    /// The distribution when both roughnesses are constants (most scenes), evaluated once instead
    /// of at every hit.
    fixed: Option<TrowbridgeReitz>,
}

impl RoughnessParam {
    /// From the scene's description; negative constants are reported through `warn`.
    pub fn new(
        r: &Roughness,
        convention: RoughnessConvention,
        warn: &mut dyn FnMut(String),
    ) -> RoughnessParam {
        let u = TexInput::from_float(&r.u);
        let v = TexInput::from_float(&r.v);
        for (name, t) in [("uroughness", &u), ("vroughness", &v)] {
            if let Some(x) = t.as_const_float() {
                if x.is_nan() || x < 0.0 {
                    warn(format!("{name} {x} is negative or not a number; using 0"));
                }
            }
        }
        RoughnessParam::with_fixed(u, v, r.remap, convention)
    }

    /// The parameter, with its distribution evaluated now if both inputs are constants.
    fn with_fixed(
        u: TexInput,
        v: TexInput,
        remap: bool,
        convention: RoughnessConvention,
    ) -> RoughnessParam {
        let fixed = match (u.as_const_float(), v.as_const_float()) {
            (Some(a), Some(b)) => Some(TrowbridgeReitz::new(
                convention.alpha(a, remap),
                convention.alpha(b, remap),
            )),
            _ => None,
        };
        RoughnessParam {
            u,
            v,
            remap,
            convention,
            fixed,
        }
    }

    /// An isotropic roughness.
    pub fn isotropic(r: TexInput, remap: bool, convention: RoughnessConvention) -> RoughnessParam {
        RoughnessParam::with_fixed(r.clone(), r, remap, convention)
    }

    /// The distribution at `uv`.
    #[inline]
    pub fn distribution(&self, tex: &Textures, uv: Vec2) -> TrowbridgeReitz {
        if let Some(d) = self.fixed {
            return d;
        }
        let au = self
            .convention
            .alpha(tex.eval_float(&self.u, uv), self.remap);
        let av = self
            .convention
            .alpha(tex.eval_float(&self.v, uv), self.remap);
        TrowbridgeReitz::new(au, av)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::ConstSpectrum;

    #[test]
    fn constant_roughness_is_evaluated_once_to_the_same_distribution() {
        let tex = Textures::default();
        let uv = Vec2::new(0.3, 0.7);
        for convention in [RoughnessConvention::V3, RoughnessConvention::V4] {
            for remap in [false, true] {
                for (a, b) in [(0.0, 0.0), (0.05, 0.3), (0.5, 0.5), (-1.0, f32::NAN)] {
                    let c = |x: f32| TexInput::Const(ConstSpectrum::from_float(x));
                    let p = RoughnessParam::with_fixed(c(a), c(b), remap, convention);
                    assert!(p.fixed.is_some());
                    // The same parameter evaluated at the hit, as a textured one is.
                    let evaluated = RoughnessParam {
                        fixed: None,
                        ..p.clone()
                    };
                    assert_eq!(p.distribution(&tex, uv), evaluated.distribution(&tex, uv));
                }
            }
        }
        // A textured roughness is evaluated at every hit.
        let p = RoughnessParam::isotropic(TexInput::Tex(0), true, RoughnessConvention::V4);
        assert!(p.fixed.is_none());
    }
}
