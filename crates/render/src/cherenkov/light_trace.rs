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
//! direct view's rule, `super::direct_view`). Photons per pass are as many as pixels; photon j of
//! pass k draws from the stream keyed by (seed, k, j, [`TRACE_STREAM`]), chunks of [`TRACE_CHUNK`]
//! run in parallel and their splats are added in chunk order, so the image does not depend on the
//! thread count.

use crate::distribution::Distribution1D;
use crate::light::Light;
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use cherenkov_core::math::Vec3;
use cherenkov_core::ray::{spawn_ray, spawn_ray_to};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_film::PixelBounds;
use cherenkov_shading::TransportMode;
use rayon::prelude::*;

/// Last word of the random-number key of a traced photon: (seed, pass, photon, this). SPPM's camera
/// and photon streams end in 1 and 2, the direct view's in 3.
pub const TRACE_STREAM: u64 = 4;
/// Photons per parallel task.
pub const TRACE_CHUNK: u64 = 1024;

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

/// True if light tracing applies: a pinhole camera, no participating media (the tracer follows
/// photons between surfaces only) and a Cherenkov light that emits.
pub fn available(scene: &RenderScene) -> bool {
    scene.camera.is_pinhole() && !scene.has_media() && sources(scene).is_some()
}

/// Adds pass `pass`'s light-traced image (one photon per pixel of the full film, each pixel's value
/// the mean over the photons, so it adds to one sample of every pixel) to `out`, the pixels of
/// `bounds` in row order. Paths longer than `max_depth` scattering events are left out, as the path
/// tracer leaves them.
pub fn add_traced(
    scene: &RenderScene,
    seed: u64,
    pass: u64,
    photons: u64,
    bounds: PixelBounds,
    max_depth: u32,
    out: &mut [[f32; 3]],
) {
    let Some(src) = sources(scene) else {
        return;
    };
    if photons == 0 || !scene.camera.is_pinhole() {
        return;
    }
    let chunks = photons.div_ceil(TRACE_CHUNK);
    let per_chunk: Vec<Vec<(usize, [f32; 3])>> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut splats = Vec::new();
            let end = ((c + 1) * TRACE_CHUNK).min(photons);
            for j in c * TRACE_CHUNK..end {
                trace(
                    scene,
                    &src,
                    (seed, pass, j),
                    photons,
                    max_depth,
                    bounds,
                    &mut splats,
                );
            }
            splats
        })
        .collect();
    for splats in per_chunk {
        for (i, rgb) in splats {
            for c in 0..3 {
                out[i][c] += rgb[c];
            }
        }
    }
}

/// Traces photon `j` of a pass of `photons` and pushes its camera connections (pixel index in
/// `bounds`, linear sRGB).
fn trace(
    scene: &RenderScene,
    src: &Sources,
    (seed, pass, j): (u64, u64, u64),
    photons: u64,
    max_depth: u32,
    bounds: PixelBounds,
    splats: &mut Vec<(usize, [f32; 3])>,
) {
    let mut sampler = Sampler::for_key(&[seed, pass, j, TRACE_STREAM]);
    let w = SampledWavelengths::sample_visible(sampler.get_1d());
    let (k, pmf, _) = src.choice.sample_discrete(sampler.get_1d());
    let (u1, u2) = (sampler.get_2d(), sampler.get_2d());
    let (li, connected) = src.lights[k];
    let light = &scene.lights[li];
    if !(pmf > 0.0) {
        return;
    }
    let Some(le) = light.sample_le(&scene.geometry, u1, u2, &w) else {
        return;
    };
    let denom = pmf * le.pdf_pos * le.pdf_dir * photons as f32;
    if !(denom > 0.0) || le.l.is_black() {
        return;
    }
    // A cone photon carries its first wavelength only (its direction depends on it): the others'
    // share goes to it, as SPPM's photons do.
    let mut beta = le.l * (1.0 / denom);
    beta[0] *= N_WAVELENGTHS as f32;
    for i in 1..N_WAVELENGTHS {
        beta[i] = 0.0;
    }
    let camera = scene.camera.position();
    let mut ray = le.ray;
    let (mut specular, mut past_diffuse) = (0u32, false);
    for hits in 1..=max_depth {
        let Some(hit) = scene.intersect_surface(&ray) else {
            return;
        };
        let wi = -ray.d.normalize();
        let mut wl = w;
        let bsdf = scene
            .materials
            .bsdf(hit.material, &hit, &mut wl, sampler.get_1d());
        if bsdf.flags().has_non_specular() && (specular > 0 || !connected || past_diffuse) {
            if let Some(v) = to_camera(scene, &bsdf, &hit, wi, camera, beta, &w) {
                if let Some(i) = bounds.index_of(v.0 .0, v.0 .1) {
                    splats.push((i, v.1));
                }
            }
        }
        if hits == max_depth {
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
        let new_beta = beta * bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
        // Russian roulette on the change in throughput, as SPPM's photons.
        let old = beta.max_value();
        if !(old > 0.0) {
            return;
        }
        let q = (1.0 - new_beta.max_value() / old).max(0.0);
        if sampler.get_1d() < q {
            return;
        }
        beta = new_beta / (1.0 - q);
        if beta.has_non_finite() || beta.is_black() {
            return;
        }
        ray = spawn_ray(hit.p, hit.ng, bs.wi);
    }
}

/// The connection of a non-specular vertex to the pinhole at `camera`: ((pixel x, y), linear sRGB),
/// or `None` if the camera does not see the vertex.
fn to_camera(
    scene: &RenderScene,
    bsdf: &cherenkov_shading::Bsdf,
    hit: &cherenkov_core::SurfaceHit,
    wi: Vec3,
    camera: Vec3,
    beta: SampledSpectrum,
    w: &SampledWavelengths,
) -> Option<((u32, u32), [f32; 3])> {
    let (raster, per_sr) = scene.camera.pinhole_view(hit.p)?;
    let to = camera - hit.p;
    let d2 = to.length_squared();
    if !(d2 > 0.0) || raster.x < 0.0 || raster.y < 0.0 {
        return None;
    }
    let wc = to / d2.sqrt();
    let f = bsdf.f(wi, wc, TransportMode::Importance) * wc.dot(hit.ns).abs();
    let value = beta * f * (per_sr / d2);
    if value.is_black() || value.has_non_finite() {
        return None;
    }
    if scene.occluded(&spawn_ray_to(hit.p, hit.ng, camera)) {
        return None;
    }
    let rgb = crate::color::to_linear_srgb(value, w);
    Some(((raster.x as u32, raster.y as u32), rgb))
}
