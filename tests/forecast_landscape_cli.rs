//! `firefront forecast --landscape`: an ensemble forecast on the demo landscape writes its files
//! in the landscape's CRS, nothing burns on the demo's lake, and bad flags exit 2 naming them.

mod common;

use common::firefront;
use firefront::landscape::demo::{
    DEMO_IGNITION_M, DEMO_LAKE_CENTRE_M, DEMO_LAKE_SEMI_AXES_M, DEMO_X_MIN_M, DEMO_Y_MIN_M,
};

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
    // the demo has canopy layers: crown fire by the default method
    assert!(json["kernel"].as_str().unwrap().contains("Scott & Reinhardt"), "{}", json["kernel"]);
    assert_eq!(json["weather"]["crown_fire"]["method"], "scott-reinhardt");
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
        (vec!["--moisture-model-correlation", "-0.1"], "--moisture-model-correlation"),
        (vec!["--moisture-model-correlation", "nan"], "--moisture-model-correlation"),
        (vec!["--ignition-x-m", "0", "--ignition-y-m", "0"], "--ignition-x-m"),
        (vec!["--ignition-x-m", "-2097000"], "--ignition-x-m"),
        (vec!["--waf", "1.5"], "--waf"),
        (vec!["--waf", "0.4", "--wind-midflame-m-s", "2"], "--waf"),
        (vec!["--foliar-moisture-pct", "10"], "--foliar-moisture-pct"),
        (vec!["--no-crown-fire", "--crown-method", "cruz"], "--crown-method"),
        (vec!["--crown-method", "elmfire"], "--crown-method"),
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
    let (code, _, stderr) = firefront(&["forecast", "--moisture-model-correlation", "0.5", "--out", &o]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--moisture-model-correlation") && stderr.contains("--landscape"), "{stderr}");
    // a landscape file that is not there names it
    let (code, _, stderr) = firefront(&["forecast", "--landscape", "/nonexistent/land.lcp", "--out", &o]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("/nonexistent/land.lcp"), "{stderr}");
}

/// The same landscape forecast on the GPU (lavapipe in CI) and the CPU: the burn probability
/// grids agree but for a few cells at the edge of a member's front (f32 rounding differences
/// grow through the topology steps); so they do with fuel swaps (`--fuel-swap`, the members'
/// bed rows in the kernel) and the dead moistures conditioned per site class (rows after the
/// swaps' rows). Skips without an adapter unless FIREFRONT_REQUIRE_GPU=1.
#[test]
fn landscape_forecast_on_gpu_agrees_with_cpu() {
    let dir = tempfile::tempdir().unwrap();
    common::assert_gpu_forecast_matches_cpu(
        dir.path(),
        &["--landscape", "demo", "--horizon-min", "30", "--wind-20ft-m-s", "8"],
        16,
    );
    let swaps = dir.path().join("swaps");
    std::fs::create_dir_all(&swaps).unwrap();
    let wxs = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/weather/diurnal.wxs");
    common::assert_gpu_forecast_matches_cpu(
        &swaps,
        &["--landscape", "demo", "--horizon-min", "30", "--weather", wxs, "--fuel-swap", "0.5"],
        16,
    );
}

