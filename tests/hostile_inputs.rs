//! The hostile-input table: inputs at the extremes (issue 9). Every case runs the real binary
//! under a 4 GB address-space cap (`ulimit -v`) and a 20 s timeout, and must end in time with
//! exit 2 (input) or 1 (run time), one message naming the key, flag or file, never a panic, and
//! nothing written into `--out`. The timeout guards against hangs; it is not a benchmark.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const CAP_KIB: &str = "4194304"; // 4 GiB
const TIMEOUT_S: &str = "20";

struct Ran {
    code: i32,
    stderr: String,
    took: Duration,
}

/// Run firefront under the address-space cap and the timeout, in `cwd`.
fn capped(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Ran {
    let script = format!("ulimit -v {CAP_KIB} && exec timeout -k 5 {TIMEOUT_S} \"$0\" \"$@\"");
    let mut c = Command::new("sh");
    c.arg("-c").arg(script).arg(env!("CARGO_BIN_EXE_firefront")).args(args).current_dir(cwd);
    for (k, _) in std::env::vars() {
        if k.starts_with("SLURM_") || k == "RAYON_NUM_THREADS" || k == "FIREFRONT_MAX_MEMORY" {
            c.env_remove(k);
        }
    }
    for (k, v) in env {
        c.env(k, v);
    }
    let t = Instant::now();
    let out = c.output().expect("run sh");
    Ran {
        code: out.status.code().unwrap_or(-1),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        took: t.elapsed(),
    }
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    if let Some(d) = p.parent() {
        std::fs::create_dir_all(d).unwrap();
    }
    std::fs::write(&p, text).unwrap();
    name.to_string()
}

fn raster_scenario(dir: &Path, name: &str, grid: &str) -> String {
    let asc = format!("{name}.asc");
    write(dir, &asc, grid);
    write(
        dir,
        &format!("{name}.toml"),
        &format!("[fields]\nkind = \"raster\"\n[fields.raster]\nros_path = \"{asc}\"\n"),
    )
}

/// A monitoring run's directory: an `sws` ring at `t` (its coordinates scaled by `scale`) and
/// the given summary.json.
fn monitor_dir(dir: &Path, name: &str, t: &str, scale: &str, summary: &str) -> String {
    let mut csv = String::from("t_min,role,vertex,x_m,y_m\n");
    for k in 0..24 {
        let a = std::f64::consts::TAU * k as f64 / 24.0;
        csv.push_str(&format!(
            "{t},sws,{k},{}{scale},{}{scale}\n",
            10_000.0 + 300.0 * a.cos(),
            10_000.0 + 300.0 * a.sin()
        ));
    }
    write(dir, &format!("{name}/perimeters.csv"), &csv);
    write(dir, &format!("{name}/summary.json"), summary);
    name.to_string()
}

/// A monitoring run's directory with a state.json: a 24-vertex ring of radius 300 m at 10 km,
/// 10 km for both rings, `key` set to the JSON `value` (`None`: the key dropped).
fn state_dir(dir: &Path, name: &str, key: &str, value: Option<&str>) -> String {
    let ring: Vec<[f64; 2]> = (0..24)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 24.0;
            [10_000.0 + 300.0 * a.cos(), 10_000.0 + 300.0 * a.sin()]
        })
        .collect();
    let mut m = serde_json::json!({
        "t_min": 10.0, "seed": 1, "historical": "A", "uavs": 3, "scenario_toml": "",
        "sws_ring": ring, "true_ring": ring,
    });
    let obj = m.as_object_mut().unwrap();
    match value {
        Some(v) => {
            obj.insert(key.to_string(), serde_json::from_str(v).unwrap());
        }
        None => {
            obj.remove(key);
        }
    }
    write(dir, &format!("{name}/state.json"), &m.to_string());
    name.to_string()
}

