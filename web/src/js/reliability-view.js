// The rare-event parts of a campaign (issue 28): a reliability panel per
// controller when summary.json has `reliability` (subset simulation or
// cross-entropy importance sampling) and a Sobol' panel per controller and
// metric when it has `sobol`. campaign-view.js places them.
import { h, table, section } from './dom.js';
import { num, pct, sci, interval, metricUnit, fieldUnit, withUnitLabel, quantity } from './format.js';
import { plotBox, render, color, hoverValues, hoverColumns } from './plots.js';
import { clopperPearson, tailSpread } from './stats.js';
import { cellNumber } from './csv.js';

const METHOD_NAME = { subset: 'subset simulation', importance: 'cross-entropy importance sampling', monte_carlo: 'plain Monte Carlo' };
// Levels (stages) in order: a sequential palette from light to dark, so the eye follows the climb to the failure region.
const LEVEL_COLORS = ['#9ecae1', '#6baed6', '#4292c6', '#2171b5', '#08519c', '#08306b', '#041a3a'];
const levelColor = (k, n) => LEVEL_COLORS[n <= 1 ? LEVEL_COLORS.length - 1 : Math.round((k / (n - 1)) * (LEVEL_COLORS.length - 1))];

// A row fails the limit state: metric above the threshold, diverged, or an error (the engine's rule, docs/reliability.md).
function fails(r, ls) {
  if (r.error) return true;
  if (r.diverged === 'true') return true;
  const v = cellNumber(r[ls.metric]);
  return !Number.isFinite(v) || v > ls.threshold;
}

const TERMINATION = {
  converged: (step) => `the ${step}s reached the threshold`,
  max_levels: () => 'stopped at max_levels: the last level\'s own failures are counted',
  max_stages: () => 'stopped at max_stages before the threshold: the final stage samples a density that may miss the failure region',
  stalled: () => 'stalled on a plateau of equal responses below the threshold',
};
const SHORT_NAME = { subset: 'subset simulation', importance: 'importance sampling' };
// The interval as the page shows it: an open end (null) as the probability's bound, 0 or 1
// (the engine caps its upper end at 1, docs/reliability.md).
export const shownInterval = (rel) => [rel.ci95?.[0] ?? 0, rel.ci95?.[1] ?? 1];

// One sentence: the estimate, its interval, what it cost and what plain Monte Carlo would have cost.
export function reliabilitySentence(c, rel) {
  const ls = rel.limit_state || {};
  const u = metricUnit(ls.metric);
  const event = `P(${ls.metric} > ${num(ls.threshold)}${u ? ' ' + u : ''})`;
  const method = METHOD_NAME[rel.method] || rel.method;
  const stop = TERMINATION[rel.termination] ? TERMINATION[rel.termination](rel.method === 'subset' ? 'level' : 'stage') : `termination ${rel.termination}`;
  if (!(rel.failure_probability > 0)) {
    const [, hi] = clopperPearson(0, rel.simulations);
    return `${c}: no failure reached in ${rel.simulations} simulations (${method}; ${stop}): ${event} is estimated as 0, with no interval; ` +
      `plain Monte Carlo without a failure in as many runs would bound it below ${sci(hi)} (95%).`;
  }
  const ci = shownInterval(rel);
  const eq = rel.monte_carlo_equivalent_simulations;
  const gain = Number.isFinite(eq) && rel.simulations > 0 ? eq / rel.simulations : NaN;
  return `${c}: ${event} ≈ ${sci(rel.failure_probability)}, 95% interval ${interval(ci, sci)}, cov ${num(rel.cov, 2)}, ` +
    `from ${rel.simulations} simulations (${method}; ${stop}); ` +
    `plain Monte Carlo needs ≈ ${sci(eq)} simulations for the same cov` +
    (Number.isFinite(gain) ? (gain >= 1 ? ` (${sci(gain)}× more).` : ` (${sci(1 / gain)}× fewer: at this probability the rare-event method does not pay).`) : '.');
}

export function reliabilitySection(summary, ctrls, rows, plots) {
  const R = summary.reliability || {};
  const paths = (summary.spec?.dispersions || []).filter((d) => d.distribution !== 'constant').map((d) => d.path);
  const body = [];
  for (const [k, c] of ctrls.entries()) {
    const rel = R[c];
    if (!rel) continue;
    body.push(controllerPanel(c, k, rel, rows ? rows.filter((r) => r.controller === c) : null, paths, plots));
  }
  return section('Failure probability (rare-event estimate)', ...body);
}

