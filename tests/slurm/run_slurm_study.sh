#!/usr/bin/env bash
# A real Slurm job array on this one machine (issue 14, part 3; docs/cluster.md).
#
#   tests/slurm/run_slurm_study.sh TWIP_BINARY [SOURCE_DIR]
#
# As root: writes a single-node slurm.conf in a fresh temporary folder, starts a private munged
# (its own key and socket, so a system munged is not touched), slurmctld and slurmd, submits a
# tiny study with tools/slurm/submit_study.sh --array 1-8:2 --wait (a stepped array: shards
# 1..4 of 4, and the merge job it submits with --dependency=afterok), checks the merge started
# after the array ended, and compares the merge job's folder byte for byte with an unsharded
# run. It stops exactly the daemons it started (by process id) and removes the
# folder. Exit 0: identical; 1: failed; 77 (ctest SKIP_RETURN_CODE): Slurm cannot run here,
# with the reason printed. Every wait has a timeout, so it cannot hang.
set -uo pipefail
twip=$(realpath "${1:?usage: run_slurm_study.sh TWIP_BINARY [SOURCE_DIR]}")
src=$(realpath "${2:-$(dirname "$0")/../..}")
t_start=$(date +%s.%N)

skip() { echo "twip slurm test: SKIPPED: $*"; exit 77; }
fail() { echo "twip slurm test: FAILED: $*"; exit 1; }
log() { echo "twip slurm test: [$(date +%T.%3N)] $*"; }

[ "$(id -u)" = 0 ] || skip "needs root to start slurmctld/slurmd (running as $(id -un))"
for program in munged mungekey slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$program" >/dev/null || skip "$program missing (Debian packages slurm-wlm, munge)"
done

work=$(mktemp -d /tmp/twip-slurm.XXXXXX)
chmod 700 "$work"
pids=()
cleanup() {
  local pid
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid=${pids[i]}
    kill "$pid" 2>/dev/null || continue
    # Up to 10 s for a clean exit, then SIGKILL: the test never leaves a daemon behind.
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  [ ${#pids[@]} -gt 0 ] && log "stopped daemons ${pids[*]}"
  [ -n "${TWIP_SLURM_KEEP:-}" ] && log "kept $work" || rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Prints a daemon's log when it failed to start; the caller skips (it is this machine, not twip).
daemon_log() { echo "--- $1"; tail -n 20 "$1" 2>/dev/null; }

# ---------------------------------------------------------------- munge (private key + socket)
mungekey --create --keyfile="$work/munge.key" >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge.key"
munged --foreground --force --key-file="$work/munge.key" --socket="$work/munge.socket" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munged.seed" \
  >"$work/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do [ -S "$work/munge.socket" ] && break; sleep 0.1; done
[ -S "$work/munge.socket" ] || { daemon_log "$work/munged.log"; cat "$work/munged.out"; skip "munged did not start"; }

# ---------------------------------------------------------------- slurm.conf (one node, 2 CPUs)
host=$(hostname -s)
# Ports from this process id: two runs at once (or a system Slurm) do not collide.
port=$((20000 + ($$ % 10000) * 2))
mkdir -p "$work/state" "$work/spool"
# The node's memory (MB, as slurmd measures it, less a margin): jobs ask for --mem.
mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
cat >"$work/slurm.conf" <<CONF
ClusterName=twiptest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
# No systemd or cgroups in containers: track processes through /proc, bind no tasks.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=$mem_mb State=UNKNOWN
PartitionName=twip Nodes=$host Default=YES MaxTime=10 State=UP
CONF
export SLURM_CONF="$work/slurm.conf"

slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 300); do  # up to 30 s for the node to register
  state=$(timeout 5 sinfo -h -n "$host" -o %t 2>/dev/null | head -n 1)
  [ "$state" = idle ] && break
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null || break 2; done
  sleep 0.1
done
if [ "$state" != idle ]; then
  daemon_log "$work/slurmctld.log"; cat "$work/slurmctld.out"
  daemon_log "$work/slurmd.log"; cat "$work/slurmd.out"
  skip "slurmctld/slurmd did not bring node $host up (state '${state:-none}')"
fi
log "slurm $(sinfo -V | cut -d' ' -f2) up: node $host idle (daemons ${pids[*]})"

# ---------------------------------------------------------------- the study: 8 runs, seconds
cat >"$work/study.yaml" <<STUDY
name: slurm_tiny
robot: $src/models/paper.yaml
models: [reduced]
controllers:
  - {name: lqr, type: lqr, control_dt: 0.002}
scenarios:
  - {name: tilt, x0: {pitch: 0.1}, duration: 0.5, sample_dt: 0.01}
  - {name: push, duration: 0.5, sample_dt: 0.01, disturbances: [{type: impulse, t: 0.1, impulse: 0.05, height: 0.07}]}
sweeps:
  - {param: payload.mass, values: [0, 0.3, 0.6, 0.9]}
trajectories: all
STUDY

# tools/slurm/submit_study.sh: a stepped array (ids 1 3 5 7 = shards 1..4 of 4) and the merge
# job it makes dependent on the array (afterok); --wait returns when the merge has finished.
# Resources override the scripts' defaults (the test partition's MaxTime is 10 min).
ids=$(cd "$work" && timeout 300 "$src/tools/slurm/submit_study.sh" --array 1-8:2 --wait \
  --time 00:05:00 --mem 200M --cpus-per-task 1 --merge-time 00:05:00 --merge-mem 200M \
  --twip "$twip" "$work/study.yaml" "$work/out")
status=$?
for f in "$work"/out/twip-*.out; do [ -s "$f" ] && { echo "--- $f"; cat "$f"; }; done
[ $status -eq 0 ] || { daemon_log "$work/slurmctld.log"; daemon_log "$work/slurmd.log"; fail "submit_study.sh --wait exit $status"; }
read -r array_job merge_job <<<"$ids"
log "array job $array_job and merge job $merge_job finished: shards $(ls "$work/out/shards" | tr '\n' ' ')"
[ "$(ls "$work/out/shards" | sort | tr '\n' ' ')" = "1 2 3 4 " ] || fail "shards $(ls "$work/out/shards"), want 1 2 3 4"
for shard in 1 2 3 4; do
  grep -q "shard $shard/4" "$work"/out/twip-study-*.out || fail "no array task ran shard $shard/4"
done
# The merge job waited for the array: it started after every array task ended.
merge_start=$(scontrol -o show job "$merge_job" | grep -o 'StartTime=[^ ]*' | cut -d= -f2)
array_end=$(scontrol -o show job "$array_job" | grep -o 'EndTime=[^ ]*' | cut -d= -f2 | sort | tail -n 1)
log "merge job: start $merge_start, last array task end $array_end"
[ -n "$merge_start" ] && [ -n "$array_end" ] && [[ ! $merge_start < $array_end ]] ||
  fail "the merge job started ($merge_start) before the array ended ($array_end)"
[ -s "$work/out/merged/runs.csv" ] || fail "the merge job wrote no merged/runs.csv"

timeout 120 "$twip" run "$work/study.yaml" -o "$work/whole" --jobs 2 --quiet || fail "unsharded twip run"
diff -r "$work/whole" "$work/out/merged" || fail "the merge job's folder differs from the unsharded run"
log "cmp: $(find "$work/whole" -type f | wc -l) files of the merged job array identical to the unsharded run"
log "wall time $(awk -v a="$t_start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
