//! The closed loop as a state machine: [`Mission::step`] reads sense → fuse → plan → fly →
//! propagate → score, and a [`Recorder`] keeps the detailed outputs (UAV rows, perimeter
//! snapshots, frames) that `firefront monitor` writes and a study does not need.
//!
//! The order of the random draws (sensor noise, UAV by UAV) is part of the results: a
//! reordering changes every noisy run, so each phase keeps the order of the paper's loop.

use crate::error::Result;
use crate::field::FireInputs;
use crate::fire::simulate::step_count;
use crate::fire::{Snapshot, StepParams};
use crate::fusion::field::FieldFusionParams;
use crate::fusion::{fuse_fires, FusedInputs, Sighting};
use crate::geometry::nearest_point_on_fires;
use crate::geometry::SegmentIndex;
use crate::math::{pt, Point};
use crate::metrics::{eps_d_indexed, eps_d_of_fires, score_of_fires};
use crate::mission::fires::LoopFires;
use crate::mission::frame::MoreFires;
use crate::mission::landscape::{self, LandModels};
use crate::mission::swe::{FrontBand, InstrumentNoise, Swe, SweMinute, UavMeasurement};
use crate::mission::{
    DetailOptions, Estimator, Frame, LoopState, MinuteRecord, MonitorConfig, MonitorDetail, MonitorOutcome,
    PlannerKind, UavRow, UavView,
};
use crate::planning::circulate::{self, CirculateParams};
use crate::planning::guidance::{velocity_toward, Follower};
use crate::planning::plan_all_fires;
use crate::planning::steer::{self, SteerParams};
use crate::planning::waypoints::{self, altitude_m};
use crate::scenario::Scenario;
use crate::uav::{gauss, Camera, SensorNoise, Uav};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Where a UAV is in its mission.
#[derive(Debug, Clone, PartialEq)]
enum Phase {
    Depot,
    Transit,
    Track { follower: Follower, hold: bool },
}

/// What the UAVs' flight depends on, fixed for the run.
struct FlightRules {
    planner: PlannerKind,
    v_ref_m_per_s: f64,
    /// Waypoint switching distance ε = V_ref·Δt, m.
    eps_m: f64,
    z_min_m: f64,
    z_max_m: f64,
    circulate: CirculateParams,
    z_circulate_m: f64,
    steer: SteerParams,
    /// Steps a holding UAV waits before it may trigger a replan (30 s).
    hold_steps: usize,
}

/// The state of one monitoring run between steps.
pub struct Mission<'a> {
    scenario: Scenario,
    p: StepParams,
    truth_in: FireInputs,
    hist_in: FireInputs,
    fused: FusedInputs,
    cam: Camera,
    noise: SensorNoise,
    rng: ChaCha8Rng,
    rules: FlightRules,
    /// The true fires, SWS and SWH (one ring per fire; one fire but for an ignition file of
    /// several), and what the UAVs alone have seen (MWU).
    truth: LoopFires,
    sws: LoopFires,
    swh: LoopFires,
    mwu: Vec<Vec<Point>>,
    /// The assimilating ensemble, when the run has one (the UAVs then plan on it).
    swe: Option<Swe>,
    /// Steps between the ensemble's analyses.
    swe_every: usize,
    uavs: Vec<Uav>,
    phases: Vec<Phase>,
    /// The `uncertainty` planner: each UAV's shortcut target, while it cuts across.
    shortcuts: Vec<Option<Point>>,
    shortcuts_taken: usize,
    /// The `circulate` planner on several fires: the fire each UAV follows.
    circling: circulate::FireRounds,
    /// The `uncertainty` planner: the planning ring and the ensemble's spread on each of its
    /// segments, refreshed at every estimate (each whole minute) from the offsets it measured.
    spread_on_ring: Option<(Vec<Point>, Vec<f64>)>,
    /// Steps of the whole run, steps per minute.
    steps: usize,
    per_min: usize,
    /// Steps done.
    k: usize,
    replans: usize,
    last_replan_step: Option<usize>,
    minutes: Vec<MinuteRecord>,
    extras: bool,
    recorder: Recorder,
    /// Most vertices the rings and what the recorder keeps may hold: the memory budget at the
    /// start over [`RING_VERTEX_BYTES`].
    max_vertices: f64,
    budget: (u64, String),
    /// A run-time failure of the ensemble's backend, reported by the next growth check.
    failure: Option<crate::error::Error>,
    /// On a landscape: the models of the truth, SWS, SWH and the carried SWE.
    land: Option<LandModels<'a>>,
    /// The step count at which the ensemble's last estimate (and its band) was made.
    estimated_at_k: Option<usize>,
    /// The steps after which the loop's state is kept (`DetailOptions::state_at_min`), and the
    /// states kept so far.
    state_at_steps: Vec<usize>,
    states: Vec<LoopState>,
}

/// Memory a ring vertex costs while the loop runs, B: the point (16 B) and the step's working
/// copies of it (clipping, rediscretisation, the segment index, the fusion booleans), counted
/// generously, so that a run refuses to grow well before it could exhaust the budget.
pub const RING_VERTEX_BYTES: f64 = 256.0;

