//! `firefront monitor` end to end: the files it writes, determinism across thread counts, and
//! bad flags.

mod common;

use common::command;
use std::path::Path;

fn run_monitor(out: &Path, threads: &str, extra: &[&str]) -> std::process::Output {
    let mut c = command();
    c.env("RAYON_NUM_THREADS", threads).args(["monitor", "--minutes", "25", "--seed", "7", "--out"]).arg(out);
    c.args(extra);
    c.output().expect("runs")
}

/// Every output file's bytes, except the wall time in summary.json.
fn contents(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let mut bytes = std::fs::read(&p).unwrap();
            if name == "summary.json" {
                let mut j: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                j.as_object_mut().unwrap().remove("wall_s");
                bytes = serde_json::to_vec(&j).unwrap();
            }
            (name, bytes)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn writes_every_file_and_is_deterministic_across_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let oa = run_monitor(&a, "1", &[]);
    assert!(oa.status.success(), "{}", String::from_utf8_lossy(&oa.stderr));
    let ob = run_monitor(&b, "2", &[]);
    assert!(ob.status.success());
    let stdout = String::from_utf8_lossy(&oa.stdout);
    assert!(stdout.contains("SWS") && stdout.contains("SWH") && stdout.contains("MWU"), "{stdout}");

    let ca = contents(&a);
    let cb = contents(&b);
    let names: Vec<&str> = ca.iter().map(|(n, _)| n.as_str()).collect();
    for f in [
        "metrics.csv",
        "summary.json",
        "perimeters.csv",
        "uavs.csv",
        "perimeters.geojson",
        "tracks.geojson",
        "fovs.geojson",
        "state.json",
        "snapshots.png",
        "replay.html",
        "sws_fused_ros_m_per_min.asc",
        "sws_fused_ros_m_per_min.prj",
        "sws_fused_wind_speed_m_per_s.asc",
        "sws_fused_wind_toward_deg.asc",
        "sws_fused_wind_toward_deg.prj",
    ] {
        assert!(names.contains(&f), "missing {f}: {names:?}");
    }
    assert_eq!(ca.len(), cb.len());
    for ((na, xa), (nb, xb)) in ca.iter().zip(&cb) {
        assert_eq!(na, nb);
        assert!(xa == xb, "{na} differs between RAYON_NUM_THREADS=1 and 2");
    }

    // metrics.csv: header and one row per minute
    let m = std::fs::read_to_string(a.join("metrics.csv")).unwrap();
    let mut lines = m.lines();
    assert!(lines.next().unwrap().starts_with("t_min,eps_sws_m,eps_swh_m,eps_mwu_m,true_perimeter_m"));
    assert_eq!(lines.count(), 25);
    let u = std::fs::read_to_string(a.join("uavs.csv")).unwrap();
    assert!(u.starts_with("t_min,uav,x_m,y_m,z_m,fov_side_m\n"));
    let p = std::fs::read_to_string(a.join("perimeters.csv")).unwrap();
    for role in [",true,", ",sws,", ",swh,", ",mwu,"] {
        assert!(p.contains(role), "perimeters.csv lacks {role}");
    }

    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    for k in ["E_sws_m", "E_swh_m", "E_mwu_m", "uavs", "historical", "seed", "wall_s"] {
        assert!(s.get(k).is_some(), "summary.json lacks {k}");
    }
    assert_eq!(s["uavs"], 3);
    assert_eq!(s["historical"], "A");
    assert_eq!(s["seed"], 7);

    // state.json: exactly the forecaster's format
    let st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(a.join("state.json")).unwrap()).unwrap();
    let mut keys: Vec<&str> = st.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        ["historical", "scenario_toml", "seed", "sws_fused_files", "sws_ring", "t_min", "true_ring", "uavs"]
    );
    assert_eq!(st["t_min"].as_f64(), Some(25.0));
    assert_eq!(st["seed"].as_u64(), Some(7));
    assert_eq!(st["historical"], "A");
    assert_eq!(st["uavs"].as_u64(), Some(3));
    let toml_text = st["scenario_toml"].as_str().unwrap();
    let back: firefront::scenario::Scenario = toml::from_str(toml_text).expect("scenario_toml parses");
    assert_eq!(back.seed, 7);
    for ring in ["sws_ring", "true_ring"] {
        let r = st[ring].as_array().unwrap();
        assert!(r.len() >= 3);
        assert!(r.iter().all(|p| p.as_array().map(|xy| xy.len() == 2).unwrap_or(false)));
    }
    let html = std::fs::read_to_string(a.join("replay.html")).unwrap();
    assert!(html.contains("<canvas") && !html.contains("src=\"http"));

    // SWS's fused fields: measured cells only (historical A is ×0.6 of the truth, so a measured
    // R is the truth's: larger than the historical), and a forecast on them
    let g = std::fs::read_to_string(a.join("sws_fused_ros_m_per_min.asc")).unwrap();
    let cells: Vec<f64> =
        g.lines().skip(6).flat_map(|l| l.split_whitespace().map(|v| v.parse::<f64>().unwrap())).collect();
    let measured = cells.iter().filter(|&&v| v != -9999.0).count();
    assert!(measured > 0 && measured < cells.len(), "{measured} of {}", cells.len());
    let p = |x: &Path| x.display().to_string();
    let (fs, fh) = (tmp.path().join("fs"), tmp.path().join("fh"));
    let args = ["forecast", "--from-monitor", &p(&a), "--members", "8", "--horizon-min", "4", "--backend", "cpu"];
    let (code, _, e) = common::firefront(&[&args[..], &["--fields", "sws", "--out", &p(&fs)]].concat());
    assert_eq!(code, 0, "{e}");
    let (code, _, e) = common::firefront(&[&args[..], &["--out", &p(&fh)]].concat());
    assert_eq!(code, 0, "{e}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fs.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(j["fields"], "sws");
    let area = |d: &Path| {
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("forecast.json")).unwrap()).unwrap();
        j["skill"]["p50_area_m2"].as_f64().unwrap()
    };
    assert!(area(&fs) > area(&fh), "the measured (true) R spreads faster than historical A's");
    // no fused grids in the directory, or no monitoring run: exit 2 naming --fields
    for f in ["sws_fused_ros_m_per_min.asc", "sws_fused_wind_speed_m_per_s.asc", "sws_fused_wind_toward_deg.asc"] {
        std::fs::remove_file(a.join(f)).unwrap();
    }
    let (code, _, e) =
        common::firefront(&[&args[..], &["--fields", "sws", "--out", &p(&tmp.path().join("x"))]].concat());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fields") && e.contains("sws_fused"), "{e}");
    let (code, _, e) =
        common::firefront(&["forecast", "--fields", "sws", "--members", "2", "--out", &p(&tmp.path().join("y"))]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fields") && e.contains("--from-monitor"), "{e}");
}

