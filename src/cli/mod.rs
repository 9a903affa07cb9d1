//! Subcommands, one file each.

mod behave;
mod behave_landscape;
mod bench;
mod check;
mod forecast;
mod forecast_landscape;
mod forecast_landscape_inputs;
mod merge;
mod monitor;
mod monitor_landscape;
mod scenario_cmd;
mod spread;
mod spread_landscape;
mod study;

use clap::{Parser, Subcommand};
use firefront::Result;

/// Wildfire perimeter forecasting and closed-loop multi-UAV monitoring.
#[derive(Debug, Parser)]
#[command(name = "firefront", version, about, long_about = None)]
pub struct Cli {
    /// Memory budget (bytes, or with K, M, G, T): inputs that would need more are refused before
    /// anything is allocated. Default: the smaller of the address-space limit (ulimit -v) and
    /// the memory available; also FIREFRONT_MAX_MEMORY.
    #[arg(long = "max-memory", global = true, allow_hyphen_values = true, value_parser = parse_max_memory)]
    pub max_memory: Option<u64>,
    #[command(subcommand)]
    pub command: Command,
}

fn parse_max_memory(s: &str) -> std::result::Result<u64, String> {
    firefront::budget::parse_size(s).ok_or_else(|| format!("expected a size such as 512M or 4G (got `{s}`)"))
}

/// Worker threads of the global pool: `RAYON_NUM_THREADS` when set, checked against
/// [`MAX_THREADS`](firefront::limits::MAX_THREADS) and the memory budget; the pool is built
/// here so that a failure to start it is an error, not a panic later.
pub fn start_thread_pool() -> Result<()> {
    use firefront::Error;
    let var = "RAYON_NUM_THREADS";
    if let Ok(v) = std::env::var(var) {
        let n: usize =
            v.trim().parse().map_err(|_| Error::usage(var, format!("expected a thread count (got `{v}`)")))?;
        check_threads(var, n)?;
    }
    rayon::ThreadPoolBuilder::new()
        .build_global()
        .map_err(|e| Error::Runtime(format!("cannot start the worker threads: {e}")))
}

/// A thread count within [0, MAX_THREADS] whose stacks fit the memory budget; `what` names the
/// flag or variable.
pub fn check_threads(what: &str, n: usize) -> Result<()> {
    use firefront::limits::{MAX_THREADS, THREAD_BYTES};
    if n > MAX_THREADS {
        return Err(firefront::Error::usage(what, format!("at most {MAX_THREADS} threads (got {n})")));
    }
    firefront::budget::check(what, &format!("{n} worker threads"), n as f64 * THREAD_BYTES)
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the fire alone (truth fields) and write its perimeters.
    Spread(Box<spread::SpreadArgs>),
    /// Print a built-in scenario as commented TOML (`firefront scenario paper`).
    Scenario(scenario_cmd::ScenarioArgs),
    /// Validate a scenario file and list all its problems.
    Check(check::CheckArgs),
    /// The paper's closed-loop multi-UAV monitoring run (truth, SWS, SWH, MWU): metrics, figures, replay.
    Monitor(monitor::MonitorArgs),
    /// Monte Carlo study of the paper's Fig. 9/10 grid: resumable, shardable (Slurm arrays).
    Study(study::StudyArgs),
    /// Combine study shards and write the summaries (summary.csv, fig9/10.png, report.md).
    Merge(merge::MergeArgs),
    /// Ensemble forecast (GPU or CPU): burn probability, arrival quantiles, P10/P50/P90, skill.
    Forecast(forecast::ForecastArgs),
    /// Time the ensemble backends (CPU one thread, all threads, GPU) over members × vertices.
    Bench(bench::BenchArgs),
    /// Surface and crown fire behaviour at one point (Rothermel, as BehavePlus; Van Wagner, Scott & Reinhardt, Finney or Cruz), or at every cell of a landscape (--landscape, as FlamMap's basic run).
    Behave(behave::BehaveArgs),
}

pub fn run(cli: Cli) -> Result<()> {
    if let Some(b) = cli.max_memory {
        firefront::budget::set_max_memory(b);
    } else if let Ok(v) = std::env::var(firefront::budget::ENV_VAR) {
        if firefront::budget::parse_size(&v).is_none() {
            return Err(firefront::Error::usage(
                firefront::budget::ENV_VAR,
                format!("expected a size such as 512M or 4G (got `{v}`)"),
            ));
        }
    }
    start_thread_pool()?;
    match cli.command {
        Command::Spread(a) => spread::run(*a),
        Command::Scenario(a) => scenario_cmd::run(a),
        Command::Check(a) => check::run(a),
        Command::Monitor(a) => monitor::run(a),
        Command::Study(a) => study::run(a),
        Command::Merge(a) => merge::run(a),
        Command::Forecast(a) => forecast::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Behave(a) => behave::run(a),
    }
}

/// Load `--scenario FILE` or the built-in paper scenario.
pub fn load_scenario(path: Option<&std::path::Path>) -> Result<firefront::scenario::Scenario> {
    match path {
        Some(p) => firefront::scenario::Scenario::from_file(p),
        None => Ok(firefront::scenario::Scenario::paper()),
    }
}

/// Re-check a scenario after command-line overrides; problems name the flag that set the key.
pub fn recheck(s: &firefront::scenario::Scenario, flags: &[(&str, &str)]) -> Result<()> {
    let problems = s.check();
    if problems.is_empty() {
        return Ok(());
    }
    let lines: Vec<String> = problems
        .into_iter()
        .map(|(key, msg)| match flags.iter().find(|(k, _)| *k == key) {
            Some((_, flag)) => format!("{flag}: {msg}"),
            None => format!("{key}: {msg}"),
        })
        .collect();
    Err(firefront::Error::Invalid { path: "command line".into(), problems: lines })
}
