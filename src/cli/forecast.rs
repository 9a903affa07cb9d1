//! `firefront forecast`: a burn-probability forecast from a start state, on the CPU or a GPU.

use clap::Args;
use firefront::assimilation::memory::{
    ParameterMemory, CONTINUATION_ROS_MEMORY_MIN, LANDSCAPE_CONTINUATION_WIND_MEMORY_MIN,
};
use firefront::assimilation::observed::{ObserveSettings, TimedObservation};
use firefront::assimilation::parameters::{MemberParameters, ParameterPrior};
use firefront::assimilation::turns::{self, TurnMode, TurnPlan};
use firefront::ensemble::assets::Asset;
use firefront::ensemble::forecast::{run_forecast, ForecastConfig, ForecastResult, TruthSpec};
use firefront::ensemble::from_monitor::AssimilatedStart;
use firefront::ensemble::from_monitor::{read_monitor_start, MonitorStart};
use firefront::ensemble::PerturbationSpec;
use firefront::ensemble::{Backend, BackendChoice};
use firefront::error::Error;
use firefront::field::{Field, FireInputs, Raster};
use firefront::fire::simulate::simulate;
use firefront::fire::Front;
use firefront::math::Point;
use firefront::output::esri::esri_ascii;
use firefront::output::{prepare_out_dir, write_atomic};
use firefront::scenario::Scenario;
use firefront::Result;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ForecastArgs {
    /// Scenario file (TOML); default: the built-in paper scenario.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Seed of the scenario's fields and of the members' perturbations (default: the
    /// scenario's, or the monitoring run's with --from-monitor).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Start from the true fire at this time, min since ignition (default 30). With
    /// --from-monitor: the state `monitor --state-at` kept at this time (DIR/states/<T>min,
    /// the assimilated ensemble included), else the SWS snapshot at this time (default: the
    /// run's end).
    #[arg(long = "from-min", allow_negative_numbers = true)]
    pub from_min: Option<f64>,
    /// Start from the fused SWS perimeter a `firefront monitor` run wrote into DIR: its final
    /// state, DIR/state.json (ring, truth, scenario, seed, historical scenario); an earlier
    /// --from-min takes the state kept there (`monitor --state-at`) or else that snapshot from
    /// DIR/perimeters.csv.
    #[arg(long = "from-monitor")]
    pub from_monitor: Option<PathBuf>,
    /// Number of members.
    #[arg(long, default_value_t = 512)]
    pub members: usize,
    /// With --from-monitor of a run that had an assimilating ensemble (`monitor --estimator
    /// ensemble`): `ensemble` continues from its members, each with its own ring and learned
    /// parameters (--members and the perturbation flags are then unused); `sws` starts fresh
    /// perturbations from the fused SWS perimeter. Default: ensemble when the run has one.
    #[arg(long, value_enum)]
    pub start: Option<StartChoice>,
    /// With `--start ensemble`: the memory of the learned wind speed and direction offsets, min
    /// (they relax toward the prior on this time scale: a wind-forecast error does not outlast a
    /// change of the wind); `inf` keeps them as learned. Default 30, and 120 when continuing a
    /// landscape loop (whose historical wind is biased for the whole run).
    #[arg(long = "wind-memory-min", allow_negative_numbers = true)]
    pub wind_memory_min: Option<f64>,
    /// With `--start ensemble`: the memory of the learned R factors, min (they and their
    /// spread relax toward the prior on this time scale, slower than the wind's; default 60);
    /// `inf` keeps them as learned (the default for fresh members, as with `--observe`).
    #[arg(long = "ros-memory-min", allow_negative_numbers = true)]
    pub ros_memory_min: Option<f64>,
    /// With `--start ensemble`: redraw the learned global wind offsets around zero at a turn of
    /// the historical wind (its mean direction changes by more than 12° within 10 min), with the
    /// spread the loop's jumps measured (RMS/√2; else the prior's); the local lattices keep
    /// relaxing on --wind-memory-min. `auto`: at
    /// the start, when the state sits just after a turn the loop has not re-learned, for a
    /// channel (direction, speed) whose error jumped at a turn during the loop (its shift test
    /// fired within 10 min after one); `yes`:
    /// at such a start and at every turn inside the forecast; `no`: never (the offsets relax on
    /// --wind-memory-min only).
    #[arg(long = "forget-at-turns", value_enum, default_value_t = TurnMode::Auto)]
    pub forget_at_turns: TurnMode,
    /// Forecast horizon, min (default 60; with --farsite-input, its run's length).
    #[arg(long = "horizon-min", allow_negative_numbers = true)]
    pub horizon_min: Option<f64>,
    /// auto (a real GPU if there is one, else the CPU), cpu, or gpu (any adapter, lavapipe too).
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// Fields the members are perturbations of: `truth` (the scenario's true fields) or the
    /// historical scenario A, B or C (the truth scaled by Table I's factor) or D (the truth with
    /// a smooth random error drawn from the seed, as `monitor --historical D`), or with
    /// --from-monitor `sws`: the run's SWS fused fields (its historical fields overwritten where
    /// the UAVs measured, from DIR/sws_fused_*.asc). Default: truth, or the monitoring run's
    /// historical scenario with --from-monitor.
    #[arg(long)]
    pub fields: Option<String>,
    /// σ of ln(R multiplier) per member.
    #[arg(long = "ros-log-std", allow_negative_numbers = true, default_value_t = PerturbationSpec::default().ros_log_std)]
    pub ros_log_std: f64,
    /// σ of the wind speed offset per member, m/s.
    #[arg(long = "wind-speed-std", allow_negative_numbers = true, default_value_t = PerturbationSpec::default().wind_speed_std_m_per_s)]
    pub wind_speed_std: f64,
    /// σ of the wind direction offset per member, degrees.
    #[arg(long = "wind-dir-std-deg", allow_negative_numbers = true, default_value_t = PerturbationSpec::default().wind_dir_std_deg)]
    pub wind_dir_std_deg: f64,
    /// σ of ln(spatially correlated R factor); 0 turns it off.
    #[arg(long = "noise-log-std", allow_negative_numbers = true, default_value_t = PerturbationSpec::default().noise_log_std)]
    pub noise_log_std: f64,
    /// Correlation length (lattice spacing) of the R noise, m.
    #[arg(long = "noise-length-m", allow_negative_numbers = true, default_value_t = PerturbationSpec::default().noise_length_m)]
    pub noise_length_m: f64,
    /// Output grid cell, m.
    #[arg(long = "cell-m", allow_negative_numbers = true, default_value_t = 50.0)]
    pub cell_m: f64,
    /// Cell of the kernel's input grid, m.
    #[arg(long = "field-cell-m", allow_negative_numbers = true, default_value_t = 50.0)]
    pub field_cell_m: f64,
    /// Re-sample the input fields this often, min (0: every step).
    #[arg(long = "field-refresh-min", allow_negative_numbers = true, default_value_t = 1.0)]
    pub field_refresh_min: f64,
    /// Rasterise the fronts this often, min (the resolution of arrival times).
    #[arg(long = "snapshot-every-min", allow_negative_numbers = true, default_value_t = 1.0)]
    pub snapshot_every_min: f64,
    /// Assets to report on (towns, roads, power lines): a GeoJSON FeatureCollection (WGS84) of
    /// Point, MultiPoint, LineString, MultiLineString, Polygon or MultiPolygon features, each
    /// named by its `name` property. forecast.json's `assets` then gives, per feature, the
    /// probability that the fire reaches it within the horizon and the P10/P50/P90 arrival times.
    #[arg(long)]
    pub assets: Option<PathBuf>,
    /// Observations to assimilate as the forecast runs (a fire no UAV of ours flew): a GeoJSON
    /// FeatureCollection (WGS84) of Polygon/MultiPolygon features (observed perimeters, e.g. from
    /// an infrared flight) and Point/MultiPoint features (hotspot detections: fronts that fall
    /// short grow to them), each with a `t_min` property (minutes since ignition). Without an assimilated start the members are drawn from the
    /// assimilation's parameter prior (the perturbation flags are then unused); with --landscape,
    /// from the loop's landscape prior (wind offsets and fields, moisture factors), which the
    /// observations correct.
    #[arg(long)]
    pub observe: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "out/forecast")]
    pub out: PathBuf,
    /// Forecast on a landscape: FARSITE `.lcp`, GeoTIFF (LANDFIRE band order), a directory of
    /// LANDFIRE layers, or `demo`. The kernel then computes Rothermel's surface fire per vertex
    /// and crown fire under a canopy; members perturb the fuel moistures and the wind. Coordinates of inputs
    /// and outputs are the landscape's CRS.
    #[arg(long, help_heading = "Landscape")]
    pub landscape: Option<String>,
    /// Fuel-map error: the probability, in [0, 1], that a member burns a standard fuel model
    /// of the landscape as a neighbour in its type (GR2 as GR1 or GR3, SH5 as SH4 or SH6: the
    /// numbering orders each type by load), drawn per member and model, at the place's
    /// moistures (default 0: the map's models); with --observe the members learn their choices
    /// from the observations (see --keep-fuel-choices). Not with --from-monitor (its members
    /// burn the loop's choices).
    #[arg(long = "fuel-swap", value_name = "P", allow_negative_numbers = true, help_heading = "Landscape")]
    pub fuel_swap: Option<f64>,
    /// With fuel swaps (`--fuel-swap`, or a loop's) and `--observe`: each member keeps its fuel
    /// choices instead of learning them from the observations.
    #[arg(long = "keep-fuel-choices", help_heading = "Landscape")]
    pub keep_fuel_choices: bool,
    #[command(flatten)]
    pub land: super::forecast_landscape::LandscapeRunArgs,
    #[command(flatten)]
    pub land_files: super::forecast_landscape_inputs::LandscapeFileArgs,
}

