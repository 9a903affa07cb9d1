//! `firefront behave`: the JSON keys, the numbers of a known fire, and exit 2 with a message
//! naming the flag for every bad input.

use std::process::Command;

fn firefront(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_firefront")).arg("behave").args(args).output().expect("run firefront");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "panic for {args:?}: {stderr}");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned(), stderr)
}

const GR2: [&str; 12] =
    ["--fuel-model", "GR2", "--m1h", "3", "--m10h", "4", "--m100h", "5", "--mherb", "30", "--mwoody", "60"];

#[test]
fn json_has_the_keys_and_reproduces_elmfire_case_01() {
    let mut args = GR2.to_vec();
    // 10 mi/h = 4.4704 m/s, WAF 0.362, flat: 46.15 ft/min = 14.067 m/min, L/W 1.380.
    args.extend(["--wind-20ft-m-s", "4.4704", "--waf", "0.362", "--wind-from-deg", "270", "--json"]);
    let (rc, out, err) = firefront(&args);
    assert_eq!(rc, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    for k in [
        "ros_head_m_per_min",
        "ros_flank_m_per_min",
        "ros_back_m_per_min",
        "direction_max_spread_deg",
        "effective_wind_midflame_m_per_s",
        "length_to_breadth",
        "fireline_intensity_kw_per_m",
        "flame_length_m",
        "heat_per_unit_area_kj_per_m2",
        "reaction_intensity_kw_per_m2",
        "fire_type",
        "crown_ros_m_per_min",
        "wind_limited",
    ] {
        assert!(j.get(k).is_some(), "missing key {k} in {out}");
    }
    let ros = j["ros_head_m_per_min"].as_f64().unwrap();
    assert!((ros - 46.15 * 0.3048).abs() / (46.15 * 0.3048) < 0.01, "{ros}");
    assert!((j["length_to_breadth"].as_f64().unwrap() - 1.380).abs() < 0.001);
    assert!((j["direction_max_spread_deg"].as_f64().unwrap() - 90.0).abs() < 1e-9);
    assert_eq!(j["fire_type"], "surface");
    assert_eq!(j["wind_limited"], false);
    assert!(j["crown_ros_m_per_min"].is_null());
}

#[test]
fn crown_fire_and_table_output() {
    let crown = [
        "--fuel-model",
        "TL8",
        "--fuel-moisture",
        "4,5,6,60,90",
        "--wind-20ft-m-s",
        "5.36448",
        "--waf",
        "0.4",
        "--canopy-cover-pct",
        "50",
        "--canopy-height-m",
        "20",
        "--canopy-base-height-m",
        "1",
        "--canopy-bulk-density-kg-m3",
        "0.18",
        "--crown-method",
        "cruz",
    ];
    let mut json = crown.to_vec();
    json.push("--json");
    let (rc, out, err) = firefront(&json);
    assert_eq!(rc, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    // ELMFIRE case 02: 12 mi/h 20-ft wind, 1-h 4 %, CBD 0.18: Cruz active ROS 65.63 m/min.
    assert!((j["crown_ros_m_per_min"].as_f64().unwrap() - 65.63).abs() < 0.07, "{out}");
    assert_eq!(j["fire_type"], "crowning");
    assert_eq!(j["crown_method"], "cruz");
    let (rc, out, err) = firefront(&crown);
    assert_eq!(rc, 0, "{err}");
    for line in ["Rate of spread, head", "Fire type", "crowning", "Crown ROS (active)", "65.6"] {
        assert!(out.contains(line), "no `{line}` in\n{out}");
    }
    let (rc, out, _) =
        firefront(&["--fuel-model", "NB8", "--fuel-moisture", "4,5,6,60,90", "--wind-midflame-m-s", "3", "--json"]);
    assert_eq!(rc, 0);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["ros_head_m_per_min"], 0.0);
    assert_eq!(j["fire_type"], "non_burnable");
}

#[test]
fn bad_inputs_exit_2_naming_the_flag() {
    let m = ["--fuel-moisture", "6,7,8,60,90"];
    let w = ["--wind-midflame-m-s", "2"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--fuel-model", "GR10", m[0], m[1], w[0], w[1]], "--fuel-model"),
        (vec!["--fuel-model", "", m[0], m[1], w[0], w[1]], "--fuel-model"),
        (vec!["--fuel-model", "GR2", "--fuel-moisture", "6,7,NaN,60,90", w[0], w[1]], "--fuel-moisture (100-h)"),
        (vec!["--fuel-model", "GR2", "--fuel-moisture", "6,7,8,60", w[0], w[1]], "--fuel-moisture"),
        (vec!["--fuel-model", "GR2", "--fuel-moisture", "6,7,x,60,90", w[0], w[1]], "--fuel-moisture"),
        (vec!["--fuel-model", "GR2", "--fuel-moisture", "6,7,8,60,900", w[0], w[1]], "--fuel-moisture (woody)"),
        (vec!["--fuel-model", "GR2", m[0], m[1], "--m1h", "5", w[0], w[1]], "--fuel-moisture"),
        (vec!["--fuel-model", "GR2", "--m1h", "5", w[0], w[1]], "--m10h"),
        (
            vec![
                "--fuel-model",
                "GR2",
                "--m1h",
                "-5",
                "--m10h",
                "4",
                "--m100h",
                "5",
                "--mherb",
                "60",
                "--mwoody",
                "90",
                w[0],
                w[1],
            ],
            "--m1h",
        ),
        (
            vec![
                "--fuel-model",
                "GR2",
                "--m1h",
                "5",
                "--m10h",
                "4",
                "--m100h",
                "5",
                "--mherb",
                "inf",
                "--mwoody",
                "90",
                w[0],
                w[1],
            ],
            "--mherb",
        ),
        (vec!["--fuel-model", "GR2", m[0], m[1]], "--wind-20ft-m-s"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--wind-20ft-m-s", "3"], "--wind-20ft-m-s"),
        (vec!["--fuel-model", "GR2", m[0], m[1], "--wind-midflame-m-s", "-1"], "--wind-midflame-m-s"),
        (vec!["--fuel-model", "GR2", m[0], m[1], "--wind-20ft-m-s", "NaN"], "--wind-20ft-m-s"),
        (vec!["--fuel-model", "GR2", m[0], m[1], "--wind-20ft-m-s", "3", "--waf", "1.5"], "--waf"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--waf", "0.4"], "--waf"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--slope-pct", "-10"], "--slope-pct"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--aspect-deg", "400"], "--aspect-deg"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--wind-from-deg", "NaN"], "--wind-from-deg"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--canopy-cover-pct", "50"], "--canopy-height-m"),
        (
            vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--canopy-cover-pct", "150", "--canopy-height-m", "20"],
            "--canopy-cover-pct",
        ),
        (
            vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--canopy-base-height-m", "2"],
            "--canopy-bulk-density-kg-m3",
        ),
        (
            vec![
                "--fuel-model",
                "GR2",
                m[0],
                m[1],
                w[0],
                w[1],
                "--canopy-base-height-m",
                "2",
                "--canopy-bulk-density-kg-m3",
                "0",
            ],
            "--canopy-bulk-density-kg-m3",
        ),
        (
            vec![
                "--fuel-model",
                "GR2",
                m[0],
                m[1],
                w[0],
                w[1],
                "--canopy-cover-pct",
                "50",
                "--canopy-height-m",
                "10",
                "--canopy-base-height-m",
                "12",
                "--canopy-bulk-density-kg-m3",
                "0.1",
            ],
            "--canopy-base-height-m",
        ),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--foliar-moisture-pct", "5"], "--foliar-moisture-pct"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--crown-method", "rothermel"], "--crown-method"),
        (vec!["--fuel-model", "GR2", m[0], m[1], w[0], w[1], "--slope-pct", "steep"], "--slope-pct"),
    ];
    for (args, flag) in cases {
        let (rc, out, err) = firefront(&args);
        assert_eq!(rc, 2, "{args:?}: exit {rc}, stdout {out}, stderr {err}");
        assert!(err.contains(flag), "{args:?}: message does not name {flag}: {err}");
        assert!(out.is_empty(), "{args:?}: printed {out}");
    }
}
