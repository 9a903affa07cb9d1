//! Fire spread on landscapes: the projected Minkowski oracle on a plane slope, fronts wrapping
//! around a lake (an island with the right area), fires merging, arrival times.

use firefront::behave::crown::CrownMethod;
use firefront::behave::fuel_models::{lookup, Fuel};
use firefront::behave::surface::{FuelMoisture, SurfaceOptions};
use firefront::behave::{FireBehavior, Wind};
use firefront::fire::arrival::ArrivalGrid;
use firefront::fire::fronts::{Fronts, FrontsParams, Islands};
use firefront::fire::landscape_model::{CrownSpread, LandscapeFire, LandscapeOptions};
use firefront::fire::simulate::{simulate_fronts, FrontsSchedule};
use firefront::geometry::aabb::Aabb;
use firefront::geometry::crossings::is_simple;
use firefront::geometry::ring::{contains_point, regular_polygon, signed_area};
use firefront::geometry::RediscretiseParams;
use firefront::landscape::{Landscape, LandscapeGrid};
use firefront::math::{pt, Point, Vector};
use firefront::weather::{MoistureTable, Weather};

fn moisture() -> FuelMoisture {
    FuelMoisture { m1h_pct: 6.0, m10h_pct: 7.0, m100h_pct: 8.0, herb_pct: 30.0, woody_pct: 90.0 }
}

fn params(land: &Landscape, omega_m: f64) -> FrontsParams {
    let g = land.grid;
    FrontsParams {
        rediscretise: RediscretiseParams { omega_m, merge_fraction: 0.1 },
        bounds: Aabb::new(pt(g.x_min_m, g.y_min_m), pt(g.x_max_m(), g.y_max_m())),
        max_spacing_m: f64::INFINITY,
        islands: Islands::Keep { min_area_m2: 2.0 * g.cell_m * g.cell_m },
    }
}

