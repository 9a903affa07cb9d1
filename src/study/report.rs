//! `report.md`: the paper's claims about Fig. 9 and Fig. 10 (shared/spec/MODEL.md, "Figures to
//! reproduce"), each tested on the study's numbers and stated as HOLDS, FAILS or PARTLY, with
//! the numbers and the criterion used, so a reader can disagree with the criterion.
//!
//! Comparisons between estimators (SWS vs SWH, SWS vs MWU) are paired by run: the three
//! estimates come from the same run. Comparisons across UAV counts are paired by replicate when
//! the study's seeding is `paired` (same fires in every cell), and Welch two-sample otherwise.
//! All CIs are 95 %, Student t. Like every summary, the report holds no wall time or thread
//! count, so it is byte-identical however the study was split, interrupted or merged.

use crate::mission::{Estimator, Historical};
use crate::study::arm::Arm;
use crate::study::manifest::Manifest;
use crate::study::plan::{Seeding, StudyPlan};
use crate::study::records::RunRecord;
use crate::study::stats::{welch_diff, SampleStats};
use crate::study::summary::{cell_records, e_of, eps_slope_m_per_km, find, CellStats};
use std::fmt::Write;

/// "By far" in the claim "SWS beats SWH by far in A and C": mean SWH/SWS ratio over the UAV
/// counts of at least this.
pub const BY_FAR_RATIO: f64 = 2.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Holds,
    Partly,
    Fails,
    NotTested,
}

impl Verdict {
    fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "HOLDS",
            Verdict::Partly => "PARTLY",
            Verdict::Fails => "FAILS",
            Verdict::NotTested => "NOT TESTED",
        }
    }
    fn of(passed: usize, total: usize) -> Self {
        if total == 0 {
            Verdict::NotTested
        } else if passed == total {
            Verdict::Holds
        } else if passed == 0 {
            Verdict::Fails
        } else {
            Verdict::Partly
        }
    }
}

fn m(v: f64) -> String {
    format!("{v:.1}")
}

fn pm(s: &SampleStats) -> String {
    match s.ci95_half {
        Some(h) => format!("{} ± {}", m(s.mean), m(h)),
        None => m(s.mean),
    }
}

/// Paired difference `a − b` of two equally long series: mean and CI half-width.
fn paired(a: &[f64], b: &[f64]) -> SampleStats {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    SampleStats::of(&d)
}

fn diff_text(mean: f64, half: Option<f64>) -> String {
    match half {
        Some(h) => {
            let sig = if mean - h > 0.0 {
                "significant"
            } else if mean + h < 0.0 {
                "significant, wrong sign"
            } else {
                "not significant"
            };
            format!("{} m [{}, {}] ({sig})", m(mean), m(mean - h), m(mean + h))
        }
        None => format!("{} m (no CI: n < 2)", m(mean)),
    }
}

struct Ctx<'a> {
    plan: &'a StudyPlan,
    records: &'a [RunRecord],
    stats: &'a [CellStats],
}

impl Ctx<'_> {
    fn cell_index(&self, p: Arm, h: Historical, u: usize) -> usize {
        self.plan.cells().iter().position(|c| c.planner == p && c.historical == h && c.uavs == u).expect("cell")
    }
    fn values(&self, p: Arm, h: Historical, u: usize, est: Estimator) -> Vec<f64> {
        cell_records(self.plan, self.records, self.cell_index(p, h, u)).iter().map(|r| e_of(r, est)).collect()
    }
    fn stat(&self, p: Arm, h: Historical, u: usize, est: Estimator) -> SampleStats {
        find(self.stats, p, h, u, est).expect("stat").stats
    }
    fn sorted_uavs(&self) -> Vec<usize> {
        let mut u = self.plan.uavs.clone();
        u.sort_unstable();
        u
    }
}

