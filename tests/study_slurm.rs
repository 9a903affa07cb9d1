//! The Slurm path for real: scripts/slurm-test.sh starts a single-node cluster, runs a small
//! study as a 3-task job array plus an afterok merge job, runs the same study locally, and
//! compares the summaries byte for byte.
//!
//! Runs when FIREFRONT_REQUIRE_SLURM=1 (CI: then a missing Slurm, or not being root, fails the
//! test) or when the Slurm daemons are installed and we are root; otherwise it is skipped with a
//! notice.

use std::path::Path;
use std::process::Command;

fn installed(name: &str) -> bool {
    std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .unwrap_or_default()
        .into_iter()
        .chain(["/usr/sbin".into(), "/sbin".into()])
        .any(|d| d.join(name).is_file())
}

fn is_root() -> bool {
    Command::new("id").arg("-u").output().is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

#[test]
fn study_through_a_real_single_node_slurm_cluster() {
    let required = std::env::var("FIREFRONT_REQUIRE_SLURM").is_ok_and(|v| v == "1");
    let have = ["slurmctld", "slurmd", "sbatch", "munged"].iter().all(|b| installed(b));
    let runnable = required || (have && is_root());
    if !runnable {
        eprintln!(
            "notice: skipping the Slurm cluster test (Slurm installed: {have}, root: {}); \
             set FIREFRONT_REQUIRE_SLURM=1 to make it mandatory",
            is_root()
        );
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm-test.sh");
    let out = Command::new("bash")
        .arg(&script)
        .env("FIREFRONT_BIN", env!("CARGO_BIN_EXE_firefront"))
        .output()
        .expect("run scripts/slurm-test.sh");
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    eprintln!("{log}");
    assert!(out.status.success(), "scripts/slurm-test.sh failed ({:?}):\n{log}", out.status);
    assert!(log.contains("byte-identical summaries"), "{log}");
}
