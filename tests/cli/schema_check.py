"""The documents' JSON Schemas against their parsers, with a real validator
(python3-jsonschema, draft 2020-12): every schema is valid; every document
in examples/ and every normalised document the CLI writes validates against
its kind's schema; every document of a corpus that the parser rejects
(exit 2) is rejected by the schema too; the rules a schema cannot express
(docs/scenario.md, "Schema") are accepted by it and rejected by the parser;
a plugin's controller gets its own branches.

    schema_check.py FTCLAB EXAMPLES WORK [PLUGIN]
"""
import copy
import glob
import json
import os
import subprocess
import sys

import jsonschema

ftclab, examples, work = sys.argv[1:4]
plugin = sys.argv[4] if len(sys.argv) > 4 else ""
passed = failed = 0
KINDS = ["scenario", "campaign", "tune", "falsify", "compare"]
# The command that parses each kind (a rejected document exits 2 before anything runs).
PARSER = {"scenario": "simulate", "campaign": "mc", "tune": "tune", "falsify": "falsify", "compare": "compare"}
FOLDER_KIND = {"paper": "scenario", "scenarios": "scenario", "mc": "campaign", "tune": "tune", "falsify": "falsify",
               "compare": "compare", "robots": None, "robots/real": None}  # None: the kind its "$schema" names
JOB_KIND = {"simulate": "scenario", "montecarlo": "campaign", "tune": "tune", "falsify": "falsify", "compare": "compare"}


def check(ok, what, detail=""):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print(f"FAIL: {what} {detail}")


def run(*args, timeout=120):
    return subprocess.run([ftclab, *args], capture_output=True, text=True, timeout=timeout)


def schema(kind, *extra):
    r = run("schema", kind, *extra)
    check(r.returncode == 0, f"ftclab schema {kind} exits 0", r.stderr)
    doc = json.loads(r.stdout)
    jsonschema.Draft202012Validator.check_schema(doc)
    return jsonschema.Draft202012Validator(doc)


validators = {k: schema(k) for k in KINDS}
check(run("schema", "--list").stdout.split() == KINDS, "schema --list lists the five kinds")


def errors(doc, kind="scenario", v=None):
    return [f"{'/'.join(map(str, e.absolute_path))}: {e.message[:200]}" for e in (v or validators[kind]).iter_errors(doc)]


def load(path):
    with open(path) as f:
        return json.load(f)


def inlined(doc, folder):
    """The document with its scenario_file read in (as the CLI does), for the embedded-scenario checks."""
    doc = copy.deepcopy(doc)
    for holder in [doc, doc.get("campaign")]:
        if isinstance(holder, dict) and "scenario_file" in holder:
            holder["scenario"] = load(os.path.join(folder, holder.pop("scenario_file")))
    return doc


# Every document of examples/, by its folder's kind; the HTTP request bodies by their job kind.
documents = []
for folder, kind in FOLDER_KIND.items():
    for path in sorted(glob.glob(f"{examples}/{folder}/*.json")):
        doc = load(path)
        documents.append((path, kind or os.path.basename(doc.get("$schema", "?.json"))[:-5], doc))
for path in sorted(glob.glob(f"{examples}/http/*.json")):
    body = load(path)
    if body.get("kind") in JOB_KIND and "invalid" not in path:
        documents.append((path, JOB_KIND[body["kind"]], body["spec"]))
check(len(documents) >= 17, "the examples were found", str(len(documents)))
for path, kind, doc in documents:
    check(not errors(doc, kind), f"{os.path.relpath(path, examples)} validates as a {kind}", str(errors(doc, kind)[:3]))
    if "/http/" not in path:
        check(doc.get("$schema", "").endswith(f"/{kind}.json"), f"{os.path.relpath(path, examples)} names its schema")
    full = inlined(doc, os.path.dirname(path))
    scenario = full if kind == "scenario" else full.get("scenario", full.get("campaign", {}).get("scenario", {}))
    check(not errors(scenario), f"{os.path.relpath(path, examples)}'s scenario validates", str(errors(scenario)[:3]))

