//! The assimilating ensemble's part of `report.md` (issue 11): per cell (historical scenario ×
//! UAV count), does SWE beat SWS, and which arm wins; over each historical scenario, is the
//! ensemble calibrated.
//!
//! The baseline of a cell is, replicate by replicate, the smaller E_sws of the arms `paper` and
//! `circulate` (each its own run on the same seed, the UAVs planning on SWS) — or, when the study
//! has neither, the E_sws of the same run. SWE's arm is `ensemble:uncertainty` when the study has
//! it, else its first arm that plans on SWE. Differences are paired by replicate, so the study's
//! seeding must be `paired` for the pairing to mean the same fire. The calibration targets are
//! the issue's: spread/skill in [0.8, 1.2], P10–P90 coverage in [0.7, 0.9].

use crate::mission::{Historical, PlannerKind};
use crate::study::arm::{Arm, PlanOn};
use crate::study::plan::StudyPlan;
use crate::study::records::RunRecord;
use crate::study::stats::SampleStats;
use crate::study::summary::cell_records;
use std::collections::BTreeMap;
use std::fmt::Write;

/// Cells SWE must win, out of 20, in the target.
const TARGET_CELLS: usize = 17;

fn cell_values(
    plan: &StudyPlan,
    records: &[RunRecord],
    arm: Arm,
    h: Historical,
    u: usize,
    swe: bool,
) -> BTreeMap<usize, f64> {
    let Some(ci) = plan.cells().iter().position(|c| c.planner == arm && c.historical == h && c.uavs == u) else {
        return BTreeMap::new();
    };
    cell_records(plan, records, ci)
        .iter()
        .filter_map(|r| {
            let v = if swe { r.swe.as_ref().map(|w| w.e_swe_m) } else { Some(r.e_sws_m) };
            v.map(|v| (r.replicate, v))
        })
        .collect()
}

fn fmt_stat(s: &SampleStats) -> String {
    match s.ci95_half {
        Some(h) => format!("{:.1} ± {:.1}", s.mean, h),
        None => format!("{:.1}", s.mean),
    }
}

