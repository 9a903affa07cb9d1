//! Dead-fuel moisture conditioning against FARSITE's own: the conditioned 1-h, 10-h and 100-h
//! moistures FARSITE (built from its public source) computed on its flatland landscape for eight
//! weather streams (`tests/fixtures/farsite/conditioning_oracles.csv`, provenance in its header
//! and in `PROVENANCE.md`).

mod common;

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
            station: StationWeather { elevation_m: 0.0, rows: Vec::new(), weather_at_step_end: false },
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
                    wet_rh_pct: None,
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

/// FARSITE's own perimeters of its flatland example (3 mph from 180°, 77 °F, 25 % humidity, 1-h
/// moisture 3 % at noon), at 3 h and 7 h.
fn farsite_perimeter(t_min: f64) -> Vec<firefront::math::Point> {
    include_str!("fixtures/farsite/flatland_180deg_perimeters.csv")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("t_min"))
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect::<Vec<_>>())
        .filter(|v| v[0] == t_min)
        .map(|v| firefront::math::pt(v[1], v[2]))
        .collect()
}

/// FARSITE's flatland example in `dir` as a FARSITE user has it: `flatland.lcp` (+ `.prj`), the
/// inputs file `case.input` with its RAWS rows inline, and FARSITE's ignition polygon as
/// `ignition.csv`; the landscape's path.
fn flatland_example(d: &std::path::Path) -> std::path::PathBuf {
    let lcp = d.join("flatland.lcp");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/farsite/flatland.lcp"), &lcp).unwrap();
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/farsite/flatland.prj"), d.join("flatland.prj"))
        .unwrap();
    let mut input = String::from(
        "FARSITE INPUTS FILE VERSION 1.0\nFARSITE_START_TIME: 04 26 1200\nFARSITE_END_TIME: 04 26 1800\n\
         FARSITE_TIMESTEP: 60\nFARSITE_DISTANCE_RES: 30.0\nFARSITE_PERIMETER_RES: 60.0\n\
         FUEL_MOISTURES_DATA: 1\n0 3 4 6 70 100\nFOLIAR_MOISTURE_CONTENT: 100\nCROWN_FIRE_METHOD: Finney\n\
         RAWS_ELEVATION: 500\nRAWS_UNITS: English\nRAWS: 7\n",
    );
    for h in 12..19 {
        input.push_str(&format!("2013 4 26 {h}00 77 25 0.00 3 180 25\n"));
    }
    std::fs::write(d.join("case.input"), input).unwrap();
    // FARSITE's ignition polygon (examples/flatland/Inputs/b_ignitionFiles/flatland_centerIgnit.shp)
    std::fs::write(
        d.join("ignition.csv"),
        "x_m,y_m\n21362.604,21530.659\n21485.238,21376.230\n21587.434,21530.659\n21457.986,21676.003\n",
    )
    .unwrap();
    lcp
}

