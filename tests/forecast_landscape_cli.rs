//! `firefront forecast --landscape`: an ensemble forecast on the demo landscape writes its files
//! in the landscape's CRS, nothing burns on the demo's lake, and bad flags exit 2 naming them.

mod common;

use common::firefront;
use firefront::landscape::demo::{DEMO_LAKE_CENTRE_M, DEMO_LAKE_SEMI_AXES_M, DEMO_X_MIN_M, DEMO_Y_MIN_M};

#[test]
fn forecast_on_the_demo_landscape_writes_its_files_and_spares_the_lake() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fl");
    let o = out.display().to_string();
    // a strong south-westerly drives the fire from the demo's ignition onto and around its lake
    let (code, stdout, stderr) = firefront(&[
        "forecast",
        "--landscape",
        "demo",
        "--members",
        "8",
        "--horizon-min",
        "60",
        "--wind-20ft-m-s",
        "10",
        "--wind-from-deg",
        "225",
        "--fuel-moisture",
        "6,7,8,60,90",
        "--backend",
        "cpu",
        "--out",
        &o,
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("forecast on landscape demo: 8 members"), "{stdout}");
    // the demo has canopy layers: the user is told the kernel has no crown fire
    assert!(stderr.contains("no crown fire"), "{stderr}");
    for f in [
        "burn_probability.asc",
        "burn_probability.prj",
        "burn_probability.png",
        "arrival_p10_min.asc",
        "arrival_p50_min.asc",
        "arrival_p90_min.asc",
        "perimeters_probability.csv",
        "perimeters_probability.geojson",
        "forecast.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    // the GeoJSON is WGS84 (the demo lies in the western US)
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perimeters_probability.geojson")).unwrap()).unwrap();
    let lon = &gj["features"][0]["geometry"]["coordinates"][0][0][0][0];
    assert!(lon.as_f64().is_some_and(|v| (-180.0..0.0).contains(&v)), "{lon}");
    let p = firefront::field::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
    // in the landscape's CRS: the window lies inside the demo's extent
    assert!(p.xll_m >= DEMO_X_MIN_M && p.yll_m >= DEMO_Y_MIN_M, "{} {}", p.xll_m, p.yll_m);
    assert!(p.values.iter().all(|&v| (0.0..=1.0).contains(&v)));
    let (cx, cy) = DEMO_LAKE_CENTRE_M;
    let (ax, ay) = DEMO_LAKE_SEMI_AXES_M;
    let (mut lake, mut burned_by_lake, mut burned) = (0, 0, 0);
    for r in 0..p.nrows {
        for c in 0..p.ncols {
            let v = p.values[r * p.ncols + c];
            let x = p.xll_m + (c as f64 + 0.5) * p.cellsize_m - DEMO_X_MIN_M;
            let y = p.yll_m + (p.nrows - 1 - r) as f64 * p.cellsize_m + 0.5 * p.cellsize_m - DEMO_Y_MIN_M;
            let e = ((x - cx) / ax).powi(2) + ((y - cy) / ay).powi(2);
            burned += (v > 0.0) as usize;
            if e < 1.0 {
                lake += 1;
                assert_eq!(v, 0.0, "burn probability {v} on the lake at ({x}, {y})");
            } else if e < 2.0 && v > 0.0 {
                burned_by_lake += 1;
            }
        }
    }
    assert!(lake > 0, "the output window does not reach the lake");
    assert!(burned_by_lake > 0, "the fire did not reach the lake's shore");
    assert!(burned > 100, "{burned} cells burned");
    let a50 = firefront::field::Raster::read_esri_ascii(&out.join("arrival_p50_min.asc")).unwrap();
    assert!(a50.values.iter().all(|&v| v == -9999.0 || (0.0..=60.0 + 1e-6).contains(&v)));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(json["members"], 8);
    assert_eq!(json["landscape"], "demo");
    assert!(json["kernel"].as_str().unwrap().contains("no crown fire"));
    assert_eq!(json["weather"]["wind_m_per_s"], 10.0);
    // the perimeters are in the CRS too
    let csv = std::fs::read_to_string(out.join("perimeters_probability.csv")).unwrap();
    let first: Vec<&str> = csv.lines().nth(1).expect("a P10 vertex").split(',').collect();
    let x: f64 = first[5].parse().unwrap();
    assert!((DEMO_X_MIN_M..DEMO_X_MIN_M + 6000.0).contains(&x), "{x}");
}

#[test]
fn bad_flags_beside_landscape_exit_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("x").display().to_string();
    let base = ["forecast", "--landscape", "demo", "--members", "2", "--horizon-min", "5", "--backend", "cpu"];
    for (extra, flag) in [
        (vec!["--wind-speed", "5"], "--wind-speed"),
        (vec!["--scenario", "x.toml"], "--scenario"),
        (vec!["--from-min", "10"], "--from-min"),
        (vec!["--fields", "A"], "--fields"),
        (vec!["--wind-20ft-m-s", "4", "--wind-midflame-m-s", "2"], "--wind-20ft-m-s"),
        (vec!["--wind-20ft-m-s", "-1"], "--wind-20ft-m-s"),
        (vec!["--fuel-moisture", "6,7"], "--fuel-moisture"),
        (vec!["--moisture-log-std", "nan"], "--moisture-log-std"),
        (vec!["--ignition-x-m", "0", "--ignition-y-m", "0"], "--ignition-x-m"),
        (vec!["--ignition-x-m", "-2097000"], "--ignition-x-m"),
        (vec!["--waf", "1.5"], "--waf"),
        (vec!["--waf", "0.4", "--wind-midflame-m-s", "2"], "--waf"),
    ] {
        let mut args: Vec<&str> = base.to_vec();
        args.extend(&extra);
        args.extend(["--out", &o]);
        let (code, _, stderr) = firefront(&args);
        assert_eq!(code, 2, "{extra:?}: {stderr}");
        assert!(stderr.contains(flag), "{extra:?}: {stderr}");
    }
    // on the lake: non-burnable ground
    let (x, y) = (DEMO_X_MIN_M + DEMO_LAKE_CENTRE_M.0, DEMO_Y_MIN_M + DEMO_LAKE_CENTRE_M.1);
    let (xs, ys) = (x.to_string(), y.to_string());
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--ignition-x-m", &xs, "--ignition-y-m", &ys, "--out", &o]);
    let (code, _, stderr) = firefront(&args);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("non-burnable"), "{stderr}");
    // the landscape's weather flags without --landscape
    let (code, _, stderr) = firefront(&["forecast", "--wind-20ft-m-s", "5", "--out", &o]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--wind-20ft-m-s") && stderr.contains("--landscape"), "{stderr}");
    // a landscape file that is not there names it
    let (code, _, stderr) = firefront(&["forecast", "--landscape", "/nonexistent/land.lcp", "--out", &o]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("/nonexistent/land.lcp"), "{stderr}");
}

