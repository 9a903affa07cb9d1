//! The readers of weather, fuel moisture, gridded winds, ignitions and barriers, on the
//! hand-written files in `tests/fixtures/weather/` and `tests/fixtures/vector/` (and a
//! shapefile written here with the `shapefile` crate): unit conversions against hand-computed
//! values, broken files refused with the file and line named, and random input never panics.

use firefront::vector_input::{read_geojson, read_ignition_csv, read_shapefile, read_vector_file};
use firefront::weather::{
    clock, read_fms, read_weather, read_weather_csv, read_wind_grids, read_wnd, read_wtr, read_wxs, Weather,
};
use firefront::Error;
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(rel)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-6
}

fn winds(w: &Weather) -> Vec<(f64, f64, f64)> {
    w.periods.iter().map(|p| (p.start_min, p.wind_20ft_m_per_s, p.wind_from_deg)).collect()
}

/// The error's text, and that it is an input error (exit 2) naming `file`.
fn input_error(e: Error, file: &str) -> String {
    assert_eq!(e.exit_code(), 2, "{e}");
    let s = e.to_string();
    assert!(s.contains(file), "the message should name {file}: {s}");
    s
}

#[test]
fn csv_stream_with_minutes_and_moistures() {
    let w = read_weather_csv(&fixture("weather/stream.csv"), None).unwrap();
    assert_eq!(winds(&w), vec![(0.0, 4.5, 180.0), (60.0, 6.0, 200.0), (120.0, 8.5, 225.0)]);
    let m = w.periods[1].moisture.unwrap();
    assert_eq!((m.m1h_pct, m.m10h_pct, m.m100h_pct, m.herb_pct, m.woody_pct), (5.0, 6.0, 8.0, 60.0, 90.0));
    assert_eq!(w.period_index(90.0), 1);
    assert_eq!(w.clock_start, None);
    // --start only names the clock time of t = 0
    let w = read_weather(&fixture("weather/stream.csv"), Some("2026-07-14T13:00")).unwrap();
    assert_eq!(w.clock_at(120.0).as_deref(), Some("2026-07-14T15:00"));
}

#[test]
fn csv_stream_with_clock_times() {
    // 12:00-07:00, 13:30-07:00 and 22:00Z (= 15:00-07:00) against a start of 13:00-07:00
    let w = read_weather_csv(&fixture("weather/stream_clock.csv"), Some("2026-07-14T13:00-07:00")).unwrap();
    assert_eq!(winds(&w), vec![(-60.0, 3.0, 270.0), (30.0, 5.5, 280.0), (120.0, 7.0, 300.0)]);
    assert_eq!(w.clock_start.as_deref(), Some("2026-07-14T13:00-07:00"));
    assert_eq!(w.clock_at(120.0).as_deref(), Some("2026-07-14T15:00-07:00"));
    // without --start the first row is t = 0
    let w = read_weather_csv(&fixture("weather/stream_clock.csv"), None).unwrap();
    assert_eq!(w.periods[2].start_min, 180.0);
    // a --start after the first row leaves no weather at t = 0
    let e = read_weather_csv(&fixture("weather/stream_clock.csv"), Some("2026-07-14T11:00-07:00")).unwrap_err();
    assert!(input_error(e, "stream_clock.csv").contains("line 2: the first period starts 60 min after the start"));
    // a --start that is no clock time is a usage error on the flag
    let e = read_weather_csv(&fixture("weather/stream_clock.csv"), Some("14 July")).unwrap_err();
    assert!(e.to_string().starts_with("--start:"), "{e}");
}

#[test]
fn farsite_wnd_english_and_metric() {
    // 5, 10, 15, 2 mph × 0.44704 m/s per mph
    let w = read_wnd(&fixture("weather/english.wnd"), None).unwrap();
    let expect = [(0.0, 2.2352, 220.0), (60.0, 4.4704, 225.0), (120.0, 6.7056, 290.0), (720.0, 0.89408, 17.0)];
    for (got, want) in winds(&w).iter().zip(expect) {
        assert!(close(got.0, want.0) && close(got.1, want.1) && close(got.2, want.2), "{got:?} vs {want:?}");
    }
    let w = read_weather(&fixture("weather/english.wnd"), Some("2026-07-14T12:00")).unwrap();
    assert_eq!(w.clock_at(720.0).as_deref(), Some("2026-07-15T00:00"));
    // metric: 10-m km/h, ÷ 3.6 ÷ 1.15 → 20-ft m/s: 23 → 5.555 556, 46 → 11.111 111; 31 Dec → 1 Jan
    let w = read_wnd(&fixture("weather/metric.wnd"), None).unwrap();
    assert_eq!(w.periods[1].start_min, 60.0);
    assert!(close(w.periods[0].wind_20ft_m_per_s, 5.555_555_6));
    assert!(close(w.periods[1].wind_20ft_m_per_s, 11.111_111_1));
}

