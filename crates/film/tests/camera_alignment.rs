//! The camera puts the Cornell box where pbrt-v3 did, to a fraction of a pixel: the coverage of the
//! ceiling light (radiance (17, 12, 4), seen directly) predicted from our rays, filtered by pbrt's
//! triangle filter of radius 1, matches the light's footprint in pbrt's 4096-spp reference.

use cherenkov_core::math::Vec2;
use cherenkov_film::{read_exr, Camera, Image};
use cherenkov_scene::description::{CameraDesc, CameraKind, FilmDesc, Loc, Transform};
use std::path::PathBuf;

fn cornell_camera() -> Camera {
    let desc = CameraDesc {
        kind: CameraKind::Perspective { fov: 19.5 },
        transform: Transform {
            m: [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, 1.0],
                [0.0, 0.0, -1.0, 6.8],
                [0.0, 0.0, 0.0, 1.0],
            ],
            m_inv: [
                [1.0, 0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, -1.0],
                [0.0, 0.0, -1.0, 6.8],
                [0.0, 0.0, 0.0, 1.0],
            ],
        },
        lens_radius: 0.0,
        focal_distance: 1e6,
        screen_window: None,
        loc: Loc::default(),
    };
    let film = FilmDesc {
        x_resolution: 256,
        y_resolution: 256,
        crop_window: [0.0, 1.0, 0.0, 1.0],
        filename: None,
        loc: Loc::default(),
        time: None,
    };
    Camera::from_scene(&desc, &film).unwrap()
}

fn reference() -> Image {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/references/cornell-path-256-ref.exr");
    read_exr(&path).unwrap()
}

/// Does the ray through raster point `p` hit the light quad (y = 1.98, x in [-0.24, 0.23],
/// z in [-0.22, 0.16])?
fn sees_light(camera: &Camera, p: Vec2) -> bool {
    let r = camera.generate_ray(p, Vec2::ZERO);
    let t = (1.98 - r.o.y) / r.d.y;
    let q = r.at(t);
    t > 0.0 && (-0.24..=0.23).contains(&q.x) && (-0.22..=0.16).contains(&q.z)
}

/// Fraction of the triangle filter (radius 1) around pixel (x, y)'s centre that sees the light.
fn coverage(camera: &Camera, x: u32, y: u32) -> f64 {
    const N: u32 = 32;
    let (mut hit, mut total) = (0.0f64, 0.0f64);
    for j in 0..N {
        for i in 0..N {
            let dx = -1.0 + (i as f32 + 0.5) * 2.0 / N as f32;
            let dy = -1.0 + (j as f32 + 0.5) * 2.0 / N as f32;
            let w = f64::from((1.0 - dx.abs()) * (1.0 - dy.abs()));
            let p = Vec2::new(x as f32 + 0.5 + dx, y as f32 + 0.5 + dy);
            total += w;
            if sees_light(camera, p) {
                hit += w;
            }
        }
    }
    hit / total
}

#[test]
fn light_footprint_matches_pbrt_to_a_fraction_of_a_pixel() {
    let camera = cornell_camera();
    let img = reference();
    let (mut inside, mut edge, mut worst) = (0, 0, 0.0f64);
    // The light projects to about columns 110..146 and rows 0..10 at the top of the image.
    let mut ceiling = Vec::new();
    let mut cover = Vec::new();
    for y in 0..24u32 {
        for x in 96..160u32 {
            let c = coverage(&camera, x, y);
            cover.push((x, y, c));
            if c == 0.0 {
                ceiling.push(f64::from(img.get(x, y).unwrap()[0]));
            }
        }
    }
    ceiling.sort_by(f64::total_cmp);
    let ceiling_r = ceiling[ceiling.len() / 2];
    for (x, y, c) in cover {
        let got = f64::from(img.get(x, y).unwrap()[0]);
        if c == 1.0 {
            inside += 1;
            assert!((got - 17.0).abs() < 0.05, "({x},{y}) inside: {got}");
        } else if c > 0.0 {
            edge += 1;
            let want = 17.0 * c + ceiling_r * (1.0 - c);
            worst = worst.max((got - want).abs());
        }
    }
    eprintln!(
        "inside {inside}, edge {edge}, ceiling R {ceiling_r:.3}, worst edge error {worst:.3}"
    );
    assert!(inside > 100 && edge > 40);
    // A shift of 0.1 pixel would move the coverage of an edge pixel by about 0.1, i.e. 1.7 in R.
    assert!(worst < 0.3, "worst edge error {worst}");
}

#[test]
fn red_wall_is_on_the_left_and_green_on_the_right() {
    let img = reference();
    let left = img.get(8, 128).unwrap();
    let right = img.get(247, 128).unwrap();
    assert!(left[0] > 2.0 * left[1], "{left:?}");
    assert!(right[1] > 2.0 * right[0], "{right:?}");
}
