//! `firefront forecast` and `firefront bench` from the outside: the files they write, what is
//! in them, and exit code 2 with a message naming the flag for bad input.

mod common;

use common::firefront;

#[test]
fn forecast_writes_grids_perimeters_and_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fc");
    let o = out.display().to_string();
    let (code, stdout, stderr) = firefront(&[
        "forecast",
        "--members",
        "12",
        "--horizon-min",
        "5",
        "--from-min",
        "10",
        "--backend",
        "cpu",
        "--out",
        &o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("skill:"), "{stdout}");
    for f in [
        "burn_probability.asc",
        "burn_probability.png",
        "arrival_p10_min.asc",
        "arrival_p50_min.asc",
        "arrival_p90_min.asc",
        "true_arrival_min.asc",
        "perimeters_probability.csv",
        "perimeters_probability.geojson",
        "forecast.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    // the grid reads back as an ESRI grid with probabilities in [0, 1]
    let asc = firefront::field::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
    assert_eq!(asc.cellsize_m, 50.0);
    assert!(asc.values.iter().all(|&v| (0.0..=1.0).contains(&v)));
    assert!(asc.values.contains(&1.0));
    // arrival quantiles lie in the forecast window, or are NODATA
    let a50 = firefront::field::Raster::read_esri_ascii(&out.join("arrival_p50_min.asc")).unwrap();
    assert!(a50.values.iter().all(|&v| v == -9999.0 || (10.0..=15.0 + 1e-6).contains(&v)));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(json["backend"], "cpu");
    assert_eq!(json["members"], 12);
    assert_eq!(json["steps"], 60);
    for k in ["gpu_kernel", "cpu_kernel", "transfers", "cpu_topology", "wall"] {
        assert!(json["timings_s"][k].is_number(), "timings_s.{k}");
    }
    let skill = &json["skill"];
    for k in ["brier", "sorensen_p50", "crps_arrival_min"] {
        assert!(skill[k].as_f64().is_some_and(|v| v.is_finite() && v >= 0.0), "skill.{k}");
    }
    assert_eq!(skill["reliability"].as_array().unwrap().len(), 10);
    let csv = std::fs::read_to_string(out.join("perimeters_probability.csv")).unwrap();
    assert!(csv.starts_with("level,name,polygon,ring,vertex,x_m,y_m\n"));
    for name in ["P10", "P50", "P90"] {
        assert!(csv.contains(&format!(",{name},")), "no {name} perimeter");
    }
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perimeters_probability.geojson")).unwrap()).unwrap();
    assert_eq!(gj["type"], "FeatureCollection");

    // same seed ⇒ byte-identical outputs, whatever RAYON_NUM_THREADS
    let out2 = dir.path().join("fc2");
    let o2 = out2.display().to_string();
    let status = common::run(
        &["forecast", "--members", "12", "--horizon-min", "5", "--from-min", "10", "--backend", "cpu", "--out", &o2],
        &[("RAYON_NUM_THREADS", "1")],
    );
    assert!(status.status.success());
    for f in
        ["burn_probability.asc", "arrival_p50_min.asc", "perimeters_probability.csv", "perimeters_probability.geojson"]
    {
        assert_eq!(std::fs::read(out.join(f)).unwrap(), std::fs::read(out2.join(f)).unwrap(), "{f} differs");
    }
}

#[test]
fn forecast_from_a_monitoring_run() {
    // a monitoring run's directory: perimeters.csv with `true` and `sws` rings, summary.json
    let dir = tempfile::tempdir().unwrap();
    let mon = dir.path().join("mon");
    std::fs::create_dir_all(&mon).unwrap();
    let mut csv = String::from("t_min,role,vertex,x_m,y_m\n");
    for (t, role, r) in [(10.0, "true", 400.0), (10.0, "sws", 380.0), (20.0, "true", 700.0), (20.0, "sws", 650.0)] {
        for k in 0..40 {
            let a = std::f64::consts::TAU * k as f64 / 40.0;
            csv.push_str(&format!("{t},{role},{k},{},{}\n", 10_000.0 + r * a.cos(), 10_000.0 + r * a.sin()));
        }
    }
    std::fs::write(mon.join("perimeters.csv"), csv).unwrap();
    std::fs::write(mon.join("summary.json"), r#"{"seed": 4, "historical": "B"}"#).unwrap();
    let out = dir.path().join("fc");
    let (m, o) = (mon.display().to_string(), out.display().to_string());
    let (code, _, stderr) = firefront(&[
        "forecast",
        "--from-monitor",
        &m,
        "--members",
        "8",
        "--horizon-min",
        "3",
        "--backend",
        "cpu",
        "--out",
        &o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(json["start_t_min"], 20.0);
    assert_eq!(json["fields"], "B");
    assert_eq!(json["seed"], 4);
    assert_eq!(json["start"]["kind"], "monitor");
    // --from-min picks the SWS snapshot at or before it
    let (code, _, stderr) = firefront(&[
        "forecast",
        "--from-monitor",
        &m,
        "--from-min",
        "15",
        "--members",
        "4",
        "--horizon-min",
        "2",
        "--backend",
        "cpu",
        "--out",
        &o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(json["start_t_min"], 10.0);
    // no snapshot early enough, a missing directory, a broken file
    let (code, _, e) = firefront(&["forecast", "--from-monitor", &m, "--from-min", "5", "--out", &o]);
    assert_eq!(code, 2);
    assert!(e.contains("--from-min"), "{e}");
    let missing = dir.path().join("nope").display().to_string();
    let (code, _, e) = firefront(&["forecast", "--from-monitor", &missing, "--out", &o]);
    assert_eq!(code, 2);
    assert!(e.contains("perimeters.csv"), "{e}");
    std::fs::write(mon.join("perimeters.csv"), "t_min,role,vertex,x_m,y_m\n10,sws,0,abc,1\n").unwrap();
    let (code, _, e) = firefront(&["forecast", "--from-monitor", &m, "--out", &o]);
    assert_eq!(code, 2);
    assert!(e.contains("line 2") && e.contains("x_m"), "{e}");
}

#[test]
fn bad_flags_exit_2_and_name_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("x").display().to_string();
    for (args, flag) in [
        (vec!["forecast", "--members", "0"], "--members"),
        (vec!["forecast", "--horizon-min", "-5"], "--horizon-min"),
        (vec!["forecast", "--horizon-min", "nan"], "--horizon-min"),
        (vec!["forecast", "--backend", "tpu"], "--backend"),
        (vec!["forecast", "--fields", "Z", "--horizon-min", "1", "--members", "2"], "--fields"),
        (vec!["forecast", "--cell-m", "0"], "--cell-m"),
        (vec!["forecast", "--cell-m", "1"], "--cell-m"),
        (vec!["forecast", "--from-min", "-1"], "--from-min"),
        (vec!["forecast", "--horizon-min", "1e9"], "--horizon-min"),
        (vec!["forecast", "--members", "60000", "--cell-m", "20"], "--members"),
        (vec!["forecast", "--ros-log-std", "-0.1"], "--ros-log-std"),
        (vec!["forecast", "--noise-length-m", "0"], "--noise-length-m"),
        (vec!["bench", "--modes", "tpu"], "--modes"),
        (vec!["bench", "--members", "0"], "--members"),
        (vec!["bench", "--steps", "0"], "--steps"),
        (vec!["bench", "--members", "65536", "--vertices", "100000"], "--members/--vertices"),
    ] {
        let mut a = args.clone();
        a.extend(["--out", &o]);
        let a: Vec<&str> = if args[0] == "bench" { args.clone() } else { a };
        let (code, _, e) = firefront(&a);
        assert_eq!(code, 2, "{a:?}: {e}");
        assert!(e.contains(flag), "{a:?}: message should name {flag}: {e}");
    }
}

#[test]
fn bench_prints_json_rows() {
    let (code, stdout, stderr) = firefront(&[
        "bench",
        "--members",
        "2,4",
        "--vertices",
        "64",
        "--steps",
        "1",
        "--modes",
        "cpu-1,cpu-all",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[0]["mode"], "cpu-1");
    assert_eq!(rows[0]["threads"], 1);
    assert!(rows.iter().all(|r| r["e2e_mvs_per_s"].as_f64().unwrap() > 0.0));
}

#[test]
fn gpu_request_without_an_adapter_fails_cleanly_and_auto_falls_back() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("x").display().to_string();
    let run = |backend: &str| {
        common::command()
            .args(["forecast", "--backend", backend, "--members", "2", "--horizon-min", "1", "--out", &o])
            .env("WGPU_BACKEND", "vulkan")
            .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
            .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
            .output()
            .unwrap()
    };
    let g = run("gpu");
    let e = String::from_utf8_lossy(&g.stderr);
    assert_eq!(g.status.code(), Some(2), "{e}");
    assert!(e.contains("--backend gpu") && e.contains("no usable GPU adapter"), "{e}");
    let a = run("auto");
    let e = String::from_utf8_lossy(&a.stderr);
    assert!(a.status.success(), "{e}");
    assert!(e.contains("backend auto: using the CPU"), "{e}");
}
