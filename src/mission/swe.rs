//! SWE: the monitoring loop's assimilating ensemble estimator (issue 11).
//!
//! N members start from the ignition on the historical fields, each with its own spread
//! parameters ([`crate::assimilation::parameters`]: a global R multiplier, wind speed and
//! direction offsets, a correlated field of local R multipliers), stepped together by the
//! ensemble engine (the Huygens kernel on the CPU or the GPU, the topology on the CPU). Every
//! `assimilate_every_s` the ensemble takes what the UAVs saw:
//!
//! 1. **parameters** — a serial EnSRF ([`crate::assimilation::ensrf`]): per airborne UAV, the
//!    log ratio of measured to historical R over its FOV (an observation of ln f + ln L there,
//!    the lattice part localised by Gaspari–Cohn around the FOV), and the measured wind speed and
//!    direction minus the historical ones at its position (observations of du and dθ); then
//!    relaxation to the prior spread and a floor on each parameter's spread, so the ensemble
//!    keeps room to follow a wind that changes;
//! 2. **fronts** — each member's perimeter takes what the FOVs show (the paper's perimeter
//!    fusion, member by member). This is the ensemble Kalman update of the front markers in the
//!    limit the cameras put it in: the observation error of a seen perimeter (metres) is far
//!    below the members' spread (tens to hundreds of metres), so the gain inside a FOV is 1, and
//!    the FOV is the localisation. A particle filter was the alternative; with a few FOVs on a
//!    perimeter of tens of kilometres its weights would degenerate within minutes, and
//!    resampling whole fronts would discard what each member learned elsewhere. Before that,
//!    what the FOVs show moves each member's front beyond them too, as far as the members' own
//!    covariance says ([`crate::assimilation::front_state`]).
//!
//! The estimate SWE is the members' median front (P50), computed at vector precision along the
//! normals of a reference ring ([`crate::assimilation::front_offsets`]) at every whole minute.
//! Between minutes the planner follows a "carried" SWE: the last P50, stepped by the model on
//! the ensemble-mean parameters and fused with every step's FOVs, as SWS is.

use crate::assimilation::ensrf::{
    assimilate, gaspari_cohn, inflate, mean_and_sd, recentre_on_shift, scale_anomalies, window_mean, wrap_angle,
    Observation,
};
use crate::assimilation::front_offsets::{
    calibration, median_front, normal_offsets, quantile_front, vertex_lengths, FrontCalibration, IndexedFronts,
};
use crate::assimilation::front_update::{assimilate_fronts, FrontObservation};
use crate::assimilation::local_amplitude::{Innovation, LocalAmplitude};
use crate::assimilation::parameters::{MemberParameters, ParameterPrior, FIRST_NODE, LN_ROS, WIND_DIR, WIND_SPEED};
use crate::ensemble::engine::Ensemble;
use crate::ensemble::fields::{resample_window, sample_grid};
use crate::ensemble::kernel::{Backend, BackendChoice};
use crate::error::Result;
use crate::field::FireInputs;
use crate::fire::{Front, StepParams};
use crate::fusion::{fuse_perimeter, Sighting};
use crate::geometry::centroid;
use crate::geometry::clip::clip_loops;
use crate::geometry::rediscretise::split_by_eq4;
use crate::math::{pt, Point};
use crate::uav::Fov;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The drift's standard normals of the analysis keyed `key`: member by member, component by
/// component, as [`Swe`]'s drift draws them in place.
fn drift_normals(key: u64, members: usize, dims: usize) -> Vec<Vec<f64>> {
    (0..members)
        .map(|m| {
            let mut r =
                crate::ensemble::rng::CounterRng::new(key, m as u64, crate::ensemble::rng::streams::ASSIMILATION_DRIFT);
            (0..dims).map(|_| r.normal()).collect()
        })
        .collect()
}

/// Each member's ln moisture factors plus `scale` × `log_std` × its normals `z`, kept within
/// ±3 `log_std` (the kernel's reach) and, per factor, to a spread of at most 2 `log_std`.
fn drift_ln_factors(factors: &mut [Vec<f64>], z: &[Vec<f64>], scale: f64, log_std: f64) {
    let lim = 3.0 * log_std;
    for (f, zm) in factors.iter_mut().zip(z) {
        for (v, z) in f.iter_mut().zip(zm) {
            *v = (*v + scale * log_std * z).clamp(-lim, lim);
        }
    }
    cap_spread(factors, |_| 2.0 * log_std);
}

/// Shrink each component's anomalies about the members' mean so its spread is at most
/// `max_sd(component)` (the drift's bound: no spread above twice the prior's).
fn cap_spread(rows: &mut [Vec<f64>], max_sd: impl Fn(usize) -> f64) {
    let (mean, sd) = mean_and_sd(rows);
    for d in 0..mean.len() {
        let cap = max_sd(d);
        if sd[d] > cap && sd[d] > 0.0 {
            let k = cap / sd[d];
            for r in rows.iter_mut() {
                r[d] = mean[d] + k * (r[d] - mean[d]);
            }
        }
    }
}

/// How the assimilating ensemble is set up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweConfig {
    pub members: usize,
    pub backend: BackendChoice,
    pub prior: ParameterPrior,
    /// The ensemble takes the UAVs' observations this often, s (a multiple of Δt).
    pub assimilate_every_s: f64,
    /// Relaxation to prior spread after each analysis, in [0, 1].
    pub rtps: f64,
    /// No parameter's spread falls below this fraction of its prior spread.
    pub spread_floor: f64,
    /// Parameter drift: between analyses every parameter takes a random-walk step whose σ over
    /// 10 minutes is this fraction of its prior σ times the adaptive inflation λ (the wind
    /// changes, a new place has its own error), capped so no spread exceeds twice the prior's.
    /// On a landscape the members' moisture factors drift alike.
    pub drift: f64,
    /// Time constant of the two-sided adaptive inflation, minutes: at each analysis the
    /// parameters' anomalies are scaled by λ^(Δt/τ) (λ the innovation ratio of the fronts the
    /// UAVs see), so a too-wide ensemble narrows and a too-narrow one widens by λ over τ.
    /// 0 (the default): λ scales only the drift.
    pub inflation_time_min: f64,
    /// The two-sided inflation narrows no parameter's spread below this fraction of its prior's.
    pub min_spread: f64,
    /// A member whose front lies farther than this many robust σ (P10–P90 width / 2.563, at
    /// least `escape_floor_m`) from the members' median at a seen point of the true front has
    /// escaped: it takes the front of another member before the FOVs are fused (its parameters
    /// stay its own). 0: off.
    pub escape_sigmas: f64,
    /// The least distance from the median that counts as an escape, m.
    pub escape_floor_m: f64,
    /// σ of a seen front's position as an observation of the parameters, m: the members' mean
    /// offset from the true front in each FOV, before they take it, updates their parameters
    /// (and on a landscape their moisture factors) through their covariance with it
    /// ([`crate::assimilation::front_update`]). Larger than the cameras' error: the members'
    /// fronts differ from the truth also where no parameter could make them agree. 0: off.
    pub front_obs_error_m: f64,
    /// Half-width (Gaspari–Cohn) of the update of the members' fronts beyond the FOVs from the
    /// fronts the FOVs show, m ([`crate::assimilation::front_state`]); 0: off (the fronts take
    /// only what the FOVs show, inside them).
    pub front_state_localisation_m: f64,
    /// σ of a seen front's position as an observation of the members' fronts, m.
    pub front_state_error_m: f64,
    /// No vertex of a member moves more than this in one such update, m.
    pub front_state_max_move_m: f64,
    /// Learn how large the historical fields' local error is
    /// ([`crate::assimilation::local_amplitude`]): pairs of the UAVs' innovations within this
    /// many minutes of each other give a variogram, and the lattice's spread in each channel
    /// (R, direction, speed) follows the σ it fits, in [`LOCAL_SCALE_MIN`, `LOCAL_SCALE_MAX`]
    /// × the prior's. 0: off (the lattice keeps its prior amplitude). Default 2.
    pub local_amplitude_window_min: f64,
    /// A UAV's R, wind speed or direction this many σ (of what the members expect of it, their
    /// spread and the error together) from the members' prediction has seen a change (a wind
    /// shift): the global parameter moves to it, its spread reopened to the prior's, before the
    /// update ([`crate::assimilation::ensrf::recentre_on_shift`]). 0: off. Default 4.
    pub shift_sigmas: f64,
    /// The same test on the mean of each channel's measurements of the last this many minutes
    /// ([`crate::assimilation::ensrf::window_mean`]): a change too small for one measurement to
    /// reveal beside its error (a 12° turn measured to 5°) is plain in a dozen. 0: one
    /// measurement at a time only. Default 2.
    pub shift_window_min: f64,
    /// σ of the representativeness error of ln(R measured / R historical) over a FOV.
    pub ros_obs_log_std: f64,
    /// σ of the representativeness error of a wind speed measurement, m/s.
    pub wind_speed_obs_std_m_per_s: f64,
    /// σ of the representativeness error of a wind direction measurement, degrees.
    pub wind_dir_obs_std_deg: f64,
    /// The UAVs plan on SWE (`--estimator ensemble`); false when the ensemble runs only for the
    /// `uncertainty` planner's spread while the UAVs plan on SWS.
    pub plan_on_swe: bool,
    /// Gaspari–Cohn half-width of the lattice update around a FOV, m.
    pub localisation_m: f64,
    /// Cell of the kernel's input grid, m.
    pub field_cell_m: f64,
}

/// The learned lattice amplitude's bounds, as fractions of the prior's σ
/// ([`SweConfig::local_amplitude_window_min`]).
pub const LOCAL_SCALE_MIN: f64 = 0.1;
pub const LOCAL_SCALE_MAX: f64 = 1.5;
/// The variogram's pairs must spread this much in 1 − ρ(h) (n · var) before the lattice's
/// amplitude follows their fit (a pair near and a pair far apart add about ½).
const LOCAL_AMPLITUDE_MIN_LEVERAGE: f64 = 10.0;

/// σ of the seen fronts' offsets on a landscape by default, m (`--front-obs-error-m`; off on
/// the paper's fields, see docs/assimilation.md).
pub const LANDSCAPE_FRONT_OBS_ERROR_M: f64 = 1.0;

