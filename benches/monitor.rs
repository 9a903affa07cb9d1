//! The paper's default monitoring run (120 min, 3 UAVs, historical A, seed 1) end to end,
//! without file output: the study's unit of work (`mission::run_monitor`).

use criterion::{criterion_group, criterion_main, Criterion};
use firefront::mission::{run_monitor, Historical, MonitorConfig, PlannerKind};
use firefront::scenario::Scenario;
use std::hint::black_box;

fn default_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("monitor");
    g.sample_size(10);
    for planner in [PlannerKind::Paper, PlannerKind::Circulate] {
        let cfg = MonitorConfig {
            scenario: Scenario::paper(),
            uavs: 3,
            historical: Historical::A,
            seed: 1,
            minutes: 120.0,
            planner,
            ensemble: None,
        };
        g.bench_function(format!("120min_3uavs_A_{}", planner.name()), |b| {
            b.iter(|| black_box(run_monitor(&cfg).unwrap().e_sws_m))
        });
    }
    g.finish();
}

criterion_group!(benches, default_run);
criterion_main!(benches);
