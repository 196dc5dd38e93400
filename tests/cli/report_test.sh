#!/usr/bin/env bash
# `ftclab report` and GET /api/v1/jobs/{id}/report.html: a report of each
# result folder kind and of a scenario file, the data element filled and
# escaped (a name holding </script> stays inside it), the refusals (exit 2 for
# a missing or wrong folder, 404 for an unknown job, 409 for one not finished,
# 503 for a server without the results page), and nothing half-written.
#   report_test.sh FTCLAB WEB_DIST EXAMPLES
set -u
ftclab="$1"
web="$2"
examples="$3"
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/../check.sh"  # check NAME CONDITION...
source "$(dirname "${BASH_SOURCE[0]}")/../serve.sh"  # serve_start LOG ARGS..., api, wait_done
trap 'serve_cleanup; rm -rf "$work"' EXIT
serve_needs curl jq python3
if [ ! -f "$web/report.html" ]; then echo "report_test: no report template in $web (the results page needs node): skipped"; exit 77; fi

slot='<script id="ftclab-report-data" type="application/json">'
# The data element's JSON (the text between its tags) of report $1.
report_data() { python3 - "$1" "$slot" <<'EOF'
import sys
text = open(sys.argv[1], encoding='utf-8').read()
start = text.index(sys.argv[2]) + len(sys.argv[2])
print(text[start:text.index('</script>', start)])
EOF
}
# The count of "</script>" in file $1 (the template's own, and no more, in a report).
closings() { grep -o '</script>' "$1" | wc -l; }
jqt() { jq -e "$@" >/dev/null; }  # a jq test, quiet
template_closings=$(closings "$web/report.html")

# --- Refusals: exit 2 and a message naming the problem; nothing written.
"$ftclab" report "$work/none" --out "$work/r.html" >"$work/out" 2>"$work/err"
check "a missing folder: exit 2" test $? -eq 2
check "a missing folder: the message says so" grep -q "no such folder" "$work/err"
mkdir -p "$work/empty"
"$ftclab" report "$work/empty" --out "$work/r.html" >"$work/out" 2>"$work/err"
check "a folder without results: exit 2" test $? -eq 2
check "a folder without results: the message names the files" grep -q "neither summary.json" "$work/err"
mkdir -p "$work/bad"
echo '{"controllers": ' >"$work/bad/summary.json"
"$ftclab" report "$work/bad" --out "$work/r.html" >"$work/out" 2>"$work/err"
check "an invalid summary.json: exit 2" test $? -eq 2
check "an invalid summary.json: the message names the file" grep -q "summary.json" "$work/err"
check "nothing written after a refusal" test ! -e "$work/r.html"

# --- A campaign folder.
"$ftclab" mc "$examples/mc/paper-robustness.json" --samples 12 --seed 3 --quiet --out "$work/mc" >/dev/null
"$ftclab" report "$work/mc" --out "$work/mc.html" --web "$work/none" >"$work/out" 2>"$work/err"
check "--web without a template: exit 2" test $? -eq 2
"$ftclab" report "$work/mc" --out "$work/mc.html" --web "$web" >"$work/out" 2>"$work/err"
check "a campaign report: exit 0" test $? -eq 0
check "a campaign report: it says what it wrote" grep -q "wrote $work/mc.html (montecarlo report, 9 replays" "$work/out"
report_data "$work/mc.html" >"$work/mc.json"
check "a campaign report: the data element is the job's documents" \
  jqt '.job.kind == "montecarlo" and .job.id == "mc" and (.result.controllers | length) == 3 and (.samples_csv | startswith("sample,"))
         and .controllers.controllers[0].name != null and (.job.spec.samples == 12)' "$work/mc.json"
check "a campaign report: the worst samples' replays (3 per controller), each trace a few rows" \
  jqt '(.traces | length) == 9 and ([.traces[] | .data.t | length] | max) <= 1500 and ([.traces[] | .metrics.max_error_after_settle] | all(. != null))' "$work/mc.json"
check "a campaign report: the first worst sample of aftc is held" \
  jqt --slurpfile s "$work/mc/summary.json" '.traces[($s[0].controllers.aftc.worst[0].sample | tostring) + "|aftc"] != null' "$work/mc.json"
check "a campaign report: no temporary file left" test "$(ls "$work" | grep -c 'mc.html.')" -eq 0
"$ftclab" report "$work/mc" --web "$web" >/dev/null 2>&1
check "the default output is RESULT_DIR/report.html" test -s "$work/mc/report.html"