#[test]
fn circulate_planner_and_other_flags_run() {
    let tmp = tempfile::tempdir().unwrap();
    let o = run_monitor(tmp.path(), "1", &["--planner", "circulate", "--uavs", "2", "--historical", "C"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["planner"], "circulate");
    assert_eq!(s["historical"], "C");
    assert_eq!(s["uavs"], 2);
}

#[test]
fn bad_flags_exit_2_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("x");
    for (args, flag) in [
        (vec!["--uavs", "three"], "--uavs"),
        (vec!["--uavs", "1000"], "--uavs"),
        (vec!["--historical", "E"], "--historical"),
        (vec!["--planner", "zigzag"], "--planner"),
        (vec!["--minutes", "-5"], "--minutes"),
        (vec!["--minutes", "nan"], "--minutes"),
        (vec!["--seed", "-1"], "--seed"),
        (vec!["--scenario", "/nonexistent/scenario.toml"], "/nonexistent/scenario.toml"),
    ] {
        let o = command().arg("monitor").args(&args).arg("--out").arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: message should name {flag}: {err}");
    }
}

#[test]
fn ensemble_estimator_writes_swe_scores() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("e");
    let mut c = command();
    c.args(["monitor", "--minutes", "6", "--estimator", "ensemble", "--members", "16", "--backend", "cpu"]);
    c.args(["--planner", "uncertainty", "--out"]).arg(&out);
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let header: Vec<&str> = metrics.lines().next().unwrap().split(',').collect();
    for col in ["eps_swe_m", "spread_swe_m", "band_coverage_swe", "crps_front_swe_m"] {
        assert!(header.contains(&col), "{col} in {header:?}");
    }
    assert_eq!(metrics.lines().count(), 7);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in ["E_swe_m", "spread_skill_ratio", "band_coverage", "crps_front_m"] {
        assert!(s[key].is_number(), "{key}: {}", s[key]);
    }
    assert_eq!(s["estimator"], "ensemble");
    assert_eq!(s["planner"], "uncertainty");
    assert!(s["shortcuts"].is_u64(), "the steered planner says how often it cut across");
    assert_eq!(s["ensemble"]["members"], 16);
    assert!(s["ensemble"]["escapes"].is_u64(), "escaped members are counted: {}", s["ensemble"]);
    let perims = std::fs::read_to_string(out.join("perimeters.csv")).unwrap();
    assert!(perims.lines().any(|l| l.contains(",swe,")), "SWE snapshots in perimeters.csv");
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("state.json")).unwrap()).unwrap();
    assert!(state["swe_ring"].as_array().is_some_and(|r| r.len() >= 3));
}

