//! Properties of the metrics on random star-shaped rings (proptest). Each one is a statement
//! that a wrong implementation breaks: invariance under translation, zero on identical rings,
//! eq. (8) distances bounded below by nearest-point distances, symmetry, SMD ≤ Hausdorff, and
//! the Sørensen–Jaccard identity J = S / (2 − S).

use firefront::geometry::SegmentIndex;
use firefront::math::{pt, Point, Vector};
use firefront::metrics::{
    eps_d, hausdorff, jaccard, nearest_distance, segment_distances, sorensen, symmetric_mean_distance,
};
use proptest::prelude::*;

/// A star-shaped CCW ring: radii r_i at evenly spaced angles around `c`.
fn star(c: (f64, f64), radii: &[f64]) -> Vec<Point> {
    let n = radii.len();
    radii
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            pt(c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

fn ring_strategy() -> impl Strategy<Value = Vec<Point>> {
    ((5_000.0..15_000.0f64, 5_000.0..15_000.0f64), prop::collection::vec(50.0..800.0f64, 3..160))
        .prop_map(|(c, radii)| star(c, &radii))
}

fn pair_strategy() -> impl Strategy<Value = (Vec<Point>, Vec<Point>)> {
    (ring_strategy(), (-300.0..300.0f64, -300.0..300.0f64), prop::collection::vec(50.0..800.0f64, 3..160)).prop_map(
        |(a, off, radii)| {
            let c = a.iter().fold((0.0, 0.0), |s, p| (s.0 + p.x, s.1 + p.y));
            let c = (c.0 / a.len() as f64 + off.0, c.1 / a.len() as f64 + off.1);
            (a, star(c, &radii))
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn identical_rings_score_perfectly(r in ring_strategy()) {
        let e = eps_d(&r, &r);
        prop_assert!(e.eps_d_m < 1e-7, "{e:?}");
        prop_assert_eq!(e.fallbacks, 0);
        prop_assert!(hausdorff(&r, &r) < 1e-7);
        prop_assert!((sorensen(&r, &r) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn eps_d_is_translation_invariant((a, b) in pair_strategy(), dx in -3000.0..3000.0f64, dy in -3000.0..3000.0f64) {
        let v = Vector::new(dx, dy);
        let (a2, b2): (Vec<Point>, Vec<Point>) = (a.iter().map(|p| p + v).collect(), b.iter().map(|p| p + v).collect());
        let (e1, e2) = (eps_d(&a, &b), eps_d(&a2, &b2));
        prop_assert!((e1.eps_d_m - e2.eps_d_m).abs() < 1e-6 * (1.0 + e1.eps_d_m), "{e1:?} vs {e2:?}");
        prop_assert_eq!(e1.segments, a.len());
    }

    /// κ_i is a point of the truth, so |κ̂_i − κ_i| is at least the nearest-point distance;
    /// and a fallback is exactly the nearest-point distance.
    #[test]
    fn normal_distance_is_at_least_the_nearest_distance((a, b) in pair_strategy()) {
        let idx = SegmentIndex::from_ring(&b);
        for s in segment_distances(&a, &idx) {
            let near = nearest_distance(s.midpoint, &b);
            prop_assert!(s.distance_m >= near - 1e-7, "{s:?} nearest {near}");
            if s.fallback {
                prop_assert!((s.distance_m - near).abs() < 1e-7);
            }
            // κ_i lies on the truth.
            prop_assert!(nearest_distance(s.matched, &b) < 1e-6);
        }
    }

    #[test]
    fn smd_and_hausdorff_are_symmetric_and_ordered((a, b) in pair_strategy()) {
        let (s_ab, s_ba) = (symmetric_mean_distance(&a, &b), symmetric_mean_distance(&b, &a));
        let (h_ab, h_ba) = (hausdorff(&a, &b), hausdorff(&b, &a));
        prop_assert!((s_ab - s_ba).abs() < 1e-9 * (1.0 + s_ab));
        prop_assert!((h_ab - h_ba).abs() < 1e-9 * (1.0 + h_ab));
        prop_assert!(s_ab <= h_ab + 1e-9, "smd {s_ab} > hausdorff {h_ab}");
    }

    #[test]
    fn sorensen_and_jaccard_agree((a, b) in pair_strategy()) {
        let (s, j) = (sorensen(&a, &b), jaccard(&a, &b));
        prop_assert!((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&j), "{s} {j}");
        prop_assert!((j - s / (2.0 - s)).abs() < 1e-9, "J {j} vs S/(2−S) {}", s / (2.0 - s));
    }

    #[test]
    fn index_nearest_matches_a_scan(r in ring_strategy(), qx in 4_000.0..16_000.0f64, qy in 4_000.0..16_000.0f64) {
        let idx = SegmentIndex::from_ring(&r);
        let got = idx.nearest(pt(qx, qy)).unwrap().distance_m;
        prop_assert!((got - nearest_distance(pt(qx, qy), &r)).abs() < 1e-9);
    }
}