/// The whole path, as a FARSITE user runs it: the example's inputs file (its RAWS rows inline),
/// landscape and ignition through `spread`. With the moistures conditioned (the default for a
/// stream with temperatures) the fire agrees with FARSITE's to Sørensen ≥ 0.99 at 3 h and 7 h;
/// held at the given 3 % it runs away (the gap FARSITE's conditioning makes), and the conditioned
/// 1-h moistures written out are FARSITE's on the hour.
#[test]
fn spread_with_conditioned_moistures_agrees_with_farsites_fire() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let lcp = flatland_example(d);
    let run = |extra: &[&str], out: &str| {
        let out = d.join(out);
        let mut args = vec![
            "spread",
            "--landscape",
            lcp.to_str().unwrap(),
            "--farsite-input",
            d.join("case.input").to_str().unwrap(),
            "--ignition",
            d.join("ignition.csv").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        args.extend(extra.iter().map(|s| s.to_string()));
        let o = common::ok(&args, &[]);
        (out, common::text(&o))
    };
    let (conditioned, said) = run(&[], "conditioned");
    assert!(said.contains("dead-fuel moistures conditioned through the weather"), "{said}");
    let (fixed, _) = run(&["--dead-moisture", "fixed"], "fixed");
    for (t, floor) in [(180.0, 0.99), (420.0, 0.99)] {
        let want = farsite_perimeter(t);
        let s = firefront::metrics::area::sorensen(&common::spread_ring(&conditioned, t), &want);
        let s_fixed = firefront::metrics::area::sorensen(&common::spread_ring(&fixed, t), &want);
        eprintln!("at {t} min: Sørensen {s:.4} against FARSITE's fire, {s_fixed:.4} with fixed moistures");
        assert!(s >= floor, "at {t} min: Sørensen {s:.4} against FARSITE's fire (fixed moistures: {s_fixed:.4})");
        if t == 420.0 {
            assert!(s_fixed < 0.9, "fixed moistures at 7 h: {s_fixed:.4}");
        }
    }
    // the 1-h moistures written, on the hour, against FARSITE's maps (the oracle's base case)
    let csv = std::fs::read_to_string(conditioned.join("dead_moisture.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let m1 = head.iter().position(|h| *h == "m1h_pct").unwrap();
    let ours: Vec<(f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .map(|c| (c[0].parse().unwrap(), c[m1].parse().unwrap()))
        .collect();
    assert!(
        csv.lines().nth(1).unwrap().contains(",1,3.0000,4.0000,6.0000,"),
        "one set, fuel model 1, from 3/4/6 %: {csv}"
    );
    let base = &cases()["base"];
    let mut compared = 0;
    for (t, m) in ours {
        if let Some((_, want)) = base.farsite.iter().find(|(ft, _)| *ft == t) {
            assert!((m - want[0]).abs() < 0.002, "1-h at {t} min: {m} % against FARSITE's {} %", want[0]);
            compared += 1;
        }
    }
    assert_eq!(compared, 8, "{csv}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(conditioned.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["dead_moisture"]["conditioned"], true);
    assert_eq!(summary["dead_moisture"]["latitude_deg"], 45.0);
}

/// A `.wxs` of `rows` (`hhmm temp_f rh_pct precip_in cloud_pct`), 2 mph from 225°, in `dir`.
fn wxs(dir: &std::path::Path, rows: &[(u32, f64, f64, f64, f64)]) -> std::path::PathBuf {
    let mut text = format!("RAWS_ELEVATION: 1500\nRAWS_UNITS: English\nRAWS: {}\n", rows.len());
    for (hhmm, t, rh, p, cl) in rows {
        text.push_str(&format!("2026 7 14 {hhmm:04} {t} {rh} {p} 2 225 {cl}\n"));
    }
    let path = dir.join("station.wxs");
    std::fs::write(&path, text).unwrap();
    path
}

/// On the demo (hills, a lake, canopy: many site classes), the conditioned run is the same, byte
/// for byte, on one thread and on two; sunny slopes dry more than shaded ones.
#[test]
fn conditioning_on_the_demo_is_deterministic_and_follows_the_sun() {
    let dir = tempfile::tempdir().unwrap();
    let rows: Vec<_> = (8..=16).map(|h| (h * 100, 85.0, 20.0, 0.0, 0.0)).collect();
    let w = wxs(dir.path(), &rows);
    let run = |threads: &str, out: &str| {
        let out = dir.path().join(out);
        let args = [
            "spread",
            "--landscape",
            "demo",
            "--weather",
            w.to_str().unwrap(),
            "--fuel-moisture",
            "8,9,10,60,90",
            "--minutes",
            "240",
            "--out",
            out.to_str().unwrap(),
        ];
        common::ok(&args, &[("RAYON_NUM_THREADS", threads)]);
        out
    };
    let (a, b) = (run("1", "one"), run("2", "two"));
    for f in ["dead_moisture.csv", "perimeters.csv", "arrival_time_min.tif"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f}");
    }
    let csv = std::fs::read_to_string(a.join("dead_moisture.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    // the end-of-run map: south-facing open cells drier than north-facing ones there too
    let map = tif_f32(&a.join("dead_moisture_1h_pct.tif"));
    let land = Landscape::open("demo").unwrap();
    let open_slope = |want: f32| {
        let v: Vec<f64> = (0..map.len())
            .filter(|&i| {
                map[i] > 0.0
                    && land.canopy_cover_pct[i] == 0.0
                    && land.slope_pct[i] > 20.0
                    && (land.aspect_deg[i] - want).abs() < 20.0
            })
            .map(|i| map[i] as f64)
            .collect();
        assert!(!v.is_empty(), "no open slope facing {want}");
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(open_slope(180.0) < open_slope(0.0) - 0.2, "{} {}", open_slope(180.0), open_slope(0.0));
    assert!(map.iter().any(|&v| v == -9999.0), "the lake is NODATA");
    let (t, slope, aspect, cover, m1) =
        (col("t_min"), col("slope_deg"), col("aspect_deg"), col("canopy_cover_pct"), col("m1h_pct"));
    // at 4 h (noon): open south-facing slopes against open north-facing ones
    let mean = |facing: &str| {
        let v: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|c| c[t] == "240" && c[cover] == "0" && c[slope] != "0" && c[aspect] == facing)
            .map(|c| c[m1].parse().unwrap())
            .collect();
        assert!(!v.is_empty(), "no open slope facing {facing}: {csv}");
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (south, north) = (mean("180"), mean("0"));
    assert!(south < north - 0.2, "1-h at noon: south-facing {south:.2} %, north-facing {north:.2} %");
}

/// The errors a user can make, each naming its flag; weather outside the stick model is held
/// through and said.
#[test]
fn conditioning_refusals_and_out_of_range_weather() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    let e = common::usage_error(
        &["spread", "--landscape", "demo", "--wind-20ft-m-s", "3", "--dead-moisture", "conditioned", "--out", o],
        &[],
    );
    assert!(e.contains("--dead-moisture") && e.contains("temperature and humidity"), "{e}");
    let w = wxs(dir.path(), &[(1200, 80.0, 20.0, 0.0, 0.0), (1300, 80.0, 20.0, 0.0, 0.0)]);
    let ws = w.to_str().unwrap();
    let e = common::usage_error(
        &["spread", "--landscape", "demo", "--weather", ws, "--latitude-deg", "95", "--out", o],
        &[],
    );
    assert!(e.contains("--latitude-deg"), "{e}");
    let e = common::usage_error(
        &["spread", "--landscape", "demo", "--weather", ws, "--moisture-every-min", "0", "--out", o],
        &[],
    );
    assert!(e.contains("--moisture-every-min"), "{e}");
    // a year of records before the fire: the stored series are checked against the memory
    // budget before they are allocated, naming the flag, and nothing is written
    let year = dir.path().join("year.wxs");
    std::fs::write(
        &year,
        "RAWS_ELEVATION: 1500\nRAWS_UNITS: English\nRAWS: 2\n2025 7 15 1200 85 15 0.00 8 225 0\n2026 7 14 1200 85 15 0.00 8 225 0\n",
    )
    .unwrap();
    let e = common::usage_error(
        &[
            "spread",
            "--landscape",
            "demo",
            "--weather",
            year.to_str().unwrap(),
            "--start",
            "2026-07-14T12:00",
            "--minutes",
            "60",
            "--out",
            o,
        ],
        &[("FIREFRONT_MAX_MEMORY", "15M")],
    );
    assert!(e.contains("--dead-moisture") && e.contains("memory budget"), "{e}");
    assert!(!out.exists(), "nothing written");
    // a bone-dry, bitter hour (0 % humidity, −50 °F): the sticks hold through it
    let w =
        wxs(dir.path(), &[(1200, 80.0, 20.0, 0.0, 0.0), (1300, -50.0, 0.0, 0.0, 0.0), (1400, 80.0, 20.0, 0.0, 0.0)]);
    let o = common::ok(
        &[
            "spread",
            "--landscape",
            "demo",
            "--weather",
            w.to_str().unwrap(),
            "--minutes",
            "120",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    let said = common::text(&o);
    assert!(said.contains("stick step(s) had weather outside Nelson's model"), "{said}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["dead_moisture"]["skipped_stick_steps"].as_u64().unwrap() > 0, "{s}");
}

/// A `.wtr`'s days beside a `.wnd` (FARSITE's `WEATHER_FILE` and `WIND_FILE`): the hours made
/// from the days as FARSITE makes them, then conditioned. FARSITE's maps (built from its source
/// here, 2026-12-24, the flatland landscape and inputs; days 55–80 °F at 05:00–15:00, 70–25 %
/// humidity, 25 % cloud; the second case with 0.10 in of rain from 13:00 to 15:00 on the fire's
/// day) at 12:00 … 19:00, (1-h, 10-h, 100-h) %. Conditioning starts at 00:00 of the second day,
/// 12 h before the fire. The 100-h at 13:00 is left out: FARSITE restarts it from the initial
/// value over its first step after t = 0.
#[test]
fn daily_weather_is_conditioned_as_farsite_does() {
    let farsite_dry = [
        [5.3382, 8.2055, 6.4892],
        [5.0062, 7.8885, 6.1811],
        [5.0148, 7.6035, 6.3622],
        [5.4267, 7.3983, 6.3966],
        [6.2308, 7.3057, 6.4311],
        [7.3533, 7.3246, 6.5142],
        [8.5671, 7.4025, 6.5973],
        [9.4927, 7.5236, 6.6689],
    ];
    let farsite_rain = [
        [5.3382, 8.2055, 6.4892],
        [5.0062, 7.8885, 6.9612],
        [29.2081, 27.6617, 7.9223],
        [31.2315, 37.9432, 8.3830],
        [10.1215, 32.1729, 8.8437],
        [12.0130, 30.2993, 8.6820],
        [12.8932, 28.4219, 8.5204],
        [13.4825, 26.7900, 8.6186],
    ];
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/farsite/flatland.lcp"), d.join("flatland.lcp"))
        .unwrap();
    let mut wnd = String::from("English\n");
    for day in 25..=27 {
        for h in 0..24 {
            wnd.push_str(&format!("4 {day} {:04} 3 180 25\n", h * 100));
        }
    }
    std::fs::write(d.join("w.wnd"), wnd).unwrap();
    let mut worst = 0.0f64;
    for (case, rain, want) in [("dry", "0 0 0", farsite_dry), ("rain", "10 1300 1500", farsite_rain)] {
        let (ppt, s, e) = {
            let v: Vec<&str> = rain.split(' ').collect();
            (v[0], v[1], v[2])
        };
        std::fs::write(
            d.join(format!("{case}.wtr")),
            format!(
                "English\n4 25 0 500 1500 55 80 70 25 500 0 0\n4 26 {ppt} 500 1500 55 80 70 25 500 {s} {e}\n4 27 0 500 1500 55 80 70 25 500 0 0\n"
            ),
        )
        .unwrap();
        std::fs::write(
            d.join(format!("{case}.input")),
            format!(
                "FARSITE INPUTS FILE VERSION 1.0\nFARSITE_START_TIME: 04 26 1200\nFARSITE_END_TIME: 04 26 1800\n\
                 FARSITE_TIMESTEP: 60\nFUEL_MOISTURES_DATA: 1\n0 3 4 6 70 100\nWIND_FILE: w.wnd\nWEATHER_FILE: {case}.wtr\n\
                 FOLIAR_MOISTURE_CONTENT: 100\nCROWN_FIRE_METHOD: Finney\n"
            ),
        )
        .unwrap();
        let out = d.join(format!("out-{case}"));
        let (lcp, input) = (d.join("flatland.lcp"), d.join(format!("{case}.input")));
        let args = [
            "spread",
            "--landscape",
            lcp.to_str().unwrap(),
            "--farsite-input",
            input.to_str().unwrap(),
            "--ignition-x-m",
            "21475",
            "--ignition-y-m",
            "21525",
            "--out",
            out.to_str().unwrap(),
        ];
        let o = common::ok(&args, &[]);
        let said = common::text(&o);
        assert!(said.contains("conditioned through the weather from -720 min"), "{said}");
        let csv = std::fs::read_to_string(out.join("dead_moisture.csv")).unwrap();
        let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
        let rows: Vec<Vec<f64>> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .map(|c| ["t_min", "m1h_pct", "m10h_pct", "m100h_pct"].iter().map(|n| c[col(n)].parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 8, "{csv}");
        for (h, r) in rows.iter().enumerate() {
            assert_eq!(r[0], 60.0 * h as f64);
            for k in 0..3 {
                if k == 2 && h == 1 {
                    continue;
                }
                let (got, farsite) = (r[k + 1], want[h][k]);
                worst = worst.max((got - farsite).abs());
                assert!(
                    (got - farsite).abs() < 0.002,
                    "{case} at {h} h, size {k}: firefront {got:.4} %, FARSITE {farsite:.4} %"
                );
            }
        }
    }
    eprintln!("worst difference from FARSITE's maps: {worst:.5} % of moisture");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Any weather the readers let through (−60…60 °C, 0–100 % humidity, any rain, any cloud),
    /// on slopes of every class, any latitude: conditioning finishes, and every moisture is
    /// finite, positive and at most the sticks' rain maximum (60 % for the 10-h and the 1-h made
    /// from it, 40 % for the 100-h).
    #[test]
    fn conditioning_stays_bounded(
        rows in proptest::collection::vec((-60.0f64..60.0, 0.0f64..100.0, 0.0f64..30.0, 0.0f64..100.0), 1..30),
        latitude in -90.0f64..90.0,
        slope_pct in 0.0f32..300.0,
        aspect in 0.0f32..360.0,
        start in prop_start(),
    ) {
        let grid = LandscapeGrid { ncols: 3, nrows: 1, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
        let mut land = Landscape::uniform(grid, 2, slope_pct, aspect);
        land.elevation_m = vec![0.0, 1500.0, 3000.0];
        land.canopy_cover_pct = vec![0.0, 50.0, 90.0];
        let t0 = ClockTime::from_civil(2026, 1 + start.0 % 12, 1 + start.1 % 28, start.2 % 24, 0);
        let station = StationWeather {
            elevation_m: 800.0,
            rows: rows
                .iter()
                .enumerate()
                .map(|(k, &(air_c, rh_pct, precip_mm, cloud_pct))| StationObservation {
                    t_min: 60.0 * k as f64 - 120.0,
                    clock: t0.plus_min(60.0 * k as f64 - 120.0),
                    air_c,
                    rh_pct,
                    precip_mm,
                    cloud_pct,
                    wet_rh_pct: None,
                })
                .collect(),
            weather_at_step_end: false,
        };
        let table = MoistureTable::uniform(FuelMoisture { m1h_pct: 2.0, m10h_pct: 30.0, m100h_pct: 12.0, herb_pct: 60.0, woody_pct: 90.0 });
        let c = ConditionedMoisture::condition(&land, &station, latitude, &table, |code| code == 2, 60.0 * rows.len() as f64).unwrap();
        for cell in 0..3 {
            for t in [-120.0, 0.0, 30.0, 60.0 * rows.len() as f64] {
                let [m1, m10, m100] = c.dead_pct(2, c.site_of(cell), t);
                for (m, top) in [(m1, 60.0), (m10, 60.0), (m100, 40.0)] {
                    proptest::prop_assert!(m.is_finite() && m > 0.0 && m <= top + 1e-9, "{m} at {t} min, cell {cell}");
                }
            }
        }
    }
}

fn prop_start() -> impl proptest::strategy::Strategy<Value = (u32, u32, u32)> {
    (0u32..12, 0u32..28, 0u32..24)
}

/// `forecast` on the same example, its members unperturbed: the ensemble takes the conditioned
/// moistures too (one set for the flat landscape's one class), so its P50 at 7 h agrees with
/// FARSITE's fire as `spread`'s does; with `--dead-moisture fixed` it runs away as spread's.
#[test]
fn forecast_takes_the_conditioned_moistures() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let lcp = flatland_example(d);
    let run = |extra: &[&str], out: &str| {
        let out = d.join(out);
        let mut args: Vec<String> = [
            "forecast",
            "--landscape",
            lcp.to_str().unwrap(),
            "--farsite-input",
            d.join("case.input").to_str().unwrap(),
            "--ignition",
            d.join("ignition.csv").to_str().unwrap(),
            "--members",
            "4",
            "--backend",
            "cpu",
            "--out",
            out.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        args.extend(common::FORECAST_UNPERTURBED.iter().map(|s| s.to_string()));
        args.extend(extra.iter().map(|s| s.to_string()));
        let o = common::ok(&args, &[]);
        (out, common::text(&o))
    };
    let (conditioned, said) = run(&[], "conditioned");
    assert!(said.contains("its own through the kernel's fuel table"), "{said}");
    let (fixed, _) = run(&["--dead-moisture", "fixed"], "fixed");
    let want = farsite_perimeter(420.0);
    let s_of = |out: &std::path::Path| {
        let p50 = common::forecast_p50(out);
        assert_eq!(p50.len(), 1, "one P50 polygon");
        firefront::metrics::area::sorensen(&p50[0].outer, &want)
    };
    let (s, s_fixed) = (s_of(&conditioned), s_of(&fixed));
    eprintln!("forecast P50 at 7 h: Sørensen {s:.4} against FARSITE's fire, {s_fixed:.4} with fixed moistures");
    assert!(s >= 0.98 && s_fixed < 0.9, "{s:.4} / {s_fixed:.4}");
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(conditioned.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(f["weather"]["stream"]["dead_moisture"]["conditioned"], true, "{}", f["weather"]);
}

/// A landscape scenario file's `moisture.dead_moisture`: `"fixed"` holds the moistures beside a
/// stream with temperatures, the default conditions them, another word is refused naming the key.
#[test]
fn a_scenario_file_chooses_the_dead_moisture() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let w = wxs(d, &[(1200, 85.0, 15.0, 0.0, 0.0), (1300, 85.0, 15.0, 0.0, 0.0)]);
    let scenario = |extra: &str| {
        let path = d.join("s.toml");
        std::fs::write(
            &path,
            format!(
                "[landscape]\nfile = \"demo\"\n[weather]\nfile = \"{}\"\n[moisture]\nfuel_moisture = [6, 7, 8, 60, 90]\n{extra}\
                 [ignition]\nx_m = -2097300\ny_m = 2041800\n[run]\nminutes = 60\n",
                w.display()
            ),
        )
        .unwrap();
        path
    };
    let conditioned = |extra: &str, out: &str| {
        let out = d.join(out);
        let s = scenario(extra);
        common::ok(&["spread", "--scenario", s.to_str().unwrap(), "--out", out.to_str().unwrap()], &[]);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        v["dead_moisture"]["conditioned"].as_bool().unwrap()
    };
    assert!(conditioned("", "default"));
    assert!(!conditioned("dead_moisture = \"fixed\"\n", "fixed"));
    let s = scenario("dead_moisture = \"wet\"\n");
    let e = common::usage_error(&["check", s.to_str().unwrap()], &[]);
    assert!(e.contains("moisture.dead_moisture") && e.contains("wet"), "{e}");
}

/// FlamMap's fuel moisture conditioning through `behave --landscape --weather
/// --conditioning-end`: on FARSITE's flatland landscape, the base case's station records
/// (12:00–18:00) conditioned to 18:00 give every cell FARSITE's 1-h, 10-h and 100-h at 18:00
/// (the oracles' base case) in the moisture grids, and the rate-of-spread raster is that of
/// those moistures, not the given ones; an end outside the records exits 2 naming the flag.
#[test]
fn behave_conditions_the_landscape_as_flammap_does() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let lcp = flatland_example(d);
    let mut text = String::from("RAWS_ELEVATION: 500\nRAWS_UNITS: English\nRAWS: 7\n");
    for h in 12..19 {
        text.push_str(&format!("2013 4 26 {h}00 77 25 0.00 3 180 25\n"));
    }
    std::fs::write(d.join("base.wxs"), text).unwrap();
    let behave = |extra: &[&str], out: &str| {
        let out = d.join(out);
        let mut args: Vec<String> = [
            "behave",
            "--landscape",
            lcp.to_str().unwrap(),
            "--fuel-moisture",
            "3,4,6,70,100",
            "--wind-20ft-m-s",
            "1.34",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        args.extend(extra.iter().map(|s| s.to_string()));
        args.extend(["--out".to_string(), out.to_str().unwrap().to_string()]);
        (common::run(&args, &[]), out)
    };
    let wxs = d.join("base.wxs");
    let (o, conditioned) = behave(&["--weather", wxs.to_str().unwrap(), "--conditioning-end", "2013-04-26T18:00"], "c");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (o, given) = behave(&[], "g");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let want = cases()["base"].farsite.iter().find(|(t, _)| *t == 360.0).expect("FARSITE at 18:00").1;
    for (k, name) in
        ["dead_moisture_1h_pct.tif", "dead_moisture_10h_pct.tif", "dead_moisture_100h_pct.tif"].iter().enumerate()
    {
        let values = tif_f32(&conditioned.join(name));
        let worst = values.iter().map(|&v| (v as f64 - want[k]).abs()).fold(0.0, f64::max);
        eprintln!("{name}: worst difference from FARSITE's {} % over {} cells: {worst:.5} %", want[k], values.len());
        assert!(worst < 0.002, "{name}: {worst}");
    }
    let ros =
        |dir: &std::path::Path| tif_f32(&dir.join("rate_of_spread_m_per_min.tif")).into_iter().fold(0.0, f32::max);
    let (rc, rg) = (ros(&conditioned), ros(&given));
    eprintln!("head rate: {rc:.3} m/min conditioned to 6.4 % 1-h, {rg:.3} at the given 3 %");
    assert!(rc < 0.9 * rg, "{rc} vs {rg}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(conditioned.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["dead_moisture"]["conditioning_end"], "2013-04-26T18:00", "{}", s["dead_moisture"]);
    // FlamMap's inputs file says the same: its RAWS rows, CONDITIONING_PERIOD_END and the wind
    let mut input = String::from(
        "FlamMap-Inputs-File-Version-1\nCONDITIONING_PERIOD_END: 04 26 1800\nFUEL_MOISTURES_DATA: 1\n0 3 4 6 70 100\n\
         WIND_SPEED: 3\nWIND_DIRECTION: 180\nRAWS_ELEVATION: 500\nRAWS_UNITS: English\nRAWS: 7\n",
    );
    for h in 12..19 {
        input.push_str(&format!("2013 4 26 {h}00 77 25 0.00 3 180 25\n"));
    }
    std::fs::write(d.join("flammap.input"), input).unwrap();
    let o = common::run(&["check", d.join("flammap.input").to_str().unwrap()], &[]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && said.contains("conditioning period (FlamMap's): the first record to 04-26 18:00"),
        "{said}"
    );
    let out = d.join("file");
    let o = common::run(
        &["behave", "--landscape", lcp.to_str().unwrap(), "--farsite-input", d.join("flammap.input").to_str().unwrap()]
            .into_iter()
            .chain(["--out", out.to_str().unwrap()])
            .collect::<Vec<_>>(),
        &[],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in ["dead_moisture_1h_pct.tif", "dead_moisture_10h_pct.tif", "dead_moisture_100h_pct.tif"] {
        assert!(std::fs::read(out.join(name)).unwrap() == std::fs::read(conditioned.join(name)).unwrap(), "{name}");
    }
    // a conditioning period from 14:00: the records from then on, the moistures given standing
    // at 14:00 (the same grids as a stream that starts at 14:00; not those from 12:00)
    let mut late = String::from("RAWS_ELEVATION: 500\nRAWS_UNITS: English\nRAWS: 5\n");
    for h in 14..19 {
        late.push_str(&format!("2013 4 26 {h}00 77 25 0.00 3 180 25\n"));
    }
    std::fs::write(d.join("from14.wxs"), late).unwrap();
    let from14 = d.join("from14.wxs");
    let period = ["--weather", wxs.to_str().unwrap(), "--conditioning-start", "2013-04-26T14:00"];
    let (o, started) = behave(&[&period[..], &["--conditioning-end", "2013-04-26T18:00"]].concat(), "start14");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (o, short) = behave(&["--weather", from14.to_str().unwrap()], "short");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let grid = |dir: &std::path::Path| std::fs::read(dir.join("dead_moisture_1h_pct.tif")).unwrap();
    assert!(grid(&started) == grid(&short), "a period from 14:00 is a stream from 14:00");
    assert!(grid(&started) != grid(&conditioned), "and not the one from 12:00");
    let (o, _) = behave(&[&period[..], &["--conditioning-end", "2013-04-26T13:00"]].concat(), "backwards");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--conditioning-start"), "{err}");
    let (o, _) = behave(&["--weather", wxs.to_str().unwrap(), "--conditioning-end", "2013-04-27T18:00"], "late");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--conditioning-end"), "{err}");
}

/// The values of a one-band f32 GeoTIFF.
fn tif_f32(path: &std::path::Path) -> Vec<f32> {
    let mut dec = tiff::decoder::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap())).unwrap();
    let tiff::decoder::DecodingResult::F32(v) = dec.read_image().unwrap() else {
        panic!("{}: not f32", path.display())
    };
    v
}
