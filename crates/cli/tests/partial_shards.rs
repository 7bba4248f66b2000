//! Merging N shards (N = 1, 2, 3, 7; contiguous and interleaved) gives the bits of one uninterrupted
//! render: the film's sums are exact integers, so no summation-order bound is needed.

mod partial_helpers;
use partial_helpers::*;

const ITERATIONS: u32 = 14;

#[test]
fn merged_shards_are_bit_identical_to_one_render() {
    let dir = scratch("shards");
    let flags = small(ITERATIONS);
    render(&dir, &flags, &["-o", "whole.exr", "-o", "whole.partial"]);
    let whole = exr_bits(&dir.join("whole.exr"));
    let whole_sums = sums(&dir.join("whole.partial"));
    assert!(
        whole.iter().any(|&b| f32::from_bits(b) > 0.0),
        "the image is not black"
    );
    for (n, mode) in [
        (1, "contiguous"),
        (2, "contiguous"),
        (3, "contiguous"),
        (7, "contiguous"),
        (3, "interleaved"),
    ] {
        let mut parts = Vec::new();
        for k in 0..n {
            let name = format!("{mode}-{k}-of-{n}.partial");
            render(
                &dir,
                &flags,
                &[
                    "--shard",
                    &format!("{k}/{n}"),
                    "--shard-mode",
                    mode,
                    "-o",
                    &name,
                ],
            );
            parts.push(name);
        }
        // Merge in reverse order: the order of additions does not matter either.
        parts.reverse();
        let image = format!("merged-{mode}-{n}.exr");
        let mut args: Vec<&str> = parts.iter().map(String::as_str).collect();
        args.extend(["--complete", "-o", &image, "-o", "merged.partial"]);
        let out = merge(&dir, &args);
        assert!(out.status.success(), "{}", stderr(&out));
        assert_eq!(exr_bits(&dir.join(&image)), whole, "N = {n} ({mode})");
        assert_eq!(
            sums(&dir.join("merged.partial")),
            whole_sums,
            "N = {n} ({mode})"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn merges_of_merges_and_pngs_match_too() {
    let dir = scratch("merge-tree");
    let flags = small(6);
    render(&dir, &flags, &["-o", "whole.exr", "-o", "whole.png"]);
    for k in 0..3 {
        render(
            &dir,
            &flags,
            &["--shard", &format!("{k}/3"), "-o", &format!("p{k}.partial")],
        );
    }
    let out = merge(&dir, &["p0.partial", "p2.partial", "-o", "p02.partial"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("iterations 2..4 of 0..6 are in no partial"),
        "{}",
        stderr(&out)
    );
    let out = merge(
        &dir,
        &["p02.partial", "p1.partial", "-o", "m.exr", "-o", "m.png"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        exr_bits(&dir.join("m.exr")),
        exr_bits(&dir.join("whole.exr"))
    );
    assert_eq!(
        std::fs::read(dir.join("m.png")).unwrap(),
        std::fs::read(dir.join("whole.png")).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shards_of_the_cherenkov_beam_scene_merge_bit_identically() {
    // Particle tracks are sampled when the scene is built: every process must build the same ones.
    let dir = scratch("beam-shards");
    let scene = repo_root().join("scenes/cornell-beam.pbrt");
    let mut flags = vec![scene.display().to_string()];
    flags.extend(small(5));
    let render_with = |extra: &[&str]| {
        let mut args = vec!["render".to_string()];
        args.extend(flags.iter().cloned());
        args.extend(extra.iter().map(|s| s.to_string()));
        let out = run(&dir, &args);
        assert!(out.status.success(), "{}", stderr(&out));
    };
    render_with(&["-o", "whole.partial"]);
    for k in 0..3 {
        render_with(&["--shard", &format!("{k}/3"), "-o", &format!("p{k}.partial")]);
    }
    let out = merge(
        &dir,
        &["p0.partial", "p1.partial", "p2.partial", "-o", "m.partial"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let whole = sums(&dir.join("whole.partial"));
    assert!(
        whole.iter().any(|p| p.rgb[2] > 0),
        "the beam lights the box"
    );
    assert_eq!(sums(&dir.join("m.partial")), whole);
    std::fs::remove_dir_all(&dir).unwrap();
}
