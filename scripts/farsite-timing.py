#!/usr/bin/env python3
"""Interleaved timing of FARSITE and firefront on the cases of a farsite-compare.py run.

    scripts/farsite-timing.py TestFARSITE --work WORK --pick flat=coarser,demo=coarse,... [--rounds 15]

farsite-compare.py times each program's repeats back to back, so a burst of load from another
process on a shared machine lands on one program and not the other, and the ratio of the two
minimums moves by tens of percent between runs. Here every round runs FARSITE once and firefront
once per picked case, one after the other, on the same core; each round gives a paired ratio.
The inputs are the ones the compare run left in WORK: FARSITE's command file
(WORK/CASE/CASE_cmd.txt) and firefront's command line (WORK/results.json), so run
farsite-compare.py first, with the resolutions you pick here among its --res.

Prints a Markdown table (minimum and median of each program's simulation time, the ratio of the
minimums, the median paired ratio and how many rounds reach 50x) and writes
WORK/timing-interleaved.json.
"""
import argparse
import json
import os
import re
import shlex
import statistics
import subprocess
import sys
from pathlib import Path


def farsite_sim_s(binary, cmd_file):
    """One FARSITE run on core 0; its own 'Total Farsite Run Time', s."""
    outbase = cmd_file.read_text().split()[4]
    timings = Path(f"{outbase}_Timings.txt")
    timings.unlink(missing_ok=True)
    subprocess.run(["taskset", "-c", "0", str(binary), str(cmd_file)], stdin=subprocess.DEVNULL,
                   capture_output=True, check=False)
    m = re.search(r"Total Farsite Run Time:\s*([0-9.]+)", timings.read_text() if timings.exists() else "")
    if not m:
        sys.exit(f"FARSITE wrote no run time for {cmd_file}")
    return float(m.group(1))


def firefront_sim_s(argv):
    """One firefront run on core 0, one thread; its summary's simulation_s."""
    p = subprocess.run(["taskset", "-c", "0"] + argv, capture_output=True, text=True,
                       env=dict(os.environ, RAYON_NUM_THREADS="1"))
    if p.returncode != 0:
        sys.exit(f"firefront failed: {' '.join(argv)}\n{p.stderr[-2000:]}")
    out = Path(argv[argv.index("--out") + 1])
    return json.loads((out / "summary.json").read_text())["simulation_s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("farsite", help="path to FARSITE's TestFARSITE binary")
    ap.add_argument("--work", required=True, help="the WORK directory of a farsite-compare.py run")
    ap.add_argument("--pick", required=True, help="CASE=RES pairs, comma-separated (RES one of that run's --res)")
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--firefront", default=None, help="firefront binary (default: the one the compare run used)")
    a = ap.parse_args()
    work = Path(a.work)
    results = json.loads((work / "results.json").read_text())
    picks = []
    for item in a.pick.split(","):
        case, _, res = item.partition("=")
        if case not in results or res not in results[case].get("firefront", {}):
            sys.exit(f"--pick {item}: {work / 'results.json'} has no firefront run '{res}' of case '{case}'")
        argv = shlex.split(results[case]["firefront"][res]["command"])
        if a.firefront:
            argv[0] = a.firefront
        picks.append((case, res, work / case / f"{case}_cmd.txt", argv))
    times = {(c, r): ([], []) for c, r, _, _ in picks}
    for k in range(a.rounds):
        for case, res, cmd_file, argv in picks:
            fs, ff = times[(case, res)]
            fs.append(farsite_sim_s(a.farsite, cmd_file))
            ff.append(firefront_sim_s(argv))
        print(f"round {k + 1}/{a.rounds}", file=sys.stderr)
    rows, out = [], {}
    for (case, res), (fs, ff) in times.items():
        paired = [f / g for f, g in zip(fs, ff)]
        med = statistics.median
        out[case] = dict(res=res, farsite_s=fs, firefront_s=ff, ratio_of_minimums=min(fs) / min(ff),
                         median_paired_ratio=med(paired), rounds_at_50x=sum(p >= 50 for p in paired))
        rows.append(f"| {case} | {res} | {min(fs):.3f} / {med(fs):.3f} s | {min(ff) * 1e3:.2f} / {med(ff) * 1e3:.2f} ms "
                    f"| {min(fs) / min(ff):.0f}× | {med(paired):.0f}× | {sum(p >= 50 for p in paired)} of {len(paired)} |")
    (work / "timing-interleaved.json").write_text(json.dumps(out, indent=1))
    print("| case | firefront resolution | FARSITE min / median | firefront min / median | ratio of minimums "
          "| median paired ratio | rounds ≥ 50× |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
