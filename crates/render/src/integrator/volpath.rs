//! The path tracer in scenes with participating media: pbrt-v4's volumetric path tracer (volpath)
//! with spectral MIS over the hero wavelengths (the `r_u` / `r_l` ratios of `crate::medium`).
//!
//! A ray carries its medium (`MediumId`); between surfaces, `medium::sample_interaction` samples a
//! scattering point (closed form in homogeneous media, delta tracking in grids) or passes the ray on
//! with its transmittance. At a scattering point in a medium and at a surface, next-event estimation
//! traces a shadow ray through media and interfaces (`RenderScene::transmittance_to`) and weights it
//! against phase-function or BSDF sampling by the balance heuristic over strategies and wavelengths.
//! `max_depth` counts scattering events in media and at surfaces; interfaces do not count.

use super::path::PathStats;
use crate::light::sampling::{connect, Legs, Receiver, ShadingPoint};
use crate::light::{Light, LightContext};
use crate::medium::{
    mis_mean, sample_interaction, transmittance, Crossing, MediumEvent, MediumId, PathWeights,
    PhaseFunction, ShadowWeights,
};
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::Vec3;
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_core::SurfaceHit;
use cherenkov_shading::TransportMode;

/// The last scattering vertex of a path, for the MIS weight of an emitter the next ray finds.
#[derive(Clone, Copy)]
struct Vertex {
    ctx: LightContext,
    /// Reached by a specular lobe or the camera: emitters count fully.
    specular: bool,
}

/// Radiance arriving along `ray` (which starts in the camera's medium) at the path's wavelengths.
pub fn li(
    scene: &RenderScene,
    mut ray: Ray,
    w: &mut SampledWavelengths,
    sampler: &mut Sampler,
    max_depth: u32,
    stats: &mut PathStats,
) -> SampledSpectrum {
    let mut l = SampledSpectrum::zero();
    let mut pw = PathWeights::new();
    let mut medium = scene.camera_medium;
    let mut prev = Vertex {
        ctx: LightContext {
            p: ray.o,
            ng: Vec3::ZERO,
        },
        specular: true,
    };
    let (mut depth, mut eta_scale, mut crossings) = (0u32, 1.0f32, 0u32);
    // With Cherenkov light tracing, the connection through a flat face is taken only after a
    // specular first bounce (`crate::cherenkov::light_trace` has the rest of that light).
    let traced = scene.cherenkov_light_traced();
    let mut first_specular = false;
    loop {
        stats.rays += 1;
        let hit = scene.intersect(&ray);
        if let Some(m) = scene.medium(medium) {
            let len = ray.d.length();
            let d = ray.d / len;
            let t_max = hit.as_ref().map_or(f32::INFINITY, |h| h.t * len);
            let event = sample_interaction(m, ray.o, d, t_max, w, sampler, &mut pw);
            if pw.is_dead() {
                break;
            }
            if let MediumEvent::Scattered { p, phase, .. } = event {
                if depth == max_depth {
                    break;
                }
                depth += 1;
                let at = Receiver::Medium { p, wo: -d, phase };
                let refract = !traced || (depth > 1 && first_specular);
                l += sample_ld(scene, &at, medium, &pw, (w, refract), sampler, stats);
                let Some(next) = phase_bounce(p, -d, phase, sampler, &mut pw) else {
                    break;
                };
                prev = Vertex {
                    ctx: LightContext { p, ng: Vec3::ZERO },
                    specular: false,
                };
                ray = next;
                if !roulette(&mut pw, eta_scale, depth, w, sampler) {
                    break;
                }
                continue;
            }
        }
        let Some(hit) = hit else {
            l += escaped(scene, ray.d, w, &pw, &prev, depth);
            break;
        };
        match scene.cross_boundary(&hit, &mut ray, &mut medium, &mut crossings) {
            Crossing::Passed => continue,
            Crossing::TooMany => break,
            Crossing::Surface => {}
        }
        l += emitted(scene, &hit, -ray.d.normalize(), w, &pw, &prev, depth);
        if depth == max_depth {
            break;
        }
        depth += 1;
        let refract = !traced || (depth > 1 && first_specular);
        let Some((next, bounce)) = surface_bounce(
            scene,
            &hit,
            ray.d,
            medium,
            (w, refract),
            sampler,
            &mut pw,
            &mut l,
            stats,
        ) else {
            break;
        };
        if depth == 1 {
            first_specular = bounce.specular;
        }
        if bounce.transmissive {
            eta_scale *= bounce.eta * bounce.eta;
        }
        prev = Vertex {
            ctx: LightContext {
                p: hit.p,
                ng: hit.ng,
            },
            specular: bounce.specular,
        };
        medium = scene.medium_after(&hit, next.d, medium);
        ray = next;
        if !roulette(&mut pw, eta_scale, depth, w, sampler) {
            break;
        }
    }
    if l.has_non_finite() {
        SampledSpectrum::zero()
    } else {
        l
    }
}

