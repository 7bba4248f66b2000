//! SPPM in participating media (docs/sppm.md, "Participating media").
//!
//! Scenes with media take this module's camera and photon passes instead of `camera.rs` and
//! `photons.rs`:
//! - the camera path does not scatter in media: each stretch of it through a medium is a *camera
//!   segment*, recorded with its throughput, and the path goes on to the next surface attenuated by
//!   the segment's transmittance. Surfaces are handled as in `camera.rs` (visible points, specular
//!   chains), with next-event estimation through media and interfaces;
//! - photons fly through media with the medium API's free-flight sampling (hero wavelength, spectral
//!   MIS ratios), scatter by the phase function and are stored at every scattering point in a medium
//!   as *volume photons* (from the first: the camera does no next-event estimation in media, so the
//!   photons carry single scattering too). At surfaces they deposit at visible points as before;
//! - after the photon pass, every camera segment gathers the volume photons within the iteration's
//!   volume radius r of it, the point x beam (2D) estimate of Jarosz et al. 2011:
//!
//!   L_segment = beta / (N pi r^2) * sum over photons of Tr(o, t_p) p(-d, -d_p) Phi_p,
//!
//!   with t_p the photon's projection on the segment (0 <= t_p <= t_max), Phi_p its flux (the
//!   collision estimate: sigma_s is in it), p the phase function at the photon, d_p its direction of
//!   flight, N the photons traced. The radius follows the surface schedule (a 2D kernel, as on
//!   surfaces) from [`VOLUME_RADIUS_FACTOR`] times the surface's initial radius.
//!
//! Everything is a function of (scene, settings, seed, iteration): photons are stored in photon order
//! (chunks reduced in chunk order), the grid's cells list them in that order, and each pixel's
//! segments are gathered by one task in segment order, so the image does not depend on the thread
//! count and iterations stay mergeable.

use super::beam_grid::PhotonGrid;
use super::camera::{VisiblePoint, VisiblePoints, SHARP_GLOSSY_ALPHA};
use super::photons::{deposit, PhotonSums, CHUNKS_PER_WAVE, PHOTON_CHUNK};
use super::wavelengths::{bsdf_at, keep_hero_wavelength, photon_hero_slot};
use super::Iteration;
use crate::light::sampling::{emitted_at_hit, BsdfRay, ShadingPoint};
use crate::light::{Light, LightSampler};
use crate::medium::{
    sample_interaction, transmittance, Crossing, Medium, MediumEvent, MediumId, PathWeights,
    ShadowWeights,
};
use crate::sampler::Sampler;
use crate::scene::{RenderScene, MAX_INTERFACE_CROSSINGS};
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Vec2, Vec3, PI};
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_core::sampling::power_heuristic;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_film::PixelBounds;
use cherenkov_shading::TransportMode;
use rayon::prelude::*;

/// The volume radius's initial value in surface initial radii. Volume photons are sparser per unit
/// area across a camera segment than surface photons on a surface (only the scattered share of the
/// flux is stored, spread through the volume), so the volume kernel starts wider.
pub const VOLUME_RADIUS_FACTOR: f32 = 2.0;

/// Last word of the random-number key of a pixel's volume gather (transmittance estimates in
/// heterogeneous media): (seed, iteration, pixel, this).
const GATHER_STREAM: u64 = 3;

/// Pixels per parallel task of the camera and gather passes (any value gives the same image).
const PIXELS_PER_TASK: usize = 64;

/// A stretch of a camera path through a medium.
#[derive(Clone, Copy, Debug)]
pub(super) struct CameraSegment {
    o: Vec3,
    /// Unit direction.
    d: Vec3,
    /// Length (infinite if the ray left the scene).
    t_max: f32,
    /// Camera throughput at `o`.
    beta: SampledSpectrum,
    medium: MediumId,
    /// Surface bounces of the camera path before the segment.
    depth: u32,
}

/// A photon stored at a scattering point in a medium.
#[derive(Clone, Copy, Debug)]
pub(super) struct VolumePhoton {
    p: Vec3,
    /// Unit direction of flight before the scattering.
    d: Vec3,
    /// Flux (collision estimate) in the iteration's wavelength order.
    flux: SampledSpectrum,
    medium: MediumId,
    /// Vertex index of the scattering on the photon's path (1 = first).
    depth: u32,
}

