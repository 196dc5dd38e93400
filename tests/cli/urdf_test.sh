#!/usr/bin/env bash
# Spatial robots from URDF through every job kind, end to end: simulate (with
# --describe and --trace), mc (threads, shards and merge, MPI ranks when
# built, replay), tune, falsify, compare, and the service (a simulate job and
# a campaign over HTTP, the trace with its geometry, a refused urdf_file, a
# malformed URDF at /robot/urdf). Short runs of the two-arm example robot.
set -u
ftclab="$1"
examples="$2"
mpi="${3:-OFF}"
work=$(mktemp -d)
here="$(dirname "${BASH_SOURCE[0]}")"
source "$here/../check.sh"
source "$here/../serve.sh"
trap 'serve_cleanup; rm -rf "$work"' EXIT
robots="$examples/robots"
rows_of() { tail -n +2 "$1/samples.csv" | sort; }

# A 0.5-s version of the two-arm scenario (250 steps: what is tested here is
# the path through every job kind, not the robot's behaviour over time), its
# URDF by file name.
cp "$robots/dual_arm.urdf" "$work/"
python3 - "$robots/dual_arm_fault.json" "$work/scenario.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["simulation"] = {"duration": 0.5, "dt": 0.002}
d["evaluation"] = {"settle_time": 0.25, "tolerance": 0.05}
d["faults"][0]["start"] = 0.15
json.dump(d, open(sys.argv[2], "w"))
PY

# --- simulate ----------------------------------------------------------------
"$ftclab" simulate "$work/scenario.json" --describe >"$work/describe.txt"
check "describe exits 0" test $? -eq 0
check "describe names the robot" grep -q '^spatial robot: 6 actuated joints, 7 bodies' "$work/describe.txt"
check "describe lists the joints in document order" \
  test "$(awk 'NR > 2 { printf "%s ", $2 }' "$work/describe.txt")" = "left_joint1 left_joint2 left_joint3 right_joint1 right_joint2 right_joint3 "
check "describe gives the effort limits" grep -q '^0 .*left_link1 .* 100 ' "$work/describe.txt"
"$ftclab" simulate "$work/scenario.json" --trace "$work/trace.csv" >"$work/sim.json"
check "simulate exits 0" test $? -eq 0
check "simulate does not diverge" grep -q '"diverged": false' "$work/sim.json"
check "the trace carries the base pose" grep -q '^t,base_angle,base_qw,base_qx,base_qy,base_qz,base_x,base_y,base_z,q1,' "$work/trace.csv"
"$ftclab" simulate "$work/scenario.json" --controller ntsmc >"$work/sim-ntsmc.json"
check "simulate with another controller exits 0" test $? -eq 0
"$ftclab" simulate "$work/scenario.json" --set /plant/link_mass_scale/2=1.3 >"$work/sim-scaled.json"
check "a plant scale changes the run" bash -c "! cmp -s '$work/sim.json' '$work/sim-scaled.json'"

# The normalised scenario (the URDF inlined) for the specs below.
python3 - "$work/scenario.json" "$work/dual_arm.urdf" "$work/inline.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["robot"] = {"urdf": open(sys.argv[2]).read()}
json.dump(d, open(sys.argv[3], "w"))
PY