# Normalised documents the CLI writes: the specs in its results, the worst and the tuned scenario.
mc_out = os.path.join(work, "mc")
r = run("mc", f"{examples}/mc/paper-robustness.json", "--samples", "2", "--quiet", "--out", mc_out)
check(r.returncode == 0, "mc exits 0", r.stderr[-300:])
spec = load(os.path.join(mc_out, "summary.json"))["spec"]
check(not errors(spec, "campaign"), "mc's normalised spec (summary.json) validates", str(errors(spec, "campaign")[:3]))
falsify = os.path.join(work, "falsify")
r = run("falsify", f"{examples}/falsify/aftc-faults.json", "--max-evaluations", "3", "--quiet", "--out", falsify)
check(r.returncode == 0, "falsify exits 0", r.stderr[-300:])
worst = load(os.path.join(falsify, "worst_scenario.json"))
check(not errors(worst), "falsify's normalised worst_scenario.json validates", str(errors(worst)[:3]))
spec = load(os.path.join(falsify, "result.json"))["spec"]
check(not errors(spec, "falsify"), "falsify's normalised spec validates", str(errors(spec, "falsify")[:3]))


def small(doc):
    """A tune or compare spec cut down to seconds: short runs, few samples, two evaluations."""
    doc = copy.deepcopy(doc)
    doc.update({"max_evaluations": 2, "train_samples": 2, "validation_samples": 0})
    doc["campaign"]["scenario"]["simulation"] = {"duration": 0.5, "dt": 0.001}
    doc["campaign"]["scenario"]["evaluation"] = {"settle_time": 0.25}
    doc["campaign"]["scenario"]["faults"] = []
    doc["campaign"]["dispersions"] = doc["campaign"]["dispersions"][4:6]
    return doc


for kind, source in [("tune", "tune/aftc-paper.json"), ("tune", "tune/aftc-robust.json"), ("compare", "compare/paper-controllers.json")]:
    doc = small(load(f"{examples}/{source}"))
    if "robust" in doc:
        doc["robust"]["falsify"]["max_evaluations"] = 4
        doc["robust"]["falsify"].pop("local_algorithm", None)
        doc["robust"]["falsify"]["algorithm"] = "GN_DIRECT_L"
        doc["robust"]["falsify"].pop("box", None)
        doc["robust"]["rounds"] = 1
    name = os.path.splitext(os.path.basename(source))[0]
    with open(os.path.join(work, f"{name}.json"), "w") as f:
        json.dump(doc, f)
    out = os.path.join(work, name)
    args = [kind, os.path.join(work, f"{name}.json"), "--quiet", "--out", out]
    if kind == "tune":
        args += ["--write-scenario", os.path.join(work, f"{name}-tuned.json")]
    r = run(*args, timeout=300)
    check(r.returncode == 0, f"{kind} {name} exits 0", r.stderr[-300:])
    spec = load(os.path.join(out, "result.json"))["spec"]
    check(not errors(spec, kind), f"{kind}'s normalised spec of {name} validates", str(errors(spec, kind)[:3]))
    if kind == "tune":
        tuned = load(os.path.join(work, f"{name}-tuned.json"))
        check(not errors(tuned), f"tune's normalised --write-scenario of {name} validates", str(errors(tuned)[:3]))
def with_(base, **changes):
    doc = copy.deepcopy(base)
    doc.update(changes)
    return doc


# The smallest valid document of each kind: a $schema key is allowed in every one.
BOX = [{"path": "/plant/base_mass_scale", "low": 0.9, "high": 1.1}]
UNIFORM = {"path": "/plant/base_mass_scale", "distribution": "uniform", "low": 0.9, "high": 1.1}
TUNE = {"campaign": {}, "parameters": [{"name": "k1", "low": 1, "high": 10}], "objective": {"metric": "max_error_after_settle"}}
MINIMAL = {"scenario": {}, "campaign": {}, "tune": TUNE, "falsify": {"box": BOX},
           "compare": {"campaign": {}, "objective": TUNE["objective"],
                       "contenders": [{"controller": "aftc", "parameters": TUNE["parameters"]},
                                      {"controller": "ntsmc", "parameters": [{"name": "sigma1", "low": 1, "high": 10}]}]}}
