//! End to end from scene files: the parser's output builds, and the Cornell box's geometry answers
//! as pbrt would (its light faces down into the box).

use std::path::Path;

use cherenkov_core::interaction::NONE;
use cherenkov_core::math::{Vec2, Vec3};
use cherenkov_core::ray::Ray;
use cherenkov_geometry::Geometry;

fn data(file: &str) -> cherenkov_scene::Scene {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scene/tests/data")
        .join(file);
    cherenkov_scene::parse_file(&p).unwrap()
}

#[test]
fn cornell_box_light_faces_down_and_walls_are_hit() {
    let scene = data("cornell-box/cornell-path-256.pbrt");
    let mut g = Geometry::from_scene(&scene).unwrap();
    assert_eq!(g.primitive_count(), scene.triangle_count());
    assert!(g.warnings().is_empty());
    let (lo, hi) = g.bounds();
    assert!((lo - Vec3::new(-1.0, 0.0, -1.0)).length() < 1e-3, "{lo}");
    assert!((hi - Vec3::new(1.0, 2.0, 1.0)).length() < 1e-3, "{hi}");

    let light_shape = scene
        .shapes
        .iter()
        .position(|s| s.area_light.is_some())
        .unwrap();
    let prims = g.shape_primitives(light_shape);
    assert_eq!(prims.len(), 2);
    let mut area = 0.0;
    for p in prims.clone() {
        g.set_primitive_light(p, 0);
        area += g.primitive_area(p);
        let s = g.sample_area(p, Vec2::new(0.3, 0.6));
        assert!((s.n - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-5, "{}", s.n);
        assert!((s.p.y - 1.98).abs() < 1e-5);
    }
    assert!((area - 0.47 * 0.38).abs() < 1e-5);

    // From the floor straight up: the light, its normal towards us.
    let h = g
        .intersect(&Ray::new(Vec3::new(0.0, 0.01, 0.0), Vec3::Y))
        .unwrap();
    assert!(prims.contains(&h.prim) && h.light == 0);
    assert!(h.ng.y < -0.999 && (h.p.y - 1.98).abs() < 1e-5);
    // From the camera through the opening: the back wall (its normal, as in the file, points -z).
    let h = g
        .intersect(&Ray::new(
            Vec3::new(0.0, 1.0, 6.8),
            Vec3::new(0.9, 0.0, -7.8),
        ))
        .unwrap();
    assert_eq!(h.light, NONE);
    assert!((h.p.z + 1.0).abs() < 1e-4 && h.ng.z < -0.999, "{h:?}");
    assert_eq!(
        scene.materials[h.material as usize].name, "BackWall",
        "material index follows the shape"
    );
    // The light is visible from the middle of the box, not from behind the tall box's top.
    let mid = Vec3::new(0.0, 1.0, 0.0);
    let s = g.sample_toward(prims.start, mid, Vec2::splat(0.5)).unwrap();
    assert!(!g.occluded(&Ray {
        o: mid,
        d: s.p - mid,
        t_max: 1.0 - 1e-3
    }));
}

#[test]
fn veach_mis_builds() {
    let scene = data("veach-mis/scene.pbrt");
    let g = Geometry::from_scene(&scene).unwrap();
    assert!(g.primitive_count() >= scene.triangle_count());
    let (lo, hi) = g.bounds();
    assert!((hi - lo).min_element() > 0.0);
}
