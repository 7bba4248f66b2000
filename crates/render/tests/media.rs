//! Participating media in the path tracer: analytic checks (Beer-Lambert through slabs of spectral
//! sigma_t, white furnaces inside albedo-1 media, water's transmission against Pope & Fry), and the
//! fog Cornell box against pbrt-v3's volpath reference (tests/data/references/README.md).

mod common;
use cherenkov_core::math::Vec3;
use cherenkov_core::spectrum::SampledWavelengths;
use cherenkov_film::{read_exr, Image};
use cherenkov_render::sampler::Sampler;
use common::*;
use std::path::Path;

/// Four explicit wavelengths (the pdfs do not matter to transmittance).
fn wavelengths(l: [f32; 4]) -> SampledWavelengths {
    SampledWavelengths {
        lambda: l,
        pdf: [1.0; 4],
    }
}

/// A slab between z = 0 and z = `d` (two large quads, boundaries only), filled with medium "m".
fn slab_scene(medium: &str, d: f32) -> String {
    format!(
        r#"
Camera "perspective"
Film "rgb" "integer xresolution" [ 4 ] "integer yresolution" [ 4 ]
WorldBegin
{medium}
AttributeBegin
  MediumInterface "m" ""
  Material "interface"
  # z = 0, normal -z (outside is below); z = d, normal +z (outside is above)
  Shape "trianglemesh" "integer indices" [ 0 2 1 0 3 2 ] "point3 P" [ -50 -50 0  50 -50 0  50 50 0  -50 50 0 ]
  Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point3 P" [ -50 -50 {d}  50 -50 {d}  50 50 {d}  -50 50 {d} ]
AttributeEnd
"#
    )
}

#[test]
fn beer_lambert_through_a_slab_of_spectral_sigma_t_homogeneous() {
    // sigma_a rises linearly from 0.2 at 400 nm to 1.6 at 700 nm, sigma_s is 0.3 everywhere.
    let m = r#"MakeNamedMedium "m" "string type" "homogeneous" "spectrum sigma_a" [ 400 0.2 700 1.6 ] "spectrum sigma_s" [ 400 0.3 700 0.3 ]"#;
    let d = 1.5;
    let scene = build(&scene_from_str(&slab_scene(m, d), Path::new(".")));
    let w = wavelengths([400.0, 475.0, 550.0, 700.0]);
    let mut sampler = Sampler::for_key(&[1]);
    // From below the slab to above it, slanted: the path length in the slab is d / cos.
    let from = Vec3::new(0.0, 0.0, -1.0);
    let to = Vec3::new(1.2, 0.4, d + 2.0);
    let dir = (to - from).normalize();
    let len = d / dir.z;
    let vacuum = cherenkov_render::medium::VACUUM;
    let t = scene.transmittance_between(from, Vec3::ZERO, vacuum, to, &w, &mut sampler);
    for i in 0..4 {
        let sigma_a = 0.2 + 1.4 * (w.lambda[i] - 400.0) / 300.0;
        let expected = (-(sigma_a + 0.3) * len).exp();
        assert!(
            (t[i] / expected - 1.0).abs() < 1e-4,
            "{} nm: {} vs {expected}",
            w.lambda[i],
            t[i]
        );
    }
    // Inside the slab, towards its top only.
    let inside = Vec3::new(0.0, 0.0, 0.5);
    assert_eq!(scene.medium_at(inside), 0);
    let t = scene.transmittance_between(
        inside,
        Vec3::ZERO,
        0,
        Vec3::new(0.0, 0.0, 9.0),
        &w,
        &mut sampler,
    );
    let expected = (-(0.2 + 0.3) * (d - 0.5)).exp();
    assert!(
        (t[0] / expected - 1.0).abs() < 1e-4,
        "{} vs {expected}",
        t[0]
    );
}

