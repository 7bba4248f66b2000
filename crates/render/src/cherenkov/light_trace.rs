//! Light tracing from the Cherenkov cones to the pinhole, for the light the path tracer's connection
//! cannot reach: cone light that meets one or more specular surfaces (total internal reflection in a
//! water block, curved glass, mirrors) before its first diffuse surface (docs/cherenkov-light.md,
//! "Light tracing in the path tracer").
//!
//! A light path from a track to the camera is `track S^b D ... camera`, with b specular bounces before
//! the first non-specular vertex D. The path tracer and this tracer split the paths between them, so
//! that none is counted twice and nothing needs a MIS weight:
//!
//! - the path tracer's straight connection takes every path with b = 0 (whatever the camera side);
//! - its connection through one flat face (b = 1) takes the paths whose camera ray first met a
//!   specular surface (`integrator::path`: `refract` only after a specular first bounce);
//! - this tracer takes every path with b >= 1 whose last vertex before the camera is non-specular and
//!   seen directly by the pinhole: a photon leaves a cone (as SPPM's photons do), is followed through
//!   its specular bounces, and from its first non-specular vertex on, each non-specular vertex is
//!   connected to the camera. A photon whose first non-specular vertex comes with b = 0 stops there
//!   (that whole path family is the path tracer's). For a Cherenkov light the path tracer cannot
//!   connect to at all (off-cone emission), every b is traced.
//!
//! Left to neither: paths with b >= 2 (or b = 1 through a curved face) seen through a specular surface
//! from the camera, e.g. the floor seen through the water block in cornell-beam.
//!
//! A connection of a vertex x (photon throughput beta, arriving along -wi) to the pinhole c is the
//! pixel value beta f(wi, w_c) |cos(w_c, n_s)| / |c - x|^2 * dA_raster / d(omega)
//! ([`cherenkov_film::Camera::pinhole_view`]): the intensity the vertex sends toward c over the
//! distance squared is the irradiance at the pinhole, which the camera records as a delta light (the
//! direct view's rule, `super::direct_view`). Photons per pass are [`PHOTONS_PER_PIXEL`] per pixel; photon j of
//! pass k draws from the stream keyed by (seed, k, j, [`TRACE_STREAM`]), chunks of [`TRACE_CHUNK`]
//! run in parallel and their splats are added in chunk order, so the image does not depend on the
//! thread count.

use crate::distribution::Distribution1D;
use crate::light::Light;
use crate::medium::{sample_interaction, Crossing, MediumEvent, PathWeights, VACUUM};
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use crate::transient::{Clock, TransientSetup, ViewArrival};
use cherenkov_core::math::Vec3;
use cherenkov_core::ray::{spawn_ray, spawn_ray_to, Ray};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_film::PixelBounds;
use cherenkov_shading::TransportMode;
use rayon::prelude::*;

/// Last word of the random-number key of a traced photon: (seed, pass, photon, this). SPPM's camera
/// and photon streams end in 1 and 2, the direct view's in 3.
pub const TRACE_STREAM: u64 = 4;
/// Photons per parallel task.
pub const TRACE_CHUNK: u64 = 1024;
/// Photons traced per pass and pixel of the film: where most of a scene's Cherenkov light needs
/// specular bounces (cornell-beam), this tracer is the path tracer's main estimator of it.
pub const PHOTONS_PER_PIXEL: u64 = 4;

/// The Cherenkov lights a pass traces photons from, chosen by power, and whether the path tracer
/// connects to each (then only paths with a specular bounce before the first diffuse vertex are
/// traced).
struct Sources {
    choice: Distribution1D,
    lights: Vec<(usize, bool)>,
}

fn sources(scene: &RenderScene) -> Option<Sources> {
    let nee = scene.nee_lights();
    let lights: Vec<(usize, bool)> = scene
        .lights
        .iter()
        .enumerate()
        .filter(|(_, l)| matches!(l, Light::Cherenkov(_)))
        .map(|(i, _)| (i, nee.connectors[i].is_some()))
        .collect();
    let powers: Vec<f32> = lights
        .iter()
        .map(|&(i, _)| match &scene.lights[i] {
            Light::Cherenkov(c) => c.power(),
            _ => 0.0,
        })
        .collect();
    (!lights.is_empty() && powers.iter().any(|&p| p > 0.0)).then(|| Sources {
        choice: Distribution1D::new(&powers),
        lights,
    })
}

