//! Timing of the metrics on fire-sized rings. Ignored by default (timings mean something only in
//! release): `cargo test --release --test metrics_timing -- --ignored --nocapture`.
//! It also checks the indexed eps_d against a brute-force O(N·M) evaluation of the same
//! definition, so a fast-but-wrong index cannot pass.

use firefront::math::{pt, Point, Vector};
use firefront::metrics::{eps_d, score};
use std::time::Instant;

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

#[test]
#[ignore]
fn eps_d_timing_and_brute_force_agreement() {
    for &(n_est, n_truth) in &[(100, 100), (500, 2000), (2000, 2000), (2000, 5000)] {
        let truth = fire(n_truth, 2000.0, 0.0);
        let est = fire(n_est, 1800.0, 0.7);
        let reps = 200;
        let t0 = Instant::now();
        let mut e = Default::default();
        for _ in 0..reps {
            e = eps_d(&est, &truth);
        }
        let per_call_us = t0.elapsed().as_secs_f64() / reps as f64 * 1e6;
        let t0 = Instant::now();
        let brute = brute_eps_d(&est, &truth);
        let brute_us = t0.elapsed().as_secs_f64() * 1e6;
        let t0 = Instant::now();
        let s = score(&est, &truth);
        let score_us = t0.elapsed().as_secs_f64() * 1e6;
        println!(
            "N={n_est:5} M={n_truth:5}: eps_d {per_call_us:8.1} µs/call (brute force {brute_us:9.1} µs), \
             score() {score_us:8.1} µs; eps_d = {:.3} m, fallbacks {}, smd {:.3}, hausdorff {:.3}, sorensen {:.4}",
            e.eps_d_m, e.fallbacks, s.smd_m, s.hausdorff_m, s.area.sorensen
        );
        assert!((e.eps_d_m - brute).abs() < 1e-9 * (1.0 + brute), "{} vs {brute}", e.eps_d_m);
    }
}

#[test]
#[ignore]
fn index_build_vs_query() {
    use firefront::geometry::SegmentIndex;
    let truth = fire(2000, 2000.0, 0.0);
    let est = fire(2000, 1800.0, 0.7);
    let t0 = Instant::now();
    for _ in 0..200 {
        std::hint::black_box(SegmentIndex::from_ring(&truth));
    }
    println!("build 2000: {:.1} µs", t0.elapsed().as_secs_f64() / 200.0 * 1e6);
    let idx = SegmentIndex::from_ring(&truth);
    let t0 = Instant::now();
    for _ in 0..200 {
        std::hint::black_box(firefront::metrics::eps_d_indexed(&est, &idx));
    }
    println!("queries 2000: {:.1} µs", t0.elapsed().as_secs_f64() / 200.0 * 1e6);
    let t0 = Instant::now();
    for _ in 0..200 {
        for p in &est {
            std::hint::black_box(idx.nearest(*p));
        }
    }
    println!("nearest 2000: {:.1} µs", t0.elapsed().as_secs_f64() / 200.0 * 1e6);
}
