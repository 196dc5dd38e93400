// The first sentence of every job view: the requirement with its numbers and
// the answer with its confidence, built from the document the view loads.
// No DOM: unit-tested in Node (test/unit/verdict.test.mjs).
import { num, pct, metricUnit, fieldUnit, fieldDefault, aggregateName, sci, interval, quantity as withUnit } from './format.js';
import { clopperPearson } from './stats.js';
import { CLAIM_TOLERANCE, disagreement } from './claims.js';

// The scenario's success rule (docs/scenario.md, `evaluation`): max |e_i| after
// settle_time within tolerance, no divergence, and with within_velocity_limits
// every joint within its velocity limit. The defaults and units are the
// scenario schema's (units.js loads it; 0.01 rad and 5 s are the paper's, for
// a page without it).
export const tolerance = (scenario) => scenario?.evaluation?.tolerance ?? fieldDefault('/evaluation/tolerance', 0.01);
export const settleTime = (scenario) => scenario?.evaluation?.settle_time ?? fieldDefault('/evaluation/settle_time', 5);
export const toleranceUnit = () => fieldUnit('/evaluation/tolerance');
const timeUnit = () => fieldUnit('/evaluation/settle_time');
export function requirement(scenario) {
  const ev = scenario?.evaluation || {};
  return `error ≤ ${withUnit(tolerance(scenario), toleranceUnit())} after ${withUnit(settleTime(scenario), timeUnit())}, no divergence${ev.within_velocity_limits ? ', joint speeds within limits' : ''}`;
}

// The one-sided 95% lower bound of a success probability, as the tuner reports
// it (Clopper–Pearson, docs/optimizer.md "Confidence"): the lower end of the
// two-sided 90% interval.
export function successLower95(successes, runs) {
  if (!(runs > 0)) return NaN;
  if (successes <= 0) return 0;
  return clopperPearson(successes, runs, 0.90)[0];
}

// "aftc meets ‘error ≤ 0.01 rad after 5 s, no divergence’ in 50.0% of 40 runs (≥ 36.3% at 95%)".
export function successClause(name, { successes, runs, success_rate: rate, success_lower_95: given }) {
  const lo = Number.isFinite(given) ? given : successLower95(successes, runs);
  return `${name} in ${pct(rate)} of ${runs} runs (≥ ${pct(lo)} at 95%)`;
}

// A single run: met or missed, with the figure that decides; one run carries no confidence.
export function simulationVerdict(metrics, scenario, controller) {
  const who = controller || scenario?.controller?.type || (scenario ? 'aftc' : 'the controller');  // aftc: the scenario's default law
  const req = `‘${requirement(scenario)}’`;
  if (!metrics) return `Requirement ${req}: this run's metrics are not in its document.`;
  const tol = tolerance(scenario);
  if (metrics.diverged) return `${who} misses ${req} in this run: it diverged${Number.isFinite(metrics.diverged_at) ? ` at t = ${withUnit(metrics.diverged_at, metricUnit('diverged_at'))}` : ''} (one run, no confidence level: a campaign gives one).`;
  const e = metrics.max_error_after_settle;
  const ok = metrics.success ?? (e <= tol);
  return `${who} ${ok ? 'meets' : 'misses'} ${req} in this run: max error after settling ${withUnit(e, metricUnit('max_error_after_settle'))} ${e <= tol ? '≤' : '>'} ${withUnit(tol, toleranceUnit())}` +
    `${ok || e > tol ? '' : ' (another condition failed)'} (one run, no confidence level: a campaign gives one).`;
}

