//! Forecast ensembles end to end: zero perturbation reproduces the `spread` engine, results do
//! not depend on the thread count, the GPU backend gives the CPU backend's forecast, and the
//! CLI writes what it promises and rejects bad flags with exit code 2.

use firefront::ensemble::forecast::{build_ensemble, run_forecast, ForecastConfig, TruthSpec};
use firefront::ensemble::Backend;
use firefront::ensemble::PerturbationSpec;
use firefront::field::FireInputs;
use firefront::fire::{Front, StepParams};
use firefront::geometry::boolean::intersection_area;
use firefront::geometry::{area, regular_polygon};
use firefront::math::pt;
use firefront::metrics::hausdorff;
use firefront::scenario::Scenario;

fn config(inputs: FireInputs, members: usize, perturb: PerturbationSpec, horizon_min: f64) -> ForecastConfig {
    let start = regular_polygon(pt(10_000.0, 10_000.0), 300.0, 60);
    ForecastConfig {
        more_fires: Vec::new(),
        assimilated: None,
        memory: firefront::assimilation::memory::ParameterMemory::default(),
        turns: Default::default(),
        start_ring: start.clone(),
        start_t_min: 30.0,
        horizon_min,
        members,
        seed: 7,
        perturb,
        inputs: inputs.clone(),
        truth: Some(TruthSpec { rings: vec![start], inputs, landscape: None, place_moisture: None }),
        step: StepParams::default(),
        field_cell_m: 50.0,
        field_refresh_min: 1.0,
        grid_cell_m: 50.0,
        snapshot_every_min: 1.0,
        assets: Vec::new(),
        observations: Vec::new(),
        observe: Default::default(),
    }
}

#[test]
fn zero_perturbation_members_equal_the_spread_engine() {
    // uniform fields: the kernel grid is exact, so only f32 vs f64 separates the two
    let inputs = FireInputs::uniform(25.0, 4.0, 60f64.to_radians());
    let cfg = config(inputs.clone(), 3, PerturbationSpec::none(), 20.0);
    let mut ens = build_ensemble(&cfg);
    let mut front = Front::new(cfg.start_ring.clone(), cfg.start_t_min);
    let mut backend = Backend::Cpu;
    for _ in 0..240 {
        ens.step(&mut backend).unwrap();
        front.step(&inputs, &cfg.step);
    }
    for m in 0..3 {
        let ring = ens.ring_abs(m);
        let (a, b) = (area(&ring), front.area_m2());
        assert!((a - b).abs() / b < 1e-4, "member {m}: area {a} vs {b}");
        let h = hausdorff(&ring, &front.ring);
        assert!(h < 0.5, "member {m}: Hausdorff {h} m");
        assert_eq!(ring.len(), front.ring.len(), "member {m}: vertex count");
    }
    assert_eq!(ens.rings[0], ens.rings[1]);
}

#[test]
fn zero_perturbation_on_the_paper_fields_tracks_the_spread_engine() {
    // heterogeneous fields sampled on a 50 m grid: close, not identical
    let s = Scenario::paper();
    let inputs = s.true_inputs(3).unwrap();
    let cfg = ForecastConfig { field_cell_m: 25.0, ..config(inputs.clone(), 2, PerturbationSpec::none(), 15.0) };
    let mut ens = build_ensemble(&cfg);
    let mut front = Front::new(cfg.start_ring.clone(), cfg.start_t_min);
    let mut backend = Backend::Cpu;
    let dt = cfg.step.dt_s / 60.0;
    for k in 1..=180 {
        if (k - 1) % 12 == 0 && k > 1 {
            let g = firefront::ensemble::fields::sample_grid(
                &inputs,
                ens.origin,
                25_000.0,
                25.0,
                30.0 + (k - 1) as f64 * dt,
            );
            ens.set_grid(g);
        }
        ens.step(&mut backend).unwrap();
        front.step(&inputs, &cfg.step);
    }
    let ring = ens.ring_abs(0);
    let inter = intersection_area(&ring, &front.ring);
    let dice = 2.0 * inter / (area(&ring) + front.area_m2());
    assert!(dice > 0.995, "Sørensen {dice}");
}