function controllerPanel(c, k, rel, rows, paths, plots) {
  const ls = rel.limit_state || {};
  const u = metricUnit(ls.metric);
  const steps = rel.method === 'subset' ? (rel.levels || []) : (rel.stages || []);
  const stepName = rel.method === 'subset' ? 'level' : 'stage';
  const panel = h('div.reliability-panel', { 'data-controller': c },
    h('h4', c), h('p.headline', { 'data-role': 'reliability-sentence' }, reliabilitySentence(c, rel)));

  // 1. The estimate against plain Monte Carlo's exact interval on as many simulations.
  const n = rel.simulations, p = rel.failure_probability;
  const kMc = Math.round((p > 0 ? p : 0) * n);
  const cp = clopperPearson(kMc, n);
  const id = `plot-reliability-${c}`;
  const cmp = plotBox(id, `${c}: failure probability on a log axis, this estimate vs plain Monte Carlo on the same ${n} simulations`, 300);
  {
    const ci = shownInterval(rel);
    const lows = [ci[0], cp[0], p].filter((v) => v > 0);
    const highs = [ci[1], cp[1], p].filter((v) => v > 0);
    const floor = Math.pow(10, Math.floor(Math.log10(Math.min(...lows, cp[1])) - 1));
    const top = Math.pow(10, Math.ceil(Math.log10(Math.max(...highs)) + 0.3));
    const xEst = `${SHORT_NAME[rel.method] || rel.method}<br>${n} simulations`;
    const xMc = `plain Monte Carlo<br>${n} simulations, ${kMc} failure${kMc === 1 ? '' : 's'}`;
    const traces = [];
    if (p > 0) traces.push({
      type: 'scatter', mode: 'markers', name: 'estimate, 95% interval', x: [xEst], y: [p], marker: { size: 11, color: color(c, k) },
      error_y: { type: 'data', symmetric: false, array: [ci[1] - p], arrayminus: [p - ci[0]], thickness: 2, width: 10 },
      hovertemplate: `p̂ = ${sci(p, 3)}<br>95%: ${interval(ci, (v) => sci(v, 3))}<br>cov ${num(rel.cov, 3)}<extra></extra>`,
    });
    // Clopper–Pearson: with 0 failures the lower end is 0, drawn from the axis floor with an open end.
    traces.push({
      type: 'scatter', mode: 'lines+markers', name: 'plain Monte Carlo, exact (Clopper–Pearson) 95% interval',
      x: [xMc, xMc], y: [cp[0] > 0 ? cp[0] : floor, cp[1]], line: { color: '#777', width: 3 },
      marker: { symbol: [cp[0] > 0 ? 'line-ew' : 'triangle-down', 'line-ew'], size: [14, 14], color: '#777', line: { width: 3, color: '#777' } },
      hovertemplate: `plain Monte Carlo, ${kMc} of ${n} failing<br>95%: [${sci(cp[0], 3)}, ${sci(cp[1], 3)}]<extra></extra>`,
    });
    const annotations = [{ x: xMc, y: Math.log10(cp[1]), yanchor: 'bottom', showarrow: false, text: `≤ ${sci(cp[1])}`, font: { size: 11, color: '#555' } }];
    if (cp[0] === 0) annotations.push({ x: xMc, y: Math.log10(floor), xanchor: 'left', xshift: 12, showarrow: false, text: 'lower end 0 (no failure)', font: { size: 10, color: '#777' } });
    if (p > 0) annotations.push({ x: xEst, y: Math.log10(p), xanchor: 'left', xshift: 12, showarrow: false, text: `${sci(p)}`, font: { size: 11 } });
    plots.push(() => render(cmp.el, traces, {
      yaxis: { type: 'log', range: [Math.log10(floor) - 0.2, Math.log10(top)], exponentformat: 'power', title: { text: `P(${ls.metric} > ${num(ls.threshold)}${u ? ' ' + u : ''})` } },
      xaxis: { type: 'category' }, showlegend: false, annotations, margin: { l: 80, r: 16, t: 20, b: 60 },
    }));
  }

  // 2. The intermediate thresholds of the levels (stages) with the limit state's threshold.
  const thr = plotBox(`plot-levels-${c}`, `${c}: the threshold of each ${stepName} (failure: ${ls.metric} > ${num(ls.threshold)}${u ? ' ' + u : ''}, dashed)`, 300);
  {
    const x = steps.map((_, j) => `${stepName} ${j}`);
    const y = steps.map((s) => s.threshold);
    const pos = [...y, ls.threshold].filter((v) => v > 0);
    const log = pos.length === y.length + 1 && Math.max(...pos) / Math.min(...pos) > 10;
    const custom = steps.map((s) => rel.method === 'subset'
      ? `${s.samples} samples, ${s.failures} above the threshold<br>conditional probability ${num(s.conditional_probability, 3)}<br>acceptance rate ${pct(s.acceptance_rate)}`
      : `${s.samples} samples, ${s.elites} elites<br>|μ| after the stage ${num(s.shift, 3)}`);
    plots.push(() => render(thr.el, [{
      type: 'bar', x, y, name: `${stepName} threshold`, marker: { color: steps.map((_, j) => levelColor(j, steps.length)), line: { color: '#08306b', width: 1 } },
      text: y.map((v) => num(v, 3)), textposition: 'inside', insidetextanchor: 'end', textangle: 0,
      customdata: hoverColumns(hoverValues(y, u), custom), hovertemplate: '%{x}: threshold %{customdata[0]}<br>%{customdata[1]}<extra></extra>',
    }], {
      yaxis: { type: log ? 'log' : 'linear', exponentformat: 'power', title: { text: `${ls.metric}${u ? ` [${u}]` : ''}` } },
      xaxis: { type: 'category' }, showlegend: false, margin: { l: 80, r: 16, t: 20, b: 44 },
      shapes: [{ type: 'line', xref: 'paper', x0: 0, x1: 1, yref: 'y', y0: ls.threshold, y1: ls.threshold, line: { color: '#c62828', dash: 'dash', width: 2 } }],
      annotations: [{ xref: 'paper', x: 1, xanchor: 'right', y: log ? Math.log10(ls.threshold) : ls.threshold, yanchor: 'bottom', showarrow: false,
        text: `limit state ${num(ls.threshold)}${u ? ' ' + u : ''}`, font: { size: 11, color: '#c62828' } }],
    }));
  }
  const stepTable = rel.method === 'subset'
    ? table(['level', 'threshold', 'samples', 'above its threshold', 'P(level | previous)', 'acceptance', 'γ', 'cov'],
      steps.map((s, j) => [j, num(s.threshold, 4), s.samples, s.failures, num(s.conditional_probability, 3), pct(s.acceptance_rate), num(s.gamma, 3), num(s.cov, 3)]), 'data compact')
    : table(['stage', 'threshold', 'samples', 'elites', '|μ|'], steps.map((s, j) => [j, num(s.threshold, 4), s.samples, s.elites, num(s.shift, 3)]), 'data compact');
  const extra = rel.method === 'importance'
    ? h('p.muted', `final stage: ${rel.final_samples} samples, effective sample size ${num(rel.effective_sample_size, 3)}; design point (standard normal) `,
      Object.entries(rel.design_point || {}).map(([q, v]) => `${q} ${num(v, 3)}`).join(', '))
    : null;

  panel.append(h('div.row', cmp.box, thr.box), h('div.row', h('div', stepTable, extra)));

  // 3. The two dispersions the failure depends on most, coloured by level.
  if (!rows) panel.append(h('p.error.inline', 'samples.csv did not load: no scatter of the drawn values'));
  else if (!rows.length) panel.append(h('p.error.inline', { 'data-role': 'no-level-rows' },
    `samples.csv has no row of ${c} (a ${METHOD_NAME[rel.method] || rel.method} campaign of a server that kept none of its chains' rows), ` +
    `so there is no scatter of the drawn values by level here; \`ftclab mc\` on the same spec writes all ${rel.simulations} rows with their level`));
  else panel.append(levelScatter(c, rel, rows, paths, stepName, plots));
  return panel;
}

