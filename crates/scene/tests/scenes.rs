//! Every shipped scene parses without errors or warnings and with the expected counts; the pbrt-v3 and
//! pbrt-v4 versions of a scene give equal descriptions.

use cherenkov_scene::*;
use std::path::{Path, PathBuf};

fn data(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(p)
}

fn parse(p: &str) -> Scene {
    parse_file(&data(p)).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// (shapes, triangles, materials, textures, lights, shapes with an area light)
type Counts = (usize, usize, usize, usize, usize, usize);

fn counts(s: &Scene) -> Counts {
    let area = s.shapes.iter().filter(|x| x.area_light.is_some()).count();
    (
        s.shapes.len(),
        s.triangle_count(),
        s.materials.len(),
        s.textures.len(),
        s.lights.len(),
        area,
    )
}

#[test]
fn shipped_scenes_parse_with_expected_counts() {
    let expected: &[(&str, Counts)] = &[
        ("cornell-box/cornell-path-256.pbrt", (8, 36, 8, 0, 0, 1)),
        (
            "cornell-box/cornell-glass-path-256.pbrt",
            (9, 36, 9, 0, 0, 1),
        ),
        ("cornell-box/cornell-sppm-512.pbrt", (8, 36, 8, 0, 0, 1)),
        ("cornell-box/scene-lightdam-orig.pbrt", (8, 36, 8, 0, 0, 1)),
        ("cornell-box/v4/cornell-path-256.pbrt", (8, 36, 8, 0, 0, 1)),
        (
            "cornell-box/v4/cornell-glass-sppm-256.pbrt",
            (9, 36, 9, 0, 0, 1),
        ),
        ("veach-mis/veach-mis-path-256.pbrt", (9, 52, 6, 0, 0, 3)),
        ("veach-mis/scene-slongle-0603db1.pbrt", (9, 52, 6, 0, 0, 3)),
        ("veach-mis/v4/veach-mis-path-256.pbrt", (9, 52, 6, 0, 0, 3)),
        (
            "volumetric-caustic/caustic-nomedium-path-256.pbrt",
            (7, 12, 7, 0, 0, 1),
        ),
        (
            "volumetric-caustic/v4/caustic-nomedium-sppm-256.pbrt",
            (7, 12, 7, 0, 0, 1),
        ),
        ("volumetric-caustic/scene-v4.pbrt", (8, 14, 8, 0, 0, 1)),
        (
            "classroom/classroom-path-256.pbrt",
            (79, 103832, 44, 3, 2, 0),
        ),
        ("coffee/coffee-path-256.pbrt", (23, 235271, 8, 0, 0, 3)),
    ];
    for (file, want) in expected {
        let s = parse(file);
        assert_eq!(counts(&s), *want, "{file}");
        assert!(s.warnings.is_empty(), "{file}: {:?}", s.warnings);
    }
}

#[test]
fn every_scene_file_parses() {
    let mut n = 0;
    for dir in [
        "cornell-box",
        "cornell-box/v4",
        "veach-mis",
        "veach-mis/v4",
        "volumetric-caustic",
        "volumetric-caustic/v4",
        "classroom",
        "coffee",
        "cornell-fog",
        "cornell-medium-glass",
    ] {
        for e in std::fs::read_dir(data(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "pbrt") {
                let s = parse_file(&p).unwrap_or_else(|e| panic!("{e}"));
                assert!(!s.shapes.is_empty(), "{}", p.display());
                n += 1;
            }
        }
    }
    assert!(n >= 40, "{n} files");
}

#[test]
fn cornell_box_contents() {
    let s = parse("cornell-box/cornell-path-256.pbrt");
    // Camera at (0, 1, 6.8) looking down -z (the inverse of the Transform before Camera).
    let eye = s.camera.transform.point([0.0, 0.0, 0.0]);
    let fwd = s.camera.transform.vector([0.0, 0.0, 1.0]);
    for (a, b) in eye.iter().zip([0.0, 1.0, 6.8]) {
        assert!((a - b).abs() < 1e-9, "{eye:?}");
    }
    assert!((fwd[2] + 1.0).abs() < 1e-9, "{fwd:?}");
    assert_eq!(s.camera.kind, CameraKind::Perspective { fov: 19.5 });
    assert_eq!((s.film.x_resolution, s.film.y_resolution), (256, 256));
    assert_eq!(s.film.crop_window, [0.0, 1.0, 0.0, 1.0]);
    assert_eq!(s.film.filename.as_deref(), Some("cornell-path-256.exr"));
    assert_eq!(
        (s.sampler.name.as_str(), s.sampler.pixel_samples),
        ("sobol", 64)
    );
    assert_eq!(
        s.filter,
        FilterDesc {
            kind: FilterKind::Triangle,
            radius: [1.0, 1.0]
        }
    );
    assert_eq!(
        (s.integrator.name.as_str(), s.integrator.max_depth),
        ("path", 5)
    );
    let left = &s.materials[s.shapes[4].material as usize];
    assert_eq!(left.name, "LeftWall");
    assert_eq!(
        left.kind,
        MaterialKind::Diffuse {
            reflectance: SpectrumTex::Value(SpectrumDesc::Rgb([0.63, 0.065, 0.05]))
        }
    );
    let light = s.shapes.iter().find(|x| x.area_light.is_some()).unwrap();
    assert_eq!(
        light.area_light,
        Some(AreaLightDesc::Diffuse {
            l: SpectrumDesc::Rgb([17.0, 12.0, 4.0]),
            two_sided: false,
            scale: 1.0,
            power: None
        })
    );
    let ShapeKind::Mesh(m) = &light.kind else {
        panic!("light is a mesh")
    };
    assert_eq!(m.indices, vec![0, 1, 2, 0, 2, 3]);
    assert_eq!(m.uvs.as_ref().map(Vec::len), Some(4));
    assert_eq!(m.normals.as_ref().map(Vec::len), Some(4));
    assert!(s
        .shapes
        .iter()
        .all(|x| x.transform == Transform::IDENTITY && !x.reverse_orientation));

    let g = parse("cornell-box/cornell-glass-path-256.pbrt");
    let sphere = g
        .shapes
        .iter()
        .find(|x| matches!(x.kind, ShapeKind::Sphere { .. }))
        .unwrap();
    assert_eq!(
        sphere.kind,
        ShapeKind::Sphere {
            radius: 0.3,
            zmin: -0.3,
            zmax: 0.3,
            phimax: 360.0
        }
    );
    assert_eq!(sphere.transform.point([0.0; 3]), [-0.45, 0.3, 0.5]);
    assert!(matches!(
        &g.materials[sphere.material as usize].kind,
        MaterialKind::Dielectric { eta: SpectrumDesc::Constant(e), .. } if *e == 1.5
    ));
}

#[test]
fn classroom_and_coffee_contents() {
    let c = parse("classroom/classroom-path-256.pbrt");
    let env = c.lights.iter().find_map(|l| match &l.kind {
        LightKind::Infinite {
            filename,
            equal_area,
            ..
        } => Some((filename.clone(), *equal_area)),
        _ => None,
    });
    let (file, equal_area) = env.expect("an infinite light");
    assert!(file.unwrap().ends_with("textures/Skydome.pfm"));
    assert!(!equal_area);
    assert!(c
        .lights
        .iter()
        .any(|l| matches!(l.kind, LightKind::Distant { .. })));
    assert!(c.textures.iter().any(|t| matches!(&t.kind, TextureKind::ImageMap { filename, srgb: true, .. } if filename.is_file())));
    assert!(c
        .materials
        .iter()
        .any(|m| matches!(m.kind, MaterialKind::Substrate { .. })));
    assert!(c
        .materials
        .iter()
        .any(|m| matches!(m.kind, MaterialKind::Conductor { .. })));

    let k = parse("coffee/coffee-path-256.pbrt");
    assert!(k
        .materials
        .iter()
        .any(|m| matches!(m.kind, MaterialKind::Mirror { .. })));
    assert!(k
        .materials
        .iter()
        .any(|m| matches!(m.kind, MaterialKind::Dielectric { .. })));
    // Every coffee shape is a PLY mesh.
    let meshes: Vec<_> = k
        .shapes
        .iter()
        .filter_map(|s| match &s.kind {
            ShapeKind::Mesh(m) => Some(m.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(meshes.len(), 23);
}

fn strip_loc(l: &mut Loc) {
    *l = Loc::default();
}

fn strip_params(p: &mut ParamList) {
    p.0.iter_mut().for_each(|q| strip_loc(&mut q.loc));
}

/// The description without source locations, which differ between two files by construction.
fn normalised(mut s: Scene) -> Scene {
    strip_loc(&mut s.camera.loc);
    strip_loc(&mut s.film.loc);
    strip_loc(&mut s.integrator.loc);
    strip_params(&mut s.integrator.params);
    s.shapes.iter_mut().for_each(|x| strip_loc(&mut x.loc));
    s.materials.iter_mut().for_each(|x| strip_loc(&mut x.loc));
    s.textures.iter_mut().for_each(|x| strip_loc(&mut x.loc));
    s.lights.iter_mut().for_each(|x| strip_loc(&mut x.loc));
    s.media.iter_mut().for_each(|x| {
        strip_loc(&mut x.loc);
        strip_params(&mut x.params);
    });
    s.instances.iter_mut().for_each(|x| strip_loc(&mut x.loc));
    s
}

#[test]
fn pbrt_v3_and_v4_versions_give_equal_descriptions() {
    for (v3, v4) in [
        (
            "cornell-box/cornell-path-256.pbrt",
            "cornell-box/v4/cornell-path-256.pbrt",
        ),
        (
            "cornell-box/cornell-glass-path-256.pbrt",
            "cornell-box/v4/cornell-glass-path-256.pbrt",
        ),
        (
            "veach-mis/veach-mis-path-256.pbrt",
            "veach-mis/v4/veach-mis-path-256.pbrt",
        ),
        (
            "volumetric-caustic/caustic-nomedium-path-256.pbrt",
            "volumetric-caustic/v4/caustic-nomedium-path-256.pbrt",
        ),
    ] {
        let (a, b) = (normalised(parse(v3)), normalised(parse(v4)));
        assert_eq!(a.shapes, b.shapes, "{v3} vs {v4}: shapes");
        assert_eq!(a.materials, b.materials, "{v3} vs {v4}: materials");
        assert_eq!(a, b, "{v3} vs {v4}");
    }
}
