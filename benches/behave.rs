//! Fire behaviour evaluations per second: the per-vertex call of the landscape engine
//! (`SurfaceFuelbed::spread`, wind and slope varying over a cached fuel bed), the same with crown
//! fire, and the per-cell precomputation (`SurfaceFuelbed::new`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use firefront::behave::crown::CrownMethod;
use firefront::behave::fuel_models::{lookup, Fuel};
use firefront::behave::surface::{FuelMoisture, SiteInputs, SurfaceFuelbed, SurfaceOptions};
use firefront::behave::{FireBehavior, Stand, Wind};
use std::hint::black_box;

const N: usize = 1024;
const D2L2: FuelMoisture =
    FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 60.0, woody_pct: 90.0 };

/// N sites with wind 0–10 m/s, slope 0–60 %, all directions (a deterministic spread of values).
fn sites() -> Vec<SiteInputs> {
    (0..N)
        .map(|i| {
            let t = i as f64 / N as f64;
            SiteInputs {
                wind_midflame_m_per_s: 10.0 * ((7.0 * t) % 1.0),
                wind_from_deg: 360.0 * ((13.0 * t) % 1.0),
                slope_pct: 60.0 * ((5.0 * t) % 1.0),
                aspect_deg: 360.0 * ((3.0 * t) % 1.0),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let sites = sites();
    let opt = SurfaceOptions::default();
    let mut g = c.benchmark_group("behave_surface_spread");
    g.throughput(Throughput::Elements(N as u64));
    for code in ["GR2", "SH5", "TL8"] {
        let Some(Fuel::Burnable(model)) = lookup(code) else { unreachable!() };
        let bed = SurfaceFuelbed::new(&model, &D2L2);
        g.bench_with_input(BenchmarkId::from_parameter(code), &bed, |b, bed| {
            b.iter(|| sites.iter().map(|s| bed.spread(black_box(s), &opt).ros_head_m_per_min).sum::<f64>())
        });
    }
    g.finish();

    let mut g = c.benchmark_group("behave_evaluate_with_crown");
    g.throughput(Throughput::Elements(N as u64));
    let stand = Stand {
        canopy_cover_pct: 60.0,
        canopy_height_m: 20.0,
        canopy_base_height_m: 2.0,
        canopy_bulk_density_kg_per_m3: 0.15,
        foliar_moisture_pct: 100.0,
    };
    let fuel = lookup("TU5").unwrap_or(Fuel::NonBurnable { number: 0, code: "" });
    for method in [CrownMethod::ScottReinhardt, CrownMethod::Cruz] {
        let fb = FireBehavior::new(&fuel, D2L2, Some(stand), method, opt);
        let waf = fb.waf();
        g.bench_function(BenchmarkId::from_parameter(format!("{method:?}")), |b| {
            b.iter(|| {
                sites
                    .iter()
                    .map(|s| {
                        let w = Wind::TwentyFoot { speed_m_per_s: 3.0 * s.wind_midflame_m_per_s, waf };
                        fb.evaluate(w, s.wind_from_deg, s.slope_pct, s.aspect_deg).surface.ros_head_m_per_min
                    })
                    .sum::<f64>()
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("behave_fuelbed_new");
    g.throughput(Throughput::Elements(N as u64));
    let Some(Fuel::Burnable(gs2)) = lookup("GS2") else { unreachable!() };
    g.bench_function("GS2", |b| {
        b.iter(|| {
            (0..N)
                .map(|i| {
                    let m = FuelMoisture { m1h_pct: 3.0 + (i % 10) as f64, herb_pct: 30.0 + (i % 90) as f64, ..D2L2 };
                    SurfaceFuelbed::new(black_box(&gs2), &m).ros0_ft_per_min
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