/// The horizontal projection of the surface ellipse, written out point by point (independent of
/// the engine's support function): the head along the map azimuth `dir_deg` mapped onto the
/// slope, the ellipse traced on the surface, each point brought down to the map.
fn projected_support(head: f64, lb: f64, dir_deg: f64, slope_pct: f64, aspect_deg: f64, n: Vector) -> f64 {
    let hb = (lb + (lb * lb - 1.0).sqrt()) / (lb - (lb * lb - 1.0).sqrt());
    let back = head / hb;
    let b = 0.5 * (head + back);
    let a = b / lb;
    let c = b - back;
    let phi = (slope_pct / 100.0).atan();
    let up = {
        let (s, c) = (aspect_deg + 180.0).to_radians().sin_cos();
        Vector::new(s, c)
    };
    let stretch = |v: Vector, k: f64| v + (k - 1.0) * up.dot(&v) * up;
    let w = {
        let (s, c) = dir_deg.to_radians().sin_cos();
        let v = stretch(Vector::new(s, c), 1.0 / phi.cos());
        v / v.norm()
    };
    let wp = Vector::new(w.y, -w.x);
    (0..20_000)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 20_000.0;
            let surface = w * (c + b * t.cos()) + wp * (a * t.sin());
            n.dot(&stretch(surface, phi.cos()))
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn plane_slope_matches_the_projected_minkowski_oracle() {
    let grid = LandscapeGrid { ncols: 200, nrows: 200, x_min_m: 500_000.0, y_min_m: 4_000_000.0, cell_m: 30.0 };
    let (slope, aspect) = (40.0, 135.0);
    let land = Landscape::uniform(grid, 102, slope, aspect);
    let weather = Weather::constant(5.0, 200.0);
    let m = MoistureTable::uniform(moisture());
    let opt = LandscapeOptions { waf: Some(0.4), ..Default::default() };
    let mut model = LandscapeFire::new(&land, &weather, &m, opt);
    let centre = pt(503_000.0, 4_003_000.0);
    let r0 = 1.0;
    let fronts = Fronts::from_rings(&[regular_polygon(centre, r0, 64)], 0.0);
    let sched = FrontsSchedule {
        minutes: 60.0,
        snapshot_every_min: 30.0,
        dt_max_s: 60.0,
        distance_resolution_m: 10.0,
        max_vertices: f64::INFINITY,
    };
    let run = simulate_fronts(fronts, &mut model, &params(&land, 10.0), &sched, |_| None, |_| {});
    assert_eq!(run.fronts.polygons.len(), 1);
    let ring = &run.fronts.polygons[0].outer;
    assert!(is_simple(ring));

    // BehavePlus numbers for this site, straight from the behave module
    let Some(fuel @ Fuel::Burnable(_)) = lookup("GR2") else { panic!() };
    let fb = FireBehavior::new(&fuel, moisture(), None, CrownMethod::default(), SurfaceOptions::default());
    let s = fb.evaluate(Wind::TwentyFoot { speed_m_per_s: 5.0, waf: 0.4 }, 200.0, slope as f64, aspect as f64).surface;
    // FARSITE's ratio on a slope: from the vector sum of the midflame wind and the slope's
    // equivalent wind (the wind whose factor equals the slope factor), in ft/min
    let bed = &fb.surface_bed;
    let ft_min = 196.850_393_700_787_4; // per m/s
    let u_mid = 5.0 * 0.4 * ft_min;
    let u_slope = bed.wind_for_factor(bed.slope_factor(slope as f64 / 100.0));
    let theta = (200.0f64 - aspect as f64).to_radians();
    let u_sum = (u_mid * u_mid + u_slope * u_slope + 2.0 * u_mid * u_slope * theta.cos()).sqrt() / ft_min;
    let lb = firefront::fire::ellipse::length_to_breadth(u_sum, 8.0);
    assert!(lb > s.length_to_breadth, "FARSITE's slope ratio is the wider one: {lb} vs {}", s.length_to_breadth);
    let t = 60.0;
    let head_run = s.ros_head_m_per_min * t;
    let mut worst = 0.0f64;
    for k in 0..360 {
        let a = (k as f64).to_radians();
        let n = Vector::new(a.sin(), a.cos());
        let reach = ring.iter().map(|q| n.dot(&(q - centre))).fold(f64::NEG_INFINITY, f64::max);
        let expect = r0
            + t * projected_support(
                s.ros_head_m_per_min,
                lb,
                s.direction_max_spread_deg,
                slope as f64,
                aspect as f64,
                n,
            );
        worst = worst.max((reach - expect).abs());
    }
    assert!(worst < 0.005 * head_run, "worst support error {worst:.2} m, head run {head_run:.1} m");
    // and the slope did something: the upslope reach is shorter than on the surface
    assert!(head_run > 500.0, "{head_run}");
}

fn lake_landscape() -> Landscape {
    let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
    let mut land = Landscape::uniform(grid, 2, 0.0, 0.0);
    // a square lake of 10 × 10 cells (300 m) centred at (1500, 1800)
    for row in 0..100 {
        for col in 0..100 {
            let (x, y) = grid.centre(col, row);
            if (x - 1500.0).abs() < 150.0 && (y - 1800.0).abs() < 150.0 {
                land.fuel_model[row * 100 + col] = 98;
            }
        }
    }
    land
}

#[test]
fn the_fire_wraps_around_a_lake_and_keeps_it_as_a_hole() {
    let land = lake_landscape();
    let weather = Weather::constant(6.0, 180.0); // from the south: the head runs north
    let m = MoistureTable::uniform(moisture());
    let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions { waf: Some(0.4), ..Default::default() });
    let fronts = Fronts::from_rings(&[regular_polygon(pt(1500.0, 1300.0), 2.0, 32)], 0.0);
    let sched = FrontsSchedule {
        minutes: 90.0,
        snapshot_every_min: 30.0,
        dt_max_s: 60.0,
        distance_resolution_m: 10.0,
        max_vertices: f64::INFINITY,
    };
    let mut arrival = ArrivalGrid::new(land.grid);
    let mut area = 0.0;
    let run = simulate_fronts(
        fronts,
        &mut model,
        &params(&land, 15.0),
        &sched,
        |_| None,
        |after| {
            arrival.record(after);
            assert!(after.area_m2() >= area - 1e-6, "burned area shrank at t = {}", after.t_min);
            area = after.area_m2();
        },
    );
    let f = &run.fronts;
    assert_eq!(f.polygons.len(), 1, "one fire");
    let poly = &f.polygons[0];
    assert!(contains_point(&poly.outer, pt(1500.0, 2300.0)), "the head passed the lake");
    assert_eq!(poly.holes.len(), 1, "the lake is an island");
    let hole = &poly.holes[0];
    assert!(signed_area(hole) < 0.0 && is_simple(hole));
    let lake_m2 = 300.0 * 300.0;
    let hole_m2 = -signed_area(hole);
    // the hole is the lake, give or take the chords across its corners
    assert!((hole_m2 - lake_m2).abs() < 0.03 * lake_m2, "hole {hole_m2:.0} m² vs lake {lake_m2} m²");
    // no lake cell burned
    for (i, &code) in land.fuel_model.iter().enumerate() {
        if code == 98 {
            assert!(arrival.t_min_at(i).is_nan(), "lake cell {i} burned");
        }
    }
    assert!(arrival.burned_cells() > 500);
}