/// True if light tracing applies: a pinhole camera and a Cherenkov light that emits.
pub fn available(scene: &RenderScene) -> bool {
    scene.camera.is_pinhole() && sources(scene).is_some()
}

/// Adds pass `pass`'s light-traced image (`photons` photons over the full film, each pixel's value
/// the mean over the photons, so it adds to one sample of every pixel) to `out`, the pixels of
/// `bounds` in row order. Paths longer than `max_depth` scattering events are left out, as the path
/// tracer leaves them. With `time`, it also pushes every splat with its time (a time-resolved render
/// without participating media, docs/transient.md): the photon's emission time plus its legs at the
/// group index of the medium it is in (toggled at each transmission through a dielectric, as the
/// photons of SPPM are timed) up to the vertex seen by the pinhole, plus the leg from there to the
/// pinhole; unwarped, the time at that vertex.
#[allow(clippy::too_many_arguments)]
pub fn add_traced(
    scene: &RenderScene,
    seed: u64,
    pass: u64,
    photons: u64,
    bounds: PixelBounds,
    max_depth: u32,
    out: &mut [[f32; 3]],
    time: Option<(&TransientSetup, &mut Vec<ViewArrival>)>,
) {
    let Some(src) = sources(scene) else {
        return;
    };
    if photons == 0 || !scene.camera.is_pinhole() {
        return;
    }
    let chunks = photons.div_ceil(TRACE_CHUNK);
    let setup = time.as_ref().map(|(s, _)| *s);
    let per_chunk: Vec<Vec<TracedSplat>> = (0..chunks as usize)
        .into_par_iter()
        .with_max_len(1)
        .map(|c| {
            let c = c as u64;
            let mut splats = Vec::new();
            let end = ((c + 1) * TRACE_CHUNK).min(photons);
            for j in c * TRACE_CHUNK..end {
                trace(
                    scene,
                    &src,
                    (seed, pass, j),
                    photons,
                    (max_depth, setup),
                    bounds,
                    &mut splats,
                );
            }
            splats
        })
        .collect();
    let mut time = time;
    for splats in per_chunk {
        for (i, rgb, t_ns) in splats {
            for c in 0..3 {
                out[i][c] += rgb[c];
            }
            if let Some((_, list)) = time.as_mut() {
                list.push(ViewArrival {
                    pixel: i as u32,
                    rgb,
                    t_ns,
                });
            }
        }
    }
}

/// A traced splat: pixel index, linear sRGB, time (0 when not timed).
type TracedSplat = (usize, [f32; 3], f64);

