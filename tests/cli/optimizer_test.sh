#!/usr/bin/env bash
# ftclab tune and ftclab falsify end to end: outputs, exit codes (0 done,
# 2 invalid input with the JSON Pointer, 130 cancelled with the best so far
# written), identical histories for a seed, --write-scenario replayed by
# ftclab simulate, and no partial files.
set -u
ftclab="$1"
examples="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
# The history without its last column (the wall-clock seconds).
without_seconds() { rev "$1" | cut -d, -f2- | rev; }

# A deliberately bad AFTC gain set on a short faulty run, 12 evaluations.
cat >"$work/tune.json" <<'EOF'
{
  "campaign": {
    "scenario": {
      "simulation": {"duration": 3.0, "dt": 0.002},
      "evaluation": {"settle_time": 1.5},
      "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}, {"actuator": 1, "start": 0.8, "effectiveness": 0.7}],
      "controller": {"type": "aftc", "gains": {"k1": 0.02, "lambda": 0.6}}
    },
    "seed": 3,
    "dispersions": [
      {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0},
      {"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}
    ]
  },
  "parameters": [
    {"name": "k1", "low": 0.01, "high": 5, "scale": "log"},
    {"name": "lambda", "low": 0.3, "high": 10, "scale": "log"}
  ],
  "objective": {"metric": "max_error_after_settle", "aggregate": "mean"},
  "algorithm": "LN_BOBYQA",
  "max_evaluations": 12,
  "train_samples": 4,
  "validation_samples": 8
}
EOF

"$ftclab" tune "$work/tune.json" --out "$work/t1" --write-scenario "$work/tuned.json" --write-contender "$work/contender.json" \
  >"$work/out.txt" 2>"$work/err.txt"
check "tune exits 0" test $? -eq 0
check "result written" test -s "$work/t1/result.json"
check "history: header + 12 rows" test "$(wc -l <"$work/t1/history.csv")" -eq 13
check "history header" test "$(head -1 "$work/t1/history.csv")" = \
  "evaluation,k1,lambda,objective,success_rate,feasible,gradient_probe,seconds"
check "first row is the initial point" grep -q '^0,0.02,0.6,' "$work/t1/history.csv"
check "improved on validation" grep -q '"improved_on_validation": true' "$work/t1/result.json"
check "termination in words" grep -q '"message": "evaluation budget used (12 evaluations)"' "$work/t1/result.json"
check "table printed" grep -q '^  best     validation' "$work/out.txt"
check "progress on stderr" grep -q '^tune: .* evaluations' "$work/err.txt"
check "no temporary left" test -z "$(ls -a "$work/t1" | grep tmp)"

# The tuned scenario replays with ftclab simulate and carries the best gains.
"$ftclab" simulate "$work/tuned.json" >"$work/tuned_run.json"
check "tuned scenario simulates" test $? -eq 0
best_k1=$(sed -n '/"best"/,/"improvement"/p' "$work/t1/result.json" | grep -o '"k1": [^,}]*' | head -1)
check "tuned scenario has the best k1" grep -q "$best_k1" "$work/tuned.json"

# The tuned contender pastes into a campaign: its runs are the tuned scenario's.
check "the contender is named and typed" test "$(jq -c '[.name, .type]' "$work/contender.json")" = '["aftc_tuned","aftc"]'
check "the contender has the tuned scenario's gains" \
  test "$(jq -cS .gains "$work/contender.json")" = "$(jq -cS .controller.gains "$work/tuned.json")"
jq --slurpfile c "$work/contender.json" --slurpfile s "$work/tuned.json" \
  '{scenario: ($s[0] | .controller = {type: "ctc"}), controllers: [$c[0], "ctc"], samples: 1, noise_seed: "scenario"}' \
  -n >"$work/pasted.json"
"$ftclab" mc "$work/pasted.json" --quiet --out "$work/pasted" >/dev/null 2>"$work/err.txt"
code=$?
check "a campaign with the pasted contender exits 0 ($(tail -c 200 "$work/err.txt"))" test $code -eq 0
check "its run is the tuned scenario's" \
  test "$(jq .metrics.max_error_after_settle "$work/tuned_run.json")" = \
       "$(jq '.controllers.aftc_tuned.metrics.max_error_after_settle.max' "$work/pasted/summary.json")"

# Same spec, same seed: the same history (but for the seconds), also with one thread.
"$ftclab" tune "$work/tune.json" --out "$work/t2" --threads 1 --quiet >/dev/null
check "second run exits 0" test $? -eq 0
check "identical history" test "$(without_seconds "$work/t1/history.csv")" = "$(without_seconds "$work/t2/history.csv")"

# Invalid input: exit 2, the path in the message, no output.
bad() {  # bad NAME EXPECTED-PATH SED-EXPRESSION
  sed "$3" "$work/tune.json" >"$work/bad.json"
  "$ftclab" tune "$work/bad.json" --out "$work/bad" --quiet >/dev/null 2>"$work/err.txt"
  local code=$?
  check "$1 exits 2" test $code -eq 2
  check "$1 names $2" grep -q "invalid input: $2: " "$work/err.txt"
  check "$1 writes nothing" test ! -e "$work/bad"
}
bad "unknown algorithm" /algorithm 's/"LN_BOBYQA"/"LN_BOBYQUA"/'
bad "unknown gain" /parameters/0/name 's/"name": "k1"/"name": "kp"/'
bad "log scale at zero" /parameters/0/low 's/"low": 0.01/"low": 0/'
bad "constraint with BOBYQA" /constraints \
  's/"algorithm"/"constraints": [{"metric": "max_torque", "aggregate": "max", "max": 80}], "algorithm"/'
bad "campaign samples" /campaign/samples 's/"seed": 3,/"seed": 3, "samples": 10,/'
"$ftclab" tune "$work/missing.json" >/dev/null 2>&1
check "missing spec exits 2" test $? -eq 2

# SIGINT: the search stops, the best so far is written, exit 130.
sed -e 's/"max_evaluations": 12/"max_evaluations": 100000/' -e 's/"train_samples": 4/"train_samples": 32/' \
  -e 's/"LN_BOBYQA"/"GN_ISRES"/' "$work/tune.json" >"$work/long.json"
"$ftclab" tune "$work/long.json" --out "$work/t3" >/dev/null 2>"$work/progress.txt" &
pid=$!
# Interrupt once the first evaluation is done (its progress line), whatever the machine's load.
for _ in $(seq 600); do grep -q ' evaluations' "$work/progress.txt" 2>/dev/null && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"
check "interrupted tune exits 130" test $? -eq 130
check "interrupted result written" grep -q '"reason": "cancelled"' "$work/t3/result.json"
check "interrupted best kept" grep -q '"train": {' "$work/t3/result.json"
check "interrupted: no validation" grep -q '"note": "cancelled during the search"' "$work/t3/result.json"

# Pareto tuning: two objectives with nsga2 on the same short run; the front
# validated, the history by generation, the knee scenario; SIGINT; errors.
jq 'del(.objective, .algorithm, .max_evaluations) | .objectives = [{metric: "max_error_after_settle", aggregate: "mean"},
    {metric: "max_torque", aggregate: "max"}] | .algorithm = "nsga2" | .population = 8 | .generations = 2' \
  "$work/tune.json" >"$work/pareto.json"
