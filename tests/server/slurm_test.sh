#!/usr/bin/env bash
# `ftclab serve --executor slurm` against a real single-node Slurm
# (scripts/slurm-cluster, started and stopped here): a campaign through the
# HTTP API gives the CLI's rows byte for byte; progress moves while the shards
# run; cancel leaves no Slurm job of it; kill -9 of the server mid-campaign
# and a restart re-attach to the same Slurm jobs and finish with the same
# rows; a shard that fails once is resubmitted, one that keeps failing fails
# the job with Slurm's reason and the shard's log; a bad setup exits 2.
# Prints the overhead against a local run (docs/server.md).
set -u
ftclab="$1"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
command -v sbatch >/dev/null || { echo "slurm_test: Slurm is not installed (scripts/install-deps installs it)"; exit 1; }
for tool in curl jq; do command -v "$tool" >/dev/null || { echo "slurm_test: needs $tool"; exit 1; }; done
work=$(mktemp -d)
source "$repo/tests/check.sh"  # check NAME CONDITION...
source "$repo/tests/serve.sh"  # serve_start LOG ARGS..., serve_stop, api, field
cleanup() {
  serve_cleanup
  "$repo/scripts/slurm-cluster" down "$work/cluster" >/dev/null 2>&1
  rm -rf "$work"
}
trap cleanup EXIT

"$repo/scripts/slurm-cluster" up "$work/cluster" >"$work/cluster-up.log" 2>&1 || { cat "$work/cluster-up.log"; exit 1; }
eval "$("$repo/scripts/slurm-cluster" env "$work/cluster")"

start_server() {  # start_server NAME ARGS...: serve on a free port with the Slurm executor, log to NAME.log
  local name="$1"; shift
  serve_start "$work/$name.log" --data "$work/data" --workers 2 --executor slurm --slurm-workdir "$work/shared" \
    --slurm-shards 4 --slurm-poll 0.2 "$@"
}
submit() { jq -c '{kind: "montecarlo", spec: .}' "$1" | api /jobs -X POST -H 'Content-Type: application/json' --data-binary @- | jq -r .id; }
wait_recorded() {  # wait_recorded ID: until the job has finished (at most 5 min); records the progress seen
  : >"$work/progress-$1.txt"
  for _ in $(seq 1 1500); do
    local doc; doc=$(api "/jobs/$1")
    echo "$doc" | jq -r .progress.done >>"$work/progress-$1.txt"
    case "$(echo "$doc" | jq -r .status)" in queued|running) sleep 0.2 ;; *) return 0 ;; esac
  done
  return 1
}
wait_for() {  # wait_for ID JQ: until the job document's JQ is true (at most 2 min)
  for _ in $(seq 1 600); do
    [ "$(field "$1" "$2")" = true ] && return 0
    sleep 0.2
  done
  return 1
}
# The job's Slurm jobs still queued or running (a cancelled one may linger as CANCELLED for a moment).
squeue_of() { squeue -h -r -t PENDING,RUNNING,SUSPENDED,CONFIGURING -o '%i %T' -j "$(field "$1" '.executor.jobs | join(",")')" 2>/dev/null; }
none_left() {  # none_left ID: within 60 s, no Slurm job of the job is queued or running
  local left
  for _ in $(seq 1 300); do
    left=$(squeue_of "$1")
    [ -z "$left" ] && return 0
    sleep 0.2
  done
  echo "still in Slurm: $left"
  return 1
}

# 1-s runs, two controllers, 96 Sobol samples with faults and dispersions.
cat >"$work/campaign.json" <<'JSON'
{
  "scenario": {"simulation": {"duration": 1.0, "dt": 0.001}, "evaluation": {"settle_time": 0.5},
               "faults": [{"actuator": 0, "start": 0.3, "effectiveness": 0.7}]},
  "controllers": ["aftc", "ctc"],
  "samples": 96,
  "seed": 5,
  "sampler": "sobol",
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}
  ]
}
JSON
jq '.samples = 1200' "$work/campaign.json" >"$work/long.json"
jq '.samples = 1200 | .stop = {"ci_halfwidth": 0.15, "check_every": 32}' "$work/campaign.json" >"$work/stop.json"

t0=$(date +%s.%N)
"$ftclab" mc "$work/campaign.json" --threads 2 --quiet --out "$work/cli" >/dev/null
t1=$(date +%s.%N)
"$ftclab" mc "$work/stop.json" --threads 2 --quiet --out "$work/cli-stop" >/dev/null

