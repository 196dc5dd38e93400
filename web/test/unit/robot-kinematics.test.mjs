import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { qmul, qrotate, qaxis, bodyPoses, worldPoints, massCentre, robotProblem, bounds, partSizes, baseHalfSize } from '../../src/js/robot-kinematics.js';
import { traceFromCsv, rowAt } from '../../src/js/trace.js';
import { scaleColor, SUCCESS_SCALE } from '../../src/js/plots.js';

const fixture = (n) => fs.readFileSync(new URL(`../fixtures/${n}`, import.meta.url), 'utf8');
const near = (a, b, what, tol = 1e-9) => a.forEach((v, k) => assert.ok(Math.abs(v - b[k]) <= tol, `${what}[${k}]: ${v} vs ${b[k]}`));

// Rotation matrices and Rodrigues' formula, written apart from the quaternion code they check.
const Rz = (a) => [[Math.cos(a), -Math.sin(a), 0], [Math.sin(a), Math.cos(a), 0], [0, 0, 1]];
const Rx = (a) => [[1, 0, 0], [0, Math.cos(a), -Math.sin(a)], [0, Math.sin(a), Math.cos(a)]];
const mm = (A, B) => A.map((r) => B[0].map((_, j) => r.reduce((s, v, k) => s + v * B[k][j], 0)));
const mv = (A, v) => A.map((r) => r[0] * v[0] + r[1] * v[1] + r[2] * v[2]);
const plus = (a, b) => a.map((v, k) => v + b[k]);
function rodrigues(u, a) {
  const n = Math.hypot(...u), [x, y, z] = u.map((c) => c / n), c = Math.cos(a), s = Math.sin(a), C = 1 - c;
  return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s], [y * x * C + z * s, c + y * y * C, y * z * C - x * s], [z * x * C - y * s, z * y * C + x * s, c + z * z * C]];
}

const paper = JSON.parse(fixture('simulate-fault2-result.json')).robot;
const planarTrace = (rows) => ({
  columns: ['t', 'base_angle', 'q1', 'q2'],
  data: { t: rows.map((_, i) => i), base_angle: rows.map((r) => r[0]), q1: rows.map((r) => r[1]), q2: rows.map((r) => r[2]) },
});

test('quaternions: a rotation about an axis as Rodrigues has it, products compose', () => {
  const v = [0.3, -1.2, 2.5];
  for (const [u, a] of [[[0, 0, 1], 0.7], [[1, 2, -0.5], -2.1], [[0, 0.6, 0.8], Math.PI]]) near(qrotate(qaxis(u, a), v), mv(rodrigues(u, a), v), `about ${u}`);
  const p = qaxis([1, 0, 0], 0.4), q = qaxis([0, 1, 1], 1.3);
  near(qrotate(qmul(p, q), v), qrotate(p, qrotate(q, v)), 'p q v = p (q v)');
});

test('planar 2-link (the paper robot): positions by trigonometry, mass centre at the origin', () => {
  const [th0, q1, q2] = [0.3, 0.7, -1.1];
  const trace = planarTrace([[0, 0, 0], [th0, q1, q2]]);
  const w = worldPoints(paper, bodyPoses(paper, trace, 1));
  // Relative to the base's mass centre: joint 1 a0 = 1 along the base, then links of 3 m at the summed angles.
  const u = (a) => [Math.cos(a), Math.sin(a), 0];
  const j1 = u(th0), j2 = plus(j1, u(th0 + q1).map((c) => 3 * c)), tip = plus(j2, u(th0 + q1 + q2).map((c) => 3 * c));
  const c1 = plus(j1, u(th0 + q1).map((c) => 1.5 * c)), c2 = plus(j2, u(th0 + q1 + q2).map((c) => 1.5 * c));
  const G = plus(c1, c2).map((c) => (3 * c) / 46);  // (40·0 + 3 c1 + 3 c2) / 46
  const at = (p) => p.map((c, k) => c - G[k]);
  near(w[0].com, at([0, 0, 0]), 'base mass centre');
  near(w[0].ends[0], at(j1), 'base end = joint 1');
  near(w[1].origin, at(j1), 'joint 1');
  near(w[1].com, at(c1), 'link 1 mass centre');
  near(w[2].origin, at(j2), 'joint 2');
  near(w[1].ends[0], at(j2), 'link 1 end = joint 2');
  near(w[2].com, at(c2), 'link 2 mass centre');
  near(w[2].ends[0], at(tip), 'tip');
  near(massCentre(paper, bodyPoses(paper, trace, 1)), [0, 0, 0], 'system mass centre');
  // A right angle by hand: joint 2 at (1, 3), the tip at (4, 3), mass centre shifted by (10.5, 13.5)/46.
  const w2 = worldPoints(paper, bodyPoses(paper, planarTrace([[0, Math.PI / 2, -Math.PI / 2]]), 0));
  near(w2[2].ends[0], [4 - 10.5 / 46, 3 - 13.5 / 46, 0], 'tip at a right angle', 1e-12);
});

