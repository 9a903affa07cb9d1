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