impl ForecastArgs {
    /// `--horizon-min`, or its default.
    pub fn horizon_min(&self) -> f64 {
        self.horizon_min.unwrap_or(DEFAULT_HORIZON_MIN)
    }
}

/// The forecast horizon when `--horizon-min` is not given, min.
pub const DEFAULT_HORIZON_MIN: f64 = 60.0;

/// A GeoJSON file of `flag` read through `reader` into the scenario's local metres: a problem
/// with the file is a usage error naming the flag (exit 2), the reader's notices go to stderr.
fn read_wgs84_file<T>(
    flag: &str,
    path: &Path,
    s: &Scenario,
    expected: &str,
    reader: impl FnOnce(&Path, &dyn Fn(f64, f64) -> std::result::Result<(f64, f64), String>) -> Result<(T, Vec<String>)>,
) -> Result<T> {
    let file = path.display();
    let crs = s
        .georef
        .crs()
        .map_err(|e| Error::usage(flag, format!("{file}: the scenario's [georef] gives no CRS to place it: {e}")))?;
    let (v, notices) = reader(path, &|lon, lat| crs.from_wgs84(lon, lat)).map_err(|e| flag_error(flag, expected, e))?;
    for n in notices {
        eprintln!("notice: {flag} {file}: {n}");
    }
    Ok(v)
}

/// A reader's error as the error of the flag that named the file (exit 2: the user's input).
pub(super) fn flag_error(flag: &str, expected: &str, e: Error) -> Error {
    match e {
        Error::Invalid { .. } => Error::usage(flag, e.to_string()),
        Error::Read { .. } => Error::usage(flag, format!("{e} (expected {expected})")),
        // the memory budget's message names the file already
        e if e.exit_code() == 2 => Error::usage(flag, e.to_string()),
        e => e,
    }
}

