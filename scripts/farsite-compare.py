#!/usr/bin/env python3
"""Compare firefront's landscape fire with FARSITE's on the same landscapes, ignition, wind and
fuel moistures, perimeter by perimeter at every hour (docs/farsite-comparison.md).

    python3 scripts/farsite-compare.py FARSITE_BIN [--firefront BIN] [--work DIR]
                                       [--cases flat,slope30,demo,crown,crown23,crownslope,barrier,weather,landfire]
                                       [--res default,coarse,...] [--farsite-res 7.5,15]

FARSITE_BIN is a TestFARSITE binary built from FARSITE's public source (github.com/firelab/farsite);
nothing of FARSITE is part of this project. The landscapes are written by firefront's own .lcp
writer (`cargo run --release --example make_lcp -- WORK/lcp`, run by this script unless
WORK/lcp holds them). Needs Python 3 with `shapely`, `pyshp` and `numpy` (e.g. in a venv).

For each case it writes WORK/CASE/: FARSITE's inputs (.input, ignition point shapefile, command
file) and outputs (CASE_Perimeters.shp, CASE_Timings.txt, grids), firefront's outputs per
resolution (ff-RES/), and prints and writes WORK/results.json: per hour the area of each
perimeter, Sørensen and Jaccard of the burned areas, the mean (symmetric) and maximum
(Hausdorff) distance between the perimeters; on the flat case also FARSITE and firefront
against the analytic ellipse (head ROS, back ROS and L/W from `firefront behave --json`).
Timings: FARSITE's own simulation time (its _Timings.txt) and whole process, firefront's
`simulation_s` (summary.json) and whole process, both pinned to one core (taskset -c 0).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import shapefile  # pyshp
import shapely
from shapely.geometry import MultiPolygon, Polygon, Point
from shapely.ops import unary_union

MPH = 0.44704  # m/s per mph

# Common inputs of every case: moistures (%), 20-ft wind, weather that keeps FARSITE's
# conditioned dead moistures near the given ones (its moisture conditioning cannot be turned off).
MOIST = (6, 7, 8, 60, 90)
WIND_MPH = 10.0
TEMP_F = 80
RH_PCT = 13  # 80 °F, 13 %, overcast: FARSITE's conditioned 1-h moisture stays at 6.0-6.1 % (scanned)
CLOUD_PCT = 100
FARSITE_RES = (30.0, 60.0)  # FARSITE_DISTANCE_RES, FARSITE_PERIMETER_RES (m)
FARSITE_CROWN_METHOD = "ScottReinhardt"  # or Finney (FARSITE's own default calculation)
REPEAT = 3  # timing runs per program and case; the minimum is reported

CASES = {
    # name: lcp, ignition offset from the landscape's SW corner (m), wind from (deg), minutes;
    # optional: wind_mph (20-ft, default WIND_MPH), weather [(t_min, wind_mph, wind_from_deg), ...]
    # (periods from t_min on, t = 0 first; overrides wind_mph and wind_from), barrier [[(dx, dy), ...]]
    # (polylines as offsets from the SW corner, m: a FARSITE vector barrier and firefront's
    # --barriers, both from one shapefile)
    "flat": dict(lcp="flat.lcp", ign=(3000.0, 4500.0), wind_from=270.0, minutes=300, fuel="GR2", slope=0, aspect=0),
    "slope30": dict(lcp="slope30.lcp", ign=(4500.0, 2500.0), wind_from=225.0, minutes=300, fuel="GR2", slope=30, aspect=180),
    "demo": dict(lcp="demo.lcp", ign=(2400.0, 2400.0), wind_from=270.0, minutes=300, fuel=None),
    # an active crown fire: TU5 under a canopy with 2-m crown bases, 20-mph wind
    "crown": dict(lcp="crown.lcp", ign=(1500.0, 4500.0), wind_from=270.0, wind_mph=20.0, minutes=240, fuel=None),
    # the same with 2.3-m crown bases: the flanks clearly below the rate that lights the crowns
    "crown23": dict(lcp="crown23.lcp", ign=(1500.0, 4500.0), wind_from=270.0, wind_mph=20.0, minutes=240, fuel=None),
    # the crown case's stand on a 30 % slope facing south, the wind from the south: up the slope
    "crownslope": dict(lcp="crownslope.lcp", ign=(4500.0, 1500.0), wind_from=180.0, wind_mph=20.0, minutes=240,
                       fuel=None),
    # the crown stand with a sparse canopy (0.05 kg/m³): the crowns light, no crown fire can be
    # active (3/CBD = 60 m/min against a crown rate of 19): a passive crown fire
    "crownsparse": dict(lcp="crownsparse.lcp", ign=(1500.0, 4500.0), wind_from=270.0, wind_mph=20.0, minutes=240,
                        fuel=None),
    # a road across the head of the flat case's fire, 1.2 km long, 1.2 km downwind of the
    # ignition: the head stops there at 2 h, the flanks round its ends and burn in behind it
    "barrier": dict(lcp="flat.lcp", ign=(3000.0, 4500.0), wind_from=270.0, minutes=300, fuel=None,
                    barrier=[[(4200.0, 3900.0), (4200.0, 5100.0)]]),
    # a real landscape: the LANDFIRE clip of the tests (48 x 48 cells of 30 m in Vermont, a
    # TL6/SH3/GR2 mosaic under canopy, slopes to 47 %), as GDAL's LCP driver wrote it
    "landfire": dict(lcp="tests/fixtures/landfire/LF_clip_gdal.lcp", fixture=True, ign=(720.0, 720.0), wind_from=225.0,
                     wind_mph=15.0, minutes=300, fuel=None),
    # the whole LANDFIRE landscape the clip comes from (549 x 613 cells in Vermont, 28 fuel models
    # under canopy, hills to 1100 m), written as an .lcp by `cargo run --release --example to_lcp --
    # DIR WORK/lcp/landfire_full.lcp` from pyretechnics' test/data/landfire_inputs layers
    "landfirefull": dict(lcp="landfire_full.lcp", ign=(14235.0, 6225.0), wind_from=225.0, wind_mph=20.0, minutes=240,
                         fuel=None),
    # hourly wind turns and speed changes (a front passing), on the flat GR2 landscape
    "weather": dict(lcp="flat.lcp", ign=(3000.0, 3000.0), wind_from=270.0, minutes=300, fuel=None,
                    weather=[(0, 10.0, 270.0), (60, 14.0, 250.0), (120, 18.0, 225.0), (180, 12.0, 300.0), (240, 8.0, 330.0)]),
}

# firefront resolutions: name -> extra flags
RES = {
    "default": [],
    "fine": ["--distance-resolution-m", "15", "--omega-m", "15", "--max-spacing-m", "30", "--dt-s", "30"],
    # the coarse ones keep the default longest step (600 s): the distance resolution sets
    # their steps, as FARSITE's (a shorter cap only adds steps)
    "coarse": ["--distance-resolution-m", "60", "--omega-m", "60", "--max-spacing-m", "120"],
    "coarser": ["--distance-resolution-m", "90", "--omega-m", "90", "--max-spacing-m", "180"],
    # long steps, fine spacing: four cells a step, Ω one cell, at most three cells between
    # vertices. On the whole LANDFIRE landscape the spacing, not the step, sets how closely the
    # perimeters agree (docs/farsite-comparison.md, 24 Dec 2026)
    "long-steps": ["--distance-resolution-m", "120", "--omega-m", "30", "--max-spacing-m", "90"],
}


def schedule(case):
    """[(t_min, wind_mph, wind_from_deg), ...]: the case's wind periods (one when constant)."""
    return case.get("weather") or [(0, case.get("wind_mph", WIND_MPH), case["wind_from"])]