function levelScatter(c, rel, rows, paths, stepName, plots) {
  const ls = rel.limit_state || {};
  const level = (r) => Number(r.level);
  const last = Math.max(...rows.map(level).filter(Number.isFinite));
  const base = rows.filter((r) => level(r) === 0);
  const failing = rows.filter((r) => fails(r, ls));
  // Subset: the last level's rows (the chains' states nearest the failure region); importance: the failing rows.
  const tail = rel.method === 'subset' || failing.length < 3 ? rows.filter((r) => level(r) === last) : failing;
  // Importance sampling: the design point (the cross-entropy mean in standard normal coordinates) says it
  // directly, largest |μ*| first; subset simulation: the spread rule (tailSpread).
  const dp = rel.design_point || {};
  const byDesign = rel.method === 'importance' && paths.filter((q) => Number.isFinite(dp[q])).length >= 1;
  const ranked = byDesign
    ? paths.filter((q) => Number.isFinite(dp[q])).map((path) => ({ path, ratio: dp[path] })).sort((a, b) => Math.abs(b.ratio) - Math.abs(a.ratio))
    : tailSpread(base, tail, paths);
  if (ranked.length < 1) return h('p.muted', 'no dispersion varies: no scatter');
  const [px, py] = [ranked[0].path, (ranked[1] || ranked[0]).path];
  const box = plotBox(`plot-level-scatter-${c}`, `${c}: the two dispersions the failure depends on most, every simulated sample coloured by ${stepName}`, 380);
  const levels = [...new Set(rows.map(level).filter(Number.isFinite))].sort((a, b) => a - b);
  // Importance sampling's final stage is numbered max_stages in samples.csv: after the adaptive stages.
  const label = (j) => (rel.method === 'importance' && j >= (rel.stages || []).length ? 'final stage' : `${stepName} ${j}`);
  const traces = levels.map((j, pos) => {
    const mine = rows.filter((r) => level(r) === j);
    return {
      type: 'scatter', mode: 'markers', name: `${label(j)} (${mine.length})`, x: mine.map((r) => Number(r[px])), y: mine.map((r) => Number(r[py])),
      marker: { size: 5, color: levelColor(pos, levels.length), opacity: 0.85 },
      customdata: mine.map((r) => [r.sample, quantity(Number(r[px]), fieldUnit(px), 4), quantity(Number(r[py]), fieldUnit(py), 4), quantity(r[ls.metric] === '' ? NaN : Number(r[ls.metric]), metricUnit(ls.metric), 4)]),
      hovertemplate: `${label(j)}, sample %{customdata[0]}<br>${px} %{customdata[1]}<br>${py} %{customdata[2]}<br>${ls.metric} %{customdata[3]}<extra></extra>`,
    };
  });
  traces.push({
    type: 'scatter', mode: 'markers', name: `fails (${failing.length})`, x: failing.map((r) => Number(r[px])), y: failing.map((r) => Number(r[py])),
    marker: { size: 9, symbol: 'circle-open', color: '#c62828', line: { width: 1.5 } }, hoverinfo: 'skip',
  });
  plots.push(() => render(box.el, traces, { xaxis: { title: { text: withUnitLabel(px, fieldUnit(px)) } }, yaxis: { title: { text: withUnitLabel(py, fieldUnit(py)) } }, legend: { orientation: 'v', x: 1.02, y: 1, yanchor: 'top' }, margin: { l: 64, r: 150, t: 20, b: 44 } }));
  const rule = byDesign ? h('p.muted', { 'data-role': 'scatter-rule' },
    'Chosen by the design point: the largest shifts |μ*| of the sampling density in standard normal coordinates (0: the failure does not depend on it): ',
    ranked.map((d) => `${d.path} ${num(d.ratio, 2)}`).join(', '), '.') : h('p.muted', { 'data-role': 'scatter-rule' },
    `Chosen by the spread of each dispersion among ${rel.method === 'subset' || failing.length < 3 ? `the last ${stepName}'s rows (${stepName} ${last})` : 'the failing rows'} ` +
    `relative to its spread at ${stepName} 0 (standard deviation ratio; small = the failure confines it): `,
    ranked.map((d) => `${d.path} ${num(d.ratio, 2)}`).join(', '), '.');
  return h('div', box.box, rule);
}

