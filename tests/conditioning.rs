//! Dead-fuel moisture conditioning against FARSITE's own: the conditioned 1-h, 10-h and 100-h
//! moistures FARSITE (built from its public source) computed on its flatland landscape for eight
//! weather streams (`tests/fixtures/farsite/conditioning_oracles.csv`, provenance in its header
//! and in `PROVENANCE.md`).

use firefront::behave::surface::FuelMoisture;
use firefront::conditioning::ConditionedMoisture;
use firefront::landscape::{Landscape, LandscapeGrid};
use firefront::weather::clock::ClockTime;
use firefront::weather::{MoistureTable, StationObservation, StationWeather};
use std::collections::BTreeMap;

struct Case {
    station: StationWeather,
    /// FARSITE's (t_min, 1-h, 10-h, 100-h), %.
    farsite: Vec<(f64, [f64; 3])>,
}

fn cases() -> BTreeMap<String, Case> {
    let text = include_str!("fixtures/farsite/conditioning_oracles.csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let start = ClockTime::from_civil(2013, 4, 26, 12, 0);
    let mut out: BTreeMap<String, Case> = BTreeMap::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let num = |name: &str| f[col(name)].parse::<f64>().unwrap();
        let case = out.entry(f[0].to_string()).or_insert_with(|| Case {
            station: StationWeather { elevation_m: 0.0, rows: Vec::new() },
            farsite: Vec::new(),
        });
        case.station.elevation_m = num("raws_elev_ft") * 0.3048;
        match f[1] {
            "raws" => {
                let hhmm = num("hhmm") as u32;
                let clock = ClockTime::from_civil(2013, num("month") as u32, num("day") as u32, hhmm / 100, hhmm % 100);
                case.station.rows.push(StationObservation {
                    t_min: clock.minutes_since(&start),
                    clock,
                    air_c: (num("temp_f") - 32.0) / 1.8,
                    rh_pct: num("rh_pct"),
                    precip_mm: num("ppt_in") * 25.4,
                    cloud_pct: num("cloud_pct"),
                })
            }
            _ => case.farsite.push((num("t_min"), [num("m1h_pct"), num("m10h_pct"), num("m100h_pct")])),
        }
    }
    out
}

fn flatland() -> Landscape {
    let grid = LandscapeGrid { ncols: 4, nrows: 4, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
    let mut land = Landscape::uniform(grid, 1, 0.0, 0.0);
    land.elevation_m = vec![100.0; grid.len()];
    land
}

/// FARSITE's values, 0–7 h, in all eight cases (base, clear, overcast, humid, cool, a station
/// 1000 ft higher, rain, a day of conditioning before the fire): the 1-h, 10-h and 100-h within
/// 0.002 % of moisture (FARSITE prints 4 decimals; its site stands at whole feet). In the case with a conditioning period, FARSITE's first step after t = 0 is left
/// out: FARSITE restarts from the initial values there (`docs/weather.md`).
#[test]
fn conditioned_moistures_follow_farsites() {
    let land = flatland();
    let table = MoistureTable::uniform(FuelMoisture {
        m1h_pct: 3.0,
        m10h_pct: 4.0,
        m100h_pct: 6.0,
        herb_pct: 70.0,
        woody_pct: 100.0,
    });
    let mut worst = [0.0f64; 3];
    let mut rows = 0;
    for (name, case) in cases() {
        let c = ConditionedMoisture::condition(&land, &case.station, 45.0, &table, |code| code == 1, 360.0).unwrap();
        for &(t, want) in &case.farsite {
            let got = c.dead_pct(1, c.site_of(0), t);
            for k in 0..3 {
                // FARSITE's restart: over its first step after t = 0 (60 min, 120 for the 100-h)
                if name == "precond" && t > 0.0 && t < if k == 2 { 120.0 } else { 60.0 } {
                    continue;
                }
                let d = (got[k] - want[k]).abs();
                worst[k] = worst[k].max(d);
                assert!(d < 0.002, "{name} at {t} min, size {k}: firefront {:.4} %, FARSITE {:.4} %", got[k], want[k]);
            }
            rows += 1;
        }
    }
    assert!(rows >= 70, "{rows} rows compared");
    eprintln!("worst differences (1-h, 10-h, 100-h): {worst:?} % over {rows} rows");
}