// A campaign: per controller the share of runs that meet the rule; with a
// rare-event estimator, the failure probability of its limit state instead.
export function campaignVerdict(summary, ctrls) {
  const C = summary.controllers || {};
  const scenario = summary.spec?.scenario;
  if (summary.reliability) {
    const parts = ctrls.filter((c) => summary.reliability[c]).map((c) => {
      const rel = summary.reliability[c];
      return `${c} ${sci(rel.failure_probability)} (95% interval ${interval([rel.ci95?.[0] ?? 0, rel.ci95?.[1] ?? 1], sci)}, ${rel.simulations} simulations)`;
    });
    const ls = summary.reliability[ctrls.find((c) => summary.reliability[c])]?.limit_state || {};
    const u = metricUnit(ls.metric);
    return `Failure ‘${ls.metric} > ${num(ls.threshold)}${u ? ' ' + u : ''}’ has probability ${parts.join('; ')}.`;
  }
  const known = ctrls.filter((c) => C[c] && C[c].runs > 0);
  if (!known.length) return `Requirement ‘${requirement(scenario)}’: no run finished.`;
  const [first, ...rest] = known;
  // Every controller at the highest rate is named: a tie has no single best.
  const top = Math.max(...known.map((c) => C[c].success_rate));
  const best = known.filter((c) => C[c].success_rate === top);
  return `${successClause(`${first} meets ‘${requirement(scenario)}’`, C[first])}` +
    rest.map((c) => `; ${successClause(c, C[c])}`).join('') +
    (known.length > 1 ? `. Highest: ${best.join(', ')}${best.length > 1 ? ' (tied)' : ''}.` : '.');
}

// A constraint as written: "quantile(0.99) of max_torque ≤ 80 N m".
export function constraintName(c) {
  const u = metricUnit(c.metric);
  const bound = c.max !== undefined && c.max !== null ? `≤ ${withUnit(c.max, u)}` : `≥ ${withUnit(c.min, u)}`;
  return `${aggregateName(c)} ${bound}`;
}

// Samples a one-sided 95% order-statistic bound on the α-quantile needs (docs/optimizer.md).
const samplesForBound = (alpha, isMax) => Math.ceil(Math.log(0.05) / Math.log(isMax ? alpha : 1 - alpha));

// Why a constraint does or does not hold with 95% confidence, with its unit.
export function constraintClause(c, samples) {
  const u = metricUnit(c.metric);
  const isMax = c.max !== undefined && c.max !== null;
  const limit = isMax ? c.max : c.min;
  const bound = isMax ? c.upper_95 : c.lower_95;
  const hasBound = c.aggregate === 'quantile';
  if (c.holds_with_confidence) {
    return `${constraintName(c)} holds with 95% confidence (${hasBound && Number.isFinite(bound) ? `95% bound ${withUnit(bound, u, 4)}` : `value ${withUnit(c.value, u, 4)}`})`;
  }
  if (hasBound && (bound === null || bound === undefined)) {
    return `${constraintName(c)} is not confirmed: ${samples ?? 'the'} validation samples are too few for a 95% bound (it needs ${samplesForBound(c.alpha, isMax)}; estimate ${withUnit(c.value, u, 4)})`;
  }
  const v = hasBound ? bound : c.value;
  const by = Math.abs(v - limit);
  return `${constraintName(c)} blocked it: ${hasBound ? '95% bound' : 'value'} ${withUnit(v, u, 4)}, ${withUnit(by, u, 3)} ${isMax ? 'over' : 'under'} the limit`;
}

const constraintsOf = (f) => (Array.isArray(f?.constraints) ? f.constraints.filter((c) => c && typeof c === 'object') : []);

// A constraint's validation figures for a table cell, under a header that
// names it (constraintName): "78.94 (bound 79.69) ✔ holds".
export function constraintCell(c) {
  if (!c) return '–';
  const bound = c.upper_95 ?? c.lower_95;
  if (c.aggregate === 'quantile' && !Number.isFinite(bound) && !c.holds_with_confidence) return `${num(c.value, 4)} ✘ not confirmed (too few samples for a 95% bound)`;
  return `${num(c.value, 4)}${Number.isFinite(bound) ? ` (bound ${num(bound, 4)})` : ''} ${c.holds_with_confidence ? '✔ holds' : '✘ not held'}`;
}