impl SweConfig {
    /// The settings on a landscape: no UAV measures R there, so the members' spread of R comes
    /// from their moistures, not from R multipliers nothing would correct; and the seen fronts
    /// teach the moistures (σ [`LANDSCAPE_FRONT_OBS_ERROR_M`] unless `front_obs_error_m` was
    /// given). `monitor --landscape` and `study --landscape` both use it. `local_ros_log_std`:
    /// σ of the local R factors all the same (0: none; `LandscapeSetup::local_ros_log_std`).
    pub fn on_landscape(mut self, front_obs_error_m: Option<f64>, local_ros_log_std: f64) -> Self {
        self.prior = self.prior.on_landscape();
        self.prior.local_log_std = local_ros_log_std;
        self.front_obs_error_m = front_obs_error_m.unwrap_or(LANDSCAPE_FRONT_OBS_ERROR_M);
        self
    }
}

impl Default for SweConfig {
    fn default() -> Self {
        Self {
            members: 256,
            backend: BackendChoice::Cpu,
            prior: ParameterPrior::default(),
            assimilate_every_s: 30.0,
            plan_on_swe: true,
            rtps: 0.0,
            spread_floor: 0.0,
            // 0.1 since the windowed shift test catches the wind's turns: on development seeds
            // (A–D × 101, 102, 201, 204) the front CRPS fell in every scenario against 0.25
            // (docs/assimilation.md)
            drift: 0.1,
            // off: on dev seeds it narrowed B but lost accuracy in A and D (docs/assimilation.md)
            inflation_time_min: 0.0,
            min_spread: 0.1,
            escape_sigmas: 3.0,
            escape_floor_m: 25.0,
            // off on the paper's fields: their R is measured in every FOV, and on development
            // seeds the update from the fronts added nothing (docs/assimilation.md);
            // `monitor --landscape` turns it on
            front_obs_error_m: 0.0,
            // on: on development and fresh seeds it cut E_swe and the front CRPS in 13 of 16
            // runs (docs/assimilation.md)
            front_state_localisation_m: 5000.0,
            front_state_error_m: 2.0,
            front_state_max_move_m: 500.0,
            // on: with both, E_swe fell in all 8 burning runs of development and fresh seeds
            // (A 9.9 / 23.6 → 3.8 / 4.1 m on seeds 201 / 204; docs/assimilation.md)
            local_amplitude_window_min: 2.0,
            shift_sigmas: 4.0,
            shift_window_min: 2.0,
            ros_obs_log_std: 0.05,
            wind_speed_obs_std_m_per_s: 0.3,
            wind_dir_obs_std_deg: 5.0,
            localisation_m: 2000.0,
            field_cell_m: 100.0,
        }
    }
}

/// One measurement of a channel as the shift test keeps it: enough to predict it again from
/// the members as they are now.
#[derive(Debug, Clone)]
struct RecentMeasurement {
    t_min: f64,
    /// Where it was taken: the FOV's points for R, the UAV for the wind.
    at: Vec<Point>,
    /// The historical wind speed there (the speed channel's prediction scales with it).
    u_hist: f64,
    obs: Observation,
}

/// What one UAV measured at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct UavMeasurement {
    pub fov: Fov,
    /// Where the UAV is (its wind measurement).
    pub position: Point,
    /// Measured R at points of the FOV, m/min.
    pub ros: Vec<(Point, f64)>,
    pub wind_speed_m_per_s: f64,
    pub wind_toward_rad: f64,
}

/// Instrument noise the observations carry on top of their representativeness error.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InstrumentNoise {
    pub ros_rel: f64,
    pub wind_speed_m_per_s: f64,
    pub wind_dir_rad: f64,
}

/// The members' P10 and P90 fronts at one time: the band the calibration's coverage counts,
/// built along the P50's normals as the P50 is (`swe_p10`, `swe_p90` in `perimeters.csv`).
/// Named as `forecast`'s burn-probability contours are: P10 the outer front (ground one member
/// in ten burned), P90 the inner one (ground nine in ten burned).
#[derive(Debug, Clone, PartialEq)]
pub struct FrontBand {
    /// One member in ten burned past it (the 90 % quantile of the offsets).
    pub p10: Vec<Point>,
    /// Nine members in ten burned past it (the 10 % quantile).
    pub p90: Vec<Point>,
}

/// SWE's scores at one whole minute.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SweMinute {
    pub eps_swe_m: f64,
    pub lw_swe_m: f64,
    pub swe_area_m2: f64,
    pub spread_swe_m: f64,
    pub skill_swe_m: f64,
    pub band_coverage_swe: f64,
    pub crps_front_swe_m: f64,
}

/// SWE over a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweSummary {
    pub e_swe_m: f64,
    pub e_swe_lw_m: f64,
    /// RMS over minutes of the spread over RMS over minutes of the skill.
    pub spread_skill_ratio: f64,
    /// Mean over minutes of the band coverage.
    pub band_coverage: f64,
    /// When a FOV first showed the fire, min (none: never).
    pub first_look_min: Option<f64>,
    /// The ratio and the coverage over the minutes scored after the first look: the minutes
    /// before it are the prior's alone, which no observation can have corrected (the issue's
    /// ratio over the run counts them).
    pub spread_skill_ratio_after_first_look: Option<f64>,
    pub band_coverage_after_first_look: Option<f64>,
    /// The squares the ratios are made of: the mean over minutes of spread² and of skill², m²,
    /// over the run and after the first look. A ratio over several runs pools these (the
    /// mean of runs' ratios is biased high: a run whose error happened to be small has a large
    /// one).
    pub spread_ms_m2: f64,
    pub skill_ms_m2: f64,
    pub spread_ms_after_first_look_m2: Option<f64>,
    pub skill_ms_after_first_look_m2: Option<f64>,
    /// Mean over minutes of the front CRPS, m.
    pub crps_front_m: f64,
    pub members: usize,
    pub backend: String,
    pub analyses: usize,
    /// Ensemble-mean parameters at the end: the R multiplier at the ignition point (global ×
    /// local there), the wind speed offset (m/s), the wind direction offset at the ignition
    /// point (global + local, degrees).
    pub final_ros_factor: f64,
    pub final_wind_speed_add_m_per_s: f64,
    pub final_wind_dir_add_deg: f64,
    /// The adaptive inflation at the end: √(mean squared innovation / mean ensemble variance)
    /// of the fronts seen in the FOVs (1: the spread matched the errors the UAVs found).
    pub final_inflation: f64,
    /// Members that escaped (see [`SweConfig::escape_sigmas`]) and took another's front.
    #[serde(default)]
    pub escapes: usize,
    /// With a learned lattice amplitude: the scale of each channel's (R, direction, speed)
    /// spread at the end, as a fraction of the prior's (null for a channel without prior
    /// spread, as R on a landscape).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_local_scale: Option<Vec<Option<f64>>>,
    /// Global parameters moved to a measurement far outside the members' spread (a wind
    /// shift; see [`SweConfig::shift_sigmas`]).
    #[serde(default)]
    pub shifts: usize,
    /// Each shift's channel, minute and jump.
    #[serde(default)]
    pub shift_log: Vec<crate::assimilation::turns::Shift>,
    /// On a landscape: the ensemble-mean (dead, live) moisture factors at the end and their
    /// spread (standard deviation), as the seen fronts left them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_moisture_factors: Option<MoistureFactors>,
    /// With fuel swaps learned (`--fuel-swap`): for each swappable fuel model of the map, the
    /// share of the members that burn it as each model at the end (itself included), and how
    /// many (member, fuel model) choices changed over the run (by the seen fronts and the drift).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_fuel_choices: Option<Vec<FuelChoiceShares>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuel_choice_changes: Option<usize>,
    /// Seconds in the ensemble's steps, analyses and estimates.
    pub step_s: f64,
    pub analysis_s: f64,
    pub estimate_s: f64,
}

/// What the members burn a fuel model of the map as: each choice's share of the members.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FuelChoiceShares {
    pub fuel_model: u16,
    pub burned_as: Vec<FuelChoiceShare>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FuelChoiceShare {
    pub fuel_model: u16,
    pub share: f64,
}

/// The members' moisture factors on a landscape: mean and standard deviation (over members,
/// and over fuel models where they are learned per model; `by_model` then gives each model's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MoistureFactors {
    pub dead_mean: f64,
    pub dead_sd: f64,
    pub live_mean: f64,
    pub live_sd: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub by_model: Vec<ModelMoistureFactors>,
}

/// One fuel model's moisture factors over the members: mean and standard deviation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelMoistureFactors {
    pub fuel_model: u16,
    pub dead_mean: f64,
    pub dead_sd: f64,
    pub live_mean: f64,
    pub live_sd: f64,
}

/// The assimilating ensemble and its carried estimate.
pub struct Swe {
    cfg: SweConfig,
    historical: FireInputs,
    ens: Ensemble,
    backend: Backend,
    params: MemberParameters,
    floor_sd: Vec<f64>,
    prior_sd: Vec<f64>,
    /// The prior's spread with each lattice channel's scaled by what the variogram learned:
    /// what the drift and the spread bounds refer to.
    learned_sd: Vec<f64>,
    /// The variogram of each lattice channel (R, direction, speed) and the scale of its
    /// amplitude now (1: the prior's).
    amplitude: Option<[LocalAmplitude; 3]>,
    lattice_scale: [f64; 3],
    seed: u64,
    last_analysis_min: f64,
    /// The drift moved the moisture factors since the kernel last took them.
    moisture_drifted: bool,
    /// The next analysis's drift normals, drawn ahead on a thread of their own while the loop
    /// steps (the loop leaves a core idle part of the time): (analysis number, the draws).
    drift_ahead: Option<(usize, std::thread::JoinHandle<Vec<Vec<f64>>>)>,
    ignition_centre: Point,
    /// Exponentially forgotten sums of the squared ensemble-mean offset (innovation) and of the
    /// ensemble variance of the fronts seen in the FOVs, and their ratio's root (λ).
    innovation2: f64,
    variance2: f64,
    inflation: f64,
    last_inflation_min: f64,
    /// The carried SWE the planner follows between minutes.
    carried: Front,
    carried_inputs: FireInputs,
    step: StepParams,
    analyses: usize,
    field_refresh_steps: usize,
    steps: usize,
    step_s: f64,
    analysis_s: f64,
    estimate_s: f64,
    /// Members that escaped and took another's front, over the run.
    escapes: usize,
    /// Global parameters moved to a measurement far outside the members' spread, over the run.
    shifts: usize,
    /// Each of them: its channel, minute and jump (a forecast reads from them whether the
    /// loop's wind error jumps with the weather: [`crate::assimilation::turns`]).
    shift_log: Vec<crate::assimilation::turns::Shift>,
    /// Estimates scored against a truth so far, and how many of them came before the first
    /// analysis with a sighting (and its time).
    scored: usize,
    first_look: Option<(usize, f64)>,
    /// Each channel's (R, direction, speed) measurements of the last `shift_window_min`, for
    /// the shift test on their mean.
    recent: [VecDeque<RecentMeasurement>; 3],
    /// On a landscape: the members' moistures, which the seen fronts correct.
    moisture: Option<LandMoisture>,
    /// On a landscape with fuel swaps learned: the members' fuel choices as latent values.
    fuel_latent: Option<crate::ensemble::fuel_swap::LatentChoices>,
    /// (Member, fuel model) choices changed over the run, by the fronts and the drift.
    fuel_switches: usize,
    /// The reference ring of the last estimate and the spread at each of its segments.
    spread_at_estimate: Option<(Vec<Point>, Vec<f64>)>,
    /// The members' P10–P90 band at the last estimate, when asked for ([`Swe::keep_band`]).
    band_at_estimate: Option<FrontBand>,
    keep_band: bool,
    /// A notice from the backend choice (auto fell back to the CPU).
    pub notice: Option<String>,
}

