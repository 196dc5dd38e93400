// A multi-objective tuning run (result.json with `pareto`): the front on
// training and on validation beside every evaluation (one plot per objective
// pair, and for three objectives a 3-D scatter of all three), the knee, a
// point's gains and validation figures with "use these gains", and the
// hypervolume per generation.
import { h, table, section, verdictLine } from './dom.js';
import { paretoVerdict } from './verdict.js';
import { num, duration, interval, aggregateName, metricUnit } from './format.js';
import { plotBox, render } from './plots.js';
import { historyRows, parameterNames, success } from './tuning-view.js';
import { api, links } from './api.js';
import { errorBox } from './errors.js';
import { downloads, linkDownload } from './download.js';
import { openInSubmit, campaignWithGains, scenarioWithGains } from './handoff.js';

export { campaignWithGains, scenarioWithGains };

const FAINT = 'rgba(120,130,145,0.35)';
const TRAIN = '#1f77b4', VALID = '#ff7f0e', VIOLATES = '#d62728', KNEE = '#2ca02c';

// Objective k of every history row (history.csv names it objective<k>_<metric>).
export function objectiveColumns(result) {
  return (result.spec?.objectives || []).map((o, k) => `objective${k}_${o.metric}`);
}

// Every evaluation with its objectives under their history.csv names and
// `bad` when it violates a constraint; without history.csv, result.history
// (objectives as an array, feasible as a boolean).
export function paretoRows(result, csvText) {
  const cols = objectiveColumns(result);
  return historyRows(result, csvText).map((r) => {
    const row = { ...r };
    if (Array.isArray(r.objectives)) cols.forEach((c, k) => { row[c] = r.objectives[k] ?? NaN; });
    delete row.objectives; delete row.constraints; delete row.gains;
    row.bad = r.feasible === 0 || r.feasible === false;
    return row;
  });
}

// The front as the plots read it: per point its training and validation
// values, validation's 95% interval ends (NaN when an end is open) and flags.
export function frontPoints(result) {
  return (result.pareto || []).map((p, i) => {
    const tr = p.train?.objectives || [], va = p.validation?.objectives || [];
    const n = (v) => (typeof v === 'number' ? v : NaN);
    return {
      index: i, evaluation: p.evaluation, generation: p.generation, gains: p.gains || {},
      train: tr.map((o) => n(o.value)),
      validation: va.map((o) => n(o.value)),
      lo: va.map((o) => n(o.ci95?.[0])), hi: va.map((o) => n(o.ci95?.[1])),
      feasible: p.train?.feasible !== false,
      knee: !!p.knee || result.knee?.index === i,
      nonDominatedOnValidation: p.non_dominated_on_validation,
      point: p,
    };
  });
}

const historyColumns = (rows) => (rows.length ? Object.keys(rows[0]).filter((c) => c !== 'bad') : []);

// A log axis when the values are positive and span more than a decade.
export function axisType(values) {
  const v = values.filter(Number.isFinite);
  return v.length > 1 && Math.min(...v) > 0 && Math.max(...v) / Math.min(...v) > 10 ? 'log' : 'linear';
}

// The objective pairs drawn side by side: the one pair, or all three pairs of three objectives.
export const objectivePairs = (n) => (n === 3 ? [[0, 1], [0, 2], [1, 2]] : [[0, 1]]);

