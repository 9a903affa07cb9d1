//! Summaries of a study's records: per-cell statistics of E_d (`summary.csv`), the Fig. 9
//! series, and ε_d binned against the true perimeter length (Fig. 10, `fig10.csv`).
//!
//! Everything here is a pure function of the records in run-index order: no wall times, no
//! thread counts, no paths, so an interrupted-and-resumed study, a merge of shards and an
//! uninterrupted study give byte-identical files.
//!
//! Confidence intervals are Student-t: `mean ± t(0.975, n−1)·s/√n` (see [`stats`](super::stats)).

use crate::mission::{Estimator, Historical};
use crate::output::fmt_f64;
use crate::study::arm::Arm;
use crate::study::plan::{Cell, StudyPlan};
use crate::study::records::RunRecord;
use crate::study::stats::{linear_fit, SampleStats};

/// E_d of one estimator of one record.
pub fn e_of(r: &RunRecord, estimator: Estimator) -> f64 {
    match estimator {
        Estimator::Sws => r.e_sws_m,
        Estimator::Swh => r.e_swh_m,
        Estimator::Mwu => r.e_mwu_m,
    }
}

/// Statistics of E_d for one cell and estimator.
#[derive(Debug, Clone, PartialEq)]
pub struct CellStats {
    pub cell: Cell,
    pub estimator: Estimator,
    pub stats: SampleStats,
}

/// E_d of SWE (the assimilating ensemble's P50) over the runs of one cell that had it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweCellStats {
    pub cell: Cell,
    pub stats: SampleStats,
}

/// SWE's statistics of every cell whose runs carry an ensemble, in grid order.
pub fn swe_cell_stats(plan: &StudyPlan, records: &[RunRecord]) -> Vec<SweCellStats> {
    let mut out = Vec::new();
    for (ci, cell) in plan.cells().into_iter().enumerate() {
        let values: Vec<f64> =
            cell_records(plan, records, ci).iter().filter_map(|r| r.swe.as_ref().map(|w| w.e_swe_m)).collect();
        if !values.is_empty() {
            out.push(SweCellStats { cell, stats: SampleStats::of(&values) });
        }
    }
    out
}

/// Records of one cell, in replicate order. `records` must be sorted by index.
pub fn cell_records<'a>(plan: &StudyPlan, records: &'a [RunRecord], cell: usize) -> &'a [RunRecord] {
    let lo = records.partition_point(|r| plan.cell_of(r.index) < cell);
    let hi = records.partition_point(|r| plan.cell_of(r.index) <= cell);
    &records[lo..hi]
}

/// Statistics of every cell × estimator, in grid order. `records` sorted by index.
pub fn cell_stats(plan: &StudyPlan, records: &[RunRecord]) -> Vec<CellStats> {
    let mut out = Vec::new();
    for (ci, cell) in plan.cells().into_iter().enumerate() {
        let recs = cell_records(plan, records, ci);
        for est in Estimator::ALL {
            let values: Vec<f64> = recs.iter().map(|r| e_of(r, est)).collect();
            out.push(CellStats { cell, estimator: est, stats: SampleStats::of(&values) });
        }
    }
    out
}

/// Find one cell's statistics.
pub fn find(
    stats: &[CellStats],
    planner: Arm,
    historical: Historical,
    uavs: usize,
    estimator: Estimator,
) -> Option<&CellStats> {
    stats.iter().find(|s| {
        s.cell.planner == planner && s.cell.historical == historical && s.cell.uavs == uavs && s.estimator == estimator
    })
}

fn opt(v: Option<f64>) -> String {
    v.map(fmt_f64).unwrap_or_default()
}

/// `summary.csv` with SWE's rows (estimator `SWE`) after the others, where the study has them.
pub fn summary_csv_with_swe(stats: &[CellStats], swe: &[SweCellStats]) -> String {
    let mut s = summary_csv(stats);
    for c in swe {
        s.push_str(&format!(
            "{},{},{},SWE,{},{},{},{},{}\n",
            c.cell.historical.letter(),
            c.cell.uavs,
            c.cell.planner.name(),
            c.stats.n,
            fmt_f64(c.stats.mean),
            opt(c.stats.std),
            opt(c.stats.ci95_low()),
            opt(c.stats.ci95_high())
        ));
    }
    s
}