/// On a stand that crowns, the ensemble with every perturbation off burns what `spread
/// --landscape` (the f64 engine) burns: the kernel's crown fire is the engine's. Without crown
/// fire it burns a small part of it.
#[test]
fn unperturbed_forecast_crowns_as_spread_does() {
    use firefront::landscape::{lcp::write_lcp, Landscape, LandscapeGrid};
    let dir = tempfile::tempdir().unwrap();
    let grid = LandscapeGrid { ncols: 80, nrows: 80, x_min_m: 600_000.0, y_min_m: 4_200_000.0, cell_m: 30.0 };
    let mut land = Landscape::uniform(grid, 165, 0.0, 0.0);
    let n = grid.len();
    (land.canopy_cover_pct, land.canopy_height_m) = (vec![60.0; n], vec![18.0; n]);
    (land.canopy_base_height_m, land.canopy_bulk_density_kg_per_m3) = (vec![1.0; n], vec![0.25; n]);
    land.has_canopy = true;
    let lcp = dir.path().join("stand.lcp");
    std::fs::write(&lcp, write_lcp(&land)).unwrap();
    let l = lcp.display().to_string();
    let weather = ["--wind-20ft-m-s", "10", "--wind-from-deg", "270", "--fuel-moisture", "4,5,6,80,90"];
    // spread starts from the forecast's start ring: 16 vertices, 10 m about the ignition
    let rc = common::start_ring_csv(dir.path(), 600_600.0, 4_201_200.0);
    let sp = dir.path().join("sp");
    let mut args = vec!["spread", "--landscape", &l, "--minutes", "30", "--ignition", &rc];
    args.extend(weather);
    let sps = sp.display().to_string();
    args.extend(["--out", &sps]);
    let (code, _, e) = firefront(&args);
    assert_eq!(code, 0, "{e}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sp.join("summary.json")).unwrap()).unwrap();
    assert!(s["crown_fire_cells"]["active"].as_u64().unwrap() > 40, "{}", s["crown_fire_cells"]);
    let spread_m2 = s["area_m2"].as_f64().unwrap();
    let burned = |extra: &[&str], name: &str| -> f64 {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let mut args = vec!["forecast", "--landscape", &l, "--members", "4", "--horizon-min", "30", "--cell-m", "15"];
        args.extend(weather);
        args.extend(["--ignition-x-m", "600600", "--ignition-y-m", "4201200", "--backend", "cpu", "--out", &o]);
        args.extend(common::FORECAST_UNPERTURBED);
        args.extend(extra);
        let (code, _, e) = firefront(&args);
        assert_eq!(code, 0, "{e}");
        let p = firefront::field::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
        // every member is the same: p is 0 or 1
        p.values.iter().filter(|&&v| v >= 0.5).count() as f64 * p.cellsize_m * p.cellsize_m
    };
    let crown = burned(&[], "crown");
    let surface = burned(&["--no-crown-fire"], "surface");
    eprintln!("burned m²: spread {spread_m2:.0}, forecast {crown:.0}, forecast without crown fire {surface:.0}");
    assert!((crown - spread_m2).abs() < 0.05 * spread_m2, "forecast {crown} vs spread {spread_m2} m²");
    assert!(surface < 0.3 * crown, "without crown fire {surface} vs {crown} cells");
}

/// `--fms`: moistures per fuel model. A file of one model-0 row is `--fuel-moisture` to the
/// byte; the demo's grass (GR2, where its fire starts) made wet burns less, and forecast.json
/// says so; a file that leaves a model of the landscape out, or beside `--fuel-moisture`, or
/// without `--landscape`, exits 2 naming it.
#[test]
fn fms_gives_moistures_per_fuel_model() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str], name: &str| -> (i32, std::path::PathBuf, String) {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let mut args = vec![
            "forecast",
            "--landscape",
            "demo",
            "--members",
            "6",
            "--horizon-min",
            "40",
            "--wind-20ft-m-s",
            "8",
            "--wind-from-deg",
            "250",
            "--backend",
            "cpu",
            "--out",
            &o,
        ];
        args.extend(extra);
        let (code, _, e) = firefront(&args);
        (code, out, e)
    };
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let one_set = write("one.fms", "0 6 7 8 60 90\n");
    let wet_grass = write("wet.fms", "0 6 7 8 60 90\n102 9 10 11 90 100\n");
    let partial = write("partial.fms", "102 6 7 8 60 90\n165 6 7 8 60 90\n");
    let (code, flag_out, e) = run(&["--fuel-moisture", "6,7,8,60,90"], "flag");
    assert_eq!(code, 0, "{e}");
    let (code, one_out, e) = run(&["--fms", &one_set], "one");
    assert_eq!(code, 0, "{e}");
    for f in ["burn_probability.asc", "arrival_p50_min.asc", "perimeters_probability.csv"] {
        assert_eq!(std::fs::read(flag_out.join(f)).unwrap(), std::fs::read(one_out.join(f)).unwrap(), "{f}");
    }
    let (code, wet_out, e) = run(&["--fms", &wet_grass], "wet");
    assert_eq!(code, 0, "{e}");
    let burned = |out: &std::path::Path| {
        let p = firefront::field::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
        p.values.iter().sum::<f64>() * p.cellsize_m * p.cellsize_m
    };
    let (dry, wet) = (burned(&flag_out), burned(&wet_out));
    eprintln!("expected burned area: one set {dry:.0} m², wet grass {wet:.0} m²");
    assert!(wet > 0.0 && wet < 0.8 * dry, "wet grass {wet} vs {dry} m²");
    let fj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(wet_out.join("forecast.json")).unwrap()).unwrap();
    let w = &fj["weather"];
    assert_eq!(w["fuel_moisture_pct_by_model"]["102"][0].as_f64(), Some(9.0), "{w}");
    assert!(w["fms"].as_str().is_some_and(|p| p.ends_with("wet.fms")), "{w}");
    // no model-0 row, and the demo has more models than the file lists
    let (code, _, e) = run(&["--fms", &partial], "partial");
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("partial.fms") && e.contains("no moistures for fuel model"), "{e}");
    assert!(!dir.path().join("partial").exists());
    let (code, _, e) = run(&["--fms", &one_set, "--fuel-moisture", "6,7,8,60,90"], "both");
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fms"), "{e}");
    let (code, _, e) = run(&["--fms", "/nonexistent/m.fms"], "missing");
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("/nonexistent/m.fms"), "{e}");
    let o = dir.path().join("mon").display().to_string();
    let (code, _, e) = firefront(&["forecast", "--fms", &one_set, "--out", &o]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fms") && e.contains("--landscape"), "{e}");
}

