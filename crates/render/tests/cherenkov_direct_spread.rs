//! The direct view of scattering electrons converges as the walk's steps shrink
//! (docs/cherenkov-light.md, "The spread of a step's cone"): 2 MeV electrons random-walked through
//! water by the physics crate at step limits x 2, x 1 and x 0.5 of the default, written as track
//! files, seen by a camera in the water at 70 deg to the beam. Each step's cone is spread by the
//! scattering within it (`cherenkov_physics::cone_spread`, a Brownian bridge between the walk's
//! mid-step directions), so the camera sees a band per step, not a point. From one step limit to
//! the next the image's light (luminance times solid angle, absolute) changes by less than 12 %, its
//! centroid by less than 0.6 pixel and its mean radius by less than 6 % (measured: -1.8 % and
//! -1.2 %, 0.19 and 0.42 pixel, -1.3 % and +4.2 %; docs/cherenkov-light.md).

mod common;
use cherenkov_core::math::Vec2;
use cherenkov_physics::{transport, Material, Particle, RefractiveIndex, SubstanceLookup};
use cherenkov_render::cherenkov::direct_view;
use cherenkov_render::cherenkov::slowing::walk_settings;
use cherenkov_render::cherenkov::track_file::{self, FileTrack, TrackFormat};
use cherenkov_render::scene::RenderScene;
use common::*;

const RES: u32 = 48;
const TRACKS: usize = 800;

/// Water everywhere.
struct Water(Material);

impl SubstanceLookup for Water {
    fn medium_at(&self, p: [f64; 3]) -> Option<usize> {
        (p.iter().all(|v| v.abs() < 40.0)).then_some(0)
    }
    fn distance_to_boundary_cm(&self, _: [f64; 3], _: [f64; 3]) -> f64 {
        f64::INFINITY
    }
    fn material(&self, _: usize) -> &Material {
        &self.0
    }
}

/// The track file of `TRACKS` electrons of 2 MeV from the origin along +z, walked with every step
/// limit times `scale` (scene units of 1 cm).
fn walks(scale: f64, seed: u64) -> String {
    let water = RefractiveIndex::named("water").unwrap();
    let e = Particle::ELECTRON;
    let settings = walk_settings(&e, &[water], 100.0, 1e-6).with_step_scale(scale);
    let lookup = Water(Material::named("water").unwrap());
    let mut rng = cherenkov_physics::SplitMix64::new(seed);
    let mut tracks = Vec::new();
    for id in 0..TRACKS {
        let mut segments = Vec::new();
        transport(
            &e,
            [0.0; 3],
            [0.0, 0.0, 1.0],
            2.0,
            &lookup,
            &settings,
            &mut rng,
            &mut segments,
        )
        .unwrap();
        tracks.push(FileTrack {
            event: 0,
            id: id as i64,
            particle: e,
            segments,
        });
    }
    track_file::write(&track_file::rows(&tracks, 1.0).unwrap(), TrackFormat::Csv)
}

fn scene_of(file: &std::path::Path) -> RenderScene {
    let text = format!(
        r#"
Film "rgb" "integer xresolution" [ {RES} ] "integer yresolution" [ {RES} ]
LookAt 5 0 1.8  0 0 0.3  0 1 0
Camera "perspective" "float fov" [ 14 ]
WorldBegin
LightSource "cherenkov" "string tracks" "{}" "float metersperunit" [ 0.01 ] "float rate" [ 1e12 ]
AttributeBegin
    Material "dielectric" "spectrum eta" "water"
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 4 5 6 4 6 7 8 9 10 8 10 11 12 13 14 12 14 15 16 17 18 16 18 19 20 21 22 20 22 23 ]
    "point3 P" [ 30 -30 -30 30 30 -30 30 30 30 30 -30 30 -30 -30 -30 -30 -30 30 -30 30 30 -30 30 -30 -30 30 -30 -30 30 30 30 30 30 30 30 -30 -30 -30 -30 30 -30 -30 30 -30 30 -30 -30 30 -30 -30 30 30 -30 30 30 30 30 -30 30 30 -30 -30 -30 -30 30 -30 30 30 -30 30 -30 -30 ]
AttributeEnd
"#,
        file.display()
    );
    build(&scene_from_str(&text, &repo_root()))
}

/// (luminance times solid angle, centroid, mean radius about it in pixels) of a view image.
fn moments(scene: &RenderScene, img: &[[f32; 3]]) -> (f64, Vec2, f64) {
    let (mut total, mut m, mut sum) = (0.0, Vec2::ZERO, 0.0);
    for y in 0..RES {
        for x in 0..RES {
            let v = lum(img[(y * RES + x) as usize]);
            let r = scene
                .camera
                .generate_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Vec2::splat(0.5));
            let (_, per_sr) = scene.camera.pinhole_view(r.o + r.d).unwrap();
            total += v / per_sr as f64;
            m += Vec2::new(x as f32 + 0.5, y as f32 + 0.5) * v as f32;
            sum += v;
        }
    }
    let c = m / sum as f32;
    let mut radius = 0.0;
    for y in 0..RES {
        for x in 0..RES {
            let v = lum(img[(y * RES + x) as usize]);
            radius += v * (Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - c).length() as f64;
        }
    }
    (total, c, radius / sum)
}

#[test]
fn the_image_of_scattering_electrons_converges_as_the_steps_shrink() {
    let dir = std::env::temp_dir().join(format!("cherenkov-direct-spread-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut rows = Vec::new();
    for scale in [2.0, 1.0, 0.5] {
        let file = dir.join(format!("walk-{scale}.csv"));
        std::fs::write(&file, walks(scale, 17)).unwrap();
        let scene = scene_of(&file);
        let spreads: Vec<f32> = scene
            .nee_lights()
            .connectors
            .iter()
            .flatten()
            .flat_map(|c| {
                c.segments()
                    .iter()
                    .map(|s| 0.5 * (s.scatter.width_in + s.scatter.width_out))
            })
            .collect();
        assert!(!spreads.is_empty() && spreads.iter().all(|s| *s > 0.0));
        let mean_spread = spreads.iter().map(|s| *s as f64).sum::<f64>() / spreads.len() as f64;
        let b = cherenkov_film::PixelBounds {
            x0: 0,
            y0: 0,
            x1: RES,
            y1: RES,
        };
        let mut img = vec![[0.0f32; 3]; (RES * RES) as usize];
        let passes = 8;
        for pass in 0..passes {
            let (one, _) = direct_view::view_image(&scene, 0, pass, 20_000, b);
            for (o, v) in img.iter_mut().zip(one) {
                for (oc, vc) in o.iter_mut().zip(v) {
                    *oc += vc / passes as f32;
                }
            }
        }
        let (total, centroid, width) = moments(&scene, &img);
        println!(
            "step x {scale}: {} segments, mean width {mean_spread:.4} rad; light {total:.5e}, centroid ({:.2}, {:.2}) px, mean radius {width:.3} px",
            spreads.len(),
            centroid.x,
            centroid.y
        );
        rows.push((total, centroid, width));
    }
    std::fs::remove_dir_all(&dir).ok();
    for pair in rows.windows(2) {
        let ((t0, c0, w0), (t1, c1, w1)) = (pair[0], pair[1]);
        assert!((t1 / t0 - 1.0).abs() < 0.12, "light {t0} -> {t1}");
        assert!((c1 - c0).length() < 0.6, "centroid {c0:?} -> {c1:?}");
        assert!((w1 / w0 - 1.0).abs() < 0.06, "width {w0} -> {w1}");
    }
}
