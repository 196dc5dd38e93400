# Sourced by the shell tests: `check NAME CONDITION...` runs the condition,
# counts it in $pass or $failures, and names a failure.
failures=0
pass=0
check() {
  local name="$1"; shift
  if "$@"; then pass=$((pass + 1)); else echo "FAIL: $name"; failures=$((failures + 1)); fi
}
