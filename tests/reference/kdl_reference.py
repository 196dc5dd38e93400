#!/usr/bin/env python3
"""An independent reference for ftclab's faulted closed loop on URDF robots.

The robot is rebuilt from its URDF by this file's own parser (xml.etree) as an
Orocos KDL chain (Debian python3-pykdl): a free-floating base as six virtual
joints in front (TransX, TransY, TransZ, RotX, RotY, RotZ, i.e. the base pose
Trans(x, y, z) Rx(a) Ry(b) Rz(c); the root body's mass and inertia on the last
virtual segment), then one KDL segment per URDF joint on the path from the
root link to the tip (fixed joints on that path are KDL fixed segments),
fixed side branches folded into their parent's inertia by the code below.
H comes from KDL's ChainDynParam.JntToMass, the bias C(q, q')q' from
JntToCoriolis with zero gravity (space). The closed loop (ftclab's `pd` law on
a sinusoidal reference, actuator faults) is integrated with SciPy's DOP853 at
rtol = atol = 1e-12, restarted at every fault event and comparison time so
that every discontinuity is exact. Nothing here reads ftclab's code: the
semantics are those of docs/model.md (sections 4, 6 "Events" and 9) and
docs/scenario.md.

Why Euler angles for the base: the dynamics of a free-floating robot do not
depend on the base pose, so any regular parametrisation gives the same joint
motion; Rx Ry Rz is regular away from b = +-pi/2 (checked: the run stops with
an error if |b| exceeds 1.4 rad). Zero generalised momentum of the six virtual
coordinates is zero total momentum (the map from virtual rates to the base
twist is invertible there), which is ftclab's initial condition.

Sub-commands (the driver is kdl_reference_test.sh):
  wrap      write a wrapper URDF: a spacecraft bus as root, fixed side branches
  scenario  write an ftclab scenario for a robot and a fault case
  compare   integrate the scenario with KDL and compare with an ftclab trace
  selfcheck check this file's KDL model (folding, frames) against itself
  dump-h    print KDL's H and the reduced inertia at a scenario's initial state
"""

import argparse
import json
import math
import sys
import time
import xml.etree.ElementTree as ET

import numpy as np
import PyKDL as kdl

RTOL = 1e-12
ATOL = 1e-12
ACTUATED = ("revolute", "continuous")


# ---------------------------------------------------------------- URDF ----

def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rpy_matrix(r, p, y):
    """URDF's rpy: roll, pitch, yaw about fixed x, y, z, R = Rz(y) Ry(p) Rx(r)."""
    return rot_z(y) @ rot_y(p) @ rot_x(r)


def axis_angle(axis, q):
    """Rodrigues: rotation by q about the unit axis."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(q) * k + (1 - math.cos(q)) * (k @ k)


def numbers(text, count, default):
    if text is None:
        return list(default)
    vals = [float(v) for v in text.split()]
    if len(vals) != count:
        raise ValueError(f"expected {count} numbers, got {text!r}")
    return vals


def parse_origin(elem):
    """(R, p) of an <origin> child of elem (identity when absent)."""
    o = elem.find("origin") if elem is not None else None
    if o is None:
        return np.eye(3), np.zeros(3)
    xyz = numbers(o.get("xyz"), 3, (0, 0, 0))
    rpy = numbers(o.get("rpy"), 3, (0, 0, 0))
    return rpy_matrix(*rpy), np.array(xyz)


class Body:
    """Mass m, mass centre c and inertia Ic about c, both in the link's axes."""

    def __init__(self, m=0.0, c=None, Ic=None):
        self.m = m
        self.c = np.zeros(3) if c is None else np.asarray(c, float)
        self.Ic = np.zeros((3, 3)) if Ic is None else np.asarray(Ic, float)

    def about_origin(self):
        c = self.c
        return self.Ic + self.m * (c @ c * np.eye(3) - np.outer(c, c))

    def plus(self, other, R, p):
        """This body and `other` rigidly attached at pose (R, p) in this body's frame."""
        c2 = p + R @ other.c
        I2 = R @ other.Ic @ R.T + other.m * (c2 @ c2 * np.eye(3) - np.outer(c2, c2))
        m = self.m + other.m
        Io = self.about_origin() + I2
        c = (self.m * self.c + other.m * c2) / m if m > 0 else np.zeros(3)
        Ic = Io - m * (c @ c * np.eye(3) - np.outer(c, c))
        return Body(m, c, 0.5 * (Ic + Ic.T))


