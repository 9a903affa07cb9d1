#!/usr/bin/env bash
# GPU check and benchmark in one go, from a firefront binary built elsewhere (the GPU machine
# needs no Rust toolchain and no network, only the Vulkan loader and the GPU driver).
#
#   scripts/gpu-check.sh [path/to/firefront] [out-dir]
#
# 1. lists the wgpu adapters (points VK_DRIVER_FILES at the NVIDIA ICD if only CPU adapters show);
# 2. checks the WGSL kernel against its CPU mirror on random inputs (`bench --verify`, exit 1 on a
#    mismatch);
# 3. benchmarks CPU (all threads) and GPU over members × vertices up to 4096 × 1024 (JSON kept);
# 4. runs the same 4096-member forecast on the CPU and on the GPU and compares their outputs,
#    and times the assimilating monitor run (256 members, 120 min) on both (on the paper's
#    fields, on the demo landscape, and there with learned fuel choices and station-conditioned
#    dead moistures), the landscape forecast with conditioned moistures, and a forecast from its
#    ensemble on both;
# 5. prints a short table last.
# Set FIREFRONT_ANY_ADAPTER=1 to let lavapipe stand in for a GPU (for trying the script out).
set -euo pipefail
BIN=${1:-target/release/firefront}
OUT=${2:-${OUT:-gpu-check-out}}
mkdir -p "$OUT"
export NODEVICE_SELECT=1
ANY=()
if [ "${FIREFRONT_ANY_ADAPTER:-0}" = 1 ]; then ANY=(--allow-cpu-adapter); fi

echo "== adapters"
"$BIN" bench --adapters | tee "$OUT/adapters.txt"
if ! grep -qvE '\| Cpu \|' "$OUT/adapters.txt" || grep -q '^no wgpu adapter' "$OUT/adapters.txt"; then
  for icd in /usr/share/vulkan/icd.d/nvidia_icd.json /etc/vulkan/icd.d/nvidia_icd.json \
             /usr/share/vulkan/icd.d/nvidia_icd.x86_64.json; do
    if [ -f "$icd" ]; then
      echo "no real GPU adapter: retrying with VK_DRIVER_FILES=$icd"
      export VK_DRIVER_FILES=$icd
      "$BIN" bench --adapters | tee "$OUT/adapters.txt"
      break
    fi
  done
fi
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,memory.total,clocks.max.memory --format=csv | tee "$OUT/nvidia-smi.txt" || true

echo "== GPU vs CPU on random inputs"
"$BIN" bench --verify "${ANY[@]}" --modes gpu --members 64 --vertices 256 --steps 1 >/dev/null 2>"$OUT/verify.txt" \
  || { cat "$OUT/verify.txt"; echo "GPU CHECK FAILED"; exit 1; }
cat "$OUT/verify.txt"

echo "== bench"
"$BIN" bench "${ANY[@]}" --modes cpu-all,gpu --members 256,1024,4096 --vertices 256,1024 --steps 10 --json \
  > "$OUT/bench.json"
"$BIN" bench "${ANY[@]}" --modes cpu-1 --members 1024 --vertices 1024 --steps 5 --json > "$OUT/bench-cpu1.json"

echo "== forecast, 4096 members, CPU vs GPU"
"$BIN" forecast --members 4096 --horizon-min 30 --backend cpu --out "$OUT/forecast-cpu" | tee "$OUT/forecast-cpu.txt"
"$BIN" forecast --members 4096 --horizon-min 30 --backend gpu --out "$OUT/forecast-gpu" | tee "$OUT/forecast-gpu.txt"

echo "== forecast on the demo landscape (Rothermel per vertex in the kernel), 1024 members, CPU vs GPU"
for b in cpu gpu; do
  "$BIN" forecast --landscape demo --members 1024 --horizon-min 60 --wind-20ft-m-s 8 --backend $b \
    --out "$OUT/forecast-land-$b" | tee "$OUT/forecast-land-$b.txt"
done

echo "== forecast on the demo with dead moistures conditioned per site class (diurnal station, its 10 mph), 1024 members: CPU vs GPU"
for b in cpu gpu; do
  "$BIN" forecast --landscape demo --members 1024 --horizon-min 60 --backend $b \
    --weather tests/fixtures/weather/diurnal.wxs --out "$OUT/forecast-landc-$b" | tee "$OUT/forecast-landc-$b.txt"