def wind_at(sched, t_min):
    return [w for w in sched if w[0] <= t_min][-1]


def lcp_header(path):
    """(ncols, nrows, west, south, east, north, cell) of a FARSITE .lcp (little-endian header:
    3 i32, 4 f64 of the low/high bounds, 10 themes of 103 i32, then the grid size, the bounds,
    the grid units and the resolution)."""
    import struct
    b = Path(path).read_bytes()[:7316]
    off = 12 + 32 + 10 * 103 * 4
    ncols, nrows = struct.unpack_from("<ii", b, off)
    east, west, north, south = struct.unpack_from("<dddd", b, off + 8)
    xres = struct.unpack_from("<d", b, off + 44)[0]
    return ncols, nrows, west, south, east, north, xres


def lcp_elevation_mid_ft(path):
    """Middle of the landscape's elevation range, feet (the RAWS elevation given to FARSITE, so
    its lapse-rate adjustment of temperature and humidity is zero there)."""
    import struct
    b = Path(path).read_bytes()[:7316]
    lo, hi = struct.unpack_from("<ii", b, 44)
    eunits = struct.unpack_from("<h", b, 12 + 32 + 10 * 103 * 4 + 8 + 32 + 4 + 16)[0]
    mid = 0.5 * (lo + hi)
    return mid if eunits == 1 else mid / 0.3048


