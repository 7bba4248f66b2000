//! The path tracer in time (docs/transient.md, "The path tracer in time"): the Cherenkov front's
//! arrival at a screen against the closed form, the sum over time bins against the steady-state
//! path-traced render, the time profile against SPPM's (a second estimator), and exact splits of
//! the samples, thread counts, resumes and merges.

mod common;

use cherenkov_film::{Film, TimeBins, TransientFilm};
use cherenkov_physics::constants::SPEED_OF_LIGHT_CM_PER_NS;
use cherenkov_physics::RefractiveIndex;
use cherenkov_render::integrator::sppm::{render_sppm_transient, TransientSetup};
use cherenkov_render::render::{render_path_samples, render_path_transient, PathSettings};
use cherenkov_render::scene::RenderScene;
use common::front::{bins, check_front_frames, BETA, ORTHO, STEEP_ETA, WATER};
use common::{lum, sppm_settings, with_threads};
use std::path::Path;

/// The front scene (common/front.rs) for the path tracer, seen by `camera` (inside the block).
fn scene_with(res: (u32, u32), eta: &str, camera: &str) -> (cherenkov_scene::Scene, RenderScene) {
    scene_plus(res, eta, camera, "")
}

/// [`scene_with`] plus the scene text `extra` (shapes).
fn scene_plus(
    res: (u32, u32),
    eta: &str,
    camera: &str,
    extra: &str,
) -> (cherenkov_scene::Scene, RenderScene) {
    common::front::front_scene("path", res, eta, camera, extra)
}

/// The front scene in water with the orthographic camera.
fn front_scene(res: (u32, u32)) -> (cherenkov_scene::Scene, RenderScene) {
    scene_with(res, WATER, ORTHO)
}

/// The largest difference between the cumulative fractions of two time profiles (light per bin).
fn cumulative_difference(a: &[f64], b: &[f64]) -> f64 {
    let (ta, tb): (f64, f64) = (a.iter().sum(), b.iter().sum());
    let (mut ca, mut cb, mut worst) = (0.0, 0.0, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        ca += x / ta;
        cb += y / tb;
        worst = worst.max((ca - cb).abs());
    }
    worst
}

/// The mean arrival time of a time profile over `bins` (each bin at its middle), ns.
fn mean_time(v: &[f64], bins: TimeBins) -> f64 {
    let total: f64 = v.iter().sum();
    v.iter()
        .enumerate()
        .map(|(k, x)| x * (bins.bin_start(k as u32) + 0.5 * bins.width_ns))
        .sum::<f64>()
        / total
}

fn path_settings(spp: u32, seed: u64, direct: bool) -> PathSettings {
    PathSettings {
        spp,
        max_depth: 1,
        seed,
        time_limit: None,
        cherenkov_direct: direct,
    }
}

/// A path-traced transient render of samples `range` of `s`.
fn render_pt(
    (desc, scene): (&cherenkov_scene::Scene, &RenderScene),
    s: &PathSettings,
    range: std::ops::Range<u32>,
    (bins, unwarped): (TimeBins, bool),
) -> (Film, TransientFilm) {
    let setup = TransientSetup::new(desc, scene, bins, unwarped);
    let mut film = Film::new(&scene.film);
    let mut tf = TransientFilm::new(film.bounds(), setup.bins);
    render_path_transient(
        scene,
        s,
        &setup,
        range,
        (&mut film, &mut tf),
        &|_| {},
        &|| false,
    )
    .unwrap();
    (film, tf)
}

/// Checks the path tracer's first arrival at five screen points of `scene` in `medium` against the
/// closed form (within one bin; nothing lit more than a bin before it); returns the worst offset in
/// bins, and that of the phase-index prediction.
fn check_front(
    desc: &cherenkov_scene::Scene,
    scene: &RenderScene,
    medium: &RefractiveIndex,
) -> (i64, i64) {
    let (film, tf) = render_pt(
        (desc, scene),
        &path_settings(16, 3, false),
        0..16,
        (bins(), true),
    );
    let frames: Vec<_> = (0..bins().count).map(|k| tf.frame(k, &film)).collect();
    check_front_frames(scene, medium, &frames)
}

