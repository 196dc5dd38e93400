#!/usr/bin/env bash
# Smoke test of scripts/slurm-cluster: a real single-node Slurm cluster comes up
# in a temporary folder, runs a job array and a job that depends on it, cancels
# a long job, and goes down again (always, by the trap). Exit 77 (skip) when
# Slurm is not installed (scripts/install-deps installs it). Needs root.
set -euo pipefail

command -v sbatch >/dev/null 2>&1 || { echo "cluster_smoke: sbatch not installed, skipping"; exit 77; }

here="$(cd "$(dirname "$0")" && pwd)"
cluster="$here/../../scripts/slurm-cluster"
tmp="$(mktemp -d /tmp/ftclab-slurm.XXXXXX)"
state="$tmp/state"
work="$tmp/work"
mkdir -p "$work"

cleanup() {
  local rc=$?
  "$cluster" down "$state" || rc=1
  if [ "$rc" -eq 0 ]; then rm -rf "$tmp"; else echo "cluster_smoke: kept $tmp" >&2; fi
  exit "$rc"
}
trap cleanup EXIT

fail() { echo "cluster_smoke: FAIL: $*" >&2; exit 1; }

# Polls until `squeue` (pending, running, completing jobs) no longer lists $1.
wait_gone() {
  local i
  for i in $(seq 1 300); do
    [ -z "$(squeue -h -j "$1" -o %i 2>/dev/null)" ] && return 0
    sleep 0.1
  done
  fail "job $1 still queued after 30 s: $(squeue -h -j "$1" -o '%i %T %r')"
}

"$cluster" up "$state"
eval "$("$cluster" env "$state")"
[ "$(sinfo -h -o %t)" = idle ] || fail "node not idle"
cd "$work"

array="$(sbatch --parsable --array=0-3 --output="$work/shard-%a.log" \
  --wrap 'echo $SLURM_ARRAY_TASK_ID > out.$SLURM_ARRAY_TASK_ID; echo shard $SLURM_ARRAY_TASK_ID')"
[[ "$array" =~ ^[0-9]+$ ]] || fail "sbatch --parsable printed '$array'"
dep="$(sbatch --parsable --dependency=afterok:"$array" --output="$work/dep.log" \
  --wrap 'cat out.0 out.1 out.2 out.3 | tr -d "\n"')"
wait_gone "$array"
wait_gone "$dep"

for i in 0 1 2 3; do
  [ "$(cat "out.$i")" = "$i" ] || fail "out.$i"
  [ "$(cat "shard-$i.log")" = "shard $i" ] || fail "shard-$i.log: $(cat "shard-$i.log")"
done
[ "$(cat dep.log)" = 0123 ] || fail "dependent job printed '$(cat dep.log)'"
# Finished jobs stay known to slurmctld for MinJobAge (600 s).
[ "$(squeue -h -t all -j "${array}_2" -o '%i %T')" = "${array}_2 COMPLETED" ] || fail "squeue of ${array}_2"
scontrol show job "$dep" | grep -q 'JobState=COMPLETED' || fail "scontrol show job $dep"
scontrol show job "$dep" | grep -q 'ExitCode=0:0' || fail "exit code of $dep"

# A command that does not exist: FAILED with exit code 127.
bad="$(sbatch --parsable --output="$work/bad.log" --wrap '/nonexistent/ftclab')"
wait_gone "$bad"
[ "$(squeue -h -t all -j "$bad" -o '%T %r')" = "FAILED NonZeroExitCode" ] || fail "state of $bad"
scontrol show job "$bad" | grep -q 'ExitCode=127:0' || fail "exit code of $bad"
grep -q 'not found' bad.log || fail "bad.log: $(cat bad.log)"

# A long job, cancelled while it runs.
long="$(sbatch --parsable --wrap 'sleep 600 & echo $! > long.pid; wait')"
for i in $(seq 1 300); do
  [ "$(squeue -h -j "$long" -o %T)" = RUNNING ] && [ -s long.pid ] && break
  sleep 0.1
done
[ "$(squeue -h -j "$long" -o %T)" = RUNNING ] || fail "job $long not running"
scancel "$long"
wait_gone "$long"
[ "$(squeue -h -t all -j "$long" -o '%T')" = CANCELLED ] || fail "state of $long"
[ -z "$(squeue -h -j "$long" -o %i)" ] || fail "squeue still lists $long"
for i in $(seq 1 50); do kill -0 "$(cat long.pid)" 2>/dev/null || break; sleep 0.1; done
! kill -0 "$(cat long.pid)" 2>/dev/null || fail "the cancelled job's sleep still runs"

echo "cluster_smoke: OK"
