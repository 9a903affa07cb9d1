#!/usr/bin/env bash
# A small firefront study through a real single-node Slurm cluster, compared byte for byte with
# the same study run locally (shared/recipes/slurm-single-node.md).
#
#   scripts/slurm-test.sh            # needs root; installs slurm + munge with apt if missing
#   FIREFRONT_BIN=target/release/firefront scripts/slurm-test.sh
#
# Brings up munged, slurmctld and slurmd (unless a cluster already answers `scontrol ping`,
# which is then used and left running), submits the study as a 3-task job array plus an
# afterok merge job through slurm/submit.sh, runs the same study locally, and compares
# summary.csv, fig10.csv, report.md, fig9.png and fig10.png. Daemons it started are stopped
# from an EXIT trap, by pid. Exits non-zero on any failure or difference.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
say() { echo "slurm-test: $*" >&2; }
die() { say "FAIL: $*"; exit 1; }

[ "$(id -u)" = 0 ] || die "must run as root (starts munged, slurmctld, slurmd)"

need=()
for b in slurmctld slurmd sbatch squeue sinfo scontrol munged; do
  command -v "$b" >/dev/null || [ -x "/usr/sbin/$b" ] || need+=("$b")
done
if [ ${#need[@]} -gt 0 ]; then
  say "installing slurm and munge (missing: ${need[*]})"
  export DEBIAN_FRONTEND=noninteractive
  pkgs=(slurmctld slurmd slurm-client munge)
  apt-get install -y -q --no-install-recommends "${pkgs[@]}" ||
    { apt-get update -q && apt-get install -y -q --no-install-recommends "${pkgs[@]}"; }
fi
export PATH="$PATH:/usr/sbin:/sbin"

bin=${FIREFRONT_BIN:-}
if [ -z "$bin" ]; then
  say "building firefront (release)"
  cargo build --release --bin firefront >&2
  bin=$repo/target/release/firefront
fi
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
[ -x "$bin" ] || die "no firefront binary at $bin"

work=$(mktemp -d /tmp/firefront-slurm-test.XXXXXX)
chmod 0755 "$work"
started=() # pid files of the daemons this script started

alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }
teardown() {
  local rc=$?
  for pf in "${started[@]}"; do
    if alive "$pf"; then
      local pid
      pid=$(cat "$pf")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  if [ $rc -ne 0 ]; then
    say "logs kept in $work"
    for f in /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log; do
      [ -f "$f" ] && { say "--- tail of $f"; tail -n 20 "$f" >&2; }
    done
  else
    rm -rf "$work"
  fi
  exit $rc
}
trap teardown EXIT

if scontrol ping 2>/dev/null | grep -q "is UP"; then
  say "using the Slurm cluster that is already running"
else
  H=$(hostname -s)
  NCPU=$(nproc)
  MEM=$(($(awk '/MemTotal/{print $2}' /proc/meminfo) / 1024 - 512))
  install -d -o munge -g munge -m 0700 /etc/munge /var/lib/munge /var/log/munge
  install -d -o munge -g munge -m 0755 /run/munge
  [ -s /etc/munge/munge.key ] || dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
  chown munge:munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
  if ! alive /run/munge/munged.pid; then
    runuser -u munge -- /usr/sbin/munged
    started+=(/run/munge/munged.pid)
  fi
  install -d -o slurm -g slurm /var/lib/slurm/slurmctld /var/log/slurm /run/slurm
  install -d /var/lib/slurm/slurmd
  install -d /etc/slurm
  cat >/etc/slurm/slurm.conf <<CONF
ClusterName=ci
SlurmctldHost=${H}(127.0.0.1)
SlurmUser=slurm
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=/var/lib/slurm/slurmctld
SlurmdSpoolDir=/var/lib/slurm/slurmd
SlurmctldPidFile=/run/slurm/slurmctld.pid
SlurmdPidFile=/run/slurm/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
InactiveLimit=0
MinJobAge=30
MailProg=/bin/true
KillWait=5
NodeName=${H} NodeAddr=127.0.0.1 CPUs=${NCPU} RealMemory=${MEM} State=UNKNOWN
PartitionName=debug Nodes=${H} Default=YES MaxTime=INFINITE State=UP
CONF
  /usr/sbin/slurmctld -c # -c: start from a clean state, no jobs of earlier runs
  started+=(/run/slurm/slurmctld.pid)
  /usr/sbin/slurmd
  started+=(/run/slurm/slurmd.pid)
fi

say "waiting for the node to be idle"
for i in $(seq 120); do
  state=$(sinfo -h -N -o %T 2>/dev/null | head -n 1 || true)
  case $state in idle* | mix* | alloc*) break ;; esac
  [ "$i" = 120 ] && die "node never became idle (state '$state')"
  sleep 0.5
