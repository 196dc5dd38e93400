#!/usr/bin/env bash
# A plugin author's path, end to end: `cmake --install` into a temporary
# prefix, the example plugin (examples/plugins) built out of tree with
# find_package(ftclab) against it, and the installed ftclab loading it,
# running the walkthrough's campaign against AFTC, and serving the installed
# page. The package's version file refuses an incompatible version.
set -u
build="$1"   # ftclab's build folder
source_dir="$2"
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_start LOG ARGS..., serve_stop
trap 'serve_cleanup; rm -rf "$work"' EXIT
prefix="$work/prefix"

cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1
check "cmake --install exits 0" test $? -eq 0
check "the executable is installed" test -x "$prefix/bin/ftclab"
check "the plugin header is installed" test -f "$prefix/include/ftclab/controller_plugin.h"
check "the package and its version file are installed" \
  test -f "$prefix/lib/cmake/ftclab/ftclabConfig.cmake" -a -f "$prefix/lib/cmake/ftclab/ftclabConfigVersion.cmake"

cmake -S "$source_dir/examples/plugins" -B "$work/plugins" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  >"$work/configure.log" 2>&1
check "the example configures against the installed package" test $? -eq 0
cmake --build "$work/plugins" >"$work/build.log" 2>&1
check "the example builds out of tree" test $? -eq 0
check "it used the installed header" grep -q "$prefix/include" "$work/plugins/CMakeFiles/adaptive_smc.dir/flags.make"
plugin="$work/plugins/libadaptive_smc.so"

ftclab="$prefix/bin/ftclab"
"$ftclab" controllers --plugin "$plugin" >"$work/registry.json"
check "the installed ftclab loads the plugin" test "$(jq -r '.controllers[-1] | .name + " " + .source' "$work/registry.json")" = "adaptive_smc $plugin"
check "with its five gains" test "$(jq -c '[.controllers[-1].gains[].name]' "$work/registry.json")" = '["lambda","kd","eta0","gamma","phi"]'
"$ftclab" mc "$source_dir/examples/plugins/compare-with-aftc.json" --plugin "$plugin" --samples 6 --threads 2 --quiet \
  --out "$work/mc" >/dev/null 2>"$work/mc.err"
check "the walkthrough's campaign runs ($(tail -c 200 "$work/mc.err"))" test $? -eq 0
check "six adaptive_smc rows" test "$(grep -c '^[0-9]*,adaptive_smc,' "$work/mc/samples.csv")" -eq 6
check "six aftc rows" test "$(grep -c '^[0-9]*,aftc,' "$work/mc/samples.csv")" -eq 6
check "the adapted gain moves: eta ends above eta0 on a faulty run" \
  test "$("$ftclab" simulate "$source_dir/examples/paper/fault2.json" --plugin "$plugin" --controller adaptive_smc \
          --trace "$work/t.csv" >/dev/null && tail -1 "$work/t.csv" | awk -F, '{print ($NF > 1.0)}')" = 1

# The installed server finds the installed page without --web (when the
# build has a page: node and npm present).
if [ -f "$build/web/dist/index.html" ]; then
  serve_start "$work/serve.log" --data "$work/data" --plugin "$plugin"
  check "the installed server uses the installed page" grep -q "web $prefix/share/ftclab/web," "$work/serve.log"
  check "and serves it" curl -sf -o "$work/index.html" "http://127.0.0.1:$port/"
  check "it is the results page" grep -q '<html' "$work/index.html"
  serve_stop
else
  echo "install_test: no built page in $build/web/dist: the installed page is not checked"
fi

mkdir -p "$work/too-new"
cat >"$work/too-new/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.20)
project(too_new LANGUAGES NONE)
find_package(ftclab 1.0 REQUIRED)
CMAKE
cmake -S "$work/too-new" -B "$work/too-new/build" -DCMAKE_PREFIX_PATH="$prefix" >"$work/too-new.log" 2>&1
check "find_package(ftclab 1.0) refuses the 0.x package" test $? -ne 0

echo "$pass passed, $failures failed"
test "$failures" -eq 0
