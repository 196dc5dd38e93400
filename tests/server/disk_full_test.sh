#!/usr/bin/env bash
# A full disk, for real (issue 32: "a disk-full campaign failure is reported
# as internal"): `ftclab serve` runs a campaign whose rows the storage
# refuses, and the job fails with error.code storage_full, the store file
# named, not internal. Two real ways to run out of room:
#  - the process's file-size limit (ulimit -f, with SIGXFSZ ignored so that
#    the write fails with EFBIG instead of killing the server): needs no
#    privilege;
#  - a 1-MiB tmpfs as the data folder, mounted in a private mount namespace
#    (unshare -m: it leaks nowhere and goes with the server): ENOSPC, as a
#    full disk answers. Skipped, and said so, where mounting is refused.
set -u
ftclab="$1"
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_listening LOG, serve_stop, api
trap 'serve_cleanup; rm -rf "$work"' EXIT
serve_needs curl jq

# A job's end as the service tells it: its record, or, while the full store
# cannot take that record (the rows filled it), the kept end it reports in
# unrecorded_end (status running, no worker): both are what the job did.
job_end() { api "/jobs/$1" | jq 'if .unrecorded_end then .unrecorded_end else . end'; }
wait_end() {  # wait_end ID: until job_end says the job ended (at most 10 min)
  local deadline=$((SECONDS + 600))
  while [ $SECONDS -lt $deadline ]; do
    case "$(job_end "$1" | jq -r .status)" in queued|running) sleep 0.02 ;; *) return 0 ;; esac
  done
  return 1
}
# A campaign whose rows (about 1 MB) do not fit: short runs, so that it
# reaches the limit in seconds.
scenario='{"simulation": {"duration": 0.2, "dt": 0.001}, "evaluation": {"settle_time": 0.1}}'
campaign="{\"kind\": \"montecarlo\", \"spec\": {\"scenario\": $scenario, \"controllers\": [\"aftc\", \"ctc\"], \"samples\": 4000, \"seed\": 3}}"

# expect_storage_full NAME DATA LOG TEXT: submits the campaign, which must fail
# with storage_full naming ftclab.db (not the path DATA) and saying TEXT.
expect_storage_full() {
  local id job
  id=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary "$campaign" | jq -r .id)
  check "$1: the campaign is accepted ($id)" test "$id" -gt 0
  check "$1: the campaign ends" wait_end "$id"
  job=$(job_end "$id")
  check "$1: it failed" test "$(jq -r .status <<<"$job")" = failed
  check "$1: with error.code storage_full, not internal" test "$(jq -r .error.code <<<"$job")" = storage_full
  check "$1: the message says what was written" grep -q "storing the campaign's rows" <<<"$(jq -r .error.message <<<"$job")"
  check "$1: the message names the store file" grep -qF "ftclab.db" <<<"$(jq -r .error.message <<<"$job")"
  check "$1: and not the server's path to it" bash -c '! grep -qF "$1" <<<"$2"' _ "$2" "$(jq -r .error.message <<<"$job")"
  check "$1: the message says why" grep -qF "$4" <<<"$(jq -r .error.message <<<"$job")"
  check "$1: the log says so" grep -q "job $id (montecarlo) failed: storing the campaign's rows" "$3"
}

# 1. The file-size limit: 200 KiB per file.
(trap '' XFSZ; ulimit -f 200; exec "$ftclab" serve --port 0 --data "$work/limited" --workers 1 --job-threads 1) \
  >"$work/limited.log" 2>&1 &
pid=$!
serve_pids+=("$pid")
serve_listening "$work/limited.log"
expect_storage_full "file-size limit" "$work/limited" "$work/limited.log" "(File too large)"
serve_stop

# 2. A full file system: a 1-MiB tmpfs in the server's own mount namespace.
mkdir -p "$work/tmpfs"
if unshare -m --propagation private sh -c "mount -t tmpfs -o size=1m tmpfs '$work/tmpfs'" 2>/dev/null; then
  unshare -m --propagation private sh -c 'mount -t tmpfs -o size=1m tmpfs "$1" && exec "$2" serve --port 0 --data "$1/data" --workers 1 --job-threads 1' \
    sh "$work/tmpfs" "$ftclab" >"$work/tmpfs.log" 2>&1 &
  pid=$!
  serve_pids+=("$pid")
  serve_listening "$work/tmpfs.log"
  expect_storage_full "full tmpfs" "$work/tmpfs/data" "$work/tmpfs.log" "database or disk is full"
  serve_stop
else
  echo "disk_full_test: cannot mount a tmpfs here (unshare -m or mount refused): the full file system case did not run"
fi

echo "disk_full_test: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
