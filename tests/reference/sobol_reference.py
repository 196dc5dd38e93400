#!/usr/bin/env python3
"""OpenTURNS recomputes ftclab's Sobol' indices from ftclab's own design.

Reads the JSON that sobol_test's SobolReferenceExport writes (per case: the
rows of A and B, f(A), f(B), f(A_B^(i)) and ftclab's indices), stacks it in
OpenTURNS' layout [A; B; E_1 .. E_d] (OpenTURNS' E_i is A with column i from
B, ftclab's A_B^(i); the script checks that on SobolIndicesExperiment) and
runs JansenSensitivityAlgorithm, MauntzKucherenkoSensitivityAlgorithm and
SaltelliSensitivityAlgorithm on it.

The estimators share their sums but not their normalisations, so each check
compares the sum both sides compute, to 1e-10 relative (OpenTURNS 1.20, as in
its source):
  total (Jansen 1999): sum_k (f(A)_k - f(A_B^i)_k)^2. ftclab divides by
    2 N V, V the variance over A and B (2N - 1); OpenTURNS' Jansen by
    (2N - 1) var(f(A)) (N - 1).
  first (Saltelli 2010 = OpenTURNS' Mauntz-Kucherenko):
    sum_k (f(B)_k - c)(f(A_B^i)_k - f(A)_k). ftclab centres on the mean over
    A and B and divides by N V; OpenTURNS centres on the mean of all N(d+2)
    values and divides by (N - 1) var(f(A)); the two sums differ by the
    centres' difference times sum_k (f(A_B^i)_k - f(A)_k), which is added.
OpenTURNS' Saltelli algorithm is Saltelli 2002's estimator (and its Jansen
first order is Jansen's), different estimators of the same index: reported,
and checked to agree with ftclab's within 0.1 at N = 1000.
"""
import json
import sys

import numpy as np
import openturns as ot


def layout_matches_ftclab():
    exp = ot.SobolIndicesExperiment(ot.ComposedDistribution([ot.Uniform(0, 1)] * 3), 5)
    x = np.array(exp.generate())
    a, b = x[0:5], x[5:10]
    for i in range(3):
        e = x[(2 + i) * 5:(3 + i) * 5]
        want = a.copy()
        want[:, i] = b[:, i]
        if not np.array_equal(e, want):
            return False
    return True


def rel(x, y):
    return abs(x - y) / max(abs(x), abs(y), 1e-300)


def main(path):
    failures = []
    if not layout_matches_ftclab():
        failures.append("OpenTURNS' E_i is not A with column i from B: the layout assumption is wrong")
    cases = json.load(open(path))
    print(f"OpenTURNS {ot.__version__}")
    for case in cases:
        a, b = np.array(case["a"]), np.array(case["b"])
        fa, fb, fab = np.array(case["fa"]), np.array(case["fb"]), np.array(case["fab"])
        n, d = a.shape
        x = [a, b]
        for i in range(d):
            e = a.copy()
            e[:, i] = b[:, i]
            x.append(e)
        y = np.concatenate([fa, fb] + list(fab))
        xs, ys = ot.Sample(np.vstack(x)), ot.Sample(y[:, None])
        jansen = ot.JansenSensitivityAlgorithm(xs, ys, n)
        mk = ot.MauntzKucherenkoSensitivityAlgorithm(xs, ys, n)
        saltelli = ot.SaltelliSensitivityAlgorithm(xs, ys, n)
        v_ftclab = case["variance"]
        var_a = np.var(fa, ddof=1)
        centre_ab, centre_all = np.mean(np.concatenate([fa, fb])), np.mean(y)
        worst_total = worst_first = 0.0
        print(f"{case['name']} (N = {n}, d = {d}):")
        print(f"  {'i':>2} {'ftclab S':>10} {'OT MK S':>10} {'OT Saltelli S':>14} {'OT Jansen S':>12}"
              f" {'ftclab ST':>10} {'OT Jansen ST':>13} {'OT Saltelli ST':>15}")
        for i in range(d):
            first, total = case["first"][i], case["total"][i]
            total_sum_ftclab = total * 2 * n * v_ftclab
            total_sum_ot = jansen.getTotalOrderIndices()[i] * (2 * n - 1) * var_a
            worst_total = max(worst_total, rel(total_sum_ftclab, total_sum_ot))
            first_sum_ftclab = first * n * v_ftclab - (centre_all - centre_ab) * np.sum(fab[i] - fa)
            first_sum_ot = mk.getFirstOrderIndices()[i] * (n - 1) * var_a
            worst_first = max(worst_first, rel(first_sum_ftclab, first_sum_ot))
            s_saltelli, st_saltelli = saltelli.getFirstOrderIndices()[i], saltelli.getTotalOrderIndices()[i]
            print(f"  {i:>2} {first:10.6f} {mk.getFirstOrderIndices()[i]:10.6f} {s_saltelli:14.6f}"
                  f" {jansen.getFirstOrderIndices()[i]:12.6f} {total:10.6f} {jansen.getTotalOrderIndices()[i]:13.6f}"
                  f" {st_saltelli:15.6f}")
            if abs(first - s_saltelli) > 0.1 or abs(total - st_saltelli) > 0.1:
                failures.append(f"{case['name']} index {i}: ftclab ({first:.4f}, {total:.4f}) and OpenTURNS' "
                                f"Saltelli 2002 ({s_saltelli:.4f}, {st_saltelli:.4f}) differ by more than 0.1")
        print(f"  max relative difference of the shared sums: total (Jansen) {worst_total:.2e}, "
              f"first (Saltelli 2010 / Mauntz-Kucherenko) {worst_first:.2e}")
        if worst_total > 1e-10:
            failures.append(f"{case['name']}: Jansen's total sums differ by {worst_total:.2e} (relative)")
        if worst_first > 1e-10:
            failures.append(f"{case['name']}: the first-order sums differ by {worst_first:.2e} (relative)")
    for f in failures:
        print("FAIL " + f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
