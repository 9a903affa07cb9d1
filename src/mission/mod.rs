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

pub mod frame;

pub use frame::{Frame, UavView};

use crate::error::Result;
use crate::field::FireInputs;
use crate::fire::simulate::step_count;
use crate::fire::Snapshot;
use crate::fire::{Front, StepParams};
use crate::fusion::field::FieldFusionParams;
use crate::fusion::{fuse_perimeter, FusedInputs, Sighting};
use crate::geometry::SegmentIndex;
use crate::math::{pt, Point};
use crate::metrics::{eps_d_indexed, score_indexed};
use crate::planning::circulate::{self, CirculateParams};
use crate::planning::guidance::{velocity_toward, Follower};
use crate::planning::plan_all;
use crate::planning::waypoints::{self, altitude_m, nearest_point_on_ring};
use crate::scenario::Scenario;
use crate::uav::{gauss, Camera, SensorNoise, Uav};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Historical data scenario of Table I.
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
}

impl Historical {
    /// `A`, `B` or `C` (either case), as the command line takes it.
    pub fn parse(s: &str) -> Option<Self> {
        <Self as clap::ValueEnum>::from_str(s, false).ok()
    }
    pub fn letter(self) -> &'static str {
        match self {
            Self::A => "A",
            Self::B => "B",
            Self::C => "C",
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
}

impl PlannerKind {
    /// `paper` or `circulate`, as the command line takes it.
    pub fn parse(s: &str) -> Option<Self> {
        <Self as clap::ValueEnum>::from_str(s, false).ok()
    }
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Circulate => "circulate",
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
}

/// What to keep beyond the outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetailOptions {
    /// Keep a [`Frame`] every this many minutes (≤ 0: none).
    pub frame_every_min: f64,
    /// Ground track kept in each frame: the last this many minutes.
    pub track_tail_min: f64,
    /// Keep UAV rows every step and perimeter snapshots.
    pub rows_and_snapshots: bool,
    /// Compute SMD, Hausdorff and Sørensen every minute.
    pub extras: bool,
}

impl DetailOptions {
    /// What the study needs: the outcome only.
    pub fn outcome_only() -> Self {
        Self { frame_every_min: 0.0, track_tail_min: 0.0, rows_and_snapshots: false, extras: false }
    }
    /// What `firefront monitor` writes.
    pub fn full() -> Self {
        Self { frame_every_min: 1.0, track_tail_min: 10.0, rows_and_snapshots: true, extras: true }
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
    pub final_t_min: f64,
    pub final_truth: Vec<Point>,
    pub final_sws: Vec<Point>,
}

#[derive(Debug, Clone, PartialEq)]
enum Phase {
    Depot,
    Transit,
    Track { follower: Follower, hold: bool },
}

/// Run one monitoring simulation without writing files.
pub fn run_monitor(cfg: &MonitorConfig) -> Result<MonitorOutcome> {
    Ok(run_monitor_detailed(cfg, &DetailOptions::outcome_only())?.outcome)
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 {
        0.0
    } else {
        s / n as f64
    }
}

/// Run one monitoring simulation and keep what `opts` asks for.
pub fn run_monitor_detailed(cfg: &MonitorConfig, opts: &DetailOptions) -> Result<MonitorDetail> {
    let start = std::time::Instant::now();
    // the fields must cover the whole run (wind periods are drawn up to the scenario's duration;
    // a longer run only appends periods, so the earlier ones are the same)
    let mut scenario = cfg.scenario.clone();
    scenario.time.duration_min = scenario.time.duration_min.max(cfg.minutes);
    let s = &scenario;
    let p: StepParams = s.step_params();
    let dt_s = p.dt_s;
    let truth_in = s.true_inputs(cfg.seed)?;
    let factor = s.historical.factor(cfg.historical.letter()).unwrap_or(1.0);
    let hist_in = truth_in.scaled(factor);
    let u = &s.uavs;
    let cam = Camera::from_mm(u.sensor_size_mm, u.focal_length_mm);
    let noise = SensorNoise::from_cfg(u);
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x005E_ED0F_0AF5_u64);
    let mut fused = FusedInputs::new(
        &hist_in,
        s.domain.size_m,
        FieldFusionParams { wind_sense_radius_m: u.wind_sense_radius_m, ..FieldFusionParams::default() },
    );
    let ignition = s.ignition_ring();
    let mut truth = Front::new(ignition.clone(), 0.0);
    let mut sws = Front::new(ignition.clone(), 0.0);
    let mut swh = Front::new(ignition.clone(), 0.0);
    let mut mwu: Vec<Point> = truth.ring.clone();
    let mut uavs: Vec<Uav> = (0..cfg.uavs).map(|j| Uav::at_depot(j, u)).collect();
    let mut phases: Vec<Phase> = vec![Phase::Depot; cfg.uavs];
    let v_ref = u.speed_m_per_s;
    let eps_m = v_ref * dt_s;
    let (z_min, z_max) = (u.altitude_min_m, u.altitude_max_m.max(u.altitude_min_m));
    let circ = CirculateParams::default();
    let z_circulate = altitude_m(circ.offset_m, u.scaling, cam.tan_half_fov, z_min, z_max);
    let steps = step_count(cfg.minutes, dt_s);
    let per_min = step_count(1.0, dt_s).max(1);
    let snap_every = step_count(s.time.snapshot_every_min, dt_s).max(1);
    let frame_every = if opts.frame_every_min > 0.0 { step_count(opts.frame_every_min, dt_s).max(1) } else { 0 };
    let tail_steps = step_count(opts.track_tail_min, dt_s);
    let hold_steps = step_count(0.5, dt_s).max(1);

