//! `firefront forecast --landscape` with what `spread --landscape` takes from files: a weather
//! stream (winds and moistures per period), an ignition file, barriers, FARSITE's inputs and
//! command files. Unperturbed members must burn what `spread` burns from the same inputs, and
//! the inputs must matter (a steady wind, or no barrier, burns something else).

mod common;

use common::firefront;
use firefront::geometry::Polygon;
use firefront::landscape::demo::{DEMO_IGNITION_M, DEMO_X_MIN_M, DEMO_Y_MIN_M};
use std::path::Path;

/// `forecast` with `args` into `out` (CPU, 10-m output cells); exit code and stderr.
fn forecast(args: &[&str], out: &Path, unperturbed: bool) -> (i32, String) {
    let o = out.display().to_string();
    let mut all = vec!["forecast", "--members", "4", "--cell-m", "10", "--backend", "cpu", "--out", &o];
    if unperturbed {
        all.extend(common::FORECAST_UNPERTURBED);
    }
    all.extend(args);
    let (code, _, stderr) = firefront(&all);
    (code, stderr)
}

/// `spread` with `args` into `out`, from a 10-m circle of 16 vertices as the forecast starts.
fn spread(args: &[&str], out: &Path) {
    let o = out.display().to_string();
    let mut all = vec!["spread", "--ignition-radius-m", "10", "--out", &o];
    all.extend(args);
    let (code, _, stderr) = firefront(&all);
    assert_eq!(code, 0, "{stderr}");
}

/// Sørensen of a forecast's P50 against `spread`'s ring at `t_min`.
fn agreement(forecast_out: &Path, spread_out: &Path, t_min: f64) -> f64 {
    firefront::ensemble::skill::sorensen(&common::forecast_p50(forecast_out), &common::spread_ring(spread_out, t_min)).0
}

fn forecast_json(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("forecast.json")).unwrap()).unwrap()
}

/// A stream whose wind turns from west to south-south-west and strengthens at 30 min: the
/// unperturbed members burn what `spread` burns on it, not what the first period's steady wind
/// would; a stream of one period is the steady wind to the byte.
#[test]
fn a_weather_stream_turns_the_members_as_spread_does() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let stream = d.join("stream.csv");
    std::fs::write(&stream, "t_min,wind_20ft_m_per_s,wind_from_deg\n0,4.5,270\n30,8,200\n").unwrap();
    let s = stream.display().to_string();
    let common = ["--landscape", "demo", "--horizon-min", "60"];
    let (code, e) = forecast(&[&common[..], &["--weather", &s]].concat(), &d.join("f"), true);
    assert_eq!(code, 0, "{e}");
    spread(&["--landscape", "demo", "--minutes", "60", "--weather", &s], &d.join("s"));
    let steady = ["--wind-20ft-m-s", "4.5", "--wind-from-deg", "270"];
    let (code, e) = forecast(&[&common[..], &steady].concat(), &d.join("f0"), true);
    assert_eq!(code, 0, "{e}");
    let (with, without) = (agreement(&d.join("f"), &d.join("s"), 60.0), agreement(&d.join("f0"), &d.join("s"), 60.0));
    eprintln!("Sørensen with spread on the stream: forecast on it {with:.4}, on its first period's wind {without:.4}");
    assert!(with > 0.97, "{with}");
    assert!(without < 0.8, "{without}");
    let w = &forecast_json(&d.join("f"))["weather"];
    assert_eq!(w["stream"]["periods"], 2, "{w}");
    assert_eq!(w["stream"]["moistures_per_period"], false, "{w}");

    // one period: the steady wind's forecast, perturbed members and all
    let one = d.join("one.csv");
    std::fs::write(&one, "t_min,wind_20ft_m_per_s,wind_from_deg\n0,4.5,270\n").unwrap();
    let (code, e) = forecast(&[&common[..], &["--weather", one.to_str().unwrap()]].concat(), &d.join("g"), false);
    assert_eq!(code, 0, "{e}");
    let (code, e) = forecast(&[&common[..], &steady].concat(), &d.join("g0"), false);
    assert_eq!(code, 0, "{e}");
    for f in ["burn_probability.asc", "arrival_p50_min.asc", "perimeters_probability.csv"] {
        assert_eq!(std::fs::read(d.join("g").join(f)).unwrap(), std::fs::read(d.join("g0").join(f)).unwrap(), "{f}");
    }
}