impl<'a> Mission<'a> {
    /// Set up the run at t = 0 (fields drawn, UAVs at the depot, the fires at ignition).
    pub fn new(cfg: &'a MonitorConfig, opts: &DetailOptions) -> Result<Self> {
        // the fields must cover the whole run (wind periods are drawn up to the scenario's
        // duration; a longer run only appends periods, so the earlier ones are the same)
        let mut scenario = cfg.scenario.clone();
        scenario.time.duration_min = scenario.time.duration_min.max(cfg.minutes);
        let s = &scenario;
        let p: StepParams = s.step_params();
        let dt_s = p.dt_s;
        let setup = cfg.landscape.as_deref();
        let (truth_in, hist_in) = match setup {
            None => {
                let truth_in = s.true_inputs(cfg.seed)?;
                let hist_in = s.historical_inputs(&truth_in, cfg.historical, cfg.seed, s.time.duration_min);
                (truth_in, hist_in)
            }
            Some(l) => {
                let factor = s.historical.factor(cfg.historical.letter());
                let d = s.historical.varying_error();
                let truth_in = l.true_inputs(cfg.seed, s.time.duration_min);
                let hist_in = l.historical_inputs(&truth_in, cfg.historical, factor, cfg.seed, s.time.duration_min, &d);
                (truth_in, hist_in)
            }
        };
        let u = &s.uavs;
        let cam = Camera::from_mm(u.sensor_size_mm, u.focal_length_mm);
        let fused = FusedInputs::new(
            &hist_in,
            s.domain.size_m,
            FieldFusionParams { wind_sense_radius_m: u.wind_sense_radius_m, ..FieldFusionParams::default() },
        );
        // (a landscape's ignition polygon, else the scenario's circle)
        let ignition = setup.and_then(|l| l.ignition_ring.clone()).unwrap_or_else(|| s.ignition_ring());
        let mut fires = vec![ignition.clone()];
        fires.extend(setup.map_or(&[][..], |l| &l.more_fires[..]).iter().cloned());
        if fires.len() > 1 && cfg.ensemble.is_some() {
            return Err(crate::error::Error::usage(
                "--estimator",
                format!(
                    "the ensemble (SWE) follows one fire, and the ignition gives {} separate fires; run them \
                     with --estimator sws, or one fire at a time",
                    fires.len()
                ),
            ));
        }
        let truth = LoopFires::new(fires, 0.0);
        let (z_min_m, z_max_m) = (u.altitude_min_m, u.altitude_max_m.max(u.altitude_min_m));
        let circ = CirculateParams::default();
        let rules = FlightRules {
            planner: cfg.planner,
            v_ref_m_per_s: u.speed_m_per_s,
            eps_m: u.speed_m_per_s * dt_s,
            z_min_m,
            z_max_m,
            z_circulate_m: altitude_m(circ.offset_m, u.scaling, cam.tan_half_fov, z_min_m, z_max_m),
            circulate: circ,
            steer: SteerParams::default(),
            hold_steps: step_count(0.5, dt_s).max(1),
        };
        let steps = step_count(cfg.minutes, dt_s);
        let recorder = Recorder::new(opts, s.time.snapshot_every_min, dt_s, steps, cfg.uavs);
        let budget = crate::budget::budget();
        let mut swe = match &cfg.ensemble {
            Some(e) => Some(Swe::new(e, &hist_in, &ignition, p, 0.0, cfg.seed, setup)?),
            None => None,
        };
        // the band is drawn and written, never scored: only a run that keeps detail needs it
        if let Some(s) = swe.as_mut() {
            s.keep_band(opts.rows_and_snapshots || opts.frame_every_min > 0.0);
        }
        let swe_every = swe.as_ref().map_or(1, Swe::analysis_every_steps);
        let land = setup.map(|l| LandModels::new(l, p.rediscretise, cfg.seed));
        // (a time past the end keeps nothing: the end's state is the final one)
        let state_at_steps = opts.state_at_min.iter().map(|&t| step_count(t, dt_s)).filter(|&k| k < steps).collect();
        let mut m = Mission {
            state_at_steps,
            states: Vec::new(),
            estimated_at_k: None,
            land,
            swe,
            swe_every,
            failure: None,
            max_vertices: budget.0 as f64 / RING_VERTEX_BYTES,
            budget,
            noise: SensorNoise::from_cfg(u),
            rng: ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x005E_ED0F_0AF5_u64),
            sws: truth.clone(),
            swh: truth.clone(),
            mwu: truth.rings.clone(),
            uavs: (0..cfg.uavs).map(|j| Uav::at_depot(j, u)).collect(),
            phases: vec![Phase::Depot; cfg.uavs],
            shortcuts: vec![None; cfg.uavs],
            shortcuts_taken: 0,
            circling: circulate::FireRounds::default(),
            spread_on_ring: None,
            per_min: step_count(1.0, dt_s).max(1),
            steps,
            k: 0,
            replans: 0,
            last_replan_step: None,
            minutes: Vec::new(),
            extras: opts.extras,
            recorder,
            truth,
            p,
            truth_in,
            hist_in,
            fused,
            cam,
            rules,
            scenario,
        };
        m.record();
        Ok(m)
    }

    /// True when every step of the run is done.
    pub fn done(&self) -> bool {
        self.k >= self.steps
    }

    /// A run-time error when the perimeters (with what the recorder has kept of them) have grown
    /// past what the memory budget allows; it says how many vertices the kept snapshots and
    /// each ring hold. The floors on Ω
    /// bound the vertex count only relative to the perimeter's length, so a fire that keeps
    /// growing is stopped here, not by the allocator.
    pub fn check_growth(&mut self) -> Result<()> {
        if let Some(e) = self.failure.take() {
            return Err(e);
        }
        let rings = [
            ("true", self.truth.vertex_count()),
            ("SWS", self.sws.vertex_count()),
            ("SWH", self.swh.vertex_count()),
            ("MWU", self.mwu.iter().map(Vec::len).sum()),
            ("SWE members", self.swe.as_ref().map_or(0, Swe::vertex_count)),
        ];
        let all = rings.iter().map(|r| r.1).sum::<usize>() + self.recorder.kept_vertices;
        if (all as f64) <= self.max_vertices {
            return Ok(());
        }
        let now: Vec<String> = rings.iter().map(|(role, n)| format!("{role} {n}")).collect();
        let (limit, source) = &self.budget;
        Err(crate::error::Error::Runtime(format!(
            "at t = {} min the perimeters have grown to {all} vertices: {} kept in the snapshots and frames, \
             and the rings now ({}); at {RING_VERTEX_BYTES} B a vertex they need {}, more than the memory \
             budget of {} ({source}); a larger fire.omega_m (now {} m) keeps fewer vertices, or raise the \
             budget with --max-memory",
            crate::limits::fmt(self.t_of(self.k)),
            self.recorder.kept_vertices,
            now.join(", "),
            crate::budget::human(all as f64 * RING_VERTEX_BYTES),
            crate::budget::human(*limit as f64),
            crate::limits::fmt(self.p.rediscretise.omega_m),
        )))
    }

    /// One step of Δt, from t to t + Δt.
    pub fn step(&mut self) {
        let t = self.t_of(self.k);
        self.deploy(t);
        let sightings = self.sense(t);
        self.fuse(&sightings);
        self.assimilate(t, &sightings);
        self.plan();
        self.fly();
        self.propagate();
        self.score();
        self.k += 1;
        self.record();
    }

    fn t_of(&self, k: usize) -> f64 {
        step_time_min(k, self.p.dt_s, self.per_min)
    }

    /// UAV j leaves the depot at `first_deploy_min + j·deploy_interval_min`.
    fn deploy(&mut self, t: f64) {
        for (uav, ph) in self.uavs.iter().zip(self.phases.iter_mut()) {
            if *ph == Phase::Depot && uav.deployed(t) {
                *ph = Phase::Transit;
            }
        }
    }

    /// Every airborne UAV sees the true perimeter q(t) through its FOV (eq. 6), R over the
    /// FOV and U, θ at its position (true fields at t, plus optional noise); the fused fields
    /// take the measurements.
    fn sense(&mut self, t: f64) -> Vec<Sighting> {
        let mut sightings: Vec<Sighting> = Vec::new();
        let noise = self.noise;
        for (uav, ph) in self.uavs.iter().zip(&self.phases) {
            if *ph == Phase::Depot || uav.pos.z <= 0.0 {
                continue;
            }
            let fov = uav.fov(&self.cam);
            let mut sg = Sighting::of_fires(&self.truth.rings, fov);
            if noise.position_m > 0.0 {
                for q in sg.burned.iter_mut().flatten() {
                    // vertices on the square's edges stay there; the ones inside move
                    let inner = (q.x - fov.center.x).abs() < fov.half_side_m - 1e-9
                        && (q.y - fov.center.y).abs() < fov.half_side_m - 1e-9;
                    if inner {
                        q.x += gauss(&mut self.rng, noise.position_m);
                        q.y += gauss(&mut self.rng, noise.position_m);
                    }
                }
            }
            sightings.push(sg);
            // on a landscape R is the fuels' and the wind's doing: the UAVs measure the wind only
            if self.land.is_none() {
                let ros_field = &self.truth_in.ros_m_per_min;
                let rel = noise.ros_rel;
                let rng_ref = &mut self.rng;
                self.fused.record_ros(&fov, t, |x, y| {
                    let r = ros_field.value(x, y, t);
                    (r * (1.0 + gauss(rng_ref, rel))).max(0.0)
                });
            }
            let (x, y) = (uav.pos.x, uav.pos.y);
            let ws = self.truth_in.wind_speed_m_per_s.value(x, y, t) + gauss(&mut self.rng, noise.wind_speed_m_per_s);
            let wd = self.truth_in.wind_toward_rad.value(x, y, t) + gauss(&mut self.rng, noise.wind_dir_rad);
            self.fused.record_wind(x, y, t, ws.max(0.0), wd);
        }
        sightings
    }

    /// The ensemble's observations at time t: per airborne UAV, the R just recorded in the fused
    /// grid at 3 × 3 points of its FOV and the wind at its position (the same noisy values SWS
    /// took, so the ensemble draws no random numbers of its own).
    fn measurements(&self, t: f64) -> Vec<UavMeasurement> {
        let fused = self.fused.inputs();
        let mut out = Vec::new();
        for (uav, ph) in self.uavs.iter().zip(&self.phases) {
            if *ph == Phase::Depot || uav.pos.z <= 0.0 {
                continue;
            }
            let fov = uav.fov(&self.cam);
            let h = fov.half_side_m;
            let mut ros = Vec::with_capacity(9);
            for i in [-2.0, 0.0, 2.0] {
                for j in [-2.0, 0.0, 2.0] {
                    let q = pt(fov.center.x + i * h / 3.0, fov.center.y + j * h / 3.0);
                    if let Some(r) = self.fused.ros.measured.get(q.x, q.y) {
                        ros.push((q, r));
                    }
                }
            }
            let (x, y) = (uav.pos.x, uav.pos.y);
            out.push(UavMeasurement {
                fov,
                position: uav.xy(),
                ros,
                wind_speed_m_per_s: fused.wind_speed_m_per_s.value(x, y, t),
                wind_toward_rad: fused.wind_toward_rad.value(x, y, t),
            });
        }
        out
    }

    /// The assimilating ensemble: the carried SWE fuses every step; every `swe_every` steps the
    /// members take the measurements and the FOVs.
    fn assimilate(&mut self, t: f64, sightings: &[Sighting]) {
        if self.swe.is_none() {
            return;
        }
        // the analysis cycle ends at each output minute: the members take the FOVs of the step
        // before a score, as SWS does (fused, then stepped once), not up to a cycle earlier
        let analyse = (self.k + 1).is_multiple_of(self.swe_every);
        let measured = if analyse { self.measurements(t) } else { Vec::new() };
        let noise = InstrumentNoise {
            ros_rel: self.noise.ros_rel,
            wind_speed_m_per_s: self.noise.wind_speed_m_per_s,
            wind_dir_rad: self.noise.wind_dir_rad,
        };
        let swe = self.swe.as_mut().expect("checked");
        if !sightings.is_empty() {
            swe.fuse_carried(sightings);
        }
        if analyse && !measured.is_empty() {
            swe.analyse(t, sightings, &measured, noise);
        }
    }

    /// The estimate the UAVs plan on: SWE's carried front when the run has an ensemble, else SWS
    /// (one ring per fire).
    fn planning_fires(&self) -> &[Vec<Point>] {
        match &self.swe {
            Some(swe) if swe.plan_on_swe() => swe.carried_fires(),
            _ => &self.sws.rings,
        }
    }

    /// Perimeter fusion (Fig. 5): SWS and MWU take what the FOVs show, giving q̂_f(t).
    fn fuse(&mut self, sightings: &[Sighting]) {
        if sightings.is_empty() {
            return;
        }
        if let Some(r) = fuse_fires(&self.sws.rings, sightings) {
            self.sws.rings = r;
        }
        if let Some(r) = fuse_fires(&self.mwu, sightings) {
            self.mwu = r;
        }
    }

    /// A UAV in transit starts tracking once within ε of the simulated perimeter; Algorithm 1
    /// replans for all tracking UAVs when one arrives or reaches its last waypoint (a holding
    /// UAV waits `hold_steps` first; at most one replan per step).
    fn plan(&mut self) {
        let (eps_m, planner) = (self.rules.eps_m, self.rules.planner);
        let mut replan = false;
        let est = match &self.swe {
            Some(swe) if swe.plan_on_swe() => swe.carried_fires(),
            _ => &self.sws.rings[..],
        };
        for (uav, ph) in self.uavs.iter().zip(self.phases.iter_mut()) {
            match ph {
                Phase::Transit => {
                    if let Some(q) = nearest_point_on_fires(est, uav.xy()) {
                        if (q - uav.xy()).norm() <= eps_m {
                            *ph = Phase::Track { follower: Follower::default(), hold: false };
                            replan = true;
                        }
                    }
                }
                Phase::Track { follower, hold } => {
                    if planner.uses_waypoints() && follower.done(&uav.pos, eps_m) {
                        let waited = self.last_replan_step.is_none_or(|r| self.k >= r + self.rules.hold_steps);
                        if !*hold || waited {
                            replan = true;
                        }
                    }
                }
                Phase::Depot => {}
            }
        }
        if !(replan && planner.uses_waypoints()) {
            return;
        }
        let u = &self.scenario.uavs;
        let (scaling, tan, z0, z1) = (u.scaling, self.cam.tan_half_fov, self.rules.z_min_m, self.rules.z_max_m);
        let (wps, per_fire) = match (planner, &self.swe) {
            (PlannerKind::UncertaintyWaypoints, Some(swe)) => {
                // (an ensemble follows one fire: Mission::new refuses several)
                let ring = self.planning_fires().first().map_or(&[][..], Vec::as_slice);
                let spread = swe.front_spread_at_segments(ring);
                let wps = waypoints::from_distances(ring, &spread, scaling, tan, z0, z1);
                let n = wps.len();
                (wps, vec![n])
            }
            _ => waypoints::generate_for_fires(self.planning_fires(), &self.mwu, scaling, tan, z0, z1),
        };
        let tracking: Vec<usize> =
            (0..self.uavs.len()).filter(|&j| matches!(self.phases[j], Phase::Track { .. })).collect();
        let positions: Vec<Point3<f64>> = tracking.iter().map(|&j| self.uavs[j].pos).collect();
        let plans = plan_all_fires(&wps, &per_fire, &positions);
        for (&j, plan) in tracking.iter().zip(plans) {
            let follower = Follower::new(plan.waypoints);
            let hold = follower.done(&self.uavs[j].pos, eps_m);
            self.phases[j] = Phase::Track { follower, hold };
        }
        self.replans += 1;
        self.last_replan_step = Some(self.k);
    }

    /// Algorithm 2 (or the circulating carrot) gives each UAV's velocity; eq. (5) moves it.
    fn fly(&mut self) {
        let r = &self.rules;
        let dt_s = self.p.dt_s;
        let est = match &self.swe {
            Some(swe) if swe.plan_on_swe() => swe.carried_fires(),
            _ => &self.sws.rings[..],
        };
        let airborne: Vec<Point> =
            self.uavs.iter().zip(&self.phases).filter(|(_, ph)| **ph != Phase::Depot).map(|(u, _)| u.xy()).collect();
        // of several fires, the one each circulating UAV follows (shared out again only when
        // the fires or the tracking UAVs change, so a UAV does not turn back and forth; in turn
        // where the UAVs are fewer than the fires)
        if est.len() > 1 && r.planner == PlannerKind::Circulate {
            let tracking: Vec<usize> =
                (0..self.uavs.len()).filter(|&j| matches!(self.phases[j], Phase::Track { .. })).collect();
            let at: Vec<Point> = self.uavs.iter().map(Uav::xy).collect();
            let arrive_m = 2.0 * r.circulate.offset_m;
            self.circling.update(est, &at, &tracking, r.v_ref_m_per_s * dt_s, arrive_m, self.k);
        }
        let followed = |j: usize| -> &[Point] {
            let f = Some(self.circling.fire_of(j)).filter(|&f| f < est.len()).unwrap_or(0);
            est.get(f).map_or(&[][..], Vec::as_slice)
        };
        for (j, (uav, ph)) in self.uavs.iter_mut().zip(self.phases.iter_mut()).enumerate() {
            let v = match ph {
                Phase::Depot => Vector3::zeros(),
                Phase::Transit => match nearest_point_on_fires(est, uav.xy()) {
                    Some(q) => velocity_toward(&uav.pos, &Point3::new(q.x, q.y, r.z_max_m), r.v_ref_m_per_s),
                    None => Vector3::zeros(),
                },
                Phase::Track { follower, .. } => match r.planner {
                    PlannerKind::Paper | PlannerKind::UncertaintyWaypoints => {
                        follower.command(&uav.pos, r.v_ref_m_per_s, r.eps_m)
                    }
                    PlannerKind::Uncertainty => {
                        let ccw = circulate::counter_clockwise(j);
                        let here = uav.xy();
                        let cut = &mut self.shortcuts[j];
                        if cut.is_some_and(|c| (c - here).norm() <= r.steer.arrive_m) {
                            *cut = None;
                        }
                        if cut.is_none() {
                            if let Some((ring, spread)) = &self.spread_on_ring {
                                let others: Vec<Point> = airborne.iter().copied().filter(|o| *o != here).collect();
                                *cut = steer::shortcut(ring, spread, here, ccw, &others, &r.circulate, &r.steer);
                                self.shortcuts_taken += usize::from(cut.is_some());
                            }
                        }
                        match cut.or_else(|| circulate::carrot(followed(j), here, ccw, &r.circulate)) {
                            Some(c) => {
                                velocity_toward(&uav.pos, &Point3::new(c.x, c.y, r.z_circulate_m), r.v_ref_m_per_s)
                            }
                            None => Vector3::zeros(),
                        }
                    }
                    PlannerKind::Circulate => {
                        let ccw = circulate::counter_clockwise(j);
                        match circulate::carrot(followed(j), uav.xy(), ccw, &r.circulate) {
                            Some(c) => {
                                velocity_toward(&uav.pos, &Point3::new(c.x, c.y, r.z_circulate_m), r.v_ref_m_per_s)
                            }
                            None => Vector3::zeros(),
                        }
                    }
                },
            };
            uav.advance(v, dt_s);
            if *ph != Phase::Depot {
                self.recorder.tracks[j].push(uav.pos);
            }
        }
    }

    /// Eq. (9): truth q(t+Δt) = f(q(t), u), SWS q̂(t+Δt) = f(q̂_f(t), u_f), SWH = f(SWH, u_d);
    /// MWU is not propagated. The ensemble steps too.
    fn propagate(&mut self) {
        let t0 = self.t_of(self.k);
        if let Some(land) = self.land.as_mut() {
            // the landscape models take their winds once a minute (see `mission::landscape`)
            if self.k.is_multiple_of(self.per_min) {
                // a copy: the SWS model keeps it for a minute while the UAVs record more
                let fused_in: FireInputs = self.fused.snapshot();
                let carried = self.swe.as_ref().map(Swe::carried_inputs);
                land.refresh(&self.truth_in, &fused_in, &self.hist_in, carried);
            }
        }
        // outside a landscape's burn periods every front holds (the UAVs fly on)
        let burning = self.land.as_ref().is_none_or(|l| l.setup.burning(t0));
        if let Some(swe) = self.swe.as_mut().filter(|_| burning) {
            // a failing backend (a lost GPU) ends the run at the next growth check
            let stepped = match self.land.as_mut() {
                None => swe.step(t0, |f, i, p| f.step(i, p)),
                Some(land) => {
                    let (origin, params) = (land.setup.origin(), land.params);
                    let fire = &mut land.carried;
                    swe.step(t0, |f, _, p| landscape::step_front(f, fire, origin, p.dt_s, &params))
                }
            };
            if let Err(e) = stepped {
                self.failure = Some(e);
            }
        }
        match self.land.as_mut() {
            None => {
                self.truth.step_on_fields(&self.truth_in, &self.p);
                let fused_in: FireInputs = self.fused.inputs();
                self.sws.step_on_fields(&fused_in, &self.p);
                self.swh.step_on_fields(&self.hist_in, &self.p);
            }
            Some(_) if !burning => {}
            Some(land) => {
                let (origin, params, dt_s) = (land.setup.origin(), land.params, self.p.dt_s);
                landscape::step_fires(&mut self.truth, &mut land.truth, origin, dt_s, &params);
                landscape::step_fires(&mut self.sws, &mut land.sws, origin, dt_s, &params);
                landscape::step_fires(&mut self.swh, &mut land.swh, origin, dt_s, &params);
            }
        }
        let t1 = self.t_of(self.k + 1);
        self.truth.t_min = t1;
        self.sws.t_min = t1;
        self.swh.t_min = t1;
        if let Some(swe) = self.swe.as_mut() {
            swe.set_time(t1);
        }
    }

    /// At every whole minute, ε_d (eq. 8) of SWS, SWH and MWU against the truth (SWS before
    /// the next fusion: the system's prediction, which is what it outputs).
    fn score(&mut self) {
        let k1 = self.k + 1;
        if !(k1.is_multiple_of(self.per_min) || (k1 == self.steps && self.minutes.is_empty())) {
            return;
        }
        let true_rings: Vec<&[Point]> = self.truth.rings.iter().map(Vec::as_slice).collect();
        let index = SegmentIndex::from_rings(&true_rings);
        let estimates: [&[Vec<Point>]; 3] = [&self.sws.rings, &self.swh.rings, &self.mwu];
        let e = estimates.map(|rings| eps_d_of_fires(rings, &index));
        let (s, h, m) = (Estimator::Sws.index(), Estimator::Swh.index(), Estimator::Mwu.index());
        let mut rec = MinuteRecord {
            t_min: self.t_of(k1),
            eps_sws_m: e[s].eps_d_m,
            eps_swh_m: e[h].eps_d_m,
            eps_mwu_m: e[m].eps_d_m,
            true_perimeter_m: self.truth.perimeter_m(),
            lw_sws_m: e[s].length_weighted_m,
            lw_swh_m: e[h].length_weighted_m,
            lw_mwu_m: e[m].length_weighted_m,
            true_area_m2: self.truth.area_m2(),
            sws_area_m2: self.sws.area_m2(),
            swh_area_m2: self.swh.area_m2(),
            mwu_area_m2: self.mwu.iter().map(|r| crate::geometry::area(r)).sum(),
            smd_m: [f64::NAN; 3],
            hausdorff_m: [f64::NAN; 3],
            sorensen: [f64::NAN; 3],
            jaccard: [f64::NAN; 3],
            airborne: self.phases.iter().filter(|ph| **ph != Phase::Depot).count(),
            swe: None,
        };
        if let Some(swe) = self.swe.as_mut() {
            // (an ensemble follows one fire: Mission::new refuses several)
            let (p50, cal) = swe.estimate(self.truth.rings.first().map(Vec::as_slice));
            self.estimated_at_k = Some(k1);
            if self.rules.planner == PlannerKind::Uncertainty {
                self.spread_on_ring = swe.spread_at_estimate().cloned();
            }
            let e = eps_d_indexed(&p50, &index);
            let cal = cal.expect("truth given");
            rec.swe = Some(SweMinute {
                eps_swe_m: e.eps_d_m,
                lw_swe_m: e.length_weighted_m,
                swe_area_m2: crate::geometry::area(&p50),
                spread_swe_m: cal.spread_m,
                skill_swe_m: cal.skill_m,
                band_coverage_swe: cal.band_coverage,
                crps_front_swe_m: cal.crps_m,
            });
        }
        if self.extras {
            for est in Estimator::ALL {
                let i = est.index();
                let sc = score_of_fires(estimates[i], &self.truth.rings, &index);
                rec.smd_m[i] = sc.smd_m;
                rec.hausdorff_m[i] = sc.hausdorff_m;
                rec.sorensen[i] = sc.area.sorensen;
                rec.jaccard[i] = sc.area.jaccard;
            }
        }
        self.minutes.push(rec);
    }

    fn record(&mut self) {
        let t = self.t_of(self.k);
        let fronts = [&self.truth.rings[..], &self.sws.rings[..], &self.swh.rings[..], &self.mwu[..]];
        let swe = self.swe.as_ref().map(Swe::carried_ring);
        // the band of the estimate made at this step (the carried P50 moves on from it)
        let band = self.swe.as_ref().and_then(Swe::band_at_estimate).filter(|_| self.estimated_at_k == Some(self.k));
        // and the scores of that estimate: the minute just scored
        let score = band.and(self.minutes.last().and_then(|m| m.swe));
        self.recorder.keep(self.k, t, fronts, swe, band.map(|b| (b, score)), &self.uavs, &self.cam);
        if self.state_at_steps.contains(&self.k) {
            let st = self.state();
            // (counted against the memory budget as the recorder's rings are)
            self.recorder.kept_vertices += st.vertex_count();
            self.states.push(st);
        }
    }

    /// The loop's state now: what `state.json` holds (read only: keeping it changes nothing).
    fn state(&self) -> LoopState {
        LoopState {
            t_min: self.t_of(self.k),
            truth: self.truth.rings.first().cloned().unwrap_or_default(),
            sws: self.sws.rings.first().cloned().unwrap_or_default(),
            more_true_fires: self.truth.rings.get(1..).map_or(Vec::new(), <[Vec<Point>]>::to_vec),
            more_sws_fires: self.sws.rings.get(1..).map_or(Vec::new(), <[Vec<Point>]>::to_vec),
            swe: self.swe.as_ref().map_or(Vec::new(), |s| s.carried_ring().to_vec()),
            members: self.swe.as_ref().map_or(Vec::new(), Swe::member_rings),
            parameters: self.swe.as_ref().map(|s| s.parameters().clone()),
            moisture_factors: self.swe.as_ref().and_then(Swe::moisture_factors),
            fuel_choices: self.swe.as_ref().and_then(Swe::fuel_choices),
            fuel_latents: self.swe.as_ref().and_then(|s| s.fuel_latents().cloned()),
            shifts: self.swe.as_ref().map_or(Vec::new(), |s| s.shift_log().to_vec()),
            fused: self.fused.clone(),
        }
    }

    /// The run's outcome and what the recorder kept.
    pub fn finish(self, wall_s: f64) -> MonitorDetail {
        let mean = |f: fn(&MinuteRecord) -> f64| {
            let (s, n) = self.minutes.iter().map(f).fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
            if n == 0 {
                0.0
            } else {
                s / n as f64
            }
        };
        let final_state = self.state();
        let swe_minutes: Vec<SweMinute> = self.minutes.iter().filter_map(|m| m.swe).collect();
        let swe_summary = self.swe.as_ref().map(|s| s.summary(&swe_minutes));
        let outcome = MonitorOutcome {
            e_sws_m: mean(|m| m.eps_sws_m),
            e_swh_m: mean(|m| m.eps_swh_m),
            e_mwu_m: mean(|m| m.eps_mwu_m),
            e_sws_lw_m: mean(|m| m.lw_sws_m),
            e_swh_lw_m: mean(|m| m.lw_swh_m),
            e_mwu_lw_m: mean(|m| m.lw_mwu_m),
            minutes: self.minutes,
            wall_s,
            replans: self.replans,
            shortcuts: self.shortcuts_taken,
            swe: swe_summary,
        };
        let notice = self.swe.as_ref().and_then(|s| s.notice.clone());
        let Recorder { snapshots, uav_rows, frames, tracks, .. } = self.recorder;
        MonitorDetail { outcome, snapshots, uav_rows, frames, tracks, final_state, states: self.states, notice }
    }
}