def run_timed(cmd, cwd=None, stdin=None, env=None):
    """Run cmd; (completed process, wall s, CPU s of the child: user + system)."""
    import resource
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, stdin=stdin, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return p, wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


# ---------------------------------------------------------------- FARSITE inputs and run
def write_point_shapefile(base, x, y):
    for ext in (".shp", ".shx", ".dbf"):
        Path(str(base) + ext).unlink(missing_ok=True)
    w = shapefile.Writer(str(base), shapeType=shapefile.POINT)
    w.field("ID", "N")
    w.point(x, y)
    w.record(1)
    w.close()


def write_line_shapefile(base, lines):
    for ext in (".shp", ".shx", ".dbf"):
        Path(str(base) + ext).unlink(missing_ok=True)
    w = shapefile.Writer(str(base), shapeType=shapefile.POLYLINE)
    w.field("ID", "N")
    for i, line in enumerate(lines):
        w.line([[list(p) for p in line]])
        w.record(i + 1)
    w.close()


def farsite_input(path, minutes, sched, raws_elev_ft):
    hours = int(math.ceil(minutes / 60.0))
    start_h = 8
    # FARSITE runs one time step past FARSITE_END_TIME (its loop is `while SIMTIME <= end`): end one
    # step early so its last perimeter is at `minutes` and its timing covers the same fire
    end_min = start_h * 60 + minutes - 60
    rows = []
    if any(t % 60 for t, _, _ in sched):
        sys.exit("wind periods must start on whole hours (FARSITE's RAWS rows are hourly here)")
    for h in range(0, hours + 3):
        hh = start_h + h
        _, mph, wfrom = wind_at(sched, 60 * h)
        rows.append(f"2020 6 {1 + hh // 24} {(hh % 24) * 100:04d} {TEMP_F} {RH_PCT} 0.00 {mph:g} {wfrom:g} {CLOUD_PCT}")
    text = f"""FARSITE INPUTS FILE VERSION 1.0
FARSITE_START_TIME: 06 01 {start_h * 100:04d}
FARSITE_END_TIME: 06 {1 + end_min // 1440:02d} {(end_min % 1440) // 60 * 100 + end_min % 60:04d}
FARSITE_TIMESTEP: 60
FARSITE_DISTANCE_RES: {FARSITE_RES[0]:.1f}
FARSITE_PERIMETER_RES: {FARSITE_RES[1]:.1f}
FARSITE_MIN_IGNITION_VERTEX_DISTANCE: 0.5
FARSITE_SPOT_GRID_RESOLUTION: 30.0
FARSITE_SPOT_PROBABILITY: 0.0
FARSITE_SPOT_IGNITION_DELAY: 0
FARSITE_MINIMUM_SPOT_DISTANCE: 30
FARSITE_ACCELERATION_ON: 0
FARSITE_FILL_BARRIERS: 1
SPOTTING_SEED: 1

FUEL_MOISTURES_DATA: 1
0 {' '.join(str(m) for m in MOIST)}

RAWS_ELEVATION: {raws_elev_ft:.0f}
RAWS_UNITS: English
RAWS: {len(rows)}
""" + "\n".join(rows) + f"""

FOLIAR_MOISTURE_CONTENT: 100
CROWN_FIRE_METHOD: {FARSITE_CROWN_METHOD}
NUMBER_PROCESSORS: 1
"""
    Path(path).write_text(text)


