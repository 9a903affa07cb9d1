//! Run records: one JSON line per finished run, appended to the shard's file under
//! `DIR/records/` and flushed (and `fdatasync`ed) line by line.
//!
//! A line counts only with its trailing newline: a process killed mid-write (kill -9, power
//! loss) leaves at most a torn last line without one. Readers skip it; the writer of that file
//! cuts it off before appending, and the run is done again. A complete line that does not
//! parse is corruption, not a crash artefact, and is reported with its file and line number.
//!
//! Each shard appends only to its own file (`shard-K-of-N.jsonl`) and holds an exclusive lock
//! on it while it runs, so shards of one study can share a directory (a cluster file system)
//! and two processes can never write the same file.

use crate::error::{Error, Result};
use crate::mission::MonitorOutcome;
use crate::study::plan::{RunSpec, StudyPlan};
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Sub-directory of a study directory that holds the records files.
pub const RECORDS_DIR: &str = "records";

/// One finished run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    pub index: usize,
    pub seed: u64,
    pub historical: String,
    pub uavs: usize,
    pub planner: String,
    pub replicate: usize,
    /// Paper eq. (7): mean over the run of ε_d for SWS, SWH, MWU, m.
    #[serde(rename = "E_sws_m")]
    pub e_sws_m: f64,
    #[serde(rename = "E_swh_m")]
    pub e_swh_m: f64,
    #[serde(rename = "E_mwu_m")]
    pub e_mwu_m: f64,
    /// Per simulated minute: time, ε_d of the three estimates, true perimeter length.
    pub t_min: Vec<f64>,
    pub eps_sws_m: Vec<f64>,
    pub eps_swh_m: Vec<f64>,
    pub eps_mwu_m: Vec<f64>,
    pub true_perimeter_m: Vec<f64>,
    /// Wall time of the run, s (kept for timing studies; never enters a summary).
    pub wall_s: f64,
    /// The assimilating ensemble's scores, in runs that had one (absent otherwise, so records
    /// of studies without an ensemble read as before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swe: Option<SweRecord>,
}

/// What a run with an assimilating ensemble adds to its record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweRecord {
    /// Eq. (7) of SWE (the ensemble's P50), m.
    #[serde(rename = "E_swe_m")]
    pub e_swe_m: f64,
    /// Per minute: ε_d of SWE, m.
    pub eps_swe_m: Vec<f64>,
    /// Over the run: spread / skill, P10–P90 band coverage, front CRPS (m).
    pub spread_skill_ratio: f64,
    pub band_coverage: f64,
    pub crps_front_m: f64,
    /// The ratio and the coverage over the minutes after the first look (records written
    /// before 2026-12-23 have none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread_skill_ratio_after_first_look: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub band_coverage_after_first_look: Option<f64>,
    /// Mean over minutes of spread² and skill², m², over the run and after the first look:
    /// what a ratio over several runs pools (records written before 2026-12-24 have none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread_ms_m2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skill_ms_m2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread_ms_after_first_look_m2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skill_ms_after_first_look_m2: Option<f64>,
}

impl RunRecord {
    /// The record of run `spec`; refuses non-finite values (JSON has no NaN).
    pub fn new(spec: &RunSpec, o: &MonitorOutcome) -> std::result::Result<Self, String> {
        let r = RunRecord {
            index: spec.index,
            seed: spec.seed,
            historical: spec.historical.letter().to_string(),
            uavs: spec.uavs,
            planner: spec.planner.name().to_string(),
            replicate: spec.replicate,
            e_sws_m: o.e_sws_m,
            e_swh_m: o.e_swh_m,
            e_mwu_m: o.e_mwu_m,
            t_min: o.minutes.iter().map(|m| m.t_min).collect(),
            eps_sws_m: o.minutes.iter().map(|m| m.eps_sws_m).collect(),
            eps_swh_m: o.minutes.iter().map(|m| m.eps_swh_m).collect(),
            eps_mwu_m: o.minutes.iter().map(|m| m.eps_mwu_m).collect(),
            true_perimeter_m: o.minutes.iter().map(|m| m.true_perimeter_m).collect(),
            wall_s: o.wall_s,
            swe: o.swe.as_ref().map(|w| SweRecord {
                e_swe_m: w.e_swe_m,
                eps_swe_m: o.minutes.iter().map(|m| m.swe.map_or(f64::NAN, |x| x.eps_swe_m)).collect(),
                spread_skill_ratio: w.spread_skill_ratio,
                band_coverage: w.band_coverage,
                crps_front_m: w.crps_front_m,
                // JSON has no NaN: a ratio with no skill to divide by is left out
                spread_skill_ratio_after_first_look: w.spread_skill_ratio_after_first_look.filter(|v| v.is_finite()),
                band_coverage_after_first_look: w.band_coverage_after_first_look.filter(|v| v.is_finite()),
                spread_ms_m2: Some(w.spread_ms_m2).filter(|v| v.is_finite()),
                skill_ms_m2: Some(w.skill_ms_m2).filter(|v| v.is_finite()),
                spread_ms_after_first_look_m2: w.spread_ms_after_first_look_m2.filter(|v| v.is_finite()),
                skill_ms_after_first_look_m2: w.skill_ms_after_first_look_m2.filter(|v| v.is_finite()),
            }),
        };
        let series = [&r.t_min, &r.eps_sws_m, &r.eps_swh_m, &r.eps_mwu_m, &r.true_perimeter_m];
        let finite = [r.e_sws_m, r.e_swh_m, r.e_mwu_m, r.wall_s].iter().all(|v| v.is_finite())
            && series.iter().all(|s| s.iter().all(|v| v.is_finite()));
        let swe_finite = r.swe.as_ref().is_none_or(|w| {
            [w.e_swe_m, w.spread_skill_ratio, w.band_coverage, w.crps_front_m].iter().all(|v| v.is_finite())
                && w.eps_swe_m.iter().all(|v| v.is_finite())
        });
        if !finite || !swe_finite {
            return Err("the run produced a non-finite value (NaN or infinity)".into());
        }
        Ok(r)
    }

