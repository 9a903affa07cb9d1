//! `firefront study`: the Monte Carlo grid of the paper's Fig. 9 / Fig. 10, resumable and
//! shardable (see `firefront::study` and docs/study.md).

use clap::Args;
use firefront::mission::Historical;
use firefront::study::arm::{Arm, PlanOn};
use firefront::study::plan::{Seeding, StudyPlan};
use firefront::study::progress::ProgressMode;
use firefront::study::shard::Shard;
use firefront::study::{run_study, StudyOptions};
use firefront::{Error, Result};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Historical-data scenarios (Table I), comma-separated: A (−40 %), B (+5 %), C (+40 %);
    /// D (not in the paper): a spatially varying error (the scenario's `[historical] d_*`).
    #[arg(long, value_enum, value_delimiter = ',', default_value = "A,B,C")]
    pub historical: Vec<Historical>,
    /// UAV counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,5")]
    pub uavs: Vec<String>,
    /// Runs per cell (historical × UAV count × planner).
    #[arg(long, default_value_t = 50)]
    pub runs: usize,
    /// Planners, comma-separated: paper, circulate, uncertainty; each may say what the UAVs
    /// plan on, `sws:paper` or `ensemble:uncertainty` (bare names take `--estimator`).
    #[arg(long, value_delimiter = ',', default_value = "paper")]
    pub planner: Vec<String>,
    /// What the UAVs of a bare planner name plan on: `sws` (the paper's system) or `ensemble`
    /// (the assimilating ensemble, SWE, 256 members on the CPU, beside SWS).
    #[arg(long, default_value = "sws")]
    pub estimator: String,
    /// Study seed; every run's seed is derived from it and the run's index.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// How run seeds are derived: `paired` (the same fires in every cell, seed from the
    /// replicate number) or `independent` (seed from the run index).
    #[arg(long, value_enum, default_value_t = Seeding::Paired)]
    pub seeding: Seeding,
    /// Worker threads (default: SLURM_CPUS_PER_TASK inside Slurm, else all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Study directory (created; an existing study there is resumed).
    #[arg(long, default_value = "out/study")]
    pub out: PathBuf,
    /// Run only shard K of N (0-based K: runs with index % N == K). Default inside a Slurm
    /// array task: from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT; else the whole study.
    #[arg(long)]
    pub shard: Option<String>,
    /// Simulated minutes per run (default: the scenario's duration, 120 in the paper).
    #[arg(long, allow_negative_numbers = true)]
    pub minutes: Option<f64>,
    /// Scenario file (TOML); default: the built-in paper scenario.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Progress: auto (bar on a terminal, plain lines otherwise), lines, quiet.
    #[arg(long, value_enum, default_value_t = ProgressMode::Auto)]
    pub progress: ProgressMode,
    /// Every run on a landscape (`--landscape FILE|demo` and `monitor --landscape`'s weather
    /// flags) instead of the paper's fields: see docs/monitor-landscape.md.
    #[command(flatten)]
    pub land: super::monitor_landscape::LandscapeMonitorArgs,
}

/// Signals received (Ctrl-C, SIGTERM, SIGHUP).
static SIGNALS: AtomicUsize = AtomicUsize::new(0);
static STOP: AtomicBool = AtomicBool::new(false);

fn parse_list<T>(flag: &str, items: &[String], parse: impl Fn(&str) -> Option<T>, expected: &str) -> Result<Vec<T>>
where
    T: PartialEq,
{
    let mut out = Vec::new();
    for raw in items {
        let s = raw.trim();
        let v = parse(s).ok_or_else(|| Error::usage(flag, format!("'{s}' is not {expected}")))?;
        if out.contains(&v) {
            return Err(Error::usage(flag, format!("'{s}' is listed twice")));
        }
        out.push(v);
    }
    if out.is_empty() {
        return Err(Error::usage(flag, "the list is empty"));
    }
    Ok(out)
}

/// A list flag's values, refusing an empty list and repeats.
fn unique<T: PartialEq + std::fmt::Debug>(flag: &str, items: Vec<T>) -> Result<Vec<T>> {
    let mut out: Vec<T> = Vec::new();
    for v in items {
        if out.contains(&v) {
            return Err(Error::usage(flag, format!("{v:?} is listed twice")));
        }
        out.push(v);
    }
    if out.is_empty() {
        return Err(Error::usage(flag, "the list is empty"));
    }
    Ok(out)
}

