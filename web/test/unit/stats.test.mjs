import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { ecdf, decimate, bestSoFar, bestSoFarPerRound, binIndex, robustnessMap, mapBins } from '../../src/js/stats.js';
import { csvObjects } from '../../src/js/csv.js';

const fixture = (n) => fs.readFileSync(new URL(`../fixtures/${n}`, import.meta.url), 'utf8');

test('ecdf: sorted finite values over all runs', () => {
  const { x, y } = ecdf([3, NaN, 1, 2], 4);
  assert.deepEqual(x, [1, 2, 3]);
  assert.deepEqual(y, [0.25, 0.5, 0.75]);
});

test('decimate keeps the first, last and every bucket extreme', () => {
  const n = 10001;
  const t = Array.from({ length: n }, (_, i) => i);
  const y = t.map((i) => (i === 4321 ? 100 : i === 777 ? -50 : Math.sin(i / 100)));
  const d = decimate(t, [y], 500);
  assert.ok(d.t.length <= 3 * 500 + 1 && d.t.length < n);
  assert.equal(d.t[0], 0);
  assert.equal(d.t[d.t.length - 1], n - 1);
  assert.ok(d.ys[0].includes(100) && d.ys[0].includes(-50));
  assert.deepEqual(d.t, [...d.t].sort((a, b) => a - b));
  const short = decimate([0, 1], [[1, 2]], 500);
  assert.deepEqual(short.t, [0, 1]);
});

test('best so far', () => {
  assert.deepEqual(bestSoFar([NaN, 3, 4, 2, 5, 1]).slice(1), [3, 3, 2, 2, 1]);
});

test('best so far restarts with each round', () => {
  assert.deepEqual(bestSoFarPerRound([3, 2, 5, 4, 6, 1], [0, 0, 1, 1, 2, 2]), [3, 2, 5, 4, 6, 1]);
  assert.deepEqual(bestSoFarPerRound([3, 4, 2], [undefined, undefined, undefined]), [3, 3, 2]);  // no rounds: one run
});

test('bin index: edges, top edge in the last bin, log spacing', () => {
  assert.equal(binIndex(0.2, 0.2, 1, 12), 0);
  assert.equal(binIndex(1, 0.2, 1, 12), 11);
  assert.equal(binIndex(0.61, 0.2, 1, 2), 1);
  assert.equal(binIndex(10, 1, 100, 2, true), 1);
  assert.equal(binIndex(9.9, 1, 100, 2, true), 0);
});

test('robustness map from samples.csv equals the summary\'s own map', () => {
  const summary = JSON.parse(fixture('campaign-summary.json'));
  const rows = csvObjects(fixture('campaign-samples.csv'));
  const ranges = Object.fromEntries(summary.spec.dispersions.map((d) => [d.path, { low: d.low, high: d.high }]));
  for (const c of summary.spec.controllers) {
    const own = summary.controllers[c].robustness_map;
    const mine = robustnessMap(rows, c, own.x.path, own.y.path, own.x.bins, ranges);
    assert.deepEqual(mine.bins.map((col) => col.map((b) => [b.count, b.successes])), own.bins.map((col) => col.map((b) => [b.count, b.successes])), c);
    mine.x.edges.forEach((e, k) => assert.ok(Math.abs(e - own.x.edges[k]) < 1e-12));
  }
});

test('the robustness map has about ten samples per bin', () => {
  assert.equal(mapBins(40), 2);     // 4 cells of 10
  assert.equal(mapBins(1000), 10);  // 100 cells of 10
  assert.equal(mapBins(5), 2);      // never fewer than 2 × 2
  assert.equal(mapBins(1e6), 12);   // never more than 12 × 12
});
