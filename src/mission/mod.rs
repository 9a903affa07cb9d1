//! The closed loop of the paper's Sections III–IV: the true fire, the system's fire (SWS), the
//! historical-only fire (SWH) and the UAVs' own picture (MWU), stepped together.
//!
//! One step of Δt, from t to t + Δt:
//! 1. deployment: UAV j leaves the depot at `first_deploy_min + j·deploy_interval_min`;
//! 2. sensing at t: every airborne UAV sees the true perimeter q(t) through its FOV (eq. 6),
//!    R over the FOV and U, θ at its position (true fields at t, plus optional noise);
//! 3. fusion: the fused fields take the measurements; SWS and MWU take the perimeter fusion
//!    (`fusion::perimeter`), giving q̂_f(t);
//! 4. planning: a UAV in transit flies toward the nearest point of the simulated perimeter (at
//!    `altitude_max_m`, the widest view) until it is within ε of it; Algorithm 1 replans for all
//!    tracking UAVs when one arrives or reaches its last waypoint (or, with `circulate`, each UAV
//!    chases its carrot); Algorithm 2 gives the velocities; eq. (5) moves the UAVs;
//! 5. propagation (eq. 9): truth q(t+Δt) = f(q(t), u), SWS q̂(t+Δt) = f(q̂_f(t), u_f),
//!    SWH = f(SWH, u_d); MWU is not propagated.
//! 6. at every whole minute, ε_d (eq. 8) of SWS, SWH and MWU against the truth (SWS before the
//!    next fusion: the system's prediction, which is what it outputs).
//!
//! Waypoints use d^m between the simulated perimeter q̂ and the measured perimeter q_m, which is
//! the MWU ring (the UAVs' accumulated perimeter measurements, paper IV-B).
//!
//! Replan storms are avoided: a UAV whose new plan ends where it already is holds position and
//! triggers a replan only after `hold_replan_min` (30 s); at most one replan per step.

pub mod closed_loop;
pub mod fires;
pub mod frame;
pub mod landscape;
pub mod swe;

pub use closed_loop::{Mission, Recorder};
pub use frame::{Frame, UavView};

use crate::error::Result;
use crate::fire::Snapshot;
use crate::math::Point;
use crate::scenario::Scenario;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// Historical data scenario: A, B, C of Table I, and D (a spatially varying error).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, clap::ValueEnum)]
pub enum Historical {
    /// The truth ×0.6.
    #[value(name = "A", alias = "a")]
    A,
    /// The truth ×1.05.
    #[value(name = "B", alias = "b")]
    B,
    /// The truth ×1.4.
    #[value(name = "C", alias = "c")]
    C,
    /// Not in the paper: a spatially varying error (R, U × log-normal smooth random factors,
    /// θ + a smooth random offset; `[historical] d_*` of the scenario).
    #[value(name = "D", alias = "d")]
    D,
}

impl Historical {
    /// `A`, `B`, `C` or `D` (either case), as the command line takes it.
    pub fn parse(s: &str) -> Option<Self> {
        <Self as clap::ValueEnum>::from_str(s, false).ok()
    }
    pub fn letter(self) -> &'static str {
        match self {
            Self::A => "A",
            Self::B => "B",
            Self::C => "C",
            Self::D => "D",
        }
    }
}

/// The estimates a monitoring run compares with the truth (the paper's Fig. 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Estimator {
    /// The system: the model stepped from the fused perimeter on the fused fields.
    Sws,
    /// The model on the historical fields only.
    Swh,
    /// The UAVs' own picture: the ignition ring updated only by what they see.
    Mwu,
}

impl Estimator {
    /// In the order of the per-estimator arrays ([`MinuteRecord::smd_m`] etc.) and of the files.
    pub const ALL: [Estimator; 3] = [Estimator::Sws, Estimator::Swh, Estimator::Mwu];

    /// Index into per-estimator arrays.
    pub fn index(self) -> usize {
        self as usize
    }
    /// `SWS`, `SWH`, `MWU` (summaries, figures, report).
    pub fn label(self) -> &'static str {
        match self {
            Self::Sws => "SWS",
            Self::Swh => "SWH",
            Self::Mwu => "MWU",
        }
    }
    /// `sws`, `swh`, `mwu` (perimeter roles, column prefixes).
    pub fn role(self) -> &'static str {
        match self {
            Self::Sws => "sws",
            Self::Swh => "swh",
            Self::Mwu => "mwu",
        }
    }
}

