//! Light sampling shared by the integrators: which light to sample ([`LightSampler`]), the light-sample
//! half of next-event estimation with its MIS weight ([`sample_ld`]), and the MIS weight of a
//! BSDF-sampled ray that finds an emitter ([`emitted_at_hit`] for area lights, [`escaped`] for infinite
//! lights). The path tracer calls these at every vertex; SPPM's camera pass combines one sample of each
//! kind at its visible points ([`estimate_direct`]). Cherenkov lights are reached by connecting the
//! point to their cones ([`NeeLights`], `crate::cherenkov::connection`): a delta light per segment and
//! wavelength, with one shadow ray per distinct emitting point.
//!
//! Every function takes its random numbers as arguments or draws them in a documented order, so the
//! callers' sample sequences stay fixed. MIS uses the power heuristic.

use super::{Light, LightContext};
use crate::cherenkov::{CherenkovLight, Connector};
use crate::distribution::Distribution1D;
use crate::medium::PhaseFunction;
use crate::sampler::Sampler;
use crate::scene::{LightReached, RenderScene};
use crate::transient::PathTime;
use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::{spawn_ray, spawn_ray_to};
use cherenkov_core::sampling::power_heuristic;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_core::SurfaceHit;
use cherenkov_geometry::Geometry;
use cherenkov_shading::{Bsdf, TransportMode};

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

/// The lights next-event estimation reaches when it connects to Cherenkov cones: the light choice
/// (every light by its power, Cherenkov lights that the connection can render included) and each
/// Cherenkov light's connector (`None` for other lights, and for Cherenkov lights part of whose
/// light leaves off the cone: photons render those). Built once per scene, on first use
/// ([`RenderScene::nee_lights`]). Without Cherenkov lights its choice is exactly
/// [`RenderScene::light_sampler`]'s.
#[derive(Debug)]
pub struct NeeLights {
    /// The light choice.
    pub sampler: LightSampler,
    /// Per light, its connector.
    pub connectors: Vec<Option<Connector>>,
    /// Choice among the lights with connectors alone, by power (SPPM's [`connect_cherenkov`]), and
    /// their indices.
    cherenkov: (Distribution1D, Vec<usize>),
}

impl NeeLights {
    /// The lights of a scene.
    pub fn new(lights: &[Light], geometry: &Geometry) -> NeeLights {
        let connectors: Vec<Option<Connector>> = lights
            .iter()
            .map(|l| match l {
                Light::Cherenkov(c) => c
                    .connection_input()
                    .map(Connector::new)
                    .filter(|c| !c.segments().is_empty()),
                _ => None,
            })
            .collect();
        let powers: Vec<f32> = lights
            .iter()
            .zip(&connectors)
            .map(|(l, c)| match l {
                Light::Cherenkov(ch) if c.is_some() => ch.power(),
                _ => l.power(geometry),
            })
            .collect();
        let with: Vec<usize> = (0..lights.len())
            .filter(|&i| connectors[i].is_some())
            .collect();
        let cherenkov_powers: Vec<f32> = with.iter().map(|&i| powers[i]).collect();
        NeeLights {
            sampler: LightSampler {
                distribution: Distribution1D::new(&powers),
                count: lights.len(),
            },
            connectors,
            cherenkov: (Distribution1D::new(&cherenkov_powers), with),
        }
    }
}

impl NeeLights {
    /// The choice among the lights with connectors, by power, and their indices into the scene's
    /// lights (the direct view, `crate::cherenkov::direct_view`).
    pub fn cherenkov_choice(&self) -> (&Distribution1D, &[usize]) {
        (&self.cherenkov.0, &self.cherenkov.1)
    }
}

/// A scattering point to be lit: the surface hit, the direction towards the viewer (unit) and the BSDF.
#[derive(Clone, Copy)]
pub struct ShadingPoint<'a> {
    /// The surface point.
    pub hit: &'a SurfaceHit,
    /// Unit direction back along the arriving path.
    pub wo: Vec3,
    /// The BSDF at the point.
    pub bsdf: &'a Bsdf,
}