#[test]
fn same_seed_same_forecast_whatever_the_thread_count() {
    let s = Scenario::paper();
    let inputs = s.true_inputs(5).unwrap();
    let cfg = config(inputs, 24, PerturbationSpec::default(), 8.0);
    let a = run_forecast(&cfg, &mut Backend::Cpu).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let b = pool.install(|| run_forecast(&cfg, &mut Backend::Cpu)).unwrap();
    let pool3 = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
    let c = pool3.install(|| run_forecast(&cfg, &mut Backend::Cpu)).unwrap();
    assert_eq!(a.probability, b.probability);
    assert_eq!(a.probability, c.probability);
    for k in 0..3 {
        let (x, y) = (&a.arrival_quantiles[k].1, &b.arrival_quantiles[k].1);
        assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
    assert_eq!(a.skill, b.skill);
    // and the ensemble spreads: some cells are neither 0 nor 1
    assert!(a.probability.iter().any(|&p| p > 0.0 && p < 1.0));
}

#[test]
fn scores_by_lead_time_are_the_scores_of_the_shorter_forecast() {
    // the score at lead 30 min of a 65-min forecast is the score of the 30-min forecast (the
    // same members, snapshots and truth up to then); the last lead is the horizon's skill
    let inputs = FireInputs::uniform(8.0, 3.0, 1.0);
    let long = run_forecast(&config(inputs.clone(), 6, PerturbationSpec::default(), 65.0), &mut Backend::Cpu).unwrap();
    let short = run_forecast(&config(inputs, 6, PerturbationSpec::default(), 30.0), &mut Backend::Cpu).unwrap();
    let leads: Vec<f64> = long.leads.iter().map(|l| l.lead_min).collect();
    assert_eq!(leads, vec![30.0, 60.0, 65.0]);
    assert_eq!(long.leads[0].t_min, 60.0);
    // (compared as JSON: empty reliability bins hold NaN, which is not equal to itself)
    let json = |s: &firefront::ensemble::skill::Skill| serde_json::to_string(s).unwrap();
    assert_eq!(json(&long.leads[0].skill), json(short.skill.as_ref().unwrap()));
    assert_eq!(json(&long.leads[2].skill), json(long.skill.as_ref().unwrap()));
    assert!(long.leads[1].skill.crps_arrival_min > 0.0);
    assert_eq!(short.leads.len(), 1, "a 30-min forecast: its horizon only");
}

#[test]
fn forecast_skill_is_sane() {
    // a perfect-model ensemble: the truth is one plausible member, the P50 hugs it
    let inputs = FireInputs::uniform(20.0, 3.0, 1.0);
    let cfg = config(inputs, 32, PerturbationSpec::default(), 20.0);
    let r = run_forecast(&cfg, &mut Backend::Cpu).unwrap();
    let sk = r.skill.unwrap();
    assert!(sk.sorensen_p50 > 0.9, "{sk:?}");
    assert!(sk.brier < sk.brier_reference, "{sk:?}");
    assert!(sk.crps_arrival_min >= 0.0 && sk.crps_arrival_min < 5.0);
    // the probability is monotone inward: P90 inside P50 inside P10 (by area)
    let areas: Vec<f64> = r.contours.iter().map(|c| c.polygons.iter().map(|p| p.area_m2()).sum()).collect();
    assert!(areas[0] >= areas[1] && areas[1] >= areas[2], "{areas:?}");
    // quantile arrival times are ordered: t10 ≤ t50 ≤ t90 wherever all are set
    let q = &r.arrival_quantiles;
    for i in 0..q[0].1.len() {
        let (a, b, c) = (q[0].1[i], q[1].1[i], q[2].1[i]);
        if !c.is_nan() {
            assert!(a <= b && b <= c, "cell {i}: {a} {b} {c}");
        }
    }
}

/// Any wgpu adapter (lavapipe in CI), or `None` with a notice; CI sets FIREFRONT_REQUIRE_GPU=1 so
/// that a missing adapter fails instead of skipping.
fn gpu_backend() -> Option<Backend> {
    match firefront::ensemble::kernel::gpu::GpuKernel::new(true) {
        Ok(k) => Some(Backend::Gpu(Box::new(k))),
        Err(e) => {
            if std::env::var("FIREFRONT_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("FIREFRONT_REQUIRE_GPU=1 but no GPU adapter: {e}");
            }
            eprintln!("skipping GPU test: no adapter ({e})");
            None
        }
    }
}

#[test]
fn gpu_forecast_matches_the_cpu_forecast() {
    let Some(mut gpu) = gpu_backend() else { return };
    let s = Scenario::paper();
    let inputs = s.true_inputs(2).unwrap();
    let cfg = config(inputs, 16, PerturbationSpec::default(), 6.0);
    let c = run_forecast(&cfg, &mut Backend::Cpu).unwrap();
    let g = run_forecast(&cfg, &mut gpu).unwrap();
    assert_eq!(g.backend, "gpu");
    let differ = c.probability.iter().zip(&g.probability).filter(|(a, b)| a != b).count();
    let burned = c.probability.iter().filter(|&&p| p > 0.0).count();
    eprintln!("cells that differ: {differ} of {burned} burned");
    assert!(differ as f64 <= 0.01 * burned as f64, "{differ} of {burned} cells differ");
    let (sc, sg) = (c.skill.unwrap(), g.skill.unwrap());
    assert!((sc.sorensen_p50 - sg.sorensen_p50).abs() < 0.01);
}

#[test]
fn point_assets_at_cell_centres_agree_with_the_arrival_grids() {
    // A point asset at a cell's centre is reached exactly when that cell burns (both test the
    // centre against the same ring, even-odd), so its probability and arrival quantiles are the
    // grids' values there, and its true arrival the true arrival grid's.
    use firefront::ensemble::assets::{Asset, AssetShape};
    use firefront::geometry::grid::GridSpec;
    let inputs = FireInputs::uniform(20.0, 3.0, 1.0);
    let mut cfg = config(inputs, 16, PerturbationSpec::default(), 20.0);
    let g = GridSpec::covering_domain(cfg.step.domain_m, cfg.grid_cell_m);
    let (c0, r0) = ((10_000.0 / g.cell_m) as i64, (10_000.0 / g.cell_m) as i64);
    let cells: Vec<(usize, usize)> =
        (-4..=4).flat_map(|i| (-4..=4).map(move |j| ((c0 + 3 * i) as usize, (r0 + 3 * j) as usize))).collect();
    cfg.assets = cells
        .iter()
        .map(|&(ix, iy)| Asset { name: format!("{ix},{iy}"), shape: AssetShape::Points(vec![g.centre(ix, iy)]) })
        .collect();
    let r = run_forecast(&cfg, &mut Backend::Cpu).unwrap();
    assert_eq!(r.grid, g);
    assert_eq!(r.assets.len(), cells.len());
    let ta = r.truth_arrival_min.as_ref().unwrap();
    let mut partial = 0;
    for (a, &(ix, iy)) in r.assets.iter().zip(&cells) {
        let i = iy * g.nx + ix;
        assert_eq!(a.reached as f32, (r.probability[i] * r.members as f32).round(), "{}", a.name);
        partial += usize::from(a.reached > 0 && a.reached < r.members);
        for (k, &(q, t)) in a.arrival_quantiles_min.iter().enumerate() {
            let cell = r.arrival_quantiles[k].1[i];
            match t {
                Some(t) => assert!((t as f32 - cell).abs() < 1e-3, "{} P{q}: {t} vs {cell}", a.name),
                None => assert!(cell.is_nan(), "{} P{q}: none vs {cell}", a.name),
            }
        }
        match a.true_arrival_min.expect("a truth") {
            Some(t) => assert!((t as f32 - ta[i]).abs() < 1e-3, "{}: {t} vs {}", a.name, ta[i]),
            None => assert!(ta[i].is_nan(), "{}", a.name),
        }
    }
    // the set is not trivial: some assets are reached by some members only, some never, some at the start
    assert!(partial > 0, "{:?}", r.assets);
    assert!(r.assets.iter().any(|a| a.reached == 0));
    assert!(r.assets.iter().any(|a| a.arrival_quantiles_min[2].1 == Some(cfg.start_t_min)));
}

#[test]
fn gpu_forecast_matches_the_cpu_forecast_when_members_learn_mid_run() {
    // the members' parameters change between steps (an observed perimeter at 34 min, the wind
    // offsets relaxing every 5 min): the GPU must see every change, as the CPU does
    use firefront::assimilation::memory::ParameterMemory;
    use firefront::assimilation::observed::{Observed, TimedObservation};
    use firefront::assimilation::parameters::{MemberParameters, ParameterPrior};
    use firefront::ensemble::from_monitor::AssimilatedStart;
    let Some(mut gpu) = gpu_backend() else { return };
    let s = Scenario::paper();
    let inputs = s.true_inputs(2).unwrap();
    let mut cfg = config(inputs, 16, PerturbationSpec::default(), 12.0);
    let prior = ParameterPrior::default();
    let parameters = MemberParameters::draw(&prior, s.domain.size_m, 3, 16);
    cfg.assimilated = Some(AssimilatedStart {
        rings: vec![cfg.start_ring.clone(); 16],
        parameters,
        prior,
        moisture_factors: None,
        moisture_pairs_per_member: 1,
        fuel_choices: None,
        fuel_latents: None,
        shifts: None,
    });
    cfg.memory = ParameterMemory { ros_min: 20.0, wind_min: 2.0 };
    let seen = regular_polygon(pt(10_000.0, 10_000.0), 700.0, 80);
    cfg.observations = vec![TimedObservation { t_min: 34.0, what: Observed::Perimeters(vec![seen]), feature: 0 }];
    let c = run_forecast(&cfg, &mut Backend::Cpu).unwrap();
    let g = run_forecast(&cfg, &mut gpu).unwrap();
    assert_eq!((c.analyses.len(), g.analyses.len()), (1, 1));
    assert!((c.analyses[0].mean_ros_factor - g.analyses[0].mean_ros_factor).abs() < 1e-3);
    let differ = c.probability.iter().zip(&g.probability).filter(|(a, b)| a != b).count();
    let burned = c.probability.iter().filter(|&&p| p > 0.0).count();
    assert!(differ as f64 <= 0.01 * burned as f64, "{differ} of {burned} cells differ");
    // and the learning mattered: without it the forecast is another one
    let mut frozen = cfg.clone();
    frozen.observations.clear();
    frozen.memory = ParameterMemory::forever();
    let f = run_forecast(&frozen, &mut Backend::Cpu).unwrap();
    let moved = c.probability.iter().zip(&f.probability).filter(|(a, b)| a != b).count();
    assert!(moved as f64 > 0.05 * burned as f64, "only {moved} of {burned} cells changed");
}
