//! Writes the procedural Cherenkov scenes: scenes/cornell-cylinders.pbrt (the paper's figure 5b) and
//! scenes/reactor.pbrt (figure 6, a pool-type research reactor modelled on the Reed TRIGA Mark I).
//!
//! `cargo run -p cherenkov-render --example cherenkov_scenes [OUTPUT_DIR]` (default: the workspace's
//! scenes/). The geometry is made of closed triangle prisms (the particle tracker counts crossings of
//! closed dielectric shapes) and pbrt cylinders and disks for opaque parts.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::PathBuf;

/// A closed prism of `sides` sides around the vertical axis through (cx, cy), radius `r` to its vertices,
/// from z0 to z1, outward normals, as a pbrt triangle mesh.
fn prism(cx: f64, cy: f64, r: f64, z0: f64, z1: f64, sides: usize) -> String {
    let mut p = String::new();
    for k in 0..sides {
        let a = 2.0 * PI * k as f64 / sides as f64;
        let (x, y) = (cx + r * a.cos(), cy + r * a.sin());
        let _ = write!(p, "{x:.5} {y:.5} {z0} {x:.5} {y:.5} {z1} ");
    }
    let _ = write!(p, "{cx} {cy} {z0} {cx} {cy} {z1}");
    let (c0, c1) = (2 * sides, 2 * sides + 1);
    let mut idx = String::new();
    for k in 0..sides {
        let (a0, a1) = (2 * k, 2 * k + 1);
        let (b0, b1) = (2 * ((k + 1) % sides), 2 * ((k + 1) % sides) + 1);
        let _ = write!(
            idx,
            "{a0} {b0} {b1} {a0} {b1} {a1} {c0} {b0} {a0} {c1} {a1} {b1} "
        );
    }
    format!(
        "Shape \"trianglemesh\" \"integer indices\" [ {} ]\n    \"point3 P\" [ {p} ]\n",
        idx.trim_end()
    )
}

/// A quad as a triangle mesh with a given normal.
fn quad(c: [[f64; 3]; 4], n: [f64; 3]) -> String {
    let p: Vec<String> = c
        .iter()
        .map(|v| format!("{} {} {}", v[0], v[1], v[2]))
        .collect();
    let nn = format!("{} {} {} ", n[0], n[1], n[2]).repeat(4);
    format!(
        "Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 ] \"point3 P\" [ {} ]\n    \"normal N\" [ {} ]\n",
        p.join(" "),
        nn.trim_end()
    )
}

/// The Cornell box of scenes/cornell-beam.pbrt (2 m, z up here: floor z = 0, open towards -y).
fn cornell_box_z_up() -> String {
    let mut s = String::from(
        "MakeNamedMaterial \"white\" \"string type\" \"diffuse\" \"rgb reflectance\" [ 0.73 0.73 0.73 ]\n\
         MakeNamedMaterial \"red\" \"string type\" \"diffuse\" \"rgb reflectance\" [ 0.63 0.065 0.05 ]\n\
         MakeNamedMaterial \"green\" \"string type\" \"diffuse\" \"rgb reflectance\" [ 0.14 0.45 0.091 ]\n\
         NamedMaterial \"white\"\n",
    );
    s += &quad(
        [[-1., -1., 0.], [1., -1., 0.], [1., 1., 0.], [-1., 1., 0.]],
        [0., 0., 1.],
    );
    s += &quad(
        [[-1., -1., 2.], [-1., 1., 2.], [1., 1., 2.], [1., -1., 2.]],
        [0., 0., -1.],
    );
    s += &quad(
        [[-1., 1., 0.], [1., 1., 0.], [1., 1., 2.], [-1., 1., 2.]],
        [0., -1., 0.],
    );
    s += "NamedMaterial \"red\"\n";
    s += &quad(
        [[-1., -1., 0.], [-1., 1., 0.], [-1., 1., 2.], [-1., -1., 2.]],
        [1., 0., 0.],
    );
    s += "NamedMaterial \"green\"\n";
    s += &quad(
        [[1., -1., 0.], [1., -1., 2.], [1., 1., 2.], [1., 1., 0.]],
        [-1., 0., 0.],
    );
    s
}

