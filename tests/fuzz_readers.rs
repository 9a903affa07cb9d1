//! Fuzzing of the readers in CI: arbitrary bytes and structured mutations of valid files for
//! the scenario TOML reader, the ESRI grid reader, the study records and the monitor files that
//! `forecast --from-monitor` reads (state.json, perimeters.csv, summary.json, and the whole
//! directory through `ensemble::from_monitor`). Each case must return (Ok or a list of
//! problems) without a panic and in bounded time, and what a reader accepts must pass the range
//! checks the commands apply. Case counts are small so CI stays fast; for a longer local run:
//! `PROPTEST_CASES=20000 cargo test --release --test fuzz_readers`.

use firefront::field::Raster;
use firefront::scenario::{parse_scenario, Scenario};
use proptest::prelude::*;

/// Values a hostile user would try in place of any TOML value.
const EXTREMES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1e-300",
    "5e-324",
    "1e308",
    "-1e308",
    "1e400",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "\"\"",
    "\"Z\"",
    "true",
    "[]",
    "[1, 2]",
    "{}",
    "{ a = 1 }",
    "1979-05-27",
];

fn paper_toml() -> String {
    Scenario::paper().to_commented_toml()
}

/// `key = value` lines of the printed paper scenario, as (line index, position of the value).
fn value_lines(text: &str) -> Vec<(usize, usize)> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim_start().starts_with('#') && !l.trim_start().starts_with('['))
        .filter_map(|(i, l)| l.find(" = ").map(|p| (i, p + 3)))
        .collect()
}

fn mutate_values(text: &str, picks: &[(usize, usize)]) -> String {
    let lines = value_lines(text);
    let mut out: Vec<String> = text.lines().map(str::to_string).collect();
    for &(which, value) in picks {
        let (i, at) = lines[which % lines.len()];
        out[i] = format!("{}{}", &out[i][..at], EXTREMES[value % EXTREMES.len()]);
    }
    out.join("\n")
}

fn accepted_means_in_range(text: &str) {
    if let Ok(s) = parse_scenario(text) {
        assert!(s.check().is_empty(), "accepted but out of range: {:?}\n{text}", s.check());
        // what every command derives from a scenario must not panic
        let _ = s.step_params();
        let ring = s.ignition_ring();
        assert_eq!(ring.len(), s.ignition.vertices);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn scenario_reader_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let text = String::from_utf8_lossy(&bytes);
        accepted_means_in_range(&text);
    }

    #[test]
    fn scenario_reader_on_mutated_values(picks in proptest::collection::vec((0usize..1000, 0usize..1000), 1..4)) {
        accepted_means_in_range(&mutate_values(&paper_toml(), &picks));
    }

    #[test]
    fn scenario_reader_on_spliced_text(cut in 0usize..4000, len in 0usize..200, insert in "[\\[\\]=\"a-z0-9._\\n -]{0,40}") {
        let t = paper_toml();
        let a = cut.min(t.len());
        let b = (a + len).min(t.len());
        let (a, b) = (floor_char(&t, a), floor_char(&t, b));
        accepted_means_in_range(&format!("{}{insert}{}", &t[..a], &t[b..]));
    }

    #[test]
    fn grid_reader_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let _ = Raster::parse_esri_ascii(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn grid_reader_on_mutated_headers(
        ncols in prop_oneof![Just("1e300".to_string()), Just("4294967296".to_string()), Just("-3".to_string()), Just("2.5".to_string()), (0u64..5).prop_map(|v| v.to_string())],
        nrows in prop_oneof![Just("1e6".to_string()), Just("nan".to_string()), (0u64..5).prop_map(|v| v.to_string())],
        corner in prop::sample::select(EXTREMES),
        cell in prop::sample::select(EXTREMES),
        cells in proptest::collection::vec(prop::sample::select(EXTREMES), 0..30),
    ) {
        let text = format!(
            "ncols {ncols}\nnrows {nrows}\nxllcorner {corner}\nyllcorner 0\ncellsize {cell}\nNODATA_value -9999\n{}\n",
            cells.join(" ")
        );
        if let Ok(r) = Raster::parse_esri_ascii(&text) {
            prop_assert_eq!(r.values.len(), r.ncols * r.nrows);
            prop_assert!(r.values.iter().all(|v| v.is_finite()));
            prop_assert!(r.xll_m.is_finite() && r.yll_m.is_finite() && r.cellsize_m > 0.0);
        }
    }
}

/// 256 cases a property, or `PROPTEST_CASES`.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256)
}

fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[test]
fn every_key_at_every_extreme() {
    // deterministic sweep: each value line of the paper scenario with each extreme value
    let t = paper_toml();
    for which in 0..value_lines(&t).len() {
        for value in 0..EXTREMES.len() {
            accepted_means_in_range(&mutate_values(&t, &[(which, value)]));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 4 + 1, ..ProptestConfig::default() })]

    /// Study records files and manifests: arbitrary bytes and torn or mutated lines of a real
    /// record never panic the readers.
    #[test]
    fn study_readers_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400), cut in 0usize..400, byte in any::<u8>()) {
        let tmp = tempfile::tempdir().unwrap();
        let records = tmp.path().join("r.jsonl");
        std::fs::write(&records, &bytes).unwrap();
        let _ = firefront::study::records::read_file(&records);
        let good = r#"{"index":0,"seed":1,"historical":"A","uavs":1,"planner":"paper","replicate":0,"E_sws_m":1.0,"E_swh_m":2.0,"E_mwu_m":3.0,"t_min":[1.0],"eps_sws_m":[1.0],"eps_swh_m":[1.0],"eps_mwu_m":[1.0],"true_perimeter_m":[1.0],"wall_s":0.1}"#;
        let mut line = good.as_bytes().to_vec();
        let at = cut % line.len();
        line[at] = byte;
        line.push(b'\n');
        line.extend_from_slice(&good.as_bytes()[..cut.min(good.len())]);
        std::fs::write(&records, &line).unwrap();
        let _ = firefront::study::records::read_file(&records);
        std::fs::write(tmp.path().join("study.json"), &bytes).unwrap();
        let _ = firefront::study::manifest::Manifest::load(tmp.path());
    }
}

// ---- `forecast --from-monitor` readers: state.json, perimeters.csv, summary.json ----

use firefront::ensemble::from_monitor::{parse_perimeters, parse_state, parse_summary, read_monitor_start};
use std::time::{Duration, Instant};

/// JSON values a hostile user would put in place of any key of state.json or summary.json.
const JSON_EXTREMES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1e-300",
    "5e-324",
    "1e308",
    "-1e308",
    "10081",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775808",
    "0.5",
    "null",
    "true",
    "\"\"",
    "\"A\"",
    "\"Z\"",
    "\"12\"",
    "[]",
    "[[0, 0]]",
    "[[0, 0], [1, 0], [0, 1]]",
    "[[0, 0], [1, 0], [0, 1e300]]",
    "[[0, 0], [1, 0], [0]]",
    "[[0, 0], [1, 0], [\"a\", 1]]",
    "[[-1e9, 0], [1, 0], [0, 1]]",
    "{}",
    "{\"a\": 1}",
    "\"[domain]\\nsize_m = 1e20\\n\"",
    "\"[domain]\\nsize_m = 500\\n\"",
    "\"seed = 3\\n[ignition]\\nvertices = 9223372036854775807\\n\"",
    "\"[[[\"",
];

/// CSV field values for perimeters.csv.
const CSV_EXTREMES: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e-300",
    "1e300",
    "-1e300",
    "nan",
    "inf",
    "-inf",
    "10080",
    "10081",
    "",
    "x",
    "sws",
    "true",
    "18446744073709551615",
    "1e",
];

const STATE_KEYS: &[&str] = &["t_min", "seed", "historical", "uavs", "scenario_toml", "sws_ring", "true_ring"];

fn circle(r: f64, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            [10_000.0 + r * a.cos(), 10_000.0 + r * a.sin()]
        })
        .collect()
}

fn good_state() -> serde_json::Map<String, serde_json::Value> {
    serde_json::json!({
        "t_min": 30.0, "seed": 7, "historical": "B", "uavs": 3,
        "scenario_toml": "seed = 7\n[time]\nduration_min = 60.0\n",
        "sws_ring": circle(300.0, 12), "true_ring": circle(320.0, 12),
    })
    .as_object()
    .unwrap()
    .clone()
}

