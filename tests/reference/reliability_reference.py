#!/usr/bin/env python3
"""ftclab's subset simulation against OpenTURNS' SubsetSampling.

Reads the export of reliability_test (ReliabilityReferenceExport: 100 seeds of
ftclab's subset estimate per analytic case, N = 1000 per level, p0 = 0.1),
runs OpenTURNS' SubsetSampling on the same limit state (the same N and p0,
100 seeds) and checks, per case, that the two methods' mean estimates agree
within their combined standard error (3.5 sigma), and that each mean is within
3.5 of its own standard errors of the analytic truth. It prints both methods'
mean, spread, mean reported cov and interval coverage of the truth (ftclab's
ci95; OpenTURNS' getConfidenceLength(0.95), a normal interval).
"""
import json
import math
import sys

import openturns as ot

FUNCTIONS = {
    "linear2": (["x0", "x1"], "(x0+x1)/sqrt(2)"),
    "linear20": ([f"x{i}" for i in range(20)], "(" + "+".join(f"x{i}" for i in range(20)) + ")/sqrt(20)"),
    "parabolic2": (["x0", "x1"], "x1-0.25*x0^2"),
}


def stats(ps):
    n = len(ps)
    mean = sum(ps) / n
    sd = math.sqrt(sum((p - mean) ** 2 for p in ps) / (n - 1))
    return mean, sd, sd / math.sqrt(n)


def openturns_runs(names, formula, threshold, repetitions):
    f = ot.SymbolicFunction(names, [formula])
    y = ot.CompositeRandomVector(f, ot.RandomVector(ot.Normal(len(names))))
    event = ot.ThresholdEvent(y, ot.Greater(), threshold)
    out = []
    for seed in range(1, repetitions + 1):
        ot.RandomGenerator.SetSeed(seed)
        algo = ot.SubsetSampling(event)
        algo.setMaximumOuterSampling(1000)
        algo.setBlockSize(1)
        algo.setConditionalProbability(0.1)
        algo.run()
        r = algo.getResult()
        p = r.getProbabilityEstimate()
        half = 0.5 * r.getConfidenceLength(0.95)
        out.append({"p": p, "cov": r.getCoefficientOfVariation(), "ci95": [p - half, p + half]})
    return out


def main(path):
    export = json.load(open(path))
    failures = 0
    for key, case in export.items():
        names, formula = FUNCTIONS[key]
        truth = case["truth"]
        ours = case["runs"]
        theirs = openturns_runs(names, formula, case["threshold"], len(ours))
        line = [key, f"truth {truth:.4e}"]
        means = {}
        for who, runs in (("ftclab", ours), ("openturns", theirs)):
            mean, sd, se = stats([r["p"] for r in runs])
            cover = sum(1 for r in runs if r["ci95"][0] <= truth <= r["ci95"][1]) / len(runs)
            mcov = sum(r["cov"] for r in runs) / len(runs)
            means[who] = (mean, se)
            line.append(f"{who}: mean {mean:.4e} spread {sd / mean:.3f} cov {mcov:.3f} coverage {cover:.2f}")
            if abs(mean - truth) > 3.5 * se:
                print(f"FAIL: {key}: {who}'s mean {mean:.4e} is {abs(mean - truth) / se:.1f} standard errors from the truth")
                failures += 1
        (a, sa), (b, sb) = means["ftclab"], means["openturns"]
        if abs(a - b) > 3.5 * math.hypot(sa, sb):
            print(f"FAIL: {key}: ftclab {a:.4e} and OpenTURNS {b:.4e} differ by more than 3.5 combined standard errors")
            failures += 1
        print("  ".join(line))
    print(f"{len(export)} cases, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
