#!/usr/bin/env bash
# Whole faulted closed-loop runs of ftclab on URDF robots against an independent
# reference: Orocos KDL (python3-pykdl) for the free-floating dynamics, SciPy's
# DOP853 at rtol = atol = 1e-12 for the time integration, restarted at every
# fault event (kdl_reference.py). The pd law, continuous control, no noise, no
# disturbance, no saturation, the plant equal to the model: the exact closed
# loop, whose only error in ftclab is RK4's (O(dt^4): events are integrated
# exactly, docs/model.md section 6).
#
# Robots: the 7-joint arm on its spacecraft (examples/robots), the KUKA KR5
# sixx R650 and the Barrett WAM as Debian's dart-doc ships them
# (examples/robots/real, unchanged: their root link `world` has no mass, ftclab
# merges the fixed base_link into it), and both real arms on a 150-kg bus
# written here (a rotated mount, a two-link solar panel, a camera on a moving
# link and a tool: fixed side branches and rotated inertial frames; the WAM's
# joints listed in reverse so that ftclab's document order is not the chain's).
# Cases: `step` (30 % effectiveness plus a bias on actuator 2 from 0.5 s, on
# the step grid) and `mixed` (a step at 0.50005 s inside a step, an
# intermittent fault with a bias and a ramp, their edges off the grid).
#
# Usage: kdl_reference_test.sh FTCLAB [EXAMPLES_DIR]
set -euo pipefail
ftclab="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
examples="${2:-$here/../../examples}"
source "$here/python_modules.sh"
need_python_modules kdl_reference_test PyKDL scipy numpy  # sets $python
ref="$here/kdl_reference.py"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# RK4 at dt = 1e-4 s; 1-s runs, a trace row per step. Measured differences
# (KDL - ftclab, over every case and every trace row): joint angles <= 5.5e-13
# rad, rates <= 1.4e-11 rad/s, base attitude <= 2.6e-14 rad, base position
# <= 1e-14 m. The largest are in the first 0.05 s (the initial error transient,
# the fastest motion) and are RK4's: they fall by 16 when ftclab's dt is halved
# (part 2 below), while DOP853's own error at the trace rows is below 1e-14
# (its dense output is exact to that with steps of at most 5 ms; unbounded
# steps let it reach 4e-12 rad and 1.3e-10 rad/s between its step ends). The
# tolerances sit 35 to 50 times above the measured maxima.
dt_test=1e-4
tol_q=2e-11
tol_dq=5e-10
tol_att=1e-12
tol_pos=5e-13

robots="$examples/robots"
"$python" "$ref" wrap --urdf "$robots/real/kuka_kr5.urdf" --out "$work/kr5_bus.urdf" --camera-on elbow
"$python" "$ref" wrap --urdf "$robots/real/barrett_wam.urdf" --out "$work/wam_bus.urdf" --camera-on /wam3 \
  --reverse-joints
# name:URDF (scenarios name the file by its absolute path, or relative to the
# scenario's folder for the wrappers written beside them).
cases=(
  "arm7_spacecraft:$robots/arm7_spacecraft.urdf"
  "kuka_kr5:$robots/real/kuka_kr5.urdf"
  "barrett_wam:$robots/real/barrett_wam.urdf"
  "kuka_kr5_on_bus:$work/kr5_bus.urdf"
  "barrett_wam_on_bus:$work/wam_bus.urdf"
)

# The reference's own checks first: KDL fixed segments against this test's
# folding, KDL's frames against the URDF composed by hand.
urdfs=()
for c in "${cases[@]}"; do urdfs+=("${c#*:}"); done
"$python" "$ref" selfcheck "${urdfs[@]}"