/// At a scattering point in a medium: samples the phase function for the continuation ray (the
/// phase function samples itself exactly, so the throughput changes only for turbid water);
/// `None` ends the path.
#[inline]
fn phase_bounce(
    p: Vec3,
    wo: Vec3,
    phase: PhaseFunction,
    sampler: &mut Sampler,
    pw: &mut PathWeights,
) -> Option<Ray> {
    let ps = phase.sample(wo, sampler.get_2d());
    if !(ps.pdf > 0.0) {
        return None;
    }
    pw.beta *= ps.p / ps.pdf;
    pw.r_l = pw.r_u / ps.pdf;
    Some(Ray::new(p, ps.wi))
}

/// How a surface bounce went, for the caller's bookkeeping.
struct Bounce {
    specular: bool,
    transmissive: bool,
    eta: f32,
}

/// At a surface: the BSDF, next-event estimation (added to `l`) and the sampled continuation ray;
/// `None` ends the path.
#[allow(clippy::too_many_arguments)]
fn surface_bounce(
    scene: &RenderScene,
    hit: &SurfaceHit,
    d: Vec3,
    medium: MediumId,
    (w, refract): (&mut SampledWavelengths, bool),
    sampler: &mut Sampler,
    pw: &mut PathWeights,
    l: &mut SampledSpectrum,
    stats: &mut PathStats,
) -> Option<(Ray, Bounce)> {
    let wo = -d.normalize();
    let bsdf = scene.materials.bsdf(hit.material, hit, w, sampler.get_1d());
    let sp = ShadingPoint {
        hit,
        wo,
        bsdf: &bsdf,
    };
    if bsdf.flags().has_non_specular() {
        *l += sample_ld(
            scene,
            &Receiver::Surface(&sp),
            medium,
            pw,
            (w, refract),
            sampler,
            stats,
        );
    }
    let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
    let bs = bsdf.sample_f(wo, uc, u2, TransportMode::Radiance)?;
    if !(bs.pdf > 0.0) || bs.f.is_black() {
        return None;
    }
    pw.beta *= bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
    let pdf = if bs.pdf_is_proportional {
        bsdf.pdf(wo, bs.wi, TransportMode::Radiance)
    } else {
        bs.pdf
    };
    pw.r_l = pw.r_u / pdf;
    if pw.is_dead() {
        return None;
    }
    Some((
        spawn_ray(hit.p, hit.ng, bs.wi),
        Bounce {
            specular: bs.flags.is_specular(),
            transmissive: bs.flags.is_transmissive(),
            eta: bs.eta,
        },
    ))
}

