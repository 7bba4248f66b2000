//! A proptest-driven fuzzer: mangles real scene files, a file using every directive and parameter type,
//! and PLY meshes (bit flips, token insertions, deletions, duplications, truncations) and checks that
//! the parser returns a scene or an error and never panics.
//!
//! By default it tries a few hundred inputs. `CHERENKOV_FUZZ_SECONDS=600 cargo test --release -p
//! cherenkov-scene --test fuzz -- --nocapture` runs it for ten minutes and prints how many it tried.

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

const EVERYTHING: &str = r#"
Option "integer seed" 3
ColorSpace "srgb"
LookAt 0 1 -5  0 1 0  0 1 0
Scale -1 1 1
Camera "perspective" "float fov" 40 "float lensradius" 0.01 "float screenwindow" [-1 1 -1 1]
Film "rgb" "integer xresolution" 64 "integer yresolution" 32 "float cropwindow" [0 1 0 1]
Sampler "stratified" "integer xsamples" 2 "integer ysamples" 3
PixelFilter "gaussian" "float xradius" 1 "float sigma" 0.5
Integrator "sppm" "integer maxdepth" 7 "integer photonsperiteration" 1000
MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [1 1 1]
MediumInterface "" "fog"
WorldBegin
Attribute "shape" "float radius" 0.5
Texture "checks" "spectrum" "checkerboard" "float uscale" 4 "rgb tex1" [1 0 0]
Texture "f" "float" "constant" "float value" 0.3
Texture "img" "spectrum" "imagemap" "string filename" "missing.png" "string wrap" "clamp"
MakeNamedMaterial "a" "string type" "coateddiffuse" "texture reflectance" "checks" "texture roughness" "f"
MakeNamedMaterial "b" "string type" "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k"
MakeNamedMaterial "m" "string type" "mix" "string materials" ["a" "b"] "float amount" 0.25
Material "uber" "color Kd" [0.1 0.2 0.3] "float index" 1.4
AttributeBegin
  AreaLightSource "diffuse" "blackbody L" [3000 2] "bool twosided" true
  Translate 1 2 3
  Rotate 30 0 1 0
  Shape "sphere" "float zmin" -0.2 "float zmax" 0.4 "float phimax" 270
AttributeEnd
TransformBegin
  ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1]
  CoordinateSystem "here"
  ReverseOrientation
  NamedMaterial "m"
  Shape "disk" "float innerradius" 0.1
TransformEnd
CoordSysTransform "camera"
ActiveTransform StartTime
Material "dielectric" "spectrum eta" [400 1.34 700 1.33]
Shape "cylinder" "float zmax" 2
ActiveTransform All
Material "interface"
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2] "normal N" [0 0 1 0 0 1 0 0 1]
  "point2 uv" [0 0 1 0 0 1] "float alpha" 0.5
Material "glass" "spectrum eta" "water"
Shape "bilinearmesh" "point3 P" [0 0 0 1 0 0 0 1 0 1 1 0] "integer indices" [0 1 2 3]
Shape "loopsubdiv" "integer levels" 2 "point3 P" [0 0 0 1 0 0 0 1 0 0 0 1] "integer indices" [0 1 2 0 3 1 0 2 3 1 3 2]
ObjectBegin "thing"
  Shape "sphere"
ObjectEnd
ObjectInstance "thing"
LightSource "cherenkov" "string particle" "electron" "float energy" 2 "point3 from" [0 0 0] "point3 to" [0 0 1]
LightSource "spot" "point3 from" [0 5 0] "point3 to" [0 0 0] "float coneangle" 20
LightSource "infinite" "rgb L" [0.1 0.1 0.1]
LightSource "distant" "vector3 to" [0 -1 0] "spectrum L" "stdillum-D65"
Bogus "x" [ 1 2 ]
Shape "nurbs"
WorldEnd
"#;

const DICTIONARY: &[&str] = &[
    " [ ",
    " ] ",
    "\"",
    " \"float radius\" ",
    " \"integer indices\" [ 0 1 2 ] ",
    " \"point3 P\" [ 0 0 0 ] ",
    " \"rgb L\" [ 1 1 ] ",
    " \"spectrum eta\" \"glass-BK7\" ",
    " \"blackbody L\" [ 5000 ] ",
    " \"texture Kd\" \"checks\" ",
    " \"bool twosided\" true ",
    " \"string filename\" \"models/none.ply\" ",
    " -1e38 ",
    " 1e400 ",
    " nan ",
    " 0 ",
    " 4294967296 ",
    " -7 ",
    " AttributeBegin ",
    " AttributeEnd ",
    " TransformEnd ",
    " WorldBegin ",
    " ObjectBegin \"a\" ",
    " ObjectEnd ",
    " ObjectInstance \"thing\" ",
    " Include \"world.pbrt\" ",
    " Include \"nowhere.pbrt\" ",
    " Import \"v4/world.pbrt\" ",
    " Shape \"plymesh\" \"string filename\" \"../coffee/models/Mesh000.ply\" ",
    " Scale 0 0 0 ",
    " LookAt 0 0 0 0 0 0 0 1 0 ",
    " NamedMaterial \"nothing\" ",
    " Material \"\" ",
    " MediumInterface \"fog\" ",
    " Attribute \"shape\" ",
    " \"integer levels\" 40 ",
    " \"quaternion q\" 1 ",
    "#",
    "\n",
];