class Urdf:
    def __init__(self, text):
        root = ET.fromstring(text)
        if root.tag != "robot":
            raise ValueError("not a <robot> document")
        self.name = root.get("name", "")
        self.links = {}
        for link in root.findall("link"):
            body = Body()
            inertial = link.find("inertial")
            if inertial is not None:
                R, p = parse_origin(inertial)
                m = float(inertial.find("mass").get("value"))
                i = inertial.find("inertia")
                g = lambda k: float(i.get(k, "0"))
                I = np.array([[g("ixx"), g("ixy"), g("ixz")],
                              [g("ixy"), g("iyy"), g("iyz")],
                              [g("ixz"), g("iyz"), g("izz")]])
                body = Body(m, p, R @ I @ R.T)
            self.links[link.get("name")] = body
        self.joints = []  # document order
        for j in root.findall("joint"):
            R, p = parse_origin(j)
            ax = j.find("axis")
            a = np.array(numbers(ax.get("xyz") if ax is not None else None, 3, (1, 0, 0)))
            self.joints.append(dict(name=j.get("name"), type=j.get("type"),
                                    parent=j.find("parent").get("link"),
                                    child=j.find("child").get("link"),
                                    R=R, p=p, axis=a / np.linalg.norm(a)))
        for j in self.joints:
            if j["type"] not in ACTUATED + ("fixed",):
                raise ValueError(f"joint {j['name']}: type {j['type']} not supported here")
        children = {j["child"] for j in self.joints}
        roots = [l for l in self.links if l not in children]
        if len(roots) != 1:
            raise ValueError(f"expected one root link, got {roots}")
        self.root = roots[0]
        self.by_child = {j["child"]: j for j in self.joints}
        self.kids = {l: [] for l in self.links}
        for j in self.joints:
            self.kids[j["parent"]].append(j)
        # ftclab numbers the actuated joints in document order.
        self.actuated = [j["name"] for j in self.joints if j["type"] in ACTUATED]

    def path_to(self, link):
        """Joints from the root to `link`, root first."""
        out = []
        while link != self.root:
            j = self.by_child[link]
            out.append(j)
            link = j["parent"]
        return out[::-1]

    def folded(self, link, skip):
        """The body of `link` with every fixed subtree below it folded in, except
        the child joints named in `skip` (the chain's own path)."""
        body = self.links[link]
        for j in self.kids[link]:
            if j["name"] in skip:
                continue
            if j["type"] != "fixed":
                raise ValueError(f"joint {j['name']}: an actuated side branch (a tree, not a chain)")
            body = body.plus(self.folded(j["child"], skip), j["R"], j["p"])
        return body

    def chain_path(self):
        """The root-to-tip path holding every actuated joint (the tip is the child
        of the deepest actuated joint); refuses a tree."""
        paths = {n: self.path_to(self.by_child_of_joint(n)) for n in self.actuated}
        deepest = max(paths.values(), key=len)
        names = {j["name"] for j in deepest}
        for n in self.actuated:
            if n not in names:
                raise ValueError(f"joint {n} is not on the path to {deepest[-1]['child']}: a tree")
        return deepest

    def by_child_of_joint(self, name):
        return next(j["child"] for j in self.joints if j["name"] == name)


# ----------------------------------------------------------------- KDL ----

def kdl_frame(R, p):
    return kdl.Frame(kdl.Rotation(*[float(x) for x in R.reshape(-1)]), kdl.Vector(*[float(x) for x in p]))


def kdl_inertia(body):
    I = body.Ic
    return kdl.RigidBodyInertia(float(body.m), kdl.Vector(*[float(x) for x in body.c]),
                                kdl.RotationalInertia(I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]))


