//! Property tests of stepping and clipping on random fields and random polygons: rings stay
//! simple, counter-clockwise and free of NaN, and the burned area never shrinks when R ≥ 0 (for
//! a single front, and for an ensemble's members of several fires that merge).

use firefront::field::{CellPartition, FireInputs, Lattice};
use firefront::fire::{Front, StepParams};
use firefront::geometry::{area, bbox, clip_loops, is_ccw, is_simple, RediscretiseParams};
use firefront::math::{pt, Point, Vector};
use proptest::prelude::*;
use std::sync::Arc;

/// A star-shaped (hence simple) random polygon around `c`.
fn star(c: Point, radii: &[f64]) -> Vec<Point> {
    let n = radii.len();
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            pt(c.x + radii[i] * a.cos(), c.y + radii[i] * a.sin())
        })
        .collect()
}

/// Winding number of `ring` around `p`.
fn winding(ring: &[Point], p: Point) -> i32 {
    let n = ring.len();
    let mut w = 0;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let cross = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
        if a.y <= p.y && b.y > p.y && cross > 0.0 {
            w += 1;
        } else if a.y > p.y && b.y <= p.y && cross < 0.0 {
            w -= 1;
        }
    }
    w
}

fn random_inputs(ros: Vec<f64>, xcuts: Vec<f64>, ycuts: Vec<f64>, speed: Vec<f64>, dir: Vec<f64>) -> FireInputs {
    let mut xc = xcuts;
    let mut yc = ycuts;
    xc.sort_by(f64::total_cmp);
    yc.sort_by(f64::total_cmp);
    let cells = (xc.len() + 1) * (yc.len() + 1);
    let values = (0..cells).map(|k| ros[k % ros.len()]).collect();
    let lattice =
        |v: &[f64]| Lattice { nx: 3, ny: 3, spacing_m: 1000.0, values: (0..9).map(|k| v[k % v.len()]).collect() };
    FireInputs {
        ros_m_per_min: Arc::new(CellPartition { x_cuts_m: xc, y_cuts_m: yc, values }),
        wind_speed_m_per_s: Arc::new(lattice(&speed)),
        wind_toward_rad: Arc::new(lattice(&dir)),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Random cell fields with strong contrasts (R from 0 to 80 m/min between neighbouring
    /// cells) make arms that meet around slow patches and swallowtails at concave corners.
    #[test]
    fn stepping_keeps_rings_simple_ccw_finite_and_growing(
        radii in prop::collection::vec(30.0f64..200.0, 8..60),
        ros in prop::collection::vec(0.0f64..80.0, 1..12),
        xcuts in prop::collection::vec(500.0f64..1500.0, 0..6),
        ycuts in prop::collection::vec(500.0f64..1500.0, 0..6),
        speed in prop::collection::vec(0.0f64..10.0, 1..9),
        dir in prop::collection::vec(0.0f64..6.3, 1..9),
        dt_s in 1.0f64..20.0,
        omega_m in 10.0f64..80.0,
    ) {
        let inputs = random_inputs(ros, xcuts, ycuts, speed, dir);
        let p = StepParams {
            dt_s,
            rediscretise: RediscretiseParams { omega_m, merge_fraction: 0.1 },
            domain_m: 2000.0,
            ..StepParams::default()
        };
        let mut f = Front::new(star(pt(1000.0, 1000.0), &radii), 0.0);
        let mut a_prev = f.area_m2();
        for _ in 0..40 {
            f.step(&inputs, &p);
            prop_assert!(f.ring.iter().all(|q| q.x.is_finite() && q.y.is_finite()), "NaN vertex");
            prop_assert!(is_simple(&f.ring), "ring not simple");
            prop_assert!(is_ccw(&f.ring), "ring not CCW");
            let a = f.area_m2();
            // i_overlay snaps to an integer grid of ~1e-5 m: allow that much, nothing more
            prop_assert!(a >= a_prev - 1e-6 * f.perimeter_m().max(1.0), "area shrank {a_prev} -> {a}");
            a_prev = a;
        }
    }

    #[test]
    fn clipping_random_polygons_gives_a_simple_ccw_outer_ring(
        pts in prop::collection::vec((0.0f64..100.0, 0.0f64..100.0), 4..40),
    ) {
        let ring: Vec<Point> = pts.iter().map(|&(x, y)| pt(x, y)).collect();
        if let Some(c) = clip_loops(&ring) {
            prop_assert!(is_simple(&c));
            prop_assert!(is_ccw(&c));
            prop_assert!(area(&c) > 0.0);
            // the result never reaches outside the input's extent
            let (lo, hi) = bbox(&ring);
            prop_assert!(c.iter().all(|q| q.x >= lo.x - 1e-6 && q.x <= hi.x + 1e-6 && q.y >= lo.y - 1e-6 && q.y <= hi.y + 1e-6));
        }
    }

    #[test]
    fn swallowtails_are_cut_at_their_crossing(
        radii in prop::collection::vec(90.0f64..100.0, 6..30),
        loops in prop::collection::vec((0usize..30, 0.05f64..0.3), 1..4),
    ) {
        // Edge a→b of a star becomes a → a+0.7d+out → a+0.3d+out → b: the two long legs cross
        // at X, at depth 5/7 of the loop size. The positive-winding region is the star plus the
        // triangles a-X-b; the little loop beyond X has winding −1 and must go.
        let base = star(pt(0.0, 0.0), &radii);
        let n = base.len();
        let mut edges: Vec<(usize, f64)> = loops.iter().map(|&(k, s)| (k % n, s)).collect();
        edges.sort_by_key(|e| e.0);
        edges.dedup_by_key(|e| e.0);
        let mut ring = Vec::new();
        let mut expected = Vec::new();
        let mut tips = Vec::new(); // centroids of the triangles a-X-b: burned, must be kept
        for i in 0..n {
            let a = base[i];
            let b = base[(i + 1) % n];
            ring.push(a);
            expected.push(a);
            // loops only on edges between two convex corners, where nothing else is outward of them
            let convex = |u: Point, v: Point, w: Point| firefront::geometry::orient(u, v, w) > 0.0;
            let both_convex = convex(base[(i + n - 1) % n], a, b) && convex(a, b, base[(i + 2) % n]);
            if let Some(&(_, size)) = edges.iter().find(|e| e.0 == i && both_convex) {
                let d = b - a;
                // outward for CCW; the loop is small against the edge so it crosses nothing else
                let out = Vector::new(d.y, -d.x) * size;
                ring.push(a + d * 0.7 + out);
                ring.push(a + d * 0.3 + out);
                let x = a + d * 0.5 + out * (5.0 / 7.0);
                expected.push(x);
                tips.push(pt((a.x + b.x + x.x) / 3.0, (a.y + b.y + x.y) / 3.0));
            }
        }
        prop_assume!(ring.len() > n);
        prop_assert!(!is_simple(&ring));
        let c = clip_loops(&ring).unwrap();
        prop_assert!(is_simple(&c) && is_ccw(&c));
        let rel = (area(&c) - area(&expected)).abs() / area(&expected);
        prop_assert!(rel < 1e-6, "area {} vs expected {}", area(&c), area(&expected));
        for q in &tips {
            prop_assert!(winding(&c, *q) == 1);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// An ensemble of several fires on a random cell field (fires that start overlapping, meet
    /// later, or stay apart): after every step each member's rings are simple, CCW and free of
    /// NaN, no two of them touch (touching fires are merged), and the member's burned area (the
    /// union of its rings) never shrinks.
    #[test]
    fn several_fires_stay_simple_apart_and_never_shrink(
        centres in prop::collection::vec((1500.0f64..2500.0, 1500.0f64..2500.0, 15.0f64..120.0), 2..5),
        ros in prop::collection::vec(0.0f64..40.0, 9),
        dir in prop::collection::vec(-3.2f64..3.2, 9),
        speed in prop::collection::vec(0.0f64..8.0, 9),
    ) {
        use firefront::ensemble::{Backend, Ensemble, FieldGrid, Member32};
        use firefront::geometry::boolean::{overlay, region_area, BoolOp, Fill};
        let cuts = vec![1500.0, 2500.0];
        let inputs = random_inputs(ros, cuts.clone(), cuts, speed, dir);
        let domain_m = 4000.0;
        let step = StepParams {
            dt_s: 20.0,
            lb_max: 8.0,
            rediscretise: RediscretiseParams { omega_m: 15.0, merge_fraction: 0.1 },
            domain_m,
        };
        let origin = pt(2000.0, 2000.0);
        let grid: FieldGrid = firefront::ensemble::fields::sample_grid(&inputs, origin, domain_m, 50.0, 0.0);
        let fires: Vec<Vec<Point>> = centres.iter().map(|&(x, y, r)| firefront::geometry::regular_polygon(pt(x, y), r, 24)).collect();
        let members = vec![Member32::IDENTITY, Member32 { ros_factor: 1.5, ..Member32::IDENTITY }];
        let mut ens = Ensemble::new(&fires[0], 0.0, origin, members, None, grid, step).with_more_fires(&fires[1..]);
        let union_area = |rings: &[Vec<Point>]| {
            let r: Vec<&[Point]> = rings.iter().map(Vec::as_slice).collect();
            region_area(&overlay(&r, &[], BoolOp::Union, Fill::NonZero))
        };
        let mut last: Vec<f64> = ens.member_rings_abs().iter().map(|r| union_area(r)).collect();
        let mut backend = Backend::Cpu;
        for k in 0..30 {
            ens.step(&mut backend).unwrap();
            for (m, rings) in ens.member_rings_abs().iter().enumerate() {
                prop_assert!(!rings.is_empty());
                for r in rings {
                    prop_assert!(r.iter().all(|p| p.x.is_finite() && p.y.is_finite()));
                    prop_assert!(r.len() >= 3 && is_simple(r) && is_ccw(r), "step {k}, member {m}");
                }
                for i in 0..rings.len() {
                    for j in i + 1..rings.len() {
                        prop_assert!(!firefront::geometry::rings_touch(&rings[i], &rings[j]), "step {k}, member {m}: fires {i}, {j} touch");
                    }
                }
                let a = union_area(rings);
                // (f32 vertices: a few mm² of rounding on fires of 10⁵ m²)
                prop_assert!(a >= last[m] - 1e-4 * last[m].max(1.0), "step {k}, member {m}: {} → {a}", last[m]);
                last[m] = a;
            }
        }
    }
}