#[test]
fn beer_lambert_through_a_grid_medium_by_ratio_tracking() {
    // A uniform density grid (2 x 2 x 2 voxels of density 0.5) over the box [-50, 50]^2 x [0, 1.5],
    // pbrt-v3 `heterogeneous`; spectral sigma_a.
    let m = r#"MakeNamedMedium "m" "string type" "heterogeneous" "spectrum sigma_a" [ 400 0.4 700 3.2 ] "spectrum sigma_s" [ 400 0.6 700 0.6 ]
  "point p0" [ -50 -50 0 ] "point p1" [ 50 50 1.5 ] "integer nx" 2 "integer ny" 2 "integer nz" 2 "float density" [ 0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5 ]"#;
    let d = 1.5;
    let scene = build(&scene_from_str(&slab_scene(m, d), Path::new(".")));
    let w = wavelengths([400.0, 500.0, 600.0, 700.0]);
    let from = Vec3::new(0.0, 0.0, -1.0);
    let to = Vec3::new(0.0, 0.0, 4.0);
    // Trilinear between voxel centres (z = 0.375, 1.125) and zero beyond them: density 0.5 over
    // [0.375, 1.125]; towards each face it ramps down to 0.25 (halfway to the zero outside sample),
    // so the column holds 0.75 * 0.5 + 2 * 0.375 * 0.375 = 0.65625 of density.
    let optical = |sigma_t: f32| sigma_t * 0.65625;
    let n = 20_000;
    let mut sum = [0.0f64; 4];
    for k in 0..n {
        let mut sampler = Sampler::for_key(&[7, k]);
        let t = scene.transmittance_between(
            from,
            Vec3::ZERO,
            cherenkov_render::medium::VACUUM,
            to,
            &w,
            &mut sampler,
        );
        for i in 0..4 {
            sum[i] += t[i] as f64;
        }
    }
    for (&lambda, &s) in w.lambda.iter().zip(&sum) {
        let sigma_t = 0.4 + 2.8 * (lambda - 400.0) / 300.0 + 0.6;
        let expected = (-optical(sigma_t) as f64).exp();
        let mean = s / n as f64;
        assert!(
            (mean / expected - 1.0).abs() < 0.02,
            "{lambda} nm: {mean} vs {expected}"
        );
    }
}

/// The mean luminance of an image.
fn mean(img: &Image) -> f64 {
    mean_lum(img, 0, 0, img.width, img.height)
}

/// A sphere of radius 1 bounding medium "m" (or vacuum for an empty `medium`), seen from outside
/// under a constant white sky.
fn furnace(medium: &str) -> String {
    let inside = if medium.is_empty() { "" } else { "m" };
    format!(
        r#"
LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 30 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
WorldBegin
LightSource "infinite" "rgb L" [ 1 1 1 ]
{medium}
AttributeBegin
  MediumInterface "{inside}" ""
  Material "interface"
  Shape "sphere" "float radius" [ 1 ]
AttributeEnd
"#
    )
}

#[test]
fn white_furnace_inside_a_chromatic_albedo_one_medium() {
    let sky = build(&scene_from_str(&furnace(""), Path::new(".")));
    let medium = r#"MakeNamedMedium "m" "string type" "homogeneous" "rgb sigma_a" [ 0 0 0 ] "rgb sigma_s" [ 0.5 2 5 ] "float g" [ 0.6 ]"#;
    let fog = build(&scene_from_str(&furnace(medium), Path::new(".")));
    let a = path(&sky, 64, 1000, 3);
    let b = path(&fog, 256, 1000, 4);
    let (ma, mb) = (mean(&a), mean(&b));
    eprintln!("furnace: sky {ma:.4}, through the medium {mb:.4}");
    assert!((mb / ma - 1.0).abs() < 0.01, "{mb} vs {ma}");
    // Colour too: the medium must not tint the sky (spectral MIS keeps every wavelength).
    for c in 0..3 {
        let ca: f64 = a.pixels.iter().map(|p| p[c] as f64).sum();
        let cb: f64 = b.pixels.iter().map(|p| p[c] as f64).sum();
        assert!((cb / ca - 1.0).abs() < 0.02, "channel {c}: {cb} vs {ca}");
    }
}

