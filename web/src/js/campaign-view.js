// A Monte-Carlo campaign (summary.json and samples.csv of issue 3): success
// rate per controller with its 95% interval, empirical CDFs of
// max_error_after_settle, the robustness map, sensitivity (Spearman, or the
// Sobol' indices), paired comparisons and the worst samples with replay
// buttons; with a rare-event estimator, its reliability panels first
// (reliability-view.js).
import { h, table, section, verdictLine } from './dom.js';
import { campaignVerdict } from './verdict.js';
import { num, pct, interval, duration, drawnValue, metricUnit, fieldUnit, withUnitLabel, quantity } from './format.js';
import { plotBox, render, color, SUCCESS_SCALE, thresholdMark, hoverValues, hoverShares, hoverColumns } from './plots.js';
import { ecdf, robustnessMap, mapBins } from './stats.js';
import { csvObjects, cellNumber } from './csv.js';
import { links } from './api.js';
import { downloads, linkDownload } from './download.js';
import { reliabilitySection, sobolSection } from './reliability-view.js';

const STAT_KEYS = ['mean', 'std', 'min', 'p05', 'p50', 'p90', 'p95', 'p99', 'max', 'cvar95'];

// summary: the result document; csvText: samples.csv (may be null when it
// failed to load: the view then says so where it needs the rows).
export function campaignView(job, summary, csvText, { onReplay }) {
  const spec = summary.spec || {};
  // A contender is a controller's name or {name, type, gains}: its name is its key.
  const ctrls = spec.controllers ? spec.controllers.map((c) => (typeof c === 'string' ? c : c.name))
    : Object.keys(summary.controllers || {});
  const C = summary.controllers || {};
  const rows = csvText ? csvObjects(csvText) : null;
  const plots = [];
  const wrap = h('div.campaign-view');

  wrap.append(verdictLine(campaignVerdict(summary, ctrls)));
  wrap.append(h('p.summary-line',
    `${summary.samples_run} of ${summary.samples_requested} samples × ${ctrls.length} controllers = ${summary.runs} runs · `,
    `${summary.errors} errors · termination: ${summary.termination}${summary.partial ? ' (partial)' : ''} · `,
    `${duration(summary.wall_time_s)} wall, ${num(summary.sims_per_second)} sims/s on ${summary.threads} threads`));
  wrap.append(downloads(
    linkDownload('summary.json', links.result(job.id), `campaign-${job.id}-summary.json`),
    linkDownload('samples.csv', links.samplesCsv(job.id), `campaign-${job.id}-samples.csv`)));

  // A rare-event estimate (subset simulation, importance sampling): its panels first, it is what the campaign was run for.
  if (summary.reliability) wrap.append(reliabilitySection(summary, ctrls, rows, plots));

  // Success rate with Wilson 95% interval.
  {
    const { el, box } = plotBox('plot-success', 'Success rate per controller, Wilson 95% interval', 280);
    const rate = ctrls.map((c) => C[c].success_rate);
    const ci = ctrls.map((c) => C[c].success_ci95 || [null, null]);
    plots.push(() => render(el, [{
      type: 'bar', x: ctrls, y: rate, marker: { color: ctrls.map((c, k) => color(c, k)) },
      error_y: { type: 'data', symmetric: false, array: rate.map((r, k) => (ci[k][1] ?? r) - r), arrayminus: rate.map((r, k) => r - (ci[k][0] ?? r)), color: '#333' },
      customdata: ci.map((c, k) => [pct(rate[k]), interval(c), C[ctrls[k]].successes, C[ctrls[k]].runs]),
      hovertemplate: '%{x}: %{customdata[0]} success<br>95%: %{customdata[1]}<br>%{customdata[2]} of %{customdata[3]} runs<extra></extra>',
    }], { yaxis: { range: [0, 1.05], tickformat: '.0%', title: { text: 'success rate' } }, showlegend: false }));
    const t = table(['controller', 'success', '95% interval', 'successes', 'runs', 'diverged', 'errors'],
      ctrls.map((c) => [c, pct(C[c].success_rate), interval(C[c].success_ci95), C[c].successes, C[c].runs, C[c].diverged, C[c].errors]));
    wrap.append(h('div.row', box, section('Success', t)));
  }

  // Empirical CDFs of max_error_after_settle.
  {
    const { el, box } = plotBox('plot-ecdf', 'Empirical CDF of max_error_after_settle per controller (log x)', 320);
    const statRows = ctrls.map((c) => {
      const m = (C[c].metrics || {}).max_error_after_settle || {};
      return [c, ...STAT_KEYS.map((k) => num(m[k]))];
    });
    const errUnit = metricUnit('max_error_after_settle');
    const body = [box, section(withUnitLabel('max_error_after_settle', errUnit), h('div.scroll-x', table(['controller', ...STAT_KEYS], statRows, 'data compact')))];
    const tol = spec.scenario?.evaluation?.tolerance ?? 0.01;
    const tolMark = thresholdMark(tol, `tolerance ${quantity(tol, fieldUnit('/evaluation/tolerance'))}`, true);
    if (rows) {
      plots.push(() => render(el, ctrls.map((c, k) => {
        const mine = rows.filter((r) => r.controller === c);
        const { x, y } = ecdf(mine.map((r) => cellNumber(r.max_error_after_settle)), mine.length);
        return { type: 'scatter', mode: 'lines', line: { shape: 'hv', color: color(c, k) }, x, y, name: `${c} (${mine.length} runs)`,
          customdata: hoverColumns(hoverValues(x, errUnit), hoverValues(y, '', 3)),
          hovertemplate: `${c}<br>max error %{customdata[0]}<br>P ≤ x: %{customdata[1]}<extra></extra>` };
      }), {
        xaxis: { type: 'log', title: { text: withUnitLabel('max_error_after_settle', errUnit) }, exponentformat: 'power' },
        yaxis: { range: [0, 1.02], title: { text: 'fraction of runs' } },
        shapes: [tolMark.shape], annotations: [tolMark.annotation],
      }));
    } else body[0] = h('p.error.inline', 'samples.csv did not load: no CDF');
    wrap.append(h('div.row', ...body));
  }

  // Robustness map: the summary's own map, or any two dispersions from samples.csv.
  wrap.append(robustnessSection(summary, ctrls, rows, plots));

  // Sensitivity: Spearman rank correlation of each dispersed value with a metric.
  if (summary.sobol) wrap.append(sobolSection(summary, ctrls, plots));
  else wrap.append(sensitivitySection(summary, ctrls, plots));

  // Paired comparisons.
  wrap.append(pairedSection(summary.paired || [], plots));

  // Worst samples with replay.
  wrap.append(worstSection(summary, ctrls, rows, onReplay));

  wrap.draw = () => Promise.all(plots.map((p) => p()));
  return wrap;
}

