//! `RenderSettings::from_scene` reads a scene's own settings and applies overrides over them, and
//! `render(scene, settings)` gives the image the integrators give when driven directly.

mod common;
use cherenkov_render::settings::{render, IntegratorSettings, Overrides, RenderSettings};
use common::*;
use std::path::Path;

const SCENE: &str = r#"
Integrator "sppm" "integer maxdepth" [ 3 ] "integer iterations" [ 3 ] "integer photonsperiteration" [ 2000 ]
    "float radius" [ 0.2 ]
Sampler "independent" "integer pixelsamples" [ 4 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 6 ]
LookAt 0 0 3  0 0 0  0 1 0
Camera "perspective" "float fov" [ 45 ]
WorldBegin
LightSource "point" "point3 from" [ 0 1 2 ] "rgb I" [ 2 2 2 ]
Material "diffuse" "rgb reflectance" [ 0.5 0.5 0.5 ]
Shape "sphere" "float radius" [ 1 ]
"#;

#[test]
fn the_scene_s_settings_are_read_and_overrides_win() {
    let desc = scene_from_str(SCENE, Path::new("."));
    let s = RenderSettings::from_scene(&desc, &Overrides::default()).unwrap();
    let IntegratorSettings::Sppm(sppm) = &s.integrator else {
        panic!("the scene asks for SPPM: {:?}", s.integrator)
    };
    assert_eq!(
        (
            sppm.iterations,
            sppm.photons_per_iteration,
            sppm.radius,
            sppm.max_depth,
            sppm.seed
        ),
        (3, 2000, Some(0.2), 3, 0)
    );
    let o = Overrides {
        integrator: Some("path".into()),
        spp: Some(9),
        max_depth: Some(5),
        seed: Some(11),
        ..Default::default()
    };
    let s = RenderSettings::from_scene(&desc, &o).unwrap();
    let IntegratorSettings::Path(p) = &s.integrator else {
        panic!("overridden to the path tracer: {:?}", s.integrator)
    };
    assert_eq!((p.spp, p.max_depth, p.seed), (9, 5, 11));
    let bad = Overrides {
        integrator: Some("photon".into()),
        ..Default::default()
    };
    assert!(RenderSettings::from_scene(&desc, &bad).is_err());
}

#[test]
fn render_gives_the_integrators_own_images() {
    let desc = scene_from_str(SCENE, Path::new("."));
    let scene = build(&desc);
    let s = RenderSettings::from_scene(&desc, &Overrides::default()).unwrap();
    let IntegratorSettings::Sppm(sppm_s) = &s.integrator else {
        unreachable!()
    };
    let (film, _) = render(&scene, &s, &|_| {}, &|| false).unwrap();
    assert_eq!(film.image(0.0).pixels, sppm(&scene, sppm_s).pixels);

    let o = Overrides {
        integrator: Some("path".into()),
        threads: Some(1),
        ..Default::default()
    };
    let s = RenderSettings::from_scene(&desc, &o).unwrap();
    let (film, _) = render(&scene, &s, &|_| {}, &|| false).unwrap();
    let direct = path(&scene, 4, 3, 0);
    assert_eq!(film.image(0.0).pixels, direct.pixels);
    assert!(
        direct.pixels.iter().any(|p| p[0] > 0.0),
        "the sphere is lit"
    );
}