/// Moistures per period hold for every fuel model from their period on: a fuel bed wetted at
/// 30 min burns as `spread` burns it, and far less than the dry stream's.
#[test]
fn moistures_per_period_follow_the_stream() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let wet = d.join("wet.csv");
    std::fs::write(
        &wet,
        "t_min,wind_20ft_m_per_s,wind_from_deg,m1h_pct,m10h_pct,m100h_pct,herb_pct,woody_pct\n\
         0,6,250,6,7,8,60,90\n30,6,250,12,13,14,90,120\n",
    )
    .unwrap();
    let dry = d.join("dry.csv");
    std::fs::write(&dry, "t_min,wind_20ft_m_per_s,wind_from_deg\n0,6,250\n").unwrap();
    let common = ["--landscape", "demo", "--horizon-min", "60", "--fuel-moisture", "6,7,8,60,90"];
    let (code, e) = forecast(&[&common[..], &["--weather", wet.to_str().unwrap()]].concat(), &d.join("f"), true);
    assert_eq!(code, 0, "{e}");
    let (code, e) = forecast(&[&common[..], &["--weather", dry.to_str().unwrap()]].concat(), &d.join("f0"), true);
    assert_eq!(code, 0, "{e}");
    spread(&["--landscape", "demo", "--minutes", "60", "--weather", wet.to_str().unwrap()], &d.join("s"));
    let s = agreement(&d.join("f"), &d.join("s"), 60.0);
    let area = |out: &Path| common::forecast_p50(out).iter().map(Polygon::area_m2).sum::<f64>();
    let (wet_m2, dry_m2) = (area(&d.join("f")), area(&d.join("f0")));
    eprintln!("Sørensen with spread {s:.4}; P50 area wetted {wet_m2:.0} m², dry {dry_m2:.0} m²");
    assert!(s > 0.95, "{s}");
    assert!(wet_m2 < 0.5 * dry_m2, "{wet_m2} vs {dry_m2}");
    assert_eq!(forecast_json(&d.join("f"))["weather"]["stream"]["moistures_per_period"], true);
}

/// A FARSITE inputs file on the demo: its RAWS rows, moistures and burn periods; the horizon is
/// its run's length (to one time step past its end, as FARSITE runs), the fronts hold between
/// the burn periods (no cell's P50 arrival falls in the gap), and the members burn what `spread`
/// burns from the same file.
#[test]
fn a_farsite_inputs_file_sets_the_ensemble_forecast() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("run.input");
    std::fs::write(
        &input,
        "FARSITE_START_TIME: 06 01 1200\nFARSITE_END_TIME: 06 01 1400\nFARSITE_TIMESTEP: 60\n\
         FARSITE_BURN_PERIODS: 2\n06 01 1200 1300\n06 01 1400 1600\nFUEL_MOISTURES_DATA: 1\n0 5 6 7 60 90\n\
         RAWS_UNITS: English\nRAWS: 3\n2020 6 1 1200 80 13 0.00 12 250 100\n2020 6 1 1300 80 13 0.00 16 270 100\n\
         2020 6 1 1400 80 13 0.00 10 220 100\n",
    )
    .unwrap();
    let i = input.display().to_string();
    let (code, e) = forecast(&["--landscape", "demo", "--farsite-input", &i], &d.join("f"), true);
    assert_eq!(code, 0, "{e}");
    spread(&["--landscape", "demo", "--farsite-input", &i], &d.join("s"));
    let j = forecast_json(&d.join("f"));
    assert_eq!(j["end_t_min"].as_f64().map(f64::round), Some(180.0), "{}", j["end_t_min"]);
    let w = &j["weather"];
    assert_eq!(w["clock_start"], "2020-06-01T12:00", "{w}");
    assert_eq!(w["stream"]["periods"], 3, "{w}");
    assert_eq!(w["burn_periods_min"], serde_json::json!([[0.0, 60.0], [120.0, 240.0]]), "{w}");
    assert_eq!(w["fuel_moisture_pct"], serde_json::json!([5.0, 6.0, 7.0, 60.0, 90.0]), "{w}");
    let s = agreement(&d.join("f"), &d.join("s"), 180.0);
    eprintln!("Sørensen with spread at 180 min: {s:.4}");
    assert!(s > 0.95, "{s}");
    let arrival = firefront::field::Raster::read_esri_ascii(&d.join("f").join("arrival_p50_min.asc")).unwrap();
    let in_gap = arrival.values.iter().filter(|&&v| v != arrival.nodata && v > 61.0 && v < 120.0).count();
    let after = arrival.values.iter().filter(|&&v| v != arrival.nodata && v > 121.0).count();
    assert_eq!(in_gap, 0, "cells reached while the fire holds");
    assert!(after > 10, "{after} cells reached in the second burn period");
}