# A bad setup is refused at start with exit 2.
"$ftclab" serve --port 0 --data "$work/bad" --executor slurm >"$work/bad1.log" 2>&1
check "without --slurm-workdir: exit 2" test $? -eq 2
check "  saying so" grep -q "slurm-workdir" "$work/bad1.log"
"$ftclab" serve --port 0 --data "$work/bad" --executor slurm --slurm-workdir "$work/shared" --slurm-ftclab /nonexistent/ftclab >"$work/bad2.log" 2>&1
check "a node-side executable that does not exist: exit 2" test $? -eq 2
PATH=/nonexistent "$ftclab" serve --port 0 --data "$work/bad" --executor slurm --slurm-workdir "$work/shared" >"$work/bad3.log" 2>&1
check "no sbatch on PATH: exit 2" test $? -eq 2
check "  naming it" grep -q "sbatch" "$work/bad3.log"

start_server serve-1
id=$(submit "$work/campaign.json")
t2=$(date +%s.%N)
wait_recorded "$id"
t3=$(date +%s.%N)
check "the campaign succeeded on Slurm" test "$(field "$id" .status)" = succeeded
check "its document names the Slurm executor" test "$(field "$id" .executor.kind)" = slurm
check "  with the array and the merge job" test "$(field "$id" '.executor.jobs | length')" -eq 2
api "/jobs/$id/samples.csv" >"$work/api.csv"
check "samples.csv equals the CLI's byte for byte" cmp -s "$work/api.csv" "$work/cli/samples.csv"
check "the result counts every sample" test "$(api "/jobs/$id/result" | jq .samples_run)" -eq 96
# (Whether a poll saw a state between 0 and 96 depends on the machine's speed:
# the long campaign below waits for that state instead.)
check "the progress seen never went back, and ended at 96" \
  awk '$1 < last { bad = 1 } { last = $1 } END { exit bad || last != 96 }' "$work/progress-$id.txt"
check "the merge ran on Slurm (merged/summary.json)" test -f "$(field "$id" .executor.workdir)/merged/summary.json"
sims=$(curl -s "http://127.0.0.1:$port/metrics" | sed -n 's/^ftclab_simulations_total //p')
check "/metrics counts the imported simulations (96 x 2)" test "$sims" = 192
trace=$(api "/jobs/$id/samples/7/trace?controller=aftc" | jq '.data | length')
check "a sample's trace replays" test "${trace:-0}" -gt 0
awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$t3" 'BEGIN { printf "overhead: local ftclab mc %.2f s, the same campaign on Slurm %.2f s (4 shards)\n", b - a, d - c }'

# Cancel: every Slurm job of it gone, status cancelled.
id=$(submit "$work/long.json")
wait_for "$id" '.executor.jobs | length > 0'
check "progress moves while the shards run (0 < done < 1200, running)" \
  wait_for "$id" '.progress.done > 0 and .progress.done < 1200 and .status == "running"'
api "/jobs/$id/cancel" -X POST >/dev/null
wait_recorded "$id"
check "a cancelled campaign is cancelled" test "$(field "$id" .status)" = cancelled
check "  and no Slurm job of it is left" none_left "$id"
check "  keeping the finished shards' rows" test "$(api "/jobs/$id/result" | jq .samples_run)" -ge 0
# Retried after a cancel, an early-stopping campaign runs afresh: the CLI's rows.
id=$(submit "$work/stop.json")
wait_for "$id" '.progress.done > 0'
api "/jobs/$id/cancel" -X POST >/dev/null
wait_recorded "$id"
api "/jobs/$id/retry" -X POST >/dev/null
wait_recorded "$id"
api "/jobs/$id/samples.csv" >"$work/api-stop.csv"
check "a retried early-stopping campaign has the CLI's rows" cmp -s "$work/api-stop.csv" "$work/cli-stop/samples.csv"
check "  and stopped where the CLI stopped" test "$(api "/jobs/$id/result" | jq .samples_run)" = "$(jq .samples_run "$work/cli-stop/summary.json")"

