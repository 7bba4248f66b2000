//! Checkpoints: a render killed with SIGKILL at random moments and resumed gives the bits of an
//! uninterrupted render; SIGTERM and Ctrl-C write a checkpoint and exit 0; a resumed checkpoint
//! finishes the same image.

mod partial_helpers;
use partial_helpers::*;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// A render of `iterations` that keeps a checkpoint, resuming it if it exists.
fn checkpointed(dir: &Path, iterations: u32, every: &str, quiet: bool) -> Child {
    let mut flags = small(iterations);
    if !quiet {
        flags.retain(|f| f != "-q");
    }
    let mut cmd = Command::new(BIN);
    cmd.current_dir(dir)
        .arg("render")
        .arg(cornell())
        .args(&flags)
        .args(["--checkpoint", "ck.partial", "--checkpoint-every", every])
        .args(["-o", "final.exr"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if dir.join("ck.partial").exists() {
        cmd.args(["--resume", "ck.partial"]);
    }
    cmd.spawn().unwrap()
}

/// A small xorshift generator: the kill delays are random but the same on every run.
struct Delays(u64);

impl Delays {
    fn next_ms(&mut self, max: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % max
    }
}

/// Iterations held by the checkpoint in `dir` (0 when there is none).
fn checkpoint_iterations(dir: &Path) -> u64 {
    let path = dir.join("ck.partial");
    if !path.exists() {
        return 0;
    }
    cherenkov_render::partial::Partial::read(&path)
        .unwrap_or_else(|e| panic!("a checkpoint on disk is always whole: {e}"))
        .iterations
        .len()
}

#[test]
fn sigkill_at_random_moments_then_resume_gives_the_uninterrupted_image() {
    let dir = scratch("sigkill");
    const N: u32 = 40;
    /// Kills that must land mid-render (the process still running, its checkpoint incomplete).
    const WANTED: u32 = 3;
    /// Bound on the attempts.
    const TRIES: u32 = 20;
    render(&dir, &small(N), &["-o", "whole.exr"]);
    let mut delays = Delays(0x9e37_79b9_7f4a_7c15);
    let mut landed = 0;
    let mut tries = 0;
    while landed < WANTED && tries < TRIES {
        tries += 1;
        let before = checkpoint_iterations(&dir);
        let mut child = checkpointed(&dir, N, "1", true);
        // Wait until this run has written a checkpoint of its own (it holds more iterations than
        // the one it resumed), then kill it at a random moment: while rendering, while writing a
        // checkpoint, or after it finished.
        let mut exited = false;
        for _ in 0..10_000 {
            if child.try_wait().unwrap().is_some() {
                exited = true;
                break;
            }
            if checkpoint_iterations(&dir) > before {
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        std::thread::sleep(Duration::from_millis(delays.next_ms(15)));
        exited |= child.try_wait().unwrap().is_some();
        child.kill().unwrap_or_default();
        let status = child.wait().unwrap();
        // Whatever the moment, the checkpoint on disk is whole (it is renamed into place).
        let held = checkpoint_iterations(&dir);
        let mid_render = !exited && !status.success() && held < u64::from(N);
        eprintln!(
            "try {tries}: checkpoint held {before}, now {held} of {N}; {}",
            if mid_render {
                "killed mid-render"
            } else {
                "the render finished first"
            }
        );
        if mid_render {
            assert!(held > before, "the checkpoint did not advance");
            landed += 1;
        } else {
            // Complete: nothing left to interrupt; start over from nothing.
            std::fs::remove_file(dir.join("ck.partial")).unwrap_or_default();
        }
    }
    assert_eq!(
        landed, WANTED,
        "only {landed} of {tries} kills landed mid-render"
    );
    // The last try was a kill mid-render: resuming its checkpoint runs to the end.
    assert!(checkpoint_iterations(&dir) < u64::from(N));
    let out = checkpointed(&dir, N, "1", true).wait_with_output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        exr_bits(&dir.join("final.exr")),
        exr_bits(&dir.join("whole.exr"))
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Sends `signal` once the render says it is checkpointing, and returns its exit status and stderr.
fn interrupt(dir: &Path, iterations: u32, signal: i32) -> (std::process::ExitStatus, String) {
    let mut child = checkpointed(dir, iterations, "100000", false);
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut text = String::new();
    loop {
        let mut line = String::new();
        if err.read_line(&mut line).unwrap() == 0 {
            break;
        }
        text.push_str(&line);
        if line.starts_with("checkpointing to") {
            // SAFETY: kill(2) on our own child's pid has no memory-safety preconditions.
            let r = unsafe { libc::kill(child.id() as i32, signal) };
            assert_eq!(r, 0);
            break;
        }
    }
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut err, &mut rest).unwrap();
    text.push_str(&rest);
    (child.wait().unwrap(), text)
}

#[test]
fn sigterm_and_ctrl_c_write_a_checkpoint_and_exit_zero() {
    for (name, signal) in [("sigterm", libc::SIGTERM), ("sigint", libc::SIGINT)] {
        let dir = scratch(name);
        const N: u32 = 400;
        let (status, err) = interrupt(&dir, N, signal);
        assert!(status.success(), "{name}: exit {status:?}: {err}");
        assert!(
            err.contains("interrupted: checkpoint ck.partial holds iterations "),
            "{err}"
        );
        assert!(err.contains("continue with --resume ck.partial"), "{err}");
        assert!(
            !dir.join("final.exr").exists(),
            "an interrupted render wrote its image"
        );
        let ck = cherenkov_render::partial::Partial::read(&dir.join("ck.partial")).unwrap();
        assert!(
            ck.iterations.len() < u64::from(N),
            "{name}: the render was not interrupted"
        );
        // Resume to the end: the same image as an uninterrupted render.
        let out = checkpointed(&dir, N, "100000", true)
            .wait_with_output()
            .unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
        render(&dir, &small(N), &["-o", "whole.exr"]);
        assert_eq!(
            exr_bits(&dir.join("final.exr")),
            exr_bits(&dir.join("whole.exr"))
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
