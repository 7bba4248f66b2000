//! `cherenkov info` lists the warnings of the scene build with the parser's, such as straight tracks that outrun their
//! particle's CSDA range in scenes/cornell-beam.pbrt, and `cherenkov render` prints the same warning.

use std::path::Path;
use std::process::Command;

fn cornell_beam() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/cornell-beam.pbrt")
}

#[test]
fn info_reports_straight_tracks_that_outrun_their_range() {
    let out = Command::new(env!("CARGO_BIN_EXE_cherenkov"))
        .arg("info")
        .arg(cornell_beam())
        .output()
        .unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .find(|l| l.contains("straight tracks keep beta"))
        .unwrap_or_else(|| panic!("no range warning in\n{stdout}"));
    for part in [
        "cornell-beam.pbrt:20:",
        "over 1.20",
        "CSDA range in water is 0.98",
        "before it stops (15",
        "\"string transport\" \"randomwalk\"",
    ] {
        assert!(line.contains(part), "missing {part:?} in {line}");
    }
}

#[test]
fn render_prints_the_same_warning() {
    let dir = std::env::temp_dir().join(format!("cherenkov-info-tracks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_cherenkov"))
        .args([
            "render",
            "--resolution",
            "4x4",
            "--spp",
            "1",
            "--integrator",
            "path",
            "-o",
        ])
        .arg(dir.join("beam.exr"))
        .arg(cornell_beam())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("straight tracks keep beta 0.9791 (2 MeV electron) over 1.20"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