/// A command file names the landscape, the inputs file and the ignition; an ignition file of
/// one polygon starts the members from it; barriers stop them as they stop `spread`.
#[test]
fn a_farsite_command_file_with_a_barrier_runs_as_spread_runs_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (x0, y0) = (DEMO_X_MIN_M + DEMO_IGNITION_M.0, DEMO_Y_MIN_M + DEMO_IGNITION_M.1);
    // the ignition: a 20 m square; a 60 m wide strip 300 m downwind (east), 1.5 km long
    std::fs::write(
        d.join("ign.csv"),
        format!(
            "x_m,y_m\n{},{}\n{},{}\n{},{}\n{},{}\n",
            x0 - 10.0,
            y0 - 10.0,
            x0 + 10.0,
            y0 - 10.0,
            x0 + 10.0,
            y0 + 10.0,
            x0 - 10.0,
            y0 + 10.0
        ),
    )
    .unwrap();
    let (bx, by) = (x0 + 300.0, y0 - 750.0);
    std::fs::write(
        d.join("strip.csv"),
        format!("x_m,y_m\n{bx},{by}\n{},{by}\n{},{}\n{bx},{}\n", bx + 60.0, bx + 60.0, by + 1500.0, by + 1500.0),
    )
    .unwrap();
    std::fs::write(
        d.join("run.input"),
        "FARSITE_START_TIME: 06 01 1200\nFARSITE_END_TIME: 06 01 1240\nFARSITE_TIMESTEP: 10\n\
         FUEL_MOISTURES_DATA: 1\n0 6 7 8 60 90\nWIND_SPEED: 15\nWIND_DIRECTION: 270\n",
    )
    .unwrap();
    // (the demo as a file: a command file names its landscape's path)
    std::fs::write(d.join("demo.lcp"), firefront::landscape::lcp::write_lcp(&firefront::landscape::Landscape::demo()))
        .unwrap();
    let p = |n: &str| d.join(n).display().to_string();
    std::fs::write(
        d.join("cmd.txt"),
        format!("{} {} {} {} {} 1\n", p("demo.lcp"), p("run.input"), p("ign.csv"), p("strip.csv"), p("out")),
    )
    .unwrap();
    std::fs::write(
        d.join("cmd0.txt"),
        format!("{} {} {} 0 {} 1\n", p("demo.lcp"), p("run.input"), p("ign.csv"), p("out")),
    )
    .unwrap();
    let (code, e) = forecast(&["--farsite-command", &p("cmd.txt")], &d.join("f"), true);
    assert_eq!(code, 0, "{e}");
    assert!(e.contains("cells made non-burnable"), "{e}");
    let (code, e) = forecast(&["--farsite-command", &p("cmd0.txt")], &d.join("f0"), true);
    assert_eq!(code, 0, "{e}");
    // (spread starts from the same square, as the file gives it)
    let (code, _, e) = firefront(&["spread", "--farsite-command", &p("cmd.txt"), "--out", &p("s")]);
    assert_eq!(code, 0, "{e}");
    // two fires: the monitoring loop follows both (its files say which fire a ring is); its
    // ensemble follows one, refused naming the flag
    std::fs::write(d.join("two.csv"), format!("fire,x_m,y_m\n1,{x0},{y0}\n2,{},{y0}\n", x0 + 900.0)).unwrap();
    std::fs::write(
        d.join("cmd2.txt"),
        format!("{} {} {} 0 {} 1\n", p("demo.lcp"), p("run.input"), p("two.csv"), p("out")),
    )
    .unwrap();
    let (code, _, e) =
        firefront(&["monitor", "--farsite-command", &p("cmd2.txt"), "--minutes", "5", "--out", &p("m2")]);
    assert_eq!(code, 0, "{e}");
    let perims = std::fs::read_to_string(d.join("m2").join("perimeters.csv")).unwrap();
    assert!(perims.lines().next().unwrap().ends_with(",fire"), "{}", perims.lines().next().unwrap());
    assert!(perims.lines().any(|l| l.starts_with("0.0,true,0,") && l.ends_with(",1")), "a second true fire");
    let (code, _, e) =
        firefront(&["monitor", "--farsite-command", &p("cmd2.txt"), "--estimator", "ensemble", "--out", &p("m2e")]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("--estimator") && e.contains("2 separate fires"), "{e}");
    assert!(!d.join("m2e").exists(), "a refused run writes nothing");
    let end = forecast_json(&d.join("f"))["end_t_min"].as_f64().unwrap().round();
    let s = agreement(&d.join("f"), &d.join("s"), end);
    let east = |out: &Path| {
        common::forecast_p50(out).iter().flat_map(|q| q.outer.iter()).map(|q| q.x).fold(f64::MIN, f64::max)
    };
    eprintln!(
        "Sørensen with spread {s:.4}; P50 east edge {:.0} m with the barrier, {:.0} m without",
        east(&d.join("f")) - x0,
        east(&d.join("f0")) - x0
    );
    assert!(s > 0.95, "{s}");
    assert!(east(&d.join("f")) < bx + 60.0 && east(&d.join("f0")) > bx + 100.0, "the strip stops the head");
    assert!(forecast_json(&d.join("f"))["weather"]["ignition_m"].is_null());
}

