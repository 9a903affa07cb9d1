//! `replay.html`: one self-contained page that plays a monitoring run (truth, SWS, SWH, MWU,
//! the UAVs, their FOV squares and tracks) with a time slider and play/pause.
//!
//! Everything is inlined: the frames as JSON in a `<script type="application/json">` block,
//! plain JavaScript drawing on a `<canvas>`; no network, no external script, so the file works
//! offline and can be mailed around. To keep it small, coordinates are stored as integer
//! decimetres relative to one origin, delta-encoded along each ring, and each ring is first
//! simplified (Douglas–Peucker) with a tolerance of [`SIMPLIFY_TOLERANCE_M`], invisible at any
//! zoom the page offers. UAV tracks are stitched into one stored track per UAV and each frame
//! keeps only which slice of it to show (frames may carry the track so far or a sliding tail). ε_d of the three estimates (eq. 8) is
//! computed here for every frame and shown as a small chart under the map.
//!
//! When the page has drawn its first frame it sets `document.title` to "… — replay ready"
//! and fills `<pre id="status">`; scripts/check-replay.sh looks for both in headless Chromium.

use crate::geometry::SegmentIndex;
use crate::math::Point;
use crate::metrics::eps_d_indexed;
use crate::mission::Frame;
use serde_json::{json, Value};

/// Douglas–Peucker tolerance for the perimeters in the page, m. The page never zooms below
/// about 0.5 m per pixel, so 0.25 m is below what can be seen.
pub const SIMPLIFY_TOLERANCE_M: f64 = 0.25;
/// Stored coordinate resolution, m.
const RESOLUTION_M: f64 = 0.1;

/// Build the page for `frames` (the caller passes one per simulated minute).
pub fn replay_html(frames: &[Frame], title: &str) -> String {
    let data = replay_data(frames, title);
    // "</" inside the JSON (only possible in strings) would end the script element early.
    let json = serde_json::to_string(&data).unwrap_or_else(|_| "{}".into()).replace("</", "<\\/");
    TEMPLATE.replace("__TITLE__", &html_escape(title)).replace("__DATA__", &json)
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

fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    (p - crate::geometry::closest_on_segment(p, a, b)).norm()
}

/// Douglas–Peucker on the open chain `pts[lo..=hi]`, marking kept vertices (iterative, so a
/// long chain cannot overflow the stack).
fn dp_mark(pts: &[Point], lo: usize, hi: usize, tol: f64, keep: &mut [bool]) {
    let mut stack = vec![(lo, hi)];
    while let Some((a, b)) = stack.pop() {
        keep[a] = true;
        keep[b] = true;
        if b <= a + 1 {
            continue;
        }
        let (mut worst, mut at) = (-1.0, a);
        for i in a + 1..b {
            let d = point_segment_distance(pts[i], pts[a], pts[b]);
            if d > worst {
                worst = d;
                at = i;
            }
        }
        if worst > tol {
            stack.push((a, at));
            stack.push((at, b));
        }
    }
}

/// Simplify a closed ring: split it at vertex 0 and the vertex farthest from it, and run
/// Douglas–Peucker on both halves. Non-finite vertices are dropped first.
pub fn simplify_ring(ring: &[Point], tol_m: f64) -> Vec<Point> {
    let pts: Vec<Point> = ring.iter().copied().filter(finite).collect();
    let n = pts.len();
    if n <= 4 {
        return pts;
    }
    let far = (1..n).max_by(|&i, &j| (pts[i] - pts[0]).norm().total_cmp(&(pts[j] - pts[0]).norm())).unwrap_or(n / 2);
    let mut closed = pts.clone();
    closed.push(pts[0]);
    let mut keep = vec![false; n + 1];
    dp_mark(&closed, 0, far, tol_m, &mut keep);
    dp_mark(&closed, far, n, tol_m, &mut keep);
    (0..n).filter(|&i| keep[i]).map(|i| pts[i]).collect()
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
    let out_frames: Vec<Value> = frames
        .iter()
        .enumerate()
        .map(|(fi, f)| {
            let idx = SegmentIndex::from_ring(&f.truth);
            let eps = |est: &[Point]| {
                if est.is_empty() || f.truth.is_empty() {
                    Value::Null
                } else {
                    round1(eps_d_indexed(est, &idx).eps_d_m)
                }
            };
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
            json!({
                "t": round1(f.t_min),
                "truth": ring(&f.truth),
                "sws": ring(&f.sws),
                "swh": ring(&f.swh),
                "mwu": ring(&f.mwu),
                "uavs": uavs,
                "eps": { "sws": eps(&f.sws), "swh": eps(&f.swh), "mwu": eps(&f.mwu) },
            })
        })
        .collect();
    let tracks: Vec<Value> = stitched.iter().map(|t| json!(t.encoded())).collect();
    json!({
        "title": title,
        "origin_m": [origin.0, origin.1],
        "resolution_m": RESOLUTION_M,
        "frames": out_frames,
        "tracks": tracks,
    })
}

