//! The contents of a Cherenkov light's track file are part of the scene's identity: shards rendered
//! from track files that differ in one row do not merge, while the same rows do.

mod partial_helpers;
use partial_helpers::*;
use std::path::Path;

/// A water box with a Cherenkov light reading `tracks.csv` next to the scene file.
const SCENE: &str = "Integrator \"sppm\"
Film \"rgb\" \"integer xresolution\" [ 16 ] \"integer yresolution\" [ 16 ]
LookAt 0 8 12  0 0 0  0 1 0
Camera \"perspective\" \"float fov\" [ 40 ]
WorldBegin
LightSource \"cherenkov\" \"string tracks\" \"tracks.csv\" \"float rate\" [ 1e12 ] \"float metersperunit\" [ 0.01 ]
AttributeBegin
    Material \"diffuse\"
    Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 ] \"point3 P\" [ -20 -3 -20 -20 -3 20 20 -3 20 20 -3 -20 ]
AttributeEnd
AttributeBegin
    Material \"dielectric\" \"spectrum eta\" \"water\"
    Shape \"trianglemesh\" \"integer indices\" [ 0 1 2 0 2 3 4 6 5 4 7 6 0 4 5 0 5 1 3 2 6 3 6 7 0 3 7 0 7 4 1 5 6 1 6 2 ]
    \"point3 P\" [ -2 -2 -2  2 -2 -2  2 2 -2  -2 2 -2  -2 -2 2  2 -2 2  2 2 2  -2 2 2 ]
AttributeEnd
";

const ROWS: &str = "event,track,particle,x,y,z,energy,time
0,1,mu-,-1.9,0,0,1000,0
0,1,mu-,1.9,0.1,0,998,0.13
0,2,e-,0,0,0,2,0
0,2,e-,0,-0.5,0.3,1.2,0.02
";

/// Renders shard `shard` of the scene in `dir` to `out`.
fn shard(dir: &Path, shard: &str, out: &str) {
    let args: Vec<String> = [
        "render",
        "s.pbrt",
        "--resolution",
        "16x16",
        "--photons",
        "2000",
        "--iterations",
        "2",
        "--seed",
        "7",
        "-q",
        "--shard",
        shard,
        "-o",
        out,
    ]
    .map(String::from)
    .to_vec();
    let o = run(dir, &args);
    assert!(o.status.success(), "render {args:?}: {}", stderr(&o));
}

#[test]
fn shards_of_different_track_files_do_not_merge() {
    let dir = scratch("track-identity");
    std::fs::write(dir.join("s.pbrt"), SCENE).unwrap();
    std::fs::write(dir.join("tracks.csv"), ROWS).unwrap();
    shard(&dir, "0/2", "a.partial");
    shard(&dir, "1/2", "b.partial");
    // The same scene file, one row of its track file changed: another scene.
    std::fs::write(dir.join("tracks.csv"), ROWS.replace("1.2,0.02", "1.1,0.02")).unwrap();
    shard(&dir, "1/2", "c.partial");
    let out = merge(&dir, &["a.partial", "c.partial", "-o", "m.exr"]);
    let err = stderr(&out);
    assert!(!out.status.success(), "parts of two track files merged");
    assert!(err.contains("another scene"), "{err}");
    assert!(err.contains("nothing was written"), "{err}");
    assert!(!dir.join("m.exr").exists());
    // The parts of one track file still merge.
    let out = merge(&dir, &["a.partial", "b.partial", "-o", "m.exr"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.join("m.exr").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
