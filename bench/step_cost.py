#!/usr/bin/env python3
"""Measures what one simulation step costs, in microseconds of user CPU time,
for the robots, laws and fault counts of the service's work model
(server/step_cost.cpp; the table in docs/server.md, "Cost of work").

    python3 bench/step_cost.py build/cli/ftclab planar:20:aftc:0 spatial:7:aftc:1000 ...

Each case is KIND:LINKS:LAW:FAULTS (KIND planar or spatial: a URDF chain
whose joint axes turn z, y, x). A step's cost is the difference of the user
time of `ftclab simulate` over 20,200 and 200 steps (dt = 0.1 ms, so that
no chain diverges and every run goes to its end), divided by 20,000; the
best of three. User time, not wall time, so that other work on the machine
changes it little.
"""
import json
import os
import resource
import subprocess
import sys
import tempfile


def chain_urdf(n):
    s = ['<robot name="chain">',
         '<link name="base"><inertial><mass value="100"/>'
         '<inertia ixx="10" iyy="10" izz="10" ixy="0" ixz="0" iyz="0"/></inertial></link>']
    parent = "base"
    for i in range(n):
        s.append(f'<link name="l{i}"><inertial><origin xyz="0.25 0 0"/><mass value="2"/>'
                 '<inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>')
        axis = ["0 0 1", "0 1 0", "1 0 0"][i % 3]
        s.append(f'<joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="l{i}"/>'
                 f'<origin xyz="0.5 0 0"/><axis xyz="{axis}"/>'
                 '<limit lower="-3" upper="3" effort="100" velocity="5"/></joint>')
        parent = f"l{i}"
    s.append("</robot>")
    return "\n".join(s)


def scenario(kind, n, law, faults):
    doc = {"controller": {"type": law},
           "reference": {"amplitude": [0.05] * n},
           "disturbance": {"amplitude": [0.0] * n}}
    if kind == "planar":
        doc["robot"] = {"links": [{"length": 1, "mass": 2, "inertia": 0.2} for _ in range(n)]}
    else:
        doc["robot"] = {"urdf": chain_urdf(n)}
    if faults:
        doc["faults"] = [{"actuator": k % n, "kind": "step", "start": 0.01 + k * 0.002, "effectiveness": 0.5}
                         for k in range(faults)]
    return doc


def user_seconds(ftclab, doc):
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(doc, f)
        path = f.name
    best = float("inf")
    try:
        for _ in range(3):
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
            out = subprocess.run([ftclab, "simulate", path], capture_output=True, text=True)
            if out.returncode != 0:
                sys.exit(out.stderr)
            if json.loads(out.stdout)["metrics"]["diverged"]:
                sys.exit("diverged: the case does not measure a whole run")
            best = min(best, resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - before)
    finally:
        os.unlink(path)
    return best


def micros_per_step(ftclab, doc):
    runs = []
    for duration in (0.02, 2.02):
        d = json.loads(json.dumps(doc))
        d["simulation"] = {"duration": duration, "dt": 0.0001}
        d["evaluation"] = {"settle_time": 0.01}
        runs.append(user_seconds(ftclab, d))
    return (runs[1] - runs[0]) / 20000 * 1e6


def main():
    ftclab, cases = sys.argv[1], sys.argv[2:]
    for case in cases:
        kind, n, law, faults = case.split(":")
        print(f"{case:24s} {micros_per_step(ftclab, scenario(kind, int(n), law, int(faults))):8.2f} us/step", flush=True)


if __name__ == "__main__":
    main()