/// Traces photon `j` of a pass of `photons` and pushes its camera connections (pixel index in
/// `bounds`, linear sRGB). In scenes with media the photon starts in its segment's medium, flies
/// free paths there (`medium::sample_interaction`, as SPPM's photons do) and a scattering point in a
/// medium is a non-specular vertex like a diffuse surface; connections to the camera carry the
/// transmittance of the media on the way.
fn trace(
    scene: &RenderScene,
    src: &Sources,
    (seed, pass, j): (u64, u64, u64),
    photons: u64,
    (max_depth, setup): (u32, Option<&TransientSetup>),
    bounds: PixelBounds,
    splats: &mut Vec<TracedSplat>,
) {
    let mut sampler = Sampler::for_key(&[seed, pass, j, TRACE_STREAM]);
    let w = SampledWavelengths::sample_visible(sampler.get_1d());
    let (k, pmf, _) = src.choice.sample_discrete(sampler.get_1d());
    let (u1, u2) = (sampler.get_2d(), sampler.get_2d());
    let (li, connected) = src.lights[k];
    let Light::Cherenkov(light) = &scene.lights[li] else {
        return;
    };
    if !(pmf > 0.0) {
        return;
    }
    let Some((le, segment)) = light.sample_le_segment(u1, u2, &w) else {
        return;
    };
    let denom = pmf * le.pdf_pos * le.pdf_dir * photons as f32;
    if !(denom > 0.0) || le.l.is_black() {
        return;
    }
    // A cone photon carries its first wavelength only (its direction depends on it): the others'
    // share goes to it, as SPPM's photons do.
    let mut pw = PathWeights::new();
    pw.beta = le.l * (1.0 / denom);
    pw.beta[0] *= N_WAVELENGTHS as f32;
    for i in 1..N_WAVELENGTHS {
        pw.beta[i] = 0.0;
    }
    let flux = |pw: &PathWeights| pw.beta / pw.r_u[0];
    // A timed photon's clock: its emission time, in its segment's medium (transient/mod.rs).
    let mut clock = setup.map(|_| {
        let t = light.emission_time_ns(segment, le.ray.o);
        match light.emission_index(segment) {
            Some(index) => Clock::inside(t, w.lambda[0], index),
            None => Clock::new(t, w.lambda[0]),
        }
    });
    let at = Pinhole {
        p: scene.camera.position(),
        w: &w,
        bounds,
        setup,
    };
    let mut medium = if scene.has_media() {
        scene
            .cherenkov_segment_media()
            .get(li)
            .and_then(|m| m.get(segment))
            .copied()
            .unwrap_or(scene.camera_medium)
    } else {
        VACUUM
    };
    let mut ray = le.ray;
    let (mut vertices, mut crossings) = (0u32, 0u32);
    let (mut specular, mut past_diffuse) = (0u32, false);
    loop {
        let hit = scene.intersect(&ray);
        if let Some(m) = scene.medium(medium) {
            let len = ray.d.length();
            let d = ray.d / len;
            let t_max = hit.as_ref().map_or(f32::INFINITY, |h| h.t * len);
            let event = sample_interaction(m, ray.o, d, t_max, &w, &mut sampler, &mut pw);
            if pw.is_dead() {
                return;
            }
            if let MediumEvent::Scattered { p, phase, .. } = event {
                vertices += 1;
                if !past_diffuse && specular == 0 && connected {
                    // No specular bounce before the first non-specular vertex: the path
                    // tracer's (it connects scattering points in media to the cones).
                    return;
                }
                past_diffuse = true;
                let wc = (at.p - p).normalize_or_zero();
                let f = phase.p(-d, wc);
                at.connect(
                    scene,
                    (p, Vec3::ZERO, medium),
                    (f, flux(&pw)),
                    clock.as_ref(),
                    &mut sampler,
                    splats,
                );
                if vertices >= max_depth {
                    return;
                }
                let ps = phase.sample(-d, sampler.get_2d());
                if !(ps.pdf > 0.0) {
                    return;
                }
                let before = flux(&pw).max_value();
                pw.beta *= ps.p / ps.pdf;
                if !roulette(&mut pw, before, &mut sampler) {
                    return;
                }
                ray = Ray::new(p, ps.wi);
                continue;
            }
        }
        let Some(hit) = hit else {
            return;
        };
        if let (Some(c), Some(setup)) = (clock.as_mut(), setup) {
            c.leg(setup, ray.o, hit.p);
        }
        match scene.cross_boundary(&hit, &mut ray, &mut medium, &mut crossings) {
            Crossing::Passed => continue,
            Crossing::TooMany => return,
            Crossing::Surface => {}
        }
        vertices += 1;
        let wi = -ray.d.normalize();
        let mut wl = w;
        let bsdf = scene
            .materials
            .bsdf(hit.material, &hit, &mut wl, sampler.get_1d());
        if bsdf.flags().has_non_specular() && (specular > 0 || !connected || past_diffuse) {
            let wc = (at.p - hit.p).normalize_or_zero();
            let f = bsdf.f(wi, wc, TransportMode::Importance) * wc.dot(hit.ns).abs();
            let leaving = scene.medium_after(&hit, wc, medium);
            at.connect(
                scene,
                (hit.p, hit.ng, leaving),
                (f, flux(&pw)),
                clock.as_ref(),
                &mut sampler,
                splats,
            );
        }
        if vertices >= max_depth {
            return;
        }
        let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
        let Some(bs) = bsdf.sample_f(wi, uc, u2, TransportMode::Importance) else {
            return;
        };
        if !(bs.pdf > 0.0) || bs.f.is_black() {
            return;
        }
        if !past_diffuse {
            if bs.flags.is_specular() {
                specular += 1;
            } else if specular == 0 && connected {
                // A path with no specular bounce before its first diffuse vertex is the path
                // tracer's, whatever follows.
                return;
            } else {
                past_diffuse = true;
            }
        }
        let before = flux(&pw).max_value();
        pw.beta *= bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
        if !roulette(&mut pw, before, &mut sampler) {
            return;
        }
        if let (Some(c), Some(setup)) = (clock.as_mut(), setup) {
            c.bounce(setup, &hit, wi, bs.wi);
        }
        medium = scene.medium_after(&hit, bs.wi, medium);
        ray = spawn_ray(hit.p, hit.ng, bs.wi);
    }
}