/// What `--observe` expects, for its messages.
pub(super) const OBSERVE_EXPECTED: &str =
    "a GeoJSON FeatureCollection of perimeter polygons and hotspot points with `t_min`";

/// The observations of `--observe FILE` in the scenario's local metres, sorted by time.
fn read_observations(path: &Path, s: &Scenario) -> Result<Vec<TimedObservation>> {
    read_wgs84_file("--observe", path, s, OBSERVE_EXPECTED, |p, project| {
        firefront::vector_input::read_observations_geojson(p, project)
    })
}

/// The parameters of `members` members that `--observe` assimilates into fit the memory budget:
/// the state vectors (the globals, three channels per lattice node, `extra` more per member) with
/// the filter's augmented copies (one offset per probe).
pub(super) fn check_observe_members(members: usize, prior: &ParameterPrior, domain_m: f64, extra: usize) -> Result<()> {
    let layout = firefront::assimilation::parameters::LatticeLayout::covering(domain_m, prior.lattice_m);
    let dims = firefront::assimilation::parameters::FIRST_NODE
        + 3 * layout.nodes()
        + extra
        + firefront::limits::MAX_OBSERVATION_PROBES;
    firefront::budget::check(
        "--members",
        &format!("the parameters of {members} members to assimilate --observe into"),
        members as f64 * dims as f64 * 16.0,
    )
}

/// The observations within a forecast's window [start, end) min since ignition (one at the
/// horizon could change nothing); the others are named on stderr and dropped.
pub(super) fn observations_in_window(
    observations: Vec<TimedObservation>,
    start_min: f64,
    end_min: f64,
) -> Vec<TimedObservation> {
    let (inside, outside): (Vec<_>, Vec<_>) =
        observations.into_iter().partition(|o| o.t_min >= start_min && o.t_min < end_min);
    for o in &outside {
        eprintln!(
            "notice: --observe: features[{}] at t = {} min lies outside the forecast ([{}, {}) min); not assimilated",
            o.feature,
            firefront::limits::fmt(o.t_min),
            firefront::limits::fmt(start_min),
            firefront::limits::fmt(end_min)
        );
    }
    inside
}

/// Longest start time and horizon accepted, min (a week).
const MAX_MIN: f64 = firefront::ensemble::from_monitor::MAX_T_MIN;

pub(super) fn positive(flag: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::usage(flag, format!("must be a finite number > 0 (got {})", firefront::limits::fmt(v))))
    }
}

/// What `--assets` expects, for its messages.
pub(super) const ASSETS_EXPECTED: &str = "a GeoJSON FeatureCollection of point, line or polygon features";

/// The assets of `--assets FILE` in the scenario's local metres, with a notice on stderr for
/// what the reader dropped and for each asset wholly outside the domain.
fn read_assets(path: &Path, s: &Scenario) -> Result<Vec<Asset>> {
    let file = path.display();
    let assets = read_wgs84_file("--assets", path, s, ASSETS_EXPECTED, |p, project| {
        firefront::vector_input::read_assets_geojson(p, project)
    })?;
    let g = s.domain.size_m;
    let domain = firefront::geometry::Aabb::new(firefront::math::pt(0.0, 0.0), firefront::math::pt(g, g));
    for a in &assets {
        if !a.shape.bbox().overlaps(&domain) {
            eprintln!(
                "notice: --assets {file}: `{}` lies outside the domain (0 to {g} m east and north of [georef]); \
                 no fire reaches it",
                a.name
            );
        }
    }
    Ok(assets)
}

/// The start of a forecast.
struct Start {
    ring: Vec<Point>,
    t_min: f64,
    truth_ring: Vec<Point>,
    fields: String,
    source: Value,
    assimilated: Option<firefront::ensemble::from_monitor::AssimilatedStart>,
}

/// The members' perturbations from the flags, checked (each error names its flag), with their
/// ceilings (σ of ln R: a factor e^±3 at one σ is already extreme).
pub fn perturbation_flags(a: &ForecastArgs) -> Result<PerturbationSpec> {
    use firefront::limits::{in_range, MAX_ANGLE_STD_DEG, MAX_WIND_M_PER_S};
    let perturb = PerturbationSpec {
        ros_log_std: a.ros_log_std,
        wind_speed_std_m_per_s: a.wind_speed_std,
        wind_dir_std_deg: a.wind_dir_std_deg,
        noise_log_std: a.noise_log_std,
        noise_length_m: a.noise_length_m,
        control_member: false,
    };
    if let Some((flag, msg)) = perturb.problems().into_iter().next() {
        return Err(Error::usage(flag, msg));
    }
    for (flag, v, max) in [
        ("--ros-log-std", a.ros_log_std, 3.0),
        ("--noise-log-std", a.noise_log_std, 3.0),
        ("--wind-speed-std", a.wind_speed_std, MAX_WIND_M_PER_S),
        ("--wind-dir-std-deg", a.wind_dir_std_deg, MAX_ANGLE_STD_DEG),
    ] {
        in_range(v, 0.0, max, false).map_err(|m| Error::usage(flag, m))?;
    }
    Ok(perturb)
}

/// What a forecast from a monitoring run starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StartChoice {
    /// The run's assimilated ensemble (members and their parameters).
    Ensemble,
    /// The run's fused SWS perimeter, perturbed afresh.
    Sws,
}

/// `--from-monitor DIR --from-min T`: the folder of the state `monitor --state-at` kept at T
/// when there is one (everything the forecast reads of the run is then read there), else DIR,
/// with a notice naming the kept times when the run has others.
fn kept_state_or_run(dir: PathBuf, from_min: Option<f64>) -> PathBuf {
    use firefront::ensemble::from_monitor::{kept_state_dir, kept_state_times};
    if let Some(kept) = kept_state_dir(&dir, from_min) {
        eprintln!("forecast: --from-min: continuing the state the loop kept then, {}", kept.display());
        return kept;
    }
    let times = kept_state_times(&dir);
    if let (Some(t), false) = (from_min, times.is_empty()) {
        let list: Vec<String> = times.iter().map(i64::to_string).collect();
        eprintln!(
            "notice: {} kept the loop's state at {} min, not at {}: starting from the run's snapshot at or before it",
            dir.display(),
            list.join(", "),
            firefront::limits::fmt(t)
        );
    }
    dir
}