#[test]
fn white_furnace_inside_an_albedo_one_grid_medium() {
    let sky = build(&scene_from_str(&furnace(""), Path::new(".")));
    let medium = r#"MakeNamedMedium "m" "string type" "uniformgrid" "float sigma_a" 0 "rgb sigma_s" [ 1 3 6 ]
  "point3 p0" [ -1 -1 -1 ] "point3 p1" [ 1 1 1 ] "integer nx" 3 "integer ny" 2 "integer nz" 2
  "float density" [ 0 1 2  0.5 3 0.1  1 1 1  2 0 4 ]"#;
    let fog = build(&scene_from_str(&furnace(medium), Path::new(".")));
    let a = path(&sky, 64, 1000, 3);
    let b = path(&fog, 256, 1000, 5);
    let (ma, mb) = (mean(&a), mean(&b));
    eprintln!("grid furnace: sky {ma:.4}, through the medium {mb:.4}");
    assert!((mb / ma - 1.0).abs() < 0.015, "{mb} vs {ma}");
}

/// Pope & Fry's table as copied into the physics crate's data (wavelength nm, absorption per m).
fn pope_fry_csv() -> Vec<(f32, f64)> {
    let p = repo_root().join("crates/physics/data/water_absorption_pope_fry_1997.csv");
    std::fs::read_to_string(&p)
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        .lines()
        .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()))
        .map(|l| {
            let (a, b) = l.split_once(',').expect("two columns");
            (a.parse().expect("nm"), b.parse().expect("a"))
        })
        .collect()
}

#[test]
fn one_and_five_metres_of_water_absorb_as_pope_and_fry_measured() {
    for d in [1.0f32, 5.0] {
        let m = r#"MakeNamedMedium "m" "string type" "water""#;
        let scene = build(&scene_from_str(&slab_scene(m, d), Path::new(".")));
        let table = pope_fry_csv();
        assert!(table.len() >= 129);
        let mut worst = 0.0f64;
        for chunk in table.chunks(4) {
            let mut l = [chunk[0].0; 4];
            for (i, c) in chunk.iter().enumerate() {
                l[i] = c.0;
            }
            let w = wavelengths(l);
            let mut sampler = Sampler::for_key(&[3]);
            let t = scene.transmittance_between(
                Vec3::new(0.0, 0.0, -0.5),
                Vec3::ZERO,
                cherenkov_render::medium::VACUUM,
                Vec3::new(0.0, 0.0, d + 0.5),
                &w,
                &mut sampler,
            );
            for (i, &(lambda, a)) in chunk.iter().enumerate() {
                // Molecular scattering (Morel) removes light from the beam too; divide it out.
                let b = 16.06 * 4.72e-4 * (400.0 / lambda as f64).powf(4.32);
                let absorbed_only = t[i] as f64 / (-b * d as f64).exp();
                let expected = (-a * d as f64).exp();
                let e = (absorbed_only / expected - 1.0).abs();
                worst = worst.max(e);
                assert!(
                    e < 0.005,
                    "{d} m at {lambda} nm: {absorbed_only} vs {expected}"
                );
            }
        }
        eprintln!(
            "{d} m of water: worst relative error vs Pope & Fry {:.2e}",
            worst
        );
    }
}

#[test]
fn a_red_light_seen_through_water_turns_blue_with_depth() {
    // Water removes red over metres: the transmitted colour of a white light shifts to blue.
    let m = r#"MakeNamedMedium "m" "string type" "water""#;
    let scene = build(&scene_from_str(&slab_scene(m, 5.0), Path::new(".")));
    let w = wavelengths([450.0, 550.0, 650.0, 700.0]);
    let mut sampler = Sampler::for_key(&[1]);
    let t = scene.transmittance_between(
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::ZERO,
        cherenkov_render::medium::VACUUM,
        Vec3::new(0.0, 0.0, 7.0),
        &w,
        &mut sampler,
    );
    assert!(
        t[0] > 0.9 && t[1] > 0.7 && t[2] < 0.3 && t[3] < 0.05,
        "{t:?}"
    );
}