/// Files under `dir` (recursively), for "nothing half-written".
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_under(&p));
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// Arguments, environment, what the message must name.
type Case<'a> = (Vec<String>, Vec<(&'a str, &'a str)>, Vec<&'a str>);

fn check_case(dir: &Path, args: &[&str], env: &[(&str, &str)], code: i32, needles: &[&str]) {
    let out = dir.join("out");
    let _ = std::fs::remove_dir_all(&out);
    let r = capped(dir, args, env);
    let what = format!("{env:?} {args:?}");
    assert!(r.took < Duration::from_secs(20), "{what}: took {:?}", r.took);
    assert!(!r.stderr.contains("panicked") && !r.stderr.contains("memory allocation"), "{what}: {}", r.stderr);
    assert_eq!(r.code, code, "{what}: exit {} (want {code}): {}", r.code, r.stderr);
    assert_eq!(r.stderr.matches("error:").count(), 1, "{what}: one message: {}", r.stderr);
    for n in needles {
        assert!(r.stderr.contains(n), "{what}: the message should name `{n}`: {}", r.stderr);
    }
    let written = files_under(&out);
    assert!(written.is_empty(), "{what}: wrote {written:?}");
}

#[test]
fn hostile_scenario_files_and_flags_end_quickly_with_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let s = |name: &str, text: &str| write(d, name, text);
    let cases: Vec<Case> = vec![
        // hangs and stack overflows
        (v(&["spread", "--omega-m", "1e-12"]), vec![], vec!["--omega-m"]),
        (v(&["spread", "--omega-m", "1e-15"]), vec![], vec!["--omega-m"]),
        (v(&["study", "--uavs", "100000", "--runs", "1"]), vec![], vec!["--uavs"]),
        // memory blow-ups
        (
            v(&["check", &s("redraw.toml", "[fields.paper]\nwind_redraw_min = 1e-300\n")]),
            vec![],
            vec!["fields.paper.wind_redraw_min", "line 2"],
        ),
        (v(&["spread", "--scenario", "redraw.toml"]), vec![], vec!["fields.paper.wind_redraw_min"]),
        (
            v(&["check", &s("lattice2.toml", "[fields.paper]\nwind_lattice_m = 2\n")]),
            vec![],
            vec!["fields.paper.wind_lattice_m"],
        ),
        (v(&["spread", "--scenario", "lattice2.toml"]), vec![], vec!["fields.paper.wind_lattice_m"]),
        (v(&["spread", "--scenario", &s("size12.toml", "[domain]\nsize_m = 1e12\n")]), vec![], vec!["domain.size_m"]),
        (v(&["check", &s("size15.toml", "[domain]\nsize_m = 1e15\n")]), vec![], vec!["domain.size_m"]),
        (
            v(&["spread", "--scenario", &s("cuts.toml", "[fields.paper]\ncuts_max = 100000000000\n")]),
            vec![],
            vec!["fields.paper.cuts_max"],
        ),
        (v(&["check", &s("verts.toml", "[ignition]\nvertices = 1000000000000\n")]), vec![], vec!["ignition.vertices"]),
        (v(&["spread", "--ignition-vertices", "500000000"]), vec![], vec!["--ignition-vertices"]),
        (v(&["forecast", "--noise-length-m", "1e-6", "--members", "4"]), vec![], vec!["--noise-length-m"]),
        (v(&["study", "--runs", "100000000000"]), vec![], vec!["--runs"]),
        (
            v(&[
                "check",
                &raster_scenario(
                    d,
                    "big",
                    "ncols 1000000\nnrows 1000000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n",
                ),
            ]),
            vec![],
            vec!["big.asc", "cells"],
        ),
        (v(&["check", "/dev/zero"]), vec![], vec!["/dev/zero"]),
        // panics
        (v(&["check", &s("size308.toml", "[domain]\nsize_m = 1e308\n")]), vec![], vec!["domain.size_m"]),
        (v(&["check", &s("size20.toml", "[domain]\nsize_m = 1e20\n")]), vec![], vec!["domain.size_m"]),
        (
            v(&["check", &s("lattice0.toml", "[fields.paper]\nwind_lattice_m = 1e-300\n")]),
            vec![],
            vec!["fields.paper.wind_lattice_m"],
        ),
        (
            v(&["spread", "--scenario", &s("rosstd.toml", "[fields.paper]\nros_rel_std = 1e308\n")]),
            vec![],
            vec!["fields.paper.ros_rel_std"],
        ),
        (v(&["spread", "--ros", "1e308"]), vec![], vec!["--ros"]),
        (
            v(&["spread", "--scenario", &s("rosmax.toml", "[fields.paper]\nros_mean_max_m_per_min = 1e308\n")]),
            vec![],
            vec!["ros_mean_max_m_per_min"],
        ),
        (
            v(&["monitor", "--scenario", &s("noisepos.toml", "[uavs]\nnoise_position_m = 1e308\n")]),
            vec![],
            vec!["uavs.noise_position_m"],
        ),
        (
            v(&["check", &s("vmax.toml", "[ignition]\nvertices = 9223372036854775807\n")]),
            vec![],
            vec!["ignition.vertices"],
        ),
        (
            v(&[
                "check",
                &raster_scenario(d, "c32", "ncols 4294967296\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n"),
            ]),
            vec![],
            vec!["c32.asc", "ncols"],
        ),
        (
            v(&[
                "check",
                &raster_scenario(d, "c300", "ncols 1e300\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n"),
            ]),
            vec![],
            vec!["c300.asc", "ncols"],
        ),
        (v(&["study", "--runs", "18446744073709551615"]), vec![], vec!["--runs"]),
        (
            v(&["forecast", "--members", "4", "--horizon-min", "2"]),
            vec![("RAYON_NUM_THREADS", "20000")],
            vec!["RAYON_NUM_THREADS"],
        ),
        (v(&["study", "--threads", "1000000", "--runs", "1"]), vec![], vec!["--threads"]),
        // silently wrong results
        (
            v(&[
                "check",
                &raster_scenario(d, "inf", "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1000\ninf 5\n"),
            ]),
            vec![],
            vec!["inf.asc", "finite"],
        ),
        (
            v(&[
                "check",
                &raster_scenario(d, "neg", "ncols 2\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1000\n-5 5\n"),
            ]),
            vec![],
            vec!["neg.asc", "fields.raster.ros_path", "-5"],
        ),
        (
            v(&[
                "check",
                &raster_scenario(d, "xnan", "ncols 2\nnrows 1\nxllcorner nan\nyllcorner 0\ncellsize 1000\n5 5\n"),
            ]),
            vec![],
            vec!["xnan.asc", "xllcorner"],
        ),
        (
            v(&["monitor", "--scenario", &s("dtdur.toml", "[time]\ndt_s = 600\nduration_min = 5\n")]),
            vec![],
            vec!["time.duration_min", "dt_s"],
        ),
        (v(&["monitor", "--minutes", "1e-9"]), vec![], vec!["--minutes"]),
        (v(&["spread", "--minutes", "1e-9"]), vec![], vec!["--minutes"]),
        (v(&["forecast", "--horizon-min", "0.01", "--members", "4"]), vec![], vec!["--horizon-min"]),
        // nesting deeper than any parser stack
        (
            v(&["check", &s("deep.toml", &format!("a = {}{}\n", "[".repeat(200_000), "]".repeat(200_000)))]),
            vec![],
            vec!["deep.toml", "line 1"],
        ),
        (
            v(&["check", &s("deeptables.toml", &format!("[{}]\nx = 1\n", vec!["a"; 100_000].join(".")))]),
            vec![],
            vec!["deeptables.toml", "line 1"],
        ),
        // messages
        (v(&["spread", "--minutes", "1e9"]), vec![], vec!["--minutes"]),
        (v(&["check", &s("seedneg.toml", "seed = -1\n")]), vec![], vec!["seed", "line 1"]),
        (v(&["check", &s("dt400.toml", "[time]\ndt_s = 1e400\n")]), vec![], vec!["time.dt_s", "line 2"]),
        (v(&["spread", "--max-memory", "1K"]), vec![], vec!["fields.paper.wind_lattice_m", "memory budget"]),
        (v(&["spread"]), vec![("FIREFRONT_MAX_MEMORY", "1K")], vec!["memory budget", "FIREFRONT_MAX_MEMORY"]),
        (v(&["spread"]), vec![("FIREFRONT_MAX_MEMORY", "lots")], vec!["FIREFRONT_MAX_MEMORY", "lots"]),
        (v(&["spread", "--max-memory", "0"]), vec![], vec!["--max-memory"]),
    ];
    for (args, env, needles) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).chain(["--out", "out"]).collect();
        let args: Vec<&str> = if args[0] == "check" { args[..2].to_vec() } else { args };
        check_case(d, &args, &env, 2, &needles);
    }
}