/// Buffers of the volume estimate, allocated once per render and refilled by every iteration.
#[derive(Default)]
pub(super) struct VolumeState {
    /// Per pixel, the camera segments of this iteration's camera path.
    segments: Vec<Vec<CameraSegment>>,
    /// The iteration's volume photons in photon order.
    photons: Vec<VolumePhoton>,
    /// Per chunk of a wave, its volume photons.
    lists: Vec<Vec<VolumePhoton>>,
    grid: PhotonGrid,
    /// Per light, the medium its photons start in ([`photon_start_media`]).
    light_media: Vec<MediumId>,
    /// Per Cherenkov light, the medium of each emitting segment ([`cherenkov_start_media`]).
    cherenkov_media: Vec<Vec<MediumId>>,
}

impl VolumeState {
    /// Buffers for `npix` pixels.
    pub(super) fn new(scene: &RenderScene, npix: usize) -> Self {
        VolumeState {
            light_media: if npix > 0 {
                photon_start_media(scene)
            } else {
                Vec::new()
            },
            cherenkov_media: if npix > 0 {
                cherenkov_start_media(scene)
            } else {
                Vec::new()
            },
            segments: (0..npix).map(|_| Vec::new()).collect(),
            photons: Vec::new(),
            lists: (0..CHUNKS_PER_WAVE).map(|_| Vec::new()).collect(),
            grid: PhotonGrid::default(),
        }
    }
}

/// Directions of the point-location rays of [`photon_start_media`]: the 14 axis and diagonal
/// directions, tilted so that none runs along an axis-aligned wall.
fn locate_directions() -> [Vec3; 14] {
    let tilt = |v: Vec3| (v + Vec3::new(0.013, 0.029, 0.017)).normalize();
    let mut out = [Vec3::ZERO; 14];
    let mut k = 0;
    for a in 0..3 {
        for s in [-1.0f32, 1.0] {
            let mut v = Vec3::ZERO;
            v[a] = s;
            out[k] = tilt(v);
            k += 1;
        }
    }
    for i in 0..8 {
        let v = Vec3::new(
            if i & 1 == 0 { -1.0 } else { 1.0 },
            if i & 2 == 0 { -1.0 } else { 1.0 },
            if i & 4 == 0 { -1.0 } else { 1.0 },
        );
        out[k] = tilt(v);
        k += 1;
    }
    out
}

/// Per light, the medium its photons start in. An area light on a transition surface leaves to the
/// side of its photon (`RenderScene::light_medium`, decided per photon; here its value for the
/// light's normal). Otherwise the medium around the light: point-location rays in 14 directions,
/// each taking the side of the first transition surface it meets, and the majority of the rays that
/// met one (rays that leave the scene through walls that are not transitions say nothing). One
/// ray, as `RenderScene::medium_at` casts, can leave a closed room through its ceiling and report
/// vacuum for a light inside a fog-filled room whose only transition is its open front.
pub(super) fn photon_start_media(scene: &RenderScene) -> Vec<MediumId> {
    let dirs = locate_directions();
    (0..scene.lights.len())
        .map(|li| {
            let p = match &scene.lights[li] {
                Light::Area(a) => {
                    if scene.medium_interface(a.prim).is_some() {
                        return scene.light_medium(li, Vec3::ZERO, Vec3::ZERO);
                    }
                    let s = scene.geometry.sample_area(a.prim, Vec2::splat(0.5));
                    s.p + s.n * (1e-4 * scene.scene_radius)
                }
                Light::Point(l) => l.position,
                Light::Spot(l) => l.position,
                _ => return scene.light_medium(li, Vec3::ZERO, Vec3::ZERO),
            };
            vote_medium(scene, p, &dirs)
        })
        .collect()
}

