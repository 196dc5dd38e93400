#!/usr/bin/env bash
# End-to-end checks of `ftclab mc`: outputs, the table, determinism across
# thread counts, replay equal to the campaign's rows, spec errors (exit 2 with
# the JSON Pointer, nothing written), progress lines, and SIGINT (exit 130,
# consistent partial outputs, no temporary files).
set -u
ftclab="$1"
examples="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
same_field_count() {  # every line of a CSV without quoted fields has as many commas as its header
  awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$1"
}

# A small campaign: 2-s runs, two controllers, scenario in its own file.
cat >"$work/scenario.json" <<'EOF'
{
  "simulation": {"duration": 2.0, "dt": 0.001},
  "evaluation": {"settle_time": 1.0},
  "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}, {"actuator": 1, "start": 0.8, "effectiveness": 0.8}]
}
EOF
cat >"$work/campaign.json" <<'EOF'
{
  "scenario_file": "scenario.json",
  "controllers": ["aftc", "ctc"],
  "samples": 16,
  "seed": 5,
  "sampler": "lhs",
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/1/start", "distribution": "uniform", "low": 0.2, "high": 1.5},
    {"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.8, "high": 1.2}
  ]
}
EOF

"$ftclab" mc "$work/campaign.json" --threads 1 --out "$work/one" >"$work/table.txt" 2>"$work/progress.txt"
check "mc exits 0" test $? -eq 0
check "samples.csv rows" test "$(wc -l <"$work/one/samples.csv")" -eq 33  # header + 16 x 2
check "csv header" grep -q '^sample,controller,/faults/0/effectiveness,/faults/1/start,/plant/base_mass_scale,/simulation/seed,max_error_after_settle,' "$work/one/samples.csv"
check "csv rectangular" same_field_count "$work/one/samples.csv"
check "summary complete" grep -q '"partial": false' "$work/one/summary.json"
check "summary samples_run" grep -q '"samples_run": 16' "$work/one/summary.json"
check "summary has the normalised spec" grep -q '"sampler": "lhs"' "$work/one/summary.json"
check "summary has paired comparisons" grep -q '"a_better"' "$work/one/summary.json"
check "summary has a robustness map" grep -q '"robustness_map"' "$work/one/summary.json"
check "table lists aftc" grep -q '^aftc ' "$work/table.txt"
check "table lists ctc" grep -q '^ctc ' "$work/table.txt"
check "brief line" grep -q '^completed: 16 of 16 samples x 2 controllers = 32 runs' "$work/table.txt"
check "progress line (not a terminal)" grep -q '^mc: 16/16 samples' "$work/progress.txt"
check "no temporary left" test -z "$(ls -a "$work/one" | grep tmp)"

# Determinism: the same rows for 2 threads (and with --quiet no progress).
"$ftclab" mc "$work/campaign.json" --threads 2 --quiet --out "$work/two" >/dev/null 2>"$work/quiet.txt"
check "two threads exit 0" test $? -eq 0
check "identical samples.csv for 1 and 2 threads" cmp -s "$work/one/samples.csv" "$work/two/samples.csv"
check "--quiet prints no progress" test ! -s "$work/quiet.txt"
"$ftclab" mc "$work/campaign.json" --seed 6 --quiet --out "$work/seed6" >/dev/null
check "another seed, other draws" test "$(sed -n 2p "$work/one/samples.csv")" != "$(sed -n 2p "$work/seed6/samples.csv")"