function robustnessSection(summary, ctrls, rows, plots) {
  const spec = summary.spec || {};
  const disp = (spec.dispersions || []).filter((d) => d.distribution !== 'constant');
  const paths = disp.map((d) => d.path);
  const ranges = Object.fromEntries(disp.map((d) => [d.path, { low: d.low, high: d.high, log: d.distribution === 'loguniform' }]));
  const first = ctrls.find((c) => summary.controllers[c].robustness_map) || ctrls[0];
  const def = summary.controllers[first]?.robustness_map;
  const state = { controller: first, x: def?.x?.path || paths[0], y: def?.y?.path || paths[1] || paths[0] };
  const { el, box } = plotBox('plot-robustness', 'Robustness map: success rate over two dispersions', 420);
  const note = h('p.muted');
  const sel = (key, options) => h('select', { 'data-role': `map-${key}`, onchange: (e) => { state[key] = e.target.value; draw(); } },
    options.map((o) => h('option', { value: o, selected: o === state[key] }, key === 'controller' ? o : withUnitLabel(o, fieldUnit(o)))));
  const controls = h('div.controls',
    h('label', 'controller ', sel('controller', ctrls)),
    h('label', 'x ', sel('x', paths)), h('label', 'y ', sel('y', paths)));

  const draw = () => {
    const own = summary.controllers[state.controller]?.robustness_map;
    let map;
    // As many bins as the samples fill with about ten each; the campaign's own map when it has that count.
    const n = rows ? rows.filter((r) => r.controller === state.controller && r.error === '' && r.success !== '').length : 0;
    const bins = mapBins(n);
    if (own && own.x.path === state.x && own.y.path === state.y && (!rows || own.x.bins === bins)) {
      map = own;
      note.textContent = `From summary.json (all samples, ${own.x.bins} × ${own.y.bins ?? own.x.bins} bins as the campaign chose).`;
    } else if (rows) {
      map = robustnessMap(rows, state.controller, state.x, state.y, bins, ranges);
      note.textContent = `Binned in the page from samples.csv over the dispersions' ranges: ${bins} × ${bins} bins for ${n} samples (about ten or more per bin); ✕ marks a bin without samples.`;
    } else {
      note.textContent = 'samples.csv did not load: only the campaign\'s own map can be shown.';
      return Promise.resolve();
    }
    const centers = (ax, n) => ax.edges ? ax.edges.slice(0, -1).map((e, k) => (ax.scale === 'log' ? Math.sqrt(e * ax.edges[k + 1]) : (e + ax.edges[k + 1]) / 2)) : (ax.values || [...Array(n).keys()]);
    const nx = map.bins.length, ny = nx ? map.bins[0].length : 0;
    const xs = centers(map.x, nx), ys = centers(map.y, ny);
    const z = [], text = [];
    for (let k = 0; k < ny; k++) {
      z.push(map.bins.map((col) => col[k].rate));
      text.push(map.bins.map((col) => `${pct(col[k].rate, 0)} (${col[k].successes}/${col[k].count})`));
    }
    // Empty bins: no colour (no rate), and a ✕ so they do not read as a gap in the plot.
    const empty = { x: [], y: [], at: [] };
    map.bins.forEach((col, i) => col.forEach((cell, k) => { if (!cell.count) { empty.x.push(xs[i]); empty.y.push(ys[k]); empty.at.push([i, k]); } }));
    // Bin centres in the number rule with their fields' units.
    const ux = fieldUnit(map.x.path), uy = fieldUnit(map.y.path);
    const where = (i, k) => `${map.x.path} ≈ ${quantity(xs[i], ux)}<br>${map.y.path} ≈ ${quantity(ys[k], uy)}`;
    const customdata = [];
    for (let k = 0; k < ny; k++) customdata.push(map.bins.map((col, i) => where(i, k)));
    return render(el, [{
      type: 'heatmap', x: xs, y: ys, z, text, customdata, zmin: 0, zmax: 1, colorscale: SUCCESS_SCALE, xgap: 1, ygap: 1,
      colorbar: { title: { text: 'success' }, tickformat: '.0%' },
      hovertemplate: '%{customdata}<br>success %{text}<extra></extra>',
    }, {
      type: 'scatter', mode: 'markers', name: 'no samples', x: empty.x, y: empty.y, showlegend: empty.x.length > 0,
      customdata: empty.at.map(([i, k]) => where(i, k)),
      marker: { symbol: 'x-thin', size: 10, line: { width: 1.5, color: '#888' } },
      hovertemplate: '%{customdata}<br>no samples<extra></extra>',
    }], { xaxis: { title: { text: withUnitLabel(map.x.path, ux) }, type: map.x.scale === 'log' ? 'log' : undefined }, yaxis: { title: { text: withUnitLabel(map.y.path, uy) }, type: map.y.scale === 'log' ? 'log' : undefined } });
  };
  plots.push(draw);
  if (!paths.length) return section('Robustness map', h('p.muted', 'the campaign has no random dispersion'));
  return section('Robustness map', controls, box, note);
}

