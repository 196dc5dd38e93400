# Sourced by the reference tests: `need_python_modules TEST MODULE...` sets
# $python to Debian's python3 (its python3-* packages come from
# scripts/install-deps; not whatever python3 is first on PATH) and ends the
# test (exit 1) naming the modules when one does not import.
need_python_modules() {
  local test="$1"; shift
  python=/usr/bin/python3
  [ -x "$python" ] || python=python3
  local imports err
  imports="$(IFS=,; echo "import $*")"
  if ! err="$("$python" -c "$imports" 2>&1)"; then
    echo "$test: needs the Python modules $* (scripts/install-deps):" >&2
    echo "$err" >&2
    exit 1
  fi
}