/// The section, or an empty string when no arm of the study plans on SWE.
pub fn swe_section(plan: &StudyPlan, records: &[RunRecord]) -> String {
    let swe_arms: Vec<Arm> = plan.planners.iter().copied().filter(|a| a.plan_on == PlanOn::Swe).collect();
    let Some(&target) = swe_arms.iter().find(|a| a.planner == PlannerKind::Uncertainty).or_else(|| swe_arms.first())
    else {
        return String::new();
    };
    let baselines: Vec<Arm> = [Arm::sws(PlannerKind::Paper), Arm::sws(PlannerKind::Circulate)]
        .into_iter()
        .filter(|a| plan.planners.contains(a))
        .collect();
    let mut uavs = plan.uavs.clone();
    uavs.sort_unstable();
    let mut s = String::new();
    let base_name = if baselines.is_empty() {
        "SWS of the same run".to_string()
    } else {
        format!(
            "min over {} of E_sws",
            baselines.iter().map(|a| format!("`{}`", a.name())).collect::<Vec<_>>().join(", ")
        )
    };
    let _ = writeln!(s, "## Assimilating ensemble (SWE)\n");
    let _ = writeln!(
        s,
        "SWE arm: `{}`. Baseline per replicate: {base_name}. Differences SWE − baseline are paired by \
         replicate (95 % CI). The winner of a cell is the arm with the lowest mean E_d of the estimate its \
         UAVs plan on (E_swe for `ensemble:` arms, E_sws otherwise).\n",
        target.name()
    );
    let _ = writeln!(
        s,
        "| historical | UAVs | baseline E_sws (m) | SWE E_swe (m) | SWE − baseline (m) | SWE beats SWS | winner |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    let (mut cells, mut wins, mut significant) = (0usize, 0usize, 0usize);
    for &h in &plan.historical {
        for &u in &uavs {
            let swe = cell_values(plan, records, target, h, u, true);
            let base: BTreeMap<usize, f64> = if baselines.is_empty() {
                cell_values(plan, records, target, h, u, false)
            } else {
                let per: Vec<BTreeMap<usize, f64>> =
                    baselines.iter().map(|&a| cell_values(plan, records, a, h, u, false)).collect();
                per[0]
                    .keys()
                    .filter_map(|r| {
                        let vs: Option<Vec<f64>> = per.iter().map(|m| m.get(r).copied()).collect();
                        vs.map(|v| (*r, v.into_iter().fold(f64::INFINITY, f64::min)))
                    })
                    .collect()
            };
            let d: Vec<f64> = swe.iter().filter_map(|(r, v)| base.get(r).map(|b| v - b)).collect();
            if d.is_empty() {
                continue;
            }
            cells += 1;
            let ds = SampleStats::of(&d);
            let beats = ds.mean < 0.0;
            let sig = ds.ci95_high().is_some_and(|hi| hi < 0.0);
            wins += beats as usize;
            significant += sig as usize;
            // the winner: lowest mean of each arm's own estimate
            let winner = plan
                .planners
                .iter()
                .filter_map(|&a| {
                    let v = cell_values(plan, records, a, h, u, a.plan_on == PlanOn::Swe);
                    (!v.is_empty()).then(|| (a, v.values().sum::<f64>() / v.len() as f64))
                })
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .map_or("-", |(a, _)| a.name());
            let interval = match (ds.ci95_low(), ds.ci95_high()) {
                (Some(lo), Some(hi)) => format!("{:.1} [{:.1}, {:.1}]", ds.mean, lo, hi),
                _ => format!("{:.1}", ds.mean),
            };
            let base_v: Vec<f64> = base.values().copied().collect();
            let swe_v: Vec<f64> = swe.values().copied().collect();
            let _ = writeln!(
                s,
                "| {} | {u} | {} | {} | {interval} | {} | `{winner}` |",
                h.letter(),
                fmt_stat(&SampleStats::of(&base_v)),
                fmt_stat(&SampleStats::of(&swe_v)),
                if sig {
                    "yes (significant)"
                } else if beats {
                    "yes"
                } else {
                    "no"
                }
            );
        }
    }
    let _ = writeln!(
        s,
        "\nSWE below the baseline in **{wins} of {cells}** cells ({significant} significant at 95 %); \
         the issue's target is at least {TARGET_CELLS} of the 20 cells of A, B, C, D × 1–5 UAVs.\n"
    );
    // calibration per historical scenario, over every run that had an ensemble planned on
    let _ = writeln!(s, "### Calibration (runs of `ensemble:` arms)\n");
    let _ = writeln!(
        s,
        "| historical | runs | spread/skill, pooled | mean of the runs' ratios | P10–P90 coverage | front CRPS (m) | calibrated | after the first look: spread/skill pooled, coverage |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for &h in &plan.historical {
        let runs: Vec<&RunRecord> = records
            .iter()
            .filter(|r| r.historical == h.letter() && Arm::parse(&r.planner).is_some_and(|a| a.plan_on == PlanOn::Swe))
            .collect();
        let w: Vec<_> = runs.iter().filter_map(|r| r.swe.as_ref()).collect();
        if w.is_empty() {
            continue;
        }
        let mean =
            |f: &dyn Fn(&crate::study::records::SweRecord) -> f64| w.iter().map(|x| f(x)).sum::<f64>() / w.len() as f64;
        let (mean_ratio, cov, crps) =
            (mean(&|x| x.spread_skill_ratio), mean(&|x| x.band_coverage), mean(&|x| x.crps_front_m));
        // the ratio over the runs pools their squares (runs of a study have the same minutes);
        // older records have none: the mean of their ratios then stands in, marked
        let pooled = pooled_ratio(w.iter().map(|x| (x.spread_ms_m2, x.skill_ms_m2)));
        let ratio = pooled.unwrap_or(mean_ratio);
        let ok = (0.8..=1.2).contains(&ratio) && (0.7..=0.9).contains(&cov);
        // the minutes before a FOV first showed the fire are the prior's alone
        let after: Vec<(f64, f64)> = w
            .iter()
            .filter_map(|x| Some((x.spread_skill_ratio_after_first_look?, x.band_coverage_after_first_look?)))
            .collect();
        let after = if after.is_empty() {
            "—".to_string()
        } else {
            let k = after.len() as f64;
            let (r, c) = after.iter().fold((0.0, 0.0), |(r, c), x| (r + x.0 / k, c + x.1 / k));
            let r = pooled_ratio(w.iter().map(|x| (x.spread_ms_after_first_look_m2, x.skill_ms_after_first_look_m2)))
                .unwrap_or(r);
            format!("{r:.2}, {:.0} % ({} runs)", 100.0 * c, after.len())
        };
        let shown = match pooled {
            Some(r) => format!("{r:.2}"),
            None => "— (records without the squares)".to_string(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {shown} | {mean_ratio:.2} | {:.0} % | {crps:.1} | {} | {after} |",
            h.letter(),
            w.len(),
            100.0 * cov,
            if ok { "yes" } else { "no" }
        );
    }
    let _ = writeln!(
        s,
        "\nThe ratio over a scenario's runs is pooled: the RMS spread over every minute of every run over the \
         RMS skill likewise, which is 1 in expectation for a calibrated ensemble. The mean of the runs' own \
         ratios (beside it) is biased high: a run whose error happened to be small has a large ratio \
         (Fortin et al. 2014, J. Hydrometeor. 15, on the spread-error relation as one of averages). The \
         verdict takes the pooled ratio and the mean coverage.\n"
    );
    s
}

/// √(Σ spread² / Σ skill²) over runs given each run's mean squares; None if any run lacks them,
/// there are none, or the skill is 0.
fn pooled_ratio(runs: impl Iterator<Item = (Option<f64>, Option<f64>)>) -> Option<f64> {
    let (mut spread, mut skill, mut n) = (0.0, 0.0, 0usize);
    for (a, b) in runs {
        spread += a?;
        skill += b?;
        n += 1;
    }
    (n > 0 && skill > 0.0).then(|| (spread / skill).sqrt())
}

#[cfg(test)]
mod tests {
    use super::pooled_ratio;

    #[test]
    fn the_pooled_ratio_is_the_ratio_of_the_summed_squares_not_the_mean_of_ratios() {
        // one run too narrow (0.5), one too wide (2): the mean of ratios says 1.25, but the
        // second run's error was simply small; together the spread is under the error
        let runs = [(Some(1.0), Some(4.0)), (Some(1.0), Some(0.25))];
        let r = pooled_ratio(runs.into_iter()).unwrap();
        assert!((r - (2.0f64 / 4.25).sqrt()).abs() < 1e-15, "{r}");
        assert_eq!(pooled_ratio([(Some(1.0), Some(1.0)), (None, Some(1.0))].into_iter()), None, "a run lacks them");
        assert_eq!(pooled_ratio(std::iter::empty()), None);
        assert_eq!(pooled_ratio([(Some(1.0), Some(0.0))].into_iter()), None, "no skill: no ratio");
    }
}