#[test]
fn the_path_tracers_front_reaches_five_screen_points_at_the_analytic_time() {
    // Dispersive water: per wavelength the group index, 1.3 % above the phase index.
    let (desc, scene) = front_scene((48, 8));
    let (worst, _) = check_front(&desc, &scene, &RefractiveIndex::named("water").unwrap());
    eprintln!("water: worst first arrival {worst} bins off");
    // A steeply dispersive medium: the arrival follows the group index (1.93); the phase index's
    // prediction misses by more than a bin, so the test tells them apart.
    let (desc, scene) = scene_with((48, 8), STEEP_ETA, ORTHO);
    let steep =
        RefractiveIndex::tabulated(&[(360.0, 1.7f32 as f64), (830.0, 1.4f32 as f64)]).unwrap();
    let (worst, off) = check_front(&desc, &scene, &steep);
    eprintln!("steep medium: worst {worst} bins off; the phase index's prediction {off} bins off");
    assert!(off >= 2, "the phase index is only {off} bins off");
}

#[test]
fn the_path_tracers_sensor_time_adds_the_camera_leg_in_water() {
    // The camera sits in the water 0.5 m from the screen: the sensor time is the screen's time plus
    // 0.5 m x n_g / c (about 2.25 ns, 11 bins of 0.2 ns).
    let (desc, scene) = front_scene((48, 8));
    let s = path_settings(4, 3, false);
    let (film_u, tf_u) = render_pt((&desc, &scene), &s, 0..4, (bins(), true));
    let (film_s, tf_s) = render_pt((&desc, &scene), &s, 0..4, (bins(), false));
    let first = |tf: &TransientFilm, film: &Film, x: u32| {
        (0..tf.bins().count)
            .position(|k| lum(tf.frame(k, film).get(x, 4).unwrap()) > 0.0)
            .unwrap() as i64
    };
    let water = RefractiveIndex::named("water").unwrap();
    let c = SPEED_OF_LIGHT_CM_PER_NS / 100.0;
    let leg = 0.5 * water.group_index(450.0) / c / bins().width_ns;
    for x in [5u32, 15, 25] {
        let shift = first(&tf_s, &film_s, x) - first(&tf_u, &film_u, x);
        assert!(
            (shift as f64 - leg).abs() <= 1.5,
            "pixel {x}: the sensor time is {shift} bins after the screen's, expected {leg:.2}"
        );
    }
}

/// A pinhole camera in the water looking at the screen with the beam in view: the direct view of
/// the track and the light tracer both add light.
const PINHOLE: &str = r#"LookAt -0.6 0 0.6  0.3 0 0.6  0 1 0
Camera "perspective" "float fov" [ 60 ]"#;

/// The largest relative difference between the steady film's pixels and the sums of their bins
/// (asserting it below `bound`), and how many pixels are lit.
fn sum_vs_steady(steady: &Film, tf: &TransientFilm, bound: f64) -> (f64, usize) {
    let (mut lit, mut worst) = (0, 0.0f64);
    for (i, p) in steady.sums().iter().enumerate() {
        let total = tf.pixel_total(i);
        for (c, (a, t)) in p.rgb_f64().into_iter().zip(total).enumerate() {
            let b = cherenkov_film::film::fixed_to_f64(t);
            assert!(
                (a - b).abs() <= bound * a.abs() + 1e-18,
                "pixel {i} channel {c}: {a} vs {b}"
            );
            if a != 0.0 {
                worst = worst.max((a - b).abs() / a.abs());
            }
        }
        lit += (p.rgb_f64()[1] != 0.0) as usize;
    }
    (worst, lit)
}

#[test]
fn the_path_tracers_sum_over_bins_is_its_steady_state_render() {
    // Bins wide enough to hold every arrival, warped or not.
    let wide = TimeBins::new(-1.0, 0.25, 60).unwrap();
    for (name, camera, res) in [("ortho", ORTHO, (24, 4)), ("pinhole", PINHOLE, (24, 16))] {
        let (desc, scene) = scene_with(res, "\"spectrum eta\" \"water\"", camera);
        let s = path_settings(4, 7, true);
        let mut steady = Film::new(&scene.film);
        render_path_samples(&scene, &s, 0..4, &mut steady, &|_| {}, &|| false);
        for unwarped in [false, true] {
            let (film, tf) = render_pt((&desc, &scene), &s, 0..4, (wide, unwarped));
            // The steady film of a transient render is the steady render, bit for bit.
            assert_eq!(film.sums(), steady.sums());
            assert_eq!(tf.rejected(), 0);
            // The bins add up to it to the rounding of each contribution's colour (f32, then
            // fixed point) against the rounding of the sample's sum.
            let (worst, lit) = sum_vs_steady(&steady, &tf, 1e-5);
            eprintln!("{name}, unwarped {unwarped}: largest relative difference {worst:e}");
            assert!(lit > 10);
        }
    }
}