/// The medium at `p` by the vote of [`photon_start_media`]: rays in the 14 directions `dirs`, each
/// taking the side of the first transition surface it meets, and the majority of those that met
/// one (ties to the first medium met, in direction order); `RenderScene::medium_at` if none did.
fn vote_medium(scene: &RenderScene, p: Vec3, dirs: &[Vec3; 14]) -> MediumId {
    let mut votes: Vec<(MediumId, u32)> = Vec::new();
    for &d in dirs {
        let mut ray = Ray::new(p, d);
        for _ in 0..=MAX_INTERFACE_CROSSINGS {
            let Some(hit) = scene.intersect(&ray) else {
                break;
            };
            if let Some(mi) = scene.medium_interface(hit.prim) {
                let m = mi.toward(hit.ng, -d);
                match votes.iter_mut().find(|(v, _)| *v == m) {
                    Some((_, n)) => *n += 1,
                    None => votes.push((m, 1)),
                }
                break;
            }
            ray = spawn_ray(hit.p, hit.ng, d);
        }
    }
    let mut best: Option<(MediumId, u32)> = None;
    for &(m, n) in &votes {
        if best.is_none_or(|(_, b)| n > b) {
            best = Some((m, n));
        }
    }
    best.map_or_else(|| scene.medium_at(p), |(m, _)| m)
}

/// Per light, the medium each of a Cherenkov light's emitting segments lies in
/// (`CherenkovLight::emitting_segments` order; empty for other lights): the vote of
/// [`vote_medium`] at the segment's midpoint. Tracks are split where they cross a dielectric, so a
/// segment lies in one substance; a water volume declared on a dielectric (`"string interior"` or
/// pbrt's `MediumInterface`) bounds one participating medium the same way. A segment crossing a
/// transition that is not a dielectric (an `interface` shape) takes its midpoint's medium whole.
/// The segments are located in parallel (14 rays each; the result does not depend on the threads).
pub(crate) fn cherenkov_start_media(scene: &RenderScene) -> Vec<Vec<MediumId>> {
    let dirs = locate_directions();
    scene
        .lights
        .iter()
        .map(|l| match l {
            Light::Cherenkov(c) => c
                .emitting_segments()
                .par_iter()
                .map(|&(o, d, len)| vote_medium(scene, o + d * (0.5 * len), &dirs))
                .collect(),
            _ => Vec::new(),
        })
        .collect()
}

/// Transmittance of the segment `o + t d` (unit `d`, t in (0, t)) in `m`: closed form in a
/// homogeneous medium, otherwise one ratio-tracking estimate, unbiased at each wavelength on its own
/// (no spectral MIS: the camera's wavelengths are the iteration's, not a random hero's).
#[inline]
fn segment_transmittance(
    m: &Medium,
    (o, d, t): (Vec3, Vec3, f32),
    w: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    if m.is_homogeneous() {
        return beer(m.properties_at(o, w).sigma_t(), t);
    }
    let mut sw = ShadowWeights::new();
    if !transmittance(m, (o, d, t), w, sampler, &mut sw) {
        return SampledSpectrum::zero();
    }
    sw.tr
}

/// `exp(-sigma t)` with `0 * inf = 0`.
#[inline]
fn beer(sigma: SampledSpectrum, t: f32) -> SampledSpectrum {
    sigma.map(|s| if s > 0.0 { (-s * t).exp() } else { 1.0 })
}

/// Camera pass in a scene with media: per pixel the direct estimate, the visible point and the
/// camera segments.
pub(super) fn camera_pass(
    ctx: &Iteration,
    b: PixelBounds,
    lds: &mut [SampledSpectrum],
    vps: &mut [Option<VisiblePoint>],
    vol: &mut VolumeState,
) {
    lds.par_iter_mut()
        .zip(vps.par_iter_mut())
        .zip(vol.segments.par_iter_mut())
        .enumerate()
        .with_min_len(PIXELS_PER_TASK)
        .with_max_len(PIXELS_PER_TASK)
        .for_each(|(i, ((ld, vp), segs))| {
            let (x, y) = super::pixel_at(b, i);
            segs.clear();
            (*ld, *vp) = camera_path(ctx, x, y, segs);
        });
}

