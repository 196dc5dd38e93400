// The views' opening sentences (verdict.js) on the real CLI's documents.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { registry, scenarioSchema } from './service-units.mjs';
import { setUnits } from '../../src/js/format.js';
import { requirement, successLower95, campaignVerdict, simulationVerdict, tuneVerdict, paretoVerdict, compareVerdict, falsifyVerdict, searchVersusSampling, reproductionVerdict, constraintClause, constraintCell } from '../../src/js/verdict.js';

const here = path.dirname(fileURLToPath(import.meta.url));
const fx = (n) => JSON.parse(fs.readFileSync(path.join(here, '..', 'fixtures', n), 'utf8'));

test('the requirement names the tolerance, the settle time and divergence', () => {
  assert.equal(requirement({ evaluation: { tolerance: 0.02, settle_time: 3 } }), 'error ≤ 0.02 rad after 3 s, no divergence');
  assert.equal(requirement(null), 'error ≤ 0.01 rad after 5 s, no divergence');
  assert.match(requirement({ evaluation: { within_velocity_limits: true } }), /joint speeds within limits/);
});

test('the one-sided 95% lower bound is Clopper–Pearson', () => {
  // 950 of 1000: 0.9371 (docs/optimizer.md); all of 59 runs: 0.05^(1/59).
  assert.ok(Math.abs(successLower95(950, 1000) - 0.9371) < 5e-4);
  assert.ok(Math.abs(successLower95(59, 59) - Math.pow(0.05, 1 / 59)) < 1e-9);
  assert.equal(successLower95(0, 10), 0);
});

test('a campaign: every controller with its rate, runs and lower bound', () => {
  const s = fx('campaign-summary.json');
  const v = campaignVerdict(s, s.spec.controllers);
  assert.match(v, /^aftc meets ‘error ≤ 0\.01 rad after 5 s, no divergence’ in 50\.0% of 40 runs \(≥ 3\d\.\d% at 95%\)/);
  assert.match(v, /ntsmc in 47\.5% of 40 runs/);
  assert.match(v, /Highest: aftc\.$/);
});

test('a tie at the highest rate names every controller at it', () => {
  const s = structuredClone(fx('campaign-summary.json'));
  s.controllers.ntsmc = { ...s.controllers.ntsmc, success_rate: s.controllers.aftc.success_rate };
  assert.match(campaignVerdict(s, s.spec.controllers), /Highest: aftc, ntsmc \(tied\)\.$/);
});

test('a rare-event campaign: the limit state with its unit and the probability with its interval', () => {
  const s = fx('campaign-subset-summary.json');
  const v = campaignVerdict(s, ['aftc', 'ntsmc']);
  assert.match(v, /‘max_error_after_settle > 0\.25 rad’/);
  assert.match(v, /ntsmc 0\.0017 \(95% interval \[200·10⁻⁶, 0\.015\], 280 simulations\)/);
});

test('one run: met or missed with the deciding figure, no confidence', () => {
  const m = fx('simulate-fault2-result.json').metrics;
  assert.match(simulationVerdict(m, null, 'aftc'), /^aftc meets .* 999·10⁻⁶ rad ≤ 0\.01 rad .*no confidence level/);
  assert.match(simulationVerdict({ ...m, success: false, max_error_after_settle: 0.3 }, { evaluation: { tolerance: 0.05 } }, 'ctc'), /^ctc misses ‘error ≤ 0\.05 rad.* 0\.3 rad > 0\.05 rad/);
  assert.match(simulationVerdict({ diverged: true, diverged_at: 7.5 }, null, 'pd'), /diverged at t = 7\.5 s/);
});

