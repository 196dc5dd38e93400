#!/usr/bin/env bash
# Damaged stores, for real: `ftclab serve` refuses a 0-byte store file naming
# it; `ftclab store check` and `ftclab store backup` run while a server works
# on the folder; a server started on the backup serves the same result; a
# flipped byte of a stored result is named by `store check` (exit 1) and is a
# 500 store_corrupt, not a 200.
set -u
ftclab="$1"
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_start LOG ARGS..., serve_stop, api, wait_done
trap 'serve_cleanup; rm -rf "$work"' EXIT
serve_needs curl jq
start_server() { serve_start "$2" --data "$1" --workers 1 --job-threads 1; }  # start_server DATA LOG
status_of() { curl -s -o /dev/null -w '%{http_code}' --max-time 30 "http://127.0.0.1:$port/api/v1$1"; }

# A 0-byte store file: refused, naming it, exit 1; the file is left alone.
mkdir -p "$work/empty"
: >"$work/empty/ftclab.db"
"$ftclab" serve --port 0 --data "$work/empty" >"$work/empty.log" 2>&1
check "a 0-byte store: serve exits 1" test $? -eq 1
check "a 0-byte store: the message names the file" grep -q "$work/empty/ftclab.db: the file is empty (0 bytes)" "$work/empty.log"
check "a 0-byte store: the file is left as it was" test ! -s "$work/empty/ftclab.db"
"$ftclab" store check --data "$work/empty" >"$work/empty-check.log" 2>&1
check "a 0-byte store: store check exits 1" test $? -eq 1

# A server with a finished job; check and backup while it runs.
start_server "$work/data" "$work/serve-1.log"
server1=$pid
scenario='{"simulation": {"duration": 2.0, "dt": 0.001}, "evaluation": {"settle_time": 1.0}}'
spec="{\"kind\": \"simulate\", \"spec\": $scenario}"
id=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary "$spec" | jq -r .id)
check "the job is accepted (id $id)" test "$id" -gt 0
check "the job finishes" wait_done "$id"
check "the job succeeded" test "$(api "/jobs/$id" | jq -r .status)" = succeeded
api "/jobs/$id/result" >"$work/result.json"
has_metrics() { jq -e .metrics "$1" >/dev/null; }
check "the result is served" has_metrics "$work/result.json"
# A campaign keeps writing while the backup runs.
campaign="{\"kind\": \"montecarlo\", \"spec\": {\"scenario\": $scenario, \"controllers\": [\"aftc\"], \"samples\": 400, \"seed\": 3}}"
mc=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary "$campaign" | jq -r .id)
check "the campaign is accepted (id $mc)" test "$mc" -gt 0
"$ftclab" store check --data "$work/data" >"$work/check.log" 2>&1
check "store check on the live folder: exit 0" test $? -eq 0
check "store check says ok" test "$(tail -1 "$work/check.log")" = ok
"$ftclab" store backup --data "$work/data" "$work/backup" >"$work/backup.log" 2>&1
check "store backup while the server runs: exit 0" test $? -eq 0 || cat "$work/backup.log"
check "the backup has its marker" test -s "$work/backup/ftclab.db.high-water"
"$ftclab" store check --data "$work/backup" >"$work/check-backup.log" 2>&1
check "the backup passes store check" test $? -eq 0 || cat "$work/check-backup.log"
serve_stop "$server1"

# A server on the backup serves the same result.
start_server "$work/backup" "$work/serve-2.log"
check "the backup serves the same result" test "$(api "/jobs/$id/result")" = "$(cat "$work/result.json")"
serve_stop

# Flip bytes of the stored result in a copy of the backup (no server on it).
cp -r "$work/backup" "$work/damaged"
# The simulate job's own bytes: its metric with its value (a finished
# campaign's summary also names the metric, and may come first in the file).
# Every copy of them: a page the server rewrote later (it resumed the
# campaign on the backup) may leave a stale copy before the live one.
needle=$(grep -o '"max_error_after_settle"[^,]*' "$work/result.json" | head -1)
offsets=$(grep -obaF "$needle" "$work/damaged/ftclab.db" | cut -d: -f1)
check "the result's bytes are in the file" test -n "$offsets"
for at in $offsets; do
  printf 'MAX' | dd of="$work/damaged/ftclab.db" bs=1 seek=$((at + 1)) conv=notrunc status=none
done
"$ftclab" store check --data "$work/damaged" >"$work/check-damaged.log" 2>&1
check "store check on the damaged copy: exit 1" test $? -eq 1
check "store check names the job and the row" grep -q "damaged: job $id result" "$work/check-damaged.log"
"$ftclab" store backup --data "$work/damaged" "$work/backup-of-damaged" >"$work/backup-damaged.log" 2>&1
check "a damaged store is not backed up: exit 1" test $? -eq 1
check "nothing is left in the backup folder" test ! -e "$work/backup-of-damaged/ftclab.db"
start_server "$work/damaged" "$work/serve-3.log"
check "the damaged result is a 500" test "$(status_of "/jobs/$id/result")" = 500
check "with code store_corrupt" test "$(api "/jobs/$id/result" | jq -r .error.code)" = store_corrupt
check "the log names the job" grep -q "store damaged: job $id" "$work/serve-3.log"
serve_stop

