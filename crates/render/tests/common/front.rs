//! The Cherenkov front test scene of the time-resolved tests (transient.rs for SPPM,
//! transient_path.rs for the path tracer) and the closed form of its first arrival.

use cherenkov_film::TimeBins;
use cherenkov_physics::constants::SPEED_OF_LIGHT_CM_PER_NS;
use cherenkov_physics::RefractiveIndex;
use cherenkov_render::scene::RenderScene;
use std::path::Path;

/// beta of the test's particle.
pub const BETA: f64 = 0.95;
/// Distance of the screen plane (x = D) from the beam (the z axis), m.
pub const D: f64 = 0.3;
/// Water, as a dielectric parameter.
pub const WATER: &str = "\"spectrum eta\" \"water\"";
/// A strongly dispersive medium: n falls linearly from 1.7 at 360 nm to 1.4 at 830 nm, so its group
/// index is 1.93 at every wavelength, far from its phase index (1.4 to 1.7).
pub const STEEP_ETA: &str = "\"spectrum eta\" [ 360 1.7 830 1.4 ]";
/// An orthographic camera in the medium, 0.5 m from the screen.
pub const ORTHO: &str = r#"LookAt -0.2 0 0.6  1 0 0.6  0 1 0
Camera "orthographic" "float screenwindow" [ -0.6 0.6 -0.1 0.1 ]"#;

/// A pencil beam of beta 0.95 along +z from the origin (1.2 m of straight track) inside a block of
/// `eta`; a white strip x = D, |y| < 0.1, 0 < z < 1.2 faces it, seen by `camera` (inside the
/// block), plus the scene text `extra` (shapes). maxdepth 1: only the light straight from the
/// track. `integrator` names the scene's integrator ("sppm" or "path").
pub fn front_scene(
    integrator: &str,
    res: (u32, u32),
    eta: &str,
    camera: &str,
    extra: &str,
) -> (cherenkov_scene::Scene, RenderScene) {
    let text = format!(
        r#"
Integrator "{integrator}" "integer maxdepth" [ 1 ]
Sampler "independent" "integer pixelsamples" [ 1 ]
PixelFilter "box"
Film "rgb" "integer xresolution" [ {} ] "integer yresolution" [ {} ]
{camera}
WorldBegin
LightSource "cherenkov" "string particle" "electron" "float beta" [ {BETA} ]
    "point3 from" [ 0 0 0 ] "point3 to" [ 0 0 1 ] "float maxlength" [ 1.2 ]
    "integer particles" [ 4 ] "float rate" [ 1e15 ] "string transport" "straight"
AttributeBegin
    Material "diffuse" "rgb reflectance" [ 0.8 0.8 0.8 ]
    Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ]
    "point3 P" [ {D} -0.1 0   {D} 0.1 0   {D} 0.1 1.2   {D} -0.1 1.2 ]
AttributeEnd
AttributeBegin
    Material "dielectric" {eta}
    Shape "sphere" "float radius" [ 3 ]
AttributeEnd
{extra}
"#,
        res.0, res.1
    );
    let desc = cherenkov_scene::parse_str(&text, "front.pbrt", Path::new(".")).unwrap();
    let scene = RenderScene::build(&desc).unwrap();
    (desc, scene)
}

/// The first arrival at screen point p (x = D, y, z), ns: min over wavelengths of
/// t*/(beta c) + r* n_g / c, with t* = s - rho cot(theta) the emitting point on the beam
/// (connection.rs's closed form) and r* = rho / sin(theta) its distance (with `group` false, the
/// phase index instead of the group index); `None` where no point of the 1.2 m track emits
/// toward p.
pub fn analytic_first_arrival(
    medium: &RefractiveIndex,
    y: f64,
    z: f64,
    group: bool,
) -> Option<f64> {
    let c = SPEED_OF_LIGHT_CM_PER_NS / 100.0;
    let rho = D.hypot(y);
    (0..=470)
        .filter_map(|i| {
            let lambda = 360.0 + i as f64;
            let cos = 1.0 / (BETA * medium.n(lambda));
            let sin = (1.0 - cos * cos).sqrt();
            let t_star = z - rho * cos / sin;
            (0.0..=1.2).contains(&t_star).then(|| {
                let speed_index = if group {
                    medium.group_index(lambda)
                } else {
                    medium.n(lambda)
                };
                t_star / (BETA * c) + rho / sin * speed_index / c
            })
        })
        .reduce(f64::min)
}

/// The tests' time bins: 40 of 0.2 ns from 0.
pub fn bins() -> TimeBins {
    TimeBins::new(0.0, 0.2, 40).unwrap()
}

/// Checks the first arrival in a time render's `frames` (one per bin of [`bins`]) at five screen
/// points of `scene` in `medium` against the closed form: within one bin, nothing lit more than a
/// bin before it, and the front moving along the screen. Returns the worst offset in bins, and that
/// of the phase-index prediction.
pub fn check_front_frames(
    scene: &RenderScene,
    medium: &RefractiveIndex,
    frames: &[cherenkov_film::Image],
) -> (i64, i64) {
    let b = bins();
    let y = 4u32;
    let lum_at = |x: u32| -> Vec<f64> {
        frames
            .iter()
            .map(|f| super::lum(f.get(x, y).unwrap()))
            .collect()
    };
    let (mut worst, mut phase_off) = (0i64, 0i64);
    for x in [2u32, 9, 16, 23, 30] {
        // Where the pixel's centre lands on the screen.
        let c = cherenkov_core::math::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let ray = scene
            .camera
            .generate_ray(c, cherenkov_core::math::Vec2::splat(0.5));
        let hit = scene.intersect(&ray).expect("the screen");
        let (py, pz) = (hit.p.y as f64, hit.p.z as f64);
        let expect = analytic_first_arrival(medium, py, pz, true)
            .unwrap_or_else(|| panic!("pixel {x}: {} is not lit", hit.p));
        let values = lum_at(x);
        let peak = values.iter().cloned().fold(0.0, f64::max);
        assert!(peak > 0.0, "pixel {x} is dark");
        let first = values.iter().position(|v| *v > 0.02 * peak).unwrap();
        let measured = b.bin_start(first as u32);
        let k_expect = b.bin_of(expect).unwrap() as i64;
        eprintln!(
            "pixel {x} (z = {pz:.3}): first light in bin {first} ({measured:.2} ns), analytic {expect:.3} ns (bin {k_expect})"
        );
        assert!(
            (first as i64 - k_expect).abs() <= 1,
            "pixel {x} (z = {pz:.3}): first light in bin {first} ({measured:.2} ns), analytic {expect:.3} ns (bin {k_expect})"
        );
        worst = worst.max((first as i64 - k_expect).abs());
        // Nothing arrives more than a bin before the front.
        assert!(values[..(k_expect - 1).max(0) as usize]
            .iter()
            .all(|v| *v == 0.0));
        let phase = analytic_first_arrival(medium, py, pz, false).unwrap();
        phase_off = phase_off.max((first as i64 - b.bin_of(phase).map_or(-99, |k| k as i64)).abs());
    }
    // The front moves: later screen points (larger z) light up later.
    let first_at = |x: u32| lum_at(x).iter().position(|l| *l > 0.0).unwrap();
    assert!(first_at(2) > first_at(30) + 5);
    (worst, phase_off)
}