/// The members' P10 and P90 fronts written to `perimeters.csv` are the band the calibration
/// counts: the share of the true perimeter's length between them, measured from the files with
/// a point-in-polygon test, is `metrics.csv`'s `band_coverage_swe` at each snapshot.
#[test]
fn the_band_in_the_files_is_the_band_the_coverage_counts() {
    use firefront::geometry::{area, contains_point};
    use firefront::math::{pt, Point};
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("band");
    let mut c = command();
    c.args(["monitor", "--minutes", "40", "--estimator", "ensemble", "--members", "48", "--backend", "cpu"]);
    c.args(["--historical", "D", "--uavs", "2", "--seed", "86401", "--out"]).arg(&out);
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut rings: std::collections::BTreeMap<(String, String), Vec<Point>> = Default::default();
    for line in std::fs::read_to_string(out.join("perimeters.csv")).unwrap().lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let p = pt(f[3].parse().unwrap(), f[4].parse().unwrap());
        rings.entry((f[0].to_string(), f[1].to_string())).or_default().push(p);
    }
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let header: Vec<&str> = metrics.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "band_coverage_swe").unwrap();
    let coverage_at = |t: &str| -> f64 {
        let row = metrics.lines().find(|l| l.split(',').next() == Some(t)).unwrap();
        row.split(',').nth(col).unwrap().parse().unwrap()
    };
    let times: Vec<String> = rings.keys().filter(|k| k.1 == "swe_p10").map(|k| k.0.clone()).collect();
    assert_eq!(times, ["10.0", "20.0", "30.0", "40.0"], "the band at every snapshot after the first estimate");
    let mut seen_partial = false;
    for t in &times {
        let ring = |role: &str| &rings[&(t.clone(), role.to_string())];
        let (truth, p10, p50, p90) = (ring("true"), ring("swe_p10"), ring("swe"), ring("swe_p90"));
        // named as forecast's burn-probability contours: P10 outer, P90 inner
        assert!(area(p90) < area(p50) && area(p50) < area(p10), "t {t}: P90 inside P50 inside P10");
        // the true perimeter's length between the two, at four points a segment
        let (mut inside, mut total) = (0.0, 0.0);
        for i in 0..truth.len() {
            let (a, b) = (truth[i], truth[(i + 1) % truth.len()]);
            for k in 0..4 {
                let q = a + (b - a) * ((k as f64 + 0.5) / 4.0);
                total += (b - a).norm() / 4.0;
                if contains_point(p10, q) && !contains_point(p90, q) {
                    inside += (b - a).norm() / 4.0;
                }
            }
        }
        let (from_files, reported) = (inside / total, coverage_at(t));
        seen_partial |= reported > 0.05 && reported < 0.95;
        assert!((from_files - reported).abs() < 0.05, "t {t}: {from_files:.3} from the files vs {reported:.3}");
    }
    assert!(seen_partial, "a case where the band holds part of the truth, not all or none");
}