#[test]
fn two_ignitions_on_a_landscape_merge() {
    let land = lake_landscape();
    let weather = Weather::constant(2.0, 90.0);
    let m = MoistureTable::uniform(moisture());
    let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions { waf: Some(0.4), ..Default::default() });
    let rings: Vec<Vec<Point>> =
        vec![regular_polygon(pt(600.0, 600.0), 2.0, 16), regular_polygon(pt(800.0, 600.0), 2.0, 16)];
    let fronts = Fronts::from_rings(&rings, 0.0);
    assert_eq!(fronts.polygons.len(), 2);
    let sched = FrontsSchedule {
        minutes: 60.0,
        snapshot_every_min: 15.0,
        dt_max_s: 60.0,
        distance_resolution_m: 10.0,
        max_vertices: f64::INFINITY,
    };
    let run = simulate_fronts(fronts, &mut model, &params(&land, 15.0), &sched, |_| None, |_| {});
    assert_eq!(run.snapshots.first().map(|s| s.polygons.len()), Some(2));
    assert_eq!(run.fronts.polygons.len(), 1, "merged");
    assert_eq!(run.snapshots.len(), 5);
    assert!((run.fronts.t_min - 60.0).abs() < 1e-9);
}

#[test]
fn rasters_report_the_head_where_the_head_crossed() {
    use firefront::fire::behaviour_rasters::behaviour_rasters;
    let grid = LandscapeGrid { ncols: 80, nrows: 80, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
    let land = Landscape::uniform(grid, 2, 0.0, 0.0);
    let weather = Weather::constant(6.0, 270.0); // from the west: the head runs east
    let m = MoistureTable::uniform(moisture());
    let opt = LandscapeOptions { waf: Some(0.4), ..Default::default() };
    let mut model = LandscapeFire::new(&land, &weather, &m, opt);
    let fronts = Fronts::from_rings(&[regular_polygon(pt(600.0, 1200.0), 2.0, 32)], 0.0);
    let sched = FrontsSchedule {
        minutes: 60.0,
        snapshot_every_min: 60.0,
        dt_max_s: 60.0,
        distance_resolution_m: 10.0,
        max_vertices: f64::INFINITY,
    };
    let mut arrival = ArrivalGrid::new(land.grid);
    simulate_fronts(fronts, &mut model, &params(&land, 15.0), &sched, |_| None, |a| arrival.record(a));
    let r = behaviour_rasters(&mut model, &arrival);
    let Some(fuel @ Fuel::Burnable(_)) = lookup("2") else { panic!() };
    let fb = FireBehavior::new(&fuel, moisture(), None, CrownMethod::default(), SurfaceOptions::default());
    let s = fb.evaluate(Wind::TwentyFoot { speed_m_per_s: 6.0, waf: 0.4 }, 270.0, 0.0, 0.0).surface;
    // the row of the ignition, a few cells behind the farthest burned cell east
    let row = (grid.nrows as f64 - 1200.0 / 30.0) as usize;
    let last = (0..grid.ncols).rev().find(|&c| !arrival.t_min_at(row * grid.ncols + c).is_nan()).unwrap();
    let i = row * grid.ncols + last - 3;
    let rel = |a: f32, b: f64| (a as f64 - b).abs() / b;
    assert!(rel(r.ros_m_per_min[i], s.ros_head_m_per_min) < 0.02, "{} vs {}", r.ros_m_per_min[i], s.ros_head_m_per_min);
    assert!(rel(r.fireline_intensity_kw_per_m[i], s.fireline_intensity_kw_per_m) < 0.02);
    assert!(rel(r.flame_length_m[i], s.flame_length_m) < 0.02);
    assert_eq!(r.crown_fire_activity[i], 1);
    // the back of the fire, west of the ignition, burns slower
    let first = (0..grid.ncols).find(|&c| !arrival.t_min_at(row * grid.ncols + c).is_nan()).unwrap();
    let back = r.ros_m_per_min[row * grid.ncols + first + 2];
    assert!((back as f64) < 0.3 * s.ros_head_m_per_min, "back {back}");
    // unburned cells are NaN / activity 0
    assert!(r.ros_m_per_min[0].is_nan() && r.crown_fire_activity[0] == 0);
}

/// The FARSITE comparison's moistures: 6/7/8 % dead, 60 % herbaceous, 90 % woody.
fn farsite_moistures() -> MoistureTable {
    MoistureTable::uniform(FuelMoisture {
        m1h_pct: 6.0,
        m10h_pct: 7.0,
        m100h_pct: 8.0,
        herb_pct: 60.0,
        woody_pct: 90.0,
    })
}

/// The FARSITE comparison's crown stand on its 300 × 300 grid of 30 m: TU5 under 50 % cover, 15 m
/// stands, `base_m` crown bases, 0.2 kg/m³; the slope level at 500 m as `make_lcp` writes it.
fn crown_stand(base_m: f32, slope_pct: f32, aspect_deg: f32) -> Landscape {
    let grid = LandscapeGrid { ncols: 300, nrows: 300, x_min_m: 500_000.0, y_min_m: 4_100_000.0, cell_m: 30.0 };
    let mut land = Landscape::uniform(grid, 165, slope_pct, aspect_deg);
    let n = grid.len();
    land.elevation_m = vec![500.0; n];
    (land.canopy_cover_pct, land.canopy_height_m) = (vec![50.0; n], vec![15.0; n]);
    (land.canopy_base_height_m, land.canopy_bulk_density_kg_per_m3) = (vec![base_m; n], vec![0.2; n]);
    land.has_canopy = true;
    land
}

/// A fire from `spread`'s point ignition (a 2-m ring of 16) at firefront's default resolution on
/// a 30-m landscape (distance resolution and Ω 30 m, spacing cap 60 m, steps up to 600 s),
/// snapshots every hour; the arrival grid recorded.
fn farsite_case_run(
    model: &mut LandscapeFire,
    land: &Landscape,
    ign: Point,
    minutes: f64,
) -> (firefront::fire::simulate::FrontsRun, ArrivalGrid) {
    let fronts = Fronts::from_rings(&[regular_polygon(ign, 2.0, 16)], 0.0);
    let sched = FrontsSchedule {
        minutes,
        snapshot_every_min: 60.0,
        dt_max_s: 600.0,
        distance_resolution_m: 30.0,
        max_vertices: f64::INFINITY,
    };
    let mut p = params(land, 30.0);
    p.max_spacing_m = 60.0;
    let mut arrival = ArrivalGrid::new(land.grid);
    let run = simulate_fronts(fronts, model, &p, &sched, |_| None, |a| arrival.record(a));
    (run, arrival)
}

/// Head run along `toward` (a unit vector), widest extent across it and area (ha, outer rings,
/// as FARSITE's perimeter file holds no holes) of the snapshot at `t_min`.
fn head_width_area(
    run: &firefront::fire::simulate::FrontsRun,
    ign: Point,
    toward: Vector,
    t_min: f64,
) -> (f64, f64, f64) {
    let snap = run.snapshots.iter().find(|s| (s.t_min - t_min).abs() < 1e-6).expect("a snapshot at the hour");
    let pts: Vec<Point> = snap.polygons.iter().flat_map(|p| p.outer.iter().copied()).collect();
    let head = pts.iter().map(|q| (*q - ign).dot(&toward)).fold(f64::MIN, f64::max);
    let across = Vector::new(-toward.y, toward.x);
    let (lo, hi) = pts.iter().fold((f64::MAX, f64::MIN), |(lo, hi), q| {
        let c = (*q - ign).dot(&across);
        (lo.min(c), hi.max(c))
    });
    let area = snap.polygons.iter().map(|p| signed_area(&p.outer)).sum::<f64>() / 1e4;
    (head, hi - lo, area)
}

/// Active crown fires against FARSITE's on the same landscapes, as data: FARSITE 5 built from its
/// public source (github.com/firelab/farsite at eb2f9ef, `-O2`), Scott & Reinhardt crown fire, no
/// acceleration or spotting, run by `scripts/farsite-compare.py --cases crown,crown23
/// --farsite-res 7.5,15` on 23 Dec 2026 (docs/farsite-comparison.md). FARSITE's crown fires move
/// with its resolution (at its usual 30 / 60 m the 4-h area is 315 and 140 ha; at 15 / 30 m, 318
/// and 120 ha); 7.5 / 15 m is the finest run. TU5 under 50 % cover, 15 m stands, 0.2 kg/m³, crown
/// bases 2 m (`crown`) or 2.3 m (`crown23`), a 20-mph 20-ft wind from the west, moistures
/// 6/7/8/60/90 (FARSITE conditions the dead ones to about 6.1 %). Head run, widest extent across
/// the wind and area of its perimeter at 3 and 4 h (from the shapefile):
/// t min, head run m, width m, area ha.
type CrownReference = (f64, f64, f64, f64);
const FARSITE_CROWN: [(f32, [CrownReference; 2]); 2] = [
    // crown base m, then the references at 3 and 4 h
    (2.0, [(180.0, 3411.0, 857.0, 192.0), (240.0, 4551.0, 1149.0, 345.5)]),
    (2.3, [(180.0, 3312.0, 299.0, 61.8), (240.0, 4452.0, 391.0, 106.8)]),
];

/// The head crowns (Van Wagner's intensity is reached, the crown rate beats 3/CBD), the flanks and
/// back do not: a vertex crowns only where its own surface rate of travel lights the crowns, as
/// FARSITE tests each vertex, with FARSITE's crown length-to-breadth ratio and WAF. Crowning every
/// vertex of a crowning cell (the head's fire type for the whole cell) gave about 1.4 times
/// FARSITE's area on the 2-m stand.
#[test]
fn an_active_crown_fire_keeps_surface_flanks_as_farsite_does() {
    let weather = Weather::constant(20.0 * 0.44704, 270.0);
    let m = farsite_moistures();
    for (base_m, farsite) in FARSITE_CROWN {
        let land = crown_stand(base_m, 0.0, 0.0);
        let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
        let ign = pt(501_500.0, 4_104_500.0);
        let (run, arrival) = farsite_case_run(&mut model, &land, ign, 240.0);
        if base_m == 2.0 {
            // the crown fire activity raster against FARSITE's grid (7.5 / 15 m, same run): 781
            // surface, 138 passive, 2930 active cells (its 30 / 60 m grid: 785, 286, 2430)
            let r = firefront::fire::behaviour_rasters::behaviour_rasters(&mut model, &arrival);
            let count = |code: u8| r.crown_fire_activity.iter().filter(|&&c| c == code).count() as f64;
            let (surface, passive, active) = (count(1), count(2), count(3));
            assert!((surface - 781.0).abs() < 0.1 * 781.0, "surface cells {surface} vs FARSITE 781");
            assert!((active - 2930.0).abs() < 0.15 * 2930.0, "active cells {active} vs FARSITE 2930");
            assert!(passive > 0.0 && passive < 0.15 * (passive + active), "passive cells {passive}, active {active}");
        }
        for (t, head_m, width_m, area_ha) in farsite {
            let (head, width, area) = head_width_area(&run, ign, Vector::new(1.0, 0.0), t);
            let rel = |a: f64, b: f64| (a - b).abs() / b;
            assert!(rel(head, head_m) < 0.04, "base {base_m} t {t}: head {head:.0} m vs FARSITE {head_m}");
            assert!(rel(width, width_m) < 0.10, "base {base_m} t {t}: width {width:.0} m vs FARSITE {width_m}");
            assert!(rel(area, area_ha) < 0.20, "base {base_m} t {t}: area {area:.1} ha vs FARSITE {area_ha}");
        }
    }
}

/// A crown fire that can only be passive (the 2-m stand at 0.05 kg/m³: 3/CBD = 60 m/min against a
/// crown rate of 19) spreads in FARSITE exactly as the active one does: its perimeters at 7.5 / 15 m
/// are the 0.2 kg/m³ stand's to the metre (head 4551 m, width 1149 m at 4 h; the `crownsparse`
/// case of scripts/farsite-compare.py, 23 Dec 2026), as FARSITE grows a crowning vertex on the crown
/// ellipse whatever it then calls the fire. firefront's vertices do the same under
/// `CrownSpread::Farsite` (the default); the raster calls the crowning cells passive, as FARSITE's
/// grid does (795 surface, 2706 passive cells, no active one). Under `CrownSpread::Behave` the
/// passive fire runs at Scott & Reinhardt's R_S + CFB (R_CA − R_S) instead: before this rule,
/// firefront's fire here was 0.15 of FARSITE's area.
#[test]
fn a_passive_crown_fire_spreads_as_farsite_s_vertices_do() {
    let weather = Weather::constant(20.0 * 0.44704, 270.0);
    let m = farsite_moistures();
    let mut land = crown_stand(2.0, 0.0, 0.0);
    land.canopy_bulk_density_kg_per_m3.iter_mut().for_each(|v| *v = 0.05);
    let ign = pt(501_500.0, 4_104_500.0);
    let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
    let (run, arrival) = farsite_case_run(&mut model, &land, ign, 240.0);
    for (t, head_m, width_m, area_ha) in FARSITE_CROWN[0].1 {
        let (head, width, area) = head_width_area(&run, ign, Vector::new(1.0, 0.0), t);
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel(head, head_m) < 0.04, "t {t}: head {head:.0} m vs FARSITE {head_m}");
        assert!(rel(width, width_m) < 0.10, "t {t}: width {width:.0} m vs FARSITE {width_m}");
        assert!(rel(area, area_ha) < 0.20, "t {t}: area {area:.1} ha vs FARSITE {area_ha}");
    }
    let r = firefront::fire::behaviour_rasters::behaviour_rasters(&mut model, &arrival);
    let count = |code: u8| r.crown_fire_activity.iter().filter(|&&c| c == code).count();
    assert_eq!(count(3), 0, "no crown fire can be active at 0.05 kg/m³");
    // FARSITE's grid: 795 surface, 2706 passive cells (firefront: 772 and 3370, its crowning
    // cells as on the 0.2 kg/m³ stand, where FARSITE's grid has 3068)
    let rel = |a: usize, b: f64| (a as f64 - b).abs() / b;
    assert!(rel(count(1), 795.0) < 0.1, "surface cells {} vs FARSITE 795", count(1));
    assert!(rel(count(2), 2706.0) < 0.3, "passive cells {} vs FARSITE 2706", count(2));
    // Behave's rule: the passive fire at Scott & Reinhardt's own rate, far behind FARSITE's
    let behave = LandscapeOptions { crown_spread: CrownSpread::Behave, ..LandscapeOptions::default() };
    let mut model = LandscapeFire::new(&land, &weather, &m, behave);
    let (run, _) = farsite_case_run(&mut model, &land, ign, 240.0);
    let (head, _, _) = head_width_area(&run, ign, Vector::new(1.0, 0.0), 240.0);
    assert!(head < 0.5 * 4551.0, "Behave's passive fire: head {head:.0} m");
}

