#!/bin/bash
# The merge after a study's job array (docs/cluster.md): twip merge -o OUT/merged OUT/shards/*.
# Submitted by tools/slurm/submit_study.sh with --dependency=afterok:ARRAY_JOB, or by hand:
#   sbatch --dependency=afterok:ARRAY_JOB tools/slurm/merge_study.sbatch OUT [TWIP]
# Resource defaults (override on the sbatch command line or edit): the merge reads runs.csv
# whole (~1 KB per run) and draws the report's figures on one CPU.
#SBATCH --job-name=twip-merge
#SBATCH --time=00:30:00
#SBATCH --mem=4G
#SBATCH --cpus-per-task=1
#SBATCH --output=twip-merge-%j.out
set -euo pipefail
die() { echo "merge_study.sbatch: error: $*" >&2; exit 2; }
[ $# -ge 1 ] && [ $# -le 2 ] || die "usage: sbatch [--dependency=afterok:ID] merge_study.sbatch OUT [TWIP]"
out=$1
twip=${2:-twip}
command -v "$twip" >/dev/null ||
  die "twip executable '$twip' not found: put twip on PATH or give its path as the second argument"
shopt -s nullglob
shards=("$out"/shards/*)
[ ${#shards[@]} -gt 0 ] || die "no shard folders in $out/shards (did the array run?)"
exec "$twip" merge -o "$out/merged" "${shards[@]}"