/// Which planner steers the UAVs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, clap::ValueEnum)]
pub enum PlannerKind {
    /// The paper's Algorithm 1 (waypoints, partition, Dijkstra).
    Paper,
    /// Casbeer et al. 2006: UAVs split and circulate the perimeter in opposite directions.
    Circulate,
    /// Circulation steered by the assimilating ensemble's front-position spread: the UAVs
    /// circulate as `circulate` does and cut across the stretches of front the ensemble is sure
    /// of, to the next one it is not (the UAVs go where the forecast is least sure); runs an
    /// ensemble even when the UAVs plan on SWS.
    Uncertainty,
    /// Algorithm 1's partition and Dijkstra, with waypoints weighted by the assimilating
    /// ensemble's front-position spread instead of d^m; runs an ensemble even when the UAVs plan
    /// on SWS.
    UncertaintyWaypoints,
}

impl PlannerKind {
    /// Does the planner fly Algorithm 1's waypoints (replanning on arrival)?
    pub fn uses_waypoints(self) -> bool {
        matches!(self, Self::Paper | Self::UncertaintyWaypoints)
    }
    /// Does the planner need the ensemble's spread (an ensemble even with `--estimator sws`)?
    pub fn needs_spread(self) -> bool {
        matches!(self, Self::Uncertainty | Self::UncertaintyWaypoints)
    }
    /// `paper`, `circulate`, `uncertainty` or `uncertainty-waypoints`, as the command line takes it.
    pub fn parse(s: &str) -> Option<Self> {
        <Self as clap::ValueEnum>::from_str(s, false).ok()
    }
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Circulate => "circulate",
            Self::Uncertainty => "uncertainty",
            Self::UncertaintyWaypoints => "uncertainty-waypoints",
        }
    }
}

/// One monitoring run's configuration.
#[derive(Debug, Clone)]
pub struct MonitorConfig {
    pub scenario: Scenario,
    pub uavs: usize,
    pub historical: Historical,
    pub seed: u64,
    pub minutes: f64,
    pub planner: PlannerKind,
    /// The assimilating ensemble (SWE), when the run has one: the UAVs then plan on SWE.
    pub ensemble: Option<swe::SweConfig>,
    /// A landscape to run on (`monitor --landscape`) instead of the scenario's fields; the
    /// scenario then gives the loop's frame (domain, ignition, depot: metres from the
    /// landscape's south-west corner), the time step and the UAVs.
    pub landscape: Option<std::sync::Arc<landscape::LandscapeSetup>>,
}

/// Per simulated minute.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MinuteRecord {
    pub t_min: f64,
    pub eps_sws_m: f64,
    pub eps_swh_m: f64,
    pub eps_mwu_m: f64,
    pub true_perimeter_m: f64,
    /// Length-weighted mean of the same distances, m.
    pub lw_sws_m: f64,
    pub lw_swh_m: f64,
    pub lw_mwu_m: f64,
    /// Burned areas, m².
    pub true_area_m2: f64,
    pub sws_area_m2: f64,
    pub swh_area_m2: f64,
    pub mwu_area_m2: f64,
    /// Symmetric mean distance, Hausdorff distance (m) and Sørensen index of burned areas of SWS,
    /// SWH, MWU against the truth (NaN when not computed: `run_monitor` skips them to save time).
    pub smd_m: [f64; 3],
    pub hausdorff_m: [f64; 3],
    pub sorensen: [f64; 3],
    pub jaccard: [f64; 3],
    /// How many UAVs are airborne.
    pub airborne: usize,
    /// SWE's scores, when the run has an assimilating ensemble.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swe: Option<swe::SweMinute>,
}