#[test]
fn farsite_wtr_is_checked_and_noted() {
    let d = read_wtr(&fixture("weather/daily.wtr")).unwrap();
    assert_eq!(d.days.len(), 2);
    // 59 °F = 15 °C, 88 °F = 31.1 °C, 10 hundredths of an inch = 2.54 mm, 4159 ft = 1267.66 m
    assert!(close(d.days[0].t_min_c, 15.0));
    assert!(close(d.days[0].t_max_c, 31.111_111_1));
    assert!(close(d.days[1].precip_mm, 2.54));
    assert!(close(d.days[0].elevation_m, 1267.6632));
    assert!(!d.notices.iter().any(|n| n.contains("out of scope")), "{:?}", d.notices);
    let e = read_weather(&fixture("weather/daily.wtr"), None).unwrap_err();
    assert!(input_error(e, "daily.wtr").contains("no wind"));
}

#[test]
fn farsite_wxs_english_and_metric() {
    let w = read_wxs(&fixture("weather/english.wxs"), None).unwrap();
    // 5, 10, 20 mph at 20 ft
    let expect = [(0.0, 2.2352, 220.0), (60.0, 4.4704, 225.0), (120.0, 8.9408, 290.0)];
    for (got, want) in winds(&w).iter().zip(expect) {
        assert!(close(got.0, want.0) && close(got.1, want.1) && close(got.2, want.2), "{got:?} vs {want:?}");
    }
    assert_eq!(w.clock_start.as_deref(), Some("2026-07-14T12:00"));
    let w = read_wxs(&fixture("weather/english.wxs"), Some("2026-07-14T12:30")).unwrap();
    assert_eq!(w.periods[0].start_min, -30.0);
    let w = read_weather(&fixture("weather/metric.wxs"), None).unwrap();
    assert!(close(w.periods[0].wind_20ft_m_per_s, 5.555_555_6));
    assert!(close(w.periods[1].wind_20ft_m_per_s, 11.111_111_1));
}

#[test]
fn fms_moistures_per_model() {
    let t = read_fms(&fixture("weather/moisture.fms")).unwrap();
    assert!(t.default_given);
    assert_eq!(t.table.for_model(5).m1h_pct, 4.0);
    assert_eq!(t.table.for_model(1).herb_pct, 70.0);
    assert_eq!(t.table.for_model(102).woody_pct, 120.0);
}

#[test]
fn gridded_winds_from_windninja_grids() {
    let g = read_wind_grids(&fixture("weather/winds/grids.csv"), None).unwrap();
    assert_eq!(g.periods.len(), 2);
    // the grid's north-west cell is (1000–1100, 2100–2200): 10 mph from 180°
    let (s, d) = g.wind_at(1050.0, 2150.0, 0.0).unwrap();
    assert!(close(s, 4.4704) && d == 180.0);
    let (s, d) = g.wind_at(1050.0, 2050.0, 59.0).unwrap();
    assert!(close(s, 2.2352) && d == 200.0);
    assert_eq!(g.wind_at(1150.0, 2050.0, 0.0), None, "NODATA");
    assert_eq!(g.wind_at(900.0, 2050.0, 0.0), None, "outside");
    let (s, d) = g.wind_at(1150.0, 2050.0, 60.0).unwrap();
    assert!(close(s, 0.44704) && d == 270.0);
    // the same grids through FARSITE's .atm list (English: 20-ft mph), with clock times
    let atm = read_wind_grids(&fixture("weather/winds/grids.atm"), Some("2026-07-14T12:00")).unwrap();
    assert_eq!(atm, g);
    let late = read_wind_grids(&fixture("weather/winds/grids.atm"), Some("2026-07-14T12:30")).unwrap();
    assert_eq!(late.periods[1].start_min, 30.0);
}

