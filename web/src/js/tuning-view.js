// A tuning run (result.json and history.csv of issue 4): objective per
// evaluation with the best so far, parallel coordinates of the evaluated gains
// coloured by objective, and initial versus best on train and validation.
import { h, table, section, verdictLine } from './dom.js';
import { tuneVerdict, constraintName, constraintCell } from './verdict.js';
import { num, pct, duration, aggregateName, metricUnit, gainUnit, withUnitLabel } from './format.js';
import { plotBox, render, valueAxis, hoverValues, hoverColumns } from './plots.js';
import { bestSoFarPerRound } from './stats.js';
import { csvObjects, cellNumber } from './csv.js';
import { links } from './api.js';
import { downloads, linkDownload } from './download.js';
import { openInSubmit, campaignWithGains } from './handoff.js';
import { tuningWarnings } from './compare-view.js';

// History rows as objects: history.csv when it loaded, else result.history
// (an array of objects, or columnar {columns, data}).
export function historyRows(result, csvText) {
  if (csvText) return csvObjects(csvText).map((r) => Object.fromEntries(Object.entries(r).map(([k, v]) => [k, cellNumber(v)])));
  const hst = result.history;
  if (Array.isArray(hst)) return hst.map((r) => ({ ...r, ...(r.gains || r.parameters || {}) }));
  if (hst && hst.columns && hst.data) return hst.data[hst.columns[0]].map((_, i) => Object.fromEntries(hst.columns.map((c) => [c, hst.data[c][i]])));
  return [];
}

export function parameterNames(result, rows) {
  const fromSpec = (result.spec?.parameters || []).map((p) => p.name);
  const fromGains = Object.keys(result.best?.gains || result.initial?.gains || {});
  const names = fromSpec.length ? fromSpec : fromGains;
  const cols = rows.length ? Object.keys(rows[0]) : names;
  return names.filter((n) => cols.includes(n));
}

function isLog(result, name, values) {
  const p = (result.spec?.parameters || []).find((q) => q.name === name);
  if (p && p.scale) return p.scale === 'log';
  const v = values.filter(Number.isFinite);
  return v.length > 1 && Math.min(...v) > 0 && Math.max(...v) / Math.min(...v) > 50;
}

// Adversarial rounds: per round its training cases, its best objective, the
// worst case its gains leave and the cases it added.
function robustSection(result) {
  const r = result.robust;
  if (!r || !Array.isArray(r.rounds)) return null;
  const left = r.worst_left ? num(r.worst_left.value, 4) : '–';
  return section(`Adversarial rounds (${r.rounds.length}, stop: ${r.stop})`,
    h('p', { 'data-role': 'worst-left' }, `worst ${r.metric} the final gains leave: ${left}`),
    h('div.scroll-x', table(['round', 'training cases', 'evaluations', 'train objective', `worst ${r.metric} found`, 'cases added'],
      r.rounds.map((x) => [x.round, x.train_cases, x.evaluations, num(x.train_objective, 4), num(x.worst_found, 4), (x.added || []).length]),
      'data compact')));
}

// The success rate with its one-sided 95% Clopper-Pearson lower bound, when the server reports it.
export function success(f) {
  if (!f) return pct(undefined);
  return Number.isFinite(f.success_lower_95) ? `${pct(f.success_rate)} (≥ ${pct(f.success_lower_95)})` : pct(f.success_rate);
}