/// FARSITE's own crown calculation (CROWN_FIRE_METHOD Finney) calls the 2-m stand's crown fire
/// passive (R_S + CFB (R_CA − R_S) = 2.9 m/min, under 3/CBD = 15) and spreads it as the surface
/// fire: its perimeters at 30 / 60 m are those of the 0.05 and 0.2 kg/m³ stands and of the
/// 2.3-m one alike, and firefront's with `--crown-method finney` agree with them at S 0.952 /
/// 0.966 / 0.974 / 0.980 at 1–4 h (23 Dec 2026, docs/farsite-comparison.md). Here: firefront's
/// Finney fire on the 2-m stand is its surface-only fire, vertex for vertex.
#[test]
fn finney_s_passive_crown_fire_spreads_as_the_surface_fire() {
    let weather = Weather::constant(20.0 * 0.44704, 270.0);
    let m = farsite_moistures();
    let land = crown_stand(2.0, 0.0, 0.0);
    let ign = pt(501_500.0, 4_104_500.0);
    let run = |opt: LandscapeOptions| {
        let mut model = LandscapeFire::new(&land, &weather, &m, opt);
        farsite_case_run(&mut model, &land, ign, 120.0).0
    };
    let finney = run(LandscapeOptions { crown_method: CrownMethod::Finney, ..LandscapeOptions::default() });
    let surface = run(LandscapeOptions { crown_fire: false, ..LandscapeOptions::default() });
    let sr = run(LandscapeOptions::default());
    assert_eq!(finney.snapshots, surface.snapshots);
    let head = |r: &firefront::fire::simulate::FrontsRun| head_width_area(r, ign, Vector::new(1.0, 0.0), 120.0).0;
    // Scott & Reinhardt's crowning vertices run at the crown rate: far ahead
    assert!(head(&sr) > 5.0 * head(&finney), "{} vs {}", head(&sr), head(&finney));
}

