//! The assimilating ensemble in the monitoring loop (SWE): it learns a parameter the historical
//! data get wrong, its P50 beats SWS where the model is right and the data are not, it is the
//! same for any thread count, and the CPU and GPU backends agree.

use firefront::ensemble::kernel::BackendChoice;
use firefront::mission::swe::SweConfig;
use firefront::mission::{run_monitor_detailed, DetailOptions, Historical, MonitorConfig, MonitorOutcome, PlannerKind};
use firefront::scenario::{FieldKind, Scenario};

fn uniform(ros: f64, wind: f64, toward_deg: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.fields.kind = FieldKind::Uniform;
    s.fields.uniform.ros_m_per_min = ros;
    s.fields.uniform.wind_speed_m_per_s = wind;
    s.fields.uniform.wind_toward_deg = toward_deg;
    s
}

fn cfg(s: Scenario, minutes: f64, members: usize, planner: PlannerKind, backend: BackendChoice) -> MonitorConfig {
    MonitorConfig {
        scenario: s,
        uavs: 3,
        historical: Historical::A,
        seed: 11,
        minutes,
        planner,
        ensemble: Some(SweConfig { members, backend, ..SweConfig::default() }),
        landscape: None,
    }
}

fn run(c: &MonitorConfig) -> MonitorOutcome {
    run_monitor_detailed(c, &DetailOptions::outcome_only()).unwrap().outcome
}

#[test]
fn learns_the_rate_of_spread_the_historical_data_underestimate() {
    // historical A: R, U and θ × 0.6; the R multiplier the ensemble must learn at the fire is
    // 1/0.6 (shared between the global factor and the lattice there)
    let o = run(&cfg(uniform(30.0, 2.0, 45.0), 40.0, 64, PlannerKind::Paper, BackendChoice::Cpu));
    let w = o.swe.as_ref().expect("an ensemble ran");
    assert!(w.analyses > 50, "{} analyses", w.analyses);
    assert!((w.final_ros_factor - 1.0 / 0.6).abs() < 0.05 / 0.6, "R factor {}", w.final_ros_factor);
    // θ toward 45° seen as 27°: a +18° offset to learn; U 2 seen as 1.2: +0.8 m/s
    assert!((w.final_wind_dir_add_deg - 18.0).abs() < 3.0, "dθ {}", w.final_wind_dir_add_deg);
    assert!((w.final_wind_speed_add_m_per_s - 0.8).abs() < 0.25, "du {}", w.final_wind_speed_add_m_per_s);
    // with what it learned, SWE's P50 stays within metres of the truth, where the historical
    // fields alone (SWH) fall behind by tens of metres (three UAVs see most of this small
    // fire, so SWS is as good here: the paper-scenario comparison is the study's)
    assert!(w.e_swe_m < 0.2 * o.e_swh_m && w.e_swe_m < 5.0, "E_swe {} vs E_swh {}", w.e_swe_m, o.e_swh_m);
    for m in &o.minutes {
        let s = m.swe.expect("every minute scored");
        assert!(s.eps_swe_m.is_finite() && s.spread_swe_m >= 0.0 && (0.0..=1.0).contains(&s.band_coverage_swe));
        assert!(s.crps_front_swe_m >= 0.0 && s.swe_area_m2 > 0.0);
    }
    // the calibration after the first look is the ratio over the minutes after it
    let t_look = w.first_look_min.expect("the UAVs saw the fire");
    assert!(t_look > 0.0 && t_look < 10.0, "first look at {t_look} min");
    let after = w.spread_skill_ratio_after_first_look.expect("minutes after the first look");
    let ratio_from = |k: usize| {
        let rms = |f: fn(&firefront::mission::swe::SweMinute) -> f64| {
            let v: Vec<f64> = o.minutes[k..].iter().map(|m| f(&m.swe.unwrap()).powi(2)).collect();
            (v.iter().sum::<f64>() / v.len() as f64).sqrt()
        };
        rms(|m| m.spread_swe_m) / rms(|m| m.skill_swe_m)
    };
    let before =
        |strict: bool| o.minutes.iter().filter(|m| if strict { m.t_min < t_look } else { m.t_min <= t_look }).count();
    assert!(
        [before(true), before(false)].iter().any(|&k| (ratio_from(k) - after).abs() < 1e-12),
        "after-first-look ratio {after} is not the ratio of the minutes after {t_look} min"
    );
    assert!((0.0..=1.0).contains(&w.band_coverage_after_first_look.unwrap()));
}