failed=()
# run NAME URDF FAULT DT TIMES SUMMARY: one ftclab run and its comparison; the
# tolerances scale with RK4's error, (dt / dt_test)^4.
run() {
  local name="$1" urdf="$2" fault="$3" dt="$4" times="$5" summary="$6" label urdf_ref onset sc out s
  label="$name/$fault"
  [ "$dt" = "$dt_test" ] || label="$label@dt=$dt"
  s="$(awk -v a="$dt" -v b="$dt_test" 'BEGIN { print (a / b) ^ 4 }')"
  case "$urdf" in "$work"/*) urdf_ref="$(basename "$urdf")" ;; *) urdf_ref="$urdf" ;; esac
  if [ "$fault" = step ]; then onset=0.5; else onset=0.50005; fi
  sc="$work/$name-$fault-$dt.json"
  out="$work/$name-$fault-$dt"
  "$python" "$ref" scenario --urdf "$urdf" --urdf-ref "$urdf_ref" --case "$fault" --fault-time "$onset" \
    --duration 1.0 --dt "$dt" --record-every 1 --out "$sc"
  if ! "$ftclab" simulate "$sc" --trace "$out.csv" >"$out.out" 2>&1; then
    echo "FAIL $label: ftclab simulate failed:" >&2
    cat "$out.out" >&2
    failed+=("$label")
    return
  fi
  if ! grep -q '"diverged": false' "$out.out"; then
    echo "FAIL $label: ftclab's run diverged" >&2
    failed+=("$label")
    return
  fi
  if ! "$python" "$ref" compare --scenario "$sc" --urdf "$urdf" --trace "$out.csv" --times "$times" \
       --label "$label" --tol-q "$(awk -v t="$tol_q" -v s="$s" 'BEGIN { print t * s }')" \
       --tol-dq "$(awk -v t="$tol_dq" -v s="$s" 'BEGIN { print t * s }')" \
       --tol-att "$(awk -v t="$tol_att" -v s="$s" 'BEGIN { print t * s }')" \
       --tol-pos "$(awk -v t="$tol_pos" -v s="$s" 'BEGIN { print t * s }')" \
       --summary "$summary"; then
    failed+=("$label")
  fi
  rm -f "$out.csv"
}

# 1. The test proper: dt = 1e-4, every robot, both fault cases, compared at
# the listed times (exact ends of the reference's restarted integrations:
# before, at and just after each onset, and the end) and at every trace row.
for c in "${cases[@]}"; do
  run "${c%%:*}" "${c#*:}" step "$dt_test" 0.25,0.5,0.5001,0.501,0.75,1.0 "$work/summary.jsonl"
  run "${c%%:*}" "${c#*:}" mixed "$dt_test" 0.5,0.5001,0.6,0.6001,0.65,0.7001,0.8,0.8501,1.0 "$work/summary.jsonl"
done

# 2. The difference is ftclab's RK4 error and nothing else: on the mixed case
# (events inside steps) it falls by 2^4 = 16 from dt = 1e-3 to 5e-4. A model
# error would not fall; an event handled at first order would fall by 2.
for c in "${cases[@]}"; do
  for dt in 1e-3 5e-4; do
    run "${c%%:*}" "${c#*:}" mixed "$dt" 0.5,0.6,0.8,1.0 "$work/order.jsonl"
  done
done

echo
echo "max |KDL - ftclab| over every trace row (dt = $dt_test s; tolerances: angle $tol_q rad," \
     "rate $tol_dq rad/s, attitude $tol_att rad, position $tol_pos m):"
if ! "$python" - "$work/summary.jsonl" "$work/order.jsonl" <<'PY'
import json, math, sys
print(f"  {'case':<28} {'angle':>10} {'rate':>10} {'attitude':>10} {'position':>10}")
for line in open(sys.argv[1]):
    d = json.loads(line)
    r = d["rows"]
    print(f"  {d['label']:<28} {r['q']:10.2e} {r['dq']:10.2e} {r['att']:10.2e} {r['pos']:10.2e}")
runs = {}
for line in open(sys.argv[2]):
    d = json.loads(line)
    runs[d["label"]] = d["rows"]
print("observed order log2(e(1e-3) / e(5e-4)) of the mixed case (must be in [3.5, 4.5]):")
print(f"  {'robot':<28} {'angle':>6} {'rate':>6} {'attitude':>8} {'position':>8}")
bad = []
for label in sorted({l.split("@")[0] for l in runs}):
    a, b = runs.get(label + "@dt=1e-3"), runs.get(label + "@dt=5e-4")
    if a is None or b is None:
        bad.append(f"FAIL {label}: no comparison at dt = 1e-3 and 5e-4 to take the order from")
        continue
    order = {k: math.log2(a[k] / b[k]) for k in ("q", "dq", "att", "pos")}
    print(f"  {label:<28} {order['q']:6.2f} {order['dq']:6.2f} {order['att']:8.2f} {order['pos']:8.2f}")
    for k, what in (("q", "joint angle"), ("dq", "joint rate")):
        if not 3.5 <= order[k] <= 4.5:
            bad.append(f"FAIL {label}: the {what} difference falls at order {order[k]:.2f}, not 4 "
                       f"({a[k]:.3e} at dt = 1e-3, {b[k]:.3e} at 5e-4)")
for msg in bad:
    print(msg, file=sys.stderr)
sys.exit(1 if bad else 0)
PY
then
  failed+=("order")
fi
if [ ${#failed[@]} -gt 0 ]; then
  echo "kdl_reference_test: ${#failed[@]} check(s) failed: ${failed[*]}" >&2
  exit 1
fi
echo "kdl_reference_test: all cases agree"