fn good_perimeters() -> String {
    let mut csv = String::from("t_min,role,vertex,x_m,y_m\n");
    for (t, role, r) in [(10.0, "true", 200.0), (10.0, "sws", 190.0), (30.0, "true", 320.0), (30.0, "sws", 300.0)] {
        for (k, [x, y]) in circle(r, 12).into_iter().enumerate() {
            csv.push_str(&format!("{t},{role},{k},{x:.3},{y:.3}\n"));
        }
    }
    csv
}

/// (key, value) edits of a JSON object: Some(value) replaces the key's value, None drops it.
fn edit_object(
    mut m: serde_json::Map<String, serde_json::Value>,
    keys: &[&str],
    edits: &[(usize, Option<usize>)],
) -> String {
    for &(k, v) in edits {
        let key = keys[k % keys.len()].to_string();
        match v {
            Some(v) => {
                let text = JSON_EXTREMES[v % JSON_EXTREMES.len()];
                m.insert(key, serde_json::from_str(text).unwrap_or(serde_json::Value::Null));
            }
            None => {
                m.remove(&key);
            }
        }
    }
    serde_json::Value::Object(m).to_string()
}

/// What parse_state accepts is what the forecast can use.
fn state_accepted_is_usable(text: &str) {
    if let Ok(st) = parse_state(text, "state.json", None) {
        let g = st.scenario.domain.size_m;
        assert!((0.0..=10_080.0).contains(&st.t_min), "t_min {}", st.t_min);
        assert!(st.uavs <= 64);
        assert!(st.scenario.check().is_empty(), "{:?}", st.scenario.check());
        for ring in [&st.sws_ring, &st.true_ring] {
            assert!(ring.len() >= 3);
            assert!(ring.iter().all(|p| (-g..=2.0 * g).contains(&p.x) && (-g..=2.0 * g).contains(&p.y)));
        }
    }
}