impl ShadingPoint<'_> {
    /// The point as lights see it (position and geometric normal).
    #[inline]
    pub fn light_context(&self) -> LightContext {
        LightContext {
            p: self.hit.p,
            ng: self.hit.ng,
        }
    }
}

/// How a ray left its last scattering point, for the MIS weight if it finds an emitter.
#[derive(Clone, Copy, Debug)]
pub struct BsdfRay {
    /// The scattering point the ray left (the camera's position for a camera ray).
    pub from: LightContext,
    /// Solid-angle density of the ray's direction under BSDF sampling.
    pub pdf: f32,
    /// The direction came from a specular lobe (or the camera): the emitter counts with weight 1,
    /// since light sampling cannot produce it.
    pub specular: bool,
}

/// The light-sample half of next-event estimation at `sp`: chooses a light with `u_light`, samples a
/// point on it with `u_light2` and traces a shadow ray (counted in `shadow_rays`). Returns
/// `beta * f * L * weight / pdf` with the power-heuristic weight against BSDF sampling (1 for delta
/// lights), or `None` if nothing arrives. BSDFs without a non-specular lobe get no light sample.
///
/// Cherenkov lights are connected to ([`NeeLights`]): `u_light2` then chooses the segment.
#[inline]
pub fn sample_ld(
    scene: &RenderScene,
    sp: &ShadingPoint,
    beta: SampledSpectrum,
    u_light: f32,
    u_light2: Vec2,
    w: &SampledWavelengths,
    shadow_rays: &mut u64,
) -> Option<SampledSpectrum> {
    sample_ld_timed(
        scene,
        sp,
        beta,
        (u_light, u_light2),
        w,
        shadow_rays,
        true,
        None,
    )
}

/// [`sample_ld`], connecting to Cherenkov cones through one flat face only if `refract` (the path
/// tracer leaves that light to its light tracer where the camera sees the point directly:
/// `crate::cherenkov::light_trace`), that also tells `time` (a time-resolved path tracer's sample,
/// docs/transient.md) what arrives when: a light at a finite position emits at t = 0 and its leg
/// to the point runs in the medium the camera sub-path is in; distant and infinite lights arrive at
/// t = 0; a Cherenkov cone's light leaves its emitting point at the particle's time there.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn sample_ld_timed(
    scene: &RenderScene,
    sp: &ShadingPoint,
    beta: SampledSpectrum,
    u: (f32, Vec2),
    w: &SampledWavelengths,
    shadow_rays: &mut u64,
    refract: bool,
    time: Option<&mut PathTime>,
) -> Option<SampledSpectrum> {
    let nee = scene.nee_lights();
    sample_ld_from(
        scene,
        &nee.sampler,
        Some((nee, refract)),
        sp,
        beta,
        u,
        w,
        shadow_rays,
        time,
    )
}

/// [`sample_ld`] choosing lights with `sampler`, connecting to Cherenkov lights if `nee` is given.
#[inline]
#[allow(clippy::too_many_arguments)]
fn sample_ld_from(
    scene: &RenderScene,
    sampler: &LightSampler,
    nee: Option<(&NeeLights, bool)>,
    sp: &ShadingPoint,
    beta: SampledSpectrum,
    (u_light, u_light2): (f32, Vec2),
    w: &SampledWavelengths,
    shadow_rays: &mut u64,
    time: Option<&mut PathTime>,
) -> Option<SampledSpectrum> {
    if !sp.bsdf.flags().has_non_specular() {
        return None;
    }
    let (idx, pmf) = sampler.sample(u_light)?;
    let light = &scene.lights[idx];
    if !light.reachable_by_nee() {
        let (nee, refract) = nee?;
        let connector = nee.connectors[idx].as_ref()?;
        let timed = match (light, time) {
            (Light::Cherenkov(c), Some(t)) => Some((c, t)),
            _ => None,
        };
        return connect(
            scene,
            connector,
            &Receiver::Surface(sp),
            &mut Unattenuated,
            beta,
            pmf,
            (u_light2, 0.0),
            w,
            shadow_rays,
            refract,
            timed,
        );
    }
    let ls = light.sample_li(&scene.geometry, &sp.light_context(), u_light2, w)?;
    let f = sp.bsdf.f(sp.wo, ls.wi, TransportMode::Radiance) * ls.wi.dot(sp.hit.ns).abs();
    if f.is_black() {
        return None;
    }
    *shadow_rays += 1;
    if scene.occluded(&spawn_ray_to(sp.hit.p, sp.hit.ng, ls.p_light)) {
        return None;
    }
    let weight = if ls.delta {
        1.0
    } else {
        let bsdf_pdf = sp.bsdf.pdf(sp.wo, ls.wi, TransportMode::Radiance);
        power_heuristic(pmf * ls.pdf, bsdf_pdf)
    };
    let ld = beta * f * ls.l * (weight / (pmf * ls.pdf));
    if let Some(t) = time {
        let finite = matches!(light, Light::Area(_) | Light::Point(_) | Light::Spot(_));
        for k in 0..N_WAVELENGTHS {
            let leg = if finite {
                t.receiver_leg_ns(k, sp.hit.p, ls.p_light)
            } else {
                0.0
            };
            t.arrive(k, ld[k], leg);
        }
    }
    Some(ld)
}