/// What a monitoring run produced (the records a study keeps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonitorOutcome {
    pub e_sws_m: f64,
    pub e_swh_m: f64,
    pub e_mwu_m: f64,
    pub minutes: Vec<MinuteRecord>,
    pub wall_s: f64,
    /// Length-weighted E_d of SWS, SWH, MWU, m.
    pub e_sws_lw_m: f64,
    pub e_swh_lw_m: f64,
    pub e_mwu_lw_m: f64,
    /// Number of Algorithm 1 replans.
    pub replans: usize,
    /// Times a UAV of the `uncertainty` planner cut across a sure stretch of front.
    pub shortcuts: usize,
    /// SWE over the run, when it had an assimilating ensemble.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swe: Option<swe::SweSummary>,
}

/// What to keep beyond the outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct DetailOptions {
    /// Keep a [`Frame`] every this many minutes (≤ 0: none).
    pub frame_every_min: f64,
    /// Ground track kept in each frame: the last this many minutes.
    pub track_tail_min: f64,
    /// Keep UAV rows every step and perimeter snapshots.
    pub rows_and_snapshots: bool,
    /// Compute SMD, Hausdorff and Sørensen every minute.
    pub extras: bool,
    /// Keep the loop's state ([`LoopState`]) at these times too, min: whole minutes before the
    /// end, ascending (`monitor --state-at`; the end's state is always kept).
    pub state_at_min: Vec<f64>,
}

impl DetailOptions {
    /// What the study needs: the outcome only.
    pub fn outcome_only() -> Self {
        Self {
            frame_every_min: 0.0,
            track_tail_min: 0.0,
            rows_and_snapshots: false,
            extras: false,
            state_at_min: Vec::new(),
        }
    }
    /// What `firefront monitor` writes.
    pub fn full() -> Self {
        Self {
            frame_every_min: 1.0,
            track_tail_min: 10.0,
            rows_and_snapshots: true,
            extras: true,
            state_at_min: Vec::new(),
        }
    }
}

/// A UAV's state at one time (`uavs.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavRow {
    pub t_min: f64,
    pub uav: usize,
    pub x_m: f64,
    pub y_m: f64,
    pub z_m: f64,
    pub fov_side_m: f64,
}

/// Everything a monitoring run produced.
#[derive(Debug, Clone)]
pub struct MonitorDetail {
    pub outcome: MonitorOutcome,
    /// Perimeter snapshots (roles true, sws, swh, mwu) at t = 0, every `snapshot_every_min`,
    /// and at the end.
    pub snapshots: Vec<Snapshot>,
    pub uav_rows: Vec<UavRow>,
    pub frames: Vec<Frame>,
    /// Full ground tracks of the UAVs (x, y, z every step once deployed).
    pub tracks: Vec<Vec<Point3<f64>>>,
    /// The loop's state at the end: what `state.json` holds.
    pub final_state: LoopState,
    /// The states kept before the end (`DetailOptions::state_at_min`), in time order.
    pub states: Vec<LoopState>,
    /// A notice of the ensemble's backend choice (auto fell back to the CPU).
    pub notice: Option<String>,
}

/// What a forecast continues from at one time of the loop: the truth, SWS with its fused
/// fields and, with an ensemble, SWE's carried P50 and every member's ring and parameters.
#[derive(Debug, Clone)]
pub struct LoopState {
    pub t_min: f64,
    pub truth: Vec<Point>,
    pub sws: Vec<Point>,
    /// In a loop of several fires, the true and SWS fires beyond the first (`truth`, `sws`);
    /// empty for one fire.
    pub more_true_fires: Vec<Vec<Point>>,
    pub more_sws_fires: Vec<Vec<Point>>,
    /// SWE's carried P50 and the members' rings (empty without an ensemble).
    pub swe: Vec<Point>,
    pub members: Vec<Vec<Point>>,
    /// The members' parameters (with `members`, what `forecast --from-monitor` continues from).
    pub parameters: Option<crate::assimilation::parameters::MemberParameters>,
    /// On a landscape: the members' (dead, live) moisture factors.
    pub moisture_factors: Option<Vec<(f64, f64)>>,
    /// On a landscape with fuel swaps: each member's (mapped, burned) fuel codes.
    pub fuel_choices: Option<Vec<Vec<(u16, u16)>>>,
    /// Where the members learn those choices: their latent values and each model's order.
    pub fuel_latents: Option<crate::ensemble::fuel_swap::LatentChoices>,
    /// The shifts SWE's test found up to now (empty without an ensemble).
    pub shifts: Vec<crate::assimilation::turns::Shift>,
    /// SWS's fused fields (historical, overwritten where the UAVs measured).
    pub fused: crate::fusion::FusedInputs,
}

