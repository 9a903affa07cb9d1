//! Helpers shared by the integration tests (each test file says `mod common;`): run the real
//! binary and capture its exit code, stdout and stderr. [`study`] has the helpers of the
//! `study_*` tests.
#![allow(dead_code)]

pub mod study;

use std::process::{Command, Output};

/// Path of the binary under test.
pub fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_firefront")
}

/// A command for the binary: no Slurm variables leak in from the environment (a test run
/// inside an allocation would otherwise look like an array task), and Mesa's harmless layer
/// message is silenced.
pub fn command() -> Command {
    let mut c = Command::new(bin());
    for (k, _) in std::env::vars() {
        if k.starts_with("SLURM_") {
            c.env_remove(k);
        }
    }
    c.env("NODEVICE_SELECT", "1");
    c
}

/// Run the binary with `args` (and extra environment).
pub fn run<S: AsRef<std::ffi::OsStr>>(args: &[S], env: &[(&str, &str)]) -> Output {
    let mut c = command();
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run firefront")
}

/// Run with `args`: (exit code, -1 if killed by a signal; stdout; stderr). Fails the test if
/// the binary panicked.
pub fn firefront(args: &[&str]) -> (i32, String, String) {
    let out = run(args, &[]);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "panic for {args:?}: {stderr}");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned(), stderr)
}

