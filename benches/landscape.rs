//! Landscape fire speed: fire-behaviour evaluations per second (one cell, one weather period;
//! what the per-cell cache saves), the share of a step that the rates take (cached), and whole
//! 4-hour runs on the demo landscape (30 m cells, 200 × 200), the FARSITE-style case; dead-fuel
//! moisture conditioning, and the ensemble kernel with moistures per site class and per fuel
//! model.

use criterion::{criterion_group, criterion_main, Criterion};
use firefront::behave::surface::FuelMoisture;
use firefront::fire::arrival::ArrivalGrid;
use firefront::fire::fronts::{Fronts, FrontsParams, Islands, SpreadModel};
use firefront::fire::landscape_model::{LandscapeFire, LandscapeOptions};
use firefront::fire::simulate::{simulate_fronts, FrontsSchedule};
use firefront::geometry::aabb::Aabb;
use firefront::geometry::ring::regular_polygon;
use firefront::geometry::RediscretiseParams;
use firefront::landscape::Landscape;
use firefront::math::pt;
use firefront::weather::{MoistureTable, Weather};
use std::hint::black_box;

fn setup() -> (Landscape, Weather, MoistureTable) {
    let land = Landscape::demo();
    let weather = Weather::constant(4.5, 225.0);
    let m = MoistureTable::uniform(FuelMoisture {
        m1h_pct: 6.0,
        m10h_pct: 7.0,
        m100h_pct: 8.0,
        herb_pct: 60.0,
        woody_pct: 90.0,
    });
    (land, weather, m)
}

fn params(land: &Landscape) -> FrontsParams {
    let g = land.grid;
    FrontsParams {
        rediscretise: RediscretiseParams { omega_m: g.cell_m, merge_fraction: 0.1 },
        bounds: Aabb::new(pt(g.x_min_m, g.y_min_m), pt(g.x_max_m(), g.y_max_m())),
        max_spacing_m: 2.0 * g.cell_m,
        islands: Islands::Keep { min_area_m2: 2.0 * g.cell_m * g.cell_m },
    }
}

/// The demo's ignition south-west of the lake (as docs/spread-landscape.md).
fn ignition() -> Vec<firefront::math::Point> {
    regular_polygon(pt(-2_097_300.0, 2_041_800.0), 2.0, 16)
}