/// The direct light at `sp` from the Cherenkov lights that connect to their cones ([`NeeLights`]):
/// one light chosen by power, one connection (not multiplied by the path throughput), leaving out
/// emitting points nearer than `near` (photons light those). Draws one `get_1d` and one `get_2d`
/// when the scene has such lights, whatever happens.
pub fn connect_cherenkov(
    scene: &RenderScene,
    sp: &ShadingPoint,
    w: &SampledWavelengths,
    near: f32,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let nee = scene.nee_lights();
    let (choice, lights) = &nee.cherenkov;
    if lights.is_empty() {
        return SampledSpectrum::zero();
    }
    let (uc, u) = (sampler.get_1d(), sampler.get_2d());
    if !sp.bsdf.flags().has_non_specular() {
        return SampledSpectrum::zero();
    }
    let (k, pmf, _) = choice.sample_discrete(uc);
    let Some(c) = nee.connectors[lights[k]].as_ref() else {
        return SampledSpectrum::zero();
    };
    if !(pmf > 0.0) {
        return SampledSpectrum::zero();
    }
    let mut shadow_rays = 0;
    let one = SampledSpectrum::one();
    // No refracted connection: SPPM's photons carry light that crossed a specular face (their
    // first hit is the face, they deposit from the second on), so it would count twice.
    connect(
        scene,
        c,
        &Receiver::Surface(sp),
        &mut Unattenuated,
        one,
        pmf,
        (u, near),
        w,
        &mut shadow_rays,
        false,
        None,
    )
    .unwrap_or_default()
}

/// A point that a connection to the cones lights: a surface point with its BSDF, or a scattering
/// point in a medium with its phase function.
#[derive(Clone, Copy)]
pub enum Receiver<'a> {
    /// A surface point.
    Surface(&'a ShadingPoint<'a>),
    /// A scattering point in a medium; `wo` points back along the arriving path.
    Medium {
        /// The point.
        p: Vec3,
        /// Unit direction back along the arriving path.
        wo: Vec3,
        /// The phase function there.
        phase: PhaseFunction,
    },
}

impl Receiver<'_> {
    /// The point as lights see it (position, and geometric normal: zero in a medium).
    #[inline]
    pub fn light_context(&self) -> LightContext {
        match self {
            Receiver::Surface(sp) => sp.light_context(),
            Receiver::Medium { p, .. } => LightContext {
                p: *p,
                ng: Vec3::ZERO,
            },
        }
    }

    /// The share of light arriving along the unit direction `wi` that is scattered toward the
    /// viewer: the BSDF times |cos| against the shading normal, or the phase function.
    #[inline]
    pub fn scatter(&self, wi: Vec3) -> SampledSpectrum {
        match self {
            Receiver::Surface(sp) => {
                sp.bsdf.f(sp.wo, wi, TransportMode::Radiance) * wi.dot(sp.hit.ns).abs()
            }
            Receiver::Medium { wo, phase, .. } => phase.p(*wo, wi),
        }
    }

    /// Whether the point scatters light from a connection at all (a surface needs a non-specular
    /// lobe; a medium always does).
    #[inline]
    fn can_scatter(&self) -> bool {
        match self {
            Receiver::Surface(sp) => sp.bsdf.flags().has_non_specular(),
            Receiver::Medium { .. } => true,
        }
    }
}

