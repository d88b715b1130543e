#!/bin/bash
# One shard of a twip study per array task (docs/cluster.md). Submitted by
#   tools/slurm/submit_study.sh STUDY.yaml OUT        (the array, then a dependent merge)
# or by hand with any array range and step:
#   sbatch --array=0-7 tools/slurm/run_study.sbatch STUDY.yaml OUT [TWIP]
#   sbatch --array=1-15:2 tools/slurm/run_study.sbatch STUDY.yaml OUT [TWIP]
# Array task k of the range MIN-MAX:STEP (SLURM_ARRAY_TASK_COUNT tasks) runs shard
# I = (SLURM_ARRAY_TASK_ID - MIN) / STEP + 1 of N = SLURM_ARRAY_TASK_COUNT into OUT/shards/I,
# with --jobs SLURM_CPUS_PER_TASK threads (the results do not depend on the thread count).
# TWIP: the twip executable, default `twip` on PATH (pip install, the .deb, cmake --install).
#
# Resource defaults: override on the command line (sbatch --time=4:00:00 --mem=8G
# --cpus-per-task=8 ...) or edit these lines. One shard's memory does not grow with its number
# of runs (~15-20 MB per thread for the shipped studies, more for long full-model runs).
#SBATCH --job-name=twip-study
#SBATCH --time=01:00:00
#SBATCH --mem=2G
#SBATCH --cpus-per-task=2
#SBATCH --output=twip-study-%A_%a.out
set -euo pipefail
die() { echo "run_study.sbatch: error: $*" >&2; exit 2; }
[ $# -ge 2 ] && [ $# -le 3 ] ||
  die "usage: sbatch --array=MIN-MAX[:STEP] run_study.sbatch STUDY.yaml OUT [TWIP]"
study=$1
out=$2
twip=${3:-twip}

# Every variable this script reads, checked before anything runs: a message, never a bash error.
whole() {  # whole NAME: the variable NAME holds a whole number
  local value=${!1:-}
  [ -n "$value" ] || die "$1 is not set: submit this script as a job array" \
    "(sbatch --array=MIN-MAX[:STEP] ..., or tools/slurm/submit_study.sh)"
  [[ $value =~ ^[0-9]+$ ]] || die "$1 is '$value', not a whole number"
}
for name in SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_MAX SLURM_ARRAY_TASK_COUNT; do
  whole "$name"
done
id=$((10#$SLURM_ARRAY_TASK_ID)) min=$((10#$SLURM_ARRAY_TASK_MIN))
max=$((10#$SLURM_ARRAY_TASK_MAX)) count=$((10#$SLURM_ARRAY_TASK_COUNT))
step=${SLURM_ARRAY_TASK_STEP:-1}
[[ $step =~ ^[0-9]+$ ]] && [ "$((10#$step))" -ge 1 ] || die "SLURM_ARRAY_TASK_STEP is '$step', not a whole number >= 1"
step=$((10#$step))
# One range MIN-MAX:STEP: its task count is (MAX - MIN) / STEP + 1. A list (--array=1,4,9) is
# refused: its ids do not say which shard each task is.
if [ $(((max - min) / step + 1)) -ne "$count" ] || [ $(((id - min) % step)) -ne 0 ] ||
   [ "$id" -lt "$min" ] || [ "$id" -gt "$max" ]; then
  die "the array is not one range MIN-MAX[:STEP] (task $id of $min-$max:$step, $count tasks):" \
    "submit --array=MIN-MAX[:STEP], e.g. --array=0-$((count - 1))"
fi
shard=$(((id - min) / step + 1))
jobs=()
if [ -n "${SLURM_CPUS_PER_TASK:-}" ]; then
  whole SLURM_CPUS_PER_TASK
  jobs=(--jobs "$SLURM_CPUS_PER_TASK")
fi  # else twip uses the CPUs it may run on (affinity, cgroup quota)
command -v "$twip" >/dev/null ||
  die "twip executable '$twip' not found: put twip on PATH or give its path as the third argument"
[ -r "$study" ] || die "study file '$study' not readable"
echo "run_study.sbatch: array task $id ($min-$max:$step) = shard $shard/$count -> $out/shards/$shard" >&2
exec "$twip" run "$study" --quiet "${jobs[@]}" --shard "$shard/$count" -o "$out/shards/$shard"
