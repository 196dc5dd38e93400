import { test } from 'node:test';
import assert from 'node:assert/strict';
import { compareHistory } from '../../src/js/compare-view.js';

test('compare history: rows grouped by contender in order, numbers and booleans read', () => {
  const csv = 'contender,evaluation,objective,feasible,success_rate,seconds\n' +
    'aftc,0,0.5,true,0.25,0.1\naftc,1,0.25,false,0.5,0.2\npd,0,0.75,true,,0.3\n';
  const h = compareHistory(csv);
  assert.deepEqual([...h.keys()], ['aftc', 'pd']);
  assert.deepEqual(h.get('aftc').map((r) => [r.evaluation, r.objective, r.feasible]), [[0, 0.5, 1], [1, 0.25, 0]]);
  assert.equal(h.get('pd')[0].contender, 'pd');
  assert.ok(Number.isNaN(h.get('pd')[0].success_rate));
  assert.equal(compareHistory('').size, 0);
});
