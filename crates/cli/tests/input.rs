//! Bad input through the command line: a scene that cannot render exits non-zero, says where once
//! (`file:line:col: ...`) and writes nothing; `--strict` makes every warning such an error.

use std::path::{Path, PathBuf};
use std::process::Command;

struct Run {
    ok: bool,
    stdout: String,
    stderr: String,
}

fn cherenkov(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_cherenkov"))
        .args(args)
        .output()
        .unwrap();
    Run {
        ok: out.status.success(),
        stdout: String::from_utf8_lossy(&out.stdout).into(),
        stderr: String::from_utf8_lossy(&out.stderr).into(),
    }
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cherenkov-input-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A scene that renders in a blink: 4x4 pixels, one sample, one sphere under a point light.
const TINY: &str = "Film \"rgb\" \"integer xresolution\" 4 \"integer yresolution\" 4\n\
    Sampler \"independent\" \"integer pixelsamples\" 1\n\
    WorldBegin\n\
    LightSource \"point\" \"point3 from\" [ 0 0 -2 ]\n\
    Shape \"sphere\" \"float radius\" 0.5\n";

/// Renders `scene` (written to a file) to an EXR and returns the run and whether the image exists.
fn render(name: &str, scene: &[u8], extra: &[&str]) -> (Run, bool) {
    let dir = tmpdir(name);
    let file = dir.join("scene.pbrt");
    std::fs::write(&file, scene).unwrap();
    let out = dir.join("out.exr");
    let mut args = vec!["render", s(&file), "-o", s(&out), "-q"];
    args.extend_from_slice(extra);
    let r = cherenkov(&args);
    let written = out.exists();
    std::fs::remove_dir_all(&dir).unwrap();
    (r, written)
}

/// Counts `file:line:col: ` locations of `file` in one line.
fn locations(line: &str, file: &str) -> usize {
    line.matches(file).count()
}

#[test]
fn the_tiny_scene_renders() {
    let (r, written) = render("tiny", TINY.as_bytes(), &[]);
    assert!(r.ok && written, "{}", r.stderr);
}

#[test]
fn bad_scenes_exit_non_zero_write_nothing_and_say_where_once() {
    let cases: [(&str, Vec<u8>, &str); 6] = [
        (
            "binary",
            b"\x7fELF\x02\x01\x01\0\0\0".to_vec(),
            "scene.pbrt:1:1: expected text",
        ),
        (
            "resolution",
            TINY.replace("xresolution\" 4", "xresolution\" [ -5 ]")
                .into_bytes(),
            "scene.pbrt:1:12: expected \"xresolution\" in 1..=4294967295, found -5",
        ),
        (
            "unmatched",
            format!("{TINY}AttributeEnd\n").into_bytes(),
            "scene.pbrt:6:1: expected a AttributeBegin before this AttributeEnd",
        ),
        (
            "second-world",
            format!("{TINY}WorldBegin\n").into_bytes(),
            "scene.pbrt:6:1: expected one WorldBegin per scene",
        ),
        (
            "unknown-directive",
            format!("{TINY}Frobnicate 1 2\n").into_bytes(),
            "scene.pbrt:6:1: expected a directive",
        ),
        (
            "huge",
            TINY.replace("4 \"integer y", "100000 \"integer y")
                .replace("yresolution\" 4", "yresolution\" 100000")
                .into_bytes(),
            "which would need 1240000000000 bytes",
        ),
    ];
    for (name, scene, message) in cases {
        let (r, written) = render(name, &scene, &[]);
        assert!(!r.ok, "{name}: exit 0\n{}", r.stderr);
        assert!(!written, "{name}: an image was written");
        assert!(r.stderr.contains(message), "{name}: {}", r.stderr);
        let line = r.stderr.lines().find(|l| l.contains(message)).unwrap();
        assert_eq!(locations(line, "scene.pbrt"), 1, "{name}: {line}");
    }
}

#[test]
fn absurd_sizes_on_the_command_line_are_refused_before_allocating() {
    for (flags, message) in [
        (
            &["--resolution", "100000x100000"][..],
            "1240000000000 bytes",
        ),
        (&["--spp", "0"], "--spp: expected 1..=8388608, found 0"),
        (
            &["--integrator", "sppm", "--iterations", "10000000"],
            "--iterations",
        ),
        (&["--integrator", "sppm", "--photons", "0"], "--photons"),
    ] {
        let (r, written) = render("flags", TINY.as_bytes(), flags);
        assert!(!r.ok && !written, "{flags:?}: {}", r.stderr);
        assert!(r.stderr.contains(message), "{flags:?}: {}", r.stderr);
    }
}

#[test]
fn strict_turns_warnings_into_errors() {
    let warned = TINY.replace("\"float radius\" 0.5", "\"float radiuss\" 0.5");
    let (r, written) = render("lenient", warned.as_bytes(), &[]);
    assert!(r.ok && written, "{}", r.stderr);
    let (r, written) = render("strict", warned.as_bytes(), &["--strict"]);
    assert!(!r.ok && !written, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("scene.pbrt:5:16: unknown or unused parameter \"float radiuss\""),
        "{}",
        r.stderr
    );
    // No warning, no error.
    let (r, written) = render("strict-clean", TINY.as_bytes(), &["--strict"]);
    assert!(r.ok && written, "{}", r.stderr);

    let dir = tmpdir("info-strict");
    let file = dir.join("w.pbrt");
    std::fs::write(&file, &warned).unwrap();
    let lenient = cherenkov(&["info", s(&file)]);
    assert!(lenient.ok, "{}", lenient.stderr);
    assert!(lenient.stdout.contains("warnings: 1"), "{}", lenient.stdout);
    let strict = cherenkov(&["info", "--strict", s(&file)]);
    assert!(!strict.ok);
    assert!(strict.stderr.contains("--strict"), "{}", strict.stderr);
    std::fs::write(&file, TINY).unwrap();
    assert!(cherenkov(&["info", "--strict", s(&file)]).ok);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn info_fails_when_the_scene_cannot_render_and_says_where_once() {
    let dir = tmpdir("info-build");
    let file = dir.join("c.pbrt");
    std::fs::write(
        &file,
        "WorldBegin\nMaterial \"dielectric\" \"spectrum eta\" \"water\"\nShape \"sphere\"\n\
         LightSource \"cherenkov\" \"string particle\" \"pion-ish\" \"float energy\" 2\n",
    )
    .unwrap();
    for command in ["info", "render"] {
        let mut args = vec![command, s(&file)];
        let out = dir.join("c.exr");
        if command == "render" {
            args.extend(["-o", s(&out), "-q"]);
        }
        let r = cherenkov(&args);
        assert!(!r.ok, "{command}: exit 0\n{}{}", r.stdout, r.stderr);
        assert!(!out.exists());
        let line = r
            .stderr
            .lines()
            .find(|l| l.contains("unknown particle"))
            .unwrap_or_else(|| panic!("{command}: {}", r.stderr));
        assert_eq!(locations(line, "c.pbrt"), 1, "{command}: {line}");
        // The most precise location: the parameter, not the directive.
        assert!(line.contains("c.pbrt:4:25: "), "{command}: {line}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
