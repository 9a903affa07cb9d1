//! Subcommands, one file each.

mod behave;
mod bench;
mod check;
mod forecast;
mod merge;
mod monitor;
mod scenario_cmd;
mod spread;
mod study;

use clap::{Parser, Subcommand};
use firefront::Result;

/// Wildfire perimeter forecasting and closed-loop multi-UAV monitoring.
#[derive(Debug, Parser)]
#[command(name = "firefront", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the fire alone (truth fields) and write its perimeters.
    Spread(spread::SpreadArgs),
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
    /// Surface and crown fire behaviour at one point (Rothermel, as BehavePlus; Van Wagner, Scott & Reinhardt or Cruz).
    Behave(behave::BehaveArgs),
}

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Spread(a) => spread::run(a),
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
