import { test } from 'node:test';
import assert from 'node:assert/strict';
import { valueAxis } from '../../src/js/plots.js';

test('valueAxis: log over more than a decade of positive values, else linear (no repeated rounded labels)', () => {
  assert.equal(valueAxis([0.001, 0.02, NaN]).type, 'log');
  assert.equal(valueAxis([2476, 2840, 2629]).type, 'linear', 'a compare\'s energies within 15% of each other');
  assert.equal(valueAxis([-1, 100]).type, 'linear');
  assert.equal(valueAxis([0, 5]).type, 'linear');
  assert.equal(valueAxis([3]).type, 'linear');
});
