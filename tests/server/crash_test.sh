#!/usr/bin/env bash
# Crash safety of `ftclab serve`, for real: start it on a temporary data
# folder, submit a campaign, kill -9 the server in the middle of it (twice),
# start it again each time, wait for completion, and compare the result and
# the rows with `ftclab mc` on the same spec. Also: a queued job stays queued
# across the crash, a finished result is served unchanged, only the missing
# samples are computed after a restart, SIGTERM stops the server cleanly.
set -u
ftclab="$1"
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_start LOG ARGS..., api, field, wait_done, wait_progress
trap 'serve_cleanup; rm -rf "$work"' EXIT
serve_needs curl jq
start_server() { serve_start "$work/serve-$1.log" --data "$work/data" --workers 1 --job-threads 1; }  # start_server N

# 2-s runs, two controllers, 1024 scrambled-Sobol samples: a few seconds on one thread.
cat >"$work/campaign.json" <<'JSON'
{
  "scenario": {
    "simulation": {"duration": 2.0, "dt": 0.001},
    "evaluation": {"settle_time": 1.0},
    "sensors": {"angle_noise_std": 1e-5},
    "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.7}, {"actuator": 1, "start": 0.8, "effectiveness": 0.8}]
  },
  "controllers": ["aftc", "ctc"],
  "samples": 1024,
  "seed": 11,
  "sampler": "sobol",
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/1/start", "distribution": "uniform", "low": 0.2, "high": 1.5},
    {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5},
    {"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.8, "high": 1.2}
  ]
}
JSON
total=1024
jq -c '{kind: "montecarlo", name: "crash test", spec: .}' "$work/campaign.json" >"$work/submit.json"
jq -c '{kind: "simulate", spec: .scenario}' "$work/campaign.json" >"$work/simulate.json"

start_server 1
first=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary @"$work/simulate.json" | jq -r .id)
wait_done "$first"
api "/jobs/$first/result" >"$work/first-result.json"
check "a simulation succeeded" test "$(field "$first" .status)" = succeeded
mc=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary @"$work/submit.json" | jq -r .id)
queued=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary @"$work/simulate.json" | jq -r .id)
check "campaign accepted" test "$mc" -gt 0
check "campaign running mid-way before the first kill" wait_progress "$mc" 300
kill -9 "$pid"; wait "$pid" 2>/dev/null
stored1=$(sqlite3 "$work/data/ftclab.db" "SELECT COUNT(*) FROM samples WHERE job_id=$mc" 2>/dev/null || echo "?")

start_server 2
check "the log names the interrupted campaign" grep -q "were running when the last server stopped: $mc" "$work/serve-2.log"
check "the queued job is still queued after kill -9" test "$(field "$queued" .status)" = queued
resumed1=$(field "$mc" .resumed_from)
check "second start resumed from stored rows (got $resumed1)" test "$resumed1" -gt 0 -a "$resumed1" -lt "$total"
[ "$stored1" = "?" ] || check "resumed_from is what the store held ($stored1)" test "$resumed1" -eq "$stored1"
check "campaign running mid-way before the second kill" wait_progress "$mc" $((resumed1 + 300))
kill -9 "$pid"; wait "$pid" 2>/dev/null

start_server 3
resumed2=$(field "$mc" .resumed_from)
check "third start resumed further ($resumed1 < $resumed2 < $total)" test "$resumed2" -gt "$resumed1" -a "$resumed2" -lt "$total"
check "the campaign finishes" wait_done "$mc"
check "campaign succeeded" test "$(field "$mc" .status)" = succeeded
check "three attempts" test "$(field "$mc" .attempts)" -eq 3
check "all samples done" test "$(field "$mc" .progress.done)" -eq "$total"
api "/jobs/$mc/result" >"$work/server-summary.json"
api "/jobs/$mc/samples.csv" >"$work/server-samples.csv"
check "the queued job ran after the campaign" wait_done "$queued"
check "the queued job succeeded" test "$(field "$queued" .status)" = succeeded
sims=$(curl -s "http://127.0.0.1:$port/metrics" | sed -n 's/^ftclab_simulations_total //p')
check "the last server ran only the missing samples: $sims = 2 x ($total - $resumed2) + 1" \
  test "$sims" -eq $((2 * (total - resumed2) + 1))
api "/jobs/$first/result" >"$work/first-result-after.json"
check "a finished result is unchanged across restarts" cmp -s "$work/first-result.json" "$work/first-result-after.json"

# A retried job is queued again; a free worker may already have taken it when
# the answer is written (the job read on stdin).
queued_or_running() { jq -e '.status == "queued" or .status == "running"' >/dev/null; }

