"""The scenario's JSON Schema against the parser, with a real validator
(python3-jsonschema, draft 2020-12): the schema is valid; every scenario in
examples/ and every normalised scenario the CLI writes validates; every
document of a corpus that the parser rejects (exit 2) is rejected by the
schema too; the rules a schema cannot express (docs/scenario.md, "Schema")
are accepted by it and rejected by the parser; a plugin's controller gets
its own branch.

    schema_check.py FTCLAB EXAMPLES WORK [PLUGIN]
"""
import glob
import json
import os
import subprocess
import sys

import jsonschema

ftclab, examples, work = sys.argv[1:4]
plugin = sys.argv[4] if len(sys.argv) > 4 else ""
passed = failed = 0


def check(ok, what, detail=""):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print(f"FAIL: {what} {detail}")


def run(*args):
    return subprocess.run([ftclab, *args], capture_output=True, text=True)


def schema(*extra):
    r = run("schema", "scenario", *extra)
    check(r.returncode == 0, "ftclab schema scenario exits 0", r.stderr)
    doc = json.loads(r.stdout)
    jsonschema.Draft202012Validator.check_schema(doc)
    return jsonschema.Draft202012Validator(doc)


validator = schema()
errors = lambda doc: [e.message for e in validator.iter_errors(doc)]


def load(path):
    with open(path) as f:
        return json.load(f)


def scenario_of(doc, folder):
    """The scenario a document holds or names (scenario_file is relative to its folder)."""
    if "scenario_file" in doc:
        return load(os.path.join(folder, doc["scenario_file"]))
    return doc.get("scenario", {})


# Every scenario of examples/: the files, and the ones inside campaigns, tune, compare and falsify specs.
documents = {}
for path in glob.glob(f"{examples}/paper/*.json") + glob.glob(f"{examples}/scenarios/*.json"):
    documents[path] = load(path)
for path in glob.glob(f"{examples}/mc/*.json") + glob.glob(f"{examples}/falsify/*.json"):
    documents[path] = scenario_of(load(path), os.path.dirname(path))
for path in glob.glob(f"{examples}/tune/*.json") + glob.glob(f"{examples}/compare/*.json"):
    documents[path] = scenario_of(load(path)["campaign"], os.path.dirname(path))
for path in glob.glob(f"{examples}/http/*.json"):  # request bodies: a simulate spec is a scenario
    body = load(path)
    if body.get("kind") in ("simulate", "montecarlo"):
        documents[path] = body["spec"] if body["kind"] == "simulate" else scenario_of(body["spec"], os.path.dirname(path))
check(len(documents) >= 12, "the examples' scenarios were found", str(len(documents)))
for path, doc in documents.items():
    check(not errors(doc), f"{os.path.relpath(path, examples)} validates", str(errors(doc)[:3]))
for path in glob.glob(f"{examples}/paper/*.json"):
    check("$schema" in load(path), f"{os.path.relpath(path, examples)} names its schema")

# Normalised scenarios the CLI writes: the worst case of a falsification, the tuned scenario.
falsify = os.path.join(work, "falsify")
r = run("falsify", f"{examples}/falsify/aftc-faults.json", "--max-evaluations", "3", "--quiet", "--out", falsify)
check(r.returncode == 0, "falsify exits 0", r.stderr[-300:])
worst = load(os.path.join(falsify, "worst_scenario.json"))
check(not errors(worst), "falsify's normalised worst_scenario.json validates", str(errors(worst)[:3]))
tune = load(f"{examples}/tune/aftc-paper.json")
tune.update({"max_evaluations": 2, "train_samples": 2, "validation_samples": 0})
tune["campaign"]["scenario"]["simulation"] = {"duration": 0.5, "dt": 0.001}
tune["campaign"]["scenario"]["evaluation"] = {"settle_time": 0.25}
tune["campaign"]["scenario"]["faults"] = []
tune["campaign"]["dispersions"] = tune["campaign"]["dispersions"][4:6]
with open(os.path.join(work, "tune.json"), "w") as f:
    json.dump(tune, f)
r = run("tune", os.path.join(work, "tune.json"), "--quiet", "--out", os.path.join(work, "tune"),
        "--write-scenario", os.path.join(work, "tuned.json"))
check(r.returncode == 0, "tune exits 0", r.stderr[-300:])
tuned = load(os.path.join(work, "tuned.json"))
check(not errors(tuned), "tune's normalised --write-scenario validates", str(errors(tuned)[:3]))
check(not errors({"$schema": "../build/schemas/scenario.json"}), "a $schema key is allowed")


def parser_rejects(doc, name):
    path = os.path.join(work, f"{name}.json")
    with open(path, "w") as f:
        json.dump(doc, f)
    r = run("simulate", path)
    return r.returncode == 2, r.stderr.strip()