/// The start from a monitoring run read by `firefront::ensemble::from_monitor`: the truth from
/// its true ring, or simulated when an older run has none at that time.
fn start_from_monitor(dir: &Path, m: MonitorStart, choice: Option<StartChoice>) -> Result<Start> {
    let assimilated = match (choice, m.ensemble) {
        (Some(StartChoice::Sws), _) => None,
        (_, Some(e)) => Some(e),
        (Some(StartChoice::Ensemble), None) => {
            return Err(Error::usage(
                "--start ensemble",
                format!(
                    "{} holds no assimilated ensemble at {} min (a run of `monitor --estimator ensemble` writes one at its end)",
                    dir.join("state.json").display(),
                    firefront::limits::fmt(m.t_min)
                ),
            ))
        }
        (None, None) => None,
    };
    if !(m.more_rings.is_empty() && m.more_truth_rings.is_empty()) {
        // (several fires are a landscape loop's; without its state the folder reads as the paper's)
        return Err(Error::Invalid {
            path: dir.join("perimeters.csv").display().to_string(),
            problems: vec!["several fires (a `fire` column): a landscape loop's, whose state.json is missing".into()],
        });
    }
    let truth_ring = match m.truth_ring {
        Some(r) => r,
        None => true_fire_at(&m.scenario, m.t_min)?,
    };
    Ok(Start {
        ring: m.ring,
        t_min: m.t_min,
        truth_ring,
        // None only when --fields is given (an older run's summary.json is then not read for it)
        fields: m.historical.map(|h| h.letter().to_string()).unwrap_or_else(|| "truth".into()),
        source: json!({
            "kind": "monitor",
            "dir": dir.display().to_string(),
            "t_min": m.t_min,
            "start": if assimilated.is_some() { "ensemble" } else { "sws" },
        }),
        assimilated,
    })
}

/// The true fire of the scenario at `t_min` (the `spread` engine from the ignition).
fn true_fire_at(s: &Scenario, t_min: f64) -> Result<Vec<Point>> {
    let inputs = s.true_inputs(s.seed)?;
    let run = simulate(Front::new(s.ignition_ring(), 0.0), &inputs, &s.step_params(), t_min, t_min.max(1.0), "true");
    Ok(run.front.ring)
}

/// The members' base fields: the truth, or historical scenario A–D of the run's seed
/// (through [`Scenario::historical_inputs`], as the monitor builds them), covering the
/// forecast up to `end_min`.
fn fields_for(s: &Scenario, truth: &FireInputs, which: &str, end_min: f64) -> Result<FireInputs> {
    match which {
        "truth" => Ok(truth.clone()),
        w => match firefront::mission::Historical::parse(w) {
            Some(h) => Ok(s.historical_inputs(truth, h, s.seed, s.time.duration_min.max(end_min))),
            None => Err(Error::usage("--fields", format!("expected truth, A, B, C or D (got `{w}`)"))),
        },
    }
}

/// A parameter memory for people: "15 min", or no limit for `inf`.
/// `--cell-m` and `--field-cell-m` over a domain of side `g` (m): at most 4 M cells each.
pub fn check_grid_cells(a: &ForecastArgs, g: f64) -> Result<()> {
    for (flag, cell) in [("--cell-m", a.cell_m), ("--field-cell-m", a.field_cell_m)] {
        let n = (g / cell).ceil();
        if n * n > 4.0e6 {
            return Err(Error::usage(
                flag,
                format!("{cell} m cells over a {g} m domain make {n}² cells; at most 4 M (use a larger cell)"),
            ));
        }
    }
    Ok(())
}

impl ForecastArgs {
    /// `--ros-memory-min`, or its default: [`CONTINUATION_ROS_MEMORY_MIN`] when the forecast
    /// continues a loop's assimilated ensemble, ∞ otherwise.
    pub fn ros_memory(&self, continuing: bool) -> f64 {
        self.ros_memory_min.unwrap_or(if continuing { CONTINUATION_ROS_MEMORY_MIN } else { f64::INFINITY })
    }

    /// `--wind-memory-min`, or its default: [`LANDSCAPE_CONTINUATION_WIND_MEMORY_MIN`] when the
    /// forecast continues a landscape loop, the paper's 30 min otherwise.
    pub fn wind_memory(&self, landscape_loop: bool) -> f64 {
        self.wind_memory_min.unwrap_or(if landscape_loop {
            LANDSCAPE_CONTINUATION_WIND_MEMORY_MIN
        } else {
            ParameterMemory::default().wind_min
        })
    }
}

/// `--wind-memory-min` and `--ros-memory-min`: > 0 min, or inf.
pub fn check_memories(a: &ForecastArgs) -> Result<()> {
    for (flag, v) in [("--wind-memory-min", a.wind_memory(false)), ("--ros-memory-min", a.ros_memory(false))] {
        if !(v > 0.0) {
            return Err(Error::usage(flag, format!("must be > 0 min, or inf (got {})", firefront::limits::fmt(v))));
        }
    }
    Ok(())
}

/// When a continuation forgets its learned wind offsets (`--forget-at-turns`), from the turns of
/// its historical wind `inputs` (the loop's frame, over [0, `domain_m`]²); says so on stderr.
/// Nothing without learned parameters.
pub fn wind_turn_plan(
    a: &ForecastArgs,
    inputs: &firefront::field::FireInputs,
    domain_m: f64,
    start_t_min: f64,
    end_min: f64,
    ensemble: Option<&AssimilatedStart>,
) -> TurnPlan {
    let Some(e) = ensemble else { return TurnPlan::none() };
    let wind = inputs.wind_toward_rad.as_ref();
    let plan = turns::plan_on(a.forget_at_turns, wind, (0.0, 0.0), domain_m, start_t_min, end_min, e.shifts.as_deref());
    if let Some(line) = turns::describe(&plan) {
        eprintln!("{line}");
    }
    plan
}

