//! The closed loop on hand-made cases: zero error when nothing differs, a fire smaller than one
//! FOV, a fire reaching the domain edge, more UAVs than waypoints, and the historical = truth case.

use firefront::mission::{run_monitor, run_monitor_detailed, DetailOptions, Historical, MonitorConfig, PlannerKind};
use firefront::scenario::{FieldKind, Scenario};

fn uniform(ros: f64, wind: f64, toward_deg: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.fields.kind = FieldKind::Uniform;
    s.fields.uniform.ros_m_per_min = ros;
    s.fields.uniform.wind_speed_m_per_s = wind;
    s.fields.uniform.wind_toward_deg = toward_deg;
    s
}

fn cfg(s: Scenario, uavs: usize, minutes: f64) -> MonitorConfig {
    MonitorConfig {
        scenario: s,
        uavs,
        historical: Historical::A,
        seed: 3,
        minutes,
        planner: PlannerKind::Paper,
        ensemble: None,
        landscape: None,
    }
}

#[test]
fn zero_error_everywhere_when_nothing_moves() {
    // R = 0: the truth stays the ignition ring; so do SWS, SWH and MWU.
    let o = run_monitor(&cfg(uniform(0.0, 2.0, 45.0), 3, 20.0)).unwrap();
    assert_eq!(o.minutes.len(), 20);
    for m in &o.minutes {
        assert!(m.eps_sws_m < 1e-3 && m.eps_swh_m < 1e-3 && m.eps_mwu_m < 1e-3, "{m:?}");
    }
}

#[test]
fn historical_equal_to_truth_gives_swh_zero_and_sws_near_zero() {
    let mut s = Scenario::paper();
    s.historical.factor_a = 1.0;
    let o = run_monitor(&cfg(s, 3, 40.0)).unwrap();
    assert!(o.minutes.iter().all(|m| m.eps_swh_m < 1e-6), "SWH runs on the true fields");
    // SWS differs only by the fusion's re-meshing and the 50 m measured-R cells
    assert!(o.e_sws_m < 2.0, "E_sws = {}", o.e_sws_m);
    assert!(o.e_sws_m < o.e_mwu_m);
}

#[test]
fn fire_smaller_than_one_fov() {
    let mut s = uniform(0.5, 1.0, 45.0);
    s.ignition.radius_m = 20.0;
    s.uavs.depot_x_m = 10_300.0;
    s.uavs.depot_y_m = 10_300.0;
    let d = run_monitor_detailed(&cfg(s, 2, 40.0), &DetailOptions::full()).unwrap();
    let o = &d.outcome;
    assert!(o.e_sws_m.is_finite() && o.e_swh_m.is_finite() && o.e_mwu_m.is_finite());
    // once a UAV sees the whole fire, SWS and MWU follow the truth
    let late: Vec<_> = o.minutes.iter().filter(|m| m.t_min >= 20.0).collect();
    assert!(late.iter().all(|m| m.eps_sws_m < m.eps_swh_m), "{late:?}");
    assert!(late.iter().all(|m| m.eps_mwu_m < 5.0), "{late:?}");
    let fov_max = d.uav_rows.iter().map(|r| r.fov_side_m).fold(0.0, f64::max);
    assert!(fov_max > 2.0 * (20.0 + 0.5 * 40.0), "a FOV covers the whole fire");
}

#[test]
fn fire_reaching_the_domain_edge() {
    let mut s = uniform(60.0, 3.0, 90.0);
    s.domain.size_m = 5_000.0;
    s.ignition.x_m = 4_300.0;
    s.ignition.y_m = 2_500.0;
    s.uavs.depot_x_m = 3_000.0;
    s.uavs.depot_y_m = 3_000.0;
    let d = run_monitor_detailed(&cfg(s, 3, 30.0), &DetailOptions::full()).unwrap();
    let g = 5_000.0;
    for snap in &d.snapshots {
        // (up to i_overlay's snapping of the fused rings, ~1e-7 m)
        let tol = 1e-3;
        let inside = |p: &&firefront::math::Point| p.x >= -tol && p.x <= g + tol && p.y >= -tol && p.y <= g + tol;
        assert!(snap.ring.iter().all(|p| inside(&p)), "{}", snap.role);
    }
    assert!(d.final_state.truth.iter().any(|p| (p.x - g).abs() < 1e-6), "the truth reaches x = G");
    let o = &d.outcome;
    assert!(o.e_sws_m.is_finite() && o.e_sws_m < o.e_swh_m, "{} vs {}", o.e_sws_m, o.e_swh_m);
}

#[test]
fn more_uavs_than_waypoints() {
    // a small static fire (R = 0, 6 vertices) and many UAVs deployed quickly
    let mut s = uniform(0.0, 1.0, 0.0);
    s.ignition.vertices = 6;
    s.ignition.radius_m = 60.0;
    s.uavs.deploy_interval_min = 0.1;
    s.uavs.depot_x_m = 10_500.0;
    s.uavs.depot_y_m = 10_500.0;
    let d = run_monitor_detailed(&cfg(s, 40, 12.0), &DetailOptions::full()).unwrap();
    assert!(d.final_state.sws.len() < 40, "fewer waypoints ({}) than UAVs", d.final_state.sws.len());
    assert!(d.outcome.replans >= 1);
    assert!(d.outcome.e_sws_m < 1e-3, "{}", d.outcome.e_sws_m);
    // every UAV got airborne and none ran away
    let last_t = d.uav_rows.last().unwrap().t_min;
    for r in d.uav_rows.iter().filter(|r| r.t_min == last_t) {
        assert!(r.z_m > 0.0, "uav {} still on the ground", r.uav);
        assert!((r.x_m - 10_000.0).hypot(r.y_m - 10_000.0) < 2_000.0, "uav {} far away", r.uav);
    }
}

#[test]
fn same_seed_same_outcome_and_planners_differ() {
    let c = cfg(Scenario::paper(), 2, 30.0);
    let a = run_monitor(&c).unwrap();
    let b = run_monitor(&c).unwrap();
    // (Debug text: the unset extras are NaN, which PartialEq never calls equal)
    assert_eq!(format!("{:?}", a.minutes), format!("{:?}", b.minutes));
    let mut circ = c.clone();
    circ.planner = PlannerKind::Circulate;
    let k = run_monitor(&circ).unwrap();
    assert_ne!(format!("{:?}", a.minutes), format!("{:?}", k.minutes));
    assert!(k.e_sws_m.is_finite());
}

#[test]
fn sensor_noise_is_seeded_and_changes_the_run() {
    let mut s = Scenario::paper();
    s.uavs.noise_position_m = 5.0;
    s.uavs.noise_ros_rel = 0.1;
    s.uavs.noise_wind_speed_m_per_s = 0.2;
    s.uavs.noise_wind_dir_deg = 5.0;
    let noisy = cfg(s, 2, 20.0);
    let a = run_monitor(&noisy).unwrap();
    let b = run_monitor(&noisy).unwrap();
    assert_eq!(format!("{:?}", a.minutes), format!("{:?}", b.minutes));
    let clean = run_monitor(&cfg(Scenario::paper(), 2, 20.0)).unwrap();
    assert_ne!(format!("{:?}", a.minutes), format!("{:?}", clean.minutes));
    assert!(a.e_sws_m.is_finite() && a.e_sws_m < a.e_swh_m);
}