# A tuning run killed outright is marked interrupted; retry starts it again.
if api /health | jq -e '.kinds | index("tune")' >/dev/null; then
  jq -c '{kind: "tune", name: "killed tuning", spec: {campaign: {scenario: .scenario, seed: 3, dispersions: .dispersions[0:1]},
          parameters: [{name: "k1", low: 0.01, high: 5, scale: "log"}], objective: {metric: "max_error_after_settle", aggregate: "mean"},
          algorithm: "LN_BOBYQA", xtol_abs: 0, max_evaluations: 100000, train_samples: 4, validation_samples: 8}}' "$work/campaign.json" >"$work/tune.json"
  tune=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary @"$work/tune.json" | jq -r .id)
  check "tuning running before the kill" wait_progress "$tune" 3
  kill -9 "$pid"; wait "$pid" 2>/dev/null
  start_server 4
  check "killed tuning is interrupted" test "$(field "$tune" .status)" = interrupted
  check "interrupted has its error code" test "$(field "$tune" .error.code)" = interrupted
  done_before=$(field "$tune" .progress.done)
  check "the killed attempt's evaluations are kept" \
    test "$(api "/jobs/$tune/history.csv" | tail -n +2 | wc -l)" -ge "$done_before" -a "$done_before" -ge 3
  check "retry queues it again" queued_or_running <<<"$(api "/jobs/$tune/retry" -X POST)"
  check "the retried tuning runs" wait_progress "$tune" 2
  api "/jobs/$tune/cancel" -X POST >/dev/null
  check "the retried tuning stops on cancel" wait_done "$tune"
  check "cancelled tuning keeps a history" test "$(api "/jobs/$tune/history.csv" | wc -l)" -ge 2
fi

# A comparison killed outright: the same, with the history of every contender's evaluations so far.
if api /health | jq -e '.kinds | index("compare")' >/dev/null; then
  jq -c '{kind: "compare", name: "killed comparison", spec: (.spec | del(.controller, .parameters) |
          .contenders = [{controller: "aftc", parameters: [{name: "k1", low: 0.01, high: 5, scale: "log"}]},
                         {controller: "pd", parameters: [{name: "kp", low: 100, high: 3000, scale: "log"}]}])}' \
    "$work/tune.json" >"$work/compare.json"
  cmp_id=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary @"$work/compare.json" | jq -r .id)
  check "comparison running before the kill" wait_progress "$cmp_id" 3
  kill -9 "$pid"; wait "$pid" 2>/dev/null
  start_server 5
  check "killed comparison is interrupted" test "$(field "$cmp_id" .status)" = interrupted
  done_before=$(field "$cmp_id" .progress.done)
  check "the killed comparison's evaluations are kept" \
    test "$(api "/jobs/$cmp_id/history.csv" | tail -n +2 | wc -l)" -ge "$done_before" -a "$done_before" -ge 3
  check "its history names the contender" test "$(api "/jobs/$cmp_id/history.csv" | sed -n 2p | cut -d, -f1)" = aftc
  check "retry queues the comparison again" queued_or_running <<<"$(api "/jobs/$cmp_id/retry" -X POST)"
  check "the retried comparison runs" wait_progress "$cmp_id" 2
  api "/jobs/$cmp_id/cancel" -X POST >/dev/null
  check "the retried comparison stops on cancel" wait_done "$cmp_id"
  check "a cancelled comparison has a result" test "$(api "/jobs/$cmp_id/result" | jq -r .cancelled)" = true
fi

kill -TERM "$pid"
wait "$pid"
check "SIGTERM stops the server with exit 0" test $? -eq 0
check "the stop is logged" grep -q "ftclab serve: stopping (SIGTERM)" "$work"/serve-*.log

# The same spec through the CLI, uninterrupted.
"$ftclab" mc "$work/campaign.json" --quiet --out "$work/cli" >/dev/null
check "ftclab mc exits 0" test $? -eq 0
check "samples.csv identical to the CLI's" cmp -s "$work/server-samples.csv" "$work/cli/samples.csv"
facts='del(.wall_time_s, .sims_per_second, .threads)'
jq -S "$facts" "$work/server-summary.json" >"$work/server-summary.sorted"
jq -S "$facts" "$work/cli/summary.json" >"$work/cli-summary.sorted"
check "summary identical to the CLI's (but for time and threads)" cmp -s "$work/server-summary.sorted" "$work/cli-summary.sorted"
cmp -s "$work/server-summary.sorted" "$work/cli-summary.sorted" || diff "$work/server-summary.sorted" "$work/cli-summary.sorted" | head -20
check "summary complete" test "$(jq -r .partial "$work/server-summary.json")" = false

echo "crash_test: kill -9 after $resumed1 and $resumed2 of $total samples stored; $pass passed, $failures failed"
[ "$failures" -eq 0 ]