"$ftclab" tune "$work/pareto.json" --out "$work/p1" --write-scenario "$work/knee.json" >"$work/out.txt" 2>"$work/err.txt"
check "pareto tune exits 0 ($(tail -c 300 "$work/err.txt"))" test $? -eq 0
check "pareto: history header" test "$(head -1 "$work/p1/history.csv")" = \
  "evaluation,generation,k1,lambda,objective0_max_error_after_settle,objective1_max_torque,success_rate,feasible,violation,seconds"
check "pareto: 24 evaluations" test "$(jq '.evaluations' "$work/p1/result.json")" -eq 24
check "pareto: every front point validated" \
  test "$(jq '[.pareto[] | select(.validation.runs == 8 and (.validation.objectives | length) == 2)] | length' "$work/p1/result.json")" \
       -eq "$(jq '.pareto | length' "$work/p1/result.json")"
check "pareto: a front" test "$(jq '.pareto | length' "$work/p1/result.json")" -ge 1
check "pareto: intervals" test "$(jq -c '.pareto[0].validation.objectives[0].ci95 | length' "$work/p1/result.json")" -eq 2
check "pareto: hypervolume per generation" test "$(jq '.hypervolume.per_generation | length' "$work/p1/result.json")" -eq 3
check "pareto: non-dominated on validation counted" test "$(jq '.validation.non_dominated' "$work/p1/result.json")" -ge 1
"$ftclab" simulate "$work/knee.json" >/dev/null
check "pareto: the knee scenario simulates" test $? -eq 0
check "pareto: progress by generation" grep -q '^tune: generation ' "$work/err.txt"
"$ftclab" tune "$work/pareto.json" --out "$work/p2" --threads 1 --quiet >/dev/null
check "pareto: identical history with one thread" \
  test "$(without_seconds "$work/p1/history.csv")" = "$(without_seconds "$work/p2/history.csv")"