#[derive(Clone, Debug)]
enum Mutation {
    Flip(usize, u8),
    Insert(usize, usize),
    Delete(usize, usize),
    Duplicate(usize, usize, usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Flip(p, b)),
        (any::<usize>(), 0..DICTIONARY.len()).prop_map(|(p, d)| Mutation::Insert(p, d)),
        (any::<usize>(), 1usize..64).prop_map(|(p, n)| Mutation::Delete(p, n)),
        (any::<usize>(), 1usize..256, any::<usize>())
            .prop_map(|(p, n, t)| Mutation::Duplicate(p, n, t)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(mut b: Vec<u8>, muts: &[Mutation], text: bool) -> Vec<u8> {
    for m in muts {
        let n = b.len().max(1);
        match *m {
            Mutation::Flip(p, v) => {
                if !b.is_empty() {
                    b[p % n] = v;
                }
            }
            Mutation::Insert(p, d) => {
                let p = p % (b.len() + 1);
                b.splice(p..p, DICTIONARY[d].bytes());
            }
            Mutation::Delete(p, k) => {
                let p = p % n;
                b.drain(p.min(b.len())..(p + k).min(b.len()));
            }
            Mutation::Duplicate(p, k, t) => {
                let p = p % n;
                let piece: Vec<u8> = b[p.min(b.len())..(p + k).min(b.len())].to_vec();
                let t = t % (b.len() + 1);
                b.splice(t..t, piece);
            }
            Mutation::Truncate(p) => {
                // Truncations are rarer in text, where they mostly hide the rest of the mutations.
                if !text || p % 4 == 0 {
                    b.truncate(p % n)
                }
            }
        }
    }
    b
}

fn small_ply(binary: bool) -> Vec<u8> {
    let fmt = if binary { "binary_big_endian" } else { "ascii" };
    let mut b = format!(
        "ply\nformat {fmt} 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
         property float u\nproperty float v\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
    )
    .into_bytes();
    let verts = [
        [0.0f32, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0, 1.0, 1.0],
        [0.0, 1.0, 0.0, 0.0, 1.0],
    ];
    for v in verts {
        if binary {
            v.iter().for_each(|x| b.extend_from_slice(&x.to_be_bytes()));
        } else {
            b.extend_from_slice(
                format!("{} {} {} {} {}\n", v[0], v[1], v[2], v[3], v[4]).as_bytes(),
            );
        }
    }
    for f in [[0i32, 1, 2], [0, 2, 3]] {
        if binary {
            b.push(3);
            f.iter().for_each(|x| b.extend_from_slice(&x.to_be_bytes()));
        } else {
            b.extend_from_slice(format!("3 {} {} {}\n", f[0], f[1], f[2]).as_bytes());
        }
    }
    b
}

#[test]
fn mangled_inputs_never_panic() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/cornell-box");
    let texts: Vec<Vec<u8>> = vec![
        EVERYTHING.as_bytes().to_vec(),
        include_bytes!("data/cornell-box/cornell-path-256.pbrt").to_vec(),
        include_bytes!("data/cornell-box/world-glass.pbrt").to_vec(),
        include_bytes!("data/cornell-box/v4/world-glass.pbrt").to_vec(),
        include_bytes!("data/volumetric-caustic/scene-v4.pbrt").to_vec(),
    ];
    let plys = [small_ply(true), small_ply(false)];
    let seconds: f64 = std::env::var("CHERENKOV_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0);
    let min_cases = 300u64;
    let strategy = (
        0..texts.len() + plys.len(),
        prop::collection::vec(mutation(), 1..8),
    );
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let start = std::time::Instant::now();
    let (mut tried, mut parsed, mut rejected) = (0u64, 0u64, 0u64);
    // Silence the default hook: a panic is reported below with the input that caused it.
    std::panic::set_hook(Box::new(|_| {}));
    while tried < min_cases || start.elapsed().as_secs_f64() < seconds {
        let (which, muts) = strategy.new_tree(&mut runner).expect("strategy").current();
        let is_text = which < texts.len();
        let seed = if is_text {
            &texts[which]
        } else {
            &plys[which - texts.len()]
        };
        let input = apply(seed.clone(), &muts, is_text);
        let result = catch_unwind(AssertUnwindSafe(|| {
            if is_text {
                cherenkov_scene::parse_str(&String::from_utf8_lossy(&input), "fuzz.pbrt", &data)
                    .is_ok()
            } else {
                cherenkov_scene::parse_ply_bytes(&input, "fuzz.ply").is_ok()
            }
        }));
        tried += 1;
        match result {
            Ok(true) => parsed += 1,
            Ok(false) => rejected += 1,
            Err(_) => {
                let _ = std::panic::take_hook();
                panic!(
                    "input {tried} panicked: {:?}",
                    String::from_utf8_lossy(&input)
                );
            }
        }
    }
    let _ = std::panic::take_hook();
    println!(
        "fuzz: {tried} inputs in {:.1} s ({parsed} parsed, {rejected} rejected with an error), no panic",
        start.elapsed().as_secs_f64()
    );
    assert!(
        parsed > 0 && rejected > 0,
        "the mutations should produce both valid and invalid inputs"
    );
}
