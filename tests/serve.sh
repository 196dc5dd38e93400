# Sourced by the shell tests that run `ftclab serve` (after check.sh; the
# test sets $ftclab). Every wait here is for a state, with a deadline far
# beyond any machine's speed: a deadline that runs out is a named failure.
#
#   serve_needs TOOL...       exit 1 naming a missing tool (scripts/install-deps installs them)
#   serve_start LOG ARGS...   `$ftclab serve --port 0 ARGS...` in the background, its output in
#                             LOG; sets pid (kept in serve_pids) and port once it listens. A
#                             server that exits or does not listen within 60 s ends the test
#                             (exit 1) with its log printed
#   serve_listening LOG       the same wait, for a server the test started itself (in a
#                             wrapper: ulimit, unshare) and put in pid and serve_pids
#   serve_stop [PID]          SIGTERM ($pid by default); the server must be gone within 60 s,
#                             else it is killed and the check "the server stops on SIGTERM" fails
#   serve_cleanup             kill -9 every server started here (the test's EXIT trap calls it)
#   api PATH [CURL ARGS...]   the service's /api/v1 PATH on $port
#   field ID JQ               JQ of job ID's document
#   wait_done ID [SECONDS]    until job ID is neither queued nor running (default 600 s);
#                             status 1 if it never ends
#   wait_progress ID N        until job ID's progress.done is at least N (at most 600 s);
#                             status 1 if it succeeds first or never gets there
serve_pids=()
pid=""
port=""
serve_test="$(basename "$0" .sh)"

serve_needs() {
  local tool
  for tool in "$@"; do
    command -v "$tool" >/dev/null || { echo "$serve_test: needs $tool (scripts/install-deps)"; exit 1; }
  done
}

serve_start() {
  local log="$1"; shift
  "$ftclab" serve --port 0 "$@" >"$log" 2>&1 &
  pid=$!
  serve_pids+=("$pid")
  serve_listening "$log"
}

serve_listening() {
  local log="$1"
  port=""
  local deadline=$((SECONDS + 60))
  while [ $SECONDS -lt $deadline ] && kill -0 "$pid" 2>/dev/null; do
    port=$(sed -n 's|^ftclab serve: listening on http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$log")
    [ -n "$port" ] && return 0
    sleep 0.02
  done
  echo "$serve_test: the server did not start:"; cat "$log"
  exit 1
}

serve_stop() {
  local p="${1:-$pid}"
  kill -TERM "$p" 2>/dev/null
  local deadline=$((SECONDS + 60))
  while [ $SECONDS -lt $deadline ] && kill -0 "$p" 2>/dev/null; do sleep 0.02; done
  local stopped=yes
  kill -0 "$p" 2>/dev/null && { stopped=no; kill -9 "$p"; }
  wait "$p" 2>/dev/null
  check "the server stops on SIGTERM" test "$stopped" = yes
}

serve_cleanup() {
  local p
  for p in "${serve_pids[@]}"; do kill -9 "$p" 2>/dev/null && wait "$p" 2>/dev/null; done
  return 0
}

api() { curl -s --max-time 30 "http://127.0.0.1:$port/api/v1$1" "${@:2}"; }
field() { api "/jobs/$1" | jq -r "$2"; }

wait_done() {
  local deadline=$((SECONDS + ${2:-600}))
  while [ $SECONDS -lt $deadline ]; do
    case "$(field "$1" .status)" in queued|running) sleep 0.02 ;; *) return 0 ;; esac
  done
  return 1
}

wait_progress() {
  local deadline=$((SECONDS + 600))
  while [ $SECONDS -lt $deadline ]; do
    [ "$(field "$1" .progress.done)" -ge "$2" ] 2>/dev/null && return 0
    [ "$(field "$1" .status)" = "succeeded" ] && return 1
    sleep 0.01
  done
  return 1
}
