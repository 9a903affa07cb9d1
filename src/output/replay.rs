//! `replay.html`: one self-contained page that plays a monitoring run (truth, SWS, SWH, MWU,
//! the UAVs, their FOV squares and tracks) with a time slider and play/pause.
//!
//! Everything is inlined: the frames as JSON in a `<script type="application/json">` block,
//! plain JavaScript drawing on a `<canvas>`; no network, no external script, so the file works
//! offline and can be mailed around. To keep it small, coordinates are stored as integer
//! decimetres relative to one origin, delta-encoded along each ring, and each ring is first
//! simplified (Douglas–Peucker, [`crate::geometry::simplify`]) with a tolerance of
//! [`SIMPLIFY_TOLERANCE_M`], invisible at any zoom the page offers. UAV tracks are stitched into
//! one stored track per UAV and each frame keeps only which slice of it to show (frames may carry
//! the track so far or a sliding tail). ε_d of the three estimates (eq. 8) is computed here for
//! every frame and shown as a small chart under the map.
//!
//! The page itself (markup, stylesheet, script) lives in `assets/replay.html`,
//! `assets/replay.css` and `assets/replay.js`, compiled in with `include_str!`.
//!
//! When the page has drawn its first frame it sets `document.title` to "… — replay ready"
//! and fills `<pre id="status">`; scripts/check-replay.sh looks for both in headless Chromium.

use crate::geometry::simplify::simplify_ring;
use crate::geometry::SegmentIndex;
use crate::math::Point;
use crate::metrics::{eps_d_indexed, eps_d_of_fires};
use crate::mission::Frame;
use serde_json::{json, Value};
use std::sync::LazyLock;

/// Douglas–Peucker tolerance for the perimeters in the page, m. The page never zooms below
/// about 0.5 m per pixel, so 0.25 m is below what can be seen.
pub const SIMPLIFY_TOLERANCE_M: f64 = 0.25;
/// Stored coordinate resolution, m.
const RESOLUTION_M: f64 = 0.1;

/// What the page says its coordinates are, on the paper's fields.
pub const DOMAIN_COORDINATES: &str = "Coordinates in km from the domain's south-west corner, x east, y north.";

/// Build the page for `frames` (the caller passes one per simulated minute), coordinates in the
/// domain's local plane.
pub fn replay_html(frames: &[Frame], title: &str) -> String {
    replay_html_in(frames, title, DOMAIN_COORDINATES)
}