// A single-objective tune: whether the improvement and each constraint hold with 95% confidence on validation.
export function tuneVerdict(result) {
  const spec = result.spec || {};
  const obj = spec.objective || {};
  const u = metricUnit(obj.metric);
  const who = result.controller || spec.controller || 'the controller';
  const vi = result.initial?.validation, vb = result.best?.validation;
  const objective = aggregateName(obj);
  if (!vb) return `${who}'s tuned gains were not validated (${result.validation?.note || 'no validation samples'}): no improvement is claimed.`;
  const n = vb.samples ?? vb.runs ?? result.validation?.samples ?? spec.validation_samples;
  const imp = result.improvement;
  const rel = typeof imp === 'number' ? imp : imp?.validation;
  const change = `${objective} ${withUnit(vi?.objective, u, 4)} → ${withUnit(vb.objective, u, 4)} on ${n ?? '–'} validation samples` +
    (Number.isFinite(rel) ? ` (${pct(Math.abs(rel))} ${rel >= 0 ? 'lower' : 'higher'})` : '');
  const cons = constraintsOf(vb);
  const blocked = cons.filter((c) => !c.holds_with_confidence);
  const claimed = typeof imp === 'object' && imp ? imp.improved_on_validation : undefined;
  const significant = typeof imp === 'object' && imp ? imp.significant : undefined;
  let head;
  if (claimed === true) head = `Tuning ${who} improves ${change}, significant at 95% (paired), and every constraint holds with 95% confidence`;
  else if (claimed === false) {
    const why = significant === false ? 'the paired difference is not significant at 95%' : blocked.length ? 'a constraint does not hold with 95% confidence' : (imp?.verdict || 'the objective is not lower');
    head = `No improvement is claimed for ${who}: ${change}, but ${why}`;
  } else head = `Tuning ${who}: ${change} (no paired confidence in this result)`;
  const lower = Number.isFinite(vb.success_lower_95) ? vb.success_lower_95
    : Number.isFinite(vb.successes) && vb.runs > 0 ? successLower95(vb.successes, vb.runs)
      : n > 0 && Number.isFinite(vb.success_rate) ? successLower95(Math.round(vb.success_rate * n), n) : NaN;
  const success = Number.isFinite(vb.success_rate) ? `; success ${pct(vb.success_rate)}${Number.isFinite(lower) ? ` (≥ ${pct(lower)} at 95%)` : ''}` : '';
  const consText = cons.length ? `; ${cons.map((c) => constraintClause(c, n)).join('; ')}` : '';
  return `${head}${success}${consText}.`;
}

// A Pareto tune: the knee's validation figures and whether its constraints hold.
export function paretoVerdict(result) {
  const front = result.pareto || [];
  const knee = front.find((p) => p.knee) || front[result.knee?.index] || front[0];
  const who = result.controller || result.spec?.controller || 'the controller';
  if (!knee) return `The tune of ${who} found no front.`;
  const v = knee.validation;
  const head = `${front.length} front points for ${who}; the suggested knee (evaluation ${knee.evaluation})`;
  if (!v) return `${head} was not validated: nothing is claimed.`;
  const objs = (v.objectives || []).map((o) => `${aggregateName(o)} ${withUnit(o.value, metricUnit(o.metric), 4)}`).join(', ');
  const cons = constraintsOf(v);
  const n = v.samples ?? v.runs;
  const verdict = v.feasible_with_confidence ? 'keeps every constraint with 95% confidence' : 'does not keep every constraint with 95% confidence';
  return `${head} ${verdict} on ${n} validation samples: ${objs}; success ${pct(v.success_rate)} (≥ ${pct(v.success_lower_95)} at 95%)` +
    `${cons.length ? '; ' + cons.map((c) => constraintClause(c, n)).join('; ') : ''}.`;
}

// A compare job: contenders ranked by success on the validation samples (tuned gains), with the paired tests.
export function compareVerdict(result) {
  const cs = (result.contenders || []).filter((c) => c.tuned?.validation);
  if (!cs.length) return 'No contender was validated: no ranking.';
  const ranked = [...cs].sort((a, b) => (b.tuned.validation.success_rate ?? -1) - (a.tuned.validation.success_rate ?? -1));
  const scenario = result.spec?.campaign?.scenario;
  const n = ranked[0].tuned.validation.samples ?? ranked[0].tuned.validation.runs;
  const list = ranked.map((c, i) => {
    const v = c.tuned.validation;
    return `${i + 1}. ${c.controller} ${pct(v.success_rate)} (≥ ${pct(v.success_lower_95 ?? successLower95(v.successes, v.runs))})${v.feasible_with_confidence === false ? ' (a constraint not held)' : ''}`;
  }).join(', ');
  // The constraints every contender was tuned under, as written: what "not held" refers to.
  const cons = constraintsOf(result.spec);
  const under = cons.length ? ` under ${cons.map(constraintName).join(' and ')}, which must hold with 95% confidence on validation` : '';
  const pairs = (result.paired || []).filter((p) => p.gains === 'tuned' || p.gains === undefined);
  const tests = pairs.map((p) => `${p.a} vs ${p.b}: ${p.significant ? 'significant' : 'not significant'}`).join('; ');
  return `Ranking by success on ‘${requirement(scenario)}’ over ${n} validation samples, tuned gains${under} (≥: 95% lower bound): ${list}` +
    `${tests ? `. Paired objective difference at 95%: ${tests}` : ''}.`;
}