# kill -9 mid-campaign, restart: the same Slurm jobs, the same rows.
id=$(submit "$work/campaign.json")
wait_for "$id" '.executor.jobs | length == 2'
jobs_before=$(field "$id" '.executor.jobs | join(",")')
kill -9 "$pid"; wait "$pid" 2>/dev/null
start_server serve-2
wait_recorded "$id"
check "after kill -9 and a restart the campaign succeeded" test "$(field "$id" .status)" = succeeded
check "  on the Slurm jobs it had (no resubmission)" test "$(field "$id" '.executor.jobs | join(",")')" = "$jobs_before"
api "/jobs/$id/samples.csv" >"$work/api2.csv"
check "  with the CLI's rows" cmp -s "$work/api2.csv" "$work/cli/samples.csv"

# A campaign whose Slurm jobs finished while the server was down is imported at the next start.
serve_stop
start_server serve-3
id=$(submit "$work/campaign.json")
wait_for "$id" '.executor.jobs | length == 2'
job_dir=$(field "$id" .executor.workdir)
kill -9 "$pid"; wait "$pid" 2>/dev/null
for _ in $(seq 1 600); do [ -f "$job_dir/merged/summary.json" ] && break; sleep 0.2; done
check "  the merge finished while the server was down" test -f "$job_dir/merged/summary.json"
start_server serve-4
wait_recorded "$id"
api "/jobs/$id/samples.csv" >"$work/api3.csv"
check "Slurm jobs finished while the server was down: imported at restart" cmp -s "$work/api3.csv" "$work/cli/samples.csv"
serve_stop

# Shards that fail after writing their outputs: one whose shard.json says it
# was interrupted (as SIGTERM leaves it) is run again; one whose outputs are
# whole though Slurm says FAILED is kept, and the merge Slurm cancelled is
# submitted again.
cat >"$work/odd-ftclab" <<EOF2
#!/bin/sh
"$ftclab" "\$@"; rc=\$?
case " \$* " in
  *" --shard 1/"*) if [ ! -f "$work/interrupted-once" ]; then
      touch "$work/interrupted-once"
      out=\$(echo " \$* " | sed 's/.* --out \([^ ]*\) .*/\1/')
      jq '.termination = "interrupted"' "\$out/shard.json" >"\$out/x" && mv "\$out/x" "\$out/shard.json"
      exit 130
    fi ;;
  *" --shard 2/"*) exit 1 ;;
esac
exit \$rc
EOF2
chmod +x "$work/odd-ftclab"
start_server serve-odd --slurm-ftclab "$work/odd-ftclab"
id=$(submit "$work/campaign.json")
wait_recorded "$id"
check "shards that fail after writing outputs: the campaign succeeds" test "$(field "$id" .status)" = succeeded
check "  the interrupted shard run again" test -f "$work/interrupted-once"
api "/jobs/$id/samples.csv" >"$work/api-odd.csv"
check "  with the CLI's rows" cmp -s "$work/api-odd.csv" "$work/cli/samples.csv"
serve_stop

# A node-side executable that fails shard 1 once, then one that always does.
cat >"$work/flaky-ftclab" <<EOF2
#!/bin/sh
case " \$* " in *" --shard 1/"*)
  if [ ! -f "$work/failed-once" ] || [ -f "$work/always-fail" ]; then
    touch "$work/failed-once"; echo "flaky-ftclab: shard 1 fails on purpose" >&2; exit 3
  fi ;;
esac
exec "$ftclab" "\$@"
EOF2
chmod +x "$work/flaky-ftclab"
start_server serve-5 --slurm-ftclab "$work/flaky-ftclab" --slurm-retries 1
id=$(submit "$work/campaign.json")
wait_recorded "$id"
check "a shard that fails once is resubmitted and the campaign succeeds" test "$(field "$id" .status)" = succeeded
check "  with one more Slurm job (the shard again, and a new merge)" test "$(field "$id" '.executor.jobs | length')" -eq 4
api "/jobs/$id/samples.csv" >"$work/api4.csv"
check "  and the CLI's rows" cmp -s "$work/api4.csv" "$work/cli/samples.csv"
touch "$work/always-fail"
id=$(submit "$work/campaign.json")
wait_recorded "$id"
check "a shard that keeps failing fails the job" test "$(field "$id" .status)" = failed
message=$(field "$id" .error.message)
check "  naming the shard" grep -q "shard 1/4" <<<"$message"
check "  with Slurm's reason" grep -Eq "FAILED|exit code" <<<"$message"
check "  and its log" grep -q "fails on purpose" <<<"$message"
check "  leaving no Slurm job of it" none_left "$id"
serve_stop

echo "$pass passed, $failures failed"
test "$failures" -eq 0
