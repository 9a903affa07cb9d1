//! Fuzzing of the readers in CI: arbitrary bytes and structured mutations of valid files for
//! the scenario TOML reader and the ESRI grid reader. Each case must return (Ok or a list of
//! problems) without a panic, and what the scenario reader accepts must pass the range checks
//! the commands apply. Case counts are small so CI stays fast; for a longer local run:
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