for kind in KINDS:
    doc = dict(MINIMAL[kind], **{"$schema": f"../build/schemas/{kind}.json"})
    check(not errors(doc, kind), f"a minimal {kind} with a $schema key validates", str(errors(doc, kind)))
# Valid documents a schema must not flag: the parser accepts them (their own checks elsewhere).
for kind, doc in [("tune", with_(TUNE, campaign={"$schema": "c.json"})),
                  ("tune", with_(TUNE, campaign={"scenario_file": "ctc.json"}, parameters=[{"name": "kp", "low": 1, "high": 2}])),
                  ("falsify", {"box": BOX, "algorithm": "G_MLSL_LDS", "local_algorithm": "LN_BOBYQA", "max_evaluations": 10}),
                  ("campaign", {"samples": 2, "controllers": [{"name": "ctc_stiff", "type": "ctc", "gains": {"kp": 2}},
                                                             {"name": "ctc.soft-1", "type": "ctc"}, "pd",
                                                             {"name": "aftc", "type": "aftc", "gains": {"chi0": [0.1, 0.2]}}]})]:
    check(not errors(doc, kind), f"the {kind} schema accepts {json.dumps(doc)}", str(errors(doc, kind)))


def placeholder_defaults(node, at=""):
    """Where a schema gives a required property, or a controller's gains block, a "default"."""
    if isinstance(node, dict):
        for key in node.get("required", []) if isinstance(node.get("required"), list) else []:
            if isinstance(node.get("properties", {}).get(key), dict) and "default" in node["properties"][key]:
                yield f"{at}/properties/{key}"
        if isinstance(node.get("properties", {}).get("gains"), dict) and "default" in node["properties"]["gains"]:
            yield f"{at}/properties/gains"
        for k, v in node.items():
            yield from placeholder_defaults(v, f"{at}/{k}")
    elif isinstance(node, list):
        for k, v in enumerate(node):
            yield from placeholder_defaults(v, f"{at}/{k}")


# No default for a required field (it would be the placeholder the default document was made with) nor for gains.
for kind in KINDS:
    placeholders = list(placeholder_defaults(validators[kind].schema))
    check(not placeholders, f"the {kind} schema has no placeholder defaults", str(placeholders[:4]))


def parser_rejects(doc, kind, name):
    path = os.path.join(work, f"{name}.json")
    with open(path, "w") as f:
        json.dump(doc, f)
    extra = [] if kind == "scenario" else ["--quiet", "--out", os.path.join(work, f"{name}-out")]
    r = run(PARSER[kind], path, *extra, timeout=60)
    return r.returncode == 2, r.stderr.strip()[-300:]


def dispersion(**changes):
    return {"dispersions": [with_(UNIFORM, **changes)]}


