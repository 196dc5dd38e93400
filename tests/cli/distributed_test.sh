#!/usr/bin/env bash
# Campaigns beyond one process, end to end: `ftclab mc --shard i/N` then
# `ftclab merge` equal to one run (byte for byte, timing fields aside), merge
# refusing shards that do not belong together, the Slurm scripts of
# examples/slurm run as Slurm would, and, when ftclab was built with MPI
# (third argument ON), `mpirun -np 2 ftclab mc` and `ftclab tune`
# equal to one process, refusals of the commands that do not split, and
# SIGINT under mpirun (partial outputs).
set -u
ftclab="$1"
examples="$2"
with_mpi="${3:-OFF}"
plugin="${4:-}"  # examples/plugins' adaptive_smc (one state), for a plugin campaign under mpirun
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
# The summary without the fields that say how it ran.
run_facts='del(.threads, .processes, .wall_time_s, .sims_per_second, .spec.threads)'
same_summary() { cmp -s <(jq -S "$run_facts" "$1/summary.json") <(jq -S "$run_facts" "$2/summary.json"); }
same_outputs() { cmp -s "$1/samples.csv" "$2/samples.csv" && same_summary "$1" "$2"; }

# Short runs, AFTC succeeding on about half of the samples, and an early
# stop after some blocks: the stop point must not depend on the split.
cat >"$work/campaign.json" <<'EOF'
{
  "scenario": {
    "simulation": {"duration": 1.2, "dt": 0.002},
    "evaluation": {"settle_time": 0.6, "tolerance": 0.0735},
    "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.7}, {"actuator": 1, "start": 0.8, "effectiveness": 0.8}]
  },
  "controllers": ["aftc", "ctc", {"name": "ctc_stiff", "type": "ctc", "gains": {"kp": 2.0}}],
  "samples": 300,
  "seed": 7,
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.2, "high": 1.0},
    {"path": "/faults/1/start", "distribution": "uniform", "low": 0.2, "high": 1.5},
    {"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0.05, "low": 0.8, "high": 1.2}
  ],
  "stop": {"ci_halfwidth": 0.082, "check_every": 16}
}
EOF

"$ftclab" mc "$work/campaign.json" --threads 1 --quiet --out "$work/one" >/dev/null
check "one process exits 0" test $? -eq 0
check "the fixture stops early" grep -q '"termination": "stopped_early"' "$work/one/summary.json"

# --- shards and merge ---------------------------------------------------------
for i in 2 0 1; do
  "$ftclab" mc "$work/campaign.json" --threads 1 --quiet --shard "$i/3" --out "$work/shard$i" >"$work/shard$i.txt"
  check "shard $i/3 exits 0" test $? -eq 0
done
check "a shard says what it wrote" grep -q 'shard.json, shard.bin and samples.csv' "$work/shard0.txt"
check "a shard runs all its samples" grep -q '"samples_run": 100' "$work/shard1/shard.json"
"$ftclab" merge "$work/shard1" "$work/shard2" "$work/shard0" --out "$work/merged" >"$work/merge.txt"
check "merge exits 0" test $? -eq 0
check "merge prints the table" grep -q '^aftc ' "$work/merge.txt"
check "merge equals one process" same_outputs "$work/one" "$work/merged"
check "merged summary counts the shards" grep -q '"processes": 3' "$work/merged/summary.json"

