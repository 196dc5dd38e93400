#!/usr/bin/env bash
# Hostile documents on the command line: every one is invalid input (exit 2)
# with the JSON Pointer of the place ("/" for the whole document) and plain
# words, never the parser's raw exception text; nothing is written.
set -u
ftclab="$1"
examples="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...

digits=$(printf '9%.0s' $(seq 400))

# refused NAME EXPECTED_LINE COMMAND...: exit 2 and exactly that stderr line.
refused() {
  local name="$1" expected="$2"; shift 2
  "$@" >"$work/out.txt" 2>"$work/err.txt"
  local code=$?
  check "$name exits 2 (got $code)" test $code -eq 2
  check "$name message" test "$(cat "$work/err.txt")" = "$expected"
  if [ "$(cat "$work/err.txt")" != "$expected" ]; then echo "  expected: $expected"; echo "  got:      $(cat "$work/err.txt")"; fi
  check "$name prints nothing" test ! -s "$work/out.txt"
}

# starts_with NAME PREFIX COMMAND...: exit 2 and stderr begins with PREFIX.
starts_with() {
  local name="$1" prefix="$2"; shift 2
  "$@" >/dev/null 2>"$work/err.txt"
  local code=$?
  check "$name exits 2 (got $code)" test $code -eq 2
  check "$name message" grep -qF -- "$prefix" "$work/err.txt"
  if ! grep -qF -- "$prefix" "$work/err.txt"; then echo "  expected: $prefix..."; echo "  got:      $(cat "$work/err.txt")"; fi
  check "$name has no raw exception" bash -c "! grep -q 'json.exception' '$work/err.txt'"
}

f="$work/s.json"

# Numbers beyond a double, in a scenario file.
echo '{"simulation": {"dt": 1e999}}' >"$f"
refused "dt 1e999" "ftclab: invalid input: /simulation/dt: number out of range of a double: 1e999 (in '$f')" "$ftclab" simulate "$f"
echo '{"simulation": {"duration": 2, "dt": -1e999}}' >"$f"
refused "dt -1e999" "ftclab: invalid input: /simulation/dt: number out of range of a double: -1e999 (in '$f')" "$ftclab" simulate "$f"
echo "{\"faults\": [{\"actuator\": 0, \"start\": $digits}]}" >"$f"
refused "400 digits" "ftclab: invalid input: /faults/0/start: number out of range of a double: ${digits:0:24}... (400 characters) (in '$f')" "$ftclab" simulate "$f"

# Duplicate keys, nested and in arrays.
echo '{"simulation": {"dt": 0.001, "duration": 2, "dt": 0.002}}' >"$f"
refused "duplicate dt" "ftclab: invalid input: /simulation/dt: duplicate key \"dt\" (in '$f')" "$ftclab" simulate "$f"
echo '{"faults": [{"actuator": 0}, {"actuator": 1, "start": 3, "actuator": 0}]}' >"$f"
refused "duplicate in an array" "ftclab: invalid input: /faults/1/actuator: duplicate key \"actuator\" (in '$f')" "$ftclab" simulate "$f"

# Invalid UTF-8 in a string: the innermost container, the byte.
printf '{"faults": [{"kind": "st\xffep"}]}' >"$f"
starts_with "invalid UTF-8" "ftclab: invalid input: /faults/0: invalid JSON in '$f' at byte 25 (line 1, column 25): syntax error while parsing value - invalid string: ill-formed UTF-8 byte" "$ftclab" simulate "$f"
check "invalid UTF-8 escaped in the message" grep -qF 'st\xFF' "$work/err.txt"

# Whole-document errors are printed at "/".
printf '{"simulation": {"dt": 0.001' >"$f"
starts_with "truncated document" "ftclab: invalid input: /simulation: invalid JSON in '$f' at byte 28" "$ftclab" simulate "$f"
printf '{"simulation": {}} x' >"$f"
starts_with "trailing text" "ftclab: invalid input: /: invalid JSON in '$f' at byte 20" "$ftclab" simulate "$f"
echo '[1, 2]' >"$f"
refused "not an object" "ftclab: invalid input: /: expected an object, got array" "$ftclab" simulate "$f"
: >"$f"
starts_with "empty file" "ftclab: invalid input: /: invalid JSON in '$f' at byte 1" "$ftclab" simulate "$f"
# ... but an unreadable file is about the command line: no path.
refused "missing file" "ftclab: invalid input: cannot read scenario file '$work/none.json': No such file or directory" "$ftclab" simulate "$work/none.json"

# Deep nesting.
python3 -c 'print("{\"a\": " * 100 + "1" + "}" * 100)' >"$f"
starts_with "deep nesting" "nests deeper than 64 levels (in '$f')" "$ftclab" simulate "$f"