/// `forecast --landscape --observe`: a perimeter mapped at 40 min of a fire that burns in drier
/// fuels than the forecast says (`spread` at 6/7/8/60/90 %, the forecast at 1.5× those) teaches
/// the members that the fuels are drier and puts their fronts on it, so the P50 at 90 min finds
/// the fire the forecast alone misses.
#[test]
fn an_observed_perimeter_teaches_the_moistures_on_a_landscape() {
    let dir = tempfile::tempdir().unwrap();
    let truth = dir.path().join("truth");
    let t = truth.display().to_string();
    let spread = ["spread", "--landscape", "demo", "--fuel-moisture", "6,7,8,60,90", "--minutes", "90"];
    let (code, _, e) = firefront(&[&spread[..], &["--snapshot-every-min", "10", "--out", &t]].concat());
    assert_eq!(code, 0, "{e}");
    // the 40-min perimeter (WGS84, with its `t_min`) is the observation
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(truth.join("perimeters.geojson")).unwrap()).unwrap();
    let write_obs = |name: &str, t_min: f64| {
        let mut f =
            gj["features"].as_array().unwrap().iter().find(|f| f["properties"]["t_min"] == 40.0).unwrap().clone();
        f["properties"]["t_min"] = serde_json::json!(t_min);
        let p = dir.path().join(name);
        std::fs::write(&p, serde_json::json!({ "type": "FeatureCollection", "features": [f] }).to_string()).unwrap();
        p.display().to_string()
    };
    let obs = write_obs("obs.geojson", 40.0);
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let args = ["forecast", "--landscape", "demo", "--fuel-moisture", "9,10.5,12,90,135", "--horizon-min", "90"];
        let (code, stdout, e) =
            firefront(&[&args[..], &["--members", "32", "--backend", "cpu", "--out", &o], extra].concat());
        assert_eq!(code, 0, "{e}");
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap();
        (out, j, stdout, e)
    };
    let truth_90 = common::spread_ring(&truth, 90.0);
    let s = |out: &std::path::Path| firefront::ensemble::skill::sorensen(&common::forecast_p50(out), &truth_90).0;
    let (plain, pj, _, _) = run("plain", &[]);
    let (seen, sj, stdout, e) = run("seen", &["--observe", &obs]);
    assert!(e.contains("drawn from the assimilation's landscape prior"), "{e}");
    assert!(stdout.contains("observed perimeter at t = 40 min"), "{stdout}");
    assert!(pj.get("observations").is_none());
    let a = &sj["observations"]["analyses"][0];
    assert_eq!(a["kind"], "perimeter");
    assert!(a["probes"].as_u64().unwrap() >= 5, "{a}");
    // by default the members' local factors by place act on the moistures (σ 0.3)
    assert_eq!(sj["observations"]["local_factor"], "moisture");
    assert_eq!(sj["observations"]["prior"]["local_log_std"], 0.3);
    // the truth's fuels are 1/1.5 ≈ 0.67 of the forecast's: without the local factors the
    // members learn them drier, each model apart (moistures per fuel model, the default with
    // --observe), most of all the grass the fire burns. (With them, the factors by place near
    // the fire take most of it: GR2's live factor 0.96 here, the P50 as good; see
    // docs/monitor-landscape.md → *Moistures by place*.)
    let (_, mj, _, _) = run("per_model", &["--observe", &obs, "--local-log-std", "0"]);
    let a = &mj["observations"]["analyses"][0];
    assert_eq!(sj["weather"]["moisture_group_codes"], serde_json::json!([10, 102, 145, 165, 183]));
    let by_model = &a["mean_moisture_factors_by_model"];
    let [dead, live] = [0, 1].map(|k| by_model["102"][k].as_f64().unwrap());
    eprintln!("learned factors by model: {by_model}");
    // (in grass the front tells the live factor; the dead one barely moves: 1.04 here)
    assert!(dead < 1.1 && live < 0.85, "learned moisture factors of GR2: dead {dead}, live {live}");
    let (s_plain, s_seen) = (s(&plain), s(&seen));
    eprintln!("Sørensen(P50, truth) at 90 min: {s_plain} without, {s_seen} with");
    assert!(s_plain < 0.3 && s_seen > 0.85, "Sørensen(P50, truth) at 90 min: {s_plain} without, {s_seen} with");
    // one factor pair for all models learns the grass's dryness for every model
    let (one, oj, _, _) = run("one", &["--observe", &obs, "--moisture-model-correlation", "1"]);
    assert!(oj["observations"]["analyses"][0]["mean_moisture_factors_by_model"].is_null());
    assert!(oj["weather"]["moisture_group_codes"].as_array().is_some_and(Vec::is_empty));
    eprintln!("Sørensen with one pair: {}", s(&one));
    // the same observation again: the same forecast, byte for byte
    let (again, _, _, _) = run("again", &["--observe", &obs]);
    assert_eq!(
        std::fs::read(seen.join("arrival_p50_min.asc")).unwrap(),
        std::fs::read(again.join("arrival_p50_min.asc")).unwrap()
    );
    // outside the forecast's window: said and skipped
    let late = write_obs("late.geojson", 120.0);
    let (_, lj, _, e) = run("late", &["--observe", &late]);
    assert!(e.contains("outside the forecast"), "{e}");
    assert_eq!(lj["observations"]["analyses"].as_array().map(Vec::len), Some(0));
    // a landscape without a CRS cannot place WGS84 features: exit 2 naming --observe
    refused_without_crs(dir.path(), "--observe", &obs);
}