fn reference(name: &str, f: u32) -> Image {
    let p = repo_root().join("tests/data/references").join(name);
    read_exr(&p).unwrap_or_else(|e| panic!("{e}")).downsample(f)
}

fn scene_at(dir: &str, header: &str, res: u32) -> cherenkov_render::scene::RenderScene {
    let dir = repo_root().join("crates/scene/tests/data").join(dir);
    let mut scene =
        cherenkov_scene::parse_file(&dir.join(header)).unwrap_or_else(|e| panic!("{e}"));
    scene.film.x_resolution = res;
    scene.film.y_resolution = res;
    build(&scene)
}

#[test]
fn fog_cornell_box_matches_pbrt_v3_volpath() {
    // 64x64 at 256 spp against the 128x128 reference averaged over 2x2 pixels, blocks of 8x8 (the
    // reference's 16x16): noise alone is about 2.5 % at this cost; the full-quality figure
    // (128x128, 1024 spp) is in docs/media.md.
    let scene = scene_at("cornell-fog", "cornell-fog-128-ref.pbrt", 64);
    assert!(
        scene.has_media() && scene.warnings.is_empty(),
        "{:?}",
        scene.warnings
    );
    let ours = path(&scene, 256, 10, 7);
    let e = cherenkov_film::compare::luminance_block_error(
        &ours,
        &reference("cornell-fog-128-ref.exr", 2),
        8,
    );
    eprintln!(
        "cornell fog 64x64 @256 spp vs pbrt-v3 volpath: {:.3} %",
        e * 100.0
    );
    assert!(e < 0.04, "fog Cornell box vs pbrt-v3: {e}");
}

#[test]
fn media_render_bit_identical_with_one_and_two_threads() {
    let scene = scene_at("cornell-fog", "cornell-fog-128-ref.pbrt", 16);
    let a = with_threads(1, || path(&scene, 4, 10, 42));
    let b = with_threads(2, || path(&scene, 4, 10, 42));
    assert_eq!(bits(&a), bits(&b));
    let grid = build(&scene_from_str(
        &furnace(
            r#"MakeNamedMedium "m" "string type" "heterogeneous" "rgb sigma_a" [ 0.2 0.1 0.3 ] "rgb sigma_s" [ 1 2 3 ]
  "point p0" [ -1 -1 -1 ] "point p1" [ 1 1 1 ] "integer nx" 2 "integer ny" 1 "integer nz" 1 "float density" [ 1 3 ]"#,
        ),
        Path::new("."),
    ));
    let a = with_threads(1, || path(&grid, 4, 50, 1));
    let b = with_threads(2, || path(&grid, 4, 50, 1));
    assert_eq!(bits(&a), bits(&b));
}

const WATER_SPHERE_EXPLICIT: &str = r#"
LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 30 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
WorldBegin
LightSource "infinite" "rgb L" [ 1 1 1 ]
MakeNamedMedium "water" "string type" "water"
AttributeBegin
  MediumInterface "water" ""
  Material "dielectric" "spectrum eta" "water"
  Shape "sphere" "float radius" [ 1 ]
AttributeEnd
"#;

const WATER_SPHERE_ONE_LINE: &str = r#"
LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 30 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
WorldBegin
LightSource "infinite" "rgb L" [ 1 1 1 ]
AttributeBegin
  Material "dielectric" "string interior" "water"
  Shape "sphere" "float radius" [ 1 ]
AttributeEnd
"#;