const TEMPLATE: &str = r##"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>__TITLE__</title>
<style>
  html, body { margin: 0; height: 100%; font-family: "DejaVu Sans", "Segoe UI", Helvetica, Arial, sans-serif; color: #222; background: #fafafa; }
  body { display: flex; flex-direction: column; }
  header { padding: 8px 14px 4px; border-bottom: 1px solid #ddd; background: #fff; }
  h1 { font-size: 18px; margin: 0 0 6px; font-weight: 600; }
  .controls { display: flex; flex-wrap: wrap; align-items: center; gap: 10px; font-size: 14px; }
  .controls button { font-size: 14px; padding: 3px 12px; min-width: 76px; cursor: pointer; }
  #slider { flex: 1; min-width: 200px; }
  #time { font-variant-numeric: tabular-nums; font-weight: 600; min-width: 110px; }
  .legend { display: flex; flex-wrap: wrap; gap: 14px; font-size: 13px; margin-top: 6px; align-items: center; }
  .legend label { display: inline-flex; align-items: center; gap: 5px; cursor: pointer; }
  .sw { display: inline-block; width: 26px; height: 0; border-top: 3px solid; }
  .sw.dash { border-top-style: dashed; }
  main { flex: 1; display: flex; min-height: 0; }
  #mapwrap { flex: 1; position: relative; min-width: 0; }
  #map { position: absolute; inset: 0; width: 100%; height: 100%; cursor: grab; }
  aside { width: 270px; padding: 8px 12px; border-left: 1px solid #ddd; background: #fff; font-size: 13px; overflow: auto; }
  aside h2 { font-size: 14px; margin: 6px 0; }
  table { border-collapse: collapse; width: 100%; font-variant-numeric: tabular-nums; }
  td, th { padding: 2px 4px; text-align: right; }
  th:first-child, td:first-child { text-align: left; }
  #chart { width: 100%; height: 150px; display: block; }
  #status { display: none; }
  .hint { color: #777; font-size: 12px; }
</style>
</head>
<body>
<header>
  <h1 id="heading">__TITLE__</h1>
  <div class="controls">
    <button id="play" title="play / pause (space)">&#9654; Play</button>
    <span id="time">t = 0 min</span>
    <input id="slider" type="range" min="0" max="0" step="1" value="0" aria-label="time">
    <label>speed <select id="speed"><option value="2">2 min/s</option><option value="5" selected>5 min/s</option><option value="10">10 min/s</option><option value="20">20 min/s</option></select></label>
    <label><input id="follow" type="checkbox" checked> zoom to fire</label>
  </div>
  <div class="legend" id="legend"></div>
</header>
<main>
  <div id="mapwrap"><canvas id="map"></canvas></div>
  <aside>
    <h2>Error &epsilon;<sub>d</sub> (eq. 8) against the truth</h2>
    <table id="eps"></table>
    <canvas id="chart"></canvas>
    <h2>UAVs</h2>
    <table id="uavtab"></table>
    <p class="hint">Space: play/pause; &larr; &rarr;: step a frame. Wheel: zoom, drag: pan (unticks "zoom to fire"). Coordinates in km from the domain's south-west corner, x east, y north.</p>
  </aside>
</main>
<pre id="status"></pre>
<script type="application/json" id="replay-data">__DATA__</script>
<script>
"use strict";
(function () {
  var D = JSON.parse(document.getElementById("replay-data").textContent);
  var RES = D.resolution_m, OX = D.origin_m[0], OY = D.origin_m[1];
  var LAYERS = [
    { key: "truth", name: "true perimeter", color: "#000000", width: 2.6, dash: [] },
    { key: "sws", name: "SWS (system)", color: "#1f77b4", width: 2, dash: [] },
    { key: "swh", name: "SWH (historical only)", color: "#ff7f0e", width: 2, dash: [9, 6] },
    { key: "mwu", name: "MWU (UAV measurements only)", color: "#2ca02c", width: 2, dash: [] }
  ];
  var UAVC = ["#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"];
  var show = { truth: true, sws: true, swh: true, mwu: true, uavs: true };

  // Decode [x0, y0, dx, dy, ...] (decimetres from the origin) into metres.
  function decode(a) {
    var out = [], x = 0, y = 0;
    for (var i = 0; i + 1 < a.length; i += 2) {
      x += a[i]; y += a[i + 1];
      out.push([OX + x * RES, OY + y * RES]);
    }
    return out;
  }
  var frames = D.frames.map(function (f) {
    var g = { t: f.t, eps: f.eps || {}, uavs: [] };
    LAYERS.forEach(function (L) { g[L.key] = decode(f[L.key] || []); });
    (f.uavs || []).forEach(function (u) {
      g.uavs.push({
        x: u.x === null ? null : OX + u.x * RES, y: u.y === null ? null : OY + u.y * RES,
        z: u.z, fov: u.fov, s: u.s || 0, n: u.n || 0
      });
    });
    return g;
  });
  var tracks = (D.tracks || []).map(decode);
  var nU = tracks.length;

  var canvas = document.getElementById("map"), ctx = canvas.getContext("2d");
  var chart = document.getElementById("chart"), cctx = chart.getContext("2d");
  var slider = document.getElementById("slider"), playBtn = document.getElementById("play");
  var follow = document.getElementById("follow");
  slider.max = Math.max(0, frames.length - 1);
  var cur = Math.max(0, frames.length - 1), playing = false, lastTs = null, acc = 0;
  var view = null; // {cx, cy, mpp} when the user zooms/pans

  // Legend with toggles.
  var legend = document.getElementById("legend");
  LAYERS.forEach(function (L) {
    var lab = document.createElement("label");
    lab.innerHTML = '<input type="checkbox" checked> <span class="sw' + (L.dash.length ? ' dash' : '') + '" style="border-color:' + L.color + '"></span> ' + L.name;
    lab.firstChild.addEventListener("change", function (e) { show[L.key] = e.target.checked; draw(); });
    legend.appendChild(lab);
  });
  var ul = document.createElement("label");
  var uavSw = "";
  for (var k = 0; k < nU; k++) uavSw += '<span style="color:' + UAVC[k % UAVC.length] + '">&#9650;</span>';
  ul.innerHTML = '<input type="checkbox" checked> ' + (uavSw || "&#9650;") + ' UAVs, FOV squares, tracks';
  ul.firstChild.addEventListener("change", function (e) { show.uavs = e.target.checked; draw(); });
  legend.appendChild(ul);

  function bounds(f) {
    var b = [Infinity, Infinity, -Infinity, -Infinity];
    function add(x, y) { if (isFinite(x) && isFinite(y)) { b[0] = Math.min(b[0], x); b[1] = Math.min(b[1], y); b[2] = Math.max(b[2], x); b[3] = Math.max(b[3], y); } }
    LAYERS.forEach(function (L) { f[L.key].forEach(function (p) { add(p[0], p[1]); }); });
    f.uavs.forEach(function (u) { if (u.x !== null) { var h = (u.fov || 0) / 2; add(u.x - h, u.y - h); add(u.x + h, u.y + h); } });
    return b;
  }
  function autoView(f) {
    var b = bounds(f);
    if (!isFinite(b[0])) return { cx: 0, cy: 0, mpp: 1 };
    var w = canvas.width, h = canvas.height, pad = 40 * dpr();
    var sx = Math.max(b[2] - b[0], 100), sy = Math.max(b[3] - b[1], 100);
    var mpp = Math.max(sx / Math.max(w - 2 * pad, 10), sy / Math.max(h - 2 * pad, 10));
    return { cx: (b[0] + b[2]) / 2, cy: (b[1] + b[3]) / 2, mpp: mpp };
  }
  function dpr() { return window.devicePixelRatio || 1; }
  function resize() {
    var r = canvas.getBoundingClientRect();
    canvas.width = Math.max(10, Math.round(r.width * dpr()));
    canvas.height = Math.max(10, Math.round(r.height * dpr()));
    var cr = chart.getBoundingClientRect();
    chart.width = Math.max(10, Math.round(cr.width * dpr()));
    chart.height = Math.max(10, Math.round(cr.height * dpr()));
    draw();
  }

  function niceStep(span) {
    var raw = span / 6, p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }

  var drawnPaths = 0;
  function draw() {
    if (!frames.length) {
      ctx.clearRect(0, 0, canvas.width, canvas.height);
      ctx.fillStyle = "#777"; ctx.font = (16 * dpr()) + "px sans-serif"; ctx.textAlign = "center";
      ctx.fillText("no frames in this replay", canvas.width / 2, canvas.height / 2);
      report();
      return;
    }
    var f = frames[cur];
    var v = follow.checked || !view ? autoView(f) : view;
    if (follow.checked) view = v;
    var W = canvas.width, H = canvas.height, s = dpr();
    function X(x) { return W / 2 + (x - v.cx) / v.mpp; }
    function Y(y) { return H / 2 - (y - v.cy) / v.mpp; }
    ctx.clearRect(0, 0, W, H);
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, W, H);
    // Grid in km.
    var x0 = v.cx - W / 2 * v.mpp, x1 = v.cx + W / 2 * v.mpp, y0 = v.cy - H / 2 * v.mpp, y1 = v.cy + H / 2 * v.mpp;
    var step = niceStep(Math.max(x1 - x0, y1 - y0));
    var dec = step >= 1000 ? 0 : step >= 100 ? 1 : step >= 10 ? 2 : 3;
    ctx.strokeStyle = "#e6e6e6"; ctx.lineWidth = 1; ctx.setLineDash([]);
    ctx.fillStyle = "#888"; ctx.font = (11 * s) + "px sans-serif";
    ctx.textAlign = "left"; ctx.textBaseline = "top";
    for (var gx = Math.ceil(x0 / step) * step; gx <= x1; gx += step) {
      ctx.beginPath(); ctx.moveTo(X(gx), 0); ctx.lineTo(X(gx), H); ctx.stroke();
      ctx.fillText((gx / 1000).toFixed(dec), X(gx) + 3 * s, 3 * s);
    }
    ctx.textBaseline = "bottom";
    for (var gy = Math.ceil(y0 / step) * step; gy <= y1; gy += step) {
      ctx.beginPath(); ctx.moveTo(0, Y(gy)); ctx.lineTo(W, Y(gy)); ctx.stroke();
      ctx.fillText((gy / 1000).toFixed(dec), 3 * s, Y(gy) - 2 * s);
    }
    drawnPaths = 0;
    function path(pts, closed) {
      if (pts.length < 2) return false;
      ctx.beginPath(); ctx.moveTo(X(pts[0][0]), Y(pts[0][1]));
      for (var i = 1; i < pts.length; i++) ctx.lineTo(X(pts[i][0]), Y(pts[i][1]));
      if (closed) ctx.closePath();
      drawnPaths++;
      return true;
    }
    if (show.uavs) {
      f.uavs.forEach(function (u, k) {
        var c = UAVC[k % UAVC.length];
        var tr = (tracks[k] || []).slice(u.s, u.s + u.n);
        if (u.x !== null && tr.length) tr = tr.concat([[u.x, u.y]]);
        ctx.setLineDash([]); ctx.strokeStyle = c; ctx.globalAlpha = 0.65; ctx.lineWidth = 1.2 * s;
        if (path(tr, false)) ctx.stroke();
        ctx.globalAlpha = 1;
        if (u.x !== null && u.fov > 0) {
          var h = u.fov / 2;
          ctx.fillStyle = c; ctx.globalAlpha = 0.13;
          ctx.fillRect(X(u.x - h), Y(u.y + h), 2 * h / v.mpp, 2 * h / v.mpp);
          ctx.globalAlpha = 0.9; ctx.strokeStyle = c; ctx.lineWidth = 1 * s;
          ctx.strokeRect(X(u.x - h), Y(u.y + h), 2 * h / v.mpp, 2 * h / v.mpp);
          ctx.globalAlpha = 1;
        }
      });
    }
    [LAYERS[0], LAYERS[3], LAYERS[2], LAYERS[1]].forEach(function (L) {
      if (!show[L.key]) return;
      ctx.strokeStyle = L.color; ctx.lineWidth = L.width * s; ctx.lineJoin = "round";
      ctx.setLineDash(L.dash.map(function (d) { return d * s; }));
      if (path(f[L.key], true)) ctx.stroke();
    });
    ctx.setLineDash([]);
    if (show.uavs) {
      f.uavs.forEach(function (u, k) {
        if (u.x === null) return;
        var px = X(u.x), py = Y(u.y), r = 8 * s;
        ctx.beginPath(); ctx.moveTo(px, py - r); ctx.lineTo(px + r * 0.87, py + r * 0.5); ctx.lineTo(px - r * 0.87, py + r * 0.5); ctx.closePath();
        ctx.fillStyle = UAVC[k % UAVC.length]; ctx.fill(); ctx.strokeStyle = "#000"; ctx.lineWidth = 1.2 * s; ctx.stroke();
        ctx.fillStyle = "#000"; ctx.font = "bold " + (11 * s) + "px sans-serif"; ctx.textAlign = "left"; ctx.textBaseline = "middle";
        ctx.fillText(String(k + 1), px + r + 2 * s, py);
      });
    }
    // Scale bar.
    var bar = niceStep(W * v.mpp), bx = W - 20 * s - bar / v.mpp, by = H - 20 * s;
    ctx.strokeStyle = "#333"; ctx.lineWidth = 2 * s;
    ctx.beginPath(); ctx.moveTo(bx, by); ctx.lineTo(bx + bar / v.mpp, by); ctx.stroke();
    ctx.fillStyle = "#333"; ctx.font = (12 * s) + "px sans-serif"; ctx.textAlign = "center"; ctx.textBaseline = "bottom";
    ctx.fillText(bar >= 1000 ? (bar / 1000) + " km" : bar + " m", bx + bar / v.mpp / 2, by - 4 * s);
    // Big time stamp.
    ctx.textAlign = "left"; ctx.textBaseline = "bottom"; ctx.font = "bold " + (20 * s) + "px sans-serif"; ctx.fillStyle = "#222";
    ctx.fillText("t = " + f.t + " min", 14 * s, H - 14 * s);

    document.getElementById("time").textContent = "t = " + f.t + " min  (" + (cur + 1) + "/" + frames.length + ")";
    slider.value = cur;
    sidePanel(f);
    drawChart();
    report();
  }

  function fmt(v) { return v === null || v === undefined ? "–" : v.toFixed(1) + " m"; }
  function sidePanel(f) {
    var rows = '<tr><th>estimate</th><th>&epsilon;<sub>d</sub> now</th><th>mean so far</th></tr>';
    ["sws", "swh", "mwu"].forEach(function (k, i) {
      var L = LAYERS[i + 1], sum = 0, n = 0;
      for (var j = 0; j <= cur; j++) { var e = frames[j].eps[k]; if (e !== null && e !== undefined) { sum += e; n++; } }
      rows += '<tr><td><span class="sw' + (L.dash.length ? ' dash' : '') + '" style="border-color:' + L.color + '"></span> ' + k.toUpperCase() + '</td><td>' + fmt(f.eps[k]) + '</td><td>' + (n ? fmt(sum / n) : "–") + '</td></tr>';
    });
    document.getElementById("eps").innerHTML = rows;
    var ur = '<tr><th>UAV</th><th>z (m)</th><th>FOV side (m)</th></tr>';
    f.uavs.forEach(function (u, k) {
      ur += '<tr><td><span style="color:' + UAVC[k % UAVC.length] + '">&#9650;</span> ' + (k + 1) + '</td><td>' + (u.z === null ? "–" : u.z.toFixed(0)) + '</td><td>' + (u.fov === null ? "–" : u.fov.toFixed(0)) + '</td></tr>';
    });
    if (!f.uavs.length) ur += '<tr><td colspan="3">none airborne</td></tr>';
    document.getElementById("uavtab").innerHTML = ur;
  }

  function drawChart() {
    var W = chart.width, H = chart.height, s = dpr(), pl = 46 * s, pb = 16 * s, pt = 6 * s;
    cctx.clearRect(0, 0, W, H);
    if (frames.length < 2) return;
    var t0 = frames[0].t, t1 = frames[frames.length - 1].t, ymax = 0;
    frames.forEach(function (f) { ["sws", "swh", "mwu"].forEach(function (k) { var e = f.eps[k]; if (e !== null && e !== undefined) ymax = Math.max(ymax, e); }); });
    if (!(ymax > 0)) ymax = 1;
    function cx(t) { return pl + (t - t0) / Math.max(t1 - t0, 1e-9) * (W - pl - 4 * s); }
    function cy(e) { return pt + (1 - e / ymax) * (H - pt - pb); }
    cctx.strokeStyle = "#ccc"; cctx.lineWidth = 1; cctx.strokeRect(pl, pt, W - pl - 4 * s, H - pt - pb);
    cctx.fillStyle = "#666"; cctx.font = (10 * s) + "px sans-serif"; cctx.textAlign = "right"; cctx.textBaseline = "middle";
    cctx.fillText(ymax.toFixed(0) + " m", pl - 3 * s, pt + 4 * s); cctx.fillText("0", pl - 3 * s, H - pb);
    cctx.textAlign = "center"; cctx.textBaseline = "top";
    cctx.fillText(t0 + " min", pl + 12 * s, H - pb + 2 * s); cctx.fillText(t1 + " min", W - 22 * s, H - pb + 2 * s);
    ["mwu", "swh", "sws"].forEach(function (k) {
      var L = LAYERS.filter(function (l) { return l.key === k; })[0], started = false;
      cctx.strokeStyle = L.color; cctx.lineWidth = 1.6 * s; cctx.setLineDash(L.dash.map(function (d) { return d * s / 2; }));
      cctx.beginPath();
      frames.forEach(function (f) {
        var e = f.eps[k];
        if (e === null || e === undefined) { started = false; return; }
        if (!started) { cctx.moveTo(cx(f.t), cy(e)); started = true; } else cctx.lineTo(cx(f.t), cy(e));
      });
      cctx.stroke();
    });
    cctx.setLineDash([]);
    cctx.strokeStyle = "#000"; cctx.lineWidth = 1 * s;
    cctx.beginPath(); cctx.moveTo(cx(frames[cur].t), pt); cctx.lineTo(cx(frames[cur].t), H - pb); cctx.stroke();
  }

  function report() {
    var f = frames[cur];
    document.getElementById("status").textContent = f
      ? "frame " + cur + " t=" + f.t + " truth=" + f.truth.length + " sws=" + f.sws.length + " swh=" + f.swh.length + " mwu=" + f.mwu.length + " uavs=" + f.uavs.length + " paths=" + drawnPaths
      : "frame none paths=0";
    document.body.setAttribute("data-drawn-paths", String(drawnPaths));
    if (document.title.indexOf("replay ready") < 0) document.title = (D.title || "replay") + " \u2014 replay ready";
  }

  function setFrame(i) { cur = Math.max(0, Math.min(frames.length - 1, i)); draw(); }
  function setPlaying(p) {
    playing = p && frames.length > 1;
    playBtn.innerHTML = playing ? "&#10074;&#10074; Pause" : "&#9654; Play";
    if (playing) { if (cur >= frames.length - 1) setFrame(0); lastTs = null; acc = 0; tick(); }
  }
  // Timer-driven (not requestAnimationFrame) so that playback also advances in headless
  // browsers, where the render test checks it.
  function tick() {
    if (!playing) return;
    var ts = performance.now();
    if (lastTs !== null) {
      // Advance by simulated minutes at the chosen rate, whatever the frame spacing.
      acc += (ts - lastTs) / 1000 * Number(document.getElementById("speed").value);
      var moved = false;
      while (cur < frames.length - 1 && acc >= frames[cur + 1].t - frames[cur].t) {
        acc -= Math.max(frames[cur + 1].t - frames[cur].t, 1e-6); cur++; moved = true;
      }
      if (moved) draw();
      if (cur >= frames.length - 1) { setPlaying(false); return; }
    }
    lastTs = ts;
    setTimeout(tick, 33);
  }
  playBtn.addEventListener("click", function () { setPlaying(!playing); });
  slider.addEventListener("input", function () { setPlaying(false); setFrame(Number(slider.value)); });
  follow.addEventListener("change", function () { draw(); });
  document.addEventListener("keydown", function (e) {
    if (e.target && e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === "ArrowRight") { setPlaying(false); setFrame(cur + 1); }
    else if (e.key === "ArrowLeft") { setPlaying(false); setFrame(cur - 1); }
  });
  chart.addEventListener("click", function (e) {
    if (frames.length < 2) return;
    var r = chart.getBoundingClientRect(), s = dpr(), pl = 46 * s;
    var t = frames[0].t + ((e.clientX - r.left) * s - pl) / (chart.width - pl - 4 * s) * (frames[frames.length - 1].t - frames[0].t);
    var best = 0;
    frames.forEach(function (f, i) { if (Math.abs(f.t - t) < Math.abs(frames[best].t - t)) best = i; });
    setPlaying(false); setFrame(best);
  });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    if (!view) return;
    follow.checked = false;
    var r = canvas.getBoundingClientRect(), s = dpr();
    var mx = (e.clientX - r.left) * s, my = (e.clientY - r.top) * s;
    var wx = view.cx + (mx - canvas.width / 2) * view.mpp, wy = view.cy - (my - canvas.height / 2) * view.mpp;
    var k = Math.exp(e.deltaY * 0.0015);
    var mpp = Math.max(0.5 / s, view.mpp * k);
    view = { cx: wx - (mx - canvas.width / 2) * mpp, cy: wy + (my - canvas.height / 2) * mpp, mpp: mpp };
    draw();
  }, { passive: false });
  var drag = null;
  canvas.addEventListener("mousedown", function (e) { if (view) drag = { x: e.clientX, y: e.clientY, cx: view.cx, cy: view.cy }; });
  window.addEventListener("mouseup", function () { drag = null; });
  window.addEventListener("mousemove", function (e) {
    if (!drag) return;
    follow.checked = false;
    var s = dpr();
    view = { cx: drag.cx - (e.clientX - drag.x) * s * view.mpp, cy: drag.cy + (e.clientY - drag.y) * s * view.mpp, mpp: view.mpp };
    draw();
  });
  window.addEventListener("resize", resize);
  resize();
  // "#play" in the URL starts playing at once (used by the render test to check playback).
  if (location.hash === "#play") setPlaying(true);
})();
</script>
</body>
</html>
"##;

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
    fn simplify_keeps_shape_within_tolerance() {
        let ring = regular_polygon(pt(0.0, 0.0), 1000.0, 4000);
        let s = simplify_ring(&ring, 0.25);
        assert!(s.len() < ring.len() / 2, "{}", s.len());
        // Every dropped vertex is within the tolerance of the simplified ring.
        for p in &ring {
            assert!(crate::metrics::nearest_distance(*p, &s) <= 0.25 + 1e-9);
        }
        assert_eq!(simplify_ring(&[pt(0.0, 0.0), pt(f64::NAN, 0.0)], 1.0).len(), 1);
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
