//! Running a front for a duration with snapshots (the engine behind `firefront spread`).

use crate::field::FireInputs;
use crate::fire::fronts::{max_rate_m_per_min, Fronts, FrontsParams, SpreadModel};
use crate::fire::Snapshot;
use crate::fire::{Front, StepParams};

/// Result of a run.
#[derive(Debug, Clone)]
pub struct SpreadRun {
    pub front: Front,
    pub snapshots: Vec<Snapshot>,
    pub steps: usize,
}

/// Number of steps of `dt_s` in `minutes` (rounded to the nearest whole step).
pub fn step_count(minutes: f64, dt_s: f64) -> usize {
    (minutes * 60.0 / dt_s).round().max(0.0) as usize
}

/// Step `front` for `minutes`, keeping a snapshot (role `role`) at t = start, every
/// `snapshot_every_min`, and at the end.
pub fn simulate(
    front: Front,
    inputs: &FireInputs,
    p: &StepParams,
    minutes: f64,
    snapshot_every_min: f64,
    role: &str,
) -> SpreadRun {
    match simulate_within(front, inputs, p, minutes, snapshot_every_min, role, f64::INFINITY) {
        Ok(run) => run,
        Err(grown) => grown.run,
    }
}

/// A run stopped because its vertices outgrew the bound: what it had, and when.
#[derive(Debug, Clone)]
pub struct Outgrown {
    pub run: SpreadRun,
    pub vertices: usize,
}

/// [`simulate`] that stops once the front and the snapshots kept hold more than `max_vertices`
/// vertices (the memory budget over a vertex's cost: the ring grows at run time, so its size
/// cannot be checked before the run).
pub fn simulate_within(
    mut front: Front,
    inputs: &FireInputs,
    p: &StepParams,
    minutes: f64,
    snapshot_every_min: f64,
    role: &str,
    max_vertices: f64,
) -> Result<SpreadRun, Outgrown> {
    let steps = step_count(minutes, p.dt_s);
    let every = step_count(snapshot_every_min, p.dt_s).max(1);
    let t0 = front.t_min;
    let snap = |f: &Front, k: usize| Snapshot {
        t_min: t0 + k as f64 * p.dt_s / 60.0,
        role: role.to_string(),
        ring: f.ring.clone(),
        fire: 0,
    };
    let mut snapshots = vec![snap(&front, 0)];
    let mut kept = front.ring.len();
    for k in 1..=steps {
        front.step(inputs, p);
        // t from the step count, not accumulated floats, so times print exactly
        front.t_min = t0 + k as f64 * p.dt_s / 60.0;
        if k.is_multiple_of(every) || k == steps {
            snapshots.push(snap(&front, k));
            kept += front.ring.len();
        }
        if (kept + front.ring.len()) as f64 > max_vertices {
            let vertices = kept + front.ring.len();
            return Err(Outgrown { run: SpreadRun { front, snapshots, steps: k }, vertices });
        }
    }
    Ok(SpreadRun { front, snapshots, steps })
}

/// How a run of [`Fronts`] is timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontsSchedule {
    /// Simulated time, min.
    pub minutes: f64,
    /// A snapshot every this many minutes (and at the end).
    pub snapshot_every_min: f64,
    /// Longest time step, s.
    pub dt_max_s: f64,
    /// Farthest a vertex may move in one step, m (FARSITE's distance resolution): the step is
    /// shortened where the fire runs fast, so no cell is jumped.
    pub distance_resolution_m: f64,
    /// Most vertices the fronts and the snapshots kept may hold (the memory budget over a
    /// vertex's cost; infinite: no bound); past it the run stops ([`FrontsRun::outgrown`]).
    pub max_vertices: f64,
}

/// A run of [`Fronts`]: its snapshots and step count.
#[derive(Debug, Clone)]
pub struct FrontsRun {
    pub fronts: Fronts,
    pub snapshots: Vec<Fronts>,
    pub steps: usize,
    /// The vertex count that stopped the run early, if it outgrew `max_vertices`.
    pub outgrown: Option<usize>,
}

/// Step `fronts` through `schedule`: each step as long as the distance resolution allows (at
/// most `dt_max_s`), ending exactly on snapshot times and weather changes (`breaks` gives the
/// next time, after a time, at which a step must end). `after_step` sees the fronts after every
/// step (arrival-time rasters).
pub fn simulate_fronts<M: SpreadModel>(
    mut fronts: Fronts,
    model: &mut M,
    p: &FrontsParams,
    schedule: &FrontsSchedule,
    breaks: impl Fn(f64) -> Option<f64>,
    mut after_step: impl FnMut(&Fronts),
) -> FrontsRun {
    let t0 = fronts.t_min;
    let t_end = t0 + schedule.minutes;
    let every = schedule.snapshot_every_min.max(1e-6);
    let mut snapshots = vec![fronts.clone()];
    let mut kept = fronts.vertex_count();
    let mut next_snapshot = 1usize;
    let mut steps = 0usize;
    let dt_max_min = schedule.dt_max_s / 60.0;
    // times within a millionth of a minute are the same time (snapshot times print exactly)
    let eps = 1e-6;
    while fronts.t_min < t_end - eps {
        let t = fronts.t_min;
        let t_snap = (t0 + next_snapshot as f64 * every).min(t_end);
        let mut t_next = t_snap;
        if let Some(b) = breaks(t) {
            if b > t + eps {
                t_next = t_next.min(b);
            }
        }
        let rates = fronts.rates(model);
        let vmax = max_rate_m_per_min(&rates);
        let mut dt = dt_max_min.min(t_next - t);
        if vmax > 0.0 {
            dt = dt.min(schedule.distance_resolution_m / vmax);
        }
        // land exactly on the break instead of a sliver step before it
        let lands = t + dt >= t_next - eps;
        fronts.advance(&rates, if lands { t_next - t } else { dt }, model, p);
        if lands {
            fronts.t_min = t_next;
        }
        steps += 1;
        after_step(&fronts);
        if lands && (t_next - t_snap).abs() <= eps {
            snapshots.push(fronts.clone());
            kept += fronts.vertex_count();
            next_snapshot += 1;
        }
        let vertices = kept + fronts.vertex_count();
        if vertices as f64 > schedule.max_vertices {
            return FrontsRun { fronts, snapshots, steps, outgrown: Some(vertices) };
        }
    }
    if snapshots.last().is_none_or(|s| (s.t_min - fronts.t_min).abs() > eps) {
        snapshots.push(fronts.clone());
    }
    FrontsRun { fronts, snapshots, steps, outgrown: None }
}
