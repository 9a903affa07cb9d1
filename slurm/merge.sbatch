#!/bin/bash
# Merge the shards of a firefront study and write summary.csv, fig9.png, fig10.png, report.md.
# Queued by slurm/submit.sh with --dependency=afterok:<array job>, so it starts only when every
# shard succeeded. Arguments go to `firefront merge` unchanged (e.g. the study directory).
#SBATCH --job-name=firefront-merge
#SBATCH --cpus-per-task=1
#SBATCH --open-mode=append
set -euo pipefail
bin=${FIREFRONT_BIN:-firefront}
exec "$bin" merge "$@"