jq '.objective = {metric: "max_torque"}' "$work/pareto.json" >"$work/bad.json"
"$ftclab" tune "$work/bad.json" --out "$work/pbad" --quiet >/dev/null 2>"$work/err.txt"
check "pareto: objective and objectives exits 2" test $? -eq 2
check "pareto: names /objectives" grep -q "invalid input: /objectives: " "$work/err.txt"
jq '.population = 10' "$work/pareto.json" >"$work/bad.json"
"$ftclab" tune "$work/bad.json" --out "$work/pbad" --quiet >/dev/null 2>"$work/err.txt"
check "pareto: names /population" grep -q "invalid input: /population: " "$work/err.txt"
check "pareto: nothing written" test ! -e "$work/pbad"
jq '.generations = 100000 | .train_samples = 32' "$work/pareto.json" >"$work/long.json"
"$ftclab" tune "$work/long.json" --out "$work/p3" >/dev/null 2>"$work/progress.txt" &
pid=$!
# Once a generation after the initial population is done (the progress line
# comes every few seconds, so the first one after generation 0 may be any).
for _ in $(seq 600); do grep -qE 'generation [1-9][0-9]*/' "$work/progress.txt" 2>/dev/null && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"
check "pareto: interrupted exits 130" test $? -eq 130
check "pareto: interrupted result written" test "$(jq -r '.termination.reason' "$work/p3/result.json")" = cancelled
check "pareto: interrupted keeps a front" test "$(jq '.pareto | length' "$work/p3/result.json")" -ge 1