done

echo "== forecast on the demo with fuel swaps (--fuel-swap 0.5: the members' bed rows in the kernel), 1024 members: CPU vs GPU"
for b in cpu gpu; do
  "$BIN" forecast --landscape demo --members 1024 --horizon-min 60 --wind-20ft-m-s 8 --fuel-swap 0.5 --backend $b \
    --out "$OUT/forecast-lands-$b" | tee "$OUT/forecast-lands-$b.txt"
done

echo "== assimilating monitor run (SWE), 256 members, 120 min, 3 UAVs, seed 1: CPU vs GPU"
for b in cpu gpu; do
  "$BIN" monitor --estimator ensemble --planner uncertainty --members 256 --backend $b --seed 1 \
    --out "$OUT/monitor-swe-$b" | tee "$OUT/monitor-swe-$b.txt"
done

echo "== the loop on the demo landscape (SWE in the kernel's landscape mode, moistures per fuel model), 256 members, 120 min, 3 UAVs: CPU vs GPU"
for b in cpu gpu; do
  "$BIN" monitor --landscape demo --wind-20ft-m-s 6 --estimator ensemble --planner uncertainty --members 256 \
    --backend $b --seed 1 --out "$OUT/monitor-land-$b" | tee "$OUT/monitor-land-$b.txt"
done

echo "== the same loop with learned fuel choices (--fuel-swap 0.5: bed rows re-uploaded as choices change) and dead moistures conditioned through a station: CPU vs GPU"
for b in cpu gpu; do
  "$BIN" monitor --landscape demo --weather tests/fixtures/weather/diurnal.wxs --fuel-swap 0.5 --estimator ensemble \
    --planner uncertainty --members 256 --backend $b --seed 1 --out "$OUT/monitor-landsc-$b" | tee "$OUT/monitor-landsc-$b.txt"
done

echo "== forecast from the GPU run's assimilated ensemble (+60 min; wind offsets relaxing), CPU vs GPU"
for b in cpu gpu; do
  "$BIN" forecast --from-monitor "$OUT/monitor-swe-gpu" --horizon-min 60 --backend $b \
    --out "$OUT/forecast-swe-$b" | tee "$OUT/forecast-swe-$b.txt"
done

python3 - "$OUT" <<'PY'
import json, sys, os
out = sys.argv[1]
bench = json.load(open(f"{out}/bench.json"))
bpv = bench["kernel_bytes_per_vertex"]
rows = bench["rows"] + json.load(open(f"{out}/bench-cpu1.json"))["rows"]
print("\n== summary (Mvs/s = million member-vertex-steps per second)")
print(f"{'mode':<8}{'members':>8}{'verts':>7}{'kernel Mvs/s':>14}{'GB/s':>9}{'e2e Mvs/s':>11}{'kern%':>7}{'xfer%':>7}{'topo%':>7}")
for r in rows:
    e = max(r["e2e_s"], 1e-12)
    print(f"{r['mode']:<8}{r['members']:>8}{r['vertices']:>7}{r['kernel_mvs_per_s']/1e6:>14.1f}{r['kernel_gb_per_s']:>9.1f}"
          f"{r['e2e_mvs_per_s']/1e6:>11.2f}{100*r['e2e_kernel_s']/e:>7.1f}{100*r['e2e_transfer_s']/e:>7.1f}{100*r['e2e_topology_s']/e:>7.1f}")
def pick(mode, m, v):
    return next((r for r in rows if r["mode"] == mode and r["members"] == m and r["vertices"] == v), None)
c, g = pick("cpu-all", 4096, 1024), pick("gpu", 4096, 1024)
if c and g:
    print(f"4096 x 1024 end to end: GPU / CPU = {g['e2e_mvs_per_s']/c['e2e_mvs_per_s']:.2f}x; "
          f"kernel {g['kernel_gb_per_s']:.0f} GB/s at {bpv:.0f} B/vertex ({g['adapter']})")