export function tuningView(job, result, csvText) {
  const rows = historyRows(result, csvText);
  const params = parameterNames(result, rows);
  const plots = [];
  const wrap = h('div.tuning-view');
  const objName = aggregateName(result.spec?.objective, true);
  const objUnit = metricUnit(result.spec?.objective?.metric), ctrl = result.controller || result.spec?.controller;
  const paramHead = params.map((p) => withUnitLabel(p, gainUnit(ctrl, p)));
  wrap.append(verdictLine(tuneVerdict(result)));

  wrap.append(h('p.summary-line',
    `${result.controller || result.spec?.controller || ''} · ${result.evaluations ?? rows.length} evaluations · `,
    `termination: ${result.termination?.reason ?? result.termination ?? '–'} · ${duration(result.wall_s ?? result.wall_time_s)} wall · `,
    `improvement on validation: ${pct(typeof result.improvement === 'number' ? result.improvement : result.improvement?.validation)}`));
  wrap.append(downloads(
    linkDownload('result.json', links.result(job.id), `tune-${job.id}-result.json`),
    linkDownload('history.csv', links.historyCsv(job.id), `tune-${job.id}-history.csv`)));

  // Initial versus best, train and validation; each constraint on validation:
  // its value, its 95% bound (a quantile's) and whether it holds with 95% confidence.
  const constraints = Array.isArray(result.spec?.constraints) ? result.spec.constraints : [];
  const side = (name, s) => {
    const g = s?.gains || {};
    return [name, ...params.map((p) => num(g[p], 4)),
      num(s?.train?.objective, 4), success(s?.train), num(s?.validation?.objective, 4), success(s?.validation),
      ...constraints.map((_, k) => constraintCell(s?.validation?.constraints?.[k]))];
  };
  const verdict = result.improvement?.verdict;
  wrap.append(section('Initial versus best gains (improvement is claimed on validation only, with 95% confidence)',
    h('p.muted', `objective: ${objName}; success: rate (≥ its one-sided 95% lower bound)`),
    verdict ? h('p', { 'data-role': 'verdict' }, `on validation: ${verdict}`) : null,
    h('div.scroll-x', table(['', ...paramHead, 'train objective', 'train success', 'validation objective', 'validation success',
      ...constraints.map((c) => `validation ${constraintName(c)}`)],
      [side('initial', result.initial), side('best', result.best)]))));

  const warnings = tuningWarnings([{ controller: result.controller || result.spec?.controller || 'the controller', initial: result.initial, tuned: result.best }]);
  if (warnings.length) wrap.append(h('div.warning', { role: 'alert', 'data-role': 'tuning-warnings' }, h('strong', 'Tuning made it worse: '), warnings[0].text));
  if (result.best?.gains && result.spec?.campaign) {
    const use = h('button', { type: 'button', 'data-role': 'use-gains' }, 'Use these gains');
    use.addEventListener('click', () => openInSubmit('montecarlo', campaignWithGains(result, result.best.gains), `${result.controller || 'tuned'} gains of tune job ${job.id}`));
    wrap.append(h('p', use, h('span.muted', ` opens Submit with a campaign (montecarlo) spec: the tuning campaign on ${result.spec.validation_samples ?? 'its'} samples, its scenario's controller on the best gains`)));
  }

  const robust = robustSection(result);
  if (robust) wrap.append(robust);

  if (!rows.length) {
    wrap.append(h('p.error.inline', 'no tuning history in this result'));
    wrap.draw = () => Promise.resolve();
    return wrap;
  }
  const evals = rows.map((r, i) => (Number.isFinite(r.evaluation) ? r.evaluation : i + 1));
  const objective = rows.map((r) => r.objective);
  // The best point is the best feasible one (ftclab's rule): a lower objective
  // that violates a constraint does not lower the line.
  const infeasible = rows.map((r) => r.feasible === 0 || r.feasible === false);
  const constrained = infeasible.some(Boolean);

  {
    const { el, box } = plotBox('plot-objective', `Objective per evaluation (${objName}) and best ${constrained ? 'feasible ' : ''}so far`, 320);
    const best = bestSoFarPerRound(objective.map((v, i) => (infeasible[i] ? NaN : v)), rows.map((r) => r.round));
    plots.push(() => render(el, [
      { type: 'scatter', mode: 'markers', x: evals, y: objective, name: constrained ? 'evaluation (red: violates a constraint)' : 'evaluation',
        marker: { size: 6, color: infeasible.map((bad) => (bad ? '#d62728' : '#1f77b4')) },
        customdata: hoverColumns(hoverValues(objective, objUnit), infeasible.map((bad) => (bad ? 'violates a constraint' : ''))),
        hovertemplate: 'evaluation %{x}<br>objective %{customdata[0]}<br>%{customdata[1]}<extra></extra>' },
      { type: 'scatter', mode: 'lines', line: { shape: 'hv', color: '#444' }, x: evals,
        y: best, customdata: hoverValues(best, objUnit),
        name: `${constrained ? 'best feasible so far' : 'best so far'}${result.robust ? ' (per round: each has its own training set)' : ''}`,
        hovertemplate: 'evaluation %{x}<br>best %{customdata}<extra></extra>' },
    ], { xaxis: { title: { text: 'evaluation' } }, yaxis: { title: { text: withUnitLabel('objective', objUnit) }, ...valueAxis(objective) } }));
    wrap.append(box);
  }
  {
    const { el, box } = plotBox('plot-parcoords', 'Evaluated gains, coloured by objective (log-scaled gains on log axes)', 360);
    const finite = objective.filter(Number.isFinite);
    const dims = params.map((p) => {
      const v = rows.map((r) => r[p]);
      const label = withUnitLabel(p, gainUnit(ctrl, p));
      if (!isLog(result, p, v)) return { label, values: v };
      const lv = v.map((x) => Math.log10(x));
      const lo = Math.floor(Math.min(...lv)), hi = Math.ceil(Math.max(...lv));
      const tickvals = [], ticktext = [];
      for (let e = lo; e <= hi; e++) for (const m of [1, 2, 5]) { const t = e + Math.log10(m); if (t >= lo && t <= hi) { tickvals.push(t); ticktext.push(num(m * 10 ** e, 2)); } }
      return { label: `${label} (log)`, values: lv, tickvals, ticktext };
    });
    dims.push({ label: withUnitLabel('objective', objUnit), values: objective.map((v) => (Number.isFinite(v) ? v : Math.max(...finite))) });
    plots.push(() => render(el, [{
      type: 'parcoords', dimensions: dims,
      line: { color: dims[dims.length - 1].values, colorscale: 'Viridis', reversescale: true, showscale: true, colorbar: { title: { text: 'objective' } } },
    }], { margin: { l: 60, r: 80, t: 50, b: 30 } }));
    wrap.append(box);
  }
  // The numbers behind both plots.
  const extra = rows.length ? Object.keys(rows[0]).filter((k) => !['evaluation', 'objective', ...params].includes(k)) : [];
  wrap.append(h('details.card', h('summary', `History table (${rows.length} evaluations)`),
    h('div.scroll', table(['evaluation', ...paramHead, withUnitLabel('objective', objUnit), ...extra.map((k) => withUnitLabel(k, metricUnit(k.replace(/^constraint\d+_/, ''))))],
      rows.map((r, i) => [evals[i], ...params.map((p) => num(r[p], 4)), num(r.objective, 5), ...extra.map((k) => num(r[k], 4))]), 'data compact'))));
  wrap.draw = () => Promise.all(plots.map((p) => p()));
  return wrap;
}
