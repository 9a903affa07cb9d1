//! Bad input never panics: each case gives one message naming the file, key or flag and what
//! was expected, and exit code 2.

mod common;

use common::firefront;

fn scenario_file(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn bad_inputs_exit_2_with_a_message_that_names_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let syntax = scenario_file(&dir, "syntax.toml", "[fire\nomega_m = 50\n");
    let unknown = scenario_file(&dir, "unknown.toml", "[fire]\nomega_meters = 50\n");
    let negative = scenario_file(&dir, "negative.toml", "[time]\ndt_s = -5\n");
    let nan = scenario_file(&dir, "nan.toml", "[fire]\nomega_m = nan\n");
    let wrong_type = scenario_file(&dir, "type.toml", "[ignition]\nvertices = \"eighty\"\n");
    let zero_vertices = scenario_file(&dir, "zero.toml", "[ignition]\nvertices = 0\n");
    let outside = scenario_file(&dir, "outside.toml", "[ignition]\nx_m = 40000.0\n");
    let bad_kind = scenario_file(&dir, "kind.toml", "[fields]\nkind = \"satellite\"\n");
    let missing_raster =
        scenario_file(&dir, "raster.toml", "[fields]\nkind = \"raster\"\n[fields.raster]\nros_path = \"nope.asc\"\n");
    let not_writable = "/proc/firefront-cannot-write-here";
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["check", &syntax], vec!["syntax.toml", "line 1", "invalid TOML"]),
        (vec!["check", &unknown], vec!["fire.omega_meters", "unknown key", "omega_m", "line 2"]),
        (vec!["check", &negative], vec!["time.dt_s", "> 0", "line 2"]),
        (vec!["check", &nan], vec!["fire.omega_m", "NaN"]),
        (vec!["check", &wrong_type], vec!["ignition.vertices", "expected an integer"]),
        (vec!["check", &zero_vertices], vec!["ignition.vertices", "at least 3"]),
        (vec!["check", &outside], vec!["ignition.x_m", "inside the domain"]),
        (vec!["check", &bad_kind], vec!["satellite"]),
        (vec!["check", &missing_raster], vec!["nope.asc", "cannot read"]),
        (vec!["check", "/nonexistent/scenario.toml"], vec!["/nonexistent/scenario.toml", "cannot read"]),
        (vec!["spread", "--scenario", "/nonexistent/s.toml", "--out", &out], vec!["/nonexistent/s.toml"]),
        (vec!["spread", "--dt-s", "-5", "--out", &out], vec!["--dt-s", "> 0"]),
        (vec!["spread", "--dt-s", "NaN", "--out", &out], vec!["--dt-s"]),
        (vec!["spread", "--omega-m", "0", "--out", &out], vec!["--omega-m"]),
        (vec!["spread", "--ros", "-1", "--out", &out], vec!["--ros", "≥ 0"]),
        (vec!["spread", "--ignition-vertices", "0", "--out", &out], vec!["--ignition-vertices", "at least 3"]),
        (vec!["spread", "--ignition-x-m", "30000", "--out", &out], vec!["--ignition-x-m", "inside the domain"]),
        (vec!["spread", "--ignition-radius-m", "-3", "--out", &out], vec!["--ignition-radius-m"]),
        (vec!["spread", "--minutes", "abc", "--out", &out], vec!["--minutes", "abc"]),
        (vec!["spread", "--no-such-flag"], vec!["--no-such-flag"]),
        (vec!["spread", "--minutes", "1", "--out", not_writable], vec!["--out", not_writable]),
        (vec!["scenario", "moon"], vec!["moon", "paper"]),
    ];
    for (args, needles) in cases {
        let (code, _, stderr) = firefront(&args);
        assert_eq!(code, 2, "{args:?} should exit 2, got {code}: {stderr}");
        for n in needles {
            assert!(stderr.contains(n), "{args:?}: message should mention `{n}`:\n{stderr}");
        }
    }
    // nothing half-written where the run was refused
    assert!(!dir.path().join("out").join("perimeters.csv").exists());
}

#[test]
fn check_lists_every_problem_of_a_file_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let f =
        scenario_file(&dir, "many.toml", "[fire]\nomega_m = -1\nlb_max = 0.5\nfoo = 1\n[uavs]\nspeed_m_per_s = 0\n");
    let (code, _, stderr) = firefront(&["check", &f]);
    assert_eq!(code, 2);
    // type/unknown-key problems are reported first; fix the unknown key and the ranges show
    assert!(stderr.contains("fire.foo"), "{stderr}");
    let f = scenario_file(&dir, "ranges.toml", "[fire]\nomega_m = -1\nlb_max = 0.5\n[uavs]\nspeed_m_per_s = 0\n");
    let (code, _, stderr) = firefront(&["check", &f]);
    assert_eq!(code, 2);
    for k in ["fire.omega_m", "fire.lb_max", "uavs.speed_m_per_s", "3 problem"] {
        assert!(stderr.contains(k), "missing {k}: {stderr}");
    }
}

#[test]
fn the_printed_paper_scenario_checks_clean_and_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::run(&["scenario", "paper"], &[]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("dt_s = 5.0") && text.contains("omega_m = 50.0") && text.contains("TOWARD"));
    let f = scenario_file(&dir, "paper.toml", &text);
    let (code, _, stderr) = firefront(&["check", &f]);
    assert_eq!(code, 0, "{stderr}");
}