/// A surface fire on a real landscape against FARSITE's, as data: the LANDFIRE clip of the tests
/// (`tests/fixtures/landfire/LF_clip_gdal.lcp`, written by GDAL's LCP driver: TL6 under 55–85 %
/// cover, SH3 and GR2 patches, slopes to 47 %), ignition 720 m east and north of its south-west
/// corner, 15-mph 20-ft wind from 225°, moistures 6/7/8/60/90, 5 h. FARSITE as in the crown test,
/// at 7.5 / 15 m (`scripts/farsite-compare.py --cases landfire --farsite-res 7.5,15`, 23 Dec 2026;
/// its 30 / 60 m run is within 8 % of it from 3 h on). Burned area at 3, 4, 5 h, m²:
const FARSITE_LANDFIRE: [(f64, f64); 3] = [(180.0, 9024.0), (240.0, 13240.0), (300.0, 17678.0)];

/// Under a canopy the computed WAF follows FARSITE's rule (crown fill CC/3 · π/4): with
/// BehavePlus's (CC × crown ratio / 3) the clip's TL6 stands, crown ratio about 0.5, saw a 25–30 %
/// faster midflame wind and the fire burned 1.11–1.24 times FARSITE's area at these hours.
#[test]
fn a_fire_on_a_landfire_clip_burns_as_farsites() {
    use firefront::fire::landscape_model::CanopyWaf;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/landfire/LF_clip_gdal.lcp");
    let land = Landscape::open(path).expect("the LANDFIRE clip");
    let g = land.grid;
    let weather = Weather::constant(15.0 * 0.44704, 225.0);
    let m = farsite_moistures();
    let area_at = |canopy_waf: CanopyWaf| {
        let opt = LandscapeOptions { canopy_waf, ..LandscapeOptions::default() };
        let mut model = LandscapeFire::new(&land, &weather, &m, opt);
        let ign = pt(g.x_min_m + 720.0, g.y_min_m + 720.0);
        let (run, _) = farsite_case_run(&mut model, &land, ign, 300.0);
        FARSITE_LANDFIRE.map(|(t, _)| head_width_area(&run, ign, Vector::new(0.0, 1.0), t).2 * 1e4)
    };
    let farsite_rule = area_at(CanopyWaf::Farsite);
    let behave_rule = area_at(CanopyWaf::Behave);
    for (k, (t, want)) in FARSITE_LANDFIRE.into_iter().enumerate() {
        let rel = (farsite_rule[k] - want).abs() / want;
        assert!(rel < 0.10, "t {t}: {:.0} m² vs FARSITE {want}", farsite_rule[k]);
        assert!(
            behave_rule[k] > 1.08 * want,
            "t {t}: BehavePlus's WAF rule {:.0} m² vs FARSITE {want}",
            behave_rule[k]
        );
    }
}

