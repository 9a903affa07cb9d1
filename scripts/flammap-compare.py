#!/usr/bin/env python3
"""Compare `firefront behave --landscape` with FlamMap's basic fire behaviour run on the LANDFIRE
landscape of pyretechnics' test data, cell by cell (docs/flammap-comparison.md).

    python3 scripts/flammap-compare.py PYRETECHNICS_DIR [--firefront BIN] [--work DIR]

PYRETECHNICS_DIR is a checkout of github.com/pyregence/pyretechnics (its `test/data/` holds the
LANDFIRE layers and FlamMap's outputs; nothing of it goes into this project). The script gathers
the eight layers into WORK/layers, writes WORK/layers-deg with the slope rounded to whole degrees
(as FlamMap's landscape held it), runs firefront with FlamMap's inputs (zero wind, moistures
6/8/10/75/60 %, foliar moisture 120 %) on both, with the `finney` and `scott-reinhardt` crown
methods, and prints per fire type how many cells agree within 1 %, the median and the worst
relative error of the rate of spread, horizontal rate, fireline intensity and flame length, the
fire type confusion and the direction error; WORK/results.json holds the same. Needs numpy and
tifffile.
"""
import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import tifffile

LAYERS = ["LC20_Elev_220", "LC20_SlpP_220", "LC20_Asp_220", "LC22_F40_230", "LC22_CC_230", "LC22_CH_230",
          "LC22_CBH_230", "LC22_CBD_230"]
M_MIN_PER_CH_H = 20.1168 / 60.0
KW_M_PER_BTU_FT_S = 3.46165
M_PER_FT = 0.3048


def gather(pyre: Path, dest: Path):
    dest.mkdir(parents=True, exist_ok=True)
    for name in LAYERS:
        found = sorted((pyre / "test/data/landfire_inputs").glob(f"*/{name}.tif"))
        if not found:
            sys.exit(f"{pyre}: no landfire_inputs/*/{name}.tif")
        shutil.copy(found[0], dest / f"{name}.tif")


def whole_degrees(src: Path, dest: Path):
    """A copy of the landscape whose slope is rounded to whole degrees (kept in percent, GeoTIFF
    tags copied)."""
    dest.mkdir(parents=True, exist_ok=True)
    for name in LAYERS:
        shutil.copy(src / f"{name}.tif", dest / f"{name}.tif")
    with tifffile.TiffFile(src / "LC20_SlpP_220.tif") as t:
        page = t.pages[0]
        pct = page.asarray().astype(np.float64)
        tags = []
        for code, dtype in ((33550, "d"), (33922, "d"), (34735, "H"), (34736, "d")):
            if code in page.tags:
                v = np.asarray(page.tags[code].value).ravel().tolist()
                tags.append((code, dtype, len(v), tuple(v), True))
        for code in (34737, 42113):
            if code in page.tags:
                tags.append((code, "s", 0, page.tags[code].value, True))
    valid = pct != 32767
    deg = np.round(np.degrees(np.arctan(pct / 100.0)))
    out = np.where(valid, np.tan(np.radians(deg)) * 100.0, 32767).astype(np.float32)
    tifffile.imwrite(dest / "LC20_SlpP_220.tif", out, extratags=tags)


def run(firefront: str, layers: Path, method: str, out: Path):
    cmd = [firefront, "behave", "--landscape", str(layers), "--fuel-moisture", "6,8,10,75,60", "--wind-20ft-m-s", "0",
           "--foliar-moisture-pct", "120", "--crown-method", method, "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)


def compare(ff: Path, fm: Path):
    read_fm = lambda n: tifffile.imread(fm / f"{n}.tif").astype(np.float64)
    read_ff = lambda n: tifffile.imread(ff / f"{n}.tif").astype(np.float64)
    ftype = read_fm("fire_type")
    want = {
        "rate_of_spread": read_fm("ROS_ch_hr") * M_MIN_PER_CH_H,
        "horizontal_rate": read_fm("horizontal_movement_rate_ft_min") * M_PER_FT,
        "fireline_intensity": read_fm("FLI_BTU_ft-s") * KW_M_PER_BTU_FT_S,
        "flame_length": read_fm("FL_ft") * M_PER_FT,
    }
    got = {
        "rate_of_spread": read_ff("rate_of_spread_m_per_min"),
        "horizontal_rate": read_ff("horizontal_rate_of_spread_m_per_min"),
        "fireline_intensity": read_ff("fireline_intensity_kw_per_m"),
        "flame_length": read_ff("flame_length_m"),
    }
    act = read_ff("crown_fire_activity")
    res = {"confusion": {str(t): [int(((ftype == t) & (act == u)).sum()) for u in range(4)] for t in range(4)}}
    for t, label in ((1, "surface"), (2, "passive"), (3, "active")):
        m = (ftype == t) & (act == t)
        res[label] = {}
        for k in want:
            mm = m & (want[k] > 1e-9)
            e = np.abs(got[k][mm] / want[k][mm] - 1.0)
            if e.size:
                res[label][k] = {"cells": int(e.size), "within_1pct": float(np.mean(e < 0.01)),
                                 "median": float(np.median(e)), "worst": float(e.max())}
    d = (read_ff("direction_max_spread_deg") - np.degrees(read_fm("max_spread_direction_radians"))) % 360.0
    d = np.minimum(d, 360.0 - d)
    m = (ftype == 1) & (got["rate_of_spread"] > 0)
    res["direction_deg"] = {"median": float(np.median(d[m])), "p95": float(np.percentile(d[m], 95))}
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("pyretechnics", type=Path)
    ap.add_argument("--firefront", default="target/release/firefront")
    ap.add_argument("--work", type=Path, default=Path("/tmp/flammap-compare"))
    a = ap.parse_args()
    fm = a.pyretechnics / "test/data/flammap_outputs"
    gather(a.pyretechnics, a.work / "layers")
    whole_degrees(a.work / "layers", a.work / "layers-deg")
    results = {}
    for layers in ("layers", "layers-deg"):
        for method in ("finney", "scott-reinhardt"):
            key = f"{layers}/{method}"
            out = a.work / "ff" / layers / method
            run(a.firefront, a.work / layers, method, out)
            r = compare(out, fm)
            results[key] = r
            print(f"== slope {'whole degrees' if layers.endswith('deg') else 'percent as given'}, crown method {method}")
            print("   fire type (FlamMap row 0-3 by firefront column 0-3):", r["confusion"])
            for label in ("surface", "passive", "active"):
                for k, v in r[label].items():
                    print(f"   {label:8s} {k:19s} {v['cells']:7d} cells, {100 * v['within_1pct']:6.2f} % within 1 %, "
                          f"median {100 * v['median']:.3f} %, worst {100 * v['worst']:.2f} %")
            print(f"   direction: median {r['direction_deg']['median']:.1e}°, p95 {r['direction_deg']['p95']:.1e}°")
    (a.work / "results.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