/// [`replay_html`] with the sentence that says what the coordinates are (a landscape's CRS).
pub fn replay_html_in(frames: &[Frame], title: &str, coordinates: &str) -> String {
    let data = replay_data(frames, title);
    // "</" inside the JSON (only possible in strings) would end the script element early.
    let json = serde_json::to_string(&data).unwrap_or_else(|_| "{}".into()).replace("</", "<\\/");
    TEMPLATE
        .replace("__TITLE__", &html_escape(title))
        .replace("__COORDINATES__", &html_escape(coordinates))
        .replace("__DATA__", &json)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn finite(p: &Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

/// Integer decimetres relative to the origin.
fn quantise(p: &Point, origin: (f64, f64)) -> (i64, i64) {
    (((p.x - origin.0) / RESOLUTION_M).round() as i64, ((p.y - origin.1) / RESOLUTION_M).round() as i64)
}

/// [x0, y0, dx1, dy1, …] in decimetres; repeated points after quantisation are dropped.
fn delta_encode(pts: &[Point], origin: (f64, f64)) -> Vec<i64> {
    let mut out = Vec::with_capacity(pts.len() * 2);
    let mut prev: Option<(i64, i64)> = None;
    for p in pts.iter().filter(|p| finite(p)) {
        let q = quantise(p, origin);
        match prev {
            None => out.extend([q.0, q.1]),
            Some(r) if r == q => continue,
            Some(r) => out.extend([q.0 - r.0, q.1 - r.1]),
        }
        prev = Some(q);
    }
    out
}

fn round1(v: f64) -> Value {
    if v.is_finite() {
        json!((v * 10.0).round() / 10.0)
    } else {
        Value::Null
    }
}

/// One UAV's track as stored in the page: every frame's track is a contiguous slice of it.
/// Frames usually carry the track so far (a prefix) or its last minutes (a sliding tail); both
/// overlap the previous frame's, so the overlap is found and only the new part is appended.
#[derive(Debug, Default)]
struct Stitched {
    pts: Vec<(i64, i64)>,
}

impl Stitched {
    /// Add a frame's track; returns (start, len) of its slice.
    fn add(&mut self, track: &[Point], origin: (f64, f64)) -> (usize, usize) {
        let mut q: Vec<(i64, i64)> = track.iter().filter(|p| finite(p)).map(|p| quantise(p, origin)).collect();
        q.dedup();
        if q.is_empty() {
            return (0, 0);
        }
        let len = self.pts.len();
        // Earliest start j such that pts[j..] is a prefix of q or q lies inside pts[j..].
        for j in len.saturating_sub(q.len())..len {
            let overlap = (len - j).min(q.len());
            if self.pts[j..j + overlap] == q[..overlap] {
                self.pts.extend_from_slice(&q[overlap..]);
                return (j, q.len());
            }
        }
        // Not an extension of the end: is it already stored somewhere (e.g. a repeated frame)?
        if let Some(j) = self.pts.windows(q.len()).position(|w| w == q.as_slice()) {
            return (j, q.len());
        }
        self.pts.extend_from_slice(&q);
        (len, q.len())
    }

    fn encoded(&self) -> Vec<i64> {
        let mut out = Vec::with_capacity(self.pts.len() * 2);
        let mut prev = (0, 0);
        for &p in &self.pts {
            out.extend([p.0 - prev.0, p.1 - prev.1]);
            prev = p;
        }
        out
    }
}

/// The JSON the page reads.
fn replay_data(frames: &[Frame], title: &str) -> Value {
    // Origin: the south-west corner of everything, rounded down to 100 m.
    let (mut ox, mut oy) = (f64::INFINITY, f64::INFINITY);
    let all = frames.iter().flat_map(|f| {
        f.truth
            .iter()
            .chain(&f.sws)
            .chain(&f.swh)
            .chain(&f.mwu)
            .chain(&f.swe)
            .chain(&f.swe_p10)
            .chain(&f.swe_p90)
            .chain(f.more_fires.rings().flatten())
            .copied()
            .chain(f.uavs.iter().flat_map(|u| u.track.iter().copied().chain([Point::new(u.x_m, u.y_m)])))
    });
    for p in all.filter(finite) {
        ox = ox.min(p.x);
        oy = oy.min(p.y);
    }
    let origin = if ox.is_finite() { ((ox / 100.0).floor() * 100.0, (oy / 100.0).floor() * 100.0) } else { (0.0, 0.0) };

    // One stitched track per UAV; each frame refers to the slice of it that it shows.
    let n_uavs = frames.iter().map(|f| f.uavs.len()).max().unwrap_or(0);
    let mut stitched: Vec<Stitched> = (0..n_uavs).map(|_| Stitched::default()).collect();
    let slices: Vec<Vec<(usize, usize)>> = frames
        .iter()
        .map(|f| f.uavs.iter().enumerate().map(|(k, u)| stitched[k].add(&u.track, origin)).collect())
        .collect();
    let ring = |r: &[Point]| delta_encode(&simplify_ring(r, SIMPLIFY_TOLERANCE_M), origin);
    // the assimilating ensemble's P50, in runs that had one
    let has_swe = frames.iter().any(|f| !f.swe.is_empty());
    // and its members' P10–P90 band, in runs that kept it
    let has_band = frames.iter().any(|f| !f.swe_p10.is_empty() && !f.swe_p90.is_empty());
    let out_frames: Vec<Value> = frames
        .iter()
        .enumerate()
        .map(|(fi, f)| {
            // (a loop of several fires: ε_d of every fire of an estimate against every true fire)
            let true_fires: Vec<&[Point]> =
                std::iter::once(&f.truth).chain(&f.more_fires.truth).map(Vec::as_slice).collect();
            let idx = SegmentIndex::from_rings(&true_fires);
            let eps_of = |first: &[Point], more: &[Vec<Point>]| {
                if first.is_empty() || f.truth.is_empty() {
                    Value::Null
                } else if more.is_empty() {
                    round1(eps_d_indexed(first, &idx).eps_d_m)
                } else {
                    let all: Vec<&[Point]> = std::iter::once(first).chain(more.iter().map(Vec::as_slice)).collect();
                    round1(eps_d_of_fires(&all, &idx).eps_d_m)
                }
            };
            let eps = |est: &[Point]| eps_of(est, &[]);
            let m = &f.more_fires;
            let uavs: Vec<Value> = f
                .uavs
                .iter()
                .enumerate()
                .map(|(k, u)| {
                    let p = quantise(&Point::new(u.x_m, u.y_m), origin);
                    let ok = u.x_m.is_finite() && u.y_m.is_finite();
                    let (start, n) = slices[fi][k];
                    json!({
                        "x": if ok { json!(p.0) } else { Value::Null },
                        "y": if ok { json!(p.1) } else { Value::Null },
                        "z": round1(u.z_m),
                        "fov": round1(u.fov_side_m),
                        "s": start,
                        "n": n,
                    })
                })
                .collect();
            let mut frame = json!({
                "t": round1(f.t_min),
                "truth": ring(&f.truth),
                "sws": ring(&f.sws),
                "swh": ring(&f.swh),
                "mwu": ring(&f.mwu),
                "uavs": uavs,
                "eps": { "sws": eps_of(&f.sws, &m.sws), "swh": eps_of(&f.swh, &m.swh), "mwu": eps_of(&f.mwu, &m.mwu) },
            });
            if !m.is_empty() {
                let rings = |r: &[Vec<Point>]| r.iter().map(|x| ring(x)).collect::<Vec<_>>();
                frame["more"] = json!({
                    "truth": rings(&m.truth),
                    "sws": rings(&m.sws),
                    "swh": rings(&m.swh),
                    "mwu": rings(&m.mwu),
                });
            }
            if has_swe {
                frame["swe"] = json!(ring(&f.swe));
                frame["eps"]["swe"] = eps(&f.swe);
            }
            if has_band && !f.swe_p10.is_empty() && !f.swe_p90.is_empty() {
                frame["swe_p10"] = json!(ring(&f.swe_p10));
                frame["swe_p90"] = json!(ring(&f.swe_p90));
            }
            // the calibration of that minute: the band's coverage of the truth, the members'
            // spread and their front CRPS (null where not finite)
            if let Some(c) = &f.swe_score {
                let num = |v: f64, k: f64| if v.is_finite() { json!((v * k).round() / k) } else { Value::Null };
                frame["cal"] = json!({
                    "coverage": num(c.band_coverage_swe, 1000.0),
                    "spread_m": num(c.spread_swe_m, 10.0),
                    "crps_m": num(c.crps_front_swe_m, 10.0),
                });
            }
            frame
        })
        .collect();
    let tracks: Vec<Value> = stitched.iter().map(|t| json!(t.encoded())).collect();
    let mut data = json!({
        "title": title,
        "origin_m": [origin.0, origin.1],
        "resolution_m": RESOLUTION_M,
        "frames": out_frames,
        "tracks": tracks,
    });
    if has_swe {
        data["has_swe"] = json!(true);
    }
    if has_band {
        data["has_band"] = json!(true);
    }
    data
}

/// The page: assets/replay.html with the stylesheet and the script put in their elements.
static TEMPLATE: LazyLock<String> = LazyLock::new(|| {
    include_str!("../../assets/replay.html")
        .replace("__REPLAY_CSS__\n", include_str!("../../assets/replay.css"))
        .replace("__REPLAY_JS__\n", include_str!("../../assets/replay.js"))
});

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::regular_polygon;
    use crate::math::pt;
    use crate::mission::UavView;

    fn frames(n: usize) -> Vec<Frame> {
        let mut track = vec![pt(11_500.0, 11_500.0)];
        (0..n)
            .map(|k| {
                let t = k as f64;
                let r = 100.0 + 15.0 * t;
                track.push(pt(10_000.0 + r, 10_000.0 + t));
                Frame {
                    t_min: t,
                    truth: regular_polygon(pt(10_000.0, 10_000.0), r, 400),
                    sws: regular_polygon(pt(10_000.0, 10_000.0), r * 0.95, 300),
                    swh: regular_polygon(pt(10_000.0, 10_000.0), r * 0.8, 300),
                    mwu: regular_polygon(pt(10_000.0, 10_000.0), 100.0, 80),
                    swe: Vec::new(),
                    swe_p10: Vec::new(),
                    swe_p90: Vec::new(),
                    swe_score: None,
                    more_fires: Default::default(),
                    uavs: vec![UavView {
                        x_m: 10_000.0 + r,
                        y_m: 10_000.0 + t,
                        z_m: 100.0,
                        fov_side_m: 200.0,
                        track: track.clone(),
                    }],
                }
            })
            .collect()
    }

    #[test]
    fn a_loop_of_several_fires_carries_them_and_scores_against_them_all() {
        use crate::mission::frame::MoreFires;
        let mut fr = frames(3);
        let data = |fr: &[Frame]| replay_data(fr, "t");
        let one = data(&fr);
        assert!(one["frames"][2].get("more").is_none(), "one fire: no key");
        // a second true fire 5 km away, and SWS's estimate of it 20 m short
        let c = pt(15_000.0, 10_000.0);
        for f in fr.iter_mut() {
            f.more_fires = MoreFires {
                truth: vec![regular_polygon(c, 300.0, 400)],
                sws: vec![regular_polygon(c, 280.0, 300)],
                ..MoreFires::default()
            };
        }
        let two = data(&fr);
        let f2 = &two["frames"][2];
        assert_eq!(f2["more"]["truth"].as_array().map(Vec::len), Some(1));
        assert_eq!(f2["more"]["mwu"].as_array().map(Vec::len), Some(0));
        // SWS's ε_d over both of its fires: its first fire's segments (about r·5 % short) and
        // the second's (20 m short), by their counts
        let first = one["frames"][2]["eps"]["sws"].as_f64().unwrap();
        let both = f2["eps"]["sws"].as_f64().unwrap();
        let want = (300.0 * first + 300.0 * 20.0) / 600.0;
        assert!((both - want).abs() < 0.2, "{both} against {want}");
        // SWH has one fire only: against both true fires it is as near as to the first
        assert_eq!(f2["eps"]["swh"], one["frames"][2]["eps"]["swh"]);
    }

    #[test]
    fn delta_encoding_round_trips() {
        let pts = vec![pt(1234.56, 789.01), pt(1300.0, 800.04), pt(1300.0, 800.04), pt(1000.0, 0.0)];
        let enc = delta_encode(&pts, (1000.0, 0.0));
        let (mut x, mut y) = (0i64, 0i64);
        let dec: Vec<(f64, f64)> = enc
            .chunks(2)
            .map(|c| {
                x += c[0];
                y += c[1];
                (1000.0 + x as f64 * 0.1, y as f64 * 0.1)
            })
            .collect();
        assert_eq!(dec.len(), 3, "duplicate dropped");
        for (d, p) in dec.iter().zip([pts[0], pts[1], pts[3]]) {
            assert!((d.0 - p.x).abs() <= 0.05 + 1e-9 && (d.1 - p.y).abs() <= 0.05 + 1e-9);
        }
    }

    #[test]
    fn page_is_self_contained_and_carries_the_data() {
        let html = replay_html(&frames(121), "run <1> & \"test\"");
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("run &lt;1&gt; &amp; &quot;test&quot;"));
        // No network: no external scripts, stylesheets or fetches.
        for bad in ["<script src", "http://", "https://", "<link", "fetch(", "XMLHttpRequest", "import "] {
            assert!(!html.contains(bad), "found {bad}");
        }
        // The inlined JSON parses and has every frame, with tracks stored once.
        let start = html.find("id=\"replay-data\">").unwrap() + "id=\"replay-data\">".len();
        let end = start + html[start..].find("</script>").unwrap();
        let v: Value = serde_json::from_str(&html[start..end].replace("<\\/", "</")).unwrap();
        assert_eq!(v["frames"].as_array().unwrap().len(), 121);
        assert_eq!(v["tracks"].as_array().unwrap().len(), 1);
        assert_eq!(v["frames"][120]["uavs"][0]["n"], json!(122));
        assert!(v["frames"][60]["eps"]["sws"].as_f64().unwrap() > 0.0);
        // Size: 121 frames of 400 + 3×300-vertex rings stay well under a megabyte.
        assert!(html.len() < 1_000_000, "{} bytes", html.len());
    }

    #[test]
    fn tracks_are_stitched_from_prefixes_and_tails() {
        let path: Vec<Point> = (0..100).map(|i| pt(i as f64 * 10.0, (i * i) as f64 * 0.5)).collect();
        let o = (0.0, 0.0);
        // Sliding tails of 20 points, one frame per 5 points.
        let mut st = Stitched::default();
        for end in (5usize..=100).step_by(5) {
            let start = end.saturating_sub(20);
            let (s, n) = st.add(&path[start..end], o);
            assert_eq!(n, end - start);
            let want: Vec<(i64, i64)> = path[start..end].iter().map(|p| quantise(p, o)).collect();
            assert_eq!(&st.pts[s..s + n], want.as_slice(), "frame ending at {end}");
        }
        assert_eq!(st.pts.len(), 100, "each point stored once");
        // Prefixes.
        let mut st = Stitched::default();
        for end in 1..=100 {
            assert_eq!(st.add(&path[..end], o), (0, end));
        }
        assert_eq!(st.pts.len(), 100);
        // A track that is not a continuation is appended whole, and still sliced right.
        let other = [pt(5000.0, 5000.0), pt(5010.0, 5000.0)];
        let (s, n) = st.add(&other, o);
        assert_eq!((s, n), (100, 2));
        assert_eq!(st.add(&[], o), (0, 0));
    }

    #[test]
    fn template_has_its_stylesheet_and_script_inlined() {
        assert!(!TEMPLATE.contains("__REPLAY_"), "a placeholder was left in the page");
        assert!(TEMPLATE.contains("<style>\n  html, body {") && TEMPLATE.contains("<script>\n\"use strict\";"));
        assert!(TEMPLATE.ends_with("</html>\n"));
    }

    #[test]
    fn the_page_says_what_its_coordinates_are() {
        let html = replay_html(&[], "t");
        assert!(html.contains(DOMAIN_COORDINATES) && !html.contains("__COORDINATES__"));
        let html = replay_html_in(&[], "t", "Coordinates in km of the landscape's CRS, EPSG:32610 <x>.");
        assert!(html.contains("landscape's CRS, EPSG:32610 &lt;x&gt;.") && !html.contains(DOMAIN_COORDINATES));
    }

    #[test]
    fn script_end_tag_in_title_cannot_break_out() {
        let html = replay_html(&[], "</script><script>alert(1)</script>");
        assert_eq!(html.matches("</script>").count(), 2, "only the page's own two script elements end");
    }

    #[test]
    fn empty_and_degenerate_frames() {
        let html = replay_html(&[], "empty");
        assert!(html.contains("\"frames\":[]"));
        let odd = vec![Frame {
            t_min: f64::NAN,
            truth: vec![pt(f64::NAN, 0.0)],
            uavs: vec![UavView { x_m: f64::INFINITY, ..Default::default() }],
            ..Default::default()
        }];
        let html = replay_html(&odd, "odd");
        assert!(html.contains("\"x\":null"));
    }
}