/// The crown test's 2-m stand on a 30 % slope facing south, the 20-mph wind from the south (up the
/// slope), as the FARSITE comparison's `crownslope` case; FARSITE at 7.5 / 15 m (its 30 / 60 m run
/// is within 0.5 % of it): head run north, widest extent east–west and area at 3 and 4 h.
const FARSITE_CROWN_UPSLOPE: [CrownReference; 2] = [(180.0, 3536.0, 1149.0, 292.8), (240.0, 4716.0, 1533.0, 520.8)];

/// Up a slope the crown fire runs faster than on flat ground, as FARSITE's: Rothermel's crown rate
/// takes fuel model 10's slope factor as a vector with its wind factor (`CrownSpread::Farsite`).
/// On flat ground's rate (Behave's) the head was 7 % short of FARSITE's at every hour.
#[test]
fn a_crown_fire_up_a_slope_runs_as_farsites() {
    let land = crown_stand(2.0, 30.0, 180.0);
    let weather = Weather::constant(20.0 * 0.44704, 180.0);
    let m = farsite_moistures();
    let mut model = LandscapeFire::new(&land, &weather, &m, LandscapeOptions::default());
    let ign = pt(504_500.0, 4_101_500.0);
    let (run, _) = farsite_case_run(&mut model, &land, ign, 240.0);
    for (t, head_m, width_m, area_ha) in FARSITE_CROWN_UPSLOPE {
        let (head, width, area) = head_width_area(&run, ign, Vector::new(0.0, 1.0), t);
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(rel(head, head_m) < 0.025, "t {t}: head {head:.0} m vs FARSITE {head_m}");
        assert!(rel(width, width_m) < 0.04, "t {t}: width {width:.0} m vs FARSITE {width_m}");
        assert!(rel(area, area_ha) < 0.05, "t {t}: area {area:.1} ha vs FARSITE {area_ha}");
    }
}
