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

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { tuningWarnings, gainRows } from '../../src/js/compare-view.js';
import { campaignOfContenders } from '../../src/js/handoff.js';

const energy = JSON.parse(fs.readFileSync(path.join(path.dirname(fileURLToPath(import.meta.url)), '..', 'fixtures', 'compare-energy-result.json'), 'utf8'));

test('tuningWarnings: the real compare where pd\'s energy objective improves while its success falls, and only pd', () => {
  const w = tuningWarnings(energy.contenders);
  assert.deepEqual(w.map((x) => x.controller), ['pd']);
  assert.match(w[0].text, /^pd: tuning lowered the validation success rate from 16\.7% \(≥ 3\.0%\) to 0\.0% \(≥ 0\.0%\) while the objective improved \(2840 → 2629\)/);
  // A fall without an objective gain is said as such; a rise or no change is no warning.
  const val = (success_rate, objective) => ({ validation: { success_rate, objective } });
  const c = [{ controller: 'ntsmc', initial: val(0.455, 0.2), tuned: val(0.007, 0.3) }, { controller: 'aftc', initial: val(0.5, 1), tuned: val(0.5, 0.5) }];
  const w2 = tuningWarnings(c);
  assert.equal(w2.length, 1);
  assert.match(w2[0].text, /^ntsmc: tuning lowered the validation success rate from 45\.5% to 0\.7% and the objective did not improve/);
});

test('gainRows: every tuned gain of every contender, initial and tuned, with its search range', () => {
  const rows = gainRows(energy);
  const pd = energy.contenders.find((c) => c.controller === 'pd');
  assert.deepEqual(rows.filter((r) => r.controller === 'pd').map((r) => r.gain), energy.spec.contenders.find((c) => c.controller === 'pd').parameters.map((p) => p.name));
  const kp = rows.find((r) => r.controller === 'pd' && r.gain === 'kp');
  assert.equal(kp.initial, pd.initial.gains.kp);
  assert.equal(kp.tuned, pd.tuned.gains.kp);
  assert.equal(kp.low, 10);
  assert.equal(kp.scale, 'log');
});

test('campaignOfContenders: the compare campaign with every tuned contender as a named contender, on the validation count', () => {
  const spec = campaignOfContenders(energy);
  assert.deepEqual(spec.controllers.map((c) => c.name), ['aftc_tuned', 'pd_tuned']);
  for (const c of energy.contenders) {
    const named = spec.controllers.find((x) => x.type === c.controller);
    // A per-joint gain tuned as one value is that value on every joint.
    for (const [k, v] of Object.entries(c.tuned.gains)) assert.deepEqual([named.gains[k]].flat().every((x) => x === v), true, `${c.controller} ${k} at its tuned value`);
  }
  assert.equal(spec.samples, 12);
  assert.deepEqual(spec.dispersions, energy.spec.campaign.dispersions);
  assert.equal(energy.spec.campaign.controllers, undefined, 'the result is not changed');
});