fn default_threads() -> usize {
    if let Some(n) = std::env::var("SLURM_CPUS_PER_TASK").ok().and_then(|v| v.trim().parse::<usize>().ok()) {
        if n > 0 {
            return n;
        }
    }
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

// Long by design: flag checks in --help order, then plan, manifest, runs, summaries: a straight sequence.
pub fn run(a: StudyArgs) -> Result<()> {
    let historical = unique("--historical", a.historical)?;
    let max_uavs = firefront::limits::MAX_UAVS;
    let uavs = parse_list(
        "--uavs",
        &a.uavs,
        |s| s.parse::<usize>().ok().filter(|&n| (1..=max_uavs).contains(&n)),
        &format!("a UAV count between 1 and {max_uavs}"),
    )?;
    let default_on = match a.estimator.trim().to_ascii_lowercase().as_str() {
        "sws" => PlanOn::Sws,
        "ensemble" | "swe" => PlanOn::Swe,
        other => return Err(Error::usage("--estimator", format!("expected sws or ensemble (got '{other}')"))),
    };
    let planners = parse_list(
        "--planner",
        &a.planner,
        |s| Arm::parse_with(s, default_on),
        "a planner (paper, circulate, uncertainty, optionally as sws:NAME or ensemble:NAME)",
    )?;
    if a.runs == 0 {
        return Err(Error::usage("--runs", "must be at least 1"));
    }
    let max_runs = firefront::limits::MAX_STUDY_RUNS;
    let cells = planners.len() * historical.len() * uavs.len();
    let total = a.runs.checked_mul(cells).filter(|&t| t <= max_runs).ok_or_else(|| {
        Error::usage(
            "--runs",
            format!(
                "{} runs × {cells} cells is more than {max_runs} runs in one study (fewer runs, or split the grid)",
                a.runs
            ),
        )
    })?;
    firefront::budget::check(
        "--runs",
        &format!("the bookkeeping of {total} runs"),
        total as f64 * firefront::limits::STUDY_BYTES_PER_RUN,
    )?;
    let (seeding, progress) = (a.seeding, a.progress);
    let threads = match a.threads {
        Some(0) => return Err(Error::usage("--threads", "must be at least 1")),
        Some(n) => n,
        None => default_threads(),
    };
    super::check_threads(if a.threads.is_some() { "--threads" } else { "--threads (default)" }, threads)?;
    super::monitor_landscape::refuse_strays(&a.land, a.scenario.is_some(), "study")?;
    let mut scenario = super::load_scenario(a.scenario.as_deref())?;
    if let Some(m) = a.minutes {
        scenario.time.duration_min = m;
    }
    super::recheck(&scenario, &[("time.duration_min", "--minutes")])?;
    let (scenario, landscape) = super::monitor_landscape::open_landscape(&a.land, scenario, a.minutes.is_some())?;
    let minutes = scenario.time.duration_min;
    if let Some(l) = landscape.as_ref().filter(|l| !l.more_fires.is_empty()) {
        if planners.iter().any(|p| p.plan_on == PlanOn::Swe) {
            return Err(Error::usage(
                "--planner/--estimator",
                format!(
                    "an arm plans on the ensemble, which follows one fire, and the ignition file gives {} \
                     separate fires; give sws arms only (or one fire at a time)",
                    l.more_fires.len() + 1
                ),
            ));
        }
    }
    let (shard, shard_note) = match &a.shard {
        Some(s) => (Shard::parse(s).map_err(|m| Error::usage("--shard", m))?, None),
        None => match Shard::from_slurm_env(|k| std::env::var(k).ok())? {
            Some((s, why)) => (s, Some(why)),
            None => (Shard::WHOLE, None),
        },
    };
    let plan = StudyPlan { planners, historical, uavs, runs: a.runs, seed: a.seed, seeding, minutes };
    let out = firefront::output::prepare_out_dir(&a.out, "--out")?;
    if let Some(why) = shard_note {
        eprintln!("study: {why}");
    }

    ctrlc::set_handler(|| {
        let n = SIGNALS.fetch_add(1, Ordering::SeqCst);
        STOP.store(true, Ordering::SeqCst);
        if n == 0 {
            eprintln!("\nstudy: stopping: finishing the runs in flight (interrupt again to abandon them)");
        } else {
            eprintln!(
                "\nstudy: abandoning the runs in flight; finished runs are kept. Run the same command again to resume."
            );
            std::process::exit(130);
        }
    })
    .map_err(|e| Error::Runtime(format!("cannot install the Ctrl-C handler: {e}")))?;

    let opts = StudyOptions { plan, scenario, landscape, out: out.clone(), shard, threads, progress };
    let o = run_study(&opts, &STOP)?;
    let rate = if o.finished > 0 {
        format!("{:.2} runs/s", o.finished as f64 / o.wall_s.max(1e-9))
    } else {
        "nothing to run".to_string()
    };
    let part = if shard == Shard::WHOLE {
        String::new()
    } else {
        format!(" (shard {shard}: {} of {} runs)", o.shard_runs, o.total_runs)
    };
    println!(
        "study{part}: {} runs done now, {} skipped (already recorded), {:.1} s wall, {} with {} thread(s)",
        o.finished, o.skipped, o.wall_s, rate, threads
    );
    if o.interrupted {
        return Err(Error::Runtime(format!(
            "interrupted: {} of {} runs of this {} are recorded in {}; run the same command again to do only the rest",
            o.skipped + o.finished,
            o.shard_runs,
            if shard == Shard::WHOLE { "study" } else { "shard" },
            o.records_file.display()
        )));
    }
    if o.summaries.is_empty() {
        println!(
            "records in {}; when every shard is done: firefront merge {}",
            o.records_file.display(),
            out.display()
        );
    } else {
        let names: Vec<String> = o
            .summaries
            .iter()
            .map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default())
            .collect();
        println!("wrote {}/{{{}}}", out.display(), names.join(", "));
    }
    Ok(())
}