fn cornell_cylinders() -> String {
    let mut s = String::from(
        "# The paper's figure 5b, written by crates/render/examples/cherenkov_scenes.rs: a small cylinder in the\n\
         # centre of a Cornell box (2 m, metres, z up) emits 1.5 MeV electrons (beta 0.97) from its surface\n\
         # towards four cylinders of different refractive index: air (below threshold: dark), water\n\
         # (n 1.33, cone 40 deg), PMMA (n 1.49, 46 deg) and N-BK7 (n 1.52, 47 deg). The wider the cone, the more\n\
         # light and the farther it spreads on the floor and walls.\n\
         # Transport: \"straight\" (the paper's model, constant beta). The electrons run about 2.5 cm above\n\
         # threshold in each target, several times their CSDA range (0.34-0.71 cm): they emit 5-9x the light\n\
         # they could before stopping, and the scene build warns with the numbers. \"string transport\"\n\
         # \"randomwalk\" gives the physical result (slowing, scattering electrons).\n\
         Integrator \"sppm\" \"integer maxdepth\" [ 6 ] \"integer iterations\" [ 32 ] \"integer photonsperiteration\" [ 300000 ]\n\
         Sampler \"independent\" \"integer pixelsamples\" [ 1 ]\n\
         PixelFilter \"box\"\n\
         Film \"rgb\" \"integer xresolution\" [ 256 ] \"integer yresolution\" [ 256 ] \"string filename\" [ \"cornell-cylinders.exr\" ]\n\
         Scale -1 1 1\n\
         LookAt 0 -6.8 1.6  0 0 0.7  0 0 1\n\
         Camera \"perspective\" \"float fov\" [ 19.5 ]\n\
         WorldBegin\n",
    );
    s += &cornell_box_z_up();
    s += "# The source: an opaque cylinder, electrons leave its side.\n\
          AttributeBegin\n\
          \x20   Material \"diffuse\" \"rgb reflectance\" [ 0.2 0.2 0.2 ]\n\
          \x20   AreaLightSource \"cherenkov\" \"string particle\" \"electron\" \"float energy\" [ 1.5 ]\n\
          \x20       \"integer particles\" [ 2000 ] \"string direction\" \"cosine\" \"float rate\" [ 3e18 ]\n\
          \x20       \"string transport\" \"straight\"\n\
          \x20   Shape \"cylinder\" \"float radius\" [ 0.05 ] \"float zmin\" [ 0.2 ] \"float zmax\" [ 0.8 ]\n\
          AttributeEnd\n";
    let targets = [
        ("air", -0.62, -0.05),
        ("water", -0.24, 0.58),
        ("pmma", 0.24, 0.58),
        ("glass-BK7", 0.62, -0.05),
    ];
    for (eta, x, y) in targets {
        let _ = write!(
            s,
            "AttributeBegin # {eta}\n    Material \"dielectric\" \"spectrum eta\" \"{eta}\"\n    {}AttributeEnd\n",
            prism(x, y, 0.2, 0.002, 1.0, 48)
        );
    }
    s
}

/// TRIGA-like fuel positions: hexagonal rings B to E (6, 12, 18, 24) at a 4.05 cm pitch, less two
/// positions for a source and a control rod: 58 elements.
fn rod_positions() -> Vec<(f64, f64)> {
    let pitch = 0.0405;
    let mut out = Vec::new();
    for ring in 1..=4usize {
        let n = 6 * ring;
        for k in 0..n {
            // Points on a hexagon of "radius" ring * pitch, evenly along its sides.
            let side = k / ring;
            let t = (k % ring) as f64 / ring as f64;
            let a0 = PI / 3.0 * side as f64;
            let a1 = PI / 3.0 * (side + 1) as f64;
            let r = ring as f64 * pitch;
            let (x0, y0) = (r * a0.cos(), r * a0.sin());
            let (x1, y1) = (r * a1.cos(), r * a1.sin());
            out.push((x0 + t * (x1 - x0), y0 + t * (y1 - y0)));
        }
    }
    // The source and one control rod take two positions of the C ring.
    out.remove(6 + 3);
    out.remove(6);
    out
}

