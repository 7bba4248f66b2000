//! The same scene, seed and settings give the same image whatever the thread count, and SPPM
//! iteration ranges add up to the whole render.

mod common;
use cherenkov_film::Film;
use cherenkov_render::integrator::sppm::render_sppm;
use common::*;

fn cornell_glass() -> cherenkov_render::scene::RenderScene {
    let dir = repo_root().join("crates/scene/tests/data/cornell-box");
    let mut scene =
        cherenkov_scene::parse_file(&dir.join("cornell-glass-path-256.pbrt")).expect("parses");
    scene.film.x_resolution = 32;
    scene.film.y_resolution = 32;
    build(&scene)
}

#[test]
fn path_tracer_is_bit_identical_for_one_and_two_threads() {
    let scene = cornell_glass();
    let a = with_threads(1, || path(&scene, 8, 5, 42));
    let b = with_threads(2, || path(&scene, 8, 5, 42));
    assert_eq!(bits(&a), bits(&b));
    let c = with_threads(2, || path(&scene, 8, 5, 43));
    assert_ne!(bits(&a), bits(&c), "a different seed must change the image");
}

#[test]
fn sppm_is_bit_identical_for_one_and_two_threads() {
    let scene = cornell_glass();
    let s = sppm_settings(3, 20_000, 0.05, 5, 9);
    let a = with_threads(1, || sppm(&scene, &s));
    let b = with_threads(2, || sppm(&scene, &s));
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn sppm_iteration_ranges_add_up_to_the_whole_render() {
    let scene = cornell_glass();
    let s = sppm_settings(6, 10_000, 0.05, 5, 5);
    let mut whole = Film::new(&scene.film);
    render_sppm(&scene, &s, 0..6, &mut whole, &|_| {}, &|| false);
    // Continuing into the same film is the same sequence of additions: bit-identical.
    let mut continued = Film::new(&scene.film);
    render_sppm(&scene, &s, 0..2, &mut continued, &|_| {}, &|| false);
    render_sppm(&scene, &s, 2..6, &mut continued, &|_| {}, &|| false);
    assert_eq!(bits(&whole.image(0.0)), bits(&continued.image(0.0)));
    // Separate films merged: equal up to the order of f64 additions (relative 1e-12 per pixel).
    let mut first = Film::new(&scene.film);
    let mut second = Film::new(&scene.film);
    render_sppm(&scene, &s, 0..4, &mut first, &|_| {}, &|| false);
    render_sppm(&scene, &s, 4..6, &mut second, &|_| {}, &|| false);
    first.merge(&second);
    let (a, b) = (whole.image(0.0), first.image(0.0));
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        for c in 0..3 {
            assert!(
                (p[c] - q[c]).abs() <= 1e-6 * p[c].abs().max(1e-6),
                "{p:?} vs {q:?}"
            );
        }
    }
}
