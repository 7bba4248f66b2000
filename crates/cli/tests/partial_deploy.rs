//! The cluster scripts, run on one machine: the Slurm array script with SLURM_ARRAY_TASK_ID set by
//! hand, the Kubernetes Indexed Job's shard command with JOB_COMPLETION_INDEX set by hand, then the
//! merge; each gives the bits of one uninterrupted render. A shard stopped by SIGTERM (preemption)
//! keeps its checkpoint, exits 75 and resumes when run again.

mod partial_helpers;
use partial_helpers::*;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

/// `bash SCRIPT` with the deploy scripts' environment.
fn script(dir: &Path, path: &str, env: &[(&str, String)]) -> Command {
    let mut cmd = Command::new("bash");
    cmd.arg(repo_root().join(path))
        .current_dir(dir)
        .env("SCENE", cornell())
        .env("CHERENKOV", BIN)
        .env("OUT_DIR", dir.join("parts"))
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env_remove("JOB_COMPLETION_INDEX");
    for (k, v) in env {
        cmd.env(k, v);
    }
    cmd
}

fn ok(mut cmd: Command) -> String {
    let out = cmd.output().unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{cmd:?} failed: {text}");
    text
}

#[test]
fn slurm_array_tasks_run_by_hand_then_merge_give_the_whole_render() {
    let dir = scratch("slurm");
    let flags = small(9);
    render(&dir, &flags, &["-o", "whole.exr"]);
    let sbatch =
        std::fs::read_to_string(repo_root().join("deploy/slurm/render-array.sbatch")).unwrap();
    assert!(sbatch.contains("#SBATCH --array=0-"), "not an array job");
    let submit = std::fs::read_to_string(repo_root().join("deploy/slurm/submit.sh")).unwrap();
    assert!(submit.contains("--dependency=\"afterok:$array\""));
    let render_args = flags.join(" ");
    let n = 3;
    for k in 0..n {
        let text = ok(script(
            &dir,
            "deploy/slurm/render-array.sbatch",
            &[
                ("SLURM_ARRAY_TASK_ID", k.to_string()),
                ("SLURM_ARRAY_TASK_COUNT", n.to_string()),
                ("SLURM_SUBMIT_DIR", repo_root().display().to_string()),
                ("SLURM_CPUS_PER_TASK", "1".to_string()),
                ("RENDER_ARGS", render_args.clone()),
            ],
        ));
        assert!(text.contains(&format!("shard {k}/{n}: wrote")), "{text}");
    }
    // A task that runs again (a requeue) finds its part complete and renders nothing.
    let text = ok(script(
        &dir,
        "deploy/slurm/render-array.sbatch",
        &[
            ("SLURM_ARRAY_TASK_ID", "1".to_string()),
            ("SLURM_ARRAY_TASK_COUNT", n.to_string()),
            ("SLURM_SUBMIT_DIR", repo_root().display().to_string()),
        ],
    ));
    assert!(text.contains("already complete"), "{text}");
    ok(script(
        &dir,
        "deploy/slurm/merge.sbatch",
        &[
            ("SHARDS", n.to_string()),
            ("SLURM_SUBMIT_DIR", repo_root().display().to_string()),
        ],
    ));
    assert_eq!(
        exr_bits(&dir.join("parts/image.exr")),
        exr_bits(&dir.join("whole.exr"))
    );
    assert!(dir.join("parts/image.png").exists());
    // The merge refuses to run with a part missing.
    std::fs::remove_file(dir.join("parts/part-2.partial")).unwrap();
    let out = script(&dir, "deploy/merge.sh", &[("SHARDS", n.to_string())])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("2 of 3 parts"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The value of the first `key: value` line (after `key:`) in a YAML text.
fn yaml_value<'a>(yaml: &'a str, key: &str) -> &'a str {
    yaml.lines()
        .find_map(|l| l.trim().strip_prefix(key))
        .unwrap_or_else(|| panic!("no {key} in the manifest"))
        .trim()
}

