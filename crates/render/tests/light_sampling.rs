//! The light-sampling module the integrators share: one light sample and one BSDF sample combined by
//! MIS ([`estimate_direct`]) average to the direct light a diffuse point receives, from an area light
//! (against a quadrature of the light) and from a constant environment (against its closed form), so
//! the two MIS weights of a direction sum to one; a BSDF without a non-specular lobe gets no light
//! sample and traces no shadow ray.

mod common;

use cherenkov_core::math::{Vec2, Vec3, PI};
use cherenkov_core::ray::Ray;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_core::SurfaceHit;
use cherenkov_render::light::sampling::{
    emitted_at_hit, escaped, estimate_direct, sample_ld, BsdfRay, ShadingPoint,
};
use cherenkov_render::light::LightContext;
use cherenkov_render::sampler::Sampler;
use cherenkov_render::scene::RenderScene;
use cherenkov_shading::Bsdf;
use common::{build, scene_from_str};
use std::path::Path;

/// Half size of the square area light.
const HALF: f32 = 1.0;
/// Height of the light over the floor.
const HEIGHT: f32 = 1.0;

/// A grey diffuse floor (z = 0, 4 x 4) with `material`, lit by `light` (scene text).
fn scene(material: &str, light: &str) -> RenderScene {
    let text = format!(
        "Film \"rgb\" \"integer xresolution\" [ 4 ] \"integer yresolution\" [ 4 ]
         Camera \"perspective\"
         WorldBegin
         {light}
         AttributeBegin {material}
         Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 ]
             \"point3 P\" [ -2 -2 0  2 -2 0  2 2 0  -2 2 0 ]
         AttributeEnd"
    );
    build(&scene_from_str(&text, Path::new(".")))
}

fn area_light_scene(material: &str) -> RenderScene {
    let (h, z) = (HALF, HEIGHT);
    scene(
        material,
        &format!(
            "AttributeBegin AreaLightSource \"diffuse\" \"rgb L\" [ 2 3 4 ]
             Shape \"trianglemesh\" \"integer indices\" [ 0 2 1 0 3 2 ]
                 \"point3 P\" [ -{h} -{h} {z}  {h} -{h} {z}  {h} {h} {z}  -{h} {h} {z} ]
             AttributeEnd"
        ),
    )
}

const DIFFUSE: &str = "Material \"diffuse\" \"rgb reflectance\" [ 0.5 0.4 0.3 ]";

/// The floor's hit at the origin, seen from above.
fn floor_hit(s: &RenderScene) -> SurfaceHit {
    let ray = Ray::new(Vec3::new(0.0, 0.0, 0.5), Vec3::new(0.0, 0.0, -1.0));
    let hit = s.intersect(&ray).expect("the ray hits the floor");
    assert!(hit.p.z.abs() < 1e-4 && hit.light == u32::MAX);
    hit
}

fn floor_bsdf(s: &RenderScene, hit: &SurfaceHit, w: &SampledWavelengths) -> Bsdf {
    let mut w = *w;
    s.materials.bsdf(hit.material, hit, &mut w, 0.5)
}

/// A ray counted with MIS weight 1 (as from a specular bounce): its emitter's radiance alone.
fn unweighted(from: Vec3) -> BsdfRay {
    BsdfRay {
        from: LightContext {
            p: from,
            ng: Vec3::new(0.0, 0.0, 1.0),
        },
        pdf: 1.0,
        specular: true,
    }
}

/// Mean of `n` direct-light estimates at the floor's origin.
fn mean_direct(s: &RenderScene, w: &SampledWavelengths, n: u64) -> SampledSpectrum {
    let hit = floor_hit(s);
    let bsdf = floor_bsdf(s, &hit, w);
    let sp = ShadingPoint {
        hit: &hit,
        wo: Vec3::new(0.0, 0.0, 1.0),
        bsdf: &bsdf,
    };
    let mut sum = [0.0f64; N_WAVELENGTHS];
    for i in 0..n {
        let mut sampler = Sampler::for_key(&[7, i]);
        let ld = estimate_direct(s, &sp, w, &mut sampler, false);
        for (k, v) in sum.iter_mut().enumerate() {
            *v += ld[k] as f64;
        }
    }
    let mut mean = SampledSpectrum::zero();
    for k in 0..N_WAVELENGTHS {
        mean[k] = (sum[k] / n as f64) as f32;
    }
    mean
}