#[test]
fn a_stop_request_ends_a_path_traced_render_after_the_pass_under_way() {
    use cherenkov_render::settings::{RenderProgress, RenderStats};
    use std::sync::atomic::{AtomicU32, Ordering};
    let desc = scene_from_str(SCENE, Path::new("."));
    let scene = build(&desc);
    let o = Overrides {
        integrator: Some("path".into()),
        spp: Some(1 << 20),
        ..Default::default()
    };
    let s = RenderSettings::from_scene(&desc, &o).unwrap();
    // The caller asks to stop once the first pass is reported (as the Python module on Ctrl-C).
    let passes = AtomicU32::new(0);
    let progress = |p: RenderProgress| {
        if let RenderProgress::Path(_) = p {
            passes.fetch_add(1, Ordering::Relaxed);
        }
    };
    let (_, stats) = render(&scene, &s, &progress, &|| {
        passes.load(Ordering::Relaxed) > 0
    })
    .unwrap();
    let RenderStats::Path { spp_done, .. } = stats else {
        unreachable!()
    };
    assert_eq!(passes.load(Ordering::Relaxed), 1);
    assert!(spp_done > 0 && spp_done < 1 << 20, "{spp_done} spp");
}

#[test]
fn the_cherenkov_estimator_is_read_from_the_scene_and_the_flag_wins() {
    use cherenkov_render::integrator::sppm::CherenkovEstimator;
    let estimator = |text: &str, o: &Overrides| {
        let desc = scene_from_str(text, Path::new("."));
        match RenderSettings::from_scene(&desc, o).map(|s| s.integrator) {
            Ok(IntegratorSettings::Sppm(s)) => Ok(s.cherenkov),
            Ok(other) => panic!("{other:?}"),
            Err(e) => Err(e),
        }
    };
    let none = Overrides::default();
    assert_eq!(estimator(SCENE, &none), Ok(CherenkovEstimator::Photons));
    let both = SCENE.replace(
        "\"float radius\" [ 0.2 ]",
        "\"float radius\" [ 0.2 ] \"string cherenkovestimator\" \"both\"",
    );
    assert_eq!(estimator(&both, &none), Ok(CherenkovEstimator::Both));
    let flag = Overrides {
        cherenkov: Some(CherenkovEstimator::Connection),
        ..Default::default()
    };
    assert_eq!(estimator(&both, &flag), Ok(CherenkovEstimator::Connection));
    let bad = SCENE.replace(
        "\"float radius\" [ 0.2 ]",
        "\"float radius\" [ 0.2 ] \"string cherenkovestimator\" \"beams\"",
    );
    let e = estimator(&bad, &none).unwrap_err();
    assert!(
        e.starts_with("<test>:3:") && e.contains("beams") && e.contains("both"),
        "{e}"
    );
    assert_eq!(
        CherenkovEstimator::parse("photons").map(CherenkovEstimator::name),
        Ok("photons")
    );
}

#[test]
fn the_direct_view_switch_is_read_from_the_scene_and_the_flag_wins() {
    let direct = |text: &str, o: &Overrides| {
        let desc = scene_from_str(text, Path::new("."));
        RenderSettings::from_scene(&desc, o).map(|s| match s.integrator {
            IntegratorSettings::Sppm(s) => s.cherenkov_direct,
            IntegratorSettings::Path(s) => s.cherenkov_direct,
        })
    };
    let none = Overrides::default();
    assert_eq!(direct(SCENE, &none), Ok(true));
    let off = SCENE.replace(
        "\"float radius\" [ 0.2 ]",
        "\"float radius\" [ 0.2 ] \"string cherenkovdirect\" \"off\"",
    );
    assert_eq!(direct(&off, &none), Ok(false));
    let on = Overrides {
        cherenkov_direct: Some(true),
        ..Default::default()
    };
    assert_eq!(direct(&off, &on), Ok(true));
    let path = Overrides {
        integrator: Some("path".into()),
        ..Default::default()
    };
    assert_eq!(direct(&off, &path), Ok(false));
    let bad = SCENE.replace(
        "\"float radius\" [ 0.2 ]",
        "\"float radius\" [ 0.2 ] \"string cherenkovdirect\" \"maybe\"",
    );
    let e = direct(&bad, &none).unwrap_err();
    assert!(e.starts_with("<test>:3:") && e.contains("maybe"), "{e}");
    assert_eq!(cherenkov_render::settings::parse_on_off("off"), Ok(false));
}
