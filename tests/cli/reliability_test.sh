#!/usr/bin/env bash
# End-to-end checks of `ftclab mc` with a subset or importance estimator:
# rows with their level, the same bytes for 1 and 2 threads, summary.json's
# reliability.C, --replay of a chain's row from --rows, and the refusals
# (--shard, a bad p0) with exit 2 and the JSON Pointer.
set -u
ftclab="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...

# 2-s runs; failure: an error after settling above 0.2 rad (ctc: always; aftc: rare).
cat >"$work/campaign.json" <<'EOF2'
{
  "scenario": {
    "simulation": {"duration": 2.0, "dt": 0.001},
    "evaluation": {"settle_time": 1.0},
    "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}, {"actuator": 1, "start": 0.8, "effectiveness": 0.8}]
  },
  "controllers": ["aftc", "ctc"],
  "seed": 5,
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "normal", "mean": 0.6, "std": 0.15, "low": 0, "high": 1},
    {"path": "/faults/1/start", "distribution": "uniform", "low": 0.2, "high": 1.5}
  ],
  "estimator": {"method": "subset", "samples_per_level": 100, "max_levels": 3},
  "limit_state": {"metric": "max_error_after_settle", "threshold": 0.2}
}
EOF2

"$ftclab" mc "$work/campaign.json" --threads 1 --quiet --out "$work/one" >"$work/table.txt"
check "subset exits 0" test $? -eq 0
check "csv header has the level" grep -q '^sample,controller,level,/faults/0/effectiveness,/faults/1/start,max_error_after_settle,' "$work/one/samples.csv"
check "level-0 rows are common" test "$(grep -c '^0,' "$work/one/samples.csv")" -eq 2
check "brief names the estimator" grep -q 'subset estimator, 2 controllers' "$work/table.txt"
python3 - "$work/one/summary.json" "$work/one/samples.csv" <<'PY' >"$work/keys.txt"
import csv, json, sys
s = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
for c in ("aftc", "ctc"):
    r = s["reliability"][c]
    assert r["method"] == "subset", r
    for k in ("failure_probability", "cov", "ci95", "simulations", "levels"):
        assert k in r, k
    for level in r["levels"]:
        for k in ("threshold", "samples", "failures", "acceptance_rate"):
            assert k in level, k
    assert r["simulations"] == sum(1 for x in rows if x["controller"] == c), c
print("ok")
PY
check "summary reliability keys and simulations = rows" grep -q '^ok$' "$work/keys.txt"

"$ftclab" mc "$work/campaign.json" --threads 2 --quiet --out "$work/two" >/dev/null
check "identical samples.csv for 1 and 2 threads" cmp -s "$work/one/samples.csv" "$work/two/samples.csv"
check "identical reliability for 1 and 2 threads" test "$(grep -A3 '"failure_probability"' "$work/one/summary.json")" = "$(grep -A3 '"failure_probability"' "$work/two/summary.json")"

# The last row of aftc (a chain state of its last level) replayed from the rows.
last=$(grep ',aftc,' "$work/one/samples.csv" | tail -1)
index=${last%%,*}
check "aftc's last row is a chain's" test "$(echo "$last" | cut -d, -f3)" -ge 1
"$ftclab" mc "$work/campaign.json" --replay "$index" --controller aftc --rows "$work/one/samples.csv" --format csv >"$work/replay.csv"
check "replay from the rows exits 0" test $? -eq 0
check "replay equals the row" test "$(tail -n +2 "$work/replay.csv")" = "$last"
"$ftclab" mc "$work/campaign.json" --replay "$index" --controller ctc >/dev/null 2>"$work/norows.txt"
check "replay without --rows exits 2" test $? -eq 2
check "and says why" grep -q 'needs --rows' "$work/norows.txt"

"$ftclab" mc "$work/campaign.json" --shard 0/2 --out "$work/shard" >/dev/null 2>"$work/shard.txt"
check "--shard refused (exit 2)" test $? -eq 2
check "and names the estimator" grep -q '/estimator/method: --shard cannot split a subset estimator' "$work/shard.txt"
"$ftclab" mc "$work/campaign.json" --set /estimator/p0=2 --out "$work/bad" >/dev/null 2>"$work/p0.txt"
check "p0 = 2 refused (exit 2)" test $? -eq 2
check "with its pointer" grep -q '/estimator/p0: must be in (0, 1), got 2' "$work/p0.txt"
check "nothing written" test ! -e "$work/bad/summary.json"

# Importance sampling end to end.
"$ftclab" mc "$work/campaign.json" --set '/estimator={"method": "importance", "samples_per_stage": 100, "max_stages": 3, "samples": 100}' \
  --quiet --out "$work/is" >/dev/null
check "importance exits 0" test $? -eq 0
check "importance summary" grep -q '"effective_sample_size"' "$work/is/summary.json"

echo "$pass passed, $failures failed"
test "$failures" -eq 0