test('spatial chain: base pose from the trace, a rotated origin and a skewed axis', () => {
  const c45 = Math.SQRT1_2;
  const robot = {
    kind: 'spatial', joints: ['a', 'b', 'c'],
    bodies: [
      { name: 'base', parent: null, joint: null, mass: 10, com: [0, 0, 0], origin: { xyz: [0, 0, 0], quat: [1, 0, 0, 0] }, axis: null, ends: [[0, 0, 0.6]] },
      { name: 'l1', parent: 0, joint: 0, mass: 1, com: [0, 0, 0.25], origin: { xyz: [0, 0, 0.6], quat: [1, 0, 0, 0] }, axis: [0, 0, 1], ends: [[0, 0, 0.5]] },
      { name: 'l2', parent: 1, joint: 1, mass: 1, com: [0.6, 0, 0], origin: { xyz: [0, 0, 0.5], quat: [c45, c45, 0, 0] }, axis: [0, 0, 1], ends: [[1.2, 0, 0]] },
      { name: 'l3', parent: 2, joint: 2, mass: 1, com: [0.5, 0, 0], origin: { xyz: [1.2, 0, 0], quat: [1, 0, 0, 0] }, axis: [0, 0.6, 0.8], ends: [[1, 0, 0]] },
    ],
  };
  const [q1, q2, q3] = [Math.PI / 4, Math.PI / 6, -0.9];
  const cols = { t: 0, base_angle: 0, q1, q2, q3, base_qw: c45, base_qx: 0, base_qy: 0, base_qz: c45, base_x: 1, base_y: 2, base_z: 3 };
  const trace = { columns: Object.keys(cols), data: Object.fromEntries(Object.entries(cols).map(([k, v]) => [k, [v]])) };
  assert.equal(robotProblem(robot, trace), null);
  const w = worldPoints(robot, bodyPoses(robot, trace, 0));
  // By hand: base turned 90° about z at (1, 2, 3); joint 1 adds 45° about z; joint 2's frame is turned 90° about x.
  const R1 = mm(Rz(Math.PI / 2), Rz(q1));
  const p1 = [1, 2, 3.6], p2 = plus(p1, mv(R1, [0, 0, 0.5]));
  const R2 = mm(mm(R1, Rx(Math.PI / 2)), Rz(q2));
  const p3 = plus(p2, mv(R2, [1.2, 0, 0]));
  const R3 = mm(R2, rodrigues([0, 0.6, 0.8], q3));
  near(w[0].ends[0], p1, 'base end');
  near(w[1].origin, p1, 'joint 1');
  near(w[2].origin, [1, 2, 4.1], 'joint 2');
  near(w[3].origin, p3, 'joint 3');
  // 1.2 (cos 30°, sin 30°, 0), turned up by the origin (y to z), then 135° about z.
  near(w[3].origin, [1 - 1.2 * Math.cos(Math.PI / 6) * c45, 2 + 1.2 * Math.cos(Math.PI / 6) * c45, 4.1 + 0.6], 'joint 3 by hand');
  near(w[3].ends[0], plus(p3, mv(R3, [1, 0, 0])), 'tip');
  near(w[3].com, plus(p3, mv(R3, [0.5, 0, 0])), 'link 3 mass centre');
});

