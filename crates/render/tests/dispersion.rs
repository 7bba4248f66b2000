//! A dispersive prism under a narrow white beam casts its colours where Snell's law puts them.
//!
//! A spot light far along +x sends a nearly collimated beam at the vertical entry face (x = 0) of a
//! prism of apex angle 30 degrees; the beam enters at normal incidence and refracts once, at the exit
//! face, onto a white wall at x = -5. The glass's index is 1.7 below 520 nm and 1.5 above 540 nm, so
//! the beam splits into a blue spot and a red one, each where Snell's law sends its index.

mod common;
use common::*;
use std::path::Path;

const L: f64 = 1.154_700_538_379_251_5; // 2 tan(30 deg): the exit face makes 30 degrees with the beam
const WALL_X: f64 = -5.0;

fn scene() -> String {
    let l = L;
    format!(
        r#"
LookAt -2 -1 0  -5 -1 0  0 1 0
Camera "orthographic" "float screenwindow" [ -3 3 -3 3 ]
Film "rgb" "integer xresolution" [ 48 ] "integer yresolution" [ 96 ]
WorldBegin
LightSource "spot" "point3 from" [ 20 0 0 ] "point3 to" [ 0 0 0 ] "float coneangle" [ 0.3 ]
    "float conedelta" [ 0.05 ] "spectrum I" [ 300 1  900 1 ] "float scale" [ 2e6 ]
AttributeBegin
  Material "dielectric" "spectrum eta" [ 360 1.7  520 1.7  540 1.5  830 1.5 ]
  Shape "trianglemesh"
    "point3 P" [ 0 1 -1  0 1 1  0 -1 1  0 -1 -1  -{l} -1 1  -{l} -1 -1 ]
    "integer indices" [ 0 1 2  0 2 3   3 2 4  3 4 5   0 5 4  0 4 1   1 4 2   0 3 5 ]
AttributeEnd
Material "diffuse" "spectrum reflectance" [ 300 0.8  900 0.8 ]
Shape "trianglemesh" "point3 P" [ -5 -5 -3  -5 3 -3  -5 3 3  -5 -5 3 ] "integer indices" [ 0 1 2  0 2 3 ]
"#
    )
}

/// Height at which the central ray lands on the wall for glass index `n` (Snell at the exit face).
fn landing_y(n: f64) -> f64 {
    // Inside the glass the ray runs along -x and meets the exit face at (-L/2, 0).
    let normal = [-2.0 / (4.0 + L * L).sqrt(), L / (4.0 + L * L).sqrt()];
    let d = [-1.0, 0.0];
    let cos_i = d[0] * normal[0] + d[1] * normal[1];
    let tangential = [d[0] - cos_i * normal[0], d[1] - cos_i * normal[1]];
    let t2 = n * n * (tangential[0] * tangential[0] + tangential[1] * tangential[1]);
    let t = [
        n * tangential[0] + (1.0 - t2).sqrt() * normal[0],
        n * tangential[1] + (1.0 - t2).sqrt() * normal[1],
    ];
    let x0 = -L / 2.0;
    (WALL_X - x0) / t[0] * t[1]
}

#[test]
fn prism_splits_white_light_at_the_angles_snell_gives() {
    let scene = build(&scene_from_str(&scene(), Path::new(".")));
    let img = sppm(&scene, &sppm_settings(24, 60_000, 0.04, 5, 3));
    let (y_blue, y_red) = (landing_y(1.7), landing_y(1.5));
    assert!(
        y_blue < y_red - 0.5,
        "the two spots must be well apart: {y_blue} {y_red}"
    );
    // Row r (0 at the top) sees world height 2 - (r + 0.5) * 6 / 96.
    let row_y = |r: u32| 2.0 - (r as f64 + 0.5) * 6.0 / img.height as f64;
    let split = 0.5 * (y_blue + y_red);
    let (mut red_spot, mut blue_spot) = ([0.0f64; 4], [0.0f64; 4]); // sum R, sum B, sum lum, sum lum*y
    for r in 0..img.height {
        let y = row_y(r);
        for x in 0..img.width {
            let p = img.pixels[(r * img.width + x) as usize];
            let l = lum(p);
            let acc = if y > split {
                &mut red_spot
            } else {
                &mut blue_spot
            };
            acc[0] += p[0] as f64;
            acc[1] += p[2] as f64;
            acc[2] += l;
            acc[3] += l * y;
        }
    }
    assert!(
        red_spot[2] > 0.0 && blue_spot[2] > 0.0,
        "both spots must be lit"
    );
    let (c_red, c_blue) = (red_spot[3] / red_spot[2], blue_spot[3] / blue_spot[2]);
    eprintln!(
        "red spot at y {c_red:.3} (Snell {y_red:.3}), blue spot at {c_blue:.3} (Snell {y_blue:.3})"
    );
    assert!(
        (c_red - y_red).abs() < 0.1,
        "red spot at {c_red}, Snell says {y_red}"
    );
    assert!(
        (c_blue - y_blue).abs() < 0.1,
        "blue spot at {c_blue}, Snell says {y_blue}"
    );
    assert!(
        red_spot[0] > 2.0 * red_spot[1],
        "the n = 1.5 spot must be red: R {} B {}",
        red_spot[0],
        red_spot[1]
    );
    assert!(
        blue_spot[1] > 2.0 * blue_spot[0],
        "the n = 1.7 spot must be blue: R {} B {}",
        blue_spot[0],
        blue_spot[1]
    );
}