impl Swe {
    /// Members drawn from (seed, member) on the historical fields, all at the ignition ring; on
    /// a landscape (`land`), the kernel in its landscape mode with each member's moistures.
    pub fn new(
        cfg: &SweConfig,
        historical: &FireInputs,
        ignition: &[Point],
        step: StepParams,
        t_min: f64,
        seed: u64,
        land: Option<&crate::mission::landscape::LandscapeSetup>,
    ) -> Result<Self> {
        // the members' parameter vectors (3 globals and up to 3 values per lattice node) and the
        // filter's working copies of them, before anything is allocated
        let layout = crate::assimilation::parameters::LatticeLayout::covering(step.domain_m, cfg.prior.lattice_m);
        let dims = crate::assimilation::parameters::FIRST_NODE + 3 * layout.nodes();
        crate::budget::check(
            "--members",
            &format!("the parameters of {} members ({dims} each, with the filter's copies)", cfg.members),
            cfg.members as f64 * dims as f64 * 8.0 * 4.0,
        )?;
        let (backend, notice) = Backend::select(cfg.backend)?;
        let params = MemberParameters::draw(&cfg.prior, step.domain_m, seed, cfg.members.max(2));
        let (_, prior_sd) = mean_and_sd(&params.states);
        let floor_sd = prior_sd.iter().map(|s| s * cfg.spread_floor).collect();
        let prior_sd_kept = prior_sd.clone();
        let lattice_on = params.local;
        let origin = centroid(ignition);
        let members = (0..params.members()).map(|m| params.member32(m)).collect();
        let grid = sample_grid(historical, origin, step.domain_m, cfg.field_cell_m, t_min);
        let mut ens = Ensemble::new(ignition, t_min, origin, members, params.lattice32(origin), grid, step);
        let mut moisture = None;
        if let Some(l) = land {
            // the members spread about the moisture forecast
            let mut lf = crate::ensemble::landscape_forecast::LandscapeForecast::new(
                &l.land,
                l.options,
                l.forecast_moisture_table(),
                l.moisture_log_std,
            );
            lf.custom_fuels = l.custom_fuels.clone();
            // learned per fuel model: a factor pair per member for each burnable model
            lf.moisture_group_codes = l.moisture_group_codes();
            lf.moisture_model_correlation = l.moisture_model_correlation.unwrap_or(1.0);
            // conditioned: the members' base follows the moisture forecast's slots
            lf.moisture_periods = l.members_moisture_periods();
            lf.sites = l.site_conditioning();
            lf.local_factor_on_moisture = l.local_factor_on == crate::mission::landscape::LocalFactorOn::Moisture;
            lf.fuel_swap_probability = l.fuel_swap_probability;
            lf.attach(&mut ens, seed);
            let ln = (0..params.members() as u64)
                .map(|m| lf.member_factors(seed, m).iter().flat_map(|&(d, l)| [d.ln(), l.ln()]).collect())
                .collect();
            let period = lf.moisture_period(t_min);
            moisture = Some(LandMoisture {
                base: lf.moisture_at(t_min).default,
                ln_factors: ln,
                group_codes: lf.moisture_group_codes.clone(),
                log_std: l.moisture_log_std,
                periods: lf.moisture_periods.clone(),
                period,
                sites: lf.sites.clone(),
            });
        }
        let fuel_latent = match (land, &moisture) {
            (Some(l), Some(lm)) if !l.fuel_choices_kept && l.fuel_swap_probability > 0.0 => {
                let u20 = historical.wind_speed_m_per_s.value(origin.x, origin.y, t_min);
                let (p, n) = (l.fuel_swap_probability, ens.members.len());
                ens.land.as_ref().and_then(|el| {
                    crate::ensemble::fuel_swap::LatentChoices::ordered_by_rate(
                        &el.layers,
                        &el.bed_rows,
                        n,
                        seed,
                        p,
                        &l.custom_fuels,
                        &lm.base,
                        u20,
                    )
                })
            }
            _ => None,
        };
        let carried_inputs = params.mean_inputs(historical);
        Ok(Self {
            cfg: *cfg,
            historical: historical.clone(),
            ens,
            backend,
            params,
            floor_sd,
            learned_sd: prior_sd_kept.clone(),
            prior_sd: prior_sd_kept,
            amplitude: (cfg.local_amplitude_window_min > 0.0 && lattice_on).then(|| {
                let new =
                    |angular| LocalAmplitude::new(cfg.local_amplitude_window_min, cfg.prior.correlation_m, angular);
                [new(false), new(true), new(false)]
            }),
            lattice_scale: [1.0; 3],
            seed,
            last_analysis_min: t_min,
            moisture_drifted: false,
            drift_ahead: None,
            ignition_centre: origin,
            innovation2: 0.0,
            variance2: 0.0,
            inflation: 1.0,
            last_inflation_min: t_min,
            carried: Front::new(ignition.to_vec(), t_min),
            carried_inputs,
            field_refresh_steps: crate::fire::simulate::step_count(1.0, step.dt_s).max(1),
            step,
            analyses: 0,
            steps: 0,
            step_s: 0.0,
            analysis_s: 0.0,
            estimate_s: 0.0,
            spread_at_estimate: None,
            band_at_estimate: None,
            keep_band: false,
            escapes: 0,
            shifts: 0,
            shift_log: Vec::new(),
            recent: Default::default(),
            scored: 0,
            first_look: None,
            moisture,
            fuel_latent,
            fuel_switches: 0,
            notice,
        })
    }

    /// Do the UAVs plan on SWE?
    pub fn plan_on_swe(&self) -> bool {
        self.cfg.plan_on_swe
    }

    /// The P10–P90 half-width of the members' fronts at each segment of `ring` (CCW): the
    /// standard deviation of their offsets along the segment's normal at its midpoint, × 1.28
    /// (the 90 % quantile of a unit normal). What the `uncertainty` planner weights waypoints by.
    pub fn front_spread_at_segments(&self, ring: &[Point]) -> Vec<f64> {
        let n = ring.len();
        if n < 3 {
            return Vec::new();
        }
        let rings = self.member_rings();
        let fronts = IndexedFronts::new(rings.iter().map(|r| r.as_slice()).collect());
        // the midpoints as a ring of their own: its vertex normals are the segments' normals
        let mids: Vec<Point> = (0..n).map(|i| Point::from((ring[i].coords + ring[(i + 1) % n].coords) * 0.5)).collect();
        normal_offsets(&mids, &fronts).iter().map(|row| half_band_m(row)).collect()
    }

    /// The spread the last [`Swe::estimate`] found: its reference ring and the P10–P90
    /// half-width at each segment of it (as [`Swe::front_spread_at_segments`], from the
    /// offsets the estimate measured anyway: no second pass over the members).
    pub fn spread_at_estimate(&self) -> Option<&(Vec<Point>, Vec<f64>)> {
        self.spread_at_estimate.as_ref()
    }

    /// Keep the members' P10–P90 band at every estimate ([`Swe::band_at_estimate`]): the
    /// monitor's perimeters and replay show it; a study does not ask for it.
    pub fn keep_band(&mut self, keep: bool) {
        self.keep_band = keep;
    }

    /// The members' P10 and P90 fronts at the last estimate (see [`Swe::keep_band`]).
    pub fn band_at_estimate(&self) -> Option<&FrontBand> {
        self.band_at_estimate.as_ref()
    }

    /// The ring the planner follows.
    pub fn carried_ring(&self) -> &[Point] {
        &self.carried.ring
    }

    /// The same as a set of fires (the ensemble follows one).
    pub fn carried_fires(&self) -> &[Vec<Point>] {
        std::slice::from_ref(&self.carried.ring)
    }

    /// Vertices held by the members and the carried front.
    pub fn vertex_count(&self) -> usize {
        self.ens.vertex_count() + self.carried.ring.len()
    }

    /// Every step: the carried SWE takes what the FOVs show, as SWS does.
    pub fn fuse_carried(&mut self, sightings: &[Sighting]) {
        if let Some(r) = fuse_perimeter(&self.carried.ring, sightings) {
            self.carried.ring = r;
        }
    }

