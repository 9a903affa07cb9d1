#!/usr/bin/env bash
# Refactoring check: runs spread/monitor/study/forecast (default and two other seeds) with
# binary $1 into a fixed path, normalises timing fields, then moves the tree to $2.
# Usage: scripts/golden-outputs.sh OLD_BINARY out-old; scripts/golden-outputs.sh NEW_BINARY out-new;
#        diff -r out-old out-new
# (copy each binary out of target/ first: both builds write target/release/firefront).
set -euo pipefail
bin=$1; dest=$2; out=/tmp/golden-run
rm -rf "$out" "$dest"; mkdir -p "$out"
for s in 1 7 42; do
  $bin spread --seed $s --out $out/spread-$s >/dev/null 2>&1
  $bin monitor --seed $s --out $out/monitor-$s >/dev/null 2>&1
  $bin monitor --seed $s --planner circulate --historical C --uavs 2 --out $out/monitor-circ-$s >/dev/null 2>&1
  $bin forecast --seed $s --members 128 --backend cpu --out $out/forecast-$s >/dev/null 2>&1
done
$bin forecast --from-monitor $out/monitor-7 --members 64 --backend cpu --out $out/forecast-fm7 >/dev/null 2>&1
$bin study --historical A,C --uavs 1,3 --runs 2 --seed 3 --threads 2 --out $out/study >/dev/null 2>&1
find $out -name '*.png' -delete
python3 "$(dirname "$0")/normalise-json.py" $out
for f in $(find $out -name '*.jsonl'); do sed -E 's/,"wall_s":[0-9.e+-]+//' $f | sort > $f.s; mv $f.s $f; done
mv $out $dest
