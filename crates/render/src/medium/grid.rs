//! A heterogeneous medium: a density on a regular grid of voxel samples over a box (pbrt-v3's
//! `heterogeneous`, pbrt-v4's `uniformgrid`), trilinearly interpolated and zero outside the box, times
//! the medium's coefficients. Collisions are sampled by delta tracking against the majorant grid
//! ([`super::majorant`]).

use super::majorant::{MajorantGrid, MAJORANT_RES};
use super::{Coefficients, Collision, MediumProperties};
use crate::sampler::Sampler;
use cherenkov_core::math::{Mat3, Vec3};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};

/// Density samples over the box `[p0, p1]` of medium space.
#[derive(Clone, Debug)]
pub struct GridMedium {
    /// The coefficients at density 1.
    pub coefficients: Coefficients,
    density: Vec<f32>,
    n: [usize; 3],
    p0: Vec3,
    inv_extent: Vec3,
    /// World to medium space: `x -> m x + t`.
    m: Mat3,
    t: Vec3,
    majorant: MajorantGrid,
}

impl GridMedium {
    /// A grid medium. `density` holds `n[0] * n[1] * n[2]` samples, x fastest; `world_to_medium` is
    /// the linear part and translation of the inverse of the medium's transform. Errors if the
    /// sizes disagree, the box is empty or a density is negative or not finite.
    pub fn new(
        coefficients: Coefficients,
        density: Vec<f32>,
        n: [usize; 3],
        (p0, p1): (Vec3, Vec3),
        world_to_medium: (Mat3, Vec3),
    ) -> Result<GridMedium, String> {
        if n.contains(&0) || n[0] * n[1] * n[2] != density.len() {
            return Err(format!(
                "the density grid has {} values, expected nx * ny * nz = {} * {} * {}",
                density.len(),
                n[0],
                n[1],
                n[2]
            ));
        }
        if let Some(d) = density.iter().find(|d| !(d.is_finite() && **d >= 0.0)) {
            return Err(format!(
                "a density of {d} is not a finite non-negative number"
            ));
        }
        let extent = p1 - p0;
        if !(extent.x > 0.0 && extent.y > 0.0 && extent.z > 0.0 && extent.is_finite()) {
            return Err(format!(
                "the box from p0 {p0:?} to p1 {p1:?} is empty; p1 must exceed p0 on every axis"
            ));
        }
        let majorant = MajorantGrid::new(&density, n, [MAJORANT_RES; 3]);
        Ok(GridMedium {
            coefficients,
            density,
            n,
            p0,
            inv_extent: extent.recip(),
            m: world_to_medium.0,
            t: world_to_medium.1,
            majorant,
        })
    }

    /// The largest density of the grid.
    pub fn max_density(&self) -> f32 {
        self.majorant.overall_max()
    }

    #[inline]
    fn sample(&self, x: i64, y: i64, z: i64) -> f32 {
        let [nx, ny, nz] = self.n.map(|v| v as i64);
        if x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz {
            return 0.0;
        }
        self.density[((z * ny + y) * nx + x) as usize]
    }

    /// Density at a point of the unit cube (box coordinates): trilinear between voxel centres.
    #[inline]
    pub fn density_at(&self, u: Vec3) -> f32 {
        let s = Vec3::new(
            u.x * self.n[0] as f32 - 0.5,
            u.y * self.n[1] as f32 - 0.5,
            u.z * self.n[2] as f32 - 0.5,
        );
        let f = s.floor();
        let (x, y, z) = (f.x as i64, f.y as i64, f.z as i64);
        let d = s - f;
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let c00 = lerp(self.sample(x, y, z), self.sample(x + 1, y, z), d.x);
        let c10 = lerp(self.sample(x, y + 1, z), self.sample(x + 1, y + 1, z), d.x);
        let c01 = lerp(self.sample(x, y, z + 1), self.sample(x + 1, y, z + 1), d.x);
        let c11 = lerp(
            self.sample(x, y + 1, z + 1),
            self.sample(x + 1, y + 1, z + 1),
            d.x,
        );
        lerp(lerp(c00, c10, d.y), lerp(c01, c11, d.y), d.z)
    }

    /// A world point in box coordinates (the unit cube spans the box).
    #[inline]
    pub fn to_box(&self, p: Vec3) -> Vec3 {
        (self.m * p + self.t - self.p0) * self.inv_extent
    }

    /// The coefficients at a world point.
    pub fn properties_at(&self, p: Vec3, w: &SampledWavelengths) -> MediumProperties {
        self.coefficients
            .properties(w, self.density_at(self.to_box(p)))
    }

    /// Delta-tracking collisions along `o + t d` (unit `d`, world space) for t in (0, t_max) against
    /// the majorant of each grid cell crossed; see `HomogeneousMedium::track` for `f` and the result.
    pub(super) fn track(
        &self,
        o: Vec3,
        d: Vec3,
        t_max: f32,
        w: &SampledWavelengths,
        sampler: &mut Sampler,
        mut f: impl FnMut(&Collision, &mut Sampler) -> bool,
    ) -> SampledSpectrum {
        let base = self.coefficients.properties(w, 1.0);
        let sigma_t = base.sigma_a + base.sigma_s;
        let ou = self.to_box(o);
        let du = (self.m * d) * self.inv_extent;
        // The ray's overlap with the unit cube.
        let (mut t0, mut t1) = (0.0f32, t_max);
        for a in 0..3 {
            let inv = 1.0 / du[a];
            let (mut ta, mut tb) = ((0.0 - ou[a]) * inv, (1.0 - ou[a]) * inv);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            if ta.is_nan() || tb.is_nan() {
                // Parallel to this slab: inside it or never.
                if !(0.0..=1.0).contains(&ou[a]) {
                    return SampledSpectrum::one();
                }
                continue;
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
        }
        if !(t0 < t1) {
            return SampledSpectrum::one();
        }
        let mut t_maj = SampledSpectrum::one();
        for (s0, s1, m) in self.majorant.walk(ou, du, t0, t1) {
            let sigma_maj = sigma_t * m;
            if !(sigma_maj[0] > 0.0) {
                t_maj *= super::homogeneous::beer(sigma_maj, s1 - s0);
                continue;
            }
            let mut t = s0;
            loop {
                let dt = -(1.0 - sampler.get_1d()).ln() / sigma_maj[0];
                if !(t + dt < s1) {
                    t_maj *= super::homogeneous::beer(sigma_maj, s1 - t);
                    break;
                }
                t += dt;
                t_maj *= super::homogeneous::beer(sigma_maj, dt);
                let density = self.density_at(ou + du * t);
                let c = Collision {
                    t,
                    p: o + d * t,
                    props: base.scaled(density),
                    sigma_maj,
                    t_maj,
                };
                if !f(&c, sampler) {
                    return SampledSpectrum::one();
                }
                t_maj = SampledSpectrum::one();
            }
        }
        t_maj
    }
}
