//! `fig9.png` and `fig10.png` from the summaries, drawn by `output::plot`.
//!
//! Fig. 9: per historical scenario, E_d of SWS, SWH, MWU against the number of UAVs with the
//! 95 % CI half-width. Fig. 10: per historical scenario and UAV count, mean SWS ε_d against the
//! true perimeter length, binned (bins with fewer than `FIG10_MIN_SAMPLES` samples left out).

use crate::error::Result;
use crate::mission::Estimator;
use crate::output::plot::{fig10_png, fig9_png, Fig10Series, Fig9Series};
use crate::study::arm::Arm;
use crate::study::plan::StudyPlan;
use crate::study::summary::{CellStats, Fig10Bin, FIG10_MIN_SAMPLES};
use std::path::Path;

/// Fig. 9 series of one planner: per historical scenario and estimator, (uavs, mean E_d, CI
/// half-width) with UAV counts sorted.
pub fn fig9_series(plan: &StudyPlan, planner: Arm, stats: &[CellStats]) -> Vec<Fig9Series> {
    let mut uavs = plan.uavs.clone();
    uavs.sort_unstable();
    let mut out = Vec::new();
    for &h in &plan.historical {
        for est in Estimator::ALL {
            let points = uavs
                .iter()
                .filter_map(|&u| crate::study::summary::find(stats, planner, h, u, est))
                .map(|c| (c.cell.uavs, c.stats.mean, c.stats.ci95_half.unwrap_or(0.0)))
                .collect();
            out.push(Fig9Series { historical: h.letter().to_string(), estimator: est.label().to_string(), points });
        }
    }
    out
}

/// Fig. 10 series of one planner: per historical scenario and UAV count, (mean length, mean
/// SWS ε_d) of the bins with enough samples, sorted by length.
pub fn fig10_series(planner: Arm, bins: &[Fig10Bin]) -> Vec<Fig10Series> {
    let mut out: Vec<Fig10Series> = Vec::new();
    for b in bins.iter().filter(|b| b.planner == planner && b.n >= FIG10_MIN_SAMPLES) {
        let h = b.historical.letter();
        match out.iter_mut().find(|s| s.historical == h && s.uavs == b.uavs) {
            Some(s) => s.points.push((b.length_mean_m, b.eps_mean_m)),
            None => out.push(Fig10Series {
                historical: h.to_string(),
                uavs: b.uavs,
                points: vec![(b.length_mean_m, b.eps_mean_m)],
            }),
        }
    }
    for s in &mut out {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// Write Fig. 9 of `planner` to `path`.
pub fn write_fig9(path: &Path, plan: &StudyPlan, planner: Arm, stats: &[CellStats]) -> Result<()> {
    fig9_png(path, &fig9_series(plan, planner, stats))
}

/// Write Fig. 10 of `planner` to `path`.
pub fn write_fig10(path: &Path, planner: Arm, bins: &[Fig10Bin]) -> Result<()> {
    fig10_png(path, &fig10_series(planner, bins))
}