#[test]
fn the_waypoint_form_of_the_uncertainty_planner_still_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("w");
    let mut c = command();
    c.args(["monitor", "--minutes", "6", "--estimator", "ensemble", "--members", "16", "--backend", "cpu"]);
    c.args(["--planner", "uncertainty-waypoints", "--out"]).arg(&out);
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["planner"], "uncertainty-waypoints");
    assert!(s["replans"].as_u64().is_some_and(|r| r >= 1), "Algorithm 1 replans: {}", s["replans"]);
    assert!(s.get("shortcuts").is_none());
}

#[test]
fn ensemble_flags_are_checked() {
    let tmp = tempfile::tempdir().unwrap();
    for (args, flag) in [
        (vec!["--members", "1"], "--members"),
        (vec!["--assimilate-every-s", "1"], "--assimilate-every-s"),
        (vec!["--rtps", "2"], "--rtps"),
        (vec!["--drift", "nan"], "--drift"),
        (vec!["--inflation-time-min", "-1"], "--inflation-time-min"),
        (vec!["--min-spread", "1.5"], "--min-spread"),
        (vec!["--escape-sigmas", "inf"], "--escape-sigmas"),
        (vec!["--escape-floor-m", "-3"], "--escape-floor-m"),
        (vec!["--front-update-localisation-m", "nan"], "--front-update-localisation-m"),
        (vec!["--front-update-localisation-m", "2e5"], "--front-update-localisation-m"),
        (vec!["--local-amplitude-window-min", "-1"], "--local-amplitude-window-min"),
        (vec!["--local-amplitude-window-min", "61"], "--local-amplitude-window-min"),
        (vec!["--shift-sigmas", "nan"], "--shift-sigmas"),
        (vec!["--shift-sigmas", "101"], "--shift-sigmas"),
        (vec!["--shift-window-min", "-0.5"], "--shift-window-min"),
        (vec!["--shift-window-min", "inf"], "--shift-window-min"),
        (vec!["--members", "65536", "--max-memory", "64M"], "--members"),
    ] {
        let mut c = command();
        c.args(["monitor", "--minutes", "2", "--estimator", "ensemble", "--out"]).arg(tmp.path().join("x"));
        c.args(&args);
        let o = c.output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(flag), "{}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn historical_d_runs_is_deterministic_and_forecast_reads_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, c) = (tmp.path().join("d1"), tmp.path().join("d2"), tmp.path().join("a"));
    let mon = |out: &Path, threads: &str, h: &str| {
        let mut cmd = command();
        cmd.env("RAYON_NUM_THREADS", threads).args(["monitor", "--minutes", "10", "--seed", "7", "--historical", h]);
        let o = cmd.arg("--out").arg(out).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let stdout = mon(&a, "1", "D");
    assert!(stdout.contains("historical D"), "{stdout}");
    mon(&b, "2", "d");
    mon(&c, "1", "A");
    let (ca, cb) = (contents(&a), contents(&b));
    for ((na, xa), (_, xb)) in ca.iter().zip(&cb) {
        assert!(xa == xb, "{na} differs between RAYON_NUM_THREADS=1 and 2");
    }
    let json = |d: &Path, f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join(f)).unwrap()).unwrap()
    };
    let s = json(&a, "summary.json");
    assert_eq!(s["historical"], "D");
    assert!(s["historical_factor"].is_null(), "{s}");
    assert_eq!(s["historical_d"]["log_std"], 0.3);
    assert_eq!(s["historical_d"]["length_m"], 2000.0);
    assert_eq!(s["historical_d"]["dir_std_deg"], 20.0);
    assert_eq!(s["historical_d"]["time_min"], 30.0);
    assert_eq!(json(&a, "state.json")["historical"], "D");
    // same seed, same truth, other historical fields: the same true fire, another SWH
    let sa = json(&c, "summary.json");
    assert_eq!(sa["historical_factor"], 0.6);
    assert!(sa.get("historical_d").is_none(), "{sa}");
    assert_eq!(s["final_true_area_m2"], sa["final_true_area_m2"]);
    assert_ne!(s["E_swh_m"], sa["E_swh_m"]);

    // forecast from the D run: its fields are D, drawn from the run's seed
    let fc = tmp.path().join("fc");
    let (m, o) = (a.display().to_string(), fc.display().to_string());
    let args = ["forecast", "--from-monitor", &m, "--members", "4", "--horizon-min", "2", "--backend", "cpu"];
    let (code, _, e) = common::firefront(&[&args[..], &["--out", &o]].concat());
    assert_eq!(code, 0, "{e}");
    let j = json(&fc, "forecast.json");
    assert_eq!((j["fields"].as_str(), j["seed"].as_u64()), (Some("D"), Some(7)));
    // and --fields D from the truth at 10 min
    let fc2 = tmp.path().join("fc2");
    let o2 = fc2.display().to_string();
    let (code, _, e) = common::firefront(&[
        "forecast",
        "--fields",
        "D",
        "--from-min",
        "10",
        "--members",
        "4",
        "--horizon-min",
        "2",
        "--backend",
        "cpu",
        "--out",
        &o2,
    ]);
    assert_eq!(code, 0, "{e}");
    assert_eq!(json(&fc2, "forecast.json")["fields"], "D");
    let (code, _, e) = common::firefront(&["forecast", "--fields", "E", "--horizon-min", "2", "--out", &o2]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fields") && e.contains("D"), "{e}");
}

