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

/// A state.json as `firefront monitor` writes it: a 24-vertex SWS ring of radius 300 m and a
/// true ring of 320 m around (10 km, 10 km), the built-in scenario (an empty TOML document).
fn state_json(t_min: f64, seed: u64, historical: &str) -> serde_json::Map<String, serde_json::Value> {
    let ring = |r: f64| -> Vec<[f64; 2]> {
        (0..24)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 24.0;
                [10_000.0 + r * a.cos(), 10_000.0 + r * a.sin()]
            })
            .collect()
    };
    serde_json::json!({
        "t_min": t_min, "seed": seed, "historical": historical, "uavs": 3,
        "scenario_toml": "", "sws_ring": ring(300.0), "true_ring": ring(320.0),
    })
    .as_object()
    .unwrap()
    .clone()
}

fn forecast_json(out: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap()
}

#[test]
fn forecast_from_monitor_reads_state_json() {
    let dir = tempfile::tempdir().unwrap();
    let mon = dir.path().join("mon");
    let out = dir.path().join("fc");
    let (m, o) = (mon.display().to_string(), out.display().to_string());
    let (code, _, e) = firefront(&["monitor", "--minutes", "10", "--seed", "3", "--historical", "B", "--out", &m]);
    assert_eq!(code, 0, "{e}");
    let fc = |extra: &[&str]| {
        let mut args = vec!["forecast", "--from-monitor", &m, "--members", "4", "--horizon-min", "2"];
        args.extend(["--backend", "cpu", "--out", &o]);
        args.extend(extra);
        firefront(&args)
    };
    let (code, _, e) = fc(&[]);
    assert_eq!(code, 0, "{e}");
    assert!(!e.contains("notice: no"), "state.json is there: {e}");
    let j = forecast_json(&out);
    assert_eq!((j["start_t_min"].as_f64(), j["seed"].as_u64(), j["fields"].as_str()), (Some(10.0), Some(3), Some("B")));
    // what the members start from is the state's: edit it and the forecast follows
    let state_path = mon.join("state.json");
    let mut st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&state_path).unwrap()).unwrap();
    st["t_min"] = serde_json::json!(9.5);
    st["seed"] = serde_json::json!(11);
    st["historical"] = serde_json::json!("C");
    std::fs::write(&state_path, st.to_string()).unwrap();
    let (code, _, e) = fc(&[]);
    assert_eq!(code, 0, "{e}");
    let j = forecast_json(&out);
    assert_eq!((j["start_t_min"].as_f64(), j["seed"].as_u64(), j["fields"].as_str()), (Some(9.5), Some(11), Some("C")));
    // the flags win over the state
    let (code, _, e) = fc(&["--seed", "5", "--fields", "A"]);
    assert_eq!(code, 0, "{e}");
    let j = forecast_json(&out);
    assert_eq!((j["seed"].as_u64(), j["fields"].as_str()), (Some(5), Some("A")));
    // an earlier --from-min takes that snapshot of perimeters.csv (every 10 min: 0 and 10)
    let (code, _, e) = fc(&["--from-min", "5"]);
    assert_eq!(code, 0, "{e}");
    assert_eq!(forecast_json(&out)["start_t_min"].as_f64(), Some(0.0));
    // the scenario is the state's: a domain too small for the rings is refused, naming the key
    st["scenario_toml"] = serde_json::json!("[domain]\nsize_m = 3000\n[ignition]\nx_m = 1000.0\ny_m = 1000.0\n");
    std::fs::write(&state_path, st.to_string()).unwrap();
    let (code, _, e) = fc(&[]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("state.json") && e.contains("sws_ring[0] x_m"), "{e}");
    // without state.json (an older run) perimeters.csv and summary.json are read, with a notice
    std::fs::remove_file(&state_path).unwrap();
    let (code, _, e) = fc(&[]);
    assert_eq!(code, 0, "{e}");
    assert!(e.contains("notice: no") && e.contains("state.json"), "{e}");
    assert_eq!(forecast_json(&out)["seed"].as_u64(), Some(3));
}