fn bench(c: &mut Criterion) {
    let (land, weather, m) = setup();
    let mut g = c.benchmark_group("landscape");
    // uncached evaluations: every cell once
    g.bench_function("cell_behavior/40000-cells", |b| {
        b.iter(|| {
            let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
            let mut s = 0.0;
            for i in 0..land.grid.len() {
                if let Some(f) = model.cell_behavior(i, 0.0) {
                    s += f.behavior.surface.ros_head_m_per_min;
                }
            }
            black_box(s)
        })
    });
    // a 4-h fire's front, for the step and its rates
    let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
    let p = params(&land);
    let sched = FrontsSchedule {
        minutes: 240.0,
        snapshot_every_min: 60.0,
        dt_max_s: 60.0,
        distance_resolution_m: 30.0,
        max_vertices: f64::INFINITY,
    };
    let run = simulate_fronts(Fronts::from_rings(&[ignition()], 0.0), &mut model, &p, &sched, |_| None, |_| {});
    let front = run.fronts.clone();
    let n = front.vertex_count();
    g.bench_function(format!("rates-cached/{n}-vertices"), |b| b.iter(|| black_box(front.rates(&mut model))));
    g.bench_function(format!("step/{n}-vertices"), |b| {
        b.iter(|| {
            let mut f = front.clone();
            f.step(&mut model, 30.0, &p);
            black_box(f.vertex_count())
        })
    });
    g.sample_size(10);
    g.bench_function("demo-240-min/simulation", |b| {
        b.iter(|| {
            let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
            black_box(
                simulate_fronts(Fronts::from_rings(&[ignition()], 0.0), &mut model, &p, &sched, |_| None, |_| {}).steps,
            )
        })
    });
    g.bench_function("demo-240-min/simulation+arrival", |b| {
        b.iter(|| {
            let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
            let mut arrival = ArrivalGrid::new(land.grid);
            simulate_fronts(
                Fronts::from_rings(&[ignition()], 0.0),
                &mut model,
                &p,
                &sched,
                |_| None,
                |f| arrival.record(f),
            );
            black_box(arrival.burned_cells())
        })
    });
    // the FARSITE comparison's demo case (docs/farsite-comparison.md): 5 h, the fire wraps the
    // lake, so the front carries a hole for most of the run; the CLI's defaults (steps up to
    // 600 s, the distance resolution sets most)
    let west = Weather::constant(4.4704, 270.0);
    let lake_sched = FrontsSchedule { minutes: 300.0, dt_max_s: 600.0, ..sched };
    let lake_ignition = regular_polygon(pt(-2_097_600.0, 2_042_400.0), 2.0, 16);
    // and the same fire at the comparison's "coarse" resolution (distance resolution and Ω 60 m,
    // spacing 120 m), the setting at which its perimeters agree with FARSITE's as closely as
    // FARSITE's own resolutions agree with each other (docs/farsite-comparison.md)
    let coarse = FrontsParams {
        rediscretise: RediscretiseParams { omega_m: 60.0, merge_fraction: 0.1 },
        max_spacing_m: 120.0,
        ..p
    };
    let coarse_sched = FrontsSchedule { distance_resolution_m: 60.0, ..lake_sched };
    for (name, params, schedule) in
        [("demo-300-min-lake", &p, &lake_sched), ("demo-300-min-lake-60m", &coarse, &coarse_sched)]
    {
        g.bench_function(format!("{name}/simulation+arrival"), |b| {
            b.iter(|| {
                let mut model = LandscapeFire::new(&land, &west, &m, LandscapeOptions::default());
                let mut arrival = ArrivalGrid::new(land.grid);
                let run = simulate_fronts(
                    Fronts::from_rings(std::slice::from_ref(&lake_ignition), 0.0),
                    &mut model,
                    params,
                    schedule,
                    |_| None,
                    |f| arrival.record(f),
                );
                black_box((run.fronts.polygons.iter().map(|q| q.holes.len()).sum::<usize>(), arrival.burned_cells()))
            })
        });
    }
    g.finish();
    let _ = model.ellipse_at(0.0, 0.0, 0.0);
}

/// Dead-fuel moisture conditioning on the demo (its site classes): the sticks through a day of
/// hourly records before a 4-hour fire, and that fire with the moistures conditioned against it
/// with them fixed.
fn bench_conditioning(c: &mut Criterion) {
    use firefront::conditioning::ConditionedMoisture;
    use firefront::weather::clock::ClockTime;
    use firefront::weather::{StationObservation, StationWeather};
    let (land, _, m) = setup();
    let t0 = ClockTime::from_civil(2026, 7, 14, 12, 0);
    let rows = (-24..=4)
        .map(|h| {
            let hour_of_day = (12i32 + h).rem_euclid(24) as f64;
            let warm = (std::f64::consts::PI * (hour_of_day - 9.0) / 12.0).sin();
            StationObservation {
                t_min: 60.0 * h as f64,
                clock: t0.plus_min(60.0 * h as f64),
                air_c: 22.0 + 8.0 * warm,
                rh_pct: 35.0 - 15.0 * warm,
                precip_mm: 0.0,
                cloud_pct: 20.0,
                wet_rh_pct: None,
            }
        })
        .collect();
    let station = StationWeather { elevation_m: 800.0, rows, weather_at_step_end: false };
    let mut weather = Weather::constant(4.5, 225.0);
    weather.station = Some(station.clone());
    let probe = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
    let burnable = |code: u16| probe.fuel_burnable(code);
    let cond = ConditionedMoisture::condition(&land, &station, 39.0, &m, burnable, 240.0).unwrap();
    let mut g = c.benchmark_group("conditioning");
    g.sample_size(10);
    g.bench_function(format!("demo-{}-classes-28-h", cond.sites.len()), |b| {
        b.iter(|| {
            black_box(ConditionedMoisture::condition(&land, &station, 39.0, &m, burnable, 240.0).unwrap().sites.len())
        })
    });
    let ignition = regular_polygon(pt(land.grid.x_min_m + 1500.0, land.grid.y_min_m + 1500.0), 2.0, 16);
    let p = params(&land);
    let sched = FrontsSchedule {
        minutes: 240.0,
        snapshot_every_min: 60.0,
        dt_max_s: 600.0,
        distance_resolution_m: land.grid.cell_m,
        max_vertices: 1e7,
    };
    for conditioned in [false, true] {
        g.bench_function(format!("demo-240-min/{}", if conditioned { "conditioned" } else { "fixed" }), |b| {
            b.iter(|| {
                let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
                if conditioned {
                    model = model.with_conditioned_moisture(&cond, 15.0);
                }
                let every = conditioned.then_some(15.0);
                let run = simulate_fronts(
                    Fronts::from_rings(std::slice::from_ref(&ignition), 0.0),
                    &mut model,
                    &p,
                    &sched,
                    |t| every.map(|e| firefront::fire::landscape_model::moisture_slot_end(e, t)),
                    |_| {},
                );
                black_box(run.fronts.area_m2())
            })
        });
    }
    // the ensemble kernel (CPU) on a 64-member fire grown 60 min on the demo: one set of
    // moistures for every cell (its model rows), every (fuel model, site class) its own (the
    // site rows, each vertex's bed made where its class changes), and each member's moistures
    // per fuel model (moisture groups, as the loop learns them)
    for (per_site, per_model) in [(false, false), (true, false), (false, true)] {
        let mut ens = demo_ensemble(&land, &m, per_site.then_some(&cond), per_model);
        ens.pack();
        let mut backend = firefront::ensemble::Backend::Cpu;
        let name = match (per_site, per_model) {
            (true, _) => "site-rows",
            (_, true) => "moisture-per-model",
            _ => "model-rows",
        };
        eprintln!("kernel-64-members/{name}: {} vertices", ens.packed_vertices());
        g.bench_function(format!("kernel-64-members/{name}"), |b| {
            b.iter(|| ens.run_kernel(&mut backend, 1).expect("kernel"))
        });
    }
    g.finish();
}