#[test]
fn broken_weather_files_name_file_and_line() {
    let cases: [(&str, &str); 9] = [
        ("bad_number.csv", "line 3: wind_20ft_m_per_s: expected a number, got `fast`"),
        ("no_header.csv", "line 1: expected a header line"),
        ("unknown_column.csv", "unknown column(s) `gust_m_per_s`"),
        ("backwards.wnd", "line 4: time -60 min is not after line 3's 60 min"),
        ("units.wnd", "line 1: unknown units `Knots` (expected English or Metric)"),
        ("fast.wxs", "line 5: wind speed 300 mph (20 ft) is 134.1 m/s"),
        ("units.wxs", "line 2: RAWS_UNITS: unknown units `Imperial`"),
        ("short_row.fms", "line 2: expected 6 numbers"),
        ("humid.wtr", "line 2: maximum relative humidity (%)"),
    ];
    for (file, want) in cases {
        let path = fixture(&format!("weather/broken/{file}"));
        let e = if file.ends_with(".fms") {
            read_fms(&path).map(|_| ()).unwrap_err()
        } else if file.ends_with(".wtr") {
            read_wtr(&path).map(|_| ()).unwrap_err()
        } else {
            read_weather(&path, None).map(|_| ()).unwrap_err()
        };
        let s = input_error(e, file);
        assert!(s.contains(want), "{file}: {s}");
    }
    let e = read_weather(&fixture("weather/missing.csv"), None).unwrap_err();
    input_error(e, "missing.csv");
}

#[test]
fn ignition_csv_points_and_rings() {
    let v = read_ignition_csv(&fixture("vector/ignition.csv")).unwrap();
    assert_eq!(v.points, vec![(1, firefront::math::pt(500.0, 500.0))]);
    assert_eq!(v.rings.len(), 1);
    let (fire, ring) = &v.rings[0];
    assert_eq!(*fire, 2);
    assert_eq!(ring.len(), 4);
    assert!(firefront::geometry::ring::is_ccw(ring), "the clockwise file ring comes out CCW");
    assert!(close(firefront::geometry::ring::area(ring), 10_000.0));
    let e = read_ignition_csv(&fixture("vector/broken/two_rows.csv")).unwrap_err();
    assert!(input_error(e, "two_rows.csv").contains("lines 2 and 3 (fire 1): two rows make a line"));
    let e = read_ignition_csv(&fixture("vector/broken/infinite.csv")).unwrap_err();
    assert!(input_error(e, "infinite.csv").contains("line 3: x_m: expected a finite number"));
}

/// A stand-in projection for the tests: 1000 "metres" per degree.
fn kilo(lon: f64, lat: f64) -> Result<(f64, f64), String> {
    Ok((lon * 1000.0, lat * 1000.0))
}

#[test]
fn geojson_ignitions_and_barriers() {
    let v = read_geojson(&fixture("vector/ignitions.geojson"), kilo).unwrap();
    assert_eq!(v.points, vec![(0, firefront::math::pt(-120_500.0, 38_250.0))]);
    assert_eq!(v.rings.iter().map(|(f, r)| (*f, r.len())).collect::<Vec<_>>(), vec![(1, 4), (2, 3), (2, 3)]);
    assert!(v.rings.iter().all(|(_, r)| firefront::geometry::ring::is_ccw(r)));
    assert!(close(firefront::geometry::ring::area(&v.rings[0].1), 100.0 * 100.0));
    assert_eq!(v.names.get(&1).map(String::as_str), Some("escaped burn"));
    assert!(v.notices.iter().any(|n| n.contains("hole(s) ignored")), "{:?}", v.notices);
    // WGS84 out when the projection is the identity
    let v = read_vector_file(&fixture("vector/barriers.geojson"), |lon, lat| Ok((lon, lat))).unwrap();
    assert_eq!(v.lines.len(), 3);
    assert_eq!(v.lines[0][1], firefront::math::pt(-120.45, 38.05));
    assert_eq!(v.rings.len(), 1);
    assert_eq!(v.names.get(&2).map(String::as_str), Some("lake"));
    let e = read_geojson(&fixture("vector/broken/projected.geojson"), kilo).unwrap_err();
    assert!(
        input_error(e, "projected.geojson").contains("features[1].geometry.coordinates: (612000, 4230000) is no WGS84")
    );
    let e = read_geojson(&fixture("vector/broken/truncated.geojson"), kilo).unwrap_err();
    assert!(input_error(e, "truncated.geojson").contains("not JSON"));
}

/// Write `shapes` as DIR/NAME.shp (and .shx) with the crate's writer.
fn write_shp<S: shapefile::record::EsriShape>(dir: &Path, name: &str, shapes: &[S]) -> PathBuf {
    let path = dir.join(format!("{name}.shp"));
    // write_shapes finalises the file
    shapefile::ShapeWriter::from_path(&path).unwrap().write_shapes(shapes).unwrap();
    path
}