    let mut minutes: Vec<MinuteRecord> = Vec::new();
    let mut snapshots: Vec<Snapshot> = Vec::new();
    let mut uav_rows: Vec<UavRow> = Vec::new();
    let mut frames: Vec<Frame> = Vec::new();
    let mut tracks: Vec<Vec<Point3<f64>>> = vec![Vec::new(); cfg.uavs];
    let mut replans = 0usize;
    let mut last_replan_step: Option<usize> = None;

    let t_of = |k: usize| k as f64 * dt_s / 60.0;
    let keep = |k: usize,
                truth: &Front,
                sws: &Front,
                swh: &Front,
                mwu: &[Point],
                uavs: &[Uav],
                tracks: &[Vec<Point3<f64>>],
                snapshots: &mut Vec<Snapshot>,
                uav_rows: &mut Vec<UavRow>,
                frames: &mut Vec<Frame>| {
        let t = t_of(k);
        if opts.rows_and_snapshots {
            for uav in uavs {
                uav_rows.push(UavRow {
                    t_min: t,
                    uav: uav.id,
                    x_m: uav.pos.x,
                    y_m: uav.pos.y,
                    z_m: uav.pos.z,
                    fov_side_m: cam.fov_side_m(uav.pos.z),
                });
            }
            if k.is_multiple_of(snap_every) || k == steps {
                for (role, ring) in
                    [("true", &truth.ring[..]), ("sws", &sws.ring[..]), ("swh", &swh.ring[..]), ("mwu", mwu)]
                {
                    snapshots.push(Snapshot { t_min: t, role: role.to_string(), ring: ring.to_vec() });
                }
            }
        }
        if frame_every > 0 && (k.is_multiple_of(frame_every) || k == steps) {
            let views = uavs
                .iter()
                .zip(tracks)
                .map(|(uav, tr)| {
                    let from = tr.len().saturating_sub(tail_steps + 1);
                    UavView {
                        x_m: uav.pos.x,
                        y_m: uav.pos.y,
                        z_m: uav.pos.z,
                        fov_side_m: cam.fov_side_m(uav.pos.z),
                        track: tr[from..].iter().map(|q| pt(q.x, q.y)).collect(),
                    }
                })
                .collect();
            frames.push(Frame {
                t_min: t,
                truth: truth.ring.clone(),
                sws: sws.ring.clone(),
                swh: swh.ring.clone(),
                mwu: mwu.to_vec(),
                uavs: views,
            });
        }
    };
    keep(0, &truth, &sws, &swh, &mwu, &uavs, &tracks, &mut snapshots, &mut uav_rows, &mut frames);

