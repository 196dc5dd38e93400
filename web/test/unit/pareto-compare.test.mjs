import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { contenderFronts, paretoCompareVerdict } from '../../src/js/pareto-compare.js';
import './service-units.mjs';

// The real CLI's compare with objectives (fixtures/make-pareto-fixture.sh).
const fx = path.join(path.dirname(fileURLToPath(import.meta.url)), '..', 'fixtures');
const result = JSON.parse(fs.readFileSync(path.join(fx, 'compare-pareto-result.json'), 'utf8'));

test('contenderFronts: every contender\'s front, its combined points marked', () => {
  const fronts = contenderFronts(result);
  assert.equal(fronts.length, result.contenders.length);
  fronts.forEach((f, k) => {
    assert.equal(f.controller, result.contenders[k].controller);
    assert.equal(f.front.length, result.contenders[k].pareto.length);
  });
  const marked = fronts.flatMap((f) => f.front.filter((p) => p.combined).map((p) => [f.index, p.index]));
  assert.deepEqual(marked, result.combined.points.map((p) => [p.contender_index, p.point]));
  // A combined point's objectives are its front point's training values.
  for (const p of result.combined.points) assert.deepEqual(fronts[p.contender_index].front[p.point].train, p.objectives);
});

test('paretoCompareVerdict: the combined front\'s size and each contender\'s share', () => {
  const v = paretoCompareVerdict(result);
  assert.match(v, new RegExp(`^Combined front of ${result.contenders.length} contenders on the same training samples: ${result.combined.points.length} points, `));
  for (const c of result.combined.per_contender) assert.ok(v.includes(`${c.controller} ${c.combined_points} (hypervolume`), c.controller);
  assert.equal(paretoCompareVerdict({ combined: { per_contender: [] } }), 'No contender ran: no fronts to compare.');
});