#[test]
fn bad_state_json_keys_exit_2_naming_the_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("fc").display().to_string();
    let good = state_json(20.0, 4, "B");
    let run = |name: &str, text: String| {
        let mon = dir.path().join(name);
        std::fs::create_dir_all(&mon).unwrap();
        std::fs::write(mon.join("state.json"), text).unwrap();
        let m = mon.display().to_string();
        firefront(&[
            "forecast",
            "--from-monitor",
            &m,
            "--members",
            "4",
            "--horizon-min",
            "2",
            "--backend",
            "cpu",
            "--out",
            &o,
        ])
    };
    // the good one runs, from the state's time and seed
    let (code, _, e) = run("good", serde_json::Value::Object(good.clone()).to_string());
    assert_eq!(code, 0, "{e}");
    let j = forecast_json(&dir.path().join("fc"));
    assert_eq!((j["start_t_min"].as_f64(), j["seed"].as_u64(), j["fields"].as_str()), (Some(20.0), Some(4), Some("B")));
    let mut cases: Vec<(String, serde_json::Value)> = Vec::new();
    for key in good.keys() {
        let mut m = good.clone();
        m.remove(key);
        cases.push((key.clone(), serde_json::Value::Object(m)));
    }
    let j = |s: &str| -> serde_json::Value { serde_json::from_str(s).unwrap() };
    for (key, bad) in [
        ("t_min", j(r#""20""#)),
        ("t_min", j("-1")),
        ("t_min", j("1e300")),
        ("t_min", j("null")),
        ("seed", j("-5")),
        ("seed", j(r#""12""#)),
        ("seed", j("2.5")),
        ("seed", j("18446744073709551616")),
        ("historical", j(r#""Z""#)),
        ("historical", j("1")),
        ("uavs", j("65")),
        ("uavs", j("-1")),
        ("uavs", j(r#""3""#)),
        ("scenario_toml", j("{}")),
        ("scenario_toml", j(r#""[domain]\nsize_m = 1e20\n""#)),
        ("scenario_toml", j(r#""nonsense = [""#)),
        ("sws_ring", j("[[10000, 10000], [10010, 10000]]")),
        ("sws_ring", j(r#""ring""#)),
        ("sws_ring", j(r#"[[10000, 10000], [10010, 10000], [10000, "x"]]"#)),
        ("sws_ring", j("[[10000, 10000], [10010, 10000], [10000, 1e300]]")),
        ("true_ring", j("[[10000, 10000], [10010, 10000], [-1e9, 10010]]")),
        ("true_ring", j("[[10000, 10000], [10010, 10000], [10000]]")),
        ("true_ring", j("[]")),
    ] {
        let mut m = good.clone();
        m.insert(key.to_string(), bad);
        cases.push((key.to_string(), serde_json::Value::Object(m)));
    }
    cases.push(("JSON".into(), serde_json::Value::String("not an object".into())));
    for (i, (key, doc)) in cases.into_iter().enumerate() {
        let text = doc.to_string();
        let (code, _, e) = run(&format!("bad{i}"), text.clone());
        assert_eq!(code, 2, "{key}: {text}\n{e}");
        assert!(e.contains(&format!("bad{i}/state.json")), "{key}: the file: {e}");
        assert!(e.contains(&key) || key == "JSON", "{key}: the key: {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
    // and not JSON at all
    let (code, _, e) = run("torn", r#"{"t_min": 20, "se"#.into());
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("torn/state.json") && e.contains("JSON"), "{e}");
}

#[test]
fn members_that_outgrow_the_memory_budget_stop_with_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let paper = common::run(&["scenario", "paper"], &[]);
    let text = String::from_utf8_lossy(&paper.stdout).replace("omega_m = 50.0", "omega_m = 1.0");
    let toml = dir.path().join("fine.toml");
    std::fs::write(&toml, text).unwrap();
    let out = dir.path().join("f");
    let o = common::run(
        &[
            "forecast",
            "--scenario",
            toml.to_str().unwrap(),
            "--members",
            "16",
            "--backend",
            "cpu",
            "--max-memory",
            "3M",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("members' perimeters grew") && e.contains("memory budget"), "{e}");
}

/// `forecast --assets` with a small fast run; returns (exit code, stdout, stderr).
fn forecast_with_assets(
    assets: &std::path::Path,
    out: &std::path::Path,
    env: &[(&str, &str)],
) -> (i32, String, String) {
    let (a, o) = (assets.display().to_string(), out.display().to_string());
    let args = [
        "forecast",
        "--members",
        "12",
        "--horizon-min",
        "5",
        "--from-min",
        "10",
        "--backend",
        "cpu",
        "--assets",
        &a,
        "--out",
        &o,
    ];
    let r = common::run(&args, env);
    let stderr = String::from_utf8_lossy(&r.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (r.status.code().unwrap_or(-1), String::from_utf8_lossy(&r.stdout).into_owned(), stderr)
}

#[test]
fn forecast_assets_at_the_ignition_and_far_away() {
    use firefront::math::pt;
    let s = firefront::scenario::Scenario::paper();
    let (ix, iy) = (s.ignition.x_m, s.ignition.y_m);
    let ll = |x: f64, y: f64| {
        let [lon, lat] = s.georef.to_lon_lat(pt(x, y));
        format!("[{lon},{lat}]")
    };
    let far = ll(-50_000.0, -50_000.0);
    // a road through the fire whose vertices are all 3 km away from it, and a parcel holding it
    let road = format!("[{},{}]", ll(ix - 3000.0, iy + 1.0), ll(ix + 3000.0, iy - 1.0));
    let parcel = format!(
        "[[{},{},{},{},{}]]",
        ll(ix - 5000.0, iy - 5000.0),
        ll(ix + 5000.0, iy - 5000.0),
        ll(ix + 5000.0, iy + 5000.0),
        ll(ix - 5000.0, iy + 5000.0),
        ll(ix - 5000.0, iy - 5000.0)
    );
    let gj = format!(
        r#"{{"type":"FeatureCollection","features":[
          {{"type":"Feature","properties":{{"name":"camp"}},"geometry":{{"type":"Point","coordinates":{}}}}},
          {{"type":"Feature","properties":{{"name":"far"}},"geometry":{{"type":"Point","coordinates":{far}}}}},
          {{"type":"Feature","properties":{{}},"geometry":{{"type":"LineString","coordinates":{road}}}}},
          {{"type":"Feature","properties":{{"name":"parcel"}},"geometry":{{"type":"Polygon","coordinates":{parcel}}}}}
        ]}}"#,
        ll(ix, iy)
    );
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("assets.geojson");
    std::fs::write(&file, gj).unwrap();
    let out = dir.path().join("fc");
    let (code, stdout, stderr) = forecast_with_assets(&file, &out, &[]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("--assets") && stderr.contains("`far` lies outside the domain"), "{stderr}");
    assert!(stdout.contains("asset `camp` (point): reached by 12/12 members"), "{stdout}");
    assert!(stdout.contains("asset `far` (point): reached by 0/12 members"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap();
    let a = json["assets"].as_array().expect("an assets list");
    assert_eq!(a.len(), 4);
    let names: Vec<&str> = a.iter().map(|x| x["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["camp", "far", "asset 3", "parcel"]);
    let kinds: Vec<&str> = a.iter().map(|x| x["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["point", "point", "line", "polygon"]);
    // inside the start ring (the true fire at 10 min): every member and the truth at the start
    for x in [&a[0], &a[2], &a[3]] {
        assert_eq!(x["probability"], 1.0, "{x}");
        for k in ["arrival_p10_min", "arrival_p50_min", "arrival_p90_min", "true_arrival_min"] {
            assert_eq!(x[k], 10.0, "{k}: {x}");
        }
    }
    assert_eq!(a[1]["probability"], 0.0);
    for k in ["arrival_p10_min", "arrival_p50_min", "arrival_p90_min", "true_arrival_min"] {
        assert!(a[1][k].is_null(), "{k}: {}", a[1]);
    }
    // no --assets: no `assets` key
    let (code, _, stderr) = firefront(&[
        "forecast",
        "--members",
        "4",
        "--horizon-min",
        "2",
        "--backend",
        "cpu",
        "--out",
        &dir.path().join("plain").display().to_string(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let plain: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("plain/forecast.json")).unwrap()).unwrap();
    assert!(plain.get("assets").is_none());
    // same seed, one thread: the same assets
    let out2 = dir.path().join("fc2");
    let (code, stdout2, stderr) = forecast_with_assets(&file, &out2, &[("RAYON_NUM_THREADS", "1")]);
    assert_eq!(code, 0, "{stderr}");
    let json2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out2.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(json["assets"], json2["assets"]);
    let lines = |s: &str| s.lines().filter(|l| l.starts_with("asset ")).map(String::from).collect::<Vec<_>>();
    assert_eq!(lines(&stdout), lines(&stdout2));
}

#[test]
fn forecast_refuses_bad_asset_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fc");
    let point = r#"{"type":"Feature","geometry":{"type":"Point","coordinates":[33.1,35.1]}}"#;
    for (name, text, want) in [
        ("missing.geojson", None, "cannot read"),
        ("text.geojson", Some("hello"), "not JSON"),
        ("feature.geojson", Some(point), "expected a GeoJSON FeatureCollection"),
        ("empty.geojson", Some(r#"{"type":"FeatureCollection","features":[]}"#), "has no features"),
        (
            "collection.geojson",
            Some(
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"GeometryCollection","geometries":[]}}]}"#,
            ),
            "is not supported for an asset",
        ),
        (
            "lon.geojson",
            Some(
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"Point","coordinates":[500,35]}}]}"#,
            ),
            "is no WGS84 longitude, latitude",
        ),
        (
            "inf.geojson",
            Some(
                r#"{"type":"FeatureCollection","features":[{"type":"Feature","geometry":{"type":"LineString","coordinates":[[33,35],[1e999,35]]}}]}"#,
            ),
            "not JSON",
        ),
    ] {
        let file = dir.path().join(name);
        if let Some(t) = text {
            std::fs::write(&file, t).unwrap();
        }
        let (code, _, stderr) = forecast_with_assets(&file, &out, &[]);
        assert_eq!(code, 2, "{name}: {stderr}");
        assert!(stderr.contains("--assets") && stderr.contains(name) && stderr.contains(want), "{name}: {stderr}");
    }
    // refused before anything is written
    assert!(!out.join("forecast.json").exists());
}

/// The true perimeter at `t_min` as an `--observe` file, taken from a forecast's own
/// `perimeters_probability.geojson` (its `true` feature, WGS84).
fn observed_truth(dir: &std::path::Path, t_min: f64) -> std::path::PathBuf {
    let out = dir.join(format!("truth-{t_min}"));
    let o = out.display().to_string();
    let h = format!("{}", t_min - 30.0);
    let (code, _, e) = firefront(&[
        "forecast",
        "--from-min",
        "30",
        "--horizon-min",
        &h,
        "--members",
        "2",
        "--backend",
        "cpu",
        "--out",
        &o,
    ]);
    assert_eq!(code, 0, "{e}");
    let fc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perimeters_probability.geojson")).unwrap()).unwrap();
    let mut truth =
        fc["features"].as_array().unwrap().iter().find(|f| f["properties"]["name"] == "true").unwrap().clone();
    truth["properties"] = serde_json::json!({ "t_min": t_min });
    let path = dir.join(format!("observed-{t_min}.geojson"));
    std::fs::write(&path, serde_json::json!({ "type": "FeatureCollection", "features": [truth] }).to_string()).unwrap();
    path
}

#[test]
fn observed_perimeters_are_assimilated() {
    // historical A is 0.6× the truth: a forecast on it falls behind; one look at the true
    // perimeter at 40 min teaches the members R ×≈1/0.6 and puts their fronts on it
    let dir = tempfile::tempdir().unwrap();
    let obs = observed_truth(dir.path(), 40.0);
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let args = ["forecast", "--from-min", "30", "--horizon-min", "30", "--fields", "A", "--members", "32"];
        let (code, stdout, e) = firefront(&[&args[..], &["--backend", "cpu", "--out", &o], extra].concat());
        assert_eq!(code, 0, "{e}");
        (forecast_json(&out), stdout, e)
    };
    let (plain, _, _) = run("plain", &[]);
    let obs_s = obs.display().to_string();
    let (seen, stdout, e) = run("seen", &["--observe", &obs_s]);
    assert!(e.contains("drawn from the assimilation's parameter prior"), "{e}");
    assert!(stdout.contains("observed perimeter at t = 40 min"), "{stdout}");
    let a = &seen["observations"]["analyses"][0];
    assert_eq!(a["kind"], "perimeter");
    assert!(a["probes"].as_u64().unwrap() >= 5, "{a}");
    let f = a["mean_ros_factor"].as_f64().unwrap();
    assert!((1.3..2.1).contains(&f), "learned R factor {f} (the truth is 1/0.6 ≈ 1.67 × A)");
    let crps = |j: &serde_json::Value| j["skill"]["crps_arrival_min"].as_f64().unwrap();
    assert!(crps(&seen) < 0.6 * crps(&plain), "CRPS {} with the observation vs {} without", crps(&seen), crps(&plain));
    assert!(plain.get("observations").is_none_or(|v| v.is_null()));
    // the same observation again: the same forecast, byte for byte
    let (again, _, _) = run("again", &["--observe", &obs_s]);
    assert_eq!(
        std::fs::read(dir.path().join("seen/arrival_p50_min.asc")).unwrap(),
        std::fs::read(dir.path().join("again/arrival_p50_min.asc")).unwrap()
    );
    assert_eq!(again["observations"], seen["observations"]);
    // an observation outside the forecast's window is said and skipped
    let late = observed_truth(dir.path(), 70.0);
    let (j, _, e) = run("late", &["--observe", &late.display().to_string()]);
    assert!(e.contains("outside the forecast"), "{e}");
    assert!(j.get("observations").is_none_or(|v| v.is_null()));
    // bad files: exit 2 naming --observe
    let bad = dir.path().join("bad.geojson");
    for text in [
        "not json",
        r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"Point","coordinates":[33,35]}}]}"#,
    ] {
        std::fs::write(&bad, text).unwrap();
        let (code, _, e) = firefront(&[
            "forecast",
            "--observe",
            &bad.display().to_string(),
            "--members",
            "2",
            "--out",
            &dir.path().join("x").display().to_string(),
        ]);
        assert_eq!(code, 2, "{e}");
        assert!(e.contains("--observe") && e.contains("bad.geojson"), "{e}");
    }
    let (code, _, e) = firefront(&["forecast", "--observe", "/nonexistent/o.geojson", "--members", "2"]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--observe"), "{e}");
}

/// Hotspots on the true perimeter at 40 min (a satellite's detections along the fire's edge)
/// where the members on historical A (0.6× the truth) fall short: they learn a larger R and
/// their fronts grow to the detections, so the forecast does better than without; and a
/// MultiPolygon perimeter with a second, separate fire is taken, the fronts following the main
/// fire (the other counted).
#[test]
fn hotspots_grow_the_fronts_and_multipolygons_are_perimeters() {
    let dir = tempfile::tempdir().unwrap();
    let truth_path = observed_truth(dir.path(), 40.0);
    let truth: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&truth_path).unwrap()).unwrap();
    let geom = &truth["features"][0]["geometry"];
    let outer: Vec<serde_json::Value> = match geom["type"].as_str() {
        Some("Polygon") => geom["coordinates"][0].as_array().unwrap().clone(),
        Some("MultiPolygon") => geom["coordinates"][0][0].as_array().unwrap().clone(),
        t => panic!("{t:?}"),
    };
    let step = (outer.len() / 12).max(1);
    let hot: Vec<serde_json::Value> = outer.iter().step_by(step).cloned().collect();
    let hot_path = dir.path().join("hot.geojson");
    let doc = serde_json::json!({"type": "FeatureCollection", "features": [{"type": "Feature",
        "properties": {"t_min": 40.0}, "geometry": {"type": "MultiPoint", "coordinates": hot}}]});
    std::fs::write(&hot_path, doc.to_string()).unwrap();
    // the same perimeter as a MultiPolygon beside a small separate fire 0.02° east
    let ring0 = outer.clone();
    let (lon, lat) = (ring0[0][0].as_f64().unwrap() + 0.02, ring0[0][1].as_f64().unwrap());
    let d = 0.001;
    let spot = serde_json::json!([[lon, lat], [lon + d, lat], [lon + d, lat + d], [lon, lat + d], [lon, lat]]);
    let multi_path = dir.path().join("multi.geojson");
    let doc = serde_json::json!({"type": "FeatureCollection", "features": [{"type": "Feature",
        "properties": {"t_min": 40.0}, "geometry": {"type": "MultiPolygon", "coordinates": [[ring0], [spot]]}}]});
    std::fs::write(&multi_path, doc.to_string()).unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let args = ["forecast", "--from-min", "30", "--horizon-min", "30", "--fields", "A", "--members", "32"];
        let (code, _, e) = firefront(&[&args[..], &["--backend", "cpu", "--out", &o], extra].concat());
        assert_eq!(code, 0, "{e}");
        forecast_json(&out)
    };
    let crps = |j: &serde_json::Value| j["skill"]["crps_arrival_min"].as_f64().unwrap();
    let plain = run("plain", &[]);
    let seen = run("hot", &["--observe", hot_path.to_str().unwrap()]);
    eprintln!("CRPS of arrival: {:.2} min without, {:.2} min with the hotspots", crps(&plain), crps(&seen));
    let a = &seen["observations"]["analyses"][0];
    assert_eq!(a["kind"], "hotspots");
    assert!(a["fronts_grown"].as_u64().unwrap() > 32, "{a}");
    assert!(a["mean_ros_factor"].as_f64().unwrap() > 1.1, "{a}");
    assert!(crps(&seen) < 0.8 * crps(&plain), "CRPS {} with hotspots vs {} without", crps(&seen), crps(&plain));
    let multi = run("multi", &["--observe", multi_path.to_str().unwrap()]);
    let a = &multi["observations"]["analyses"][0];
    assert_eq!(
        (a["kind"].as_str(), a["fires"].as_u64(), a["fires_not_followed"].as_u64()),
        (Some("perimeter"), Some(2), Some(0)),
        "{a}"
    );
    let f = a["mean_ros_factor"].as_f64().unwrap();
    assert!((1.3..2.1).contains(&f), "learned R factor {f}");
    // every member carries the separate fire on from 40 min: the P50 has two polygons where the
    // forecast without the observation has one
    let polygons = |name: &str| {
        let text = std::fs::read_to_string(dir.path().join(name).join("perimeters_probability.csv")).unwrap();
        let set: std::collections::BTreeSet<String> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|c| c[1] == "P50")
            .map(|c| c[2].to_string())
            .collect();
        set.len()
    };
    eprintln!("P50 polygons: {} without the observation, {} with the two fires", polygons("plain"), polygons("multi"));
    assert_eq!((polygons("plain"), polygons("multi")), (1, 2));
}