/// Per bin, the luminance summed over the pixels x in 1..w-1, y in 1..h-1 of a transient film (the
/// time profile of the strip away from its edges, where SPPM's search radius reaches past the
/// strip and its estimate is biased low).
fn profile(tf: &TransientFilm, film: &Film) -> Vec<f64> {
    (0..tf.bins().count)
        .map(|k| {
            let f = tf.frame(k, film);
            let mut sum = 0.0;
            for y in 1..f.height - 1 {
                for x in 1..f.width - 1 {
                    sum += lum(f.get(x, y).unwrap());
                }
            }
            sum
        })
        .collect()
}

#[test]
fn the_path_tracer_and_sppm_agree_on_the_time_profile() {
    // Two estimators of the same light in time: the path tracer's connection to the cone and
    // SPPM's photons, sensor time (the camera leg in the water included), on the whole strip.
    let (desc, scene) = front_scene((24, 4));
    let b = bins();
    let (pt_film, pt_tf) = render_pt(
        (&desc, &scene),
        &path_settings(64, 11, false),
        0..64,
        (b, false),
    );
    let s = sppm_settings(16, 100_000, 0.02, 1, 5);
    let setup = TransientSetup::new(&desc, &scene, b, false);
    let mut film = Film::new(&scene.film);
    let mut tf = TransientFilm::new(film.bounds(), setup.bins);
    render_sppm_transient(
        &scene,
        &s,
        &setup,
        0..16,
        (&mut film, &mut tf),
        &|_| {},
        &|| false,
    )
    .unwrap();
    let pt = profile(&pt_tf, &pt_film);
    let sppm = profile(&tf, &film);
    let (tp, ts): (f64, f64) = (pt.iter().sum(), sppm.iter().sum());
    assert!(tp > 0.0 && ts > 0.0);
    eprintln!("totals: path {tp:.4e}, sppm {ts:.4e}, ratio {:.4}", tp / ts);
    // The same light in all (absolute: neither is normalised).
    assert!((tp / ts - 1.0).abs() < 0.05, "totals {tp} vs {ts}");
    // The same time profile: the cumulative fractions agree, and so does the mean time.
    for k in 0..b.count as usize {
        eprintln!(
            "bin {k:2} ({:.1} ns): path {:.4}, sppm {:.4}",
            b.bin_start(k as u32),
            pt[k] / tp,
            sppm[k] / ts
        );
    }
    let worst = cumulative_difference(&pt, &sppm);
    let (mp, ms) = (mean_time(&pt, b), mean_time(&sppm, b));
    eprintln!(
        "cumulative profiles differ by at most {worst:.4}; mean times {mp:.4} and {ms:.4} ns"
    );
    assert!(worst < 0.05, "cumulative profiles differ by {worst}");
    assert!(
        (mp - ms).abs() < 0.25 * b.width_ns,
        "mean times {mp} vs {ms}"
    );
    // Bin by bin, where there is light.
    let peak = pt.iter().cloned().fold(0.0, f64::max);
    for k in 0..b.count as usize {
        if pt[k] > 0.2 * peak {
            let r = pt[k] / tp / (sppm[k] / ts);
            assert!((r - 1.0).abs() < 0.2, "bin {k}: path/sppm {r}");
        }
    }
}

#[test]
fn path_traced_transient_renders_split_resume_and_merge_bit_for_bit() {
    use cherenkov_render::partial::{IterationSet, Partial, RenderIdentity};
    // The pinhole scene, so the direct view and the light tracer are split too.
    let (desc, scene) = scene_with((24, 16), "\"spectrum eta\" \"water\"", PINHOLE);
    let s = path_settings(4, 5, true);
    let b = (bins(), false);
    let whole = with_threads(1, || render_pt((&desc, &scene), &s, 0..4, b));
    let many = with_threads(3, || render_pt((&desc, &scene), &s, 0..4, b));
    assert_eq!(whole.1.sums(), many.1.sums());
    assert_eq!(whole.0.sums(), many.0.sums());
    assert!(whole.1.sums().iter().any(|v| v[1] != 0));
    // Two shards of the samples, merged.
    let (mut film, mut tf) = render_pt((&desc, &scene), &s, 2..4, b);
    let (f0, t0) = render_pt((&desc, &scene), &s, 0..2, b);
    film.try_merge(&f0).unwrap();
    tf.try_merge(&t0).unwrap();
    assert_eq!(tf.sums(), whole.1.sums());
    assert_eq!(film.sums(), whole.0.sums());
    // Samples 0..1 as a checkpoint (the partial format, written and read), resumed with 1..4.
    let (film, tf) = render_pt((&desc, &scene), &s, 0..1, b);
    let checkpoint = Partial {
        identity: RenderIdentity {
            scene_hash: [2; 32],
            settings: "integrator=path\n".into(),
        },
        seed: 5,
        total_iterations: 4,
        photons_per_iteration: 0,
        photons: 0,
        iterations: IterationSet::from_range(0..1),
        rejected: film.rejected_samples(),
        render_seconds: 0.0,
        full: film.full_resolution(),
        bounds: film.bounds(),
        sums: film.sums().to_vec(),
        time: Some(tf),
    };
    let back = Partial::decode(&checkpoint.encode()).unwrap();
    let mut tf = back.time.clone().unwrap();
    let mut film = back.into_film().unwrap();
    let setup = TransientSetup::new(&desc, &scene, bins(), false);
    render_path_transient(
        &scene,
        &s,
        &setup,
        1..4,
        (&mut film, &mut tf),
        &|_| {},
        &|| false,
    )
    .unwrap();
    assert_eq!(tf.sums(), whole.1.sums());
    assert_eq!(film.sums(), whole.0.sums());
}

