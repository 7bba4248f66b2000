//! Time along a path (docs/transient.md), shared by the integrators: the setup of a transient
//! render (bins, the time convention, the group index of every dielectric material) and the clock a
//! path keeps. Light travels each straight leg at the group velocity c / n_g(lambda) of the
//! dielectric it is in (`RefractiveIndex::group_index`). Which dielectric: a path starts in vacuum (a
//! Cherenkov photon in the medium of its emitting segment, the camera in the closed dielectric
//! around it, if any) and toggles between vacuum and a dielectric's medium at every transmission
//! through a dielectric surface, so nested dielectrics are not followed (a leg inside glass inside
//! water counts as glass, the leg after it as vacuum).

mod arrivals;

pub use arrivals::{Arrival, PathTime, ViewArrival, ViewTimes};

use crate::light::Light;
use crate::scene::RenderScene;
use cherenkov_core::math::Vec3;
use cherenkov_core::SurfaceHit;
use cherenkov_film::transient::C_M_PER_NS;
use cherenkov_film::TimeBins;
use cherenkov_physics::RefractiveIndex;
use cherenkov_scene::description::MaterialKind;
use cherenkov_scene::Scene;

/// What a transient render needs besides the SPPM settings: the bins, the time convention, the
/// kernel, and the group index of every dielectric material.
#[derive(Clone, Debug)]
pub struct TransientSetup {
    /// The time bins.
    pub bins: TimeBins,
    /// Time at the visible point (mitransient's unwarped view) instead of at the sensor.
    pub unwarped: bool,
    /// Half-width of the time kernel at the initial radius, ns; it shrinks in proportion to the
    /// radius (docs/transient.md). 0 bins by histogram.
    pub kernel_ns: f64,
    /// Nanoseconds light takes over one scene unit in vacuum.
    ns_per_unit: f64,
    /// Per material id, the refractive index of a dielectric.
    material_index: Vec<Option<RefractiveIndex>>,
    /// The index of the dielectric around the camera, if it is inside one.
    camera_index: Option<RefractiveIndex>,
}

impl TransientSetup {
    /// The setup for `desc` as built into `scene`: scene units in metres of the first Cherenkov light's
    /// `metersperunit` (1 without one), the kernel half-width half a bin.
    pub fn new(desc: &Scene, scene: &RenderScene, bins: TimeBins, unwarped: bool) -> Self {
        let mpu = scene
            .lights
            .iter()
            .find_map(|l| match l {
                Light::Cherenkov(c) => Some(c.meters_per_unit()),
                _ => None,
            })
            .unwrap_or(1.0);
        let material_index = desc
            .materials
            .iter()
            .map(|m| match &m.kind {
                MaterialKind::Dielectric { eta, .. } => crate::cherenkov::substances::index_of(eta)
                    .ok()
                    .map(|(ri, _)| ri),
                _ => None,
            })
            .collect();
        // The camera's medium: the innermost closed dielectric around its position, found by
        // crossing parity as the particle tracker finds a track's start (substances.rs).
        let mut warnings = Vec::new();
        let substances =
            crate::cherenkov::SceneSubstances::new(desc, &scene.geometry, &mut warnings);
        let camera = scene
            .camera
            .generate_ray(
                cherenkov_core::math::Vec2::splat(0.5),
                cherenkov_core::math::Vec2::splat(0.5),
            )
            .o;
        let camera_index = substances
            .enclosing(&scene.geometry, camera)
            .last()
            .and_then(|&(_, m)| substances.indices.get(m as usize).cloned());
        TransientSetup {
            bins,
            unwarped,
            kernel_ns: 0.5 * bins.width_ns,
            ns_per_unit: mpu / C_M_PER_NS,
            material_index,
            camera_index,
        }
    }

    /// A clock for the camera sub-path at `lambda`: at 0, in the camera's medium.
    pub(crate) fn camera_clock(&self, lambda: f32) -> Clock {
        match &self.camera_index {
            Some(index) => Clock::inside(0.0, lambda, index),
            None => Clock::new(0.0, lambda),
        }
    }

    /// Nanoseconds per scene unit in vacuum.
    pub fn ns_per_unit(&self) -> f64 {
        self.ns_per_unit
    }

    /// The kernel half-width of an iteration of search radius `r` when the render started at `r0`.
    pub fn kernel_at(&self, r: f64, r0: f64) -> f64 {
        if r0 > 0.0 {
            self.kernel_ns * (r / r0)
        } else {
            self.kernel_ns
        }
    }

    /// The settings-text lines of a transient render (docs/partial-format.md).
    pub fn settings_lines(&self) -> String {
        format!(
            "timebins={}\ntime={}\ntimekernel={:?}\n",
            self.bins.describe(),
            if self.unwarped { "unwarped" } else { "sensor" },
            self.kernel_ns
        )
    }
}

/// A path's clock: time so far and the group index of the medium it is in, at one wavelength.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Clock {
    /// Time so far, ns.
    pub(crate) t: f64,
    ng: f64,
    inside: bool,
    lambda: f64,
}

impl Clock {
    /// A clock at `t` ns, in vacuum, for light of `lambda` nm.
    pub(crate) fn new(t: f64, lambda: f32) -> Clock {
        Clock {
            t,
            ng: 1.0,
            inside: false,
            lambda: lambda as f64,
        }
    }

    /// A clock at `t` inside a medium of index `index`.
    pub(crate) fn inside(t: f64, lambda: f32, index: &RefractiveIndex) -> Clock {
        let mut c = Clock::new(t, lambda);
        c.ng = index.group_index(c.lambda);
        c.inside = true;
        c
    }

    /// Advances over a straight leg from `a` to `b`.
    #[inline]
    pub(crate) fn leg(&mut self, setup: &TransientSetup, a: Vec3, b: Vec3) {
        self.t += self.leg_ns(setup, a, b);
    }

    /// The time a straight leg from `a` to `b` in the clock's medium takes, ns (the clock is not
    /// advanced).
    #[inline]
    pub(crate) fn leg_ns(&self, setup: &TransientSetup, a: Vec3, b: Vec3) -> f64 {
        (b - a).length() as f64 * self.ng * setup.ns_per_unit
    }

    /// After a bounce at `hit` from `wo` to `wi`: a transmission through a dielectric enters its
    /// medium from vacuum, or leaves to vacuum.
    #[inline]
    pub(crate) fn bounce(&mut self, setup: &TransientSetup, hit: &SurfaceHit, wo: Vec3, wi: Vec3) {
        if wo.dot(hit.ng) * wi.dot(hit.ng) >= 0.0 {
            return;
        }
        let index = setup
            .material_index
            .get(hit.material as usize)
            .and_then(|i| i.as_ref());
        let Some(index) = index else { return };
        if self.inside {
            self.inside = false;
            self.ng = 1.0;
        } else {
            self.inside = true;
            self.ng = index.group_index(self.lambda);
        }
    }
}
