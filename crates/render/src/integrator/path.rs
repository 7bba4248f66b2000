//! Unidirectional spectral path tracer with next-event estimation and multiple importance sampling.
//!
//! `max_depth` follows pbrt: it counts scattering events (bounces), so light reaching the camera after
//! at most `max_depth` bounces is included, and next-event estimation happens at bounces 1..=max_depth.
//! Russian roulette starts after the first bounce, as in pbrt-v4. Interfaces (`Material ""`) are passed
//! through without counting a bounce. Non-finite estimates are discarded, never written.

use crate::light::sampling::{emitted_at_hit, escaped, sample_ld_timed, BsdfRay, ShadingPoint};
use crate::light::LightContext;
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use crate::transient::PathTime;
use cherenkov_core::interaction::NONE;
use cherenkov_core::ray::{spawn_ray, Ray};
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths};
use cherenkov_shading::TransportMode;

/// Counters a render reports (rays traced, for rays/s).
#[derive(Clone, Copy, Debug, Default)]
pub struct PathStats {
    /// Closest-hit rays.
    pub rays: u64,
    /// Shadow rays.
    pub shadow_rays: u64,
}

/// Radiance arriving along `ray` at the path's wavelengths (the estimate, not yet divided by the
/// wavelength pdfs: the colour conversion does that). Scenes with participating media take the
/// volumetric path tracer (`super::volpath`).
pub fn li(
    scene: &RenderScene,
    ray: Ray,
    w: &mut SampledWavelengths,
    sampler: &mut Sampler,
    max_depth: u32,
    stats: &mut PathStats,
) -> SampledSpectrum {
    if scene.has_media() {
        return super::volpath::li(scene, ray, w, sampler, max_depth, stats);
    }
    li_timed(scene, ray, w, sampler, max_depth, stats, None)
}

/// [`li`] in a scene without participating media that also records each contribution and its time
/// in `time` (a time-resolved render, docs/transient.md): the camera sub-path's clocks advance over
/// every leg, the first vertex with a non-specular lobe is the visible point, and each emitter hit,
/// escaped ray and light sample arrives at its light-side time (0 for emitters and environments,
/// the connection's for Cherenkov cones). The radiance returned is [`li`]'s, bit for bit.
pub fn li_timed(
    scene: &RenderScene,
    mut ray: Ray,
    w: &mut SampledWavelengths,
    sampler: &mut Sampler,
    max_depth: u32,
    stats: &mut PathStats,
    mut time: Option<&mut PathTime>,
) -> SampledSpectrum {
    let mut l = SampledSpectrum::zero();
    let mut beta = SampledSpectrum::one();
    let mut depth = 0u32;
    // How the current ray was sampled (a camera ray counts as specular: emitters it sees count fully).
    let mut prev = BsdfRay {
        from: LightContext {
            p: ray.o,
            ng: ray.d,
        },
        pdf: 1.0,
        specular: true,
    };
    let mut eta_scale = 1.0f32;
    let mut interface_crossings = 0u32;
    // With Cherenkov light tracing (`crate::cherenkov::light_trace`), the connection through a flat
    // face is taken only after a specular first bounce: the tracer has the rest of that light.
    let traced = scene.cherenkov_light_traced();
    let mut first_specular = false;

    loop {
        stats.rays += 1;
        let Some(hit) = scene.intersect(&ray) else {
            for (le, weight) in escaped(scene, ray.d, w, &prev) {
                let c = beta * le * weight;
                l += c;
                if let Some(t) = time.as_deref_mut() {
                    t.arrive_all(c, 0.0);
                }
            }
            break;
        };
        if let Some(t) = time.as_deref_mut() {
            t.leg(ray.o, hit.p);
        }
        let wo = -ray.d.normalize();

        if hit.material == NONE || scene.materials.is_interface(hit.material) {
            interface_crossings += 1;
            if interface_crossings > 256 {
                break;
            }
            ray = spawn_ray(hit.p, hit.ng, ray.d);
            continue;
        }

        if let Some((le, weight)) = emitted_at_hit(scene, &hit, wo, w, &prev) {
            let c = beta * le * weight;
            l += c;
            if let Some(t) = time.as_deref_mut() {
                t.arrive_all(c, 0.0);
            }
        }

        if depth == max_depth {
            break;
        }
        depth += 1;

        let u_mat = sampler.get_1d();
        let bsdf = scene.materials.bsdf(hit.material, &hit, w, u_mat);
        let sp = ShadingPoint {
            hit: &hit,
            wo,
            bsdf: &bsdf,
        };
        if let Some(t) = time.as_deref_mut() {
            if bsdf.flags().has_non_specular() {
                t.mark_visible();
            }
        }

        // Next-event estimation (always draw the numbers so later dimensions stay aligned).
        let u_light = sampler.get_1d();
        let u_light2 = sampler.get_2d();
        let refract = !traced || (depth > 1 && first_specular);
        if let Some(ld) = sample_ld_timed(
            scene,
            &sp,
            beta,
            (u_light, u_light2),
            w,
            &mut stats.shadow_rays,
            refract,
            time.as_deref_mut(),
        ) {
            l += ld;
        }

        let uc = sampler.get_1d();
        let u2 = sampler.get_2d();
        let Some(bs) = bsdf.sample_f(wo, uc, u2, TransportMode::Radiance) else {
            break;
        };
        if !(bs.pdf > 0.0) || bs.f.is_black() {
            break;
        }
        beta *= bs.f * (bs.wi.dot(hit.ns).abs() / bs.pdf);
        if beta.has_non_finite() {
            break;
        }
        if depth == 1 {
            first_specular = bs.flags.is_specular();
        }
        prev = BsdfRay {
            from: sp.light_context(),
            pdf: if bs.pdf_is_proportional {
                bsdf.pdf(wo, bs.wi, TransportMode::Radiance)
            } else {
                bs.pdf
            },
            specular: bs.flags.is_specular(),
        };
        if bs.flags.is_transmissive() {
            eta_scale *= bs.eta * bs.eta;
        }
        if let Some(t) = time.as_deref_mut() {
            t.bounce(&hit, wo, bs.wi);
        }
        ray = spawn_ray(hit.p, hit.ng, bs.wi);

        // Russian roulette on the throughput, with the radiance-scale of refraction removed.
        let rr_beta = beta.max_value() * eta_scale;
        let u_rr = sampler.get_1d();
        if rr_beta < 1.0 && depth > 1 {
            let q = (1.0 - rr_beta).max(0.0);
            if u_rr < q {
                break;
            }
            beta /= 1.0 - q;
        }
    }
    if l.has_non_finite() {
        if let Some(t) = time {
            t.discard();
        }
        SampledSpectrum::zero()
    } else {
        l
    }
}