/// `summary.csv`: one row per cell and estimator; E_d in metres; empty std/CI for n < 2.
pub fn summary_csv(stats: &[CellStats]) -> String {
    let mut s = String::from("historical,uavs,planner,estimator,n,mean_m,std_m,ci95_low_m,ci95_high_m\n");
    for c in stats {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            c.cell.historical.letter(),
            c.cell.uavs,
            c.cell.planner.name(),
            c.estimator.label(),
            c.stats.n,
            fmt_f64(c.stats.mean),
            opt(c.stats.std),
            opt(c.stats.ci95_low()),
            opt(c.stats.ci95_high())
        ));
    }
    s
}

/// Number of perimeter-length bins per historical scenario in Fig. 10.
pub const FIG10_BINS: usize = 10;
/// Bins with fewer (run, minute) samples than this are left out of Fig. 10.
pub const FIG10_MIN_SAMPLES: usize = 5;

/// One bin of Fig. 10: mean SWS ε_d of the (run, minute) samples whose true perimeter length
/// falls in `[lo_m, hi_m)` (the last bin is closed).
#[derive(Debug, Clone, PartialEq)]
pub struct Fig10Bin {
    pub planner: Arm,
    pub historical: Historical,
    pub uavs: usize,
    pub bin: usize,
    pub lo_m: f64,
    pub hi_m: f64,
    pub n: usize,
    /// Mean true perimeter length of the samples, m (the x of the point).
    pub length_mean_m: f64,
    /// Mean SWS ε_d of the samples, m.
    pub eps_mean_m: f64,
}

/// Fig. 10 bins. The bin edges are common to every UAV count of one (planner, historical):
/// `FIG10_BINS` equal widths between the shortest and longest true perimeter seen there.
pub fn fig10_bins(plan: &StudyPlan, records: &[RunRecord]) -> Vec<Fig10Bin> {
    let cells = plan.cells();
    let mut out = Vec::new();
    for &planner in &plan.planners {
        for &historical in &plan.historical {
            let group: Vec<(usize, &RunRecord)> = records
                .iter()
                .filter_map(|r| {
                    let c = cells[plan.cell_of(r.index)];
                    (c.planner == planner && c.historical == historical).then_some((c.uavs, r))
                })
                .collect();
            let lengths = group.iter().flat_map(|(_, r)| r.true_perimeter_m.iter().copied());
            let (lo, hi) = lengths.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
            if lo > hi {
                continue;
            }
            let width = (hi - lo) / FIG10_BINS as f64;
            for &uavs in &plan.uavs {
                let mut n = [0usize; FIG10_BINS];
                let mut sum_len = [0.0f64; FIG10_BINS];
                let mut sum_eps = [0.0f64; FIG10_BINS];
                for (_, r) in group.iter().filter(|(u, _)| *u == uavs) {
                    for (len, eps) in r.true_perimeter_m.iter().zip(&r.eps_sws_m) {
                        let b = if width > 0.0 { (((len - lo) / width) as usize).min(FIG10_BINS - 1) } else { 0 };
                        n[b] += 1;
                        sum_len[b] += len;
                        sum_eps[b] += eps;
                    }
                }
                for b in 0..FIG10_BINS {
                    if n[b] == 0 {
                        continue;
                    }
                    out.push(Fig10Bin {
                        planner,
                        historical,
                        uavs,
                        bin: b,
                        lo_m: lo + b as f64 * width,
                        hi_m: if b + 1 == FIG10_BINS { hi } else { lo + (b + 1) as f64 * width },
                        n: n[b],
                        length_mean_m: sum_len[b] / n[b] as f64,
                        eps_mean_m: sum_eps[b] / n[b] as f64,
                    });
                }
            }
        }
    }
    out
}

/// `fig10.csv`: every non-empty bin (also those too small to be plotted).
pub fn fig10_csv(bins: &[Fig10Bin]) -> String {
    let mut s = String::from("historical,uavs,planner,bin,length_lo_m,length_hi_m,n,length_mean_m,eps_sws_mean_m\n");
    for b in bins {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            b.historical.letter(),
            b.uavs,
            b.planner.name(),
            b.bin,
            fmt_f64(b.lo_m),
            fmt_f64(b.hi_m),
            b.n,
            fmt_f64(b.length_mean_m),
            fmt_f64(b.eps_mean_m)
        ));
    }
    s
}

/// Least-squares slope of SWS ε_d against the true perimeter length over every (run, minute)
/// sample of a cell, in metres of error per kilometre of perimeter.
pub fn eps_slope_m_per_km(records: &[RunRecord]) -> Option<f64> {
    let xs: Vec<f64> = records.iter().flat_map(|r| r.true_perimeter_m.iter().map(|l| l / 1000.0)).collect();
    let ys: Vec<f64> = records.iter().flat_map(|r| r.eps_sws_m.iter().copied()).collect();
    linear_fit(&xs, &ys).map(|(m, _)| m)
}
