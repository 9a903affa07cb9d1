//! replay.html renders in headless Chromium: its script runs, draws, and the screenshot is not
//! blank (scripts/check-replay.sh does the checking). Skipped with a notice when no Chromium is
//! installed, unless FIREFRONT_REQUIRE_CHROMIUM=1 (CI sets it and installs chromium).

use firefront::geometry::regular_polygon;
use firefront::math::{pt, Point};
use firefront::mission::{Frame, UavView};
use firefront::output::replay::replay_html;
use std::path::{Path, PathBuf};
use std::process::Command;

fn browser() -> Option<PathBuf> {
    if let Ok(b) = std::env::var("CHROMIUM") {
        return Some(PathBuf::from(b));
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .flat_map(|b| std::env::split_paths(&path).map(move |d| d.join(b)))
        .find(|p| p.is_file())
}

/// A run-like sequence: a wind-driven ellipse growing for 120 min, estimates around it, two
/// UAVs circling with FOV squares and growing tracks.
fn frames() -> Vec<Frame> {
    let mut tracks: Vec<Vec<Point>> = vec![vec![pt(11_500.0, 11_500.0)]; 2];
    (0..=120)
        .map(|k| {
            let t = k as f64;
            let (a, b) = (80.0 + 12.0 * t, 60.0 + 6.0 * t);
            let ellipse = |s: f64, n: usize| -> Vec<Point> {
                (0..n)
                    .map(|i| {
                        let th = i as f64 / n as f64 * std::f64::consts::TAU;
                        pt(10_000.0 + 4.0 * t + s * a * th.cos(), 10_000.0 + 2.0 * t + s * b * th.sin())
                    })
                    .collect()
            };
            let uavs = (0..2)
                .map(|j| {
                    let th = t / 15.0 + j as f64 * std::f64::consts::PI;
                    let p = pt(10_000.0 + 4.0 * t + a * th.cos(), 10_000.0 + 2.0 * t + b * th.sin());
                    tracks[j].push(p);
                    UavView { x_m: p.x, y_m: p.y, z_m: 150.0, fov_side_m: 300.0, track: tracks[j].clone() }
                })
                .collect();
            Frame {
                t_min: t,
                truth: ellipse(1.0, 600),
                sws: ellipse(0.96, 400),
                swh: ellipse(0.75, 300),
                mwu: regular_polygon(pt(10_000.0, 10_000.0), 80.0 + 5.0 * t, 80),
                swe: Vec::new(),
                swe_p10: Vec::new(),
                swe_p90: Vec::new(),
                swe_score: None,
                uavs,
                more_fires: Default::default(),
            }
        })
        .collect()
}

fn check(html_path: &Path, shot: &Path) -> std::process::Output {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/check-replay.sh");
    let mut cmd = Command::new("bash");
    cmd.arg(script).arg(html_path).arg(shot);
    if let Some(b) = browser() {
        cmd.env("CHROMIUM", b);
    }
    cmd.output().expect("run scripts/check-replay.sh")
}

#[test]
fn replay_renders_in_headless_chromium() {
    let required = std::env::var("FIREFRONT_REQUIRE_CHROMIUM").is_ok_and(|v| v == "1");
    if browser().is_none() {
        assert!(!required, "FIREFRONT_REQUIRE_CHROMIUM=1 but no chromium on PATH");
        println!("SKIPPED replay_renders_in_headless_chromium: no chromium on PATH (apt-get install chromium)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let html_path = dir.path().join("replay.html");
    let html = replay_html(&frames(), "replay render test: 2 UAVs, 121 frames");
    std::fs::write(&html_path, &html).unwrap();
    // Keep the screenshot where a person can look at it.
    let shot = Path::new(env!("CARGO_TARGET_TMPDIR")).join("replay_render.png");
    let out = check(&html_path, &shot);
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    println!("{text}\nhtml: {} bytes; screenshot: {}", html.len(), shot.display());
    assert!(out.status.success(), "check-replay failed:\n{text}");
    assert!(text.contains("uavs=2"), "the last frame should show both UAVs:\n{text}");
}

/// The checker itself must be able to fail: a page whose script never runs is rejected.
#[test]
fn checker_rejects_a_page_that_does_not_draw() {
    if browser().is_none() {
        println!("SKIPPED checker_rejects_a_page_that_does_not_draw: no chromium on PATH");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let html_path = dir.path().join("broken.html");
    let html =
        replay_html(&frames()[..3], "broken").replace("\"use strict\";", "\"use strict\"; throw new Error('x');");
    std::fs::write(&html_path, html).unwrap();
    let out = check(&html_path, &dir.path().join("broken.png"));
    assert!(!out.status.success(), "a page whose script throws must fail the check");
}

/// Playback: opened with "#play", the page advances through the frames on its own (5 simulated
/// min per second by default, so after 3 s of virtual time it is near frame 15, not at the end).
#[test]
fn replay_plays_in_headless_chromium() {
    let required = std::env::var("FIREFRONT_REQUIRE_CHROMIUM").is_ok_and(|v| v == "1");
    let Some(b) = browser() else {
        assert!(!required, "FIREFRONT_REQUIRE_CHROMIUM=1 but no chromium on PATH");
        println!("SKIPPED replay_plays_in_headless_chromium: no chromium on PATH");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let html_path = dir.path().join("replay.html");
    std::fs::write(&html_path, replay_html(&frames(), "playback")).unwrap();
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new(b)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-dev-shm-usage",
            "--window-size=1200,900",
            "--virtual-time-budget=3000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("file://{}#play", html_path.canonicalize().unwrap().display()))
        .output()
        .expect("run chromium");
    let dom = String::from_utf8_lossy(&out.stdout);
    let status = dom.split("<pre id=\"status\">").nth(1).and_then(|s| s.split("</pre>").next()).unwrap_or("");
    let frame: usize = status
        .strip_prefix("frame ")
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no frame in status '{status}'"));
    assert!(frame > 0 && frame < 120, "after 3 s of playback the page should be mid-run, at frame {frame}: {status}");
}

/// The paths the replay's last frame drew (its status line), or the checker's failure.
fn drawn_paths(frames: &[Frame], name: &str) -> usize {
    let dir = tempfile::tempdir().unwrap();
    let html_path = dir.path().join(format!("{name}.html"));
    std::fs::write(&html_path, replay_html(frames, name)).unwrap();
    let out = check(&html_path, &dir.path().join(format!("{name}.png")));
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "check-replay failed:\n{text}");
    text.split("paths=").nth(1).and_then(|s| s.split_whitespace().next()).and_then(|s| s.parse().ok()).unwrap()
}

/// A run with an assimilating ensemble: its P50 (SWE) is drawn as a line of its own and its
/// members' P10–P90 band as a filled ring pair, beside the four perimeters of a run without one.
#[test]
fn replay_draws_the_ensemble_and_its_band() {
    let required = std::env::var("FIREFRONT_REQUIRE_CHROMIUM").is_ok_and(|v| v == "1");
    if browser().is_none() {
        assert!(!required, "FIREFRONT_REQUIRE_CHROMIUM=1 but no chromium on PATH");
        println!("SKIPPED replay_draws_the_ensemble_and_its_band: no chromium on PATH");
        return;
    }
    let plain: Vec<Frame> = frames().into_iter().take(20).collect();
    let scale = |r: &[Point], s: f64| -> Vec<Point> {
        let c = firefront::geometry::centroid(r);
        r.iter().map(|p| c + (p - c) * s).collect()
    };
    let with_p50: Vec<Frame> = plain.iter().map(|f| Frame { swe: scale(&f.truth, 0.99), ..f.clone() }).collect();
    let with_band: Vec<Frame> = with_p50
        .iter()
        .map(|f| Frame { swe_p10: scale(&f.truth, 1.02), swe_p90: scale(&f.truth, 0.97), ..f.clone() })
        .collect();
    let (a, b, c) = (drawn_paths(&plain, "plain"), drawn_paths(&with_p50, "p50"), drawn_paths(&with_band, "band"));
    assert_eq!(b, a + 1, "the P50 is drawn: {a} → {b} paths");
    assert_eq!(c, b + 1, "the band is drawn: {b} → {c} paths");
    // a loop of several fires: a second true fire and SWS's estimate of it, each drawn
    let shift = |r: &[Point]| -> Vec<Point> { r.iter().map(|p| pt(p.x + 3000.0, p.y)).collect() };
    let two: Vec<Frame> = plain
        .iter()
        .map(|f| Frame {
            more_fires: firefront::mission::frame::MoreFires {
                truth: vec![shift(&f.truth)],
                sws: vec![shift(&f.sws)],
                ..Default::default()
            },
            ..f.clone()
        })
        .collect();
    let d = drawn_paths(&two, "two");
    assert_eq!(d, a + 2, "the second fire's truth and SWS are drawn: {a} → {d} paths");
}