/// `forecast --landscape --assets`: an asset's probability is the share of members whose front
/// reached it, so a point at a cell centre of the burn-probability grid reads that cell's value;
/// the ignition is reached by every member at 0 min; a point off the landscape by none (said on
/// stderr); the forecast itself is the one without assets; and a landscape without a CRS cannot
/// place the WGS84 file (exit 2 naming --assets).
#[test]
fn assets_on_a_landscape_read_the_members_fronts() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let args = ["forecast", "--landscape", "demo", "--members", "16", "--horizon-min", "60", "--backend", "cpu"];
        let (code, stdout, e) = firefront(&[&args[..], &["--out", &o], extra].concat());
        assert_eq!(code, 0, "{e}");
        (out, stdout, e)
    };
    let (plain, _, _) = run("plain", &[]);
    let p = firefront::field::Raster::read_esri_ascii(&plain.join("burn_probability.asc")).unwrap();
    // cells the members disagree on, spread over the grid
    let partial: Vec<usize> = (0..p.values.len()).filter(|&i| p.values[i] > 0.0 && p.values[i] < 1.0).collect();
    assert!(partial.len() >= 10, "{} cells with 0 < p < 1", partial.len());
    let picked: Vec<usize> = (0..5).map(|k| partial[k * (partial.len() - 1) / 4]).collect();
    let land = firefront::landscape::Landscape::demo();
    let crs = land.crs.as_ref().expect("the demo has a CRS");
    let ll = |x: f64, y: f64| {
        let (lon, lat) = crs.to_wgs84(x, y).unwrap();
        format!("[{lon},{lat}]")
    };
    let centre = |i: usize| {
        let (c, r) = (i % p.ncols, i / p.ncols);
        (p.xll_m + (c as f64 + 0.5) * p.cellsize_m, p.yll_m + ((p.nrows - 1 - r) as f64 + 0.5) * p.cellsize_m)
    };
    let point = |name: &str, (x, y): (f64, f64)| {
        format!(
            r#"{{"type":"Feature","properties":{{"name":"{name}"}},"geometry":{{"type":"Point","coordinates":{}}}}}"#,
            ll(x, y)
        )
    };
    let (ix, iy) = (DEMO_X_MIN_M + DEMO_IGNITION_M.0, DEMO_Y_MIN_M + DEMO_IGNITION_M.1);
    let mut features = vec![point("camp", (ix, iy)), point("far", (ix - 50_000.0, iy - 50_000.0))];
    for (k, &i) in picked.iter().enumerate() {
        features.push(point(&format!("cell {k}"), centre(i)));
    }
    let file = dir.path().join("assets.geojson");
    std::fs::write(&file, format!(r#"{{"type":"FeatureCollection","features":[{}]}}"#, features.join(","))).unwrap();
    let a = file.display().to_string();
    let (with, stdout, e) = run("with", &["--assets", &a]);
    assert!(e.contains("`far` lies off the landscape demo"), "{e}");
    assert!(stdout.contains("asset `camp` (point): reached by 16/16 members"), "{stdout}");
    assert_eq!(
        std::fs::read(plain.join("burn_probability.asc")).unwrap(),
        std::fs::read(with.join("burn_probability.asc")).unwrap(),
        "assets change nothing of the forecast"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(with.join("forecast.json")).unwrap()).unwrap();
    let assets = json["assets"].as_array().expect("an assets list");
    assert_eq!(assets.len(), 2 + picked.len());
    assert_eq!(assets[0]["probability"], 1.0);
    assert_eq!(assets[0]["arrival_p50_min"], 0.0);
    assert_eq!(assets[1]["probability"], 0.0);
    assert!(assets[1]["arrival_p10_min"].is_null());
    for (k, &i) in picked.iter().enumerate() {
        let got = assets[2 + k]["probability"].as_f64().unwrap();
        assert!((got - p.values[i]).abs() < 1e-3, "cell {k}: asset {got}, burn probability {}", p.values[i]);
    }
    // no CRS: WGS84 assets cannot be placed
    refused_without_crs(dir.path(), "--assets", &a);
}

/// `forecast --landscape` on an `.lcp` without a `.prj` (FARSITE's flatland) with the WGS84 file
/// `file` given to `flag`: exit 2 naming the flag and the missing CRS.
fn refused_without_crs(dir: &std::path::Path, flag: &str, file: &str) {
    let lcp = dir.join("flat.lcp");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/farsite/flatland.lcp"), &lcp).unwrap();
    let out = dir.join("x").display().to_string();
    let l = lcp.display().to_string();
    let (code, _, e) =
        firefront(&["forecast", "--landscape", &l, "--members", "2", "--horizon-min", "10", flag, file, "--out", &out]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains(flag) && e.contains("no CRS"), "{e}");
}

/// The Brier score of `out`'s burn probability against the inside of `truth` (a ring in the
/// landscape's CRS), over the cells some member or the truth burned.
fn brier_against(out: &std::path::Path, truth: &[firefront::math::Point]) -> f64 {
    let r = firefront::field::raster::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
    let (mut sum, mut n) = (0.0, 0usize);
    for j in 0..r.nrows {
        for i in 0..r.ncols {
            let p = r.values[j * r.ncols + i];
            if p < 0.0 || p == r.nodata {
                continue;
            }
            let c = firefront::math::pt(
                r.xll_m + (i as f64 + 0.5) * r.cellsize_m,
                r.yll_m + ((r.nrows - 1 - j) as f64 + 0.5) * r.cellsize_m,
            );
            let burned = firefront::geometry::contains_point(truth, c);
            if p > 0.0 || burned {
                sum += (p - if burned { 1.0 } else { 0.0 }).powi(2);
                n += 1;
            }
        }
    }
    sum / n.max(1) as f64
}

/// `forecast --landscape --observe` on a fire whose moistures are off by place (a `monitor`
/// truth with `--true-moisture-log-std 0.3` and a steady wind; its perimeter at 40 min is the
/// observation): the members' local moisture factors (the default) learn where it burned
/// faster or slower than forecast, and the burn probability at 90 min scores a lower Brier
/// against the truth than without them (on 8 seeds, 11–18: 0.0381 → 0.0319 mean, lower on 8
/// of 8; docs/monitor-landscape.md). Without --observe the flags are refused.
#[test]
fn observed_perimeters_teach_the_moistures_by_place() {
    let dir = tempfile::tempdir().unwrap();
    let truth = dir.path().join("truth");
    let t = truth.display().to_string();
    let (code, _, e) = firefront(&[
        "monitor",
        "--landscape",
        "demo",
        "--minutes",
        "90",
        "--uavs",
        "1",
        "--true-moisture-log-std",
        "0.3",
        "--true-wind-log-std",
        "0",
        "--true-wind-dir-std-deg",
        "0",
        "--seed",
        "12",
        "--out",
        &t,
    ]);
    assert_eq!(code, 0, "{e}");
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(truth.join("perimeters.geojson")).unwrap()).unwrap();
    let seen = gj["features"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["properties"]["role"] == "true" && f["properties"]["t_min"] == 40.0)
        .unwrap();
    let feature = serde_json::json!({"type": "Feature", "geometry": seen["geometry"], "properties": {"t_min": 40.0}});
    let obs = dir.path().join("obs.geojson");
    std::fs::write(&obs, serde_json::json!({"type": "FeatureCollection", "features": [feature]}).to_string()).unwrap();
    let o = obs.display().to_string();
    // the truth at 90 min, in the landscape's CRS
    let csv = std::fs::read_to_string(truth.join("perimeters.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let at = |c: &str| head.iter().position(|h| *h == c).unwrap();
    let ring: Vec<firefront::math::Point> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[at("role")] == "true" && c[at("t_min")].parse::<f64>().unwrap() == 90.0)
        .map(|c| firefront::math::pt(c[at("x_m")].parse().unwrap(), c[at("y_m")].parse().unwrap()))
        .collect();
    assert!(ring.len() > 10);
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        let od = out.display().to_string();
        let args = ["forecast", "--landscape", "demo", "--observe", &o, "--horizon-min", "90", "--seed", "12"];
        let (code, _, e) =
            firefront(&[&args[..], &["--members", "64", "--backend", "cpu", "--out", &od], extra].concat());
        assert_eq!(code, 0, "{e}");
        brier_against(&out, &ring)
    };
    let (none, local) = (run("none", &["--local-log-std", "0"]), run("local", &[]));
    eprintln!("Brier at 90 min: {none:.4} without local factors, {local:.4} with");
    assert!(local < 0.85 * none, "Brier {local} with the local moisture factors, {none} without");
    // without members that learn, the flags mean nothing: refused, naming themselves
    for (flag, v) in [("--local-factor", "rate"), ("--local-log-std", "0.2")] {
        let (code, _, e) = firefront(&["forecast", "--landscape", "demo", "--horizon-min", "10", flag, v, "--out", &t]);
        assert_eq!(code, 2, "{e}");
        assert!(e.contains(flag) && e.contains("--observe"), "{e}");
    }
    let (code, _, e) =
        firefront(&["forecast", "--landscape", "demo", "--observe", &o, "--local-log-std", "2", "--out", &t]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--local-log-std"), "{e}");
}

/// `--fuel-swap P` (fuel-map error): on a map of GR2 with every other perturbation off, P = 0
/// writes what no flag writes and burns what `spread` burns on the map; P = 1 has every member
/// burn GR1 or GR3 (GR2's neighbours), so the cells all members burn are GR1's fire, the cells
/// any member burns GR3's, and the members' mean burned area lies between them (half of each,
/// to the draw). forecast.json records P; out of [0, 1], NaN, or without --landscape it exits 2.
#[test]
fn fuel_swaps_burn_the_mapped_models_neighbours() {
    use firefront::landscape::{lcp::write_lcp, Landscape, LandscapeGrid};
    let dir = tempfile::tempdir().unwrap();
    let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 600_000.0, y_min_m: 4_200_000.0, cell_m: 30.0 };
    let lcp = |code: u16| {
        let p = dir.path().join(format!("fm{code}.lcp"));
        std::fs::write(&p, write_lcp(&Landscape::uniform(grid, code, 0.0, 0.0))).unwrap();
        p.display().to_string()
    };
    let weather = ["--wind-20ft-m-s", "6", "--wind-from-deg", "270", "--fuel-moisture", "6,7,8,60,90"];
    let rc = common::start_ring_csv(dir.path(), 600_900.0, 4_201_500.0);
    let spread_m2 = |code: u16| -> f64 {
        let out = dir.path().join(format!("sp{code}"));
        let (l, o) = (lcp(code), out.display().to_string());
        let mut args = vec!["spread", "--landscape", &l, "--minutes", "30", "--ignition", &rc, "--out", &o];
        args.extend(weather);
        let (code, _, e) = firefront(&args);
        assert_eq!(code, 0, "{e}");
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        s["area_m2"].as_f64().unwrap()
    };
    let (a1, a2, a3) = (spread_m2(101), spread_m2(102), spread_m2(103));
    let map = lcp(102);
    let forecast = |extra: &[&str], name: &str| -> (i32, std::path::PathBuf, String) {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let mut args =
            vec!["forecast", "--landscape", &map, "--members", "64", "--horizon-min", "30", "--cell-m", "15"];
        args.extend(weather);
        args.extend(["--ignition-x-m", "600900", "--ignition-y-m", "4201500", "--backend", "cpu", "--out", &o]);
        args.extend(common::FORECAST_UNPERTURBED);
        args.extend(extra);
        let (code, _, e) = firefront(&args);
        (code, out, e)
    };
    // areas of the cells every member burns, some member burns, and the members' mean
    let areas = |out: &std::path::Path| -> (f64, f64, f64) {
        let p = firefront::field::Raster::read_esri_ascii(&out.join("burn_probability.asc")).unwrap();
        let cell = p.cellsize_m * p.cellsize_m;
        let count = |f: &dyn Fn(f64) -> bool| p.values.iter().filter(|&&v| v >= 0.0 && f(v)).count() as f64 * cell;
        let mean: f64 = p.values.iter().filter(|&&v| v > 0.0).sum::<f64>() * cell;
        (count(&|v| v >= 0.999), count(&|v| v > 0.0), mean)
    };
    let (code, plain, e) = forecast(&[], "plain");
    assert_eq!(code, 0, "{e}");
    let (code, zero, e) = forecast(&["--fuel-swap", "0"], "zero");
    assert_eq!(code, 0, "{e}");
    let read = |d: &std::path::Path| std::fs::read(d.join("burn_probability.asc")).unwrap();
    assert_eq!(read(&plain), read(&zero), "--fuel-swap 0 is no swap");
    let (all2, _, _) = areas(&zero);
    assert!((all2 - a2).abs() < 0.06 * a2, "GR2: forecast {all2} against spread {a2} m²");
    let (code, swapped, e) = forecast(&["--fuel-swap", "1"], "swapped");
    assert_eq!(code, 0, "{e}");
    let (every, some, mean) = areas(&swapped);
    eprintln!("m²: spread GR1 {a1:.0}, GR2 {a2:.0}, GR3 {a3:.0}; swapped: every member {every:.0}, some {some:.0}, mean {mean:.0}");
    assert!(a1 < 0.7 * a2 && a3 > 1.3 * a2, "the neighbours burn otherwise: {a1} {a2} {a3}");
    assert!((every - a1).abs() < 0.08 * a1, "all members burn GR1's fire: {every} against {a1}");
    assert!((some - a3).abs() < 0.08 * a3, "some member burns GR3's: {some} against {a3}");
    let half = 0.5 * (a1 + a3);
    assert!((mean - half).abs() < 0.2 * half, "mean {mean} against {half}");
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(swapped.join("forecast.json")).unwrap()).unwrap();
    assert_eq!(f["weather"]["fuel_swap_probability"], 1.0, "{}", f["weather"]);
    for bad in ["1.5", "-0.1", "nan"] {
        let (code, _, e) = forecast(&["--fuel-swap", bad], "bad");
        assert_eq!(code, 2, "{bad}: {e}");
        assert!(e.contains("--fuel-swap"), "{e}");
    }
    let o = dir.path().join("x").display().to_string();
    let (code, _, e) = firefront(&["forecast", "--fuel-swap", "0.5", "--out", &o]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--fuel-swap") && e.contains("--landscape"), "{e}");
}