/// The report for a complete study (records sorted by index, one per run).
pub fn report_md(manifest: &Manifest, plan: &StudyPlan, records: &[RunRecord], stats: &[CellStats]) -> String {
    let ctx = Ctx { plan, records, stats };
    let mut s = String::new();
    let list = |v: Vec<String>| v.join(", ");
    let _ = writeln!(s, "# firefront study report\n");
    let _ = writeln!(
        s,
        "Planners {}; historical scenarios {}; UAV counts {}; {} runs per cell, {} runs in all; \
         {} simulated minutes per run; study seed {} ({} seeding); scenario `{}`; firefront {}.\n",
        list(manifest.planners.clone()),
        list(manifest.historical.clone()),
        list(manifest.uavs.iter().map(|u| u.to_string()).collect()),
        plan.runs,
        plan.total_runs(),
        m(plan.minutes),
        plan.seed,
        plan.seeding.name(),
        manifest.scenario.name,
        manifest.firefront_version
    );
    if let Some(l) = &manifest.landscape {
        let p = l.fuel_moisture_pct;
        let _ = writeln!(
            s,
            "Every run burns on the landscape `{}` (fingerprint {}) by Rothermel's surface fire: true wind {} m/s \
             ({}) from {}°, true moistures {} % (1 h, 10 h, 100 h, herbaceous, woody), moisture forecast × {} (dead) \
             and × {} (live); the historical scenarios bias the wind forecast (docs/monitor-landscape.md).\n",
            l.source,
            l.fingerprint,
            m(l.wind_m_per_s),
            if l.wind_is_midflame { "midflame" } else { "20 ft" },
            m(l.wind_from_deg),
            p.iter().map(|v| m(*v)).collect::<Vec<_>>().join(", "),
            m(l.moisture_forecast_factor.0),
            m(l.moisture_forecast_factor.1),
        );
    }
    let _ = writeln!(
        s,
        "E_d is the paper's eq. (7): the mean over the run's minutes of ε_d (eq. 8), in metres. \
         Intervals are 95 % Student-t confidence intervals of the mean. Estimator differences are \
         paired by run; differences across UAV counts are {}. Per-cell statistics are in \
         `summary.csv`, the binned Fig. 10 data in `fig10.csv`.\n",
        match plan.seeding {
            Seeding::Paired => "paired by replicate (paired seeding: the same fires in every cell)",
            Seeding::Independent => "Welch two-sample (independent seeding)",
        }
    );
    if plan.historical.contains(&Historical::D) {
        let _ = writeln!(
            s,
            "Historical scenario D is not the paper's: its historical fields carry a spatially varying \
             error (R and U × smooth mean-one log-normal factors, θ + a smooth offset; the scenario's \
             `[historical] d_*` keys) instead of one factor. It counts in the claims about every \
             scenario; the \"by far\" criterion is about A and C only.\n"
        );
    }
    for &p in &plan.planners {
        planner_section(&ctx, p, &mut s);
    }
    s
}

/// One planner's part of the report: the E_d table, then each of the paper's claims with its
/// evidence and verdict.
fn planner_section(ctx: &Ctx, p: Arm, s: &mut String) {
    let plan = ctx.plan;
    let uavs = ctx.sorted_uavs();
    let _ = writeln!(s, "## Planner `{}`\n", p.name());

    // Table of E_d.
    let _ = writeln!(s, "| historical | UAVs | SWS E_d (m) | SWH E_d (m) | MWU E_d (m) | SWH/SWS | MWU/SWS |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for &h in &plan.historical {
        for &u in &uavs {
            let st: Vec<SampleStats> = Estimator::ALL.iter().map(|&e| ctx.stat(p, h, u, e)).collect();
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {:.2} | {:.2} |",
                h.letter(),
                u,
                pm(&st[0]),
                pm(&st[1]),
                pm(&st[2]),
                st[1].mean / st[0].mean,
                st[2].mean / st[0].mean
            );
        }
    }
    let _ = writeln!(s);

    let mut verdicts: Vec<Claim> = Vec::new();
    let mut details = String::new();

    claim_sws_beats_swh(ctx, p, &uavs, &mut details, &mut verdicts);

    claim_more_uavs_help(ctx, p, &uavs, &mut details, &mut verdicts);

    claim_sws_beats_mwu(ctx, p, &uavs, &mut details, &mut verdicts);

    claim_error_grows_with_length(ctx, p, &uavs, &mut details, &mut verdicts);

    let _ = writeln!(s, "### Verdicts\n");
    let _ = writeln!(s, "| paper's claim | verdict | evidence |");
    let _ = writeln!(s, "|---|---|---|");
    for (claim, v, ev) in &verdicts {
        let _ = writeln!(s, "| {claim} | {} | {ev} |", v.word());
    }
    let _ = writeln!(s);
    s.push_str(&details);
}

/// A claim of the paper, its verdict and the evidence in words.
type Claim = (String, Verdict, String);

