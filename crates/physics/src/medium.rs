//! A medium as the particle sees it: its refractive index (for Cherenkov emission) and its energy-loss
//! properties (for slowing down and scattering).

use crate::material::Material;
use crate::refractive_index::RefractiveIndex;

/// A medium: optical and energy-loss properties together.
#[derive(Clone, Debug, PartialEq)]
pub struct Medium {
    /// n(lambda).
    pub refractive_index: RefractiveIndex,
    /// Density, I, Z/A, X0 and the density effect.
    pub material: Material,
}

impl Medium {
    /// A named medium of REFERENCE.md ("water", "heavy-water", "glass-BK7", "fused-silica", "pmma", "air",
    /// and the aliases of [`RefractiveIndex::named`]).
    pub fn named(name: &str) -> Option<Medium> {
        Some(Medium {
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
            assert_eq!(Medium::named(name).unwrap().name(), *name);
        }
        assert_eq!(Medium::named("N-BK7").unwrap().name(), "glass-BK7");
        assert!(Medium::named("lava").is_none());
    }
}