"$ftclab" merge "$work/shard0" "$work/shard1" --out "$work/bad" 2>"$work/err.txt"
check "merge of a missing shard exits 2" test $? -eq 2
check "merge names the missing shard" grep -q 'shard 2/3 is missing' "$work/err.txt"
"$ftclab" mc "$work/campaign.json" --seed 8 --threads 1 --quiet --shard 2/3 --out "$work/reseeded" >/dev/null
"$ftclab" merge "$work/shard0" "$work/shard1" "$work/reseeded" --out "$work/bad" 2>"$work/err.txt"
check "merge of another seed exits 2" test $? -eq 2
check "merge names the differing field" grep -q "is a shard of a different campaign than '$work/shard0': /seed is 8 here and 7 in the first shard" "$work/err.txt"
check "a refused merge writes nothing" test ! -e "$work/bad"
# Damaged shard descriptions and samples files: exit 2, the file and the field named, nothing written.
damaged_merge() {  # NAME JQ-FILTER EXPECTED-TEXT [flip]
  rm -rf "$work/damaged"; cp -r "$work/shard1" "$work/damaged"
  jq "$2" "$work/shard1/shard.json" >"$work/damaged/shard.json"
  if [ "${4:-}" = flip ]; then  # one bit of the first sample's index byte
    printf '\x01' | dd of="$work/damaged/shard.bin" bs=1 seek=4 conv=notrunc status=none
  fi
  "$ftclab" merge "$work/shard0" "$work/damaged" "$work/shard2" --out "$work/bad" 2>"$work/err.txt"
  check "merge of $1 exits 2" test $? -eq 2
  check "merge of $1 says: $3" grep -qF "$3" "$work/err.txt"
  check "merge of $1 writes nothing" test ! -e "$work/bad"
}
damaged_merge "a version string" '.version = "1"' "/version: in '$work/damaged/shard.json': expected an integer"
damaged_merge "a fractional index" '.shard.index = 0.5' "/shard/index: in '$work/damaged/shard.json': expected an integer"
damaged_merge "a flipped bit" '.' "its checksum is" flip
"$ftclab" mc "$work/campaign.json" --quiet --shard 3/3 --out "$work/x" 2>"$work/err.txt"
check "--shard 3/3 exits 2" test $? -eq 2
check "--shard error says the form" grep -q -- "--shard expects i/N with 0 <= i < N, got '3/3'" "$work/err.txt"

# The job-array scripts, run as Slurm would run them (its variables set).
for i in 0 1 2 3; do
  SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=4 SLURM_CPUS_PER_TASK=1 FTCLAB="$ftclab" \
    bash "$examples/slurm/mc-array.sbatch" "$work/campaign.json" "$work/array" >/dev/null
  check "array task $i exits 0" test $? -eq 0
done
FTCLAB="$ftclab" bash "$examples/slurm/mc-merge.sbatch" "$work/array" >/dev/null
check "the merge script exits 0" test $? -eq 0
check "array + merge scripts equal one process" same_outputs "$work/one" "$work/array"

