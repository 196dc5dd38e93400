#!/usr/bin/env bash
# Runs the libFuzzer harnesses, FUZZ_JOBS at a time (default: the number of
# cores), each for SECONDS (default 20), on a copy of its seed corpus
# (tests/fuzz/corpus/<name>), so that the repository is not modified. Every
# harness runs; each prints one line, `fuzz_<name>: ok` or `fuzz_<name>:
# FAILED` (on a crash, contract failure, leak or timeout, with the input that
# caused it left in the work folder, printed, and its log), and the script
# fails if any did.
#
#   tests/fuzz/run.sh [SECONDS] [BUILD_DIR] [HARNESS...]
#
# BUILD_DIR (default build-fuzz) is a build configured with -DFTCLAB_FUZZ=ON
# and clang (scripts/test's sanitizer build, build-sanitize, is one). HARNESS: json_parse,
# scenario, campaign, tune, falsify, http, urdf, samples, shard (default: all). FUZZ_KEEP=DIR keeps
# each grown corpus in DIR/<name> (to merge new inputs into the seed corpus
# by hand: <binary> -merge=1 tests/fuzz/corpus/<name> DIR/<name>).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
seconds="${1:-20}"
build="${2:-$root/build-fuzz}"
shift 2 || shift $# || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(json_parse scenario campaign tune falsify http urdf samples shard)

work="$(mktemp -d /tmp/ftclab-fuzz-run-XXXXXX)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# fuzz_one NAME: one harness on its corpus copy; its report on stdout.
fuzz_one() {
  local h="$1"
  local bin="$build/tests/fuzz/fuzz_$h"
  [ -x "$bin" ] || { echo "fuzz_$h: FAILED (no harness $bin: build the 'fuzzers' target of a -DFTCLAB_FUZZ=ON build)"; return 1; }
  local dict="$here/json.dict"
  [ "$h" = http ] && dict="$here/http.dict"
  [ "$h" = urdf ] && dict="$here/urdf.dict"
  local corpus="$work/$h/corpus"
  mkdir -p "$corpus" "$work/$h/artifacts"
  cp "$here/corpus/$h/"* "$corpus/"
  local log="$work/$h/log" start=$SECONDS
  if "$bin" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2560 -max_len=65536 -dict="$dict" \
       -print_final_stats=1 -artifact_prefix="$work/$h/artifacts/" "$corpus" >"$log" 2>&1; then
    local execs cov
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[^ ]+' "$log" | tail -1 || true)
    echo "fuzz_$h: ok, ${execs:-?} executions in $((SECONDS - start)) s ($cov)"
    if [ -n "${FUZZ_KEEP:-}" ]; then mkdir -p "$FUZZ_KEEP/$h" && cp "$corpus/"* "$FUZZ_KEEP/$h/"; fi
  else
    echo "fuzz_$h: FAILED (log $log, inputs in $work/$h/artifacts):"
    grep -E 'ERROR|contract broken|SUMMARY|Test unit written|==[0-9]+==' "$log" | head -20 || true
    tail -40 "$log"
    return 1
  fi
}

# FUZZ_JOBS harnesses at a time; each one's report printed whole when it ends.
status=0
running=0
for h in "${harnesses[@]}"; do
  # A failing harness must neither end its subshell before its status is
  # written nor, through wait, end this script (set -e) before every harness
  # has run and every report is printed.
  (rc=0; fuzz_one "$h" >"$work/report-$h" 2>&1 || rc=$?; echo "$rc" >"$work/rc-$h") &
  running=$((running + 1))
  if [ "$running" -ge "${FUZZ_JOBS:-$(nproc)}" ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true
for h in "${harnesses[@]}"; do
  cat "$work/report-$h" 2>/dev/null || echo "fuzz_$h: FAILED (no report: the harness's runner died)"
  [ "$(cat "$work/rc-$h" 2>/dev/null)" = 0 ] || status=1
done
[ $status -eq 0 ] && rm -rf "$work"
exit $status
