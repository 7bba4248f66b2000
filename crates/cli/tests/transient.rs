//! `cherenkov render --time-bins`: the files of a transient render, and transient shards,
//! checkpoints and resumes that give the bits of one uninterrupted render (docs/transient.md).

mod partial_helpers;
use partial_helpers::*;

fn tank() -> String {
    repo_root()
        .join("scenes/transient-tank.pbrt")
        .display()
        .to_string()
}

fn flags(extra: &[&str]) -> Vec<String> {
    let mut f: Vec<String> = [
        "render",
        &tank(),
        "--resolution",
        "40x24",
        "--photons",
        "20000",
        "--iterations",
        "4",
        "--time-bins",
        "16",
        "--time-range",
        "10.5:14.5",
        "-q",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    f.extend(extra.iter().map(|s| s.to_string()));
    f
}

fn ok(dir: &std::path::Path, args: &[String]) {
    let out = run(dir, args);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
}

/// The bits of every frame and of the streak image beside `stem.exr`.
fn frame_bits(dir: &std::path::Path, stem: &str) -> Vec<Vec<u32>> {
    let mut v: Vec<Vec<u32>> = (0..16)
        .map(|k| exr_bits(&dir.join(format!("{stem}_{k:04}.exr"))))
        .collect();
    v.push(exr_bits(&dir.join(format!("{stem}_streak.exr"))));
    v
}

#[test]
fn a_transient_render_writes_frames_a_streak_and_an_animation() {
    let dir = scratch("transient-files");
    ok(&dir, &flags(&["-o", "t.exr", "-o", "t.png"]));
    for name in [
        "t.exr",
        "t.png",
        "t_0000.exr",
        "t_0015.png",
        "t_streak.exr",
        "t_streak.png",
        "t_anim.png",
    ] {
        assert!(dir.join(name).exists(), "{name} missing");
    }
    assert!(!dir.join("t_0016.exr").exists());
    // The front crosses the screen: some frames are lit, the first is not.
    let lit = |k: u32| {
        let img = cherenkov_film::read_exr(&dir.join(format!("t_{k:04}.exr"))).unwrap();
        img.pixels.iter().any(|p| p[1] > 0.0)
    };
    assert!(!lit(0));
    assert!((1..16).filter(|k| lit(*k)).count() >= 8);
    let streak = cherenkov_film::read_exr(&dir.join("t_streak.exr")).unwrap();
    assert_eq!((streak.width, streak.height), (40, 16));
    // The film's own bins ("integer timebins" 64 in the scene) without any flag.
    let out = run(
        &dir,
        &[
            "render".to_string(),
            tank(),
            "--resolution".into(),
            "20x12".into(),
            "--photons".into(),
            "5000".into(),
            "--iterations".into(),
            "1".into(),
            "-q".into(),
            "-o".into(),
            "f.exr".into(),
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.join("f_0063.exr").exists() && !dir.join("f_0064.exr").exists());
    // Too many pixel-bins are refused before anything is allocated.
    let mut huge = flags(&["-o", "h.exr"]);
    let at = huge.iter().position(|a| a == "16").unwrap();
    huge[at] = "100000".to_string();
    let at = huge.iter().position(|a| a == "40x24").unwrap();
    huge[at] = "2000x1000".to_string();
    let out = run(&dir, &huge);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("exceed the limit"),
        "{}",
        stderr(&out)
    );
    // The path tracer renders in time too (docs/transient.md); its renders cannot be split yet.
    let mut pt = flags(&["-o", "p.exr", "--spp", "1"]);
    pt.extend(["--integrator".to_string(), "path".to_string()]);
    ok(&dir, &pt);
    assert!(dir.join("p_0015.exr").exists() && dir.join("p_streak.exr").exists());
    pt.extend(["--shard".to_string(), "1/2".to_string()]);
    let out = run(&dir, &pt);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("need the SPPM integrator"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn transient_shards_merge_and_resumes_equal_one_render() {
    let dir = scratch("transient-shards");
    ok(&dir, &flags(&["-o", "whole.exr", "-o", "whole.partial"]));
    let whole = frame_bits(&dir, "whole");
    assert_eq!(exr_bits(&dir.join("whole.exr")).len(), 40 * 24 * 3);
    for k in 0..2 {
        ok(
            &dir,
            &flags(&[
                "--shard",
                &format!("{k}/2"),
                "--shard-mode",
                "interleaved",
                "-o",
                &format!("s{k}.partial"),
            ]),
        );
    }
    let out = merge(
        &dir,
        &["s1.partial", "s0.partial", "--complete", "-o", "merged.exr"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(frame_bits(&dir, "merged"), whole);
    assert_eq!(
        exr_bits(&dir.join("merged.exr")),
        exr_bits(&dir.join("whole.exr"))
    );
    // A checkpoint of the first half, resumed to the end.
    ok(&dir, &flags(&["--shard", "0/2", "-o", "half.partial"]));
    ok(
        &dir,
        &flags(&["--resume", "half.partial", "-o", "resumed.exr"]),
    );
    assert_eq!(frame_bits(&dir, "resumed"), whole);
    // Other time bins are other settings: no resume, no merge.
    let mut other = flags(&["--resume", "half.partial", "-o", "x.exr"]);
    let at = other.iter().position(|a| a == "10.5:14.5").unwrap();
    other[at] = "10:14".to_string();
    let out = run(&dir, &other);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("timebins"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn info_reports_the_films_time_bins_and_a_path_traced_render_writes_its_frames() {
    let dir = scratch("transient-info");
    let out = run(&dir, &["info".to_string(), tank()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        text.contains("time bins: 64 of 0.0625 ns from 10.5 ns, time at the sensor"),
        "{text}"
    );
    // The film's own bins with the path tracer.
    let args: Vec<String> = [
        "render",
        &tank(),
        "--integrator",
        "path",
        "--resolution",
        "24x16",
        "--spp",
        "1",
        "-o",
        "u.exr",
        "-q",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    ok(&dir, &args);
    assert!(dir.join("u_0063.exr").exists() && !dir.join("u_0064.exr").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