# Read-only media (issue 32): SQLite cannot make a WAL store's -shm file
# there, and `store check` called a sound store DAMAGED. A real read-only
# mount: a bind mount remounted ro in a private mount namespace (unshare -m),
# so that nothing leaks out and it ends with the command. As root, chmod would
# not stop writes; a read-only mount does.
on_read_only() {  # on_read_only DIR CMD...: CMD with DIR mounted read-only
  unshare -m --propagation private sh -c 'mount --bind "$1" "$1" && mount -o remount,bind,ro "$1" && shift && exec "$@"' sh "$@"
}
mkdir -p "$work/probe"
if on_read_only "$work/probe" true 2>/dev/null && ! on_read_only "$work/probe" touch "$work/probe/x" 2>/dev/null; then
  # A WAL store a server closed cleanly: no -wal, the main file holds everything.
  check "the backup is a WAL store without a -wal file" test ! -e "$work/backup/ftclab.db-wal"
  on_read_only "$work/backup" "$ftclab" store check --data "$work/backup" >"$work/check-ro.log" 2>&1
  check "a sound store on read-only media: exit 0" test $? -eq 0
  check "it says ok" test "$(tail -1 "$work/check-ro.log")" = ok
  check "it says it read the store as immutable" grep -q "read-only media .* read as immutable" "$work/check-ro.log"
  check "it verified the result's checksum" grep -q "checksums verified: [1-9]" "$work/check-ro.log"
  # A backup from read-only media (a snapshot to restore from) is made, and is sound.
  on_read_only "$work/backup" "$ftclab" store backup --data "$work/backup" "$work/backup-from-ro" >"$work/backup-ro.log" 2>&1
  check "a backup of a store on read-only media: exit 0" test $? -eq 0
  "$ftclab" store check --data "$work/backup-from-ro" >"$work/check-backup-ro.log" 2>&1
  check "that backup passes store check" test $? -eq 0
  check "it is the same store, with the same jobs" test "$(sed -n 2p "$work/check-backup-ro.log")" = "$(sed -n 2p "$work/check-ro.log")"
  on_read_only "$work/damaged" "$ftclab" store check --data "$work/damaged" >"$work/check-ro-damaged.log" 2>&1
  check "a damaged store on read-only media: exit 1" test $? -eq 1
  check "it names the damaged row" grep -q "damaged: job $id result" "$work/check-ro-damaged.log"
  check "it says DAMAGED" grep -q "^DAMAGED" "$work/check-ro-damaged.log"
  # Killed with a write-ahead log that holds changes: read through its -shm;
  # without the -shm it cannot be read there, and says so (not DAMAGED).
  cp -r "$work/backup" "$work/crashed"
  start_server "$work/crashed" "$work/serve-crashed.log"
  crashed_job=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary "$spec" | jq -r .id)
  check "a job on the copy finishes" wait_done "$crashed_job"
  kill -9 "$pid"; wait "$pid" 2>/dev/null
  check "kill -9 left a write-ahead log with changes" test -s "$work/crashed/ftclab.db-wal"
  on_read_only "$work/crashed" "$ftclab" store check --data "$work/crashed" >"$work/check-ro-crashed.log" 2>&1
  check "a sound store with its -wal and -shm on read-only media: exit 0" test $? -eq 0
  check "it counts the job in the log" grep -q "highest id issued $crashed_job" "$work/check-ro-crashed.log"
  rm -f "$work/crashed/ftclab.db-shm"
  on_read_only "$work/crashed" "$ftclab" store check --data "$work/crashed" >"$work/check-ro-noshm.log" 2>&1
  check "a log with changes but no -shm on read-only media: exit 1" test $? -eq 1
  check "it says NOT CHECKED, not DAMAGED" grep -q "^NOT CHECKED: .*copy the data folder to writable media" "$work/check-ro-noshm.log"
else
  echo "store_test: no read-only mount here (unshare -m or mount refused): the read-only media checks did not run"
fi

# The backup's ftclab.db alone copied over the live folder's: lost jobs.
start_server "$work/data" "$work/serve-4.log"
api /jobs -X POST -H 'Content-Type: application/json' --data-binary "$spec" >/dev/null
serve_stop
cp "$work/backup/ftclab.db" "$work/data/ftclab.db"
rm -f "$work/data/ftclab.db-wal" "$work/data/ftclab.db-shm"
"$ftclab" serve --port 0 --data "$work/data" >"$work/serve-5.log" 2>&1
check "an older store in the folder: serve exits 1" test $? -eq 1
check "the message says which jobs are lost" grep -q "are lost" "$work/serve-5.log"
serve_start "$work/serve-6.log" --data "$work/data" --accept-lost-jobs
check "--accept-lost-jobs starts on it" grep -q "listening on" "$work/serve-6.log"
serve_stop

echo "store_test: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