// Sobol' indices: per controller, for a chosen metric, first and total indices with bootstrap 95% intervals, sorted by total.
export function sobolSection(summary, ctrls, plots) {
  const S = summary.sobol || {};
  const have = ctrls.filter((c) => S[c]);
  const metrics = have.length ? Object.keys(S[have[0]]) : [];
  const state = { metric: metrics.includes('max_error_after_settle') ? 'max_error_after_settle' : metrics[0] };
  const panels = [];
  const draws = [];
  for (const [k, c] of ctrls.entries()) {
    if (!S[c]) continue;
    const { el, box } = plotBox(`plot-sobol-${c}`, `${c}: Sobol' indices, bootstrap 95% intervals, sorted by total`, 300);
    const sums = h('p.headline', { 'data-role': 'sobol-sum', 'data-controller': c });
    const note = h('p.muted');
    const draw = () => {
      const m = S[c][state.metric] || {};
      const ps = Object.keys(m).filter((q) => q.startsWith('/')).sort((a, b) => (m[b].total ?? -Infinity) - (m[a].total ?? -Infinity));
      const sumFirst = Number.isFinite(m.sum_first) ? m.sum_first : ps.reduce((s, q) => s + (m[q].first || 0), 0);
      const rest = 1 - sumFirst;
      sums.textContent = `${c}, ${state.metric}: Σ first-order = ${num(sumFirst, 3)}` + (m.sum_first_ci95 ? ` ${interval(m.sum_first_ci95, (v) => num(v, 3))}` : '') +
        (rest >= 0 ? `, so interactions explain ≈ 1 − Σ = ${num(rest, 3)} of the variance`
          : `; 1 − Σ = ${num(rest, 3)} < 0 is estimation noise (Σ first cannot pass 1): no share for interactions can be read at this sample size`) + (m.variance !== undefined ? ` (variance ${num(m.variance, 3)}${metricUnit(state.metric) ? ` ${metricUnit(state.metric)}²` : ''})` : '') + '.';
      const ends = ps.flatMap((q) => [m[q].first, m[q].total]).filter(Number.isFinite);
      const hi = Math.max(1.05, ...ends.map((v) => v * 1.1)), lo = Math.min(0, ...ends.map((v) => v * 1.1));
      const cut = ps.some((q) => ['first', 'total'].some((key) => (m[q][`${key}_ci95`]?.[1] ?? 0) > hi || (m[q][`${key}_ci95`]?.[0] ?? 0) < lo));
      note.textContent = (m.rows !== undefined ? `${m.rows} base samples of the design used, ${m.rows_left_out || 0} left out (diverged or errored).` : '') +
        (cut ? ' Some intervals reach beyond the axis (cut there; hover a bar for its interval): few base samples give wide bootstrap intervals.' : '');
      const bar = (key, name, col) => ({
        type: 'bar', orientation: 'h', name, y: ps, x: ps.map((q) => m[q][key]), marker: { color: col },
        error_x: { type: 'data', symmetric: false, color: '#333',
          array: ps.map((q) => (m[q][`${key}_ci95`]?.[1] ?? m[q][key]) - m[q][key]), arrayminus: ps.map((q) => m[q][key] - (m[q][`${key}_ci95`]?.[0] ?? m[q][key])) },
        customdata: ps.map((q) => [num(m[q][key], 3), interval(m[q][`${key}_ci95`] || [NaN, NaN], (v) => num(v, 3))]),
        hovertemplate: `%{y}<br>${name} %{customdata[0]}, 95% %{customdata[1]}<extra></extra>`,
      });
      el.style.height = `${Math.max(220, 90 + ps.length * 46)}px`;
      return render(el, [bar('first', 'first-order S_i', '#9ecae1'), bar('total', 'total S_Ti', color(c, k))], {
        barmode: 'group', xaxis: { title: { text: `share of the variance of ${state.metric}` }, range: [lo, hi] },
        yaxis: { automargin: true, autorange: 'reversed' }, margin: { l: 200, r: 16, t: 30, b: 50 },
      });
    };
    draws.push(draw);
    plots.push(draw);
    panels.push(h('div.sobol-panel', { 'data-controller': c }, sums, box, note));
  }
  const select = h('select', { 'data-role': 'sobol-metric', onchange: (e) => { state.metric = e.target.value; draws.forEach((d) => d()); } },
    metrics.map((m) => h('option', { value: m, selected: m === state.metric }, m)));
  return section("What drives the metric: Sobol' indices (Saltelli first order, Jansen total)", h('div.controls', h('label', 'metric ', select)), h('div.row', ...panels));
}