# Wrong types, out-of-range values, unknown keys, gains of another type, per-joint arrays the schema can bound.
BAD = {
    "scenario": [
    {"robot": {"urdf": "<robot name='r'/>", "links": [{"length": 1}]}},
    {"robot": {"urdf_file": "r.urdf", "base": {"mass": 1}}},
    {"robot": {"urdf": 5}},
    {"actuators": {"torque_limit": "max"}},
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
],
    "campaign": [
        {"samples": 0}, {"samples": 2.5}, {"samples": "many"}, {"seed": -1}, {"sampler": "halton"},
        {"controllers": []}, {"controllers": ["lqr"]}, {"controllers": ["aftc", "aftc"]}, {"threads": -1},
        {"controllers": [{"name": "x", "type": "lqr"}]}, {"controllers": [{"name": "x"}]}, {"controllers": [{"type": "ctc"}]},
        {"controllers": [{"name": "x", "type": "ctc", "gains": {"epsilon": 1}}]},
        {"controllers": [{"name": "x", "type": "ctc", "gains": {"kp": -1}}]},
        {"controllers": [{"name": "x", "type": "aftc", "gains": {"b_max": 1}}]},
        {"controllers": [{"name": "x y", "type": "ctc"}]}, {"controllers": [{"name": "", "type": "ctc"}]},
        {"controllers": [{"name": "x", "type": "ctc", "colour": 1}]}, {"controllers": [3]},
        {"controllers": [{"name": "x", "type": "ctc"}, {"name": "x", "type": "ctc"}]},
        {"threads": 2000}, {"noise_seed": "fresh"}, {"stop": {"ci_halfwidth": 0}}, {"stop": {"ci_halfwidth": 0.6}},
        {"stop": {"check_every": 0}}, {"stop": {"every": 3}}, {"robustness_map": {"bins": 0}},
        {"robustness_map": {"bins": 101}}, {"colour": 1}, {"scenario": {"robot": {"base": {"mass": -1}}}},
        {"scenario": {"controller": {"type": "ctc", "gains": {"k1": 1}}}},
        dispersion(distribution="triangular"), {"dispersions": [{"distribution": "uniform", "low": 0, "high": 1}]},
        dispersion(low=None), dispersion(high=None), dispersion(mean=1),
        {"dispersions": [{"path": "/plant/base_mass_scale", "distribution": "normal", "std": 0.1}]},
        {"dispersions": [{"path": "/plant/base_mass_scale", "distribution": "normal", "mean": 1, "std": 0}]},
        {"dispersions": [{"path": "/plant/base_mass_scale", "distribution": "loguniform", "low": 0, "high": 1}]},
        {"dispersions": [{"path": "/plant/base_mass_scale", "distribution": "choice", "values": []}]},
        {"dispersions": [{"path": "/plant/base_mass_scale", "distribution": "choice", "values": [[1]]}]},
        {"dispersions": [{"path": "/plant/base_mass_scale", "distribution": "constant"}]},
        {"dispersions": [{"path": "/plant/base_mass_scale", "distribution": "constant", "value": 1, "low": 0}]},
        {"dispersions": {}}, [], "campaign",
        {"controllers": ["aftc"], "dispersions": [{"path": "/controller/type", "distribution": "constant", "value": "ctc"}]},
        dispersion(path=""), {"scenario": {}, "scenario_file": "s.json"},
    ],
    "tune": [
        with_(TUNE, campaign={"samples": 3}), with_(TUNE, campaign={"controllers": ["aftc"]}),
        with_(TUNE, campaign={"stop": None}), with_(TUNE, campaign={"robustness_map": None}),
        with_(TUNE, campaign={"sampler": "halton"}), with_(TUNE, parameters=[]),
        with_(TUNE, parameters=[{"name": "k1", "low": 1}]), with_(TUNE, parameters=[{"name": "k1", "low": 1, "high": 2, "step": 1}]),
        with_(TUNE, parameters=[{"name": "kp", "low": 1, "high": 2}]),
        with_(TUNE, campaign={"scenario": {"controller": {"type": "ctc"}}}),
        with_(TUNE, parameters=[{"name": "k1", "low": 1, "high": 2, "scale": "exp"}]),
        with_(TUNE, controller="lqr"), with_(TUNE, objective={"aggregate": "mean"}),
        with_(TUNE, objective={"metric": "max_error_after_settle", "aggregate": "median"}),
        with_(TUNE, objective={"metric": "max_error_after_settle", "aggregate": "quantile"}),
        with_(TUNE, objective={"metric": "max_error_after_settle", "aggregate": "cvar", "alpha": 1}),
        with_(TUNE, objective={"metric": "max_error_after_settle", "aggregate": "mean", "alpha": 0.5}),
        with_(TUNE, objective={"metric": "max_error_after_settle", "alpha": 0.5}),
        with_(TUNE, constraints=[{"metric": "max_error_after_settle"}]),
        with_(TUNE, constraints=[{"metric": "max_error_after_settle", "max": 1, "min": 0}]),
        with_(TUNE, constraints=[{"metric": "max_error_after_settle", "max": 1, "margin": -1}]),
        with_(TUNE, train_samples=0), with_(TUNE, validation_samples=-1), with_(TUNE, validation_seed="x"),
        with_(TUNE, algorithm="LN_NOPE"), with_(TUNE, max_evaluations=-1), with_(TUNE, max_seconds=-1),
        with_(TUNE, xtol_abs=1), with_(TUNE, ftol_rel=-0.1), with_(TUNE, gradient_step=0), with_(TUNE, algorithm_seed=-1),
        with_(TUNE, local_algorithm=3), with_(TUNE, robust={"rounds": -1}), with_(TUNE, robust={"rounds": 101}),
        with_(TUNE, robust={"add_worst": 0}), with_(TUNE, robust={"stop_below": "low"}), with_(TUNE, robust={"when": 1}),
        with_(TUNE, robust={"falsify": {"box": [], "algorithm": "GN_DIRECT_L"}}),
        with_(TUNE, robust={"falsify": {"box": BOX, "max_evaluations": -5}}),
        with_(TUNE, robust={"falsify": {"box": [{"path": "/plant/base_mass_scale", "low": 0.9}]}}),
        with_(TUNE, colour=1), {k: v for k, v in TUNE.items() if k != "campaign"}, [],
        {k: v for k, v in TUNE.items() if k != "parameters"},
        with_(TUNE, parameters=[{"name": "k1", "low": 0, "high": 2, "scale": "log"}]),
        with_(TUNE, algorithm="G_MLSL_LDS", local_algorithm="GN_DIRECT"),
        with_(TUNE, campaign={"dispersions": [UNIFORM]}, robust={"falsify": {"algorithm": "LN_BOBYQA"}}),
        with_(TUNE, campaign={"scenario": {}, "scenario_file": "s.json"}),
    ],
    "falsify": [
        {}, {"box": []}, {"box": [{"path": "/plant/base_mass_scale", "low": 0.9}]},
        {"box": [{"low": 0.9, "high": 1.1}]}, {"box": [dict(BOX[0], scale="exp")]},
        {"box": [dict(BOX[0], step=1)]}, {"box": BOX, "controller": "lqr"}, {"box": BOX, "threads": -1},
        {"box": BOX, "random_seed": -1}, {"box": BOX, "divergence_penalty": "big"}, {"box": BOX, "algorithm": "GN_NOPE"},
        {"box": BOX, "max_evaluations": 2e9}, {"box": BOX, "colour": 1},
        {"box": BOX, "scenario": {"simulation": {"dt": 0}}}, [],
        {"box": BOX, "algorithm": "LN_BOBYQA"}, {"box": [dict(BOX[0], low=0, scale="log")]},
        {"box": [dict(BOX[0], path="/controller/type")]}, {"box": BOX, "scenario": {}, "scenario_file": "s.json"},
    ],
    "compare": [
        with_(MINIMAL["compare"], contenders=MINIMAL["compare"]["contenders"][:1]),
        with_(MINIMAL["compare"], contenders=[{"controller": "aftc"}, MINIMAL["compare"]["contenders"][1]]),
        with_(MINIMAL["compare"], contenders=[{"parameters": TUNE["parameters"]}, MINIMAL["compare"]["contenders"][1]]),
        with_(MINIMAL["compare"], contenders=[dict(MINIMAL["compare"]["contenders"][0], colour=1), MINIMAL["compare"]["contenders"][1]]),
        with_(MINIMAL["compare"], contenders=[{"controller": "aftc", "parameters": [{"name": "sigma1", "low": 1, "high": 2}]},
                                              MINIMAL["compare"]["contenders"][1]]),
        with_(MINIMAL["compare"], controller="aftc"), with_(MINIMAL["compare"], parameters=TUNE["parameters"]),
        with_(MINIMAL["compare"], train_samples=0), with_(MINIMAL["compare"], campaign={"samples": 3}),
        {k: v for k, v in MINIMAL["compare"].items() if k != "objective"}, [],
    ],
}
for kind, corpus in BAD.items():
    for k, doc in enumerate(corpus):
        rejected, message = parser_rejects(doc, kind, f"bad-{kind}{k}")
        check(rejected, f"the parser rejects the {kind} {json.dumps(doc)}", message)
        check(bool(errors(doc, kind)), f"the {kind} schema rejects {json.dumps(doc)} (the parser says: {message})")