fn v(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

#[test]
fn check_on_many_unknown_keys_is_linear_and_in_file_order() {
    let tmp = tempfile::tempdir().unwrap();
    let mut text = String::new();
    for i in (0..100_000).rev() {
        text.push_str(&format!("k{i} = 1\n"));
    }
    let f = write(tmp.path(), "unknown.toml", &text); // 1.1 MB
    let r = capped(tmp.path(), &["check", &f], &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.took < Duration::from_secs(10), "took {:?}", r.took);
    let lines: Vec<usize> =
        r.stderr.lines().filter_map(|l| l.trim().strip_prefix("line ")?.split(',').next()?.parse().ok()).collect();
    assert_eq!(lines.len(), 100, "at most 100 problems listed: {}", &r.stderr[..500]);
    assert!(lines.windows(2).all(|w| w[0] < w[1]), "file order: {lines:?}");
    assert!(r.stderr.contains("99900 more problem"), "{}", &r.stderr[r.stderr.len() - 200..]);
}

#[test]
fn monitor_files_that_cannot_be_represented_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let ok = r#"{"seed": 1, "historical": "A"}"#;
    let cases: Vec<(String, Vec<&str>)> = vec![
        (monitor_dir(d, "t300", "1e300", "", ok), vec!["perimeters.csv", "t_min"]),
        (monitor_dir(d, "tneg", "-1e9", "", ok), vec!["perimeters.csv", "t_min"]),
        (monitor_dir(d, "xbig", "10", "e300", ok), vec!["perimeters.csv", "x_m"]),
        (monitor_dir(d, "seedneg", "10", "", r#"{"seed": -5, "historical": "A"}"#), vec!["summary.json", "seed"]),
        (monitor_dir(d, "seedstr", "10", "", r#"{"seed": "12", "historical": "A"}"#), vec!["summary.json", "seed"]),
        (monitor_dir(d, "seedmiss", "10", "", r#"{"historical": "A"}"#), vec!["summary.json", "seed"]),
        (monitor_dir(d, "histz", "10", "", r#"{"seed": 1, "historical": "Z"}"#), vec!["summary.json", "historical"]),
        // the same kinds in state.json, which is read first when it is there
        (state_dir(d, "st300", "t_min", Some("1e300")), vec!["st300/state.json", "t_min"]),
        (state_dir(d, "stneg", "t_min", Some("-1e9")), vec!["stneg/state.json", "t_min"]),
        (state_dir(d, "stxbig", "sws_ring", Some("[[1e300, 0], [1, 0], [0, 1]]")), vec!["state.json", "sws_ring"]),
        (state_dir(d, "sttbig", "true_ring", Some("[[0, 0], [1, 0], [0, -1e300]]")), vec!["state.json", "true_ring"]),
        (state_dir(d, "stseedneg", "seed", Some("-5")), vec!["state.json", "seed"]),
        (state_dir(d, "stseedstr", "seed", Some(r#""12""#)), vec!["state.json", "seed"]),
        (state_dir(d, "stseedmiss", "seed", None), vec!["state.json", "seed", "missing"]),
        (state_dir(d, "sthistz", "historical", Some(r#""Z""#)), vec!["state.json", "historical"]),
        (
            state_dir(d, "stscen", "scenario_toml", Some(r#""[domain]\nsize_m = 1e308\n""#)),
            vec!["state.json", "scenario_toml", "domain.size_m"],
        ),
        (
            state_dir(d, "stverts", "scenario_toml", Some(r#""[ignition]\nvertices = 9223372036854775807\n""#)),
            vec!["state.json", "ignition.vertices"],
        ),
        (state_dir(d, "stuavs", "uavs", Some("100000")), vec!["state.json", "uavs"]),
        (state_dir(d, "string2", "sws_ring", Some("[[0, 0], [1, 0]]")), vec!["state.json", "sws_ring"]),
    ];
    for (dir, needles) in cases {
        check_case(
            d,
            &["forecast", "--from-monitor", &dir, "--members", "4", "--backend", "cpu", "--out", "out"],
            &[],
            2,
            &needles,
        );
    }
    // the same directories with good files run
    for good in [monitor_dir(d, "good", "10", "", ok), state_dir(d, "stgood", "uavs", Some("3"))] {
        let r = capped(
            d,
            &[
                "forecast",
                "--from-monitor",
                &good,
                "--members",
                "4",
                "--horizon-min",
                "2",
                "--backend",
                "cpu",
                "--out",
                "out",
            ],
            &[],
        );
        assert_eq!(r.code, 0, "{good}: {}", r.stderr);
    }
}

/// Every numeric flag at its extremes ends in time with exit 0, 1 or 2 and never panics.
#[test]
fn numeric_flags_at_their_extremes() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let extremes = ["0", "-1", "1e-300", "1e308", "inf", "-inf", "nan", "18446744073709551615"];
    let spread = [
        "--seed",
        "--minutes",
        "--dt-s",
        "--omega-m",
        "--ros",
        "--wind-speed",
        "--wind-toward-deg",
        "--ignition-x-m",
        "--ignition-y-m",
        "--ignition-radius-m",
        "--ignition-vertices",
        "--snapshot-every-min",
    ];
    let forecast = [
        "--members",
        "--horizon-min",
        "--from-min",
        "--ros-log-std",
        "--wind-speed-std",
        "--wind-dir-std-deg",
        "--noise-log-std",
        "--noise-length-m",
        "--cell-m",
        "--field-cell-m",
        "--field-refresh-min",
        "--snapshot-every-min",
    ];
    let mut runs: Vec<Vec<String>> = Vec::new();
    for f in spread {
        for x in extremes {
            runs.push(v(&["spread", "--minutes", "10", f, x]));
        }
    }
    for f in forecast {
        for x in extremes {
            runs.push(v(&["forecast", "--members", "4", "--horizon-min", "3", "--backend", "cpu", f, x]));
        }
    }
    for f in ["--uavs", "--minutes", "--seed"] {
        for x in extremes {
            runs.push(v(&["monitor", "--minutes", "5", f, x]));
        }
    }
    // and each command once as it is, so the harness is seen to run them
    runs.push(v(&[
        "study",
        "--runs",
        "1",
        "--uavs",
        "1",
        "--historical",
        "A",
        "--minutes",
        "3",
        "--progress",
        "quiet",
    ]));
    for f in ["--runs", "--uavs", "--threads", "--minutes"] {
        for x in extremes {
            runs.push(v(&[
                "study",
                "--runs",
                "1",
                "--uavs",
                "1",
                "--historical",
                "A",
                "--minutes",
                "3",
                "--progress",
                "quiet",
                f,
                x,
            ]));
        }
    }
    let mut succeeded = std::collections::BTreeMap::<String, usize>::new();
    for args in runs {
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        a.extend(["--out", "out"]);
        let r = capped(d, &a, &[]);
        assert!(r.took < Duration::from_secs(20), "{a:?}: took {:?}", r.took);
        assert!(!r.stderr.contains("panicked") && !r.stderr.contains("memory allocation"), "{a:?}: {}", r.stderr);
        assert!([0, 1, 2].contains(&r.code), "{a:?}: exit {}: {}", r.code, r.stderr);
        *succeeded.entry(a[0].to_string()).or_default() += usize::from(r.code == 0);
        let _ = std::fs::remove_dir_all(d.join("out"));
    }
    // the harness really runs the commands: some extremes are valid values
    for cmd in ["spread", "forecast", "monitor", "study"] {
        assert!(succeeded.get(cmd).is_some_and(|&n| n > 0), "no {cmd} run succeeded: {succeeded:?}");
    }
    eprintln!("runs that succeeded: {succeeded:?}");
}

/// A run whose writes fail midway (a file-size limit, with SIGXFSZ ignored as Python and some
/// batch systems do) is a run-time failure: exit 1, and `--out` is left exactly as it was, with
/// no temporary file or staging directory behind.
#[test]
fn a_run_that_cannot_finish_writing_leaves_out_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let first =
        Command::new(env!("CARGO_BIN_EXE_firefront")).current_dir(d).args(["spread", "--out", "out"]).output().unwrap();
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let snapshot = |p: &Path| -> Vec<(PathBuf, Vec<u8>)> {
        let mut v: Vec<_> = files_under(p).into_iter().map(|f| (f.clone(), std::fs::read(&f).unwrap())).collect();
        v.sort();
        v
    };
    let before = snapshot(&d.join("out"));
    let out = Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 20 && exec \"$0\" spread --seed 2 --out out")
        .arg(env!("CARGO_BIN_EXE_firefront"))
        .current_dir(d)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot write") && !stderr.contains("panicked"), "{stderr}");
    assert_eq!(snapshot(&d.join("out")), before, "--out changed");
    let entries: Vec<_> = std::fs::read_dir(d.join("out")).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(entries.len(), 3, "{entries:?}");
}

/// A study.json edited to promise an absurd grid is refused by merge and by a resume (exit 2,
/// naming study.json), before anything is allocated for it.
#[test]
fn an_absurd_study_manifest_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let study = [
        "study",
        "--historical",
        "A",
        "--uavs",
        "1",
        "--runs",
        "1",
        "--minutes",
        "3",
        "--progress",
        "quiet",
        "--out",
        "s",
    ];
    let r = capped(d, &study, &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let path = d.join("s").join("study.json");
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    m["runs"] = serde_json::json!(100_000_000_000u64);
    m["total_runs"] = serde_json::json!(100_000_000_000u64);
    std::fs::write(&path, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    for args in [&["merge", "s"][..], &study[..]] {
        let r = capped(d, args, &[]);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains("study") && !r.stderr.contains("panicked"), "{args:?}: {}", r.stderr);
    }
}

/// Every numeric flag of `bench` and `merge` (and the global `--max-memory` with each) at its
/// extremes: each run ends in time with exit 0, 1 or 2, never a panic, and a refusal is one
/// message naming the flag.
#[test]
fn bench_and_merge_flags_at_their_extremes() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let extremes = ["0", "-1", "1e-300", "1e308", "inf", "-inf", "nan", "18446744073709551615"];
    // a small sweep, so that the values that are valid run quickly
    let bench = |flag: &str, x: &str| -> Vec<String> {
        let mut a = v(&["bench", "--members", "4", "--vertices", "16", "--steps", "1", "--modes", "cpu-1", "--json"]);
        match a.iter().position(|s| s == flag) {
            Some(i) => a[i + 1] = x.to_string(),
            None => a.extend([flag.to_string(), x.to_string()]),
        }
        a
    };
    let mut runs: Vec<(Vec<String>, &str)> = Vec::new();
    for flag in ["--members", "--vertices", "--steps", "--seed", "--max-memory"] {
        for x in extremes {
            runs.push((bench(flag, x), flag));
        }
    }
    // the lists: empty items, a bad item after a good one, just past each ceiling
    for (flag, x) in [
        ("--members", ","),
        ("--members", ""),
        ("--members", "4,0"),
        ("--members", "4,-1"),
        ("--members", "65537"),
        ("--vertices", "16,2"),
        ("--vertices", "1048577"),
        ("--vertices", "16,1e308"),
        ("--steps", "10001"),
    ] {
        runs.push((bench(flag, x), flag));
    }
    // both at their ceilings: more vertices in one case than allowed
    let mut both = bench("--members", "65536");
    both.extend(v(&["--vertices", "1048576"]));
    runs.push((both, "--members/--vertices"));
    // merge: a real study to merge, then --max-memory at each extreme; numbers as the directory
    let study = capped(
        d,
        &[
            "study",
            "--historical",
            "A",
            "--uavs",
            "1",
            "--runs",
            "1",
            "--minutes",
            "3",
            "--progress",
            "quiet",
            "--out",
            "s",
        ],
        &[],
    );
    assert_eq!(study.code, 0, "{}", study.stderr);
    runs.push((v(&["merge", "s"]), "merge"));
    for x in extremes {
        runs.push((v(&["merge", "s", "--max-memory", x]), "--max-memory"));
        runs.push((v(&["merge", "--", x]), x));
        runs.push((v(&["merge", "s", "--out", x]), x));
    }
    let mut succeeded = std::collections::BTreeMap::<String, usize>::new();
    for (args, names) in runs {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = capped(d, &a, &[]);
        assert!(r.took < Duration::from_secs(20), "{a:?}: took {:?}", r.took);
        assert!(!r.stderr.contains("panicked") && !r.stderr.contains("memory allocation"), "{a:?}: {}", r.stderr);
        assert!([0, 1, 2].contains(&r.code), "{a:?}: exit {}: {}", r.code, r.stderr);
        if r.code != 0 {
            assert_eq!(r.stderr.matches("error:").count(), 1, "{a:?}: one message: {}", r.stderr);
            assert!(r.stderr.contains(names), "{a:?}: the message should name `{names}`: {}", r.stderr);
        }
        *succeeded.entry(a[0].to_string()).or_default() += usize::from(r.code == 0);
        for x in extremes {
            let _ = std::fs::remove_dir_all(d.join(x));
        }
    }
    // the harness really runs both: some extremes are valid values
    for cmd in ["bench", "merge"] {
        assert!(succeeded.get(cmd).is_some_and(|&n| n > 0), "no {cmd} run succeeded: {succeeded:?}");
    }
    eprintln!("runs that succeeded: {succeeded:?}");
}

/// A monitoring run whose perimeters outgrow the memory budget while it runs (here a budget of
/// 1 MiB, enough to start) stops with exit 1, a message saying what grew, and nothing written.
#[test]
fn a_monitor_run_whose_rings_outgrow_the_budget_stops_with_exit_1() {
    let tmp = tempfile::tempdir().unwrap();
    check_case(
        tmp.path(),
        &["monitor", "--minutes", "20", "--max-memory", "1M", "--out", "out"],
        &[],
        1,
        &["perimeters have grown", "vertices", "memory budget", "--max-memory", "fire.omega_m"],
    );
    // and with room it runs
    let r = capped(tmp.path(), &["monitor", "--minutes", "5", "--max-memory", "64M", "--out", "out"], &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}
