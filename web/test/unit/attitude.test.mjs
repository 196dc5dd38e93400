import { test } from 'node:test';
import assert from 'node:assert/strict';
import { unwrap, continuousQuaternions, rollPitchYaw, baseAttitude, hasQuaternion } from '../../src/js/attitude.js';

const close = (a, b, tol = 1e-12) => assert.ok(Math.abs(a - b) <= tol, `${a} vs ${b}`);

test('unwrap: a turn through ±π reads as one curve; small steps and NaN kept', () => {
  const wrapped = [3.0, 3.1, -3.1, -3.0, 3.1];
  const u = unwrap(wrapped);
  close(u[0], 3.0); close(u[1], 3.1);
  close(u[2], -3.1 + 2 * Math.PI); close(u[3], -3.0 + 2 * Math.PI);
  close(u[4], 3.1, 1e-12);  // back through π the other way
  assert.deepEqual(unwrap([0.1, 0.2, -0.1]), [0.1, 0.2, -0.1]);
  const n = unwrap([3.1, NaN, -3.1]);
  assert.ok(Number.isNaN(n[1]));
  close(n[2], -3.1 + 2 * Math.PI);
  // Several turns: a steady spin of 1 rad a step, wrapped to (−π, π], comes back linear.
  const spin = [...Array(20).keys()].map((k) => Math.atan2(Math.sin(k), Math.cos(k)));
  unwrap(spin).forEach((v, k) => close(v, k, 1e-9));
});

test('continuousQuaternions: a row given as −q is flipped back, and rows are normalised', () => {
  const q = continuousQuaternions([1, -0.99, 0.98], [0, 0, 0], [0, 0, 0], [0, -0.1, 0.2]);
  assert.ok(q.w.every((w) => w > 0));
  close(Math.hypot(q.w[1], q.z[1]), 1);
  close(q.z[1], 0.1 / Math.hypot(0.99, 0.1));
});

test('rollPitchYaw: single-axis rotations and a composed one against R(q)', () => {
  const h = 0.3;
  const [r1, p1, y1] = rollPitchYaw(Math.cos(h), Math.sin(h), 0, 0);
  close(r1, 2 * h); close(p1, 0); close(y1, 0);
  const [r2, p2, y2] = rollPitchYaw(Math.cos(h), 0, Math.sin(h), 0);
  close(r2, 0); close(p2, 2 * h); close(y2, 0);
  const [r3, p3, y3] = rollPitchYaw(Math.cos(h), 0, 0, Math.sin(h));
  close(r3, 0); close(p3, 0); close(y3, 2 * h);
  // q = qz(yaw) qy(pitch) qx(roll): the angles come back.
  const mul = (a, b) => [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
  const [R, P, Y] = [0.4, -0.7, 2.5];
  const q = mul(mul([Math.cos(Y / 2), 0, 0, Math.sin(Y / 2)], [Math.cos(P / 2), 0, Math.sin(P / 2), 0]), [Math.cos(R / 2), Math.sin(R / 2), 0, 0]);
  const [r, p, y] = rollPitchYaw(...q);
  close(r, R, 1e-12); close(p, P, 1e-12); close(y, Y, 1e-12);
  // −q is the same rotation: the same angles.
  rollPitchYaw(...q.map((c) => -c)).forEach((v, k) => close(v, [R, P, Y][k], 1e-12));
});

test('baseAttitude: yaw through π with the quaternion sign flipping has no jump (the planar θ0 would jump by 2π)', () => {
  const yaws = [...Array(41).keys()].map((k) => 2.6 + 0.03 * k);  // 2.6 → 3.8 rad, through π
  const data = { base_qw: [], base_qx: [], base_qy: [], base_qz: [] };
  yaws.forEach((y, k) => {
    const s = k % 2 ? -1 : 1;  // the store may give q or −q
    data.base_qw.push(s * Math.cos(y / 2)); data.base_qx.push(0); data.base_qy.push(0); data.base_qz.push(s * Math.sin(y / 2));
  });
  const a = baseAttitude(data);
  a.yaw.forEach((v, k) => close(v, yaws[k], 1e-9));
  for (let k = 1; k < yaws.length; k++) assert.ok(a.q.w[k] * a.q.w[k - 1] + a.q.z[k] * a.q.z[k - 1] > 0, 'no sign jump');
  assert.ok(hasQuaternion(['t', 'base_qw', 'base_qx', 'base_qy', 'base_qz']));
  assert.ok(!hasQuaternion(['t', 'base_angle']));
});
