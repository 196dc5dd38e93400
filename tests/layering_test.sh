#!/usr/bin/env bash
# The folders of core/ form layers (docs/architecture-layers.md): a folder may
# include the folders below it, never one above, so the graph of
# `#include "core/<folder>/..."` edges between core's folders has no cycle.
# Fails naming a cycle when there is one, and naming the file and line of any
# `#include "core/..."` (in core/ and in its users) whose file does not exist.
# Usage: layering_test.sh [source root]; no build needed.
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
cd "$root"

status=0

# Every project include names a file that exists.
while read -r where target; do
  if [ ! -f "$target" ]; then
    echo "FAIL: $where includes $target, which does not exist"
    status=1
  fi
done < <(grep -rnE --include='*.cpp' --include='*.hpp' --include='*.h' --include='*.cc' \
           '^[[:space:]]*#[[:space:]]*include[[:space:]]+"core/' core bench tests cli server optimizer 2>/dev/null |
         sed -E 's#^([^:]+:[0-9]+):.*"(core/[^"]+)".*#\1 \2#')

# The folder graph: "from to file" for each include between two of core's folders.
edges=$(grep -rnE --include='*.cpp' --include='*.hpp' --include='*.h' --include='*.cc' \
          '^[[:space:]]*#[[:space:]]*include[[:space:]]+"core/[^/"]+/' core 2>/dev/null |
        sed -E 's#^core/([^/]+)/([^:]+):[0-9]+:.*"core/([^/"]+)/.*#\1 \3 core/\1/\2#' |
        awk '$1 != $2' | sort -u)

# Depth-first search for a back edge; prints "a -> b -> ... -> a" and, for
# each step, one file that makes it.
cycle=$(awk '
  { if (!(($1, $2) in via)) { via[$1, $2] = $3; adj[$1] = adj[$1] " " $2 }; node[$1]; node[$2] }
  function visit(u,    n, k, list, v, i, path) {
    state[u] = 1; stack[++depth] = u
    n = split(adj[u], list, " ")
    for (k = 1; k <= n; ++k) {
      v = list[k]
      if (state[v] == 1) {
        for (i = 1; i <= depth; ++i) if (stack[i] == v) break
        path = v
        for (; i < depth; ++i) path = path " -> " stack[i + 1]
        path = path " -> " v
        print path
        for (i = 1; i <= depth; ++i) if (stack[i] == v) break
        for (; i < depth; ++i) print "  " stack[i] " -> " stack[i + 1] ": " via[stack[i], stack[i + 1]]
        print "  " u " -> " v ": " via[u, v]
        return 1
      }
      if (state[v] == 0 && visit(v)) return 1
    }
    state[u] = 2; --depth
    return 0
  }
  END { for (u in node) state[u] = 0; for (u in node) if (state[u] == 0 && visit(u)) exit }
' <<<"$edges")

if [ -n "$cycle" ]; then
  echo "FAIL: the folders of core/ include each other in a cycle:"
  echo "$cycle"
  status=1
fi

if [ "$status" -eq 0 ]; then
  echo "PASS: $(wc -l <<<"$edges") includes across core/ folders, no cycle; every core/ include exists"
fi
exit "$status"