#[test]
fn kubernetes_indexed_job_shards_run_by_hand_then_merge_give_the_whole_render() {
    let job =
        std::fs::read_to_string(repo_root().join("deploy/kubernetes/render-job.yaml")).unwrap();
    assert_eq!(yaml_value(&job, "completionMode:"), "Indexed");
    let n: u32 = yaml_value(&job, "completions:").parse().unwrap();
    assert_eq!(yaml_value(&job, "parallelism:"), n.to_string());
    // SHARDS must agree with the number of completions.
    let shards = job
        .split("name: SHARDS")
        .nth(1)
        .map(|rest| yaml_value(rest, "value:").trim_matches('"').to_string())
        .expect("SHARDS in the manifest");
    assert_eq!(shards, n.to_string());
    // The container runs the shard script where the image puts it.
    let docker = std::fs::read_to_string(repo_root().join("deploy/Dockerfile")).unwrap();
    assert!(job.contains("command: [\"/opt/cherenkov/deploy/shard.sh\"]"));
    assert!(docker.contains("COPY deploy/shard.sh deploy/merge.sh /opt/cherenkov/deploy/"));
    let merge_job =
        std::fs::read_to_string(repo_root().join("deploy/kubernetes/merge-job.yaml")).unwrap();
    assert!(merge_job.contains("command: [\"/opt/cherenkov/deploy/merge.sh\"]"));

    let dir = scratch("kubernetes");
    let flags = small(n);
    render(&dir, &flags, &["-o", "whole.exr"]);
    for k in 0..n {
        ok(script(
            &dir,
            "deploy/shard.sh",
            &[
                ("JOB_COMPLETION_INDEX", k.to_string()),
                ("SHARDS", n.to_string()),
                ("RENDER_ARGS", flags.join(" ")),
            ],
        ));
    }
    ok(script(
        &dir,
        "deploy/merge.sh",
        &[("SHARDS", n.to_string())],
    ));
    assert_eq!(
        exr_bits(&dir.join("parts/image.exr")),
        exr_bits(&dir.join("whole.exr"))
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_preempted_shard_keeps_its_checkpoint_and_resumes() {
    let dir = scratch("preempted");
    let flags: Vec<String> = small(300).into_iter().filter(|f| f != "-q").collect();
    let env = [
        ("SHARD_INDEX", "0".to_string()),
        ("SHARDS", "2".to_string()),
        ("CHECKPOINT_EVERY", "100000".to_string()),
        ("RENDER_ARGS", flags.join(" ")),
    ];
    let mut cmd = script(&dir, "deploy/shard.sh", &env);
    let mut child = cmd
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut text = String::new();
    loop {
        let mut line = String::new();
        if err.read_line(&mut line).unwrap() == 0 {
            break;
        }
        text.push_str(&line);
        if line.starts_with("checkpointing to") {
            // SIGTERM to the script, as Slurm and Kubernetes send it.
            // SAFETY: kill(2) on our own child's pid has no memory-safety preconditions.
            assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGTERM) }, 0);
            break;
        }
    }
    std::io::Read::read_to_string(&mut err, &mut text).unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(75), "{text}");
    assert!(text.contains("interrupted, checkpoint"), "{text}");
    assert!(dir.join("parts/part-0.checkpoint.partial").exists());
    assert!(!dir.join("parts/part-0.partial").exists());
    // Run again: it resumes, completes the part and removes the checkpoint.
    let text = ok(script(&dir, "deploy/shard.sh", &env));
    assert!(text.contains("resuming from"), "{text}");
    assert!(!dir.join("parts/part-0.checkpoint.partial").exists());
    render(
        &dir,
        &small(300),
        &["--shard", "0/2", "-o", "direct.partial"],
    );
    assert_eq!(
        sums(&dir.join("parts/part-0.partial")),
        sums(&dir.join("direct.partial"))
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
