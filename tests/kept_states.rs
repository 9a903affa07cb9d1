//! `monitor --state-at`: the loop's state kept before its end is the state a shorter loop ends
//! with, and `forecast --from-monitor DIR --from-min T` continues it (on the paper's fields and
//! on a landscape); bad times are refused naming the flag.

mod common;

use common::{ok, usage_error};
use serde_json::Value;
use std::path::Path;

fn monitor(out: &Path, minutes: &str, extra: &[&str]) -> String {
    let mut args = vec!["monitor", "--estimator", "ensemble", "--members", "16", "--historical", "D", "--seed", "31"];
    args.extend(["--minutes", minutes, "--out", out.to_str().unwrap()]);
    args.extend(extra);
    String::from_utf8_lossy(&ok(&args, &[]).stdout).into_owned()
}

/// state.json without its scenario (whose duration is the run's length), and that duration.
fn state_without_scenario(path: &Path) -> (Value, String) {
    let mut v: Value = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    let toml = v.as_object_mut().unwrap().remove("scenario_toml").unwrap();
    let toml = toml.as_str().unwrap().to_string();
    let duration = toml.lines().find(|l| l.starts_with("duration_min")).unwrap().to_string();
    (v, toml.replace(&duration, ""))
}

fn forecast(from: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["forecast", "--from-monitor", from.to_str().unwrap(), "--horizon-min", "6"];
    args.extend(["--out", out.to_str().unwrap()]);
    args.extend(extra);
    String::from_utf8_lossy(&ok(&args, &[]).stderr).into_owned()
}

fn same_files(a: &Path, b: &Path, names: &[&str]) {
    for n in names {
        assert_eq!(std::fs::read(a.join(n)).unwrap(), std::fs::read(b.join(n)).unwrap(), "{n} differs");
    }
}

#[test]
fn a_state_kept_in_the_loop_is_the_end_of_a_shorter_loop_and_a_forecast_continues_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (long, short) = (tmp.path().join("long"), tmp.path().join("short"));
    let said = monitor(&long, "12", &["--state-at", "6,3"]);
    // the kept states' files are listed as one entry
    assert!(said.contains("states/{3,6}min/ (state.json and the fused fields)"), "{said}");
    assert!(!said.contains("states/3min/state.json"), "{said}");
    monitor(&short, "6", &[]);
    for t in ["3", "6"] {
        assert!(long.join(format!("states/{t}min/state.json")).is_file(), "state at {t} min kept");
    }
    // the kept state is the shorter loop's end, key by key (members, parameters, fused fields)
    let kept = long.join("states/6min");
    let (a, toml_a) = state_without_scenario(&kept.join("state.json"));
    let (b, toml_b) = state_without_scenario(&short.join("state.json"));
    assert_eq!(a["t_min"], 6.0);
    assert!(a["ensemble"]["members"].as_array().is_some_and(|m| m.len() == 16), "the members are kept");
    assert_eq!(a, b, "the state kept at 6 min is the 6-min loop's end");
    assert_eq!(toml_a, toml_b, "the same scenario but for its duration");
    same_files(
        &kept,
        &short,
        &["sws_fused_ros_m_per_min.asc", "sws_fused_wind_speed_m_per_s.asc", "sws_fused_wind_toward_deg.asc"],
    );
    // the rest of the run is as it is without --state-at
    let plain = tmp.path().join("plain");
    monitor(&plain, "12", &[]);
    same_files(&long, &plain, &["metrics.csv", "perimeters.csv", "state.json"]);

    // --from-min 6 continues the kept ensemble: the forecast of the 6-min loop's end
    let (fa, fb) = (tmp.path().join("fa"), tmp.path().join("fb"));
    let said = forecast(&long, &fa, &["--from-min", "6"]);
    assert!(said.contains("continuing the state the loop kept then"), "{said}");
    assert!(said.contains("assimilated ensemble (16 members"), "{said}");
    forecast(&short, &fb, &[]);
    same_files(&fa, &fb, &["burn_probability.asc", "arrival_p50_min.asc", "perimeters_probability.csv"]);
    let j: Value = serde_json::from_slice(&std::fs::read(fa.join("forecast.json")).unwrap()).unwrap();
    assert!(j["start"]["dir"].as_str().is_some_and(|d| d.ends_with("states/6min")), "{}", j["start"]);

    // an earlier start from a kept state's own folder points to the run's folder
    let e = usage_error(
        &["forecast", "--from-monitor", kept.to_str().unwrap(), "--from-min", "4", "--out", fa.to_str().unwrap()],
        &[],
    );
    assert!(e.contains("--from-min") && e.contains(&format!("--from-monitor {}", long.display())), "{e}");
    // a time the loop kept no state at: the snapshot as before, with a notice naming the kept ones
    let said = forecast(&long, &tmp.path().join("fc"), &["--from-min", "5"]);
    assert!(said.contains("kept the loop's state at 3, 6 min, not at 5"), "{said}");
}

#[test]
fn a_landscape_loop_keeps_its_state_in_the_landscape_s_crs() {
    let tmp = tempfile::tempdir().unwrap();
    let (long, short) = (tmp.path().join("long"), tmp.path().join("short"));
    let land = ["--landscape", "demo"];
    monitor(&long, "8", &[&land[..], &["--state-at", "4"]].concat());
    monitor(&short, "4", &land);
    let (a, _) = state_without_scenario(&long.join("states/4min/state.json"));
    let (b, _) = state_without_scenario(&short.join("state.json"));
    assert_eq!(a, b, "the state kept at 4 min is the 4-min loop's end");
    // its rings in the landscape's CRS, as the end's: near the truth at the end
    let x = |v: &Value| v["true_ring"][0][0].as_f64().unwrap();
    let end: Value = serde_json::from_slice(&std::fs::read(long.join("state.json")).unwrap()).unwrap();
    assert!((x(&a) - x(&end)).abs() < 2000.0, "kept {} and end {} in one frame", x(&a), x(&end));
    let m0 = a["ensemble"]["members"][0]["ring"][0][0].as_f64().unwrap();
    assert!((m0 - x(&a)).abs() < 2000.0, "a member's ring ({m0}) beside the truth ({})", x(&a));
    // (its replay says its coordinates are the landscape's CRS's, not the paper domain's)
    let replay = std::fs::read_to_string(long.join("replay.html")).unwrap();
    assert!(replay.contains("Coordinates in km of the landscape's CRS"), "the replay's coordinate note");
    let (fa, fb) = (tmp.path().join("fa"), tmp.path().join("fb"));
    forecast(&long, &fa, &["--from-min", "4"]);
    forecast(&short, &fb, &[]);
    same_files(&fa, &fb, &["burn_probability.asc", "arrival_p50_min.asc"]);
}

#[test]
fn bad_state_times_are_refused_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("m");
    for bad in ["0", "10", "12", "2.5", "-1", "NaN", "inf", "x"] {
        let e = usage_error(&["monitor", "--minutes", "10", "--state-at", bad, "--out", out.to_str().unwrap()], &[]);
        assert!(e.contains("--state-at"), "{bad}: {e}");
    }
    assert!(!out.exists(), "nothing written");
}
