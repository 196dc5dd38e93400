// A fair comparison (`ftclab compare`, job kind compare): per contender the
// objective per evaluation with the best feasible so far, overlaid ECDFs of
// the objective metric on the shared validation samples (initial dashed,
// tuned solid), the contenders' table, the paired table and the verdicts.
import { h, table, section, verdictLine } from './dom.js';
import { compareVerdict, tolerance, toleranceUnit, constraintName, constraintCell } from './verdict.js';
import { num, pct, metricUnit, duration, withUnitLabel, quantity } from './format.js';
import { plotBox, render, color, thresholdMark, valueAxis, hoverValues, hoverColumns } from './plots.js';
import { bestSoFar, ecdf } from './stats.js';
import { csvObjects, cellNumber } from './csv.js';
import { links } from './api.js';
import { downloads, linkDownload } from './download.js';
import { openInSubmit, campaignOfContenders } from './handoff.js';
import { paretoCompareView } from './pareto-compare.js';

// history.csv of a compare job: contender,evaluation,objective,feasible,success_rate,seconds.
export function compareHistory(csvText) {
  const byContender = new Map();
  if (!csvText) return byContender;
  for (const r of csvObjects(csvText)) {
    const row = Object.fromEntries(Object.entries(r).map(([k, v]) => [k, k === 'contender' ? v : cellNumber(v)]));
    if (!byContender.has(row.contender)) byContender.set(row.contender, []);
    byContender.get(row.contender).push(row);
  }
  return byContender;
}

// What tuning did to each contender's validation success: a warning where it
// fell (the objective is a proxy; the requirement is what counts), saying
// whether the objective improved meanwhile. [{controller, text}]
export function tuningWarnings(contenders) {
  const out = [];
  for (const c of contenders || []) {
    const a = c.initial?.validation, b = c.tuned?.validation;
    if (!a || !b || !Number.isFinite(a.success_rate) || !Number.isFinite(b.success_rate) || !(b.success_rate < a.success_rate)) continue;
    const objBetter = Number.isFinite(a.objective) && Number.isFinite(b.objective) && b.objective < a.objective;
    out.push({ controller: c.controller, text:
      `${c.controller}: tuning lowered the validation success rate from ${success(a)} to ${success(b)}` +
      (objBetter ? ` while the objective improved (${num(a.objective, 4)} → ${num(b.objective, 4)}): the objective rewards what the requirement does not; ` +
        'tune on a success-related objective or add a constraint' : ` and the objective did not improve (${num(a.objective, 4)} → ${num(b.objective, 4)})`) +
      '; its initial gains are the better choice on these samples.' });
  }
  return out;
}

// Every tuned gain of every contender: initial, tuned and the search range.
export function gainRows(result) {
  const specs = result.spec?.contenders || [];
  return (result.contenders || []).flatMap((c) => {
    const params = (specs.find((s) => s.controller === c.controller)?.parameters) || Object.keys(c.tuned?.gains || {}).map((name) => ({ name }));
    return params.map((p) => ({ controller: c.controller, gain: p.name, initial: c.initial?.gains?.[p.name], tuned: c.tuned?.gains?.[p.name],
      low: p.low, high: p.high, scale: p.scale || 'linear' }));
  });
}

const success = (f) => (f ? `${pct(f.success_rate)}${Number.isFinite(f.success_lower_95) ? ` (≥ ${pct(f.success_lower_95)})` : ''}` : '–');