# What a schema cannot say (docs/scenario.md, "Schema"): accepted by it, rejected by the parser.
CROSS = {
    "scenario": [
    {"robot": {"urdf": "<robot name='r'><link name='base'/></robot>"}},
    {"actuators": {"torque_limit": "urdf"}},
    {"simulation": {"duration": 1.0005, "dt": 0.001}},
    {"simulation": {"control_period": 0.0015, "dt": 0.001}},
    {"faults": [{"actuator": 5}]},
    {"reference": {"amplitude": [1]}},
    {"robot": {"links": [{"length": 1, "com": 2}]}},
    {"evaluation": {"settle_time": 30}},
],
    "campaign": [
        dispersion(path="/robot/nope"), dispersion(high=0.5), dispersion(low=-1),
        {"dispersions": [UNIFORM, UNIFORM]}, {"robustness_map": {"x": "/plant/base_mass_scale", "y": "/plant/base_inertia_scale"}},
        # names are unique across the forms; a registered name only for its own type; a gain draw needs its plain name
        {"controllers": ["ctc", {"name": "ctc", "type": "ctc", "gains": {"kp": 2}}]},
        {"controllers": [{"name": "x", "type": "ctc"}, {"name": "x", "type": "pd"}]},
        {"controllers": [{"name": "pd", "type": "ctc"}]},
        {"controllers": [{"name": "x", "type": "aftc"}],
         "dispersions": [{"path": "/controller/gains/k1", "distribution": "uniform", "low": 0.1, "high": 0.2}]},
    ],
    "tune": [
        with_(TUNE, parameters=[{"name": "k1", "low": 2, "high": 1}]), with_(TUNE, parameters=[TUNE["parameters"][0]] * 2),
        with_(TUNE, objective={"metric": "no_such_metric"}), with_(TUNE, validation_seed=1),
        with_(TUNE, robust={}),  # no dispersion for the default box
    ],
    "falsify": [
        {"box": [dict(BOX[0], path="/robot/nope")]}, {"box": [dict(BOX[0], high=0.5)]}, {"box": BOX * 2},
        {"box": [dict(BOX[0], low=-1)]}, {"box": BOX, "metric": "no_such_metric"},
    ],
    "compare": [
        with_(MINIMAL["compare"], contenders=[MINIMAL["compare"]["contenders"][0]] * 2),
    ],
}
for kind, corpus in CROSS.items():
    for k, doc in enumerate(corpus):
        rejected, message = parser_rejects(doc, kind, f"cross-{kind}{k}")
        check(rejected, f"the parser rejects the {kind} {json.dumps(doc)}", message)
        check(not errors(doc, kind), f"the {kind} schema cannot express {json.dumps(doc)}", str(errors(doc, kind)))

