//! Property tests of fronts on random landscapes: fuel mosaics with non-burnable patches, random
//! slopes and winds, several ignitions. After every step: rings simple, outer rings CCW and
//! holes CW inside their outer ring, no NaN, every vertex on the landscape, burned area never
//! shrinks.

use firefront::behave::surface::FuelMoisture;
use firefront::fire::fronts::{Fronts, FrontsParams, Islands};
use firefront::fire::landscape_model::{LandscapeFire, LandscapeOptions};
use firefront::fire::simulate::{simulate_fronts, FrontsSchedule};
use firefront::geometry::aabb::Aabb;
use firefront::geometry::crossings::is_simple;
use firefront::geometry::ring::{contains_point, regular_polygon, signed_area};
use firefront::geometry::RediscretiseParams;
use firefront::landscape::{Landscape, LandscapeGrid};
use firefront::math::pt;
use firefront::weather::{MoistureTable, Weather};
use proptest::prelude::*;

const FUELS: [u16; 6] = [1, 2, 102, 145, 165, 98];

fn landscape(seed: u64, slope_pct: f32, aspect_deg: f32) -> Landscape {
    let grid = LandscapeGrid { ncols: 40, nrows: 40, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
    let mut land = Landscape::uniform(grid, 1, slope_pct, aspect_deg);
    // patches of 4 × 4 cells, fuel from a hash of the patch (about one in six non-burnable)
    for row in 0..40 {
        for col in 0..40 {
            let h =
                (seed ^ ((row / 4) as u64 * 1_000_003 + (col / 4) as u64)).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
            land.fuel_model[row * 40 + col] = FUELS[(h % FUELS.len() as u64) as usize];
        }
    }
    land
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn fronts_stay_valid_on_random_landscapes(
        seed in any::<u64>(),
        slope in 0.0f32..80.0,
        aspect in 0.0f32..360.0,
        wind in 0.0f64..12.0,
        from in 0.0f64..360.0,
        ignitions in prop::collection::vec((100.0f64..1100.0, 100.0f64..1100.0), 1..4),
    ) {
        let mut land = landscape(seed, slope, aspect);
        // the ignition cells burn
        for &(x, y) in &ignitions {
            let i = land.grid.index(x, y).unwrap();
            land.fuel_model[i] = 1;
        }
        let weather = Weather::constant(wind, from);
        let m = MoistureTable::uniform(FuelMoisture { m1h_pct: 5.0, m10h_pct: 6.0, m100h_pct: 7.0, herb_pct: 40.0, woody_pct: 80.0 });
        let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
        let rings: Vec<_> = ignitions.iter().map(|&(x, y)| regular_polygon(pt(x, y), 3.0, 12)).collect();
        let fronts = Fronts::from_rings(&rings, 0.0);
        let g = land.grid;
        let p = FrontsParams {
            rediscretise: RediscretiseParams { omega_m: 30.0, merge_fraction: 0.1 },
            bounds: Aabb::new(pt(g.x_min_m, g.y_min_m), pt(g.x_max_m(), g.y_max_m())),
            max_spacing_m: 60.0,
            islands: Islands::Keep { min_area_m2: 1800.0 },
        };
        let sched = FrontsSchedule { minutes: 40.0, snapshot_every_min: 10.0, dt_max_s: 60.0, distance_resolution_m: 30.0, max_vertices: f64::INFINITY };
        let mut area = fronts.area_m2();
        let mut failures: Vec<String> = Vec::new();
        simulate_fronts(fronts, &mut model, &p, &sched, |_| None, |f| {
            let a = f.area_m2();
            if a < area - 1e-6 * area.max(1.0) {
                failures.push(format!("t = {}: area {a} < {area}", f.t_min));
            }
            area = a;
            for poly in &f.polygons {
                if !(signed_area(&poly.outer) > 0.0 && is_simple(&poly.outer)) {
                    failures.push(format!("t = {}: outer ring not simple CCW", f.t_min));
                }
                for h in &poly.holes {
                    if !(signed_area(h) < 0.0 && is_simple(h)) {
                        failures.push(format!("t = {}: hole not simple CW", f.t_min));
                    }
                    if !h.iter().all(|&q| contains_point(&poly.outer, q) || poly.outer.contains(&q)) {
                        failures.push(format!("t = {}: hole outside its outer ring", f.t_min));
                    }
                }
                for r in std::iter::once(&poly.outer).chain(&poly.holes) {
                    if !r.iter().all(|q| q.x.is_finite() && q.y.is_finite()
                        && q.x >= g.x_min_m && q.x <= g.x_max_m() && q.y >= g.y_min_m && q.y <= g.y_max_m()) {
                        failures.push(format!("t = {}: a vertex off the landscape or NaN", f.t_min));
                    }
                }
            }
        });
        prop_assert!(failures.is_empty(), "{:?}", &failures[..failures.len().min(5)]);
    }
}
