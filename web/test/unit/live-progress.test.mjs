import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { liveSeries } from '../../src/js/live-progress.js';

const fx = (n) => fs.readFileSync(path.join(path.dirname(fileURLToPath(import.meta.url)), '..', 'fixtures', n), 'utf8');

test('live tune history: the evaluations so far, best feasible so far, success rate on the right axis', () => {
  const csv = 'evaluation,k1,objective,constraint0_max_torque,success_rate,feasible,gradient_probe,seconds\n' +
    '0,0.15,0.02,44,0.5,true,false,0.05\n1,0.3,0.01,133,0.75,false,false,0.05\n2,0.2,0.015,50,0.25,true,false,0.05\n';
  const s = liveSeries('tune', csv);
  assert.equal(s.points, 3);
  assert.deepEqual(s.series[0].infeasible, [false, true, false]);
  assert.deepEqual(s.series[1].y, [0.02, 0.02, 0.015], 'an infeasible lower objective does not lower the line');
  assert.deepEqual(s.series[2].y, [0.5, 0.75, 0.25]);
  assert.equal(s.series[2].axis, 'y2');
  assert.equal(liveSeries('tune', '').points, 0);
});

test('live campaign: success rate over the finished samples in sample order, per controller', () => {
  const csv = fx('campaign-samples.csv');
  const s = liveSeries('montecarlo', csv);
  const lines = csv.trim().split('\n').length - 1;
  assert.equal(s.points, lines);
  const aftc = s.series.find((x) => x.name === 'aftc');
  const summary = JSON.parse(fx('campaign-summary.json'));
  assert.equal(aftc.runs, 40);
  assert.ok(Math.abs(aftc.last - summary.controllers.aftc.success_rate) < 1e-12, `${aftc.last} vs the summary's ${summary.controllers.aftc.success_rate}`);
  assert.deepEqual(aftc.x.slice(0, 3), [1, 2, 3]);
});

test('live compare and falsify histories', () => {
  const c = liveSeries('compare', 'contender,evaluation,objective,feasible,success_rate,seconds\naftc,0,0.5,true,0.5,0.1\naftc,1,0.25,true,0.5,0.1\npd,0,0.75,false,0,0.1\n');
  assert.equal(c.points, 3);
  assert.deepEqual(c.series.map((x) => x.contender), ['aftc', 'pd']);
  assert.deepEqual(c.series[0].y, [0.5, 0.25]);
  const f = liveSeries('falsify', 'evaluation,/faults/0/effectiveness,max_error_after_settle,diverged,error,seconds\n0,0.5,0.001,false,,0.01\n1,0.2,0.004,false,,0.01\n2,0.3,0.002,true,,0.01\n', { metric: 'max_error_after_settle' });
  assert.deepEqual(f.series[1].y, [0.001, 0.004, 0.004]);
  assert.deepEqual(f.series[0].infeasible, [false, false, true]);
});
