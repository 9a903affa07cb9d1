#!/usr/bin/env python3
"""Mutation fuzz of `forecast --from-monitor` on a real monitoring run's state.json.

The readers' own fuzz (tests/fuzz_readers.rs) mutates a small hand-made state; this one takes
the state a run wrote (with its assimilated ensemble: members, lattice, prior, shift log, and on
a landscape the `landscape` object), replaces or deletes one to three values anywhere in it
(absurd values, strings, arrays, nested keys; with --plausible P, a number is replaced by a
plausible one with chance P, so more states get past the readers and run), sometimes truncates
the file, runs a short forecast from it, and reports every run that did not end in exit 0, 1 or
2 or that printed "panicked".
Each such case is kept under OUT/bad_<seed>_<n>/ to rerun by hand.

    firefront monitor --historical D --estimator ensemble --seed 777 --out RUN
    python3 scripts/fuzz-from-monitor.py --binary target/release/firefront --base RUN --runs 300

The same --seed gives the same mutations. Take a long run (the default 120 min): its fire
covers many lattice nodes, so an edit of a member's parameters reaches its front. The members
are trimmed to --members (16) before mutating, for speed. Found this way (2026-12-25, the run
above, --seed 1, case 26): a lattice node's ln R of 1e19 made the overlay panic; a build with
the fix runs the 300 cases clean.
"""
import argparse
import json
import random
import shutil
import subprocess
import sys
from pathlib import Path

BAD_VALUES = [None, "NaN", 1e308, -1e308, -1, 0, 1e19, -5e9, 3.5, [], {}, [1], [[1, 2, 3]], "x", True, 10**30]


def paths(obj, rng, prefix=()):
    """Paths to every key of objects and to up to three items of each array."""
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from paths(v, rng, prefix + (k,))
    elif isinstance(obj, list) and obj:
        for i in rng.sample(range(len(obj)), min(3, len(obj))):
            yield from paths(obj[i], rng, prefix + (i,))


def is_number(parent, key):
    try:
        v = parent[key]
    except (KeyError, IndexError, TypeError):
        return False
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def mutate(state, rng, plausible):
    candidates = [p for p in paths(state, rng) if p]
    for _ in range(rng.choice([1, 1, 2, 3])):
        p = rng.choice(candidates)
        parent = state
        try:
            for k in p[:-1]:
                parent = parent[k]
            if rng.random() < 0.25 and isinstance(parent, dict):
                del parent[p[-1]]
            elif plausible > 0 and is_number(parent, p[-1]) and rng.random() < plausible:
                # a plausible number instead of an absurd one: such states get past the readers
                # and run, so the forecast's deeper paths see them
                v = parent[p[-1]]
                parent[p[-1]] = rng.choice([v * rng.uniform(-2, 3), v + rng.uniform(-30, 30), 0.0])
            else:
                parent[p[-1]] = rng.choice(BAD_VALUES)
        except (KeyError, IndexError, TypeError):
            pass  # an earlier edit removed the path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", required=True)
    ap.add_argument("--base", required=True, help="a monitoring run's output directory")
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--members", type=int, default=16)
    ap.add_argument("--out", default="fuzz-out")
    ap.add_argument("--plausible", type=float, default=0.0,
                    help="chance that a number is replaced by a plausible one (0: absurd values only)")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    base_dir = out / "base"
    shutil.rmtree(base_dir, ignore_errors=True)
    shutil.copytree(a.base, base_dir)
    base = json.loads((base_dir / "state.json").read_text())
    if "ensemble" in base:
        base["ensemble"]["members"] = base["ensemble"]["members"][: a.members]
    (base_dir / "state.json").write_text(json.dumps(base))
    bad = 0
    for n in range(a.runs):
        state = json.loads(json.dumps(base))
        mutate(state, rng, a.plausible)
        case = out / "case"
        shutil.rmtree(case, ignore_errors=True)
        shutil.copytree(base_dir, case)
        text = json.dumps(state)
        if rng.random() < 0.05:
            text = text[: rng.randrange(len(text))]
        (case / "state.json").write_text(text)
        args = [a.binary, "forecast", "--from-monitor", str(case), "--horizon-min", "2", "--backend", "cpu",
                "--out", str(out / "case-out")]
        if rng.random() < 0.3:
            args += ["--forget-at-turns", rng.choice(["yes", "auto", "no"])]
        try:
            r = subprocess.run(args, capture_output=True, text=True, timeout=120)
            rc, err = r.returncode, r.stderr
        except subprocess.TimeoutExpired:
            rc, err = "timeout", ""
        if rc not in (0, 1, 2) or "panicked" in err:
            bad += 1
            keep = out / f"bad_{a.seed}_{n}"
            shutil.copytree(case, keep, dirs_exist_ok=True)
            print(f"case {n}: exit {rc}, kept in {keep}\n{err[-600:]}", flush=True)
    print(f"{a.runs} runs, {bad} that panicked, hung or exited otherwise than 0, 1 or 2")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
