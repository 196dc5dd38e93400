#!/usr/bin/env python3
"""Pareto tuning against its baselines at the same budget (docs/optimizer.md,
"Pareto front: ... the baselines").

On a Pareto tune spec (default examples/tune/aftc_pareto.json: p95 tracking
error against mean control energy under the torque constraint) it runs, with
the ftclab CLI and no validation (training simulations only, so the budgets
are comparable):

  * nsga2, moead and random: the spec with "algorithm" changed (random draws
    every generation `population` uniform points of the gains' search cube,
    the same evaluator; the same seed gives all three the same initial
    population and so the same derived reference point);
  * a sweep: today's single-objective tuning (LN_COBYLA) of the first
    objective with the second as one more constraint, `<= level`, for
    --levels levels spaced in log over the energy range of the NSGA-II
    front (which favours the sweep: it is told where the front lies), each
    with budget / levels evaluations: the same total simulations.

For every run it computes from history.csv the hypervolume of every feasible
evaluation so far (an archive: what a user could pick from) against the
number of evaluations, all w.r.t. the NSGA-II run's reference point, and
prints a Markdown table, then writes OUT/comparison.json.

  bench/pareto_comparison.py --ftclab build/ftclab --out /tmp/pareto-bench [--threads 2]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time


def hypervolume_2d(points, ref):
    """Area dominated by `points` (minimised) inside the box below `ref`: the staircase of the running minimum."""
    inside = sorted((p for p in points if p[0] < ref[0] and p[1] < ref[1]), key=lambda p: (p[0], p[1]))
    stairs, best_y = [], ref[1]
    for x, y in inside:
        if y < best_y:
            stairs.append((x, y))
            best_y = y
    area = 0.0
    for i, (x, y) in enumerate(stairs):
        right = stairs[i + 1][0] if i + 1 < len(stairs) else ref[0]
        area += (right - x) * (ref[1] - y)
    return area


def non_dominated(points):
    out = []
    for i, p in enumerate(points):
        if not any((q[0] <= p[0] and q[1] <= p[1] and q != p) or (j < i and q == p) for j, q in enumerate(points)):
            out.append(p)
    return out


def run(cmd, log):
    start = time.time()
    cpu0 = os.times()
    with open(log, "w") as f:
        code = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    cpu1 = os.times()
    if code != 0:
        sys.exit(f"{' '.join(cmd)} exited {code}; see {log}")
    return time.time() - start, (cpu1.children_user - cpu0.children_user) + (cpu1.children_system - cpu0.children_system)


def history(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def archive_curve(points, ref, marks):
    """points: [(objective0, objective1, feasible)] in evaluation order; hypervolume of the feasible ones so far at each mark."""
    out = []
    for m in marks:
        feasible = [(a, b) for a, b, ok in points[:m] if ok and math.isfinite(a) and math.isfinite(b)]
        out.append(hypervolume_2d(feasible, ref))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ftclab", required=True)
    ap.add_argument("--spec", default=os.path.join(os.path.dirname(__file__), "..", "examples", "tune", "aftc_pareto.json"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--levels", type=int, default=6)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    with open(args.spec) as f:
        spec = json.load(f)
    spec.pop("$schema", None)
    spec["validation_samples"] = 0
    objectives = spec["objectives"]
    if len(objectives) != 2:
        sys.exit("the comparison is written for two objectives")
    o0, o1 = (f"objective{k}_{o['metric']}" for k, o in enumerate(objectives))
    budget = spec["population"] * (spec["generations"] + 1)
    marks = sorted({spec["population"] * (g + 1) for g in range(0, spec["generations"] + 1, 3)} | {budget})
    runs = {}

    for algorithm in ("nsga2", "moead", "random"):
        s = dict(spec, algorithm=algorithm)
        path = os.path.join(args.out, f"{algorithm}.json")
        with open(path, "w") as f:
            json.dump(s, f)
        out = os.path.join(args.out, algorithm)
        wall, cpu = run([args.ftclab, "tune", path, "--out", out, "--threads", str(args.threads), "--quiet"], out + ".log")
        with open(os.path.join(out, "result.json")) as f:
            result = json.load(f)
        rows = history(os.path.join(out, "history.csv"))
        runs[algorithm] = {
            "points": [(number(r[o0]), number(r[o1]), r["feasible"] == "true") for r in rows],
            "population_hypervolume": {g["evaluations"]: g["hypervolume"] for g in result["hypervolume"]["per_generation"]},
            "front": len(result["pareto"]), "simulations": result["simulations"], "wall_s": wall, "cpu_s": cpu,
            "reference_point": result["hypervolume"]["reference_point"],
        }
        print(f"{algorithm}: {result['evaluations']} evaluations, {result['simulations']} simulations, {wall:.0f} s wall, "
              f"{cpu:.0f} s CPU", file=sys.stderr)
    ref = runs["nsga2"]["reference_point"]

    # The sweep: objective 0 minimised with objective 1 <= level, at budget / levels evaluations each.
    nsga2_front = non_dominated([(a, b) for a, b, ok in runs["nsga2"]["points"] if ok])
    lo, hi = min(p[1] for p in nsga2_front), max(p[1] for p in nsga2_front)
    levels = [lo * (hi / lo) ** (k / (args.levels - 1)) for k in range(args.levels)] if args.levels > 1 else [hi]
    per_level = budget // args.levels
    sweep_points, sweep_sims, sweep_wall, sweep_cpu = [], 0, 0.0, 0.0
    torque = list(spec.get("constraints", []))
    for k, level in enumerate(levels):
        s = {key: value for key, value in spec.items() if key not in ("objectives", "algorithm", "population", "generations", "seed", "reference_point")}
        s["objective"] = objectives[0]
        extra = {key: objectives[1][key] for key in objectives[1]}
        extra["max"] = level
        s["constraints"] = torque + [extra]
        s["algorithm"] = "LN_COBYLA"
        s["max_evaluations"] = per_level
        path = os.path.join(args.out, f"sweep{k}.json")
        with open(path, "w") as f:
            json.dump(s, f)
        out = os.path.join(args.out, f"sweep{k}")
        wall, cpu = run([args.ftclab, "tune", path, "--out", out, "--threads", str(args.threads), "--quiet"], out + ".log")
        sweep_wall += wall
        sweep_cpu += cpu
        with open(os.path.join(out, "result.json")) as f:
            result = json.load(f)
        sweep_sims += result["simulations"]
        energy = f"constraint{len(torque)}_{objectives[1]['metric']}"
        for r in history(os.path.join(out, "history.csv")):
            # Feasible for the front: the spec's own constraints (not the sweep's level).
            ok = all(number(r[f"constraint{j}_{c['metric']}"]) <= c["max"] if "max" in c else
                     number(r[f"constraint{j}_{c['metric']}"]) >= c["min"] for j, c in enumerate(torque))
            sweep_points.append((number(r["objective"]), number(r[energy]), ok))
        print(f"sweep level {k} ({level:.6g}): {result['evaluations']} evaluations", file=sys.stderr)
    runs["sweep"] = {"points": sweep_points, "simulations": sweep_sims, "wall_s": sweep_wall, "cpu_s": sweep_cpu,
                     "levels": levels, "population_hypervolume": {}}
    runs["sweep"]["front"] = len(non_dominated([(a, b) for a, b, ok in sweep_points if ok]))

    table = {"reference_point": ref, "marks": marks, "budget": budget, "runs": {}}
    print(f"\nArchive hypervolume (every feasible evaluation so far) w.r.t. ({ref[0]:.4g}, {ref[1]:.4g}):\n")
    print("| evaluations | " + " | ".join(str(m) for m in marks) + " | archive front | simulations | wall |")
    print("|---|" + "---|" * (len(marks) + 3))
    for name in ("nsga2", "moead", "random", "sweep"):
        r = runs[name]
        curve = archive_curve(r["points"], ref, marks)
        archive = non_dominated([(a, b) for a, b, ok in r["points"] if ok])
        table["runs"][name] = {"archive_hypervolume": curve, "archive_front": len(archive), "front": r["front"],
                               "simulations": r["simulations"], "wall_s": r["wall_s"], "cpu_s": r["cpu_s"],
                               "evaluations": len(r["points"]),
                               "population_hypervolume": r["population_hypervolume"]}
        if name == "sweep":
            table["runs"][name]["levels"] = r["levels"]
        print(f"| {name} | " + " | ".join(f"{v:.1f}" for v in curve) + f" | {len(archive)} | {r['simulations']} | {r['wall_s']:.0f} s |")
    print("\nPopulation hypervolume (result.json, per generation):\n")
    for name in ("nsga2", "moead", "random"):
        ph = runs[name]["population_hypervolume"]
        print(f"  {name}: " + ", ".join(f"{m}: {ph.get(m, float('nan')):.1f}" for m in marks))
    with open(os.path.join(args.out, "comparison.json"), "w") as f:
        json.dump(table, f, indent=2)


if __name__ == "__main__":
    main()