def run_farsite(binary, case_dir, name, lcp, ign_xy, minutes, sched, out_type, raws_elev_ft=0.0, barrier=None):
    case_dir.mkdir(parents=True, exist_ok=True)
    inp = case_dir / f"{name}.input"
    farsite_input(inp, minutes, sched, raws_elev_ft)
    ign = case_dir / f"{name}_ignition"
    write_point_shapefile(ign, *ign_xy)
    outbase = case_dir / f"{name}"
    cmd = case_dir / f"{name}_cmd.txt"
    bar = f"{Path(barrier).resolve()}" if barrier else "0"
    cmd.write_text(f"{Path(lcp).resolve()} {inp.resolve()} {ign.resolve()}.shp {bar} {outbase.resolve()} {out_type}\n")
    best = None
    for _ in range(REPEAT):
        p, wall, cpu = run_timed(["taskset", "-c", "0", str(binary), str(cmd.resolve())], stdin=subprocess.DEVNULL)
        timings = Path(f"{outbase}_Timings.txt").read_text() if Path(f"{outbase}_Timings.txt").exists() else ""
        m = re.search(r"Total Farsite Run Time:\s*([0-9.]+)", timings)
        sim = float(m.group(1)) if m else float("nan")
        best = (min(best[0], wall), min(best[1], cpu), min(best[2], sim)) if best else (wall, cpu, sim)
    wall, cpu, sim_s = best
    (case_dir / f"{name}_farsite.log").write_text(p.stdout + p.stderr)
    if p.returncode != 0 or not Path(f"{outbase}_Perimeters.shp").exists():
        sys.exit(f"FARSITE failed on {name}: rc {p.returncode}\n{p.stdout[-3000:]}\n{p.stderr[-2000:]}")
    return outbase, sim_s, wall, cpu


def farsite_perimeters(outbase):
    """{elapsed minutes: MultiPolygon} of FARSITE's expanding-fire perimeters (holes are not
    written by FARSITE: its enclave fires are skipped in _Perimeters.shp)."""
    r = shapefile.Reader(f"{outbase}_Perimeters.shp")
    fields = [f[0] for f in r.fields[1:]]
    k = [f[:10] for f in fields].index("Elapsed_Mi")
    by_t = {}
    for sr in r.iterShapeRecords():
        t = round(float(sr.record[k]), 3)
        pts = sr.shape.points
        if len(pts) < 3:
            continue
        poly = Polygon(pts).buffer(0)
        by_t.setdefault(t, []).append(poly)
    return {t: unary_union(ps) for t, ps in sorted(by_t.items())}


# ---------------------------------------------------------------- firefront run
def run_firefront(ff, case_dir, lcp, ign_xy, minutes, sched, res_name, res_flags, barrier=None):
    out = case_dir / f"ff-{res_name}"
    mf = ",".join(str(m) for m in MOIST)
    if len(sched) > 1:
        wx = case_dir / "weather.csv"
        wx.write_text("t_min,wind_20ft_m_per_s,wind_from_deg\n" + "".join(f"{t:g},{mph * MPH:.6f},{wf:g}\n" for t, mph, wf in sched))
        wind = ["--weather", str(wx)]
    else:
        wind = ["--wind-20ft-m-s", f"{sched[0][1] * MPH:.6f}", "--wind-from-deg", f"{sched[0][2]:g}"]
    cmd = (["taskset", "-c", "0", str(ff), "spread", "--landscape", str(lcp)] + wind +
           ["--fuel-moisture", mf, "--ignition-x-m", f"{ign_xy[0]:.3f}",
            "--ignition-y-m", f"{ign_xy[1]:.3f}", "--minutes", f"{minutes:g}", "--snapshot-every-min", "60",
            "--out", str(out)] + (["--barriers", str(barrier)] if barrier else []) + res_flags)
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    best = None
    for _ in range(REPEAT):
        p, wall, cpu = run_timed(cmd, env=env)
        if p.returncode != 0:
            break
        sim = json.loads((out / "summary.json").read_text())["simulation_s"]
        best = (min(best[0], wall), min(best[1], cpu), min(best[2], sim)) if best else (wall, cpu, sim)
    (case_dir / f"ff-{res_name}.log").write_text(" ".join(cmd) + "\n" + p.stdout + p.stderr)
    if p.returncode != 0:
        sys.exit(f"firefront failed on {case_dir.name}/{res_name}: {p.stderr[-2000:]}")
    summary = json.loads((out / "summary.json").read_text())
    summary["simulation_s"] = best[2]
    return out, summary, best[0], best[1], " ".join(cmd[3:])


