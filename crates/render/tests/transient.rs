//! Time-resolved SPPM (docs/transient.md): the Cherenkov front's arrival at a screen against the
//! closed form, the sum over time bins against the steady-state render, and exact splits of the
//! iterations and thread counts.

mod common;

use cherenkov_film::{Film, TimeBins, TransientFilm};
use cherenkov_physics::constants::SPEED_OF_LIGHT_CM_PER_NS;
use cherenkov_physics::RefractiveIndex;
use cherenkov_render::integrator::sppm::{render_sppm, render_sppm_transient, TransientSetup};
use cherenkov_render::scene::RenderScene;
use common::front::{bins, check_front_frames, ORTHO, STEEP_ETA, WATER};
use common::{sppm_settings, with_threads};

/// The front scene (common/front.rs) for SPPM, seen by the orthographic camera in the water.
fn front_scene(res: (u32, u32)) -> (cherenkov_scene::Scene, RenderScene) {
    front_scene_in(res, WATER)
}

/// [`front_scene`] in the medium of `eta` (a dielectric parameter).
fn front_scene_in(res: (u32, u32), eta: &str) -> (cherenkov_scene::Scene, RenderScene) {
    common::front::front_scene("sppm", res, eta, ORTHO, "")
}

/// A transient render of iterations `range`, unwarped or not.
fn render_transient(
    desc: &cherenkov_scene::Scene,
    scene: &RenderScene,
    iterations: u32,
    range: std::ops::Range<u32>,
    unwarped: bool,
) -> (Film, TransientFilm) {
    let s = sppm_settings(iterations, 100_000, 0.02, 1, 5);
    let setup = TransientSetup::new(desc, scene, bins(), unwarped);
    let mut film = Film::new(&scene.film);
    let mut tf = TransientFilm::new(film.bounds(), setup.bins);
    render_sppm_transient(
        scene,
        &s,
        &setup,
        range,
        (&mut film, &mut tf),
        &|_| {},
        &|| false,
    )
    .unwrap();
    (film, tf)
}

fn lum(p: [f32; 3]) -> f64 {
    common::lum(p)
}

/// Checks the first arrival at five screen points of a render of `scene` in `medium` against the
/// closed form; returns how many bins the phase-index prediction is off at the worst point.
fn check_front(
    desc: &cherenkov_scene::Scene,
    scene: &RenderScene,
    medium: &RefractiveIndex,
) -> i64 {
    let (film, tf) = render_transient(desc, scene, 4, 0..4, true);
    let frames: Vec<_> = (0..bins().count).map(|k| tf.frame(k, &film)).collect();
    check_front_frames(scene, medium, &frames).1
}

#[test]
fn the_front_reaches_five_screen_points_at_the_analytic_time() {
    // Water: the group index is 1.3 % above the phase index, less than a bin here.
    let (desc, scene) = front_scene((48, 8));
    check_front(&desc, &scene, &RefractiveIndex::named("water").unwrap());
    // A steeply dispersive medium: the arrival follows the group index (1.93), and the phase
    // index's prediction misses by more than a bin, so the test tells them apart.
    let (desc, scene) = front_scene_in((48, 8), STEEP_ETA);
    let steep =
        RefractiveIndex::tabulated(&[(360.0, 1.7f32 as f64), (830.0, 1.4f32 as f64)]).unwrap();
    let off = check_front(&desc, &scene, &steep);
    eprintln!("steep medium: the phase index's prediction is {off} bins off");
    assert!(off >= 2, "the phase index is only {off} bins off");
}

#[test]
fn the_sum_over_bins_is_the_steady_state_render() {
    let (desc, scene) = front_scene((24, 4));
    let s = sppm_settings(3, 20_000, 0.03, 1, 5);
    let mut steady = Film::new(&scene.film);
    render_sppm(&scene, &s, 0..3, &mut steady, &|_| {}, &|| false);
    for unwarped in [false, true] {
        // Bins wide enough to hold every arrival, warped or not.
        let setup = TransientSetup::new(
            &desc,
            &scene,
            TimeBins::new(-1.0, 0.25, 60).unwrap(),
            unwarped,
        );
        let mut film = Film::new(&scene.film);
        let mut tf = TransientFilm::new(film.bounds(), setup.bins);
        render_sppm_transient(
            &scene,
            &s,
            &setup,
            0..3,
            (&mut film, &mut tf),
            &|_| {},
            &|| false,
        )
        .unwrap();
        // The steady film of a transient render is the steady render, bit for bit.
        assert_eq!(film.sums(), steady.sums());
        // The bins add up to it to the rounding of the colour of each bin (f32, then fixed point).
        let (mut lit, mut worst) = (0, 0.0f64);
        for (i, p) in steady.sums().iter().enumerate() {
            let total = tf.pixel_total(i);
            for (c, (a, t)) in p.rgb_f64().into_iter().zip(total).enumerate() {
                let b = cherenkov_film::film::fixed_to_f64(t);
                assert!(
                    (a - b).abs() <= 1e-5 * a.abs() + 1e-18,
                    "pixel {i} channel {c}: {a} vs {b}"
                );
                if a != 0.0 {
                    worst = worst.max((a - b).abs() / a.abs());
                }
            }
            lit += (p.rgb_f64()[1] != 0.0) as usize;
        }
        eprintln!("unwarped {unwarped}: largest relative difference {worst:e}");
        assert!(lit > 10);
    }
}

