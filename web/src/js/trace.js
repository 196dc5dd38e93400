// The time series of one run in the core's columnar form
// {"columns": [...], "data": {"t": [...], ...}} (core/sim/trace.hpp), and the
// groups of columns the simulation view plots.
import { parseCsv, cellNumber, toCsv } from './csv.js';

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
export function faultTimes(trace, cap = 8) {
  const marks = [];
  const t = trace.data.t;
  for (let j = 1; trace.columns.includes(`rho${j}`); j++) {
    const rho = trace.data[`rho${j}`];
    let changing = false, count = 0;
    for (let i = 1; i < rho.length && count < cap; i++) {
      const moved = Math.abs(rho[i] - rho[i - 1]) > 1e-12;
      if (moved && !changing) {
        marks.push({ joint: j, t: t[i], to: rho[i] });
        count++;
      }
      changing = moved;
    }
  }
  return marks;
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
