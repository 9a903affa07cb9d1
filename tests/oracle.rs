//! The analytic ellipse oracle of MODEL.md: under constant R, U, θ the burned region from a
//! convex ignition K is K ⊕ t·E, with support function
//! h(n) = h_K(n) + t·(c (n·w) + sqrt(b² (n·w)² + a² (n·w⊥)²)).

use firefront::field::FireInputs;
use firefront::fire::simulate::simulate;
use firefront::fire::{EllipseParams, Front, StepParams};
use firefront::geometry::{is_ccw, is_simple, regular_polygon, RediscretiseParams};
use firefront::math::{pt, Point};

struct Case {
    ros_m_per_min: f64,
    wind_m_per_s: f64,
    toward_deg: f64,
    minutes: f64,
}

fn exact_support(ignition: &[Point], e: &EllipseParams, theta: f64, t_min: f64, nx: f64, ny: f64) -> f64 {
    let hk = ignition.iter().map(|q| nx * q.x + ny * q.y).fold(f64::NEG_INFINITY, f64::max);
    let (s, c) = theta.sin_cos();
    let nw = nx * s + ny * c; // n · w, w = (sin θ, cos θ)
    let nwp = nx * c - ny * s; // n · w⊥, w⊥ = (cos θ, −sin θ)
    hk + t_min * (e.c * nw + (e.b * e.b * nw * nw + e.a * e.a * nwp * nwp).sqrt())
}

/// Largest |h_front(n) − h(n)| over 720 directions, divided by the head distance R·t.
fn worst_relative_error(case: &Case, dt_s: f64, omega_m: f64) -> f64 {
    let ignition = regular_polygon(pt(12_500.0, 12_500.0), 100.0, 80);
    let theta = case.toward_deg.to_radians();
    let inputs = FireInputs::uniform(case.ros_m_per_min, case.wind_m_per_s, theta);
    let p =
        StepParams { dt_s, rediscretise: RediscretiseParams { omega_m, merge_fraction: 0.1 }, ..StepParams::default() };
    let run = simulate(Front::new(ignition.clone(), 0.0), &inputs, &p, case.minutes, case.minutes, "true");
    let ring = &run.front.ring;
    assert!(is_simple(ring) && is_ccw(ring));
    let e = EllipseParams::new(case.ros_m_per_min, case.wind_m_per_s, p.lb_max);
    let t = run.front.t_min;
    let mut worst: f64 = 0.0;
    for k in 0..720 {
        let a = std::f64::consts::TAU * k as f64 / 720.0;
        let (nx, ny) = (a.cos(), a.sin());
        let h = ring.iter().map(|q| nx * q.x + ny * q.y).fold(f64::NEG_INFINITY, f64::max);
        worst = worst.max((h - exact_support(&ignition, &e, theta, t, nx, ny)).abs());
    }
    worst / (case.ros_m_per_min * t)
}

const CASES: &[Case] = &[
    Case { ros_m_per_min: 20.0, wind_m_per_s: 0.0, toward_deg: 0.0, minutes: 60.0 },
    Case { ros_m_per_min: 30.0, wind_m_per_s: 2.0, toward_deg: 45.0, minutes: 60.0 },
    Case { ros_m_per_min: 60.0, wind_m_per_s: 5.0, toward_deg: 200.0, minutes: 60.0 },
    Case { ros_m_per_min: 90.0, wind_m_per_s: 8.0, toward_deg: 300.0, minutes: 40.0 },
    Case { ros_m_per_min: 10.0, wind_m_per_s: 3.0, toward_deg: 120.0, minutes: 120.0 },
];

#[test]
fn support_function_matches_the_exact_ellipse_at_paper_resolution() {
    for c in CASES {
        let err = worst_relative_error(c, 5.0, 50.0);
        println!(
            "R={} U={} θ={}° t={}: worst |Δh|/(R t) = {:.4} %",
            c.ros_m_per_min,
            c.wind_m_per_s,
            c.toward_deg,
            c.minutes,
            100.0 * err
        );
        assert!(
            err < 0.005,
            "R={} U={} θ={}: {:.3} % of R·t",
            c.ros_m_per_min,
            c.wind_m_per_s,
            c.toward_deg,
            100.0 * err
        );
    }
}

#[test]
fn error_shrinks_with_dt_and_omega() {
    let c = &CASES[2];
    let coarse = worst_relative_error(c, 10.0, 100.0);
    let paper = worst_relative_error(c, 5.0, 50.0);
    let fine = worst_relative_error(c, 2.5, 25.0);
    println!("coarse {coarse:.5} paper {paper:.5} fine {fine:.5}");
    assert!(fine < paper && paper < coarse, "coarse {coarse} paper {paper} fine {fine}");
}

#[test]
fn head_goes_north_for_theta_0_and_east_for_90() {
    for (deg, dir) in [(0.0, (0.0, 1.0)), (90.0, (1.0, 0.0)), (180.0, (0.0, -1.0)), (270.0, (-1.0, 0.0))] {
        let inputs = FireInputs::uniform(30.0, 5.0, f64::to_radians(deg));
        let c0 = pt(12_500.0, 12_500.0);
        let run = simulate(
            Front::new(regular_polygon(c0, 100.0, 80), 0.0),
            &inputs,
            &StepParams::default(),
            30.0,
            30.0,
            "true",
        );
        // the farthest vertex from the ignition lies in the wind direction, at about R·t + r0
        let far = run.front.ring.iter().max_by(|a, b| (*a - c0).norm().total_cmp(&(*b - c0).norm())).unwrap();
        let d = far - c0;
        let cos = (d.x * dir.0 + d.y * dir.1) / d.norm();
        assert!(cos > 0.999, "θ={deg}: head direction {d:?}");
        assert!((d.norm() - (30.0 * 30.0 + 100.0)).abs() < 0.01 * 900.0, "head distance {}", d.norm());
    }
}

#[test]
fn rotating_ignition_and_wind_rotates_the_front() {
    // A quarter turn counter-clockwise maps the 80-gon onto itself; the wind's clockwise-from-north
    // angle then drops by 90°. The fronts must match up to rounding, direction by direction.
    let c0 = pt(12_500.0, 12_500.0);
    let rot = |p: Point| pt(c0.x - (p.y - c0.y), c0.y + (p.x - c0.x));
    let ign = regular_polygon(c0, 100.0, 80);
    let ign_rot: Vec<Point> = ign.iter().map(|&p| rot(p)).collect();
    let p = StepParams::default();
    let a = simulate(Front::new(ign, 0.0), &FireInputs::uniform(30.0, 4.0, 30f64.to_radians()), &p, 45.0, 45.0, "true");
    let b = simulate(
        Front::new(ign_rot, 0.0),
        &FireInputs::uniform(30.0, 4.0, (-60f64).to_radians()),
        &p,
        45.0,
        45.0,
        "true",
    );
    let ra: Vec<Point> = a.front.ring.iter().map(|&q| rot(q)).collect();
    for k in 0..360 {
        let t = std::f64::consts::TAU * k as f64 / 360.0;
        let (nx, ny) = (t.cos(), t.sin());
        let h = |r: &[Point]| r.iter().map(|q| nx * q.x + ny * q.y).fold(f64::NEG_INFINITY, f64::max);
        assert!((h(&ra) - h(&b.front.ring)).abs() < 1e-6 * 30.0 * 45.0, "direction {k}°");
    }
    assert!((a.front.area_m2() - b.front.area_m2()).abs() < 1e-6 * a.front.area_m2());
}
