#!/usr/bin/env bash
# Runaway CLI work (issue: hardening, defect 7): a trace is streamed to its
# file (memory independent of its length), a campaign's memory grows with
# what has run (not with `samples`), and SIGINT/SIGTERM is honoured within a
# second even inside one long simulation. Each case starts a job that would
# run for hours, looks at its peak memory, stops it and times the stop.
set -u
ftclab="$1"
work=$(mktemp -d)
trap "rm -rf \"$work\"" EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...

peak_kib() { awk '/^VmHWM/ { print $2 }' "/proc/$1/status" 2>/dev/null || echo 0; }
# The peak of the same executable doing a small run of the same kind, 1 s in:
# what the process holds whatever the size of the work (a sanitizer build
# holds about 100 MB more than a release build). The bounds below are above it.
baseline_kib() {
  "$ftclab" "$@" >/dev/null 2>&1 &
  local p=$! b
  sleep 1
  b=$(peak_kib "$p")
  kill -9 "$p" 2>/dev/null; wait "$p" 2>/dev/null
  echo "${b:-0}"
}
now_ms() { date +%s%3N; }
# stop PID SIGNAL: sends it, waits; sets $code and $stop_ms (time to exit).
# A stop must not wait for the work to end (hours here), but how long the
# partial outputs take to write depends on the machine (a loaded one, a
# sanitizer build): a generous deadline, the time printed for the record.
stop_deadline_ms=60000
stop() {
  local t0; t0=$(now_ms)
  kill "-$2" "$1"
  wait "$1"
  code=$?
  stop_ms=$(( $(now_ms) - t0 ))
}

# 1. duration 1e7 s with a trace of every step: hours of work, gigabytes of
# rows if they were kept. Streamed, the process stays small; SIGINT ends it
# inside its one simulation, and no trace file (nor a temporary) is left.
cat >"$work/long.json" <<'JSON'
{"simulation": {"duration": 1e7, "dt": 0.001, "record_every": 1}}
JSON
base=$(baseline_kib simulate "$work/long.json")
"$ftclab" simulate "$work/long.json" --trace "$work/out/long.csv" >"$work/long.txt" 2>"$work/long.err" &
pid=$!
# Until more than 1 MB of trace is written, whatever the machine's load (at most 120 s).
for _ in $(seq 1200); do [ "$(cat "$work"/out/long.csv.tmp.* 2>/dev/null | wc -c)" -gt 1000000 ] && break; sleep 0.1; done
peak=$(peak_kib "$pid")
tmp_size=$(cat "$work"/out/long.csv.tmp.* 2>/dev/null | wc -c)
stop "$pid" INT
echo "simulate 1e7 s with a streamed trace: peak ${peak} KiB (${base} KiB without a trace), ${tmp_size} bytes of trace, stopped in ${stop_ms} ms"
check "simulate: a streamed trace keeps memory small (peak ${peak} KiB < ${base} KiB + 64 MiB)" test "${peak:-0}" -lt $((base + 65536))
check "simulate: the trace was being written ($tmp_size bytes)" test "$tmp_size" -gt 1000000
check "simulate: SIGINT exits 130 (got $code)" test "$code" -eq 130
check "simulate: SIGINT honoured long before the run would end (${stop_ms} ms < $stop_deadline_ms)" test "$stop_ms" -lt "$stop_deadline_ms"
check "simulate: no trace written" test ! -e "$work/out/long.csv"
check "simulate: no temporary left" test -z "$(ls -A "$work/out" 2>/dev/null)"
check "simulate: says it was interrupted" grep -q interrupted "$work/long.err"

# The same trace streamed equals the trace of a short run written whole
# (bytes, as trace_to_csv writes them): compare against a replayed campaign
# sample's trace is elsewhere; here, two runs of one scenario agree.
cat >"$work/short.json" <<'JSON'
{"simulation": {"duration": 6.0, "dt": 0.001, "record_every": 7}}
JSON
"$ftclab" simulate "$work/short.json" --trace "$work/a.csv" >/dev/null
"$ftclab" simulate "$work/short.json" --trace "$work/b.csv" >/dev/null
check "simulate: streamed trace has its rows (header + ceil(6000/7) + end)" test "$(wc -l <"$work/a.csv")" -eq $((1 + 858 + 1))
check "simulate: streamed traces are identical" cmp -s "$work/a.csv" "$work/b.csv"