class Model:
    """The URDF robot as a KDL chain behind six virtual base joints.

    fold_path_fixed=False (the reference): fixed joints on the root-tip path are
    KDL fixed segments. True: they are folded into the body before them too
    (every segment moves); selfcheck compares the two."""

    def __init__(self, urdf, fold_path_fixed=False):
        self.urdf = urdf
        path = urdf.chain_path()
        skip = {j["name"] for j in path}
        chain = kdl.Chain()
        for t in (kdl.Joint.TransX, kdl.Joint.TransY, kdl.Joint.TransZ, kdl.Joint.RotX, kdl.Joint.RotY):
            chain.addSegment(kdl.Segment(kdl.Joint(t)))
        # One segment per body on the path: [link name, its URDF joint (origin
        # composed with any folded fixed joints before it; None for the root),
        # its body with the fixed side branches folded in, in its own frame].
        segs = [[urdf.root, None, urdf.folded(urdf.root, skip)]]
        R_acc, p_acc = np.eye(3), np.zeros(3)
        for j in path:
            child_body = urdf.folded(j["child"], skip)
            if j["type"] == "fixed" and fold_path_fixed:
                # Fold into the last segment's body at the accumulated pose.
                R_c = R_acc @ j["R"]
                p_c = p_acc + R_acc @ j["p"]
                segs[-1][2] = segs[-1][2].plus(child_body, R_c, p_c)
                R_acc, p_acc = R_c, p_c
                continue
            R_o = R_acc @ j["R"]
            p_o = p_acc + R_acc @ j["p"]
            segs.append([j["child"], dict(j, R=R_o, p=p_o), child_body])
            R_acc, p_acc = np.eye(3), np.zeros(3)
        self.chain_joint_names = []
        for name, j, b in segs:
            if j is None:
                chain.addSegment(kdl.Segment(name, kdl.Joint(kdl.Joint.RotZ), kdl.Frame.Identity(), kdl_inertia(b)))
                continue
            f = kdl_frame(j["R"], j["p"])
            if j["type"] == "fixed":
                joint = kdl.Joint(j["name"], kdl.Joint.Fixed)
            else:
                a = j["R"] @ j["axis"]  # the axis in the parent's frame
                joint = kdl.Joint(j["name"], kdl.Vector(*j["p"]), kdl.Vector(*a), kdl.Joint.RotAxis)
                self.chain_joint_names.append(j["name"])
            chain.addSegment(kdl.Segment(name, joint, f, kdl_inertia(b)))
        self.chain = chain
        self.segs = segs
        self.N = chain.getNrOfJoints()
        self.n = self.N - 6
        assert self.n == len(urdf.actuated)
        # ftclab's joint i (document order) is chain joint 6 + perm[i].
        self.perm = np.array([6 + self.chain_joint_names.index(nm) for nm in urdf.actuated])
        self.dyn = kdl.ChainDynParam(chain, kdl.Vector(0, 0, 0))
        self.fk = kdl.ChainFkSolverPos_recursive(chain)
        self._q = kdl.JntArray(self.N)
        self._v = kdl.JntArray(self.N)
        self._H = kdl.JntSpaceInertiaMatrix(self.N)
        self._c = kdl.JntArray(self.N)

    def _load(self, arr, x):
        for i in range(self.N):
            arr[i] = float(x[i])

    def H(self, q):
        self._load(self._q, q)
        self.dyn.JntToMass(self._q, self._H)
        return np.array([[self._H[i, j] for j in range(self.N)] for i in range(self.N)])

    def bias(self, q, v):
        self._load(self._q, q)
        self._load(self._v, v)
        self.dyn.JntToCoriolis(self._q, self._v, self._c)
        return np.array([self._c[i] for i in range(self.N)])

    def mass_centre(self, q):
        self._load(self._q, q)
        total, mc = 0.0, np.zeros(3)
        for s in range(self.chain.getNrOfSegments()):
            f = kdl.Frame()
            self.fk.JntToCart(self._q, f, s + 1)
            I = self.chain.getSegment(s).getInertia()
            m = I.getMass()
            if m > 0:
                cog = f * I.getCOG()
                mc += m * np.array([cog[0], cog[1], cog[2]])
                total += m
        return mc / total, total

    def reduced_inertia(self, q):
        """M = H_mm - H_mb H_bb^-1 H_bm in ftclab's joint order."""
        H = self.H(q)
        b, m = np.arange(6), self.perm
        return H[np.ix_(m, m)] - H[np.ix_(m, b)] @ np.linalg.solve(H[np.ix_(b, b)], H[np.ix_(b, m)])

    def full_q(self, base, qm):
        q = np.zeros(self.N)
        q[:6] = base
        q[self.perm] = qm
        return q


# ------------------------------------------------------------- scenario ----

class Faults:
    """docs/model.md section 4: per actuator, events sorted by start (stable);
    the last with start <= t is in force. `piece` is a time strictly inside the
    event-free interval being integrated: it picks the event and its branch, and
    the value is continued to the stage time t (so an interval's end uses the
    left limit)."""

    def __init__(self, faults, n, duration):
        self.n = n
        self.events = [[] for _ in range(n)]
        full = []
        for f in faults:
            e = dict(kind=f.get("kind", "step"), start=float(f.get("start", 0)),
                     eff=float(f.get("effectiveness", 1)), bias=float(f.get("bias", 0)),
                     duration=float(f.get("duration", 0)), period=float(f.get("period", 1)),
                     duty=float(f.get("duty", 0.5)))
            full.append(e)
            self.events[int(f.get("actuator", 0))].append(e)
        for ev in self.events:
            ev.sort(key=lambda e: e["start"])  # stable
        times = set()
        for e in full:
            times.add(e["start"])
            if e["kind"] == "ramp":
                times.add(e["start"] + e["duration"])
            if e["kind"] == "intermittent":
                m = 0
                while e["start"] + m * e["period"] < duration:
                    times.add(e["start"] + m * e["period"])
                    if e["duty"] < 1:
                        times.add(e["start"] + m * e["period"] + e["duty"] * e["period"])
                    m += 1
        self.times = sorted(t for t in times if 0 < t < duration)

    def _value(self, ev, k, t, piece):
        e = ev[k]
        if e["kind"] == "step":
            return e["eff"], e["bias"]
        if e["kind"] == "intermittent":
            faulty = math.fmod(piece - e["start"], e["period"]) < e["duty"] * e["period"]
            return (e["eff"], e["bias"]) if faulty else (1.0, 0.0)
        # ramp from the value in force at its start
        r0, b0 = self._value(ev, k - 1, e["start"], e["start"]) if k > 0 else (1.0, 0.0)
        f = 1.0 if piece >= e["start"] + e["duration"] else (t - e["start"]) / e["duration"]
        return r0 + f * (e["eff"] - r0), b0 + f * (e["bias"] - b0)

    def at(self, t, piece):
        rho, bias = np.ones(self.n), np.zeros(self.n)
        for i, ev in enumerate(self.events):
            k = max((k for k, e in enumerate(ev) if e["start"] <= piece), default=None)
            if k is not None:
                rho[i], bias[i] = self._value(ev, k, t, piece)
        return rho, bias