# --- A tuning, a comparison and a falsification folder (small budgets), and a scenario file.
"$ftclab" tune "$examples/tune/aftc-paper.json" --max-evaluations 4 --train-samples 4 --validation-samples 8 --quiet --out "$work/tune" >/dev/null
"$ftclab" report "$work/tune" --out "$work/tune.html" --web "$web" >/dev/null 2>&1
check "a tuning report: exit 0" test $? -eq 0
report_data "$work/tune.html" >"$work/tune.json"
check "a tuning report: result and history.csv" jqt '.job.kind == "tune" and .result.best != null and (.history_csv | startswith("evaluation"))' "$work/tune.json"
python3 - "$examples/compare/paper-controllers.json" "$work/compare.json" <<'EOF'
import json, sys
spec = json.load(open(sys.argv[1]))
spec.pop('$schema', None)
spec['contenders'] = spec['contenders'][:2]
json.dump(spec, open(sys.argv[2], 'w'))
EOF
"$ftclab" compare "$work/compare.json" --max-evaluations 3 --train-samples 4 --validation-samples 8 --quiet --out "$work/compare" >/dev/null
"$ftclab" report "$work/compare" --out "$work/compare.html" --web "$web" >/dev/null 2>&1
check "a comparison report: exit 0" test $? -eq 0
report_data "$work/compare.html" >"$work/compare-data.json"
check "a comparison report: one history.csv of every contender, as the service gives it" \
  jqt '.job.kind == "compare" and (.history_csv | startswith("contender,evaluation,")) and
         ([.history_csv | split("\n")[1:][] | select(. != "") | split(",")[0]] | unique | length) == (.result.contenders | length)' "$work/compare-data.json"
"$ftclab" falsify "$examples/falsify/aftc-faults.json" --max-evaluations 4 --quiet --out "$work/falsify" >/dev/null
"$ftclab" report "$work/falsify" --out "$work/falsify.html" --web "$web" >/dev/null 2>&1
check "a falsification report: exit 0" test $? -eq 0
check "a falsification report: its kind" jqt '.job.kind == "falsify" and .result.worst != null' <(report_data "$work/falsify.html")
# Its two worst cases run into the file: the spec's scenario with the case's box values, the recorded metric again.
check "a falsification report: the runs of both worst cases" \
  jqt '(.traces | keys) == ["random_worst|", "worst|"] and ([.traces[] | .data.t | length] | max) <= 1500 and
       .traces["worst|"].metrics.max_error_after_settle == .result.worst.value and
       .traces["random_worst|"].metrics.max_error_after_settle == .result.random_sampling.worst.value' <(report_data "$work/falsify.html")
cp "$examples/paper/fault1.json" "$work/fault1.json"
"$ftclab" report "$work/fault1.json" --web "$web" >/dev/null 2>&1
check "a scenario file's report: exit 0, beside it" test -s "$work/fault1-report.html"
check "a scenario file's report: its run and metrics" \
  jqt '.job.kind == "simulate" and .traces["0|"].data.t != null and .result.metrics.max_error_after_settle != null' <(report_data "$work/fault1-report.html")

# --- The route, on a real server with the results page.
serve_start "$work/serve.log" --data "$work/data" --web "$web"
hostile='</script><script>window.__reportBroken = 1</script>'
spec=$(jq -c '.samples = 8 | del(.["$schema"])' "$examples/mc/paper-robustness.json")
id=$(api /jobs -X POST -H 'Content-Type: application/json' -d "$(jq -cn --argjson s "$spec" --arg n "$hostile" '{kind: "montecarlo", spec: $s, name: $n}')" | jq -r .id)
check "the campaign job is accepted" test -n "$id" -a "$id" != null
wait_done "$id"
code=$(curl -s -o "$work/route.html" -D "$work/headers" -w '%{http_code}' "http://127.0.0.1:$port/api/v1/jobs/$id/report.html")
check "the route: 200" test "$code" = 200
check "the route: HTML" grep -qi '^content-type: text/html' "$work/headers"
check "the route: a name holding </script> does not end the data element" test "$(closings "$work/route.html")" -eq "$template_closings"
report_data "$work/route.html" >"$work/route.json"
check "the route: the job's documents, with its name as text" \
  jqt --arg n "$hostile" --arg id "$id" '.job.name == $n and (.job.id | tostring) == $id and .result.controllers != null and (.samples_csv | startswith("sample,")) and (.traces | length) > 0' "$work/route.json"
code=$(curl -s -o "$work/err.json" -w '%{http_code}' "http://127.0.0.1:$port/api/v1/jobs/999999/report.html")
check "the route: an unknown job is 404 with a JSON error" test "$code" = 404
check "the route: its code is job_not_found" jqt '.error.code == "job_not_found"' "$work/err.json"
# A long campaign, asked for while it is queued or running.
long=$(jq -c '.samples = 100000 | del(.["$schema"])' "$examples/mc/paper-robustness.json")
lid=$(api /jobs -X POST -H 'Content-Type: application/json' -d "$(jq -cn --argjson s "$long" '{kind: "montecarlo", spec: $s}')" | jq -r .id)
check "the long campaign is accepted" test -n "$lid" -a "$lid" != null
code=$(curl -s -o "$work/err.json" -w '%{http_code}' "http://127.0.0.1:$port/api/v1/jobs/$lid/report.html")
check "the route: a job not finished is 409" test "$code" = 409
check "the route: its code is not_finished" jqt '.error.code == "not_finished"' "$work/err.json"
api "/jobs/$lid/cancel" -X POST >/dev/null
wait_done "$lid"
serve_stop
# A server without the results page has no template.
serve_start "$work/serve2.log" --data "$work/data" --web "$work/no-web"
code=$(curl -s -o "$work/err.json" -w '%{http_code}' "http://127.0.0.1:$port/api/v1/jobs/$id/report.html")
check "the route without the results page: 503" test "$code" = 503
check "the route without the results page: no_report_template" jqt '.error.code == "no_report_template"' "$work/err.json"
serve_stop

echo "report_test: $pass passed, $failures failed"
[ "$failures" -eq 0 ]
