//! What each directive does to the description: transforms, materials, lights, media, instances,
//! includes, spectra and meshes.

use cherenkov_scene::*;
use std::path::{Path, PathBuf};

fn scene(src: &str) -> Scene {
    parse_str(src, "test.pbrt", Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() < 1e-9)
}

/// A fresh directory for files a test writes.
fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cherenkov-scene-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn mirrored_look_at_camera_and_shape_transforms() {
    let s = scene(
        "Scale -1 1 1\nLookAt 0 0 -5  0 0 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n\
         Translate 1 2 3\nRotate 90 0 0 1\nScale 2 2 2\nShape \"sphere\"\n",
    );
    let cam = &s.camera.transform;
    assert!(close(cam.point([0.0; 3]), [0.0, 0.0, -5.0]));
    assert!(close(cam.vector([0.0, 0.0, 1.0]), [0.0, 0.0, 1.0]));
    // LookAt's right vector is world +x; the mirror before it turns camera +x into world -x (pbrt semantics).
    assert!(close(cam.vector([1.0, 0.0, 0.0]), [-1.0, 0.0, 0.0]));
    assert!(cam.swaps_handedness());
    let t = &s.shapes[0].transform;
    assert!(close(t.point([1.0, 0.0, 0.0]), [1.0, 4.0, 3.0]));
    assert!(!t.swaps_handedness());
}

#[test]
fn transform_blocks_named_systems_and_reverse_orientation() {
    let s = scene(
        "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"perspective\"\nWorldBegin\n\
         AttributeBegin\nTranslate 5 0 0\nCoordinateSystem \"five\"\nReverseOrientation\nShape \"disk\"\nAttributeEnd\n\
         Shape \"disk\"\n\
         TransformBegin\nTranslate 0 7 0\nTransformEnd\nShape \"disk\"\n\
         CoordSysTransform \"five\"\nShape \"disk\"\n\
         Translate 0 0 9\nCoordSysTransform \"camera\"\nShape \"disk\"\n\
         Transform [ 1 0 0 0  0 1 0 0  0 0 1 0  3 4 5 1 ]\nShape \"disk\"\n\
         Identity\nConcatTransform [ 2 0 0 0  0 2 0 0  0 0 2 0  0 0 0 1 ]\nShape \"disk\"\n",
    );
    let o = |i: usize| s.shapes[i].transform.point([1.0, 0.0, 0.0]);
    assert!(close(o(0), [6.0, 0.0, 0.0]) && s.shapes[0].reverse_orientation);
    assert!(close(o(1), [1.0, 0.0, 0.0]) && !s.shapes[1].reverse_orientation);
    assert!(close(o(2), [1.0, 0.0, 0.0]));
    assert!(close(o(3), [6.0, 0.0, 0.0]));
    assert!(close(o(4), [1.0, 0.0, 0.0]));
    assert!(close(o(5), [4.0, 4.0, 5.0]));
    assert!(close(o(6), [2.0, 0.0, 0.0]));
}

#[test]
fn default_and_named_and_interface_materials() {
    let s = scene(
        "WorldBegin\nShape \"sphere\"\nShape \"sphere\"\n\
         MakeNamedMaterial \"gold\" \"string type\" \"conductor\" \"spectrum eta\" \"metal-Au-eta\" \"spectrum k\" \"metal-Au-k\" \"float roughness\" 0.2\n\
         Material \"metal\"\nShape \"sphere\"\nNamedMaterial \"gold\"\nShape \"sphere\"\n\
         Material \"\"\nShape \"sphere\"\nMaterial \"none\"\nShape \"sphere\"\nMaterial \"interface\"\nShape \"sphere\"\n",
    );
    let kind = |i: usize| &s.materials[s.shapes[i].material as usize].kind;
    assert_eq!(
        s.shapes[0].material, s.shapes[1].material,
        "one default material"
    );
    assert_eq!(
        kind(0),
        &MaterialKind::Diffuse {
            reflectance: SpectrumTex::Value(SpectrumDesc::Constant(0.5))
        }
    );
    let MaterialKind::Conductor {
        eta,
        k,
        reflectance,
        roughness,
    } = kind(2)
    else {
        panic!("{:?}", kind(2))
    };
    assert_eq!(
        eta,
        &SpectrumTex::Value(SpectrumDesc::Named("metal-Cu-eta".into()))
    );
    assert_eq!(
        k,
        &SpectrumTex::Value(SpectrumDesc::Named("metal-Cu-k".into()))
    );
    assert_eq!(
        (reflectance, &roughness.u, roughness.remap),
        (&None, &FloatTex::Value(0.01), true)
    );
    let MaterialKind::Conductor { eta, roughness, .. } = kind(3) else {
        panic!()
    };
    assert_eq!(
        eta,
        &SpectrumTex::Value(SpectrumDesc::Named("metal-Au-eta".into()))
    );
    assert_eq!(
        (&roughness.u, &roughness.v),
        (&FloatTex::Value(0.2), &FloatTex::Value(0.2))
    );
    assert_eq!(s.materials[s.shapes[3].material as usize].name, "gold");
    for i in 4..7 {
        assert_eq!(kind(i), &MaterialKind::Interface);
    }
}

