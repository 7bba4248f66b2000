//! Chooses a light in proportion to its power.

use super::Light;
use crate::distribution::Distribution1D;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_geometry::Geometry;

/// A power-proportional discrete distribution over the scene's lights.
#[derive(Clone, Debug)]
pub struct LightSampler {
    distribution: Distribution1D,
    count: usize,
}

impl LightSampler {
    /// Builds from the lights' powers (lights of zero power are never chosen, unless all are zero).
    pub fn new(lights: &[Light], geometry: &Geometry) -> LightSampler {
        let powers: Vec<f32> = lights.iter().map(|l| l.power(geometry)).collect();
        LightSampler {
            distribution: Distribution1D::new(&powers),
            count: lights.len(),
        }
    }

    /// Builds from the lights' powers at the wavelengths `w` (SPPM: once per iteration).
    pub fn for_wavelengths(
        lights: &[Light],
        geometry: &Geometry,
        w: &SampledWavelengths,
    ) -> LightSampler {
        let powers: Vec<f32> = lights.iter().map(|l| l.power_at(geometry, w)).collect();
        LightSampler {
            distribution: Distribution1D::new(&powers),
            count: lights.len(),
        }
    }

    /// Chooses a light: (index, probability); `None` if there are no lights.
    #[inline]
    pub fn sample(&self, u: f32) -> Option<(usize, f32)> {
        if self.count == 0 {
            return None;
        }
        let (i, pmf, _) = self.distribution.sample_discrete(u);
        (pmf > 0.0).then_some((i, pmf))
    }

    /// Probability of choosing light `i`.
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        if self.count == 0 {
            0.0
        } else {
            self.distribution.pmf(i)
        }
    }
}