    /// Does this record belong to run `index` of `plan`? `Err` says what differs.
    pub fn check_against(&self, plan: &StudyPlan) -> std::result::Result<(), String> {
        if self.index >= plan.total_runs() {
            return Err(format!("run index {} is outside this study (0..{})", self.index, plan.total_runs()));
        }
        let s = plan.run(self.index);
        let want = (s.seed, s.historical.letter(), s.uavs, s.planner.name(), s.replicate);
        let got = (self.seed, self.historical.as_str(), self.uavs, self.planner.as_str(), self.replicate);
        if want != got {
            return Err(format!(
                "run {} is (seed {}, historical {}, {} UAVs, planner {}, replicate {}) but this study's run {} is \
                 (seed {}, historical {}, {} UAVs, planner {}, replicate {})",
                self.index, got.0, got.1, got.2, got.3, got.4, self.index, want.0, want.1, want.2, want.3, want.4
            ));
        }
        let n = self.t_min.len();
        if [&self.eps_sws_m, &self.eps_swh_m, &self.eps_mwu_m, &self.true_perimeter_m].iter().any(|s| s.len() != n) {
            return Err(format!("run {}: per-minute series of different lengths", self.index));
        }
        Ok(())
    }
}

/// A record and where it was read.
#[derive(Debug, Clone)]
pub struct Located {
    pub record: RunRecord,
    pub file: PathBuf,
    pub line: usize,
}

/// What one records file holds.
#[derive(Debug)]
pub struct FileContents {
    pub records: Vec<Located>,
    /// Length in bytes of the complete lines.
    pub valid_len: u64,
    /// Bytes of a torn last line (0 if none).
    pub torn_bytes: u64,
}

/// Read a records file: every complete line must parse; a torn last line is reported, not read.
pub fn read_file(path: &Path) -> Result<FileContents> {
    let mut bytes = Vec::new();
    File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|source| Error::Read { path: path.to_path_buf(), source })?;
    let valid_len = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    let mut records = Vec::new();
    let mut problems = Vec::new();
    for (i, line) in bytes[..valid_len].split(|&b| b == b'\n').enumerate() {
        if line.is_empty() {
            continue;
        }
        match serde_json::from_slice::<RunRecord>(line) {
            Ok(record) => records.push(Located { record, file: path.to_path_buf(), line: i + 1 }),
            Err(e) => {
                problems.push(format!("line {}: not a run record ({e}); delete that line to redo the run", i + 1))
            }
        }
    }
    if !problems.is_empty() {
        let max = crate::limits::MAX_PROBLEMS_LISTED;
        if problems.len() > max {
            let rest = problems.len() - max;
            problems.truncate(max);
            problems.push(format!("… and {rest} more line(s) that are not run records"));
        }
        return Err(Error::Invalid { path: path.display().to_string(), problems });
    }
    Ok(FileContents { records, valid_len: valid_len as u64, torn_bytes: (bytes.len() - valid_len) as u64 })
}

/// The records files of a study directory (`DIR/records/*.jsonl`), sorted by name.
pub fn list_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let rdir = dir.join(RECORDS_DIR);
    if !rdir.exists() {
        return Ok(Vec::new());
    }
    let entries = std::fs::read_dir(&rdir).map_err(|source| Error::Read { path: rdir.clone(), source })?;
    let mut files = Vec::new();
    for e in entries {
        let e = e.map_err(|source| Error::Read { path: rdir.clone(), source })?;
        let p = e.path();
        if p.extension().is_some_and(|x| x == "jsonl") && p.is_file() {
            files.push(p);
        }
    }
    files.sort();
    Ok(files)
}