/// Custom fuel models of an inputs file reach the kernel: FM1 as custom model 150 forecasts as
/// built-in FM1 does (to the rounding of the built-in table's loads).
#[test]
fn custom_fuels_of_an_inputs_file_reach_the_kernel() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let grid =
        firefront::landscape::LandscapeGrid { ncols: 60, nrows: 60, x_min_m: 1000.0, y_min_m: 2000.0, cell_m: 30.0 };
    common::write_custom_fm1_twins(d, grid);
    let run = |lcp: &str, input: &str, out: &str| {
        let args = [
            "--landscape",
            d.join(lcp).to_str().unwrap(),
            "--farsite-input",
            d.join(input).to_str().unwrap(),
            "--ignition-x-m",
            "1300",
            "--ignition-y-m",
            "2900",
        ]
        .map(String::from);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        forecast(&args, &d.join(out), false)
    };
    let (code, e) = run("custom.lcp", "custom.input", "a");
    assert_eq!(code, 0, "{e}");
    let (code, e) = run("fm1.lcp", "fm1.input", "b");
    assert_eq!(code, 0, "{e}");
    let burned = |o: &str| {
        let p = firefront::field::Raster::read_esri_ascii(&d.join(o).join("burn_probability.asc")).unwrap();
        p.values.iter().sum::<f64>()
    };
    let (a, b) = (burned("a"), burned("b"));
    assert!(a > 50.0 && (a - b).abs() < 0.01 * b, "custom {a} vs FM1 {b}");
    assert_eq!(forecast_json(&d.join("a"))["weather"]["custom_fuel_models"], serde_json::json!([150]));
    // without the custom rows, code 150 is unknown: exit 2 naming it
    let (code, e) = run("custom.lcp", "fm1.input", "c");
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("150"), "{e}");
}

