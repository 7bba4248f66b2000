//! The glow of a Cherenkov beam in a scattering medium, rendered by two independent estimators:
//! the volumetric path tracer, which connects each scattering point of the camera ray to the cone
//! (`light::sampling::connect` with the media's transmittance on the leg), and SPPM, whose photons
//! leave the cone, fly through the medium and are stored where they first scatter, to be gathered
//! by the camera beams (docs/sppm.md, "Participating media"). With `maxdepth 1` both render single
//! scattering alone: the camera ray's first scattering point (path tracer) or the camera's first
//! segment gathering first-scattering photons (SPPM).
//!
//! The scene (metres): 2 MeV electrons along +z from z = -0.3 to z = 0.3 inside a 2 m cube of
//! dielectric (eta of water) filled with a grey medium (sigma_s 2 / m, sigma_a 0.5 / m, isotropic);
//! an orthographic camera inside the cube at x = 0.6 looks along -x at the whole beam. Nothing in
//! the cube is diffuse, so all that either integrator sees is light scattered once by the medium.

mod common;
use common::*;
use std::path::Path;

const W: u32 = 12;
const H: u32 = 12;

fn scene_text() -> String {
    "Film \"rgb\" \"integer xresolution\" [ 12 ] \"integer yresolution\" [ 12 ]
     PixelFilter \"box\"
     LookAt 0.6 0 0  0 0 0  0 0 1
     MakeNamedMedium \"grey\" \"string type\" \"homogeneous\"
         \"rgb sigma_a\" [ 0.5 0.5 0.5 ] \"rgb sigma_s\" [ 2 2 2 ] \"float g\" [ 0 ]
     MediumInterface \"grey\" \"grey\"
     Camera \"orthographic\" \"float screenwindow\" [ -0.45 0.45 -0.45 0.45 ]
     WorldBegin
     MediumInterface \"\" \"\"
     LightSource \"cherenkov\" \"string particle\" \"electron\" \"float energy\" [ 2 ]
         \"point3 from\" [ 0 0 -0.3 ] \"point3 to\" [ 0 0 1 ] \"float maxlength\" [ 0.6 ]
         \"integer particles\" [ 1 ] \"float rate\" [ 1e18 ]
     AttributeBegin
         Material \"dielectric\" \"string interior\" \"grey\" \"spectrum eta\" \"water\"
         # Outward normals, as media interfaces need (docs/media.md).
         Shape \"trianglemesh\" \"integer indices\" [ 0 2 1 0 3 2 4 5 6 4 6 7 0 5 4 0 1 5 3 6 2 3 7 6 0 7 3 0 4 7 1 6 5 1 2 6 ]
             \"point3 P\" [ -1 -1 -1  1 -1 -1  1 1 -1  -1 1 -1  -1 -1 1  1 -1 1  1 1 1  -1 1 1 ]
     AttributeEnd"
        .to_string()
}

fn mean(img: &cherenkov_film::Image) -> [f64; 3] {
    let mut s = [0.0f64; 3];
    for p in &img.pixels {
        for c in 0..3 {
            s[c] += p[c] as f64;
        }
    }
    s.map(|v| v / img.pixels.len() as f64)
}

#[test]
fn single_scattered_glow_path_tracer_equals_sppm_photons() {
    let desc = scene_from_str(&scene_text(), Path::new("."));
    let scene = build(&desc);
    // The connection's 1/rho near the track makes the path tracer's estimate heavy-tailed (its
    // variance grows as log of the nearest approach), hence many samples; measured over seeds 1-3:
    // within -0.4 .. +1.3 % of SPPM per channel.
    let pt = path(&scene, 4096, 1, 5);
    let pm = sppm(&scene, &sppm_settings(1000, 4000, 0.03, 1, 9));
    let (a, b) = (mean(&pt), mean(&pm));
    eprintln!("path {a:?}, sppm {b:?}");
    for c in 0..3 {
        let e = a[c] / b[c] - 1.0;
        eprintln!("channel {c}: path/sppm - 1 = {:+.2} %", 100.0 * e);
        assert!(a[c] > 0.0 && b[c] > 0.0, "channel {c}: black");
        assert!(
            e.abs() < 0.025,
            "channel {c}: path {} vs sppm {}",
            a[c],
            b[c]
        );
    }
    // The glow is spread over the image, not only along the beam's pixels.
    let lit = pt
        .pixels
        .iter()
        .filter(|p| p[2] > 0.05 * a[2] as f32)
        .count();
    assert!(lit as u32 > W * H / 2, "only {lit} pixels glow");
}
