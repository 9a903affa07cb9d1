#!/bin/bash
# One shard of a firefront study, as one task of a Slurm job array.
#
# Submit with slurm/submit.sh (which also queues the merge job), or by hand:
#   FIREFRONT_BIN=$PWD/target/release/firefront \
#   sbatch --array=0-7 --cpus-per-task=4 slurm/study-array.sbatch --out /shared/study1 \
#          --historical A,B,C --uavs 1,2,3,4,5 --runs 50 --seed 1
# Arguments are passed to `firefront study` unchanged. With no --shard flag the task takes
# shard K/N from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (offset and step removed), so all
# tasks may share one --out directory; threads default to SLURM_CPUS_PER_TASK. Each task packs
# total_runs / N runs. A task that died (node failure, time limit, scancel) is resumed by
# resubmitting the same array: every task then does only its runs that are missing.
#SBATCH --job-name=firefront-study
#SBATCH --cpus-per-task=2
#SBATCH --open-mode=append
set -euo pipefail
bin=${FIREFRONT_BIN:-firefront}
echo "firefront study: task ${SLURM_ARRAY_TASK_ID:-?} of array ${SLURM_ARRAY_JOB_ID:-?} on $(hostname -s), ${SLURM_CPUS_PER_TASK:-?} CPU(s)"
exec "$bin" study --progress lines "$@"