/// Bad uses exit 2 naming the flag or the file: a stream beside the wind flags or a midflame
/// wind, the files without --landscape, a bad clock time.
#[test]
fn bad_landscape_files_exit_2_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (x0, y0) = (DEMO_X_MIN_M + DEMO_IGNITION_M.0, DEMO_Y_MIN_M + DEMO_IGNITION_M.1);
    let two = d.join("two.csv");
    std::fs::write(&two, format!("fire,x_m,y_m\n1,{x0},{y0}\n2,{},{y0}\n", x0 + 500.0)).unwrap();
    let stream = d.join("stream.csv");
    std::fs::write(&stream, "time,wind_20ft_m_per_s,wind_from_deg\n2026-07-14T13:00,5,270\n").unwrap();
    let (t, s) = (two.display().to_string(), stream.display().to_string());
    for (args, names) in [
        (vec!["--landscape", "demo", "--weather", &s, "--wind-20ft-m-s", "5"], vec!["--wind-20ft-m-s", "--weather"]),
        (vec!["--landscape", "demo", "--weather", &s, "--wind-midflame-m-s", "2"], vec!["--wind-midflame-m-s"]),
        (vec!["--weather", &s], vec!["--weather", "--landscape"]),
        (vec!["--ignition", &t], vec!["--ignition", "--landscape"]),
        (vec!["--landscape", "demo", "--weather", &s, "--clock-start", "yesterday"], vec!["--clock-start"]),
    ] {
        let (code, e) = forecast(&args, &d.join("out"), false);
        assert_eq!(code, 2, "{args:?}: {e}");
        for n in names {
            assert!(e.contains(n), "{args:?}: no {n} in {e}");
        }
        assert!(!d.join("out").join("forecast.json").exists(), "{args:?} wrote outputs");
    }
}

/// A stream whose wind and moistures change: the GPU's forecast (lavapipe in CI) agrees with the
/// CPU's as the steady one does (its layers and the members' moistures re-uploaded at the
/// change).
#[test]
fn a_stream_forecast_on_gpu_agrees_with_cpu() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let stream = d.join("stream.csv");
    std::fs::write(
        &stream,
        "t_min,wind_20ft_m_per_s,wind_from_deg,m1h_pct,m10h_pct,m100h_pct,herb_pct,woody_pct\n\
         0,8,270,6,7,8,60,90\n15,6,200,9,10,11,80,100\n",
    )
    .unwrap();
    let s = stream.display().to_string();
    common::assert_gpu_forecast_matches_cpu(d, &["--landscape", "demo", "--horizon-min", "30", "--weather", &s], 16);
}

/// Winds on grids that cover the landscape with the stream's winds forecast what the stream
/// forecasts, to the byte; without them the steady wind burns something else.
#[test]
fn wind_grids_over_the_landscape_are_its_stream() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let grid = |name: &str, value: f64| {
        let mut text = format!(
            "ncols 20\nnrows 20\nxllcorner {DEMO_X_MIN_M}\nyllcorner {DEMO_Y_MIN_M}\ncellsize 300\nNODATA_value -9999\n"
        );
        for _ in 0..20 {
            text += &vec![value.to_string(); 20].join(" ");
            text += "\n";
        }
        std::fs::write(d.join(name), text).unwrap();
    };
    grid("a_vel.asc", 4.5);
    grid("a_ang.asc", 270.0);
    grid("b_vel.asc", 8.0);
    grid("b_ang.asc", 200.0);
    std::fs::write(
        d.join("grids.csv"),
        "t_min,speed_file,direction_file\n0,a_vel.asc,a_ang.asc\n30,b_vel.asc,b_ang.asc\n",
    )
    .unwrap();
    std::fs::write(d.join("stream.csv"), "t_min,wind_20ft_m_per_s,wind_from_deg\n0,4.5,270\n30,8,200\n").unwrap();
    let p = |n: &str| d.join(n).display().to_string();
    let common = ["--landscape", "demo", "--horizon-min", "60"];
    let steady = ["--wind-20ft-m-s", "4.5", "--wind-from-deg", "270"];
    let (code, e) = forecast(&[&common[..], &steady, &["--wind-grids", &p("grids.csv")]].concat(), &d.join("g"), false);
    assert_eq!(code, 0, "{e}");
    let (code, e) = forecast(&[&common[..], &["--weather", &p("stream.csv")]].concat(), &d.join("s"), false);
    assert_eq!(code, 0, "{e}");
    let (code, e) = forecast(&[&common[..], &steady].concat(), &d.join("0"), false);
    assert_eq!(code, 0, "{e}");
    let read = |o: &str| std::fs::read(d.join(o).join("burn_probability.asc")).unwrap();
    assert_eq!(read("g"), read("s"), "the grids' forecast is the stream's");
    assert_ne!(read("g"), read("0"), "the grids change nothing");
    assert!(forecast_json(&d.join("g"))["weather"]["wind_grids"].as_str().is_some_and(|s| s.ends_with("grids.csv")));
}

