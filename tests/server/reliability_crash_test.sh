#!/usr/bin/env bash
# A subset-simulation campaign in `ftclab serve`, for real: kill -9 the server
# in the middle of the estimator's levels, start it again, and check that the
# job resumes from its stored rows (only the rows after them are simulated),
# that its samples.csv holds every row with its level and that rows and
# estimates equal `ftclab mc` on the same spec.
set -u
ftclab="$1"
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_start LOG ARGS..., api, field, wait_done, wait_progress
trap 'serve_cleanup; rm -rf "$work"' EXIT
serve_needs curl jq
start_server() { serve_start "$work/serve-$1.log" --data "$work/data" --workers 1 --job-threads 1; }

# 12-s runs, two controllers, levels of 200 samples: aftc climbs 4 levels to
# p ~ 5e-4 (739 simulations), ctc fails everywhere (level 0 only, 200).
cat >"$work/campaign.json" <<'JSON'
{
  "scenario": {
    "simulation": {"duration": 12.0, "dt": 0.001},
    "evaluation": {"settle_time": 1.0},
    "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.7}, {"actuator": 1, "start": 0.8, "effectiveness": 0.8}]
  },
  "controllers": ["aftc", "ctc"],
  "seed": 5,
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/1/start", "distribution": "uniform", "low": 0.2, "high": 1.5},
    {"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.8, "high": 1.2}
  ],
  "estimator": {"method": "subset", "samples_per_level": 200, "max_levels": 6},
  "limit_state": {"metric": "max_error_after_settle", "threshold": 0.325}
}
JSON
jq -c '{kind: "montecarlo", name: "subset crash test", spec: .}' "$work/campaign.json" >"$work/submit.json"

# The same spec through the CLI, uninterrupted: the reference.
"$ftclab" mc "$work/campaign.json" --threads 1 --quiet --out "$work/cli" >/dev/null
check "ftclab mc exits 0" test $? -eq 0
rows_aftc=$(grep -c '^[0-9]*,aftc,' "$work/cli/samples.csv")
levels_aftc=$(jq '.reliability.aftc.levels | length' "$work/cli/summary.json")
check "the fixture has several levels for aftc (got $levels_aftc, $rows_aftc rows)" test "$levels_aftc" -ge 3
total_rows=$(($(wc -l <"$work/cli/samples.csv") - 1))

start_server 1
mc=$(api /jobs -X POST -H 'Content-Type: application/json' --data-binary @"$work/submit.json" | jq -r .id)
check "campaign accepted" test "$mc" -gt 0
check "progress counts against the worst case (max_levels x samples_per_level)" test "$(field "$mc" .progress.total)" -eq 1200
# In aftc's second level (its level 0 is 200 simulations): kill -9.
check "the estimator is past its first level before the kill" wait_progress "$mc" 130
kill -9 "$pid"; wait "$pid" 2>/dev/null
stored=$(sqlite3 "$work/data/ftclab.db" "SELECT COUNT(*) FROM samples WHERE job_id=$mc" 2>/dev/null || echo "?")

start_server 2
check "the log names the interrupted campaign" grep -q "were running when the last server stopped: $mc" "$work/serve-2.log"
resumed=$(field "$mc" .resumed_from)
check "the second start resumed from stored rows (got $resumed of $total_rows)" test "$resumed" -gt 0 -a "$resumed" -lt "$total_rows"
[ "$stored" = "?" ] || check "resumed_from is what the store held ($stored)" test "$resumed" -eq "$stored"
check "the campaign finishes" wait_done "$mc"
check "campaign succeeded" test "$(field "$mc" .status)" = succeeded
check "two attempts" test "$(field "$mc" .attempts)" -eq 2
check "progress: every simulation per controller ($((total_rows / 2)))" test "$(field "$mc" .progress.done)" -eq $((total_rows / 2))
sims=$(curl -s "http://127.0.0.1:$port/metrics" | sed -n 's/^ftclab_simulations_total //p')
check "the second server simulated only the rows after the stored ones: $sims = $total_rows - $resumed" \
  test "$sims" -eq $((total_rows - resumed))

api "/jobs/$mc/samples.csv" >"$work/server-samples.csv"
api "/jobs/$mc/result" >"$work/server-summary.json"
check "samples.csv has the level column" grep -q '^sample,controller,level,' "$work/server-samples.csv"
check "samples.csv identical to the CLI's ($total_rows rows)" cmp -s "$work/server-samples.csv" "$work/cli/samples.csv"
check "the estimates identical to the CLI's" \
  cmp -s <(jq -S .reliability "$work/server-summary.json") <(jq -S .reliability "$work/cli/summary.json")
serve_stop

echo "reliability_crash_test: kill -9 after $resumed of $total_rows rows stored; $pass passed, $failures failed"
[ "$failures" -eq 0 ]
