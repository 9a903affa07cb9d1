#!/usr/bin/env python3
"""The assimilating ensemble's calibration recomputed from a `monitor --estimator ensemble`
run's written files (metrics.csv, summary.json), with the bound of docs/assimilation.md.

    python3 scripts/calibration.py RUN_DIR [RUN_DIR ...]

Per run: the spread/skill ratio over the run (RMS over minutes of `spread_swe_m` over RMS of
`skill_swe_m`, as summary.json's), the same from the first look on, the band coverage (mean of
`band_coverage_swe`), the share of the run's spread² that falls before the first look, and the
bound: the ratio over the run if the spread equalled the skill at every minute from the first
look on (an ensemble calibrated perfectly from then; what remains above 1 is the prior's).
With several runs (e.g. a cell's seeds), also the ratio over all of them: the mean of the runs'
ratios and the ratio pooled over every minute of every run, which is the one that is 1 in
expectation for a calibrated ensemble (the mean of ratios is biased high by the runs whose error
happened to be small). Where perimeters.csv has the members' band (roles swe_p10, swe_p90), also the band coverage
measured from the rings themselves at each snapshot: the share of the true perimeter's length
inside the P10 ring (outer: one member in ten burned past it, as forecast's burn-probability
contours are named) and outside the P90 ring (inner) (four points a segment, point in polygon), beside
metrics.csv's figure for the same minute.
"""
import csv
import json
import math
import sys


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")


def inside(p, ring):
    x, y = p
    hit = False
    for i in range(len(ring)):
        (x1, y1), (x2, y2) = ring[i], ring[(i + 1) % len(ring)]
        if (y1 > y) != (y2 > y) and x1 + (y - y1) * (x2 - x1) / (y2 - y1) > x:
            hit = not hit
    return hit


def band_from_rings(d, rows):
    """(t, coverage from the rings, metrics.csv's coverage) at each snapshot with a band."""
    rings = {}
    with open(f"{d}/perimeters.csv", newline="") as f:
        for r in csv.DictReader(f):
            rings.setdefault((float(r["t_min"]), r["role"]), []).append((float(r["x_m"]), float(r["y_m"])))
    reported = {float(r["t_min"]): float(r["band_coverage_swe"]) for r in rows}
    out = []
    for t in sorted({k[0] for k in rings if k[1] == "swe_p10"}):
        truth, p10, p90 = rings.get((t, "true")), rings[(t, "swe_p10")], rings.get((t, "swe_p90"))
        if not truth or not p90 or t not in reported:
            continue
        hit = total = 0.0
        for i in range(len(truth)):
            (ax, ay), (bx, by) = truth[i], truth[(i + 1) % len(truth)]
            length = math.hypot(bx - ax, by - ay) / 4
            for k in range(4):
                q = (ax + (k + 0.5) / 4 * (bx - ax), ay + (k + 0.5) / 4 * (by - ay))
                total += length
                hit += length if inside(q, p10) and not inside(q, p90) else 0.0
        out.append((t, hit / total if total > 0 else float("nan"), reported[t]))
    return out


def main(dirs):
    runs = []  # per run: (ratio, ratio after the first look, spread, skill, after-look indices)
    for d in dirs:
        with open(f"{d}/metrics.csv", newline="") as f:
            rows = [r for r in csv.DictReader(f) if r.get("spread_swe_m", "") != ""]
        if not rows:
            print(f"{d}: no ensemble columns in metrics.csv (run with --estimator ensemble)")
            continue
        with open(f"{d}/summary.json") as f:
            first = json.load(f).get("ensemble", {}).get("first_look_min")
        t = [float(r["t_min"]) for r in rows]
        spread = [float(r["spread_swe_m"]) for r in rows]
        skill = [float(r["skill_swe_m"]) for r in rows]
        look = first if first is not None else float("inf")
        after = [i for i, x in enumerate(t) if x >= look]
        bound = [s if x < look else k for s, k, x in zip(spread, skill, t)]
        total = sum(s * s for s in spread)
        before = sum(s * s for s, x in zip(spread, t) if x < look)
        coverage = sum(float(r["band_coverage_swe"]) for r in rows) / len(rows)
        print(
            f"{d}: spread/skill {rms(spread) / rms(skill):.2f}, "
            f"after the first look ({look:.1f} min) "
            f"{rms([spread[i] for i in after]) / rms([skill[i] for i in after]):.2f}, "
            f"bound {rms(bound) / rms(skill):.2f}, band coverage {coverage:.2f}, "
            f"spread² before the first look {100 * before / total if total > 0 else 0:.0f} %"
        )
        runs.append((rms(spread) / rms(skill), spread, skill, after))
        band = band_from_rings(d, rows)
        if band:
            cells = ", ".join(f"{t:g} min {a:.2f} ({b:.2f})" for t, a, b in band)
            print(f"  band coverage from perimeters.csv's swe_p10/swe_p90 (metrics.csv's): {cells}")


    if len(runs) >= 2:
        # The mean of the runs' ratios is biased high for a calibrated ensemble: a run whose
        # error happened to be small has a large ratio (1/skill is convex). The spread-error
        # relation is a statement about averages (Fortin et al. 2014, J. Hydrometeor. 15:
        # mean ensemble variance against the mean squared error of the ensemble mean), so the
        # pooled ratio takes the RMS over every minute of every run.
        all_spread = [v for r in runs for v in r[1]]
        all_skill = [v for r in runs for v in r[2]]
        after_spread = [r[1][i] for r in runs for i in r[3]]
        after_skill = [r[2][i] for r in runs for i in r[3]]
        mean_ratio = sum(r[0] for r in runs) / len(runs)
        print(
            f"over {len(runs)} runs: spread/skill mean of the runs' ratios {mean_ratio:.2f}, "
            f"pooled over their minutes {rms(all_spread) / rms(all_skill):.2f}; "
            f"after the first look pooled {rms(after_spread) / rms(after_skill):.2f}"
        )


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
