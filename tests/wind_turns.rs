//! `forecast --forget-at-turns`: a forecast from a loop's state at a turn of the historical wind
//! (the paper's at 60 min) starts with its learned global wind offsets redrawn around zero where the
//! loop's error of that channel jumped (Table I's A: the direction error is θ × factor, and jumped
//! at the 30-min turn), and keeps its memory where it never did (or where the state has no log).

mod common;

use common::{ok, usage_error};
use serde_json::Value;
use std::path::Path;

fn monitor(out: &Path, historical: &str) {
    let args = ["monitor", "--estimator", "ensemble", "--members", "16", "--historical", historical, "--seed", "1"];
    ok(&[&args[..], &["--minutes", "60", "--backend", "cpu", "--out", out.to_str().unwrap()]].concat(), &[]);
}

/// `forecast.json` and stderr of a 35-min forecast (from the 60-min turn across the 90-min one).
fn forecast(from: &Path, out: &Path, mode: &str) -> (Value, String) {
    let (f, o) = (from.to_str().unwrap(), out.to_str().unwrap());
    let args = ["forecast", "--from-monitor", f, "--horizon-min", "35", "--backend", "cpu", "--forget-at-turns", mode];
    let run = ok(&[&args[..], &["--out", o]].concat(), &[]);
    let j = serde_json::from_slice(&std::fs::read(out.join("forecast.json")).unwrap()).unwrap();
    (j, String::from_utf8_lossy(&run.stderr).into_owned())
}

fn grid(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join("arrival_p50_min.asc")).unwrap()
}

fn times(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|t| t.as_f64().unwrap()).collect()
}

#[test]
fn the_direction_is_forgotten_at_turns_where_the_loops_error_of_it_jumped() {
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m");
    monitor(&m, "A");
    let state: Value = serde_json::from_slice(&std::fs::read(m.join("state.json")).unwrap()).unwrap();
    let shifts = state["ensemble"]["shifts"].as_array().unwrap();
    assert!(
        shifts.iter().any(|s| s["channel"] == "direction" && (30.0..=40.0).contains(&s["t_min"].as_f64().unwrap())),
        "A's direction error changes at the 30-min turn and the loop's shift test sees it: {shifts:?}"
    );
    let (auto, e) = forecast(&m, &tmp.path().join("auto"), "auto");
    let t = &auto["wind_turns"];
    assert_eq!(times(&t["loop_turns_min"]), vec![30.0, 60.0]);
    assert_eq!(times(&t["forecast_turns_min"]), vec![90.0]);
    assert_eq!(times(&t["direction_forget_min"]), vec![60.0], "at the start only");
    assert!(times(&t["speed_forget_min"]).is_empty(), "A's speed error is a factor: it held");
    assert!(e.contains("direction offsets at 60 min are redrawn"), "{e}");
    let (no, _) = forecast(&m, &tmp.path().join("no"), "no");
    assert!(times(&no["wind_turns"]["direction_forget_min"]).is_empty());
    let (yes, _) = forecast(&m, &tmp.path().join("yes"), "yes");
    assert_eq!(times(&yes["wind_turns"]["direction_forget_min"]), vec![60.0, 90.0]);
    assert_eq!(times(&yes["wind_turns"]["speed_forget_min"]), vec![60.0, 90.0]);
    // forgetting changes the forecast after the turn; the three differ
    let g = |d: &str| grid(&tmp.path().join(d));
    assert_ne!(g("auto"), g("no"));
    assert_ne!(g("auto"), g("yes"));
    // a state from before the shift log: no evidence, memory as before (the same bytes as no)
    let old = tmp.path().join("old");
    std::fs::create_dir(&old).unwrap();
    for f in std::fs::read_dir(&m).unwrap() {
        let f = f.unwrap().path();
        if f.is_file() {
            std::fs::copy(&f, old.join(f.file_name().unwrap())).unwrap();
        }
    }
    let mut s = state.clone();
    s["ensemble"].as_object_mut().unwrap().remove("shifts");
    std::fs::write(old.join("state.json"), serde_json::to_vec(&s).unwrap()).unwrap();
    let (j, e) = forecast(&old, &tmp.path().join("from_old"), "auto");
    assert!(j["wind_turns"]["reason"].as_str().unwrap().contains("no shift log"), "{j}");
    assert!(e.contains("relax on --wind-memory-min through the historical wind's turns at 90 min"), "{e}");
    assert_eq!(g("from_old"), g("no"));
    // a bad log is refused, naming the key
    for bad in [
        serde_json::json!([{ "channel": "sideways", "t_min": 3.0, "jump": 1.0 }]),
        serde_json::json!([{ "channel": "direction", "t_min": -1.0, "jump": 1.0 }]),
        serde_json::json!([{ "channel": "direction", "t_min": 3.0 }]),
        serde_json::json!([{ "channel": "direction", "t_min": 3.0, "jump": 1e300 }]),
        serde_json::json!([{ "channel": "speed", "t_min": 3.0, "jump": -101.0 }]),
        serde_json::json!({ "direction": 3 }),
    ] {
        s["ensemble"]["shifts"] = bad;
        std::fs::write(old.join("state.json"), serde_json::to_vec(&s).unwrap()).unwrap();
        let e = usage_error(
            &["forecast", "--from-monitor", old.to_str().unwrap(), "--out", tmp.path().join("x").to_str().unwrap()],
            &[],
        );
        assert!(e.contains("state.json") && e.contains("ensemble.shifts"), "{e}");
    }
}

#[test]
fn an_error_that_never_jumped_keeps_its_memory() {
    // D with 256 members: the direction error is a smooth field of the place and the shift test
    // finds nothing, so auto keeps the memory: the same bytes as no. (With 16 members the
    // ensemble collapses enough for one direction shift; the log is edited to D's.)
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m");
    monitor(&m, "D");
    let path = m.join("state.json");
    let mut state: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    state["ensemble"]["shifts"] = serde_json::json!([{ "channel": "ros", "t_min": 12.0, "jump": 0.4 }]);
    std::fs::write(&path, serde_json::to_vec(&state).unwrap()).unwrap();
    let (auto, e) = forecast(&m, &tmp.path().join("auto"), "auto");
    assert!(
        auto["wind_turns"]["reason"].as_str().unwrap().contains("direction error never jumped in its 60 min"),
        "{auto}"
    );
    assert!(e.contains("relax on --wind-memory-min through"), "{e}");
    forecast(&m, &tmp.path().join("no"), "no");
    assert_eq!(grid(&tmp.path().join("auto")), grid(&tmp.path().join("no")));
    // a direction shift away from every turn (a D loop's −7° at 19.4 min) is a drift, not
    // evidence: still the memory, the same bytes
    state["ensemble"]["shifts"] = serde_json::json!([{ "channel": "direction", "t_min": 19.4, "jump": -7.0 }]);
    std::fs::write(&path, serde_json::to_vec(&state).unwrap()).unwrap();
    let (drift, _) = forecast(&m, &tmp.path().join("drift"), "auto");
    assert!(
        drift["wind_turns"]["reason"].as_str().unwrap().contains("only away from the historical wind's turns"),
        "{drift}"
    );
    assert!(times(&drift["wind_turns"]["direction_forget_min"]).is_empty());
    assert_eq!(grid(&tmp.path().join("drift")), grid(&tmp.path().join("no")));
    // the log decides: told to forget, the same state forecasts otherwise
    forecast(&m, &tmp.path().join("yes"), "yes");
    assert_ne!(grid(&tmp.path().join("auto")), grid(&tmp.path().join("yes")));
}