pub fn memory_text(tau_min: f64) -> String {
    match tau_min.is_finite() {
        true => format!("{} min", firefront::limits::fmt(tau_min)),
        false => "kept as learned".into(),
    }
}

/// SWS's fused fields of a monitoring run: its historical fields `historical`, overwritten
/// where DIR's `sws_fused_*.asc` grids hold a measurement.
fn sws_fused_fields(dir: &Path, historical: &FireInputs) -> Result<FireInputs> {
    use firefront::fusion::MeasuredOverlay;
    use std::sync::Arc;
    let [ros, speed, toward] = crate::cli::monitor::SWS_FUSED_FILES.map(|n| dir.join(n));
    if ![&ros, &speed, &toward].iter().any(|p| p.exists()) {
        return Err(Error::usage(
            "--fields",
            format!(
                "sws: {} holds no sws_fused_*.asc grids (a monitoring run writes them where its UAVs measured)",
                dir.display()
            ),
        ));
    }
    let overlay = |path: &Path, base: &Arc<dyn Field>, unit: fn(f64) -> f64| -> Result<Arc<dyn Field>> {
        Ok(match path.exists() {
            true => Arc::new(MeasuredOverlay::new(Raster::read_esri_ascii(path)?, base.clone(), unit)),
            false => base.clone(),
        })
    };
    Ok(FireInputs {
        ros_m_per_min: overlay(&ros, &historical.ros_m_per_min, |v| v)?,
        wind_speed_m_per_s: overlay(&speed, &historical.wind_speed_m_per_s, |v| v)?,
        wind_toward_rad: overlay(&toward, &historical.wind_toward_rad, f64::to_radians)?,
    })
}

