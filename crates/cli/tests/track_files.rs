//! Track files on the command line: their contents are part of the scene's identity (shards rendered
//! from track files that differ in one row do not merge, while the same rows do), and `cherenkov info`
//! reports what the file's tracks are.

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

#[test]
fn info_reports_what_the_tracks_of_a_file_are() {
    let dir = scratch("track-info");
    std::fs::write(dir.join("s.pbrt"), SCENE).unwrap();
    std::fs::write(dir.join("tracks.csv"), ROWS).unwrap();
    let out = run(&dir, &["info".to_string(), "s.pbrt".to_string()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let line = text
        .lines()
        .find(|l| l.contains("light 0:"))
        .unwrap_or_else(|| panic!("{text}"));
    // The particles, events and energies of the file, not the light's unused 2 MeV electron.
    assert!(
        line.contains("track file: 1 event, 2 tracks (1 muon, 1 electron)"),
        "{line}"
    );
    assert!(
        line.contains("kinetic energy 1.2000-1000.0000 MeV along the steps"),
        "{line}"
    );
    assert!(!line.contains("2.0000 MeV (beta"), "{line}");
    assert!(line.contains("photons per event"), "{line}");
    // Angles from the betas along the steps: the muon's cone (beta 0.9954) is wider than a 2 MeV
    // electron's (beta 0.9791, at most 40.74 degrees in water).
    let angles = line.split("Cherenkov angle ").nth(1).unwrap();
    let hi: f64 = angles.split(['-', ' ']).nth(1).unwrap().parse().unwrap();
    assert!(hi > 41.5 && hi < 42.0, "{line}");
    std::fs::remove_dir_all(&dir).unwrap();
}
