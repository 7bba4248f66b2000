//! A homogeneous medium: the same coefficients everywhere, so free flights are sampled in closed form
//! (the majorant is sigma_t itself: no null collisions) and transmittance is `exp(-sigma_t d)`.

use super::{Coefficients, Collision, MediumProperties};
use crate::sampler::Sampler;
use cherenkov_core::math::Vec3;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};

/// A medium whose coefficients do not depend on position.
#[derive(Clone, Debug)]
pub struct HomogeneousMedium {
    /// Its coefficients and phase function.
    pub coefficients: Coefficients,
}

/// `exp(-sigma d)` per wavelength, with `0 * inf = 0` (a vacuum wavelength over an infinite ray
/// transmits everything).
#[inline]
pub(super) fn beer(sigma: SampledSpectrum, d: f32) -> SampledSpectrum {
    sigma.map(|s| if s > 0.0 { (-s * d).exp() } else { 1.0 })
}

impl HomogeneousMedium {
    /// The coefficients at the path's wavelengths.
    #[inline]
    pub fn properties(&self, w: &SampledWavelengths) -> MediumProperties {
        self.coefficients.properties(w, 1.0)
    }

    /// Collisions along `o + t d` (unit `d`) for t in (0, t_max), sampled by the hero wavelength's
    /// sigma_t; `f` sees each and says whether to go on. Returns the transmittance from the last
    /// collision (or the start) to `t_max`, or ones if `f` stopped the walk.
    pub(super) fn track(
        &self,
        o: Vec3,
        d: Vec3,
        t_max: f32,
        w: &SampledWavelengths,
        sampler: &mut Sampler,
        mut f: impl FnMut(&Collision, &mut Sampler) -> bool,
    ) -> SampledSpectrum {
        let props = self.properties(w);
        let sigma_t = props.sigma_a + props.sigma_s;
        if !(sigma_t[0] > 0.0) {
            return beer(sigma_t, t_max);
        }
        let mut t = 0.0f32;
        loop {
            let u = sampler.get_1d();
            let dt = -(1.0 - u).ln() / sigma_t[0];
            if !(t + dt < t_max) {
                return beer(sigma_t, t_max - t);
            }
            t += dt;
            let c = Collision {
                t,
                p: o + d * t,
                props,
                sigma_maj: sigma_t,
                t_maj: beer(sigma_t, dt),
            };
            if !f(&c, sampler) {
                return SampledSpectrum::one();
            }
        }
    }
}
