#!/usr/bin/env bash
# ftclab's Sobol' indices against OpenTURNS (python3-openturns): sobol_test
# writes its Ishigami and G-function designs (A, B and the A_B^(i), N = 1000
# base rows from ftclab's random sampler), their model values and ftclab's
# indices; sobol_reference.py feeds OpenTURNS' sensitivity algorithms the same
# design and values and checks the same sums (its docstring says which
# OpenTURNS estimator is which of ftclab's).
#
# Usage: sobol_reference_test.sh SOBOL_TEST
set -euo pipefail
sobol_test="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/python_modules.sh"
need_python_modules sobol_reference_test openturns numpy  # sets $python
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
FTCLAB_SOBOL_EXPORT="$work/design.json" "$sobol_test" --gtest_filter=SobolReferenceExport.* >"$work/export.out" 2>&1 || {
  cat "$work/export.out" >&2
  exit 1
}
[ -s "$work/design.json" ] || { echo "sobol_reference_test: sobol_test wrote no design" >&2; exit 1; }
"$python" "$here/sobol_reference.py" "$work/design.json"