fc = {b: json.load(open(f"{out}/forecast-{b}/forecast.json")) for b in ("cpu", "gpu")}
for b, f in fc.items():
    t = f["timings_s"]
    print(f"forecast {b}: wall {t['wall']:.2f} s, kernel {t['gpu_kernel'] + t['cpu_kernel']:.3f} s, transfers {t['transfers']:.3f} s, "
          f"topology {t['cpu_topology']:.3f} s, Sørensen(P50) {f['skill']['sorensen_p50']:.4f}, Brier {f['skill']['brier']:.5f}")
def grid(p):
    v = []
    for line in open(p).read().split("\n")[6:]:
        v += [float(x) for x in line.split()]
    return v
for label, run in (("monitor SWE", "monitor-swe"), ("landscape monitor SWE", "monitor-land"),
                   ("landscape monitor SWE, fuel choices, conditioned", "monitor-landsc")):
    for b in ("cpu", "gpu"):
        m = json.load(open(f"{out}/{run}-{b}/summary.json"))
        e = m["ensemble"]
        print(f"{label} {b}: wall {m['wall_s']:.2f} s (ensemble steps {e['step_s']:.2f} s, analyses {e['analysis_s']:.2f} s, "
              f"P50 and calibration {e['estimate_s']:.2f} s), E_swe {m['E_swe_m']:.2f} m, E_sws {m['E_sws_m']:.2f} m, "
              f"spread/skill {m['spread_skill_ratio']:.2f}, coverage {m['band_coverage']:.2f}")
for b in ("cpu", "gpu"):
    f = json.load(open(f"{out}/forecast-swe-{b}/forecast.json"))
    t = f["timings_s"]
    print(f"forecast from SWE {b}: wall {t['wall']:.2f} s, CRPS of arrival {f['skill']['crps_arrival_min']:.3f} min, "
          f"Sørensen(P50) {f['skill']['sorensen_p50']:.4f}")
for run, label in (("forecast-land", "landscape forecast"), ("forecast-landc", "conditioned landscape forecast"),
                   ("forecast-lands", "landscape forecast with fuel swaps")):
    for b in ("cpu", "gpu"):
        t = json.load(open(f"{out}/{run}-{b}/forecast.json"))["timings_s"]
        print(f"{label} {b}: wall {t['wall']:.2f} s, kernel {t['gpu_kernel'] + t['cpu_kernel']:.3f} s, "
              f"transfers {t['transfers']:.3f} s, topology {t['cpu_topology']:.3f} s")
lc, ld = grid(f"{out}/forecast-landc-cpu/burn_probability.asc"), grid(f"{out}/forecast-landc-gpu/burn_probability.asc")
if len(lc) == len(ld):
    print(f"conditioned landscape burn probability CPU vs GPU: {sum(1 for x, y in zip(lc, ld) if x != y)} of {len(lc)} cells differ, "
          f"max |Δp| = {max(abs(x - y) for x, y in zip(lc, ld)):.4f}")
ls, lt = grid(f"{out}/forecast-lands-cpu/burn_probability.asc"), grid(f"{out}/forecast-lands-gpu/burn_probability.asc")
if len(ls) == len(lt):
    print(f"fuel-swap landscape burn probability CPU vs GPU: {sum(1 for x, y in zip(ls, lt) if x != y)} of {len(ls)} cells differ, "
          f"max |Δp| = {max(abs(x - y) for x, y in zip(ls, lt)):.4f}")
la, lb = grid(f"{out}/forecast-land-cpu/burn_probability.asc"), grid(f"{out}/forecast-land-gpu/burn_probability.asc")
if len(la) == len(lb):
    print(f"landscape burn probability CPU vs GPU: {sum(1 for x, y in zip(la, lb) if x != y)} of {len(la)} cells differ, "
          f"max |Δp| = {max(abs(x - y) for x, y in zip(la, lb)):.4f}")
a, b = grid(f"{out}/forecast-cpu/burn_probability.asc"), grid(f"{out}/forecast-gpu/burn_probability.asc")
if len(a) == len(b):
    d = max(abs(x - y) for x, y in zip(a, b))
    n = sum(1 for x, y in zip(a, b) if x != y)
    print(f"burn probability CPU vs GPU: {n} of {len(a)} cells differ, max |Δp| = {d:.4f}")
else:
    print("burn probability CPU vs GPU: grids have different windows")
PY
