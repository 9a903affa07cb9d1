#!/usr/bin/env python3
"""firefront on FARSITE's own example runs (github.com/firelab/farsite, examples/flatland).

    scripts/farsite-examples.py TestFARSITE --farsite-repo CHECKOUT --work WORK [--firefront BIN]

Copies CHECKOUT/examples into WORK/farsite/examples (the command files name their inputs under
`$scriptRoot/farsite/examples/...`; `$scriptRoot` becomes WORK), then for every flatland case
that FARSITE shipped perimeters for (RAWS streams, and `.atm` wind grids beside them):

1. runs `firefront spread --farsite-command` on the case's own command file (its dead-fuel
   moistures conditioned through the RAWS stream, the default) and compares its perimeters,
   hour by hour, with the ones FARSITE shipped in the repository (Sørensen, area ratio
   firefront / FARSITE), and again with `--dead-moisture fixed` (the moistures held as given);
2. runs TestFARSITE (built here) on the same inputs at output type 4, which also writes FARSITE's
   hourly 1-h and 10-h dead-fuel moisture maps, checks that its perimeters are the shipped ones,
   and runs firefront again with those conditioned moistures given hour by hour in a `--weather`
   CSV, and compares firefront's conditioned moistures (`dead_moisture.csv`) with FARSITE's maps.

Prints a table per case and writes WORK/results.json. Needs pyshp and shapely (the comparison's
venv), as scripts/farsite-compare.py.
"""
import argparse
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
spec = importlib.util.spec_from_file_location("farsite_compare", HERE / "farsite-compare.py")
fc = importlib.util.module_from_spec(spec)
spec.loader.exec_module(fc)


def grid_mean_pct(path):
    """Mean of an ESRI ASCII grid's cells (fractions), in percent."""
    lines = Path(path).read_text().split("\n")
    v = [float(x) for line in lines[6:] for x in line.split() if float(x) != -9999.0]
    return 100.0 * sum(v) / len(v)