#[test]
fn path_traced_transient_renders_refuse_participating_media() {
    let text = r#"
Integrator "path"
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
LookAt 0 0 -3  0 0 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
WorldBegin
LightSource "point" "point3 from" [ 0 2 0 ]
MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [ 0.1 0.1 0.1 ]
    "rgb sigma_s" [ 0.5 0.5 0.5 ]
AttributeBegin
  MediumInterface "fog" ""
  Material "interface"
  Shape "sphere" "float radius" [ 1 ]
AttributeEnd
"#;
    let fog = cherenkov_scene::parse_str(text, "fog.pbrt", Path::new(".")).unwrap();
    let scene = RenderScene::build(&fog).unwrap();
    assert!(scene.has_media());
    let setup = TransientSetup::new(&fog, &scene, bins(), false);
    let mut film = Film::new(&scene.film);
    let mut tf = TransientFilm::new(film.bounds(), setup.bins);
    let err = render_path_transient(
        &scene,
        &path_settings(1, 1, false),
        &setup,
        0..1,
        (&mut film, &mut tf),
        &|_| {},
        &|| false,
    )
    .unwrap_err();
    assert!(err.contains("participating media"), "{err}");
}

#[test]
fn the_direct_views_splats_arrive_at_the_tracks_time_plus_the_leg_to_the_pinhole() {
    use cherenkov_render::cherenkov::direct_view::{add_view, samples_per_pass};
    // A pinhole in the water 0.6 m from the beam at z = 1.6: it sees the cone of the point
    // z*(lambda) = 1.6 - rho cot(theta(lambda)) (about 0.83 m) at the distance rho / sin(theta).
    let camera = r#"LookAt -0.6 0 1.6  0 0 0.83  0 1 0
Camera "perspective" "float fov" [ 50 ]"#;
    let (desc, scene) = scene_with((32, 32), "\"spectrum eta\" \"water\"", camera);
    let water = RefractiveIndex::named("water").unwrap();
    let c = SPEED_OF_LIGHT_CM_PER_NS / 100.0;
    let rho = 0.6;
    // The range over the band of the emission time and of the arrival at the pinhole, ns.
    let (mut emit, mut arrive) = ((f64::MAX, f64::MIN), (f64::MAX, f64::MIN));
    for i in 0..=470 {
        let lambda = 360.0 + i as f64;
        let cos = 1.0 / (BETA * water.n(lambda));
        let sin = (1.0 - cos * cos).sqrt();
        let te = (1.6 - rho * cos / sin) / (BETA * c);
        let ta = te + rho / sin * water.group_index(lambda) / c;
        emit = (emit.0.min(te), emit.1.max(te));
        arrive = (arrive.0.min(ta), arrive.1.max(ta));
    }
    for (unwarped, (lo, hi)) in [(false, arrive), (true, emit)] {
        let setup = TransientSetup::new(&desc, &scene, bins(), unwarped);
        let bounds = Film::new(&scene.film).bounds();
        let mut out = vec![[0.0f32; 3]; bounds.area()];
        let mut list = Vec::new();
        let stats = add_view(
            &scene,
            1,
            0,
            4 * samples_per_pass(32, 32),
            bounds,
            &mut out,
            Some((&setup, &mut list)),
        );
        assert!(list.len() > 100, "{} splats ({stats:?})", list.len());
        let (mut first, mut last) = (f64::MAX, f64::MIN);
        for a in &list {
            first = first.min(a.t_ns);
            last = last.max(a.t_ns);
            assert!(
                a.t_ns >= lo - 1e-4 && a.t_ns <= hi + 1e-4,
                "unwarped {unwarped}: a splat at {} ns, expected {lo:.5} to {hi:.5}",
                a.t_ns
            );
        }
        eprintln!(
            "unwarped {unwarped}: {} splats from {first:.5} to {last:.5} ns (closed form {lo:.5} to {hi:.5})",
            list.len()
        );
        // The splats span most of the band's range (dispersion: each wavelength its own time).
        assert!(last - first > 0.5 * (hi - lo));
    }
}

