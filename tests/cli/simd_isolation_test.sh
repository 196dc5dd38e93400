#!/usr/bin/env bash
# The lane kernels compiled for a wider instruction set (AVX2, AVX-512) must
# not define a weak symbol another file could also define: the linker keeps
# one copy, and if it kept the wide one, a CPU without that instruction set
# would run it. Every weak symbol of those objects must be an instantiation on
# that target's own batch type.
# Usage: simd_isolation_test.sh OBJECT:ARCH...
set -euo pipefail
fail=0
for pair in "$@"; do
  obj="${pair%%:*}" arch="${pair#*:}"
  # RTTI objects are data, no instructions (clang's -fsanitize=function emits
  # them for the kernels' function types): whichever copy is kept is harmless.
  weak=$(nm -C --defined-only "$obj" | awk '$2 ~ /^[WVu]$/ {$1=""; $2=""; print}' |
         grep -v -e "DW.ref.__gxx_personality_v0" -e '^ *typeinfo for ' -e '^ *typeinfo name for ' || true)
  strays=$(grep -v "xsimd::$arch" <<<"$weak" | grep -v '^\s*$' || true)
  count=$(grep -c . <<<"$weak" || true)
  if [[ -n "$strays" ]]; then
    echo "FAIL: $obj defines weak symbols not on xsimd::$arch:"
    echo "$strays" | head -20
    fail=1
  else
    echo "ok: $obj: $count weak symbols, all on xsimd::$arch"
  fi
done
exit $fail