done
say "node state: $state"

# The study: 1 historical scenario × 2 UAV counts × 2 runs × 20 simulated minutes = 4 runs,
# as a 3-task array (shards get 2, 1 and 1 runs) and an afterok merge job.
study=(--historical A --uavs 1,2 --runs 2 --minutes 20 --seed 11)
state_of() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr '\n' ' '; }
# Submit the study through slurm/submit.sh and wait for the array and the merge job.
submit_and_wait() {
  local t0 ids array merge i merge_state array_state
  t0=$(date +%s)
  ids=$(FIREFRONT_BIN=$bin slurm/submit.sh -n 3 -c 1 "$work/cluster" "${study[@]}" | tail -n 1)
  read -r array merge <<<"$ids"
  [ -n "$array" ] && [ -n "$merge" ] || die "submit.sh printed no job ids"
  say "array job $array, merge job $merge"
  for i in $(seq 600); do
    if [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; then break; fi
    [ "$i" = 600 ] && die "jobs still queued after 300 s: $(squeue -j "$array,$merge" 2>&1)"
    sleep 0.5
  done
  merge_state=$(state_of "$merge")
  array_state=$(state_of "$array")
  say "array: $array_state; merge: $merge_state ($(($(date +%s) - t0)) s)"
  for f in "$work/cluster/logs/"*.out; do say "--- $f"; cat "$f" >&2; done
  case $merge_state in *COMPLETED*) ;; *) die "merge job did not complete: $merge_state" ;; esac
  case $array_state in *FAILED* | *CANCELLED* | *TIMEOUT*) die "array tasks failed: $array_state" ;; esac
  n_shards=$(ls "$work/cluster/records" | wc -l)
  [ "$n_shards" = 3 ] || die "expected 3 shard record files, found $n_shards: $(ls "$work/cluster/records")"
}
submit_and_wait

say "running the same study locally"
"$bin" study "${study[@]}" --threads 2 --progress quiet --out "$work/local" >&2

diffs=0
for f in summary.csv fig10.csv report.md fig9.png fig10.png; do
  [ -s "$work/local/$f" ] || die "the local study wrote no $f"
  [ -s "$work/cluster/$f" ] || die "the Slurm study wrote no $f"
  if cmp -s "$work/local/$f" "$work/cluster/$f"; then
    say "identical: $f"
  else
    say "DIFFERENT: $f"
    diffs=$((diffs + 1))
  fi
done
[ $diffs = 0 ] || die "$diffs summary file(s) differ between the Slurm and the local study"

# A lost shard (its records deleted, as after a node failure) and the same submission again:
# only that shard's runs are redone, and the summaries are the same again.
say "resubmitting after losing shard 1's records"
rm -f "$work/cluster/records/shard-1-of-3.jsonl" "$work/cluster/summary.csv" "$work/cluster/logs/"*.out
submit_and_wait
grep -q "0 runs done now, 2 skipped" "$work/cluster/logs/shard-0.out" || die "shard 0 redid runs on resubmission"
grep -q "1 runs done now, 0 skipped" "$work/cluster/logs/shard-1.out" || die "shard 1 did not redo its run"
for f in summary.csv fig10.csv report.md fig9.png fig10.png; do
  cmp -s "$work/local/$f" "$work/cluster/$f" || die "$f differs after the resubmission"
done
say "resubmission redid only the missing run; summaries identical again"
say "OK: the 3-shard Slurm study and the local study have byte-identical summaries"
