//! The scene hash (`cherenkov_render::partial::scene_hash`) is a pure function of what the scene
//! renders: the same file hashes the same on every parse (shards of it merge), and every file the
//! scene reads (PLY and OBJ meshes, spectrum files, images) changes it when its bytes change.

use cherenkov_render::partial::scene_hash;
use std::path::{Path, PathBuf};

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cherenkov-identity-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// An irregular closed mesh (an octahedron with one vertex pulled out), so subdivision has many
/// edges and a different edge order changes both the vertex order and the rounding of the sums.
const LOOP_SCENE: &str = r#"
Camera "perspective"
WorldBegin
Shape "loopsubdiv" "integer levels" 3
  "point3 P" [ 1 0 0  -1 0 0  0 1.3 0  0 -1 0  0 0 1  0 0 -0.7 ]
  "integer indices" [ 0 2 4  2 1 4  1 3 4  3 0 4  2 0 5  1 2 5  3 1 5  0 3 5 ]
"#;

#[test]
fn loop_subdivision_hashes_the_same_on_every_parse() {
    // Each HashMap gets its own random seed, so parses that iterate one disagree with each other.
    let parse = || cherenkov_scene::parse_str(LOOP_SCENE, "loop.pbrt", Path::new(".")).unwrap();
    let first = parse();
    let hash = scene_hash(&first);
    for _ in 0..8 {
        let again = parse();
        assert!(again == first, "the subdivided mesh differs between parses");
        assert_eq!(scene_hash(&again), hash);
    }
    // The same in another thread (whose hash keys are seeded apart from this one's).
    let other = std::thread::spawn(move || scene_hash(&parse()))
        .join()
        .unwrap();
    assert_eq!(other, hash);
}

fn ascii_ply(z: f32) -> String {
    format!(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
         element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 {z}\n1 0 {z}\n0 1 {z}\n3 0 1 2\n"
    )
}

/// Writes `files`, parses `scene.pbrt` and returns its hash.
fn hash_of(dir: &Path, files: &[(&str, &[u8])]) -> [u8; 32] {
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
    let scene =
        cherenkov_scene::parse_file(&dir.join("scene.pbrt")).unwrap_or_else(|e| panic!("{e}"));
    scene_hash(&scene)
}

#[test]
fn every_file_a_scene_reads_is_in_its_hash() {
    let dir = tmpdir("files");
    let scene = br#"Camera "perspective"
WorldBegin
Texture "img" "spectrum" "imagemap" "string filename" "t.png"
Material "diffuse" "texture reflectance" "img"
Shape "plymesh" "string filename" "m.ply"
Shape "objmesh" "string filename" "m.obj"
Material "dielectric" "spectrum eta" "eta.spd"
Shape "sphere"
"#;
    let obj = |z: &str| format!("v 0 0 {z}\nv 1 0 {z}\nv 0 1 {z}\nf 1 2 3\n");
    // The image is only read by the renderer; its bytes are what the hash sees.
    let png = |v: u8| vec![0x89, b'P', b'N', b'G', v];
    let base = hash_of(
        &dir,
        &[
            ("scene.pbrt", scene),
            ("m.ply", ascii_ply(0.0).as_bytes()),
            ("m.obj", obj("0").as_bytes()),
            ("eta.spd", b"400 1.5\n700 1.4\n"),
            ("t.png", &png(10)),
        ],
    );
    // Nothing changed: the same hash.
    assert_eq!(hash_of(&dir, &[]), base);
    let changes: [(&str, Vec<u8>); 4] = [
        ("m.ply", ascii_ply(0.5).into_bytes()),
        ("m.obj", obj("0.5").into_bytes()),
        ("eta.spd", b"400 1.6\n700 1.4\n".to_vec()),
        ("t.png", png(200)),
    ];
    for (name, bytes) in &changes {
        let original = std::fs::read(dir.join(name)).unwrap();
        assert_ne!(
            hash_of(&dir, &[(name, bytes)]),
            base,
            "changing {name} must change the scene hash"
        );
        // Restoring the bytes restores the hash.
        assert_eq!(hash_of(&dir, &[(name, &original)]), base, "{name}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_cherenkov_light_hashes_by_what_it_emits() {
    let hash = |params: &str| {
        let text = format!("WorldBegin\nLightSource \"cherenkov\" {params}\n");
        scene_hash(&cherenkov_scene::parse_str(&text, "c.pbrt", Path::new(".")).unwrap())
    };
    let implicit = hash("\"float energy\" [ 3 ]");
    // Defaults written out, in another order: the same light.
    let explicit = hash(
        "\"string transport\" \"straight\" \"float energy\" [ 3 ] \"string particle\" \"electron\" \
         \"integer particles\" [ 1000 ]",
    );
    assert_eq!(implicit, explicit);
    assert_ne!(implicit, hash("\"float energy\" [ 3.5 ]"));
    assert_ne!(
        implicit,
        hash("\"float energy\" [ 3 ] \"integer seed\" [ 1 ]")
    );
}