def check_exact_conditions(sc, n):
    """The scenario must ask for exactly what this reference integrates."""
    def zeros(path, v):
        if v is None or any(x != 0 for x in (v if isinstance(v, list) else [v])):
            raise ValueError(f"{path} must be given explicitly as zero, got {v!r}")

    d = sc.get("disturbance", {})
    zeros("/disturbance/amplitude", d.get("amplitude"))
    zeros("/disturbance/noise_std", d.get("noise_std"))
    s = sc.get("sensors", {})
    zeros("/sensors/angle_noise_std", s.get("angle_noise_std"))
    zeros("/sensors/rate_noise_std", s.get("rate_noise_std"))
    zeros("/simulation/control_period", sc.get("simulation", {}).get("control_period"))
    if "torque_limit" not in sc.get("actuators", {}) or sc["actuators"]["torque_limit"] is not None:
        raise ValueError("/actuators/torque_limit must be given explicitly as null")
    p = sc.get("plant", {})
    for k in ("base_mass_scale", "base_inertia_scale"):
        if p.get(k) != 1:
            raise ValueError(f"/plant/{k} must be given explicitly as 1")
    for k in ("link_mass_scale", "link_inertia_scale"):
        if p.get(k) != [1] * n:
            raise ValueError(f"/plant/{k} must be given explicitly as {n} ones")
    if sc.get("controller", {}).get("type") != "pd":
        raise ValueError("/controller/type must be pd")
    if sc.get("initial", {}).get("base_angle") != 0:
        raise ValueError("/initial/base_angle must be given explicitly as 0")


class ClosedLoop:
    def __init__(self, model, sc):
        self.m = model
        n = model.n
        check_exact_conditions(sc, n)
        ref = sc["reference"]
        self.A = np.array(ref["amplitude"], float)
        self.w = np.array(ref["frequency"], float)
        self.ph = np.array(ref["phase"], float)
        self.off = np.array(ref["offset"], float)
        g = sc["controller"]["gains"]
        self.kp = np.array(g["kp"], float)
        self.kd = np.array(g["kd"], float)
        self.duration = float(sc["simulation"]["duration"])
        self.faults = Faults(sc.get("faults", []), n, self.duration)
        ini = sc["initial"]
        self.q0 = np.array(ini["joint_angles"], float)
        self.dq0 = np.array(ini["joint_rates"], float)
        for a in (self.A, self.w, self.ph, self.off, self.kp, self.kd, self.q0, self.dq0):
            assert a.shape == (n,)
        self.evaluations = 0
        self.max_step = np.inf

    def reference(self, t):
        s = self.w * t + self.ph
        return self.off + self.A * np.sin(s), self.A * self.w * np.cos(s)

    def rhs(self, t, y, piece):
        self.evaluations += 1
        N, p = self.m.N, self.m.perm
        q, v = y[:N], y[N:]
        qd, vd = self.reference(t)
        tau = -self.kp * (q[p] - qd) - self.kd * (v[p] - vd)
        rho, bias = self.faults.at(t, piece)
        gen = np.zeros(N)
        gen[p] = rho * tau + bias
        acc = np.linalg.solve(self.m.H(q), gen - self.m.bias(q, v))
        return np.concatenate([v, acc])

    def initial_state(self):
        """Joints as given, base attitude identity, the system's mass centre at the
        world origin, base rates from zero total momentum (KDL's H)."""
        m = self.m
        q = m.full_q(np.zeros(6), self.q0)
        com, _ = m.mass_centre(q)
        q[:3] = -com
        v = m.full_q(np.zeros(6), self.dq0)
        H = m.H(q)
        b = np.arange(6)
        v[:6] = -np.linalg.solve(H[np.ix_(b, b)], H[np.ix_(b, m.perm)] @ self.dq0)
        return np.concatenate([q, v])

    def run(self, checkpoints, row_times):
        """The states at row_times (columns of the result): at an interval's end
        (an event, a checkpoint, the end) the exact end of the integration that
        stopped there, inside an interval DOP853's dense output."""
        bounds = sorted(set([0.0, self.duration] + list(self.faults.times) +
                            [t for t in checkpoints if 0 < t < self.duration]))
        from scipy.integrate import solve_ivp  # only compare needs SciPy
        row_times = np.asarray(row_times)
        Y = np.full((2 * self.m.N, len(row_times)), np.nan)
        y = self.initial_state()
        Y[:, np.abs(row_times) < 1e-12] = y[:, None]
        for a, b in zip(bounds[:-1], bounds[1:]):
            piece = 0.5 * (a + b)
            sol = solve_ivp(lambda t, x: self.rhs(t, x, piece), (a, b), y, method="DOP853",
                            rtol=RTOL, atol=ATOL, dense_output=True, max_step=self.max_step)
            if not sol.success:
                raise RuntimeError(f"DOP853 failed on [{a}, {b}]: {sol.message}")
            y = sol.y[:, -1].copy()
            inside = (row_times > a + 1e-12) & (row_times < b - 1e-12)
            if inside.any():
                Y[:, inside] = sol.sol(row_times[inside])
            Y[:, np.abs(row_times - b) < 1e-12] = y[:, None]
            if abs(y[4]) > 1.4:
                raise RuntimeError(f"base Euler angle b = {y[4]} near the parametrisation's singularity")
        assert not np.isnan(Y).any()
        return Y, bounds