/// `spread`'s outer rings at `t_min` in `out`'s `perimeters.csv` (every fire's).
fn spread_outers(out: &Path, t_min: f64) -> Vec<Vec<firefront::math::Point>> {
    let text = std::fs::read_to_string(out.join("perimeters.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (it, ip, ir, ix, iy) = (col("t_min"), col("polygon"), col("ring"), col("x_m"), col("y_m"));
    let mut rings: std::collections::BTreeMap<usize, Vec<firefront::math::Point>> = Default::default();
    for c in text.lines().skip(1).map(|l| l.split(',').collect::<Vec<_>>()) {
        if (c[it].parse::<f64>().unwrap() - t_min).abs() < 1e-6 && c[ir] == "0" {
            let p = firefront::math::pt(c[ix].parse().unwrap(), c[iy].parse().unwrap());
            rings.entry(c[ip].parse().unwrap()).or_default().push(p);
        }
    }
    rings.into_values().collect()
}

/// Sørensen of two sets of outer rings (each set's union against the other's).
fn sorensen_of_sets(a: &[Vec<firefront::math::Point>], b: &[Vec<firefront::math::Point>]) -> f64 {
    use firefront::geometry::boolean::{overlay, region_area, BoolOp, Fill};
    let (ra, rb): (Vec<&[_]>, Vec<&[_]>) =
        (a.iter().map(Vec::as_slice).collect(), b.iter().map(Vec::as_slice).collect());
    let area = |r: &[&[firefront::math::Point]]| region_area(&overlay(r, &[], BoolOp::Union, Fill::NonZero));
    let both = region_area(&overlay(&ra, &rb, BoolOp::Intersection, Fill::NonZero));
    2.0 * both / (area(&ra) + area(&rb))
}

/// An ignition file of two 10-m circles of 16 vertices on the demo, 583 m apart across its
/// 250° wind (the demo's ignition and one 300 m east, 500 m south of it); its path.
fn two_ignitions(d: &Path) -> String {
    let (x0, y0) = (DEMO_X_MIN_M + DEMO_IGNITION_M.0, DEMO_Y_MIN_M + DEMO_IGNITION_M.1);
    let mut csv = String::from("x_m,y_m,fire\n");
    for (f, (cx, cy)) in [(x0, y0), (x0 + 300.0, y0 - 500.0)].into_iter().enumerate() {
        for k in 0..16 {
            let a = std::f64::consts::TAU * k as f64 / 16.0;
            csv += &format!("{:.3},{:.3},{f}\n", cx + 10.0 * a.cos(), cy + 10.0 * a.sin());
        }
    }
    let ign = d.join("two.csv");
    std::fs::write(&ign, csv).unwrap();
    ign.display().to_string()
}

/// Two ignitions: every member carries both fires, which burn apart (two P50 polygons at
/// 20 min) and merge where they meet (one at 90 min), as `spread` burns them from the same
/// rings; the same bytes for any thread count; the GPU (lavapipe in CI) as the CPU.
#[test]
fn several_fires_burn_apart_and_merge_as_spread_burns_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let i = two_ignitions(d);
    let weather = ["--wind-20ft-m-s", "6", "--wind-from-deg", "250", "--fuel-moisture", "6,7,8,60,90"];
    let spread_out = d.join("s");
    spread(
        &[&["--landscape", "demo", "--ignition", &i, "--minutes", "90", "--snapshot-every-min", "10"], &weather[..]]
            .concat(),
        &spread_out,
    );
    for (h, fires) in [("20", 2), ("90", 1)] {
        let out = d.join(format!("f{h}"));
        let (code, e) = forecast(
            &[&["--landscape", "demo", "--ignition", &i, "--horizon-min", h], &weather[..]].concat(),
            &out,
            true,
        );
        assert_eq!(code, 0, "{e}");
        let p50 = common::forecast_p50(&out);
        let truth = spread_outers(&spread_out, h.parse().unwrap());
        let outers: Vec<Vec<firefront::math::Point>> = p50.iter().map(|p| p.outer.clone()).collect();
        let s = sorensen_of_sets(&outers, &truth);
        eprintln!("{h} min: {} P50 polygon(s), {} of spread's; Sørensen {s:.4}", p50.len(), truth.len());
        assert_eq!((p50.len(), truth.len()), (fires, fires), "{h} min: the fires apart, then merged");
        assert!(s > 0.97, "{h} min: Sørensen {s}");
        assert_eq!(forecast_json(&out)["weather"]["ignition_fires"], 2);
        // the WGS84 perimeters' start feature holds both fires
        let gj: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("perimeters_probability.geojson")).unwrap()).unwrap();
        let start = gj["features"].as_array().unwrap().iter().find(|f| f["properties"]["name"] == "start").unwrap();
        assert_eq!(start["geometry"]["coordinates"].as_array().map(Vec::len), Some(2), "{}", start["geometry"]["type"]);
    }
    // perturbed: the same bytes on one thread and on two
    let args = [&["--landscape", "demo", "--ignition", &i, "--horizon-min", "40"], &weather[..]].concat();
    let run = |threads: &str, out: &Path| {
        let o = common::command()
            .env("RAYON_NUM_THREADS", threads)
            .args(["forecast", "--members", "16", "--cell-m", "10", "--backend", "cpu", "--out"])
            .arg(out)
            .args(&args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run("1", &d.join("t1"));
    run("2", &d.join("t2"));
    for f in ["burn_probability.asc", "arrival_p50_min.asc", "perimeters_probability.csv"] {
        assert_eq!(std::fs::read(d.join("t1").join(f)).unwrap(), std::fs::read(d.join("t2").join(f)).unwrap(), "{f}");
    }
    common::assert_gpu_forecast_matches_cpu(d, &args, 16);
}

/// Dead moistures conditioned through a diurnal `.wxs` (75–90 °F, 35–20 %) over the demo's
/// terrain, where the site classes dry apart (aspect, slope, elevation, cover): unperturbed
/// members burn what `spread` burns conditioning each class (the members' set reaches every
/// (fuel model, site class) through the kernel's fuel table); held moistures burn something
/// else; the GPU (lavapipe) agrees with the CPU.
#[test]
fn conditioned_moistures_reach_every_site_class_as_in_spread() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let wxs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/weather/diurnal.wxs");
    let w = wxs.display().to_string();
    let common = ["--landscape", "demo", "--weather", &w];
    let (code, e) = forecast(&[&common[..], &["--horizon-min", "240"]].concat(), &d.join("f"), true);
    assert_eq!(code, 0, "{e}");
    assert!(e.contains("every other (fuel model, site class) its own"), "{e}");
    assert_eq!(forecast_json(&d.join("f"))["weather"]["stream"]["dead_moisture"]["per_site_class"], true);
    spread(&[&common[..], &["--minutes", "240"]].concat(), &d.join("s"));
    spread(&[&common[..], &["--minutes", "240", "--dead-moisture", "fixed"]].concat(), &d.join("s-fixed"));
    // (outer rings: both have the lake as a hole)
    let p50: Vec<Vec<firefront::math::Point>> =
        common::forecast_p50(&d.join("f")).into_iter().map(|p| p.outer).collect();
    let s = sorensen_of_sets(&p50, &spread_outers(&d.join("s"), 240.0));
    let held = sorensen_of_sets(&p50, &spread_outers(&d.join("s-fixed"), 240.0));
    eprintln!("Sørensen at 240 min with spread conditioned per class {s:.4}; with spread held {held:.4}");
    assert!(s > 0.99, "{s}");
    assert!(held < s - 0.02, "held {held} vs conditioned {s}");
    common::assert_gpu_forecast_matches_cpu(d, &[&common[..], &["--horizon-min", "120"]].concat(), 8);
}

