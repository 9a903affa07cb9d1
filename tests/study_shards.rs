//! Shards and merge: the same summaries whatever the number of shards, the order they finished
//! in, the thread count, or whether the shard came from --shard or a Slurm array's environment;
//! a merge names missing, duplicate and mismatched runs with exit 2.

mod common;

use common::study::*;
use common::*;
use std::path::{Path, PathBuf};

const RUNS: usize = 3; // 6 runs: A × {1, 2} UAVs × 3

fn shard(dir: &Path, k: usize, n: usize) {
    ok(&with(small(dir, RUNS), "--shard", &format!("{k}/{n}")), &[]);
}

fn merge(out: &Path, dirs: &[&Path]) -> std::process::Output {
    let mut a = vec!["merge".to_string(), "--out".into(), out.display().to_string()];
    a.extend(dirs.iter().map(|d| d.display().to_string()));
    run(&a, &[])
}

#[test]
fn shards_in_one_directory_and_in_separate_directories_match_the_whole_study() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let whole = t.join("whole");
    reference(&whole, RUNS);

    // N = 3 shards sharing one directory, finishing in the order 2, 0, 1; merge in place.
    let shared = t.join("shared");
    for k in [2, 0, 1] {
        shard(&shared, k, 3);
        assert!(!shared.join("summary.csv").exists(), "a shard of several writes no summaries");
    }
    let o = run(&["merge".into(), shared.display().to_string()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    same_summaries(&whole, &shared);

    // N = 3 in separate directories, merged in two different orders.
    let dirs: Vec<PathBuf> = (0..3).map(|k| t.join(format!("part{k}"))).collect();
    for k in [1, 2, 0] {
        shard(&dirs[k], k, 3);
    }
    for (name, order) in [("m012", [0, 1, 2]), ("m201", [2, 0, 1])] {
        let out = t.join(name);
        let ds: Vec<&Path> = order.iter().map(|&i| dirs[i].as_path()).collect();
        let o = merge(&out, &ds);
        assert!(o.status.success(), "{}", text(&o));
        same_summaries(&whole, &out);
    }

    // N = 1 as an explicit shard, and merging a whole study alone.
    let one = t.join("one");
    shard(&one, 0, 1);
    same_summaries(&whole, &one);
    let o = merge(&t.join("remerged"), &[&whole]);
    assert!(o.status.success(), "{}", text(&o));
    same_summaries(&whole, &t.join("remerged"));
}

#[test]
fn shard_from_slurm_array_environment() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let whole = t.join("whole");
    reference(&whole, RUNS);
    let dir = t.join("slurm");
    // An array --array=1-2 (ids 1 and 2): the SLURM_ARRAY_TASK_MIN offset must be removed.
    for id in ["2", "1"] {
        let env = [
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "2"),
            ("SLURM_ARRAY_TASK_STEP", "1"),
        ];
        let o = ok(&small(&dir, RUNS), &env);
        let k = id.parse::<usize>().unwrap() - 1;
        assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("shard {k}/2")), "{}", text(&o));
        assert!(dir.join(format!("records/shard-{k}-of-2.jsonl")).exists());
    }
    let o = run(&["merge".into(), dir.display().to_string()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    same_summaries(&whole, &dir);
    // An array with gaps cannot be mapped to shards.
    let env = [
        ("SLURM_ARRAY_TASK_ID", "5"),
        ("SLURM_ARRAY_TASK_MIN", "1"),
        ("SLURM_ARRAY_TASK_MAX", "9"),
        ("SLURM_ARRAY_TASK_COUNT", "3"),
    ];
    let err = usage_error(&small(&t.join("gaps"), RUNS), &env);
    assert!(err.contains("--shard"), "{err}");
}

#[test]
fn threads_1_and_2_give_identical_summaries() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("t1"), tmp.path().join("t2"));
    reference(&a, RUNS);
    ok(&with(small(&b, RUNS), "--threads", "2"), &[]);
    same_summaries(&a, &b);
}

#[test]
fn merge_names_missing_duplicate_and_mismatched_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let dirs: Vec<PathBuf> = (0..3).map(|k| t.join(format!("p{k}"))).collect();
    for (k, d) in dirs.iter().enumerate() {
        shard(d, k, 3);
    }
    // Missing: shard 1 left out. Runs 1 and 4 are shard 1's (index % 3 == 1).
    let o = merge(&t.join("m"), &[&dirs[0], &dirs[2]]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("2 of 6 runs missing") && err.contains("1 (historical A, 1 UAVs"), "{err}");
    assert!(err.contains("4 (historical A, 2 UAVs"), "{err}");
    assert!(!t.join("m/summary.csv").exists());

    // Duplicate: shard 1's records copied into shard 2's directory too.
    std::fs::copy(dirs[1].join("records/shard-1-of-3.jsonl"), dirs[2].join("records/copy.jsonl")).unwrap();
    let o = merge(&t.join("m"), &[&dirs[0], &dirs[1], &dirs[2]]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("2 duplicate run(s)") && err.contains("run 1 twice") && err.contains("copy.jsonl"), "{err}");

    // Mismatched configuration: a shard of a study with another seed.
    let other = t.join("other");
    ok(&with(with(small(&other, RUNS), "--seed", "99"), "--shard", "1/3"), &[]);
    let o = merge(&t.join("m2"), &[&dirs[0], &other, &dirs[2]]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("different study") && err.contains("seed"), "{err}");

    // Not a study directory; several directories without --out; the same directory twice.
    let o = merge(&t.join("m3"), &[t]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    let o = run(&["merge".into(), dirs[0].display().to_string(), dirs[1].display().to_string()], &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
    let o = merge(&t.join("m4"), &[&dirs[0], &dirs[0]]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}