/// What happens to connected light on its way from the emitting point to the receiver: the
/// shadow test, and the transmittance of the media it crosses.
pub trait Legs {
    /// Transmittance of the straight leg from the receiver `rx` to the emitting point `x` at each
    /// wavelength; zero if a surface blocks it.
    fn direct(
        &mut self,
        scene: &RenderScene,
        rx: &Receiver,
        x: Vec3,
        w: &SampledWavelengths,
    ) -> SampledSpectrum;

    /// Transmittance at wavelength `k` of the two legs of a connection through the flat face
    /// `face`: from the receiver to the crossing point `y`, and from the emitting point `e` inside
    /// the face's dielectric to `y`. The caller has checked that neither leg is blocked.
    fn through_face(
        &mut self,
        scene: &RenderScene,
        rx: &Receiver,
        legs: (Vec3, Vec3),
        face: &SurfaceHit,
        at: (&SampledWavelengths, usize),
    ) -> f32;
}

/// Legs in a scene without participating media: a shadow ray, and no attenuation.
pub struct Unattenuated;

impl Legs for Unattenuated {
    #[inline]
    fn direct(
        &mut self,
        scene: &RenderScene,
        rx: &Receiver,
        x: Vec3,
        _: &SampledWavelengths,
    ) -> SampledSpectrum {
        let ctx = rx.light_context();
        if scene.occluded(&spawn_ray_to(ctx.p, ctx.ng, x)) {
            SampledSpectrum::zero()
        } else {
            SampledSpectrum::one()
        }
    }

    #[inline]
    fn through_face(
        &mut self,
        _: &RenderScene,
        _: &Receiver,
        _: (Vec3, Vec3),
        _: &SurfaceHit,
        _: (&SampledWavelengths, usize),
    ) -> f32 {
        1.0
    }
}

/// The connection of `rx` to the cones of one Cherenkov light, chosen with probability `pmf`:
/// `beta * f * T * E / (pmf * segment pmf)` over the wavelengths of `w` (f the receiver's
/// [`Receiver::scatter`], T the transmittance of `legs`), each from its own emitting point, with one
/// shadow ray per distinct point; the segment is chosen with `u`, and points nearer than `near` are
/// left out. With `refract` (the path tracer) it adds the light through one flat dielectric face
/// ([`through_interface`]).
///
/// With `time` (the light's own clock and a time-resolved path tracer's sample, docs/transient.md)
/// it also tells it each wavelength's contribution and when it arrives: the particle's
/// time at the emitting point (`CherenkovLight::emission_time_ns`) plus the leg to the receiver at
/// the group index of the segment's medium; through a face, the leg to the face in the segment's
/// medium and the leg from the face in vacuum (the receiver in index 1, as the connection takes it).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn connect(
    scene: &RenderScene,
    connector: &Connector,
    rx: &Receiver,
    legs: &mut dyn Legs,
    beta: SampledSpectrum,
    pmf: f32,
    (u, near): (Vec2, f32),
    w: &SampledWavelengths,
    shadow_rays: &mut u64,
    refract: bool,
    mut time: Option<(&CherenkovLight, &mut PathTime)>,
) -> Option<SampledSpectrum> {
    if !rx.can_scatter() {
        return None;
    }
    let p = rx.light_context().p;
    // Light through one flat dielectric face (zero where there is none: scenes without such
    // faces render as before, bit for bit).
    let refracted = if refract {
        let timed = time
            .as_mut()
            .map(|(c, t)| (*c, &mut **t, beta * (1.0 / pmf)));
        through_interface(scene, connector, rx, legs, (u, near), w, shadow_rays, timed)
    } else {
        SampledSpectrum::zero()
    };
    let with_refracted = |direct: Option<SampledSpectrum>| match direct {
        _ if refracted.is_black() => direct,
        Some(d) => Some(d + beta * refracted * (1.0 / pmf)),
        None => Some(beta * refracted * (1.0 / pmf)),
    };
    let Some(cs) = connector.sample(p, w, u) else {
        return with_refracted(None);
    };
    if !(cs.pmf > 0.0) {
        return with_refracted(None);
    }
    let mut out = SampledSpectrum::zero();
    let mut done = [false; N_WAVELENGTHS];
    for k in 0..N_WAVELENGTHS {
        if done[k] || !(cs.irradiance[k] > 0.0) {
            continue;
        }
        let x = cs.points[k];
        let mut group = [false; N_WAVELENGTHS];
        for j in k..N_WAVELENGTHS {
            if !done[j] && cs.irradiance[j] > 0.0 && cs.points[j] == x {
                group[j] = true;
                done[j] = true;
            }
        }
        let wi = (x - p).normalize_or_zero();
        if wi == Vec3::ZERO || (x - p).length_squared() < near * near {
            continue;
        }
        let f = rx.scatter(wi);
        if (0..N_WAVELENGTHS).all(|j| !group[j] || !(f[j] > 0.0)) {
            continue;
        }
        *shadow_rays += 1;
        let tr = legs.direct(scene, rx, x, w);
        if tr.is_black() {
            continue;
        }
        for j in 0..N_WAVELENGTHS {
            if group[j] {
                out[j] = f[j] * tr[j] * cs.irradiance[j];
            }
        }
        if let Some((light, t)) = time.as_mut() {
            let inv = 1.0 / (pmf * cs.pmf);
            let seg = cs.segment as usize;
            let source = connector.source(seg).unwrap_or(0);
            let emitted = light.emission_time_ns(source, x);
            let dist = (x - p).length() as f64 * t.ns_per_unit();
            for j in 0..N_WAVELENGTHS {
                if group[j] {
                    let ng = connector
                        .group_index(seg, w.lambda[j] as f64)
                        .unwrap_or(1.0);
                    t.arrive(j, beta[j] * out[j] * inv, emitted + dist * ng);
                }
            }
        }
    }
    with_refracted((!out.is_black()).then(|| beta * out * (1.0 / (pmf * cs.pmf))))
}

