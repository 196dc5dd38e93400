#!/usr/bin/env bash
# End-to-end checks of the ftclab executable: outputs, exit codes (0 done,
# 2 invalid input with the JSON Pointer, 1 otherwise) and no partial files.
set -u
ftclab="$1"
examples="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...

# simulate prints {"metrics": ...} and writes the trace.
"$ftclab" simulate "$examples/paper/fault1.json" --set /simulation/duration=6 --trace "$work/t.csv" >"$work/out.json"
check "simulate exits 0" test $? -eq 0
check "metrics printed" grep -q '"max_error_after_settle"' "$work/out.json"
check "aftc estimates printed" grep -q '"b_hat_final": 0\.' "$work/out.json"

# Output that cannot be written is a failure, not exit 0 with nothing written.
if [ -w /dev/full ]; then
  for args in "controllers" "schema scenario"; do
    # shellcheck disable=SC2086
    "$ftclab" $args >/dev/full 2>"$work/full.err"
    check "ftclab $args onto a full device exits non-zero" test $? -ne 0
    check "and says why" grep -q "cannot write to standard output" "$work/full.err"
  done
fi
check "trace header" test "$(head -1 "$work/t.csv")" = "t,base_angle,q1,q2,dq1,dq2,q1_ref,q2_ref,e1,e2,tau1,tau2,rho1,rho2,b_hat,k_hat,chi1,chi2"
check "trace rows" test "$(wc -l <"$work/t.csv")" -eq 602  # header + t=0 + 600 rows every 10 ms
check "no temporary left" test -z "$(ls "$work" | grep tmp)"

# --controller switches the law and its default gains.
"$ftclab" simulate "$examples/paper/healthy.json" --controller ctc --set /simulation/duration=6 \
  --set /controller/gains/kp=0.5 --trace "$work/ctc.csv" >"$work/ctc.json"
check "ctc exits 0" test $? -eq 0
check "ctc has no controller states" test "$(head -1 "$work/ctc.csv" | tr ',' '\n' | tail -1)" = rho2
check "ctc reports no aftc estimate" test -z "$(grep b_hat_final "$work/ctc.json")"

# Every example scenario runs (n = 3 with ramp and intermittent faults, noise, saturation).
for f in "$examples"/scenarios/*.json; do
  "$ftclab" simulate "$f" --set /simulation/duration=5.5 >/dev/null
  check "example $(basename "$f") runs" test $? -eq 0
done

# Invalid input: exit 2, the path in the message, no output file.
"$ftclab" simulate "$examples/paper/healthy.json" --set /faults='[{"actuator":0,"effectiveness":1.3}]' \
  --trace "$work/bad.csv" >/dev/null 2>"$work/err.txt"
check "invalid value exits 2" test $? -eq 2
check "error names the path" grep -q '/faults/0/effectiveness: must be in \[0, 1\], got 1.3' "$work/err.txt"
check "no partial trace" test ! -e "$work/bad.csv"
"$ftclab" simulate "$examples/paper/healthy.json" --set /no/such=1 >/dev/null 2>"$work/err.txt"
check "unknown pointer exits 2" test $? -eq 2
check "unknown pointer named" grep -q '/no/such' "$work/err.txt"
# --set applies before validation: an override repairs an invalid file, and on
# a file as written a misspelt field is still refused with its path.
jq '.evaluation.settle_time = -1 | del(.simulation.duration)' "$examples/paper/healthy.json" >"$work/invalid.json"
"$ftclab" simulate "$work/invalid.json" >/dev/null 2>"$work/err.txt"
check "an invalid file exits 2" test $? -eq 2
check "its error names the field" grep -q '/evaluation/settle_time' "$work/err.txt"
"$ftclab" simulate "$work/invalid.json" --set /evaluation/settle_time=1 --set /simulation/duration=2 >"$work/repaired.json"
check "--set repairs an invalid file (and sets a field the file leaves to its default)" test $? -eq 0
check "the repaired run's metrics" grep -q '"success"' "$work/repaired.json"
"$ftclab" simulate "$work/invalid.json" --set /evaluation/settle_tme=1 >/dev/null 2>"$work/err.txt"
check "a misspelt field on a file as written exits 2" test $? -eq 2
check "and is named" grep -q '/evaluation/settle_tme' "$work/err.txt"
"$ftclab" simulate "$work/invalid.json" --set /faults/7/start=1 >/dev/null 2>"$work/err.txt"
check "an array element that is not there exits 2" test $? -eq 2
check "and is named" grep -q '/faults/7/start: no such field' "$work/err.txt"
"$ftclab" simulate "$work/missing.json" >/dev/null 2>&1
check "missing file exits 2" test $? -eq 2
"$ftclab" simulate "$examples/paper/healthy.json" --controller pid >/dev/null 2>&1
check "unknown controller exits 2" test $? -eq 2
"$ftclab" frobnicate >/dev/null 2>&1
check "unknown subcommand exits 2" test $? -eq 2

# A diverging run is a completed run: exit 0 with diverged true.
"$ftclab" simulate "$examples/paper/healthy.json" --controller ctc --set /controller/gains/kp=1e7 \
  --set /controller/gains/kv=1e4 --set /simulation/dt=0.01 >"$work/div.json"
check "diverged run exits 0" test $? -eq 0
check "diverged reported" grep -q '"diverged": true' "$work/div.json"

# A trace that cannot be written: exit 1.
"$ftclab" simulate "$examples/paper/healthy.json" --set /simulation/duration=0.1 --set /evaluation/settle_time=0 --trace /proc/forbidden/t.csv >/dev/null 2>&1
check "unwritable output exits 1" test $? -eq 1

# reproduce writes the summary and nine traces and prints the table.
"$ftclab" reproduce --out "$work/repro" >"$work/table.txt"
check "reproduce exits 0" test $? -eq 0
check "nine traces" test "$(ls "$work/repro"/*.csv | wc -l)" -eq 9
check "summary has nine runs" test "$(grep -c '"scenario"' "$work/repro/summary.json")" -eq 9
check "table lists fault2 ntsmc" grep -q '^fault2 *ntsmc' "$work/table.txt"

echo "$pass passed, $failures failed"
test "$failures" -eq 0