/// The camera path of pixel (x, y) through media (see the module comment).
fn camera_path(
    ctx: &Iteration,
    x: u32,
    y: u32,
    segs: &mut Vec<CameraSegment>,
) -> (SampledSpectrum, Option<VisiblePoint>) {
    let Iteration {
        scene,
        settings,
        w,
        index: iteration,
        ..
    } = *ctx;
    let mut sampler = super::camera_sampler(settings.seed, iteration, x, y);
    let fs = scene.filter.sample(sampler.get_2d());
    let p_raster = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) + fs.offset;
    let mut ray: Ray = scene.camera.generate_ray(p_raster, sampler.get_2d());
    let mut beta = SampledSpectrum::splat(fs.weight);
    let mut ld = SampledSpectrum::zero();
    let mut single = false;
    let (mut depth, mut crossings) = (0u32, 0u32);
    let mut specular = true;
    let mut medium = scene.camera_medium;
    loop {
        let hit = scene.intersect(&ray);
        if let Some(m) = scene.medium(medium) {
            let len = ray.d.length();
            let d = ray.d / len;
            let t_max = hit.as_ref().map_or(f32::INFINITY, |h| h.t * len);
            segs.push(CameraSegment {
                o: ray.o,
                d,
                t_max,
                beta,
                medium,
                depth,
            });
            beta *= segment_transmittance(m, (ray.o, d, t_max), w, &mut sampler);
            if beta.is_black() || beta.has_non_finite() {
                break;
            }
        }
        let Some(hit) = hit else {
            if specular {
                for &i in &scene.infinite_lights {
                    ld += beta * scene.lights[i].le_escaped(ray.d, w);
                }
            }
            break;
        };
        match scene.cross_boundary(&hit, &mut ray, &mut medium, &mut crossings) {
            Crossing::Passed => continue,
            Crossing::TooMany => break,
            Crossing::Surface => {}
        }
        let wo = -ray.d.normalize();
        if hit.light != NONE && specular {
            if let Light::Area(area) = &scene.lights[hit.light as usize] {
                ld += beta * area.l(hit.ng, wo, w);
            }
        }
        if depth == settings.max_depth {
            break;
        }
        depth += 1;
        let u = sampler.get_1d();
        let bsdf = bsdf_at(scene, &hit, w, &mut single, &mut beta, u);
        let sharp = depth < settings.max_depth
            && bsdf
                .sharpest_glossy_alpha()
                .is_some_and(|a| a < SHARP_GLOSSY_ALPHA);
        let sp = ShadingPoint {
            hit: &hit,
            wo,
            bsdf: &bsdf,
        };
        if sharp {
            ld += beta * direct_light(scene, &sp, medium, w, &mut sampler);
        } else if bsdf.flags().has_non_specular() {
            ld += beta * direct_light(scene, &sp, medium, w, &mut sampler);
            let vp = VisiblePoint::new(&hit, (&bsdf, u), wo, beta, depth, 0.0);
            return (ld, Some(vp));
        }
        let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
        let Some(bs) = bsdf.sample_f(wo, uc, u2, TransportMode::Radiance) else {
            break;
        };
        if !(bs.pdf > 0.0) || bs.f.is_black() {
            break;
        }
        beta *= bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
        if beta.has_non_finite() || beta.is_black() {
            break;
        }
        specular = bs.flags.is_specular();
        medium = scene.medium_after(&hit, bs.wi, medium);
        ray = spawn_ray(hit.p, hit.ng, bs.wi);
    }
    (ld, None)
}

