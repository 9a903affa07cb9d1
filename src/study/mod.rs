//! Monte Carlo studies: the paper's Fig. 9 / Fig. 10 experiment grid, run as many independent
//! seeded monitoring runs, resumable after any crash, split into shards for job arrays, merged,
//! and summarised.
//!
//! A study directory holds:
//! - `study.json` ([`manifest`]): the configuration and a model check; a different
//!   configuration, or a program that computes different results, is refused.
//! - `records/shard-K-of-N.jsonl` ([`records`]): one JSON line per finished run.
//! - `summary.csv`, `fig10.csv`, `fig9.png`, `fig10.png`, `report.md` ([`summary`],
//!   [`figures`], [`report`]): written when every run is there, computed from the records in
//!   run-index order, so they are byte-identical however the study was split, interrupted,
//!   resumed or merged.
//!
//! Flow: [`plan`] (grid, index order, [`seeds`]) → [`shard`] (which runs this process does) →
//! [`runner`] (rayon pool, [`progress`], stop flag) → [`records`] → [`merge`] (shards) →
//! summaries.

pub mod arm;
pub mod figures;
pub mod manifest;
pub mod merge;
pub mod plan;
pub mod progress;
pub mod records;
pub mod report;
pub mod report_swe;
pub mod runner;
pub mod seeds;
pub mod shard;
pub mod stats;
pub mod summary;

use crate::error::{Error, Result};
use crate::output::write_atomic;
use crate::scenario::Scenario;
use manifest::Manifest;
use plan::StudyPlan;
use progress::{Progress, ProgressMode};
use records::{RecordWriter, RunRecord};
use shard::Shard;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// What `firefront study` was asked to do.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    pub plan: StudyPlan,
    pub scenario: Scenario,
    /// A landscape in place of the scenario's fields (`study --landscape`; the scenario is then
    /// the loop's, in the landscape's frame).
    pub landscape: Option<std::sync::Arc<crate::mission::landscape::LandscapeSetup>>,
    pub out: PathBuf,
    pub shard: Shard,
    pub threads: usize,
    pub progress: ProgressMode,
}

impl StudyOptions {
    /// What the runs burn on.
    pub fn ground(&self) -> runner::StudyGround<'_> {
        runner::StudyGround { scenario: &self.scenario, landscape: self.landscape.as_ref() }
    }
}

/// What a study invocation did.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    pub total_runs: usize,
    /// Runs of this shard.
    pub shard_runs: usize,
    /// Runs of this shard already recorded before this invocation (skipped).
    pub skipped: usize,
    /// Runs finished now.
    pub finished: usize,
    pub wall_s: f64,
    pub interrupted: bool,
    /// Torn last lines found (and dropped: those runs are redone).
    pub torn_lines: u64,
    pub records_file: PathBuf,
    /// Summary files written (empty for a shard of several, or when interrupted).
    pub summaries: Vec<PathBuf>,
}

/// Run (or resume) a study or one shard of it in `opts.out`. `stop` is polled between runs.
pub fn run_study(opts: &StudyOptions, stop: &AtomicBool) -> Result<StudyOutcome> {
    let plan = &opts.plan;
    let out = &opts.out;
    // Everything that can be checked is checked before study.json exists: the grid's size, and
    // the inputs (a missing or broken raster is an input error naming it, exit 2).
    if plan.total_runs() == 0 || plan.total_runs() > crate::limits::MAX_STUDY_RUNS {
        return Err(Error::usage(
            "--runs",
            format!("a study has 1 to {} runs (got {})", crate::limits::MAX_STUDY_RUNS, plan.total_runs()),
        ));
    }
    opts.scenario.true_inputs(plan.seed)?;
    let landscape = opts.landscape.as_deref().map(manifest::LandscapeManifest::of).transpose()?;
    let manifest = Manifest::new(plan, &opts.scenario, landscape, runner::model_check(plan, opts.ground())?)?;
    let created = manifest.create_or_check(out, "--out")?;
    let result = run_checked(opts, stop, &manifest);
    if result.is_err()
        && created
        && records::list_files(out).is_ok_and(|f| f.iter().all(|p| std::fs::metadata(p).is_ok_and(|m| m.len() == 0)))
    {
        // nothing recorded: leave the directory as it was found, free for any configuration
        let _ = std::fs::remove_file(out.join(manifest::MANIFEST_FILE));
    }
    result
}