impl LoopState {
    /// Vertices its rings hold (what keeping it costs the memory budget).
    pub fn vertex_count(&self) -> usize {
        let more = self.more_true_fires.iter().chain(&self.more_sws_fires).map(Vec::len).sum::<usize>();
        self.truth.len() + self.sws.len() + more + self.swe.len() + self.members.iter().map(Vec::len).sum::<usize>()
    }

    /// Move its rings by `by` (the fused fields stay where their grids say; the destructuring
    /// names every field, so a ring added later cannot be left behind).
    fn shift(&mut self, by: Point) {
        let LoopState {
            t_min: _,
            truth,
            sws,
            more_true_fires,
            more_sws_fires,
            swe,
            members,
            parameters: _,
            moisture_factors: _,
            fuel_choices: _,
            fuel_latents: _,
            shifts: _,
            fused: _,
        } = self;
        let v = by.coords;
        let more = more_true_fires.iter_mut().chain(more_sws_fires.iter_mut());
        for r in [truth, sws, swe].into_iter().chain(members.iter_mut()).chain(more) {
            r.iter_mut().for_each(|q| *q += v);
        }
    }
}

impl MonitorDetail {
    /// Move every kept position by `by` (the loop's frame to a landscape's CRS). The fused
    /// fields stay in the loop's frame (their grids say where they lie).
    pub fn shift(&mut self, by: Point) {
        let v = by.coords;
        let ring = |r: &mut Vec<Point>| r.iter_mut().for_each(|q| *q += v);
        for s in &mut self.snapshots {
            ring(&mut s.ring);
        }
        for r in &mut self.uav_rows {
            r.x_m += by.x;
            r.y_m += by.y;
        }
        for f in &mut self.frames {
            f.shift(by);
        }
        for t in &mut self.tracks {
            for q in t.iter_mut() {
                q.x += by.x;
                q.y += by.y;
            }
        }
        self.final_state.shift(by);
        for st in &mut self.states {
            st.shift(by);
        }
    }
}

/// Run one monitoring simulation without writing files.
pub fn run_monitor(cfg: &MonitorConfig) -> Result<MonitorOutcome> {
    Ok(run_monitor_detailed(cfg, &DetailOptions::outcome_only())?.outcome)
}

/// Run one monitoring simulation and keep what `opts` asks for.
pub fn run_monitor_detailed(cfg: &MonitorConfig, opts: &DetailOptions) -> Result<MonitorDetail> {
    let start = std::time::Instant::now();
    let mut mission = Mission::new(cfg, opts)?;
    mission.check_growth()?;
    while !mission.done() {
        mission.step();
        mission.check_growth()?;
    }
    Ok(mission.finish(start.elapsed().as_secs_f64()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg(uavs: usize, minutes: f64) -> MonitorConfig {
        MonitorConfig {
            scenario: Scenario::paper(),
            uavs,
            historical: Historical::A,
            seed: 1,
            minutes,
            planner: PlannerKind::Paper,
            ensemble: None,
            landscape: None,
        }
    }

    #[test]
    fn uavs_deploy_on_the_text_schedule_and_reach_the_fire() {
        let d = run_monitor_detailed(&cfg(3, 15.0), &DetailOptions::full()).unwrap();
        // UAV 0 leaves at 2 min, UAV 2 at 4 min
        let first_move =
            |j: usize| d.uav_rows.iter().filter(|r| r.uav == j).find(|r| r.z_m > 0.0).map(|r| r.t_min).unwrap();
        assert!((first_move(0) - (2.0 + 5.0 / 60.0)).abs() < 1e-9);
        assert!((first_move(2) - (4.0 + 5.0 / 60.0)).abs() < 1e-9);
        assert!(d.outcome.replans >= 1);
        assert_eq!(d.outcome.minutes.len(), 15);
        assert_eq!(d.frames.len(), 16);
    }
}
