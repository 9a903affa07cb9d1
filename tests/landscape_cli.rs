//! `firefront spread --landscape`: outputs a GIS opens (GeoTIFF with the CRS, WGS84 GeoJSON,
//! perimeters with polygon/ring columns), several fires, barriers, and the refusals.

mod common;

use common::{firefront, usage_error};
use std::path::Path;

fn read_tif_f32(path: &Path) -> (u32, u32, Vec<f32>) {
    let f = std::fs::File::open(path).unwrap();
    let mut d = tiff::decoder::Decoder::new(std::io::BufReader::new(f)).unwrap();
    let (w, h) = d.dimensions().unwrap();
    match d.read_image().unwrap() {
        tiff::decoder::DecodingResult::F32(v) => (w, h, v),
        _ => panic!("not f32"),
    }
}

#[test]
fn demo_run_writes_perimeters_and_rasters() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    let (code, stdout, stderr) =
        firefront(&["spread", "--landscape", "demo", "--minutes", "120", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    // defaults are said, once each
    assert!(stderr.contains("no wind given") && stderr.contains("no fuel moistures given"), "{stderr}");
    let csv = std::fs::read_to_string(out.join("perimeters.csv")).unwrap();
    assert!(csv.starts_with("t_min,clock,role,polygon,ring,vertex,x_m,y_m\n"));
    let rows = csv.lines().count();
    assert!(rows > 50, "{rows}");
    let (w, h, arrival) = read_tif_f32(&out.join("arrival_time_min.tif"));
    assert_eq!((w, h), (200, 200));
    let burned = arrival.iter().filter(|&&t| t >= 0.0).count();
    assert!(burned > 100, "{burned}");
    assert!(arrival.iter().all(|&t| t == -9999.0 || (0.0..=120.0).contains(&t)));
    let (_, _, ros) = read_tif_f32(&out.join("rate_of_spread_m_per_min.tif"));
    assert!(ros.iter().zip(&arrival).all(|(&r, &t)| (t < 0.0) == (r == -9999.0)), "ROS where burned, NODATA elsewhere");
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perimeters.geojson")).unwrap()).unwrap();
    let f0 = &gj["features"][0];
    assert_eq!(f0["geometry"]["type"], "MultiPolygon");
    let lon = f0["geometry"]["coordinates"][0][0][0][0].as_f64().unwrap();
    let lat = f0["geometry"]["coordinates"][0][0][0][1].as_f64().unwrap();
    // the demo sits in the northern Sierra Nevada
    assert!((-122.0..-119.0).contains(&lon) && (37.0..40.0).contains(&lat), "{lon} {lat}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["t_min"], 120.0);
    assert!(s["crs"].as_str().unwrap().contains("5070"));
}

#[test]
fn gdal_reads_the_rasters_with_their_crs() {
    let have = std::process::Command::new("gdalinfo").arg("--version").output().is_ok();
    if !have {
        assert!(std::env::var("FIREFRONT_REQUIRE_GDAL").is_err(), "gdalinfo required but missing");
        eprintln!("skipped: no gdalinfo");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let (code, _, e) = firefront(&["spread", "--landscape", "demo", "--minutes", "30", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{e}");
    for name in ["arrival_time_min.tif", "crown_fire_activity.tif", "flame_length_m.tif"] {
        let o = std::process::Command::new("gdalinfo").arg("-json").arg(out.join(name)).output().unwrap();
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(j["size"], serde_json::json!([200, 200]), "{name}");
        let wkt = j["coordinateSystem"]["wkt"].as_str().unwrap_or("");
        assert!(wkt.contains("Albers"), "{name}: {wkt}");
        let gt = j["geoTransform"].as_array().unwrap();
        assert_eq!(gt[0].as_f64(), Some(-2_100_000.0));
        assert_eq!(gt[1].as_f64(), Some(30.0));
    }
    let o = std::process::Command::new("ogrinfo")
        .args(["-so", "-al"])
        .arg(out.join("perimeters.geojson"))
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&o.stdout).contains("Multi Polygon"));
}

#[test]
fn two_fires_from_an_ignition_csv_and_a_barrier_ring() {
    let dir = tempfile::tempdir().unwrap();
    let ign = dir.path().join("ign.csv");
    // two point fires on the demo's grass, 600 m apart
    std::fs::write(&ign, "fire,x_m,y_m\n1,-2097300,2041800\n2,-2096700,2041800\n").unwrap();
    let out = dir.path().join("two");
    let (code, _, e) = firefront(&[
        "spread",
        "--landscape",
        "demo",
        "--minutes",
        "10",
        "--ignition",
        ign.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{e}");
    let csv = std::fs::read_to_string(out.join("perimeters.csv")).unwrap();
    let first: std::collections::BTreeSet<&str> =
        csv.lines().skip(1).filter(|l| l.starts_with("0.0,")).map(|l| l.split(',').nth(3).unwrap()).collect();
    assert_eq!(first.len(), 2, "two polygons at t = 0");

    // a barrier polygon (a 200 m square north-east of the ignition, downwind) never burns,
    // while the ground beside it does
    let bar = dir.path().join("bar.csv");
    std::fs::write(&bar, "x_m,y_m\n-2097150,2041900\n-2096950,2041900\n-2096950,2042100\n-2097150,2042100\n").unwrap();
    let out2 = dir.path().join("held");
    let (code, _, e) = firefront(&[
        "spread",
        "--landscape",
        "demo",
        "--minutes",
        "240",
        "--ignition-x-m",
        "-2097300",
        "--ignition-y-m",
        "2041800",
        "--barriers",
        bar.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{e}");
    assert!(e.contains("cells made non-burnable"), "{e}");
    let (w, _, arrival) = read_tif_f32(&out2.join("arrival_time_min.tif"));
    let at = |x: f64, y: f64| {
        arrival[((2_046_000.0 - y) / 30.0) as usize * w as usize + ((x + 2_100_000.0) / 30.0) as usize]
    };
    assert_eq!(at(-2097050.0, 2042000.0), -9999.0, "the barrier burned");
    assert!(at(-2097250.0, 2042000.0) >= 0.0, "west of the barrier burned");
    assert!(at(-2097050.0, 2042200.0) >= 0.0, "north of the barrier burned");
}

#[test]
fn landscape_refusals_name_the_flag_or_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let o = out.to_str().unwrap();
    let e = usage_error(&["spread", "--landscape", "demo", "--wind-speed", "3", "--out", o], &[]);
    assert!(e.contains("--wind-speed and --landscape"), "{e}");
    let e = usage_error(&["spread", "--landscape", "demo", "--wind-toward-deg", "30", "--out", o], &[]);
    assert!(e.contains("--wind-toward-deg and --landscape"), "{e}");
    let e = usage_error(&["spread", "--wind-from-deg", "30", "--out", o], &[]);
    assert!(e.contains("--wind-from-deg") && e.contains("--landscape"), "{e}");
    let e = usage_error(&["spread", "--landscape", "/nonexistent/x.lcp", "--out", o], &[]);
    assert!(e.contains("/nonexistent/x.lcp"), "{e}");
    let e = usage_error(&["spread", "--landscape", "demo", "--wind-20ft-m-s", "1e9", "--out", o], &[]);
    assert!(e.contains("--wind-20ft-m-s"), "{e}");
    let e = usage_error(&["spread", "--landscape", "demo", "--omega-m", "0.5", "--out", o], &[]);
    assert!(e.contains("--omega-m") && e.contains("tenth of the cell"), "{e}");
    let e = usage_error(&["spread", "--landscape", "demo", "--fuel-moisture", "6,7,8", "--out", o], &[]);
    assert!(e.contains("--fuel-moisture"), "{e}");
    // a steady wind has no stream to read `--start` with: it is checked all the same
    let e = usage_error(&["spread", "--landscape", "demo", "--start", "noon", "--out", o], &[]);
    assert!(e.contains("--start") && e.contains("ISO 8601"), "{e}");
    // the middle of the demo's lake
    let e = usage_error(
        &["spread", "--landscape", "demo", "--ignition-x-m", "-2096700", "--ignition-y-m", "2042400", "--out", o],
        &[],
    );
    assert!(e.contains("non-burnable"), "{e}");
    let e =
        usage_error(&["spread", "--landscape", "demo", "--ignition-x-m", "0", "--ignition-y-m", "0", "--out", o], &[]);
    assert!(e.contains("not on the landscape"), "{e}");
    assert!(!out.exists(), "nothing written on refusal");
}

#[test]
fn landscape_scenario_with_a_custom_fuel_model() {
    use firefront::landscape::{lcp::write_lcp, Landscape, LandscapeGrid};
    let dir = tempfile::tempdir().unwrap();
    let grid = LandscapeGrid { ncols: 40, nrows: 40, x_min_m: 1000.0, y_min_m: 2000.0, cell_m: 30.0 };
    let land = Landscape::uniform(grid, 150, 0.0, 0.0);
    std::fs::write(dir.path().join("custom.lcp"), write_lcp(&land)).unwrap();
    // the built-in example, on this landscape, with the custom model uncommented
    let example = firefront::scenario::landscape::EXAMPLE;
    let model: String = example
        .lines()
        .skip_while(|l| !l.starts_with("# [[fuel_models]]"))
        .map(|l| format!("{}\n", l.trim_start_matches("# ")))
        .collect();
    let head = "[landscape]\nfile = \"custom.lcp\"\n[weather]\nwind_20ft_m_per_s = 5\nwind_from_deg = 270\n\
                [moisture]\nfuel_moisture = [6, 7, 8, 60, 90]\n[ignition]\nx_m = 1300\ny_m = 2600\n[run]\nminutes = 30\n";
    let with = dir.path().join("with.toml");
    std::fs::write(&with, format!("{head}{model}")).unwrap();
    let (code, out, e) = firefront(&["check", with.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}{e}");
    let o = dir.path().join("o");
    let (code, _, e) = firefront(&["spread", "--scenario", with.to_str().unwrap(), "--out", o.to_str().unwrap()]);
    assert_eq!(code, 0, "{e}");
    let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(o.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["t_min"], 30.0, "the file's minutes");
    assert!(s["area_m2"].as_f64().unwrap() > 1000.0, "the custom grass burned");
    // a flag wins over the file
    let o2 = dir.path().join("o2");
    let (code, _, e) =
        firefront(&["spread", "--scenario", with.to_str().unwrap(), "--minutes", "10", "--out", o2.to_str().unwrap()]);
    assert_eq!(code, 0, "{e}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(o2.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["t_min"], 10.0);
    // without the model, code 150 is unknown: exit 2 naming it
    let without = dir.path().join("without.toml");
    std::fs::write(&without, head).unwrap();
    let e = usage_error(&["spread", "--scenario", without.to_str().unwrap(), "--out", o.to_str().unwrap()], &[]);
    assert!(e.contains("150"), "{e}");
    let e = usage_error(&["check", without.to_str().unwrap()], &[]);
    assert!(e.contains("150"), "{e}");
}

#[test]
fn fronts_that_outgrow_the_memory_budget_stop_with_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big");
    let o = out.to_str().unwrap();
    for args in [
        vec![
            "spread",
            "--landscape",
            "demo",
            "--omega-m",
            "3",
            "--max-spacing-m",
            "3",
            "--minutes",
            "300",
            "--snapshot-every-min",
            "5",
            "--max-memory",
            "1M",
        ],
        vec!["spread", "--omega-m", "1", "--minutes", "60", "--max-memory", "2M"],
    ] {
        let mut a = args.clone();
        a.extend(["--out", o]);
        let (code, _, e) = firefront(&a);
        assert_eq!(code, 1, "{a:?}: {e}");
        assert!(e.contains("memory budget") && e.contains("vertices"), "{e}");
        let left: Vec<_> = std::fs::read_dir(&out).map(|d| d.flatten().collect()).unwrap_or_default();
        assert!(left.is_empty(), "nothing written: {left:?}");
    }
}

/// A FARSITE inputs file gives the run what the equivalent flags give: byte-identical outputs.
#[test]
fn a_farsite_inputs_file_runs_as_its_flags() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let raws = "RAWS_ELEVATION: 2000\nRAWS_UNITS: English\nRAWS: 3\n\
                2020 6 1 0800 80 13 0.00 8 250 100\n2020 6 1 0900 80 13 0.00 14 270 100\n2020 6 1 1000 80 13 0.00 10 300 100\n";
    std::fs::write(d.join("w.wxs"), raws).unwrap();
    std::fs::write(d.join("m.fms"), "0 6 7 8 60 90\n102 5 6 7 50 80\n").unwrap();
    let input = format!(
        "FARSITE INPUTS FILE VERSION 1.0\nFARSITE_START_TIME: 06 01 0800\nFARSITE_END_TIME: 06 01 0930\n\
         FARSITE_TIMESTEP: 5\nFARSITE_VISIBLESTEP: 30\nFARSITE_DISTANCE_RES: 45.0\nFARSITE_PERIMETER_RES: 90.0\n\
         FARSITE_SPOT_PROBABILITY: 0.0\nNUMBER_PROCESSORS: 1\n\nFUEL_MOISTURES_DATA: 2\n0 6 7 8 60 90\n102 5 6 7 50 80\n\n\
         {raws}\nFOLIAR_MOISTURE_CONTENT: 110\nCROWN_FIRE_METHOD: Finney\n"
    );
    std::fs::write(d.join("run.input"), input).unwrap();
    let out_file = d.join("from-file");
    let out_flags = d.join("from-flags");
    let (code, stdout, stderr) = firefront(&[
        "spread",
        "--landscape",
        "demo",
        "--farsite-input",
        d.join("run.input").to_str().unwrap(),
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    assert!(stderr.contains("ignored (no effect on the spread here): NUMBER_PROCESSORS"), "{stderr}");
    assert!(!stderr.contains("no wind given") && !stderr.contains("no fuel moistures given"), "{stderr}");
    let (code, stdout, stderr) = firefront(&[
        "spread",
        "--landscape",
        "demo",
        "--weather",
        d.join("w.wxs").to_str().unwrap(),
        "--start",
        "2020-06-01T08:00",
        "--fms",
        d.join("m.fms").to_str().unwrap(),
        "--minutes",
        "95",
        "--dt-s",
        "300",
        "--snapshot-every-min",
        "30",
        "--distance-resolution-m",
        "45",
        "--max-spacing-m",
        "90",
        "--foliar-moisture-pct",
        "110",
        "--crown-method",
        "finney",
        "--out",
        out_flags.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    for f in ["perimeters.csv", "arrival_time_min.tif", "crown_fire_activity.tif"] {
        let (a, b) = (std::fs::read(out_file.join(f)).unwrap(), std::fs::read(out_flags.join(f)).unwrap());
        assert!(a == b, "{f} differs");
    }
    let csv = std::fs::read_to_string(out_file.join("perimeters.csv")).unwrap();
    assert!(
        csv.lines().any(|l| l.starts_with("95.0,2020-06-01T09:35,")),
        "runs one 5-min step past the end time, with clock times"
    );
    // a flag given beside the file wins, and says so
    let (code, _, stderr) = firefront(&[
        "spread",
        "--landscape",
        "demo",
        "--farsite-input",
        d.join("run.input").to_str().unwrap(),
        "--minutes",
        "30",
        "--out",
        d.join("short").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("not taken from the file: --minutes"), "{stderr}");
    // a keyword it cannot honour: exit 2, naming the file and the line
    std::fs::write(d.join("bad.input"), "FARSITE_TIMESTEP: 30\nROS_ADJUST_FILE: adj.adj\n").unwrap();
    let bad = d.join("bad.input");
    let (code, _, stderr) = firefront(&[
        "spread",
        "--landscape",
        "demo",
        "--farsite-input",
        bad.to_str().unwrap(),
        "--out",
        d.join("x").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("bad.input") && stderr.contains("line 2: ROS_ADJUST_FILE"), "{stderr}");
    assert!(!d.join("x").exists(), "nothing written");
}

/// `TestFARSITE`'s command file (landscape, inputs file, ignition, barrier) runs as the flags that
/// name the same files.
#[test]
fn a_farsite_command_file_names_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let lcp = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/landfire/LF_clip_gdal.lcp");
    std::fs::write(d.join("ign.csv"), "x_m,y_m\n1842045,2608485\n").unwrap();
    std::fs::write(
        d.join("run.input"),
        "FARSITE_START_TIME: 06 01 0800\nFARSITE_END_TIME: 06 01 0900\nFARSITE_TIMESTEP: 60\n\
         FUEL_MOISTURES_DATA: 1\n0 6 7 8 60 90\nWIND_SPEED: 15\nWIND_DIRECTION: 225\n",
    )
    .unwrap();
    std::fs::write(d.join("cmd.txt"), format!("{} run.input ign.csv 0 out/run 1\n", lcp.display())).unwrap();
    let (a, b) = (d.join("a"), d.join("b"));
    let (code, _, stderr) =
        firefront(&["spread", "--farsite-command", d.join("cmd.txt").to_str().unwrap(), "--out", a.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let (code, _, stderr) = firefront(&[
        "spread",
        "--landscape",
        lcp.to_str().unwrap(),
        "--farsite-input",
        d.join("run.input").to_str().unwrap(),
        "--ignition",
        d.join("ign.csv").to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    for f in ["perimeters.csv", "arrival_time_min.tif"] {
        assert!(std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["t_min"], 120.0, "to one 60-min step past the end time");
    // a file of two runs is refused, naming it
    std::fs::write(
        d.join("two.txt"),
        format!("{0} run.input ign.csv 0 o 1\n{0} run.input ign.csv 0 p 1\n", lcp.display()),
    )
    .unwrap();
    let (code, _, stderr) = firefront(&[
        "spread",
        "--farsite-command",
        d.join("two.txt").to_str().unwrap(),
        "--out",
        d.join("c").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("two.txt") && stderr.contains("2 runs"), "{stderr}");
}

/// FARSITE's burn periods: the fire spreads in its windows and holds between them.
#[test]
fn burn_periods_hold_the_fire_between_windows() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("bp.input");
    std::fs::write(
        &input,
        "FARSITE_START_TIME: 06 01 1200\nFARSITE_END_TIME: 06 02 1300\nFARSITE_TIMESTEP: 60\nFARSITE_VISIBLESTEP: 60\n\
         FARSITE_BURN_PERIODS: 2\n06 01 1200 1400\n06 02 1200 1300\nFUEL_MOISTURES_DATA: 1\n0 6 7 8 60 90\n\
         WIND_SPEED: 10\nWIND_DIRECTION: 225\n",
    )
    .unwrap();
    let out = d.join("out");
    let (code, _, stderr) = firefront(&[
        "spread",
        "--landscape",
        "demo",
        "--farsite-input",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(out.join("perimeters.csv")).unwrap();
    let area = |t: &str| {
        let p: Vec<(f64, f64)> = csv
            .lines()
            .filter(|l| l.split(',').next() == Some(t))
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (f[6].parse().unwrap(), f[7].parse().unwrap())
            })
            .collect();
        let n = p.len();
        0.5 * (0..n).map(|i| p[i].0 * p[(i + 1) % n].1 - p[(i + 1) % n].0 * p[i].1).sum::<f64>().abs()
    };
    assert!(area("60.0") < area("120.0"), "spreads in the first window");
    assert_eq!(area("120.0"), area("1440.0"), "holds overnight");
    assert!(area("1500.0") > area("1440.0"), "spreads in the second");
    assert_eq!(area("1500.0"), area("1560.0"), "holds after it, to one step past the end");
}

/// `firefront check` on a FARSITE inputs file: a summary and its notices, or exit 2 naming the
/// line or the file it names that is not there.
#[test]
fn check_reads_a_farsite_inputs_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let good = d.join("run.input");
    std::fs::write(
        &good,
        "FARSITE_START_TIME: 06 01 1200\nFARSITE_END_TIME: 06 01 1500\nFARSITE_TIMESTEP: 60\n\
         FUEL_MOISTURES_DATA: 1\n0 6 7 8 60 90\nRAWS_UNITS: English\nRAWS: 1\n2020 6 1 1200 80 13 0.00 8 250 100\n",
    )
    .unwrap();
    let (code, stdout, stderr) = firefront(&["check", good.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("run: 240 min from 2020-06-01T12:00") && stdout.contains("1 period(s) of RAWS rows"),
        "{stdout}"
    );
    assert!(stdout.contains("dead-fuel moistures: conditioned through the stream's temperature"), "{stdout}");
    let missing = d.join("missing.input");
    std::fs::write(&missing, "FARSITE_TIMESTEP: 60\nFUEL_MOISTURE_FILE: nowhere.fms\n").unwrap();
    let (code, _, stderr) = firefront(&["check", missing.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("missing.input") && stderr.contains("nowhere.fms: no such file"), "{stderr}");
}

/// FARSITE's custom fuel models (`CUSTOM_FUELS_DATA`): Anderson's FM1 given as custom model 150
/// burns as built-in FM1 does on the same landscape (to 1e-4 of the area).
#[test]
fn custom_fuels_of_an_inputs_file_burn_as_their_standard_twins() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let grid =
        firefront::landscape::LandscapeGrid { ncols: 40, nrows: 40, x_min_m: 1000.0, y_min_m: 2000.0, cell_m: 30.0 };
    common::write_custom_fm1_twins(d, grid);
    let run = |lcp: &str, input: &str, out: &str| {
        let (code, _, stderr) = firefront(&[
            "spread",
            "--landscape",
            d.join(lcp).to_str().unwrap(),
            "--farsite-input",
            d.join(input).to_str().unwrap(),
            "--ignition-x-m",
            "1300",
            "--ignition-y-m",
            "2600",
            "--out",
            d.join(out).to_str().unwrap(),
        ]);
        (code, stderr)
    };
    let (code, e) = run("custom.lcp", "custom.input", "a");
    assert_eq!(code, 0, "{e}");
    let (code, e) = run("fm1.lcp", "fm1.input", "b");
    assert_eq!(code, 0, "{e}");
    let area = |o: &str| {
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join(o).join("summary.json")).unwrap()).unwrap();
        s["area_m2"].as_f64().unwrap()
    };
    // (the built-in table holds FM1's load in lb/ft², rounded: 1e-5 apart in area)
    assert!(area("a") > 1000.0 && (area("a") - area("b")).abs() < 1e-4 * area("b"), "{} vs {}", area("a"), area("b"));
    // without the custom rows, code 150 is unknown: exit 2 naming it
    let (code, e) = run("custom.lcp", "fm1.input", "c");
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("150"), "{e}");
}