// Three objectives in one 3-D scatter (the pairs above show the intervals):
// every evaluation faint, the violators as red crosses, the front on
// training and on validation, the knee; a click picks a front point as in 2-D.
export function traces3d(rows, cols, front) {
  const feasible = rows.filter((r) => !r.bad), bad = rows.filter((r) => r.bad);
  const at = (list, k) => list.map((r) => r[cols[k]]);
  const xyz = (list, key) => ({ x: list.map((p) => p[key][0]), y: list.map((p) => p[key][1]), z: list.map((p) => p[key][2]) });
  const hover = (what) => `${what}<br>%{x:.4g}, %{y:.4g}, %{z:.4g}<extra></extra>`;
  const knee = front.filter((p) => p.knee);
  return [
    { type: 'scatter3d', mode: 'markers', name: 'every evaluation (training)', x: at(feasible, 0), y: at(feasible, 1), z: at(feasible, 2),
      marker: { size: 3, color: FAINT }, text: feasible.map((r) => `evaluation ${r.evaluation}`), hovertemplate: hover('%{text}') },
    { type: 'scatter3d', mode: 'markers', name: 'violates a constraint', x: at(bad, 0), y: at(bad, 1), z: at(bad, 2),
      marker: { size: 3, symbol: 'x', color: VIOLATES }, text: bad.map((r) => `evaluation ${r.evaluation}: violates a constraint`), hovertemplate: hover('%{text}') },
    { type: 'scatter3d', mode: 'markers', name: 'front on training', ...xyz(front, 'train'), customdata: front.map((p) => p.index),
      marker: { size: 5, color: TRAIN, symbol: front.map((p) => (p.feasible ? 'circle' : 'circle-open')) },
      hovertemplate: hover('front point %{customdata} on training (click for its gains)') },
    { type: 'scatter3d', mode: 'markers', name: 'front on validation', ...xyz(front, 'validation'), customdata: front.map((p) => p.index),
      marker: { size: 5, color: VALID, symbol: 'diamond' }, hovertemplate: hover('front point %{customdata} on validation (click for its gains)') },
    { type: 'scatter3d', mode: 'markers', name: 'knee (suggested)', ...xyz(knee, 'train'), customdata: knee.map((p) => p.index),
      marker: { size: 9, color: 'rgba(0,0,0,0)', symbol: 'circle-open', line: { color: KNEE, width: 3 } }, hovertemplate: hover('knee: front point %{customdata}') },
  ];
}

// The traces of one objective pair (a, b) on axes (xa, ya): every evaluation
// faint, the violators as red crosses, the front on training and on
// validation (95% intervals as error bars) joined by a thin line per point,
// and the knee ringed. `legend` only for the first pair.
function pairTraces(rows, cols, front, a, b, xa, ya, legend) {
  const ax = { xaxis: xa, yaxis: ya, showlegend: legend };
  const feasible = rows.filter((r) => !r.bad), bad = rows.filter((r) => r.bad);
  const at = (list, k) => list.map((r) => r[cols[k]]);
  // An evaluation that is a front point answers a click as that point (it lies under it).
  const onFront = new Map(front.map((p) => [p.evaluation, p.index]));
  const pick = (list) => list.map((r) => onFront.get(r.evaluation) ?? null);
  const hover = (what) => `${what}<br>%{x:.4g}, %{y:.4g}<extra></extra>`;
  const ends = (k, side) => front.map((p) => (side > 0 ? p.hi[k] - p.validation[k] : p.validation[k] - p.lo[k]))
    .map((v) => (Number.isFinite(v) ? v : 0));
  const link = { x: [], y: [] };
  for (const p of front) link.x.push(p.train[a], p.validation[a], null), link.y.push(p.train[b], p.validation[b], null);
  const knee = front.filter((p) => p.knee);
  return [
    { ...ax, type: 'scatter', mode: 'markers', name: 'every evaluation (training)', x: at(feasible, a), y: at(feasible, b),
      marker: { size: 5, color: FAINT }, customdata: pick(feasible),
      text: feasible.map((r) => `evaluation ${r.evaluation}, generation ${r.generation}${onFront.has(r.evaluation) ? ` = front point ${onFront.get(r.evaluation)} (click for its gains)` : ''}`),
      hovertemplate: hover('%{text}'), legendgroup: 'all' },
    { ...ax, type: 'scatter', mode: 'markers', name: 'violates a constraint', x: at(bad, a), y: at(bad, b),
      marker: { size: 7, symbol: 'x-thin-open', color: VIOLATES, line: { width: 1.5, color: VIOLATES } }, customdata: pick(bad),
      text: bad.map((r) => `evaluation ${r.evaluation}: violates a constraint (by ${num(r.violation, 3)})`),
      hovertemplate: hover('%{text}'), legendgroup: 'bad' },
    { ...ax, type: 'scatter', mode: 'lines', name: 'training → validation', x: link.x, y: link.y, hoverinfo: 'skip',
      line: { color: 'rgba(90,90,90,0.45)', width: 1 }, legendgroup: 'link' },
    { ...ax, type: 'scatter', mode: 'markers', name: 'front on training', x: front.map((p) => p.train[a]), y: front.map((p) => p.train[b]),
      customdata: front.map((p) => p.index), marker: { size: 9, color: TRAIN, symbol: front.map((p) => (p.feasible ? 'circle' : 'circle-open')) },
      hovertemplate: hover('front point %{customdata} on training<br>(click for its gains)'), legendgroup: 'train' },
    { ...ax, type: 'scatter', mode: 'markers', name: 'front on validation (95% interval)', x: front.map((p) => p.validation[a]), y: front.map((p) => p.validation[b]),
      customdata: front.map((p) => p.index), marker: { size: 9, color: VALID, symbol: 'diamond' },
      error_x: { type: 'data', symmetric: false, array: ends(a, 1), arrayminus: ends(a, -1), color: VALID, thickness: 1, width: 3 },
      error_y: { type: 'data', symmetric: false, array: ends(b, 1), arrayminus: ends(b, -1), color: VALID, thickness: 1, width: 3 },
      hovertemplate: hover('front point %{customdata} on validation<br>(click for its gains)'), legendgroup: 'valid' },
    { ...ax, type: 'scatter', mode: 'markers', name: 'knee (suggested)', x: knee.map((p) => p.train[a]), y: knee.map((p) => p.train[b]),
      customdata: knee.map((p) => p.index), marker: { size: 20, color: 'rgba(0,0,0,0)', line: { color: KNEE, width: 3 } },
      hovertemplate: hover('knee: front point %{customdata}'), legendgroup: 'knee' },
  ];
}

