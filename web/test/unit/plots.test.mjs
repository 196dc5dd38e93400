import { test } from 'node:test';
import assert from 'node:assert/strict';
import { valueAxis, hoverValues, hoverShares, hoverColumns } from '../../src/js/plots.js';

test('valueAxis: log over more than a decade of positive values, else linear (no repeated rounded labels)', () => {
  assert.equal(valueAxis([0.001, 0.02, NaN]).type, 'log');
  assert.equal(valueAxis([2476, 2840, 2629]).type, 'linear', 'a compare\'s energies within 15% of each other');
  assert.equal(valueAxis([-1, 100]).type, 'linear');
  assert.equal(valueAxis([0, 5]).type, 'linear');
  assert.equal(valueAxis([3]).type, 'linear');
});

test('hover labels follow the page\'s number rule with the unit, not plotly\'s formats', () => {
  assert.deepEqual(hoverValues([6.8e-4, 0.0123456, 2.6e7, NaN], 'rad'), ['680·10⁻⁶ rad', '0.01235 rad', '26·10⁶ rad', '–']);
  assert.deepEqual(hoverValues(new Float64Array([1.5]), ''), ['1.5']);
  assert.deepEqual(hoverShares([0.5, 1 / 3]), ['50.0%', '33.3%']);
  assert.deepEqual(hoverColumns(['a', 'b'], [1, 2]), [['a', 1], ['b', 2]]);
});
