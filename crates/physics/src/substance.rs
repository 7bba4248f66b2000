//! A substance as the particle sees it: its refractive index (for Cherenkov emission) and its energy-loss
//! properties (for slowing down and scattering).
//!
//! "Medium" in this project means a participating medium (absorption and scattering of light, in the
//! renderer); what a charged particle travels through is a substance.

use crate::material::Material;
use crate::refractive_index::RefractiveIndex;

/// A substance: optical and energy-loss properties together.
#[derive(Clone, Debug, PartialEq)]
pub struct Substance {
    /// n(lambda).
    pub refractive_index: RefractiveIndex,
    /// Density, I, Z/A, X0 and the density effect.
    pub material: Material,
}

impl Substance {
    /// A named medium of REFERENCE.md ("water", "heavy-water", "glass-BK7", "fused-silica", "pmma", "air",
    /// and the aliases of [`RefractiveIndex::named`]).
    pub fn named(name: &str) -> Option<Substance> {
        Some(Substance {
            refractive_index: RefractiveIndex::named(name)?,
            material: Material::named(name)?,
        })
    }

    /// The material's short name.
    pub fn name(&self) -> &str {
        &self.material.name
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_for_both_halves() {
        for name in crate::NAMED_MEDIA {
            assert_eq!(Substance::named(name).unwrap().name(), *name);
        }
        assert_eq!(Substance::named("N-BK7").unwrap().name(), "glass-BK7");
        assert!(Substance::named("lava").is_none());
    }
}
