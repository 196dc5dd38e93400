#!/usr/bin/env bash
# The scaling table of docs/distributed.md: one campaign spec run as one
# process (1 and 2 threads), as 2 MPI ranks of 1 thread, and as 2 shards run
# side by side then merged, for a few sample counts. Prints a Markdown table
# of wall times and sims/s, and checks that every variant wrote the same
# samples.csv as the one-process run.
#
#   bench/distributed_scaling.sh build/cli/ftclab examples/mc/paper-robustness.json 250 1000 2000
set -euo pipefail
ftclab="$1"
spec="$2"
shift 2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpirun=(mpirun --allow-run-as-root --oversubscribe --bind-to none)

runs() { jq .runs "$1/summary.json"; }
timed() {  # timed CMD...: wall seconds of the whole command (process start-up included)
  local t0 t1
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  awk -v a="$t1" -v b="$t0" 'BEGIN { print a - b }'
}

echo "| samples | runs | 1 process, 1 thread | 1 process, 2 threads | 2 ranks x 1 thread | 2 shards x 1 thread + merge |"
echo "|---|---|---|---|---|---|"
for n in "$@"; do
  t11=$(timed "$ftclab" mc "$spec" --samples "$n" --threads 1 --quiet --out "$work/p1")
  t12=$(timed "$ftclab" mc "$spec" --samples "$n" --threads 2 --quiet --out "$work/p2")
  tr2=$(timed "${mpirun[@]}" -np 2 "$ftclab" mc "$spec" --samples "$n" --threads 1 --quiet --out "$work/r2")
  t0=$(date +%s.%N)
  "$ftclab" mc "$spec" --samples "$n" --threads 1 --quiet --shard 0/2 --out "$work/s0" >/dev/null &
  "$ftclab" mc "$spec" --samples "$n" --threads 1 --quiet --shard 1/2 --out "$work/s1" >/dev/null
  wait
  "$ftclab" merge "$work/s0" "$work/s1" --out "$work/m" >/dev/null
  ts2=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN { print a - b }')
  for d in p2 r2 m; do cmp -s "$work/p1/samples.csv" "$work/$d/samples.csv" || { echo "$d differs" >&2; exit 1; }; done
  r=$(runs "$work/p1")
  cell() { awk -v t="$1" -v r="$r" -v t1="$t11" 'BEGIN { printf "%.2f s (%.0f sims/s, x%.2f)", t, r / t, t1 / t }'; }
  echo "| $n | $r | $(cell "$t11") | $(cell "$t12") | $(cell "$tr2") | $(cell "$ts2") |"
done
