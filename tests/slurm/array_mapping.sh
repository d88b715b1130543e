#!/usr/bin/env bash
# tools/slurm/run_study.sbatch without Slurm (docs/cluster.md): the shard each array task runs
# for ranges with and without a step, and the messages for a broken environment. A stub twip
# prints its arguments. Runs anywhere (no daemons); exit 0 / 1.
set -uo pipefail
src=$(realpath "${1:-$(dirname "$0")/../..}")
script=$src/tools/slurm/run_study.sbatch
work=$(mktemp -d /tmp/twip-array.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "twip array test: FAILED: $*"; exit 1; }
printf '#!/bin/sh\necho "$@"\n' >"$work/twip" && chmod +x "$work/twip"
touch "$work/study.yaml"
clean_env=(env -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_MIN -u SLURM_ARRAY_TASK_MAX
           -u SLURM_ARRAY_TASK_STEP -u SLURM_ARRAY_TASK_COUNT -u SLURM_CPUS_PER_TASK)
# task ID MIN MAX STEP COUNT [CPUS] => the stub's command line
task() {
  local vars=(SLURM_ARRAY_TASK_ID="$1" SLURM_ARRAY_TASK_MIN="$2" SLURM_ARRAY_TASK_MAX="$3"
              SLURM_ARRAY_TASK_STEP="$4" SLURM_ARRAY_TASK_COUNT="$5")
  [ $# -ge 6 ] && vars+=(SLURM_CPUS_PER_TASK="$6")
  "${clean_env[@]}" "${vars[@]}" bash "$script" "$work/study.yaml" OUT "$work/twip" 2>"$work/err"
}
expect() {  # expect "ARGS..." WANT: the shard and threads the task runs
  local got
  got=$(task "${@:2}") || fail "task ${*:2}: exit $?: $(cat "$work/err")"
  [ "$got" = "run $work/study.yaml --quiet $1" ] || fail "task ${*:2}: ran '$got', want '$1'"
}
# --array=1-8:2: ids 1 3 5 7 are shards 1..4 of 4 (the old script ran --shard 2/4 .. 8/4).
expect "--jobs 2 --shard 1/4 -o OUT/shards/1" 1 1 7 2 4 2
expect "--jobs 2 --shard 2/4 -o OUT/shards/2" 3 1 7 2 4 2
expect "--jobs 2 --shard 4/4 -o OUT/shards/4" 7 1 7 2 4 2
# --array=1-8 (was --shard 9/8 and exit 2), --array=0-3, a 3-step from 10, one task.
expect "--jobs 1 --shard 8/8 -o OUT/shards/8" 8 1 8 1 8 1
expect "--jobs 1 --shard 1/4 -o OUT/shards/1" 0 0 3 1 4 1
expect "--jobs 4 --shard 3/3 -o OUT/shards/3" 16 10 16 3 3 4
expect "--jobs 1 --shard 1/1 -o OUT/shards/1" 5 5 5 1 1 1
# No SLURM_CPUS_PER_TASK: no --jobs (twip takes the CPUs it may run on).
expect "--shard 2/2 -o OUT/shards/2" 1 0 1 1 2
# Broken environments: exit 2 and a message naming the variable, never a bash error.
refuse() {  # refuse PATTERN ENV-ASSIGNMENTS...
  local pattern=$1; shift
  "${clean_env[@]}" "$@" bash "$script" "$work/study.yaml" OUT "$work/twip" >"$work/out" 2>"$work/err"
  local status=$?
  [ $status -eq 2 ] || fail "$*: exit $status, want 2 ($(cat "$work/err"))"
  grep -q -- "$pattern" "$work/err" || fail "$*: message '$(cat "$work/err")' lacks '$pattern'"
  grep -q "line [0-9]*:" "$work/err" && fail "$*: a bash error: $(cat "$work/err")"
  [ -s "$work/out" ] && fail "$*: ran twip"
  return 0
}
refuse "SLURM_ARRAY_TASK_ID is not set"
refuse "SLURM_ARRAY_TASK_COUNT is not set" SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=3
refuse "SLURM_ARRAY_TASK_ID is 'x'" SLURM_ARRAY_TASK_ID=x SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=3 SLURM_ARRAY_TASK_COUNT=4
refuse "not one range" SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=9 SLURM_ARRAY_TASK_COUNT=3
refuse "SLURM_CPUS_PER_TASK is 'two'" SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=0 SLURM_ARRAY_TASK_COUNT=1 SLURM_CPUS_PER_TASK=two
refuse "SLURM_ARRAY_TASK_STEP is '0'" SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=0 SLURM_ARRAY_TASK_COUNT=1 SLURM_ARRAY_TASK_STEP=0
"${clean_env[@]}" SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=0 SLURM_ARRAY_TASK_COUNT=1 \
  bash "$script" "$work/study.yaml" OUT /nonexistent/twip 2>"$work/err"
[ $? -eq 2 ] && grep -q "twip executable '/nonexistent/twip' not found" "$work/err" || fail "a missing twip: $(cat "$work/err")"
echo "twip array test: every range and step maps to shards 1..N; broken environments refused with a message"
