import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { objectiveColumns, paretoRows, frontPoints, campaignWithGains, scenarioWithGains } from '../../src/js/pareto-view.js';
import { aggregateName, metricUnit } from '../../src/js/format.js';
import './service-units.mjs';

// The real CLI's tiny Pareto tune (fixtures/make-pareto-fixture.sh).
const fx = path.join(path.dirname(fileURLToPath(import.meta.url)), '..', 'fixtures');
const result = JSON.parse(fs.readFileSync(path.join(fx, 'tune-pareto-result.json'), 'utf8'));
const csv = fs.readFileSync(path.join(fx, 'tune-pareto-history.csv'), 'utf8');

test('objectiveColumns: the history.csv names of the objectives', () => {
  const header = csv.split('\n')[0].split(',');
  const cols = objectiveColumns(result);
  assert.equal(cols.length, result.spec.objectives.length);
  for (const c of cols) assert.ok(header.includes(c), c);
});

test('paretoRows: history.csv and result.history give the same objectives and violators', () => {
  const a = paretoRows(result, csv), b = paretoRows(result, null);
  assert.equal(a.length, result.evaluations);
  assert.equal(b.length, result.evaluations);
  const cols = objectiveColumns(result);
  a.forEach((r, i) => {
    assert.equal(r.bad, !result.history[i].feasible);
    assert.equal(b[i].bad, r.bad);
    cols.forEach((c) => assert.ok(Object.is(r[c], b[i][c]) || Math.abs(r[c] - b[i][c]) <= 1e-9 * Math.abs(r[c]), `${c} of ${i}`));
  });
});

test('frontPoints: training and validation values, interval ends, one knee', () => {
  const f = frontPoints(result);
  assert.equal(f.length, result.pareto.length);
  assert.equal(f.filter((p) => p.knee).length, result.knee ? 1 : 0);
  for (const p of f) {
    assert.equal(p.train.length, result.spec.objectives.length);
    p.validation.forEach((v, k) => {
      if (Number.isFinite(p.lo[k])) assert.ok(p.lo[k] <= v, 'lower end below the value');
      if (Number.isFinite(p.hi[k])) assert.ok(p.hi[k] >= v, 'upper end above the value');
    });
  }
});

test('campaignWithGains: the tuning campaign with the gains on its scenario controller', () => {
  const p = result.pareto[result.knee.index];
  const c = campaignWithGains(result, p.gains);
  assert.equal(c.scenario.controller.type, result.controller);
  for (const [g, v] of Object.entries(p.gains)) assert.equal(c.scenario.controller.gains[g], v);
  assert.equal(c.samples, result.spec.validation_samples);
  assert.deepEqual(c.dispersions, result.spec.campaign.dispersions);
  assert.notEqual(result.spec.campaign.scenario.controller?.gains, c.scenario.controller.gains, 'the result is not changed');
  assert.deepEqual(scenarioWithGains(result, p.gains), c.scenario, 'the campaign\'s scenario is the one a simulate job runs');
});

test('aggregateName with units', () => {
  assert.equal(aggregateName({ metric: 'max_error_after_settle', aggregate: 'quantile', alpha: 0.95 }, true), 'quantile(0.95) of max_error_after_settle [rad]');
  assert.equal(aggregateName({ metric: 'control_energy', aggregate: 'mean' }, true), 'mean of control_energy [N² m² s]');
  assert.equal(aggregateName({ metric: 'b_hat_final', aggregate: 'mean' }, true), 'mean of b_hat_final');
  assert.equal(metricUnit('success'), '');
});

// Three objectives: the 3-D scatter's traces from the real CLI's three-objective fixture.
test('traces3d: every evaluation faint or a violator, the front on training and validation, one knee', async () => {
  const { traces3d } = await import('../../src/js/pareto-view.js');
  const r3 = JSON.parse(fs.readFileSync(path.join(fx, 'tune-pareto3-result.json'), 'utf8'));
  const csv3 = fs.readFileSync(path.join(fx, 'tune-pareto3-history.csv'), 'utf8');
  const rows = paretoRows(r3, csv3), cols = objectiveColumns(r3), front = frontPoints(r3);
  const t = traces3d(rows, cols, front);
  const by = (n) => t.find((x) => x.name === n);
  assert.ok(t.every((x) => x.type === 'scatter3d'));
  assert.equal(by('every evaluation (training)').z.length + by('violates a constraint').z.length, r3.evaluations);
  assert.equal(by('violates a constraint').x.length, r3.history.filter((h) => !h.feasible).length);
  assert.deepEqual(by('front on training').z, front.map((p) => p.train[2]));
  assert.deepEqual(by('front on validation').x, front.map((p) => p.validation[0]));
  assert.equal(by('knee (suggested)').x.length, r3.knee ? 1 : 0);
});