// Long by design: the flags are checked one by one in --help order, then the start state is built from either source; each step is a few lines and reads top to bottom.
pub fn run(mut a: ForecastArgs) -> Result<()> {
    a.from_monitor = a.from_monitor.take().map(|dir| kept_state_or_run(dir, a.from_min));
    if a.landscape.is_some() || a.land_files.farsite_command.is_some() {
        return super::forecast_landscape::run(&a);
    }
    // (--fuel-swap beside --from-monitor: a landscape continuation refuses it by name)
    let fuel_swap = a.fuel_swap.is_some() && a.from_monitor.is_none();
    let keep = a.keep_fuel_choices && a.from_monitor.is_none();
    if let Some(flag) = a
        .land
        .first_given()
        .or_else(|| a.land_files.first_given())
        .or(fuel_swap.then_some("--fuel-swap"))
        .or(keep.then_some("--keep-fuel-choices"))
    {
        return Err(Error::usage(flag, "applies to a forecast on a landscape: add --landscape FILE (or demo)"));
    }
    if a.members == 0 || a.members > 65_536 {
        return Err(Error::usage("--members", format!("must be between 1 and 65536 (got {})", a.members)));
    }
    positive("--horizon-min", a.horizon_min())?;
    if a.horizon_min() > MAX_MIN {
        return Err(Error::usage(
            "--horizon-min",
            format!("at most {MAX_MIN} min (a week) (got {})", firefront::limits::fmt(a.horizon_min())),
        ));
    }
    positive("--cell-m", a.cell_m)?;
    positive("--field-cell-m", a.field_cell_m)?;
    positive("--snapshot-every-min", a.snapshot_every_min)?;
    if !(a.field_refresh_min.is_finite() && a.field_refresh_min >= 0.0) {
        return Err(Error::usage(
            "--field-refresh-min",
            format!("must be ≥ 0 (got {})", firefront::limits::fmt(a.field_refresh_min)),
        ));
    }
    if let Some(t) = a.from_min {
        if !(t.is_finite() && (0.0..=MAX_MIN).contains(&t)) {
            return Err(Error::usage(
                "--from-min",
                format!("must be between 0 and {MAX_MIN} min (got {})", firefront::limits::fmt(t)),
            ));
        }
    }
    let perturb = perturbation_flags(&a)?;
    use firefront::limits::in_range;
    for (flag, v, max) in
        [("--field-refresh-min", a.field_refresh_min, MAX_MIN), ("--snapshot-every-min", a.snapshot_every_min, MAX_MIN)]
    {
        in_range(v, 0.0, max, false).map_err(|m| Error::usage(flag, m))?;
    }
    // from a monitoring run, its state gives the scenario and seed (the flags win)
    let (s, monitor) = match &a.from_monitor {
        Some(dir) => {
            let flag_scenario = a.scenario.as_deref().map(Scenario::from_file).transpose()?;
            let m = read_monitor_start(dir, a.from_min, flag_scenario, a.seed, a.fields.is_some())?;
            if let Some(n) = &m.notice {
                eprintln!("{n}");
            }
            if m.landscape.is_some() {
                return super::forecast_landscape::run_from_monitor(&a, dir, m);
            }
            for (given, flag) in [(a.fuel_swap.is_some(), "--fuel-swap"), (a.keep_fuel_choices, "--keep-fuel-choices")]
            {
                if given {
                    return Err(Error::usage(
                        flag,
                        "applies to a forecast on a landscape (this run is on the paper's fields)",
                    ));
                }
            }
            (m.scenario.clone(), Some((dir, m)))
        }
        None => {
            let mut s = super::load_scenario(a.scenario.as_deref())?;
            if let Some(seed) = a.seed {
                s.seed = seed;
            }
            (s, None)
        }
    };
    let g = s.domain.size_m;
    let observations = match &a.observe {
        Some(path) => read_observations(path, &s)?,
        None => Vec::new(),
    };
    let assets = match &a.assets {
        Some(path) => read_assets(path, &s)?,
        None => Vec::new(),
    };
    if a.horizon_min() * 60.0 <= s.time.dt_s {
        return Err(Error::usage(
            "--horizon-min",
            format!(
                "must be longer than one time step (time.dt_s = {} s) (got {} min)",
                s.time.dt_s,
                firefront::limits::fmt(a.horizon_min())
            ),
        ));
    }
    if perturb.noise_log_std > 0.0 {
        // the noise lattice: members × nodes over (at most) the domain, 4 bytes a node
        let min_len = (g / 10_000.0).max(1.0);
        if a.noise_length_m < min_len {
            return Err(Error::usage(
                "--noise-length-m",
                format!(
                    "must be ≥ {min_len} m (1 m, and 1/10000 of the domain) (got {})",
                    firefront::limits::fmt(a.noise_length_m)
                ),
            ));
        }
        let nodes = ((g / a.noise_length_m).ceil() + 2.0).powi(2);
        firefront::budget::check(
            "--noise-length-m",
            &format!("the noise lattices of {} members ({nodes} nodes each)", a.members),
            a.members as f64 * nodes * 4.0,
        )?;
    }
    check_grid_cells(&a, g)?;
    // each member keeps one bit per output cell (which cells it has burned)
    let cells = (g / a.cell_m).ceil().powi(2);
    let bytes = a.members as f64 * (cells / 8.0).ceil();
    if bytes > 2f64.powi(30) {
        return Err(Error::usage(
            "--members",
            format!(
                "{} members × {cells} cells of --cell-m {} need {:.1} GiB of arrival bits; at most 1 GiB (fewer members or larger cells)",
                a.members,
                a.cell_m,
                bytes / 2f64.powi(30)
            ),
        ));
    }
    firefront::budget::check(
        "--members",
        &format!("the arrival bits of {} members over {cells} cells", a.members),
        bytes,
    )?;
    if !assets.is_empty() {
        firefront::budget::check(
            "--assets",
            &format!("the arrival times of {} members at {} assets", a.members, assets.len()),
            firefront::ensemble::assets::AssetTracker::bytes(assets.len(), a.members),
        )?;
    }
    let start = match monitor {
        Some((dir, m)) => start_from_monitor(dir, m, a.start)?,
        None => {
            let t0 = a.from_min.unwrap_or(30.0);
            let ring = true_fire_at(&s, t0)?;
            Start {
                truth_ring: ring.clone(),
                ring,
                t_min: t0,
                fields: "truth".into(),
                source: json!({ "kind": "truth", "t_min": t0 }),
                assimilated: None,
            }
        }
    };
    check_memories(&a)?;
    if a.start.is_some() && a.from_monitor.is_none() {
        return Err(Error::usage("--start", "needs --from-monitor DIR (the run to start from)"));
    }
    if let (Some(f), Some(_)) = (&a.fields, &start.assimilated) {
        if !f.eq_ignore_ascii_case(&start.fields) {
            return Err(Error::usage(
                "--fields",
                format!(
                    "the assimilated ensemble's parameters correct the run's historical fields {}, not {f}; \
                     --start sws forecasts on other fields",
                    start.fields
                ),
            ));
        }
    }
    if let Some(e) = &start.assimilated {
        eprintln!(
            "forecast: continuing the monitoring run's assimilated ensemble ({} members, their learned parameters; \
             --members and the perturbation flags are not used); memory of the wind offsets: {} \
             (--wind-memory-min), of the R factors: {} (--ros-memory-min)",
            e.rings.len(),
            memory_text(a.wind_memory(false)),
            memory_text(a.ros_memory(true))
        );
    }
    let fields_name = a.fields.clone().unwrap_or(start.fields.clone());
    let end_min = start.t_min + a.horizon_min();
    // the true world does not end with the scenario's duration (a monitoring run's is its
    // length): its fields cover the whole forecast, the wind's periods after the duration
    // appended to the same draws (so the truth of a forecast from a loop's state is the truth
    // the loop would have gone on in, whatever its length)
    let truth_inputs = {
        let mut whole = s.clone();
        whole.time.duration_min = whole.time.duration_min.max(end_min);
        whole.true_inputs(s.seed)?
    };
    let inputs = match (fields_name.eq_ignore_ascii_case("sws"), a.from_monitor.as_ref()) {
        (true, Some(dir)) => sws_fused_fields(dir, &fields_for(&s, &truth_inputs, &start.fields, end_min)?)?,
        (true, None) => {
            return Err(Error::usage("--fields", "sws needs --from-monitor DIR (the run whose fused fields to read)"))
        }
        (false, _) => fields_for(&s, &truth_inputs, &fields_name, end_min)?,
    };
    let observations = observations_in_window(observations, start.t_min, end_min);
    // a fire no UAV flew: learnable members drawn from the assimilation's prior
    // a continuation of the loop's assimilated ensemble, not fresh members
    let continuing = start.assimilated.is_some();
    let assimilated = match (&start.assimilated, a.observe.is_some()) {
        (Some(e), _) => Some(e.clone()),
        (None, false) => None,
        (None, true) => {
            let prior = ParameterPrior::default();
            let members = a.members.max(2);
            check_observe_members(members, &prior, s.domain.size_m, 0)?;
            eprintln!(
                "forecast: --observe: {members} members drawn from the assimilation's parameter prior (R, wind speed and \
                 direction offsets, local R and direction fields); the perturbation flags are not used"
            );
            let parameters = MemberParameters::draw(&prior, s.domain.size_m, s.seed, members);
            Some(AssimilatedStart {
                rings: vec![start.ring.clone(); members],
                parameters,
                prior,
                moisture_factors: None,
                moisture_pairs_per_member: 1,
                fuel_choices: None,
                fuel_latents: None,
                shifts: None,
            })
        }
    };
    // the learned wind offsets at the historical wind's turns
    let turns = wind_turn_plan(&a, &inputs, s.domain.size_m, start.t_min, end_min, assimilated.as_ref());
    let out = prepare_out_dir(&a.out, "--out")?;
    let (mut backend, notice) = Backend::select(a.backend)?;
    if let Some(n) = notice {
        eprintln!("{n}");
    }
    let cfg = ForecastConfig {
        more_fires: Vec::new(),
        start_ring: start.ring.clone(),
        start_t_min: start.t_min,
        horizon_min: a.horizon_min(),
        members: a.members,
        seed: s.seed,
        perturb,
        inputs,
        truth: Some(TruthSpec {
            rings: vec![start.truth_ring.clone()],
            inputs: truth_inputs,
            landscape: None,
            place_moisture: None,
        }),
        step: s.step_params(),
        field_cell_m: a.field_cell_m,
        field_refresh_min: a.field_refresh_min,
        grid_cell_m: a.cell_m,
        snapshot_every_min: a.snapshot_every_min,
        assimilated,
        memory: ParameterMemory { ros_min: a.ros_memory(continuing), wind_min: a.wind_memory(false) },
        turns,
        assets,
        observations,
        observe: ObserveSettings::default(),
    };
    let r = run_forecast(&cfg, &mut backend)?;
    let staged = firefront::staged::Staged::new(&out)?;
    write_outputs(staged.dir(), &s, &cfg, &r, &start, &fields_name)?;
    staged.commit()?;
    print_summary(&out, &r);
    Ok(())
}

