//! One full fire step (Huygens + domain edge + merge + loop clipping + eq. 4) against vertex
//! count, 1k to 64k, and the paper's 120-min fire end to end.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use firefront::field::FireInputs;
use firefront::fire::simulate::simulate;
use firefront::fire::{Front, StepParams};
use firefront::geometry::RediscretiseParams;
use firefront::math::{pt, Point};
use firefront::scenario::Scenario;
use std::hint::black_box;

/// A wavy ring of `n` vertices: lobes every 16 vertices make concave stretches whose fronts
/// cross (swallowtails), so clipping does real work every step.
fn wavy_ring(n: usize) -> Vec<Point> {
    let r0 = 2000.0 + n as f64 * 0.5; // keep the spacing ~ constant so eq. 4 adds little
    let lobes = (n / 16) as f64;
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let r = r0 * (1.0 + 0.01 * (lobes * a).sin());
            pt(12_500.0 + r * a.cos(), 12_500.0 + r * a.sin())
        })
        .collect()
}

fn step_vs_vertices(c: &mut Criterion) {
    let inputs = FireInputs::uniform(40.0, 3.0, 0.8);
    let p =
        StepParams { rediscretise: RediscretiseParams { omega_m: 50.0, merge_fraction: 0.1 }, ..StepParams::default() };
    let mut g = c.benchmark_group("fire_step");
    for &n in &[1024usize, 4096, 16_384, 65_536] {
        let ring = wavy_ring(n);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("wavy", n), &ring, |b, ring| {
            b.iter(|| {
                let mut f = Front::new(ring.clone(), 0.0);
                f.step(&inputs, &p);
                black_box(f.ring.len())
            })
        });
    }
    g.finish();
}

fn paper_fire(c: &mut Criterion) {
    let s = Scenario::paper();
    let inputs = s.true_inputs(s.seed).unwrap();
    let p = s.step_params();
    let mut g = c.benchmark_group("paper_fire");
    g.sample_size(20);
    g.bench_function("120min_seed1", |b| {
        b.iter(|| {
            let run = simulate(Front::new(s.ignition_ring(), 0.0), &inputs, &p, 120.0, 120.0, "true");
            black_box(run.front.ring.len())
        })
    });
    g.finish();
}

criterion_group!(benches, step_vs_vertices, paper_fire);
criterion_main!(benches);
