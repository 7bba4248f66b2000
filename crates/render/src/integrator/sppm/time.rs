//! Time-resolved SPPM (docs/transient.md): the camera sub-path keeps its travel time to the visible
//! point, a photon its emission time plus its travel time, and a deposit lands in the time bins of
//! their sum (the time at the sensor), or of the photon's time alone (unwarped: the time at the
//! visible point), spread by a box kernel whose half-width shrinks with the search radius.
//!
//! Light travels each straight leg at the group velocity c / n_g(lambda) of the dielectric it is in
//! (`RefractiveIndex::group_index`). Which dielectric: a path starts in vacuum (a Cherenkov photon in
//! the medium of its emitting segment, the camera in the closed dielectric around it, if any) and toggles between vacuum and a dielectric's medium at every
//! transmission through a dielectric surface, so nested dielectrics are not followed (a leg inside
//! glass inside water counts as glass, the leg after it as vacuum).

use super::camera::VisiblePoint;
use crate::light::Light;
use crate::scene::RenderScene;
use cherenkov_core::math::Vec3;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_core::SurfaceHit;
use cherenkov_film::transient::C_M_PER_NS;
use cherenkov_film::{TimeBins, TransientFilm};
use cherenkov_physics::RefractiveIndex;
use cherenkov_scene::description::MaterialKind;
use cherenkov_scene::Scene;
use rayon::prelude::*;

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
    pub(super) fn camera_clock(&self, lambda: f32) -> Clock {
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
pub(super) struct Clock {
    /// Time so far, ns.
    pub(super) t: f64,
    ng: f64,
    inside: bool,
    lambda: f64,
}

impl Clock {
    /// A clock at `t` ns, in vacuum, for light of `lambda` nm.
    pub(super) fn new(t: f64, lambda: f32) -> Clock {
        Clock {
            t,
            ng: 1.0,
            inside: false,
            lambda: lambda as f64,
        }
    }

    /// A clock at `t` inside a medium of index `index`.
    pub(super) fn inside(t: f64, lambda: f32, index: &RefractiveIndex) -> Clock {
        let mut c = Clock::new(t, lambda);
        c.ng = index.group_index(c.lambda);
        c.inside = true;
        c
    }

    /// Advances over a straight leg from `a` to `b`.
    #[inline]
    pub(super) fn leg(&mut self, setup: &TransientSetup, a: Vec3, b: Vec3) {
        self.t += (b - a).length() as f64 * self.ng * setup.ns_per_unit;
    }

    /// After a bounce at `hit` from `wo` to `wi`: a transmission through a dielectric enters its
    /// medium from vacuum, or leaves to vacuum.
    #[inline]
    pub(super) fn bounce(&mut self, setup: &TransientSetup, hit: &SurfaceHit, wo: Vec3, wi: Vec3) {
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

/// Per pixel and bin, the photon flux of an iteration, and the deposit times of a wave of chunks.
pub(super) struct TimeSums {
    /// Per pixel, per bin: flux in the iteration's wavelength order.
    pub(super) phi: Vec<[f64; N_WAVELENGTHS]>,
}

impl TimeSums {
    /// Sums for `npix` pixels of `bins` bins.
    pub(super) fn new(npix: usize, bins: &TimeBins) -> Self {
        TimeSums {
            phi: vec![[0.0; N_WAVELENGTHS]; npix * bins.count as usize],
        }
    }
}

/// One chunk's deposits: (visible point, flux).
type DepositList = Vec<(u32, SampledSpectrum)>;

/// Adds the deposits of one wave (`lists`, with their photon times in `times`) to the
/// per-bin sums: at visible point v with camera time t_v, a deposit of photon time t counts at
/// t + t_v (t unwarped), spread by the kernel of half-width `h` ns.
pub(super) fn reduce_wave(
    setup: &TransientSetup,
    h: f64,
    vps: &[Option<VisiblePoint>],
    (lists, times): (&[DepositList], &[Vec<f32>]),
    out: &mut TimeSums,
) {
    let nb = setup.bins.count as usize;
    for (list, times) in lists.iter().zip(times) {
        for ((v, f), t) in list.iter().zip(times) {
            let v = *v as usize;
            let cam = if setup.unwarped {
                0.0
            } else {
                vps[v].as_ref().map_or(0.0, |p| p.time as f64)
            };
            setup.bins.spread(*t as f64 + cam, h, |k, frac| {
                let acc = &mut out.phi[v * nb + k as usize];
                for c in 0..N_WAVELENGTHS {
                    acc[c] += f[c] as f64 * frac;
                }
            });
        }
    }
}

/// Adds the iteration's transient estimate to `film`: per pixel and bin, the bin's photon flux
/// times the camera throughput and `scale` (as the steady estimate), converted to colour; the
/// direct light (`lds` at the iteration's wavelengths plus `direct_rgb`) in the bin of the visible
/// point's camera time (time 0 unwarped or without a visible point).
pub(super) fn add_transient_estimate(
    setup: &TransientSetup,
    film: &mut TransientFilm,
    w: &SampledWavelengths,
    (lds, direct_rgb): (&[SampledSpectrum], &[[f32; 3]]),
    vps: &[Option<VisiblePoint>],
    sums: &TimeSums,
    scale: f32,
) {
    let nb = setup.bins.count as usize;
    let rejected: u64 = film
        .sums_mut()
        .par_chunks_mut(nb)
        .enumerate()
        .with_min_len(64)
        .map(|(i, pixel)| {
            let mut rejected = 0u64;
            let vp = vps[i].as_ref();
            let direct_at = if setup.unwarped {
                0.0
            } else {
                vp.map_or(0.0, |p| p.time as f64)
            };
            let mut direct = crate::color::to_linear_srgb(lds[i], w);
            for (d, e) in direct.iter_mut().zip(direct_rgb[i]) {
                *d += e;
            }
            let direct_bin = setup.bins.bin_of(direct_at).map(|k| k as usize);
            for (k, (sum, phi)) in pixel.iter_mut().zip(&sums.phi[i * nb..]).enumerate() {
                let mut rgb = [0.0f32; 3];
                let mut any = false;
                if let Some(vp) = vp {
                    if phi.iter().any(|v| *v != 0.0) {
                        let mut ind = SampledSpectrum::zero();
                        for c in 0..N_WAVELENGTHS {
                            ind[c] = phi[c] as f32;
                        }
                        ind *= vp.beta;
                        rgb = crate::color::to_linear_srgb(ind * scale, w);
                        any = true;
                    }
                }
                if direct_bin == Some(k) && direct.iter().any(|v| *v != 0.0) {
                    for (a, d) in rgb.iter_mut().zip(direct) {
                        *a += d;
                    }
                    any = true;
                }
                if any && !TransientFilm::add_into(sum, rgb) {
                    rejected += 1;
                }
            }
            rejected
        })
        .sum();
    film.add_rejected(rejected);
}

/// Why a transient render of `scene` with `settings` cannot be made, if it cannot.
pub(super) fn check(
    scene: &RenderScene,
    settings: &super::SppmSettings,
    setup: &TransientSetup,
    film: &cherenkov_film::Film,
    transient: &TransientFilm,
) -> Result<(), String> {
    if scene.has_media() {
        return Err("time-resolved rendering does not support participating media yet".into());
    }
    if settings.radius_update == super::RadiusUpdate::Pixel {
        return Err(
            "time-resolved rendering needs the global radius schedule (radiusupdate \"global\")"
                .into(),
        );
    }
    if settings.cherenkov.connects() {
        return Err(format!(
            "time-resolved rendering renders Cherenkov light by photons: cherenkovestimator '{}' is not supported (use photons)",
            settings.cherenkov.name()
        ));
    }
    cherenkov_film::transient::check_transient_size(film.bounds().area(), setup.bins.count)?;
    if transient.bounds() != film.bounds() || transient.bins() != setup.bins {
        return Err("the transient film does not match the film or the time bins".into());
    }
    Ok(())
}
