//! Prints the cost of the per-sample operations of the film crate: camera rays, filter samples of
//! every kind, film accumulation, and the time to resolve and write a 256x256 EXR and PNG.
//!
//! `cargo run --release -p cherenkov-film --example film_throughput`

use cherenkov_core::math::Vec2;
use cherenkov_core::rng::Pcg32;
use cherenkov_film::{write_exr, write_png, Camera, Film, Filter};
use cherenkov_scene::description::{
    CameraDesc, CameraKind, FilmDesc, FilterDesc, FilterKind, Loc, Transform,
};
use std::hint::black_box;
use std::time::Instant;

const N: u32 = 2_000_000;

fn per_op(label: &str, f: impl FnOnce() -> f32) {
    let t = Instant::now();
    let sink = f();
    let ns = t.elapsed().as_secs_f64() * 1e9 / f64::from(N);
    println!("{label:<28} {ns:7.2} ns/op   (checksum {sink:.3})");
}

fn main() {
    let film_desc = FilmDesc {
        x_resolution: 256,
        y_resolution: 256,
        crop_window: [0.0, 1.0, 0.0, 1.0],
        filename: None,
        loc: Loc::default(),
        time: None,
    };
    let camera_desc = CameraDesc {
        kind: CameraKind::Perspective { fov: 19.5 },
        transform: Transform::IDENTITY,
        lens_radius: 0.05,
        focal_distance: 6.8,
        screen_window: None,
        loc: Loc::default(),
    };
    let camera = Camera::from_scene(&camera_desc, &film_desc).expect("valid camera");
    per_op("camera ray (thin lens)", || {
        let mut rng = Pcg32::new(1, 1);
        let mut s = 0.0;
        for _ in 0..N {
            let p = Vec2::new(rng.next_f32() * 256.0, rng.next_f32() * 256.0);
            let r = camera.generate_ray(p, Vec2::new(rng.next_f32(), rng.next_f32()));
            s += black_box(r.d.x);
        }
        s
    });
    let kinds = [
        ("box", FilterKind::Box, 0.5),
        ("triangle", FilterKind::Triangle, 1.0),
        (
            "gaussian",
            FilterKind::Gaussian {
                sigma: 0.5,
                alpha: 0.0,
            },
            1.5,
        ),
        (
            "mitchell",
            FilterKind::Mitchell {
                b: 1.0 / 3.0,
                c: 1.0 / 3.0,
            },
            2.0,
        ),
        ("sinc", FilterKind::Sinc { tau: 3.0 }, 4.0),
    ];
    for (name, kind, r) in kinds {
        let filter = Filter::from_desc(&FilterDesc {
            kind,
            radius: [r, r],
        });
        per_op(&format!("filter sample ({name})"), || {
            let mut rng = Pcg32::new(2, 1);
            let mut s = 0.0;
            for _ in 0..N {
                let fs = filter.sample(Vec2::new(rng.next_f32(), rng.next_f32()));
                s += black_box(fs.offset.x * fs.weight);
            }
            s
        });
    }
    let mut film = Film::new(&film_desc);
    per_op("film add_sample", || {
        let mut rng = Pcg32::new(3, 1);
        for i in 0..N {
            let (x, y) = (i % 256, (i / 256) % 256);
            film.add_sample(x, y, [rng.next_f32(), 0.5, 0.25], 1.0);
        }
        film.sums()[0].weight as f32
    });
    let dir = std::env::temp_dir();
    let t = Instant::now();
    let image = film.image(1.0);
    let resolve = t.elapsed();
    let t = Instant::now();
    write_exr(&dir.join("film_throughput.exr"), &image, &[]).expect("EXR written");
    let exr = t.elapsed();
    let t = Instant::now();
    write_png(&dir.join("film_throughput.png"), &image, 0.0).expect("PNG written");
    let png = t.elapsed();
    println!(
        "256x256: resolve {:.2} ms, EXR (fsync) {:.2} ms, PNG (fsync) {:.2} ms",
        resolve.as_secs_f64() * 1e3,
        exr.as_secs_f64() * 1e3,
        png.as_secs_f64() * 1e3
    );
}
