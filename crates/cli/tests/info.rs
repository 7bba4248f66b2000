//! `cherenkov info` on a real scene, on a scene with warnings, and on a malformed one.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scene_data(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scene/tests/data")
        .join(p)
}

fn info(path: &Path) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cherenkov"))
        .arg("info")
        .arg(path)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn prints_what_the_cornell_box_holds() {
    let (ok, out, _) = info(&scene_data("cornell-box/cornell-path-256.pbrt"));
    assert!(ok);
    for line in [
        "camera: perspective, fov 19.5, at (0, 1, 6.8) looking along (0, 0, -1)",
        "film: 256x256, crop window [0 1 0 1], output \"cornell-path-256.exr\"",
        "sampler: sobol, 64 samples per pixel",
        "filter: triangle, radius 1 x 1",
        "integrator: path, max depth 5",
        "shapes: 8 (8 mesh)",
        "triangles: 36",
        "materials: 8 (8 diffuse)",
        "lights: 0, area-light shapes: 1",
        "warnings: 0",
    ] {
        assert!(out.contains(line), "missing {line:?} in\n{out}");
    }
}

fn tmp(name: &str, text: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("cherenkov-info-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn lists_warnings_with_locations() {
    let p = tmp(
        "warn.pbrt",
        "WorldBegin\nShape \"sphere\" \"float radiuss\" 2\nMaterial \"velvet\"\nShape \"sphere\"\n",
    );
    let (ok, out, _) = info(&p);
    assert!(ok);
    assert!(out.contains("warnings: 2"), "{out}");
    assert!(
        out.contains(":2:16: unknown or unused parameter \"float radiuss\""),
        "{out}"
    );
    assert!(
        out.contains(
            ":3:1: unknown material \"velvet\"; diffuse with reflectance 0.5 is used instead"
        ),
        "{out}"
    );
    std::fs::remove_file(p).unwrap();
}

#[test]
fn malformed_scene_exits_non_zero_with_location() {
    let p = tmp("bad.pbrt", "WorldBegin\n  Translate 1 oops 3\n");
    let (ok, out, err) = info(&p);
    assert!(!ok);
    assert!(out.is_empty());
    assert!(
        err.contains("bad.pbrt:2:15: expected Translate dx dy dz (number 2 of 3), found 'oops'"),
        "{err}"
    );
    std::fs::remove_file(p).unwrap();
    let (ok, _, err) = info(Path::new("/nonexistent/scene.pbrt"));
    assert!(!ok && err.contains("expected a readable file"), "{err}");
}