#[test]
fn a_water_filled_dielectric_takes_one_line() {
    let explicit = scene_from_str(WATER_SPHERE_EXPLICIT, Path::new("."));
    let one_line = scene_from_str(WATER_SPHERE_ONE_LINE, Path::new("."));
    assert_eq!(one_line.media.len(), 1);
    assert_eq!(one_line.media[0].kind, "water");
    assert_eq!(one_line.shapes[0].medium_interface, Some((Some(0), None)));
    assert_eq!(
        explicit.shapes[0].medium_interface,
        one_line.shapes[0].medium_interface
    );
    assert_eq!(explicit.materials[0].kind, one_line.materials[0].kind);
    let (a, b) = (build(&explicit), build(&one_line));
    assert!(b.warnings.is_empty(), "{:?}", b.warnings);
    assert_eq!(bits(&path(&a, 4, 20, 9)), bits(&path(&b, 4, 20, 9)));
    // An unknown interior is an error at its parameter.
    let bad = WATER_SPHERE_ONE_LINE.replace("\"water\"", "\"ink\"");
    let e = cherenkov_scene::parse_str(&bad, "<test>", Path::new("."))
        .expect_err("an unknown interior medium is an error")
        .to_string();
    assert!(e.starts_with("<test>:8:") && e.contains("\"ink\""), "{e}");
}

#[test]
fn bad_media_are_errors_with_their_location() {
    let cases = [
        (
            r#"MakeNamedMedium "m" "string type" "homogeneous" "float g" 1.5"#,
            "\"g\"",
        ),
        (
            r#"MakeNamedMedium "m" "string type" "homogeneous" "rgb sigma_a" [ -1 0 0 ] "rgb sigma_s" [ 1 1 1 ]"#,
            "negative",
        ),
        (
            r#"MakeNamedMedium "m" "string type" "homogeneous" "string preset" "Milkshake""#,
            "Wholemilk",
        ),
        (
            r#"MakeNamedMedium "m" "string type" "heterogeneous" "integer nx" 2 "float density" [ 1 ]"#,
            "nx * ny * nz",
        ),
        (
            r#"MakeNamedMedium "m" "string type" "heterogeneous" "float density" [ 1 ] "point p0" [ 1 1 1 ] "point p1" [ 0 0 0 ]"#,
            "empty",
        ),
        (r#"MakeNamedMedium "m" "string type" "rgbgrid""#, "rgbgrid"),
        (
            r#"MakeNamedMedium "m" "string type" "homogeneous" "spectrum sigma_a" "water" "float sigma_s" 1"#,
            "refractive index",
        ),
        (
            r#"MakeNamedMedium "m" "string type" "water" "float metersperunit" -2"#,
            "metersperunit",
        ),
    ];
    for (medium, what) in cases {
        let text = format!("WorldBegin\n{medium}\n");
        let scene = scene_from_str(&text, Path::new("."));
        let e = match cherenkov_render::scene::RenderScene::build(&scene) {
            Ok(_) => panic!("{medium}: builds"),
            Err(e) => e,
        };
        assert!(
            e.starts_with("<test>:2:") && e.contains(what),
            "{medium}: {e}"
        );
        assert_eq!(e.matches("<test>:").count(), 1, "one location: {e}");
    }
}

#[test]
fn presets_read_pbrt_names_and_warn_about_emission() {
    let text = r#"WorldBegin
MakeNamedMedium "milk" "string type" "homogeneous" "string preset" "Wholemilk" "float scale" 10 "rgb Le" [ 1 1 1 ]
"#;
    let scene = build(&scene_from_str(text, Path::new(".")));
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.starts_with("<test>:2:") && w.contains("emission")),
        "{:?}",
        scene.warnings
    );
    let w = wavelengths([450.0, 550.0, 600.0, 650.0]);
    let p = scene.media[0].properties_at(Vec3::ZERO, &w);
    // Whole milk scatters ~30 per mm (times scale 10) and barely absorbs, more in the blue.
    assert!(p.sigma_s[0] > 25.0 && p.sigma_s[3] < p.sigma_s[0], "{p:?}");
    assert!(p.sigma_a[0] > p.sigma_a[3] && p.sigma_a[3] < 0.05, "{p:?}");
}