/// Direct light at `sp` (the path arrived in `medium`) through media and interfaces: one light
/// sample and one BSDF sample combined by the power heuristic, each attenuated by the transmittance
/// to the light. The reflected radiance, not yet times the path throughput.
fn direct_light(
    scene: &RenderScene,
    sp: &ShadingPoint,
    medium: MediumId,
    w: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let mut ld = SampledSpectrum::zero();
    let (u_l, u_l2) = (sampler.get_1d(), sampler.get_2d());
    let ctx = sp.light_context();
    if let Some((idx, pmf)) = scene.light_sampler.sample(u_l) {
        let light = &scene.lights[idx];
        if light.reachable_by_nee() {
            if let Some(ls) = light.sample_li(&scene.geometry, &ctx, u_l2, w) {
                let f =
                    sp.bsdf.f(sp.wo, ls.wi, TransportMode::Radiance) * ls.wi.dot(sp.hit.ns).abs();
                if !f.is_black() && ls.pdf > 0.0 {
                    let m = scene.medium_after(sp.hit, ls.wi, medium);
                    let tr =
                        scene.transmittance_between(sp.hit.p, sp.hit.ng, m, ls.p_light, w, sampler);
                    let weight = if ls.delta {
                        1.0
                    } else {
                        let bsdf_pdf = sp.bsdf.pdf(sp.wo, ls.wi, TransportMode::Radiance);
                        power_heuristic(pmf * ls.pdf, bsdf_pdf)
                    };
                    ld += f * tr * ls.l * (weight / (pmf * ls.pdf));
                }
            }
        }
    }
    let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
    let Some(bs) = sp.bsdf.sample_f(sp.wo, uc, u2, TransportMode::Radiance) else {
        return ld;
    };
    if !(bs.pdf > 0.0) || bs.f.is_black() {
        return ld;
    }
    let f = bs.f * (bs.wi.dot(sp.hit.ns).abs() / bs.pdf);
    let from = BsdfRay {
        from: ctx,
        pdf: if bs.pdf_is_proportional {
            sp.bsdf.pdf(sp.wo, bs.wi, TransportMode::Radiance)
        } else {
            bs.pdf
        },
        specular: bs.flags.is_specular(),
    };
    // Follow the ray through interfaces to the first surface, attenuating.
    let mut m = scene.medium_after(sp.hit, bs.wi, medium);
    let mut ray = spawn_ray(sp.hit.p, sp.hit.ng, bs.wi);
    let mut tr = SampledSpectrum::one();
    for _ in 0..=MAX_INTERFACE_CROSSINGS {
        let hit = scene.intersect(&ray);
        if let Some(med) = scene.medium(m) {
            let len = ray.d.length();
            let t = hit.as_ref().map_or(f32::INFINITY, |h| h.t * len);
            tr *= segment_transmittance(med, (ray.o, ray.d / len, t), w, sampler);
            if tr.is_black() {
                return ld;
            }
        }
        match hit {
            Some(h) if scene.is_boundary(&h) => {
                m = scene.medium_after(&h, ray.d, m);
                ray = spawn_ray(h.p, h.ng, ray.d);
            }
            Some(h) => {
                if let Some((le, weight)) = emitted_at_hit(scene, &h, -bs.wi, w, &from) {
                    ld += f * tr * le * weight;
                }
                return ld;
            }
            None => {
                for (le, weight) in crate::light::sampling::escaped(scene, bs.wi, w, &from) {
                    ld += f * tr * le * weight;
                }
                return ld;
            }
        }
    }
    ld
}

/// Photon pass in a scene with media: as `photons::photon_pass` (surface deposits into `sums`), and
/// the volume photons into `vol`, in photon order.
pub(super) fn photon_pass(
    ctx: &Iteration,
    photons: u64,
    vis: &VisiblePoints,
    sums: &mut PhotonSums,
    vol: &mut VolumeState,
) {
    let light_sampler =
        LightSampler::for_wavelengths(&ctx.scene.lights, &ctx.scene.geometry, ctx.w);
    let PhotonSums {
        phi, counts, lists, ..
    } = sums;
    phi.fill([0.0; N_WAVELENGTHS]);
    counts.fill(0);
    vol.photons.clear();
    let starts = StartMedia {
        lights: &vol.light_media,
        cherenkov: &vol.cherenkov_media,
    };
    let chunks = photons.div_ceil(PHOTON_CHUNK);
    let mut c0 = 0u64;
    while c0 < chunks {
        let c1 = (c0 + CHUNKS_PER_WAVE).min(chunks);
        let n = (c1 - c0) as usize;
        lists[..n]
            .par_iter_mut()
            .zip(vol.lists[..n].par_iter_mut())
            .enumerate()
            .with_max_len(1)
            .for_each(|(k, (deposits, volume))| {
                let first = (c0 + k as u64) * PHOTON_CHUNK;
                let count = PHOTON_CHUNK.min(photons - first);
                deposits.clear();
                volume.clear();
                let out = Deposits { deposits, volume };
                trace_photons(ctx, first..first + count, vis, &light_sampler, starts, out);
            });
        for list in &lists[..n] {
            for (v, f) in list {
                let acc = &mut phi[*v as usize];
                for k in 0..N_WAVELENGTHS {
                    acc[k] += f[k] as f64;
                }
                if let Some(c) = counts.get_mut(*v as usize) {
                    *c += 1;
                }
            }
        }
        for list in &vol.lists[..n] {
            vol.photons.extend_from_slice(list);
        }
        c0 = c1;
    }
}

