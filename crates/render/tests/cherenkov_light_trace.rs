//! The path tracer's light tracer (`cherenkov::light_trace`, docs/cherenkov-light.md, "Light tracing
//! in the path tracer") against SPPM's photons, where all the light needs total internal reflection:
//! an electron track inside a long water bar (n = 1.33), along its axis. The cone (41 degrees) meets
//! the bar's long faces at 49 degrees, past the critical angle (48.8), so every photon is reflected
//! totally, one or more times, before it leaves through the far end face onto a diffuse screen; a
//! pinhole camera beside the bar sees the screen directly. The path tracer's connection, straight or
//! through one face, reaches none of it (its render was black here); the light tracer reaches all
//! of it. Both integrators see the same light, so their images must agree.

mod common;
use common::*;
use std::path::Path;

const SCENE: &str = r#"
Film "rgb" "integer xresolution" [ 24 ] "integer yresolution" [ 24 ]
PixelFilter "box"
LookAt 1.25 0 1.1  1.9 0 0  0 0 1
Camera "perspective" "float fov" [ 70 ]
WorldBegin
LightSource "cherenkov" "string particle" "electron" "float energy" [ 2 ]
    "point3 from" [ -0.9 0 0 ] "point3 to" [ 1 0 0 ] "float maxlength" [ 0.4 ]
    "integer particles" [ 8 ] "float rate" [ 1e18 ] "string transport" "straight"
AttributeBegin
    Material "diffuse" "rgb reflectance" [ 0.5 0.5 0.5 ]
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ]
        "point3 P" [ 1.6 -2 -2  1.6 2 -2  1.6 2 2  1.6 -2 2 ]
AttributeEnd
AttributeBegin
    Material "dielectric" "float eta" [ 1.33 ]
    Shape "trianglemesh" "integer indices" [ 0 2 1 0 3 2 4 5 6 4 6 7 0 5 4 0 1 5 3 6 2 3 7 6 0 7 3 0 4 7 1 6 5 1 2 6 ]
        "point3 P" [ -1 -0.3 -0.3  1 -0.3 -0.3  1 0.3 -0.3  -1 0.3 -0.3  -1 -0.3 0.3  1 -0.3 0.3  1 0.3 0.3  -1 0.3 0.3 ]
AttributeEnd
"#;

fn mean(img: &cherenkov_film::Image) -> f64 {
    img.pixels.iter().map(|p| lum(*p)).sum::<f64>() / img.pixels.len() as f64
}

/// Mean luminance over the pixels whose camera ray (through the pixel centre) first meets a surface
/// with a non-specular part: where the camera does not look through the bar.
fn mean_seen_directly(
    scene: &cherenkov_render::scene::RenderScene,
    img: &cherenkov_film::Image,
) -> f64 {
    use cherenkov_core::math::Vec2;
    let (mut sum, mut n) = (0.0, 0u32);
    for y in 0..img.height {
        for x in 0..img.width {
            let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let ray = scene.camera.generate_ray(centre, Vec2::splat(0.5));
            let Some(h) = scene.intersect_surface(&ray) else {
                continue;
            };
            let mut w = cherenkov_core::spectrum::SampledWavelengths::sample_visible(0.5);
            if scene
                .materials
                .bsdf(h.material, &h, &mut w, 0.5)
                .flags()
                .has_non_specular()
            {
                sum += lum(img.pixels[(y * img.width + x) as usize]);
                n += 1;
            }
        }
    }
    sum / n.max(1) as f64
}

#[test]
fn light_traced_total_internal_reflection_matches_sppm() {
    let scene = build(&scene_from_str(SCENE, Path::new(".")));
    assert!(scene.cherenkov_light_traced());
    let pt = path(&scene, 64, 16, 1);
    // A small radius: at 0.05 SPPM's blur of the screen's pattern is biased high by 2.4 %.
    let pm = sppm(&scene, &sppm_settings(32, 100_000, 0.02, 16, 1));
    let (a, b) = (mean(&pt), mean(&pm));
    let lit = pt.pixels.iter().filter(|p| lum(**p) > 0.2 * a).count();
    println!(
        "path {a:.5e}, sppm {b:.5e}: {:+.2} %, {lit} lit pixels",
        100.0 * (a / b - 1.0)
    );
    assert!(b > 0.0 && lit > 100, "the screen is not lit: {lit} pixels");
    assert!((a / b - 1.0).abs() < 0.05, "path {a} vs sppm {b}");
    for p in &pt.pixels {
        assert!(p.iter().all(|c| c.is_finite()));
    }
}

/// The same bar filled with a participating medium (absorbing and scattering: sigma_a 0.4 / m,
/// sigma_s 0.1 / m, isotropic): the photons start in it at their emission point, are attenuated and
/// scattered on their way to the end face, and their connections to the camera carry the
/// transmittance. Compared where the camera does not look through the bar (through its specular
/// surface the camera sees glow that needs specular bounces from the track, which neither the
/// connection nor the light tracer reaches).
#[test]
fn light_traced_through_a_medium_matches_sppm() {
    let text = SCENE.replace(
        "Material \"dielectric\" \"float eta\" [ 1.33 ]",
        "MakeNamedMedium \"murky\" \"string type\" \"homogeneous\" \"rgb sigma_a\" [ 0.4 0.4 0.4 ] \"rgb sigma_s\" [ 0.1 0.1 0.1 ]
         Material \"dielectric\" \"float eta\" [ 1.33 ] \"string interior\" \"murky\"",
    );
    let scene = build(&scene_from_str(&text, Path::new(".")));
    assert!(scene.has_media() && scene.cherenkov_light_traced());
    let pt = path(&scene, 64, 16, 2);
    let pm = sppm(&scene, &sppm_settings(32, 100_000, 0.02, 16, 2));
    let (a, b) = (
        mean_seen_directly(&scene, &pt),
        mean_seen_directly(&scene, &pm),
    );
    println!(
        "medium: path {a:.5e}, sppm {b:.5e}: {:+.2} %",
        100.0 * (a / b - 1.0)
    );
    assert!(b > 0.0);
    assert!((a / b - 1.0).abs() < 0.05, "path {a} vs sppm {b}");
    // The medium takes a visible share of the light (the clear bar's screen is brighter).
    let clear = build(&scene_from_str(SCENE, Path::new(".")));
    let c = mean_seen_directly(&clear, &path(&clear, 16, 16, 2));
    assert!(a < 0.8 * c, "medium {a} vs clear {c}");
}