    /// The analysis at time `t_min`: parameters from the measurements, fronts from the FOVs.
    pub fn analyse(&mut self, t_min: f64, sightings: &[Sighting], measured: &[UavMeasurement], noise: InstrumentNoise) {
        let start = std::time::Instant::now();
        self.analyses += 1;
        if self.first_look.is_none() && sightings.iter().any(|s| s.boundary_seen || !s.burned.is_empty()) {
            self.first_look = Some((self.scored, t_min));
        }
        let dt_min = (t_min - self.last_analysis_min).max(0.0);
        self.add_drift(t_min);
        let (_, prior_sd) = mean_and_sd(&self.params.states);
        let dims = prior_sd.len();
        let n = self.params.members();
        for meas in measured {
            // R over the FOV: ln(R measured / R historical), averaged over the points where both are > 0
            let pts: Vec<(Point, f64)> = meas
                .ros
                .iter()
                .filter_map(|&(p, r)| {
                    let h = self.historical.ros_m_per_min.value(p.x, p.y, t_min);
                    (r > 0.0 && h > 0.0 && r.is_finite() && h.is_finite()).then(|| (p, (r / h).ln()))
                })
                .collect();
            if !pts.is_empty() {
                let y = pts.iter().map(|q| q.1).sum::<f64>() / pts.len() as f64;
                let mut predicted: Vec<f64> = (0..n)
                    .into_par_iter()
                    .map(|m| pts.iter().map(|&(p, _)| self.params.ln_ros_factor(m, p)).sum::<f64>() / pts.len() as f64)
                    .collect();
                let mut loc = vec![0.0; dims];
                loc[LN_ROS] = 1.0;
                if self.params.local {
                    let k_nodes = self.params.layout.nodes();
                    for (k, l) in loc[FIRST_NODE..FIRST_NODE + k_nodes].iter_mut().enumerate() {
                        let d = (self.params.layout.node(k) - meas.fov.center).norm();
                        *l = gaspari_cohn(d, self.cfg.localisation_m);
                    }
                }
                let var = self.cfg.ros_obs_log_std.powi(2) + noise.ros_rel.powi(2) / pts.len() as f64;
                let obs = Observation { value: y, error_var: var, angular: false };
                let at = pts.iter().map(|q| q.0).collect();
                let recent = RecentMeasurement { t_min, at, u_hist: f64::NAN, obs };
                self.recentre_on_shift(&mut predicted, recent, LN_ROS);
                if let Some(a) = self.amplitude.as_mut() {
                    a[0].add(Innovation { t_min, at: meas.fov.center, value: y });
                }
                assimilate(&mut self.params.states, &predicted, &obs, &loc);
            }
            let p = meas.position;
            let u_hist = self.historical.wind_speed_m_per_s.value(p.x, p.y, t_min);
            if meas.wind_speed_m_per_s.is_finite() && u_hist.is_finite() {
                // of U_hist · (V(p) − 1) + du, the speed lattice localised around the UAV (without
                // one, V = 1 and this is du alone)
                let var = self.cfg.wind_speed_obs_std_m_per_s.powi(2) + noise.wind_speed_m_per_s.powi(2);
                let mut predicted: Vec<f64> = (0..n)
                    .map(|m| u_hist * (self.params.speed_factor(m, p) - 1.0) + self.params.states[m][WIND_SPEED])
                    .collect();
                let mut loc = vec![0.0; dims];
                loc[WIND_SPEED] = 1.0;
                if self.params.speed {
                    for k in 0..self.params.layout.nodes() {
                        let d = (self.params.layout.node(k) - p).norm();
                        loc[self.params.speed_node(k)] = gaspari_cohn(d, self.cfg.localisation_m);
                    }
                }
                let obs = Observation { value: meas.wind_speed_m_per_s - u_hist, error_var: var, angular: false };
                self.recentre_on_shift(
                    &mut predicted,
                    RecentMeasurement { t_min, at: vec![p], u_hist, obs },
                    WIND_SPEED,
                );
                if let Some(a) = self.amplitude.as_mut().filter(|_| u_hist > 0.5 && meas.wind_speed_m_per_s > 0.5) {
                    // the lattice is a factor on U: its innovation is relative
                    let value = (meas.wind_speed_m_per_s / u_hist).ln();
                    a[2].add(Innovation { t_min, at: p, value });
                }
                assimilate(&mut self.params.states, &predicted, &obs, &loc);
            }
            // the direction: of dθ + δ(p), the lattice part localised around the UAV
            let th_hist = self.historical.wind_toward_rad.value(p.x, p.y, t_min);
            if meas.wind_toward_rad.is_finite() && th_hist.is_finite() {
                let var = self.cfg.wind_dir_obs_std_deg.to_radians().powi(2) + noise.wind_dir_rad.powi(2);
                let mut predicted: Vec<f64> = (0..n).map(|m| self.params.dir_offset(m, p)).collect();
                let mut loc = vec![0.0; dims];
                loc[WIND_DIR] = 1.0;
                if self.params.local {
                    for k in 0..self.params.layout.nodes() {
                        let d = (self.params.layout.node(k) - p).norm();
                        loc[self.params.dir_node(k)] = gaspari_cohn(d, self.cfg.localisation_m);
                    }
                }
                let value = wrap_angle(meas.wind_toward_rad - th_hist);
                let obs = Observation { value, error_var: var, angular: true };
                self.recentre_on_shift(&mut predicted, RecentMeasurement { t_min, at: vec![p], u_hist, obs }, WIND_DIR);
                if let Some(a) = self.amplitude.as_mut() {
                    a[1].add(Innovation { t_min, at: p, value });
                }
                assimilate(&mut self.params.states, &predicted, &obs, &loc);
            }
        }
        if !measured.is_empty() {
            inflate(&mut self.params.states, &prior_sd, self.cfg.rtps, &self.floor_sd);
            self.follow_local_amplitude();
        }
        // one pass over the members at the seen front serves the inflation, the escape rule and
        // the parameters' update from the fronts
        let mut learned_from_fronts = false;
        if let Some(mut seen) = self.seen_front_offsets(sightings) {
            self.update_inflation(t_min, &seen.rows);
            let donors =
                self.replace_escaped(&escaped_members(&seen.rows, self.cfg.escape_sigmas, self.cfg.escape_floor_m));
            // an escaped member's front is its donor's now, and so are its offsets
            for row in seen.rows.iter_mut() {
                for &(m, d) in &donors {
                    row[m] = row[d];
                }
            }
            learned_from_fronts = self.learn_from_fronts(&seen);
            self.update_fronts_beyond_fovs(&seen);
        }
        let scaled = self.scale_by_inflation(dt_min);
        if !measured.is_empty() || scaled || learned_from_fronts {
            for s in &mut self.params.states {
                s[WIND_DIR] = wrap_angle(s[WIND_DIR]);
            }
            self.ens.members = (0..n).map(|m| self.params.member32(m)).collect();
            self.ens.noise = self.params.lattice32(self.ens.origin);
            self.carried_inputs = self.params.mean_inputs(&self.historical);
        }
        if learned_from_fronts || std::mem::take(&mut self.moisture_drifted) {
            self.set_member_moistures();
        }
        // fronts: every member takes what the FOVs show
        if !sightings.is_empty() {
            let o = self.ens.origin;
            self.ens.rings.par_iter_mut().for_each(|ring| {
                let abs: Vec<Point> = ring.iter().map(|q| pt(o.x + q[0] as f64, o.y + q[1] as f64)).collect();
                if let Some(r) = fuse_perimeter(&abs, sightings) {
                    ring.clear();
                    ring.extend(r.iter().map(|q| [(q.x - o.x) as f32, (q.y - o.y) as f32]));
                }
            });
        }
        self.analysis_s += start.elapsed().as_secs_f64();
    }

    /// The ensemble-mean wind-direction offset at p (global + local), rad (a circular mean).
    pub fn mean_dir_offset_at(&self, p: Point) -> f64 {
        let (mut sn, mut cs) = (0.0, 0.0);
        for m in 0..self.params.members() {
            let (a, b) = self.params.dir_offset(m, p).sin_cos();
            sn += a;
            cs += b;
        }
        sn.atan2(cs)
    }

    /// The ensemble-mean R multiplier at p (global × local).
    pub fn mean_ros_factor_at(&self, p: Point) -> f64 {
        let n = self.params.members().max(1);
        (0..self.params.members()).map(|m| self.params.ln_ros_factor(m, p).exp()).sum::<f64>() / n as f64
    }

    /// Adaptive inflation from the fronts the UAVs see, before the members take them: at the
    /// true-front points in each FOV, the ensemble-mean offset of the members' fronts is the
    /// innovation and their variance what the ensemble expected of it (the cameras' error is
    /// negligible beside both). λ² = Σ innovation² / Σ variance, both forgotten with a 10-min
    /// time constant and bounded to [0.25, 4], scales the parameters' drift (and, with
    /// `inflation_time_min`, their anomalies): a too-narrow ensemble drifts more, a too-wide one
    /// less (innovation-consistency inflation, after Li, Kalnay & Miyoshi 2009).
    fn update_inflation(&mut self, t_min: f64, rows: &[Vec<f64>]) {
        let (mut inn, mut var) = (0.0, 0.0);
        for row in rows {
            let d: Vec<f64> = row.iter().copied().filter(|v| v.is_finite()).collect();
            if d.len() < 2 {
                continue;
            }
            let mean = d.iter().sum::<f64>() / d.len() as f64;
            inn += mean * mean;
            var += d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (d.len() as f64 - 1.0);
        }
        let keep = (-(t_min - self.last_inflation_min).max(0.0) / 10.0).exp();
        self.last_inflation_min = t_min;
        self.innovation2 = self.innovation2 * keep + inn;
        self.variance2 = self.variance2 * keep + var;
        if self.variance2 > 0.0 && self.innovation2.is_finite() {
            self.inflation = (self.innovation2 / self.variance2).sqrt().clamp(0.25, 4.0);
        }
    }