/// `f` ends within `limit` (a guard against hangs, not a benchmark).
fn bounded<T>(limit_s: u64, what: &str, f: impl FnOnce() -> T) -> T {
    let t = Instant::now();
    let r = f();
    assert!(t.elapsed() < Duration::from_secs(limit_s), "{what}: took {:?}", t.elapsed());
    r
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn state_reader_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        bounded(5, "bytes", || state_accepted_is_usable(&String::from_utf8_lossy(&bytes)));
    }

    #[test]
    fn state_reader_on_mutated_keys(edits in proptest::collection::vec((0usize..100, proptest::option::weighted(0.8, 0usize..1000)), 1..4)) {
        let text = edit_object(good_state(), STATE_KEYS, &edits);
        bounded(5, &text, || state_accepted_is_usable(&text));
        // a dropped key is always an error that names it
        let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
        for key in STATE_KEYS.iter().filter(|k| doc.get(**k).is_none()) {
            let e = parse_state(&text, "D/state.json", None).unwrap_err().to_string();
            prop_assert!(e.contains("D/state.json") && e.contains(&format!("{key}: missing")), "{}", e);
        }
    }

    #[test]
    fn state_reader_on_spliced_text(cut in 0usize..2000, len in 0usize..100, insert in "[\\[\\]{}:,\"a-z0-9.e+-]{0,20}") {
        let t = serde_json::Value::Object(good_state()).to_string();
        let a = floor_char(&t, cut.min(t.len()));
        let b = floor_char(&t, (a + len).min(t.len()));
        let text = format!("{}{insert}{}", &t[..a], &t[b..]);
        bounded(5, &text, || state_accepted_is_usable(&text));
    }

    #[test]
    fn perimeters_reader_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..512), g in prop::sample::select(vec![10.0, 25_000.0, 1e6])) {
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(rings) = parse_perimeters(&text, "perimeters.csv", g) {
            for ((t, _), ring) in rings {
                let t = f64::from_bits(t);
                prop_assert!((0.0..=10_080.0).contains(&t));
                prop_assert!(ring.iter().all(|p| p.x.is_finite() && p.y.is_finite()));
            }
        }
    }

    #[test]
    fn perimeters_reader_on_mutated_fields(edits in proptest::collection::vec((0usize..49, 0usize..5, 0usize..100), 1..4)) {
        let mut rows: Vec<Vec<String>> = good_perimeters().lines().map(|l| l.split(',').map(str::to_string).collect()).collect();
        for &(r, f, v) in &edits {
            let n = rows.len();
            rows[r % n][f] = CSV_EXTREMES[v % CSV_EXTREMES.len()].to_string();
        }
        let text: String = rows.iter().map(|r| r.join(",") + "\n").collect();
        let _ = bounded(5, &text, || parse_perimeters(&text, "perimeters.csv", 25_000.0));
    }

    #[test]
    fn summary_reader_on_bytes_and_mutations(bytes in proptest::collection::vec(any::<u8>(), 0..256), edits in proptest::collection::vec((0usize..2, proptest::option::of(0usize..1000)), 1..3)) {
        let _ = parse_summary(&String::from_utf8_lossy(&bytes), "summary.json", true, true);
        let good = serde_json::json!({"seed": 4, "historical": "B", "E_sws_m": 1.0}).as_object().unwrap().clone();
        let text = edit_object(good, &["seed", "historical"], &edits);
        if let Ok((seed, h)) = parse_summary(&text, "summary.json", true, true) {
            prop_assert!(seed.is_some() && h.is_some());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 4 + 1, ..ProptestConfig::default() })]

    /// The whole from-monitor path through the library (files in a directory, no simulation):
    /// mutated state.json, perimeters.csv and summary.json, with and without state.json, any
    /// --from-min; it ends in time, and what it accepts has a usable ring.
    #[test]
    fn monitor_directory_reader_never_panics(
        state_edits in proptest::collection::vec((0usize..100, proptest::option::weighted(0.8, 0usize..1000)), 0..3),
        csv_edits in proptest::collection::vec((0usize..49, 0usize..5, 0usize..100), 0..3),
        summary_edits in proptest::collection::vec((0usize..2, proptest::option::of(0usize..1000)), 0..2),
        with_state in any::<bool>(),
        from_min in proptest::option::of(prop::sample::select(vec![0.0, 5.0, 10.0, 29.0, 30.0, 1e300, -1.0])),
        seed_flag in proptest::option::of(any::<u64>()),
        fields_flag in any::<bool>(),
    ) {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        if with_state {
            std::fs::write(d.join("state.json"), edit_object(good_state(), STATE_KEYS, &state_edits)).unwrap();
        }
        let mut rows: Vec<Vec<String>> = good_perimeters().lines().map(|l| l.split(',').map(str::to_string).collect()).collect();
        for &(r, f, v) in &csv_edits {
            let n = rows.len();
            rows[r % n][f] = CSV_EXTREMES[v % CSV_EXTREMES.len()].to_string();
        }
        std::fs::write(d.join("perimeters.csv"), rows.iter().map(|r| r.join(",") + "\n").collect::<String>()).unwrap();
        let summary = serde_json::json!({"seed": 4, "historical": "B"}).as_object().unwrap().clone();
        std::fs::write(d.join("summary.json"), edit_object(summary, &["seed", "historical"], &summary_edits)).unwrap();
        let r = bounded(5, "directory", || read_monitor_start(d, from_min, None, seed_flag, fields_flag));
        if let Ok(m) = r {
            let g = m.scenario.domain.size_m;
            prop_assert!(m.ring.len() >= 3);
            prop_assert!(m.ring.iter().all(|p| (-g..=2.0 * g).contains(&p.x) && (-g..=2.0 * g).contains(&p.y)));
            prop_assert!((0.0..=10_080.0).contains(&m.t_min));
            prop_assert_eq!(m.notice.is_some(), !with_state);
            if let Some(s) = seed_flag {
                prop_assert_eq!(m.scenario.seed, s);
            }
        }
    }
}