# falsify: a CTC worst case over the fault's effectiveness.
cat >"$work/falsify.json" <<'EOF'
{
  "scenario": {"simulation": {"duration": 2.0, "dt": 0.002}, "evaluation": {"settle_time": 1.0},
               "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.8}], "controller": {"type": "ctc"}},
  "box": [{"path": "/faults/0/effectiveness", "low": 0.1, "high": 1.0},
          {"path": "/disturbance/amplitude/1", "low": 0.0, "high": 0.5}],
  "metric": "max_error_after_settle",
  "algorithm": "GN_DIRECT_L",
  "max_evaluations": 15
}
EOF
"$ftclab" falsify "$work/falsify.json" --out "$work/f1" --write-scenario "$work/worst.json" >"$work/out.txt" 2>/dev/null
check "falsify exits 0" test $? -eq 0
for f in result.json history.csv worst_trace.csv worst_scenario.json; do check "falsify wrote $f" test -s "$work/f1/$f"; done
check "falsify history rows" test "$(wc -l <"$work/f1/history.csv")" -eq 16
check "falsify compares with sampling" grep -q '"search_beat_sampling": ' "$work/f1/result.json"
check "falsify replay matches" grep -q '"replay_matches": true' "$work/f1/result.json"
check "falsify table" grep -q '^  random ' "$work/out.txt"
check "worst scenario written" cmp -s "$work/worst.json" "$work/f1/worst_scenario.json"
"$ftclab" simulate "$work/worst.json" >"$work/worst_run.json"
check "worst case simulates" test $? -eq 0
expected=$(grep -o '"max_error_after_settle": [^,]*' "$work/f1/result.json" | tail -1)  # worst.metrics: the last key
check "worst case replays to the same metric" grep -q "$expected" "$work/worst_run.json"
sed 's#"/faults/0/effectiveness"#"/faults/2/effectiveness"#' "$work/falsify.json" >"$work/bad.json"
"$ftclab" falsify "$work/bad.json" --out "$work/fbad" >/dev/null 2>"$work/err.txt"
check "falsify bad path exits 2" test $? -eq 2
check "falsify bad path named" grep -q "invalid input: /box/0/path: " "$work/err.txt"
check "falsify bad path writes nothing" test ! -e "$work/fbad"
sed 's/"GN_DIRECT_L"/"LN_BOBYQA"/' "$work/falsify.json" >"$work/bad.json"
"$ftclab" falsify "$work/bad.json" --out "$work/fbad" >/dev/null 2>"$work/err.txt"
check "falsify local algorithm exits 2" test $? -eq 2
check "falsify local algorithm named" grep -q "invalid input: /algorithm: " "$work/err.txt"

# Adversarial rounds: the cases a round adds are in the next round's training
# set, the history says each evaluation's round, a bad robust key exits 2 at its path.
jq '.max_evaluations = 6 | .robust = {rounds: 2, add_worst: 2, falsify: {max_evaluations: 20}}' "$work/tune.json" >"$work/robust.json"
"$ftclab" tune "$work/robust.json" --out "$work/r1" >"$work/out.txt" 2>"$work/err.txt"
check "robust tune exits 0 ($(tail -c 300 "$work/err.txt"))" test $? -eq 0
check "robust: three rounds" test "$(jq '.robust.rounds | length' "$work/r1/result.json")" -eq 3
check "robust: round 1 trains on the cases round 0 added" \
  test "$(jq '.robust.rounds[1].train_cases - .robust.rounds[0].train_cases == (.robust.rounds[0].added | length)' "$work/r1/result.json")" = true
check "robust: every evaluation ran its training cases" \
  test "$(jq '.simulations == ([.robust.rounds[] | .evaluations * .train_cases] | add) + .robust.worst_case_simulations + 2 * .validation.samples' "$work/r1/result.json")" = true
check "robust: the worst case left is reported" test "$(jq '.robust.worst_left.value | type' "$work/r1/result.json")" = '"number"'
check "robust: the history has a round column" test "$(head -1 "$work/r1/history.csv" | cut -d, -f1-2)" = "evaluation,round"
check "robust: the last evaluation is in round 2" test "$(tail -1 "$work/r1/history.csv" | cut -d, -f2)" = 2
check "robust: the rounds are printed" grep -q '^  round 1: ' "$work/out.txt"
check "robust: progress names the worst-case search" grep -q 'worst-case search' "$work/err.txt"
jq '.robust.falsify.algorithm = "LN_BOBYQA"' "$work/robust.json" >"$work/bad.json"
"$ftclab" tune "$work/bad.json" --out "$work/rbad" >/dev/null 2>"$work/err.txt"
check "robust: a local algorithm exits 2" test $? -eq 2
check "robust: its place is named" grep -q "invalid input: /robust/falsify/algorithm: " "$work/err.txt"

# compare: the shipped example on a small budget; every contender tuned and
# validated on the same samples, a verdict per pair, a history per contender;
# 1 and 2 threads give the same result; a contender's error names its place.
"$ftclab" compare "$examples/compare/paper-controllers.json" --max-evaluations 4 --train-samples 6 \
  --validation-samples 12 --threads 1 --quiet --out "$work/c1" >"$work/compare.txt" 2>&1
check "compare exits 0 ($(tail -c 300 "$work/compare.txt"))" test $? -eq 0
check "compare: four contenders" test "$(jq -c '[.contenders[].controller]' "$work/c1/result.json")" = '["aftc","ntsmc","ctc","pd"]'
check "compare: the same validation samples" test "$(jq '[.contenders[].tuned.validation.runs] | unique | length' "$work/c1/result.json")" -eq 1
check "compare: six pairs, initial and tuned" test "$(jq '.paired | length' "$work/c1/result.json")" -eq 12
check "compare: a verdict per pair" test "$(jq '.verdict | length' "$work/c1/result.json")" -eq 6
check "compare: confidence figures" test "$(jq '.contenders[0].tuned.validation | has("success_lower_95")' "$work/c1/result.json")" = true
check "compare: a history per contender" test -s "$work/c1/history-pd.csv" -a -s "$work/c1/history-aftc.csv"
check "compare: each contender's tuned gains as a campaign contender" \
  test "$(jq -c '[.contenders[] | [.contender.name, .contender.type, (.contender.gains | length > 0)]] | .[0]' "$work/c1/result.json")" = '["aftc_tuned","aftc",true]'
# (a per-joint gain tuned as one value is that value on every joint)
check "compare: the contender's gains are the tuned ones" \
  test "$(jq '[.contenders[] | . as $c | .tuned.gains | to_entries[]
              | select(($c.contender.gains[.key] | if type == "array" then unique else [.] end) != [.value])] | length' \
         "$work/c1/result.json")" -eq 0