# ------------------------------------------------------------ commands ----

def read_trace(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {h: data[:, i] for i, h in enumerate(header)}


def base_quaternions(a, b, c):
    """(w, x, y, z) rows of Rx(a) Ry(b) Rz(c), for arrays of angles."""
    ca, sa, cb, sb, cc, sc = (np.cos(a / 2), np.sin(a / 2), np.cos(b / 2), np.sin(b / 2),
                              np.cos(c / 2), np.sin(c / 2))
    # (ca + sa i)(cb + sb j) = ca cb + sa cb i + ca sb j + sa sb k, then times (cc + sc k)
    w, x, y, z = ca * cb, sa * cb, ca * sb, sa * sb
    return np.array([w * cc - z * sc, x * cc + y * sc, y * cc - x * sc, z * cc + w * sc])


def attitude_differences(Q1, Q2):
    """The angles of the rotations between unit quaternions (columns) [rad]:
    2 atan2(|vec(Q1* Q2)|, |w|)."""
    w1, x1, y1, z1 = Q1
    w2, x2, y2, z2 = Q2
    w = w1 * w2 + x1 * x2 + y1 * y2 + z1 * z2
    vx = w1 * x2 - x1 * w2 - y1 * z2 + z1 * y2
    vy = w1 * y2 + x1 * z2 - y1 * w2 - z1 * x2
    vz = w1 * z2 - x1 * y2 + y1 * x2 - z1 * w2
    return 2 * np.arctan2(np.sqrt(vx * vx + vy * vy + vz * vz), np.abs(w))


def cmd_compare(args):
    t_start = time.time()
    sc = json.load(open(args.scenario))
    urdf = Urdf(open(args.urdf).read())
    model = Model(urdf)
    loop = ClosedLoop(model, sc)
    loop.max_step = args.max_step
    tr = read_trace(args.trace)
    n, N, p = model.n, model.N, model.perm
    t_rows = tr["t"]
    checkpoints = [float(x) for x in args.times.split(",")]
    rows_at = []
    for t in checkpoints:
        k = np.nonzero(np.abs(t_rows - t) < 1e-12)[0]
        if len(k) != 1:
            raise SystemExit(f"{args.label}: no trace row at t = {t}")
        rows_at.append(int(k[0]))
    Y, bounds = loop.run(checkpoints, t_rows)

    # Differences at every row: joints (n x rows), base attitude and position (rows).
    eq = np.abs(Y[p] - np.array([tr[f"q{i + 1}"] for i in range(n)]))
    ev = np.abs(Y[N + p] - np.array([tr[f"dq{i + 1}"] for i in range(n)]))
    ea = attitude_differences(base_quaternions(Y[3], Y[4], Y[5]),
                              np.array([tr[c] for c in ("base_qw", "base_qx", "base_qy", "base_qz")]))
    ep = np.abs(Y[:3] - np.array([tr[c] for c in ("base_x", "base_y", "base_z")])).max(axis=0)

    failures = []
    print(f"{args.label}: {n} joints, {len(bounds) - 1} restarted intervals, "
          f"{loop.evaluations} right-hand side evaluations")
    print(f"  {'t':>9} {'max|d angle|':>13} {'(joint)':>7} {'max|d rate|':>12} {'(joint)':>7} "
          f"{'base att.':>10} {'base pos.':>10}")
    for t, k in zip(checkpoints, rows_at):
        jq, jv = int(np.argmax(eq[:, k])), int(np.argmax(ev[:, k]))
        print(f"  {t:9.5f} {eq[jq, k]:13.3e} {'q' + str(jq + 1):>7} {ev[jv, k]:12.3e} {'dq' + str(jv + 1):>7} "
              f"{ea[k]:10.3e} {ep[k]:10.3e}")

    def where(e):
        j, k = np.unravel_index(np.argmax(e), e.shape)
        return e[j, k], int(j), int(k)

    (mq, jq, kq), (mv, jv, kv) = where(eq), where(ev)
    ka, kp = int(np.argmax(ea)), int(np.argmax(ep))
    print(f"  all {len(t_rows)} rows: angle {mq:.3e} (q{jq + 1}, t = {t_rows[kq]:.5f}), rate {mv:.3e} "
          f"(dq{jv + 1}, t = {t_rows[kv]:.5f}), attitude {ea[ka]:.3e} (t = {t_rows[ka]:.5f}), "
          f"position {ep[kp]:.3e} (t = {t_rows[kp]:.5f})")
    # Rows over a tolerance: the earliest three of each quantity by robot, time
    # and joint, then the count and the worst.
    for what, e, tol, sym in (("joint angle", eq, args.tol_q, "q"), ("joint rate", ev, args.tol_dq, "dq"),
                              ("base attitude", ea[None, :], args.tol_att, ""),
                              ("base position", ep[None, :], args.tol_pos, "")):
        over = list(zip(*np.nonzero(e.T > tol)))  # (row, joint), earliest first
        for k, j in over[:3]:
            name = f" {sym}{j + 1} ({urdf.actuated[j]})" if sym else ""
            failures.append(f"{args.label}: {what}{name} at t = {t_rows[k]:.5f}: "
                            f"|KDL - ftclab| = {e[j, k]:.3e} > {tol:.1e}")
        if len(over) > 3:
            failures.append(f"{args.label}: {what}: {len(over)} (row, joint) pairs over {tol:.1e} in all, "
                            f"the worst {e.max():.3e}")
    # The reference's own invariant: total momentum stays zero (KDL's H).
    y = Y[:, -1]
    H = model.H(y[:N])
    p_end = np.abs((H @ y[N:])[:6]).max()
    scale = np.abs(H).max() * (np.abs(y[N:]).max() + 1)
    print(f"  motion: joints up to {np.abs(Y[p]).max():.2f} rad, base turned up to "
          f"{attitude_differences(base_quaternions(Y[3], Y[4], Y[5]), np.array([[1.0], [0], [0], [0]])).max():.3f} rad, "
          f"moved up to {np.abs(Y[:3] - Y[:3, :1]).max():.4f} m")
    print(f"  KDL self-check: |momentum of the virtual coordinates| at the end {p_end:.2e} "
          f"(scale {scale:.1e}); {time.time() - t_start:.1f} s")
    if p_end > 1e-8 * scale:
        failures.append(f"{args.label}: the KDL reference lost momentum: {p_end:.3e}")
    if args.summary:
        with open(args.summary, "a") as f:
            f.write(json.dumps(dict(label=args.label, rows=dict(q=mq, dq=mv, att=float(ea[ka]),
                                                                pos=float(ep[kp])))) + "\n")
    for msg in failures:
        print("FAIL " + msg, file=sys.stderr)
    return 1 if failures else 0


def cmd_scenario(args):
    """A scenario for robot URDF, case `step` (one step with a bias, on the grid)
    or `mixed` (a step, an intermittent and a ramp fault, all off the grid)."""
    urdf = Urdf(open(args.urdf).read())
    model = Model(urdf)
    n = model.n
    i = np.arange(n)
    A = np.round(0.25 - 0.02 * i, 6)
    w = np.round(1.5 + 0.4 * i, 6)
    ph = np.round(0.7 * i, 6)
    off = np.round(np.where(i % 2 == 0, 0.3, -0.4), 6)
    q0 = np.round(off + A * np.sin(ph) + 0.05 * np.where(i % 2 == 0, 1, -1), 6)
    dq0 = np.round(0.4 * np.cos(1.3 * i + 0.2), 6)
    # Gains from the joint's effective inertia at q0, m_k = 1 / (M^-1)_kk (the
    # inertia it drives with the other joints free): kp = om^2 m_k, kd =
    # 2 zeta om m_k (om = 20 rad/s, zeta = 0.7), so that the closed loop's
    # fastest mode stays moderate (a stiff loop would only cost DOP853 steps).
    Minv = np.linalg.inv(model.reduced_inertia(model.full_q(np.zeros(6), q0)))
    om, zeta = 20.0, 0.7
    kp = [float(f"{om * om / Minv[k, k]:.4g}") for k in range(n)]
    kd = [float(f"{2 * zeta * om / Minv[k, k]:.4g}") for k in range(n)]
    a1 = 1 % n
    if args.case == "step":
        faults = [dict(actuator=a1, start=args.fault_time, kind="step", effectiveness=0.3,
                       bias=float(f"{0.05 * kp[a1]:.4g}"))]
    else:
        a2, a0 = (n - 2) % n, 0
        faults = [dict(actuator=a1, start=args.fault_time, kind="step", effectiveness=0.5),
                  dict(actuator=a2, start=0.60003, kind="intermittent", period=0.1, duty=0.4,
                       effectiveness=0.2, bias=float(f"{-0.03 * kp[a2]:.4g}")),
                  dict(actuator=a0, start=0.70007, kind="ramp", duration=0.15, effectiveness=0.4)]
    sc = {
        "robot": {"urdf_file": args.urdf_ref},
        "plant": {"base_mass_scale": 1, "base_inertia_scale": 1, "link_mass_scale": [1] * n,
                  "link_inertia_scale": [1] * n},
        "initial": {"base_angle": 0, "joint_angles": q0.tolist(), "joint_rates": dq0.tolist()},
        "reference": {"amplitude": A.tolist(), "frequency": w.tolist(), "phase": ph.tolist(),
                      "offset": off.tolist()},
        "disturbance": {"amplitude": [0] * n, "frequency": [1] * n, "phase": [0] * n, "noise_std": 0},
        "faults": faults,
        "actuators": {"torque_limit": None},
        "sensors": {"angle_noise_std": 0, "rate_noise_std": 0},
        "controller": {"type": "pd", "gains": {"kp": kp, "kd": kd}},
        "simulation": {"duration": args.duration, "dt": args.dt, "control_period": 0,
                       "record_every": args.record_every, "seed": 1},
        "evaluation": {"settle_time": 0, "tolerance": 1},
    }
    with open(args.out, "w") as f:
        json.dump(sc, f, indent=1)
    return 0


def cmd_wrap(args):
    """A robot on a spacecraft bus: a new root link `bus` (mass > 0, a full
    inertia with products), fixed to the robot's root by a rotated joint, a
    two-link fixed solar panel off the bus, a fixed camera off the moving link
    `--camera-on` and a tool off the tip (fixed side branches, rotated frames,
    rotated inertial frames). --reverse-joints writes the robot's <joint>
    elements in reverse document order, so that ftclab's joint numbering
    (document order) differs from the chain order."""
    tree = ET.parse(args.urdf)
    robot = tree.getroot()
    old_root = Urdf(ET.tostring(robot, encoding="unicode")).root
    tip = Urdf(ET.tostring(robot, encoding="unicode")).chain_path()[-1]["child"]

    def link(name, m, xyz, rpy, I):
        l = ET.Element("link", name=name)
        i = ET.SubElement(l, "inertial")
        ET.SubElement(i, "origin", xyz=xyz, rpy=rpy)
        ET.SubElement(i, "mass", value=str(m))
        ET.SubElement(i, "inertia", dict(zip(("ixx", "ixy", "ixz", "iyy", "iyz", "izz"), map(str, I))))
        return l

    def fixed(name, parent, child, xyz, rpy):
        j = ET.Element("joint", name=name, type="fixed")
        ET.SubElement(j, "parent", link=parent)
        ET.SubElement(j, "child", link=child)
        ET.SubElement(j, "origin", xyz=xyz, rpy=rpy)
        return j

    joints = robot.findall("joint")
    if args.reverse_joints:
        for j in joints:
            robot.remove(j)
        for j in reversed(joints):
            robot.append(j)
    extra = [
        link("bus", args.bus_mass, "0.02 -0.01 0.03", "0.1 0.2 -0.1", (25.0, 0.4, -0.3, 31.0, 0.2, 22.0)),
        fixed("bus_to_robot", "bus", old_root, "0.3 0.1 0.55", "0.2 -0.15 0.3"),
        link("panel", 8.0, "0 0.6 0", "0 0 0.2", (0.9, 0, 0, 0.05, 0, 0.95)),
        fixed("bus_to_panel", "bus", "panel", "0 0.55 0", "0.4 0 0.1"),
        link("panel_tip", 2.0, "0 0.3 0", "0 0 0", (0.02, 0, 0, 0.001, 0, 0.021)),
        fixed("panel_to_tip", "panel", "panel_tip", "0 1.2 0", "0.3 0 0"),
        link("camera", 0.8, "0.01 0 0.03", "0.2 0 0.4", (0.002, 0.0001, 0, 0.0015, 0, 0.001)),
        fixed("camera_mount", args.camera_on, "camera", "0.05 0.04 0.1", "0.3 0.5 -0.2"),
        link("tool", 0.5, "0 0 0.04", "0 0.3 0", (0.0006, 0, 0, 0.0006, 0, 0.0002)),
        fixed("tool_mount", tip, "tool", "0.02 0 0.06", "0 -0.4 0.25"),
    ]
    for k, e in enumerate(extra):
        robot.insert(k, e)
    tree.write(args.out, xml_declaration=True, encoding="unicode")
    return 0


def cmd_selfcheck(args):
    """Checks of this file's model, not of ftclab: (1) the chain with fixed KDL
    segments and the one with every fixed joint folded by Body.plus give the
    same H and bias; (2) the KDL frame of every segment equals the URDF's
    composition R_child = R_parent E Rot(a, q) by Rodrigues."""
    return max(selfcheck_one(path) for path in args.urdf)


def selfcheck_one(path):
    urdf = Urdf(open(path).read())
    a, b = Model(urdf), Model(urdf, fold_path_fixed=True)
    rng = np.random.default_rng(7)
    worst_h = worst_c = worst_f = 0.0
    for _ in range(5):
        qm, vm = rng.uniform(-1.5, 1.5, a.n), rng.uniform(-1, 1, a.n)
        base, vb = rng.uniform(-0.7, 0.7, 6), rng.uniform(-0.5, 0.5, 6)
        qa, va = a.full_q(base, qm), a.full_q(vb, vm)
        qb, vv = b.full_q(base, qm), b.full_q(vb, vm)
        Ha, Hb = a.H(qa), b.H(qb)
        P = np.concatenate([np.arange(6), a.perm])
        Pb = np.concatenate([np.arange(6), b.perm])
        worst_h = max(worst_h, np.abs(Ha[np.ix_(P, P)] - Hb[np.ix_(Pb, Pb)]).max() / np.abs(Ha).max())
        worst_c = max(worst_c, np.abs(a.bias(qa, va)[P] - b.bias(qb, vv)[Pb]).max())
        # frames: walk the URDF with numpy and compare with KDL's FK per link
        poses = {urdf.root: (rot_x(base[3]) @ rot_y(base[4]) @ rot_z(base[5]), base[:3].copy())}
        qmap = dict(zip(urdf.actuated, qm))
        def pose(link):
            if link in poses:
                return poses[link]
            j = urdf.by_child[link]
            Rp, pp = pose(j["parent"])
            R = Rp @ j["R"]
            if j["type"] in ACTUATED:
                R = R @ axis_angle(j["axis"], qmap[j["name"]])
            poses[link] = (R, pp + Rp @ j["p"])
            return poses[link]
        a._load(a._q, qa)
        for s in range(a.chain.getNrOfSegments()):
            seg = a.chain.getSegment(s)
            if seg.getName() not in urdf.links:
                continue
            f = kdl.Frame()
            a.fk.JntToCart(a._q, f, s + 1)
            R, p = pose(seg.getName())
            Rk = np.array([[f.M[r, c] for c in range(3)] for r in range(3)])
            pk = np.array([f.p[0], f.p[1], f.p[2]])
            worst_f = max(worst_f, np.abs(Rk - R).max(), np.abs(pk - p).max())
    print(f"selfcheck {path}: {a.n} joints, chain segments {a.chain.getNrOfSegments()} "
          f"(folded {b.chain.getNrOfSegments()}); H fixed-vs-folded {worst_h:.1e} rel, "
          f"bias {worst_c:.1e}, frames {worst_f:.1e}")
    ok = worst_h < 1e-12 and worst_c < 1e-10 and worst_f < 1e-12
    if not ok:
        print(f"FAIL selfcheck {path}: the KDL model disagrees with itself", file=sys.stderr)
    return 0 if ok else 1


def cmd_dump_h(args):
    """H (KDL, virtual base coordinates first, then ftclab's joint order) and the
    reduced inertia at the scenario's initial state."""
    sc = json.load(open(args.scenario))
    model = Model(Urdf(open(args.urdf).read()))
    loop = ClosedLoop(model, sc)
    y = loop.initial_state()
    q = y[:model.N]
    P = np.concatenate([np.arange(6), model.perm])
    np.set_printoptions(linewidth=200, precision=10)
    print("H at t = 0 (x, y, z, rx, ry, rz, joints in document order):")
    print(model.H(q)[np.ix_(P, P)])
    print("reduced M at t = 0:")
    print(model.reduced_inertia(q))
    print("mass centre, total mass:", model.mass_centre(q))
    print("initial base virtual rates:", y[model.N:model.N + 6])
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("compare")
    c.add_argument("--scenario", required=True)
    c.add_argument("--urdf", required=True)
    c.add_argument("--trace", required=True)
    c.add_argument("--times", required=True, help="comma-separated comparison times (trace rows)")
    c.add_argument("--label", required=True)
    c.add_argument("--tol-q", type=float, required=True)
    c.add_argument("--tol-dq", type=float, required=True)
    c.add_argument("--tol-att", type=float, required=True)
    c.add_argument("--tol-pos", type=float, required=True)
    c.add_argument("--max-step", type=float, default=5e-3,
                   help="DOP853's largest step [s]: bounds the error of its dense output at the trace rows")
    c.add_argument("--summary")
    s = sub.add_parser("scenario")
    s.add_argument("--urdf", required=True)
    s.add_argument("--urdf-ref", required=True, help="robot.urdf_file as the scenario names it")
    s.add_argument("--case", choices=("step", "mixed"), required=True)
    s.add_argument("--fault-time", type=float, required=True)
    s.add_argument("--duration", type=float, default=1.0)
    s.add_argument("--dt", type=float, default=1e-4)
    s.add_argument("--record-every", type=int, default=1)
    s.add_argument("--out", required=True)
    w = sub.add_parser("wrap")
    w.add_argument("--urdf", required=True)
    w.add_argument("--out", required=True)
    w.add_argument("--camera-on", required=True)
    w.add_argument("--bus-mass", type=float, default=150.0)
    w.add_argument("--reverse-joints", action="store_true")
    k = sub.add_parser("selfcheck")
    k.add_argument("urdf", nargs="+")
    d = sub.add_parser("dump-h")
    d.add_argument("--scenario", required=True)
    d.add_argument("--urdf", required=True)
    args = ap.parse_args()
    return dict(compare=cmd_compare, scenario=cmd_scenario, wrap=cmd_wrap, selfcheck=cmd_selfcheck,
                **{"dump-h": cmd_dump_h})[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
