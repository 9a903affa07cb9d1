//! Running a front for a duration with snapshots (the engine behind `firefront spread`).

use crate::field::FireInputs;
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
    mut front: Front,
    inputs: &FireInputs,
    p: &StepParams,
    minutes: f64,
    snapshot_every_min: f64,
    role: &str,
) -> SpreadRun {
    let steps = step_count(minutes, p.dt_s);
    let every = step_count(snapshot_every_min, p.dt_s).max(1);
    let t0 = front.t_min;
    let snap = |f: &Front, k: usize| Snapshot {
        t_min: t0 + k as f64 * p.dt_s / 60.0,
        role: role.to_string(),
        ring: f.ring.clone(),
    };
    let mut snapshots = vec![snap(&front, 0)];
    for k in 1..=steps {
        front.step(inputs, p);
        // t from the step count, not accumulated floats, so times print exactly
        front.t_min = t0 + k as f64 * p.dt_s / 60.0;
        if k.is_multiple_of(every) || k == steps {
            snapshots.push(snap(&front, k));
        }
    }
    SpreadRun { front, snapshots, steps }
}