"$ftclab" compare "$examples/compare/paper-controllers.json" --max-evaluations 4 --train-samples 6 \
  --validation-samples 12 --threads 2 --quiet --out "$work/c2" >/dev/null 2>&1
check "compare: 1 and 2 threads agree" cmp -s <(jq -S 'del(.wall_s) | .contenders |= map(del(.wall_s))' "$work/c1/result.json") \
  <(jq -S 'del(.wall_s) | .contenders |= map(del(.wall_s))' "$work/c2/result.json")
jq '.contenders[1].parameters[0].name = "k1"' "$examples/compare/paper-controllers.json" >"$work/bad-compare.json"
"$ftclab" compare "$work/bad-compare.json" --out "$work/cbad" >/dev/null 2>"$work/err.txt"
check "compare: a bad contender exits 2" test $? -eq 2
check "compare: its place is named" grep -q "invalid input: /contenders/1/parameters/0/name: " "$work/err.txt"
check "compare: nothing written" test ! -e "$work/cbad"

# compare with "objectives": two contenders' fronts on the same samples, the
# combined front naming each point's contender; 1 and 2 threads agree.
jq 'del(.objective, .algorithm, .max_evaluations) | .contenders |= .[0:2]
    | .objectives = [{metric: "max_error_after_settle", aggregate: "mean"}, {metric: "control_energy", aggregate: "mean"}]
    | .algorithm = "nsga2" | .population = 8 | .generations = 1 | .train_samples = 4 | .validation_samples = 6' \
  "$examples/compare/paper-controllers.json" >"$work/pareto-compare.json"
"$ftclab" compare "$work/pareto-compare.json" --threads 1 --out "$work/pc1" >"$work/compare.txt" 2>&1
check "pareto compare exits 0 ($(tail -c 300 "$work/compare.txt"))" test $? -eq 0
check "pareto compare: a front per contender" \
  test "$(jq -c '[.contenders[] | [.controller, (.pareto | length > 0), .evaluations]]' "$work/pc1/result.json")" = '[["aftc",true,16],["ntsmc",true,16]]'
check "pareto compare: the combined points name their contenders" \
  test "$(jq '[.combined.points[] | select(.contender == "aftc" or .contender == "ntsmc")] | length' "$work/pc1/result.json")" \
       -eq "$(jq '.combined.points | length' "$work/pc1/result.json")"
check "pareto compare: the same validation samples" \
  test "$(jq '[.contenders[].pareto[].validation.runs] | unique' -c "$work/pc1/result.json")" = '[6]'
check "pareto compare: a Pareto history per contender" test "$(head -1 "$work/pc1/history-ntsmc.csv" | cut -d, -f1-2)" = "evaluation,generation"
check "pareto compare: prints the fronts" grep -q '^  combined front: ' "$work/compare.txt"
"$ftclab" compare "$work/pareto-compare.json" --threads 2 --quiet --out "$work/pc2" >/dev/null 2>&1
check "pareto compare: 1 and 2 threads agree" \
  cmp -s <(jq -S 'del(.wall_s) | .contenders |= map(del(.wall_s))' "$work/pc1/result.json") \
         <(jq -S 'del(.wall_s) | .contenders |= map(del(.wall_s))' "$work/pc2/result.json")
"$ftclab" report "$work/pc1" --out "$work/pc1.html" >/dev/null 2>&1
check "pareto compare: the report's history has the service's Pareto columns" \
  grep -q 'contender,evaluation,generation,objective0_max_error_after_settle,objective1_control_energy,constraint0_max_torque,success_rate,feasible,violation,seconds' "$work/pc1.html"
jq '.population = 10' "$work/pareto-compare.json" >"$work/bad-compare.json"
"$ftclab" compare "$work/bad-compare.json" --out "$work/pcbad" --quiet >/dev/null 2>"$work/err.txt"
check "pareto compare: names /population" grep -q "invalid input: /population: " "$work/err.txt"

echo "$pass passed, $failures failed"
test "$failures" -eq 0