/// The connection of `rx` to the cones of `connector` through one planar specular interface
/// (`crate::cherenkov::refracted`), not multiplied by the throughput nor divided by the light's
/// pmf: a segment chosen uniformly with `u` (so every segment that reaches `rx` through the face can
/// be chosen), a ray toward its midpoint to find the face; if that ray's first hit is a flat face
/// (shading normal = geometric normal) of a smooth dielectric, the refracted connections at the
/// carried wavelengths (track in the segment's medium, `rx` taken to be in index 1) are shadow-tested
/// on both legs (the leg from `rx` must reach the face's plane at the crossing point), attenuated as
/// `legs` says, and `f T E / (1 / segments)` is returned. Zero if there is no such face.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn through_interface(
    scene: &RenderScene,
    connector: &Connector,
    rx: &Receiver,
    legs: &mut dyn Legs,
    (u, near): (Vec2, f32),
    w: &SampledWavelengths,
    shadow_rays: &mut u64,
    mut time: Option<(&CherenkovLight, &mut PathTime, SampledSpectrum)>,
) -> SampledSpectrum {
    use crate::cherenkov::refracted::Plane;
    use cherenkov_shading::BsdfFlags;
    let mut out = SampledSpectrum::zero();
    let count = connector.segments().len();
    if count == 0 {
        return out;
    }
    // Marginally uniform, whatever the tree's descent did with u.
    let j = (((u.x * 7919.0 + u.y).fract() * count as f32) as usize).min(count - 1);
    let seg = connector.segments()[j];
    let LightContext { p, ng } = rx.light_context();
    let mid = seg.start + seg.dir * (0.5 * seg.length);
    *shadow_rays += 1;
    let Some(hit) = scene.intersect(&spawn_ray_to(p, ng, mid)) else {
        return out;
    };
    if hit.material == NONE || (hit.ns - hit.ng).length_squared() > 1e-10 {
        return out;
    }
    let mut wl = *w;
    let face = scene.materials.bsdf(hit.material, &hit, &mut wl, 0.5);
    let specular = BsdfFlags(BsdfFlags::SPECULAR.0 | BsdfFlags::TRANSMISSION.0);
    if !face.flags().contains(specular) || face.flags().contains(BsdfFlags::DIFFUSE) {
        return out;
    }
    let plane = Plane {
        point: hit.p.as_dvec3(),
        normal: hit.ng.as_dvec3(),
    };
    for k in 0..N_WAVELENGTHS {
        if !(w.pdf[k] > 0.0) {
            continue;
        }
        let r = connector.connect_refracted(j, p, w.lambda[k] as f64, 1.0, &plane);
        for pt in &r.points[..r.count] {
            let y = pt.on_plane.as_vec3();
            let e = pt.emit.as_vec3();
            let wi = (y - p).normalize_or_zero();
            if wi == Vec3::ZERO || (e - p).length_squared() < near * near {
                continue;
            }
            let f = rx.scatter(wi)[k];
            if !(f > 0.0) {
                continue;
            }
            // The leg from p must meet the face's plane at y (not pass beside the face).
            *shadow_rays += 2;
            let mut to_y = spawn_ray_to(p, ng, y);
            to_y.t_max = 1.0 + 1e-3;
            let Some(at) = scene.intersect(&to_y) else {
                continue;
            };
            let tol = 1e-4 * (1.0 + (y - p).length());
            if (at.p - y).length() > tol || at.ng.dot(hit.ng).abs() < 1.0 - 1e-5 {
                continue;
            }
            let leg = cherenkov_core::ray::Ray {
                o: e,
                d: y - e,
                t_max: 1.0 - 1e-4,
            };
            if scene.occluded(&leg) {
                continue;
            }
            let tr = legs.through_face(scene, rx, (y, e), &at, (w, k));
            let value = f * tr * pt.photons as f32 * count as f32;
            out[k] += value;
            if let Some((light, t, scale)) = time.as_mut() {
                let source = connector.source(j).unwrap_or(0);
                let ng = connector.group_index(j, w.lambda[k] as f64).unwrap_or(1.0);
                let optical = (e - y).length() as f64 * ng + (y - p).length() as f64;
                let at_ns = light.emission_time_ns(source, e) + optical * t.ns_per_unit();
                t.arrive(k, scale[k] * value, at_ns);
            }
        }
    }
    out
}

