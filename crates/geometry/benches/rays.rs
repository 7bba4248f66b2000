//! Single-threaded ray throughput: BVH build time, closest-hit and shadow rays per second on a
//! one-million-triangle random soup and on the scenes in `crates/scene/tests/data`.
//!
//! `cargo bench -p cherenkov-geometry --bench rays [-- soup|cornell|...]`. Times are CPU time of
//! the benchmarking thread. Rays start at uniform points inside the scene bounds in uniform
//! directions (incoherent, like secondary bounces); shadow rays join two such points.

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::Path;

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_core::rng::Pcg32;
use cherenkov_core::sampling::sample_uniform_sphere;
use cherenkov_geometry::Geometry;
use cherenkov_scene::{Scene, Transform};

fn soup(n: usize) -> Scene {
    let mut r = Pcg32::new(1, 1);
    let mut positions = Vec::with_capacity(3 * n);
    for _ in 0..n {
        let c = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32());
        for _ in 0..3 {
            let d = Vec3::new(r.next_f32(), r.next_f32(), r.next_f32()) - 0.5;
            positions.push((c + d * 0.01).to_array());
        }
    }
    let indices = (0..3 * n as u32).collect();
    common::scene(
        vec![common::mesh(positions, indices, Transform::IDENTITY)],
        vec![],
        vec![],
    )
}

/// Rays from points inside the (slightly shrunk) bounds in uniform directions, and shadow segments
/// between two such points.
fn rays(g: &Geometry, n: usize) -> (Vec<Ray>, Vec<Ray>) {
    let (lo, hi) = g.bounds();
    let (lo, hi) = (lo + (hi - lo) * 0.05, hi - (hi - lo) * 0.05);
    let mut r = Pcg32::new(7, 3);
    let point =
        |r: &mut Pcg32| lo + (hi - lo) * Vec3::new(r.next_f32(), r.next_f32(), r.next_f32());
    let mut closest = Vec::with_capacity(n);
    let mut shadow = Vec::with_capacity(n);
    for _ in 0..n {
        let o = point(&mut r);
        let d = sample_uniform_sphere(Vec2::new(r.next_f32(), r.next_f32()));
        closest.push(Ray::new(o, d));
        let a = point(&mut r);
        let b = point(&mut r);
        shadow.push(Ray {
            o: a,
            d: b - a,
            t_max: 1.0,
        });
    }
    (closest, shadow)
}

/// CPU time of this thread in seconds (the machine is shared, so wall time would mislead).
fn cpu_time() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map(|ns| ns * 1e-9)
        .unwrap_or(f64::NAN)
}

/// Runs `f`, returning its result and the CPU seconds it took.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let t0 = cpu_time();
    let r = f();
    (r, cpu_time() - t0)
}

fn run(name: &str, scene: &Scene) {
    let (g, build) = timed(|| Geometry::from_scene(scene));
    let g = match g {
        Ok(g) => g,
        Err(e) => {
            println!("{name}: cannot build: {e}");
            return;
        }
    };
    let n = 1_000_000;
    let (closest, shadow) = rays(&g, n);
    let (hits, t_closest) = timed(|| closest.iter().filter(|r| g.intersect(r).is_some()).count());
    let (blocked, t_shadow) = timed(|| shadow.iter().filter(|r| g.occluded(r)).count());
    println!(
        "{name}: {} prims ({} instanced, {} instances), build {:.3} s | closest {:.2} Mrays/s ({:.0}% hit) | shadow {:.2} Mrays/s ({:.0}% blocked)",
        g.primitive_count(),
        g.prototype_primitive_count(),
        g.instance_count(),
        build,
        n as f64 / t_closest / 1e6,
        100.0 * hits as f64 / n as f64,
        n as f64 / t_shadow / 1e6,
        100.0 * blocked as f64 / n as f64,
    );
}

fn main() {
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let wanted = |name: &str| filter.is_empty() || filter.iter().any(|f| name.contains(f.as_str()));
    if wanted("soup") {
        run("soup-100k", &soup(100_000));
        run("soup-1M", &soup(1_000_000));
    }
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/data");
    for (name, file) in [
        ("cornell", "cornell-box/cornell-path-256.pbrt"),
        ("veach-mis", "veach-mis/scene.pbrt"),
        ("coffee", "coffee/scene.pbrt"),
        ("classroom", "classroom/scene.pbrt"),
    ] {
        if !wanted(name) {
            continue;
        }
        match cherenkov_scene::parse_file(&data.join(file)) {
            Ok(s) => run(name, &s),
            Err(e) => println!("{name}: cannot parse: {e}"),
        }
    }
}