    /// The members' offsets (row per point, column per member) at up to 96 points of the true
    /// front inside the FOVs, along its normals: what the inflation, the escape rule and the
    /// update from the fronts read. None when no FOV shows the front.
    fn seen_front_offsets(&self, sightings: &[Sighting]) -> Option<SeenFront> {
        const MAX_POINTS: usize = 96;
        let mut pts: Vec<(Point, crate::math::Vector, usize)> = Vec::new();
        for (g, sg) in sightings.iter().enumerate().filter(|(_, s)| s.boundary_seen) {
            let (lo, hi) = (sg.fov.min(), sg.fov.max());
            let margin = 1e-6 * (1.0 + sg.fov.side_m());
            for piece in sg.burned.iter().filter(|b| b.len() >= 3) {
                for (i, q) in piece.iter().enumerate() {
                    let inside =
                        q.x > lo.x + margin && q.x < hi.x - margin && q.y > lo.y + margin && q.y < hi.y - margin;
                    if inside {
                        pts.push((*q, crate::assimilation::front_offsets::vertex_normal(piece, i), g));
                    }
                }
            }
        }
        if pts.is_empty() {
            return None;
        }
        let stride = pts.len().div_ceil(MAX_POINTS);
        let kept: Vec<(Point, crate::math::Vector, usize)> =
            pts.into_iter().step_by(stride).filter(|(_, n, _)| n.norm_squared() > 0.0).collect();
        let probes: Vec<(Point, crate::math::Vector)> = kept.iter().map(|&(p, n, _)| (p, n)).collect();
        let rings = self.member_rings();
        let fronts = IndexedFronts::new(rings.iter().map(|r| r.as_slice()).collect());
        let rows = crate::assimilation::front_offsets::offsets_at(&probes, &fronts);
        // on a landscape whose fuel models learn their moistures apart: the model under each probe
        let o = self.ens.origin;
        let local = |p: &Point| [(p.x - o.x) as f32, (p.y - o.y) as f32];
        let model = match self.ens.land.as_ref().filter(|l| l.layers.moisture_groups() > 1) {
            Some(l) => probes.iter().map(|(p, _)| l.layers.moisture_group_at(local(p)).unwrap_or(0)).collect(),
            None => vec![0; probes.len()],
        };
        // the mapped fuel code under each probe, for the fuel choices' localisation
        let code = match (&self.ens.land, &self.fuel_latent) {
            (Some(l), Some(_)) => probes.iter().map(|(p, _)| l.layers.fuel_code_at(local(p)).unwrap_or(0)).collect(),
            _ => Vec::new(),
        };
        Some(SeenFront {
            points: probes.iter().map(|p| p.0).collect(),
            fov: kept.iter().map(|k| k.2).collect(),
            model,
            code,
            rows,
        })
    }

    /// The parameters (and a landscape's moisture factors) from the seen fronts: per FOV, the
    /// members' mean offset over its probes (those every member's front was measured from) is one
    /// observation of value 0 at their mean point (the probes of one FOV are one look: their
    /// errors are not independent). Returns whether anything was assimilated.
    fn learn_from_fronts(&mut self, seen: &SeenFront) -> bool {
        let error_m = self.cfg.front_obs_error_m;
        if !(error_m > 0.0) {
            return false;
        }
        // per FOV and fuel model: a FOV across two models whose forecasts err oppositely would
        // average the two misses away (a mosaic's grass too slow and shrub too fast showed no
        // offset in the FOVs that held both, and the members kept both errors)
        // the extra globals the fronts teach: a landscape's moisture factors (every look teaches
        // them all: the prior correlates the models' moistures), then the latent values of the
        // members' fuel choices (each from the share of a look on its model)
        let n = self.params.members();
        let moisture_dims = self.moisture.as_ref().map_or(0, |lm| lm.ln_factors.first().map_or(0, Vec::len));
        let latent = self.fuel_latent.as_ref();
        let weights = |probes: &[usize]| -> Vec<f64> {
            let Some(fl) = latent else { return Vec::new() };
            let under: Vec<u16> = probes.iter().map(|&j| seen.code.get(j).copied().unwrap_or(0)).collect();
            std::iter::repeat_n(1.0, moisture_dims).chain(fl.weights(&under)).collect()
        };
        let observations = fov_observations(seen, n, error_m, true, &weights);
        let mut extra: Vec<Vec<f64>> = Vec::new();
        if self.moisture.is_some() || self.fuel_latent.is_some() {
            extra = (0..n)
                .map(|m| {
                    let mut v = self.moisture.as_ref().map_or(Vec::new(), |lm| lm.ln_factors[m].clone());
                    if let Some(fl) = &self.fuel_latent {
                        v.extend_from_slice(&fl.z[m]);
                    }
                    v
                })
                .collect();
        }
        let learned = assimilate_fronts(&mut self.params, &mut extra, &observations, self.cfg.localisation_m) > 0;
        if let Some(lm) = self.moisture.as_mut() {
            // within 3 prior σ of the forecast: the kernel's reach was sized for that
            let lim = 3.0 * lm.log_std;
            for (f, e) in lm.ln_factors.iter_mut().zip(&extra) {
                for (v, x) in f.iter_mut().zip(&e[..moisture_dims]) {
                    *v = x.clamp(-lim, lim);
                }
            }
        }
        if let Some(fl) = self.fuel_latent.as_mut() {
            fl.set_from(&extra, moisture_dims);
        }
        if learned {
            self.apply_fuel_choices();
        }
        learned
    }

    /// The kernel's bed rows from the members' latent fuel choices, where they changed.
    fn apply_fuel_choices(&mut self) {
        if let (Some(fl), Some(el)) = (self.fuel_latent.as_ref(), self.ens.land.as_mut()) {
            self.fuel_switches += fl.apply(&el.layers, &mut el.bed_rows);
        }
    }

    /// The members' fronts beyond the FOVs, from what the FOVs show
    /// ([`crate::assimilation::front_state`]; see [`SweConfig::front_state_localisation_m`]).
    fn update_fronts_beyond_fovs(&mut self, seen: &SeenFront) {
        let l = self.cfg.front_state_localisation_m;
        if !(l > 0.0) || self.carried.ring.len() < 3 {
            return;
        }
        let observations =
            fov_observations(seen, self.params.members(), self.cfg.front_state_error_m, false, &|_| Vec::new());
        let mut rings = self.member_rings();
        let u = crate::assimilation::front_state::update_fronts_along_normals(
            &self.carried.ring,
            &mut rings,
            &observations,
            l,
            self.cfg.front_state_max_move_m,
        );
        if u > 0 {
            let o = self.ens.origin;
            for (local, r) in self.ens.rings.iter_mut().zip(&rings) {
                local.clear();
                local.extend(r.iter().map(|q| [(q.x - o.x) as f32, (q.y - o.y) as f32]));
            }
        }
    }

