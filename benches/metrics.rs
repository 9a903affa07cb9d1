//! The metrics on fire-sized rings (formerly the ignored timing prints of
//! tests/metrics_timing.rs): eq. (8) ε_d, the O(N·M) brute-force evaluation it replaces (for the
//! speed-up), `score()` with every metric, and the segment index's build and query costs.
//! Before timing, each size checks the indexed ε_d against the brute force, so a
//! fast-but-wrong index cannot pass: `cargo bench --bench metrics`.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use firefront::geometry::SegmentIndex;
use firefront::math::{pt, Point, Vector};
use firefront::metrics::{eps_d, eps_d_indexed, score};
use std::hint::black_box;
use std::time::Duration;

/// A wiggly fire-like ring of `n` vertices around (10 km, 10 km).
fn fire(n: usize, r_m: f64, phase: f64) -> Vec<Point> {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = r_m * (1.0 + 0.25 * (3.0 * a + phase).sin() + 0.05 * (17.0 * a).cos());
            pt(10_000.0 + r * a.cos(), 10_000.0 + r * a.sin())
        })
        .collect()
}

/// eq. (8) by brute force: every segment of the truth against every normal line.
fn brute_eps_d(est: &[Point], truth: &[Point]) -> f64 {
    let (n, m) = (est.len(), truth.len());
    let cross = |u: Vector, v: Vector| u.x * v.y - u.y * v.x;
    let mut sum = 0.0;
    for i in 0..n {
        let (a, b) = (est[i], est[(i + 1) % n]);
        let mid = Point::from((a.coords + b.coords) * 0.5);
        let e = (b - a).normalize();
        let d = Vector::new(-e.y, e.x);
        let mut best = f64::INFINITY;
        for j in 0..m {
            let (p, q) = (truth[j], truth[(j + 1) % m]);
            let f = q - p;
            let den = cross(d, f);
            if den.abs() < 1e-15 {
                continue;
            }
            let w = p - mid;
            let (t, s) = (cross(w, f) / den, cross(w, d) / den);
            if (-1e-12..=1.0 + 1e-12).contains(&s) {
                best = best.min(t.abs());
            }
        }
        if !best.is_finite() {
            best = firefront::metrics::nearest_distance(mid, truth);
        }
        sum += best;
    }
    sum / n as f64
}

const SIZES: [(usize, usize); 4] = [(100, 100), (500, 2000), (2000, 2000), (2000, 5000)];

fn metrics(c: &mut Criterion) {
    let mut g = c.benchmark_group("metrics");
    g.sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    for (n_est, n_truth) in SIZES {
        let truth = fire(n_truth, 2000.0, 0.0);
        let est = fire(n_est, 1800.0, 0.7);
        let (fast, brute) = (eps_d(&est, &truth).eps_d_m, brute_eps_d(&est, &truth));
        assert!((fast - brute).abs() < 1e-9 * (1.0 + brute), "{n_est}x{n_truth}: {fast} vs brute force {brute}");
        let id = format!("{n_est}x{n_truth}");
        g.bench_with_input(BenchmarkId::new("eps_d", &id), &(), |b, _| b.iter(|| black_box(eps_d(&est, &truth))));
        g.bench_with_input(BenchmarkId::new("eps_d_brute_force", &id), &(), |b, _| {
            b.iter(|| black_box(brute_eps_d(&est, &truth)))
        });
        g.bench_with_input(BenchmarkId::new("score", &id), &(), |b, _| b.iter(|| black_box(score(&est, &truth))));
    }
    g.finish();
}

fn segment_index(c: &mut Criterion) {
    let mut g = c.benchmark_group("segment_index");
    g.sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    let truth = fire(2000, 2000.0, 0.0);
    let est = fire(2000, 1800.0, 0.7);
    g.bench_function("build_2000", |b| b.iter(|| black_box(SegmentIndex::from_ring(&truth))));
    let idx = SegmentIndex::from_ring(&truth);
    g.bench_function("eps_d_queries_2000", |b| b.iter(|| black_box(eps_d_indexed(&est, &idx))));
    g.bench_function("nearest_2000", |b| {
        b.iter(|| {
            for p in &est {
                black_box(idx.nearest(*p));
            }
        })
    });
    g.finish();
}

/// The members' normal offsets from a reference front, as the assimilating ensemble takes
/// them every analysis and every minute (its P50, its calibration, the front update beyond
/// the FOVs): 256 fronts of 1500 vertices, each a little off the 1500-vertex reference.
fn front_offsets(c: &mut Criterion) {
    use firefront::assimilation::front_offsets::{normal_offsets, IndexedFronts};
    let mut g = c.benchmark_group("front_offsets");
    g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    let reference = fire(1500, 2000.0, 0.0);
    let members: Vec<Vec<Point>> =
        (0..256).map(|m| fire(1500, 2000.0 * (0.97 + 0.06 * (m as f64 / 255.0)), 0.05 * (m as f64).sin())).collect();
    let fronts = IndexedFronts::new(members.iter().map(Vec::as_slice).collect());
    // the offsets are those of the plain nearest-crossing query
    let rows = normal_offsets(&reference, &fronts);
    for (i, row) in rows.iter().enumerate().step_by(97) {
        let nrm = firefront::assimilation::front_offsets::vertex_normal(&reference, i);
        for (m, &d) in row.iter().enumerate().step_by(31) {
            let want = SegmentIndex::from_ring(&members[m]).nearest_line_hit(reference[i], nrm).map(|h| h.t_m);
            assert_eq!(Some(d), want, "vertex {i}, member {m}");
        }
    }
    g.bench_function("normal_offsets_256x1500", |b| b.iter(|| black_box(normal_offsets(&reference, &fronts))));
    g.finish();
}

criterion_group!(benches, metrics, segment_index, front_offsets);
criterion_main!(benches);