def firefront_perimeters(out, holes=True):
    rings = {}
    with open(out / "perimeters.csv") as f:
        head = f.readline().strip().split(",")
        it, ip, ir, ix, iy = (head.index(c) for c in ("t_min", "polygon", "ring", "x_m", "y_m"))
        for line in f:
            c = line.rstrip("\n").split(",")
            key = (round(float(c[it]), 3), int(c[ip]), int(c[ir]))
            rings.setdefault(key, []).append((float(c[ix]), float(c[iy])))
    by_t = {}
    for (t, p, r), pts in rings.items():
        by_t.setdefault(t, {}).setdefault(p, {})[r] = pts
    res = {}
    for t, polys in sorted(by_t.items()):
        ps = []
        for p, rr in polys.items():
            shell = rr[0]
            hs = [rr[k] for k in sorted(rr) if k != 0] if holes else []
            ps.append(Polygon(shell, hs).buffer(0))
        res[t] = unary_union(ps)
    return res


# ---------------------------------------------------------------- metrics
def boundary_points(g, step=5.0):
    pts = []
    for line in (g.boundary.geoms if hasattr(g.boundary, "geoms") else [g.boundary]):
        n = max(int(line.length / step), 8)
        d = np.linspace(0, line.length, n, endpoint=False)
        pts.append(shapely.line_interpolate_point(line, d))
    return np.concatenate(pts)


def compare(a, b):
    """Metrics of perimeter b against reference a."""
    inter = a.intersection(b).area
    union = a.union(b).area
    sa, sb = a.area, b.area
    pa, pb = boundary_points(a), boundary_points(b)
    da = shapely.distance(pa, b.boundary)  # reference boundary to b
    db = shapely.distance(pb, a.boundary)
    return dict(
        area_ref_m2=sa, area_m2=sb, area_ratio=sb / sa if sa else float("nan"),
        sorensen=2 * inter / (sa + sb), jaccard=inter / union,
        mean_dist_m=float((da.sum() + db.sum()) / (len(da) + len(db))), max_dist_m=float(max(da.max(), db.max())),
        # where b sits relative to a: centroid shift
        centroid_dx_m=b.centroid.x - a.centroid.x, centroid_dy_m=b.centroid.y - a.centroid.y,
    )


def extent(g, ign, deg_to):
    """Run of the perimeter from the ignition along the direction deg_to (clockwise from north),
    and back, and the widest extent across it."""
    th = math.radians(deg_to)
    ux, uy = math.sin(th), math.cos(th)
    xy = np.array(g.convex_hull.exterior.coords)
    s = (xy[:, 0] - ign[0]) * ux + (xy[:, 1] - ign[1]) * uy
    c = -(xy[:, 0] - ign[0]) * uy + (xy[:, 1] - ign[1]) * ux
    return float(s.max()), float(-s.min()), float(c.max() - c.min())


def ellipse(ign, deg_to, head_m, back_m, lw, slope_pct=0.0, aspect_deg=0.0, n=720):
    """The analytic fire at time t: the ellipse of head run head_m, back run back_m and
    length-to-breadth lw, on the slope plane, projected to the map (as firefront's oracle in
    tests/landscape_spread.rs: the map azimuth deg_to stretched onto the surface by 1/cos φ along
    the upslope direction, the ellipse traced on the surface, each point brought down by cos φ)."""
    length = head_m + back_m
    b_half, a_half = length / 2.0, length / (2.0 * lw)
    c_off = b_half - back_m
    phi = math.atan(slope_pct / 100.0)
    ua = math.radians(aspect_deg + 180.0)
    up = np.array([math.sin(ua), math.cos(ua)])

    def stretch(v, k):
        return v + (k - 1.0) * (v @ up)[..., None] * up

    th = math.radians(deg_to)
    w = stretch(np.array([math.sin(th), math.cos(th)]), 1.0 / math.cos(phi))
    w = w / np.linalg.norm(w)
    wp = np.array([w[1], -w[0]])
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    surf = (c_off + b_half * np.cos(t))[:, None] * w + (a_half * np.sin(t))[:, None] * wp
    xy = stretch(surf, math.cos(phi))
    return Polygon(np.c_[ign[0] + xy[:, 0], ign[1] + xy[:, 1]])