export function compareView(job, result, csvText) {
  if (result.combined) return paretoCompareView(job, result);  // with "objectives": the fronts
  const plots = [];
  const contenders = result.contenders || [];
  const names = contenders.map((c) => c.controller);
  const obj = result.spec?.objective || {};
  const metric = obj.metric || 'objective metric';
  const objName = `${obj.aggregate || ''}${obj.alpha != null ? '(' + obj.alpha + ')' : ''} of ${metric}`;
  const wrap = h('div.compare-view');
  wrap.append(verdictLine(compareVerdict(result)));
  wrap.append(h('p.summary-line', `${names.length} contenders (${names.join(', ')}) · ${result.evaluations ?? '–'} evaluations · `,
    `${result.simulations ?? '–'} simulations · ${duration(result.wall_s)} wall${result.cancelled ? ' · cancelled: the contenders that finished' : ''}`));
  wrap.append(downloads(
    linkDownload('result.json', links.result(job.id), `compare-${job.id}-result.json`),
    linkDownload('history.csv', links.historyCsv(job.id), `compare-${job.id}-history.csv`)));

  const verdicts = result.verdict || [];
  wrap.append(section('Verdicts (tuned gains, validation samples, 95% confidence)',
    verdicts.length ? h('ul', { 'data-role': 'verdicts' }, verdicts.map((v) => h('li', v))) : h('p.muted', 'no pair was validated')));

  const warnings = tuningWarnings(contenders);
  if (warnings.length) wrap.append(h('div.warning', { role: 'alert', 'data-role': 'tuning-warnings' }, h('strong', 'Tuning made a contender worse: '),
    h('ul', warnings.map((w) => h('li', { 'data-controller': w.controller }, w.text)))));

  // The gains: initial and tuned, and one campaign that runs every tuned contender.
  const gains = gainRows(result);
  const use = h('button', { type: 'button', 'data-role': 'use-gains' }, 'Use these gains');
  use.addEventListener('click', () => openInSubmit('montecarlo', campaignOfContenders(result), `tuned contenders of compare job ${job.id}`));
  wrap.append(section('Gains, initial → tuned',
    h('div.scroll-x', table(['controller', 'gain', 'initial', 'tuned', 'tuned / initial', 'search range'],
      gains.map((g) => [g.controller, g.gain, num(g.initial, 4), num(g.tuned, 4),
        Number.isFinite(g.initial) && Number.isFinite(g.tuned) && g.initial !== 0 ? `×${num(g.tuned / g.initial, 3)}` : '–',
        Number.isFinite(g.low) ? `[${num(g.low, 3)}, ${num(g.high, 3)}]${g.scale === 'log' ? ' log' : ''}` : '–']), 'data compact gains')),
    h('p', use, h('span.muted', ` opens Submit with a campaign (montecarlo) spec: the compare's campaign on ${result.spec?.validation_samples ?? 'its'} samples with every tuned contender as a named contender (${contenders.map((c) => c.contender?.name).filter(Boolean).join(', ')}), all of its type's gains`))));

  // Each constraint on validation with the tuned gains: its value, 95% bound and whether it holds.
  const constraints = Array.isArray(result.spec?.constraints) ? result.spec.constraints : [];
  wrap.append(section(`Contenders: validation ${objName}, initial → tuned (same training samples, same budget, same validation samples)`,
    h('div.scroll-x', table(['controller', 'evaluations', 'stop', withUnitLabel('initial objective', metricUnit(metric)), withUnitLabel('tuned objective', metricUnit(metric)), 'initial success', 'tuned success',
      ...constraints.map((c) => `tuned: ${constraintName(c)}`), 'constraints hold (95%)'],
    contenders.map((c) => [c.controller, String(c.evaluations ?? '–'), c.termination?.reason ?? '–',
      num(c.initial?.validation?.objective, 4), num(c.tuned?.validation?.objective, 4),
      success(c.initial?.validation), success(c.tuned?.validation),
      ...constraints.map((_, k) => constraintCell(c.tuned?.validation?.constraints?.[k])),
      c.tuned?.validation ? (c.tuned.validation.feasible_with_confidence ? 'yes' : 'no') : '–']), 'data compact'))));

  // Convergence per contender.
  const history = compareHistory(csvText);
  if (history.size) {
    const { el, box } = plotBox('plot-compare-convergence', `Best feasible ${objName} so far, per contender (training samples)`, 320);
    plots.push(() => render(el, names.filter((n) => history.has(n)).map((n, k) => {
      const rows = history.get(n);
      const y = bestSoFar(rows.map((r) => (r.feasible === 0 || r.feasible === false ? NaN : r.objective)));
      return { type: 'scatter', mode: 'lines', line: { shape: 'hv', color: color(n, k) }, x: rows.map((r) => r.evaluation), y, name: n,
        customdata: hoverValues(y, metricUnit(metric)), hovertemplate: `${n}<br>evaluation %{x}<br>best %{customdata}<extra></extra>` };
    }), { xaxis: { title: { text: 'evaluation' } }, yaxis: { title: { text: withUnitLabel('objective', metricUnit(metric)) }, ...valueAxis(names.flatMap((n) => (history.get(n) || []).map((r) => r.objective))) } }));
    wrap.append(box);
  }

  // ECDFs of the per-sample objective metric on validation.
  const withValues = contenders.filter((c) => c.validation_values?.tuned);
  // The success rule's tolerance where the objective's metric is the one it bounds.
  const tol = tolerance(result.spec?.campaign?.scenario);
  const tolMark = metric === 'max_error_after_settle' ? thresholdMark(tol, `tolerance ${quantity(tol, toleranceUnit())}`, true) : null;
  if (withValues.length) {
    const { el, box } = plotBox('plot-compare-ecdf', `Empirical CDF of ${metric} on the validation samples (dashed: initial gains, solid: tuned)`, 340);
    plots.push(() => render(el, withValues.flatMap((c, k) => ['initial', 'tuned'].filter((g) => c.validation_values[g]).map((g) => {
      const v = c.validation_values[g].map((x) => (x === null ? NaN : x));
      const { x, y } = ecdf(v, v.length);
      return { type: 'scatter', mode: 'lines', line: { shape: 'hv', color: color(c.controller, k), dash: g === 'initial' ? 'dot' : 'solid' },
        x, y, name: `${c.controller} ${g}`, customdata: hoverColumns(hoverValues(x, metricUnit(metric)), hoverValues(y, '', 3)),
        hovertemplate: `${c.controller} ${g}<br>%{customdata[0]}<br>P ≤ x: %{customdata[1]}<extra></extra>` };
    })), { xaxis: { type: 'log', title: { text: `${metric}${metricUnit(metric) ? ` [${metricUnit(metric)}]` : ''}` }, exponentformat: 'power' }, yaxis: { range: [0, 1.02], title: { text: 'fraction of samples' } },
      ...(tolMark ? { shapes: [tolMark.shape], annotations: [tolMark.annotation] } : {}) }));
    wrap.append(box);
  }

  const paired = result.paired || [];
  wrap.append(section('Paired comparison per validation sample (a − b of the penalised objective metric)',
    h('div.scroll-x', table(['a', 'b', 'gains', 'a lower', 'b lower', withUnitLabel('mean a − b', metricUnit(metric)), '95% interval', 'significant', 'only a succeeds', 'only b succeeds'],
      paired.map((p) => [p.a, p.b, p.gains, pct(p.a_lower_share), pct(p.b_lower_share), num(p.mean_difference, 4),
        p.ci95 ? `[${num(p.ci95[0], 4)}, ${num(p.ci95[1], 4)}]` : '–', p.significant ? 'yes' : 'no',
        pct(p.success_only_a), pct(p.success_only_b)]), 'data compact paired'))));
  wrap.draw = () => Promise.all(plots.map((p) => p()));
  return wrap;
}