/// Claim 1: SWS beats SWH in every scenario (by far in A and C).
fn claim_sws_beats_swh(ctx: &Ctx, p: Arm, uavs: &[usize], details: &mut String, verdicts: &mut Vec<Claim>) {
    let plan = ctx.plan;
    let mut pass = 0;
    let mut total = 0;
    let mut sig = 0;
    let _ = writeln!(details, "### Claim 1: SWS beats SWH in every scenario (by far in A and C)\n");
    let _ = writeln!(
        details,
        "Criterion: in every cell mean E_d(SWS) < mean E_d(SWH). Paired difference SWH − SWS per cell:\n"
    );
    for &h in &plan.historical {
        for &u in uavs {
            let d = paired(&ctx.values(p, h, u, Estimator::Swh), &ctx.values(p, h, u, Estimator::Sws));
            total += 1;
            pass += usize::from(d.mean > 0.0);
            sig += usize::from(d.ci95_low().is_some_and(|l| l > 0.0));
            let _ = writeln!(details, "- {} with {} UAV(s): {}", h.letter(), u, diff_text(d.mean, d.ci95_half));
        }
    }
    let v = Verdict::of(pass, total);
    let ev = format!("SWS lower in {pass} of {total} cells ({sig} significant at 95 %)");
    let _ = writeln!(details, "\n{}: {ev}.\n", v.word());
    verdicts.push(("SWS beats SWH in every scenario and UAV count".into(), v, ev));

    // By far in A and C (ratio), and less so in B.
    let ratio = |h: Historical| -> f64 {
        uavs.iter()
            .map(|&u| ctx.stat(p, h, u, Estimator::Swh).mean / ctx.stat(p, h, u, Estimator::Sws).mean)
            .sum::<f64>()
            / uavs.len() as f64
    };
    let far: Vec<Historical> =
        [Historical::A, Historical::C].into_iter().filter(|h| plan.historical.contains(h)).collect();
    let _ = writeln!(
        details,
        "\"By far\" criterion: mean over UAV counts of SWH/SWS ≥ {BY_FAR_RATIO:.1} in A and C{}.\n",
        if plan.historical.contains(&Historical::B) { ", and larger than in B" } else { "" }
    );
    let mut parts = Vec::new();
    for &h in &plan.historical {
        parts.push(format!("{} {:.2}", h.letter(), ratio(h)));
    }
    let b_ratio = plan.historical.contains(&Historical::B).then(|| ratio(Historical::B));
    let ok = far.iter().filter(|&&h| ratio(h) >= BY_FAR_RATIO && b_ratio.is_none_or(|b| ratio(h) > b)).count();
    let v = Verdict::of(ok, far.len());
    let ev = if far.is_empty() {
        format!("A and C are not in this study; mean SWH/SWS ratio: {}", parts.join(", "))
    } else {
        format!("mean SWH/SWS ratio: {}", parts.join(", "))
    };
    let _ = writeln!(details, "{}: {ev}.\n", v.word());
    verdicts.push(("SWS beats SWH by far in A and C".into(), v, ev));
}

/// Claim 2: SWS improves with more UAVs.
fn claim_more_uavs_help(ctx: &Ctx, p: Arm, uavs: &[usize], details: &mut String, verdicts: &mut Vec<Claim>) {
    let plan = ctx.plan;
    let _ = writeln!(details, "### Claim 2: SWS improves with more UAVs\n");
    if uavs.len() < 2 {
        let _ = writeln!(details, "NOT TESTED: the study has one UAV count.\n");
        verdicts.push(("SWS improves with more UAVs".into(), Verdict::NotTested, "one UAV count".into()));
    } else {
        let (lo, hi) = (uavs[0], *uavs.last().expect("uavs"));
        let _ = writeln!(
            details,
            "Criterion: per historical scenario, mean E_d(SWS) with {hi} UAVs below mean E_d(SWS) with \
             {lo}; whether the difference is significant at 95 % and whether the means fall at every step \
             are reported too.\n"
        );
        let mut pass = 0;
        let mut sig = 0;
        let mut mono = 0;
        for &h in &plan.historical {
            let means: Vec<f64> = uavs.iter().map(|&u| ctx.stat(p, h, u, Estimator::Sws).mean).collect();
            let monotone = means.windows(2).all(|w| w[1] < w[0]);
            let (a, b) = (ctx.values(p, h, lo, Estimator::Sws), ctx.values(p, h, hi, Estimator::Sws));
            let (mean, half) = match plan.seeding {
                Seeding::Paired if a.len() == b.len() => {
                    let d = paired(&a, &b);
                    (d.mean, d.ci95_half)
                }
                _ => welch_diff(&a, &b),
            };
            pass += usize::from(mean > 0.0);
            sig += usize::from(half.is_some_and(|hw| mean - hw > 0.0));
            mono += usize::from(monotone);
            let _ = writeln!(
                details,
                "- {}: SWS means {} m for {} UAVs ({}); E({lo}) − E({hi}) = {}",
                h.letter(),
                means.iter().map(|v| m(*v)).collect::<Vec<_>>().join(" → "),
                uavs.iter().map(|u| u.to_string()).collect::<Vec<_>>().join(", "),
                if monotone { "falls at every step" } else { "not monotone" },
                diff_text(mean, half)
            );
        }
        let n = plan.historical.len();
        let v = Verdict::of(pass, n);
        let ev = format!(
            "lower with {hi} than with {lo} UAVs in {pass} of {n} scenarios ({sig} significant at 95 %); \
             falls at every step in {mono} of {n}"
        );
        let _ = writeln!(details, "\n{}: {ev}.\n", v.word());
        verdicts.push(("SWS improves with more UAVs".into(), v, ev));
    }
}