/// `forecast --landscape --ignition TWO --observe`: both fires mapped at 40 min, burning in
/// drier fuels than the forecast says (`spread` at 6/7/8/60/90 %, the forecast at 1.5× those).
/// The one observation holds two fires: every member takes both, and learns from both that the
/// fuels are drier, so the P50 at 90 min finds the fire (merged by then) the forecast alone
/// misses. (Hotspots beside one of a member's fires: `assimilation::observed`'s unit tests.)
#[test]
fn observed_perimeters_of_two_fires_teach_a_forecast_of_two_fires() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let i = two_ignitions(d);
    let weather = ["--wind-20ft-m-s", "6", "--wind-from-deg", "250"];
    let truth = d.join("truth");
    spread(
        &[
            &["--landscape", "demo", "--ignition", &i, "--fuel-moisture", "6,7,8,60,90", "--minutes", "90"],
            &["--snapshot-every-min", "10"][..],
            &weather[..],
        ]
        .concat(),
        &truth,
    );
    // the 40-min perimeters (WGS84, with their `t_min`): both fires, apart still
    let gj: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(truth.join("perimeters.geojson")).unwrap()).unwrap();
    let at_40: Vec<serde_json::Value> =
        gj["features"].as_array().unwrap().iter().filter(|f| f["properties"]["t_min"] == 40.0).cloned().collect();
    assert!(!at_40.is_empty());
    assert_eq!(spread_outers(&truth, 40.0).len(), 2, "the fires are apart at 40 min");
    let obs = d.join("obs.geojson");
    std::fs::write(&obs, serde_json::json!({ "type": "FeatureCollection", "features": at_40 }).to_string()).unwrap();
    let o = obs.display().to_string();
    let run = |name: &str, extra: &[&str]| {
        let out = d.join(name);
        let od = out.display().to_string();
        let args = ["forecast", "--landscape", "demo", "--ignition", &i, "--fuel-moisture", "9,10.5,12,90,135"];
        let (code, stdout, e) = firefront(
            &[
                &args[..],
                &weather[..],
                &["--horizon-min", "90", "--members", "64", "--backend", "cpu", "--out", &od][..],
                extra,
            ]
            .concat(),
        );
        assert_eq!(code, 0, "{e}");
        (out, stdout)
    };
    let truth_90 = spread_outers(&truth, 90.0);
    let s = |out: &Path| {
        let outers: Vec<Vec<firefront::math::Point>> = common::forecast_p50(out).into_iter().map(|p| p.outer).collect();
        eprintln!("P50: {} polygon(s); the truth's: {}", outers.len(), truth_90.len());
        sorensen_of_sets(&outers, &truth_90)
    };
    let (plain, _) = run("plain", &[]);
    let (seen, stdout) = run("seen", &["--observe", &o]);
    assert!(stdout.contains("observed perimeter of 2 fires at t = 40 min"), "{stdout}");
    let j = forecast_json(&seen);
    assert_eq!(j["weather"]["ignition_fires"], 2);
    let a = &j["observations"]["analyses"][0];
    assert_eq!((a["kind"].as_str(), a["fires"].as_u64()), (Some("perimeter"), Some(2)), "{a}");
    // both fires give probes (500 m apart along perimeters of 1–2 km each)
    assert!(a["probes"].as_u64().unwrap() >= 5, "{a}");
    let live = a["mean_moisture_factors_by_model"]["102"][1].as_f64().unwrap();
    let (s_plain, s_seen) = (s(&plain), s(&seen));
    eprintln!("two fires: Sørensen(P50, truth) at 90 min {s_plain:.3} without, {s_seen:.3} with; GR2 live {live:.3}");
    // (the members' local moisture factors by place, the default, take most of this uniform
    // error near the fires: GR2's live factor 0.94 here; 0.74 with --local-log-std 0, whose
    // P50 scores 0.891)
    assert!(live < 1.0, "learned live moisture factor of GR2: {live}");
    assert!(s_plain < 0.5 && s_seen > 0.85, "Sørensen(P50, truth) at 90 min: {s_plain} without, {s_seen} with");
    // the same inputs: the same bytes
    let (again, _) = run("again", &["--observe", &o]);
    assert_eq!(
        std::fs::read(seen.join("arrival_p50_min.asc")).unwrap(),
        std::fs::read(again.join("arrival_p50_min.asc")).unwrap()
    );
}
