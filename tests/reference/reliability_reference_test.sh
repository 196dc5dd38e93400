#!/usr/bin/env bash
# ftclab's subset simulation against OpenTURNS (python3-openturns):
# reliability_test exports 100 seeds of ftclab's estimate on three analytic
# limit states; reliability_reference.py runs OpenTURNS' SubsetSampling on the
# same ones and compares (its docstring says how).
#
# Usage: reliability_reference_test.sh RELIABILITY_TEST
set -euo pipefail
reliability_test="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/python_modules.sh"
need_python_modules reliability_reference_test openturns  # sets $python
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
FTCLAB_RELIABILITY_EXPORT="$work/runs.json" "$reliability_test" --gtest_filter=ReliabilityReferenceExport.* >"$work/export.out" 2>&1 || {
  cat "$work/export.out" >&2
  exit 1
}
[ -s "$work/runs.json" ] || { echo "reliability_reference_test: reliability_test wrote nothing" >&2; exit 1; }
"$python" "$here/reliability_reference.py" "$work/runs.json"
