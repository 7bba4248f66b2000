//! When a Cherenkov light's particles fly and when their light can first reach the camera, for
//! `cherenkov info` and for choosing a transient render's time range (docs/transient.md).

use super::light::CherenkovLight;
use crate::light::Light;
use crate::scene::RenderScene;
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_physics::constants::SPEED_OF_LIGHT_CM_PER_NS;
use cherenkov_physics::BandGrid;

/// Points per emitting segment at which the first arrival is evaluated (ends included).
const POINTS_PER_SEGMENT: usize = 17;

/// The times of one light: the particles' span and the earliest arrival at the camera, ns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTimes {
    /// Earliest and latest particle time on a segment above threshold.
    pub particles_ns: (f64, f64),
    /// The earliest time light can reach the camera's position: the minimum over points of the
    /// emitting segments of emission time + straight distance x the smallest group index of the
    /// segment's medium over 360-830 nm / c. An estimate, not a bound: it ignores the cone (light
    /// leaves only at the Cherenkov angle, so the straight line is usually not a light path, which
    /// makes it early) and counts the whole distance in the segment's medium (late where the
    /// camera sits in air).
    pub first_arrival_ns: f64,
    /// The same bound for the whole span: the latest emission's straight-line arrival.
    pub last_direct_arrival_ns: f64,
}

/// The times of `light`, with the camera at `camera` (scene units).
pub fn light_times(light: &CherenkovLight, camera: Vec3) -> Option<LightTimes> {
    let segments = light.emitting_segments();
    let ns_per_unit = light.meters_per_unit() * 100.0 / SPEED_OF_LIGHT_CM_PER_NS;
    let mut out: Option<LightTimes> = None;
    let band = BandGrid::VISIBLE.band;
    for (k, (a, d, l)) in segments.iter().enumerate() {
        // Only segments above threshold somewhere in the band emit.
        let beta = light.segment_beta(k).map_or(0.0, |(b0, b1)| b0.max(b1));
        let n_max = light
            .emission_index(k)
            .map_or(1.0, |ri| ri.max_n_in(band.from_nm, band.to_nm));
        if !(beta * n_max > 1.0) {
            continue;
        }
        let ng_min = light.emission_index(k).map_or(1.0, |ri| {
            BandGrid::VISIBLE
                .points()
                .map(|lambda| ri.group_index(lambda))
                .fold(f64::INFINITY, f64::min)
        });
        for i in 0..POINTS_PER_SEGMENT {
            let p = *a + *d * (*l * i as f32 / (POINTS_PER_SEGMENT - 1) as f32);
            let t = light.emission_time_ns(k, p);
            let arrival = t + (camera - p).length() as f64 * ng_min * ns_per_unit;
            let o = out.get_or_insert(LightTimes {
                particles_ns: (t, t),
                first_arrival_ns: arrival,
                last_direct_arrival_ns: arrival,
            });
            o.particles_ns = (o.particles_ns.0.min(t), o.particles_ns.1.max(t));
            o.first_arrival_ns = o.first_arrival_ns.min(arrival);
            o.last_direct_arrival_ns = o.last_direct_arrival_ns.max(arrival);
        }
    }
    out
}

/// One line per Cherenkov light of `scene`: its particles' time span and the first arrival at the
/// camera (`cherenkov info`).
pub fn time_summary(scene: &RenderScene) -> String {
    let camera = scene
        .camera
        .generate_ray(
            Vec2::new(
                scene.film.x_resolution as f32 * 0.5,
                scene.film.y_resolution as f32 * 0.5,
            ),
            Vec2::splat(0.5),
        )
        .o;
    let mut s = String::new();
    for (i, l) in scene.lights.iter().enumerate() {
        let Light::Cherenkov(c) = l else { continue };
        match light_times(c, camera) {
            Some(t) => s += &format!(
                "  light {i} times: particles emit from {:.4} to {:.4} ns; light reaches the camera from {:.4} ns (straight-line estimate; last straight arrival {:.4} ns)\n",
                t.particles_ns.0, t.particles_ns.1, t.first_arrival_ns, t.last_direct_arrival_ns
            ),
            None => s += &format!("  light {i} times: no emitting segments\n"),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn a_beam_in_water_reports_its_flight_and_first_light() {
        // A beta 0.9 beam from the origin along +z over 1 m of water; the camera 2 m to the side.
        let text = r#"
LookAt -2 0 0.5  0 0 0.5  0 1 0
Camera "perspective" "float fov" [ 30 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
WorldBegin
LightSource "cherenkov" "float beta" [ 0.9 ] "point3 from" [ 0 0 0 ] "point3 to" [ 0 0 1 ]
    "float maxlength" [ 1 ] "integer particles" [ 1 ] "string transport" "straight"
AttributeBegin
    Material "dielectric" "spectrum eta" "water"
    Shape "sphere" "float radius" [ 5 ]
AttributeEnd
"#;
        let desc = cherenkov_scene::parse_str(text, "t.pbrt", Path::new(".")).unwrap();
        let scene = RenderScene::build(&desc).unwrap();
        let Light::Cherenkov(c) = &scene.lights[0] else {
            panic!()
        };
        let t = light_times(c, Vec3::new(-2.0, 0.0, 0.5)).unwrap();
        let c_m = SPEED_OF_LIGHT_CM_PER_NS / 100.0;
        assert!(t.particles_ns.0.abs() < 1e-6);
        assert!((t.particles_ns.1 - 1.0 / (0.9 * c_m)).abs() < 1e-4, "{t:?}");
        // The first light: from the beam's start, 2.06 m away, at the group velocity (the smallest
        // n_g of water over the band is at the red end, about 1.344).
        let ng = cherenkov_physics::RefractiveIndex::named("water")
            .unwrap()
            .group_index(830.0);
        let expect = (4.0f64 + 0.25).sqrt() * ng / c_m;
        assert!(
            (t.first_arrival_ns - expect).abs() < 0.02,
            "{t:?} vs {expect}"
        );
        assert!(time_summary(&scene).contains("light reaches the camera from"));
    }
}