/// Where a chunk of photons puts what it finds.
struct Deposits<'a> {
    /// Surface deposits (visible point, flux).
    deposits: &'a mut Vec<(u32, SampledSpectrum)>,
    /// Volume photons.
    volume: &'a mut Vec<VolumePhoton>,
}

/// Where photons start: per light ([`photon_start_media`]) and, for Cherenkov lights, per emitting
/// segment ([`cherenkov_start_media`]).
#[derive(Clone, Copy)]
struct StartMedia<'a> {
    lights: &'a [MediumId],
    cherenkov: &'a [Vec<MediumId>],
}

/// Traces photons `photons` through media and surfaces (light `i` starting in `starts.lights[i]`, a
/// Cherenkov light's photon in its emitting segment's medium): surface deposits and volume photons
/// to `out`, in order.
fn trace_photons(
    ctx: &Iteration,
    photons: std::ops::Range<u64>,
    vis: &VisiblePoints,
    light_sampler: &LightSampler,
    starts: StartMedia,
    out: Deposits,
) {
    let Deposits { deposits, volume } = out;
    let Iteration {
        scene,
        settings,
        w,
        index: iteration,
        ..
    } = *ctx;
    for j in photons {
        let mut sampler = super::photon_sampler(settings.seed, iteration, j);
        let Some((li, pmf)) = light_sampler.sample(sampler.get_1d()) else {
            return;
        };
        let light = &scene.lights[li];
        let hero = photon_hero_slot(j);
        let wr = w.rotated(hero);
        let w = &wr;
        let (u1, u2) = (sampler.get_2d(), sampler.get_2d());
        let (le, segment_medium) = match light {
            Light::Cherenkov(c) => match c.sample_le_segment(u1, u2, w) {
                Some((le, k)) => (le, starts.cherenkov.get(li).and_then(|m| m.get(k)).copied()),
                None => continue,
            },
            _ => match light.sample_le(&scene.geometry, u1, u2, w) {
                Some(le) => (le, None),
                None => continue,
            },
        };
        let denom = pmf * le.pdf_pos * le.pdf_dir;
        if !(denom > 0.0) || le.l.is_black() {
            continue;
        }
        let cos = if le.n == Vec3::ZERO {
            1.0
        } else {
            le.n.dot(le.ray.d.normalize()).abs()
        };
        let mut pw = PathWeights::new();
        pw.beta = le.l * (cos / denom);
        let first_deposit = if light.reachable_by_nee() { 2 } else { 1 };
        let mut single = light.emits_one_wavelength();
        if single {
            keep_hero_wavelength(&mut pw.beta);
        }
        // The photon's flux estimate (balance heuristic over the hero wavelengths, or the hero's
        // alone once one wavelength is kept), in the iteration's wavelength order.
        let flux = |pw: &PathWeights, single: bool| -> SampledSpectrum {
            let r = if single { pw.r_u[0] } else { pw.r_u.average() };
            (pw.beta / r).unrotated(hero)
        };
        let mut medium = match light {
            Light::Area(a) if scene.medium_interface(a.prim).is_some() => {
                scene.light_medium(li, le.ray.d, le.n)
            }
            _ => segment_medium.unwrap_or(starts.lights[li]),
        };
        let mut ray = le.ray;
        let (mut vertices, mut crossings) = (0u32, 0u32);
        let mut last = flux(&pw, single).max_value();
        loop {
            let hit = scene.intersect(&ray);
            let mut next = None;
            if let Some(m) = scene.medium(medium) {
                let len = ray.d.length();
                let d = ray.d / len;
                let t_max = hit.as_ref().map_or(f32::INFINITY, |h| h.t * len);
                let event = sample_interaction(m, ray.o, d, t_max, w, &mut sampler, &mut pw);
                if pw.is_dead() {
                    break;
                }
                if let MediumEvent::Scattered { p, phase, .. } = event {
                    vertices += 1;
                    volume.push(VolumePhoton {
                        p,
                        d,
                        flux: flux(&pw, single),
                        medium,
                        depth: vertices,
                    });
                    if vertices >= settings.max_depth {
                        break;
                    }
                    let ps = phase.sample(-d, sampler.get_2d());
                    if !(ps.pdf > 0.0) {
                        break;
                    }
                    pw.beta *= ps.p / ps.pdf;
                    next = Some(Ray::new(p, ps.wi));
                }
            }
            if next.is_none() {
                let Some(hit) = hit else { break };
                match scene.cross_boundary(&hit, &mut ray, &mut medium, &mut crossings) {
                    Crossing::Passed => continue,
                    Crossing::TooMany => break,
                    Crossing::Surface => {}
                }
                vertices += 1;
                let wi = -ray.d.normalize();
                // The flux as it arrived; deposited only on surfaces with a non-specular part
                // (where visible points are), as in the surface photon pass.
                let phi = flux(&pw, single);
                let u = sampler.get_1d();
                let bsdf = bsdf_at(scene, &hit, w, &mut single, &mut pw.beta, u);
                if vertices >= first_deposit && bsdf.flags().has_non_specular() {
                    deposit(ctx, vis, &hit, wi, vertices, phi, deposits);
                }
                if vertices >= settings.max_depth {
                    break;
                }
                let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
                let Some(bs) = bsdf.sample_f(wi, uc, u2, TransportMode::Importance) else {
                    break;
                };
                if !(bs.pdf > 0.0) || bs.f.is_black() {
                    break;
                }
                pw.beta *= bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
                medium = scene.medium_after(&hit, bs.wi, medium);
                next = Some(spawn_ray(hit.p, hit.ng, bs.wi));
            }
            // Russian roulette on the change of the flux estimate since the last vertex.
            let now = flux(&pw, single).max_value();
            if !(last > 0.0) || !now.is_finite() {
                break;
            }
            let q = (1.0 - now / last).max(0.0);
            if sampler.get_1d() < q {
                break;
            }
            pw.beta /= 1.0 - q;
            last = now / (1.0 - q);
            if pw.is_dead() {
                break;
            }
            ray = next.expect("a scattering or a bounce made the next ray");
        }
    }
}

