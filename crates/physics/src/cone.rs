//! The direction of a Cherenkov photon: on the cone cos theta = 1/(beta n(lambda)) around the particle's
//! direction, azimuth uniform.
//!
//! For a given wavelength the direction is fixed up to the azimuth phi, whose pdf is 1/(2 pi) per radian:
//! on the unit sphere the density is delta(cos theta' - cos theta) / (2 pi). Over a spectrum of wavelengths
//! in a dispersive medium the polar angle spreads, with the pdf of cos theta following from the wavelength
//! pdf through cos theta = 1/(beta n(lambda)).

use crate::frank_tamm::cos_theta;
use crate::refractive_index::RefractiveIndex;
use crate::vector::{around_axis, Vec3};

/// The pdf of the azimuth of a Cherenkov photon around the particle direction, per radian.
pub const AZIMUTH_PDF: f64 = 1.0 / (2.0 * std::f64::consts::PI);

/// The photon direction on the cone for speed `beta` and index `n` around the unit `particle_direction`,
/// azimuth 2 pi `xi`; `None` below threshold.
pub fn direction_at_n(particle_direction: Vec3, beta: f64, n: f64, xi: f64) -> Option<Vec3> {
    let c = cos_theta(beta, n)?;
    Some(around_axis(
        particle_direction,
        c,
        2.0 * std::f64::consts::PI * xi,
    ))
}

/// The photon direction at `wavelength_nm` in `index`; `None` below threshold at that wavelength.
pub fn direction(
    particle_direction: Vec3,
    beta: f64,
    index: &RefractiveIndex,
    wavelength_nm: f64,
    xi: f64,
) -> Option<Vec3> {
    direction_at_n(particle_direction, beta, index.n(wavelength_nm), xi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vector::dot;

    #[test]
    fn direction_lies_on_the_cone() {
        let axis = [0.0, 0.6, 0.8];
        let d = direction_at_n(axis, 0.95, 1.33, 0.3).unwrap();
        assert!((dot(d, axis) - 1.0 / (0.95 * 1.33)).abs() < 1e-12);
        assert!(direction_at_n(axis, 0.7, 1.33, 0.3).is_none());
    }
}
