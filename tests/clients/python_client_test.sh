#!/usr/bin/env bash
# The Python client (clients/python) against a real `ftclab serve`: its unit
# tests (python_client_test.py) from the tree, with and without a token; then
# installed offline into a virtual environment (`python3 -m pip install
# --no-index --no-build-isolation`, Debian's pip and setuptools) and run as
# `python3 -m ftclab_client`, as a user would.
#
# Usage: python_client_test.sh FTCLAB REPO
set -u
ftclab="$1"
repo="$2"
work=$(mktemp -d)
source "$repo/tests/check.sh"  # check NAME CONDITION...
source "$repo/tests/serve.sh"  # serve_start LOG ARGS..., serve_stop
source "$repo/tests/reference/python_modules.sh"
trap 'serve_cleanup; rm -rf "$work"' EXIT
need_python_modules python_client_test setuptools pip pandas venv  # sets $python

serve_start "$work/token.log" --data "$work/token-data" --token s3cret
token_port=$port
serve_start "$work/serve.log" --data "$work/data" --workers 2
FTCLAB_URL="http://127.0.0.1:$port" FTCLAB_TOKEN_URL="http://127.0.0.1:$token_port" FTCLAB_BIN="$ftclab" \
  FTCLAB_EXAMPLES="$repo/examples" PYTHONPATH="$repo/clients/python" FTCLAB_TOKEN="" \
  "$python" "$repo/tests/clients/python_client_test.py" >"$work/unit.log" 2>&1
check "the client's tests pass" test $? -eq 0
tail -4 "$work/unit.log"
grep -E "FAIL|ERROR|Error" "$work/unit.log" | head -20

# Installed offline, as the README of clients/python says.
cp -r "$repo/clients/python" "$work/source"  # pip writes its build files beside the source
# Debian's pip and setuptools from the system's packages: nothing is downloaded.
"$python" -m venv --without-pip --system-site-packages "$work/venv" >"$work/venv.log" 2>&1
check "a virtual environment" test $? -eq 0
"$work/venv/bin/python" -m pip install --no-index --no-build-isolation "$work/source" >"$work/pip.log" 2>&1
check "pip install --no-index installs the client ($(tail -1 "$work/pip.log"))" test $? -eq 0
cd "$work"  # nothing of the tree on the path: the installed package
echo '{"simulation": {"duration": 0.5}, "evaluation": {"settle_time": 0.25}}' >"$work/scenario.json"
"$work/venv/bin/python" -m ftclab_client simulate "$work/scenario.json" --url "http://127.0.0.1:$port" \
  --out "$work/out" 2>"$work/cli.err"
check "python3 -m ftclab_client exits 0 ($(tail -c 300 "$work/cli.err"))" test $? -eq 0
check "it wrote the result" test "$(jq -r '.metrics.diverged' "$work/out/result.json")" = false
check "it drew the progress to its end" grep -q "succeeded \[#*\] 100.0 %  1/1 simulations" "$work/cli.err"
check "the installed module is the venv's" \
  test "$("$work/venv/bin/python" -c 'import ftclab_client, os; print(os.path.dirname(ftclab_client.__file__))')" \
  != "$repo/clients/python/ftclab_client"
"$work/venv/bin/python" -m ftclab_client montecarlo "$work/missing.json" --url "http://127.0.0.1:$port" 2>"$work/missing.err"
check "a missing spec file exits 2" test $? -eq 2
check "naming the file" grep -q "missing.json" "$work/missing.err"
echo '{"simulation": {"dt": -1}}' >"$work/bad.json"
"$work/venv/bin/python" -m ftclab_client simulate "$work/bad.json" --url "http://127.0.0.1:$port" 2>"$work/bad.err"
check "an invalid spec exits 1" test $? -eq 1
check "naming its field" grep -q "400 invalid_spec: /spec/simulation/dt" "$work/bad.err"

# The worked example, as its comment says to run it.
FTCLAB_URL="http://127.0.0.1:$port" "$python" "$repo/examples/python/campaign.py" >"$work/example.log" 2>&1
check "examples/python/campaign.py runs ($(tail -c 300 "$work/example.log"))" test $? -eq 0
check "it prints each controller's verdict" test "$(grep -c '^[a-z]*: success .* at 95 %, of 64 runs' "$work/example.log")" -eq 3
check "and the worst sample's trace" grep -q "^its trace: 201 rows of t, " "$work/example.log"

serve_stop
echo "python_client_test: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
