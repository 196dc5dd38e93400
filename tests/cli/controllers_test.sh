#!/usr/bin/env bash
# The controller registry from the command line: `ftclab controllers` prints
# every law with its gains; the pd law, added by its own file and one
# registration line, runs in simulate, mc (with AFTC: the estimate columns are
# AFTC's, empty on pd rows) and tune (its gain by name, validated).
set -u
ftclab="$1"
examples="$2"
plugin="$3"      # tests/plugins/ctc_plugin.c: plugin_ctc and plugin_pid
bad_plugin="$4"  # the same with ABI version 99
bad_size_plugin="$5"  # the same with plugin_pid's state_size -1 from 3 joints on
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_start LOG ARGS..., api, wait_done
trap 'serve_cleanup; rm -rf "$work"' EXIT

"$ftclab" controllers >"$work/registry.json"
check "controllers exits 0" test $? -eq 0
check "four built-in laws in order" test "$(jq -c '[.controllers[].name]' "$work/registry.json")" = '["aftc","ntsmc","ctc","pd"]'
check "every one built-in" test "$(jq -r '[.controllers[].source] | unique | join(",")' "$work/registry.json")" = built-in
check "pd gains per joint" test "$(jq -c '[.controllers[3].gains[] | [.name, .kind]]' "$work/registry.json")" = '[["kp","per_joint"],["kd","per_joint"]]'
check "aftc states" test "$(jq -c '[.controllers[0].states[].name]' "$work/registry.json")" = '["b_hat","k_hat","chi"]'
check "aftc estimates" test "$(jq -c '[.controllers[0].estimates[].metric]' "$work/registry.json")" = \
  '["b_hat_final","k_hat_final","effectiveness_estimate_final"]'
check "every run metric with its unit" test "$(jq -c '[.metrics[] | select(.name == "max_torque" or .name == "iae" or .name == "success") | .unit]' "$work/registry.json")" = '["rad s","N m",""]'
check "estimates and gains with their units" test "$(jq -c '[.controllers[0].estimates[1].unit, .controllers[2].gains[].unit, .controllers[1].gains[0].unit]' "$work/registry.json")" = '["N m","1/s","1/s²",null]'
check "open lower end of k1" test "$(jq -c '.controllers[0].gains[0] | [.low, .low_open, .high]' "$work/registry.json")" = '[0,true,null]'

"$ftclab" simulate "$examples/paper/healthy.json" --controller pd >"$work/pd.json"
check "pd simulate exits 0" test $? -eq 0
check "pd tracks the healthy paper robot" grep -q '"success": true' "$work/pd.json"
"$ftclab" simulate "$examples/paper/healthy.json" --controller pd --set /controller/gains/kp/1=-1 >/dev/null 2>"$work/bad.txt"
check "a bad pd gain exits 2" test $? -eq 2
check "a bad pd gain names its joint" grep -q '/controller/gains/kp/1: must be >= 0, got -1' "$work/bad.txt"
"$ftclab" simulate "$examples/paper/healthy.json" --controller pid >/dev/null 2>"$work/unknown.txt"
check "an unknown controller exits 2" test $? -eq 2
check "an unknown controller lists the registry" grep -q 'must be one of "aftc", "ntsmc", "ctc", "pd", got "pid"' "$work/unknown.txt"

cat >"$work/campaign.json" <<'JSON'
{
  "scenario": {"simulation": {"duration": 2.0, "dt": 0.002}, "evaluation": {"settle_time": 1.0},
               "faults": [{"actuator": 0, "start": 0.5, "effectiveness": 0.6}]},
  "controllers": ["pd", "aftc"],
  "samples": 6,
  "seed": 2,
  "dispersions": [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0}]
}
JSON
"$ftclab" mc "$work/campaign.json" --threads 1 --quiet --out "$work/mc1" >/dev/null
check "mc with pd exits 0" test $? -eq 0
"$ftclab" mc "$work/campaign.json" --threads 2 --quiet --out "$work/mc2" >/dev/null
check "pd campaign identical for 1 and 2 threads" cmp -s "$work/mc1/samples.csv" "$work/mc2/samples.csv"
check "estimate columns are aftc's" grep -q ',success,b_hat_final,k_hat_final,effectiveness_estimate_final,error$' "$work/mc1/samples.csv"
check "pd rows leave them empty" test "$(grep -c '^[0-9]*,pd,.*,,,,$' "$work/mc1/samples.csv")" -eq 6
check "summary of pd has no estimates" test "$(jq '.controllers.pd.metrics | has("b_hat_final")' "$work/mc1/summary.json")" = false
check "summary of aftc has them" test "$(jq '.controllers.aftc.metrics | has("b_hat_final")' "$work/mc1/summary.json")" = true

