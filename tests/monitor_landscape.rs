//! `firefront monitor --landscape`: the loop on the demo landscape end to end — its files in
//! the landscape's CRS, the same bytes for any thread count, what the estimates do, and the
//! flags it refuses.

mod common;

use common::command;
use std::path::Path;

/// The demo landscape's extent in its CRS (EPSG:5070), m.
const X0: f64 = -2_100_000.0;
const Y0: f64 = 2_040_000.0;
const SIDE: f64 = 6000.0;

fn run(out: &Path, threads: &str, extra: &[&str]) -> std::process::Output {
    let mut c = command();
    c.env("RAYON_NUM_THREADS", threads)
        .args(["monitor", "--landscape", "demo", "--minutes", "30", "--uavs", "2", "--seed", "5", "--out"])
        .arg(out)
        .args(extra);
    c.output().expect("runs")
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_loop_runs_on_the_landscape_in_its_crs_and_the_same_for_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let flags = ["--estimator", "ensemble", "--members", "24", "--planner", "uncertainty", "--backend", "cpu"];
    for (dir, threads) in [(&a, "1"), (&b, "2")] {
        let o = run(dir, threads, &flags);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    for name in ["metrics.csv", "perimeters.csv", "uavs.csv", "state.json", "perimeters.geojson"] {
        assert_eq!(std::fs::read(a.join(name)).unwrap(), std::fs::read(b.join(name)).unwrap(), "{name}");
    }
    // every position in the landscape's CRS, on the landscape
    let perims = std::fs::read_to_string(a.join("perimeters.csv")).unwrap();
    let head: Vec<&str> = perims.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|c| *c == name).unwrap();
    let (ix, iy, ir) = (col("x_m"), col("y_m"), col("role"));
    let mut roles = std::collections::BTreeSet::new();
    for line in perims.lines().skip(1) {
        let cols: Vec<&str> = line.split(',').collect();
        let (x, y): (f64, f64) = (cols[ix].parse().unwrap(), cols[iy].parse().unwrap());
        assert!((X0..=X0 + SIDE).contains(&x) && (Y0..=Y0 + SIDE).contains(&y), "{line}");
        roles.insert(cols[ir].to_string());
    }
    assert!(["true", "sws", "swh", "mwu", "swe"].iter().all(|r| roles.contains(*r)), "{roles:?}");
    let s = summary(&a);
    assert_eq!(s["landscape"]["crs"].as_str().unwrap(), "EPSG:5070 (NAD83 / Conus Albers)");
    assert_eq!(s["landscape"]["frame_origin_m"], serde_json::json!([X0, Y0]));
    assert_eq!(s["landscape"]["historical_wind"]["speed_factor"], 0.6);
    for key in ["E_sws_m", "E_swh_m", "E_mwu_m", "E_swe_m", "spread_skill_ratio", "band_coverage"] {
        assert!(s[key].as_f64().is_some_and(f64::is_finite), "{key}: {}", s[key]);
    }
    // the UAVs fly from their depot, 1.5 km north-east of the demo's ignition
    let uavs = std::fs::read_to_string(a.join("uavs.csv")).unwrap();
    let first: Vec<f64> = uavs.lines().nth(1).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!((first[2], first[3]), (X0 + 2700.0 + 1500.0, Y0 + 1800.0 + 1500.0));
    // GeoJSON in WGS84: the demo lies in the western United States
    let g: serde_json::Value = serde_json::from_slice(&std::fs::read(a.join("perimeters.geojson")).unwrap()).unwrap();
    let p = &g["features"][0]["geometry"]["coordinates"][0][0];
    let (lon, lat) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    assert!((-125.0..-100.0).contains(&lon) && (30.0..50.0).contains(&lat), "{lon}, {lat}");
    // the state says it is a landscape's
    let st: serde_json::Value = serde_json::from_slice(&std::fs::read(a.join("state.json")).unwrap()).unwrap();
    assert_eq!(st["landscape"]["source"], "demo");
    assert_eq!(st["landscape"]["source_path"], "demo");
}

