//! The head fire of every cell against FlamMap's own basic run on a real LANDFIRE landscape
//! (tests/fixtures/flammap/PROVENANCE.md): fire type, rate of spread, its horizontal
//! projection, fireline intensity, flame length and direction of maximum spread, cell by cell,
//! with FARSITE's crown fire calculation (`CrownMethod::Finney`, FlamMap's "Finney").

use firefront::behave::crown::CrownMethod;
use firefront::behave::surface::FuelMoisture;
use firefront::field::Raster;
use firefront::fire::behaviour_rasters::head_fire_rasters;
use firefront::fire::landscape_model::{LandscapeFire, LandscapeOptions};
use firefront::landscape::Landscape;
use firefront::weather::{MoistureTable, Weather};
use std::path::Path;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/flammap");
/// m/min per chain/h (20.1168 m a chain).
const M_MIN_PER_CH_H: f64 = 20.1168 / 60.0;

fn flammap(name: &str) -> Raster {
    Raster::read_esri_ascii(&Path::new(DIR).join(format!("FlamMap_{name}.asc"))).unwrap()
}

/// FlamMap's cells where a passive crown fire spreads at R_S + CFB (R_CA − R_S) rather than at
/// the surface rate (FARSITE's code keeps the surface rate; so does firefront): four cells on
/// 78–97 % slopes, as (row, col) of the window.
const FLAMMAP_BLENDED_PASSIVE: [(usize, usize); 4] = [(0, 61), (2, 1), (5, 2), (6, 56)];

#[test]
fn head_fire_matches_flammap_cell_by_cell() {
    let mut land = Landscape::read(Path::new(DIR)).unwrap();
    // FlamMap's landscape held whole degrees (PROVENANCE.md)
    for s in &mut land.slope_pct {
        if s.is_finite() {
            *s = ((*s as f64 / 100.0).atan().to_degrees().round().to_radians().tan() * 100.0) as f32;
        }
    }
    let weather = Weather::constant(0.0, 0.0);
    let moisture = MoistureTable::uniform(FuelMoisture {
        m1h_pct: 6.0,
        m10h_pct: 8.0,
        m100h_pct: 10.0,
        herb_pct: 75.0,
        woody_pct: 60.0,
    });
    let options =
        LandscapeOptions { crown_method: CrownMethod::Finney, foliar_moisture_pct: 120.0, ..Default::default() };
    let mut model = LandscapeFire::new(&land, &weather, &moisture, options);
    let r = head_fire_rasters(&mut model, 0.0);
    let (fire_type, ros, hros, fli, fl, dir) = (
        flammap("fire_type"),
        flammap("ROS_ch_hr"),
        flammap("horizontal_movement_rate_ft_min"),
        flammap("FLI_BTU_ft-s"),
        flammap("FL_ft"),
        flammap("max_spread_direction_radians"),
    );
    assert_eq!((fire_type.ncols, fire_type.nrows), (land.grid.ncols, land.grid.nrows));
    assert!((fire_type.xll_m - land.grid.x_min_m).abs() < 1e-6 && (fire_type.yll_m - land.grid.y_min_m).abs() < 1e-6);
    let mut counts = [[0usize; 4]; 4];
    let mut worst = [0.0f64; 5];
    for i in 0..land.grid.len() {
        let want_type = fire_type.values[i] as usize;
        let got_type = r.crown_fire_activity[i] as usize;
        counts[want_type][got_type] += 1;
        if want_type == 0 {
            continue;
        }
        let rc = (i / land.grid.ncols, i % land.grid.ncols);
        if FLAMMAP_BLENDED_PASSIVE.contains(&rc) {
            assert_eq!(got_type, 2, "{rc:?}");
            assert!(ros.values[i] * M_MIN_PER_CH_H > 2.0 * r.ros_m_per_min[i] as f64, "{rc:?}: FlamMap's blended rate");
            continue;
        }
        let rel = |got: f32, want: f64| if want > 1e-9 { (got as f64 / want - 1.0).abs() } else { got.abs() as f64 };
        let errs = [
            rel(r.ros_m_per_min[i], ros.values[i] * M_MIN_PER_CH_H),
            rel(r.horizontal_ros_m_per_min[i], hros.values[i] * 0.3048),
            rel(r.fireline_intensity_kw_per_m[i], firefront::behave::units::btu_per_ft_s_to_kw_per_m(fli.values[i])),
            rel(r.flame_length_m[i], fl.values[i] * 0.3048),
        ];
        let names = ["rate of spread", "horizontal rate", "fireline intensity", "flame length"];
        for (k, e) in errs.iter().enumerate() {
            // FlamMap's horizontal rate of an active crown fire projects Rothermel's full crown
            // rate R_CA, not the rate it reports (R_S + CFB (R_CA − R_S)); firefront projects the
            // reported rate (docs/flammap-comparison.md)
            if k == 1 && want_type == 3 {
                continue;
            }
            worst[k] = worst[k].max(*e);
            assert!(*e < 0.005, "{rc:?} type {want_type}: {} off by {:.2} %", names[k], 100.0 * e);
        }
        // the direction of maximum spread, where the fire has one (a slope)
        if r.ros_m_per_min[i] > 0.0 && land.slope_pct[i] > 0.0 {
            let d = (r.direction_max_spread_deg[i] as f64 - dir.values[i].to_degrees()).rem_euclid(360.0);
            let d = d.min(360.0 - d);
            worst[4] = worst[4].max(d);
            assert!(d < 0.01, "{rc:?}: direction off by {d}°");
        }
    }
    eprintln!("worst relative errors (ROS, horizontal, FLI, FL): {:?}, direction {:.1e}°", &worst[..4], worst[4]);
    // fire types: the same in every cell
    for (t, row) in counts.iter().enumerate() {
        for (u, &n) in row.iter().enumerate() {
            assert!(t == u || n == 0, "{n} cells FlamMap type {t}, firefront {u}: {counts:?}");
        }
    }
    assert_eq!([counts[1][1], counts[2][2], counts[3][3]], [3624, 415, 2]);
}