cat >"$work/tune.json" <<'JSON'
{
  "campaign": {"scenario": {"simulation": {"duration": 2.0, "dt": 0.002}, "evaluation": {"settle_time": 1.0},
                            "controller": {"type": "pd", "gains": {"kp": [200, 200]}}}, "seed": 1},
  "parameters": [{"name": "kp", "low": 100, "high": 3000}],
  "objective": {"metric": "max_error_after_settle"},
  "algorithm": "LN_BOBYQA",
  "max_evaluations": 6,
  "train_samples": 2,
  "validation_samples": 0
}
JSON
"$ftclab" tune "$work/tune.json" --out "$work/tune" >/dev/null 2>&1
check "tune pd exits 0" test $? -eq 0
check "pd kp tuned by name on its hinted log scale" test "$(jq -r '.spec.parameters[0].scale' "$work/tune/result.json")" = log
check "tuning lowered the error" test "$(jq '.best.train.objective < .initial.train.objective' "$work/tune/result.json")" = true
sed 's/"name": "kp", "low": 100/"name": "kp", "low": -1/' "$work/tune.json" >"$work/bad-tune.json"
"$ftclab" tune "$work/bad-tune.json" --out "$work/bad-tune" >/dev/null 2>"$work/bad-tune.txt"
check "an invalid pd bound exits 2" test $? -eq 2
check "it names the gain's range" grep -q '/parameters/0/low: /controller/gains/kp/0 must be >= 0, got -1' "$work/bad-tune.txt"

# --plugin: the plugin's controllers join the registry, a bad plugin exits 2 before any run.
"$ftclab" controllers --plugin "$plugin" >"$work/with-plugin.json"
check "controllers --plugin exits 0" test $? -eq 0
check "plugin controllers listed after the built-in laws" test "$(jq -c '[.controllers[].name]' "$work/with-plugin.json")" = '["aftc","ntsmc","ctc","pd","plugin_ctc","plugin_pid"]'
check "plugin source is its path" test "$(jq -r '.controllers[4].source' "$work/with-plugin.json")" = "$plugin"
"$ftclab" simulate "$examples/paper/fault2.json" --plugin "$plugin" --controller plugin_ctc --set /simulation/duration=6 >"$work/p.json"
check "simulate --plugin exits 0" test $? -eq 0
"$ftclab" simulate "$examples/paper/fault2.json" --controller ctc --set /simulation/duration=6 >"$work/c.json"
check "plugin ctc prints the built-in ctc's metrics" test "$(jq -c '.metrics.success' "$work/p.json")" = "$(jq -c '.metrics.success' "$work/c.json")"
"$ftclab" simulate "$examples/paper/fault2.json" --plugin "$bad_plugin" >/dev/null 2>"$work/bad-plugin.txt"
check "a bad plugin exits 2" test $? -eq 2
check "a bad plugin says both ABI versions" grep -q 'has ABI version 99, this ftclab speaks version 1' "$work/bad-plugin.txt"
"$ftclab" mc "$work/campaign.json" --plugin /nonexistent.so --out "$work/none" >/dev/null 2>"$work/missing.txt"
check "a missing plugin exits 2" test $? -eq 2
check "a missing plugin is named" grep -q 'plugin /nonexistent.so: no such file' "$work/missing.txt"
# Every declared size is checked at load: a bad state_size exits 2 before any run, naming the controller and field.
"$ftclab" simulate "$examples/paper/fault2.json" --plugin "$bad_size_plugin" >/dev/null 2>"$work/bad-size.txt"
check "a bad state_size exits 2 at load" test $? -eq 2
check "... naming the controller and the field" grep -q 'controller "plugin_pid": state_size(n = 3, default gains) returned -1' "$work/bad-size.txt"
# A bare name: the file in the current folder when there is one, else a library on the library path.
plugin_dir=$(dirname "$plugin")
plugin_name=$(basename "$plugin")
(cd "$plugin_dir" && "$ftclab" controllers --plugin "$plugin_name") >"$work/bare-here.json"
check "a bare name loads the file in the current folder" test "$(jq -r '.controllers[4].name' "$work/bare-here.json")" = plugin_ctc
(cd "$work" && LD_LIBRARY_PATH="$plugin_dir" "$ftclab" controllers --plugin "$plugin_name") >"$work/bare-path.json"
check "a bare name not in the current folder is found on the library path" test "$(jq -r '.controllers[4].name' "$work/bare-path.json")" = plugin_ctc
# The current folder's file wins over the library path's (the bad one here, so it is refused).
cp "$bad_plugin" "$work/$plugin_name"
(cd "$work" && LD_LIBRARY_PATH="$plugin_dir" "$ftclab" controllers --plugin "$plugin_name") >/dev/null 2>"$work/bare-shadow.txt"
check "the current folder's file comes first" grep -q 'has ABI version 99' "$work/bare-shadow.txt"
rm "$work/$plugin_name"
(cd "$work" && "$ftclab" simulate "$examples/paper/fault2.json" --plugin libnowhere.so) >/dev/null 2>"$work/bare-none.txt"
check "a bare name found nowhere exits 2" test $? -eq 2
check "... and says where it looked" grep -q 'plugin libnowhere.so: no such file in the current folder, and not loadable from the library path' "$work/bare-none.txt"
# A non-finite torque is the controller's divergence, with its reason (kv = 666 makes joint 1's torque NaN from 0.25 s).
jq '.controller = {"type": "plugin_ctc", "gains": {"kv": 666}} | .simulation.duration = 1 | .evaluation.settle_time = 0.5' "$examples/paper/fault2.json" >"$work/nan.json"
"$ftclab" simulate "$work/nan.json" --plugin "$plugin" >"$work/nan-out.json"
check "a NaN torque: simulate exits 0" test $? -eq 0
check "... diverged" test "$(jq -r '.metrics.diverged' "$work/nan-out.json")" = true
check "... with the controller's reason" grep -q '"diverged_reason": "controller plugin_ctc: non-finite torque on joint 1 at t = 0.25' "$work/nan-out.json"
# A contender whose runs all error (kp = 123 makes compute fail) counts them as no success, with its errors shown.
cat >"$work/broken-mc.json" <<'JSON'
{"samples": 4, "seed": 1, "controllers": [{"name": "broken", "type": "plugin_ctc", "gains": {"kp": 123}}, "ctc"],
 "scenario": {"simulation": {"duration": 1.0}, "evaluation": {"settle_time": 0.5}}}