fn assert_close(got: SampledSpectrum, want: SampledSpectrum, rel: f32, what: &str) {
    for k in 0..N_WAVELENGTHS {
        assert!(
            want[k] > 0.0 && (got[k] / want[k] - 1.0).abs() < rel,
            "{what}: wavelength slot {k}: estimate {} expected {}",
            got[k],
            want[k]
        );
    }
}

#[test]
fn light_and_bsdf_samples_add_up_to_the_area_lights_direct_light() {
    let s = area_light_scene(DIFFUSE);
    let w = SampledWavelengths::sample_visible(0.37);
    let hit = floor_hit(&s);
    let bsdf = floor_bsdf(&s, &hit, &w);
    let up = Vec3::new(0.0, 0.0, 1.0);
    // The light's radiance: what a ray straight up finds there, unweighted.
    let to_light = s
        .intersect(&Ray::new(hit.p + up * 1e-3, up))
        .expect("the light is above");
    let (le, weight) = emitted_at_hit(&s, &to_light, -up, &w, &unweighted(hit.p))
        .expect("the light emits downwards");
    assert_eq!(weight, 1.0);
    // Reflected radiance = f * Le * integral of cos over the light (midpoint quadrature of
    // cos * cos' / r^2 dA on the square).
    let m = 400;
    let cell = 2.0 * HALF as f64 / m as f64;
    let mut g = 0.0f64;
    for i in 0..m {
        for j in 0..m {
            let x = -HALF as f64 + (i as f64 + 0.5) * cell;
            let y = -HALF as f64 + (j as f64 + 0.5) * cell;
            let h = HEIGHT as f64;
            let r2 = x * x + y * y + h * h;
            g += h * h / (r2 * r2) * cell * cell;
        }
    }
    let f = bsdf.f(up, up, cherenkov_shading::TransportMode::Radiance);
    let want = f * le * g as f32;
    let got = mean_direct(&s, &w, 40_000);
    assert_close(got, want, 0.02, "area light");
}

#[test]
fn light_and_bsdf_samples_add_up_to_the_environments_direct_light() {
    let s = scene(
        DIFFUSE,
        "LightSource \"infinite\" \"rgb L\" [ 0.7 0.5 0.2 ]",
    );
    let w = SampledWavelengths::sample_visible(0.81);
    let hit = floor_hit(&s);
    let bsdf = floor_bsdf(&s, &hit, &w);
    let up = Vec3::new(0.0, 0.0, 1.0);
    let found: Vec<_> = escaped(&s, up, &w, &unweighted(hit.p)).collect();
    assert_eq!(found.len(), 1, "one infinite light");
    let (le, weight) = found[0];
    assert_eq!(weight, 1.0);
    // A constant sky over the whole upper hemisphere: the integral of cos is pi.
    let want = bsdf.f(up, up, cherenkov_shading::TransportMode::Radiance) * le * PI;
    let got = mean_direct(&s, &w, 20_000);
    assert_close(got, want, 0.02, "environment");
}

#[test]
fn a_specular_bsdf_gets_no_light_sample_and_no_shadow_ray() {
    let w = SampledWavelengths::sample_visible(0.5);
    for (material, lit) in [
        ("Material \"conductor\" \"float roughness\" [ 0 ]", false),
        (DIFFUSE, true),
    ] {
        let s = area_light_scene(material);
        let hit = floor_hit(&s);
        let bsdf = floor_bsdf(&s, &hit, &w);
        let sp = ShadingPoint {
            hit: &hit,
            wo: Vec3::new(0.0, 0.0, 1.0),
            bsdf: &bsdf,
        };
        let mut shadow_rays = 0u64;
        let mut some = 0;
        for i in 0..64 {
            let u = (i as f32 + 0.5) / 64.0;
            let ld = sample_ld(
                &s,
                &sp,
                SampledSpectrum::one(),
                u,
                Vec2::new(u, 1.0 - u),
                &w,
                &mut shadow_rays,
            );
            some += ld.is_some() as u64;
        }
        if lit {
            assert_eq!((some, shadow_rays), (64, 64), "{material}");
        } else {
            assert_eq!((some, shadow_rays), (0, 0), "{material}");
        }
    }
}
