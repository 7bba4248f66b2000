//! `cherenkov merge` and `render --resume` refuse what does not belong together or is damaged, with
//! a clear message, a non-zero exit and nothing written.

mod partial_helpers;
use partial_helpers::*;
use std::path::Path;

/// Runs a merge that must fail, and checks its message and that `m.exr` was not written.
fn refused(dir: &Path, args: &[&str], expect: &str) {
    let _ = std::fs::remove_file(dir.join("m.exr"));
    let mut a = args.to_vec();
    a.extend(["-o", "m.exr"]);
    let out = merge(dir, &a);
    let err = stderr(&out);
    assert!(!out.status.success(), "merge {args:?} was accepted");
    assert!(
        err.contains(expect),
        "merge {args:?}: expected '{expect}' in: {err}"
    );
    assert!(err.contains("nothing was written"), "{err}");
    assert!(!dir.join("m.exr").exists(), "merge {args:?} wrote an image");
}

#[test]
fn merge_refuses_other_scenes_settings_overlaps_versions_and_damage() {
    let dir = scratch("refusals");
    let flags = small(6);
    render(&dir, &flags, &["--shard", "0/2", "-o", "a.partial"]);
    render(&dir, &flags, &["--shard", "1/2", "-o", "b.partial"]);
    // The same shard of another scene (the Cornell box without the glass sphere).
    let other_scene = repo_root().join("crates/scene/tests/data/cornell-box/cornell-sppm-256.pbrt");
    let mut args = vec!["render".to_string(), other_scene.display().to_string()];
    args.extend(flags.iter().cloned());
    args.extend(["--shard", "1/2", "-o", "other-scene.partial"].map(String::from));
    assert!(run(&dir, &args).status.success());
    // Other settings: photons, seed.
    let more_photons = with(&flags, "--photons", "3001");
    render(
        &dir,
        &more_photons,
        &["--shard", "1/2", "-o", "photons.partial"],
    );
    let seed = with(&flags, "--seed", "8");
    render(&dir, &seed, &["--shard", "1/2", "-o", "seed.partial"]);
    // Overlap: shard 1 of 3 shares iterations with shard 0 of 2.
    render(&dir, &flags, &["--shard", "1/3", "-o", "c.partial"]);

    refused(&dir, &["a.partial", "other-scene.partial"], "another scene");
    refused(
        &dir,
        &["a.partial", "photons.partial"],
        "photons 3001, expected 3000",
    );
    refused(&dir, &["a.partial", "seed.partial"], "seed 8, expected 7");
    refused(
        &dir,
        &["a.partial", "c.partial"],
        "overlap: both hold iterations 2..3",
    );
    refused(&dir, &["a.partial", "a.partial"], "overlap");
    refused(
        &dir,
        &["a.partial", "--complete"],
        "iterations 3..6 of 0..6 are in no partial",
    );

    let good = std::fs::read(dir.join("b.partial")).unwrap();
    // Another format version.
    let mut v = good.clone();
    v[8..12].copy_from_slice(&3u32.to_le_bytes());
    std::fs::write(dir.join("v3.partial"), &v).unwrap();
    refused(&dir, &["a.partial", "v3.partial"], "format version 3");
    // The version before the time axis is refused with a reason.
    v[8..12].copy_from_slice(&1u32.to_le_bytes());
    std::fs::write(dir.join("v1.partial"), &v).unwrap();
    refused(
        &dir,
        &["a.partial", "v1.partial"],
        "version 1 (written before time-resolved rendering)",
    );
    // Truncated at a few places, and one flipped bit in the pixel data.
    for cut in [0, 5, 100, good.len() / 2, good.len() - 1] {
        std::fs::write(dir.join("cut.partial"), &good[..cut]).unwrap();
        let expect = if cut < 12 { "magic" } else { "truncated" };
        refused(&dir, &["a.partial", "cut.partial"], expect);
    }
    let mut flipped = good.clone();
    let at = good.len() - 500;
    flipped[at] ^= 4;
    std::fs::write(dir.join("flip.partial"), &flipped).unwrap();
    refused(&dir, &["a.partial", "flip.partial"], "corrupt");
    std::fs::write(dir.join("text.partial"), "P3\n1 1\n255\n").unwrap();
    refused(&dir, &["text.partial"], "wrong magic number");
    refused(&dir, &["a.partial", "missing.partial"], "cannot read");
    // The intact pair still merges.
    let out = merge(&dir, &["a.partial", "b.partial", "-o", "m.exr"]);
    assert!(out.status.success(), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_iterations_are_reported_and_refused_with_complete() {
    let dir = scratch("missing");
    let flags = small(6);
    render(&dir, &flags, &["--shard", "0/3", "-o", "a.partial"]);
    render(&dir, &flags, &["--shard", "2/3", "-o", "c.partial"]);
    let out = merge(&dir, &["a.partial", "c.partial", "-o", "m.exr"]);
    assert!(out.status.success());
    assert!(
        stderr(&out).contains("iterations 2..4 of 0..6 are in no partial (2 of 6 missing)"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_file(dir.join("m.exr")).unwrap();
    refused(&dir, &["a.partial", "c.partial", "--complete"], "2..4");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn render_refuses_what_cannot_be_split_or_resumed() {
    let dir = scratch("render-refusals");
    let flags = small(4);
    render(&dir, &flags, &["--shard", "0/2", "-o", "a.partial"]);
    let try_render_with = |flags: &[String], extra: &[&str]| {
        let mut args = vec!["render".to_string(), cornell().display().to_string()];
        args.extend(flags.iter().cloned());
        args.extend(extra.iter().map(|s| s.to_string()));
        let out = run(&dir, &args);
        assert!(!out.status.success(), "render {extra:?} was accepted");
        assert!(!dir.join("x.exr").exists());
        stderr(&out)
    };
    let try_render = |extra: &[&str]| try_render_with(&flags, extra);
    let e = try_render_with(
        &with(&flags, "--seed", "9"),
        &["--resume", "a.partial", "-o", "x.exr"],
    );
    assert!(
        e.contains("cannot resume") && e.contains("seed 7, expected 9"),
        "{e}"
    );
    let e = try_render(&["--resume", "a.partial", "--shard", "1/2", "-o", "x.exr"]);
    assert!(
        e.contains("holds iterations 0..2 but this render covers 2..4"),
        "{e}"
    );
    let e = try_render(&["--shard", "2/2", "-o", "x.exr"]);
    assert!(e.contains("0 <= K < N"), "{e}");
    let e = try_render_with(
        &with(&flags, "--integrator", "path"),
        &["--shard", "0/2", "-o", "x.exr"],
    );
    assert!(e.contains("need the SPPM integrator"), "{e}");
    let e = try_render(&[
        "--checkpoint-every",
        "0",
        "--checkpoint",
        "c.partial",
        "-o",
        "x.exr",
    ]);
    assert!(e.contains("1 or more"), "{e}");
    // pbrt's per-pixel radius update cannot be split.
    let pixel_scene = dir.join("pixel.pbrt");
    let text = std::fs::read_to_string(cornell()).unwrap().replace(
        "Integrator \"sppm\"",
        "Integrator \"sppm\" \"string radiusupdate\" \"pixel\"",
    );
    let world = cornell().parent().unwrap().join("world-glass.pbrt");
    let text = text.replace(
        "\"world-glass.pbrt\"",
        &format!("{:?}", world.display().to_string()),
    );
    std::fs::write(&pixel_scene, text).unwrap();
    let mut args = vec!["render".to_string(), pixel_scene.display().to_string()];
    args.extend(flags.iter().cloned());
    args.extend(["--shard", "0/2", "-o", "x.partial"].map(String::from));
    let out = run(&dir, &args);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("cannot be sharded"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A 200-byte partial with a valid checksum whose header claims 2^60 pixels (and holds none): the
/// pixel byte count 2^60 * 112 wraps to 0 in 64 bits, so an unchecked reader allocates 2^60 pixels.
fn crafted_huge_partial() -> Vec<u8> {
    use cherenkov_film::PixelBounds;
    use cherenkov_render::partial::identity::sha256;
    use cherenkov_render::partial::{IterationSet, Partial, RenderIdentity};
    let side = 1u32 << 30;
    let p = Partial {
        identity: RenderIdentity {
            scene_hash: [1; 32],
            settings: String::new(),
        },
        seed: 1,
        total_iterations: 1,
        photons_per_iteration: 1,
        photons: 0,
        iterations: IterationSet::new(),
        rejected: 0,
        render_seconds: 0.0,
        full: (side, side),
        bounds: PixelBounds {
            x0: 0,
            y0: 0,
            x1: side,
            y1: side,
        },
        sums: Vec::new(),
        time: None,
    };
    let mut b = p.encode();
    b.truncate(b.len() - 32);
    // The pixel count sits before the time axis's bin count (4 bytes, 0).
    let at = b.len() - 4 - 8;
    b[at..at + 8].copy_from_slice(&(1u64 << 60).to_le_bytes());
    let digest = sha256(&b);
    b.extend_from_slice(&digest);
    assert_eq!(b.len(), 200);
    b
}

#[test]
fn merge_refuses_a_crafted_pixel_count_cleanly() {
    let dir = scratch("huge-count");
    std::fs::write(dir.join("huge.partial"), crafted_huge_partial()).unwrap();
    for out in ["m.exr", "m.partial"] {
        let o = merge(&dir, &["huge.partial", "-o", out]);
        let err = stderr(&o);
        assert!(!o.status.success(), "merge accepted the crafted file");
        assert!(!err.contains("panicked"), "{err}");
        assert!(
            err.contains("huge.partial") && err.contains("0 bytes of pixel data"),
            "{err}"
        );
        assert!(err.contains("nothing was written"), "{err}");
        assert!(!dir.join(out).exists());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
