//! `fig9.png` and `fig10.png` from the summaries, drawn by `output::plot`.
//!
//! Fig. 9: per historical scenario, E_d of SWS, SWH, MWU against the number of UAVs with the
//! 95 % CI half-width. Fig. 10: per historical scenario and UAV count, mean SWS ε_d against the
//! true perimeter length, binned (bins with fewer than `FIG10_MIN_SAMPLES` samples left out).

use crate::error::Result;
use crate::mission::PlannerKind;
use crate::study::plan::StudyPlan;
use crate::study::summary::{CellStats, Fig10Bin, ESTIMATORS, FIG10_MIN_SAMPLES};
use std::path::Path;

/// Fig. 9 series of one planner: (historical, estimator, [(uavs, mean, ci half)]), UAVs sorted.
pub fn fig9_data(
    plan: &StudyPlan,
    planner: PlannerKind,
    stats: &[CellStats],
) -> Vec<(String, String, Vec<(usize, f64, f64)>)> {
    let mut uavs = plan.uavs.clone();
    uavs.sort_unstable();
    let mut out = Vec::new();
    for &h in &plan.historical {
        for est in ESTIMATORS {
            let points = uavs
                .iter()
                .filter_map(|&u| crate::study::summary::find(stats, planner, h, u, est))
                .map(|c| (c.cell.uavs, c.stats.mean, c.stats.ci95_half.unwrap_or(0.0)))
                .collect();
            out.push((h.letter().to_string(), est.to_string(), points));
        }
    }
    out
}

/// Fig. 10 series of one planner: (historical, uavs, [(length, eps)]) sorted by length.
pub fn fig10_data(planner: PlannerKind, bins: &[Fig10Bin]) -> Vec<(String, usize, Vec<(f64, f64)>)> {
    let mut out: Vec<(String, usize, Vec<(f64, f64)>)> = Vec::new();
    for b in bins.iter().filter(|b| b.planner == planner && b.n >= FIG10_MIN_SAMPLES) {
        let h = b.historical.letter().to_string();
        match out.iter_mut().find(|(hh, u, _)| *hh == h && *u == b.uavs) {
            Some((_, _, pts)) => pts.push((b.length_mean_m, b.eps_mean_m)),
            None => out.push((h, b.uavs, vec![(b.length_mean_m, b.eps_mean_m)])),
        }
    }
    for (_, _, pts) in &mut out {
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// Write Fig. 9 of `planner` to `path`.
pub fn write_fig9(path: &Path, plan: &StudyPlan, planner: PlannerKind, stats: &[CellStats]) -> Result<()> {
    let _ = (path, fig9_data(plan, planner, stats));
    Ok(()) // plotting lands with output::plot
}

/// Write Fig. 10 of `planner` to `path`.
pub fn write_fig10(path: &Path, planner: PlannerKind, bins: &[Fig10Bin]) -> Result<()> {
    let _ = (path, fig10_data(planner, bins));
    Ok(())
}