/// [`profile`] of a path-traced (`spp` samples) and an SPPM (`iterations` x 100k photons, r = 2 cm)
/// transient render of `scene` at `max_depth` (sensor time, no direct view): (path, sppm).
fn both_profiles(
    desc: &cherenkov_scene::Scene,
    scene: &RenderScene,
    (spp, iterations, max_depth): (u32, u32, u32),
    b: TimeBins,
) -> (Vec<f64>, Vec<f64>) {
    let mut ps = path_settings(spp, 11, false);
    ps.max_depth = max_depth;
    let (pt_film, pt_tf) = render_pt((desc, scene), &ps, 0..spp, (b, false));
    let mut s = sppm_settings(iterations, 100_000, 0.02, max_depth, 5);
    s.cherenkov_direct = false;
    let setup = TransientSetup::new(desc, scene, b, false);
    let mut film = Film::new(&scene.film);
    let mut tf = TransientFilm::new(film.bounds(), setup.bins);
    render_sppm_transient(
        scene,
        &s,
        &setup,
        0..iterations,
        (&mut film, &mut tf),
        &|_| {},
        &|| false,
    )
    .unwrap();
    (profile(&pt_tf, &pt_film), profile(&tf, &film))
}

#[test]
fn the_light_tracers_light_off_a_mirror_arrives_when_sppms_does() {
    // A mirror below the beam, y = -0.12: cone light reflected off it reaches the strip later than
    // the straight light. The path tracer gets it from its light tracer (one specular bounce, then
    // the strip seen by the pinhole), SPPM from its photons; maxdepth 2.
    let camera = r#"LookAt -0.6 0 0.6  0.3 0 0.6  0 1 0
Camera "perspective" "float fov" [ 12.7 ]"#;
    let mirror = r#"AttributeBegin
    Material "mirror"
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ]
    "point3 P" [ -0.3 -0.12 0   -0.3 -0.12 1.2   0.35 -0.12 1.2   0.35 -0.12 0 ]
AttributeEnd"#;
    let water = "\"spectrum eta\" \"water\"";
    let b = TimeBins::new(5.0, 0.25, 40).unwrap();
    let (desc, scene) = scene_plus((48, 8), water, camera, "");
    let (plain, _) = both_profiles(&desc, &scene, (32, 1, 2), b);
    let (desc, scene) = scene_plus((48, 8), water, camera, mirror);
    let (pt, sppm) = both_profiles(&desc, &scene, (32, 16, 2), b);
    let (tp, ts, t0): (f64, f64, f64) = (pt.iter().sum(), sppm.iter().sum(), plain.iter().sum());
    eprintln!(
        "with the mirror: path {tp:.4e}, sppm {ts:.4e} (ratio {:.4}); without: path {t0:.4e}",
        tp / ts
    );
    // The mirror's light is there, in both, and counted once.
    assert!(tp > 1.15 * t0, "the mirror adds {tp} to {t0}");
    assert!((tp / ts - 1.0).abs() < 0.05, "totals {tp} vs {ts}");
    for k in 0..b.count as usize {
        eprintln!(
            "bin {k:2}: path {:.4} (without the mirror {:.4}), sppm {:.4}",
            pt[k] / tp,
            plain[k] / tp,
            sppm[k] / ts
        );
    }
    let worst = cumulative_difference(&pt, &sppm);
    let (mp, ms, m0) = (mean_time(&pt, b), mean_time(&sppm, b), mean_time(&plain, b));
    eprintln!(
        "cumulative profiles differ by at most {worst:.4}; mean times: path {mp:.4}, sppm {ms:.4}, \
         without the mirror {m0:.4} ns"
    );
    // The reflected light comes later, and at the same time in both.
    assert!(mp > m0 + 0.05, "mean {mp} with the mirror, {m0} without");
    assert!(worst < 0.05, "cumulative profiles differ by {worst}");
    assert!(
        (mp - ms).abs() < 0.25 * b.width_ns,
        "mean times {mp} vs {ms}"
    );
}
