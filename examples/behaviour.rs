//! Behaviour of the monitoring system averaged over seeds: mean E_d of SWS, SWH and MWU per
//! (historical scenario, number of UAVs), the paper's Fig. 9 in a table.
//!
//! ```text
//! cargo run --release --example behaviour -- [first_seed] [seeds] [planner] [minutes] [uavs list] [hist list] [altitude_min_m]
//! cargo run --release --example behaviour -- 1000 10 paper 120 1,3,5 A,B,C
//! ```
//! Runs in parallel over rayon's threads (RAYON_NUM_THREADS); the per-run wall time is reported.

use firefront::mission::{run_monitor, Historical, MonitorConfig, PlannerKind};
use firefront::scenario::Scenario;
use rayon::prelude::*;

/// (historical, UAVs, seed, E_sws, E_swh, E_mwu, wall s)
type Run = (Historical, usize, u64, f64, f64, f64, f64);

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let first: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let n: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let planner = args.get(3).and_then(|s| PlannerKind::parse(s)).unwrap_or(PlannerKind::Paper);
    let minutes: f64 = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(120.0);
    let uavs: Vec<usize> = args
        .get(5)
        .map(|s| s.split(',').filter_map(|x| x.parse().ok()).collect())
        .unwrap_or_else(|| vec![1, 2, 3, 4, 5]);
    let hists: Vec<Historical> = args
        .get(6)
        .map(|s| s.split(',').filter_map(Historical::parse).collect())
        .unwrap_or_else(|| vec![Historical::A, Historical::B, Historical::C]);
    // optional: override [uavs] altitude_min_m (to test how much the FOV size matters)
    let mut scenario = Scenario::paper();
    if let Some(z) = args.get(7).and_then(|s| s.parse::<f64>().ok()) {
        scenario.uavs.altitude_min_m = z;
        scenario.uavs.altitude_max_m = scenario.uavs.altitude_max_m.max(z);
    }
    let mut jobs = Vec::new();
    for &h in &hists {
        for &m in &uavs {
            for seed in first..first + n {
                jobs.push((h, m, seed));
            }
        }
    }
    let t0 = std::time::Instant::now();
    let results: Vec<Run> = jobs
        .par_iter()
        .map(|&(h, m, seed)| {
            let cfg = MonitorConfig {
                scenario: scenario.clone(),
                uavs: m,
                historical: h,
                seed,
                minutes,
                planner,
                ensemble: None,
                landscape: None,
            };
            let o = run_monitor(&cfg).expect("run");
            (h, m, seed, o.e_sws_m, o.e_swh_m, o.e_mwu_m, o.wall_s)
        })
        .collect();
    let total = t0.elapsed().as_secs_f64();
    println!(
        "planner {}, seeds {}..{}, {} min, altitude {}–{} m",
        planner.name(),
        first,
        first + n - 1,
        minutes,
        scenario.uavs.altitude_min_m,
        scenario.uavs.altitude_max_m
    );
    println!("hist uavs |  E_sws   E_swh   E_mwu (m, mean)  | sws<swh sws<mwu | wall/run s");
    for &h in &hists {
        for &m in &uavs {
            let r: Vec<_> = results.iter().filter(|x| x.0 == h && x.1 == m).collect();
            let k = r.len() as f64;
            let mean = |f: &dyn Fn(&&Run) -> f64| r.iter().map(f).sum::<f64>() / k;
            let (s, w, u, wall) = (mean(&|x| x.3), mean(&|x| x.4), mean(&|x| x.5), mean(&|x| x.6));
            let beats_h = r.iter().filter(|x| x.3 < x.4).count();
            let beats_m = r.iter().filter(|x| x.3 < x.5).count();
            println!(
                "  {}    {}  | {:7.1} {:7.1} {:7.1}          |  {:2}/{:<2}   {:2}/{:<2}  | {:.3}",
                h.letter(),
                m,
                s,
                w,
                u,
                beats_h,
                r.len(),
                beats_m,
                r.len(),
                wall
            );
        }
    }
    println!("{} runs in {:.1} s wall ({} threads)", results.len(), total, rayon::current_num_threads());
}