function sensitivitySection(summary, ctrls, plots) {
  const first = summary.controllers[ctrls[0]]?.sensitivity || {};
  const paths = Object.keys(first);
  const metrics = paths.length ? Object.keys(first[paths[0]]) : [];
  const state = { metric: metrics.includes('max_error_after_settle') ? 'max_error_after_settle' : metrics[0] };
  const { el, box } = plotBox('plot-sensitivity', 'Sensitivity: Spearman rank correlation of each dispersion with the metric', Math.max(260, 40 + paths.length * 14 * ctrls.length));
  const draw = () => render(el, ctrls.map((c, k) => ({
    type: 'bar', orientation: 'h', name: c, marker: { color: color(c, k) },
    y: paths, x: paths.map((p) => summary.controllers[c].sensitivity?.[p]?.[state.metric] ?? null),
    customdata: hoverValues(paths.map((p) => summary.controllers[c].sensitivity?.[p]?.[state.metric] ?? NaN), '', 3),
    hovertemplate: `${c}<br>%{y}<br>ρ_s = %{customdata}<extra></extra>`,
  })), { barmode: 'group', xaxis: { range: [-1, 1], title: { text: `Spearman ρ with ${state.metric}` } }, yaxis: { automargin: true, autorange: 'reversed' }, margin: { l: 200, r: 16, t: 30, b: 50 } });
  plots.push(draw);
  if (!paths.length) return section('Sensitivity', h('p.muted', 'no sensitivity in this summary'));
  const select = h('select', { 'data-role': 'sens-metric', onchange: (e) => { state.metric = e.target.value; draw(); } },
    metrics.map((m) => h('option', { value: m, selected: m === state.metric }, m)));
  return section('Sensitivity', h('div.controls', h('label', 'metric ', select)), box);
}