test('the fixtures: the paper robot on its fault 2 trace, the spatial arm on its own', () => {
  const trace = traceFromCsv(fixture('simulate-fault2.csv'));
  assert.equal(robotProblem(paper, trace), null);
  const d = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  for (const i of [0, 50, 120, trace.data.t.length - 1]) {
    const poses = bodyPoses(paper, trace, i), w = worldPoints(paper, poses);
    near(massCentre(paper, poses), [0, 0, 0], `mass centre, row ${i}`, 1e-12);
    assert.ok(Math.abs(d(w[1].origin, w[2].origin) - 3) < 1e-12 && Math.abs(d(w[2].origin, w[2].ends[0]) - 3) < 1e-12, 'links keep their length');
    assert.ok(w.every((p) => p.origin[2] === 0 && p.ends.every((e) => e[2] === 0)), 'planar: z = 0');
  }
  const spatial = JSON.parse(fixture('simulate-spatial-result.json'));
  assert.equal(robotProblem(spatial.robot, spatial.trace), null);
  // The fixture placed its base so that the mass centre stays at the origin (to its 7 digits).
  for (const i of [0, 80, 140, 200]) near(massCentre(spatial.robot, bodyPoses(spatial.robot, spatial.trace, i)), [0, 0, 0], `spatial mass centre, row ${i}`, 1e-5);
});

test('robotProblem names what cannot be drawn', () => {
  const trace = planarTrace([[0, 0, 0]]);
  assert.match(robotProblem({ ...paper, kind: 'cylindrical' }, trace), /kind/);
  assert.match(robotProblem({ ...paper, bodies: [] }, trace), /bodies/);
  const bad = (k, patch) => ({ ...paper, bodies: paper.bodies.map((b, i) => (i === k ? { ...b, ...patch } : b)) });
  assert.match(robotProblem(bad(2, { parent: 2 }), trace), /bodies\[2\].*earlier body/);
  assert.match(robotProblem(bad(2, { joint: 5 }), trace), /joint 5/);
  assert.match(robotProblem(bad(1, { axis: [0, 0, 0] }), trace), /axis/);
  assert.match(robotProblem(paper, { columns: ['t', 'base_angle', 'q1'], data: trace.data }), /no column q2/);
});

test('bounds hold the whole motion; sizes: mass centres grow with mass, grid of 1, 2, 5', () => {
  const trace = planarTrace([[0, 0, 0], [0, Math.PI / 2, 0], [0, Math.PI, 0]]);
  const { min, max } = bounds(paper, trace);
  for (let i = 0; i < 3; i++) {
    for (const w of worldPoints(paper, bodyPoses(paper, trace, i))) {
      for (const p of [w.origin, w.com, ...w.ends]) assert.ok(p.every((v, a) => v >= min[a] - 1e-12 && v <= max[a] + 1e-12));
    }
  }
  assert.equal(baseHalfSize(paper.bodies[0]), 1);
  const s = partSizes(paper, 12);
  assert.ok(s.com[0] > s.com[1] && s.com[1] === s.com[2]);
  assert.equal(s.grid, 2);
  assert.equal(partSizes(paper, 7).grid, 1);
  assert.equal(partSizes(paper, 0.3).grid, 0.05);
});

test('rowAt: the last row at or before a time', () => {
  const trace = { columns: ['t'], data: { t: [0, 0.1, 0.2, 0.3] } };
  assert.deepEqual([-1, 0, 0.05, 0.1, 0.29, 0.3, 9].map((t) => rowAt(trace, t)), [0, 0, 0, 1, 2, 3, 3]);
});

test('ρ colours: red at 0, amber at 0.5, green at 1, linear between', () => {
  assert.deepEqual([0, 0.5, 1, -1, 2].map((v) => scaleColor(SUCCESS_SCALE, v)), ['#c62828', '#f9d55b', '#1a9850', '#c62828', '#1a9850']);
  // Halfway from amber (f9 d5 5b) to green (1a 98 50).
  assert.equal(scaleColor(SUCCESS_SCALE, 0.75), '#8ab756');
});
