#!/bin/bash
# One shard of a twip study per array task (docs/cluster.md). Submit as
#   sbatch --array=0-$((N-1)) tools/slurm/run_study.sbatch STUDY.yaml OUT [TWIP]
# then, when every task has finished (sbatch --wait, or a job with --dependency=afterok:ID):
#   twip merge -o OUT/merged OUT/shards/*
# Each task runs the README's shard line: shard I+1 of N into OUT/shards/I, with as many
# threads as Slurm gave it (results do not depend on the thread count).
#SBATCH --job-name=twip-study
#SBATCH --cpus-per-task=1
#SBATCH --output=twip-study-%A_%a.out
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=0-(N-1) run_study.sbatch STUDY.yaml OUT [TWIP]" >&2
  exit 2
fi
study=$1
out=$2
twip=${3:-twip}
exec "$twip" run "$study" --quiet --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard $((SLURM_ARRAY_TASK_ID+1))/$SLURM_ARRAY_TASK_COUNT -o "$out/shards/$SLURM_ARRAY_TASK_ID"
