// The robot's geometry (the `robot` key of a simulate result or a replayed
// sample; the contract is in docs/web.md, "Robot view") and the world poses of
// its bodies at one trace row. No DOM: the 2-D and 3-D views draw what this
// computes. Quaternions are [w, x, y, z]; a pose is {p: [x, y, z], q}.
import { hasColumns } from './trace.js';

const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const norm = (a) => Math.hypot(a[0], a[1], a[2]);

export function qmul(a, b) {
  return [
    a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
    a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
    a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
  ];
}

export function qnormalise(q) {
  const s = Math.hypot(...q);
  return s > 0 ? q.map((c) => c / s) : [1, 0, 0, 0];
}

// The rotation of v by the unit quaternion q (q v q*).
export function qrotate(q, v) {
  const [w, x, y, z] = q;
  const t = [2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])];
  return [v[0] + w * t[0] + y * t[2] - z * t[1], v[1] + w * t[1] + z * t[0] - x * t[2], v[2] + w * t[2] + x * t[1] - y * t[0]];
}

// The rotation by `angle` about `axis` (any length but zero).
export function qaxis(axis, angle) {
  const u = scale(axis, 1 / norm(axis)), s = Math.sin(angle / 2);
  return [Math.cos(angle / 2), u[0] * s, u[1] * s, u[2] * s];
}

export const compose = (a, b) => ({ p: add(a.p, qrotate(a.q, b.p)), q: qmul(a.q, b.q) });
export const apply = (pose, v) => add(pose.p, qrotate(pose.q, v));

const isVec = (v, n = 3) => Array.isArray(v) && v.length === n && v.every(Number.isFinite);

// Why `robot` cannot be drawn with `trace`, or null when it can: the view
// says so instead of drawing something wrong.
export function robotProblem(robot, trace) {
  if (!robot || !['planar', 'spatial'].includes(robot.kind)) return `robot.kind must be "planar" or "spatial", got ${JSON.stringify(robot && robot.kind)}`;
  if (!Array.isArray(robot.joints) || !Array.isArray(robot.bodies) || !robot.bodies.length) return 'robot needs "joints" and a non-empty "bodies" list';
  for (const [k, b] of robot.bodies.entries()) {
    if (!b || typeof b !== 'object') return `robot.bodies[${k}] is not an object`;
    const where = `robot.bodies[${k}] (${b.name})`;
    if (k === 0 ? b.parent !== null : !(Number.isInteger(b.parent) && b.parent >= 0 && b.parent < k)) return `${where}: parent must be ${k === 0 ? 'null' : 'an earlier body'}`;
    if (!(b.mass >= 0) || !isVec(b.com) || !Array.isArray(b.ends) || !b.ends.every((e) => isVec(e))) return `${where}: needs mass, com and ends`;
    if (k === 0) continue;
    if (!b.origin || !isVec(b.origin.xyz) || !isVec(b.origin.quat, 4)) return `${where}: origin needs xyz and quat`;
    if (b.joint === null) continue;
    if (!(Number.isInteger(b.joint) && b.joint >= 0 && b.joint < robot.joints.length)) return `${where}: joint ${b.joint} is not an index into joints`;
    if (!isVec(b.axis) || !norm(b.axis)) return `${where}: needs a non-zero axis`;
    if (!trace.columns.includes(`q${b.joint + 1}`)) return `${where}: the trace has no column q${b.joint + 1}`;
  }
  return null;
}

// The base's pose from the trace: its quaternion and position columns
// (spatial traces), else a rotation by base_angle about z and a position that
// puts the system's mass centre at the origin, where the planar model keeps it.
function basePose(robot, trace, i) {
  const D = trace.data;
  const q = hasColumns(trace, 'base_qw', 'base_qx', 'base_qy', 'base_qz')
    ? qnormalise([D.base_qw[i], D.base_qx[i], D.base_qy[i], D.base_qz[i]])
    : qaxis([0, 0, 1], trace.columns.includes('base_angle') ? D.base_angle[i] : 0);
  if (hasColumns(trace, 'base_x', 'base_y', 'base_z')) return { p: [D.base_x[i], D.base_y[i], D.base_z[i]], q, placed: false };
  return { p: [0, 0, 0], q, placed: true };
}

// World poses of every body frame at trace row i (body k: its parent's pose,
// then its origin, then the rotation about its axis by q_{joint+1}).
export function bodyPoses(robot, trace, i) {
  const base = basePose(robot, trace, i);
  const poses = [];
  for (const b of robot.bodies) {
    if (b.parent === null) { poses.push({ p: base.p, q: base.q }); continue; }
    let pose = compose(poses[b.parent], { p: b.origin.xyz, q: qnormalise(b.origin.quat) });
    if (b.joint !== null) pose = compose(pose, { p: [0, 0, 0], q: qaxis(b.axis, trace.data[`q${b.joint + 1}`][i]) });
    poses.push(pose);
  }
  if (!base.placed) return poses;
  const c = massCentre(robot, poses);
  return poses.map((p) => ({ p: sub(p.p, c), q: p.q }));
}

// The mass-weighted mean of the bodies' mass centres, in the world.
export function massCentre(robot, poses) {
  let m = 0, c = [0, 0, 0];
  robot.bodies.forEach((b, k) => { m += b.mass; c = add(c, scale(apply(poses[k], b.com), b.mass)); });
  return m > 0 ? scale(c, 1 / m) : c;
}

// What the views draw of each body, in the world: its frame origin (the
// joint), its mass centre and its ends.
export function worldPoints(robot, poses) {
  return robot.bodies.map((b, k) => ({ origin: poses[k].p, com: apply(poses[k], b.com), ends: b.ends.map((e) => apply(poses[k], e)) }));
}

// The box holding every drawn point over the whole trace (with the origin),
// so that the views keep one scale while the robot moves.
export function bounds(robot, trace) {
  const min = [0, 0, 0], max = [0, 0, 0];
  const take = (v) => { if (v.every(Number.isFinite)) for (let a = 0; a < 3; a++) { min[a] = Math.min(min[a], v[a]); max[a] = Math.max(max[a], v[a]); } };
  for (let i = 0; i < trace.data.t.length; i++) {
    for (const w of worldPoints(robot, bodyPoses(robot, trace, i))) [w.origin, w.com, ...w.ends].forEach(take);
  }
  return { min, max };
}

// Half the side of the base's square (2-D) or cube (3-D): it reaches the
// base's farthest end from its mass centre.
export function baseHalfSize(base) {
  return Math.max(0, ...base.ends.map((e) => norm(sub(e, base.com))));
}

// Sizes of the drawn parts for a drawing `span` metres across, shared by the
// 2-D and 3-D views: rods and joints in proportion to the drawing, a mass
// centre's radius growing with the cube root of its mass (as a ball's would),
// and a grid step of 1, 2 or 5 times a power of ten (about 8 across).
export function partSizes(robot, span) {
  const heaviest = Math.max(...robot.bodies.map((b) => b.mass), 1e-9);
  const decade = 10 ** Math.floor(Math.log10(span / 8));
  return {
    grid: Number(([1, 2, 5, 10].map((m) => m * decade).find((s) => s >= span / 8)).toPrecision(1)),
    rod: 0.009 * span,
    joint: 0.018 * span,
    com: robot.bodies.map((b) => span * Math.max(0.009, 0.022 * Math.cbrt(b.mass / heaviest))),
    base: Math.max(baseHalfSize(robot.bodies[0]), 0.03 * span),
  };
}