#[test]
fn medium_inside_a_glass_sphere_matches_pbrt_v3_volpath() {
    // Ours: crates/scene/tests/data/cornell-medium-glass/ (a glass sphere filled with a grey
    // scattering medium in the Cornell box); its reference was rendered by pbrt-v3 volpath at
    // 128x128, 1024 spp (tests/data/references/README.md). Compared as the fog box above.
    let scene = scene_at(
        "cornell-medium-glass",
        "cornell-medium-glass-128-ref.pbrt",
        64,
    );
    assert!(
        scene.has_media() && scene.warnings.is_empty(),
        "{:?}",
        scene.warnings
    );
    let ours = path(&scene, 256, 10, 8);
    let e = cherenkov_film::compare::luminance_block_error(
        &ours,
        &reference("cornell-medium-glass-128-ref.exr", 2),
        8,
    );
    eprintln!(
        "cornell medium-in-glass 64x64 @256 spp vs pbrt-v3 volpath: {:.3} %",
        e * 100.0
    );
    assert!(e < 0.04, "medium in glass vs pbrt-v3: {e}");
}

#[test]
fn absurd_media_are_refused_instead_of_hanging() {
    for medium in [
        // 1e9 per unit across a unit box: a billion null collisions per ray.
        r#"MakeNamedMedium "m" "string type" "uniformgrid" "float sigma_a" 1e9 "float sigma_s" 1 "float density" [ 1 ]"#,
        r#"MakeNamedMedium "m" "string type" "homogeneous" "float sigma_a" 1 "float sigma_s" 1 "float scale" 1e30"#,
        r#"MakeNamedMedium "m" "string type" "water" "float metersperunit" 1e39"#,
    ] {
        let scene = scene_from_str(&format!("WorldBegin\n{medium}\n"), Path::new("."));
        let e = match cherenkov_render::scene::RenderScene::build(&scene) {
            Ok(_) => panic!("{medium}: builds"),
            Err(e) => e,
        };
        assert!(
            e.starts_with("<test>:2:") && (e.contains("range") || e.contains("optical depths")),
            "{e}"
        );
    }
}

#[test]
fn homogeneous_and_grid_estimators_agree_in_a_chromatic_absorbing_medium() {
    // The same medium two ways: homogeneous (sigma_s free flights, closed-form absorption) and a grid
    // of density 1 over [-2, 2]^3 (delta and ratio tracking against sigma_t), whose trilinear density
    // is exactly 1 inside [-1.5, 1.5]^3, which holds the unit sphere.
    let coefficients =
        r#""rgb sigma_a" [ 0.3 0.8 2 ] "rgb sigma_s" [ 2 1 0.4 ] "float g" [ -0.3 ]"#;
    let homogeneous = format!(r#"MakeNamedMedium "m" "string type" "homogeneous" {coefficients}"#);
    let grid = format!(
        r#"MakeNamedMedium "m" "string type" "uniformgrid" {coefficients}
  "point3 p0" [ -2 -2 -2 ] "point3 p1" [ 2 2 2 ] "integer nx" 4 "integer ny" 4 "integer nz" 4
  "float density" [ {} ]"#,
        vec!["1"; 64].join(" ")
    );
    let a = path(
        &build(&scene_from_str(&furnace(&homogeneous), Path::new("."))),
        1024,
        100,
        21,
    );
    let b = path(
        &build(&scene_from_str(&furnace(&grid), Path::new("."))),
        1024,
        100,
        22,
    );
    let (ma, mb) = (mean(&a), mean(&b));
    eprintln!("absorbing medium: homogeneous {ma:.4}, grid {mb:.4}");
    assert!(ma < 0.8, "the medium absorbs: {ma}");
    // A wrong unidirectional ratio on shadow rays (exp(-sigma_t d) instead of exp(-sigma_s d))
    // moves the homogeneous image by about 1 %.
    assert!((mb / ma - 1.0).abs() < 0.004, "{mb} vs {ma}");
    for c in 0..3 {
        let ca: f64 = a.pixels.iter().map(|p| p[c] as f64).sum();
        let cb: f64 = b.pixels.iter().map(|p| p[c] as f64).sum();
        assert!((cb / ca - 1.0).abs() < 0.01, "channel {c}: {cb} vs {ca}");
    }
}
