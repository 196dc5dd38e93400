#!/usr/bin/env bash
# SIMD lanes end to end: `ftclab --version` and /health name the target; an
# FTCLAB_SIMD the CPU lacks, or an unknown one, is refused (exit 2); a
# campaign's rows are the same bytes on every available target, with 1 and 2
# threads, across MPI ranks when built, and equal to --replay's lone run.
set -u
ftclab="$1"
mpi="${2:-OFF}"
work=$(mktemp -d)
here="$(dirname "${BASH_SOURCE[0]}")"
source "$here/../check.sh"
source "$here/../serve.sh"
trap 'serve_cleanup; rm -rf "$work"' EXIT

version=$("$ftclab" --version)
check "--version names the simd target" grep -q '^simd: [a-z0-9]* ([0-9] lanes per register; available: scalar' <<<"$version"
available=$(sed -n 's/.*available: \(.*\))$/\1/p' <<<"$version" | tr -d ',')
active=$(sed -n 's/^simd: \([a-z0-9]*\) .*/\1/p' <<<"$version")
check "the default target is the widest available" test "$active" = "$(awk '{print $NF}' <<<"$available")"
FTCLAB_SIMD=scalar "$ftclab" --version | grep -q '^simd: scalar (1 lanes'
check "FTCLAB_SIMD forces the target" test $? -eq 0

cat >"$work/scenario.json" <<'JSON'
{"controller": {"type": "aftc"}, "simulation": {"duration": 2.0, "dt": 0.002}, "evaluation": {"settle_time": 1.0},
 "faults": [{"actuator": 0, "start": 1.0, "effectiveness": 0.5, "kind": "ramp", "duration": 0.3}],
 "sensors": {"angle_noise_std": 1e-4, "rate_noise_std": 1e-3}}
JSON
FTCLAB_SIMD=avx9 "$ftclab" simulate "$work/scenario.json" >/dev/null 2>"$work/err"
check "an unknown FTCLAB_SIMD exits 2" test $? -eq 2
check "... naming the variable" grep -q 'FTCLAB_SIMD=avx9' "$work/err"

cat >"$work/campaign.json" <<'JSON'
{
  "scenario_file": "scenario.json",
  "controllers": ["aftc", "ntsmc", "ctc", "pd"],
  "samples": 19,
  "seed": 11,
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/0/start", "distribution": "uniform", "low": 0.2, "high": 1.8},
    {"path": "/plant/base_mass_scale", "distribution": "uniform", "low": 0.8, "high": 1.2},
    {"path": "/disturbance/amplitude/1", "distribution": "uniform", "low": 0, "high": 0.5}
  ],
  "noise_seed": "per_sample"
}
JSON
FTCLAB_SIMD=scalar "$ftclab" mc "$work/campaign.json" --threads 1 --quiet --out "$work/scalar" >/dev/null
check "mc exits 0 on the scalar target" test $? -eq 0
for t in $available; do
  for threads in 1 2; do
    FTCLAB_SIMD=$t "$ftclab" mc "$work/campaign.json" --threads $threads --quiet --out "$work/$t$threads" >/dev/null
    check "rows on $t with $threads threads equal the scalar target's" cmp -s "$work/scalar/samples.csv" "$work/$t$threads/samples.csv"
  done
done
if [ "$mpi" = ON ] && command -v mpirun >/dev/null; then
  mpirun --allow-run-as-root --oversubscribe -np 2 "$ftclab" mc "$work/campaign.json" --threads 1 --quiet \
    --out "$work/mpi" >/dev/null 2>"$work/mpi.err"
  check "mpirun rows equal one process" cmp -s "$work/scalar/samples.csv" "$work/mpi/samples.csv"
fi
# A sample in a lane equals its lone run (--replay runs simulate()).
for c in aftc ntsmc; do
  "$ftclab" mc "$work/campaign.json" --replay 7 --controller $c >"$work/replay_$c.json"
  python3 - "$work/replay_$c.json" "$work/$active""2/samples.csv" $c <<'PY' >"$work/cmp_$c"
import csv, json, sys
replay = json.load(open(sys.argv[1]))
metrics = replay.get("metrics", replay)
row = next(r for r in csv.DictReader(open(sys.argv[2])) if r["sample"] == "7" and r["controller"] == sys.argv[3])
bad = [k for k, v in metrics.items() if k in row and isinstance(v, float) and float(row[k]) != v]
print("same" if not bad else "differ: " + ", ".join(bad))
PY
  check "$c: a lane's row equals --replay's lone run" grep -q '^same$' "$work/cmp_$c"
done

if "$ftclab" serve --help >/dev/null 2>&1; then
  serve_start "$work/serve.log" --data "$work/data" --workers 1
  api /health >"$work/health.json"
  check "/health names the simd target" test "$(jq -r .simd.target "$work/health.json")" = "$active"
  check "/health lists the available targets" test "$(jq -r '.simd.available | join(" ")' "$work/health.json")" = "$available"
  serve_stop
fi
echo "$pass passed, $failures failed"
test "$failures" -eq 0
