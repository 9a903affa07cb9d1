//! The closed loop of the paper's Sections III–IV: the true fire, the system's fire (SWS), the
//! historical-only fire (SWH) and the UAVs' own picture (MWU), stepped together.
//!
//! (Interface fixed; preliminary body: no UAVs yet, SWS = SWH, MWU = ignition.)

use crate::error::Result;
use crate::fire::Front;
use crate::metrics::eps_d;
use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// Historical data scenario of Table I.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Historical {
    A,
    B,
    C,
}

impl Historical {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "A" | "a" => Some(Self::A),
            "B" | "b" => Some(Self::B),
            "C" | "c" => Some(Self::C),
            _ => None,
        }
    }
    pub fn letter(self) -> &'static str {
        match self {
            Self::A => "A",
            Self::B => "B",
            Self::C => "C",
        }
    }
}

/// Which planner steers the UAVs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum PlannerKind {
    /// The paper's Algorithm 1 (waypoints, partition, Dijkstra).
    Paper,
    /// Casbeer et al. 2006: UAVs split and circulate the perimeter in opposite directions.
    Circulate,
}

impl PlannerKind {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "paper" => Some(Self::Paper),
            "circulate" => Some(Self::Circulate),
            _ => None,
        }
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
}

/// What a monitoring run produced (the records a study keeps).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonitorOutcome {
    pub e_sws_m: f64,
    pub e_swh_m: f64,
    pub e_mwu_m: f64,
    pub minutes: Vec<MinuteRecord>,
    pub wall_s: f64,
}

/// Run one monitoring simulation without writing files.
pub fn run_monitor(cfg: &MonitorConfig) -> Result<MonitorOutcome> {
    let start = std::time::Instant::now();
    let s = &cfg.scenario;
    let p = s.step_params();
    let truth_in = s.true_inputs(cfg.seed)?;
    let factor = s.historical.factor(cfg.historical.letter()).unwrap_or(1.0);
    let hist_in = truth_in.scaled(factor);
    let ignition = s.ignition_ring();
    let mut truth = Front::new(ignition.clone(), 0.0);
    let mut swh = Front::new(ignition.clone(), 0.0);
    let per_min = crate::fire::simulate::step_count(1.0, p.dt_s).max(1);
    let steps = crate::fire::simulate::step_count(cfg.minutes, p.dt_s);
    let mut minutes = Vec::new();
    for k in 1..=steps {
        truth.step(&truth_in, &p);
        swh.step(&hist_in, &p);
        if k % per_min == 0 {
            let e_h = eps_d(&swh.ring, &truth.ring).eps_d_m;
            let e_m = eps_d(&ignition, &truth.ring).eps_d_m;
            minutes.push(MinuteRecord {
                t_min: k as f64 * p.dt_s / 60.0,
                eps_sws_m: e_h,
                eps_swh_m: e_h,
                eps_mwu_m: e_m,
                true_perimeter_m: truth.perimeter_m(),
            });
        }
    }
    let mean = |f: fn(&MinuteRecord) -> f64| {
        if minutes.is_empty() {
            0.0
        } else {
            minutes.iter().map(f).sum::<f64>() / minutes.len() as f64
        }
    };
    Ok(MonitorOutcome {
        e_sws_m: mean(|m| m.eps_sws_m),
        e_swh_m: mean(|m| m.eps_swh_m),
        e_mwu_m: mean(|m| m.eps_mwu_m),
        minutes,
        wall_s: start.elapsed().as_secs_f64(),
    })
}