# --- mc: threads, shards, MPI, replay -----------------------------------------
cat >"$work/campaign.json" <<'JSON'
{
  "scenario_file": "scenario.json",
  "controllers": ["aftc", "ctc"],
  "samples": 4,
  "seed": 3,
  "dispersions": [
    {"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0},
    {"path": "/plant/link_mass_scale/1", "distribution": "uniform", "low": 0.8, "high": 1.2},
    {"path": "/plant/base_inertia_scale", "distribution": "uniform", "low": 0.8, "high": 1.2}
  ]
}
JSON
"$ftclab" mc "$work/campaign.json" --threads 1 --quiet --out "$work/one" >/dev/null
check "mc exits 0" test $? -eq 0
"$ftclab" mc "$work/campaign.json" --threads 2 --quiet --out "$work/two" >/dev/null
check "mc rows do not depend on the thread count" cmp -s "$work/one/samples.csv" "$work/two/samples.csv"
for i in 0 1; do "$ftclab" mc "$work/campaign.json" --threads 1 --quiet --shard "$i/2" --out "$work/shard$i" >/dev/null; done
"$ftclab" merge "$work/shard0" "$work/shard1" --out "$work/merged" >/dev/null
check "shards merged equal one process" cmp -s "$work/one/samples.csv" "$work/merged/samples.csv"
if [ "$mpi" = ON ] && command -v mpirun >/dev/null; then
  mpirun --allow-run-as-root --oversubscribe -np 2 "$ftclab" mc "$work/campaign.json" --threads 1 --quiet \
    --out "$work/mpi" >/dev/null 2>"$work/mpi.err"
  check "mpirun mc equals one process" cmp -s "$work/one/samples.csv" "$work/mpi/samples.csv"
fi
"$ftclab" mc "$work/campaign.json" --replay 3 --controller aftc --trace "$work/replay.csv" >"$work/replay.json"
check "replay exits 0" test $? -eq 0
check "replay trace has the base pose" grep -q '^t,base_angle,base_qw' "$work/replay.csv"

# --- tune, falsify, compare ---------------------------------------------------
python3 - "$work/inline.json" "$work" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); w = sys.argv[2]
disp = [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0}]
par = [{"name": "mu", "low": 0.1, "high": 5, "scale": "log"}]
json.dump({"campaign": {"scenario": s, "dispersions": disp, "seed": 2}, "controller": "aftc", "parameters": par,
           "objective": {"metric": "max_error_after_settle", "aggregate": "mean"}, "algorithm": "LN_COBYLA",
           "max_evaluations": 4, "train_samples": 2, "validation_samples": 2}, open(w + "/tune.json", "w"))
json.dump({"scenario": s, "controller": "aftc", "box": [{"path": "/faults/0/effectiveness", "low": 0.2, "high": 1.0}],
           "metric": "max_error_after_settle", "algorithm": "GN_DIRECT_L", "max_evaluations": 4, "random_seed": 1},
          open(w + "/falsify.json", "w"))
json.dump({"campaign": {"scenario": s, "dispersions": disp, "seed": 2},
           "contenders": [{"controller": "aftc", "parameters": par},
                          {"controller": "ctc", "parameters": [{"name": "kp", "low": 0.1, "high": 20, "scale": "log"}]}],
           "objective": {"metric": "max_error_after_settle", "aggregate": "mean"}, "algorithm": "LN_COBYLA",
           "max_evaluations": 3, "train_samples": 2, "validation_samples": 2}, open(w + "/compare.json", "w"))
PY
if "$ftclab" tune --help >/dev/null 2>&1; then
  "$ftclab" tune "$work/tune.json" --out "$work/tune" >/dev/null 2>"$work/tune.err"
  check "tune exits 0" test $? -eq 0
  check "tune writes its result" test -s "$work/tune/result.json"
  "$ftclab" falsify "$work/falsify.json" --out "$work/falsify" --write-scenario "$work/worst.json" >/dev/null 2>"$work/falsify.err"
  check "falsify exits 0" test $? -eq 0
  check "falsify writes the worst case with its URDF" grep -q '"urdf"' "$work/worst.json"
  "$ftclab" simulate "$work/worst.json" >/dev/null
  check "the worst case replays" test $? -eq 0
  "$ftclab" compare "$work/compare.json" --out "$work/compare" >/dev/null 2>"$work/compare.err"
  check "compare exits 0" test $? -eq 0
fi

# --- errors -------------------------------------------------------------------
sed 's/type="revolute"/type="floating"/' "$work/dual_arm.urdf" >"$work/bad.urdf"
sed 's/dual_arm.urdf/bad.urdf/' "$work/scenario.json" >"$work/bad.json"
"$ftclab" simulate "$work/bad.json" >/dev/null 2>"$work/bad.err"
check "a floating joint exits 2" test $? -eq 2
check "the error is at /robot/urdf and names the joint" grep -q "/robot/urdf: joint 'left_joint1' is floating" "$work/bad.err"
# A joint left out of actuated_joints is locked. The file as written locks an
# actuated joint (invalid); --set applies before validation and repairs it.
echo '{"robot": {"urdf_file": "dual_arm.urdf", "locked_positions": {"left_joint2": 0.3}}}' >"$work/locked.json"
"$ftclab" simulate "$work/locked.json" --describe >/dev/null 2>"$work/bad.err"
check "locking an actuated joint exits 2" grep -q "/robot/locked_positions/left_joint2: joint 'left_joint2' is actuated" "$work/bad.err"
"$ftclab" simulate "$work/locked.json" --describe --set '/robot/actuated_joints=["right_joint2","left_joint1"]' \
  >"$work/locked.txt" 2>&1
