//! `firefront study --landscape`: a study's runs are `monitor --landscape` runs (same seed,
//! same numbers), its manifest holds the landscape and its weather, a resume with other
//! weather is refused naming the key, and landscape flags without `--landscape` are refused.

mod common;

use common::*;

/// A short landscape study: the demo, historical D, 1 UAV, the paper planner.
fn landscape_study(out: &std::path::Path, wind: &str) -> Vec<String> {
    [
        "study",
        "--landscape",
        "demo",
        "--wind-20ft-m-s",
        wind,
        "--historical",
        "D",
        "--uavs",
        "1",
        "--runs",
        "2",
        "--minutes",
        "8",
        "--planner",
        "paper",
        "--progress",
        "quiet",
        "--threads",
        "1",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

#[test]
fn a_study_run_is_the_monitor_run_of_its_seed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    ok(&landscape_study(&out, "5"), &[]);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    assert_eq!(manifest["landscape"]["source"], "demo");
    assert_eq!(manifest["landscape"]["wind_m_per_s"], 5.0);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("landscape `demo`"), "{report}");

    let records = std::fs::read_to_string(out.join("records/shard-0-of-1.jsonl")).unwrap();
    let first: serde_json::Value = serde_json::from_str(records.lines().next().unwrap()).unwrap();
    let seed = first["seed"].as_u64().unwrap().to_string();
    let mon = tmp.path().join("m");
    ok(
        &[
            "monitor",
            "--landscape",
            "demo",
            "--wind-20ft-m-s",
            "5",
            "--historical",
            "D",
            "--uavs",
            "1",
            "--minutes",
            "8",
            "--seed",
            &seed,
            "--out",
            mon.to_str().unwrap(),
        ],
        &[],
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(mon.join("summary.json")).unwrap()).unwrap();
    let e_sws = summary["E_sws_m"].as_f64().unwrap();
    let e_rec = first["E_sws_m"].as_f64().unwrap();
    assert!(e_sws > 0.0 && e_sws.is_finite(), "{e_sws}");
    assert_eq!(e_rec.to_bits(), e_sws.to_bits(), "study {e_rec} vs monitor {e_sws}");

    // the same directory with another wind: refused, naming the key
    let err = usage_error(&landscape_study(&out, "6"), &[]);
    assert!(err.contains("landscape.wind_m_per_s"), "{err}");
    // a paper study there: refused too
    let mut paper = landscape_study(&out, "5");
    paper.drain(1..5);
    let err = usage_error(&paper, &[]);
    assert!(err.contains("landscape"), "{err}");
}

#[test]
fn landscape_flags_need_a_landscape() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let mut args = landscape_study(&out, "5");
    args.drain(1..3); // no --landscape demo
    let err = usage_error(&args, &[]);
    assert!(err.contains("--wind-20ft-m-s") && err.contains("--landscape"), "{err}");
    let mut both = landscape_study(&out, "5");
    both.extend(["--scenario".to_string(), "x.toml".to_string()]);
    let err = usage_error(&both, &[]);
    assert!(err.contains("--scenario"), "{err}");
    assert!(!out.join("study.json").exists());
}

/// `--fms` in a study: the manifest records the table, and a resume with one set of moistures
/// (or another table) is refused naming the key.
#[test]
fn a_study_records_its_moistures_per_fuel_model() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let fms = tmp.path().join("wet.fms");
    std::fs::write(&fms, "0 6 7 8 60 90\n102 9 10 11 90 100\n").unwrap();
    let mut args = landscape_study(&out, "5");
    args.extend(["--fms".to_string(), fms.display().to_string()]);
    ok(&args, &[]);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    assert_eq!(
        manifest["landscape"]["fuel_moisture_pct_by_model"]["102"],
        serde_json::json!([9.0, 10.0, 11.0, 90.0, 100.0])
    );
    // resumed as it was: nothing to do, no complaint
    ok(&args, &[]);
    let err = usage_error(&landscape_study(&out, "5"), &[]);
    assert!(err.contains("landscape.fuel_moisture_pct_by_model"), "{err}");
}

/// `--true-landscape` and `--fuel-swap` in a study: the manifest records the true map (its path
/// and a fingerprint of its codes) and P, and a resume without them is refused naming the key.
#[test]
fn a_study_records_its_true_fuel_map_and_fuel_swaps() {
    use firefront::landscape::{lcp::write_lcp, Landscape};
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    // the demo with its grass a GR3
    let mut land = Landscape::demo();
    for c in land.fuel_model.iter_mut().filter(|c| **c == 102) {
        *c = 103;
    }
    let true_map = tmp.path().join("true.lcp");
    std::fs::write(&true_map, write_lcp(&land)).unwrap();
    let mut args = landscape_study(&out, "5");
    args.extend(["--true-landscape".into(), true_map.display().to_string(), "--fuel-swap".into(), "0.5".into()]);
    ok(&args, &[]);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).unwrap()).unwrap();
    let t = &manifest["landscape"]["true_landscape"];
    assert_eq!(t[0], serde_json::json!(std::fs::canonicalize(&true_map).unwrap().display().to_string()), "{t}");
    assert_eq!(t[1].as_str().map(str::len), Some(16), "{t}");
    assert_eq!(manifest["landscape"]["fuel_swap_probability"], 0.5);
    ok(&args, &[]);
    let err = usage_error(&args[..args.len() - 2], &[]);
    assert!(err.contains("landscape.fuel_swap_probability"), "{err}");
    let err = usage_error(&landscape_study(&out, "5"), &[]);
    assert!(err.contains("landscape.true_landscape") || err.contains("landscape.fuel_swap_probability"), "{err}");
    // the members learn their choices unless told to keep them, which the manifest records
    assert!(manifest["landscape"].get("fuel_choices_kept").is_none(), "{}", manifest["landscape"]);
    let kept_out = tmp.path().join("k");
    let mut kept = landscape_study(&kept_out, "5");
    kept.extend(args[args.len() - 4..].iter().cloned());
    kept.push("--keep-fuel-choices".into());
    ok(&kept, &[]);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(kept_out.join("study.json")).unwrap()).unwrap();
    assert_eq!(manifest["landscape"]["fuel_choices_kept"], true);
    let err = usage_error(&kept[..kept.len() - 1], &[]);
    assert!(err.contains("landscape.fuel_choices_kept"), "{err}");
}
