//! A study with the assimilating ensemble: arms that plan on SWE beside the SWS baselines, the
//! SWE rows of summary.csv, and the SWE section of report.md.

mod common;

use common::study::*;
use common::*;

#[test]
fn ensemble_arms_are_recorded_summarised_and_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let mut args = with(small(&out, 2), "--uavs", "1");
    args = with(args, "--minutes", "5");
    args = with(args, "--planner", "paper,circulate,ensemble:uncertainty");
    let o = command().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let swe_rows: Vec<&str> = summary.lines().filter(|l| l.contains(",SWE,")).collect();
    assert_eq!(swe_rows.len(), 1, "{summary}");
    assert!(swe_rows[0].starts_with("A,1,ensemble:uncertainty,SWE,2,"), "{}", swe_rows[0]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Assimilating ensemble (SWE)"), "{report}");
    assert!(report.contains("SWE arm: `ensemble:uncertainty`"), "{report}");
    assert!(report.contains("| A | 1 |"), "{report}");
    assert!(report.contains("### Calibration"), "{report}");
    // the calibration after the first look, from the records (5 min: the UAVs see the fire)
    let row = report.lines().find(|l| l.starts_with("| A | 2 |")).expect("A's calibration row");
    assert!(row.ends_with("(2 runs) |"), "{row}");
    assert!(out.join("fig9-ensemble-uncertainty.png").exists());
    // records of the ensemble arm carry SWE; the others do not
    let mut with_swe = 0;
    let mut squares = Vec::new();
    for entry in std::fs::read_dir(out.join("records")).unwrap() {
        for line in std::fs::read_to_string(entry.unwrap().path()).unwrap().lines() {
            let r: serde_json::Value = serde_json::from_str(line).unwrap();
            let ensemble = r["planner"] == "ensemble:uncertainty";
            assert_eq!(r["swe"].is_object(), ensemble, "{line}");
            if ensemble {
                assert!(r["swe"]["spread_skill_ratio_after_first_look"].is_f64(), "{line}");
                let w = &r["swe"];
                let (a, b) = (w["spread_ms_m2"].as_f64().unwrap(), w["skill_ms_m2"].as_f64().unwrap());
                let ratio = w["spread_skill_ratio"].as_f64().unwrap();
                assert!(((a / b).sqrt() - ratio).abs() < 1e-12 * ratio, "the run's ratio is its squares': {line}");
                squares.push((a, b, ratio));
            }
            with_swe += ensemble as usize;
        }
    }
    assert_eq!(with_swe, 2);
    // the scenario's ratio pools the runs' squares; the mean of their ratios stands beside it
    let pooled = (squares.iter().map(|q| q.0).sum::<f64>() / squares.iter().map(|q| q.1).sum::<f64>()).sqrt();
    let mean = squares.iter().map(|q| q.2).sum::<f64>() / squares.len() as f64;
    assert!(row.starts_with(&format!("| A | 2 | {pooled:.2} | {mean:.2} |")), "pooled {pooled}, mean {mean}: {row}");
    // the model check covers the ensemble arm too (run 0 is a `paper` run): a stored E_swe one
    // ulp away, as another version of the filter would give, is refused; a manifest from before
    // the check had one resumes with a notice
    let path = out.join("study.json");
    let stored: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let bits = stored["model_check"]["swe_bits"].as_str().expect("the ensemble arm is checked").to_string();
    let mut other = stored.clone();
    let v = u64::from_str_radix(&bits, 16).unwrap();
    other["model_check"]["swe_bits"] = serde_json::Value::String(format!("{:016x}", v ^ 1));
    std::fs::write(&path, serde_json::to_string_pretty(&other).unwrap()).unwrap();
    let err = usage_error(&args, &[]);
    assert!(err.contains("results differ") && err.contains("E_swe of the first ensemble arm"), "{err}");
    let mut older = stored;
    older["model_check"].as_object_mut().unwrap().remove("swe_bits");
    std::fs::write(&path, serde_json::to_string_pretty(&older).unwrap()).unwrap();
    let o = command().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("written before studies checked their ensemble arm"));
}

#[test]
fn the_estimator_flag_sets_bare_planner_names() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("s");
    let args = with(with(with(small(&out, 2), "--estimator", "bogus"), "--uavs", "1"), "--minutes", "2");
    let err = usage_error(&args, &[]);
    assert!(err.contains("--estimator"), "{err}");
    let err = usage_error(&with(small(&out, 2), "--planner", "gpu:paper"), &[]);
    assert!(err.contains("--planner"), "{err}");
}