/// Claim 3: SWS beats MWU; MWU needs more UAVs to match it.
fn claim_sws_beats_mwu(ctx: &Ctx, p: Arm, uavs: &[usize], details: &mut String, verdicts: &mut Vec<Claim>) {
    let plan = ctx.plan;
    let _ = writeln!(details, "### Claim 3: SWS beats MWU (MWU needs more UAVs to match it)\n");
    let _ = writeln!(
        details,
        "Criterion: in every cell mean E_d(SWS) < mean E_d(MWU). Paired difference MWU − SWS per cell:\n"
    );
    let (mut pass, mut total, mut sig) = (0, 0, 0);
    for &h in &plan.historical {
        for &u in uavs {
            let d = paired(&ctx.values(p, h, u, Estimator::Mwu), &ctx.values(p, h, u, Estimator::Sws));
            total += 1;
            pass += usize::from(d.mean > 0.0);
            sig += usize::from(d.ci95_low().is_some_and(|l| l > 0.0));
            let _ = writeln!(details, "- {} with {} UAV(s): {}", h.letter(), u, diff_text(d.mean, d.ci95_half));
        }
    }
    let _ = writeln!(details, "\nUAVs MWU needs to match SWS with k UAVs (smallest count with E(MWU) ≤ E(SWS, k)):\n");
    for &h in &plan.historical {
        let parts: Vec<String> = uavs
            .iter()
            .map(|&k| {
                let target = ctx.stat(p, h, k, Estimator::Sws).mean;
                match uavs.iter().find(|&&j| ctx.stat(p, h, j, Estimator::Mwu).mean <= target) {
                    Some(j) => format!("k={k}: {j}"),
                    None => format!("k={k}: more than {}", uavs.last().expect("uavs")),
                }
            })
            .collect();
        let _ = writeln!(details, "- {}: {}", h.letter(), parts.join("; "));
    }
    let v = Verdict::of(pass, total);
    let ev = format!("SWS lower in {pass} of {total} cells ({sig} significant at 95 %)");
    let _ = writeln!(details, "\n{}: {ev}.\n", v.word());
    verdicts.push(("SWS beats MWU".into(), v, ev));
}

/// Claim 4: error grows with perimeter length, less so with more UAVs.
fn claim_error_grows_with_length(ctx: &Ctx, p: Arm, uavs: &[usize], details: &mut String, verdicts: &mut Vec<Claim>) {
    let plan = ctx.plan;
    let _ = writeln!(details, "### Claim 4: error grows with perimeter length, less so with more UAVs\n");
    let _ = writeln!(
        details,
        "Criterion: the least-squares slope of SWS ε_d against the true perimeter length, over every \
         (run, minute) sample of a cell, is positive in every cell; and per historical scenario it is \
         smaller with the most UAVs than with the fewest. Slopes in m of error per km of perimeter:\n"
    );
    let mut grows = 0;
    let mut total = 0;
    let mut less = 0;
    for &h in &plan.historical {
        let slopes: Vec<Option<f64>> = uavs
            .iter()
            .map(|&u| eps_slope_m_per_km(cell_records(ctx.plan, ctx.records, ctx.cell_index(p, h, u))))
            .collect();
        for sl in &slopes {
            total += 1;
            grows += usize::from(sl.is_some_and(|v| v > 0.0));
        }
        let first = slopes.first().copied().flatten();
        let last = slopes.last().copied().flatten();
        let smaller = uavs.len() > 1 && matches!((first, last), (Some(a), Some(b)) if b < a);
        less += usize::from(smaller);
        let _ = writeln!(
            details,
            "- {}: {}",
            h.letter(),
            uavs.iter()
                .zip(&slopes)
                .map(|(u, sl)| format!("{u} UAV(s) {}", sl.map_or("n/a".into(), |v| format!("{v:.2}"))))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let v = Verdict::of(grows, total);
    let ev = format!("positive slope in {grows} of {total} cells");
    let _ = writeln!(details, "\nGrowth with length: {}: {ev}.", v.word());
    verdicts.push(("SWS error grows with perimeter length".into(), v, ev));
    let n = if uavs.len() > 1 { plan.historical.len() } else { 0 };
    let v = Verdict::of(less, n);
    let ev = if n == 0 {
        "one UAV count".to_string()
    } else {
        format!("slope smaller with {} than with {} UAVs in {less} of {n} scenarios", uavs.last().unwrap(), uavs[0])
    };
    let _ = writeln!(details, "Less so with more UAVs: {}: {ev}.\n", v.word());
    verdicts.push(("... and grows less with more UAVs".into(), v, ev));
}
