//! The ensemble backends: the Huygens kernel alone and whole steps (pack, kernel, transfers,
//! topology), CPU on one thread and on all threads, and the GPU when a real one is present
//! (FIREFRONT_BENCH_ANY_ADAPTER=1 lets lavapipe stand in). Throughput in member-vertex-steps.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use firefront::ensemble::bench::bench_ensemble;
use firefront::ensemble::{Backend, BackendChoice};
use std::hint::black_box;

const CASES: [(usize, usize); 3] = [(64, 1024), (1024, 1024), (4096, 1024)];

fn backends() -> Vec<(&'static str, Option<rayon::ThreadPool>, Backend)> {
    let mut v = vec![
        ("cpu-1", Some(rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("pool")), Backend::Cpu),
        ("cpu-all", None, Backend::Cpu),
    ];
    let choice = if std::env::var("FIREFRONT_BENCH_ANY_ADAPTER").as_deref() == Ok("1") {
        BackendChoice::Gpu
    } else {
        BackendChoice::Auto
    };
    if let Ok((b, _)) = Backend::select(choice) {
        if b.name() == "gpu" {
            v.push(("gpu", None, b));
        }
    }
    v
}

fn run_in<R: Send>(pool: &Option<rayon::ThreadPool>, f: impl FnOnce() -> R + Send) -> R {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

fn kernel(c: &mut Criterion) {
    let mut g = c.benchmark_group("ensemble_kernel");
    g.sample_size(10);
    for (name, pool, mut backend) in backends() {
        for &(m, v) in &CASES {
            let mut ens = bench_ensemble(m, v, 1);
            ens.pack();
            g.throughput(Throughput::Elements(ens.packed_vertices() as u64));
            g.bench_function(BenchmarkId::new(name, format!("{m}x{v}")), |b| {
                b.iter(|| run_in(&pool, || ens.run_kernel(&mut backend, 1).expect("kernel")));
                black_box(ens.moved_len());
            });
        }
    }
    g.finish();
}

fn end_to_end(c: &mut Criterion) {
    let mut g = c.benchmark_group("ensemble_step");
    g.sample_size(10);
    for (name, pool, mut backend) in backends() {
        for &(m, v) in &CASES {
            let ens0 = bench_ensemble(m, v, 1);
            g.throughput(Throughput::Elements((m * v) as u64));
            g.bench_function(BenchmarkId::new(name, format!("{m}x{v}")), |b| {
                b.iter_batched(
                    || ens0.clone(),
                    |mut e| {
                        run_in(&pool, || e.step(&mut backend).expect("step"));
                        black_box(e.vertex_count())
                    },
                    criterion::BatchSize::LargeInput,
                );
            });
        }
    }
    g.finish();
}

/// The landscape kernel on the CPU (all threads) over a random landscape (a fuel model drawn
/// per 100-m cell: the fuel beds change at nearly every cell a front crosses), with the
/// members' local factors on the rate and on the moistures (`LandParams.local_moisture`: a fuel
/// bed per run of vertices that share a row and a moisture step, where the rate mode takes one
/// per member and row from a table), and with fuel swaps (`ensemble::fuel_swap`, P 0.5: the
/// table's beds are the members' bed rows').
fn landscape_kernel(c: &mut Criterion) {
    use firefront::ensemble::fuel_swap;
    use firefront::ensemble::kernel::land::{huygens_step_landscape, LandInput};
    use firefront::ensemble::kernel::verify::random_landscape_case;
    let mut g = c.benchmark_group("landscape_kernel");
    g.sample_size(10);
    let case = random_landscape_case(7, 256, 3);
    g.throughput(Throughput::Elements(case.batch.vertices() as u64));
    let variants = [
        ("cpu-all/local-factor-rate", 0u32, false),
        ("cpu-all/local-factor-moisture", 1, false),
        ("cpu-all/local-factor-rate-fuel-swaps", 0, true),
    ];
    for (name, on_moisture, swaps) in variants {
        let mut layers = case.layers.clone();
        layers.params.local_moisture = on_moisture;
        let mut bed_rows = Vec::new();
        if swaps {
            let missing = fuel_swap::missing_codes(&layers.fuel_codes, &[]);
            layers = layers.with_fuel_swaps(&missing);
            bed_rows = fuel_swap::bed_rows(&layers, 7, case.members.len(), 0.5, &[]);
        }
        let land = LandInput { layers: (&layers, 1), moisture: &case.moisture, bed_rows: &bed_rows };
        let mut out = Vec::new();
        g.bench_function(BenchmarkId::new(name, format!("256x{}", case.batch.vertices() / 256)), |b| {
            b.iter(|| {
                huygens_step_landscape(
                    &case.batch,
                    &case.members,
                    &case.params,
                    &case.grid,
                    case.noise.as_ref(),
                    &land,
                    &mut out,
                );
                black_box(out.len())
            });
        });
    }
    g.finish();
}

criterion_group!(benches, kernel, end_to_end, landscape_kernel);
criterion_main!(benches);