#[test]
fn state_reader_on_every_key_at_every_extreme_and_deep_nesting() {
    for k in 0..STATE_KEYS.len() {
        for v in 0..JSON_EXTREMES.len() {
            let text = edit_object(good_state(), STATE_KEYS, &[(k, Some(v))]);
            bounded(5, &text, || state_accepted_is_usable(&text));
        }
    }
    // nesting deeper than any parser stack, and a long ring: errors or values, in time
    let deep = format!("{{\"sws_ring\": {}{}}}", "[".repeat(200_000), "]".repeat(200_000));
    assert!(bounded(5, "deep", || parse_state(&deep, "state.json", None)).is_err());
    let mut m = good_state();
    m.insert("sws_ring".into(), serde_json::json!(circle(300.0, 200_000)));
    let text = serde_json::Value::Object(m).to_string();
    assert_eq!(bounded(20, "long ring", || parse_state(&text, "state.json", None)).unwrap().sws_ring.len(), 200_000);
}

/// Every key of a landscape run's `landscape` object (the new ones too: per-model moistures,
/// gridded winds, crown fire) at every extreme, and nested extremes inside the per-model table:
/// an error or a state whose landscape settings are in range, never a panic, in time.
#[test]
fn landscape_state_on_every_key_at_every_extreme() {
    let keys = [
        "source_path",
        "frame_origin_m",
        "true_wind_m_per_s",
        "wind_height",
        "true_wind_from_deg",
        "waf",
        "fuel_moisture_pct",
        "fuel_moisture_pct_by_model",
        "moisture_log_std",
        "reach_m_per_min",
        "true_wind_variability",
        "moisture_forecast_factor",
        "true_wind_stream",
        "true_wind_grids",
        "crown_fire",
    ];
    let good = || {
        serde_json::json!({
            "source_path": "demo", "frame_origin_m": [0.0, 0.0],
            "true_wind_m_per_s": 4.5, "wind_height": "20ft", "true_wind_from_deg": 225.0, "waf": null,
            "fuel_moisture_pct": [6.0, 7.0, 8.0, 60.0, 90.0], "moisture_log_std": 0.15, "reach_m_per_min": 40.0,
            "fuel_moisture_pct_by_model": {"102": [9.0, 10.0, 11.0, 90.0, 100.0]},
            "true_wind_variability": { "log_std": 0.2, "dir_std_deg": 20.0, "length_m": 2000.0, "time_min": 30.0 },
            "crown_fire": {"method": "scott-reinhardt", "foliar_moisture_pct": 100.0},
        })
    };
    let check = |land: serde_json::Value| {
        let mut m = good_state();
        m.insert("landscape".into(), land);
        let text = serde_json::Value::Object(m).to_string();
        bounded(5, "landscape state", || {
            if let Ok(st) = parse_state(&text, "state.json", None) {
                let l = st.landscape.expect("a landscape state");
                for m in l.moisture_by_model.values() {
                    assert!(firefront::weather::fms::check_moisture(m).is_ok(), "{m:?}");
                }
                assert!(l.moisture_by_model.keys().all(|&c| c > 0));
                if let Some((_, foliar)) = l.crown {
                    assert!((30.0..=300.0).contains(&foliar));
                }
                assert!(l.wind_grids_path.as_ref().is_none_or(|p| !p.is_empty()));
            }
        });
    };
    // the unedited object is a good state (so the edits below test what they change)
    let mut m = good_state();
    m.insert("landscape".into(), good());
    let st = parse_state(&serde_json::Value::Object(m).to_string(), "state.json", None).expect("good");
    assert_eq!(st.landscape.expect("landscape").moisture_by_model.len(), 1);
    for key in keys {
        for v in JSON_EXTREMES {
            let mut land = good();
            land[key] = serde_json::from_str(v).unwrap_or(serde_json::Value::Null);
            check(land);
        }
    }
    for v in JSON_EXTREMES {
        let value = serde_json::from_str(v).unwrap_or(serde_json::Value::Null);
        let mut land = good();
        land["fuel_moisture_pct_by_model"] = serde_json::json!({ "102": [value.clone(), 10.0, 11.0, 90.0, 100.0] });
        check(land);
        let mut land = good();
        land["fuel_moisture_pct_by_model"] = serde_json::json!({ (v.to_string()): [9.0, 10.0, 11.0, 90.0, 100.0] });
        check(land);
        let mut land = good();
        land["crown_fire"] = serde_json::json!({ "method": "cruz", "foliar_moisture_pct": value });
        check(land);
    }
}