fn sp(x: f64, y: f64) -> shapefile::Point {
    shapefile::Point::new(x, y)
}

#[test]
fn shapefiles_points_lines_polygons() {
    let dir = tempfile::tempdir().unwrap();
    let outer = vec![sp(0.0, 0.0), sp(0.0, 100.0), sp(100.0, 100.0), sp(100.0, 0.0), sp(0.0, 0.0)];
    let hole = vec![sp(40.0, 40.0), sp(60.0, 40.0), sp(60.0, 60.0), sp(40.0, 40.0)];
    let poly =
        shapefile::Polygon::with_rings(vec![shapefile::PolygonRing::Outer(outer), shapefile::PolygonRing::Inner(hole)]);
    let other =
        shapefile::Polygon::new(shapefile::PolygonRing::Outer(vec![sp(200.0, 0.0), sp(300.0, 0.0), sp(250.0, 50.0)]));
    let polys = write_shp(dir.path(), "ignition", &[poly, other]);
    std::fs::write(dir.path().join("ignition.prj"), "PROJCS[\"NAD_1983_Albers\"]\n").unwrap();
    let v = read_shapefile(&polys).unwrap();
    assert_eq!(v.rings.iter().map(|(f, r)| (*f, r.len())).collect::<Vec<_>>(), vec![(0, 4), (1, 3)]);
    assert!(v.rings.iter().all(|(_, r)| firefront::geometry::ring::is_ccw(r)));
    assert!(close(firefront::geometry::ring::area(&v.rings[0].1), 10_000.0));
    assert_eq!(v.crs_wkt.as_deref(), Some("PROJCS[\"NAD_1983_Albers\"]"));
    assert!(v.notices.iter().any(|n| n.contains("1 polygon hole(s) ignored")), "{:?}", v.notices);

    let lines = write_shp(
        dir.path(),
        "roads",
        &[shapefile::Polyline::with_parts(vec![
            vec![sp(0.0, 0.0), sp(10.0, 10.0)],
            vec![sp(5.0, 5.0), sp(5.0, 20.0), sp(9.0, 9.0)],
        ])],
    );
    let v = read_vector_file(&lines, kilo).unwrap();
    assert_eq!(v.lines.iter().map(Vec::len).collect::<Vec<_>>(), vec![2, 3]);
    assert_eq!(v.crs_wkt, None);
    assert!(v.notices.iter().any(|n| n.contains("CRS is unknown")));

    // a lone counter-clockwise ring (a hole by ESRI's rule, as FARSITE's example ignitions are
    // drawn) has no outer ring to be a hole of: it is read as the outer ring
    let ccw = shapefile::Polygon::with_rings(vec![shapefile::PolygonRing::Inner(vec![
        sp(0.0, 0.0),
        sp(50.0, 0.0),
        sp(50.0, 50.0),
        sp(0.0, 0.0),
    ])]);
    let lone = write_shp(dir.path(), "ccw", &[ccw]);
    let v = read_shapefile(&lone).unwrap();
    assert_eq!(v.rings.len(), 1);
    assert!(close(firefront::geometry::ring::area(&v.rings[0].1), 1250.0));

    let points = write_shp(dir.path(), "points", &[sp(1.0, 2.0), sp(3.0, 4.0)]);
    let v = read_shapefile(&points).unwrap();
    assert_eq!(v.points, vec![(0, firefront::math::pt(1.0, 2.0)), (1, firefront::math::pt(3.0, 4.0))]);

    // a non-finite vertex is refused, naming the shape
    let bad = write_shp(dir.path(), "bad", &[sp(1.0, 2.0), sp(f64::INFINITY, 4.0)]);
    let e = read_shapefile(&bad).unwrap_err();
    assert!(input_error(e, "bad.shp").contains("shape 1 part 0: coordinates (inf, 4) must be finite"));
    // truncated: the last record runs past the end
    let bytes = std::fs::read(&polys).unwrap();
    let cut = dir.path().join("cut.shp");
    let mut short = bytes[..bytes.len() - 10].to_vec();
    let words = (short.len() / 2) as i32;
    short[24..28].copy_from_slice(&words.to_be_bytes());
    std::fs::write(&cut, &short).unwrap();
    let e = read_shapefile(&cut).unwrap_err();
    let s = input_error(e, "cut.shp");
    assert!(s.contains("run past the end"), "{s}");
}