    for k in 0..steps {
        let t = t_of(k);
        // 1. deployment
        for (uav, ph) in uavs.iter().zip(phases.iter_mut()) {
            if *ph == Phase::Depot && uav.deployed(t) {
                *ph = Phase::Transit;
            }
        }
        // 2. sensing
        let mut sightings: Vec<Sighting> = Vec::new();
        for (uav, ph) in uavs.iter().zip(&phases) {
            if *ph == Phase::Depot || uav.pos.z <= 0.0 {
                continue;
            }
            let fov = uav.fov(&cam);
            let mut sg = Sighting::new(&truth.ring, fov);
            if noise.position_m > 0.0 {
                for q in sg.burned.iter_mut() {
                    // vertices on the square's edges stay there; the ones inside move
                    let inner = (q.x - fov.center.x).abs() < fov.half_side_m - 1e-9
                        && (q.y - fov.center.y).abs() < fov.half_side_m - 1e-9;
                    if inner {
                        q.x += gauss(&mut rng, noise.position_m);
                        q.y += gauss(&mut rng, noise.position_m);
                    }
                }
            }
            sightings.push(sg);
            let ros_field = &truth_in.ros_m_per_min;
            let rel = noise.ros_rel;
            let rng_ref = &mut rng;
            fused.record_ros(&fov, t, |x, y| {
                let r = ros_field.value(x, y, t);
                (r * (1.0 + gauss(rng_ref, rel))).max(0.0)
            });
            let (x, y) = (uav.pos.x, uav.pos.y);
            let ws = truth_in.wind_speed_m_per_s.value(x, y, t) + gauss(&mut rng, noise.wind_speed_m_per_s);
            let wd = truth_in.wind_toward_rad.value(x, y, t) + gauss(&mut rng, noise.wind_dir_rad);
            fused.record_wind(x, y, t, ws.max(0.0), wd);
        }
        // 3. perimeter fusion
        if !sightings.is_empty() {
            if let Some(r) = fuse_perimeter(&sws.ring, &sightings) {
                sws.ring = r;
            }
            if let Some(r) = fuse_perimeter(&mwu, &sightings) {
                mwu = r;
            }
        }
        // 4. planning and guidance
        let mut replan = false;
        for (uav, ph) in uavs.iter().zip(phases.iter_mut()) {
            match ph {
                Phase::Transit => {
                    if let Some(q) = nearest_point_on_ring(&sws.ring, uav.xy()) {
                        if (q - uav.xy()).norm() <= eps_m {
                            *ph = Phase::Track { follower: Follower::default(), hold: false };
                            replan = true;
                        }
                    }
                }
                Phase::Track { follower, hold } => {
                    if cfg.planner == PlannerKind::Paper && follower.done(&uav.pos, eps_m) {
                        let waited = last_replan_step.is_none_or(|r| k >= r + hold_steps);
                        if !*hold || waited {
                            replan = true;
                        }
                    }
                }
                Phase::Depot => {}
            }
        }
        if replan && cfg.planner == PlannerKind::Paper {
            let wps = waypoints::generate(&sws.ring, &mwu, u.scaling, cam.tan_half_fov, z_min, z_max);
            let tracking: Vec<usize> = (0..uavs.len()).filter(|&j| matches!(phases[j], Phase::Track { .. })).collect();
            let positions: Vec<Point3<f64>> = tracking.iter().map(|&j| uavs[j].pos).collect();
            let plans = plan_all(&wps, &positions);
            for (&j, plan) in tracking.iter().zip(plans) {
                let follower = Follower::new(plan.waypoints);
                let hold = follower.done(&uavs[j].pos, eps_m);
                phases[j] = Phase::Track { follower, hold };
            }
            replans += 1;
            last_replan_step = Some(k);
        }
        for (j, (uav, ph)) in uavs.iter_mut().zip(phases.iter_mut()).enumerate() {
            let v = match ph {
                Phase::Depot => Vector3::zeros(),
                Phase::Transit => match nearest_point_on_ring(&sws.ring, uav.xy()) {
                    Some(q) => velocity_toward(&uav.pos, &Point3::new(q.x, q.y, z_max), v_ref),
                    None => Vector3::zeros(),
                },
                Phase::Track { follower, .. } => match cfg.planner {
                    PlannerKind::Paper => follower.command(&uav.pos, v_ref, eps_m),
                    PlannerKind::Circulate => {
                        match circulate::carrot(&sws.ring, uav.xy(), circulate::counter_clockwise(j), &circ) {
                            Some(c) => velocity_toward(&uav.pos, &Point3::new(c.x, c.y, z_circulate), v_ref),
                            None => Vector3::zeros(),
                        }
                    }
                },
            };
            uav.advance(v, dt_s);
            if *ph != Phase::Depot {
                tracks[j].push(uav.pos);
            }
        }
        // 5. propagation (eq. 9)
        truth.step(&truth_in, &p);
        {
            let fused_in: FireInputs = fused.inputs();
            sws.step(&fused_in, &p);
        }
        swh.step(&hist_in, &p);
        let t1 = t_of(k + 1);
        truth.t_min = t1;
        sws.t_min = t1;
        swh.t_min = t1;
        // 6. metrics
        if (k + 1).is_multiple_of(per_min) || (k + 1 == steps && minutes.is_empty()) {
            let index = SegmentIndex::from_ring(&truth.ring);
            let e = [eps_d_indexed(&sws.ring, &index), eps_d_indexed(&swh.ring, &index), eps_d_indexed(&mwu, &index)];
            let mut rec = MinuteRecord {
                t_min: t1,
                eps_sws_m: e[0].eps_d_m,
                eps_swh_m: e[1].eps_d_m,
                eps_mwu_m: e[2].eps_d_m,
                true_perimeter_m: truth.perimeter_m(),
                lw_sws_m: e[0].length_weighted_m,
                lw_swh_m: e[1].length_weighted_m,
                lw_mwu_m: e[2].length_weighted_m,
                true_area_m2: truth.area_m2(),
                sws_area_m2: sws.area_m2(),
                swh_area_m2: swh.area_m2(),
                mwu_area_m2: crate::geometry::area(&mwu),
                smd_m: [f64::NAN; 3],
                hausdorff_m: [f64::NAN; 3],
                sorensen: [f64::NAN; 3],
                jaccard: [f64::NAN; 3],
                airborne: phases.iter().filter(|ph| **ph != Phase::Depot).count(),
            };
            if opts.extras {
                for (i, est) in [&sws.ring[..], &swh.ring[..], &mwu[..]].into_iter().enumerate() {
                    let sc = score_indexed(est, &truth.ring, &index);
                    rec.smd_m[i] = sc.smd_m;
                    rec.hausdorff_m[i] = sc.hausdorff_m;
                    rec.sorensen[i] = sc.area.sorensen;
                    rec.jaccard[i] = sc.area.jaccard;
                }
            }
            minutes.push(rec);
        }
        keep(k + 1, &truth, &sws, &swh, &mwu, &uavs, &tracks, &mut snapshots, &mut uav_rows, &mut frames);
    }

    let outcome = MonitorOutcome {
        e_sws_m: mean(minutes.iter().map(|m| m.eps_sws_m)),
        e_swh_m: mean(minutes.iter().map(|m| m.eps_swh_m)),
        e_mwu_m: mean(minutes.iter().map(|m| m.eps_mwu_m)),
        e_sws_lw_m: mean(minutes.iter().map(|m| m.lw_sws_m)),
        e_swh_lw_m: mean(minutes.iter().map(|m| m.lw_swh_m)),
        e_mwu_lw_m: mean(minutes.iter().map(|m| m.lw_mwu_m)),
        minutes,
        wall_s: start.elapsed().as_secs_f64(),
        replans,
    };
    Ok(MonitorDetail {
        outcome,
        snapshots,
        uav_rows,
        frames,
        tracks,
        final_t_min: t_of(steps),
        final_truth: truth.ring,
        final_sws: sws.ring,
    })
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