def score(farsite, firefront):
    """[(t_min, Sørensen, area ratio firefront / FARSITE)] at FARSITE's perimeter times."""
    out = []
    for t in sorted(farsite):
        if t <= 0:
            continue
        k = min(firefront, key=lambda x: abs(x - t))
        if abs(k - t) <= 1.0:
            r = fc.compare(farsite[t], firefront[k])
            out.append((t, r["sorensen"], r["area_ratio"]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("farsite", help="path to FARSITE's TestFARSITE binary")
    ap.add_argument("--farsite-repo", required=True, help="a checkout of github.com/firelab/farsite (with its .lcp files)")
    ap.add_argument("--work", required=True)
    ap.add_argument("--firefront", default=None, help="firefront binary (default: $CARGO_TARGET_DIR or target /release/firefront)")
    a = ap.parse_args()
    root = HERE.parent
    ff = a.firefront or str(Path(os.environ.get("CARGO_TARGET_DIR", root / "target")) / "release" / "firefront")
    work = Path(a.work).resolve()
    ex = work / "farsite" / "examples"
    if not ex.exists():
        shutil.copytree(Path(a.farsite_repo) / "examples", ex)
        for p in list(ex.rglob("*.txt")) + list(ex.rglob("*.input")) + list(ex.rglob("*.atm")):
            p.write_text(p.read_text().replace("$scriptRoot", str(work)))
    runs = work / "runs"
    runs.mkdir(exist_ok=True)
    # every case FARSITE shipped perimeters for (the .atm-only ones have none: FARSITE needs a
    # weather stream beside the wind grids)
    cases = sorted(p for p in (ex / "flatland" / "caseRunFiles").rglob("run_*.txt")
                   if Path(p.read_text().split()[4] + "_Perimeters.shp").exists())
    results = {}
    for cmd in cases:
        name = cmd.stem.removeprefix("run_flatland_")
        lcp, inp, ign, bar, outbase, _ = cmd.read_text().split()
        shipped = fc.farsite_perimeters(Path(outbase))
        out = runs / f"ff-{name}"
        p = subprocess.run([ff, "spread", "--farsite-command", str(cmd), "--out", str(out)], capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"firefront failed on {cmd}: {p.stderr[-2000:]}")
        as_given = score(shipped, fc.firefront_perimeters(out, holes=False))
        outf = runs / f"fff-{name}"
        p = subprocess.run([ff, "spread", "--farsite-command", str(cmd), "--dead-moisture", "fixed", "--out", str(outf)],
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"firefront failed on {cmd} (fixed): {p.stderr[-2000:]}")
        fixed = score(shipped, fc.firefront_perimeters(outf, holes=False))
        ours = [line.split(",") for line in (out / "dead_moisture.csv").read_text().split("\n")[1:] if line]
        ff_m1 = [float(r[8]) for r in ours]
        # FARSITE here, output type 4: its hourly conditioned moistures beside its perimeters
        fbase = runs / f"fs-{name}"
        mcmd = runs / f"cmd-{name}.txt"
        mcmd.write_text(f"{lcp} {inp} {ign} {bar} {fbase} 4\n")
        subprocess.run([a.farsite, str(mcmd)], capture_output=True, stdin=subprocess.DEVNULL)
        rebuilt = score(shipped, fc.farsite_perimeters(fbase))
        maps = sorted(runs.glob(f"fs-{name}_*_FM1.asc"))
        fm1 = [grid_mean_pct(f) for f in maps]
        fm10 = [grid_mean_pct(str(f).replace("_FM1.asc", "_FM10.asc")) for f in maps]
        text = Path(inp).read_text()
        raws_file = re.search(r"^RAWS_FILE:\s*(\S+)", text, re.M).group(1)
        rows = [line.split() for line in Path(raws_file).read_text().split("\n") if len(line.split()) == 10]
        m100, herb, woody = re.search(
            r"FUEL_MOISTURES_DATA:\s*\d+\s*\n\s*0\s+\S+\s+\S+\s+(\S+)\s+(\S+)\s+(\S+)", text).groups()
        csv = ["t_min,wind_20ft_m_per_s,wind_from_deg,m1h_pct,m10h_pct,m100h_pct,herb_pct,woody_pct"]
        for k in range(len(fm1) - 1):
            r = rows[min(k, len(rows) - 1)]
            csv.append(f"{60 * k},{float(r[7]) * 0.44704:.6f},{r[8]},{(fm1[k] + fm1[k + 1]) / 2:.3f},"
                       f"{(fm10[k] + fm10[k + 1]) / 2:.3f},{m100},{herb},{woody}")
        wx = runs / f"conditioned-{name}.csv"
        wx.write_text("\n".join(csv) + "\n")
        # the same command file, the stream (with its moistures per hour) given beside it; an
        # .atm's wind grids still give the winds
        outc = runs / f"ffc-{name}"
        p = subprocess.run([ff, "spread", "--farsite-command", str(cmd), "--weather", str(wx), "--out", str(outc)],
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"firefront failed on {wx}: {p.stderr[-2000:]}")
        conditioned = score(shipped, fc.firefront_perimeters(outc, holes=False))
        results[name] = dict(conditioned=as_given, fixed=fixed, farsite_here_vs_shipped=rebuilt,
                             with_farsites_moistures=conditioned, farsite_m1h_pct_hourly=fm1, farsite_m10h_pct_hourly=fm10,
                             firefront_m1h_pct_hourly=ff_m1)
        s = lambda v: " / ".join(f"{x:.3f}" for _, x, _ in v)
        ar = lambda v: " / ".join(f"{x:.2f}" for _, _, x in v)
        print(f"{name} (hours {', '.join(str(int(t / 60)) for t, _, _ in as_given)})\n"
              f"  conditioned (default): S {s(as_given)}; area {ar(as_given)}\n"
              f"  fixed moistures: S {s(fixed)}; area {ar(fixed)}\n"
              f"  FARSITE built here against the shipped run: S {s(rebuilt)}\n"
              f"  with FARSITE's conditioned moistures: S {s(conditioned)}; area {ar(conditioned)}\n"
              f"  FARSITE's 1-h moisture on the hour: {' '.join(f'{v:.2f}' for v in fm1)} %\n"
              f"  firefront's conditioned 1-h:        {' '.join(f'{v:.2f}' for v in ff_m1)} %")
    (work / "results.json").write_text(json.dumps(results, indent=1))
    print(f"wrote {work / 'results.json'}")


if __name__ == "__main__":
    main()
