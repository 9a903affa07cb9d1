//! Crash safety of `firefront study`: kill -9 at some moment and run the same command again,
//! torn last lines, corrupted lines, and a changed configuration in an existing directory.

mod common;

use common::study::*;
use common::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn resume_after_kill_9_gives_identical_summaries() {
    let tmp = tempfile::tempdir().unwrap();
    let (refd, dir) = (tmp.path().join("ref"), tmp.path().join("killed"));
    let runs = 6; // 12 runs
    reference(&refd, runs);
    let args = with(small(&dir, runs), "--threads", "2");
    // Kill after 1, then 3, then 6 recorded runs; then let it finish.
    let mut kills = 0;
    let mut seen = Vec::new();
    for after in [1usize, 3, 6] {
        let mut child =
            command().args(&args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().expect("spawn firefront study");
        let start = Instant::now();
        loop {
            if let Some(_status) = child.try_wait().unwrap() {
                break; // finished before we could kill it
            }
            if record_lines(&dir) >= after || start.elapsed() > Duration::from_secs(300) {
                child.kill().unwrap(); // SIGKILL
                child.wait().unwrap();
                kills += 1;
                seen.push(record_lines(&dir));
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }
    if kills == 3 {
        assert!(!dir.join("summary.csv").exists(), "a killed study must not have written summaries");
    }
    let o = ok(&args, &[]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("skipped"), "{stdout}");
    assert_eq!(record_lines(&dir), 12, "every run exactly once");
    same_summaries(&refd, &dir);
    eprintln!("killed {kills} time(s), with {seen:?} runs recorded");
    if kills == 0 {
        eprintln!("notice: the study always finished before it could be killed; only resume-of-complete was tested");
    }
}

#[test]
fn torn_last_line_is_dropped_and_redone() {
    let tmp = tempfile::tempdir().unwrap();
    let (refd, dir) = (tmp.path().join("ref"), tmp.path().join("torn"));
    reference(&refd, 2);
    reference(&dir, 2);
    let f = &records_files(&dir)[0];
    let bytes = std::fs::read(f).unwrap();
    // Cut the last line in the middle (as a kill during the write would).
    std::fs::write(f, &bytes[..bytes.len() - 40]).unwrap();
    remove_summaries(&dir);
    let o = ok(&small(&dir, 2), &[]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("1 runs done now, 3 skipped"), "{stdout}");
    assert_eq!(record_lines(&dir), 4);
    same_summaries(&refd, &dir);
    // Garbage without a newline (a power cut) is dropped the same way.
    let mut bytes = std::fs::read(f).unwrap();
    bytes.extend_from_slice(b"\0\0\0\0{\"ind");
    std::fs::write(f, &bytes).unwrap();
    ok(&small(&dir, 2), &[]);
    assert!(std::fs::read(f).unwrap().ends_with(b"\n"));
    same_summaries(&refd, &dir);
}

#[test]
fn corrupted_complete_line_is_reported_with_file_and_line() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("bad");
    reference(&dir, 2);
    let f = &records_files(&dir)[0];
    let text = std::fs::read_to_string(f).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[1] = "{\"index\": oops}";
    std::fs::write(f, lines.join("\n") + "\n").unwrap();
    let err = usage_error(&small(&dir, 2), &[]);
    assert!(err.contains("shard-0-of-1.jsonl") && err.contains("line 2"), "{err}");
}

#[test]
fn changed_configuration_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    reference(&dir, 2);
    let before = std::fs::read(dir.join("study.json")).unwrap();
    for (flag, value, key) in [("--runs", "3", "runs"), ("--minutes", "12", "minutes"), ("--seed", "8", "seed")] {
        let err = usage_error(&with(small(&dir, 2), flag, value), &[]);
        assert!(err.contains("different configuration") && err.contains(key), "{flag}: {err}");
    }
    let err = usage_error(&with(small(&dir, 2), "--historical", "A,B"), &[]);
    assert!(err.contains("different configuration") && err.contains("historical"), "{err}");
    let err = usage_error(&with(small(&dir, 2), "--seeding", "independent"), &[]);
    assert!(err.contains("different configuration") && err.contains("seeding"), "{err}");
    assert_eq!(std::fs::read(dir.join("study.json")).unwrap(), before, "study.json untouched");
    // The thread count is not part of the configuration.
    ok(&with(small(&dir, 2), "--threads", "2"), &[]);
}

#[test]
fn sigint_stops_cleanly_keeping_finished_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let (refd, dir) = (tmp.path().join("ref"), tmp.path().join("int"));
    let runs = 6;
    reference(&refd, runs);
    let args = with(small(&dir, runs), "--threads", "1");
    let child = command().args(&args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let start = Instant::now();
    while record_lines(&dir) < 1 && start.elapsed() < Duration::from_secs(300) {
        std::thread::sleep(Duration::from_millis(5));
    }
    let sent = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.success() {
        eprintln!("notice: the study finished before SIGINT arrived");
    } else {
        assert_eq!(o.status.code(), Some(1), "{}", text(&o));
        assert!(err.contains("interrupted") && err.contains("run the same command again"), "{err}");
        let n = record_lines(&dir);
        assert!(n < 12, "stopped early ({n} runs)");
        // Every line complete: nothing torn by a clean stop.
        assert!(std::fs::read(&records_files(&dir)[0]).unwrap().ends_with(b"\n"));
        assert!(!dir.join("summary.csv").exists());
    }
    let o = ok(&args, &[]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("skipped"));
    same_summaries(&refd, &dir);
}

#[test]
fn a_program_that_computes_different_results_is_refused() {
    // Simulates resuming with another build of firefront: the stored model check differs.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    reference(&dir, 1);
    let path = dir.join("study.json");
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let bits = &mut m["model_check"]["e_bits"][0];
    let v = u64::from_str_radix(bits.as_str().unwrap(), 16).unwrap();
    *bits = serde_json::Value::String(format!("{:016x}", v ^ 1)); // one ulp away
    std::fs::write(&path, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    let err = usage_error(&small(&dir, 1), &[]);
    assert!(err.contains("results differ") && err.contains("model check"), "{err}");
}
