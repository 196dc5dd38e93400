// A running job's history, drawn while it grows: a tune's, compare's or
// falsify's evaluations from history.csv (the server stores each row as it is
// recorded) and a campaign's success rate so far from samples.csv (its
// finished samples). The job view polls it once a second while the job runs;
// each read parses only the rows it has not seen (growing-csv.js).
import { h } from './dom.js';
import { pct, metricUnit, withUnitLabel } from './format.js';
import { csvObjects, cellNumber } from './csv.js';
import { GrowingCsv } from './growing-csv.js';
import { bestSoFar } from './stats.js';
import { worstSoFar } from './falsify-view.js';
import { api } from './api.js';
import { plotBox, render, color, valueAxis, hoverValues, hoverShares } from './plots.js';

// Past this many campaign rows (samples × controllers) the page stops
// re-reading samples.csv (about 0.4 kB a row).
export const LIVE_SAMPLE_ROWS = 20000;
// A read that took d ms is repeated no sooner than 4 d later, so that a large
// history never takes most of the page's (or the server's) time.
const READ_SPACING = 4;

// A history or samples row: numbers, except the columns that name or explain.
const TEXT_COLUMNS = new Set(['contender', 'controller', 'error']);
const liveCell = (k, v) => (TEXT_COLUMNS.has(k) ? v : cellNumber(v));
const rowsOf = (csvText) => csvObjects(csvText).map((r) => Object.fromEntries(Object.entries(r).map(([k, v]) => [k, liveCell(k, v)])));
export const liveRow = (header, fields) => Object.fromEntries(header.map((k, i) => [k, liveCell(k, fields[i] ?? '')]));
const bad = (r) => r.feasible === 0;

// The series of a running job's history (no DOM): {points, series, yTitle,
// note}; a series is {name, x, y, mode: 'markers' | 'lines', axis: 'y' | 'y2',
// infeasible (markers only)}. points counts the rows drawn (evaluations, or a
// campaign's finished runs). `input` is the CSV text or its rows (liveRow).
export function liveSeries(kind, input, spec = {}) {
  const rows = Array.isArray(input) ? input : input ? rowsOf(input) : [];
  if (kind === 'tune') {
    const x = rows.map((r, i) => (Number.isFinite(r.evaluation) ? r.evaluation : i));
    const y = rows.map((r) => r.objective);
    const series = [
      { name: 'evaluation (red: violates a constraint)', x, y, mode: 'markers', axis: 'y', infeasible: rows.map(bad) },
      { name: 'best feasible so far', x, y: bestSoFar(rows.map((r) => (bad(r) ? NaN : r.objective))), mode: 'lines', axis: 'y' },
    ];
    if (rows.some((r) => Number.isFinite(r.success_rate)))
      series.push({ name: 'success rate of the evaluation (training, right axis)', x, y: rows.map((r) => r.success_rate), mode: 'markers', axis: 'y2' });
    return { points: rows.length, series, yTitle: 'objective', note: `${rows.length} evaluations so far` };
  }
  if (kind === 'compare') {
    const by = new Map();
    for (const r of rows) { if (!by.has(r.contender)) by.set(r.contender, []); by.get(r.contender).push(r); }
    const series = [...by].map(([name, rs]) => ({ name: `${name}: best feasible so far`, contender: name, x: rs.map((r) => r.evaluation),
      y: bestSoFar(rs.map((r) => (bad(r) ? NaN : r.objective))), mode: 'lines', axis: 'y' }));
    return { points: rows.length, series, yTitle: 'objective', note: `${rows.length} evaluations so far (${[...by].map(([n, rs]) => `${n} ${rs.length}`).join(', ')})` };
  }
  if (kind === 'falsify') {
    const metric = spec.metric || 'max_error_after_settle';
    const x = rows.map((r, i) => (Number.isFinite(r.evaluation) ? r.evaluation : i));
    const y = rows.map((r) => r[metric]);
    return { points: rows.length, yTitle: metric, note: `${rows.length} evaluations so far`, series: [
      { name: 'evaluation (red: diverged)', x, y, mode: 'markers', axis: 'y', infeasible: rows.map((r) => r.diverged === 1) },
      { name: 'worst so far', x, y: worstSoFar(y), mode: 'lines', axis: 'y' }] };
  }
  if (kind === 'montecarlo') {
    // Rows come in the order the threads finish them: in sample order, the success rate over the first k samples.
    const by = new Map();
    for (const r of rows) { if (!by.has(r.controller)) by.set(r.controller, []); by.get(r.controller).push(r); }
    const series = [...by].map(([name, rs]) => {
      rs.sort((a, b) => a.sample - b.sample);
      let ok = 0;
      const y = rs.map((r, i) => (ok += r.success === 1 ? 1 : 0) / (i + 1));
      return { name, contender: name, x: rs.map((_, i) => i + 1), y, mode: 'lines', axis: 'y', last: y[y.length - 1], runs: rs.length };
    });
    return { points: rows.length, series, yTitle: 'success rate so far', note: series.map((s) => `${s.name} ${pct(s.last)} of ${s.runs} runs`).join(' · ') || 'no finished sample yet' };
  }
  return { points: 0, series: [], yTitle: '', note: '' };
}