/// Every reader, on the file at `path`: Ok or Err, never a panic.
fn read_all(path: &Path) {
    let _ = read_weather_csv(path, None);
    let _ = read_weather_csv(path, Some("2026-07-14T13:00"));
    let _ = read_wnd(path, None);
    let _ = read_wnd(path, Some("2026-01-01T00:00Z"));
    let _ = read_wtr(path);
    let _ = read_wxs(path, None);
    let _ = read_fms(path);
    let _ = read_wind_grids(path, None);
    let atm = path.with_extension("atm");
    if std::fs::copy(path, &atm).is_ok() {
        let _ = read_wind_grids(&atm, Some("2026-07-14T13:00"));
    }
    let _ = read_ignition_csv(path);
    let _ = read_geojson(path, kilo);
    let _ = firefront::vector_input::read_observations_geojson(path, kilo);
    let _ = firefront::vector_input::read_assets_geojson(path, kilo);
    let _ = read_shapefile(path);
    let _ = firefront::weather::farsite_inputs::read_farsite_inputs(path);
}

/// Tokens that make lines look nearly right to the readers.
const TOKENS: &[&str] = &[
    "0",
    "1",
    "-1",
    "12",
    "29",
    "2",
    "31",
    "2359",
    "2400",
    "1260",
    "60",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "4.5",
    "180",
    "360",
    "361",
    "English",
    "Metric",
    "RAWS:",
    "RAWS_UNITS:",
    "FARSITE_START_TIME:",
    "FARSITE_END_TIME:",
    "FARSITE_TIMESTEP:",
    "FUEL_MOISTURES_DATA:",
    "WIND_DATA:",
    "WIND_SPEED:",
    "WIND_DIRECTION:",
    "RAWS_FILE:",
    "WIND_FILE:",
    "f.wnd",
    "CROWN_FIRE_METHOD:",
    "Finney",
    "t_min",
    "time",
    "wind_20ft_m_per_s",
    "wind_from_deg",
    "m1h_pct",
    "x_m",
    "y_m",
    "fire",
    "2026-07-14T13:00",
    "2026-02-29T00:00",
    "9999999999",
    ",",
    "#",
    "\"",
    "{",
    "[",
];

fn lines_strategy() -> impl Strategy<Value = String> {
    let line = prop::collection::vec(prop::sample::select(TOKENS), 0..12).prop_map(|t| t.join(" "));
    let csvline = prop::collection::vec(prop::sample::select(TOKENS), 0..8).prop_map(|t| t.join(","));
    prop::collection::vec(prop_oneof![line, csvline], 0..12).prop_map(|l| l.join("\n"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, &bytes).unwrap();
        read_all(&p);
    }

    #[test]
    fn random_lines_never_panic(text in lines_strategy()) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f");
        std::fs::write(&p, text.as_bytes()).unwrap();
        read_all(&p);
    }

    #[test]
    fn clock_times_never_panic_and_round_trip(
        junk in "\\PC{0,30}",
        (y, mo, d, h, mi, off) in (1i64..9999, 1u32..13, 1u32..32, 0u32..24, 0u32..60, -1080i32..1081),
    ) {
        let _ = clock::parse_iso8601(&junk);
        let text = format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}{}{:02}:{:02}", if off < 0 { '-' } else { '+' }, off.abs() / 60, off.abs() % 60);
        match clock::parse_iso8601(&text) {
            Ok(t) => {
                prop_assert!(d <= clock::days_in_month(y, mo));
                let back = clock::format_iso8601(&t);
                let again = clock::parse_iso8601(&back).unwrap();
                prop_assert_eq!(again.minutes_since(&t), 0.0, "{} → {}", text, back);
            }
            Err(_) => prop_assert!(d > clock::days_in_month(y, mo), "{} refused", text),
        }
    }

    #[test]
    fn mutated_shapefiles_never_panic(flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8), cut in any::<prop::sample::Index>()) {
        let dir = tempfile::tempdir().unwrap();
        let ring = vec![sp(0.0, 0.0), sp(0.0, 100.0), sp(100.0, 100.0), sp(100.0, 0.0), sp(0.0, 0.0)];
        let p = write_shp(dir.path(), "m", &[shapefile::Polygon::new(shapefile::PolygonRing::Outer(ring))]);
        let mut bytes = std::fs::read(&p).unwrap();
        for (i, b) in flips {
            let n = bytes.len();
            bytes[i.index(n)] = b;
        }
        let n = bytes.len();
        bytes.truncate(n - cut.index(n / 4 + 1));
        std::fs::write(&p, &bytes).unwrap();
        let _ = read_shapefile(&p);
    }
}
