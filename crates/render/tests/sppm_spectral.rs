//! SPPM against the path tracer, in absolute terms, where the two sub-paths of SPPM meet trouble:
//! dispersive glass on both the camera and the photon side (each keeps one wavelength), light that
//! reaches a diffuse-transmissive sheet from behind, and shadow rays through interfaces.
//!
//! Each scene is small and rendered at low resolution; the tolerances are a few times the noise of the
//! two estimates (measured over seeds while writing these tests), far below the factors they guard
//! against (4 for a hero wavelength counted twice, 0 for dropped light).

mod common;
use common::*;
use std::path::Path;

/// An axis-aligned box as a triangle mesh whose faces point outward (dielectrics need it).
fn box_mesh(lo: [f64; 3], hi: [f64; 3]) -> String {
    let c = |i: usize| -> [f64; 3] {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    let centre = [
        (lo[0] + hi[0]) / 2.0,
        (lo[1] + hi[1]) / 2.0,
        (lo[2] + hi[2]) / 2.0,
    ];
    // The six faces as corner indices in cyclic order.
    let faces = [
        [0, 2, 6, 4],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 1, 3, 2],
        [4, 5, 7, 6],
    ];
    let mut idx = Vec::new();
    for f in faces {
        let (a, b, cc) = (c(f[0]), c(f[1]), c(f[2]));
        let e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let e2 = [cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]];
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let out = [a[0] - centre[0], a[1] - centre[1], a[2] - centre[2]];
        let outward = n[0] * out[0] + n[1] * out[1] + n[2] * out[2] > 0.0;
        let q = if outward { f } else { [f[0], f[3], f[2], f[1]] };
        idx.extend([q[0], q[1], q[2], q[0], q[2], q[3]]);
    }
    let p: Vec<String> = (0..8)
        .map(|i| {
            let v = c(i);
            format!("{} {} {}", v[0], v[1], v[2])
        })
        .collect();
    let i: Vec<String> = idx.iter().map(|i| i.to_string()).collect();
    format!(
        "Shape \"trianglemesh\" \"point3 P\" [ {} ] \"integer indices\" [ {} ]",
        p.join("  "),
        i.join(" ")
    )
}

/// A diffuse floor seen from above through a glass slab, lit by a downward-facing area light above the
/// slab: every path from the camera to the light crosses the slab twice, once on each SPPM sub-path.
fn slab_scene(eta: &str) -> String {
    format!(
        r#"
LookAt 0 0 1.6  0 0 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
Film "rgb" "integer xresolution" [ 24 ] "integer yresolution" [ 24 ]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 4 4 4 ]
  Shape "trianglemesh" "point3 P" [ -1 -1 2.2  -1 1 2.2  1 1 2.2  1 -1 2.2 ]
    "integer indices" [ 0 1 2  0 2 3 ]
AttributeEnd
AttributeBegin
  Material "dielectric" {eta}
  {slab}
AttributeEnd
Material "diffuse" "rgb reflectance" [ 0.5 0.5 0.5 ]
Shape "trianglemesh" "point3 P" [ -3 -3 0  3 -3 0  3 3 0  -3 3 0 ] "integer indices" [ 0 1 2  0 2 3 ]
"#,
        slab = box_mesh([-4.0, -4.0, 0.6], [4.0, 4.0, 0.9])
    )
}

fn mean_over_centre(img: &cherenkov_film::Image) -> f64 {
    let (w, h) = (img.width, img.height);
    mean_lum(img, w / 4, h / 4, 3 * w / 4, 3 * h / 4)
}

/// The central quarters of a path-traced and an SPPM render agree within `tol` (relative), and the
/// path tracer's is above `lit` (the light gets there at all).
fn assert_centres_agree(
    label: &str,
    path_img: &cherenkov_film::Image,
    sppm_img: &cherenkov_film::Image,
    lit: f64,
    tol: f64,
) {
    let (p, s) = (mean_over_centre(path_img), mean_over_centre(sppm_img));
    assert!(p > lit, "{label}: the light reaches the centre: {p}");
    let ratio = s / p;
    eprintln!("{label}: SPPM {s:.5}, path {p:.5}, ratio {ratio:.4}");
    assert!(
        (ratio - 1.0).abs() < tol,
        "{label}: SPPM {s:.5} vs path {p:.5}: ratio {ratio:.4}"
    );
}

/// SPPM vs the path tracer through dispersive glass on both sub-paths (the bug: SPPM/path = 4.2).
#[test]
fn sppm_matches_the_path_tracer_through_dispersive_glass_on_both_sub_paths() {
    for eta in [r#""spectrum eta" "glass-BK7""#, r#""float eta" [ 1.5168 ]"#] {
        let scene = build(&scene_from_str(&slab_scene(eta), Path::new(".")));
        let path_img = path(&scene, 256, 8, 1);
        let sppm_img = sppm(&scene, &sppm_settings(128, 10_000, 0.05, 8, 1));
        assert_centres_agree(eta, &path_img, &sppm_img, 0.05, 0.05);
    }
}

