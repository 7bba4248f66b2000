//! SPPM deposits photons only on surfaces with a non-specular part, where its visible points are: a
//! photon on a glass surface within the search radius of a floor is not light arriving at the floor.
//! (The built-in example's water block sits 2 mm above its floor; photons bouncing inside the water
//! at its bottom face were counted on the floor below.)

mod common;
use common::*;
use std::path::Path;

/// A glass slab lying 2 mm above a diffuse floor (well within the search radius), seen from above and
/// lit by an area light over it: the floor under the slab in SPPM against the path tracer.
#[test]
fn photons_on_glass_just_above_a_floor_do_not_count_on_the_floor() {
    // The slab: a closed box, faces pointing outward, from z = 0.002 to z = 0.3.
    let (lo, hi) = (0.002, 0.3);
    let text = format!(
        r#"
LookAt 0 0 1.6  0 0 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
Film "rgb" "integer xresolution" [ 24 ] "integer yresolution" [ 24 ]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 4 4 4 ]
  Shape "trianglemesh" "point3 P" [ -1 -1 2.2  -1 1 2.2  1 1 2.2  1 -1 2.2 ]
    "integer indices" [ 0 1 2  0 2 3 ]
AttributeEnd
AttributeBegin
  Material "dielectric" "float eta" [ 1.5 ]
  Shape "trianglemesh" "point3 P" [ -4 -4 {lo}  4 -4 {lo}  4 4 {lo}  -4 4 {lo}  -4 -4 {hi}  4 -4 {hi}  4 4 {hi}  -4 4 {hi} ]
    "integer indices" [ 0 2 1  0 3 2  4 5 6  4 6 7  0 1 5  0 5 4  1 2 6  1 6 5  2 3 7  2 7 6  3 0 4  3 4 7 ]
AttributeEnd
Material "diffuse" "rgb reflectance" [ 0.5 0.5 0.5 ]
Shape "trianglemesh" "point3 P" [ -5 -5 0  5 -5 0  5 5 0  -5 5 0 ] "integer indices" [ 0 1 2  0 2 3 ]
"#
    );
    let scene = build(&scene_from_str(&text, Path::new(".")));
    let path_img = path(&scene, 256, 8, 1);
    let sppm_img = sppm(&scene, &sppm_settings(64, 10_000, 0.05, 8, 1));
    let (w, h) = (path_img.width, path_img.height);
    let p = mean_lum(&path_img, w / 4, h / 4, 3 * w / 4, 3 * h / 4);
    let s = mean_lum(&sppm_img, w / 4, h / 4, 3 * w / 4, 3 * h / 4);
    eprintln!(
        "floor under the slab: SPPM {s:.5}, path {p:.5}, ratio {:.4}",
        s / p
    );
    assert!(p > 0.05, "the light reaches the floor: {p}");
    assert!(
        (s / p - 1.0).abs() < 0.06,
        "SPPM {s:.5} vs path {p:.5}: ratio {:.4}",
        s / p
    );
}