fn reactor() -> String {
    let depth = 7.62;
    let water_top = 7.2;
    let rate = 1e19;
    let mut s = format!(
        "# The paper's figure 6, written by crates/render/examples/cherenkov_scenes.rs: a pool-type research\n\
         # reactor modelled on the Reed TRIGA Mark I (physics/REFERENCE.md): a {depth} m deep tank filled with\n\
         # water to {water_top} m, 2 m across, and at its bottom a core of 58 fuel elements (3.7 cm rods, 72 cm long)\n\
         # in hexagonal rings at a 4.05 cm pitch, inside a graphite reflector. The water is a participating\n\
         # medium, pure water (Pope & Fry absorption, Morel scattering; a research pool's water is clean): it\n\
         # absorbs the red over the 6.3 m up to the surface and scatters a little of the light on its way\n\
         # (\"float turbidity\" adds suspended particles; even 0.02 per m needs far more photons to converge).\n\
         # The electrons are Compton electrons of the 2.223 MeV gammas of neutron capture on hydrogen (a\n\
         # Klein-Nishina spectrum up to 1.99 MeV), drawn per track and emitted isotropically from every rod's\n\
         # 38 cm fuel section (half of them into the rod, which absorbs them). Seen from above the tank\n\
         # through the flat water surface, as in the photograph.\n\
         # Transport: \"randomwalk\": each electron slows and scatters from its own energy to threshold.\n\
         Integrator \"sppm\" \"integer maxdepth\" [ 8 ] \"integer iterations\" [ 32 ] \"integer photonsperiteration\" [ 300000 ] \"float radius\" [ 0.02 ]\n\
         Sampler \"independent\" \"integer pixelsamples\" [ 1 ]\n\
         PixelFilter \"box\"\n\
         Film \"rgb\" \"integer xresolution\" [ 256 ] \"integer yresolution\" [ 256 ] \"string filename\" [ \"reactor.exr\" ]\n\
         Scale -1 1 1\n\
         LookAt 0.35 -0.9 {eye}  -0.1 0.3 0.5  0 0 1\n\
         Camera \"perspective\" \"float fov\" [ 9 ]\n\
         WorldBegin\n\
         MakeNamedMaterial \"wall\" \"string type\" \"diffuse\" \"rgb reflectance\" [ 0.55 0.6 0.62 ]\n\
         MakeNamedMaterial \"rod\" \"string type\" \"conductor\" \"spectrum eta\" \"metal-Al-eta\" \"spectrum k\" \"metal-Al-k\" \"float roughness\" [ 0.3 ]\n\
         MakeNamedMaterial \"graphite\" \"string type\" \"diffuse\" \"rgb reflectance\" [ 0.25 0.25 0.25 ]\n\
         MakeNamedMaterial \"plate\" \"string type\" \"diffuse\" \"rgb reflectance\" [ 0.5 0.5 0.5 ]\n\
         # The tank: wall and floor.\n\
         AttributeBegin\n    NamedMaterial \"wall\"\n    ReverseOrientation\n    Shape \"cylinder\" \"float radius\" [ 1 ] \"float zmin\" [ 0 ] \"float zmax\" [ {depth} ]\n    ReverseOrientation\n    Shape \"disk\" \"float radius\" [ 1 ]\nAttributeEnd\n\
         # The water, a hair inside the tank.\n\
         MakeNamedMedium \"pool\" \"string type\" \"water\" \"float turbidity\" [ {turbidity} ]\n\
         AttributeBegin\n    Material \"dielectric\" \"string interior\" \"pool\" \"spectrum eta\" \"water\"\n    {}AttributeEnd\n",
        prism(0.0, 0.0, 0.998, 0.001, water_top, 96),
        eye = depth + 1.5,
        turbidity = 0.0,
    );
    s += "# The reflector around the core and the lower grid plate.\nAttributeBegin\n    NamedMaterial \"graphite\"\n    Shape \"cylinder\" \"float radius\" [ 0.24 ] \"float zmin\" [ 0.12 ] \"float zmax\" [ 0.9 ]\n    Shape \"cylinder\" \"float radius\" [ 0.34 ] \"float zmin\" [ 0.12 ] \"float zmax\" [ 0.9 ]\n    Translate 0 0 0.9\n    Shape \"disk\" \"float radius\" [ 0.34 ] \"float innerradius\" [ 0.24 ]\nAttributeEnd\n";
    s += "AttributeBegin\n    NamedMaterial \"plate\"\n    Translate 0 0 0.12\n    Shape \"disk\" \"float radius\" [ 0.24 ]\nAttributeEnd\n";
    for (i, (x, y)) in rod_positions().into_iter().enumerate() {
        let _ = write!(
            s,
            "AttributeBegin # fuel element {i}\n    NamedMaterial \"rod\"\n    Translate {x:.4} {y:.4} 0.12\n    \
             Shape \"cylinder\" \"float radius\" [ 0.0185 ] \"float zmin\" [ 0 ] \"float zmax\" [ 0.17 ]\n    \
             Shape \"cylinder\" \"float radius\" [ 0.0185 ] \"float zmin\" [ 0.55 ] \"float zmax\" [ 0.72 ]\n    \
             Translate 0 0 0.72\n    Shape \"disk\" \"float radius\" [ 0.0185 ]\n    Translate 0 0 -0.72\n    \
             AreaLightSource \"cherenkov\" \"string particle\" \"electron\"\n        \
             \"string spectrum\" \"compton\" \"float gammaenergy\" [ 2.223 ]\n        \
             \"integer particles\" [ 200 ] \"string direction\" \"isotropic\"\n        \
             \"string transport\" \"randomwalk\"\n        \
             \"float rate\" [ {rate:e} ] \"integer seed\" [ {i} ]\n    \
             Shape \"cylinder\" \"float radius\" [ 0.0185 ] \"float zmin\" [ 0.17 ] \"float zmax\" [ 0.55 ]\n\
             AttributeEnd\n"
        );
    }
    s
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes"));
    for (name, text) in [
        ("cornell-cylinders.pbrt", cornell_cylinders()),
        ("reactor.pbrt", reactor()),
    ] {
        let path = dir.join(name);
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("{}: {e}", path.display());
            std::process::exit(1);
        }
        println!("wrote {}", path.display());
    }
}