# --set values go through the same parser, at the pointer.
h="$examples/paper/healthy.json"
refused "--set 1e999" "ftclab: invalid input: /simulation/dt: number out of range of a double: 1e999 (in --set /simulation/dt)" "$ftclab" simulate "$h" --set /simulation/dt=1e999
refused "--set -1e999" "ftclab: invalid input: /simulation/dt: number out of range of a double: -1e999 (in --set /simulation/dt)" "$ftclab" simulate "$h" --set /simulation/dt=-1e999
refused "--set 400 digits" "ftclab: invalid input: /simulation/duration: number out of range of a double: ${digits:0:24}... (400 characters) (in --set /simulation/duration)" "$ftclab" simulate "$h" --set "/simulation/duration=$digits"
refused "--set duplicate" "ftclab: invalid input: /simulation/dt: duplicate key \"dt\" (in --set /simulation)" "$ftclab" simulate "$h" --set '/simulation={"duration": 2, "dt": 0.001, "dt": 0.002}'
refused "--set bare word" "ftclab: invalid input: /simulation/dt: expected a number, got string" "$ftclab" simulate "$h" --set /simulation/dt=fast
refused "--set invalid UTF-8" "ftclab: invalid input: /faults/0/kind: --set value is neither JSON nor UTF-8 text: 'st\\xFFep'" "$ftclab" simulate "$h" --set "/faults/0/kind=$(printf 'st\xffep')"
"$ftclab" simulate "$h" --set /simulation/duration=0.5 --set /evaluation/settle_time=0.2 >/dev/null
check "--set a plain number still works" test $? -eq 0

# Campaign, tune and falsify files; a scenario_file's errors are under /scenario.
cat >"$work/mc.json" <<EOF
{"scenario": {"simulation": {"duration": 1}}, "samples": $digits}
EOF
refused "mc samples" "ftclab: invalid input: /samples: number out of range of a double: ${digits:0:24}... (400 characters) (in '$work/mc.json')" "$ftclab" mc "$work/mc.json" --out "$work/mc"
check "no campaign output" test ! -e "$work/mc"
echo '{"simulation": {"duration": 1, "duration": 2}}' >"$work/scenario.json"
echo '{"scenario_file": "scenario.json", "samples": 4}' >"$work/mc.json"
refused "mc scenario_file" "ftclab: invalid input: /scenario/simulation/duration: duplicate key \"duration\" (in '$work/scenario.json')" "$ftclab" mc "$work/mc.json" --out "$work/mc"
refused "mc --seed" "ftclab: invalid input: /seed: --seed expects a non-negative integer, got '1e999'" "$ftclab" mc "$examples/http/../mc/paper-robustness.json" --seed 1e999 --out "$work/mc"
if "$ftclab" tune --help >/dev/null 2>&1; then
  python3 - "$examples/tune/aftc-paper.json" "$work/tune.json" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.sub(r'"train_samples": *[0-9]+', '"train_samples": -1e999', text))
EOF
  refused "tune train_samples" "ftclab: invalid input: /train_samples: number out of range of a double: -1e999 (in '$work/tune.json')" "$ftclab" tune "$work/tune.json" --out "$work/tune"
  echo '{"scenario_file": "scenario.json", "box": [], "box": []}' >"$work/falsify.json"
  refused "falsify duplicate" "ftclab: invalid input: /box: duplicate key \"box\" (in '$work/falsify.json')" "$ftclab" falsify "$work/falsify.json" --out "$work/falsify"
  echo '{"campaign": {"scenario_file": "scenario.json"}}' >"$work/tune.json"
  refused "tune scenario_file" "ftclab: invalid input: /campaign/scenario/simulation/duration: duplicate key \"duration\" (in '$work/scenario.json')" "$ftclab" tune "$work/tune.json" --out "$work/tune"
fi

# Input files that are not regular files, or too large, are refused by name
# (a FIFO without a writer must not block: timeout only bounds a failure).
mkfifo "$work/fifo"
refused "a FIFO as the scenario" "ftclab: invalid input: cannot read scenario file '$work/fifo': not a regular file (a device, FIFO or socket)" timeout 60 "$ftclab" simulate "$work/fifo"
refused "/dev/zero as the scenario" "ftclab: invalid input: cannot read scenario file '/dev/zero': not a regular file (a device, FIFO or socket)" "$ftclab" simulate /dev/zero
echo '{"scenario_file": "/dev/zero", "samples": 4}' >"$work/mc.json"
refused "/dev/zero as a scenario_file" "ftclab: invalid input: /scenario_file: cannot read scenario file '/dev/zero': not a regular file (a device, FIFO or socket)" "$ftclab" mc "$work/mc.json" --out "$work/mc"
truncate -s 65M "$work/huge.json"
refused "a 65 MiB scenario" "ftclab: invalid input: scenario file '$work/huge.json' is larger than 64 MiB, the most ftclab reads for it" "$ftclab" simulate "$work/huge.json"

# Outputs: written through a symbolic link to its target; a FIFO (or a
# device) is refused and left as it is, never renamed over.
"$ftclab" simulate "$h" --set /simulation/duration=0.5 --set /evaluation/settle_time=0.2 --trace "$work/fifo" >/dev/null 2>"$work/err.txt"
check "--trace onto a FIFO exits 2" test $? -eq 2
check "--trace onto a FIFO names it" grep -qF "cannot write '$work/fifo': it is not a regular file" "$work/err.txt"
check "the FIFO is still a FIFO" test -p "$work/fifo"
echo old >"$work/target.csv"
ln -s target.csv "$work/link.csv"
"$ftclab" simulate "$h" --set /simulation/duration=0.5 --set /evaluation/settle_time=0.2 --trace "$work/link.csv" >/dev/null
check "--trace through a symbolic link exits 0" test $? -eq 0
check "the link is still a link" test -L "$work/link.csv"
check "its target holds the trace" grep -q '^t,base_angle' "$work/target.csv"

echo "$pass passed, $failures failed"
test "$failures" -eq 0