/// A diffuse-transmissive sheet lit only from behind (a light under it shines on a floor, the floor
/// on the sheet's underside): the camera above sees the transmitted light in both integrators.
#[test]
fn photons_from_behind_reach_diffuse_transmissive_sheets() {
    for material in [
        r#"Material "diffusetransmission" "rgb reflectance" [ 0.3 0.3 0.3 ] "rgb transmittance" [ 0.6 0.6 0.6 ]"#,
        r#"Material "translucent" "rgb Kd" [ 0.5 0.5 0.5 ] "rgb Ks" [ 0 0 0 ] "rgb reflect" [ 0.4 0.4 0.4 ] "rgb transmit" [ 0.6 0.6 0.6 ]"#,
    ] {
        let text = format!(
            r#"
LookAt 0 0 3  0 0 0  0 1 0
Camera "perspective" "float fov" [ 30 ]
Film "rgb" "integer xresolution" [ 20 ] "integer yresolution" [ 20 ]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 8 8 8 ]
  Shape "trianglemesh" "point3 P" [ -0.5 -0.5 -1  -0.5 0.5 -1  0.5 0.5 -1  0.5 -0.5 -1 ]
    "integer indices" [ 0 1 2  0 2 3 ]
AttributeEnd
AttributeBegin
  {material}
  Shape "trianglemesh" "point3 P" [ -3 -3 0  3 -3 0  3 3 0  -3 3 0 ] "integer indices" [ 0 1 2  0 2 3 ]
AttributeEnd
Material "diffuse" "rgb reflectance" [ 0.8 0.8 0.8 ]
Shape "trianglemesh" "point3 P" [ -4 -4 -2  4 -4 -2  4 4 -2  -4 4 -2 ] "integer indices" [ 0 1 2  0 2 3 ]
"#
        );
        let scene = build(&scene_from_str(&text, Path::new(".")));
        let path_img = path(&scene, 256, 5, 2);
        let sppm_img = sppm(&scene, &sppm_settings(32, 40_000, 0.06, 5, 2));
        assert_centres_agree(material, &path_img, &sppm_img, 0.01, 0.06);
    }
}

/// A point light above a sheet that is only an interface: shadow rays pass it, and the floor's
/// radiance is the closed form R/pi * I cos(theta) / d^2 in both integrators.
#[test]
fn shadow_rays_pass_interfaces() {
    for sheet in [r#"Material "interface""#, r#"Material """#] {
        let text = format!(
            r#"
LookAt 0 0 5  0 0 0  0 1 0
Camera "orthographic" "float screenwindow" [ -0.5 0.5 -0.5 0.5 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
WorldBegin
LightSource "point" "point3 from" [ 0 0 2 ] "rgb I" [ 1 1 1 ] "float scale" [ 3 ]
AttributeBegin
  {sheet}
  Shape "trianglemesh" "point3 P" [ -3 -3 1  3 -3 1  3 3 1  -3 3 1 ] "integer indices" [ 0 1 2  0 2 3 ]
AttributeEnd
Material "diffuse" "rgb reflectance" [ 0.5 0.5 0.5 ]
Shape "trianglemesh" "point3 P" [ -3 -3 0  3 -3 0  3 3 0  -3 3 0 ] "integer indices" [ 0 1 2  0 2 3 ]
"#
        );
        // Closed form averaged over the image (the floor square [-0.5, 0.5]^2), by the midpoint rule.
        let n = 200;
        let mut expected = 0.0;
        for i in 0..n {
            for j in 0..n {
                let x = -0.5 + (i as f64 + 0.5) / n as f64;
                let y = -0.5 + (j as f64 + 0.5) / n as f64;
                let d2 = x * x + y * y + 4.0;
                expected += 0.5 / std::f64::consts::PI * 3.0 * (2.0 / d2.sqrt()) / d2;
            }
        }
        expected /= (n * n) as f64;
        let scene = build(&scene_from_str(&text, Path::new(".")));
        for (name, img) in [
            ("path", path(&scene, 16, 3, 3)),
            ("sppm", sppm(&scene, &sppm_settings(16, 1_000, 0.05, 3, 3))),
        ] {
            let got = mean_lum(&img, 0, 0, img.width, img.height);
            eprintln!("{sheet} {name}: {got:.5}, closed form {expected:.5}");
            assert!(
                (got / expected - 1.0).abs() < 0.01,
                "{sheet} {name}: {got:.5} vs closed form {expected:.5}"
            );
        }
    }
}