# A per-joint default is every joint's (an editor inserting it makes no 2-link-only document).
lms = validators["scenario"].schema["properties"]["plant"]["properties"]["link_mass_scale"]
check("default" not in lms and lms["items"]["default"] == 1, "per-joint defaults are per entry", json.dumps(lms))

# A plugin's controller: its own branch, its gains checked.
if plugin:
    v = schema("scenario", "--plugin", plugin)
    names = v.schema["properties"]["controller"]["properties"]["type"]["enum"]
    check("plugin_ctc" in names, "the plugin's controller is in the type enum", str(names))
    check(not list(v.iter_errors({"controller": {"type": "plugin_ctc"}})), "a plugin scenario validates")
    check(bool(list(v.iter_errors({"controller": {"type": "plugin_ctc", "gains": {"k1": 1}}}))),
          "the plugin's branch refuses another type's gains")
    t = schema("tune", "--plugin", plugin)
    doc = with_(TUNE, controller="plugin_pid", parameters=[{"name": "ki", "low": 0, "high": 1}])
    check(not errors(doc, v=t), "a tune spec of a plugin's gain validates", str(errors(doc, v=t)))
    check(bool(errors(with_(doc, controller="plugin_ctc"), v=t)), "a plugin's tune branch refuses another type's gain")
    check(bool(errors(doc, "tune")), "without the plugin the tune schema refuses its name")

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