/// `forecast --landscape --fuel-swap P --observe`: an observed perimeter teaches the members
/// their fuel choices with their moistures. A uniform GR2 map whose fire burns as GR3 (`spread`
/// on a GR3 copy, its 20-min perimeter observed): after the update more members burn GR2 as GR3
/// than the prior's quarter, and the forecast burns more than with the choices kept
/// (`--keep-fuel-choices`), which the observations list without the shares.
#[test]
fn an_observed_perimeter_teaches_the_members_fuel_choices() {
    let dir = tempfile::tempdir().unwrap();
    let lcp = |code: u16| common::flatland_lcp(dir.path(), code).display().to_string();
    let weather = ["--wind-20ft-m-s", "6", "--wind-from-deg", "270", "--fuel-moisture", "6,7,8,60,90"];
    let rc = common::start_ring_csv(dir.path(), 900.0, 1500.0);
    let (map, gr3) = (lcp(102), lcp(103));
    let truth = dir.path().join("truth");
    let t = truth.display().to_string();
    let mut args = vec!["spread", "--landscape", &gr3, "--minutes", "20", "--snapshot-every-min", "10"];
    args.extend(["--ignition", &rc, "--out", &t]);
    args.extend(weather);
    let (code, _, e) = firefront(&args);
    assert_eq!(code, 0, "{e}");
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(truth.join("perimeters.geojson")).unwrap()).unwrap();
    let f = gj["features"].as_array().unwrap().iter().find(|f| f["properties"]["t_min"] == 20.0).unwrap().clone();
    let obs = dir.path().join("obs.geojson");
    std::fs::write(&obs, serde_json::json!({ "type": "FeatureCollection", "features": [f] }).to_string()).unwrap();
    let obs = obs.display().to_string();
    let forecast = |extra: &[&str], name: &str| -> (i32, std::path::PathBuf, String) {
        let out = dir.path().join(name);
        let o = out.display().to_string();
        let mut args = vec!["forecast", "--landscape", &map, "--members", "64", "--horizon-min", "30", "--seed", "3"];
        args.extend(weather);
        args.extend(["--ignition-x-m", "900", "--ignition-y-m", "1500", "--backend", "cpu", "--out", &o]);
        args.extend(extra);
        let (code, _, e) = firefront(&args);
        (code, out, e)
    };
    let json = |d: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("forecast.json")).unwrap()).unwrap()
    };
    let (code, learned, e) = forecast(&["--fuel-swap", "0.5", "--observe", &obs], "learned");
    assert_eq!(code, 0, "{e}");
    let (code, kept, e) = forecast(&["--fuel-swap", "0.5", "--observe", &obs, "--keep-fuel-choices"], "kept");
    assert_eq!(code, 0, "{e}");
    let analysis = |d: &std::path::Path| json(d)["observations"]["analyses"][0].clone();
    let shares = analysis(&learned)["fuel_choice_shares"]["102"].clone();
    let on = |c: &str| shares[c].as_f64().unwrap();
    eprintln!("after the look: GR2 as GR1 {:.2}, GR2 {:.2}, GR3 {:.2}", on("101"), on("102"), on("103"));
    assert!(on("103") > 0.4 && on("103") > on("101"), "{shares}");
    assert!((on("101") + on("102") + on("103") - 1.0).abs() < 1e-9);
    assert!(analysis(&kept).get("fuel_choice_shares").is_none(), "{}", analysis(&kept));
    let burned = |d: &std::path::Path| -> f64 {
        let p = firefront::field::Raster::read_esri_ascii(&d.join("burn_probability.asc")).unwrap();
        p.values.iter().filter(|&&v| v > 0.0).sum::<f64>() * p.cellsize_m * p.cellsize_m
    };
    let (bl, bk) = (burned(&learned), burned(&kept));
    assert!(bl > bk, "members' mean burned area: learned {bl} m², kept {bk} m²");
    // nothing to keep without swaps, nothing to learn from without --observe
    for extra in [vec!["--keep-fuel-choices", "--observe", &obs], vec!["--keep-fuel-choices", "--fuel-swap", "0.5"]] {
        let (code, _, e) = forecast(&extra, "bad");
        assert_eq!(code, 2, "{extra:?}: {e}");
        assert!(e.contains("--keep-fuel-choices"), "{e}");
    }
    let o = dir.path().join("x").display().to_string();
    let (code, _, e) = firefront(&["forecast", "--keep-fuel-choices", "--out", &o]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--keep-fuel-choices") && e.contains("--landscape"), "{e}");
}
