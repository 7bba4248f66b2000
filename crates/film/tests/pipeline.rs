//! End to end: camera rays through filter-sampled raster positions into a film filled in parallel
//! bands, resolved, written as EXR and PNG and read back.

use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::rng::Pcg32;
use cherenkov_film::{read_exr_window, write_exr_window, write_image, Camera, Film, Filter};
use cherenkov_scene::description::{
    CameraDesc, CameraKind, FilmDesc, FilterDesc, FilterKind, Loc, Transform,
};

fn cornell_camera() -> CameraDesc {
    CameraDesc {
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
    }
}

/// "Radiance" of a ray: where it crosses the plane z = 0 of the world (the Cornell box's back wall
/// region), as a colour; the plane point is known in closed form for each pixel centre.
fn radiance(o: Vec3, d: Vec3) -> [f32; 3] {
    let t = -o.z / d.z;
    let p = o + d * t;
    [p.x + 2.0, p.y + 2.0, 1.0]
}

fn render(film_desc: &FilmDesc, filter: &Filter, spp: u32, rows_per_band: u32) -> Film {
    let camera = Camera::from_scene(&cornell_camera(), film_desc).unwrap();
    let mut film = Film::new(film_desc);
    let bands = film.rows_mut(rows_per_band);
    std::thread::scope(|s| {
        for mut band in bands {
            let camera = &camera;
            s.spawn(move || {
                let b = band.bounds();
                for y in b.y0..b.y1 {
                    for x in b.x0..b.x1 {
                        let mut rng = Pcg32::new(u64::from(y) << 32 | u64::from(x), 3);
                        for _ in 0..spp {
                            let fs = filter.sample(Vec2::new(rng.next_f32(), rng.next_f32()));
                            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) + fs.offset;
                            let ray = camera.generate_ray(p, Vec2::ZERO);
                            band.add_sample(x, y, radiance(ray.o, ray.d), fs.weight);
                        }
                    }
                }
            });
        }
    });
    film
}

#[test]
fn filtered_render_in_parallel_bands_writes_and_reads_back() {
    let desc = FilmDesc {
        x_resolution: 64,
        y_resolution: 64,
        crop_window: [0.25, 0.75, 0.5, 1.0],
        filename: None,
        loc: Loc::default(),
        time: None,
    };
    let filter = Filter::from_desc(&FilterDesc {
        kind: FilterKind::Triangle,
        radius: [1.0, 1.0],
    });
    let film = render(&desc, &filter, 256, 5);
    assert_eq!(film.rejected_samples(), 0);
    let image = film.image(0.0);
    assert_eq!((image.width, image.height), (32, 32));
    // Over a pixel the plane point is close to linear in the raster position, so the symmetric
    // filter's mean is the pixel centre's value; 4e-3 is 4 standard errors at 256 spp (the filter's
    // spread on the plane is 0.015 units per sample).
    let camera = Camera::from_scene(&cornell_camera(), &desc).unwrap();
    for &(x, y) in &[(16u32, 32u32), (30, 40), (47, 63)] {
        let ray = camera.generate_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Vec2::ZERO);
        let want = radiance(ray.o, ray.d);
        let got = image.get(x - 16, y - 32).unwrap();
        for c in 0..3 {
            assert!(
                (got[c] - want[c]).abs() < 4e-3,
                "({x},{y}) {got:?} vs {want:?}"
            );
        }
    }
    // The same render in one band is bit-identical: bands do not change the sums.
    assert_eq!(render(&desc, &filter, 256, 1000).image(0.0), image);

    let dir = std::env::temp_dir().join(format!("cherenkov-film-pipeline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exr = dir.join("crop.exr");
    let b = film.bounds();
    write_exr_window(
        &exr,
        &image,
        (b.x0, b.y0),
        film.full_resolution(),
        &[("integrator", "test".to_string())],
    )
    .unwrap();
    let back = read_exr_window(&exr).unwrap();
    assert_eq!((back.x0, back.y0, back.display), (16, 32, (64, 64)));
    assert_eq!(back.image, image);
    write_image(&dir.join("crop.png"), &image, -1.0, &[]).unwrap();
    assert!(std::fs::metadata(dir.join("crop.png")).unwrap().len() > 100);
}
