//! Unidirectional spectral path tracer with next-event estimation and multiple importance sampling.
//!
//! `max_depth` follows pbrt: it counts scattering events (bounces), so light reaching the camera after
//! at most `max_depth` bounces is included, and next-event estimation happens at bounces 1..=max_depth.
//! Russian roulette starts after the first bounce, as in pbrt-v4. Interfaces (`Material ""`) are passed
//! through without counting a bounce. Non-finite estimates are discarded, never written.

use crate::light::{Light, LightContext};
use crate::sampler::Sampler;
use crate::scene::RenderScene;
use cherenkov_core::interaction::NONE;
use cherenkov_core::ray::{spawn_ray, spawn_ray_to, Ray};
use cherenkov_core::sampling::power_heuristic;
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
/// wavelength pdfs: the colour conversion does that).
pub fn li(
    scene: &RenderScene,
    mut ray: Ray,
    w: &mut SampledWavelengths,
    sampler: &mut Sampler,
    max_depth: u32,
    stats: &mut PathStats,
) -> SampledSpectrum {
    let mut l = SampledSpectrum::zero();
    let mut beta = SampledSpectrum::one();
    let mut depth = 0u32;
    let mut specular_bounce = true;
    let mut prev_bsdf_pdf = 1.0f32;
    let mut prev_ctx = LightContext {
        p: ray.o,
        ng: ray.d,
    };
    let mut eta_scale = 1.0f32;
    let mut interface_crossings = 0u32;

    loop {
        stats.rays += 1;
        let Some(hit) = scene.intersect(&ray) else {
            for &i in &scene.infinite_lights {
                let light = &scene.lights[i];
                let le = light.le_escaped(ray.d, w);
                if le.is_black() {
                    continue;
                }
                if specular_bounce {
                    l += beta * le;
                } else {
                    let light_pdf = scene.light_sampler.pmf(i)
                        * light.pdf_li(&scene.geometry, &prev_ctx, ray.d, ray.o, ray.d);
                    l += beta * le * power_heuristic(prev_bsdf_pdf, light_pdf);
                }
            }
            break;
        };
        let wo = -ray.d.normalize();

        if hit.material == NONE || scene.materials.is_interface(hit.material) {
            interface_crossings += 1;
            if interface_crossings > 256 {
                break;
            }
            ray = spawn_ray(hit.p, hit.ng, ray.d);
            continue;
        }

        if hit.light != NONE {
            if let Light::Area(area) = &scene.lights[hit.light as usize] {
                let le = area.l(hit.ng, wo, w);
                if !le.is_black() {
                    if specular_bounce {
                        l += beta * le;
                    } else {
                        let light_pdf = scene.light_sampler.pmf(hit.light as usize)
                            * scene
                                .geometry
                                .pdf_toward(hit.prim, prev_ctx.p, hit.p, hit.ng);
                        l += beta * le * power_heuristic(prev_bsdf_pdf, light_pdf);
                    }
                }
            }
        }

        if depth == max_depth {
            break;
        }
        depth += 1;

        let u_mat = sampler.get_1d();
        let bsdf = scene.materials.bsdf(hit.material, &hit, w, u_mat);
        let flags = bsdf.flags();
        let ctx = LightContext {
            p: hit.p,
            ng: hit.ng,
        };

        // Next-event estimation (always draw the numbers so later dimensions stay aligned).
        let u_light = sampler.get_1d();
        let u_light2 = sampler.get_2d();
        if flags.has_non_specular() {
            if let Some((li_idx, pmf)) = scene.light_sampler.sample(u_light) {
                let light = &scene.lights[li_idx];
                if let Some(ls) = light.sample_li(&scene.geometry, &ctx, u_light2, w) {
                    let f = bsdf.f(wo, ls.wi, TransportMode::Radiance) * ls.wi.dot(hit.ns).abs();
                    if !f.is_black() {
                        stats.shadow_rays += 1;
                        let shadow = spawn_ray_to(hit.p, hit.ng, ls.p_light);
                        if !scene.occluded(&shadow) {
                            let weight = if ls.delta {
                                1.0
                            } else {
                                let bsdf_pdf = bsdf.pdf(wo, ls.wi, TransportMode::Radiance);
                                power_heuristic(pmf * ls.pdf, bsdf_pdf)
                            };
                            l += beta * f * ls.l * (weight / (pmf * ls.pdf));
                        }
                    }
                }
            }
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
        specular_bounce = bs.flags.is_specular();
        prev_bsdf_pdf = if bs.pdf_is_proportional {
            bsdf.pdf(wo, bs.wi, TransportMode::Radiance)
        } else {
            bs.pdf
        };
        if bs.flags.is_transmissive() {
            eta_scale *= bs.eta * bs.eta;
        }
        prev_ctx = ctx;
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
        SampledSpectrum::zero()
    } else {
        l
    }
}