    /// Escaped members take the front of a member that has not escaped, drawn from (seed,
    /// analysis, member): the same donors for any thread count.
    /// Returns (member, donor) for each replacement.
    fn replace_escaped(&mut self, escaped: &[bool]) -> Vec<(usize, usize)> {
        let stayed: Vec<usize> = (0..escaped.len()).filter(|&m| !escaped[m]).collect();
        let mut donors = Vec::new();
        if stayed.is_empty() || stayed.len() == escaped.len() {
            return donors;
        }
        let key = self.seed ^ (self.analyses as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
        for m in (0..escaped.len()).filter(|&m| escaped[m]) {
            let mut r =
                crate::ensemble::rng::CounterRng::new(key, m as u64, crate::ensemble::rng::streams::ASSIMILATION_DONOR);
            let donor = stayed[((r.uniform() * stayed.len() as f64) as usize).min(stayed.len() - 1)];
            // (with fuel swaps the member keeps its fuel choices too, as its parameters: handing
            // the donor's on was tried and gained nothing, docs/monitor-landscape.md)
            self.ens.rings[m] = self.ens.rings[donor].clone();
            self.escapes += 1;
            donors.push((m, donor));
        }
        donors
    }

    /// See [`SweConfig::shift_sigmas`] and [`SweConfig::shift_window_min`]: the newest
    /// measurement alone, then the mean of the channel's recent ones; counts the shifts.
    /// `predicted` (the members' predictions of the newest) follows a shift.
    fn recentre_on_shift(&mut self, predicted: &mut Vec<f64>, newest: RecentMeasurement, component: usize) {
        let Some(channel) = [LN_ROS, WIND_DIR, WIND_SPEED].iter().position(|&c| c == component) else { return };
        let (min_sd, sigmas) = (self.learned_sd[component], self.cfg.shift_sigmas);
        let t_min = newest.t_min;
        // the shift found (the innovation it moved the members by), if any
        let mut jump = recentre_on_shift(&mut self.params.states, predicted, &newest.obs, component, min_sd, sigmas);
        let window = self.cfg.shift_window_min;
        let recent = &mut self.recent[channel];
        if jump.is_some() {
            recent.clear();
        }
        recent.retain(|m| newest.t_min - m.t_min < window);
        if window > 0.0 {
            recent.push_back(newest.clone());
        }
        if jump.is_none() && sigmas > 0.0 && self.recent[channel].len() >= 2 {
            // the last 2, 3, … measurements: a change shows in a short window before the
            // measurements from before it dilute it. The kept ones are predicted again (the
            // members have changed since); the newest's predictions are `predicted`.
            let kept = self.recent[channel].len() - 1;
            let mut preds: Vec<Vec<f64>> =
                self.recent[channel].iter().take(kept).map(|m| self.predict(channel, m)).collect();
            preds.push(predicted.clone());
            let obs: Vec<Observation> = self.recent[channel].iter().map(|m| m.obs).collect();
            for k in 2..=obs.len() {
                let from = obs.len() - k;
                let Some((mut mean_pred, mean)) = window_mean(&preds[from..], &obs[from..]) else { continue };
                jump = recentre_on_shift(&mut self.params.states, &mut mean_pred, &mean, component, min_sd, sigmas);
                if jump.is_some() {
                    *predicted = self.predict(channel, &newest);
                    self.recent[channel].clear();
                    self.recent[channel].push_back(newest);
                    break;
                }
            }
        }
        if let Some(jump) = jump {
            self.shifts += 1;
            let logged = crate::assimilation::turns::ShiftChannel::ALL[channel];
            let jump = if component == WIND_DIR { jump.to_degrees() } else { jump };
            self.shift_log.push(crate::assimilation::turns::Shift { channel: logged, t_min, jump });
            // the innovations before the change are not comparable with those after it
            if let Some(a) = self.amplitude.as_mut() {
                a[channel].forget_recent();
            }
        }
    }

    /// The members' predictions of a kept measurement of `channel` (0 R, 1 direction, 2
    /// speed), as the analysis predicts a new one.
    fn predict(&self, channel: usize, m: &RecentMeasurement) -> Vec<f64> {
        let k = m.at.len().max(1) as f64;
        // member by member in parallel (an R measurement's prediction takes a lattice lookup
        // per point of its FOV), collected in member order
        (0..self.params.members())
            .into_par_iter()
            .map(|i| match channel {
                0 => m.at.iter().map(|&p| self.params.ln_ros_factor(i, p)).sum::<f64>() / k,
                1 => self.params.dir_offset(i, m.at[0]),
                _ => m.u_hist * (self.params.speed_factor(i, m.at[0]) - 1.0) + self.params.states[i][WIND_SPEED],
            })
            .collect()
    }

    /// Each lattice channel's spread to the amplitude its variogram fits (see
    /// [`SweConfig::local_amplitude_window_min`]): the anomalies of all its nodes scaled by the
    /// change of the scale, the drift and the spread bounds with them.
    fn follow_local_amplitude(&mut self) {
        let Some(a) = self.amplitude.as_ref() else { return };
        let k = self.params.layout.nodes();
        let prior = &self.cfg.prior;
        let sigmas = [prior.local_log_std, prior.local_dir_std_deg.to_radians(), prior.local_speed_log_std];
        for c in 0..self.params.channels() {
            let (Some((v, _)), true) = (a[c].fit(LOCAL_AMPLITUDE_MIN_LEVERAGE), sigmas[c] > 0.0) else { continue };
            let scale = (v.sqrt() / sigmas[c]).clamp(LOCAL_SCALE_MIN, LOCAL_SCALE_MAX);
            let g = scale / self.lattice_scale[c];
            if (g - 1.0).abs() < 1e-3 {
                continue;
            }
            let block = FIRST_NODE + c * k..FIRST_NODE + (c + 1) * k;
            let n = self.params.members() as f64;
            for d in block {
                let mean = self.params.states.iter().map(|s| s[d]).sum::<f64>() / n;
                for s in self.params.states.iter_mut() {
                    s[d] = mean + g * (s[d] - mean);
                }
                self.learned_sd[d] = self.prior_sd[d] * scale;
            }
            self.lattice_scale[c] = scale;
        }
    }

    /// The two-sided inflation (see [`SweConfig::inflation_time_min`]) over the `dt_min` since
    /// the last analysis: the anomalies × λ^(Δt/τ), no spread pushed below `min_spread` × or
    /// above 2 × the prior's. Returns whether the parameters changed.
    fn scale_by_inflation(&mut self, dt_min: f64) -> bool {
        let tau = self.cfg.inflation_time_min;
        if !(tau > 0.0 && dt_min > 0.0) {
            return false;
        }
        let g = self.inflation.powf(dt_min / tau);
        let lo: Vec<f64> = self.learned_sd.iter().map(|s| s * self.cfg.min_spread).collect();
        let hi: Vec<f64> = self.learned_sd.iter().map(|s| 2.0 * s).collect();
        scale_anomalies(&mut self.params.states, g, &lo, &hi)
    }

    /// The random-walk drift of the parameters since the last analysis (see
    /// [`SweConfig::drift`]), drawn from (seed, analysis, member) so the ensemble draws the same
    /// on every run.
    fn add_drift(&mut self, t_min: f64) {
        let dt = (t_min - self.last_analysis_min).max(0.0);
        self.last_analysis_min = t_min;
        if self.cfg.drift <= 0.0 {
            return;
        }
        // this analysis's normals, if drawn ahead (a thread that failed: drawn here)
        let ahead = match self.drift_ahead.take() {
            Some((a, h)) if a == self.analyses => h.join().ok(),
            _ => None,
        };
        let (members, dims) = (self.params.members(), self.learned_sd.len());
        self.drift_ahead = Some((self.analyses + 1, {
            let key = self.drift_key(self.analyses + 1);
            std::thread::spawn(move || drift_normals(key, members, dims))
        }));
        if dt <= 0.0 {
            return;
        }
        let scale = self.cfg.drift * self.inflation * (dt / 10.0).sqrt();
        // each member's draws come from its own (key, member) stream, so the thread count (and
        // drawing ahead) changes nothing; the first analysis draws here
        let z = ahead
            .filter(|z| z.len() == members && z.iter().all(|zm| zm.len() == dims))
            .unwrap_or_else(|| drift_normals(self.drift_key(self.analyses), members, dims));
        let prior_sd = &self.learned_sd;
        self.params.states.par_iter_mut().zip(z).for_each(|(s, zm)| {
            for ((v, sd), z) in s.iter_mut().zip(prior_sd).zip(zm) {
                *v += scale * sd * z;
            }
        });
        self.drift_moisture_factors(scale);
        self.drift_fuel_latents(scale);
        // no spread above twice the prior's
        let learned_sd = &self.learned_sd;
        cap_spread(&mut self.params.states, |d| 2.0 * learned_sd[d]);
    }

    /// On a landscape: the members' ln moisture factors take the drift's step too, `scale` × their
    /// prior σ (a moisture forecast's error changes with the weather as the wind's does, and
    /// without it the factors' spread, once narrowed by the fronts, never regrows where the
    /// ensemble turns out too sure: the adaptive λ in `scale` says so). From their own key, so
    /// the other parameters' draws are as before; within 3 prior σ of the forecast as the
    /// update from the fronts keeps them, and no wider than twice the prior.
    fn drift_moisture_factors(&mut self, scale: f64) {
        let key = self.drift_key(self.analyses) ^ 0x4D4F_4953_5455_5245;
        let Some(lm) = self.moisture.as_mut() else { return };
        let members = lm.ln_factors.len();
        let dims = lm.ln_factors.first().map_or(0, Vec::len);
        if members < 2 || dims == 0 || !(lm.log_std > 0.0 && scale > 0.0) {
            return;
        }
        drift_ln_factors(&mut lm.ln_factors, &drift_normals(key, members, dims), scale, lm.log_std);
        self.moisture_drifted = true;
    }

    /// With learned fuel choices: their latent values take the drift's step too, `scale` × the
    /// latent's σ (as the moisture factors, so a choice the fronts settled can reopen where the
    /// ensemble turns out too sure), from their own key; the choices follow.
    fn drift_fuel_latents(&mut self, scale: f64) {
        let key = self.drift_key(self.analyses) ^ 0x4655_454C_4C41_5445;
        let Some(fl) = self.fuel_latent.as_mut() else { return };
        let members = fl.z.len();
        let dims = fl.z.first().map_or(0, Vec::len);
        if members < 2 || dims == 0 || !(scale > 0.0) {
            return;
        }
        let sd = crate::ensemble::fuel_swap::LATENT_SD;
        drift_ln_factors(&mut fl.z, &drift_normals(key, members, dims), scale, sd);
        fl.clamp();
        self.apply_fuel_choices();
    }

    /// The drift's key of analysis number `a`.
    fn drift_key(&self, a: usize) -> u64 {
        self.seed ^ (a as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
    }

    /// One step of Δt from `t_min`: the members (fields refreshed every minute) and the carried
    /// front, which `step_carried` moves on the ensemble-mean inputs (the paper's model, or the
    /// landscape's).
    pub fn step(&mut self, t_min: f64, step_carried: impl FnOnce(&mut Front, &FireInputs, &StepParams)) -> Result<()> {
        let start = std::time::Instant::now();
        if self.steps > 0 && self.steps.is_multiple_of(self.field_refresh_steps) {
            if let Some((lo, hi)) = self.ens.bbox_abs() {
                let margin = 2000.0;
                let (lo, hi) = (pt(lo.x - margin, lo.y - margin), pt(hi.x + margin, hi.y + margin));
                if resample_window(&self.historical, &mut self.ens.grid, lo, hi, t_min) {
                    self.ens.grid_changed();
                }
            }
        }
        // conditioned moistures: a new slot's base for every member
        if let Some(lm) = self.moisture.as_mut().filter(|lm| !lm.periods.is_empty()) {
            let k = lm.periods.partition_point(|p| p.0 <= t_min).saturating_sub(1);
            if k != lm.period {
                lm.period = k;
                if let Some(m) = lm.periods[k].1 {
                    lm.base = m;
                }
                // every (fuel model, site class) its own, beside the members' set
                if let (Some(s), Some(el)) = (&lm.sites, self.ens.land.as_mut()) {
                    if s.apply(&mut el.layers, t_min) {
                        el.version += 1;
                    }
                }
                self.set_member_moistures();
            }
        }
        self.ens.step(&mut self.backend)?;
        step_carried(&mut self.carried, &self.carried_inputs, &self.step);
        self.steps += 1;
        self.step_s += start.elapsed().as_secs_f64();
        Ok(())
    }

    /// On a landscape: every member's moistures in the kernel, its factors on the base.
    fn set_member_moistures(&mut self) {
        if let (Some(lm), Some(land)) = (&self.moisture, self.ens.land.as_mut()) {
            land.moisture = lm
                .ln_factors
                .iter()
                .flat_map(|f| f.chunks(2))
                .map(|f| crate::ensemble::landscape_forecast::moisture_with_factors(&lm.base, f[0].exp(), f[1].exp()))
                .collect();
        }
    }

    /// The ensemble-mean inputs the carried front moves on.
    pub fn carried_inputs(&self) -> &FireInputs {
        &self.carried_inputs
    }

    /// Set the carried front's time.
    pub fn set_time(&mut self, t_min: f64) {
        self.carried.t_min = t_min;
        self.ens.t_min = t_min;
    }

    /// The members' P50 front, and their calibration against `truth` when given. The carried
    /// front restarts from the P50.
    pub fn estimate(&mut self, truth: Option<&[Point]>) -> (Vec<Point>, Option<FrontCalibration>) {
        let start = std::time::Instant::now();
        self.scored += usize::from(truth.is_some());
        let rings: Vec<Vec<Point>> = (0..self.ens.rings.len()).map(|m| self.ens.ring_abs(m)).collect();
        let fronts = IndexedFronts::new(rings.iter().map(|r| r.as_slice()).collect());
        let reference = self.carried.ring.clone();
        let offsets = normal_offsets(&reference, &fronts);
        let moved = median_front(&reference, &offsets);
        // the spread at the reference comes free with its offsets: the `uncertainty` planner
        // steers by it until the next estimate
        let spread = segment_spread(&offsets);
        let p50 = clip_loops(&moved)
            .map(|r| split_by_eq4(&r, self.step.rediscretise.omega_m))
            .unwrap_or_else(|| reference.clone());
        let cal = truth.map(|t| calibration(&normal_offsets(t, &fronts), &vertex_lengths(t)));
        if self.keep_band {
            // the band's fronts at the same normals as the P50 (a front whose loops cannot be
            // clipped is left out rather than drawn wrong)
            let at = |q: f64| clip_loops(&quantile_front(&reference, &offsets, q)).filter(|r| r.len() >= 3);
            self.band_at_estimate = match (at(0.9), at(0.1)) {
                (Some(p10), Some(p90)) => Some(FrontBand { p10, p90 }),
                _ => None,
            };
        }
        self.spread_at_estimate = Some((reference, spread));
        self.carried.ring = p50.clone();
        self.estimate_s += start.elapsed().as_secs_f64();
        (p50, cal)
    }

    /// The run's summary from its minutes.
    pub fn summary(&self, minutes: &[SweMinute]) -> SweSummary {
        let mean = |f: fn(&SweMinute) -> f64| {
            let v: Vec<f64> = minutes.iter().map(f).filter(|v| v.is_finite()).collect();
            if v.is_empty() {
                f64::NAN
            } else {
                v.iter().sum::<f64>() / v.len() as f64
            }
        };
        let ms_of = |minutes: &[SweMinute], f: fn(&SweMinute) -> f64| {
            let n = minutes.len().max(1) as f64;
            minutes.iter().map(|m| f(m).powi(2)).filter(|v| v.is_finite()).sum::<f64>() / n
        };
        let rms_of = |minutes: &[SweMinute], f: fn(&SweMinute) -> f64| ms_of(minutes, f).sqrt();
        let rms = |f: fn(&SweMinute) -> f64| rms_of(minutes, f);
        let after = self.first_look.map(|(k, _)| &minutes[k.min(minutes.len())..]).filter(|m| !m.is_empty());
        let (mean_p, _) = mean_and_sd(&self.params.states);
        SweSummary {
            e_swe_m: mean(|m| m.eps_swe_m),
            e_swe_lw_m: mean(|m| m.lw_swe_m),
            spread_skill_ratio: rms(|m| m.spread_swe_m) / rms(|m| m.skill_swe_m),
            band_coverage: mean(|m| m.band_coverage_swe),
            first_look_min: self.first_look.map(|(_, t)| t),
            spread_skill_ratio_after_first_look: after
                .map(|m| rms_of(m, |m| m.spread_swe_m) / rms_of(m, |m| m.skill_swe_m)),
            band_coverage_after_first_look: after.map(|m| {
                let v: Vec<f64> = m.iter().map(|m| m.band_coverage_swe).filter(|v| v.is_finite()).collect();
                v.iter().sum::<f64>() / v.len().max(1) as f64
            }),
            spread_ms_m2: ms_of(minutes, |m| m.spread_swe_m),
            skill_ms_m2: ms_of(minutes, |m| m.skill_swe_m),
            spread_ms_after_first_look_m2: after.map(|m| ms_of(m, |m| m.spread_swe_m)),
            skill_ms_after_first_look_m2: after.map(|m| ms_of(m, |m| m.skill_swe_m)),
            crps_front_m: mean(|m| m.crps_front_swe_m),
            members: self.params.members(),
            backend: self.backend.name().to_string(),
            analyses: self.analyses,
            final_ros_factor: self.mean_ros_factor_at(self.ignition_centre),
            final_wind_speed_add_m_per_s: mean_p[WIND_SPEED],
            final_wind_dir_add_deg: self.mean_dir_offset_at(self.ignition_centre).to_degrees(),
            final_inflation: self.inflation,
            escapes: self.escapes,
            shifts: self.shifts,
            shift_log: self.shift_log.clone(),
            final_local_scale: self.amplitude.is_some().then(|| {
                let p = &self.cfg.prior;
                [p.local_log_std, p.local_dir_std_deg, p.local_speed_log_std]
                    .iter()
                    .zip(self.lattice_scale)
                    .take(self.params.channels())
                    .map(|(&sd, scale)| (sd > 0.0).then_some(scale))
                    .collect()
            }),
            final_moisture_factors: self.moisture_factors().map(|f| {
                let stats = |pairs: Vec<Vec<f64>>| mean_and_sd(&pairs);
                let (mean, sd) = stats(f.iter().map(|&(d, l)| vec![d, l]).collect());
                // each model's pairs: every `codes.len()`-th, from its index
                let codes = self.moisture_group_codes();
                let by_model = codes
                    .iter()
                    .enumerate()
                    .map(|(g, &code)| {
                        let (mean, sd) =
                            stats(f.iter().skip(g).step_by(codes.len()).map(|&(d, l)| vec![d, l]).collect());
                        ModelMoistureFactors {
                            fuel_model: code,
                            dead_mean: mean[0],
                            dead_sd: sd[0],
                            live_mean: mean[1],
                            live_sd: sd[1],
                        }
                    })
                    .collect();
                MoistureFactors { dead_mean: mean[0], dead_sd: sd[0], live_mean: mean[1], live_sd: sd[1], by_model }
            }),
            final_fuel_choices: self.fuel_latent.as_ref().map(|fl| {
                fl.shares()
                    .into_iter()
                    .map(|(code, burned)| FuelChoiceShares {
                        fuel_model: code,
                        burned_as: burned
                            .into_iter()
                            .map(|(b, share)| FuelChoiceShare { fuel_model: b, share })
                            .collect(),
                    })
                    .collect()
            }),
            fuel_choice_changes: self.fuel_latent.as_ref().map(|_| self.fuel_switches),
            step_s: self.step_s,
            analysis_s: self.analysis_s,
            estimate_s: self.estimate_s,
        }
    }

    /// Each member's ring, absolute m.
    pub fn member_rings(&self) -> Vec<Vec<Point>> {
        (0..self.ens.rings.len()).map(|m| self.ens.ring_abs(m)).collect()
    }

    /// On a landscape: each member's (dead, live) moisture factors, one pair per moisture group
    /// ([`Swe::moisture_group_codes`]), member-major.
    pub fn moisture_factors(&self) -> Option<Vec<(f64, f64)>> {
        self.moisture
            .as_ref()
            .map(|lm| lm.ln_factors.iter().flat_map(|f| f.chunks(2)).map(|f| (f[0].exp(), f[1].exp())).collect())
    }

    /// On a landscape with fuel swaps: each member's (mapped, burned) fuel codes where it burns
    /// a model as another (`ensemble::fuel_swap::choices_of`); None without swaps.
    pub fn fuel_choices(&self) -> Option<Vec<Vec<(u16, u16)>>> {
        let l = self.ens.land.as_ref().filter(|l| !l.bed_rows.is_empty())?;
        Some(crate::ensemble::fuel_swap::choices_of(&l.layers, &l.bed_rows, self.ens.members.len()))
    }

    /// Where the members learn their fuel choices: the latent values and each model's order.
    pub fn fuel_latents(&self) -> Option<&crate::ensemble::fuel_swap::LatentChoices> {
        self.fuel_latent.as_ref()
    }

    /// On a landscape with moistures learned per fuel model: the fuel code of each member's
    /// factor pairs; empty with one pair for all models.
    pub fn moisture_group_codes(&self) -> &[u16] {
        self.moisture.as_ref().map_or(&[], |lm| lm.group_codes.as_slice())
    }

    /// The shifts the test found so far, in time order.
    pub fn shift_log(&self) -> &[crate::assimilation::turns::Shift] {
        &self.shift_log
    }

    /// The members' parameter vectors.
    pub fn parameters(&self) -> &MemberParameters {
        &self.params
    }

    /// Steps the analysis comes every.
    pub fn analysis_every_steps(&self) -> usize {
        crate::fire::simulate::step_count(self.cfg.assimilate_every_s / 60.0, self.step.dt_s).max(1)
    }
}

/// The members' moistures on a landscape.
struct LandMoisture {
    /// The moisture forecast the members spread about, %.
    base: crate::behave::surface::FuelMoisture,
    /// Each member's [ln dead, ln live] factor on it, one pair per moisture group.
    ln_factors: Vec<Vec<f64>>,
    /// The fuel code of each moisture group (empty: one group for all models).
    group_codes: Vec<u16>,
    /// σ of the factors' prior.
    log_std: f64,
    /// Conditioned moistures: the base of each slot (start, min), and the slot `base` is of
    /// (empty: `base` throughout).
    periods: Vec<(f64, Option<crate::behave::surface::FuelMoisture>)>,
    period: usize,
    /// The kernel's site rows' ratios, slot by slot (None: one set for all cells).
    sites: Option<crate::ensemble::landscape_forecast::SiteConditioning>,
}

/// The members' fronts at the points of the true front the FOVs show.
struct SeenFront {
    /// The probes (absolute m).
    points: Vec<Point>,
    /// The sighting each probe came from.
    fov: Vec<usize>,
    /// The moisture group of the cell under each probe (0 without groups).
    model: Vec<u32>,
    /// With fuel choices learned: the mapped fuel code under each probe (0 where none; empty
    /// otherwise).
    code: Vec<u16>,
    /// Row per probe, column per member: the signed offsets.
    rows: Vec<Vec<f64>>,
}

/// Per FOV, the members' mean offset over its probes (those every member's front was measured
/// from) as one observation of value 0 at their mean point, with error σ `error_m` (the probes
/// of one FOV are one look: their errors are not independent). With `by_model`, one observation
/// per (FOV, moisture group under the probes) instead: each fuel model's part of the look.
/// `extra_weights` gives each observation's localisation of the extra globals from its probes.
fn fov_observations(
    seen: &SeenFront,
    n: usize,
    error_m: f64,
    by_model: bool,
    extra_weights: &dyn Fn(&[usize]) -> Vec<f64>,
) -> Vec<FrontObservation> {
    let key = |j: usize| (seen.fov[j], if by_model { seen.model.get(j).copied().unwrap_or(0) } else { 0 });
    // in the order the probes came (FOV by FOV)
    let mut keys: Vec<(usize, u32)> = Vec::new();
    for j in 0..seen.fov.len() {
        if !keys.contains(&key(j)) {
            keys.push(key(j));
        }
    }
    let mut observations = Vec::new();
    for g in keys {
        let probes: Vec<usize> = (0..seen.rows.len())
            .filter(|&j| key(j) == g && seen.rows[j].len() == n && seen.rows[j].iter().all(|v| v.is_finite()))
            .collect();
        if probes.is_empty() {
            continue;
        }
        let k = probes.len() as f64;
        let offsets_m = (0..n).map(|m| probes.iter().map(|&j| seen.rows[j][m]).sum::<f64>() / k).collect();
        let (sx, sy) = probes.iter().fold((0.0, 0.0), |(x, y), &j| (x + seen.points[j].x, y + seen.points[j].y));
        let extra_weights = extra_weights(&probes);
        observations.push(FrontObservation { at: pt(sx / k, sy / k), offsets_m, error_m, extra_weights });
    }
    observations
}

/// Which members have escaped: at some probe (a row of the members' offsets), farther from the
/// row's median than `sigmas` robust σ ((P90 − P10) / 2.563) and than `floor_m`. All false with
/// `sigmas` ≤ 0 or fewer than 8 finite offsets in a row.
fn escaped_members(rows: &[Vec<f64>], sigmas: f64, floor_m: f64) -> Vec<bool> {
    let n = rows.first().map_or(0, Vec::len);
    let mut out = vec![false; n];
    if !(sigmas > 0.0) {
        return out;
    }
    for row in rows {
        let mut d: Vec<f64> = row.iter().copied().filter(|v| v.is_finite()).collect();
        if d.len() < 8 {
            continue;
        }
        d.sort_by(f64::total_cmp);
        let q = |p: f64| d[((p * (d.len() - 1) as f64).round() as usize).min(d.len() - 1)];
        let (med, sd) = (q(0.5), (q(0.9) - q(0.1)) / 2.563);
        let limit = (sigmas * sd).max(floor_m);
        for (m, v) in row.iter().enumerate() {
            if v.is_finite() && (v - med).abs() > limit {
                out[m] = true;
            }
        }
    }
    out
}

/// The P10–P90 half-width of one row of offsets (the members' d at one point): 1.2816 × their
/// standard deviation (the 90 % quantile of a unit normal); 0 with fewer than 2 finite values.
fn half_band_m(row: &[f64]) -> f64 {
    let d: Vec<f64> = row.iter().copied().filter(|v| v.is_finite()).collect();
    if d.len() < 2 {
        return 0.0;
    }
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let var = d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (d.len() as f64 - 1.0);
    1.2816 * var.sqrt()
}

/// The half-width at each segment of a closed ring from the offsets at its vertices (row per
/// vertex): the mean of the segment's two ends.
fn segment_spread(offsets: &[Vec<f64>]) -> Vec<f64> {
    let at_vertex: Vec<f64> = offsets.iter().map(|row| half_band_m(row)).collect();
    let n = at_vertex.len();
    (0..n).map(|i| 0.5 * (at_vertex[i] + at_vertex[(i + 1) % n])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The normals drawn ahead are the ones the drift draws in place: member m's stream,
    /// component by component.
    #[test]
    fn drift_drawn_ahead_is_the_drift_drawn_in_place() {
        let key = 0xABCD_u64 ^ 7u64.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let z = drift_normals(key, 3, 5);
        for (m, zm) in z.iter().enumerate() {
            let mut r =
                crate::ensemble::rng::CounterRng::new(key, m as u64, crate::ensemble::rng::streams::ASSIMILATION_DRIFT);
            for &v in zm {
                assert_eq!(v.to_bits(), r.normal().to_bits());
            }
        }
    }
    use crate::mission::Historical;
    use crate::scenario::Scenario;

    #[test]
    fn segment_spread_is_the_half_band_of_each_segments_two_ends() {
        // vertex rows with standard deviations 0, 2, 4 (and a NaN member ignored)
        let rows = vec![vec![5.0, 5.0, 5.0], vec![-2.0, 0.0, 2.0, f64::NAN], vec![-4.0, 0.0, 4.0]];
        let s = segment_spread(&rows);
        let k = 1.2816;
        assert_eq!(s.len(), 3);
        assert!((s[0] - k * 1.0).abs() < 1e-12, "{s:?}");
        assert!((s[1] - k * 3.0).abs() < 1e-12, "{s:?}");
        assert!((s[2] - k * 2.0).abs() < 1e-12, "{s:?}"); // the closing segment: ends 2 and 0
        assert_eq!(half_band_m(&[1.0, f64::NAN]), 0.0);
    }

    #[test]
    fn the_moisture_factors_drift_regrows_their_spread_within_bounds() {
        let (members, sigma) = (4000, 0.15);
        let z = drift_normals(99, members, 4);
        // collapsed onto the forecast's ×0.8 (dead) and ×1.2 (live) of two models
        let start = vec![0.8f64.ln(), 1.2f64.ln(), 0.8f64.ln(), 1.2f64.ln()];
        let mut f = vec![start.clone(); members];
        drift_ln_factors(&mut f, &z, 0.1, sigma);
        let (mean, sd) = mean_and_sd(&f);
        for d in 0..4 {
            assert!((sd[d] - 0.1 * sigma).abs() < 0.05 * 0.1 * sigma, "factor {d}: sd {}", sd[d]);
            assert!((mean[d] - start[d]).abs() < 0.002, "a random walk has no drift of its mean");
        }
        // nothing at scale 0
        let mut same = vec![start.clone(); members];
        drift_ln_factors(&mut same, &z, 0.0, sigma);
        assert!(same.iter().all(|m| *m == start));
        // a huge step: clamped to the kernel's reach, its spread capped at twice the prior's
        let mut wide = vec![start; members];
        drift_ln_factors(&mut wide, &z, 100.0, sigma);
        let (_, sd) = mean_and_sd(&wide);
        assert!(wide.iter().flatten().all(|v| v.abs() <= 3.0 * sigma + 1e-12));
        assert!(sd.iter().all(|s| *s <= 2.0 * sigma + 1e-12), "{sd:?}");
    }

    #[test]
    fn a_look_across_two_fuel_models_is_one_observation_of_each() {
        // one FOV, four probes: two over model 0 where every member is 2 m behind, two over
        // model 1 where every member is 2 m ahead; a second FOV over model 1 alone
        let seen = SeenFront {
            points: vec![pt(0.0, 0.0), pt(10.0, 0.0), pt(20.0, 0.0), pt(30.0, 0.0), pt(500.0, 0.0)],
            fov: vec![0, 0, 0, 0, 1],
            model: vec![0, 0, 1, 1, 1],
            code: vec![102, 102, 145, 145, 145],
            rows: vec![vec![-2.0, -2.5], vec![-2.0, -1.5], vec![2.0, 2.5], vec![2.0, 1.5], vec![1.0, 1.0]],
        };
        let none = |_: &[usize]| Vec::new();
        let pooled = fov_observations(&seen, 2, 1.0, false, &none);
        assert_eq!(pooled.len(), 2);
        assert_eq!(pooled[0].offsets_m, vec![0.0, 0.0], "the two misses cancel in the FOV's mean");
        assert_eq!(pooled[0].at, pt(15.0, 0.0));
        let split = fov_observations(&seen, 2, 1.0, true, &none);
        assert_eq!(split.len(), 3);
        assert_eq!((split[0].offsets_m.clone(), split[0].at), (vec![-2.0, -2.0], pt(5.0, 0.0)));
        assert_eq!((split[1].offsets_m.clone(), split[1].at), (vec![2.0, 2.0], pt(25.0, 0.0)));
        assert_eq!((split[2].offsets_m.clone(), split[2].at), (vec![1.0, 1.0], pt(500.0, 0.0)));
        assert!(split.iter().all(|o| o.error_m == 1.0 && o.extra_weights.is_empty()));
        // the extra globals' weights come from each observation's own probes: the pooled look
        // lay half on 102
        let on_102 = |probes: &[usize]| {
            vec![probes.iter().filter(|&&j| seen.code[j] == 102).count() as f64 / probes.len() as f64]
        };
        let weighted = fov_observations(&seen, 2, 1.0, false, &on_102);
        assert_eq!(weighted.iter().map(|o| o.extra_weights[0]).collect::<Vec<_>>(), vec![0.5, 0.0]);
        // a probe some member's front missed is left out of its group
        let mut holed = seen;
        holed.rows[0][1] = f64::NAN;
        assert_eq!(fov_observations(&holed, 2, 1.0, true, &none)[0].offsets_m, vec![-2.0, -1.5]);
    }

    #[test]
    fn the_estimate_keeps_the_spread_on_its_reference_ring() {
        let s = Scenario::paper();
        let p = s.step_params();
        let truth = s.true_inputs(3).unwrap();
        let hist = s.historical_inputs(&truth, Historical::A, 3, 20.0);
        let cfg = SweConfig { members: 16, ..SweConfig::default() };
        let mut swe = Swe::new(&cfg, &hist, &s.ignition_ring(), p, 0.0, 3, None).unwrap();
        assert!(swe.spread_at_estimate().is_none());
        for k in 0..36 {
            swe.step(k as f64 * p.dt_s / 60.0, |f, i, p| f.step(i, p)).unwrap();
        }
        let reference = swe.carried_ring().to_vec();
        let direct = swe.front_spread_at_segments(&reference);
        swe.estimate(None);
        let (ring, spread) = swe.spread_at_estimate().expect("kept").clone();
        assert_eq!(ring, reference, "the spread belongs to the ring the estimate measured on");
        assert_eq!(spread.len(), ring.len());
        assert!(spread.iter().all(|v| v.is_finite() && *v >= 0.0));
        // at the segments' ends rather than their midpoints: the same spread to within 10 %
        // on this smooth, finely spaced front
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        let diff: Vec<f64> = spread.iter().zip(&direct).map(|(a, b)| a - b).collect();
        assert!(rms(&direct) > 1.0, "the members have spread apart: {}", rms(&direct));
        assert!(rms(&diff) < 0.1 * rms(&direct), "{} vs {}", rms(&diff), rms(&direct));
    }

    #[test]
    fn a_member_far_outside_the_rest_has_escaped() {
        // 20 members within ±10 m, member 3 at +600 m at the second probe, member 7 at −40 m
        let mut rows: Vec<Vec<f64>> =
            (0..2).map(|k| (0..20).map(|m| ((m * 7 + k) % 21) as f64 - 10.0).collect()).collect();
        rows[1][3] = 600.0;
        rows[0][7] = -40.0;
        let e = escaped_members(&rows, 4.0, 50.0);
        assert_eq!(e.iter().filter(|x| **x).count(), 1, "{e:?}");
        assert!(e[3]);
        // −40 m is more than 4 σ here but within the floor; with a lower floor it escapes
        assert!(escaped_members(&rows, 4.0, 20.0)[7]);
        // off, or too few members to tell
        assert!(escaped_members(&rows, 0.0, 50.0).iter().all(|x| !x));
        let few: Vec<Vec<f64>> = vec![vec![0.0, 1.0, 900.0]];
        assert!(escaped_members(&few, 4.0, 50.0).iter().all(|x| !x));
    }
}
