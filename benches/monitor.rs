//! The paper's default monitoring run (120 min, 3 UAVs, historical A, seed 1) end to end,
//! without file output: the study's unit of work (`mission::run_monitor`); and the same run
//! with the 256-member assimilating ensemble on the CPU, the UAVs planning on SWE (issue 11's
//! speed target: under 30 s on the project's 2-core machine).

use criterion::{criterion_group, criterion_main, Criterion};
use firefront::ensemble::BackendChoice;
use firefront::mission::swe::SweConfig;
use firefront::mission::{run_monitor, Historical, MonitorConfig, PlannerKind};
use firefront::scenario::Scenario;
use std::hint::black_box;

fn default_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("monitor");
    g.sample_size(10);
    let swe = SweConfig { members: 256, backend: BackendChoice::Cpu, plan_on_swe: true, ..SweConfig::default() };
    let runs = [
        (PlannerKind::Paper, None, ""),
        (PlannerKind::Circulate, None, ""),
        (PlannerKind::Paper, Some(swe), "swe256_cpu_"),
        (PlannerKind::Uncertainty, Some(swe), "swe256_cpu_"),
    ];
    for (planner, ensemble, tag) in runs {
        let cfg = MonitorConfig {
            scenario: Scenario::paper(),
            uavs: 3,
            historical: Historical::A,
            seed: 1,
            minutes: 120.0,
            planner,
            ensemble,
            landscape: None,
        };
        g.bench_function(format!("120min_3uavs_A_{tag}{}", planner.name()), |b| {
            b.iter(|| black_box(run_monitor(&cfg).unwrap().e_sws_m))
        });
    }
    g.finish();
}

criterion_group!(benches, default_run);
criterion_main!(benches);