function pairedSection(paired, plots) {
  if (!paired.length) return section('Paired comparisons', h('p.muted', 'one controller only: nothing to compare'));
  const { el, box } = plotBox('plot-paired', 'Paired comparison on max_error_after_settle: share of common samples', 90 + paired.length * 45);
  const label = (p) => `${p.a} vs ${p.b}`;
  const part = (key, name, col) => ({
    type: 'bar', orientation: 'h', name, y: paired.map(label), x: paired.map((p) => p.max_error_after_settle[key]), marker: { color: col },
    customdata: hoverShares(paired.map((p) => p.max_error_after_settle[key])),
    hovertemplate: `%{y}: ${name} %{customdata}<extra></extra>`,
  });
  plots.push(() => render(el, [
    part('a_better', 'first lower error', '#4c78a8'), part('ties', 'tie', '#bbb'), part('b_better', 'second lower error', '#e45756'),
  ], { barmode: 'stack', xaxis: { range: [0, 1], tickformat: '.0%' }, margin: { l: 110, r: 16, t: 30, b: 30 } }));
  const t = table(['a vs b', 'common', 'a lower error', 'b lower error', 'ties', `${withUnitLabel('mean error a − b', metricUnit('max_error_after_settle'))} (95%)`,
    'only a succeeds', 'only b succeeds', 'both', 'neither', 'success a − b (95%)'],
  paired.map((p) => {
    const e = p.max_error_after_settle, s = p.success;
    return [label(p), p.common_samples, pct(e.a_better), pct(e.b_better), pct(e.ties),
      `${num(e.mean_difference)} ${interval(e.ci95, (v) => num(v))}`,
      pct(s.a_only), pct(s.b_only), pct(s.both), pct(s.neither), `${pct(s.mean_difference)} ${interval(s.ci95)}`];
  }), 'data compact');
  return section('Paired comparisons (same samples for every controller)', box, t);
}

function worstSection(summary, ctrls, rows, onReplay) {
  const body = [];
  // The rows' own text (a seed's exact digits), by sample and controller.
  const rowOf = new Map((rows || []).map((r) => [`${r.sample}|${r.controller}`, r]));
  // A rare-event campaign's chain states depend on the rows before them: the service does not replay them (docs/reliability.md).
  const replayable = !summary.reliability;
  if (!replayable) body.push(h('p.muted', 'The service does not replay the samples of a subset or importance-sampling campaign (a chain\'s draws depend on the rows before it): use `ftclab mc SPEC --replay I --controller C --rows samples.csv`.'));
  for (const c of ctrls) {
    const worst = summary.controllers[c].worst || [];
    const paths = worst.length ? Object.keys(worst[0].values || {}) : [];
    body.push(h('h4', `${c}: the ${worst.length} worst samples by max_error_after_settle`));
    // The replay button first: it is what the table is for.
    body.push(h('div.scroll-x', table([...(replayable ? [''] : []), 'sample', withUnitLabel('max error', metricUnit('max_error_after_settle')), 'diverged', 'success', ...paths.map(shortPath)],
      worst.map((w) => {
        const row = rowOf.get(`${w.sample}|${c}`);
        return [...(replayable ? [h('button.small', { 'data-role': 'replay', 'data-controller': c, 'data-sample': w.sample, title: `replay sample ${w.sample} with ${c}`,
          onclick: () => onReplay(w.sample, c) }, '▶ replay')] : []),
        w.sample, h('span', { 'data-value': w.max_error_after_settle ?? '' }, num(w.max_error_after_settle, 4)), num(w.diverged), num(w.success),
        ...paths.map((p) => h('span', { 'data-path': p }, drawnValue(p, w.values[p], row?.[p])))];
      }), 'data compact worst')));
  }
  return section('Worst samples', ...body);
}

// '/faults/0/start' → 'faults/0/start [s]', the whole pointer in the tooltip.
const shortPath = (p) => h('span', { title: p, 'data-role': 'column' }, withUnitLabel(p.replace(/^\//, ''), fieldUnit(p)));