export const hasLiveHistory = (kind) => ['tune', 'compare', 'falsify', 'montecarlo'].includes(kind);

// The panel: update(job) re-reads the history (never two reads at once) and redraws.
export function liveProgress(job) {
  const { el, box } = plotBox('plot-live', liveTitle(job), 320);
  const note = h('p.muted', { 'data-role': 'live-note' }, 'waiting for the first results…');
  const panel = h('section.card', { 'data-role': 'live-progress', 'data-points': '0', 'data-status': job.status },
    h('h3', 'Live progress'), note, box);
  let reading = false, nextRead = 0;
  const history = new GrowingCsv(liveRow);
  panel.history = history;  // what the last read parsed (tests read it: data-parsed)
  panel.update = async (j) => {
    panel.dataset.status = j.status;
    if (j.status !== 'running' || reading || !panel.isConnected) return;
    if (j.kind === 'montecarlo' && ['subset', 'importance'].includes(j.spec?.estimator?.method)) {
      note.textContent = 'a rare-event campaign is drawn by level once it ends: its progress is the bar above';
      return;
    }
    const rows = (j.progress?.done ?? 0) * (Array.isArray(j.spec?.controllers) ? j.spec.controllers.length : 1);
    if (j.kind === 'montecarlo' && rows > LIVE_SAMPLE_ROWS) {
      note.textContent = `more than ${LIVE_SAMPLE_ROWS} runs: the live plot stopped here; the progress bar above goes on`;
      return;
    }
    if (Date.now() < nextRead) return;
    reading = true;
    const t0 = Date.now();
    try {
      const text = j.kind === 'montecarlo' ? await api.samplesCsv(j.id) : await api.historyCsv(j.id);
      const s = liveSeries(j.kind, history.update(text), j.spec || {});
      note.textContent = s.note;
      await draw(el, j.kind, s, j.spec || {});
      panel.dataset.points = String(s.points);
      panel.dataset.parsed = String(history.parsed);
      panel.dataset.reads = String(Number(panel.dataset.reads || 0) + 1);
    } catch (e) {
      note.textContent = `the live history did not load (${e}); the progress bar above goes on`;
    } finally {
      reading = false;
      nextRead = Date.now() + READ_SPACING * (Date.now() - t0);
    }
  };
  return panel;
}

function liveTitle(job) {
  return { tune: 'Objective per evaluation and best feasible so far (training samples), as the job runs',
    compare: 'Best feasible objective so far per contender (training samples), as the job runs',
    falsify: 'Metric per evaluation and worst so far, as the job runs',
    montecarlo: 'Success rate over the finished samples, per controller, as the job runs' }[job.kind] || 'Progress';
}

// The unit of the left axis: the objective's metric (a tune's, compare's), the falsified metric.
function yUnit(kind, spec) {
  if (kind === 'falsify') return metricUnit(spec.metric || 'max_error_after_settle');
  if (kind === 'tune' || kind === 'compare') return metricUnit(spec.objective?.metric);
  return '';
}

function draw(el, kind, s, spec) {
  const unit = yUnit(kind, spec);
  const traces = s.series.map((x, k) => ({
    type: 'scatter', mode: x.mode, x: x.x, y: x.y, name: x.name, yaxis: x.axis === 'y2' ? 'y2' : 'y',
    ...(x.mode === 'markers'
      ? { marker: { size: 6, color: x.axis === 'y2' ? 'rgba(44,160,44,0.6)' : (x.infeasible || []).map((b) => (b ? '#d62728' : '#1f77b4')) } }
      : { line: { shape: kind === 'montecarlo' ? 'linear' : 'hv', color: x.contender ? color(x.contender, k) : '#444' } }),
    customdata: x.axis === 'y2' || kind === 'montecarlo' ? hoverShares(x.y) : hoverValues(x.y, unit),
    hovertemplate: `${x.name}<br>${kind === 'montecarlo' ? 'after %{x} samples' : 'evaluation %{x}'}: %{customdata}<extra></extra>`,
  }));
  const layout = {
    showlegend: true,  // also with one series (a compare's first contender)
    xaxis: { title: { text: kind === 'montecarlo' ? 'finished samples' : 'evaluation' } },
    yaxis: kind === 'montecarlo' ? { title: { text: s.yTitle }, range: [0, 1.02], tickformat: '.0%' }
      : { title: { text: withUnitLabel(s.yTitle, unit) }, ...valueAxis(s.series.filter((x) => x.axis === 'y').flatMap((x) => x.y)) },
  };
  if (s.series.some((x) => x.axis === 'y2')) layout.yaxis2 = { overlaying: 'y', side: 'right', range: [0, 1.02], tickformat: '.0%', title: { text: 'success rate' }, automargin: true };
  return render(el, traces, layout);
}
