import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { parseCsv, csvObjects, cellNumber, toCsv } from '../../src/js/csv.js';
import { traceFromCsv, traceToCsv, normaliseTrace, jointCount, faultTimes, faultLabel } from '../../src/js/trace.js';

const fixture = (n) => fs.readFileSync(new URL(`../fixtures/${n}`, import.meta.url), 'utf8');

test('csv: quoted fields, doubled quotes, CRLF, trailing newline', () => {
  const { header, rows } = parseCsv('a,b,c\r\n1,"x, ""y""",\n2,,"multi\nline"\n');
  assert.deepEqual(header, ['a', 'b', 'c']);
  assert.deepEqual(rows, [['1', 'x, "y"', ''], ['2', '', 'multi\nline']]);
  assert.equal(toCsv(header, [['1', 'x, "y"', NaN]]), 'a,b,c\n1,"x, ""y""",\n');
});

test('csv: cells to numbers', () => {
  assert.equal(cellNumber('true'), 1);
  assert.equal(cellNumber('false'), 0);
  assert.ok(Number.isNaN(cellNumber('')));
  assert.equal(cellNumber('1e-3'), 0.001);
});

test('samples.csv of a real campaign: one row per sample and controller', () => {
  const rows = csvObjects(fixture('campaign-samples.csv'));
  const summary = JSON.parse(fixture('campaign-summary.json'));
  assert.equal(rows.length, summary.samples_run * summary.spec.controllers.length);
  for (const d of summary.spec.dispersions) assert.ok(d.path in rows[0], d.path);
  assert.ok('max_error_after_settle' in rows[0] && 'success' in rows[0] && 'error' in rows[0]);
});

test('trace: CSV of ftclab simulate to columnar form and back', () => {
  const t = traceFromCsv(fixture('simulate-fault2.csv'));
  assert.equal(t.columns[0], 't');
  assert.equal(jointCount(t), 2);
  for (const c of ['base_angle', 'q1_ref', 'e2', 'tau1', 'rho2', 'b_hat', 'k_hat', 'chi1']) assert.ok(t.columns.includes(c), c);
  const back = traceFromCsv(traceToCsv(t));
  assert.deepEqual(back.data.e1, t.data.e1);
});

test('trace: the core JSON form (nulls become NaN), also wrapped under "trace"', () => {
  const doc = { columns: ['t', 'q1'], data: { t: [0, 1], q1: [0.5, null] } };
  const t = normaliseTrace(doc);
  assert.ok(Number.isNaN(t.data.q1[1]));
  assert.deepEqual(normaliseTrace({ trace: doc }).columns, ['t', 'q1']);
  assert.throws(() => normaliseTrace({ columns: ['t', 'x'], data: { t: [] } }), /x/);
  assert.throws(() => normaliseTrace({ metrics: {} }), /not a trace/);
});

test('fault times are read from the effectiveness columns', () => {
  const marks = faultTimes(traceFromCsv(fixture('simulate-fault2.csv')));
  // fault 2: actuator 0 at 5 s to 0.48, actuator 1 at 8 s to 0.32 (rows every 0.1 s here)
  assert.equal(marks.length, 2);
  assert.equal(marks[0].joint, 1);
  assert.ok(Math.abs(marks[0].t - 5) <= 0.1 && Math.abs(marks[0].to - 0.48) < 1e-12);
  assert.ok(Math.abs(marks[1].t - 8) <= 0.1 && Math.abs(marks[1].to - 0.32) < 1e-12);
  const healthy = { columns: ['t', 'rho1'], data: { t: [0, 1, 2], rho1: [1, 1, 1] } };
  assert.deepEqual(faultTimes(healthy), []);
});

test('a ramp fault is labelled with its end value and its interval, a step with its new value', () => {
  // ρ of joint 2 ramps from 1 at t = 8 to 0.4 at t = 10 (rows every 0.5 s); joint 1 steps to 0.7 at 5 s.
  const t = [], rho1 = [], rho2 = [];
  for (let i = 0; i <= 24; i++) {
    const x = i * 0.5;
    t.push(x); rho1.push(x >= 5 ? 0.7 : 1); rho2.push(x <= 8 ? 1 : x >= 10 ? 0.4 : 1 - 0.6 * (x - 8) / 2);
  }
  const marks = faultTimes({ columns: ['t', 'rho1', 'rho2'], data: { t, rho1, rho2 } });
  assert.equal(marks.length, 2);
  assert.equal(faultLabel(marks[0]), 'fault j1 ρ→0.7');
  assert.equal(marks[1].ramp, true);
  assert.equal(faultLabel(marks[1]), 'fault j2 ρ 1→0.4 over 8–10 s');
});
