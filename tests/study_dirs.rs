//! Study directories under stress (issue 9): concurrent starts with different grids, failed
//! starts, input paths spelled differently, inputs that vanish before a resume.

use std::path::Path;
use std::process::{Command, Output};

fn study(cwd: &Path, extra: &[&str]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_firefront"));
    c.current_dir(cwd)
        .args(["study", "--historical", "A", "--runs", "1", "--minutes", "3", "--seed", "3", "--progress", "quiet"])
        .args(extra);
    for (k, _) in std::env::vars() {
        if k.starts_with("SLURM_") {
            c.env_remove(k);
        }
    }
    c.output().expect("run firefront")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn two_grids_started_at_once_leave_the_directory_usable_by_the_winner() {
    let tmp = tempfile::tempdir().unwrap();
    for round in 0..3 {
        let dir = format!("race{round}");
        let spawn = |uavs: &str| {
            let mut c = Command::new(env!("CARGO_BIN_EXE_firefront"));
            c.current_dir(tmp.path())
                .args([
                    "study",
                    "--historical",
                    "A",
                    "--runs",
                    "1",
                    "--minutes",
                    "3",
                    "--seed",
                    "3",
                    "--progress",
                    "quiet",
                ])
                .args(["--uavs", uavs, "--out", &dir])
                .stderr(std::process::Stdio::piped())
                .stdout(std::process::Stdio::null());
            c.spawn().unwrap()
        };
        let (a, b) = (spawn("1"), spawn("2"));
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        let codes = (a.status.code(), b.status.code());
        let winner = match codes {
            (Some(0), Some(2)) => "1",
            (Some(2), Some(0)) => "2",
            _ => panic!("round {round}: exits {codes:?}: {} / {}", stderr(&a), stderr(&b)),
        };
        let loser = if winner == "1" { &b } else { &a };
        assert!(stderr(loser).contains("different configuration"), "{}", stderr(loser));
        // the winner's configuration resumes (nothing left to do), and merge reads the directory
        let again = study(tmp.path(), &["--uavs", winner, "--out", &dir]);
        assert!(again.status.success(), "round {round}: {}", stderr(&again));
        let m = Command::new(env!("CARGO_BIN_EXE_firefront"))
            .current_dir(tmp.path())
            .args(["merge", &dir])
            .output()
            .unwrap();
        assert!(m.status.success(), "round {round}: merge: {}", stderr(&m));
    }
}

#[test]
fn a_failed_start_leaves_the_directory_free() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = study(tmp.path(), &["--uavs", "1", "--runs", "100000000000", "--out", "s"]);
    assert_eq!(bad.status.code(), Some(2), "{}", stderr(&bad));
    assert!(!tmp.path().join("s").join("study.json").exists());
    let ok = study(tmp.path(), &["--uavs", "2", "--out", "s"]);
    assert!(ok.status.success(), "{}", stderr(&ok));
}

#[test]
fn inputs_are_fingerprinted_by_content_not_by_path() {
    let tmp = tempfile::tempdir().unwrap();
    let sub = tmp.path().join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    let grid = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 12500\nNODATA_value -9999\n20 25\n30 35\n";
    std::fs::write(sub.join("ros.asc"), grid).unwrap();
    std::fs::write(sub.join("rs.toml"), "[fields]\nkind = \"raster\"\n[fields.raster]\nros_path = \"ros.asc\"\n")
        .unwrap();
    let first = study(&sub, &["--uavs", "1", "--scenario", "rs.toml", "--out", "s"]);
    assert!(first.status.success(), "{}", stderr(&first));
    // the same bytes under other spellings and from another working directory: a resume
    for (cwd, scenario, out) in [(&sub, "./rs.toml", "s"), (&tmp.path().to_path_buf(), "sub/rs.toml", "sub/s")] {
        let again = study(cwd, &["--uavs", "1", "--scenario", scenario, "--out", out]);
        assert!(again.status.success(), "{scenario}: {}", stderr(&again));
        assert!(String::from_utf8_lossy(&again.stdout).contains("1 skipped"), "{scenario}");
    }
    // other bytes: a different configuration
    std::fs::write(sub.join("ros.asc"), grid.replace("20 25", "21 25")).unwrap();
    let changed = study(&sub, &["--uavs", "1", "--scenario", "rs.toml", "--out", "s"]);
    assert_eq!(changed.status.code(), Some(2), "{}", stderr(&changed));
    assert!(stderr(&changed).contains("input_fingerprints"), "{}", stderr(&changed));
    // a missing input on resume: exit 2 naming it
    std::fs::remove_file(sub.join("ros.asc")).unwrap();
    let missing = study(&sub, &["--uavs", "1", "--scenario", "rs.toml", "--out", "s"]);
    assert_eq!(missing.status.code(), Some(2), "{}", stderr(&missing));
    assert!(stderr(&missing).contains("ros.asc") && stderr(&missing).contains("cannot read"), "{}", stderr(&missing));
}