/// Russian roulette on the change of the photon's flux estimate at a vertex (pbrt-v3's rule, as
/// SPPM's photons); false ends the photon.
#[inline]
fn roulette(pw: &mut PathWeights, before: f32, sampler: &mut Sampler) -> bool {
    let now = (pw.beta / pw.r_u[0]).max_value();
    if !(before > 0.0) || !now.is_finite() {
        return false;
    }
    let q = (1.0 - now / before).max(0.0);
    if sampler.get_1d() < q {
        return false;
    }
    pw.beta /= 1.0 - q;
    !(pw.is_dead() || pw.beta.has_non_finite())
}

/// The pinhole that photons connect to, with the pass's wavelengths and the film's pixels.
struct Pinhole<'a> {
    p: Vec3,
    w: &'a SampledWavelengths,
    bounds: PixelBounds,
    setup: Option<&'a TransientSetup>,
}

impl Pinhole<'_> {
    /// Connects a non-specular vertex (point, geometric normal (zero in a medium), the medium the
    /// leg to the camera leaves into) of photon flux `flux`, scattering `f` toward the camera, and
    /// pushes the pixel value beta f / d^2 T dA_raster/d(omega) if the camera sees the point, at
    /// the time of `clock` (the photon's, at the point) plus the leg to the camera (unwarped: the
    /// time at the point).
    fn connect(
        &self,
        scene: &RenderScene,
        (p, ng, medium): (Vec3, Vec3, crate::medium::MediumId),
        (f, flux): (SampledSpectrum, SampledSpectrum),
        clock: Option<&Clock>,
        sampler: &mut Sampler,
        splats: &mut Vec<TracedSplat>,
    ) {
        let Some((raster, per_sr)) = scene.camera.pinhole_view(p) else {
            return;
        };
        let d2 = (self.p - p).length_squared();
        if !(d2 > 0.0) || raster.x < 0.0 || raster.y < 0.0 {
            return;
        }
        let value = flux * f * (per_sr / d2);
        if value.is_black() || value.has_non_finite() {
            return;
        }
        let Some(i) = self.bounds.index_of(raster.x as u32, raster.y as u32) else {
            return;
        };
        let tr = if scene.has_media() {
            scene.transmittance_between(p, ng, medium, self.p, self.w, sampler)
        } else if scene.occluded(&spawn_ray_to(p, ng, self.p)) {
            return;
        } else {
            SampledSpectrum::one()
        };
        if tr.is_black() {
            return;
        }
        let t_ns = match (clock, self.setup) {
            (Some(c), Some(s)) if s.unwarped => c.t,
            (Some(c), Some(s)) => c.t + c.leg_ns(s, p, self.p),
            _ => 0.0,
        };
        splats.push((i, crate::color::to_linear_srgb(value * tr, self.w), t_ns));
    }
}
