// A worst-case search (the falsify result.json): the metric per evaluation
// with the worst so far, against the worst that random sampling found on the
// same budget; the worst cases side by side with the nominal scenario; the
// history with its numbers.
import { h, table, section, verdictLine } from './dom.js';
import { falsifyVerdict, searchVersusSampling, requirement, tolerance, toleranceUnit } from './verdict.js';
import { num, duration, metricUnit, fieldUnit, withUnitLabel, quantity } from './format.js';
import { plotBox, render, valueAxis, hoverValues, hoverColumns, levelMark } from './plots.js';
import { api, links } from './api.js';
import { errorBox } from './errors.js';
import { downloads, linkDownload } from './download.js';
import { simulationView } from './simulation-view.js';
import { normaliseTrace } from './trace.js';

// Running maximum over the finite values (NaN until the first one).
export function worstSoFar(values) {
  let worst = -Infinity;
  return values.map((v) => (Number.isFinite(v) && v > worst ? (worst = v) : worst === -Infinity ? NaN : worst));
}

// One value per history entry: the metric with the divergence penalty.
export function falsifyRows(result) {
  return (Array.isArray(result.history) ? result.history : []).map((r, i) => ({
    evaluation: Number.isFinite(r.evaluation) ? r.evaluation : i,
    value: typeof r.value === 'number' ? r.value : NaN,
    diverged: !!r.diverged,
    error: r.error || '',
    values: r.values || {},
  }));
}

// doc with value set at the JSON Pointer (the member or element must exist,
// as the box paths do in the normalised scenario).
export function setPointer(doc, pointer, value) {
  const out = structuredClone(doc);
  const keys = pointer.split('/').slice(1).map((k) => k.replace(/~1/g, '/').replace(/~0/g, '~'));
  let at = out;
  for (const k of keys.slice(0, -1)) at = at[Array.isArray(at) ? Number(k) : k];
  const last = keys[keys.length - 1];
  at[Array.isArray(at) ? Number(last) : last] = value;
  return out;
}

// The scenario of a case: the spec's scenario with the case's box values.
export function caseScenario(result, c) {
  let doc = result.spec.scenario;
  for (const b of result.spec.box) doc = setPointer(doc, b.path, c.values[b.path]);
  return doc;
}

// A button that submits a simulate job of a case's scenario and opens its view.
function replayButton(job, result, c, role, label, name) {
  const status = h('span.muted');
  const button = h('button', { type: 'button', 'data-role': role }, label);
  button.addEventListener('click', async () => {
    button.disabled = true;
    status.textContent = ' submitting…';
    try {
      const sim = await api.submit('simulate', caseScenario(result, c), `${name} of falsify job ${job.id}`);
      location.hash = `#/job/${sim.id}`;
    } catch (e) {
      status.replaceChildren(errorBox(e, 'the simulate job'));
      button.disabled = false;
    }
  });
  return [button, status];
}

