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
  var show = { truth: true, sws: true, swh: true, mwu: true, swe: true, band: true, uavs: true };
  var BAND_COLOR = "#9467bd";
  // runs with an assimilating ensemble carry its P50 (SWE) as a fifth layer
  if (D.has_swe) LAYERS.push({ key: "swe", name: "SWE (assimilating ensemble, P50)", color: "#9467bd", width: 2, dash: [3, 4] });
  var EST = D.has_swe ? ["sws", "swh", "mwu", "swe"] : ["sws", "swh", "mwu"];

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
    var g = { t: f.t, eps: f.eps || {}, cal: f.cal || null, uavs: [] };
    LAYERS.forEach(function (L) { g[L.key] = decode(f[L.key] || []); });
    // a loop of several fires: each layer's fires beyond the first
    g.more = {};
    LAYERS.forEach(function (L) { g.more[L.key] = ((f.more || {})[L.key] || []).map(decode); });
    g.p10 = decode(f.swe_p10 || []); g.p90 = decode(f.swe_p90 || []);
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
  // the members' P10–P90 band: the ground between the front one member in ten burned past (P10,
  // outer, as forecast's burn-probability contours are named) and the one nine in ten burned
  // past (P90, inner): the band the calibration's coverage counts
  if (D.has_band) {
    var bl = document.createElement("label");
    bl.innerHTML = '<input type="checkbox" checked> <span class="sw band" style="background:' + BAND_COLOR + '"></span> SWE P10\u2013P90 band (members)';
    bl.firstChild.addEventListener("change", function (e) { show.band = e.target.checked; draw(); });
    legend.appendChild(bl);
  }
  var ul = document.createElement("label");
  var uavSw = "";
  for (var k = 0; k < nU; k++) uavSw += '<span style="color:' + UAVC[k % UAVC.length] + '">&#9650;</span>';
  ul.innerHTML = '<input type="checkbox" checked> ' + (uavSw || "&#9650;") + ' UAVs, FOV squares, tracks';
  ul.firstChild.addEventListener("change", function (e) { show.uavs = e.target.checked; draw(); });
  legend.appendChild(ul);

  function bounds(f) {
    var b = [Infinity, Infinity, -Infinity, -Infinity];
    function add(x, y) { if (isFinite(x) && isFinite(y)) { b[0] = Math.min(b[0], x); b[1] = Math.min(b[1], y); b[2] = Math.max(b[2], x); b[3] = Math.max(b[3], y); } }
    LAYERS.forEach(function (L) {
      f[L.key].forEach(function (p) { add(p[0], p[1]); });
      f.more[L.key].forEach(function (r) { r.forEach(function (p) { add(p[0], p[1]); }); });
    });
    f.p10.forEach(function (p) { add(p[0], p[1]); });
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
    if (show.band && f.p10.length > 2 && f.p90.length > 2) {
      // both rings in one path, filled even-odd: the band between them
      ctx.beginPath();
      [f.p10, f.p90].forEach(function (r) {
        ctx.moveTo(X(r[0][0]), Y(r[0][1]));
        for (var i = 1; i < r.length; i++) ctx.lineTo(X(r[i][0]), Y(r[i][1]));
        ctx.closePath();
      });
      ctx.fillStyle = BAND_COLOR; ctx.globalAlpha = 0.25; ctx.fill("evenodd"); ctx.globalAlpha = 1;
      drawnPaths++;
    }
    // truth at the bottom, SWS over the other estimates, SWE (when there) on top
    [LAYERS[0], LAYERS[3], LAYERS[2], LAYERS[1]].concat(LAYERS.slice(4)).forEach(function (L) {
      if (!show[L.key]) return;
      ctx.strokeStyle = L.color; ctx.lineWidth = L.width * s; ctx.lineJoin = "round";
      ctx.setLineDash(L.dash.map(function (d) { return d * s; }));
      if (path(f[L.key], true)) ctx.stroke();
      f.more[L.key].forEach(function (r) { if (path(r, true)) ctx.stroke(); });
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
    EST.forEach(function (k, i) {
      var L = LAYERS[i + 1], sum = 0, n = 0;
      for (var j = 0; j <= cur; j++) { var e = frames[j].eps[k]; if (e !== null && e !== undefined) { sum += e; n++; } }
      rows += '<tr><td><span class="sw' + (L.dash.length ? ' dash' : '') + '" style="border-color:' + L.color + '"></span> ' + k.toUpperCase() + '</td><td>' + fmt(f.eps[k]) + '</td><td>' + (n ? fmt(sum / n) : "–") + '</td></tr>';
    });
    document.getElementById("eps").innerHTML = rows;
    // the ensemble's calibration now and over the frames so far
    var cal = document.getElementById("cal");
    if (cal) {
      var c = f.cal, sum = 0, n = 0;
      for (var j = 0; j <= cur; j++) { var x = frames[j].cal; if (x && x.coverage !== null) { sum += x.coverage; n++; } }
      cal.innerHTML = c && c.coverage !== null
        ? "SWE P10\u2013P90 band: holds " + (100 * c.coverage).toFixed(0) + " % of the true perimeter now (" +
          (n ? (100 * sum / n).toFixed(0) + " % on average so far" : "\u2013") + "); members' spread " + fmt(c.spread_m) +
          ", front CRPS " + fmt(c.crps_m) + "."
        : "";
    }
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
    frames.forEach(function (f) { EST.forEach(function (k) { var e = f.eps[k]; if (e !== null && e !== undefined) ymax = Math.max(ymax, e); }); });
    if (!(ymax > 0)) ymax = 1;
    function cx(t) { return pl + (t - t0) / Math.max(t1 - t0, 1e-9) * (W - pl - 4 * s); }
    function cy(e) { return pt + (1 - e / ymax) * (H - pt - pb); }
    cctx.strokeStyle = "#ccc"; cctx.lineWidth = 1; cctx.strokeRect(pl, pt, W - pl - 4 * s, H - pt - pb);
    cctx.fillStyle = "#666"; cctx.font = (10 * s) + "px sans-serif"; cctx.textAlign = "right"; cctx.textBaseline = "middle";
    cctx.fillText(ymax.toFixed(0) + " m", pl - 3 * s, pt + 4 * s); cctx.fillText("0", pl - 3 * s, H - pb);
    cctx.textAlign = "center"; cctx.textBaseline = "top";
    cctx.fillText(t0 + " min", pl + 12 * s, H - pb + 2 * s); cctx.fillText(t1 + " min", W - 22 * s, H - pb + 2 * s);
    EST.slice().reverse().forEach(function (k) {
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