JSON
"$ftclab" mc "$work/broken-mc.json" --plugin "$plugin" --out "$work/broken-mc" >"$work/broken-mc.txt" 2>&1
check "erroring runs: 4 errors" test "$(jq -r '.controllers.broken.errors' "$work/broken-mc/summary.json")" = 4
check "... a success rate of 0, not null" test "$(jq -r '.controllers.broken.success_rate' "$work/broken-mc/summary.json")" = 0
check "... with the interval of 0 successes in 4 runs" test "$(jq -r '.controllers.broken.success_ci95[0]' "$work/broken-mc/summary.json")" = 0
check "... and the table never prints - [-, -]" bash -c '! grep -qF -- "- [-, -]" "$1" && grep -q "^broken *0.000 \[0.000, " "$1"' _ "$work/broken-mc.txt"
jq '.controllers[0].gains = {"kv": 666}' "$work/broken-mc.json" >"$work/nan-mc.json"
"$ftclab" mc "$work/nan-mc.json" --plugin "$plugin" --replay 2 >"$work/nan-replay.json"
check "mc --replay says why a run diverged" grep -q 'controller plugin_ctc: non-finite torque on joint 1' <<<"$(jq -r '.runs[0].diverged_reason' "$work/nan-replay.json")"
check "... and null for a run that did not" test "$(jq -r '.runs[1].diverged_reason' "$work/nan-replay.json")" = null
check "a run that does not diverge has a null reason" test "$(jq -r '.diverged_reason' "$work/p.json")" = null

# docs/scenario.md's gain table is the registry's (regenerate: ftclab controllers --markdown).
"$ftclab" controllers --markdown >"$work/table.md"
sed -n '/^<!-- gain table: ftclab controllers --markdown -->$/,/^<!-- end of gain table -->$/p' "$examples/../docs/scenario.md" | sed '1d;$d' >"$work/doc-table.md"
check "docs/scenario.md gain table equals the registry" cmp -s "$work/table.md" "$work/doc-table.md"