// The clicked point: its gains, its figures on training and validation, and "use these gains".
function pointDetails(result, objectives, params, p) {
  const v = p.point.validation;
  const t = p.point.train;
  const cons = result.spec?.constraints || [];
  const limit = (c) => (c.max !== undefined && c.max !== null ? `≤ ${num(c.max, 4)}` : `≥ ${num(c.min, 4)}`);
  const use = h('button', { type: 'button', 'data-role': 'use-gains' }, 'Use these gains');
  const what = `${result.controller || 'tuned'} gains of Pareto point ${p.index} (evaluation ${p.evaluation})`;
  use.addEventListener('click', () => openInSubmit('montecarlo', campaignWithGains(result, p.gains), what));
  // A trace to look at: the nominal scenario run once with these gains (a simulate job).
  const sim = h('button', { type: 'button', 'data-role': 'simulate-gains' }, 'Simulate the nominal scenario');
  const status = h('span.muted');
  sim.addEventListener('click', async () => {
    sim.disabled = true;
    status.textContent = ' submitting…';
    try {
      location.hash = `#/job/${(await api.submit('simulate', scenarioWithGains(result, p.gains), `nominal scenario, ${what}`)).id}`;
    } catch (e) {
      status.replaceChildren(errorBox(e, 'the simulate job'));
      sim.disabled = false;
    }
  });
  return h('div', { 'data-role': 'pareto-details', 'data-index': String(p.index) },
    h('h4', `Front point ${p.index} (evaluation ${p.evaluation}, generation ${p.generation})${p.knee ? ' · the knee' : ''}`),
    h('div.scroll-x', table(params, [params.map((n) => num(p.gains[n], 5))], 'data compact')),
    h('div.scroll-x', table(['', 'training', `validation (${result.validation?.samples ?? '?'} samples)`, 'validation 95% interval'], [
      ...objectives.map((o, k) => [aggregateName(o, true), num(p.train[k], 4), num(p.validation[k], 4), interval([p.lo[k], p.hi[k]], (x) => num(x, 4))]),
      ['success rate (≥ one-sided 95% lower bound)', success(t), success(v), ''],
      ...cons.map((c, k) => {
        const tc = t?.constraints?.[k], vc = v?.constraints?.[k];
        // A quantile constraint is judged on its one-sided 95% bound: shown beside the estimate.
        const bound = (x) => {
          if (!x || !('upper_95' in x || 'lower_95' in x)) return '';
          const b = x.upper_95 ?? x.lower_95;
          return Number.isFinite(b) ? ` (95% bound ${num(b, 4)})` : ` (95% bound: none from ${x.runs ?? 'these'} samples)`;
        };
        return [`constraint ${aggregateName(c, true)} ${limit(c)}`, `${num(tc?.value, 4)}${bound(tc && { ...tc, runs: t.runs })}`,
          `${num(vc?.value, 4)}${bound(vc && { ...vc, runs: v.runs })}`,
          vc ? (vc.holds_with_confidence ? '✔ holds with 95% confidence' : '✘ not shown to hold with 95% confidence') : '–'];
      }),
    ], 'data compact')),
    h('p.muted', 'An interval end shown as – is one the validation samples cannot bound (a quantile near 1 needs more samples); the plot draws no bar there.'),
    h('p.muted', p.nonDominatedOnValidation === false ? 'dominated by another front point on validation' : p.nonDominatedOnValidation ? 'non-dominated on validation' : 'no validation'),
    h('p', use, h('span.muted', ' opens Submit with a campaign (montecarlo) spec: the tuning campaign with these gains on its scenario\'s controller')),
    h('p', sim, status, h('span.muted', ' runs the campaign\'s nominal scenario once with these gains and opens its time series')));
}