#[test]
fn a_wind_shift_is_followed_at_once_and_one_error_everywhere_is_not_a_local_one() {
    // the paper's fields, historical A: at 30 min the true wind turns from 45° to 285°, the
    // historical from 27° to 171°, so the direction error jumps from +18° to +114°
    let mut c = cfg(Scenario::paper(), 36.0, 64, PlannerKind::Paper, BackendChoice::Cpu);
    let w = run(&c);
    let e = w.swe.as_ref().unwrap();
    assert!(e.shifts >= 1, "the shift was seen: {} shifts", e.shifts);
    assert!(
        (e.final_wind_dir_add_deg - 114.0).abs() < 10.0,
        "dθ {} six minutes after the shift",
        e.final_wind_dir_add_deg
    );
    // A's error is one factor everywhere: the lattice's learned amplitude falls to its floor
    let scale: Vec<f64> = e.final_local_scale.iter().flatten().flatten().copied().collect();
    assert_eq!(scale.len(), 3, "the amplitude is learned by default, in the three channels");
    assert!(scale.iter().all(|&s| s < 0.3), "A's local scales {scale:?}");
    // off, the members are still near the old offset (the filter walks, it does not jump)
    c.ensemble = c.ensemble.map(|s| SweConfig { shift_sigmas: 0.0, local_amplitude_window_min: 0.0, ..s });
    let off = run(&c);
    let o = off.swe.as_ref().unwrap();
    assert_eq!((o.shifts, o.final_local_scale.is_none()), (0, true));
    assert!((o.final_wind_dir_add_deg - 114.0).abs() > 20.0, "without the rule dθ {}", o.final_wind_dir_add_deg);
    // scenario D's error varies in space: its lattice keeps most of its prior amplitude
    let mut d = cfg(Scenario::paper(), 36.0, 64, PlannerKind::Paper, BackendChoice::Cpu);
    d.historical = Historical::D;
    let scale: Vec<f64> = run(&d).swe.unwrap().final_local_scale.into_iter().flatten().flatten().collect();
    assert!(scale.iter().cloned().fold(0.0, f64::max) > 0.5, "D's local scales {scale:?}");
}

#[test]
fn a_turn_no_single_measurement_reveals_is_seen_in_their_mean() {
    // historical B: θ × 1.05, so when the true wind turns from 45° to 285° at 30 min the
    // direction error moves from −2.25° to −14.25°: 12°, under 3 σ of one measurement (5°)
    let mut c = cfg(Scenario::paper(), 36.0, 64, PlannerKind::Paper, BackendChoice::Cpu);
    c.historical = Historical::B;
    let with = run(&c).swe.unwrap();
    c.ensemble = c.ensemble.map(|s| SweConfig { shift_window_min: 0.0, ..s });
    let without = run(&c).swe.unwrap();
    assert!(with.shifts >= 1 && without.shifts == 0, "shifts {} / {}", with.shifts, without.shifts);
    assert!((with.final_wind_dir_add_deg + 14.25).abs() < 2.0, "dθ {} with the window", with.final_wind_dir_add_deg);
    assert!(
        (without.final_wind_dir_add_deg + 14.25).abs() > 2.0 * (with.final_wind_dir_add_deg + 14.25).abs(),
        "dθ {} without it",
        without.final_wind_dir_add_deg
    );
}

#[test]
fn same_outcome_for_any_thread_count() {
    let c = cfg(Scenario::paper(), 12.0, 24, PlannerKind::Uncertainty, BackendChoice::Cpu);
    let in_pool = |n: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
        pool.install(|| run(&c))
    };
    // NaN fields (the extras this run skips) make `==` false: compare the printed values
    let (a, b) = (in_pool(1), in_pool(2));
    let strip = |mut o: MonitorOutcome| {
        o.wall_s = 0.0;
        if let Some(w) = o.swe.as_mut() {
            (w.step_s, w.analysis_s, w.estimate_s) = (0.0, 0.0, 0.0);
        }
        o
    };
    assert_eq!(format!("{:?}", strip(a)), format!("{:?}", strip(b)));
}

#[test]
fn an_ensemble_beside_sws_changes_none_of_the_papers_numbers() {
    // the ensemble reads the measurements SWS took and draws nothing from the loop's generator,
    // so with the UAVs planning on SWS every SWS, SWH and MWU number is the same as without it
    let mut c = cfg(Scenario::paper(), 15.0, 16, PlannerKind::Paper, BackendChoice::Cpu);
    c.ensemble.as_mut().unwrap().plan_on_swe = false;
    let with = run(&c);
    c.ensemble = None;
    let without = run(&c);
    assert!(with.swe.is_some() && without.swe.is_none());
    assert_eq!((with.e_sws_m, with.e_swh_m, with.e_mwu_m), (without.e_sws_m, without.e_swh_m, without.e_mwu_m));
    assert_eq!(with.replans, without.replans);
    let strip =
        |o: &MonitorOutcome| o.minutes.iter().map(|m| (m.eps_sws_m, m.eps_mwu_m, m.airborne)).collect::<Vec<_>>();
    assert_eq!(strip(&with), strip(&without));
}

#[test]
fn gpu_backend_agrees_with_the_cpu() {
    let c = cfg(uniform(30.0, 2.0, 45.0), 10.0, 16, PlannerKind::Paper, BackendChoice::Gpu);
    let gpu = match run_monitor_detailed(&c, &DetailOptions::outcome_only()) {
        Ok(d) => d.outcome,
        Err(e) => {
            if std::env::var("FIREFRONT_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("FIREFRONT_REQUIRE_GPU=1 but the GPU backend failed: {e}");
            }
            eprintln!("skipping: no GPU adapter ({e})");
            return;
        }
    };
    let mut cc = c.clone();
    cc.ensemble.as_mut().unwrap().backend = BackendChoice::Cpu;
    let cpu = run(&cc);
    let (g, k) = (gpu.swe.unwrap(), cpu.swe.unwrap());
    assert_eq!(g.backend, "gpu");
    // the kernels agree to f32 rounding; the loop's decisions may then differ a little
    assert!((g.e_swe_m - k.e_swe_m).abs() < 0.5 + 0.05 * k.e_swe_m, "gpu {} cpu {}", g.e_swe_m, k.e_swe_m);
    assert!((g.final_ros_factor - k.final_ros_factor).abs() < 0.02);
}
