import { test } from 'node:test';
import assert from 'node:assert/strict';
import { worstSoFar, setPointer, caseScenario, falsifyRows } from '../../src/js/falsify-view.js';

test('worstSoFar: running maximum over the finite values', () => {
  assert.deepEqual(worstSoFar([NaN, 2, 1, 3, NaN, 2.5]), [NaN, 2, 2, 3, 3, 3]);
});

test('setPointer: sets a member or an element, escaped keys, without touching the input', () => {
  const doc = { faults: [{ start: 1 }, { start: 2 }], 'a/b': { '~c': 0 } };
  const out = setPointer(setPointer(doc, '/faults/1/start', 7.5), '/a~1b/~0c', 3);
  assert.deepEqual(out, { faults: [{ start: 1 }, { start: 7.5 }], 'a/b': { '~c': 3 } });
  assert.equal(doc.faults[1].start, 2);
});

test('caseScenario: the spec scenario with the case values at the box paths', () => {
  const result = {
    spec: { scenario: { faults: [{ effectiveness: 0.5 }], disturbance: { amplitude: [0.1, 0.1] } },
            box: [{ path: '/faults/0/effectiveness' }, { path: '/disturbance/amplitude/1' }] },
  };
  const s = caseScenario(result, { values: { '/faults/0/effectiveness': 0.21, '/disturbance/amplitude/1': 0.49 } });
  assert.deepEqual(s, { faults: [{ effectiveness: 0.21 }], disturbance: { amplitude: [0.1, 0.49] } });
});

test('falsifyRows: one row per history entry, a missing value is NaN', () => {
  const rows = falsifyRows({ history: [{ evaluation: 0, value: 0.2, values: { '/x': 1 } }, { evaluation: 1, value: null, diverged: true }] });
  assert.equal(rows.length, 2);
  assert.equal(rows[0].value, 0.2);
  assert.ok(Number.isNaN(rows[1].value));
  assert.equal(rows[1].diverged, true);
});