// Long by design: one block per output file, in the order the docs list them.
fn write_outputs(
    out: &Path,
    s: &Scenario,
    cfg: &ForecastConfig,
    r: &ForecastResult,
    start: &Start,
    fields: &str,
) -> Result<()> {
    let w = r.window;
    // Each ESRI grid gets a `.prj` naming the local plane's CRS, so a GIS lays it under the
    // WGS84 perimeters.
    let prj = match s.georef.crs() {
        Ok(c) => Some(c.to_esri_wkt()),
        Err(e) => {
            eprintln!("notice: no .prj beside the grids: {e}");
            None
        }
    };
    let write_grid = |name: &str, text: String| -> Result<()> {
        write_atomic(&out.join(name), text.as_bytes())?;
        if let Some(p) = &prj {
            write_atomic(&out.join(Path::new(name).with_extension("prj")), p.as_bytes())?;
        }
        Ok(())
    };
    write_grid("burn_probability.asc", esri_ascii(&r.grid, w, &r.probability, 4))?;
    firefront::output::plot::burn_probability_png(&out.join("burn_probability.png"), r, &[&cfg.start_ring])?;
    let mut grids = Vec::new();
    for (q, g) in &r.arrival_quantiles {
        let name = format!("arrival_p{:02}_min.asc", (q * 100.0).round() as u32);
        write_grid(&name, esri_ascii(&r.grid, w, g, 2))?;
        grids.push(name);
    }
    if let Some(ta) = &r.truth_arrival_min {
        write_grid("true_arrival_min.asc", esri_ascii(&r.grid, w, ta, 2))?;
        grids.push("true_arrival_min.asc".into());
    }
    // Perimeters: CSV (ring 0 = outer, ≥ 1 = holes) and GeoJSON.
    let mut csv = String::from("level,name,polygon,ring,vertex,x_m,y_m\n");
    let mut features = Vec::new();
    for lp in &r.contours {
        let name = format!("P{:02}", (lp.level * 100.0).round() as u32);
        for (k, poly) in lp.polygons.iter().enumerate() {
            let mut coords = Vec::new();
            for (j, ring) in std::iter::once(&poly.outer).chain(&poly.holes).enumerate() {
                for (v, p) in ring.iter().enumerate() {
                    csv.push_str(&format!("{},{name},{k},{j},{v},{:.3},{:.3}\n", lp.level, p.x, p.y));
                }
                coords.push(s.georef.ring_coords(ring));
            }
            features.push(json!({
                "type": "Feature",
                "geometry": { "type": "Polygon", "coordinates": coords },
                "properties": { "name": name, "level": lp.level, "polygon": k, "t_min": r.end_t_min, "area_m2": poly.area_m2() },
            }));
        }
    }
    for tr in r.truth_final.iter().flatten() {
        features.push(firefront::output::geojson::polygon_feature(
            &s.georef,
            tr,
            json!({ "name": "true", "t_min": r.end_t_min }),
        ));
    }
    features.push(firefront::output::geojson::polygon_feature(
        &s.georef,
        &cfg.start_ring,
        json!({ "name": "start", "t_min": cfg.start_t_min }),
    ));
    write_atomic(&out.join("perimeters_probability.csv"), csv.as_bytes())?;
    let fc = firefront::output::geojson::collection(features);
    write_atomic(&out.join("perimeters_probability.geojson"), serde_json::to_string(&fc).expect("json").as_bytes())?;

    let t = &r.timings;
    let (c0, c1, r0, r1) = w;
    let sub = r.grid.crop(c0, c1, r0, r1);
    let mut doc = json!({
        "backend": r.backend,
        "adapter": r.adapter.as_ref().map(|a| json!({ "name": a.name, "type": a.device_type, "api": a.backend, "driver": a.driver })),
        "members": r.members,
        "steps": r.steps,
        "dt_s": cfg.step.dt_s,
        "seed": cfg.seed,
        "start": start.source,
        "start_t_min": cfg.start_t_min,
        "end_t_min": r.end_t_min,
        "horizon_min": cfg.horizon_min,
        "fields": fields,
        "perturbation": cfg.perturb,
        // with an assimilated start: how long its learned parameters were kept (null: forever)
        "parameter_memory_min": cfg.assimilated.as_ref().map(|_| cfg.memory),
        // ... and whether its wind offsets were redrawn at the historical wind's turns
        "wind_turns": cfg.assimilated.as_ref().map(|_| &cfg.turns),
        // with --observe: the update's settings and what each observation did
        "observations": (!cfg.observations.is_empty()).then(|| json!({ "settings": cfg.observe, "analyses": r.analyses })),
        "grid": { "cell_m": sub.cell_m, "xll_m": sub.x0_m, "yll_m": sub.y0_m, "ncols": sub.nx, "nrows": sub.ny,
                  "frame": "local metres, x east, y north from the domain's south-west corner",
                  "arrival_unit": "min since ignition", "files": grids },
        "vertex_steps": r.vertex_steps,
        "final_vertices": { "min": r.final_vertices.0, "mean": r.final_vertices.1, "max": r.final_vertices.2 },
        "timings_s": {
            // a GPU backend is the one that reports an adapter
            "gpu_kernel": if r.adapter.is_some() { t.kernel_s } else { 0.0 },
            "cpu_kernel": if r.adapter.is_none() { t.kernel_s } else { 0.0 },
            "kernel_from_timestamps": t.kernel_from_timestamps,
            "transfers": t.upload_s + t.download_s,
            "upload": t.upload_s,
            "download": t.download_s,
            "cpu_topology": t.topology_s,
            "pack": t.pack_s,
            "fields": t.fields_s,
            "rasterise_and_scores": r.accumulate_s,
            "truth": r.truth_s,
            "ensemble_wall": r.ensemble_s,
            "phases_overlap": t.overlapped_wall_s > 0.0,
            "wall": r.wall_s,
        },
        "member_vertex_steps_per_s": r.vertex_steps as f64 / r.ensemble_s.max(1e-12),
        "skill": r.skill,
        // the same scores at every whole 30 min of lead time and at the horizon
        "skill_by_lead": r.leads,
    });
    if !cfg.assets.is_empty() {
        doc["assets"] = Value::Array(r.assets.iter().map(asset_json).collect());
    }
    write_atomic(&out.join("forecast.json"), serde_json::to_string_pretty(&doc).expect("json").as_bytes())?;
    Ok(())
}

