# Sourced by the shell tests: `start_serve DIR ARGS...` starts `$ftclab serve
# --port 0 --data DIR/data ARGS...` in the background, logging to
# DIR/serve.out and DIR/serve.err, and sets serve_pid and port once it
# listens (port empty if it never did within 10 s).
start_serve() {
  local dir="$1"; shift
  "$ftclab" serve --port 0 --data "$dir/data" "$@" >"$dir/serve.out" 2>"$dir/serve.err" &
  serve_pid=$!
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's|.*listening on http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$dir/serve.out")
    [ -n "$port" ] && break
    sleep 0.1
  done
}
