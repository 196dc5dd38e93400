#!/usr/bin/env bash
# ftclab schema: the kinds, the exit codes, and every schema checked by
# a real validator against the parser (schema_check.py).
set -u
ftclab="$1"
examples="$2"
plugin="${3:-}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...

check "schema --list names scenario" test "$("$ftclab" schema --list | head -1)" = scenario
"$ftclab" schema nope >/dev/null 2>"$work/err.txt"
check "an unknown kind exits 2" test $? -eq 2
check "and lists the kinds" grep -q "the kinds are: scenario" "$work/err.txt"
"$ftclab" schema >/dev/null 2>&1
check "no kind exits 2" test $? -eq 2

# Debian's validator (python3-jsonschema from scripts/install-deps), not whatever python3 is first on PATH.
python=/usr/bin/python3
[ -x "$python" ] || python=python3
"$python" "$(dirname "${BASH_SOURCE[0]}")/schema_check.py" "$ftclab" "$examples" "$work" "$plugin"
check "the schema agrees with the parser (schema_check.py)" test $? -eq 0

echo "$pass passed, $failures failed"
test "$failures" -eq 0