/// The detailed outputs of a run, kept as [`DetailOptions`] asks.
pub struct Recorder {
    rows_and_snapshots: bool,
    /// Steps between perimeter snapshots, between frames (0: none), of a frame's track tail.
    snap_every: usize,
    frame_every: usize,
    tail_steps: usize,
    /// Steps of the whole run (the last step is always kept).
    steps: usize,
    snapshots: Vec<Snapshot>,
    /// Ring vertices held in snapshots and frames.
    kept_vertices: usize,
    uav_rows: Vec<UavRow>,
    frames: Vec<Frame>,
    /// Full ground tracks of the UAVs (x, y, z every step once deployed).
    tracks: Vec<Vec<Point3<f64>>>,
}

impl Recorder {
    fn new(opts: &DetailOptions, snapshot_every_min: f64, dt_s: f64, steps: usize, uavs: usize) -> Self {
        let frame_every = if opts.frame_every_min > 0.0 { step_count(opts.frame_every_min, dt_s).max(1) } else { 0 };
        Recorder {
            rows_and_snapshots: opts.rows_and_snapshots,
            snap_every: step_count(snapshot_every_min, dt_s).max(1),
            frame_every,
            tail_steps: step_count(opts.track_tail_min, dt_s),
            steps,
            snapshots: Vec::new(),
            kept_vertices: 0,
            uav_rows: Vec::new(),
            frames: Vec::new(),
            tracks: vec![Vec::new(); uavs],
        }
    }