def behave(ff, fuel, wind_from, slope, aspect):
    mf = ",".join(str(m) for m in MOIST)
    p = subprocess.run([str(ff), "behave", "--fuel-model", fuel, "--fuel-moisture", mf, "--wind-20ft-m-s",
                        f"{WIND_MPH * MPH:.6f}", "--wind-from-deg", f"{wind_from:g}", "--slope-pct", str(slope),
                        "--aspect-deg", str(aspect), "--json"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"behave failed: {p.stderr}")
    return json.loads(p.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("farsite", help="path to FARSITE's TestFARSITE binary")
    ap.add_argument("--firefront", default=None, help="firefront binary (default: $CARGO_TARGET_DIR or target /release/firefront)")
    ap.add_argument("--work", default="out/farsite-compare")
    ap.add_argument("--cases", default="flat,slope30,demo,crown,crown23,crownslope,barrier,weather,landfire")
    ap.add_argument("--res", default="default,coarse,coarser,fine")
    ap.add_argument("--farsite-out-type", default="1", help="FARSITE outputs type (0 both, 1 ASCII grids, 4 ASCII + hourly 1h/10h moisture maps)")
    ap.add_argument("--skip-farsite", action="store_true", help="reuse FARSITE outputs already in WORK")
    ap.add_argument("--farsite-res", default="30,60", help="FARSITE_DISTANCE_RES,FARSITE_PERIMETER_RES in m (default 30,60)")
    ap.add_argument("--repeat", type=int, default=3, help="timing runs per program and case (the minimum is kept)")
    ap.add_argument("--farsite-crown-method", default="ScottReinhardt", choices=["ScottReinhardt", "Finney"],
                    help="FARSITE's CROWN_FIRE_METHOD (default ScottReinhardt)")
    ap.add_argument("--ff-flags", default="", help="more flags for every firefront run (e.g. '--crown-method finney')")
    ap.add_argument("--extra-res", action="append", default=[], metavar="NAME=FLAGS",
                    help="one more firefront resolution for --res (e.g. 'dr60=--distance-resolution-m 60'); repeatable")
    ap.add_argument("--ff-tag", default="", help="suffix of firefront's output directories (ff-RES-TAG), to keep runs apart")
    a = ap.parse_args()
    for spec in a.extra_res:
        name, _, flags = spec.partition("=")
        if not name or not flags:
            sys.exit(f"--extra-res: expected NAME=FLAGS, got {spec!r}")
        RES[name] = flags.split()
    global REPEAT, FARSITE_RES, FARSITE_CROWN_METHOD
    REPEAT = a.repeat
    FARSITE_CROWN_METHOD = a.farsite_crown_method
    FARSITE_RES = tuple(float(v) for v in a.farsite_res.split(","))
    root = Path(__file__).resolve().parent.parent
    ff = Path(a.firefront) if a.firefront else Path(os.environ.get("CARGO_TARGET_DIR", root / "target")) / "release" / "firefront"
    work = Path(a.work)
    lcpdir = work / "lcp"
    def lcp_of(case):
        return root / case["lcp"] if case.get("fixture") else lcpdir / case["lcp"]

    if not all(lcp_of(CASES[c]).exists() for c in a.cases.split(",")):
        subprocess.run(["cargo", "run", "--release", "--example", "make_lcp", "--", str(lcpdir)], cwd=root, check=True)
    results = {}
    for name in a.cases.split(","):
        case = CASES[name]
        lcp = lcp_of(case)
        ncols, nrows, west, south, east, north, cell = lcp_header(lcp)
        ign = (west + case["ign"][0], south + case["ign"][1])
        cdir = work / name
        minutes, wf = case["minutes"], case["wind_from"]
        sched = schedule(case)
        r = dict(ignition=ign, minutes=minutes, wind_from_deg=wf, wind_periods=sched, grid=[ncols, nrows, cell])
        barrier = None
        if case.get("barrier"):
            cdir.mkdir(parents=True, exist_ok=True)
            barrier = cdir / f"{name}_barrier.shp"
            write_line_shapefile(cdir / f"{name}_barrier", [[(west + dx, south + dy) for dx, dy in line] for line in case["barrier"]])
            r["barrier"] = case["barrier"]
        if a.skip_farsite:
            outbase, fs_sim, fs_wall, fs_cpu = cdir / name, None, None, None
            if (cdir / "timing.json").exists():
                tj = json.loads((cdir / "timing.json").read_text())
                fs_sim, fs_wall, fs_cpu = tj["sim_s"], tj["wall_s"], tj["cpu_s"]
        else:
            outbase, fs_sim, fs_wall, fs_cpu = run_farsite(a.farsite, cdir, name, lcp, ign, minutes, sched, a.farsite_out_type,
                                                             lcp_elevation_mid_ft(lcp), barrier)
            (cdir / "timing.json").write_text(json.dumps(dict(sim_s=fs_sim, wall_s=fs_wall, cpu_s=fs_cpu)))
        r["farsite"] = dict(simulation_s=fs_sim, process_s=fs_wall, process_cpu_s=fs_cpu)
        fs = farsite_perimeters(outbase)
        r["farsite_times"] = list(fs.keys())
        hours = [60.0 * h for h in range(1, int(minutes // 60) + 1)]
        fsh = {t: fs[min(fs, key=lambda k: abs(k - t))] for t in hours if min(abs(k - t) for k in fs) < 1.0}
        print(f"== {name}: FARSITE {len(fs)} perimeters at {list(fs.keys())[:8]}..., sim {fs_sim} s, process {fs_wall:.3f} s wall, {fs_cpu:.3f} s CPU")
        if case.get("fuel"):
            bh = behave(ff, case["fuel"], wf, case["slope"], case["aspect"])
            deg_to = bh["direction_max_spread_deg"]
            r["behave"] = {k: bh[k] for k in ("ros_head_m_per_min", "ros_back_m_per_min", "ros_flank_m_per_min",
                                               "length_to_breadth", "direction_max_spread_deg") if k in bh}
            r["ellipse_vs_farsite"] = {}
            for t, g in fsh.items():
                e = ellipse(ign, deg_to, bh["ros_head_m_per_min"] * t, bh["ros_back_m_per_min"] * t, bh["length_to_breadth"],
                            case["slope"], case["aspect"])
                m = compare(e, g)
                h, bk, w = extent(g, ign, deg_to)
                m.update(head_m=h, back_m=bk, width_m=w, ellipse_head_m=bh["ros_head_m_per_min"] * t)
                r["ellipse_vs_farsite"][t] = m
                print(f"  ellipse vs FARSITE t={t:5.0f}: S={m['sorensen']:.4f} J={m['jaccard']:.4f} area ratio {m['area_ratio']:.4f} "
                      f"mean {m['mean_dist_m']:.1f} m max {m['max_dist_m']:.1f} m head {h:.0f}/{m['ellipse_head_m']:.0f} m")
        r["firefront"] = {}
        for rn in a.res.split(","):
            run_name = f"{rn}-{a.ff_tag}" if a.ff_tag else rn
            out, summ, wall, cpu, cmdline = run_firefront(ff, cdir, lcp, ign, minutes, sched, run_name,
                                                          RES[rn] + a.ff_flags.split(), barrier)
            ffp = firefront_perimeters(out, holes=True)
            ffo = firefront_perimeters(out, holes=False)
            rr = dict(simulation_s=summ["simulation_s"], rasters_s=summ.get("rasters_s"), process_s=wall, process_cpu_s=cpu,
                      steps=summ["steps"], vertices=summ["vertices"], command=cmdline, hours={})
            for t, g in fsh.items():
                k = min(ffo, key=lambda x: abs(x - t))
                m = compare(g, ffo[k])  # FARSITE's outer rings vs firefront's outer rings
                m["area_with_holes_m2"] = ffp[k].area
                if case.get("fuel"):
                    h, bk, w = extent(ffo[k], ign, r["behave"]["direction_max_spread_deg"])
                    m.update(head_m=h, back_m=bk, width_m=w)
                    e = ellipse(ign, r["behave"]["direction_max_spread_deg"], r["behave"]["ros_head_m_per_min"] * t,
                                r["behave"]["ros_back_m_per_min"] * t, r["behave"]["length_to_breadth"], case["slope"], case["aspect"])
                    me = compare(e, ffo[k])
                    m["vs_ellipse"] = {x: me[x] for x in ("sorensen", "jaccard", "mean_dist_m", "max_dist_m", "area_ratio")}
                rr["hours"][t] = m
                print(f"  firefront[{rn}] vs FARSITE t={t:5.0f}: S={m['sorensen']:.4f} J={m['jaccard']:.4f} area ratio {m['area_ratio']:.4f} "
                      f"mean {m['mean_dist_m']:.1f} m max {m['max_dist_m']:.1f} m  centroid shift ({m['centroid_dx_m']:.0f},{m['centroid_dy_m']:.0f}) m"
                      + (f"  [vs ellipse S={m['vs_ellipse']['sorensen']:.4f}]" if "vs_ellipse" in m else ""))
            print(f"  firefront[{rn}]: simulation {summ['simulation_s']:.4f} s, process {wall:.3f} s wall, {cpu:.3f} s CPU, {summ['steps']} steps")
            r["firefront"][run_name] = rr
        results[name] = r
    (work / "results.json").write_text(json.dumps(results, indent=1, default=float))
    (work / "tables.md").write_text(markdown(results))
    print(f"wrote {work / 'results.json'} and {work / 'tables.md'}")


def markdown(results):
    """The per-case, per-hour tables of docs/farsite-comparison.md."""
    out = []
    for name, r in results.items():
        out.append(f"\n#### {name}\n")
        out.append("| h | vs | S | J | area ratio | mean dist m | max dist m | head / back / width m |")
        out.append("|---|---|---|---|---|---|---|---|")
        for t in sorted({float(k) for k in next(iter(r["firefront"].values()))["hours"]}):
            e = r.get("ellipse_vs_farsite", {}).get(t) or r.get("ellipse_vs_farsite", {}).get(str(t))
            if e:
                out.append(f"| {t / 60:.0f} | FARSITE vs ellipse | {e['sorensen']:.4f} | {e['jaccard']:.4f} | {e['area_ratio']:.4f} | "
                           f"{e['mean_dist_m']:.1f} | {e['max_dist_m']:.1f} | {e['head_m']:.0f} / {e['back_m']:.0f} / {e['width_m']:.0f} "
                           f"(ellipse head {e['ellipse_head_m']:.0f}) |")
            for rn, rr in r["firefront"].items():
                m = rr["hours"].get(t) or rr["hours"].get(str(t))
                ext = f"{m['head_m']:.0f} / {m['back_m']:.0f} / {m['width_m']:.0f}" if "head_m" in m else ""
                ve = f" (vs ellipse S {m['vs_ellipse']['sorensen']:.4f})" if "vs_ellipse" in m else ""
                out.append(f"| {t / 60:.0f} | firefront {rn} vs FARSITE{ve} | {m['sorensen']:.4f} | {m['jaccard']:.4f} | {m['area_ratio']:.4f} | "
                           f"{m['mean_dist_m']:.1f} | {m['max_dist_m']:.1f} | {ext} |")
        out.append("\n| program | simulation s | process s (wall) | process s (CPU) | steps | vertices at the end |")
        out.append("|---|---|---|---|---|---|")
        f = r["farsite"]
        out.append(f"| FARSITE | {f['simulation_s']:.3f} | {f['process_s']:.3f} | {f['process_cpu_s']:.3f} | | |")
        for rn, rr in r["firefront"].items():
            ratio = f["simulation_s"] / rr["simulation_s"] if rr["simulation_s"] else float("nan")
            out.append(f"| firefront {rn} ({ratio:.0f}× FARSITE's simulation) | {rr['simulation_s']:.4f} | {rr['process_s']:.3f} | "
                       f"{rr['process_cpu_s']:.3f} | {rr['steps']} | {rr['vertices']} |")
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()
