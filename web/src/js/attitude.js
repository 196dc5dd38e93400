// A spatial base's attitude as an engineer reads it: the unit quaternion's
// components without sign flips, and roll, pitch, yaw without 2π jumps.
// Pure functions (no DOM), unit-tested in Node.

// The angles with every step larger than π taken the short way round (a
// multiple of 2π added), so that a turn through ±π reads as one curve.
export function unwrap(angles) {
  const out = new Array(angles.length);
  let offset = 0, prev = NaN;
  for (let i = 0; i < angles.length; i++) {
    const a = angles[i];
    if (!Number.isFinite(a)) { out[i] = a; continue; }
    if (Number.isFinite(prev)) {
      const d = a + offset - prev;
      offset -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
    }
    out[i] = a + offset;
    prev = out[i];
  }
  return out;
}

// q and −q are the same rotation: each row's sign is chosen to stay on the
// side of the previous row (a positive dot product), from qw ≥ 0 at the start.
export function continuousQuaternions(qw, qx, qy, qz) {
  const n = qw.length;
  const w = new Array(n), x = new Array(n), y = new Array(n), z = new Array(n);
  let pw = 1, px = 0, py = 0, pz = 0;
  for (let i = 0; i < n; i++) {
    const norm = Math.hypot(qw[i], qx[i], qy[i], qz[i]) || 1;
    let a = qw[i] / norm, b = qx[i] / norm, c = qy[i] / norm, d = qz[i] / norm;
    if (a * pw + b * px + c * py + d * pz < 0) { a = -a; b = -b; c = -c; d = -d; }
    w[i] = a; x[i] = b; y[i] = c; z[i] = d;
    if (Number.isFinite(a)) { pw = a; px = b; py = c; pz = d; }
  }
  return { w, x, y, z };
}

// Roll, pitch, yaw (rad) of a unit quaternion [w, x, y, z]: the z-y′-x″
// (yaw, then pitch, then roll) Tait–Bryan angles of R(q), as in aerospace.
// Pitch is in [−π/2, π/2]; roll and yaw in (−π, π].
export function rollPitchYaw(w, x, y, z) {
  const roll = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const s = Math.max(-1, Math.min(1, 2 * (w * y - z * x)));
  const pitch = Math.asin(s);
  const yaw = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return [roll, pitch, yaw];
}

// The base attitude of a trace with base_qw..base_qz columns: the continuous
// quaternion and roll, pitch, yaw unwrapped.
export function baseAttitude(data) {
  const q = continuousQuaternions(data.base_qw, data.base_qx, data.base_qy, data.base_qz);
  const n = q.w.length;
  const roll = new Array(n), pitch = new Array(n), yaw = new Array(n);
  for (let i = 0; i < n; i++) [roll[i], pitch[i], yaw[i]] = rollPitchYaw(q.w[i], q.x[i], q.y[i], q.z[i]);
  return { q, roll: unwrap(roll), pitch, yaw: unwrap(yaw) };
}

export const hasQuaternion = (columns) => ['base_qw', 'base_qx', 'base_qy', 'base_qz'].every((c) => columns.includes(c));