# tune takes a plugin's gains by name, and the service runs simulate,
# montecarlo and tune jobs of a plugin controller loaded at its start.
cat >"$work/tune-plugin.json" <<'JSON'
{"campaign": {"scenario": {"simulation": {"duration": 3.0, "dt": 0.002}, "evaluation": {"settle_time": 1.5}},
              "seed": 3, "dispersions": [{"path": "/plant/base_mass_scale", "distribution": "uniform", "low": 0.8, "high": 1.2}]},
 "controller": "plugin_pid", "parameters": [{"name": "kp", "low": 100, "high": 3000}],
 "objective": {"metric": "max_error_after_settle", "aggregate": "mean"}, "algorithm": "LN_BOBYQA",
 "max_evaluations": 6, "train_samples": 2, "validation_samples": 2}
JSON
"$ftclab" tune "$work/tune-plugin.json" --plugin "$plugin" --out "$work/tune-plugin" --quiet >/dev/null 2>"$work/tune-plugin.err"
check "tune --plugin exits 0 ($(tail -c 200 "$work/tune-plugin.err"))" test $? -eq 0
check "tune tuned the plugin's kp" test "$(jq -r '.tuned.gains.kp // .best.gains.kp // empty' "$work/tune-plugin/result.json" | head -c 1)" != ""

serve_start "$work/serve.log" --data "$work/data" --plugin "$plugin"
check "serve --plugin lists the plugin's controllers" test "$(api /controllers | jq -r '[.controllers[].name] | index("plugin_pid")')" != null
submit() { api /jobs -X POST -H 'Content-Type: application/json' -d "$1" | jq -r .id; }
wait_job() { wait_done "$1"; field "$1" .status; }  # prints the final status of job $1
sim=$(submit '{"kind": "simulate", "spec": {"controller": {"type": "plugin_ctc"}, "simulation": {"duration": 3.0}, "evaluation": {"settle_time": 1.5}}}')
mc=$(submit '{"kind": "montecarlo", "spec": {"scenario": {"simulation": {"duration": 3.0, "dt": 0.002}, "evaluation": {"settle_time": 1.5}}, "controllers": ["plugin_pid", "aftc"], "samples": 4, "seed": 1, "dispersions": [{"path": "/plant/base_mass_scale", "distribution": "uniform", "low": 0.8, "high": 1.2}, {"path": "/plant/base_inertia_scale", "distribution": "uniform", "low": 0.8, "high": 1.2}]}}')
tune=$(submit "{\"kind\": \"tune\", \"spec\": $(cat "$work/tune-plugin.json")}")
check "service: the plugin's simulate job succeeds" test "$(wait_job "$sim")" = succeeded
check "service: the plugin's montecarlo job succeeds" test "$(wait_job "$mc")" = succeeded
check "service: the plugin's tune job succeeds" test "$(wait_job "$tune")" = succeeded
check "service: plugin rows in samples.csv" test "$(api "/jobs/$mc/samples.csv" | grep -c ',plugin_pid,')" -eq 4
# A plugin whose compute fails (kp = 123 makes it return 42) fails its job as the controller's failure.
bad=$(submit '{"kind": "simulate", "spec": {"controller": {"type": "plugin_ctc", "gains": {"kp": 123}}, "simulation": {"duration": 1.0}, "evaluation": {"settle_time": 0.5}}}')
check "service: a failing plugin fails its job" test "$(wait_job "$bad")" = failed
check "service: ... with code controller_failed" test "$(field "$bad" .error.code)" = controller_failed
check "service: ... and the plugin's own message" grep -q 'compute returned 42' <<<"$(field "$bad" .error.message)"
# The trace route says why a run diverged.
nan=$(submit "{\"kind\": \"simulate\", \"spec\": $(cat "$work/nan.json")}")
check "service: a NaN-torque simulate job succeeds" test "$(wait_job "$nan")" = succeeded
check "service: its result has the reason" grep -q 'controller plugin_ctc: non-finite torque on joint 1' <<<"$(api "/jobs/$nan/result" | jq -r .diverged_reason)"
check "service: so has its trace" grep -q 'controller plugin_ctc: non-finite torque on joint 1' <<<"$(api "/jobs/$nan/samples/0/trace?every=10" | jq -r .diverged_reason)"
serve_stop

echo "$pass passed, $failures failed"
test "$failures" -eq 0