/// `forecast --from-monitor DIR --horizon-min H` into `out` on the CPU: the area of its truth at
/// the horizon, m².
fn continued_truth_area(dir: &Path, horizon_min: &str, out: &Path) -> f64 {
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(dir)
        .args(["--horizon-min", horizon_min, "--backend", "cpu", "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    ring_area(&std::fs::read_to_string(out.join("perimeters_probability.csv")).unwrap(), "name", "true", None).0
}

/// `forecast --from-monitor DIR` refused: exit 2; its message.
fn refused_continuation(dir: &Path, horizon_min: &str, out: &Path) -> String {
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(dir)
        .args(["--horizon-min", horizon_min, "--out"])
        .arg(out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{err}");
    err
}

/// (area, vertices) of the ring of `name` (column `col`) in a CSV of rings.
fn ring_area(csv: &str, col: &str, name: &str, t: Option<&str>) -> (f64, usize) {
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = |c: &str| head.iter().position(|h| *h == c).unwrap();
    let (ic, ix, iy) = (at(col), at("x_m"), at("y_m"));
    let pts: Vec<(f64, f64)> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[ic] == name && t.is_none_or(|t| c[0] == t))
        .map(|c| (c[ix].parse().unwrap(), c[iy].parse().unwrap()))
        .collect();
    let n = pts.len();
    let a2: f64 = (0..n).map(|i| pts[i].0 * pts[(i + 1) % n].1 - pts[(i + 1) % n].0 * pts[i].1).sum();
    (0.5 * a2.abs(), n)
}

#[test]
fn a_forecast_continues_the_landscape_loop_and_its_truth() {
    let tmp = tempfile::tempdir().unwrap();
    let ens = ["--estimator", "ensemble", "--members", "24", "--backend", "cpu"];
    let (m30, m60, f) = (tmp.path().join("m30"), tmp.path().join("m60"), tmp.path().join("f"));
    for (dir, minutes) in [(&m30, "30"), (&m60, "60")] {
        let mut c = command();
        c.args(["monitor", "--landscape", "demo", "--minutes", minutes, "--uavs", "2", "--seed", "5", "--out"])
            .arg(dir)
            .args(ens);
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(&m30)
        .args(["--horizon-min", "30", "--backend", "cpu", "--out"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fj: serde_json::Value = serde_json::from_slice(&std::fs::read(f.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(fj["members"], 24);
    assert_eq!((fj["start_t_min"].as_f64(), fj["end_t_min"].as_f64()), (Some(30.0), Some(60.0)));
    let crps = fj["skill"]["crps_arrival_min"].as_f64().unwrap();
    assert!(crps.is_finite() && (0.0..30.0).contains(&crps), "{crps}");
    // the forecast's truth at 60 min is the loop's truth at 60 min: the same landscape, wind and
    // model carried on from the state's true ring
    let fc = std::fs::read_to_string(f.join("perimeters_probability.csv")).unwrap();
    let mc = std::fs::read_to_string(m60.join("perimeters.csv")).unwrap();
    let (af, nf) = ring_area(&fc, "name", "true", None);
    let (am, nm) = ring_area(&mc, "role", "true", Some("60.0"));
    assert!(nf > 10 && nm > 10);
    assert!((af - am).abs() < 1e-3 * am, "forecast truth {af} m², loop truth {am} m²");
    // and every output in the landscape's CRS
    for line in fc.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let (x, y): (f64, f64) = (c[5].parse().unwrap(), c[6].parse().unwrap());
        assert!((X0..=X0 + SIDE).contains(&x) && (Y0..=Y0 + SIDE).contains(&y), "{line}");
    }
    // --assets: the ignition (inside the start and the truth: reached at the start by every
    // member and by the truth), and a town far off the landscape; the forecast is unchanged
    let land = firefront::landscape::Landscape::demo();
    let ll = |x: f64, y: f64| {
        let (lon, lat) = land.crs.as_ref().unwrap().to_wgs84(x, y).unwrap();
        format!("[{lon},{lat}]")
    };
    let (ix, iy) =
        (X0 + firefront::landscape::demo::DEMO_IGNITION_M.0, Y0 + firefront::landscape::demo::DEMO_IGNITION_M.1);
    let assets = tmp.path().join("assets.geojson");
    std::fs::write(
        &assets,
        format!(
            r#"{{"type":"FeatureCollection","features":[
              {{"type":"Feature","properties":{{"name":"camp"}},"geometry":{{"type":"Point","coordinates":{}}}}},
              {{"type":"Feature","properties":{{"name":"town"}},"geometry":{{"type":"Point","coordinates":{}}}}}]}}"#,
            ll(ix, iy),
            ll(ix + 40_000.0, iy + 40_000.0)
        ),
    )
    .unwrap();
    let fa = tmp.path().join("fa");
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(&m30)
        .args(["--horizon-min", "30", "--backend", "cpu", "--assets"])
        .arg(&assets)
        .arg("--out")
        .arg(&fa)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("asset `camp` (point): reached by 24/24 members"));
    let aj: serde_json::Value = serde_json::from_slice(&std::fs::read(fa.join("forecast.json")).unwrap()).unwrap();
    let a = &aj["assets"];
    assert_eq!((a[0]["probability"].as_f64(), a[0]["arrival_p10_min"].as_f64()), (Some(1.0), Some(30.0)), "{a}");
    assert_eq!(a[0]["true_arrival_min"].as_f64(), Some(30.0), "{a}");
    assert_eq!(a[1]["probability"].as_f64(), Some(0.0), "{a}");
    assert!(a[1]["true_arrival_min"].is_null() && a[1]["arrival_p90_min"].is_null(), "{a}");
    assert_eq!(aj["skill"], fj["skill"], "assets change nothing of the forecast");
    // from an earlier snapshot of the 60-min run (its SWS and true rings in perimeters.csv, in
    // the landscape's CRS): fresh members from the SWS perimeter at 30 min, and the same truth
    let early = tmp.path().join("early");
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(&m60)
        .args(["--from-min", "30", "--horizon-min", "30", "--members", "16", "--backend", "cpu", "--out"])
        .arg(&early)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ej: serde_json::Value = serde_json::from_slice(&std::fs::read(early.join("forecast.json")).unwrap()).unwrap();
    assert_eq!((ej["members"].as_u64(), ej["weather"]["start"].as_str()), (Some(16), Some("sws")), "{ej}");
    assert_eq!((ej["start_t_min"].as_f64(), ej["end_t_min"].as_f64()), (Some(30.0), Some(60.0)));
    let ec = std::fs::read_to_string(early.join("perimeters_probability.csv")).unwrap();
    let (ae, _) = ring_area(&ec, "name", "true", None);
    assert!((ae - am).abs() < 1e-3 * am, "forecast truth from the snapshot {ae} m², loop truth {am} m²");
    let skill = ej["skill"]["crps_arrival_min"].as_f64().unwrap();
    assert!(skill.is_finite() && skill >= 0.0, "{skill}");
    // --start sws at the state's end: fresh members too
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(&m30)
        .args(["--start", "sws", "--horizon-min", "10", "--members", "8", "--backend", "cpu", "--out"])
        .arg(tmp.path().join("sws"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // what a landscape continuation does not take
    for (flag, args) in [
        ("--seed", vec!["--seed", "3"]),
        ("--fields", vec!["--fields", "B"]),
        ("--fuel-swap", vec!["--fuel-swap", "0.5"]),
        ("--start ensemble", vec!["--start", "ensemble", "--from-min", "10"]),
        ("--from-min", vec!["--from-min", "-1"]),
    ] {
        let o = command()
            .args(["forecast", "--from-monitor"])
            .arg(&m30)
            .args(&args)
            .arg("--out")
            .arg(tmp.path().join("x"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag}: {err}");
        assert!(err.contains(flag), "{flag}: {err}");
    }
}

#[test]
fn sws_beats_the_biased_forecast_on_the_landscape() {
    let tmp = tempfile::tempdir().unwrap();
    for h in ["A", "C"] {
        let dir = tmp.path().join(h);
        let o = run(&dir, "2", &["--historical", h, "--wind-20ft-m-s", "7"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let s = summary(&dir);
        let (sws, swh) = (s["E_sws_m"].as_f64().unwrap(), s["E_swh_m"].as_f64().unwrap());
        // the wind 40 % off: SWH strays by tens of metres in 30 min; the UAVs keep SWS close
        assert!(swh > 10.0 && sws < 0.5 * swh, "{h}: SWS {sws} m, SWH {swh} m");
    }
}

#[test]
fn a_steady_true_wind_and_historical_b_leave_swh_close() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("b");
    let o = run(&dir, "2", &["--historical", "B", "--true-wind-log-std", "0", "--true-wind-dir-std-deg", "0"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = summary(&dir);
    let swh = s["E_swh_m"].as_f64().unwrap();
    assert!(swh < 10.0, "5 % and 2.5° off a steady wind: SWH {swh} m");
    assert_eq!(s["landscape"]["true_wind_variability"]["dir_std_deg"], 0.0);
}

#[test]
fn the_ensemble_learns_a_wrong_moisture_forecast_from_the_fronts_and_the_forecast_keeps_it() {
    // the moisture forecast 40 % too wet: the members start wet, burn short of the fronts the
    // UAVs see, and the update from the seen fronts dries them; without it they stay as drawn
    // (with the local factors on the rate, as before 2026-12-25's thirteenth session: by default
    // they act on the moistures with σ 0.3, and in a 30-min run whose fire stays within one
    // correlation length they take most of a uniform error near the fire, so the per-model
    // factor this test reads moves little: GR2's live 1.05 here, 0.92–0.97 on 60-min runs
    // with 128 members; docs/monitor-landscape.md → *Moistures by place*)
    let tmp = tempfile::tempdir().unwrap();
    let ens = [
        "--estimator",
        "ensemble",
        "--members",
        "32",
        "--backend",
        "cpu",
        "--moisture-forecast-factor",
        "1.4,1.4",
        "--local-factor",
        "rate",
    ];
    // the factors of the grass the fire burns (GR2: moistures are learned per fuel model)
    let factors = |dir: &Path| {
        let f = &summary(dir)["ensemble"]["final_moisture_factors"]["by_model"];
        let f = f.as_array().unwrap().iter().find(|m| m["fuel_model"] == 102).unwrap();
        (f["live_mean"].as_f64().unwrap(), f["live_sd"].as_f64().unwrap())
    };
    let (on, off) = (tmp.path().join("on"), tmp.path().join("off"));
    let o = run(&on, "2", &ens);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the summary says what the factors by place may have taken beside the per-model ones
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("beside local factors by place on the rate (σ 0.15)"), "{stdout}");
    let o = run(&off, "2", &[&ens[..], &["--front-obs-error-m", "0"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ((m_on, sd_on), (m_off, sd_off)) = (factors(&on), factors(&off));
    // the prior: mean 1, σ 0.15 (a few % either way with 32 members)
    assert!((m_off - 1.0).abs() < 0.08 && (sd_off - 0.15).abs() < 0.05, "without: {m_off} ± {sd_off}");
    // the truth is 1 / 1.4 = 0.71 of the forecast; on the demo's fuels the live moisture is what
    // the fronts tell (the dead factor narrows but barely moves in 30 min)
    assert!(m_on < 0.85 && sd_on < 0.5 * sd_off, "with: {m_on} ± {sd_on} (without: {m_off} ± {sd_off})");
    let e = |dir: &Path| summary(dir)["E_swe_m"].as_f64().unwrap();
    assert!(e(&on) < e(&off), "learning the moistures helps SWE: {} m against {} m", e(&on), e(&off));
    let s = summary(&on);
    assert_eq!(s["landscape"]["moisture_forecast_factor"], serde_json::json!([1.4, 1.4]));
    // SWH runs on the wet forecast too: it falls behind the truth
    assert!(s["E_swh_m"].as_f64().unwrap() > s["E_swe_m"].as_f64().unwrap(), "{s}");
    // the state carries the learned factors, and a forecast from it starts from them
    let st: serde_json::Value = serde_json::from_slice(&std::fs::read(on.join("state.json")).unwrap()).unwrap();
    // (a pair per burnable fuel model of the demo)
    let mf = &st["ensemble"]["members"][0]["moisture_factors"];
    assert_eq!(mf.as_array().map(Vec::len), Some(5), "{mf}");
    assert!(mf[0][0].as_f64().is_some_and(|d| d > 0.0 && d < 2.0), "{mf}");
    let f = tmp.path().join("f");
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(&on)
        .args(["--horizon-min", "10", "--backend", "cpu", "--out"])
        .arg(&f)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bad_landscape_flags_name_themselves() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let cases: &[(&[&str], &str)] = &[
        (&["monitor", "--wind-from-deg", "90"], "--wind-from-deg"),
        (&["monitor", "--landscape", "demo", "--scenario", "x.toml"], "--scenario"),
        (&["monitor", "--landscape", "demo", "--depot-x-m", "0", "--depot-y-m", "0"], "--depot-x-m/--depot-y-m"),
        (&["monitor", "--landscape", "demo", "--depot-x-m", "-2099000"], "--depot-x-m/--depot-y-m"),
        (&["monitor", "--landscape", "demo", "--true-wind-dir-std-deg", "nan"], "--true-wind-dir-std-deg"),
        (&["monitor", "--landscape", "demo", "--wind-20ft-m-s", "-1"], "--wind-20ft-m-s"),
        (&["monitor", "--landscape", "demo", "--ignition-x-m", "0", "--ignition-y-m", "0"], "--ignition-x-m"),
        (&["monitor", "--landscape", "/nonexistent/land.lcp"], "/nonexistent/land.lcp"),
        (&["monitor", "--moisture-forecast-factor", "1,1"], "--moisture-forecast-factor"),
        (&["monitor", "--landscape", "demo", "--moisture-forecast-factor", "1.2"], "--moisture-forecast-factor"),
        (&["monitor", "--landscape", "demo", "--moisture-forecast-factor", "0,1"], "--moisture-forecast-factor"),
        (&["monitor", "--landscape", "demo", "--moisture-forecast-factor", "nan,1"], "--moisture-forecast-factor"),
        (&["monitor", "--landscape", "demo", "--moisture-forecast-factor", "1,1;102"], "--moisture-forecast-factor"),
        (
            &["monitor", "--landscape", "demo", "--moisture-forecast-factor", "1,1;gr2=1,1"],
            "--moisture-forecast-factor",
        ),
        (
            &["monitor", "--landscape", "demo", "--moisture-forecast-factor", "1,1;102=1,1;102=0.9,1"],
            "--moisture-forecast-factor",
        ),
        (&["monitor", "--landscape", "demo", "--moisture-forecast-factor", "102=1,1"], "--moisture-forecast-factor"),
        (&["monitor", "--landscape", "demo", "--moisture-model-correlation", "1.5"], "--moisture-model-correlation"),
        (&["monitor", "--landscape", "demo", "--moisture-model-correlation", "nan"], "--moisture-model-correlation"),
        (&["monitor", "--moisture-model-correlation", "0.5"], "--moisture-model-correlation"),
        (
            &["monitor", "--landscape", "demo", "--estimator", "ensemble", "--front-obs-error-m", "-1"],
            "--front-obs-error-m",
        ),
        (&["monitor", "--weather", "w.csv"], "--weather"),
        (&["monitor", "--start", "2026-07-14T13:00"], "--start"),
        (&["monitor", "--landscape", "demo", "--start", "noon"], "--start"),
        (&["monitor", "--landscape", "demo", "--weather", "/nonexistent/w.csv"], "/nonexistent/w.csv"),
        (&["monitor", "--landscape", "demo", "--weather", "w.txt"], "w.txt"),
    ];
    for (args, names) in cases {
        let o = command().args(*args).arg("--out").arg(&out).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(names), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // factors per fuel model on a moisture forecast the station conditions
    let wxs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/weather/diurnal.wxs");
    let o = command()
        .args(["monitor", "--landscape", "demo", "--weather"])
        .arg(&wxs)
        .args(["--moisture-forecast-factor", "1,1;102=0.8,1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--moisture-forecast-factor") && err.contains("--dead-moisture fixed"), "{err}");
}

#[test]
fn the_ensemble_on_the_gpu_agrees_with_the_cpu_on_the_landscape() {
    let tmp = tempfile::tempdir().unwrap();
    let flags = |backend: &'static str| ["--estimator", "ensemble", "--members", "32", "--backend", backend];
    let gpu = tmp.path().join("gpu");
    let o = run(&gpu, "2", &flags("gpu"));
    if !o.status.success() {
        let err = String::from_utf8_lossy(&o.stderr);
        if std::env::var("FIREFRONT_REQUIRE_GPU").as_deref() == Ok("1") {
            panic!("FIREFRONT_REQUIRE_GPU=1 but the GPU backend failed: {err}");
        }
        eprintln!("skipping: no GPU adapter ({err})");
        return;
    }
    let cpu = tmp.path().join("cpu");
    let o = run(&cpu, "2", &flags("cpu"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (g, k) = (summary(&gpu), summary(&cpu));
    assert_eq!(g["ensemble"]["backend"], "gpu");
    // the kernels agree to f32 rounding; the loop's decisions may then differ a little
    let (eg, ek) = (g["E_swe_m"].as_f64().unwrap(), k["E_swe_m"].as_f64().unwrap());
    assert!((eg - ek).abs() < 0.5 + 0.05 * ek, "gpu {eg} cpu {ek}");
    let (cg, ck) = (g["band_coverage"].as_f64().unwrap(), k["band_coverage"].as_f64().unwrap());
    // (the band's coverage of a front known to a few decimetres moves a lot with little: on the
    // demo, 30 min, seed 5, the two diverge from minute 1 to 9 and end 0.08–0.12 apart)
    assert!((cg - ck).abs() < 0.15, "coverage gpu {cg} cpu {ck}");
    // conditioned through a diurnal station (the kernel's site rows re-uploaded every slot)
    let wxs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/weather/diurnal.wxs");
    let with = |backend: &'static str| {
        let mut f = flags(backend).to_vec();
        f.extend(["--weather", wxs.to_str().unwrap().to_string().leak()]);
        f
    };
    let (gpu, cpu) = (tmp.path().join("gpu-c"), tmp.path().join("cpu-c"));
    for (dir, backend) in [(&gpu, "gpu"), (&cpu, "cpu")] {
        let o = run(dir, "2", &with(backend));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (g, k) = (summary(&gpu), summary(&cpu));
    assert_eq!(g["landscape"]["dead_moisture"]["conditioned"], true);
    let (eg, ek) = (g["E_swe_m"].as_f64().unwrap(), k["E_swe_m"].as_f64().unwrap());
    assert!((eg - ek).abs() < 0.5 + 0.05 * ek, "conditioned: gpu {eg} cpu {ek}");
    // members that learn their fuel choices: the kernel's bed rows change during the run (the
    // GPU's re-uploaded)
    let swapping = |backend: &'static str| {
        let mut f = flags(backend).to_vec();
        f.extend(["--fuel-swap", "0.5"]);
        f
    };
    let (gpu, cpu) = (tmp.path().join("gpu-s"), tmp.path().join("cpu-s"));
    for (dir, backend) in [(&gpu, "gpu"), (&cpu, "cpu")] {
        let o = run(dir, "2", &swapping(backend));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (g, k) = (summary(&gpu), summary(&cpu));
    let (eg, ek) = (g["E_swe_m"].as_f64().unwrap(), k["E_swe_m"].as_f64().unwrap());
    assert!((eg - ek).abs() < 0.5 + 0.05 * ek, "fuel swaps: gpu {eg} cpu {ek}");
    for s in [&g, &k] {
        assert!(s["ensemble"]["fuel_choice_changes"].as_u64().unwrap() > 0, "{}", s["ensemble"]);
    }
}

/// A weather stream as the truth's wind: a shift from west to south at 10 min turns the true
/// fire north (against the same run with the first period's wind throughout); the state holds
/// the stream and a forecast continues from it; wind flags beside `--weather` are refused.
#[test]
fn a_weather_stream_drives_the_true_wind_and_the_continuation() {
    let tmp = tempfile::tempdir().unwrap();
    let stream = tmp.path().join("shift.csv");
    std::fs::write(&stream, "t_min,wind_20ft_m_per_s,wind_from_deg\n0,6,270\n10,8,180\n").unwrap();
    let ens = ["--estimator", "ensemble", "--members", "32", "--historical", "C"];
    let shifted = tmp.path().join("shifted");
    let mut flags: Vec<&str> = ens.to_vec();
    flags.extend(["--weather", stream.to_str().unwrap()]);
    let o = run(&shifted, "2", &flags);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let steady = tmp.path().join("steady");
    let mut flags: Vec<&str> = ens.to_vec();
    flags.extend(["--wind-20ft-m-s", "6", "--wind-from-deg", "270"]);
    let o = run(&steady, "2", &flags);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the true fire's northern edge at the end
    let north = |dir: &Path| {
        let text = std::fs::read_to_string(dir.join("perimeters.csv")).unwrap();
        let rows: Vec<Vec<String>> = text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
        let t_end = rows.iter().filter(|r| r[1] == "true").map(|r| r[0].parse::<f64>().unwrap()).fold(0.0, f64::max);
        rows.iter()
            .filter(|r| r[1] == "true" && r[0].parse::<f64>().unwrap() == t_end)
            .map(|r| r[4].parse::<f64>().unwrap())
            .fold(f64::MIN, f64::max)
    };
    let (n_shift, n_steady) = (north(&shifted), north(&steady));
    assert!(n_shift > n_steady + 100.0, "north edge {n_shift} with the shift vs {n_steady} without");
    let state: serde_json::Value = serde_json::from_slice(&std::fs::read(shifted.join("state.json")).unwrap()).unwrap();
    assert_eq!(state["landscape"]["true_wind_stream"], serde_json::json!([[0.0, 6.0, 270.0], [10.0, 8.0, 180.0]]));
    let fc = tmp.path().join("fc");
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(&shifted)
        .args(["--horizon-min", "20", "--out"])
        .arg(&fc)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let f: serde_json::Value = serde_json::from_slice(&std::fs::read(fc.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(f["weather"]["true_wind_stream"][1][2], 180.0);
    // the loop's wind forecast turns with the stream at 10 min, and the continuation finds the turn
    // (whether it redraws the wind offsets is the loop's shift log's to say)
    assert_eq!(f["weather"]["wind_turns"]["loop_turns_min"], serde_json::json!([10.0]));
    assert_eq!(f["weather"]["wind_turns"]["mode"], "auto");
    // a stream in minutes: no clock column
    let head = |dir: &Path, f: &str| std::fs::read_to_string(dir.join(f)).unwrap().lines().next().unwrap().to_string();
    assert!(!head(&shifted, "metrics.csv").contains("clock"));
    // the same stream in clock times: every CSV ends with the rows' clock times, the GeoJSON
    // perimeters carry them, the summary and the state the clock of t = 0
    let clocked = tmp.path().join("clock.csv");
    std::fs::write(&clocked, "time,wind_20ft_m_per_s,wind_from_deg\n2026-07-14T13:00,6,270\n2026-07-14T13:10,8,180\n")
        .unwrap();
    let with_clock = tmp.path().join("with-clock");
    let mut flags: Vec<&str> = ens.to_vec();
    flags.extend(["--weather", clocked.to_str().unwrap()]);
    let o = run(&with_clock, "2", &flags);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["metrics.csv", "perimeters.csv", "uavs.csv"] {
        let text = std::fs::read_to_string(with_clock.join(f)).unwrap();
        let mut lines = text.lines();
        assert!(lines.next().unwrap().ends_with(",clock"), "{f}");
        for line in lines {
            let t: f64 = line.split(',').next().unwrap().parse().unwrap();
            let clock = line.rsplit(',').next().unwrap();
            let s = (t * 60.0).round() as u32;
            let (h, m, sec) = (13 + s / 3600, (s / 60) % 60, s % 60);
            let want = match sec {
                0 => format!("2026-07-14T{h:02}:{m:02}"),
                _ => format!("2026-07-14T{h:02}:{m:02}:{sec:02}"),
            };
            assert_eq!(clock, want, "{f}: {line}");
        }
    }
    // the values before the clock column are the minutes-stream run's
    let strip = |dir: &Path| -> String {
        let text = std::fs::read_to_string(dir.join("perimeters.csv")).unwrap();
        text.lines().map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a)).collect::<Vec<_>>().join("\n")
    };
    let plain = std::fs::read_to_string(shifted.join("perimeters.csv")).unwrap();
    assert_eq!(strip(&with_clock), plain.lines().collect::<Vec<_>>().join("\n"));
    let s = summary(&with_clock);
    assert_eq!(s["landscape"]["clock_start"], "2026-07-14T13:00");
    let gj: serde_json::Value =
        serde_json::from_slice(&std::fs::read(with_clock.join("perimeters.geojson")).unwrap()).unwrap();
    let last = gj["features"].as_array().unwrap().last().unwrap();
    assert_eq!(last["properties"]["clock"], "2026-07-14T13:30", "{last}");
    // `--start` gives the minutes stream the same clock: the same files to the byte
    let started = tmp.path().join("started");
    let mut flags: Vec<&str> = ens.to_vec();
    flags.extend(["--weather", stream.to_str().unwrap(), "--start", "2026-07-14T13:00"]);
    let o = run(&started, "2", &flags);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["metrics.csv", "perimeters.csv", "uavs.csv", "perimeters.geojson"] {
        assert_eq!(std::fs::read(started.join(f)).unwrap(), std::fs::read(with_clock.join(f)).unwrap(), "{f}");
    }
    // and a clock stream read from a later start: its first period is in force until 13:10
    let late = tmp.path().join("late");
    let mut flags: Vec<&str> = ens.to_vec();
    flags.extend(["--weather", clocked.to_str().unwrap(), "--start", "2026-07-14T13:05"]);
    let o = run(&late, "2", &flags);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let state: serde_json::Value = serde_json::from_slice(&std::fs::read(late.join("state.json")).unwrap()).unwrap();
    assert_eq!(state["landscape"]["true_wind_stream"], serde_json::json!([[0.0, 6.0, 270.0], [5.0, 8.0, 180.0]]));
    assert_eq!(summary(&late)["landscape"]["clock_start"], "2026-07-14T13:05");
    // a forecast from the clocked run carries the clock: its start and end, every lead, the
    // GeoJSON contours; its values are the minutes run's continuation's
    let fcc = tmp.path().join("fc-clock");
    let land = firefront::landscape::Landscape::demo();
    let (ix, iy) =
        (X0 + firefront::landscape::demo::DEMO_IGNITION_M.0, Y0 + firefront::landscape::demo::DEMO_IGNITION_M.1);
    let (lon, lat) = land.crs.as_ref().unwrap().to_wgs84(ix, iy).unwrap();
    let camp = tmp.path().join("camp.geojson");
    std::fs::write(
        &camp,
        format!(
            r#"{{"type":"FeatureCollection","features":[{{"type":"Feature","properties":{{"name":"camp"}},"geometry":{{"type":"Point","coordinates":[{lon},{lat}]}}}}]}}"#
        ),
    )
    .unwrap();
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(&with_clock)
        .args(["--horizon-min", "20", "--assets"])
        .arg(&camp)
        .arg("--out")
        .arg(&fcc)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("30 min (2026-07-14T13:30) to 50 min (2026-07-14T13:50)"));
    let g: serde_json::Value = serde_json::from_slice(&std::fs::read(fcc.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(
        (&g["clock_start"], &g["start_clock"], &g["end_clock"]),
        (
            &serde_json::json!("2026-07-14T13:00"),
            &serde_json::json!("2026-07-14T13:30"),
            &serde_json::json!("2026-07-14T13:50")
        )
    );
    let leads = g["skill_by_lead"].as_array().unwrap();
    assert!(!leads.is_empty());
    for l in leads {
        let t = l["t_min"].as_f64().unwrap();
        assert_eq!(l["clock"], format!("2026-07-14T13:{:02}", t as u32), "{l}");
    }
    assert_eq!(g["skill"], f["skill"], "the clock changes no value");
    // the camp at the ignition: reached at the start, by the members and the truth
    let a = &g["assets"][0];
    assert_eq!(
        (&a["arrival_p50_min"], &a["arrival_p50_clock"]),
        (&serde_json::json!(30.0), &serde_json::json!("2026-07-14T13:30")),
        "{a}"
    );
    assert_eq!(a["true_arrival_clock"], "2026-07-14T13:30", "{a}");
    assert!(f.get("clock_start").is_none() && f["skill_by_lead"][0].get("clock").is_none());
    let gj: serde_json::Value =
        serde_json::from_slice(&std::fs::read(fcc.join("perimeters_probability.geojson")).unwrap()).unwrap();
    for feature in gj["features"].as_array().unwrap() {
        let want = if feature["properties"]["name"] == "start" { "2026-07-14T13:30" } else { "2026-07-14T13:50" };
        assert_eq!(feature["properties"]["clock"], want, "{feature}");
    }
    // a wind flag beside the stream
    let o = run(&tmp.path().join("x"), "2", &["--weather", stream.to_str().unwrap(), "--wind-from-deg", "90"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--wind-from-deg") && err.contains("--weather"), "{err}");
}

/// `--fms` in the loop: one model-0 row is `--fuel-moisture` to the byte; the demo's grass made
/// wetter slows the true fire; the state carries the table and a forecast from it continues
/// the loop's truth with it (its truth at 60 min is the 60-min loop's).
#[test]
fn moistures_per_fuel_model_in_the_loop_and_its_continuation() {
    let tmp = tempfile::tempdir().unwrap();
    let one = tmp.path().join("one.fms");
    std::fs::write(&one, "0 6 7 8 60 90\n").unwrap();
    let wet = tmp.path().join("wet.fms");
    std::fs::write(&wet, "0 6 7 8 60 90\n102 9 10 11 90 100\n").unwrap();
    let ens = ["--estimator", "ensemble", "--members", "24", "--backend", "cpu"];
    let monitor = |dir: &Path, minutes: &str, moisture: &[&str]| {
        let mut c = command();
        c.args(["monitor", "--landscape", "demo", "--minutes", minutes, "--uavs", "2", "--seed", "5", "--out"])
            .arg(dir)
            .args(ens)
            .args(moisture);
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let (flag, by_file) = (tmp.path().join("flag"), tmp.path().join("file"));
    monitor(&flag, "30", &["--fuel-moisture", "6,7,8,60,90"]);
    monitor(&by_file, "30", &["--fms", one.to_str().unwrap()]);
    for f in ["metrics.csv", "perimeters.csv"] {
        assert_eq!(std::fs::read(flag.join(f)).unwrap(), std::fs::read(by_file.join(f)).unwrap(), "{f}");
    }
    let (w30, w60, fc) = (tmp.path().join("w30"), tmp.path().join("w60"), tmp.path().join("fc"));
    monitor(&w30, "30", &["--fms", wet.to_str().unwrap()]);
    monitor(&w60, "60", &["--fms", wet.to_str().unwrap()]);
    let true_area = |dir: &Path, t: &str| {
        ring_area(&std::fs::read_to_string(dir.join("perimeters.csv")).unwrap(), "role", "true", Some(t)).0
    };
    let (dry, wetter) = (true_area(&flag, "30.0"), true_area(&w30, "30.0"));
    eprintln!("true area at 30 min: one set {dry:.0} m², wet grass {wetter:.0} m²");
    assert!(wetter < 0.8 * dry, "true area at 30 min: wet grass {wetter} vs {dry} m²");
    let state: serde_json::Value = serde_json::from_slice(&std::fs::read(w30.join("state.json")).unwrap()).unwrap();
    assert_eq!(
        state["landscape"]["fuel_moisture_pct_by_model"]["102"],
        serde_json::json!([9.0, 10.0, 11.0, 90.0, 100.0])
    );
    let af = continued_truth_area(&w30, "30", &fc);
    let am = true_area(&w60, "60.0");
    assert!((af - am).abs() < 1e-3 * am, "forecast truth {af} m², loop truth {am} m²");
    // a state whose table is broken names the key
    let mut bad = state.clone();
    bad["landscape"]["fuel_moisture_pct_by_model"] = serde_json::json!({"grass": [9, 10, 11, 90, 100]});
    std::fs::write(w30.join("state.json"), serde_json::to_vec(&bad).unwrap()).unwrap();
    let err = refused_continuation(&w30, "30", &tmp.path().join("x"));
    assert!(err.contains("fuel_moisture_pct_by_model") && err.contains("grass"), "{err}");
}

/// `--wind-grids`: gridded winds (WindNinja's grids) as the truth's base wind. Grids from the
/// south over the whole demo drive the true fire north of where the steady westerly takes it;
/// the state names the list and a forecast from it carries the same truth on (its truth at
/// 40 min is the 40-min loop's); a list the state names that is gone, and grids beside a
/// midflame wind, exit 2 naming them.
#[test]
fn gridded_winds_drive_the_truth_and_its_continuation() {
    let tmp = tempfile::tempdir().unwrap();
    let grid = |name: &str, value: f64| {
        let mut text = format!("ncols 6\nnrows 6\nxllcorner {X0}\nyllcorner {Y0}\ncellsize 1000\nNODATA_value -9999\n");
        for _ in 0..6 {
            text.push_str(&vec![value.to_string(); 6].join(" "));
            text.push('\n');
        }
        std::fs::write(tmp.path().join(name), text).unwrap();
    };
    grid("s_vel.asc", 8.0);
    grid("s_ang.asc", 180.0);
    let list = tmp.path().join("grids.csv");
    std::fs::write(&list, "t_min,speed_file,direction_file\n0,s_vel.asc,s_ang.asc\n").unwrap();
    let ens = [
        "--estimator",
        "ensemble",
        "--members",
        "24",
        "--backend",
        "cpu",
        "--wind-20ft-m-s",
        "6",
        "--wind-from-deg",
        "270",
    ];
    let monitor = |dir: &Path, minutes: &str, extra: &[&str]| {
        let mut c = command();
        c.args(["monitor", "--landscape", "demo", "--minutes", minutes, "--uavs", "2", "--seed", "5", "--out"])
            .arg(dir)
            .args(ens)
            .args(extra);
        c.output().unwrap()
    };
    let (gridded, g40, steady) = (tmp.path().join("g"), tmp.path().join("g40"), tmp.path().join("steady"));
    for (dir, minutes, extra) in [
        (&gridded, "30", vec!["--wind-grids", list.to_str().unwrap()]),
        (&g40, "40", vec!["--wind-grids", list.to_str().unwrap()]),
        (&steady, "30", vec![]),
    ] {
        let o = monitor(dir, minutes, &extra);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let north = |dir: &Path, t: &str| {
        let text = std::fs::read_to_string(dir.join("perimeters.csv")).unwrap();
        text.lines()
            .skip(1)
            .map(|l| l.split(',').collect::<Vec<_>>())
            .filter(|r| r[1] == "true" && r[0] == t)
            .map(|r| r[4].parse::<f64>().unwrap())
            .fold(f64::MIN, f64::max)
    };
    let (n_grid, n_steady) = (north(&gridded, "30.0"), north(&steady, "30.0"));
    eprintln!("north edge at 30 min: {:.0} m with the grids, {:.0} m without", n_grid - Y0, n_steady - Y0);
    assert!(n_grid > n_steady + 100.0, "north edge {n_grid} with the grids vs {n_steady} without");
    let state: serde_json::Value = serde_json::from_slice(&std::fs::read(gridded.join("state.json")).unwrap()).unwrap();
    let named = state["landscape"]["true_wind_grids"].as_str().unwrap().to_string();
    assert!(named.ends_with("grids.csv"), "{named}");
    let fc = tmp.path().join("fc");
    let af = continued_truth_area(&gridded, "10", &fc);
    let (am, _) =
        ring_area(&std::fs::read_to_string(g40.join("perimeters.csv")).unwrap(), "role", "true", Some("40.0"));
    assert!((af - am).abs() < 1e-3 * am, "forecast truth {af} m², loop truth {am} m²");
    // the list gone: the continuation names it
    std::fs::remove_file(&list).unwrap();
    let err = refused_continuation(&gridded, "10", &tmp.path().join("x"));
    assert!(err.contains("grids.csv"), "{err}");
    let o = command()
        .args(["monitor", "--landscape", "demo", "--wind-midflame-m-s", "2", "--wind-grids", "g.csv", "--out"])
        .arg(tmp.path().join("y"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--wind-grids"), "{err}");
}

/// `forecast --from-monitor` of a landscape run with `--observe`: the loop's true perimeter at
/// 40 min (from a longer run of the same loop, whose truth the continuation carries on) is
/// assimilated. Fresh members from the SWS perimeter (`--start sws`) learn from it and come
/// far closer to the truth; the assimilated ensemble takes it too and stays as good.
#[test]
fn a_landscape_continuation_assimilates_an_observed_perimeter() {
    let tmp = tempfile::tempdir().unwrap();
    let monitor = |dir: &Path, minutes: &str| {
        let o = command()
            .args(["monitor", "--landscape", "demo", "--minutes", minutes, "--uavs", "2", "--seed", "5"])
            .args(["--estimator", "ensemble", "--members", "32", "--backend", "cpu", "--out"])
            .arg(dir)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let (short, long) = (tmp.path().join("m30"), tmp.path().join("m60"));
    monitor(&short, "30");
    monitor(&long, "60");
    let gj: serde_json::Value =
        serde_json::from_slice(&std::fs::read(long.join("perimeters.geojson")).unwrap()).unwrap();
    let f = gj["features"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["properties"]["role"] == "true" && f["properties"]["t_min"] == 40.0)
        .expect("the true perimeter at 40 min")
        .clone();
    let obs = tmp.path().join("obs.geojson");
    std::fs::write(&obs, serde_json::json!({ "type": "FeatureCollection", "features": [f] }).to_string()).unwrap();
    let forecast = |name: &str, start: &str, observe: bool| {
        let out = tmp.path().join(name);
        let mut c = command();
        c.args(["forecast", "--from-monitor"]).arg(&short);
        c.args(["--start", start, "--horizon-min", "30", "--members", "32", "--backend", "cpu", "--out"]).arg(&out);
        if observe {
            c.arg("--observe").arg(&obs);
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let j: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("forecast.json")).unwrap()).unwrap();
        (j, String::from_utf8_lossy(&o.stdout).to_string())
    };
    let crps = |j: &serde_json::Value| j["skill"]["crps_arrival_min"].as_f64().unwrap();
    let (plain, _) = forecast("sws", "sws", false);
    let (seen, stdout) = forecast("sws-obs", "sws", true);
    assert!(stdout.contains("observed perimeter at t = 40 min"), "{stdout}");
    assert!(seen["observations"]["analyses"][0]["probes"].as_u64().unwrap() >= 5, "{}", seen["observations"]);
    assert!(crps(&seen) < 0.6 * crps(&plain), "CRPS {} with the observation, {} without", crps(&seen), crps(&plain));
    let (ens, _) = forecast("ens", "ensemble", false);
    let (ens_seen, _) = forecast("ens-obs", "ensemble", true);
    assert_eq!(ens_seen["weather"]["start"], "ensemble");
    assert!(crps(&ens_seen) < 1.2 * crps(&ens) + 0.1, "{} vs {}", crps(&ens_seen), crps(&ens));
}

/// FARSITE's inputs file in the loop: its run length, RAWS rows (the truth's base wind), one
/// moisture row per model and its clock start make the same run as the flags that say the
/// same (metrics.csv byte for byte).
#[test]
fn a_farsite_inputs_file_sets_the_loop_as_its_flags_do() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let input = d.join("run.input");
    let head = "FARSITE_START_TIME: 06 01 1200\nFARSITE_END_TIME: 06 01 1220\nFARSITE_TIMESTEP: 10\n";
    let moist = "FUEL_MOISTURES_DATA: 2\n0 6 7 8 60 90\n102 5 6 7 50 80\n";
    let raws =
        "RAWS_UNITS: English\nRAWS: 2\n2020 6 1 1200 80 13 0.00 12 250 100\n2020 6 1 1210 80 13 0.00 18 200 100\n";
    std::fs::write(&input, format!("{head}{moist}{raws}")).unwrap();
    let ens = ["--uavs", "2", "--seed", "5", "--estimator", "ensemble", "--members", "16"];
    let monitor = |out: &Path, extra: &[&str]| {
        let o = command()
            .args(["monitor", "--landscape", "demo", "--out"])
            .arg(out)
            .args(ens)
            .args(extra)
            .output()
            .unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
    };
    // the RAWS rows' temperatures and humidities condition the dead moistures by default; held
    // as given, the run is its flags' (whose CSV stream has no temperatures)
    let (code, e) = monitor(&d.join("conditioned"), &["--farsite-input", input.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{e}");
    assert_eq!(summary(&d.join("conditioned"))["landscape"]["dead_moisture"]["conditioned"], true);
    let (code, e) = monitor(&d.join("file"), &["--farsite-input", input.to_str().unwrap(), "--dead-moisture", "fixed"]);
    assert_eq!(code, Some(0), "{e}");
    let s = summary(&d.join("file"));
    assert_eq!(s["minutes"], 30.0, "END − START + one time step");
    let l = &s["landscape"];
    assert_eq!(l["clock_start"], "2020-06-01T12:00", "{l}");
    assert_eq!(l["fuel_moisture_pct_by_model"]["102"], serde_json::json!([5.0, 6.0, 7.0, 50.0, 80.0]), "{l}");
    // the same run from flags: the stream as the loop read it (m/s), the moistures as an .fms
    let periods = l["true_wind_stream"].as_array().unwrap();
    assert_eq!(periods.len(), 2, "{l}");
    let mut csv = String::from("t_min,wind_20ft_m_per_s,wind_from_deg\n");
    for p in periods {
        csv += &format!("{},{},{}\n", p[0], p[1], p[2]);
    }
    std::fs::write(d.join("stream.csv"), csv).unwrap();
    std::fs::write(d.join("run.fms"), "0 6 7 8 60 90\n102 5 6 7 50 80\n").unwrap();
    let flags = [
        "--weather",
        d.join("stream.csv").to_str().unwrap().to_string().leak(),
        "--fms",
        d.join("run.fms").to_str().unwrap().to_string().leak(),
        "--minutes",
        "30",
        "--start",
        "2020-06-01T12:00",
    ];
    let (code, e) = monitor(&d.join("flags"), &flags);
    assert_eq!(code, Some(0), "{e}");
    let read = |dir: &str| std::fs::read(d.join(dir).join("metrics.csv")).unwrap();
    assert_eq!(read("file"), read("flags"), "metrics.csv from the inputs file and from its flags");
    assert_ne!(read("conditioned"), read("file"), "conditioned moistures burn differently");
    // a command file: the landscape, the inputs file and an ignition point (the loop's true fire
    // starts around it); one with a barrier: a 60-m strip 80 m downwind
    std::fs::write(d.join("demo.lcp"), firefront::landscape::lcp::write_lcp(&firefront::landscape::Landscape::demo()))
        .unwrap();
    let (x, y) = (X0 + 2500.0, Y0 + 2000.0);
    std::fs::write(d.join("ign.csv"), format!("x_m,y_m\n{x},{y}\n")).unwrap();
    let (bx, by) = (x + 80.0, y - 900.0);
    std::fs::write(
        d.join("strip.csv"),
        format!("x_m,y_m\n{bx},{by}\n{},{by}\n{},{}\n{bx},{}\n", bx + 60.0, bx + 60.0, by + 1800.0, by + 1800.0),
    )
    .unwrap();
    let p = |n: &str| d.join(n).display().to_string();
    let cmd_file = |name: &str, barrier: &str| {
        let text = format!("{} {} {} {barrier} {} 1\n", p("demo.lcp"), p("run.input"), p("ign.csv"), p("o"));
        std::fs::write(d.join(name), text).unwrap();
    };
    cmd_file("cmd.txt", "0");
    cmd_file("barrier.txt", &p("strip.csv"));
    let cmd = |file: &str, out: &str| {
        let o =
            command().args(["monitor", "--farsite-command", &p(file), "--out", &p(out)]).args(ens).output().unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
    };
    let (code, e) = cmd("cmd.txt", "cmd");
    assert_eq!(code, Some(0), "{e}");
    let text = std::fs::read_to_string(d.join("cmd").join("perimeters.csv")).unwrap();
    let start: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[0] == "0.0" && c[1] == "true")
        .map(|c| (c[3].parse().unwrap(), c[4].parse().unwrap()))
        .collect();
    let n = start.len() as f64;
    let (cx, cy) = (start.iter().map(|q| q.0).sum::<f64>() / n, start.iter().map(|q| q.1).sum::<f64>() / n);
    assert!((cx - x).abs() < 1.0 && (cy - y).abs() < 1.0, "the true fire starts at ({cx}, {cy}), not ({x}, {y})");
    // an ignition polygon (a 60-m square about the point): the true fire starts from it
    std::fs::write(
        d.join("square.csv"),
        format!(
            "x_m,y_m\n{},{}\n{},{}\n{},{}\n{},{}\n",
            x - 30.0,
            y - 30.0,
            x + 30.0,
            y - 30.0,
            x + 30.0,
            y + 30.0,
            x - 30.0,
            y + 30.0
        ),
    )
    .unwrap();
    let text = format!("{} {} {} 0 {} 1\n", p("demo.lcp"), p("run.input"), p("square.csv"), p("o"));
    std::fs::write(d.join("square.txt"), text).unwrap();
    let (code, e) = cmd("square.txt", "square");
    assert_eq!(code, Some(0), "{e}");
    let perims = std::fs::read_to_string(d.join("square").join("perimeters.csv")).unwrap();
    let (a0, n0) = ring_area(&perims, "role", "true", Some("0.0"));
    assert!((a0 - 3600.0).abs() < 1.0 && n0 == 4, "the true fire starts from the square: {a0} m², {n0} vertices");
    assert!(
        ring_area(&perims, "role", "sws", Some("0.0")).0 == a0
            && ring_area(&perims, "role", "true", Some("30.0")).0 > 10.0 * a0
    );
    // two polygons (a perimeter mapped in pieces) that overlap into one fire are that fire: the
    // union of the square and one 30 m east of it; apart (500 m) they are two fires, which the
    // ensemble refuses (it follows one; the loop without it follows both: the next test)
    let squares = |name: &str, dx: f64| {
        let sq = |fire: u32, x0: f64| {
            [(-30.0, -30.0), (30.0, -30.0), (30.0, 30.0), (-30.0, 30.0)]
                .iter()
                .map(|(u, v)| format!("{fire},{},{}\n", x0 + u, y + v))
                .collect::<String>()
        };
        std::fs::write(d.join(name), format!("fire,x_m,y_m\n{}{}", sq(1, x), sq(2, x + dx))).unwrap();
        let text = format!("{} {} {} 0 {} 1\n", p("demo.lcp"), p("run.input"), p(name), p("o"));
        std::fs::write(d.join(format!("{name}.txt")), text).unwrap();
    };
    squares("pieces.csv", 30.0);
    let (code, e) = cmd("pieces.csv.txt", "pieces");
    assert_eq!(code, Some(0), "{e}");
    let perims = std::fs::read_to_string(d.join("pieces").join("perimeters.csv")).unwrap();
    let (a0, _) = ring_area(&perims, "role", "true", Some("0.0"));
    assert!((a0 - 5400.0).abs() < 1.0, "the true fire starts from the union: {a0} m²");
    squares("apart.csv", 500.0);
    let (code, e) = cmd("apart.csv.txt", "apart");
    assert_eq!(code, Some(2), "{e}");
    assert!(e.contains("--estimator") && e.contains("2 separate fires"), "{e}");
    // a piece off the landscape is not merged (nor counted): refused, naming the file
    squares("off.csv", 1e6);
    let (code, e) = cmd("off.csv.txt", "off");
    assert_eq!(code, Some(2), "{e}");
    assert!(e.contains("off.csv") && e.contains("2 polygons") && !e.contains("separate"), "{e}");
    let (code, e) = cmd("barrier.txt", "barrier");
    assert_eq!(code, Some(0), "{e}");
    assert!(e.contains("cells made non-burnable"), "{e}");
    // the true fire's vertices past the strip, beside it
    let past = |dir: &Path| {
        let text = std::fs::read_to_string(dir.join("perimeters.csv")).unwrap();
        let rows: Vec<Vec<String>> = text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
        let t_end = rows.iter().filter(|r| r[1] == "true").map(|r| r[0].parse::<f64>().unwrap()).fold(0.0, f64::max);
        rows.iter()
            .filter(|r| r[1] == "true" && r[0].parse::<f64>().unwrap() == t_end)
            .map(|r| (r[3].parse::<f64>().unwrap(), r[4].parse::<f64>().unwrap()))
            .filter(|&(px, py)| px > bx + 60.0 && (py - y).abs() < 700.0)
            .count()
    };
    let (with, without) = (past(&d.join("barrier")), past(&d.join("cmd")));
    assert_eq!(with, 0, "the true fire crossed the strip");
    assert!(without > 0, "without the strip the fire does not reach past it: the test tests nothing");
    let state: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("barrier").join("state.json")).unwrap()).unwrap();
    let cells = state["landscape"]["barrier_cells"].as_array().map_or(0, Vec::len);
    assert!(cells > 60, "{cells} barrier cells in state.json");
    // the continuation makes them non-burnable again: its truth does not cross either
    let fc = d.join("fc");
    let o = command()
        .args(["forecast", "--from-monitor", &p("barrier"), "--horizon-min", "20", "--out"])
        .arg(&fc)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let p50 = std::fs::read_to_string(fc.join("perimeters_probability.csv")).unwrap();
    let crossed = p50
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[1] == "true")
        .filter(|c| c[5].parse::<f64>().unwrap() > bx + 60.0 && (c[6].parse::<f64>().unwrap() - y).abs() < 700.0)
        .count();
    assert_eq!(crossed, 0, "the continuation's truth crossed the strip");
    // the flags without a landscape
    let o = command()
        .args(["monitor", "--farsite-input", input.to_str().unwrap(), "--out"])
        .arg(d.join("x"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--farsite-input") && e.contains("--landscape"), "{e}");
}

/// An inputs file's custom fuel models burn in the loop and its continuation as the built-in
/// model they copy does (FM1 as custom model 150, against the twin landscape of FM1), and its
/// burn periods hold every front of the loop, and the continuation's truth, outside them.
#[test]
fn custom_fuels_and_burn_periods_of_an_inputs_file_run_in_the_loop() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let grid =
        firefront::landscape::LandscapeGrid { ncols: 60, nrows: 60, x_min_m: 1000.0, y_min_m: 2000.0, cell_m: 30.0 };
    common::write_custom_fm1_twins(d, grid);
    let ens = ["--uavs", "1", "--seed", "3", "--estimator", "ensemble", "--members", "16", "--backend", "cpu"];
    let monitor = |lcp: &str, input: &Path, out: &str| {
        let o = command()
            .args(["monitor", "--landscape", d.join(lcp).to_str().unwrap(), "--farsite-input"])
            .arg(input)
            .args(["--ignition-x-m", "1300", "--ignition-y-m", "2900", "--out"])
            .arg(d.join(out))
            .args(ens)
            .output()
            .unwrap();
        assert!(o.status.success(), "{out}: {}", String::from_utf8_lossy(&o.stderr));
    };
    monitor("custom.lcp", &d.join("custom.input"), "custom");
    monitor("fm1.lcp", &d.join("fm1.input"), "fm1");
    let perims = |dir: &str| std::fs::read_to_string(d.join(dir).join("perimeters.csv")).unwrap();
    let area = |dir: &str, role: &str, t: &str| ring_area(&perims(dir), "role", role, Some(t)).0;
    for role in ["true", "sws", "swe"] {
        let (c, f) = (area("custom", role, "30.0"), area("fm1", role, "30.0"));
        eprintln!("{role} at 30 min: custom 150 {c:.0} m², FM1 {f:.0} m²");
        assert!(f > 4.0 * area("fm1", role, "0.0"), "{role}: the fire grew ({f} m²)");
        assert!((c - f).abs() < 0.01 * f, "{role}: custom 150 {c} m² against FM1 {f} m²");
    }
    let state: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("custom").join("state.json")).unwrap()).unwrap();
    assert_eq!(state["landscape"]["custom_fuel_models"][0]["number"], 150, "{}", state["landscape"]);
    // the continuation burns code 150 by the state's model, with no inputs file
    let (c, f) = (
        continued_truth_area(&d.join("custom"), "10", &d.join("fc_custom")),
        continued_truth_area(&d.join("fm1"), "10", &d.join("fc_fm1")),
    );
    eprintln!("continued 10 min: custom 150 {c:.0} m², FM1 {f:.0} m²");
    assert!(c > area("custom", "true", "30.0") && (c - f).abs() < 0.01 * f, "continued: custom {c} m², FM1 {f} m²");

    // burn periods: [0, 10) and [40, 60) min; the loop runs 30 min, its continuation 20 more
    let burn = d.join("burn.input");
    let text = std::fs::read_to_string(d.join("fm1.input")).unwrap();
    std::fs::write(&burn, format!("{text}FARSITE_BURN_PERIODS: 2\n06 01 1200 1210\n06 01 1240 1300\n")).unwrap();
    monitor("fm1.lcp", &burn, "burn");
    for role in ["true", "swh", "sws", "swe"] {
        let (a0, a10, a30) = (area("burn", role, "0.0"), area("burn", role, "10.0"), area("burn", role, "30.0"));
        assert!(a0 > 0.0 && a10 > 1.5 * a0, "{role} grows within the period: {a0} → {a10} m²");
        let always = area("fm1", role, "30.0") / area("fm1", role, "10.0");
        eprintln!("{role} with burn periods: {a0:.0} / {a10:.0} / {a30:.0} m² at 0 / 10 / 30 min; without, × {always:.2} from 10 to 30");
        assert!(always > 1.5, "{role}: without burn periods it grows from 10 to 30 min (× {always})");
        if matches!(role, "true" | "swh") {
            assert_eq!(a30, a10, "{role} holds after the period");
        } else {
            // (the fused estimates move only by what the UAVs see of the held truth)
            assert!((a30 - a10).abs() < 0.03 * a10, "{role} holds after the period: {a10} → {a30} m²");
        }
    }
    let state: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("burn").join("state.json")).unwrap()).unwrap();
    assert_eq!(state["landscape"]["burn_periods_min"], serde_json::json!([[0.0, 10.0], [40.0, 60.0]]));
    let held = continued_truth_area(&d.join("burn"), "10", &d.join("fc_held"));
    let burned = continued_truth_area(&d.join("burn"), "20", &d.join("fc_burned"));
    let a30 = area("burn", "true", "30.0");
    eprintln!("burn periods: the continuation's truth {a30:.0} m² at 30 min, {held:.0} at 40, {burned:.0} at 50");
    assert!((held - a30).abs() < 1e-6 * a30, "the continuation's truth holds in [30, 40): {a30} → {held} m²");
    assert!(burned > 1.2 * held, "and burns again from 40 min: {held} → {burned} m²");
}

/// Dead-fuel moistures conditioned through a `.wxs` station in the loop (the default when the
/// stream has temperatures): the loop's truth is `spread`'s conditioned fire (same steps, same
/// ring), the members follow the conditioned moistures as the estimates do, a continuation
/// conditions again from the station records the state carries (its truth 30 min on is the
/// 60-min loop's), and a state with a broken record names it.
#[test]
fn dead_moistures_are_conditioned_in_the_loop_as_spread_conditions_them() {
    let tmp = tempfile::tempdir().unwrap();
    let wxs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/weather/english.wxs");
    let wxs = wxs.to_str().unwrap();
    let steady = ["--true-wind-log-std", "0", "--true-wind-dir-std-deg", "0", "--backend", "cpu"];
    let monitor = |dir: &Path, minutes: &str, extra: &[&str]| {
        let o = command()
            .args(["monitor", "--landscape", "demo", "--weather", wxs, "--minutes", minutes, "--seed", "5", "--out"])
            .arg(dir)
            .args(steady)
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let last = |dir: &Path, col: &str| -> f64 {
        let text = std::fs::read_to_string(dir.join("metrics.csv")).unwrap();
        let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let i = head.iter().position(|h| *h == col).unwrap();
        text.lines().last().unwrap().split(',').nth(i).unwrap().parse().unwrap()
    };
    let ens = ["--uavs", "1", "--estimator", "ensemble", "--members", "16"];
    let (c30, c60, f60) = (tmp.path().join("c30"), tmp.path().join("c60"), tmp.path().join("f60"));
    let err = monitor(&c60, "60", &ens);
    assert!(err.contains("dead-fuel moistures conditioned"), "{err}");
    monitor(&c30, "30", &ens);
    let mut fixed = ens.to_vec();
    fixed.extend(["--dead-moisture", "fixed"]);
    monitor(&f60, "60", &fixed);
    let s = summary(&c60);
    let dm = &s["landscape"]["dead_moisture"];
    assert_eq!(dm["conditioned"], true, "{dm}");
    assert!(dm["site_classes"].as_u64().unwrap() > 1, "{dm}");
    assert_eq!(dm["station"]["rows"].as_array().unwrap().len(), 3, "{dm}");
    assert!(summary(&f60)["landscape"]["dead_moisture"].is_null());
    // the truth against `spread` with the loop's time step and Ω
    let (dt, omega) = (s["landscape"]["dt_s"].as_f64().unwrap(), s["landscape"]["omega_m"].as_f64().unwrap());
    let spread = |mode: &str| {
        let out = tmp.path().join(format!("spread-{mode}"));
        let o = command()
            .args(["spread", "--landscape", "demo", "--weather", wxs, "--minutes", "60", "--dead-moisture", mode])
            .args(["--dt-s", &dt.to_string(), "--omega-m", &omega.to_string()])
            .args(["--ignition-radius-m", "10", "--ignition-vertices", "16", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        summary(&out)["area_m2"].as_f64().unwrap()
    };
    let (sc, sf) = (spread("conditioned"), spread("fixed"));
    let (tc, tf) = (last(&c60, "true_area_m2"), last(&f60, "true_area_m2"));
    eprintln!("true area at 60 min: loop {tc:.1} / {tf:.1} m², spread {sc:.1} / {sf:.1} m² (conditioned / fixed)");
    assert!((tc - sc).abs() < 1e-6 * sc && (tf - sf).abs() < 1e-6 * sf, "{tc} vs {sc}, {tf} vs {sf}");
    assert!(tc > 1.05 * tf, "the stream's afternoon dries the fuels: {tc} vs {tf}");
    // no UAV: SWE is the members' P50 on the historical wind, as SWH is the model on it; the
    // members' moistures follow conditioning as SWH's do
    let blind = ["--uavs", "0", "--historical", "B", "--estimator", "ensemble", "--members", "16"];
    let (bc, bf) = (tmp.path().join("bc"), tmp.path().join("bf"));
    monitor(&bc, "60", &[&blind[..], &["--moisture-log-std", "0"]].concat());
    monitor(&bf, "60", &[&blind[..], &["--moisture-log-std", "0", "--dead-moisture", "fixed"]].concat());
    let ratio = |d: &Path| last(d, "swe_area_m2") / last(d, "swh_area_m2");
    let (swe_c, swe_f) = (last(&bc, "swe_area_m2"), last(&bf, "swe_area_m2"));
    eprintln!("no UAV, SWE at 60 min: {swe_c:.0} / {swe_f:.0} m²; SWE/SWH {:.4} / {:.4}", ratio(&bc), ratio(&bf));
    assert!(swe_c > 1.05 * swe_f, "{swe_c} vs {swe_f}");
    assert!((ratio(&bc) - ratio(&bf)).abs() < 0.02, "{} vs {}", ratio(&bc), ratio(&bf));
    // the continuation conditions again: its truth at 60 min is the 60-min loop's
    let af = continued_truth_area(&c30, "30", &tmp.path().join("fc"));
    let am = ring_area(&std::fs::read_to_string(c60.join("perimeters.csv")).unwrap(), "role", "true", Some("60.0")).0;
    assert!((af - am).abs() < 1e-3 * am, "forecast truth {af} m², loop truth {am} m²");
    let f: serde_json::Value =
        serde_json::from_slice(&std::fs::read(tmp.path().join("fc").join("forecast.json")).unwrap()).unwrap();
    assert_eq!(f["weather"]["dead_moisture"]["conditioned"], true, "{}", f["weather"]);
    // a broken record in the state names itself
    let state_path = c30.join("state.json");
    let mut state: serde_json::Value = serde_json::from_slice(&std::fs::read(&state_path).unwrap()).unwrap();
    state["landscape"]["dead_moisture"]["station"]["rows"][1][4] = serde_json::json!(140.0);
    std::fs::write(&state_path, serde_json::to_vec(&state).unwrap()).unwrap();
    let err = refused_continuation(&c30, "30", &tmp.path().join("x"));
    assert!(err.contains("landscape.dead_moisture.station.rows[1]"), "{err}");
}

/// A truth on its own fuel map with dead moistures conditioned through a station: the cells
/// only the true map burns (an east-facing slope the map calls rock, a site class of its own)
/// are conditioned as on the true map, so the truth is the one of the same loop run on the true
/// map, vertex for vertex, while the model on the map (SWH) stops at the rock. The members' moistures are
/// those of the map's own most common site class.
#[test]
fn a_truth_on_its_own_fuel_map_conditions_its_own_cells() {
    use firefront::landscape::{lcp::write_lcp, Landscape, LandscapeGrid};
    let tmp = tempfile::tempdir().unwrap();
    let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 600_000.0, y_min_m: 4_200_000.0, cell_m: 30.0 };
    let mut map = Landscape::uniform(grid, 102, 0.0, 0.0);
    for r in 0..100 {
        for c in 40..100 {
            let i = r * 100 + c;
            (map.slope_pct[i], map.aspect_deg[i], map.fuel_model[i]) = (40.0, 90.0, 99);
        }
    }
    let mut truth = map.clone();
    truth.fuel_model.iter_mut().filter(|c| **c == 99).for_each(|c| *c = 103);
    let (map_path, true_path) = (tmp.path().join("map.lcp"), tmp.path().join("true.lcp"));
    std::fs::write(&map_path, write_lcp(&map)).unwrap();
    std::fs::write(&true_path, write_lcp(&truth)).unwrap();
    let wxs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/weather/english.wxs");
    let run = |landscape: &Path, extra: &[&std::ffi::OsStr], name: &str| -> std::path::PathBuf {
        let out = tmp.path().join(name);
        let o = command()
            .args(["monitor", "--landscape"])
            .arg(landscape)
            .args(extra)
            .arg("--weather")
            .arg(&wxs)
            .args(["--true-wind-log-std", "0", "--true-wind-dir-std-deg", "0", "--backend", "cpu"])
            .args(["--ignition-x-m", "601150", "--ignition-y-m", "4201500", "--minutes", "60", "--seed", "5"])
            .args(["--uavs", "1", "--estimator", "ensemble", "--members", "16", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let wrong = run(&map_path, &["--true-landscape".as_ref(), true_path.as_os_str()], "wrong");
    let right = run(&true_path, &[], "right");
    // the truth's rows of perimeters.csv, and the slope's reach
    let rows = |d: &Path, role: &str| -> Vec<String> {
        let text = std::fs::read_to_string(d.join("perimeters.csv")).unwrap();
        let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let k = head.iter().position(|h| *h == "role").unwrap();
        text.lines().skip(1).filter(|l| l.split(',').nth(k) == Some(role)).map(String::from).collect()
    };
    let header = std::fs::read_to_string(wrong.join("perimeters.csv")).unwrap();
    let xk = header.lines().next().unwrap().split(',').position(|h| h == "x_m").unwrap();
    let east = |rows: &[String]| {
        let x = |l: &String| l.split(',').nth(xk).unwrap().parse::<f64>().unwrap();
        rows.iter().map(x).fold(f64::MIN, f64::max)
    };
    let truth_rows = rows(&wrong, "true");
    assert_eq!(truth_rows, rows(&right, "true"), "the truth is the loop's on the true map");
    let dm = &summary(&wrong)["landscape"]["dead_moisture"];
    assert_eq!(dm["conditioned"], true, "{dm}");
    assert_eq!(dm["site_classes"], 2, "the flat and the slope: {dm}");
    assert_eq!(dm["members"]["site_class"]["slope_deg"], 0.0, "the map burns only the flat: {dm}");
    let rock_edge_m = 601_200.0;
    eprintln!("farthest east: truth {:.0} m, SWH {:.0} m", east(&truth_rows), east(&rows(&wrong, "swh")));
    assert!(east(&truth_rows) > rock_edge_m + 60.0, "the truth burns onto the slope: {}", east(&truth_rows));
    assert!(east(&rows(&wrong, "swh")) < rock_edge_m + 30.0, "the model on the map (SWH) stops at the rock");
}

/// A continuation that observes the fire (`forecast --from-monitor DIR --observe FILE`) goes on
/// learning the fuel choices from the loop's latent values (`forecast.json` →
/// `observations.fuel_latents` "loop"); from a state without them it draws them within each
/// member's choice ("drawn"). (Here the loop has every member on GR3 by its end, so both learn
/// the same shares; `fuel_swap::take_carried`'s unit test checks what is taken.)
#[test]
fn an_observing_continuation_learns_on_from_the_loops_latent_values() {
    let tmp = tempfile::tempdir().unwrap();
    // on the flatland fixture's extent, so its .prj places it (observations are WGS84)
    let lcp = |code: u16| common::flatland_lcp(tmp.path(), code);
    let (map, gr3) = (lcp(102), lcp(103));
    let weather = ["--wind-20ft-m-s", "6", "--wind-from-deg", "270", "--fuel-moisture", "6,7,8,60,90"];
    let ok = |o: std::process::Output| {
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let run_dir = tmp.path().join("loop");
    ok(command()
        .args(["monitor", "--landscape"])
        .arg(&map)
        .arg("--true-landscape")
        .arg(&gr3)
        .args(weather)
        .args(["--true-wind-log-std", "0", "--true-wind-dir-std-deg", "0", "--fuel-swap", "0.5"])
        .args(["--ignition-x-m", "900", "--ignition-y-m", "1500", "--uavs", "2", "--minutes", "20", "--seed", "7"])
        .args(["--estimator", "ensemble", "--members", "48", "--backend", "cpu", "--out"])
        .arg(&run_dir)
        .output()
        .unwrap());
    // the true fire at 25 min, as `spread` burns it on GR3, observed
    let truth = tmp.path().join("truth");
    ok(command()
        .args(["spread", "--landscape"])
        .arg(&gr3)
        .args(weather)
        .args(["--minutes", "25", "--snapshot-every-min", "5", "--ignition"])
        .arg(common::start_ring_csv(tmp.path(), 900.0, 1500.0))
        .arg("--out")
        .arg(&truth)
        .output()
        .unwrap());
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(truth.join("perimeters.geojson")).unwrap()).unwrap();
    let f = gj["features"].as_array().unwrap().iter().find(|f| f["properties"]["t_min"] == 25.0).unwrap().clone();
    let obs = tmp.path().join("obs.geojson");
    std::fs::write(&obs, serde_json::json!({ "type": "FeatureCollection", "features": [f] }).to_string()).unwrap();
    let forecast = |name: &str| -> serde_json::Value {
        let out = tmp.path().join(name);
        ok(command()
            .args(["forecast", "--from-monitor"])
            .arg(&run_dir)
            .args(["--horizon-min", "10", "--backend", "cpu", "--observe"])
            .arg(&obs)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap());
        serde_json::from_slice(&std::fs::read(out.join("forecast.json")).unwrap()).unwrap()
    };
    let carried = forecast("carried");
    assert_eq!(carried["observations"]["fuel_latents"], "loop", "{}", carried["observations"]);
    let path = run_dir.join("state.json");
    let mut st: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    st["ensemble"].as_object_mut().unwrap().remove("fuel_choice_orders");
    for m in st["ensemble"]["members"].as_array_mut().unwrap() {
        m.as_object_mut().unwrap().remove("fuel_latents");
    }
    std::fs::write(&path, serde_json::to_vec(&st).unwrap()).unwrap();
    let drawn = forecast("drawn");
    assert_eq!(drawn["observations"]["fuel_latents"], "drawn");
    let shares = |j: &serde_json::Value| j["observations"]["analyses"][0]["fuel_choice_shares"]["102"].clone();
    eprintln!("after the look: from the loop's values {}, drawn {}", shares(&carried), shares(&drawn));
    let total =
        |j: &serde_json::Value| shares(j).as_object().unwrap().values().map(|v| v.as_f64().unwrap()).sum::<f64>();
    assert!((total(&carried) - 1.0).abs() < 1e-9 && (total(&drawn) - 1.0).abs() < 1e-9);
}

/// Moistures learned per fuel model (the default on a landscape of several models): on a flat
/// mosaic of GR2 and SH5 blocks whose moisture forecast is too wet for the grass (× 1.4) and too
/// dry for the shrubs (× 0.7), each model's factors move toward the truth (1/1.4 and 1/0.7) and
/// SWE is far closer to the truth than with one pair for all models, which cannot be right for
/// both; the state carries a pair per model, a forecast continues from it, and a state whose
/// pairs do not fit its models exits 2 naming the key.
/// A flat 6 × 6 km mosaic of 300-m GR2 (102) and SH5 (145) blocks, south-west corner at
/// (500 km, 4100 km), written as an `.lcp` in `dir`.
fn mosaic_lcp(dir: &Path) -> std::path::PathBuf {
    use firefront::landscape::{Landscape, LandscapeGrid};
    let grid = LandscapeGrid { ncols: 200, nrows: 200, x_min_m: 500_000.0, y_min_m: 4_100_000.0, cell_m: 30.0 };
    let mut land = Landscape::uniform(grid, 102, 0.0, 0.0);
    for (i, code) in land.fuel_model.iter_mut().enumerate() {
        let (col, row) = (i % 200, i / 200);
        if (col / 10 + row / 10) % 2 == 1 {
            *code = 145; // 300-m blocks
        }
    }
    let lcp = dir.join("mosaic.lcp");
    std::fs::write(&lcp, firefront::landscape::lcp::write_lcp(&land)).unwrap();
    lcp
}

#[test]
fn moistures_are_learned_per_fuel_model() {
    let tmp = tempfile::tempdir().unwrap();
    let lcp = mosaic_lcp(tmp.path());
    let monitor = |dir: &Path, extra: &[&str]| {
        let o = command()
            .args(["monitor", "--landscape"])
            .arg(&lcp)
            .args(["--wind-20ft-m-s", "6", "--wind-from-deg", "250", "--fuel-moisture", "6,7,8,60,90"])
            .args(["--ignition-x-m", "502000", "--ignition-y-m", "4102000", "--uavs", "2", "--minutes", "30"])
            .args(["--seed", "5", "--estimator", "ensemble", "--members", "32", "--backend", "cpu"])
            .args(["--moisture-forecast-factor", "1.4,1.4;145=0.7,0.7", "--out"])
            .arg(dir)
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        // the summary on stdout names what was learned
        let stdout = String::from_utf8_lossy(&o.stdout);
        let one_pair = extra.contains(&"--moisture-model-correlation");
        let said = if one_pair { "  learned moisture factors: dead ×" } else { "     145: dead ×" };
        assert!(stdout.contains(said), "{stdout}");
        summary(dir)
    };
    let (per_model, shared) = (tmp.path().join("per-model"), tmp.path().join("shared"));
    let s = monitor(&per_model, &[]);
    let one = monitor(&shared, &["--moisture-model-correlation", "1"]);
    // where the UAVs fly to the members' disagreement, most FOVs hold both models: each model's
    // part of a look teaches its own factors (pooled, the grass's and the shrub's opposite
    // misses cancelled: here 0.06, against 0.50 per (FOV, model) with the moisture drift)
    let steered = monitor(&tmp.path().join("steered"), &["--planner", "uncertainty"]);
    let coverage = steered["band_coverage"].as_f64().unwrap();
    eprintln!("band coverage with the uncertainty planner: {coverage:.2}");
    assert!(coverage > 0.25, "{coverage}");
    let by_model = &s["ensemble"]["final_moisture_factors"]["by_model"];
    let live = |code: u64| {
        by_model.as_array().unwrap().iter().find(|m| m["fuel_model"] == code).unwrap()["live_mean"].as_f64().unwrap()
    };
    let (grass, shrub) = (live(102), live(145));
    eprintln!("learned live factors: GR2 {grass:.3} (truth 0.714), SH5 {shrub:.3} (truth 1.429)");
    assert!(grass < 0.8 && shrub > 1.25, "GR2 {grass}, SH5 {shrub}");
    assert!(one["ensemble"]["final_moisture_factors"]["by_model"].is_null(), "one pair: no per-model factors");
    let e = |s: &serde_json::Value| s["E_swe_m"].as_f64().unwrap();
    eprintln!("E_swe: per model {:.2} m, one pair {:.2} m", e(&s), e(&one));
    assert!(e(&s) < 0.5 * e(&one), "per model {} m, one pair {} m", e(&s), e(&one));
    assert_eq!(s["landscape"]["moisture_group_codes"], serde_json::json!([102, 145]));
    assert_eq!(s["landscape"]["moisture_forecast_factor_by_model"], serde_json::json!({"145": [0.7, 0.7]}));
    // the state: a pair per model for each member; the continuation starts from them
    let st: serde_json::Value = serde_json::from_slice(&std::fs::read(per_model.join("state.json")).unwrap()).unwrap();
    let pairs = &st["ensemble"]["members"][3]["moisture_factors"];
    assert_eq!(pairs.as_array().map(Vec::len), Some(2), "{pairs}");
    let fc = tmp.path().join("fc");
    let area = continued_truth_area(&per_model, "10", &fc);
    assert!(area > 0.0);
    let f: serde_json::Value = serde_json::from_slice(&std::fs::read(fc.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(f["weather"]["start"], "ensemble", "{}", f["weather"]);
    // a member with one pair where the others have two
    let mut bad = st.clone();
    bad["ensemble"]["members"][5]["moisture_factors"] = serde_json::json!([1.0, 1.0]);
    std::fs::write(per_model.join("state.json"), serde_json::to_vec(&bad).unwrap()).unwrap();
    let err = refused_continuation(&per_model, "10", &tmp.path().join("x"));
    assert!(err.contains("ensemble.members[5].moisture_factors"), "{err}");
    let mut bad = st.clone();
    for m in bad["ensemble"]["members"].as_array_mut().unwrap() {
        m["moisture_factors"] = serde_json::json!([[1.0, 1.0]]);
    }
    std::fs::write(per_model.join("state.json"), serde_json::to_vec(&bad).unwrap()).unwrap();
    let err = refused_continuation(&per_model, "10", &tmp.path().join("y"));
    assert!(err.contains("moisture_group_codes"), "{err}");
}

#[test]
fn true_moistures_by_place_and_the_members_local_r_factors_that_learn_them() {
    let tmp = tempfile::tempdir().unwrap();
    let lcp = mosaic_lcp(tmp.path());
    let monitor = |dir: &Path, minutes: &str, extra: &[&str]| {
        let o = command()
            .args(["monitor", "--landscape"])
            .arg(&lcp)
            .args(["--wind-20ft-m-s", "6", "--wind-from-deg", "250", "--fuel-moisture", "6,7,8,60,90"])
            .args(["--uavs", "2", "--minutes", minutes, "--seed", "5", "--estimator", "ensemble"])
            .args(["--members", "32", "--backend", "cpu", "--out"])
            .arg(dir)
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        summary(dir)
    };
    let by_place = ["--true-moisture-log-std", "0.3"];
    let (plain, learned) = (tmp.path().join("plain"), tmp.path().join("learned"));
    // (the old name of --local-log-std still works)
    let p = monitor(&plain, "30", &[&by_place[..], &["--local-ros-log-std", "0"]].concat());
    // by default the local factors act on the moistures (σ 0.3)
    let l = monitor(&learned, "30", &by_place);
    let on_rate = tmp.path().join("on_rate");
    let rr = monitor(&on_rate, "30", &[&by_place[..], &["--local-factor", "rate"]].concat());
    // the truth burns by its moistures at each place (not the given ones): the same truth with
    // or without the members' factors, another without the factor by place
    let uniform = monitor(&tmp.path().join("uniform"), "30", &[]);
    let area = |s: &serde_json::Value| s["final_true_area_m2"].as_f64().unwrap();
    assert_eq!((area(&p), area(&rr)), (area(&l), area(&l)));
    assert!((area(&p) - area(&uniform)).abs() > 0.01 * area(&uniform), "{} vs {}", area(&p), area(&uniform));
    assert_eq!(l["landscape"]["true_moisture_by_place"], serde_json::json!({"log_std": 0.3, "length_m": 2000.0}));
    assert_eq!(uniform["landscape"]["true_moisture_by_place"]["log_std"], 0.0);
    let local = |s: &serde_json::Value| {
        (s["landscape"]["local_factor"].as_str().map(str::to_string), s["landscape"]["local_ros_log_std"].as_f64())
    };
    assert_eq!(local(&l), (Some("moisture".into()), Some(0.3)));
    assert_eq!(local(&rr), (Some("rate".into()), Some(0.15)));
    assert_eq!(local(&p).1, Some(0.0));
    // the members' local factors learn the error by place where the UAVs look: a lower front
    // CRPS and a wider band, on the rate or the moistures (here within 3 % of each other: a
    // 30-min run with 32 members; on 12 development seeds of a 60-min run with 128 members the
    // moisture factors lower the CRPS 9–25 % below the rate factors', and those 5–35 % below
    // none: docs/monitor-landscape.md → *Moistures by place*)
    let (crps, cov) = (
        |s: &serde_json::Value| s["crps_front_m"].as_f64().unwrap(),
        |s: &serde_json::Value| s["band_coverage"].as_f64().unwrap(),
    );
    eprintln!(
        "front CRPS {:.2} (none) / {:.2} (rate) / {:.2} (moisture) m, coverage {:.2} / {:.2} / {:.2}",
        crps(&p),
        crps(&rr),
        crps(&l),
        cov(&p),
        cov(&rr),
        cov(&l)
    );
    assert!(
        crps(&rr) < crps(&p) && cov(&rr) > cov(&p),
        "rate: CRPS {} / {} m, coverage {} / {}",
        crps(&rr),
        crps(&p),
        cov(&rr),
        cov(&p)
    );
    assert!(
        crps(&l) < crps(&p) && cov(&l) > cov(&p) + 0.05,
        "moisture: CRPS {} / {} m, coverage {} / {}",
        crps(&l),
        crps(&p),
        cov(&l),
        cov(&p)
    );
    assert_ne!(crps(&l), crps(&rr));
    // (a copy of the loop's files, whose state the checks below edit)
    let on_moisture = tmp.path().join("on_moisture");
    std::fs::create_dir(&on_moisture).unwrap();
    for f in std::fs::read_dir(&learned).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, on_moisture.join(f.file_name().unwrap())).unwrap();
    }
    // its continuation: the loop's truth, and members whose factors still act on the moistures
    // (the same state read as rate factors forecasts otherwise)
    let (fm, fr) = (tmp.path().join("fm"), tmp.path().join("fr"));
    let a_m = continued_truth_area(&on_moisture, "30", &fm);
    let mut st_m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(on_moisture.join("state.json")).unwrap()).unwrap();
    assert_eq!(st_m["landscape"]["local_factor"], "moisture");
    st_m["landscape"]["local_factor"] = serde_json::json!("rate");
    std::fs::write(on_moisture.join("state.json"), serde_json::to_vec(&st_m).unwrap()).unwrap();
    let a_r = continued_truth_area(&on_moisture, "30", &fr);
    assert_eq!(a_m, a_r, "the same truth");
    let p50 = |d: &Path| std::fs::read(d.join("arrival_p50_min.asc")).unwrap();
    assert_ne!(p50(&fm), p50(&fr), "the continuation ignores landscape.local_factor");
    st_m["landscape"]["local_factor"] = serde_json::json!("wet");
    std::fs::write(on_moisture.join("state.json"), serde_json::to_vec(&st_m).unwrap()).unwrap();
    let err = refused_continuation(&on_moisture, "10", &tmp.path().join("w"));
    assert!(err.contains("landscape.local_factor") && err.contains("1 problem(s)"), "{err}");
    let st: serde_json::Value = serde_json::from_slice(&std::fs::read(learned.join("state.json")).unwrap()).unwrap();
    assert_eq!(st["ensemble"]["prior"]["local_log_std"], 0.3, "{}", st["ensemble"]["prior"]);
    // the continuation's truth is the loop's: a 30-min forecast from the 30-min state ends where
    // the 60-min loop's truth does
    let m60 = tmp.path().join("m60");
    monitor(&m60, "60", &by_place);
    let fc = tmp.path().join("fc");
    let af = continued_truth_area(&learned, "30", &fc);
    let mc = std::fs::read_to_string(m60.join("perimeters.csv")).unwrap();
    let (am, _) = ring_area(&mc, "role", "true", Some("60.0"));
    assert!((af - am).abs() < 1e-3 * am, "forecast truth {af} m², loop truth {am} m²");
    // a state whose factor by place is out of range is refused, naming the key
    let mut bad = st.clone();
    bad["landscape"]["true_moisture_by_place"] = serde_json::json!({"log_std": 7.0, "length_m": 2000.0});
    std::fs::write(learned.join("state.json"), serde_json::to_vec(&bad).unwrap()).unwrap();
    let err = refused_continuation(&learned, "10", &tmp.path().join("x"));
    assert!(err.contains("landscape.true_moisture_by_place"), "{err}");
    // one bad landscape key is one problem (the rings are still read in the landscape's frame)
    assert!(err.contains("1 problem(s)"), "{err}");
    // and flags out of range, or without --landscape
    for (flag, v) in [
        ("--true-moisture-log-std", "1.5"),
        ("--local-log-std", "-0.1"),
        ("--local-log-std", "NaN"),
        ("--max-dt-s", "0"),
        ("--max-dt-s", "inf"),
        ("--local-factor", "wet"),
    ] {
        let o = command()
            .args(["monitor", "--landscape", "demo", "--minutes", "2", flag, v, "--out"])
            .arg(tmp.path().join("y"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {v}: {err}");
        assert!(err.contains(flag), "{flag} {v}: {err}");
    }
    // --max-dt-s bounds the step (a whole number of steps a minute)
    for (max, dt) in [("1.5", 1.5), ("0.7", 60.0 / 86.0)] {
        let d = tmp.path().join(format!("dt{max}"));
        let o = command()
            .args(["monitor", "--landscape", "demo", "--minutes", "1", "--uavs", "1", "--max-dt-s", max, "--out"])
            .arg(&d)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(summary(&d)["dt_s"].as_f64(), Some(dt), "--max-dt-s {max}");
    }
    let o = command()
        .args(["monitor", "--minutes", "2", "--true-moisture-log-std", "0.2", "--out"])
        .arg(tmp.path().join("z"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--true-moisture-log-std"), "{err}");
}

/// `--true-landscape FILE`: the truth burns another fuel map's codes (the map SWS, SWH and the
/// members know is wrong). A true map equal to the map writes the bytes of none; a truth on GR3
/// under a GR2 map burns what `spread` burns on GR3, in the loop and on into a continuation
/// (`landscape.true_landscape` in the state; the same state without it continues on GR2);
/// `--fuel-swap P` gives the members fuel swaps, which the state keeps (P, and each member's
/// choices) for a continuation. A true map on another grid, a bad state key, or P out of [0, 1]
/// exits 2 naming it.
#[test]
fn a_truth_on_its_own_fuel_map_and_members_that_swap_fuel_models() {
    use firefront::landscape::{lcp::write_lcp, Landscape, LandscapeGrid};
    let tmp = tempfile::tempdir().unwrap();
    let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 600_000.0, y_min_m: 4_200_000.0, cell_m: 30.0 };
    let lcp = |name: &str, grid: LandscapeGrid, code: u16| {
        let p = tmp.path().join(name);
        std::fs::write(&p, write_lcp(&Landscape::uniform(grid, code, 0.0, 0.0))).unwrap();
        p
    };
    let (map, same, gr3) = (lcp("gr2.lcp", grid, 102), lcp("same.lcp", grid, 102), lcp("gr3.lcp", grid, 103));
    let other_grid = lcp("small.lcp", LandscapeGrid { ncols: 50, ..grid }, 103);
    let weather = ["--wind-20ft-m-s", "6", "--wind-from-deg", "270", "--fuel-moisture", "6,7,8,60,90"];
    let steady = ["--true-wind-log-std", "0", "--true-wind-dir-std-deg", "0"];
    let ignition = ["--ignition-x-m", "600900", "--ignition-y-m", "4201500"];
    let monitor = |dir: &Path, extra: &[&str]| -> std::process::Output {
        command()
            .args(["monitor", "--landscape"])
            .arg(&map)
            .args(weather)
            .args(steady)
            .args(ignition)
            .args(["--uavs", "2", "--minutes", "20", "--seed", "5", "--estimator", "ensemble"])
            .args(["--members", "16", "--backend", "cpu", "--out"])
            .arg(dir)
            .args(extra)
            .output()
            .unwrap()
    };
    let ok = |o: std::process::Output| assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (plain, copy, wrong, swaps) =
        (tmp.path().join("plain"), tmp.path().join("copy"), tmp.path().join("wrong"), tmp.path().join("swaps"));
    ok(monitor(&plain, &[]));
    let s = |p: &Path| p.display().to_string();
    ok(monitor(&copy, &["--true-landscape", &s(&same)]));
    for f in ["metrics.csv", "perimeters.csv", "uavs.csv"] {
        assert_eq!(std::fs::read(plain.join(f)).unwrap(), std::fs::read(copy.join(f)).unwrap(), "{f}");
    }
    ok(monitor(&wrong, &["--true-landscape", &s(&gr3)]));
    // `spread` on the true map from the loop's start ring (10 m, 16 vertices)
    let spread_m2 = |minutes: &str, name: &str| -> f64 {
        let rc = common::start_ring_csv(tmp.path(), 600_900.0, 4_201_500.0);
        let out = tmp.path().join(name);
        let o = command()
            .args(["spread", "--landscape"])
            .arg(&gr3)
            .args(weather)
            .args(["--minutes", minutes, "--ignition"])
            .arg(&rc)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        ok(o);
        summary(&out)["area_m2"].as_f64().unwrap()
    };
    let area = |d: &Path| summary(d)["final_true_area_m2"].as_f64().unwrap();
    let (on_gr3, on_map) = (spread_m2("20", "sp20"), area(&plain));
    eprintln!("true area at 20 min: on GR3 {:.0} m² (spread {on_gr3:.0}), on the map {on_map:.0}", area(&wrong));
    assert!((area(&wrong) - on_gr3).abs() < 0.05 * on_gr3, "{} against spread's {on_gr3}", area(&wrong));
    assert!(area(&wrong) > 1.3 * on_map, "GR3 outruns GR2: {} against {on_map}", area(&wrong));
    let state = |d: &Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(d.join("state.json")).unwrap()).unwrap()
    };
    let st = state(&wrong);
    let canonical = std::fs::canonicalize(&gr3).unwrap().display().to_string();
    assert_eq!(st["landscape"]["true_landscape"], serde_json::json!(canonical));
    assert_eq!(state(&plain)["landscape"]["true_landscape"], serde_json::Value::Null);
    // the continuation's truth goes on burning GR3 (10 more minutes: spread's 30-min area)
    let on_gr3_30 = spread_m2("30", "sp30");
    let fw = tmp.path().join("fw");
    let a30 = continued_truth_area(&wrong, "10", &fw);
    assert!((a30 - on_gr3_30).abs() < 0.05 * on_gr3_30, "continued truth {a30} against spread's {on_gr3_30}");
    let mut edited = st.clone();
    edited["landscape"]["true_landscape"] = serde_json::Value::Null;
    std::fs::write(wrong.join("state.json"), serde_json::to_vec(&edited).unwrap()).unwrap();
    let a30_map = continued_truth_area(&wrong, "10", &tmp.path().join("fm"));
    assert!(a30_map < 0.8 * a30, "without the true map the truth continues on GR2: {a30_map} against {a30}");
    for (key, v) in [("true_landscape", serde_json::json!(5)), ("fuel_swap_probability", serde_json::json!(2.0))] {
        let mut bad = st.clone();
        bad["landscape"][key] = v;
        std::fs::write(wrong.join("state.json"), serde_json::to_vec(&bad).unwrap()).unwrap();
        let err = refused_continuation(&wrong, "10", &tmp.path().join("x"));
        assert!(err.contains(&format!("landscape.{key}")) && err.contains("1 problem(s)"), "{err}");
    }
    std::fs::write(wrong.join("state.json"), serde_json::to_vec(&st).unwrap()).unwrap();
    // members with fuel swaps: another ensemble on the same truth; the state keeps P, and a
    // continuation honours it (the same state read without swaps forecasts otherwise)
    ok(monitor(&swaps, &["--true-landscape", &s(&gr3), "--fuel-swap", "1", "--keep-fuel-choices"]));
    assert_eq!(area(&swaps), area(&wrong), "the same truth");
    assert_ne!(summary(&swaps)["E_swe_m"], summary(&wrong)["E_swe_m"]);
    let sw = state(&swaps);
    assert_eq!(sw["landscape"]["fuel_swap_probability"], 1.0);
    assert_eq!(st["landscape"]["fuel_swap_probability"], 0.0);
    let (f1, f0) = (tmp.path().join("f1"), tmp.path().join("f0"));
    continued_truth_area(&swaps, "10", &f1);
    let mut none = sw.clone();
    none["landscape"]["fuel_swap_probability"] = serde_json::json!(0.0);
    std::fs::write(swaps.join("state.json"), serde_json::to_vec(&none).unwrap()).unwrap();
    continued_truth_area(&swaps, "10", &f0);
    let p50 = |d: &Path| std::fs::read(d.join("arrival_p50_min.asc")).unwrap();
    assert_ne!(p50(&f1), p50(&f0), "the continuation ignores landscape.fuel_swap_probability");
    // fresh members about the SWS perimeter (`--start sws`) draw their swaps at the loop's P
    let fresh = |name: &str| -> std::path::PathBuf {
        let out = tmp.path().join(name);
        let o = command()
            .args(["forecast", "--from-monitor"])
            .arg(&swaps)
            .args(["--start", "sws", "--members", "16", "--horizon-min", "10", "--backend", "cpu", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let s0 = fresh("s0");
    std::fs::write(swaps.join("state.json"), serde_json::to_vec(&sw).unwrap()).unwrap();
    let s1 = fresh("s1");
    assert_ne!(p50(&s1), p50(&s0), "fresh members ignore landscape.fuel_swap_probability");
    // each member's choices are in the state (P = 1: GR2 burns as GR1 or GR3), and a
    // continuation burns what they say: every member on GR1 burns less than every one on GR3
    let members = sw["ensemble"]["members"].as_array().unwrap().clone();
    for m in &members {
        let c = &m["fuel_models"];
        assert!(c == &serde_json::json!([[102, 101]]) || c == &serde_json::json!([[102, 103]]), "{c}");
    }
    // the choices are the seed's draws (with --keep-fuel-choices a member keeps its choice
    // for the run)
    for (m, member) in members.iter().enumerate() {
        let drawn = firefront::ensemble::fuel_swap::member_model(5, m as u64, 102, 1.0, &[]);
        assert_eq!(member["fuel_models"], serde_json::json!([[102, drawn]]), "member {m}");
    }
    let burned_as = |code: u16, name: &str| -> f64 {
        let mut all = sw.clone();
        for m in all["ensemble"]["members"].as_array_mut().unwrap() {
            m["fuel_models"] = serde_json::json!([[102, code]]);
        }
        std::fs::write(swaps.join("state.json"), serde_json::to_vec(&all).unwrap()).unwrap();
        let out = tmp.path().join(name);
        continued_truth_area(&swaps, "10", &out);
        let p = firefront::field::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
        p.values.iter().filter(|&&v| v > 0.0).sum::<f64>() * p.cellsize_m * p.cellsize_m
    };
    let (as_gr1, as_gr3) = (burned_as(101, "g1"), burned_as(103, "g3"));
    assert!(as_gr1 < 0.8 * as_gr3, "members' mean burned area as GR1 {as_gr1} m², as GR3 {as_gr3} m²");
    let mut bad = sw.clone();
    bad["ensemble"]["members"][0]["fuel_models"] = serde_json::json!([[102, 104]]);
    std::fs::write(swaps.join("state.json"), serde_json::to_vec(&bad).unwrap()).unwrap();
    let err = refused_continuation(&swaps, "10", &tmp.path().join("x"));
    assert!(err.contains("ensemble.members[0].fuel_models") && err.contains("1 problem(s)"), "{err}");
    // refused: a true map on another grid, one that is not there, P out of range
    let bad = tmp.path().join("bad");
    for (extra, needle) in [
        (vec!["--true-landscape".to_string(), s(&other_grid)], "--true-landscape".to_string()),
        (vec!["--true-landscape".to_string(), "/nonexistent/true.lcp".into()], "/nonexistent/true.lcp".into()),
        (vec!["--fuel-swap".to_string(), "1.5".into()], "--fuel-swap".into()),
        (vec!["--fuel-swap".to_string(), "nan".into()], "--fuel-swap".into()),
    ] {
        let extra: Vec<&str> = extra.iter().map(String::as_str).collect();
        let o = monitor(&bad, &extra);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(&needle), "{extra:?}: {err}");
    }
    // and without --landscape
    let o = command().args(["monitor", "--true-landscape"]).arg(&gr3).arg("--out").arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--true-landscape"));
}

/// Members that learn their fuel choices (`--fuel-swap` without `--keep-fuel-choices`): under a
/// GR2 map whose truth burns GR3, the seen fronts move the members' choices to GR3 (the prior
/// gives it a quarter of them at P 0.5, as GR1); where the map is right, fewer members end on a
/// neighbour than the prior's half. The members' shares in summary.json are their choices in
/// state.json, which a continuation burns.
#[test]
fn members_learn_their_fuel_choices_from_the_seen_fronts() {
    use firefront::landscape::{lcp::write_lcp, Landscape, LandscapeGrid};
    let tmp = tempfile::tempdir().unwrap();
    let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 600_000.0, y_min_m: 4_200_000.0, cell_m: 30.0 };
    let lcp = |name: &str, code: u16| {
        let p = tmp.path().join(name);
        std::fs::write(&p, write_lcp(&Landscape::uniform(grid, code, 0.0, 0.0))).unwrap();
        p
    };
    let (map, gr3) = (lcp("gr2.lcp", 102), lcp("gr3.lcp", 103));
    let monitor = |dir: &Path, extra: &[&str]| -> std::process::Output {
        command()
            .args(["monitor", "--landscape"])
            .arg(&map)
            .args(["--wind-20ft-m-s", "6", "--wind-from-deg", "270", "--fuel-moisture", "6,7,8,60,90"])
            .args(["--true-wind-log-std", "0", "--true-wind-dir-std-deg", "0"])
            .args(["--ignition-x-m", "600900", "--ignition-y-m", "4201500"])
            .args(["--uavs", "2", "--minutes", "20", "--seed", "7", "--estimator", "ensemble"])
            .args(["--members", "48", "--backend", "cpu", "--out"])
            .arg(dir)
            .args(extra)
            .output()
            .unwrap()
    };
    let ok = |o: std::process::Output| assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = |name: &str| tmp.path().join(name);
    let truth_gr3 = ["--true-landscape".to_string(), gr3.display().to_string()];
    let truth_gr3: Vec<&str> = truth_gr3.iter().map(String::as_str).chain(["--fuel-swap", "0.5"]).collect();
    ok(monitor(&t("learned"), &truth_gr3));
    ok(monitor(&t("kept"), &[truth_gr3.as_slice(), &["--keep-fuel-choices"]].concat()));
    ok(monitor(&t("right"), &["--fuel-swap", "0.5"]));
    // the share of members burning GR2 as `code`, from the state's choices
    let share = |dir: &Path, code: u16| -> f64 {
        let st: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("state.json")).unwrap()).unwrap();
        let members = st["ensemble"]["members"].as_array().unwrap().clone();
        let on = |m: &serde_json::Value| match m["fuel_models"].as_array() {
            Some(c) if !c.is_empty() => c.contains(&serde_json::json!([102, code])),
            _ => code == 102,
        };
        members.iter().filter(|m| on(m)).count() as f64 / members.len() as f64
    };
    let (learned, kept) = (share(&t("learned"), 103), share(&t("kept"), 103));
    eprintln!(
        "members on GR3 at 20 min: learned {learned:.2}, kept {kept:.2}; right map: on GR2 {:.2}",
        share(&t("right"), 102)
    );
    assert!(learned > 0.6 && learned > kept + 0.25, "learned {learned}, kept {kept}");
    assert!(share(&t("right"), 102) > 0.6, "the right map: {} on GR2", share(&t("right"), 102));
    // summary.json's shares are the state's, and count the changes; kept choices report none
    let sm = summary(&t("learned"));
    let e = &sm["ensemble"];
    let gr2 = e["final_fuel_choices"].as_array().unwrap().iter().find(|c| c["fuel_model"] == 102).unwrap().clone();
    let shares: Vec<(u64, f64)> = gr2["burned_as"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| (b["fuel_model"].as_u64().unwrap(), b["share"].as_f64().unwrap()))
        .collect();
    assert_eq!(shares.iter().map(|s| s.0).collect::<Vec<_>>(), vec![101, 102, 103], "slowest first");
    assert!((shares[2].1 - learned).abs() < 1e-12 && (shares.iter().map(|s| s.1).sum::<f64>() - 1.0).abs() < 1e-9);
    assert!(e["fuel_choice_changes"].as_u64().unwrap() > 0);
    let ek = &summary(&t("kept"))["ensemble"];
    assert!(ek.get("final_fuel_choices").is_none() && ek.get("fuel_choice_changes").is_none(), "{ek}");
    // the learned run's forecast from its end burns more than the kept one's (its members burn GR3)
    let burned = |dir: &Path, name: &str| -> f64 {
        let out = t(name);
        continued_truth_area(dir, "10", &out);
        let p = firefront::field::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
        p.values.iter().filter(|&&v| v > 0.0).sum::<f64>() * p.cellsize_m * p.cellsize_m
    };
    let (bl, bk) = (burned(&t("learned"), "fl"), burned(&t("kept"), "fk"));
    assert!(bl > bk, "members' mean burned area in the 10 min after: learned {bl} m², kept {bk} m²");
    // a landscape loop's continuation keeps its learned wind offsets longer than the paper's
    // (120 min against 30: the landscape's historical wind is biased for the whole run); the
    // flag wins
    let memory = |dir: &Path| -> serde_json::Value {
        let j: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.join("forecast.json")).unwrap()).unwrap();
        j["weather"]["parameter_memory_min"].clone()
    };
    assert_eq!(memory(&t("fl")), serde_json::json!({ "ros_min": null, "wind_min": 120.0 }));
    let o = command()
        .args(["forecast", "--from-monitor"])
        .arg(t("learned"))
        .args(["--horizon-min", "10", "--backend", "cpu", "--wind-memory-min", "30", "--out"])
        .arg(t("f30"))
        .output()
        .unwrap();
    ok(o);
    assert_eq!(memory(&t("f30"))["wind_min"], 30.0);
    let p50 = |d: &Path| std::fs::read(d.join("arrival_p50_min.asc")).unwrap();
    assert_ne!(p50(&t("f30")), p50(&t("fl")), "the memory changes the forecast");
    // the state keeps the learned latent values and each model's order (slowest first), and
    // each member's values make its choices; a kept run's state has neither
    let state = |dir: &Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(dir.join("state.json")).unwrap()).unwrap()
    };
    let st = state(&t("learned"));
    assert_eq!(st["ensemble"]["fuel_choice_orders"], serde_json::json!([[102, [101, 102, 103]]]));
    for m in st["ensemble"]["members"].as_array().unwrap() {
        let z = m["fuel_latents"].as_array().unwrap();
        assert_eq!(z.len(), 1, "{m}");
        let burned = m["fuel_models"].as_array().filter(|c| !c.is_empty()).map_or(102, |c| c[0][1].as_u64().unwrap());
        let chosen =
            firefront::ensemble::fuel_swap::choice_of_latent(102, z[0].as_f64().unwrap(), 0.5, &[101, 102, 103]);
        assert_eq!(chosen as u64, burned, "{m}");
    }
    let sk = state(&t("kept"));
    assert!(sk["ensemble"].get("fuel_choice_orders").is_none());
    assert!(sk["ensemble"]["members"].as_array().unwrap().iter().all(|m| m.get("fuel_latents").is_none()));
    // a continuation refuses values that do not make the members' choices, and bad orders
    let path = t("learned").join("state.json");
    let z0 = st["ensemble"]["members"][0]["fuel_latents"][0].as_f64().unwrap();
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let edits: [(&str, Edit); 3] = [
        (
            "ensemble.members[0].fuel_latents[0]",
            Box::new(move |v| {
                v["ensemble"]["members"][0]["fuel_latents"][0] = serde_json::json!(if z0 > 0.0 { -4.0 } else { 4.0 })
            }),
        ),
        (
            "ensemble.fuel_choice_orders",
            Box::new(|v| v["ensemble"]["fuel_choice_orders"] = serde_json::json!([[102, [101, 104]]])),
        ),
        (
            "ensemble.members[1].fuel_latents",
            Box::new(|v| v["ensemble"]["members"][1]["fuel_latents"] = serde_json::json!([1e9])),
        ),
    ];
    for (key, edit) in edits {
        let mut bad = st.clone();
        edit(&mut bad);
        std::fs::write(&path, serde_json::to_vec(&bad).unwrap()).unwrap();
        let err = refused_continuation(&t("learned"), "10", &t("x"));
        assert!(err.contains(key) && err.contains("1 problem(s)"), "{key}: {err}");
    }
    std::fs::write(&path, serde_json::to_vec(&st).unwrap()).unwrap();
    // --keep-fuel-choices needs swaps to keep, and a landscape
    for extra in [vec!["--keep-fuel-choices", "--fuel-swap", "0"], vec!["--keep-fuel-choices"]] {
        let o = monitor(&t("bad"), &extra);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("--keep-fuel-choices") && err.contains("--fuel-swap"), "{err}");
    }
    let o = command().args(["monitor", "--keep-fuel-choices", "--out"]).arg(t("bad")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--keep-fuel-choices"));
}

/// The rings of `role` at minute `t` in a loop's `perimeters.csv`, by fire (a file without a
/// `fire` column holds fire 0 only).
fn fires_at(csv: &str, role: &str, t: &str) -> Vec<Vec<(f64, f64)>> {
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = |c: &str| head.iter().position(|h| *h == c);
    let (ix, iy, fire) = (at("x_m").unwrap(), at("y_m").unwrap(), at("fire"));
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    for c in csv.lines().skip(1).map(|l| l.split(',').collect::<Vec<_>>()).filter(|c| c[0] == t && c[1] == role) {
        let k: usize = fire.map_or(0, |i| c[i].parse().unwrap());
        if out.len() <= k {
            out.resize(k + 1, Vec::new());
        }
        out[k].push((c[ix].parse().unwrap(), c[iy].parse().unwrap()));
    }
    out
}

fn shoelace(r: &[(f64, f64)]) -> f64 {
    let n = r.len();
    0.5 * (0..n).map(|i| r[i].0 * r[(i + 1) % n].1 - r[(i + 1) % n].0 * r[i].1).sum::<f64>().abs()
}

#[test]
fn the_loop_follows_each_of_several_fires() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    // two ignition points 1.8 km apart on the demo's grass, and one of them alone
    let (a, b) = ((X0 + 1500.0, Y0 + 1500.0), (X0 + 3200.0, Y0 + 1000.0));
    std::fs::write(d.join("two.csv"), format!("fire,x_m,y_m\n1,{},{}\n2,{},{}\n", a.0, a.1, b.0, b.1)).unwrap();
    std::fs::write(d.join("one.csv"), format!("x_m,y_m\n{},{}\n", a.0, a.1)).unwrap();
    let loop_run = |file: &str, out: &str, extra: &[&str]| {
        let o = command()
            .args(["monitor", "--landscape", "demo", "--minutes", "40", "--uavs", "3", "--seed", "5", "--ignition"])
            .arg(d.join(file))
            .arg("--out")
            .arg(d.join(out))
            .args(extra)
            .output()
            .unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
    };
    let (code, e) = loop_run("two.csv", "two", &[]);
    assert_eq!(code, Some(0), "{e}");
    // the same bytes on one thread as on two
    let o = command()
        .env("RAYON_NUM_THREADS", "1")
        .args(["monitor", "--landscape", "demo", "--minutes", "40", "--uavs", "3", "--seed", "5", "--ignition"])
        .arg(d.join("two.csv"))
        .arg("--out")
        .arg(d.join("two-1t"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in ["metrics.csv", "perimeters.csv", "uavs.csv", "state.json", "perimeters.geojson"] {
        let read = |dir: &str| std::fs::read(d.join(dir).join(name)).unwrap();
        assert_eq!(read("two"), read("two-1t"), "{name}: 1 thread against 2");
    }
    let perims = std::fs::read_to_string(d.join("two").join("perimeters.csv")).unwrap();
    assert!(perims.lines().next().unwrap().ends_with(",fire"), "a fire column");
    // both true fires start at their points, each the 10-m circle
    let start = fires_at(&perims, "true", "0.0");
    assert_eq!(start.len(), 2);
    for (ring, p) in start.iter().zip([a, b]) {
        let n = ring.len() as f64;
        let c = (ring.iter().map(|q| q.0).sum::<f64>() / n, ring.iter().map(|q| q.1).sum::<f64>() / n);
        assert!((c.0 - p.0).abs() < 1.0 && (c.1 - p.1).abs() < 1.0 && ring.len() == 16, "{c:?} {p:?}");
    }
    // at the end both have grown, in the truth, SWS and what the UAVs saw (MWU): the UAVs
    // flew to both
    for role in ["true", "sws", "mwu"] {
        let end = fires_at(&perims, role, "40.0");
        assert_eq!(end.len(), 2, "{role}");
        for (k, ring) in end.iter().enumerate() {
            assert!(shoelace(ring) > 10.0 * shoelace(&start[k]), "{role} fire {k}: {} m²", shoelace(ring));
        }
    }
    // metrics.csv's true area is both fires'
    let metrics = std::fs::read_to_string(d.join("two").join("metrics.csv")).unwrap();
    let head: Vec<&str> = metrics.lines().next().unwrap().split(',').collect();
    let last: Vec<&str> = metrics.lines().last().unwrap().split(',').collect();
    let col = |c: &str| last[head.iter().position(|h| *h == c).unwrap()].parse::<f64>().unwrap();
    let end = fires_at(&perims, "true", "40.0");
    let both = shoelace(&end[0]) + shoelace(&end[1]);
    assert!((col("true_area_m2") - both).abs() < 1e-3 * both, "{} against {both}", col("true_area_m2"));
    // the first fire burns as it does alone (the truth does not depend on the UAVs): the same
    // area to a small fraction (stepped together, the fires share their sub-steps)
    let (code, e) = loop_run("one.csv", "one", &[]);
    assert_eq!(code, Some(0), "{e}");
    let alone = std::fs::read_to_string(d.join("one").join("perimeters.csv")).unwrap();
    assert!(!alone.lines().next().unwrap().contains("fire"), "one fire: the file as before");
    let alone = fires_at(&alone, "true", "40.0");
    assert_eq!(alone.len(), 1);
    let (x, y) = (shoelace(&end[0]), shoelace(&alone[0]));
    assert!((x - y).abs() < 0.01 * y, "fire 0: {x} m² beside another, {y} m² alone");
    // the files say so: GeoJSON features by fire, the state's other fires, the start
    let geo: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("two").join("perimeters.geojson")).unwrap()).unwrap();
    let fire1 = geo["features"].as_array().unwrap().iter().filter(|f| f["properties"]["fire"] == 1).count();
    assert!(fire1 >= 4 * 5, "{fire1} features of fire 1 (4 roles, 5 snapshots at least)");
    let state: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("two").join("state.json")).unwrap()).unwrap();
    assert_eq!(state["more_true_rings"].as_array().map(Vec::len), Some(1), "{}", state["more_true_rings"]);
    assert_eq!(state["landscape"]["more_fires_m"].as_array().map(Vec::len), Some(1));
    // a continuation from the 20-min snapshot carries both fires: its truth at 40 min is the
    // loop's (from the CSV's millimetres, so to a small fraction), a polygon per fire
    let forecast = |out: &str, extra: &[&str]| {
        let o = command()
            .args(["forecast", "--from-monitor"])
            .arg(d.join("two"))
            .args(["--members", "16", "--backend", "cpu", "--out"])
            .arg(d.join(out))
            .args(extra)
            .output()
            .unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).to_string())
    };
    let (code, e) = forecast("fc", &["--from-min", "20", "--horizon-min", "20"]);
    assert_eq!(code, Some(0), "{e}");
    let csv = std::fs::read_to_string(d.join("fc").join("perimeters_probability.csv")).unwrap();
    let truth_fc: Vec<Vec<(f64, f64)>> = (0..3)
        .map(|k| {
            csv.lines()
                .map(|l| l.split(',').collect::<Vec<_>>())
                .filter(|c| c[1] == "true" && c[2] == k.to_string())
                .map(|c| (c[5].parse().unwrap(), c[6].parse().unwrap()))
                .collect()
        })
        .collect();
    assert!(truth_fc[2].is_empty(), "two true fires");
    for k in 0..2 {
        let (x, y) = (shoelace(&truth_fc[k]), shoelace(&end[k]));
        assert!((x - y).abs() < 1e-3 * y, "true fire {k} at 40 min: {x} m² in the forecast, {y} m² in the loop");
    }
    // from the state at 40 min too; but a forecast learns from observations for one fire only
    let (code, e) = forecast("fc40", &["--horizon-min", "10"]);
    assert_eq!(code, Some(0), "{e}");
    let seen = geo["features"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["properties"]["role"] == "true" && f["properties"]["t_min"] == 30.0)
        .expect("the true perimeter at 30 min")
        .clone();
    let obs = d.join("obs.geojson");
    std::fs::write(&obs, serde_json::json!({ "type": "FeatureCollection", "features": [seen] }).to_string()).unwrap();
    let obs = obs.display().to_string();
    let (code, e) = forecast("fco", &["--from-min", "20", "--horizon-min", "20", "--observe", &obs]);
    assert_eq!(code, Some(2), "{e}");
    assert!(e.contains("--observe") && e.contains("2 separate fires"), "{e}");
    // the ensemble follows one fire: refused, naming the flag
    let (code, e) = loop_run("two.csv", "ens", &["--estimator", "ensemble", "--members", "8"]);
    assert_eq!(code, Some(2), "{e}");
    assert!(e.contains("--estimator") && e.contains("2 separate fires"), "{e}");
    // circulating UAVs share the fires out: both seen
    let (code, e) = loop_run("two.csv", "circ", &["--planner", "circulate"]);
    assert_eq!(code, Some(0), "{e}");
    let circ = std::fs::read_to_string(d.join("circ").join("perimeters.csv")).unwrap();
    let mwu = fires_at(&circ, "mwu", "40.0");
    assert_eq!(mwu.len(), 2);
    assert!(mwu.iter().zip(&start).all(|(r, s)| shoelace(r) > 10.0 * shoelace(s)), "circulate: both fires seen");
    // one circulating UAV takes the fires in turn (a lap each): it sees both too
    let o = command()
        .args(["monitor", "--landscape", "demo", "--minutes", "60", "--uavs", "1", "--seed", "5", "--planner"])
        .args(["circulate", "--ignition"])
        .arg(d.join("two.csv"))
        .arg("--out")
        .arg(d.join("circ1"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let circ1 = std::fs::read_to_string(d.join("circ1").join("perimeters.csv")).unwrap();
    let mwu = fires_at(&circ1, "mwu", "60.0");
    assert_eq!(mwu.len(), 2);
    assert!(mwu.iter().zip(&start).all(|(r, s)| shoelace(r) > 10.0 * shoelace(s)), "one UAV: both fires seen");
    // at most 64 fires: 65 points 80 m apart are 65 fires (refused); the same 65 points 10 m
    // apart overlap into one fire (run)
    let row =
        |step: f64| -> String { (0..65).map(|i| format!("{i},{},{}\n", X0 + 300.0 + i as f64 * step, a.1)).collect() };
    std::fs::write(d.join("many.csv"), format!("fire,x_m,y_m\n{}", row(80.0))).unwrap();
    let (code, e) = loop_run("many.csv", "many", &[]);
    assert_eq!(code, Some(2), "{e}");
    assert!(e.contains("many.csv") && e.contains("make 65 separate fires") && e.contains("at most 64"), "{e}");
    std::fs::write(d.join("line.csv"), format!("fire,x_m,y_m\n{}", row(10.0))).unwrap();
    let (code, e) = loop_run("line.csv", "line", &[]);
    assert_eq!(code, Some(0), "{e}");
    // fires that meet are one: two points 60 m apart end as one true fire
    std::fs::write(d.join("near.csv"), format!("fire,x_m,y_m\n1,{},{}\n2,{},{}\n", a.0, a.1, a.0 + 60.0, a.1)).unwrap();
    let (code, e) = loop_run("near.csv", "near", &[]);
    assert_eq!(code, Some(0), "{e}");
    let near = std::fs::read_to_string(d.join("near").join("perimeters.csv")).unwrap();
    assert_eq!(fires_at(&near, "true", "0.0").len(), 2);
    assert_eq!(fires_at(&near, "true", "40.0").len(), 1, "merged");
    assert_eq!(fires_at(&near, "sws", "40.0").len(), 1, "merged");
    assert_eq!(summary(&d.join("near"))["fires"], serde_json::json!({"start": 2, "true_at_end": 1, "sws_at_end": 1}));
    assert_eq!(summary(&d.join("two"))["fires"]["true_at_end"], 2);
    assert!(summary(&d.join("one")).get("fires").is_none(), "one fire: no key");
}