/// The same landscape forecast on the GPU (lavapipe in CI) and the CPU: the burn probability
/// grids agree but for a few cells at the edge of a member's front (f32 rounding differences
/// grow through the topology steps). Skips without an adapter unless FIREFRONT_REQUIRE_GPU=1.
#[test]
fn landscape_forecast_on_gpu_agrees_with_cpu() {
    let dir = tempfile::tempdir().unwrap();
    let run = |backend: &str| {
        let out = dir.path().join(backend);
        let o = out.display().to_string();
        let args = [
            "forecast",
            "--landscape",
            "demo",
            "--members",
            "16",
            "--horizon-min",
            "30",
            "--wind-20ft-m-s",
            "8",
            "--backend",
            backend,
            "--out",
            &o,
        ];
        let (code, _, stderr) = firefront(&args);
        (code, stderr, out)
    };
    let (code, stderr, gpu_out) = run("gpu");
    if code == 2 && stderr.contains("no usable GPU adapter") {
        assert_ne!(std::env::var("FIREFRONT_REQUIRE_GPU").as_deref(), Ok("1"), "FIREFRONT_REQUIRE_GPU=1: {stderr}");
        eprintln!("skipping: {stderr}");
        return;
    }
    assert_eq!(code, 0, "{stderr}");
    let (code, stderr, cpu_out) = run("cpu");
    assert_eq!(code, 0, "{stderr}");
    let read =
        |d: &std::path::Path| firefront::field::Raster::read_esri_ascii(&d.join("burn_probability.asc")).unwrap();
    let (g, c) = (read(&gpu_out), read(&cpu_out));
    assert_eq!((g.ncols, g.nrows, g.xll_m, g.yll_m), (c.ncols, c.nrows, c.xll_m, c.yll_m));
    let differ = g.values.iter().zip(&c.values).filter(|(a, b)| a != b).count();
    let max_dp = g.values.iter().zip(&c.values).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    eprintln!("GPU vs CPU: {differ} of {} cells differ, max Δp {max_dp}", g.values.len());
    assert!(differ * 100 <= g.values.len(), "{differ} of {} cells differ", g.values.len());
    assert!(max_dp <= 1.0 / 16.0 + 1e-9, "max Δp {max_dp}: more than one member's cell");
}