# Replay: the CSV rows of sample 5 are byte-identical to the campaign's.
"$ftclab" mc "$work/campaign.json" --replay 5 --format csv >"$work/replay.csv"
check "replay exits 0" test $? -eq 0
check "replay rows equal the campaign rows" test "$(tail -n +2 "$work/replay.csv")" = "$(grep '^5,' "$work/one/samples.csv")"
"$ftclab" mc "$work/campaign.json" --replay 5 --controller ctc --trace "$work/trace.csv" >"$work/replay.json"
check "replay with a trace exits 0" test $? -eq 0
check "replay json names the sample" grep -q '"sample": 5' "$work/replay.json"
check "replay json has one run" test "$(grep -c '"controller"' "$work/replay.json")" -eq 1
check "replay json is ctc" grep -q '"controller": "ctc"' "$work/replay.json"
check "replay trace written" grep -q '^t,base_angle,' "$work/trace.csv"
ctc_row=$(grep '^5,ctc,' "$work/one/samples.csv")
energy=$(grep '"control_energy"' "$work/replay.json" | sed 's/.*: //; s/,$//')
check "replay json metric equals the row" grep -q ",$energy," <<<"$ctc_row"
"$ftclab" mc "$work/campaign.json" --replay 16 >/dev/null 2>"$work/err.txt"
check "replay out of range exits 2" test $? -eq 2
"$ftclab" mc "$work/campaign.json" --replay 1 --trace "$work/t2.csv" >/dev/null 2>"$work/err.txt"
check "trace with two controllers exits 2" test $? -eq 2
check "trace not written" test ! -e "$work/t2.csv"
"$ftclab" mc "$work/campaign.json" --replay 1 --controller ntsmc >/dev/null 2>"$work/err.txt"
check "controller not in the campaign exits 2" test $? -eq 2

# Invalid specs: exit 2, the path in the message, nothing written.
sed 's/"high": 1.0}/"high": 1.3}/' "$work/campaign.json" >"$work/bad_support.json"
"$ftclab" mc "$work/bad_support.json" --out "$work/bad" >/dev/null 2>"$work/err.txt"
check "support outside the range exits 2" test $? -eq 2
check "support error names both paths" grep -q '/dispersions/0/high: the support reaches 1.3, where /faults/0/effectiveness: must be in \[0, 1\], got 1.3' "$work/err.txt"
check "no output for an invalid spec" test ! -e "$work/bad"
sed 's#/faults/1/start#/faults/2/start#' "$work/campaign.json" >"$work/bad_path.json"
"$ftclab" mc "$work/bad_path.json" --out "$work/bad" >/dev/null 2>"$work/err.txt"
check "missing path exits 2" test $? -eq 2
check "missing path named" grep -q '/dispersions/1/path: no such field in the scenario' "$work/err.txt"
"$ftclab" mc "$work/campaign.json" --samples 0 --out "$work/bad" >/dev/null 2>"$work/err.txt"
check "--samples 0 exits 2" test $? -eq 2
check "--samples 0 names /samples" grep -q '^ftclab: invalid input: /samples: must be in \[1, ' "$work/err.txt"
"$ftclab" mc "$work/campaign.json" --seed -5 --out "$work/bad" >/dev/null 2>"$work/err.txt"
check "--seed -5 exits 2" test $? -eq 2
check "--seed -5 names /seed" grep -q '/seed: must be a non-negative integer, got -5' "$work/err.txt"
"$ftclab" mc "$work/campaign.json" --seed 1.5 --out "$work/bad" >/dev/null 2>&1
check "--seed 1.5 exits 2" test $? -eq 2
"$ftclab" mc "$work/missing.json" >/dev/null 2>&1
check "missing spec file exits 2" test $? -eq 2
echo '{"scenario_file": "nowhere.json"}' >"$work/no_scenario.json"
"$ftclab" mc "$work/no_scenario.json" >/dev/null 2>"$work/err.txt"
check "missing scenario file exits 2" test $? -eq 2
check "missing scenario file named" grep -q '/scenario_file: cannot read scenario file' "$work/err.txt"
"$ftclab" mc "$work/campaign.json" --out /proc/forbidden --quiet >/dev/null 2>&1
check "unwritable output exits 1" test $? -eq 1