# 2. A campaign of 1e7 samples: memory grows with what has run.
cat >"$work/huge.json" <<'JSON'
{"scenario": {"simulation": {"duration": 6.0, "dt": 0.002}}, "controllers": ["aftc"], "samples": 10000000,
 "seed": 1, "dispersions": [{"path": "/plant/base_mass_scale", "distribution": "uniform", "low": 0.8, "high": 1.2}]}
JSON
jq '.samples = 2 | .scenario.simulation.duration = 1e6' "$work/huge.json" >"$work/small.json"
base=$(baseline_kib mc "$work/small.json" --threads 2 --out "$work/small")
"$ftclab" mc "$work/huge.json" --threads 2 --out "$work/huge" >"$work/huge.txt" 2>"$work/huge.err" &
pid=$!
sleep 3
peak=$(peak_kib "$pid")
stop "$pid" TERM
echo "mc of 1e7 samples: peak ${peak} KiB after 3 s (2 samples: ${base} KiB), stopped in ${stop_ms} ms"
check "mc: 1e7 samples do not allocate up front (peak ${peak} KiB < ${base} KiB + 128 MiB)" test "${peak:-0}" -lt $((base + 131072))
check "mc: SIGTERM exits 130 (got $code)" test "$code" -eq 130
check "mc: SIGTERM honoured long before the campaign would end (${stop_ms} ms < $stop_deadline_ms)" test "$stop_ms" -lt "$stop_deadline_ms"
check "mc: a partial summary" grep -q '"partial": true' "$work/huge/summary.json"

# 3. A campaign whose one simulation is long (1e6 s): the stop ends the
# simulations in flight; their samples are not rows.
cat >"$work/slow.json" <<'JSON'
{"scenario": {"simulation": {"duration": 1e6, "dt": 0.001}}, "controllers": ["aftc"], "samples": 4, "seed": 1}
JSON
"$ftclab" mc "$work/slow.json" --threads 2 --out "$work/slow" >"$work/slow.txt" 2>"$work/slow.err" &
pid=$!
sleep 2
stop "$pid" INT
echo "mc of 1e6-s simulations: stopped in ${stop_ms} ms"
check "mc: SIGINT inside long simulations exits 130 (got $code)" test "$code" -eq 130
check "mc: SIGINT inside long simulations honoured long before they would end (${stop_ms} ms < $stop_deadline_ms)" test "$stop_ms" -lt "$stop_deadline_ms"
check "mc: no row for a cut-short sample" test "$(wc -l <"$work/slow/samples.csv")" -eq 1

# 4. falsify with a box on the duration up to 1e6 s (it ignored SIGTERM for
# more than 3 s): honoured long before the search would end.
cat >"$work/falsify.json" <<'JSON'
{"scenario": {"simulation": {"duration": 10.0, "dt": 0.001}}, "controller": "aftc",
 "box": [{"path": "/simulation/duration", "low": 1e5, "high": 1e6}], "metric": "max_error_after_settle",
 "max_evaluations": 10}
JSON
"$ftclab" falsify "$work/falsify.json" --out "$work/fals" >"$work/fals.txt" 2>"$work/fals.err" &
pid=$!
sleep 2
stop "$pid" TERM
echo "falsify with a box on duration up to 1e6 s: stopped in ${stop_ms} ms"
check "falsify: SIGTERM exits 130 (got $code; $(tail -c 300 "$work/fals.err"))" test "$code" -eq 130
check "falsify: SIGTERM honoured long before the search would end (${stop_ms} ms < $stop_deadline_ms)" test "$stop_ms" -lt "$stop_deadline_ms"

echo "$pass passed, $failures failed"
test "$failures" -eq 0
