// The time series of one run in the core's columnar form
// {"columns": [...], "data": {"t": [...], ...}} (core/sim/trace.hpp), and the
// groups of columns the simulation view plots.
import { parseCsv, cellNumber, toCsv } from './csv.js';
import { num } from './format.js';

// Accepts the columnar JSON, or a wrapper holding it under "trace".
export function normaliseTrace(doc) {
  const t = doc && doc.columns && doc.data ? doc : doc && doc.trace && doc.trace.columns ? doc.trace : null;
  if (!t) throw new Error('not a trace: expected {"columns": [...], "data": {...}}');
  for (const c of t.columns) if (!Array.isArray(t.data[c])) throw new Error(`trace column "${c}" is missing`);
  const data = {};
  for (const c of t.columns) data[c] = t.data[c].map((v) => (v === null ? NaN : v));
  return { columns: t.columns.slice(), data };
}

// The CSV written by `ftclab simulate --trace` / `ftclab reproduce`.
export function traceFromCsv(text) {
  const { header, rows } = parseCsv(text);
  const data = Object.fromEntries(header.map((h) => [h, []]));
  for (const r of rows) header.forEach((h, k) => data[h].push(cellNumber(r[k])));
  return { columns: header, data };
}

export function traceToCsv(trace) {
  const n = trace.data.t.length;
  const rows = [];
  for (let i = 0; i < n; i++) rows.push(trace.columns.map((c) => trace.data[c][i]));
  return toCsv(trace.columns, rows);
}

// Number of joints: the q1..qn columns.
export function jointCount(trace) {
  let n = 0;
  while (trace.columns.includes(`q${n + 1}`)) n++;
  return n;
}

export function hasColumns(trace, ...names) { return names.every((c) => trace.columns.includes(c)); }

// Fault times seen in the trace: where an actuator's effectiveness rho_i starts
// to change. Reading them from the run itself gives the right times for a
// replayed sample whose fault start was drawn. At most `cap` marks per joint.
// A mark is {joint, t (first row with the new ρ), from, to (ρ where it stops
// changing), ramp}; a ramp (ρ changing over several rows) also has `start`
// (its last row at the old value) and `end` (its first row at the final value).
export function faultTimes(trace, cap = 8) {
  const marks = [];
  const t = trace.data.t;
  for (let j = 1; trace.columns.includes(`rho${j}`); j++) {
    const rho = trace.data[`rho${j}`];
    const moved = (i) => Math.abs(rho[i] - rho[i - 1]) > 1e-12;
    let count = 0;
    for (let i = 1; i < rho.length && count < cap; i++) {
      if (!moved(i) || (i > 1 && moved(i - 1))) continue;
      let k = i;
      while (k + 1 < rho.length && moved(k + 1)) k++;
      const ramp = k > i;
      marks.push({ joint: j, t: t[i], from: rho[i - 1], to: rho[k], ramp, ...(ramp ? { start: t[i - 1], end: t[k] } : {}) });
      count++;
    }
  }
  return marks;
}

// A fault mark's label: a step names its new ρ, a ramp its end value and its interval.
export function faultLabel(m) {
  const r = (v) => num(v, 3);
  return m.ramp ? `fault j${m.joint} ρ ${r(m.from)}→${r(m.to)} over ${r(m.start)}–${r(m.end)} s` : `fault j${m.joint} ρ→${r(m.to)}`;
}

// The last row at or before time t (the first row before the trace starts).
export function rowAt(trace, t) {
  const ts = trace.data.t;
  let lo = 0, hi = ts.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (ts[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