// Which of the search and random sampling (as many draws as the search's
// evaluations) found the worse case of the maximised metric, and by how much,
// in the metric's unit: {winner: 'search' | 'sampling' | 'tie' | null, worst,
// text}; `worst` is the larger value of the two (the search's alone when
// sampling found nothing or did not run).
export function searchVersusSampling(result) {
  const metric = result.metric || result.spec?.metric || 'metric';
  const u = metricUnit(metric);
  const s = result.worst, r = result.random_sampling?.worst;
  const found = (c) => c?.found && Number.isFinite(c.value);
  if (!found(s) || !found(r)) {
    const text = !found(s) ? 'the search found no case' : 'not compared with random sampling (it found no case or did not run)';
    return { winner: null, worst: found(s) ? s.value : found(r) ? r.value : NaN, text };
  }
  const diff = s.value - r.value;
  if (diff === 0) return { winner: 'tie', worst: s.value, text: `the search's and random sampling's worst cases are equally bad (${withUnit(s.value, u, 4)})` };
  const by = withUnit(Math.abs(diff), u, 3);
  return diff > 0
    ? { winner: 'search', worst: s.value, text: `the search's worst case is the worse one: ${withUnit(s.value, u, 4)}, ${by} above random sampling's ${withUnit(r.value, u, 4)}` }
    : { winner: 'sampling', worst: r.value, text: `random sampling's worst case is the worse one: ${withUnit(r.value, u, 4)}, ${by} above the search's ${withUnit(s.value, u, 4)}` };
}

// A worst-case search: the worst case of both against the requirement, and which found it.
export function falsifyVerdict(result) {
  const metric = result.metric || result.spec?.metric || 'metric';
  const u = metricUnit(metric);
  const scenario = result.spec?.scenario;
  const w = result.worst;
  const who = result.controller || scenario?.controller?.type || 'the controller';
  if (!w?.found) return `The search found no case for ${who}.`;
  const vs = searchVersusSampling(result);
  const worst = vs.winner === 'sampling' ? result.random_sampling.worst : w;
  const tol = tolerance(scenario);
  const against = metric === 'max_error_after_settle'
    ? (worst.value > tol ? `: it breaks ‘${requirement(scenario)}’ by ${withUnit(worst.value - tol, u)}` : `: within ‘${requirement(scenario)}’ (margin ${withUnit(tol - worst.value, u)})`)
    : '';
  const n = result.random_sampling?.samples;
  return `Worst case of ${who} in ${result.evaluations ?? '–'} evaluations${n > 0 ? ` and ${n} random draws` : ''}: ${metric} ${withUnit(worst.value, u, 4)}${worst.metrics?.diverged ? ' (diverged)' : ''}${against}; ${vs.text} (a search gives no confidence level).`;
}

// The reproduction: how many of the paper's runs agree with the source's claims
// (claims.js: "error within 0.01 rad" is max error after settling < 0.01 rad, no divergence),
// with the reason of each disagreement the reproduction knows.
// rows: [{scenario, controller, holds}] with holds true/false, or null when not judged yet.
export function reproductionVerdict(rows) {
  const judged = rows.filter((r) => r.holds !== null && r.holds !== undefined);
  if (!judged.length) return 'No run of the paper\'s 3 × 3 table has finished yet: nothing to compare with the source\'s claims.';
  const agree = judged.filter((r) => r.holds).length;
  const off = judged.filter((r) => !r.holds).map((r) => {
    const why = disagreement(r.scenario, r.controller);
    return `${r.scenario}/${r.controller}${why ? ` (${why.short})` : ' (no reason recorded)'}`;
  });
  return `${agree} of ${judged.length} runs agree with the source's claims (‘error within 0.01 rad’: max error after settling < ${withUnit(CLAIM_TOLERANCE, metricUnit('max_error_after_settle'))}, no divergence; ` +
    `each a single nominal run, no confidence level)${off.length ? `; disagree: ${off.join('; ')}` : ''}.`;
}