# --set on the campaign document, as simulate's on a scenario: a contender
# object added and its gain changed; the outputs are those of the same file
# written out (its normalised spec); a bad value is refused at its pointer,
# nothing written.
"$ftclab" mc "$work/campaign.json" --samples 4 --quiet --out "$work/set" \
  --set '/controllers/1={"name": "ctc_stiff", "type": "ctc", "gains": {"kp": 2.0, "kv": 0.3}}' --set /controllers/1/gains/kv=0.5 \
  --set /scenario/faults/0/start=0.4 >"$work/set.txt" 2>&1
code=$?
check "mc --set exits 0 ($(tail -c 200 "$work/set.txt"))" test $code -eq 0
check "mc --set: the contender's rows" test "$(grep -c '^[0-9]*,ctc_stiff,' "$work/set/samples.csv")" -eq 4
check "mc --set: the contender's gains" test "$(jq -c '.spec.controllers[1].gains' "$work/set/summary.json")" = '{"kp":2,"kv":0.5}'
check "mc --set: the scenario field" test "$(jq '.spec.scenario.faults[0].start' "$work/set/summary.json")" = 0.4
jq '.spec' "$work/set/summary.json" >"$work/set-spec.json"
"$ftclab" mc "$work/set-spec.json" --quiet --out "$work/set-again" >/dev/null 2>&1
check "mc --set: its normalised spec gives the same rows" cmp -s "$work/set/samples.csv" "$work/set-again/samples.csv"
"$ftclab" mc "$work/campaign.json" --quiet --out "$work/bad" --set /controllers/1/gains/kp=1 >/dev/null 2>"$work/err.txt"
check "mc --set into a plain name exits 2" test $? -eq 2
check "mc --set into a plain name is named" grep -q 'invalid input: /controllers/1/gains/kp: ' "$work/err.txt"
"$ftclab" mc "$work/campaign.json" --quiet --out "$work/bad" \
  --set '/controllers/1={"name": "ctc_x", "type": "ctc", "gains": {"kp": -3}}' >/dev/null 2>"$work/err.txt"
check "mc --set out of range exits 2" test $? -eq 2
check "mc --set out of range names the gain" grep -q 'invalid input: /controllers/1/gains/kp: must be >= 0, got -3' "$work/err.txt"
check "mc --set refused writes nothing" test ! -e "$work/bad"

# The shipped example parses (a replay runs one of its samples).
"$ftclab" mc "$examples/mc/paper-robustness.json" --replay 0 --controller aftc >"$work/example.json"
check "example replay exits 0" test $? -eq 0
check "example has twelve dispersed values and a seed" test "$(grep -c '"/' "$work/example.json")" -eq 13

# SIGINT: finished rows and a partial summary, exit 130, nothing half-written.
sed 's/"samples": 16/"samples": 200000/' "$work/campaign.json" >"$work/long.json"
"$ftclab" mc "$work/long.json" --threads 2 --out "$work/int" >"$work/int.txt" 2>"$work/int_err.txt" &
pid=$!
for _ in $(seq 1200); do  # wait until samples have finished (a progress line counting some), whatever the load
  grep -q '^mc: [1-9][0-9]*/' "$work/int_err.txt" 2>/dev/null && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
code=$?
check "interrupted run exits 130" test "$code" -eq 130
check "partial summary" grep -q '"partial": true' "$work/int/summary.json"
check "termination interrupted" grep -q '"termination": "interrupted"' "$work/int/summary.json"
run=$(grep '"samples_run"' "$work/int/summary.json" | sed 's/[^0-9]//g')
check "some samples ran" test "${run:-0}" -gt 0
check "not all samples ran" test "${run:-0}" -lt 200000
check "rows match samples_run" test "$(wc -l <"$work/int/samples.csv")" -eq $((1 + 2 * ${run:-0}))
check "partial csv rectangular" same_field_count "$work/int/samples.csv"
check "partial csv ends with a full line" test "$(tail -c 1 "$work/int/samples.csv" | od -An -c | tr -d ' ')" = '\n'
check "no temporary left after SIGINT" test -z "$(ls -a "$work/int" | grep tmp)"
check "interrupted run says so" grep -q 'partial: interrupted' "$work/int.txt"

