#!/bin/bash
# Submits a twip study to Slurm: the job array (run_study.sbatch, one shard per task) and a
# merge job (merge_study.sbatch) that starts only when every task succeeded
# (--dependency=afterok). docs/cluster.md.
#
#   tools/slurm/submit_study.sh [options] STUDY.yaml OUT
#     -n, --shards N        N array tasks 0..N-1 (default 8)
#     --array SPEC          the array instead, any range and step: 1-8, 0-30:3, 0-99%10
#     --twip PATH           the twip executable for the jobs (default: twip on PATH here)
#     --time T --mem M --cpus-per-task C   each array task's resources (default: the
#                           #SBATCH lines of run_study.sbatch: 01:00:00, 2G, 2)
#     --merge-time T --merge-mem M         the merge job's (default 00:30:00, 4G)
#     --partition P --account A            passed to both jobs
#     --wait                wait for the merge job to finish; exit with its status
#     --sbatch-arg ARG      any other sbatch argument, for both jobs (repeatable)
# Prints the array and merge job ids; OUT/merged is the merged study.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
die() { echo "submit_study.sh: error: $*" >&2; exit 2; }
shards=8 array="" twip="" wait=()
array_args=() merge_args=() common=()
need() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case $1 in
    -n|--shards) need "$@"; shards=$2; shift 2 ;;
    --array) need "$@"; array=$2; shift 2 ;;
    --twip) need "$@"; twip=$2; shift 2 ;;
    --time|--mem|--cpus-per-task) need "$@"; array_args+=("$1=$2"); shift 2 ;;
    --merge-time|--merge-mem) need "$@"; merge_args+=("--${1#--merge-}=$2"); shift 2 ;;
    --partition|--account) need "$@"; common+=("$1=$2"); shift 2 ;;
    --sbatch-arg) need "$@"; common+=("$2"); shift 2 ;;
    --wait) wait=(--wait); shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    --) shift; break ;;
    -*) die "unknown option $1 (--help)" ;;
    *) break ;;
  esac
done
[ $# -eq 2 ] || die "usage: submit_study.sh [options] STUDY.yaml OUT (--help)"
study=$(realpath "$1") || die "study file '$1' not found"
[ -r "$study" ] || die "study file '$study' not readable"
mkdir -p "$2"
out=$(realpath "$2")
if [ -z "$array" ]; then
  [[ $shards =~ ^[0-9]+$ ]] && [ "$shards" -ge 1 ] || die "--shards '$shards' is not a whole number >= 1"
  array=0-$((shards - 1))
fi
[[ $array =~ ^[0-9]+(-[0-9]+(:[0-9]+)?)?(%[0-9]+)?$ ]] ||
  die "--array '$array' is not one range MIN[-MAX[:STEP]][%LIMIT]"
if [ -z "$twip" ]; then
  twip=$(command -v twip) || die "no twip on PATH: give --twip PATH"
fi
twip=$(realpath "$twip")
[ -x "$twip" ] || die "--twip '$twip' is not executable"
command -v sbatch >/dev/null || die "sbatch not found (is this a Slurm login node?)"
"$twip" run "$study" --dump >/dev/null || die "twip refuses the study $study (see above)"

array_job=$(sbatch --parsable "${common[@]}" "${array_args[@]}" --array="$array" \
  --output="$out/twip-study-%A_%a.out" "$here/run_study.sbatch" "$study" "$out" "$twip")
array_job=${array_job%%;*}  # "id;cluster" on multi-cluster sites
echo "submit_study.sh: array job $array_job (--array=$array) -> $out/shards" >&2
set +e
merge_job=$(sbatch --parsable "${wait[@]}" "${common[@]}" "${merge_args[@]}" \
  --dependency=afterok:"$array_job" --kill-on-invalid-dep=yes \
  --output="$out/twip-merge-%j.out" "$here/merge_study.sbatch" "$out" "$twip")
status=$?
set -e
merge_job=${merge_job%%;*}
echo "submit_study.sh: merge job ${merge_job:-?} (afterok:$array_job) -> $out/merged" >&2
echo "$array_job $merge_job"
exit $status