/// 64 members on the demo from its ignition, grown 60 min under a 6 m/s south-westerly at
/// the moistures `m`, conditioned per site class by `cond` when given, each member's moistures
/// per fuel model with `per_model` (correlation 0.5 between models).
fn demo_ensemble(
    land: &Landscape,
    m: &MoistureTable,
    cond: Option<&firefront::conditioning::ConditionedMoisture>,
    per_model: bool,
) -> firefront::ensemble::engine::Ensemble {
    use firefront::ensemble::engine::Ensemble;
    use firefront::ensemble::kernel::layout::{FieldGrid, Member32};
    use firefront::ensemble::landscape_forecast::{LandscapeForecast, SiteConditioning};
    let mut lf = LandscapeForecast::new(land, LandscapeOptions::default(), m.clone(), 0.15);
    if per_model {
        lf.moisture_group_codes = firefront::ensemble::landscape_forecast::moisture_group_codes_of(land, &[]);
        lf.moisture_model_correlation = 0.5;
    }
    if let Some(c) = cond {
        let (site, _) = c.most_common_site();
        lf.sites = Some(SiteConditioning {
            moisture: std::sync::Arc::new(c.clone()),
            table: m.clone(),
            members_code: 102,
            members_site: site,
            every_min: 15.0,
        });
    }
    let (ix, iy) = firefront::landscape::demo::DEMO_IGNITION_M;
    let step = firefront::fire::StepParams {
        dt_s: 10.0,
        lb_max: 8.0,
        rediscretise: RediscretiseParams { omega_m: 30.0, merge_fraction: 0.1 },
        domain_m: lf.domain_m(),
    };
    let wind = FieldGrid::uniform(0.0, 6.0, 45f32.to_radians());
    let start = regular_polygon(pt(ix, iy), 10.0, 16);
    let mut ens = Ensemble::new(&start, 0.0, pt(ix, iy), vec![Member32::IDENTITY; 64], None, wind, step);
    lf.attach(&mut ens, 1);
    let mut backend = firefront::ensemble::Backend::Cpu;
    for _ in 0..360 {
        ens.step(&mut backend).expect("step");
    }
    ens
}

criterion_group!(benches, bench, bench_conditioning);
criterion_main!(benches);