    /// Keep what step `k` (time `t`) asks for; `fronts` are truth, SWS, SWH, MWU (a ring per
    /// fire); `swe` the
    /// ensemble's estimate when the run has one, `band` its P10–P90 band when made at this step.
    #[allow(clippy::too_many_arguments)]
    fn keep(
        &mut self,
        k: usize,
        t: f64,
        fronts: [&[Vec<Point>]; 4],
        swe: Option<&[Point]>,
        band: Option<(&FrontBand, Option<SweMinute>)>,
        uavs: &[Uav],
        cam: &Camera,
    ) {
        let last = k == self.steps;
        if self.rows_and_snapshots {
            for uav in uavs {
                let p = uav.pos;
                let fov_side_m = cam.fov_side_m(p.z);
                self.uav_rows.push(UavRow { t_min: t, uav: uav.id, x_m: p.x, y_m: p.y, z_m: p.z, fov_side_m });
            }
            if k.is_multiple_of(self.snap_every) || last {
                for (role, rings) in ["true", "sws", "swh", "mwu"].into_iter().zip(fronts) {
                    for (fire, ring) in rings.iter().enumerate() {
                        self.kept_vertices += ring.len();
                        self.snapshots.push(Snapshot { t_min: t, role: role.to_string(), ring: ring.clone(), fire });
                    }
                }
                if let Some(ring) = swe {
                    self.kept_vertices += ring.len();
                    self.snapshots.push(Snapshot { t_min: t, role: "swe".to_string(), ring: ring.to_vec(), fire: 0 });
                }
                if let Some((b, _)) = band {
                    for (role, ring) in [("swe_p10", &b.p10), ("swe_p90", &b.p90)] {
                        self.kept_vertices += ring.len();
                        self.snapshots.push(Snapshot { t_min: t, role: role.to_string(), ring: ring.clone(), fire: 0 });
                    }
                }
            }
        }
        if self.frame_every > 0 && (k.is_multiple_of(self.frame_every) || last) {
            let views = uavs
                .iter()
                .zip(&self.tracks)
                .map(|(uav, tr)| {
                    let from = tr.len().saturating_sub(self.tail_steps + 1);
                    UavView {
                        x_m: uav.pos.x,
                        y_m: uav.pos.y,
                        z_m: uav.pos.z,
                        fov_side_m: cam.fov_side_m(uav.pos.z),
                        track: tr[from..].iter().map(|q| pt(q.x, q.y)).collect(),
                    }
                })
                .collect();
            self.kept_vertices +=
                fronts.iter().flat_map(|f| f.iter()).map(Vec::len).sum::<usize>() + swe.map_or(0, <[Point]>::len);
            let first = |f: &[Vec<Point>]| f.first().cloned().unwrap_or_default();
            let rest = |f: &[Vec<Point>]| f.get(1..).map_or(Vec::new(), <[Vec<Point>]>::to_vec);
            let [truth, sws, swh, mwu] = fronts.map(first);
            let more_fires =
                MoreFires { truth: rest(fronts[0]), sws: rest(fronts[1]), swh: rest(fronts[2]), mwu: rest(fronts[3]) };
            let swe = swe.map_or(Vec::new(), <[Point]>::to_vec);
            self.kept_vertices += band.map_or(0, |(b, _)| b.p10.len() + b.p90.len());
            let (swe_p10, swe_p90) = band.map_or((Vec::new(), Vec::new()), |(b, _)| (b.p10.clone(), b.p90.clone()));
            let swe_score = band.and_then(|(_, s)| s);
            self.frames.push(Frame {
                t_min: t,
                truth,
                sws,
                swh,
                mwu,
                swe,
                swe_p10,
                swe_p90,
                swe_score,
                uavs: views,
                more_fires,
            });
        }
    }
}