#[test]
fn v3_and_v4_material_names_map_to_one_vocabulary() {
    let s = scene(
        "WorldBegin\n\
         Material \"glass\" \"float index\" 1.33 \"float uroughness\" 0.1 \"float vroughness\" 0.1 \"bool remaproughness\" false\nShape \"sphere\"\n\
         Material \"dielectric\" \"float eta\" 1.33 \"float roughness\" 0.1 \"bool remaproughness\" false\nShape \"sphere\"\n\
         Material \"matte\" \"rgb Kd\" [0.1 0.2 0.3]\nShape \"sphere\"\n\
         Material \"diffuse\" \"rgb reflectance\" [0.1 0.2 0.3]\nShape \"sphere\"\n\
         Material \"mirror\"\nShape \"sphere\"\nMaterial \"plastic\"\nShape \"sphere\"\nMaterial \"substrate\"\nShape \"sphere\"\n\
         Material \"uber\"\nShape \"sphere\"\nMaterial \"translucent\"\nShape \"sphere\"\nMaterial \"coateddiffuse\"\nShape \"sphere\"\n\
         Material \"thindielectric\"\nShape \"sphere\"\nMaterial \"diffusetransmission\"\nShape \"sphere\"\n\
         MakeNamedMaterial \"a\" \"string type\" \"diffuse\"\nMakeNamedMaterial \"b\" \"string type\" \"mirror\"\n\
         Material \"mix\" \"string materials\" [\"a\" \"b\"] \"float amount\" 0.3\nShape \"sphere\"\n\
         Material \"mix\" \"string namedmaterial1\" \"a\" \"string namedmaterial2\" \"b\" \"float amount\" 0.3\nShape \"sphere\"\n",
    );
    let kind = |i: usize| s.materials[s.shapes[i].material as usize].kind.clone();
    assert_eq!(kind(0), kind(1));
    let MaterialKind::Dielectric { eta, roughness } = kind(0) else {
        panic!()
    };
    assert_eq!(eta, SpectrumDesc::Constant(1.33));
    assert_eq!(
        (roughness.u, roughness.v, roughness.remap),
        (FloatTex::Value(0.1), FloatTex::Value(0.1), false)
    );
    assert_eq!(kind(2), kind(3));
    assert_eq!(
        kind(4),
        MaterialKind::Mirror {
            reflectance: SpectrumTex::Value(SpectrumDesc::Constant(0.9))
        }
    );
    assert!(matches!(kind(5), MaterialKind::Plastic { .. }));
    assert!(matches!(kind(6), MaterialKind::Substrate { .. }));
    assert!(matches!(kind(7), MaterialKind::Uber { .. }));
    assert!(matches!(kind(8), MaterialKind::Translucent { .. }));
    assert!(matches!(kind(9), MaterialKind::CoatedDiffuse { .. }));
    assert!(matches!(kind(10), MaterialKind::ThinDielectric { .. }));
    assert!(matches!(kind(11), MaterialKind::DiffuseTransmission { .. }));
    assert_eq!(kind(12), kind(13));
    let MaterialKind::Mix { materials, amount } = kind(12) else {
        panic!()
    };
    assert_eq!(s.materials[materials[0] as usize].name, "a");
    assert_eq!(s.materials[materials[1] as usize].name, "b");
    assert_eq!(amount, FloatTex::Value(0.3));
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn textures_are_referenced_by_index() {
    let s = scene(
        "WorldBegin\nTexture \"c\" \"spectrum\" \"checkerboard\" \"float uscale\" 8 \"rgb tex1\" [1 0 0]\n\
         Texture \"r\" \"float\" \"constant\" \"float value\" 0.2\n\
         Texture \"s\" \"color\" \"scale\" \"texture tex1\" \"c\" \"rgb tex2\" [0.5 0.5 0.5]\n\
         Material \"coateddiffuse\" \"texture reflectance\" \"s\" \"texture roughness\" \"r\" \"texture displacement\" \"r\"\n\
         Shape \"sphere\"\n",
    );
    assert_eq!(s.textures.len(), 3);
    assert_eq!(
        s.textures[0].mapping,
        TextureMapping::Uv {
            su: 8.0,
            sv: 1.0,
            du: 0.0,
            dv: 0.0
        }
    );
    assert_eq!(s.textures[1].value, TextureValue::Float);
    assert_eq!(
        s.textures[2].kind,
        TextureKind::Scale {
            tex: SpectrumTex::Texture(0),
            scale: SpectrumTex::Value(SpectrumDesc::Rgb([0.5; 3]))
        }
    );
    let m = &s.materials[s.shapes[0].material as usize];
    let MaterialKind::CoatedDiffuse {
        reflectance,
        roughness,
        ..
    } = &m.kind
    else {
        panic!()
    };
    assert_eq!(reflectance, &SpectrumTex::Texture(2));
    assert_eq!(roughness.u, FloatTex::Texture(1));
    assert_eq!(m.bump, Some(FloatTex::Texture(1)));
}

#[test]
fn area_lights_attach_to_shapes_in_their_block() {
    let s = scene(
        "WorldBegin\nAttributeBegin\nAreaLightSource \"diffuse\" \"blackbody L\" [ 4000 3 ] \"float scale\" 2\n\
         Shape \"sphere\"\nShape \"disk\"\nAttributeEnd\nShape \"sphere\"\n\
         AttributeBegin\nAreaLightSource \"cherenkov\" \"string particle\" \"electron\" \"float energy\" [ 1.5 ]\n\
         Shape \"cylinder\"\nAttributeEnd\n",
    );
    let want = AreaLightDesc::Diffuse {
        l: SpectrumDesc::Blackbody { kelvin: 4000.0 },
        two_sided: false,
        scale: 6.0,
        power: None,
    };
    assert_eq!(s.shapes[0].area_light.as_ref(), Some(&want));
    assert_eq!(s.shapes[1].area_light.as_ref(), Some(&want));
    assert_eq!(s.shapes[2].area_light, None);
    let Some(AreaLightDesc::Cherenkov(p)) = &s.shapes[3].area_light else {
        panic!()
    };
    assert_eq!(p.particle.name(), "electron");
    assert_eq!(p.kinetic_energy_mev, 1.5);
}

#[test]
fn lights_of_every_kind() {
    let s = scene(
        "WorldBegin\nTranslate 0 1 0\nLightSource \"point\" \"point3 from\" [1 2 3] \"rgb I\" [1 1 1] \"float power\" 10\n\
         LightSource \"spot\" \"point from\" [0 0 0] \"point to\" [0 -1 0] \"float coneangle\" 20\n\
         LightSource \"distant\" \"point3 to\" [0 -1 0] \"blackbody L\" 5500\n\
         LightSource \"infinite\" \"string filename\" \"sky.exr\"\n\
         LightSource \"cherenkov\" \"string particle\" \"muon\" \"float energy\" [ 300 ] \"integer particles\" [ 10 ]\n",
    );
    assert_eq!(s.lights.len(), 5);
    assert!(close(
        s.lights[0].transform.point([0.0; 3]),
        [0.0, 1.0, 0.0]
    ));
    assert_eq!(
        s.lights[0].kind,
        LightKind::Point {
            from: [1.0, 2.0, 3.0],
            intensity: SpectrumDesc::Rgb([1.0; 3]),
            scale: 1.0,
            power: Some(10.0)
        }
    );
    assert!(
        matches!(s.lights[1].kind, LightKind::Spot { cone_angle, cone_delta, .. } if cone_angle == 20.0 && cone_delta == 5.0)
    );
    assert!(
        matches!(&s.lights[2].kind, LightKind::Distant { radiance: SpectrumDesc::Blackbody { kelvin }, .. } if *kelvin == 5500.0)
    );
    let LightKind::Infinite {
        filename,
        equal_area,
        radiance,
        ..
    } = &s.lights[3].kind
    else {
        panic!()
    };
    assert_eq!(
        (filename.as_deref(), *equal_area, radiance),
        (Some(Path::new("./sky.exr")), true, &None)
    );
    let LightKind::Cherenkov(p) = &s.lights[4].kind else {
        panic!()
    };
    assert_eq!((p.particle.name(), p.particles), ("muon", 10));
    // The missing environment image is reported.
    assert!(s.warnings.iter().any(|w| w.message.contains("sky.exr")));
}

#[test]
fn media_instances_and_attributes() {
    let s = scene(
        "MakeNamedMedium \"fog\" \"string type\" \"homogeneous\" \"rgb sigma_s\" [1 1 1]\nMediumInterface \"\" \"fog\"\n\
         Camera \"perspective\"\nWorldBegin\n\
         Attribute \"shape\" \"float radius\" 0.25\n\
         AttributeBegin\nMediumInterface \"fog\" \"\"\nShape \"sphere\"\nAttributeEnd\nShape \"sphere\" \"float radius\" 2\n\
         ObjectBegin \"ball\"\nTranslate 1 0 0\nShape \"sphere\"\nObjectEnd\n\
         Translate 0 5 0\nObjectInstance \"ball\"\nObjectInstance \"ball\"\n",
    );
    assert_eq!(s.media.len(), 1);
    assert_eq!(
        s.media[0].params.get("sigma_s").map(|p| p.ty.as_str()),
        Some("rgb")
    );
    assert_eq!(s.camera_medium, Some(0));
    assert_eq!(s.shapes[0].medium_interface, Some((Some(0), None)));
    assert_eq!(
        s.shapes[0].kind,
        ShapeKind::Sphere {
            radius: 0.25,
            zmin: -0.25,
            zmax: 0.25,
            phimax: 360.0
        }
    );
    assert!(matches!(s.shapes[1].kind, ShapeKind::Sphere { radius, .. } if radius == 2.0));
    assert_eq!(s.shapes.len(), 2);
    assert_eq!(s.objects.len(), 1);
    assert!(close(
        s.objects[0].shapes[0].transform.point([0.0; 3]),
        [1.0, 0.0, 0.0]
    ));
    assert_eq!(s.instances.len(), 2);
    assert!(close(
        s.instances[0].transform.point([0.0; 3]),
        [0.0, 5.0, 0.0]
    ));
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn settings_map_v3_and_v4_names() {
    let v3 = scene(
        "Sampler \"stratified\" \"integer xsamples\" 3 \"integer ysamples\" 5\nPixelFilter \"gaussian\" \"float xwidth\" 2 \"float ywidth\" 2\n\
         Film \"image\" \"integer xresolution\" 10 \"integer yresolution\" 20 \"float cropwindow\" [0.25 0.75 0 0.5]\n\
         Integrator \"sppm\" \"integer photonsperiteration\" 100\nWorldBegin\n",
    );
    assert_eq!(v3.sampler.pixel_samples, 15);
    assert_eq!(v3.filter.radius, [2.0, 2.0]);
    assert_eq!(v3.film.crop_window, [0.25, 0.75, 0.0, 0.5]);
    assert_eq!(
        (
            v3.integrator.max_depth,
            v3.integrator.params.int("photonsperiteration")
        ),
        (5, Some(100))
    );
    let v4 = scene(
        "Sampler \"zsobol\" \"integer pixelsamples\" 15\nPixelFilter \"gaussian\" \"float xradius\" 2 \"float yradius\" 2\n\
         Film \"spectral\" \"integer xresolution\" 10 \"integer yresolution\" 20 \"float cropwindow\" [0.25 0.75 0 0.5]\n\
         Option \"integer seed\" 9\nIntegrator \"volpath\" \"integer maxdepth\" 3\nWorldBegin\n",
    );
    assert_eq!((v4.sampler.pixel_samples, v4.sampler.seed), (15, Some(9)));
    assert_eq!(v4.filter, v3.filter);
    assert_eq!(
        (
            v4.film.x_resolution,
            v4.film.y_resolution,
            v4.film.crop_window
        ),
        (10, 20, v3.film.crop_window)
    );
    assert_eq!(v4.integrator.max_depth, 3);
    let d = scene("WorldBegin\n");
    assert_eq!(d.film.crop_window, [0.0, 1.0, 0.0, 1.0]);
    assert_eq!(d.integrator.max_depth, 5);
}

#[test]
fn spectra_inline_from_file_by_name_and_constant() {
    let dir = tmpdir("spd");
    std::fs::create_dir_all(dir.join("sub/spectra")).unwrap();
    std::fs::write(
        dir.join("sub/spectra/n.spd"),
        "# n of something\n400 1.40\n700 1.38\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("sub/part.pbrt"),
        "Material \"dielectric\" \"spectrum eta\" \"spectra/n.spd\"\nShape \"sphere\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("main.pbrt"),
        "WorldBegin\nInclude \"sub/part.pbrt\"\n\
         Material \"dielectric\" \"spectrum eta\" [ 700 1.33 400 1.34 ]\nShape \"sphere\"\n\
         Material \"dielectric\" \"spectrum eta\" \"heavy-water\"\nShape \"sphere\"\n\
         Material \"dielectric\" \"float eta\" 1.5\nShape \"sphere\"\n",
    )
    .unwrap();
    let s = parse_file(&dir.join("main.pbrt")).unwrap();
    let eta = |i: usize| match &s.materials[s.shapes[i].material as usize].kind {
        MaterialKind::Dielectric { eta, .. } => eta.clone(),
        k => panic!("{k:?}"),
    };
    assert_eq!(
        eta(0),
        SpectrumDesc::Sampled(vec![(400.0, 1.40), (700.0, 1.38)])
    );
    assert_eq!(
        eta(1),
        SpectrumDesc::Sampled(vec![(400.0, 1.34), (700.0, 1.33)])
    );
    assert_eq!(eta(2), SpectrumDesc::Named("heavy-water".into()));
    assert_eq!(eta(3), SpectrumDesc::Constant(1.5));
    assert!(s.shapes[0].loc.file.ends_with("part.pbrt"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn meshes_of_every_kind() {
    let dir = tmpdir("mesh");
    std::fs::create_dir_all(dir.join("m")).unwrap();
    std::fs::write(
        dir.join("m/quad.ply"),
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("m/tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 4/4 3/3\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("main.pbrt"),
        "WorldBegin\nShape \"plymesh\" \"string filename\" \"m/quad.ply\"\nShape \"plymesh\" \"string filename\" \"m/quad.ply\"\n\
         Shape \"objmesh\" \"string filename\" \"m/tri.obj\"\n\
         Shape \"bilinearmesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0 1 1 0]\n\
         Shape \"loopsubdiv\" \"integer levels\" 1 \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]\n\
         Shape \"trianglemesh\" \"point3 P\" [0 0 0 1 0 0 0 1 0]\n",
    )
    .unwrap();
    let s = parse_file(&dir.join("main.pbrt")).unwrap();
    let mesh = |i: usize| match &s.shapes[i].kind {
        ShapeKind::Mesh(m) => m.clone(),
        k => panic!("{k:?}"),
    };
    assert_eq!(mesh(0).indices, vec![0, 1, 2, 0, 2, 3]);
    assert!(
        std::sync::Arc::ptr_eq(&mesh(0), &mesh(1)),
        "the same file is read once"
    );
    assert_eq!(mesh(2).indices.len(), 6);
    assert_eq!(mesh(2).uvs.as_ref().map(Vec::len), Some(4));
    assert_eq!(mesh(3).indices, vec![0, 1, 3, 0, 3, 2]);
    assert_eq!((mesh(4).indices.len(), mesh(4).positions.len()), (12, 6));
    assert_eq!(mesh(5).indices, vec![0, 1, 2]);
    assert_eq!(s.triangle_count(), 2 + 2 + 2 + 2 + 4 + 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn include_and_import_resolve_relative_to_the_including_file() {
    let dir = tmpdir("inc");
    std::fs::create_dir_all(dir.join("a/b")).unwrap();
    std::fs::write(
        dir.join("a/one.pbrt"),
        "Import \"b/two.pbrt\"\nShape \"sphere\"\n",
    )
    .unwrap();
    std::fs::write(dir.join("a/b/two.pbrt"), "Shape \"disk\"\n").unwrap();
    std::fs::write(
        dir.join("main.pbrt"),
        "WorldBegin\nInclude \"a/one.pbrt\"\nInclude \"a/one.pbrt\"\n",
    )
    .unwrap();
    let s = parse_file(&dir.join("main.pbrt")).unwrap();
    assert_eq!(s.shapes.len(), 4);
    assert!(s.shapes[0].loc.file.ends_with("two.pbrt"));
    assert_eq!((s.shapes[0].loc.line, s.shapes[0].loc.col), (1, 1));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn v3_light_scales_fold_into_the_scale() {
    let s = scene(
        "WorldBegin\nLightSource \"infinite\" \"string mapname\" \"sky.exr\" \"rgb L\" [2 2 2] \"rgb scale\" [3 3 3]\n\
         LightSource \"point\" \"blackbody I\" [ 3000 5 ] \"float scale\" 2\n",
    );
    assert!(
        matches!(s.lights[0].kind, LightKind::Infinite { scale, equal_area: false, .. } if scale == 6.0)
    );
    assert!(matches!(s.lights[1].kind, LightKind::Point { scale, .. } if scale == 10.0));
}
