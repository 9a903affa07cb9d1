//! Helpers of the `study_*` integration tests: small studies, their summaries and records.

use super::ok;
use std::path::{Path, PathBuf};

/// The summary files a complete study writes (all must be byte-identical between two ways of
/// producing the same study).
pub const SUMMARIES: [&str; 5] = ["summary.csv", "fig10.csv", "report.md", "fig9.png", "fig10.png"];

/// Simulated minutes of the test studies: longer in release builds (CI), where runs are ~10×
/// faster, so that a kill still lands in the middle of a study.
pub fn minutes() -> &'static str {
    if cfg!(debug_assertions) {
        "10"
    } else {
        "30"
    }
}

/// A small study: historical A, 1 and 2 UAVs, `runs` per cell, [`minutes`] simulated minutes.
pub fn small(out: &Path, runs: usize) -> Vec<String> {
    vec![
        "study".into(),
        "--historical".into(),
        "A".into(),
        "--uavs".into(),
        "1,2".into(),
        "--runs".into(),
        runs.to_string(),
        "--minutes".into(),
        minutes().into(),
        "--seed".into(),
        "7".into(),
        "--progress".into(),
        "quiet".into(),
        "--out".into(),
        out.display().to_string(),
    ]
}

/// `args` with `flag`'s value replaced (or the flag appended).
pub fn with(mut args: Vec<String>, flag: &str, value: &str) -> Vec<String> {
    match args.iter().position(|x| x == flag) {
        Some(i) => args[i + 1] = value.into(),
        None => args.extend([flag.to_string(), value.to_string()]),
    }
    args
}

/// Assert that two directories hold byte-identical summaries.
pub fn same_summaries(a: &Path, b: &Path) {
    for f in SUMMARIES {
        let x = std::fs::read(a.join(f)).unwrap_or_else(|e| panic!("{}: {e}", a.join(f).display()));
        let y = std::fs::read(b.join(f)).unwrap_or_else(|e| panic!("{}: {e}", b.join(f).display()));
        assert!(x == y, "{f} differs between {} and {}", a.display(), b.display());
    }
}

/// Lines of all records files of a study directory.
pub fn record_lines(dir: &Path) -> usize {
    records_files(dir)
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_default().bytes().filter(|&b| b == b'\n').count())
        .sum()
}

pub fn records_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("records"))
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.sort();
    v
}

pub fn remove_summaries(dir: &Path) {
    for f in SUMMARIES {
        let _ = std::fs::remove_file(dir.join(f));
    }
}

/// A reference study (uninterrupted, 1 thread) in `dir`.
pub fn reference(dir: &Path, runs: usize) {
    ok(&with(small(dir, runs), "--threads", "1"), &[]);
}