#[test]
fn forecast_continues_from_the_assimilated_ensemble() {
    let tmp = tempfile::tempdir().unwrap();
    let (m, plain) = (tmp.path().join("m"), tmp.path().join("plain"));
    let p = |x: &Path| x.display().to_string();
    let (code, _, e) = common::firefront(&[
        "monitor",
        "--minutes",
        "6",
        "--estimator",
        "ensemble",
        "--members",
        "8",
        "--backend",
        "cpu",
        "--out",
        &p(&m),
    ]);
    assert_eq!(code, 0, "{e}");
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(m.join("state.json")).unwrap()).unwrap();
    assert_eq!(state["ensemble"]["members"].as_array().unwrap().len(), 8);
    // continue from the members (the default), or start afresh from SWS
    let fe = tmp.path().join("fe");
    let args = ["forecast", "--from-monitor", &p(&m), "--horizon-min", "3", "--backend", "cpu", "--cell-m", "50"];
    let (code, _, e) = common::firefront(&[&args[..], &["--out", &p(&fe)]].concat());
    assert_eq!(code, 0, "{e}");
    assert!(e.contains("assimilated ensemble (8 members"), "{e}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fe.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(j["members"], 8);
    assert_eq!(j["start"]["start"], "ensemble");
    // a continuation's R factors relax within about an hour (fresh members keep theirs)
    assert_eq!(j["parameter_memory_min"], serde_json::json!({ "ros_min": 60.0, "wind_min": 30.0 }));
    assert!(state["ensemble"]["prior"]["wind_dir_std_deg"].as_f64().unwrap() > 0.0, "the prior is written");
    // the wind offsets forget (default 30 min) unless told to keep them: the forecasts differ
    // (relaxed every 5 min of forecast: a 7-min horizon sees one)
    let (keep, forget) = (tmp.path().join("keep"), tmp.path().join("forget"));
    let long = ["forecast", "--from-monitor", &p(&m), "--horizon-min", "7", "--backend", "cpu"];
    let (code, _, e) = common::firefront(&[&long[..], &["--wind-memory-min", "inf", "--out", &p(&keep)]].concat());
    assert_eq!(code, 0, "{e}");
    let (code, _, e) = common::firefront(&[&long[..], &["--wind-memory-min", "1", "--out", &p(&forget)]].concat());
    assert_eq!(code, 0, "{e}");
    let k: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(keep.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(k["parameter_memory_min"]["wind_min"], serde_json::Value::Null);
    assert_ne!(
        std::fs::read(forget.join("arrival_p50_min.asc")).unwrap(),
        std::fs::read(keep.join("arrival_p50_min.asc")).unwrap()
    );
    for flag in ["--wind-memory-min", "--ros-memory-min"] {
        for bad in ["0", "-5", "nan"] {
            let (code, _, e) =
                common::firefront(&[&args[..], &[flag, bad, "--out", &p(&tmp.path().join("w"))]].concat());
            assert_eq!(code, 2, "{flag} {bad}: {e}");
            assert!(e.contains(flag), "{e}");
        }
    }
    let fs = tmp.path().join("fs");
    let (code, _, e) =
        common::firefront(&[&args[..], &["--start", "sws", "--members", "16", "--out", &p(&fs)]].concat());
    assert_eq!(code, 0, "{e}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fs.join("forecast.json")).unwrap()).unwrap();
    assert_eq!((j["members"].as_u64(), j["start"]["start"].as_str()), (Some(16), Some("sws")));
    // other fields than the ones the parameters correct are refused; so is --start ensemble
    // on a run without an ensemble, and a state whose parameters do not fit its lattice
    let (code, _, e) =
        common::firefront(&[&args[..], &["--fields", "truth", "--out", &p(&tmp.path().join("x"))]].concat());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fields"), "{e}");
    let (code, _, e) = common::firefront(&["monitor", "--minutes", "3", "--out", &p(&plain)]);
    assert_eq!(code, 0, "{e}");
    let (code, _, e) = common::firefront(&[
        "forecast",
        "--from-monitor",
        &p(&plain),
        "--start",
        "ensemble",
        "--out",
        &p(&tmp.path().join("y")),
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--start ensemble"), "{e}");
    let mut bad = state.clone();
    bad["ensemble"]["prior"]["correlation_m"] = serde_json::json!(-1.0);
    std::fs::write(m.join("state.json"), serde_json::to_string(&bad).unwrap()).unwrap();
    let (code, _, e) = common::firefront(&[&args[..], &["--out", &p(&tmp.path().join("z"))]].concat());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("ensemble.prior.correlation_m"), "{e}");
    let mut bad = state.clone();
    bad["ensemble"]["members"][3]["parameters"] = serde_json::json!([1.0, 2.0]);
    std::fs::write(m.join("state.json"), serde_json::to_string(&bad).unwrap()).unwrap();
    let (code, _, e) = common::firefront(&[&args[..], &["--out", &p(&tmp.path().join("z"))]].concat());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("ensemble.members"), "{e}");
    // parameters no learned state holds (found by a mutation fuzz: a lattice node's ln R of 1e19
    // overflowed the member's step and the overlay panicked on its NaN vertices), each named;
    // [3] is the first lattice node's ln L, 1 the speed offset, 2 the direction offset
    let nodes = (state["ensemble"]["lattice"]["nx"].as_u64().unwrap()
        * state["ensemble"]["lattice"]["ny"].as_u64().unwrap()) as usize;
    for (d, v, what) in [
        (3, 1e19, "a log factor"),
        (3, -20.5, "a log factor"),
        (1, 101.0, "a wind-speed offset"),
        (3 + nodes, 1e3, "an angle"),
    ] {
        let mut bad = state.clone();
        bad["ensemble"]["members"][5]["parameters"][d] = serde_json::json!(v);
        std::fs::write(m.join("state.json"), serde_json::to_string(&bad).unwrap()).unwrap();
        let (code, _, e) = common::firefront(&[&args[..], &["--out", &p(&tmp.path().join("z"))]].concat());
        assert_eq!(code, 2, "{d} {v}: {e}");
        assert!(e.contains(&format!("ensemble.members[5].parameters[{d}]")) && e.contains(what), "{e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    // at the bound it runs: R × e^40 overflows the member's f32 step, and the vertices it
    // cannot place are dropped, not handed to the overlay
    let mut edge = state.clone();
    for d in (0..1).chain(3..3 + nodes) {
        edge["ensemble"]["members"][5]["parameters"][d] = serde_json::json!(20.0);
    }
    std::fs::write(m.join("state.json"), serde_json::to_string(&edge).unwrap()).unwrap();
    let (code, _, e) = common::firefront(&[&args[..], &["--out", &p(&tmp.path().join("edge"))]].concat());
    assert_eq!(code, 0, "{e}");
}