/// The volume estimate of every pixel, added to `lds`: the iteration's volume photons (radius
/// `r`, squared `r2`) gathered along each pixel's camera segments.
pub(super) fn gather(
    ctx: &Iteration,
    b: PixelBounds,
    vol: &mut VolumeState,
    r2: f32,
    photons: u64,
    lds: &mut [SampledSpectrum],
) {
    let r = r2.sqrt();
    let VolumeState {
        segments,
        photons: stored,
        grid,
        ..
    } = vol;
    grid.rebuild(stored.len(), r, |i| stored[i].p);
    if grid.entry_count() == 0 {
        return;
    }
    let (grid, stored) = (&*grid, &*stored);
    let scale = (1.0 / (photons as f64 * PI as f64 * r2 as f64)) as f32;
    lds.par_iter_mut()
        .zip(segments.par_iter())
        .enumerate()
        .with_min_len(PIXELS_PER_TASK)
        .with_max_len(PIXELS_PER_TASK)
        .for_each(|(i, (ld, segs))| {
            if segs.is_empty() {
                return;
            }
            let (x, y) = super::pixel_at(b, i);
            let mut sampler = Sampler::for_key(&[
                ctx.settings.seed,
                ctx.index as u64,
                ((y as u64) << 32) | x as u64,
                GATHER_STREAM,
            ]);
            let mut l = SampledSpectrum::zero();
            for s in segs {
                l += s.beta * gather_segment(ctx, grid, stored, s, r2, &mut sampler);
            }
            *ld += l * scale;
        });
}