/// Radiance emitted towards `wo` by the area light at `hit` (if the hit is on one) and its MIS weight
/// for a ray sampled as `ray` says: (radiance, weight), or `None` if nothing is emitted.
#[inline]
pub fn emitted_at_hit(
    scene: &RenderScene,
    hit: &SurfaceHit,
    wo: Vec3,
    w: &SampledWavelengths,
    ray: &BsdfRay,
) -> Option<(SampledSpectrum, f32)> {
    emitted_at_hit_from(scene, &scene.nee_lights().sampler, hit, wo, w, ray)
}

/// [`emitted_at_hit`] for light choice by `sampler`.
#[inline]
fn emitted_at_hit_from(
    scene: &RenderScene,
    sampler: &LightSampler,
    hit: &SurfaceHit,
    wo: Vec3,
    w: &SampledWavelengths,
    ray: &BsdfRay,
) -> Option<(SampledSpectrum, f32)> {
    if hit.light == NONE {
        return None;
    }
    let Light::Area(area) = &scene.lights[hit.light as usize] else {
        return None;
    };
    let le = area.l(hit.ng, wo, w);
    if le.is_black() {
        return None;
    }
    let weight = if ray.specular {
        1.0
    } else {
        let light_pdf = sampler.pmf(hit.light as usize)
            * scene
                .geometry
                .pdf_toward(hit.prim, ray.from.p, hit.p, hit.ng);
        power_heuristic(ray.pdf, light_pdf)
    };
    Some((le, weight))
}

/// Radiance of each infinite light along a ray (direction `dir`, sampled as `ray` says) that left the
/// scene, with its MIS weight: (radiance, weight) per light that emits along `dir`, in light order.
#[inline]
pub fn escaped<'a>(
    scene: &'a RenderScene,
    dir: Vec3,
    w: &'a SampledWavelengths,
    ray: &'a BsdfRay,
) -> impl Iterator<Item = (SampledSpectrum, f32)> + 'a {
    escaped_from(scene, &scene.nee_lights().sampler, dir, w, ray)
}