/// The time at the end of step `k`, min: k / `per_min` when a minute is `per_min` whole steps of
/// `dt_s` (so every minute mark is exact: steps of 60/13 s summed to 0.9999999999999999 min,
/// and files keyed by whole minutes missed them), else k·Δt. For Δt = 5 s both give the same bits
/// (each is the one correctly rounded quotient of the same two exact integers).
fn step_time_min(k: usize, dt_s: f64, per_min: usize) -> f64 {
    if per_min > 0 && (per_min as f64 * dt_s - 60.0).abs() <= 1e-9 {
        k as f64 / per_min as f64
    } else {
        k as f64 * dt_s / 60.0
    }
}

#[cfg(test)]
mod step_time_tests {
    use super::step_time_min;

    #[test]
    fn minute_marks_are_exact_and_the_paper_s_steps_keep_their_bits() {
        for n in [7usize, 13, 25, 12] {
            let dt = 60.0 / n as f64;
            for minute in 0..500usize {
                assert_eq!(step_time_min(minute * n, dt, n), minute as f64, "{n} steps a minute");
            }
        }
        // the paper's 5-s steps: the same value as k·Δt/60, bit for bit
        for k in 0..200_000usize {
            assert_eq!(step_time_min(k, 5.0, 12).to_bits(), (k as f64 * 5.0 / 60.0).to_bits(), "{k}");
        }
        // a step that does not divide the minute
        assert_eq!(step_time_min(10, 7.0, 9), 70.0 / 60.0);
    }
}