/// Russian roulette after the first bounce on the throughput per unit of MIS ratio, with the
/// radiance scale of refraction removed; false ends the path.
#[inline]
fn roulette(
    pw: &mut PathWeights,
    eta_scale: f32,
    depth: u32,
    w: &SampledWavelengths,
    sampler: &mut Sampler,
) -> bool {
    let rr = (pw.beta * (eta_scale / mis_mean(pw.r_u, w))).max_value();
    let u = sampler.get_1d();
    if rr < 1.0 && depth > 1 {
        let q = (1.0 - rr).max(0.0);
        if u < q {
            return false;
        }
        pw.beta /= 1.0 - q;
    }
    true
}

/// Light from the area light at `hit` (if any) towards `wo`, weighted against light sampling.
fn emitted(
    scene: &RenderScene,
    hit: &SurfaceHit,
    wo: Vec3,
    w: &SampledWavelengths,
    pw: &PathWeights,
    prev: &Vertex,
    depth: u32,
) -> SampledSpectrum {
    if hit.light == NONE {
        return SampledSpectrum::zero();
    }
    let Light::Area(area) = &scene.lights[hit.light as usize] else {
        return SampledSpectrum::zero();
    };
    let le = area.l(hit.ng, wo, w);
    if le.is_black() {
        return le;
    }
    if depth == 0 || prev.specular {
        return pw.beta * le / mis_mean(pw.r_u, w);
    }
    let light_pdf = scene.nee_lights().sampler.pmf(hit.light as usize)
        * scene
            .geometry
            .pdf_toward(hit.prim, prev.ctx.p, hit.p, hit.ng);
    pw.beta * le / mis_mean(pw.r_u + pw.r_l * light_pdf, w)
}

/// Light of the infinite lights along a ray that left the scene, weighted against light sampling.
fn escaped(
    scene: &RenderScene,
    dir: Vec3,
    w: &SampledWavelengths,
    pw: &PathWeights,
    prev: &Vertex,
    depth: u32,
) -> SampledSpectrum {
    let mut l = SampledSpectrum::zero();
    for &i in &scene.infinite_lights {
        let light = &scene.lights[i];
        let le = light.le_escaped(dir, w);
        if le.is_black() {
            continue;
        }
        if depth == 0 || prev.specular {
            l += pw.beta * le / mis_mean(pw.r_u, w);
        } else {
            let light_pdf = scene.nee_lights().sampler.pmf(i)
                * light.pdf_li(&scene.geometry, &prev.ctx, dir, prev.ctx.p, dir);
            l += pw.beta * le / mis_mean(pw.r_u + pw.r_l * light_pdf, w);
        }
    }
    l
}