/// `{name, kind, probability, members_reached, arrival_p10_min, arrival_p50_min,
/// arrival_p90_min, true_arrival_min}` of one asset (null for a quantile fewer members reached,
/// and for a truth that never reached it).
pub(super) fn asset_json(a: &firefront::ensemble::assets::AssetResult) -> Value {
    let mut o = serde_json::Map::new();
    o.insert("name".into(), json!(a.name));
    o.insert("kind".into(), json!(a.kind));
    o.insert("probability".into(), json!(a.probability));
    o.insert("members_reached".into(), json!(a.reached));
    for (q, t) in &a.arrival_quantiles_min {
        o.insert(format!("arrival_p{:02}_min", (q * 100.0).round() as u32), json!(t));
    }
    if let Some(t) = a.true_arrival_min {
        o.insert("true_arrival_min".into(), json!(t));
    }
    Value::Object(o)
}

/// One line per asset: its probability, arrival quantiles and true arrival.
pub(super) fn asset_line(a: &firefront::ensemble::assets::AssetResult, members: usize) -> String {
    let t = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.1}"));
    let qs: Vec<String> = a.arrival_quantiles_min.iter().map(|(_, v)| t(*v)).collect();
    let labels: Vec<String> =
        a.arrival_quantiles_min.iter().map(|(q, _)| format!("P{:02}", (q * 100.0).round() as u32)).collect();
    let truth = match a.true_arrival_min {
        Some(Some(v)) => format!(", true {v:.1} min"),
        Some(None) => ", true: not reached".to_string(),
        None => String::new(),
    };
    format!(
        "asset `{}` ({}): reached by {}/{members} members (p = {:.3}), arrival {} {} min{truth}",
        a.name,
        a.kind,
        a.reached,
        a.probability,
        labels.join("/"),
        qs.join("/")
    )
}

pub(super) fn print_summary(out: &Path, r: &ForecastResult) {
    let t = &r.timings;
    println!(
        "forecast: {} members × {} steps to t = {:.1} min on {}{} in {:.2} s (kernel {:.3} s, transfers {:.3} s, topology {:.3} s)",
        r.members,
        r.steps,
        r.end_t_min,
        r.backend,
        r.adapter.as_ref().map(|a| format!(" ({}, {})", a.name, a.device_type)).unwrap_or_default(),
        r.wall_s,
        t.kernel_s,
        t.upload_s + t.download_s,
        t.topology_s
    );
    if let Some(sk) = &r.skill {
        println!(
            "skill: Brier {:.4} (climatology {:.4}) over {} cells, Sørensen(P50, truth) {:.3}, CRPS of arrival {:.2} min",
            sk.brier, sk.brier_reference, sk.active_cells, sk.sorensen_p50, sk.crps_arrival_min
        );
    }
    if r.leads.len() > 1 {
        let by: Vec<String> = r
            .leads
            .iter()
            .map(|l| format!("+{} min {:.2}", firefront::limits::fmt(l.lead_min), l.skill.crps_arrival_min))
            .collect();
        println!("CRPS of arrival by lead time: {}", by.join(", "));
    }
    for o in &r.analyses {
        println!(
            "observed {} at t = {} min (features[{}]): {} probes, fronts {:.0} m RMS from it before; mean R factor now {:.3}, wind direction offset {:+.1}°",
            o.what(),
            firefront::limits::fmt(o.t_min),
            o.feature,
            o.probes,
            o.rms_offset_before_m,
            o.mean_ros_factor,
            o.mean_wind_dir_add_deg
        );
    }
    for a in &r.assets {
        println!("{}", asset_line(a, r.members));
    }
    println!("wrote {}/burn_probability.asc, .png, arrival_p{{10,50,90}}_min.asc, perimeters_probability.csv/.geojson, forecast.json", out.display());
}
