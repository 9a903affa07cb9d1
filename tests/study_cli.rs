//! Bad flags and inputs of `firefront study` / `firefront merge`: one message naming the flag
//! or file, exit code 2, never a panic.

mod common;

use common::study::*;
use common::*;

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let cases: &[(&str, &str, &str)] = &[
        ("--shard", "3/3", "--shard"),
        ("--shard", "1", "--shard"),
        ("--shard", "a/b", "--shard"),
        ("--shard", "0/0", "--shard"),
        ("--historical", "E", "--historical"),
        ("--historical", "A,A", "--historical"),
        ("--uavs", "0", "--uavs"),
        ("--uavs", "two", "--uavs"),
        ("--runs", "0", "--runs"),
        ("--runs", "-1", "-1"),
        ("--threads", "0", "--threads"),
        ("--minutes", "-5", "--minutes"),
        ("--minutes", "nan", "--minutes"),
        ("--planner", "greedy", "--planner"),
        ("--seeding", "random", "--seeding"),
        ("--progress", "loud", "--progress"),
        ("--seed", "x", "--seed"),
        ("--scenario", "/nonexistent/scenario.toml", "/nonexistent/scenario.toml"),
    ];
    for (flag, value, needle) in cases {
        let err = usage_error(&with(small(&out, 2), flag, value), &[]);
        assert!(err.contains(needle), "{flag} {value}: {err}");
        assert!(!err.contains("panicked"), "{flag} {value}: {err}");
    }
    let err = usage_error(&with(small(&out, 2), "--frobnicate", "1"), &[]);
    assert!(err.contains("--frobnicate"), "{err}");
    // A bad Slurm environment names the variable.
    let err = usage_error(&small(&out, 2), &[("SLURM_ARRAY_TASK_ID", "x"), ("SLURM_ARRAY_TASK_COUNT", "2")]);
    assert!(err.contains("SLURM_ARRAY_TASK_ID"), "{err}");
}

#[test]
fn unwritable_or_odd_directories_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let err = usage_error(&small(&file, 2), &[]);
    assert!(err.contains("--out"), "{err}");
    // A study.json that is not a manifest.
    let d = tmp.path().join("d");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("study.json"), b"{}").unwrap();
    let err = usage_error(&small(&d, 2), &[]);
    assert!(err.contains("study.json"), "{err}");
    let err = usage_error(&["merge".into(), tmp.path().join("nope").display().to_string()], &[]);
    assert!(err.contains("nope"), "{err}");
}

#[test]
fn a_study_with_historical_d_runs_and_reports_it() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let args = with(with(with(small(&out, 2), "--historical", "A,D"), "--minutes", "5"), "--uavs", "1");
    ok(&args, &[]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("historical scenarios A, D"), "{report}");
    assert!(report.contains("| D | 1 |"), "{report}");
    assert!(report.contains("Historical scenario D is not the paper's"), "{report}");
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(summary.lines().any(|l| l.starts_with("D,1,paper,SWH,2,")), "{summary}");
    let manifest = std::fs::read_to_string(out.join("study.json")).unwrap();
    assert!(manifest.contains("\"D\""), "{manifest}");
    // resumable: the same command again runs nothing and writes the same report
    ok(&args, &[]);
    assert_eq!(std::fs::read_to_string(out.join("report.md")).unwrap(), report);
}