/// The sum over the volume photons near segment `s` of transmittance x phase x flux.
fn gather_segment(
    ctx: &Iteration,
    grid: &PhotonGrid,
    stored: &[VolumePhoton],
    s: &CameraSegment,
    r2: f32,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let (scene, w) = (ctx.scene, ctx.w);
    let Some(m) = scene.medium(s.medium) else {
        return SampledSpectrum::zero();
    };
    let homogeneous = m.is_homogeneous().then(|| m.properties_at(s.o, w));
    let max_depth = ctx.settings.max_depth;
    let mut sum = SampledSpectrum::zero();
    grid.walk(s.o, s.d, s.t_max, |i, lo, hi| {
        let ph = &stored[i as usize];
        let t = (ph.p - s.o).dot(s.d);
        if !(t >= lo && t < hi && t >= 0.0 && t <= s.t_max)
            || ph.medium != s.medium
            || ph.depth + s.depth > max_depth
            || (ph.p - s.o - s.d * t).length_squared() >= r2
        {
            return;
        }
        let (tr, phase) = match &homogeneous {
            Some(props) => (beer(props.sigma_t(), t), props.phase),
            None => (
                segment_transmittance(m, (s.o, s.d, t), w, sampler),
                m.properties_at(ph.p, w).phase,
            ),
        };
        sum += tr * phase.p(-s.d, -ph.d) * ph.flux;
    });
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::medium::VACUUM;
    use std::path::Path;

    /// A closed box [lo, hi] with outward normals.
    fn tank(lo: [f32; 3], hi: [f32; 3]) -> String {
        let p: Vec<String> = (0..8)
            .map(|i| {
                let c = |a: usize| if i >> a & 1 == 0 { lo[a] } else { hi[a] };
                format!("{} {} {}", c(0), c(1), c(2))
            })
            .collect();
        // Vertex i has x from bit 0, y from bit 1, z from bit 2; faces wound outward.
        "Shape \"trianglemesh\" \"integer indices\" [ 0 2 1 1 2 3 4 5 6 5 7 6 0 1 4 1 5 4 \
         2 6 3 3 6 7 0 4 2 2 4 6 1 3 5 3 7 5 ] \"point3 P\" [ "
            .to_string()
            + &p.join(" ")
            + " ]"
    }

    fn scene(transport: &str) -> RenderScene {
        let text = format!(
            "Camera \"perspective\" WorldBegin
             MakeNamedMedium \"fog\" \"string type\" \"homogeneous\"
                 \"rgb sigma_a\" [ 0.1 0.1 0.1 ] \"rgb sigma_s\" [ 0.2 0.2 0.2 ]
             LightSource \"cherenkov\" \"string particle\" \"electron\" \"float energy\" [ 2 ]
                 \"point3 from\" [ 0 0 -1.5 ] \"point3 to\" [ 0 0 1 ] \"float maxlength\" [ 3 ]
                 \"integer particles\" [ 4 ] {transport}
             AttributeBegin Material \"dielectric\" \"string interior\" \"water\" {} AttributeEnd
             AttributeBegin MediumInterface \"fog\" \"\" Material \"dielectric\" \"float eta\" [ 1.4 ]
                 {} AttributeEnd",
            tank([-0.5, -0.5, -1.6], [0.5, 0.5, -0.4]),
            tank([-0.5, -0.5, 0.4], [0.5, 0.5, 1.6]),
        );
        let desc = cherenkov_scene::parse_str(&text, "t.pbrt", Path::new(".")).unwrap();
        RenderScene::build(&desc).unwrap()
    }

    /// Every emitting segment of a beam through a water tank (`"string interior"`), vacuum and a
    /// fog-filled glass tank (pbrt's explicit `MediumInterface`)
    /// starts its photons in the medium it lies in; before, all of them started in vacuum.
    /// `both`: the tracks reach the fog tank (straight tracks do; a 2 MeV electron's random walk stops
    /// within about a centimetre of water).
    fn check(transport: &str, both: bool) {
        let scene = scene(transport);
        let water = scene.medium_at(Vec3::new(0.0, 0.0, -1.0));
        let fog = scene.medium_at(Vec3::new(0.0, 0.0, 1.0));
        assert!(water != VACUUM && fog != VACUUM && water != fog);
        let media = cherenkov_start_media(&scene);
        let Light::Cherenkov(c) = &scene.lights[0] else {
            panic!("not a Cherenkov light")
        };
        let segments = c.emitting_segments();
        assert_eq!(media[0].len(), segments.len());
        let mut seen = [0usize; 3];
        for (&(o, d, len), &m) in segments.iter().zip(&media[0]) {
            let z = (o + d * (0.5 * len)).z;
            let want = if z < -0.4 {
                seen[0] += 1;
                water
            } else if z > 0.4 {
                seen[2] += 1;
                fog
            } else {
                seen[1] += 1;
                VACUUM
            };
            assert_eq!(m, want, "segment at z = {z}");
        }
        assert!(
            seen[0] > 0 && (seen[2] > 0 || !both),
            "segments per region {seen:?}"
        );
    }

    #[test]
    fn straight_segments_start_in_their_medium() {
        check("", true);
    }

    #[test]
    fn random_walk_steps_start_in_their_medium() {
        check("\"string transport\" \"randomwalk\"", false);
    }
}
