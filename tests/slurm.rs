//! The job-array script on a one-node Slurm cluster started for the test
//! (`scripts/slurm_one_node.sh`): three array tasks run three slices, and their merge equals one
//! run of all trials. Without Slurm and munge (Debian: `slurm-wlm`, `munge`), or where the
//! daemons cannot start, the test says so and skips.

use std::path::{Path, PathBuf};
use std::process::Command;

struct Cluster(PathBuf);

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new(script("slurm_one_node.sh")).arg("stop").arg(&self.0).status();
    }
}

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts").join(name)
}

#[test]
fn a_job_array_of_slices_merges_into_the_single_run() {
    let dir = std::env::temp_dir().join(format!("posegrasp-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let state = dir.join("cluster");
    let started = Command::new(script("slurm_one_node.sh")).arg("start").arg(&state).output();
    let conf = match started {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        Ok(o) => {
            let _ = Command::new(script("slurm_one_node.sh")).arg("stop").arg(&state).status();
            eprintln!("skipped: no one-node Slurm cluster here: {}", String::from_utf8_lossy(&o.stderr).trim());
            return;
        }
        Err(e) => {
            eprintln!("skipped: cannot run scripts/slurm_one_node.sh: {e}");
            return;
        }
    };
    let _cluster = Cluster(state);
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/box_front.toml");
    let exe = env!("CARGO_BIN_EXE_posegrasp");
    let out = dir.join("array");
    std::fs::create_dir_all(&out).unwrap();
    let job = Command::new("timeout")
        .args(["600", "sbatch", "--wait", "--array=0-2", "--cpus-per-task=1", "--export=ALL"])
        .arg(format!("--output={}/task-%a.out", out.display()))
        .arg(script("experiment.sbatch"))
        .arg(&scene)
        .args(["3"])
        .arg(&out)
        .args(["--no-planning", "--vary", "pose,points"])
        .env("SLURM_CONF", &conf)
        .env("POSEGRASP", exe)
        .output()
        .unwrap();
    let logs: String =
        (0..3).map(|k| std::fs::read_to_string(out.join(format!("task-{k}.out"))).unwrap_or_default()).collect();
    assert!(job.status.success(), "sbatch: {}\n{}", String::from_utf8_lossy(&job.stderr), logs);
    let merged = dir.join("merged");
    let m = Command::new(exe)
        .args(["experiment", "merge"])
        .args((0..3).map(|k| out.join(format!("slice-{k}"))))
        .arg("--out")
        .arg(&merged)
        .arg("--no-plots")
        .output()
        .unwrap();
    assert!(m.status.success(), "{}", String::from_utf8_lossy(&m.stderr));
    let single = dir.join("single");
    let s = Command::new(exe)
        .arg("experiment")
        .arg(&scene)
        .args(["--trials", "3", "--no-planning", "--vary", "pose,points", "--no-plots", "--out"])
        .arg(&single)
        .output()
        .unwrap();
    assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    for f in ["trials.json", "trials.csv", "summary.json"] {
        assert!(
            std::fs::read(merged.join(f)).unwrap() == std::fs::read(single.join(f)).unwrap(),
            "{f}: the job array's merge differs from the single run"
        );
    }
    drop(_cluster);
    let _ = std::fs::remove_dir_all(&dir);
}