check "--set repairs the file: two actuated joints" grep -q '^spatial robot: 2 actuated joints' "$work/locked.txt"
check "describe lists them in the order given" \
  test "$(awk 'NR > 2 && NR < 5 { printf "%s ", $2 }' "$work/locked.txt")" = "right_joint2 left_joint1 "
check "describe lists the locked joints" grep -q '^locked: left_joint2 at 0.3$' "$work/locked.txt"
"$ftclab" simulate "$work/locked.json" --set '/robot/actuated_joints=["left_joint1","nope"]' >/dev/null 2>"$work/bad.err"
check "an unknown actuated joint exits 2" test $? -eq 2
check "its error is at its path" grep -q "/robot/actuated_joints/1: the URDF has no joint 'nope'" "$work/bad.err"
sed 's/dual_arm.urdf/missing.urdf/' "$work/scenario.json" >"$work/missing.json"
"$ftclab" simulate "$work/missing.json" >/dev/null 2>"$work/missing.err"
code=$?
check "a missing URDF file exits 2" test "$code" -eq 2
check "at /robot/urdf_file" grep -q '/robot/urdf_file' "$work/missing.err"

# --- the service -----------------------------------------------------------------
if "$ftclab" serve --help >/dev/null 2>&1; then
  serve_start "$work/serve.log" --data "$work/data" --workers 1
  api="http://127.0.0.1:$port/api/v1"
  python3 -c "import json; print(json.dumps({'kind': 'simulate', 'spec': json.load(open('$work/inline.json'))}))" >"$work/job.json"
  id=$(curl -s -X POST -H 'Content-Type: application/json' --data-binary @"$work/job.json" "$api/jobs" | jq -r .id)
  check "a URDF simulate job is accepted" test -n "$id" -a "$id" != null
  wait_done "$id"
  check "the job succeeds" test "$(field "$id" .status)" = succeeded
  curl -s "$api/jobs/$id/samples/0/trace" >"$work/trace.json"
  check "the trace serves the spatial geometry" test "$(jq -r '.robot.kind + " " + (.robot.joints | length | tostring) + " " + (.robot.bodies | length | tostring)' "$work/trace.json")" = "spatial 6 7"
  check "the trace has the quaternion" test "$(jq -r '.columns | index("base_qw") != null' "$work/trace.json")" = true
  check "the service's metrics equal the CLI's" \
    test "$(jq -c .metrics "$work/trace.json")" = "$(jq -c .metrics "$work/sim.json")"
  python3 -c "import json; d=json.load(open('$work/inline.json')); d['robot']={'urdf_file': '/etc/passwd'}; print(json.dumps({'kind': 'simulate', 'spec': d}))" >"$work/file.json"
  code=$(curl -s -o "$work/file.out" -w '%{http_code}' -X POST -H 'Content-Type: application/json' --data-binary @"$work/file.json" "$api/jobs")
  check "urdf_file over HTTP is a 400" test "$code" = 400
  check "at /spec/robot/urdf_file" grep -q '/robot/urdf_file' "$work/file.out"
  python3 -c "import json; d=json.load(open('$work/inline.json')); d['robot']={'urdf': '<robot name=\"x\"><link name=\"a\">'}; print(json.dumps({'kind': 'simulate', 'spec': d}))" >"$work/malformed.json"
  code=$(curl -s -o "$work/malformed.out" -w '%{http_code}' -X POST -H 'Content-Type: application/json' --data-binary @"$work/malformed.json" "$api/jobs")
  check "malformed URDF over HTTP is a 400" test "$code" = 400
  check "at /spec/robot/urdf" grep -q 'robot/urdf' "$work/malformed.out"
  check "the service still answers" test "$(curl -s "$api/health" | jq -r .status)" = ok
  serve_stop
fi
echo "$pass passed, $failures failed"
test "$failures" -eq 0
