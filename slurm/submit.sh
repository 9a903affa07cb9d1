#!/bin/bash
# Submit a firefront study as a Slurm job array of N shards plus a merge job (afterok).
#
#   slurm/submit.sh [-n SHARDS] [-c CPUS_PER_TASK] [-s "EXTRA SBATCH FLAGS"] OUT_DIR [study flags...]
#   slurm/submit.sh -n 16 -c 4 /shared/study1 --historical A,B,C --uavs 1,2,3,4,5 --runs 50 --seed 1
#
# OUT_DIR is shared by every task (it must be on a file system all nodes see). The binary is
# $FIREFRONT_BIN, else `firefront` on PATH, else target/release/firefront of this checkout.
# Prints "ARRAY_JOB_ID MERGE_JOB_ID" on the last line. Logs go to OUT_DIR/logs/.
# Resubmitting the same command after a failure runs only the missing runs.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
shards=8
cpus=2
extra=""
while getopts "n:c:s:h" opt; do
  case $opt in
    n) shards=$OPTARG ;;
    c) cpus=$OPTARG ;;
    s) extra=$OPTARG ;;
    h) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "usage: $0 [-n SHARDS] [-c CPUS] [-s SBATCH_FLAGS] OUT_DIR [study flags...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [ $# -lt 1 ]; then
  echo "usage: $0 [-n SHARDS] [-c CPUS] [-s SBATCH_FLAGS] OUT_DIR [study flags...]" >&2
  exit 2
fi
case $shards in '' | *[!0-9]* | 0) echo "-n: shards must be a positive integer (got '$shards')" >&2; exit 2 ;; esac
if [ "$shards" -gt 1000 ]; then
  echo "-n: at most 1000 shards (Slurm's default MaxArraySize is 1001); pack more runs per task" >&2
  exit 2
fi
mkdir -p "$1/logs"
out=$(cd "$1" && pwd)
shift
if [ -z "${FIREFRONT_BIN:-}" ]; then
  FIREFRONT_BIN=$(command -v firefront || true)
  [ -n "$FIREFRONT_BIN" ] || FIREFRONT_BIN="$here/../target/release/firefront"
fi
FIREFRONT_BIN=$(cd "$(dirname "$FIREFRONT_BIN")" && pwd)/$(basename "$FIREFRONT_BIN")
[ -x "$FIREFRONT_BIN" ] || { echo "no firefront binary at $FIREFRONT_BIN (set FIREFRONT_BIN)" >&2; exit 2; }
export FIREFRONT_BIN
# shellcheck disable=SC2086 # $extra is a list of sbatch flags
array=$(sbatch --parsable $extra --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$out/logs/shard-%a.out" "$here/study-array.sbatch" --out "$out" "$@")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable $extra --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$out/logs/merge.out" "$here/merge.sbatch" "$out")
merge=${merge%%;*}
echo "submitted: array job $array ($shards shards of firefront study, $cpus CPU(s) each), merge job $merge (afterok)" >&2
echo "$array $merge"
