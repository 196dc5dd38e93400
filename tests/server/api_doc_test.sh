#!/usr/bin/env bash
# docs/api.md's examples work: start `ftclab serve` with an empty data folder
# on a free port, run every `curl` line of the page's sh blocks in order from
# the repository root (waiting for a job to finish before its result, rows,
# trace, retry or delete), and check that each answers with the document it
# promises (JSON, CSV or Prometheus text).
set -u
ftclab="$1"
doc="$2"
repo="$3"
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_start LOG ARGS..., api
trap 'serve_cleanup; rm -rf "$work"' EXIT
serve_start "$work/serve.log" --data "$work/data" --web "$work/no-web"
base="http://127.0.0.1:$port"

wait_ended() {  # until job $1 has finished or is gone (at most 10 min)
  local deadline=$((SECONDS + 600))
  while [ $SECONDS -lt $deadline ]; do
    case "$(api "/jobs/$1" | jq -r '.status // "gone"')" in queued|running) sleep 0.05 ;; *) return 0 ;; esac
  done
  return 1
}

cd "$repo"
mapfile -t commands < <(awk '/^```sh$/ { f = 1; next } /^```/ { f = 0 } f && /^curl / { print }' "$doc")
check "the page has curl examples" test "${#commands[@]}" -ge 15
needs_finished='/jobs/([0-9]+)/(result|samples[.]csv|samples/[0-9]+/trace|history[.]csv|retry)'
deletes='DELETE [^ ]*/jobs/([0-9]+)'
n=0
for cmd in "${commands[@]}"; do
  n=$((n + 1))
  cmd="${cmd//127.0.0.1:8080/127.0.0.1:$port}"
  if [[ "$cmd" =~ $needs_finished ]] || [[ "$cmd" =~ $deletes ]]; then
    wait_ended "${BASH_REMATCH[1]}"
  fi
  out=$(eval "$cmd" 2>&1)
  rc=$?
  check "example $n exits 0: $cmd" test $rc -eq 0
  check "example $n answers: $cmd" test -n "$out"
  if [[ "$cmd" == *" -i "* ]]; then
    check "example $n: 201 with a Location" grep -q '^Location: /api/v1/jobs/' <<<"$out"
  elif [[ "$cmd" == *samples.csv* ]]; then
    check "example $n: CSV rows" grep -q '^sample,controller,' <<<"$out"
  elif [[ "$cmd" == *history.csv* ]]; then
    check "example $n: history rows" grep -q '^evaluation,' <<<"$out"
  elif [[ "$cmd" == */metrics* ]]; then
    check "example $n: Prometheus text" grep -q '^ftclab_jobs{state="succeeded"}' <<<"$out"
  else
    check "example $n: JSON" jq -e . <<<"$out" >/dev/null
  fi
  printf '%s\n%s\n\n' "$cmd" "${out:0:300}" >>"$work/transcript.txt"
done
# The answers the page shows.
check "invalid spec names its field" grep -q '"path": "/spec/dispersions/0/high"' "$work/transcript.txt"
check "the campaign ran" test "$(curl -s "$base/api/v1/jobs/2" | jq -r .status)" = succeeded
check "the deleted job is gone" grep -q '"code": "job_not_found"' "$work/transcript.txt"
echo "api_doc_test: ${#commands[@]} examples; $pass passed, $failures failed"
[ "$failures" -eq 0 ] || cat "$work/transcript.txt"
[ "$failures" -eq 0 ]