/// The part of [`run_study`] after `study.json` is in place.
fn run_checked(opts: &StudyOptions, stop: &AtomicBool, manifest: &Manifest) -> Result<StudyOutcome> {
    let plan = &opts.plan;
    let out = &opts.out;
    let (mut writer, torn_own) = RecordWriter::open(out, &opts.shard.records_file_name())?;
    let (recs, torn_other) = records::read_dir(out, plan)?;
    // Torn lines of other shards' files may be writes in progress: counted, never cut here.
    let torn_lines = u64::from(torn_own > 0) + torn_other;
    let done = records::collate(recs, plan, false)
        .map_err(|problems| Error::Invalid { path: out.display().to_string(), problems })?;
    let mut have = vec![false; plan.total_runs()];
    for r in &done {
        have[r.index] = true;
    }
    let shard_runs: Vec<usize> = (0..plan.total_runs()).filter(|&i| opts.shard.contains(i)).collect();
    let todo: Vec<usize> = shard_runs.iter().copied().filter(|&i| !have[i]).collect();
    let skipped = shard_runs.len() - todo.len();
    let label = if opts.shard == Shard::WHOLE { "study".to_string() } else { format!("study shard {}", opts.shard) };
    let mut progress = Progress::new(opts.progress, todo.len(), &label);
    if skipped > 0 || torn_lines > 0 {
        progress.message(&format!(
            "{label}: resuming in {}: {skipped} of {} runs already recorded{}",
            out.display(),
            shard_runs.len(),
            if torn_own > 0 { ", a torn last line dropped (that run is redone)" } else { "" }
        ));
    }
    let exec = runner::execute(plan, opts.ground(), &todo, opts.threads, &mut writer, &mut progress, stop)?;
    let records_file = writer.path().to_path_buf();
    drop(writer);
    let mut summaries = Vec::new();
    if !exec.interrupted && opts.shard.n == 1 {
        let records = load_complete(std::slice::from_ref(out), plan)?;
        summaries = write_summaries(out, manifest, plan, &records)?;
    }
    Ok(StudyOutcome {
        total_runs: plan.total_runs(),
        shard_runs: shard_runs.len(),
        skipped,
        finished: exec.finished,
        wall_s: exec.wall_s,
        interrupted: exec.interrupted,
        torn_lines,
        records_file,
        summaries,
    })
}

/// All records of the study directories `dirs`, sorted by run index; exactly one per run of
/// `plan`, else an error listing the missing and duplicate runs.
pub fn load_complete(dirs: &[PathBuf], plan: &StudyPlan) -> Result<Vec<RunRecord>> {
    let mut all = Vec::new();
    for d in dirs {
        all.extend(records::read_dir(d, plan)?.0);
    }
    records::collate(all, plan, true).map_err(|problems| Error::Invalid {
        path: dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(" + "),
        problems,
    })
}

/// Write `summary.csv`, `fig10.csv`, `fig9.png`, `fig10.png` (one pair per extra planner:
/// `fig9-NAME.png`, `fig10-NAME.png`) and `report.md` into `out`. `records`: sorted, complete.
pub fn write_summaries(
    out: &Path,
    manifest: &Manifest,
    plan: &StudyPlan,
    records: &[RunRecord],
) -> Result<Vec<PathBuf>> {
    let stats = summary::cell_stats(plan, records);
    let bins = summary::fig10_bins(plan, records);
    let mut written = Vec::new();
    let mut put = |name: &str, bytes: &[u8]| -> Result<()> {
        let p = out.join(name);
        write_atomic(&p, bytes)?;
        written.push(p);
        Ok(())
    };
    let swe_stats = summary::swe_cell_stats(plan, records);
    put("summary.csv", summary::summary_csv_with_swe(&stats, &swe_stats).as_bytes())?;
    put("fig10.csv", summary::fig10_csv(&bins).as_bytes())?;
    let report = report::report_md(manifest, plan, records, &stats) + &report_swe::swe_section(plan, records);
    put("report.md", report.as_bytes())?;
    for (i, &planner) in plan.planners.iter().enumerate() {
        // `ensemble:paper` → fig9-ensemble-paper.png (no colon in file names)
        let suffix = if i == 0 { String::new() } else { format!("-{}", planner.name().replace(':', "-")) };
        let f9 = out.join(format!("fig9{suffix}.png"));
        let f10 = out.join(format!("fig10{suffix}.png"));
        figures::write_fig9(&f9, plan, planner, &stats)?;
        figures::write_fig10(&f10, planner, &bins)?;
        written.push(f9);
        written.push(f10);
    }
    Ok(written)
}