export function paretoView(job, result, csvText) {
  const rows = paretoRows(result, csvText);
  const params = parameterNames(result, rows);
  const objectives = result.spec?.objectives || [];
  const cols = objectiveColumns(result);
  const front = frontPoints(result);
  const hv = result.hypervolume || {};
  const val = result.validation || {};
  const plots = [];
  const wrap = h('div.tuning-view.pareto-view');
  wrap.append(verdictLine(paretoVerdict(result)));

  wrap.append(h('p.summary-line',
    `${result.controller || ''} · ${result.algorithm || ''} · ${result.evaluations ?? rows.length} evaluations in ${result.generations ?? '–'} generations · `,
    `termination: ${result.termination?.reason ?? '–'} · ${duration(result.wall_s)} wall`));
  wrap.append(h('p', { 'data-role': 'pareto-summary' },
    `${front.length} front points; on ${val.samples ?? '?'} validation samples ${val.non_dominated ?? '–'} stay non-dominated, `,
    `${val.feasible_with_confidence ?? '–'} keep every constraint with 95% confidence.`,
    result.knee ? ` Knee: point ${result.knee.index} (evaluation ${result.knee.evaluation}), ${result.knee.rule}.` : ''));
  wrap.append(downloads(
    linkDownload('result.json', links.result(job.id), `tune-${job.id}-result.json`),
    linkDownload('history.csv', links.historyCsv(job.id), `tune-${job.id}-history.csv`)));

  // The front: one plot for two objectives, the three pairs side by side for three.
  const pairs = objectivePairs(objectives.length);
  const details = h('div.card', { 'data-role': 'pareto-details-box' }, h('p.muted', 'Click a front point (blue: training, orange: validation) for its gains and validation figures.'));
  {
    const { el, box } = plotBox('plot-pareto', `Pareto front: training and validation (${val.samples ?? '?'} samples), every evaluation faint`, pairs.length > 1 ? 420 : 460);
    const traces = [], layout = { margin: { l: 70, r: 16, t: 40, b: 56 }, legend: { orientation: 'h', x: 0, y: -0.16, yanchor: 'top' } };
    pairs.forEach(([a, b], i) => {
      const s = i ? String(i + 1) : '';
      traces.push(...pairTraces(rows, cols, front, a, b, `x${s}`, `y${s}`, i === 0));
      const all = (k) => [...rows.map((r) => r[cols[k]]), ...front.flatMap((p) => [p.train[k], p.validation[k]])];
      const dom = pairs.length > 1 ? [i / 3 + 0.04, (i + 1) / 3 - 0.04] : [0, 1];
      layout[`xaxis${s}`] = { domain: dom, title: { text: aggregateName(objectives[a], true) }, type: axisType(all(a)), exponentformat: 'power', automargin: true, anchor: `y${s}` };
      layout[`yaxis${s}`] = { title: { text: aggregateName(objectives[b], true) }, type: axisType(all(b)), exponentformat: 'power', automargin: true, anchor: `x${s}` };
    });
    if (pairs.length > 1) layout.legend.y = -0.22;
    plots.push(async () => {
      await render(el, traces, layout);
      el.on('plotly_click', (ev) => {
        const pt = ev.points.find((q) => Number.isInteger(q.customdata));
        if (pt) details.replaceChildren(pointDetails(result, objectives, params, front[pt.customdata]));
      });
    });
    wrap.append(box, details);
  }
  if (objectives.length === 3) {
    const { el, box } = plotBox('plot-pareto-3d', 'The three objectives together (drag to turn; the intervals are in the pairs above)', 520);
    const all = (k) => [...rows.map((r) => r[cols[k]]), ...front.flatMap((p) => [p.train[k], p.validation[k]])];
    const axis = (k) => ({ title: { text: aggregateName(objectives[k], true) }, type: axisType(all(k)), exponentformat: 'power' });
    plots.push(async () => {
      await render(el, traces3d(rows, cols, front), { margin: { l: 0, r: 0, t: 30, b: 0 }, legend: { orientation: 'h', x: 0, y: 0 },
        scene: { xaxis: axis(0), yaxis: axis(1), zaxis: axis(2) } });
      el.on('plotly_click', (ev) => {
        const pt = ev.points.find((q) => Number.isInteger(q.customdata));
        if (pt) details.replaceChildren(pointDetails(result, objectives, params, front[pt.customdata]));
      });
    });
    // Beside the pairs, before the details card.
    details.before(box);
  }

  // Every front point, for reading and for picking without the plot.
  wrap.append(section('Front points (training; validation with its 95% interval)',
    h('p.muted', objectives.map((o, k) => `objective ${k + 1}: ${aggregateName(o, true)}`).join(' · ')),
    h('div.scroll-x', table(['point', 'evaluation', ...params,
      ...objectives.flatMap((o, k) => [`objective ${k + 1} train`, `objective ${k + 1} validation [95% interval]`]), 'validation success (≥ 95% bound)', ''],
      front.map((p) => [p.knee ? `${p.index} (knee)` : p.index, p.evaluation, ...params.map((n) => num(p.gains[n], 4)),
        ...objectives.flatMap((o, k) => [num(p.train[k], 4), `${num(p.validation[k], 4)} ${interval([p.lo[k], p.hi[k]], (x) => num(x, 3))}`]),
        success(p.point.validation),
        h('button', { type: 'button', 'data-role': 'pick-point', onclick: () => details.replaceChildren(pointDetails(result, objectives, params, p)) }, 'details')]),
      'data compact'))));

  const gens = hv.per_generation || [];
  if (gens.length) {
    const ref = Array.isArray(hv.reference_point)
      ? objectives.map((o, k) => `${aggregateName(o)} = ${num(hv.reference_point[k], 4)} ${metricUnit(o.metric)}`.trim()).join(', ') : 'none';
    const { el, box } = plotBox('plot-hypervolume', 'Hypervolume of each population\'s feasible points (higher is better)', 300);
    wrap.append(h('p', { 'data-role': 'hv-reference' }, `Hypervolume reference point (${hv.reference || '?'}): ${ref}`,
      hv.reference_rule ? h('span.muted', ` — ${hv.reference_rule}`) : null));
    // The hypervolume's unit is the product of the objectives' units.
    const units = objectives.map((o) => metricUnit(o.metric)).filter(Boolean);
    plots.push(() => render(el, [{
      type: 'scatter', mode: 'lines+markers', x: gens.map((g) => g.evaluations), y: gens.map((g) => g.hypervolume), name: 'hypervolume',
      text: gens.map((g) => `generation ${g.generation}: ${g.front_size} on the front, ${g.feasible} feasible`),
      hovertemplate: '%{x} evaluations<br>hypervolume %{y:.4g}<br>%{text}<extra></extra>', line: { color: TRAIN },
    }], { xaxis: { title: { text: 'evaluations (after each generation)' } },
      yaxis: { title: { text: `hypervolume${units.length === objectives.length ? ` [${units.join(' × ')}]` : ''}` }, exponentformat: 'power' } }));
    wrap.append(box);
  }

  wrap.append(h('details.card', h('summary', `History table (${rows.length} evaluations)`),
    h('div.scroll', table(historyColumns(rows), rows.map((r) => historyColumns(rows).map((c) => num(r[c], 4))), 'data compact'))));
  wrap.draw = () => Promise.all(plots.map((p) => p()));
  return wrap;
}