# A sobol design: N (D + 2) samples, a block column, the indices in the
# summary; the same for one and two threads, for two shards merged, and on replay.
jq '.sensitivity = {"method": "sobol", "base_samples": 6, "bootstrap": 50} | del(.samples)' "$work/campaign.json" \
  >"$work/sobol.json"
"$ftclab" mc "$work/sobol.json" --threads 1 --out "$work/sobol1" --quiet >/dev/null 2>&1
check "sobol mc exits 0" test $? -eq 0
check "sobol: 6 x (3 + 2) samples x 2 controllers" test "$(tail -n +2 "$work/sobol1/samples.csv" | wc -l)" -eq 60
check "sobol: block column" grep -q '^sample,controller,block,/faults/0/effectiveness,' "$work/sobol1/samples.csv"
check "sobol: row 4 is AB2 (blocks A, B, AB0, AB1, AB2)" grep -q '^4,aftc,AB2,' "$work/sobol1/samples.csv"
check "sobol: indices in the summary" jq -e '.sobol.ctc.max_error_after_settle["/faults/0/effectiveness"].total_ci95 | length == 2' \
  "$work/sobol1/summary.json"
check "sobol: every base row kept, the indices numbers" jq -e '.sobol.ctc.max_error_after_settle
  | .rows == 6 and (.["/faults/0/effectiveness"] | (.first | type == "number") and (.total | type == "number"))' \
  "$work/sobol1/summary.json"
"$ftclab" mc "$work/sobol.json" --set /sensitivity/base_samples=4 --threads 1 --out "$work/sobol_set" --quiet >/dev/null 2>&1
check "sobol: --set of base_samples runs the new design (4 x 5 samples x 2 controllers)" \
  test "$(tail -n +2 "$work/sobol_set/samples.csv" 2>/dev/null | wc -l)" -eq 40
"$ftclab" mc "$work/sobol.json" --threads 2 --out "$work/sobol2" --quiet >/dev/null 2>&1
check "sobol: same rows for 2 threads" cmp -s "$work/sobol1/samples.csv" "$work/sobol2/samples.csv"
check "sobol: same indices for 2 threads" test "$(jq -S .sobol "$work/sobol1/summary.json")" = "$(jq -S .sobol "$work/sobol2/summary.json")"
"$ftclab" mc "$work/sobol.json" --shard 0/2 --out "$work/sobol_s0" --quiet >/dev/null 2>&1
"$ftclab" mc "$work/sobol.json" --shard 1/2 --out "$work/sobol_s1" --quiet >/dev/null 2>&1
"$ftclab" merge "$work/sobol_s0" "$work/sobol_s1" --out "$work/sobol_m" >/dev/null 2>&1
check "sobol: merged shards give the same indices" \
  test "$(jq -S .sobol "$work/sobol1/summary.json")" = "$(jq -S .sobol "$work/sobol_m/summary.json")"
check "sobol: replay of row 17 equals its rows" \
  test "$("$ftclab" mc "$work/sobol.json" --replay 17 --format csv | tail -n +2)" = "$(grep '^17,' "$work/sobol1/samples.csv")"
"$ftclab" mc "$work/sobol.json" --samples 20 --out "$work/sobol_bad" >/dev/null 2>"$work/sobol_bad.txt"
check "sobol: an inconsistent --samples is refused (exit 2)" test $? -eq 2
check "sobol: and says why" grep -q '/samples: a sobol design runs base_samples x (varying dispersions + 2) = 6 x 5 = 30' "$work/sobol_bad.txt"

echo "$pass passed, $failures failed"
test "$failures" -eq 0