/// [`escaped`] for light choice by `sampler`.
#[inline]
fn escaped_from<'a>(
    scene: &'a RenderScene,
    sampler: &'a LightSampler,
    dir: Vec3,
    w: &'a SampledWavelengths,
    ray: &'a BsdfRay,
) -> impl Iterator<Item = (SampledSpectrum, f32)> + 'a {
    scene.infinite_lights.iter().filter_map(move |&i| {
        let light = &scene.lights[i];
        let le = light.le_escaped(dir, w);
        if le.is_black() {
            return None;
        }
        let weight = if ray.specular {
            1.0
        } else {
            let light_pdf =
                sampler.pmf(i) * light.pdf_li(&scene.geometry, &ray.from, dir, ray.from.p, dir);
            power_heuristic(ray.pdf, light_pdf)
        };
        Some((le, weight))
    })
}

/// Direct light at `sp` from one light sample and one BSDF sample combined by MIS (the reflected
/// radiance, not yet multiplied by the path throughput). Draws, in order, `get_1d` and `get_2d` for
/// the light sample, then `get_1d` and `get_2d` for the BSDF sample, whatever happens. With
/// `cherenkov`, the light sample connects to Cherenkov cones too ([`NeeLights`]); without, it chooses
/// among the other lights only ([`RenderScene::light_sampler`]).
pub fn estimate_direct(
    scene: &RenderScene,
    sp: &ShadingPoint,
    w: &SampledWavelengths,
    sampler: &mut Sampler,
    cherenkov: bool,
) -> SampledSpectrum {
    let mut ld = SampledSpectrum::zero();
    let (u_l, u_l2) = (sampler.get_1d(), sampler.get_2d());
    let mut shadow_rays = 0;
    let nee = cherenkov.then(|| scene.nee_lights());
    let light_sampler = nee.map_or(&scene.light_sampler, |n| &n.sampler);
    if let Some(l) = sample_ld_from(
        scene,
        light_sampler,
        nee.map(|n| (n, true)),
        sp,
        SampledSpectrum::one(),
        (u_l, u_l2),
        w,
        &mut shadow_rays,
        None,
    ) {
        ld += l;
    }
    // BSDF sampling: the hit light's share of the MIS.
    let (uc, u2) = (sampler.get_1d(), sampler.get_2d());
    let Some(bs) = sp.bsdf.sample_f(sp.wo, uc, u2, TransportMode::Radiance) else {
        return ld;
    };
    if !(bs.pdf > 0.0) || bs.f.is_black() {
        return ld;
    }
    let f = bs.f * (bs.wi.dot(sp.hit.ns).abs() / bs.pdf);
    let ray = BsdfRay {
        from: sp.light_context(),
        pdf: if bs.pdf_is_proportional {
            sp.bsdf.pdf(sp.wo, bs.wi, TransportMode::Radiance)
        } else {
            bs.pdf
        },
        specular: bs.flags.is_specular(),
    };
    // Only an emitter reached first or an escape contributes: with few emitters that is asked
    // without a closest-hit query (RenderScene::reach_light).
    let bsdf_ray = spawn_ray(sp.hit.p, sp.hit.ng, bs.wi);
    let (hit, escapes) = match scene.reach_light(&bsdf_ray) {
        Some(LightReached::Emitter(hit)) => (Some(hit), false),
        Some(LightReached::Escapes) => (None, true),
        Some(LightReached::Nothing) => (None, false),
        None => {
            let hit = scene.intersect_surface(&bsdf_ray);
            let escapes = hit.is_none();
            (hit, escapes)
        }
    };
    match hit {
        Some(lh) => {
            if let Some((le, weight)) =
                emitted_at_hit_from(scene, light_sampler, &lh, -bs.wi, w, &ray)
            {
                ld += f * le * weight;
            }
        }
        None if escapes => {
            for (le, weight) in escaped_from(scene, light_sampler, bs.wi, w, &ray) {
                ld += f * le * weight;
            }
        }
        None => {}
    }
    ld
}