export function falsifyView(job, result) {
  const rows = falsifyRows(result);
  const paths = (result.spec?.box || []).map((b) => b.path);
  const metric = result.metric || result.spec?.metric || 'metric';
  const random = result.random_sampling || {};
  const wrap = h('div.falsify-view');
  wrap.append(verdictLine(falsifyVerdict(result)));
  const plots = [];

  wrap.append(h('p.summary-line',
    `${result.controller || ''} · worst ${metric} · ${result.evaluations ?? rows.length} evaluations · `,
    `termination: ${result.termination?.reason ?? '–'} · ${duration(result.wall_s)} wall`));
  const vs = searchVersusSampling(result);
  wrap.append(h('p', { 'data-role': 'falsify-verdict', 'data-winner': vs.winner || '' }, vs.text[0].toUpperCase() + vs.text.slice(1) + '.'));
  // Both worst cases replay as simulate jobs: the spec's scenario with the case's box values
  // (random sampling keeps the scenario's noise seed, so its draw is that scenario exactly).
  if (result.spec?.scenario) {
    const buttons = [];
    if (result.worst?.found) buttons.push(...replayButton(job, result, result.worst, 'simulate-worst', 'Simulate the search\'s worst case', 'worst case'));
    if (random.worst?.found) buttons.push(' ', ...replayButton(job, result, random.worst, 'simulate-random-worst', 'Simulate random sampling\'s worst case', 'random sampling\'s worst case'));
    if (buttons.length) wrap.append(h('p', ...buttons, h('span.muted', { 'data-role': 'simulate-note' }, ' (a simulate job with that case\'s scenario: its time series and fault marks)')));
  }
  wrap.append(downloads(
    linkDownload('result.json', links.result(job.id), `falsify-${job.id}-result.json`),
    linkDownload('history.csv', links.historyCsv(job.id), `falsify-${job.id}-history.csv`)));

  // The worst cases and the nominal scenario, each at its point of the box,
  // and where the metric is the one the requirement bounds, each against it.
  const bounded = metric === 'max_error_after_settle';
  const tol = tolerance(result.spec?.scenario), tolUnit = toleranceUnit();
  const against = (c) => {
    if (!c?.found) return '–';
    if (c.metrics?.diverged) return 'broken: diverged';
    return c.value > tol ? `broken by ${quantity(c.value - tol, tolUnit)}` : `met, margin ${quantity(tol - c.value, tolUnit)}`;
  };
  const caseRow = (name, c) => [name, c?.found ? num(c.value, 5) : '–', ...(bounded ? [against(c)] : []), ...paths.map((p) => (c?.found ? num(c.values?.[p], 4) : '–'))];
  wrap.append(section('Worst cases (the metric with the divergence penalty; the box coordinates)',
    h('div.scroll-x', table(['', withUnitLabel(metric, metricUnit(metric)), ...(bounded ? [`‘${requirement(result.spec?.scenario)}’`] : []), ...paths.map((p) => withUnitLabel(p, fieldUnit(p)))], [
      caseRow('search worst', result.worst),
      caseRow(`random sampling worst (${random.samples ?? 0} samples)`, random.worst),
      caseRow('nominal scenario', result.nominal),
    ]))));

  if (!rows.length) {
    wrap.append(h('p.error.inline', 'no search history in this result'));
    wrap.draw = () => Promise.resolve();
    return wrap;
  }
  const evals = rows.map((r) => r.evaluation);
  const values = rows.map((r) => r.value);
  {
    const { el, box } = plotBox('plot-falsify', `${metric} per evaluation, the worst so far, and random sampling's worst`, 320);
    const unit = metricUnit(metric), worst = worstSoFar(values);
    const traces = [
      { type: 'scatter', mode: 'markers', x: evals, y: values, name: 'evaluation',
        marker: { size: 6, color: rows.map((r) => (r.diverged ? '#d62728' : '#1f77b4')) },
        customdata: hoverColumns(hoverValues(values, unit), rows.map((r) => (r.diverged ? 'diverged' : r.error ? `error: ${r.error}` : ''))),
        hovertemplate: `evaluation %{x}<br>${metric} %{customdata[0]}<br>%{customdata[1]}<extra></extra>` },
      { type: 'scatter', mode: 'lines', line: { shape: 'hv', color: '#444' }, x: evals, y: worst, name: 'worst so far',
        customdata: hoverValues(worst, unit), hovertemplate: 'evaluation %{x}<br>worst %{customdata}<extra></extra>' },
    ];
    if (random.worst?.found) {
      traces.push({ type: 'scatter', mode: 'lines', line: { dash: 'dash', color: '#2ca02c' }, x: [evals[0], evals[evals.length - 1]],
        y: [random.worst.value, random.worst.value], name: `random sampling worst (${random.samples} samples)`,
        hovertemplate: `random sampling worst ${quantity(random.worst.value, unit, 4)}<extra></extra>` });
    }
    // The requirement's tolerance, where the metric is the one it bounds.
    const axis = valueAxis([...values, random.worst?.found ? random.worst.value : NaN, ...(bounded ? [tol] : [])]);
    const mark = bounded ? levelMark(tol, `tolerance ${quantity(tol, tolUnit)}`, axis.type === 'log') : null;
    plots.push(() => render(el, traces, { xaxis: { title: { text: 'evaluation' } },
      yaxis: { title: { text: withUnitLabel(metric, metricUnit(metric)) }, ...axis },
      ...(mark ? { shapes: [mark.shape], annotations: [mark.annotation] } : {}) }));
    wrap.append(box);
  }
  wrap.append(h('details.card', h('summary', `History table (${rows.length} evaluations, red markers: diverged)`),
    h('div.scroll', table(['evaluation', ...paths.map((p) => withUnitLabel(p, fieldUnit(p))), withUnitLabel(metric, metricUnit(metric)), 'diverged', 'error'],
      rows.map((r) => [r.evaluation, ...paths.map((p) => num(r.values[p], 4)), num(r.value, 5), r.diverged ? 'yes' : '', r.error]),
      'data compact'))));
  wrap.draw = () => Promise.all(plots.map((p) => p()));
  return wrap;
}

// The worst cases whose runs a report file holds (server/report.cpp), by name.
export const WORST_CASES = { worst: { of: (r) => r.worst, title: 'The search\'s worst case', role: 'simulate-worst' },
  random_worst: { of: (r) => r.random_sampling?.worst, title: 'Random sampling\'s worst case', role: 'simulate-random-worst' } };

// A worst case's run (trace document `doc`): the simulation view of the
// spec's scenario with the case's box values, and those values.
export function worstCaseRunView(job, result, name, doc) {
  const c = WORST_CASES[name].of(result);
  const sim = simulationView(normaliseTrace(doc), {
    title: `${WORST_CASES[name].title} of falsify job ${job.id}: its run`, metrics: doc.metrics || null, robot: doc.robot || null,
    scenario: caseScenario(result, c), controller: result.controller || null, fileBase: `falsify-${job.id}-${name}`,
  });
  const paths = (result.spec?.box || []).map((b) => b.path);
  sim.side.append(section('The case\'s point of the box', table(['field', 'value'],
    paths.map((p) => [p, quantity(c.values?.[p], fieldUnit(p), 5)]), 'data compact')));
  return sim;
}