/// Every record of a study directory, each checked against `plan`. Torn last lines are
/// skipped (and counted).
pub fn read_dir(dir: &Path, plan: &StudyPlan) -> Result<(Vec<Located>, u64)> {
    let mut all = Vec::new();
    let mut torn = 0;
    for f in list_files(dir)? {
        let c = read_file(&f)?;
        torn += c.torn_bytes.min(1);
        let problems: Vec<String> = c
            .records
            .iter()
            .filter_map(|l| l.record.check_against(plan).err().map(|e| format!("line {}: {e}", l.line)))
            .collect();
        if !problems.is_empty() {
            return Err(Error::Invalid { path: f.display().to_string(), problems });
        }
        all.extend(c.records);
    }
    Ok((all, torn))
}

/// Sort records by run index and refuse duplicates and (if `complete`) missing runs;
/// every problem is listed, with the files the runs were read from.
pub fn collate(
    mut recs: Vec<Located>,
    plan: &StudyPlan,
    complete: bool,
) -> std::result::Result<Vec<RunRecord>, Vec<String>> {
    recs.sort_by_key(|l| l.record.index);
    let mut problems = Vec::new();
    let mut dups: Vec<String> = Vec::new();
    for w in recs.windows(2) {
        if w[0].record.index == w[1].record.index {
            dups.push(format!(
                "run {} twice: {}:{} and {}:{}",
                w[0].record.index,
                w[0].file.display(),
                w[0].line,
                w[1].file.display(),
                w[1].line
            ));
        }
    }
    if !dups.is_empty() {
        problems.push(format!("{} duplicate run(s):", dups.len()));
        problems.extend(dups.into_iter().take(20).map(|d| format!("  {d}")));
    }
    if complete {
        let mut have = vec![false; plan.total_runs()];
        for l in &recs {
            have[l.record.index] = true;
        }
        let missing: Vec<usize> = (0..have.len()).filter(|&i| !have[i]).collect();
        if !missing.is_empty() {
            problems.push(format!(
                "{} of {} runs missing: {}",
                missing.len(),
                plan.total_runs(),
                describe_runs(plan, &missing, 12)
            ));
        }
    }
    if problems.is_empty() {
        Ok(recs.into_iter().map(|l| l.record).collect())
    } else {
        Err(problems)
    }
}

/// `3, 7-9 (historical A, 2 UAVs, paper, replicates 0-2), …` for a sorted list of run indices,
/// at most `max_ranges` ranges.
pub fn describe_runs(plan: &StudyPlan, sorted: &[usize], max_ranges: usize) -> String {
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    for &i in sorted {
        match ranges.last_mut() {
            Some((_, hi)) if *hi + 1 == i && plan.cell_of(i) == plan.cell_of(*hi) => *hi = i,
            _ => ranges.push((i, i)),
        }
    }
    let mut parts: Vec<String> = ranges
        .iter()
        .take(max_ranges)
        .map(|&(lo, hi)| {
            let a = plan.run(lo);
            let b = plan.run(hi);
            let cell = format!("historical {}, {} UAVs, {}", a.historical.letter(), a.uavs, a.planner.name());
            if lo == hi {
                format!("{lo} ({cell}, replicate {})", a.replicate)
            } else {
                format!("{lo}-{hi} ({cell}, replicates {}-{})", a.replicate, b.replicate)
            }
        })
        .collect();
    if ranges.len() > max_ranges {
        parts.push(format!("… and {} more range(s)", ranges.len() - max_ranges));
    }
    parts.join("; ")
}

/// Appends records to one shard's file; holds an exclusive lock on it.
pub struct RecordWriter {
    file: File,
    path: PathBuf,
}

impl RecordWriter {
    /// Open (create) `DIR/records/NAME` for appending, lock it, and cut off a torn last line.
    /// Returns the writer and the number of torn bytes removed.
    pub fn open(dir: &Path, name: &str) -> Result<(Self, u64)> {
        let rdir = dir.join(RECORDS_DIR);
        std::fs::create_dir_all(&rdir).map_err(|source| Error::Write { path: rdir.clone(), source })?;
        let path = rdir.join(name);
        let werr = |source| Error::Write { path: path.clone(), source };
        let file = OpenOptions::new().read(true).append(true).create(true).open(&path).map_err(werr)?;
        #[allow(clippy::incompatible_msrv)] // File::try_lock: Rust 1.89
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(Error::usage(
                    "--out",
                    format!(
                        "{} is being written by another firefront process (same study, same shard)",
                        path.display()
                    ),
                ))
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(werr(e)),
        }
        let c = read_file(&path)?;
        if c.torn_bytes > 0 {
            file.set_len(c.valid_len).map_err(werr)?;
            file.sync_data().map_err(werr)?;
        }
        Ok((Self { file, path }, c.torn_bytes))
    }

    /// Append one record as one line, then flush it to disk.
    pub fn append(&mut self, r: &RunRecord) -> Result<()> {
        let mut line =
            serde_json::to_string(r).map_err(|e| Error::Runtime(format!("cannot encode run record: {e}")))?;
        line.push('\n');
        let werr = |source| Error::Write { path: self.path.clone(), source };
        self.file.write_all(line.as_bytes()).map_err(werr)?;
        self.file.sync_data().map_err(werr)?;
        Ok(())
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}
