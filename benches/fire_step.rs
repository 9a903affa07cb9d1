//! One full fire step (Huygens + domain edge + merge + loop clipping + eq. 4) against vertex
//! count, 1k to 64k, and the paper's 120-min fire end to end.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use firefront::field::{CellPartition, FireInputs};
use firefront::fire::front::huygens_displacements;
use firefront::fire::simulate::simulate;
use firefront::fire::{Front, StepParams};
use firefront::geometry::RediscretiseParams;
use firefront::math::{pt, Point};
use firefront::scenario::Scenario;
use std::hint::black_box;
use std::sync::Arc;

/// A wavy front of `n` vertices 10 m apart: lobes 160 m long and 40 m deep, so its concave
/// stretches (curvature radius ~16 m) cross themselves within a few steps and clipping does real
/// work, as on a real front in heterogeneous fuel.
pub fn wavy_ring(n: usize) -> Vec<Point> {
    let r0 = 10.0 * n as f64 / std::f64::consts::TAU;
    let lobes = (n / 16) as f64;
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let r = r0 + 20.0 * (lobes * a).sin();
            pt(r0 + 100.0 + r * a.cos(), r0 + 100.0 + r * a.sin())
        })
        .collect()
}

/// A checkerboard of 150 m cells alternating 10 and 80 m/min over the wavy front: arms race past
/// slow cells and cross, so most steps need loop clipping.
fn checkerboard(side_m: f64) -> FireInputs {
    let k = (side_m / 150.0) as usize + 1;
    let cuts: Vec<f64> = (1..k).map(|i| i as f64 * 150.0).collect();
    let values = (0..k * k).map(|c| if (c / k + c % k).is_multiple_of(2) { 10.0 } else { 80.0 }).collect();
    let mut inputs = FireInputs::uniform(40.0, 3.0, 0.8);
    inputs.ros_m_per_min = Arc::new(CellPartition { x_cuts_m: cuts.clone(), y_cuts_m: cuts, values });
    inputs
}

fn step_vs_vertices(c: &mut Criterion) {
    let p = StepParams {
        rediscretise: RediscretiseParams { omega_m: 50.0, merge_fraction: 0.1 },
        domain_m: 1e6,
        ..StepParams::default()
    };
    let mut g = c.benchmark_group("fire_step");
    for &n in &[1024usize, 4096, 16_384, 65_536] {
        let ring = wavy_ring(n);
        let inputs = checkerboard(2.0 * 10.0 * n as f64 / std::f64::consts::TAU + 400.0);
        // advance a few steps so the front is crossing itself when measured
        let mut start = Front::new(ring, 0.0);
        for _ in 0..6 {
            start.step(&inputs, &p);
        }
        let crossing = !firefront::geometry::is_simple(
            &start
                .ring
                .iter()
                .zip(huygens_displacements(&start.ring, &inputs, start.t_min, &p))
                .map(|(q, d)| q + d)
                .collect::<Vec<_>>(),
        );
        eprintln!("fire_step n={n}: {} vertices at the measured step, clipping needed: {crossing}", start.ring.len());
        g.throughput(Throughput::Elements(start.ring.len() as u64));
        g.bench_with_input(BenchmarkId::new("checkerboard", n), &start, |b, start| {
            b.iter(|| {
                let mut f = start.clone();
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
