#!/usr/bin/env python3
"""The assimilating ensemble's calibration recomputed from a `monitor --estimator ensemble`
run's written files (metrics.csv, summary.json), with the bound of docs/assimilation.md.

    python3 scripts/calibration.py RUN_DIR [RUN_DIR ...]

Per run: the spread/skill ratio over the run (RMS over minutes of `spread_swe_m` over RMS of
`skill_swe_m`, as summary.json's), the same from the first look on, the band coverage (mean of
`band_coverage_swe`), the share of the run's spread² that falls before the first look, and the
bound: the ratio over the run if the spread equalled the skill at every minute from the first
look on (an ensemble calibrated perfectly from then; what remains above 1 is the prior's).
"""
import csv
import json
import math
import sys


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")


def main(dirs):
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


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