# --- MPI ------------------------------------------------------------------------
if [ "$with_mpi" = "ON" ]; then
  # Two ranks on this machine, whoever runs the tests (CI runs as root).
  mpirun=(mpirun --allow-run-as-root --oversubscribe -np 2)
  export OMPI_MCA_rmaps_base_oversubscribe=1
  "${mpirun[@]}" "$ftclab" mc "$work/campaign.json" --threads 1 --quiet --out "$work/mpi" >"$work/mpi.txt" 2>&1
  check "mpirun -np 2 mc exits 0" test $? -eq 0
  check "mpirun -np 2 mc equals one process" same_outputs "$work/one" "$work/mpi"
  check "the contender object's rows are there under its name" grep -q '^[0-9]*,ctc_stiff,' "$work/mpi/samples.csv"
  check "the summary counts the ranks" grep -q '"processes": 2' "$work/mpi/summary.json"
  check "only rank 0 prints" test "$(grep -c '^wrote ' "$work/mpi.txt")" -eq 1

  # A sobol design split across ranks: the same rows and indices as one process.
  jq 'del(.samples, .stop) | .sensitivity = {"method": "sobol", "base_samples": 20, "bootstrap": 50}' \
    "$work/campaign.json" >"$work/sobol.json"
  "$ftclab" mc "$work/sobol.json" --threads 1 --quiet --out "$work/sobol-one" >/dev/null 2>&1
  "${mpirun[@]}" "$ftclab" mc "$work/sobol.json" --threads 1 --quiet --out "$work/sobol-mpi" >/dev/null 2>&1
  check "mpirun -np 2 sobol design exits 0" test $? -eq 0
  check "mpirun -np 2 sobol design equals one process (rows and indices)" same_outputs "$work/sobol-one" "$work/sobol-mpi"
  check "the sobol summary has the indices" jq -e '.sobol.aftc.max_error_after_settle.rows == 20' \
    "$work/sobol-mpi/summary.json"

  # Subset and importance estimators: each batch of points is split across
  # the ranks (distributed_test checks the split); rows and estimates equal one process's.
  for est in '{"method": "subset", "samples_per_level": 40, "max_levels": 4}' \
             '{"method": "importance", "samples_per_stage": 30, "max_stages": 3, "samples": 40}'; do
    method=$(jq -r .method <<<"$est")
    jq --argjson est "$est" 'del(.samples, .stop) | .estimator = $est |
        .limit_state = {"metric": "max_error_after_settle", "threshold": 0.0743}' "$work/campaign.json" >"$work/$method.json"
    "$ftclab" mc "$work/$method.json" --threads 1 --quiet --out "$work/$method-one" >/dev/null 2>&1
    check "$method: one process exits 0" test $? -eq 0
    "${mpirun[@]}" "$ftclab" mc "$work/$method.json" --threads 1 --quiet --out "$work/$method-mpi" >/dev/null 2>&1
    check "mpirun -np 2 $method exits 0" test $? -eq 0
    check "mpirun -np 2 $method equals one process (rows with their levels, estimates)" \
      same_outputs "$work/$method-one" "$work/$method-mpi"
    check "$method: the estimate is there" jq -e ".reliability.aftc.method == \"$method\"" "$work/$method-mpi/summary.json"
  done

  # A plugin controller: every rank loads the same file; rows equal one process's.
  if [ -n "$plugin" ]; then
    jq '.controllers = ["adaptive_smc", "aftc"]' "$work/campaign.json" >"$work/plugin-campaign.json"
    "$ftclab" mc "$work/plugin-campaign.json" --plugin "$plugin" --threads 2 --quiet --out "$work/plugin-one" >/dev/null
    check "a plugin campaign in one process exits 0" test $? -eq 0
    "${mpirun[@]}" "$ftclab" mc "$work/plugin-campaign.json" --plugin "$plugin" --threads 1 --quiet \
      --out "$work/plugin-mpi" >/dev/null 2>&1
    check "mpirun -np 2 mc --plugin exits 0" test $? -eq 0
    check "mpirun -np 2 mc --plugin equals one process" same_outputs "$work/plugin-one" "$work/plugin-mpi"
    check "the plugin's rows are there" test "$(grep -c ',adaptive_smc,' "$work/plugin-mpi/samples.csv")" -gt 0
    "${mpirun[@]}" "$ftclab" mc "$work/plugin-campaign.json" --plugin /nonexistent.so --out "$work/plugin-bad" \
      >/dev/null 2>"$work/plugin-bad.txt"
    check "a missing plugin under mpirun exits 2" test $? -eq 2
  fi

  # Tuning: the same search path (history and result, timing aside).
  cat >"$work/tune.json" <<'EOF'
{
  "campaign": {
    "scenario": {
      "simulation": {"duration": 1.0, "dt": 0.002},
      "evaluation": {"settle_time": 0.5},
      "faults": [{"actuator": 0, "start": 0.3, "effectiveness": 0.6}]
    },
    "seed": 3,
    "dispersions": [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0}]
  },
  "controller": "aftc",
  "parameters": [{"name": "k1", "low": 0.01, "high": 5, "scale": "log"}, {"name": "lambda", "low": 0.3, "high": 10, "scale": "log"}],
  "objective": {"metric": "max_error_after_settle", "aggregate": "mean"},
  "algorithm": "LN_BOBYQA",
  "max_evaluations": 10,
  "train_samples": 12,
  "validation_samples": 12
}
EOF
  "$ftclab" tune "$work/tune.json" --threads 1 --quiet --out "$work/tune1" >/dev/null
  check "tune exits 0" test $? -eq 0
  "${mpirun[@]}" "$ftclab" tune "$work/tune.json" --threads 1 --quiet --out "$work/tune2" >/dev/null 2>&1
  check "mpirun -np 2 tune exits 0" test $? -eq 0
  tune_facts='del(.wall_s) | .history |= map(del(.seconds))'
  check "mpirun tune result equals one process" \
    cmp -s <(jq -S "$tune_facts" "$work/tune1/result.json") <(jq -S "$tune_facts" "$work/tune2/result.json")
  check "mpirun tune history equals one process" \
    cmp -s <(sed 's/,[^,]*$//' "$work/tune1/history.csv") <(sed 's/,[^,]*$//' "$work/tune2/history.csv")  # without seconds
  check "the history has the evaluations" test "$(wc -l <"$work/tune1/history.csv")" -eq 11

  # Adversarial rounds: every rank runs the worst-case searches and the fixed cases itself.
  jq '.max_evaluations = 5 | .robust = {rounds: 1, add_worst: 2, falsify: {max_evaluations: 12}}' "$work/tune.json" >"$work/robust.json"
  "$ftclab" tune "$work/robust.json" --threads 1 --quiet --out "$work/robust1" >/dev/null
  check "robust tune exits 0" test $? -eq 0
  "${mpirun[@]}" "$ftclab" tune "$work/robust.json" --threads 1 --quiet --out "$work/robust2" >/dev/null 2>&1
  check "mpirun -np 2 robust tune exits 0" test $? -eq 0
  check "mpirun robust tune result equals one process" \
    cmp -s <(jq -S "$tune_facts" "$work/robust1/result.json") <(jq -S "$tune_facts" "$work/robust2/result.json")
  check "the robust tune added cases" test "$(jq '.robust.rounds[0].added | length' "$work/robust1/result.json")" -ge 1

  # compare: every contender's search split across the ranks, the same result as one process.
  jq '{campaign, objective, algorithm, max_evaluations: 4, train_samples, validation_samples,
       contenders: [{controller: "aftc", parameters: .parameters}, {controller: "pd", parameters: [{name: "kp", low: 100, high: 3000, scale: "log"}]}]}' \
    "$work/tune.json" >"$work/compare.json"
  "$ftclab" compare "$work/compare.json" --threads 1 --quiet --out "$work/compare1" >/dev/null
  check "compare exits 0" test $? -eq 0
  "${mpirun[@]}" "$ftclab" compare "$work/compare.json" --threads 1 --quiet --out "$work/compare2" >/dev/null 2>&1
  check "mpirun -np 2 compare exits 0" test $? -eq 0
  compare_facts='del(.wall_s) | .contenders |= map(del(.wall_s))'
  check "mpirun compare result equals one process" \
    cmp -s <(jq -S "$compare_facts" "$work/compare1/result.json") <(jq -S "$compare_facts" "$work/compare2/result.json")

  # The MPI batch script outside Slurm: mpirun takes this machine's cores.
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 SLURM_CPUS_PER_TASK=1 FTCLAB="$ftclab" \
    bash "$examples/slurm/mc-mpi.sbatch" "$work/campaign.json" "$work/mpi-script" >/dev/null 2>&1
  check "the MPI batch script exits 0" test $? -eq 0
  check "the MPI batch script equals one process" same_outputs "$work/one" "$work/mpi-script"

  "${mpirun[@]}" "$ftclab" simulate "$work/campaign.json" >/dev/null 2>"$work/err.txt"
  check "simulate under mpirun is refused" grep -q 'ftclab simulate does not split across MPI ranks' "$work/err.txt"
  "${mpirun[@]}" "$ftclab" mc "$work/campaign.json" --shard 0/2 --out "$work/x" >/dev/null 2>"$work/err.txt"
  check "--shard under mpirun is refused" grep -q -- '--shard splits a campaign without MPI' "$work/err.txt"

  # SIGINT to mpirun: every rank stops, rank 0 writes the finished samples.
  jq '.samples = 200000 | del(.stop)' "$work/campaign.json" >"$work/long.json"
  "${mpirun[@]}" "$ftclab" mc "$work/long.json" --threads 1 --out "$work/int" >/dev/null 2>"$work/int_err.txt" &
  pid=$!
  # Interrupt once samples have finished (a progress line counting some), whatever the machine's load.
  for _ in $(seq 1200); do grep -q '^mc: [1-9][0-9]*/' "$work/int_err.txt" 2>/dev/null && break; sleep 0.1; done
  kill -INT "$pid"
  wait "$pid"
  check "mpirun after SIGINT exits non-zero" test $? -ne 0
  check "partial summary after SIGINT" grep -q '"termination": "interrupted"' "$work/int/summary.json"
  run=$(jq .samples_run "$work/int/summary.json")
  check "some samples finished, not all" test "$run" -gt 0 -a "$run" -lt 200000
  contenders=$(jq '.spec.controllers | length' "$work/int/summary.json")
  check "rows of every finished sample" test "$(($(wc -l <"$work/int/samples.csv") - 1))" -eq $((contenders * run))
  check "no temporary left after SIGINT" test -z "$(ls -a "$work/int" | grep tmp)"
fi

echo "distributed_test: $pass passed, $failures failed"
test "$failures" -eq 0