test('a tune: the change on validation and each constraint with its unit', () => {
  assert.match(tuneVerdict(fx('tune-result.json')), /0\.03918 rad → 0\.004369 rad on 1000 validation samples \(88\.8% lower\)/);
  const cons = { metric: 'max_torque', aggregate: 'quantile', alpha: 0.99, max: 80, value: 79, upper_95: 81.25, holds_with_confidence: false };
  const result = {
    controller: 'aftc', spec: { objective: { metric: 'max_error_after_settle', aggregate: 'cvar', alpha: 0.9 } },
    initial: { validation: { objective: 0.09 } },
    best: { validation: { objective: 0.05, samples: 300, runs: 300, successes: 240, success_rate: 0.8, constraints: [cons] } },
    improvement: { validation: 0.44, improved_on_validation: false, significant: true },
  };
  const v = tuneVerdict(result);
  assert.match(v, /^No improvement is claimed for aftc: .*a constraint does not hold with 95% confidence/);
  assert.match(v, /quantile\(0\.99\) of max_torque ≤ 80 N m blocked it: 95% bound 81\.25 N m, 1\.25 N m over the limit/);
  result.improvement.improved_on_validation = true;
  result.best.validation.constraints = [{ ...cons, upper_95: 79.5, holds_with_confidence: true }];
  assert.match(tuneVerdict(result), /^Tuning aftc improves .*significant at 95%.*holds with 95% confidence \(95% bound 79\.5 N m\)/);
  assert.match(constraintClause({ metric: 'max_torque', aggregate: 'quantile', alpha: 0.95, max: 80, value: 70, upper_95: null, holds_with_confidence: false }, 20),
    /20 validation samples are too few for a 95% bound \(it needs 59/);
});

test('a Pareto tune: the knee on validation with its constraints', () => {
  const v = paretoVerdict(fx('tune-pareto-result.json'));
  assert.match(v, /^8 front points for aftc; the suggested knee \(evaluation 19\) does not keep every constraint/);
  assert.match(v, /rad, mean of control_energy .* N² m² s/);
});

test('a comparison ranks by validation success and says which differences are significant', () => {
  const val = (rate, lo) => ({ validation: { success_rate: rate, success_lower_95: lo, samples: 100, runs: 100, feasible_with_confidence: true } });
  const v = compareVerdict({ contenders: [{ controller: 'pd', tuned: val(0.1, 0.05) }, { controller: 'aftc', tuned: val(0.8, 0.72) }],
    paired: [{ a: 'aftc', b: 'pd', gains: 'initial', significant: false }, { a: 'aftc', b: 'pd', gains: 'tuned', significant: true }] });
  assert.match(v, /over 100 validation samples.*1\. aftc 80\.0% \(≥ 72\.0%\), 2\. pd 10\.0% \(≥ 5\.0%\)/);
  assert.match(v, /aftc vs pd: significant\.$/);
  const constrained = compareVerdict({ spec: { constraints: [{ metric: 'max_torque', aggregate: 'quantile', alpha: 0.95, max: 80 }] },
    contenders: [{ controller: 'pd', tuned: val(0.1, 0.05) }] });
  assert.match(constrained, /tuned gains under quantile\(0\.95\) of max_torque ≤ 80 N m, which must hold with 95% confidence on validation \(≥: 95% lower bound\)/);
});

test('a worst-case search against the tolerance and random sampling', () => {
  const v = falsifyVerdict({ controller: 'aftc', metric: 'max_error_after_settle', evaluations: 10, spec: { scenario: {} },
    worst: { found: true, value: 0.035 }, random_sampling: { samples: 10, done: true, worst: { found: true, value: 0.025 } }, search_beat_sampling: true, margin: 0.01 });
  assert.match(v, /^Worst case of aftc in 10 evaluations and 10 random draws: max_error_after_settle 0\.035 rad: it breaks ‘error ≤ 0\.01 rad after 5 s, no divergence’ by 0\.025 rad; the search's worst case is the worse one: 0\.035 rad, 0\.01 rad above random sampling's 0\.025 rad/);
});

test('falsify headline: random sampling found the worse case (the issue\'s 0.227 against 0.137): named, positive difference, in the unit', () => {
  const result = { controller: 'aftc', metric: 'max_error_after_settle', evaluations: 200, spec: { scenario: {} },
    worst: { found: true, value: 0.137 }, random_sampling: { samples: 200, done: true, worst: { found: true, value: 0.227 } },
    search_beat_sampling: false, margin: 0.137 - 0.227 };
  const vs = searchVersusSampling(result);
  assert.equal(vs.winner, 'sampling');
  assert.equal(vs.worst, 0.227);
  assert.equal(vs.text, "random sampling's worst case is the worse one: 0.227 rad, 0.09 rad above the search's 0.137 rad");
  assert.doesNotMatch(vs.text, /-|−/, 'no sign to decode');
  // The headline's worst case is the worse of the two, judged against the tolerance.
  assert.match(falsifyVerdict(result), /max_error_after_settle 0\.227 rad: it breaks ‘error ≤ 0\.01 rad after 5 s, no divergence’ by 0\.217 rad; random sampling's worst case is the worse one/);
});

test('falsify headline: a tie, a metric without a unit, and no baseline', () => {
  const base = { controller: 'pd', metric: 'b_hat_final', evaluations: 4, spec: { scenario: {} }, worst: { found: true, value: 0.5 } };
  assert.equal(searchVersusSampling({ ...base, random_sampling: { samples: 4, worst: { found: true, value: 0.5 } } }).winner, 'tie');
  const s = searchVersusSampling({ ...base, random_sampling: { samples: 4, worst: { found: true, value: 0.25 } } });
  assert.equal(s.text, "the search's worst case is the worse one: 0.5, 0.25 above random sampling's 0.25");
  const none = searchVersusSampling({ ...base, random_sampling: { samples: 0, worst: { found: false } } });
  assert.equal(none.winner, null);
  assert.match(falsifyVerdict({ ...base, random_sampling: { samples: 0, worst: { found: false } } }), /^Worst case of pd in 4 evaluations: b_hat_final 0\.5; not compared with random sampling/);
});

test('the reproduction counts the agreeing runs', () => {
  const rows = fx('reproduction.json').map((r) => ({ ...r, holds: r.claim_holds }));
  const agree = rows.filter((r) => r.holds).length;
  assert.match(reproductionVerdict(rows), new RegExp(`^${agree} of 9 runs agree`));
});

test('the verdicts take units and defaults from the service, never their own', () => {
  // A service that stated other units and defaults: the sentences follow it.
  const schema = structuredClone(scenarioSchema);
  const ev = schema.properties.evaluation.properties;
  Object.assign(ev.tolerance, { 'x-unit': 'mrad', default: 0.02 });
  Object.assign(ev.settle_time, { 'x-unit': 'ms', default: 4000 });
  const reg = structuredClone(registry);
  for (const m of reg.metrics) if (m.name === 'max_error_after_settle') m.unit = 'mrad';
  for (const m of reg.metrics) if (m.name === 'diverged_at') m.unit = 'ms';
  setUnits(reg, schema);
  try {
    assert.equal(requirement(null), 'error ≤ 0.02 mrad after 4000 ms, no divergence');
    assert.match(simulationVerdict({ success: true, max_error_after_settle: 0.001 }, null, 'aftc'), /max error after settling 0\.001 mrad ≤ 0\.02 mrad/);
    assert.match(simulationVerdict({ diverged: true, diverged_at: 7.5 }, null, 'pd'), /diverged at t = 7\.5 ms/);
    const f = { controller: 'aftc', metric: 'max_error_after_settle', evaluations: 3, spec: { scenario: {} }, worst: { found: true, value: 0.05 } };
    assert.match(falsifyVerdict(f), /breaks ‘error ≤ 0\.02 mrad after 4000 ms, no divergence’ by 0\.03 mrad/);
    assert.doesNotMatch([requirement(null), simulationVerdict({ diverged: true, diverged_at: 1 }, null, 'pd'), falsifyVerdict(f)].join(' '), /\brad\b| s\b/);
    // Without the service: no unit rather than a guess, and the paper's defaults.
    setUnits(null, null);
    assert.equal(requirement(null), 'error ≤ 0.01 after 5, no divergence');
  } finally {
    setUnits(registry, scenarioSchema);
  }
});

test('a disagreement with the source carries its measured reason', () => {
  const rows = [{ scenario: 'fault1', controller: 'ntsmc', holds: false }, { scenario: 'healthy', controller: 'aftc', holds: true },
    { scenario: 'fault2', controller: 'ctc', holds: false }];
  const v = reproductionVerdict(rows);
  assert.match(v, /^1 of 3 runs agree/);
  assert.match(v, /max error after settling < 0\.01 rad/);
  assert.match(v, /disagree: fault1\/ntsmc \(the source reports instability; .*exact model.*\); fault2\/ctc \(no reason recorded\)\.$/);
});

test('a constraint in a table cell: value, bound, held or why not', () => {
  const q = { metric: 'max_torque', aggregate: 'quantile', alpha: 0.99, max: 80 };
  assert.equal(constraintCell({ ...q, value: 78.944, upper_95: 79.6926, holds_with_confidence: true }), '78.94 (bound 79.69) ✔ holds');
  assert.equal(constraintCell({ ...q, value: 79, upper_95: 82.5, holds_with_confidence: false }), '79 (bound 82.5) ✘ not held');
  assert.equal(constraintCell({ ...q, value: 46.458, upper_95: null, holds_with_confidence: false }), '46.46 ✘ not confirmed (too few samples for a 95% bound)');
  assert.equal(constraintCell({ metric: 'success', aggregate: 'mean', min: 0.5, value: 0.6, holds_with_confidence: true }), '0.6 ✔ holds');
  assert.equal(constraintCell(undefined), '–');
});