# Wrong types, out-of-range values, unknown keys, gains of another type, per-joint arrays the schema can bound.
bad = [
    {"robot": {"base": {"mass": -1}}},
    {"robot": {"base": {"mass": "heavy"}}},
    {"robot": {"links": []}},
    {"robot": {"links": [{"mass": 1, "colour": "red"}]}},
    {"robot": {"links": [{"length": 0}]}},
    {"plant": {"link_mass_scale": [1, 0]}},
    {"plant": {"base_inertia_scale": None}},
    {"initial": {"joint_angles": "zero"}},
    {"reference": {"frequency": [1, -1]}},
    {"reference": {"phase": []}},
    {"reference": {"amplitude": [1] * 21}},
    {"disturbance": {"noise_std": -0.1}},
    {"faults": {"actuator": 0}},
    {"faults": [{"effectiveness": 1.3}]},
    {"faults": [{"kind": "sine"}]},
    {"faults": [{"actuator": 0.5}]},
    {"faults": [{"actuator": -1}]},
    {"faults": [{"duty": 0}]},
    {"faults": [{"period": 0}]},
    {"faults": [{"start": -1}]},
    {"faults": [{"when": 3}]},
    {"faults": [{"kind": "ramp"}]},
    {"faults": [{"kind": "ramp", "duration": 0}]},
    {"$schema": 5},
    {"simulation": {"record_every": 3e9}},
    {"faults": [{"actuator": 20}]},
    {"actuators": {"torque_limit": 0}},
    {"actuators": {"torque_limit": [10, -1]}},
    {"actuators": {"torque_limit": "none"}},
    {"sensors": {"angle_noise_std": -0.1}},
    {"controller": {"type": "lqr"}},
    {"controller": {"type": 3}},
    {"controller": {"type": "ctc", "gains": {"k1": 1}}},
    {"controller": {"gains": {"kp": 1}}},
    {"controller": {"type": "ntsmc", "gains": {"b": 2}}},
    {"controller": {"type": "aftc", "gains": {"b_max": 1}}},
    {"controller": {"type": "pd", "gains": {"kp": 5}}},
    {"controller": {"type": "pd", "gains": {"kd": [1, -1]}}},
    {"simulation": {"dt": 0}},
    {"simulation": {"dt": 1e-7}},
    {"simulation": {"duration": -1}},
    {"simulation": {"record_every": 0}},
    {"simulation": {"record_every": 1.5}},
    {"simulation": {"seed": -1}},
    {"simulation": {"control_period": -0.1}},
    {"evaluation": {"tolerance": 0}},
    {"evaluation": {"settle_time": -1}},
    {"unknown": 1},
    [],
    "scenario",
]
for k, doc in enumerate(bad):
    rejected, message = parser_rejects(doc, f"bad{k}")
    check(rejected, f"the parser rejects {json.dumps(doc)}", message)
    check(bool(errors(doc)), f"the schema rejects {json.dumps(doc)} (the parser says: {message})")

# What a schema cannot say (docs/scenario.md, "Schema"): accepted by it, rejected by the parser.
cross = [
    {"simulation": {"duration": 1.0005, "dt": 0.001}},
    {"simulation": {"control_period": 0.0015, "dt": 0.001}},
    {"faults": [{"actuator": 5}]},
    {"reference": {"amplitude": [1]}},
    {"robot": {"links": [{"length": 1, "com": 2}]}},
    {"evaluation": {"settle_time": 30}},
]
for k, doc in enumerate(cross):
    rejected, message = parser_rejects(doc, f"cross{k}")
    check(rejected, f"the parser rejects {json.dumps(doc)}", message)
    check(not errors(doc), f"the schema cannot express {json.dumps(doc)}", str(errors(doc)))

# A per-joint default is every joint's (an editor inserting it makes no 2-link-only document).
lms = validator.schema["properties"]["plant"]["properties"]["link_mass_scale"]
check("default" not in lms and lms["items"]["default"] == 1, "per-joint defaults are per entry", json.dumps(lms))

# A plugin's controller: its own branch, its gains checked.
if plugin:
    v = schema("--plugin", plugin)
    names = v.schema["properties"]["controller"]["properties"]["type"]["enum"]
    check("plugin_ctc" in names, "the plugin's controller is in the type enum", str(names))
    check(not list(v.iter_errors({"controller": {"type": "plugin_ctc"}})), "a plugin scenario validates")
    check(bool(list(v.iter_errors({"controller": {"type": "plugin_ctc", "gains": {"k1": 1}}}))),
          "the plugin's branch refuses another type's gains")

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