/// Status, stdout and stderr of a run, for assertion messages.
pub fn text(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// Run and require success.
pub fn ok<S: AsRef<std::ffi::OsStr>>(args: &[S], env: &[(&str, &str)]) -> Output {
    let o = run(args, env);
    assert!(o.status.success(), "firefront {} failed:\n{}", joined(args), text(&o));
    o
}

/// Run and require exit code 2; returns stderr.
pub fn usage_error<S: AsRef<std::ffi::OsStr>>(args: &[S], env: &[(&str, &str)]) -> String {
    let o = run(args, env);
    assert_eq!(o.status.code(), Some(2), "expected exit 2 from firefront {}:\n{}", joined(args), text(&o));
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn joined<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> String {
    args.iter().map(|a| a.as_ref().to_string_lossy().into_owned()).collect::<Vec<_>>().join(" ")
}

/// `forecast` with `args` and `members` members, run on `gpu` and on `cpu` into `dir`, writes
/// nearly the same burn probability: at most 1 % of the cells differ, by at most one member's
/// share. Skipped (unless `FIREFRONT_REQUIRE_GPU=1`) where no adapter is found.
pub fn assert_gpu_forecast_matches_cpu(dir: &std::path::Path, args: &[&str], members: usize) {
    let run = |backend: &str| {
        let out = dir.join(backend);
        let (o, m) = (out.display().to_string(), members.to_string());
        let mut all = vec!["forecast", "--members", &m, "--backend", backend, "--out", &o];
        all.extend(args);
        let (code, _, stderr) = firefront(&all);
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
    assert!(max_dp <= 1.0 / members as f64 + 1e-9, "max Δp {max_dp}: more than one member's cell");
}

/// `forecast`'s perturbations all off: every member is the unperturbed fire.
pub const FORECAST_UNPERTURBED: [&str; 10] = [
    "--moisture-log-std",
    "0",
    "--ros-log-std",
    "0",
    "--wind-speed-std",
    "0",
    "--wind-dir-std-deg",
    "0",
    "--noise-log-std",
    "0",
];

/// Anderson's FM1 (0.74 t/ac, SAV 3500, 1 ft deep, 12 % extinction, 8000 Btu/lb) as FARSITE
/// custom fuel model 150, the `CUSTOM_FUELS_DATA` rows of an inputs file.
pub const CUSTOM_FM1_AS_150: &str =
    "CUSTOM_FUELS_DATA: 1\n150 C1 0.74 0 0 0 0 static 3500 1800 1500 1.0 12 8000 8000 custom short grass\n";

/// Into `dir`: `custom.lcp` (uniform code 150 on `grid`) with `custom.input` (a 20-min run in a
/// 10 m/s westerly at 6/7/8/60/90 %, and [`CUSTOM_FM1_AS_150`]), and its twin `fm1.lcp`
/// (uniform built-in FM1) with `fm1.input` (the same run without the custom rows).
pub fn write_custom_fm1_twins(dir: &std::path::Path, grid: firefront::landscape::LandscapeGrid) {
    let inputs = "FARSITE_START_TIME: 06 01 1200\nFARSITE_END_TIME: 06 01 1220\nFARSITE_TIMESTEP: 10\n\
                  FUEL_MOISTURES_DATA: 1\n0 6 7 8 60 90\nWIND_SPEED: 10\nWIND_DIRECTION: 270\n";
    use firefront::landscape::{lcp::write_lcp, Landscape};
    std::fs::write(dir.join("custom.lcp"), write_lcp(&Landscape::uniform(grid, 150, 0.0, 0.0))).unwrap();
    std::fs::write(dir.join("fm1.lcp"), write_lcp(&Landscape::uniform(grid, 1, 0.0, 0.0))).unwrap();
    std::fs::write(dir.join("custom.input"), format!("{inputs}{CUSTOM_FM1_AS_150}")).unwrap();
    std::fs::write(dir.join("fm1.input"), inputs).unwrap();
}

/// The P50 perimeter of a forecast's `perimeters_probability.csv` in `out` (its CRS), as
/// polygons with their holes.
pub fn forecast_p50(out: &std::path::Path) -> Vec<firefront::geometry::Polygon> {
    use firefront::geometry::Polygon;
    let text = std::fs::read_to_string(out.join("perimeters_probability.csv")).unwrap();
    let mut rings: std::collections::BTreeMap<(usize, usize), Vec<firefront::math::Point>> = Default::default();
    for line in text.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        if c[1] == "P50" {
            let key = (c[2].parse().unwrap(), c[3].parse().unwrap());
            rings.entry(key).or_default().push(firefront::math::pt(c[5].parse().unwrap(), c[6].parse().unwrap()));
        }
    }
    let mut polys: Vec<Polygon> = Vec::new();
    for ((_, ring), pts) in rings {
        match ring {
            0 => polys.push(Polygon { outer: pts, holes: Vec::new() }),
            _ => polys.last_mut().unwrap().holes.push(pts),
        }
    }
    polys
}

/// `spread`'s outer ring of fire 0 at `t_min` in `out`'s `perimeters.csv` (its CRS).
pub fn spread_ring(out: &std::path::Path, t_min: f64) -> Vec<firefront::math::Point> {
    let text = std::fs::read_to_string(out.join("perimeters.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (it, ip, ir, ix, iy) = (col("t_min"), col("polygon"), col("ring"), col("x_m"), col("y_m"));
    text.lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| (c[it].parse::<f64>().unwrap() - t_min).abs() < 1e-6 && c[ip] == "0" && c[ir] == "0")
        .map(|c| firefront::math::pt(c[ix].parse().unwrap(), c[iy].parse().unwrap()))
        .collect()
}

/// Into `dir`: `ring.csv`, the start ring `forecast --landscape` and `monitor --landscape` draw
/// about an ignition point (10 m, 16 vertices) about (`x_m`, `y_m`), as `spread --ignition`
/// reads it (so `spread` starts where they do); its path.
pub fn start_ring_csv(dir: &std::path::Path, x_m: f64, y_m: f64) -> String {
    let mut ring = String::from("x_m,y_m\n");
    for k in 0..16 {
        let a = k as f64 * std::f64::consts::TAU / 16.0;
        ring += &format!("{},{}\n", x_m + 10.0 * a.cos(), y_m + 10.0 * a.sin());
    }
    let path = dir.join("ring.csv");
    std::fs::write(&path, ring).unwrap();
    path.display().to_string()
}

/// A uniform flat landscape of fuel `code` (100 × 100 cells of 30 m from (0, 0)) written as
/// `fm{code}.lcp` in `dir`, with the flatland fixture's `.prj` beside it, so that WGS84 inputs
/// (observed perimeters) and outputs place it.
pub fn flatland_lcp(dir: &std::path::Path, code: u16) -> std::path::PathBuf {
    use firefront::landscape::{lcp::write_lcp, Landscape, LandscapeGrid};
    let grid = LandscapeGrid { ncols: 100, nrows: 100, x_min_m: 0.0, y_min_m: 0.0, cell_m: 30.0 };
    let prj = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/farsite/flatland.prj");
    let p = dir.join(format!("fm{code}.lcp"));
    std::fs::write(&p, write_lcp(&Landscape::uniform(grid, code, 0.0, 0.0))).unwrap();
    std::fs::copy(prj, p.with_extension("prj")).unwrap();
    p
}