/// Next-event estimation at a surface or medium vertex: one light sample, its shadow ray through
/// media and interfaces, weighted by the balance heuristic against BSDF / phase sampling over the
/// hero wavelengths (pbrt-v4's `SampleLd` in volpath). `medium` is the medium the path arrived in;
/// `refract` allows the connection through one flat face. A Cherenkov light is reached by connecting to its cones ([`connect`]), attenuated by the media
/// on the way ([`MediaLegs`]); it is a delta light, so its sample has no MIS against scattering.
fn sample_ld(
    scene: &RenderScene,
    at: &Receiver,
    medium: MediumId,
    pw: &PathWeights,
    (w, refract): (&SampledWavelengths, bool),
    sampler: &mut Sampler,
    stats: &mut PathStats,
) -> SampledSpectrum {
    let (u, u2) = (sampler.get_1d(), sampler.get_2d());
    let zero = SampledSpectrum::zero();
    let nee = scene.nee_lights();
    let Some((idx, pmf)) = nee.sampler.sample(u) else {
        return zero;
    };
    let light = &scene.lights[idx];
    if !light.reachable_by_nee() {
        let Some(connector) = nee.connectors[idx].as_ref() else {
            return zero;
        };
        let mut legs = MediaLegs { medium, sampler };
        let mut shadow_rays = 0;
        let l = connect(
            scene,
            connector,
            at,
            &mut legs,
            pw.beta,
            pmf,
            (u2, 0.0),
            w,
            &mut shadow_rays,
            refract,
            None,
        );
        stats.shadow_rays += shadow_rays;
        return l.map_or(zero, |l| l / mis_mean(pw.r_u, w));
    }
    let ctx = at.light_context();
    let Some(ls) = light.sample_li(&scene.geometry, &ctx, u2, w) else {
        return zero;
    };
    let (f, scatter_pdf, ray_medium) = match at {
        Receiver::Surface(sp) => (
            sp.bsdf.f(sp.wo, ls.wi, TransportMode::Radiance) * ls.wi.dot(sp.hit.ns).abs(),
            sp.bsdf.pdf(sp.wo, ls.wi, TransportMode::Radiance),
            scene.medium_after(sp.hit, ls.wi, medium),
        ),
        Receiver::Medium { wo, phase, .. } => (phase.p(*wo, ls.wi), phase.pdf(*wo, ls.wi), medium),
    };
    if f.is_black() {
        return zero;
    }
    stats.shadow_rays += 1;
    let mut sw = ShadowWeights::new();
    if !scene.transmittance_to(ctx.p, ctx.ng, ray_medium, ls.p_light, w, sampler, &mut sw) {
        return zero;
    }
    let light_pdf = pmf * ls.pdf;
    let r_l = sw.r_l * pw.r_u * light_pdf;
    let r_u = sw.r_u * pw.r_u * scatter_pdf;
    let denom = if ls.delta {
        mis_mean(r_l, w)
    } else {
        mis_mean(r_l + r_u, w)
    };
    pw.beta * f * sw.tr * ls.l / denom
}

/// The legs of a connection to a Cherenkov cone in a scene with media: each wavelength's
/// transmittance estimate on its own ([`RenderScene::transmittance_between`]: exact in homogeneous
/// media, ratio tracking in grids), through the media and null interfaces between the receiver and
/// the emitting point. The connection's pdf does not depend on the hero wavelength, so the
/// estimates need no spectral MIS of their own; the path's is `mis_mean(r_u)`.
struct MediaLegs<'a> {
    /// The medium the path arrived in at the receiver.
    medium: MediumId,
    sampler: &'a mut Sampler,
}

impl MediaLegs<'_> {
    /// The medium a leg from the receiver leaves into, along `wi`.
    fn leaving(&self, scene: &RenderScene, rx: &Receiver, wi: Vec3) -> MediumId {
        match rx {
            Receiver::Surface(sp) => scene.medium_after(sp.hit, wi, self.medium),
            Receiver::Medium { .. } => self.medium,
        }
    }
}

impl Legs for MediaLegs<'_> {
    fn direct(
        &mut self,
        scene: &RenderScene,
        rx: &Receiver,
        x: Vec3,
        w: &SampledWavelengths,
    ) -> SampledSpectrum {
        let ctx = rx.light_context();
        let medium = self.leaving(scene, rx, x - ctx.p);
        scene.transmittance_between(ctx.p, ctx.ng, medium, x, w, self.sampler)
    }

    fn through_face(
        &mut self,
        scene: &RenderScene,
        rx: &Receiver,
        (y, e): (Vec3, Vec3),
        face: &SurfaceHit,
        (w, k): (&SampledWavelengths, usize),
    ) -> f32 {
        let ctx = rx.light_context();
        let outside = self.leaving(scene, rx, y - ctx.p);
        let inside = scene.medium_after(face, y - ctx.p, outside);
        let mut tr = 1.0;
        for (m, from, to) in [(outside, ctx.p, y), (inside, e, y)] {
            let Some(m) = scene.medium(m) else {
                continue;
            };
            let len = (to - from).length();
            if !(len > 0.0) {
                continue;
            }
            let mut sw = ShadowWeights::new();
            let seg = (from, (to - from) / len, len);
            if !transmittance(m, seg, w, self.sampler, &mut sw) {
                return 0.0;
            }
            tr *= sw.tr[k];
        }
        tr
    }
}
