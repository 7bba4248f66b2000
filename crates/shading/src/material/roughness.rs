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
        RoughnessParam {
            u,
            v,
            remap: r.remap,
            convention,
        }
    }

    /// An isotropic roughness.
    pub fn isotropic(r: TexInput, remap: bool, convention: RoughnessConvention) -> RoughnessParam {
        RoughnessParam {
            u: r.clone(),
            v: r,
            remap,
            convention,
        }
    }

    /// The distribution at `uv`.
    pub fn distribution(&self, tex: &Textures, uv: Vec2) -> TrowbridgeReitz {
        let au = self
            .convention
            .alpha(tex.eval_float(&self.u, uv), self.remap);
        let av = self
            .convention
            .alpha(tex.eval_float(&self.v, uv), self.remap);
        TrowbridgeReitz::new(au, av)
    }
}