#[test]
fn transient_renders_split_and_thread_counts_agree_bit_for_bit() {
    let (desc, scene) = front_scene((24, 4));
    let whole = with_threads(1, || render_transient(&desc, &scene, 4, 0..4, false));
    let many = with_threads(3, || render_transient(&desc, &scene, 4, 0..4, false));
    assert_eq!(whole.1.sums(), many.1.sums());
    let (mut film, mut tf) = render_transient(&desc, &scene, 4, 2..4, false);
    let (f0, t0) = render_transient(&desc, &scene, 4, 0..2, false);
    film.try_merge(&f0).unwrap();
    tf.try_merge(&t0).unwrap();
    assert_eq!(tf.sums(), whole.1.sums());
    assert_eq!(film.sums(), whole.0.sums());
    assert!(tf.sums().iter().any(|s| s[1] != 0));
}

#[test]
fn a_transient_render_resumed_from_its_partial_file_equals_an_uninterrupted_one() {
    use cherenkov_render::partial::{IterationSet, Partial, RenderIdentity};
    let (desc, scene) = front_scene((24, 4));
    let whole = render_transient(&desc, &scene, 4, 0..4, false);
    // Iterations 0..2 written as a checkpoint, read back, and continued with 2..4.
    let (film, tf) = render_transient(&desc, &scene, 4, 0..2, false);
    let checkpoint = Partial {
        identity: RenderIdentity {
            scene_hash: [1; 32],
            settings: "integrator=sppm\n".into(),
        },
        seed: 5,
        total_iterations: 4,
        photons_per_iteration: 100_000,
        photons: 200_000,
        iterations: IterationSet::from_range(0..2),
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
    let s = sppm_settings(4, 100_000, 0.02, 1, 5);
    let setup = TransientSetup::new(&desc, &scene, bins(), false);
    render_sppm_transient(
        &scene,
        &s,
        &setup,
        2..4,
        (&mut film, &mut tf),
        &|_| {},
        &|| false,
    )
    .unwrap();
    assert_eq!(tf.sums(), whole.1.sums());
    assert_eq!(film.sums(), whole.0.sums());
    // Two shards of the same render merge exactly, as partial files.
    let shard = |r: std::ops::Range<u32>| {
        let (f, t) = render_transient(&desc, &scene, 4, r.clone(), false);
        Partial {
            iterations: IterationSet::from_range(r),
            sums: f.sums().to_vec(),
            rejected: f.rejected_samples(),
            time: Some(t),
            ..checkpoint.clone()
        }
    };
    let parts = [
        ("b".to_string(), shard(1..4)),
        ("a".to_string(), shard(0..1)),
    ];
    let merged = cherenkov_render::partial::merge_partials(&parts).unwrap();
    assert_eq!(merged.time.as_ref().unwrap().sums(), whole.1.sums());
    assert_eq!(merged.sums, whole.0.sums());
}

#[test]
fn the_transient_scenes_build_with_their_time_bins_over_their_light() {
    use cherenkov_render::cherenkov::timing::light_times;
    use cherenkov_render::light::Light;
    for name in ["transient-tank", "transient-slab", "transient-shower"] {
        let path = common::repo_root().join(format!("scenes/{name}.pbrt"));
        let desc = cherenkov_scene::parse_file(&path).unwrap();
        assert!(desc.warnings.is_empty(), "{name}: {:?}", desc.warnings);
        let scene = RenderScene::build(&desc).unwrap();
        let t = desc.film.time.clone().expect("the film's time bins");
        let Light::Cherenkov(c) = &scene.lights[0] else {
            panic!("{name}: a Cherenkov light")
        };
        let camera = scene
            .camera
            .generate_ray(
                cherenkov_core::math::Vec2::splat(0.5),
                cherenkov_core::math::Vec2::splat(0.5),
            )
            .o;
        let times = light_times(c, camera).unwrap();
        // The bins start after the particles start and no later than the light can first arrive
        // (the straight-line estimate, within half a nanosecond: the camera leg in air counts as
        // the medium's group index there).
        assert!(
            t.start_ns >= times.particles_ns.0,
            "{name}: {t:?} {times:?}"
        );
        assert!(
            t.start_ns < times.last_direct_arrival_ns + 0.5,
            "{name}: {t:?} {times:?}"
        );
    }
}

#[test]
fn the_sensor_time_adds_the_camera_leg_at_the_group_velocity_of_the_cameras_medium() {
    // The orthographic camera of the front scene sits in the water, 0.5 m from the screen: the
    // sensor time is the screen's time plus 0.5 m x n_g / c (about 2.25 ns, 11 bins of 0.2 ns);
    // in vacuum it would be 1.67 ns.
    let (desc, scene) = front_scene((48, 8));
    let (film_u, tf_u) = render_transient(&desc, &scene, 2, 0..2, true);
    let (film_s, tf_s) = render_transient(&desc, &scene, 2, 0..2, false);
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
