// A compare job with "objectives" (result.json with `combined`): every
// contender's front on one plot, coloured by contender (training circles,
// validation diamonds with their 95% intervals), the combined non-dominated
// set ringed; per contender its share of the combined set and its
// hypervolume w.r.t. the common reference point; the combined points.
import { h, table, section, verdictLine } from './dom.js';
import { num, duration, interval, aggregateName, metricUnit, quantity } from './format.js';
import { plotBox, render, color } from './plots.js';
import { links } from './api.js';
import { downloads, linkDownload } from './download.js';
import { frontPoints, objectivePairs, axisType } from './pareto-view.js';

const COMBINED = '#111';

// One sentence: who owns how much of the combined front (training), and of the hypervolume.
export function paretoCompareVerdict(result) {
  const per = result.combined?.per_contender || [];
  const n = result.combined?.points?.length ?? 0;
  if (!per.length) return 'No contender ran: no fronts to compare.';
  const share = per.map((c) => `${c.controller} ${c.combined_points} (hypervolume ${num(c.hypervolume, 4)})`).join(', ');
  return `Combined front of ${per.length} contenders on the same training samples: ${n} points, ${share}; ` +
    `combined hypervolume ${num(result.combined.hypervolume, 4)}${result.cancelled ? ' (cancelled: the contenders that finished)' : ''}.`;
}

// Per contender its front (frontPoints of its tune-like entry) and which of its points are in the combined set.
export function contenderFronts(result) {
  const combined = result.combined?.points || [];
  return (result.contenders || []).map((c, k) => {
    const inCombined = new Set(combined.filter((p) => p.contender_index === k).map((p) => p.point));
    return { controller: c.controller, index: k, front: frontPoints(c).map((p) => ({ ...p, combined: inCombined.has(p.index) })) };
  });
}

// The traces of one objective pair on axes (xa, ya): per contender its front
// on training and on validation (error bars), then the combined set ringed.
function pairTraces(fronts, a, b, units, xa, ya, legend) {
  const ax = { xaxis: xa, yaxis: ya, showlegend: legend };
  const ends = (pts, k, side) => pts.map((p) => (side > 0 ? p.hi[k] - p.validation[k] : p.validation[k] - p.lo[k]))
    .map((v) => (Number.isFinite(v) ? v : 0));
  // Hovers in the page's number rule with the objectives' units (customdata is the click's [contender, point]).
  const label = (what, x, y) => `${what}<br>${quantity(x, units[a], 4)}, ${quantity(y, units[b], 4)}`;
  const hover = '%{text}<extra></extra>';
  const traces = [];
  fronts.forEach((f) => {
    const c = color(f.controller, f.index), pts = f.front;
    traces.push({ ...ax, type: 'scatter', mode: 'markers', name: `${f.controller} front (training)`, legendgroup: f.controller,
      x: pts.map((p) => p.train[a]), y: pts.map((p) => p.train[b]), customdata: pts.map((p) => [f.index, p.index]),
      marker: { size: 9, color: c, symbol: pts.map((p) => (p.feasible ? 'circle' : 'circle-open')) },
      text: pts.map((p) => label(`${f.controller} point ${p.index} (evaluation ${p.evaluation})${p.feasible ? '' : ', violates a constraint'} on training`, p.train[a], p.train[b])),
      hovertemplate: hover });
    const validated = pts.filter((p) => p.validation.length);
    if (validated.length) {
      traces.push({ ...ax, type: 'scatter', mode: 'markers', name: `${f.controller} on validation (95% interval)`, legendgroup: f.controller,
        x: validated.map((p) => p.validation[a]), y: validated.map((p) => p.validation[b]), customdata: validated.map((p) => [f.index, p.index]),
        marker: { size: 8, color: c, symbol: 'diamond-open', line: { width: 1.5, color: c } }, opacity: 0.75,
        error_x: { type: 'data', symmetric: false, array: ends(validated, a, 1), arrayminus: ends(validated, a, -1), color: c, thickness: 1, width: 2 },
        error_y: { type: 'data', symmetric: false, array: ends(validated, b, 1), arrayminus: ends(validated, b, -1), color: c, thickness: 1, width: 2 },
        text: validated.map((p) => label(`${f.controller} point ${p.index} on validation`, p.validation[a], p.validation[b])), hovertemplate: hover });
    }
  });
  const ringed = fronts.flatMap((f) => f.front.filter((p) => p.combined).map((p) => ({ f, p })));
  traces.push({ ...ax, type: 'scatter', mode: 'markers', name: 'combined front (training)', legendgroup: 'combined',
    x: ringed.map(({ p }) => p.train[a]), y: ringed.map(({ p }) => p.train[b]), customdata: ringed.map(({ f, p }) => [f.index, p.index]),
    marker: { size: 17, color: 'rgba(0,0,0,0)', line: { color: COMBINED, width: 2 } },
    text: ringed.map(({ f, p }) => label(`combined front: ${f.controller} point ${p.index}`, p.train[a], p.train[b])), hovertemplate: hover });
  return traces;
}

export function paretoCompareView(job, result) {
  const plots = [];
  const objectives = result.spec?.objectives || [];
  const fronts = contenderFronts(result);
  const combined = result.combined || {};
  const wrap = h('div.compare-view.pareto-compare-view');
  wrap.append(verdictLine(paretoCompareVerdict(result)));
  wrap.append(h('p.summary-line', `${fronts.length} contenders (${fronts.map((f) => f.controller).join(', ')}) · ${result.spec?.algorithm ?? ''} · `,
    `${result.evaluations ?? '–'} evaluations · ${result.simulations ?? '–'} simulations · ${duration(result.wall_s)} wall`));
  wrap.append(downloads(
    linkDownload('result.json', links.result(job.id), `compare-${job.id}-result.json`),
    linkDownload('history.csv', links.historyCsv(job.id), `compare-${job.id}-history.csv`)));
  const verdicts = result.verdict || [];
  if (verdicts.length) wrap.append(section('Per contender', h('ul', { 'data-role': 'verdicts' }, verdicts.map((v) => h('li', v)))));

  const pairs = objectivePairs(objectives.length);
  const units = objectives.map((o) => metricUnit(o.metric));
  {
    const { el, box } = plotBox('plot-compare-pareto', 'Every contender\'s front (training: circles, validation: diamonds with 95% intervals), the combined front ringed', pairs.length > 1 ? 420 : 460);
    const traces = [], layout = { margin: { l: 70, r: 16, t: 40, b: 56 }, legend: { orientation: 'h', x: 0, y: pairs.length > 1 ? -0.22 : -0.16, yanchor: 'top' } };
    pairs.forEach(([a, b], i) => {
      const s = i ? String(i + 1) : '';
      traces.push(...pairTraces(fronts, a, b, units, `x${s}`, `y${s}`, i === 0));
      const all = (k) => fronts.flatMap((f) => f.front.flatMap((p) => [p.train[k], p.validation[k]]));
      const dom = pairs.length > 1 ? [i / 3 + 0.04, (i + 1) / 3 - 0.04] : [0, 1];
      layout[`xaxis${s}`] = { domain: dom, title: { text: aggregateName(objectives[a], true) }, type: axisType(all(a)), exponentformat: 'power', automargin: true, anchor: `y${s}` };
      layout[`yaxis${s}`] = { title: { text: aggregateName(objectives[b], true) }, type: axisType(all(b)), exponentformat: 'power', automargin: true, anchor: `x${s}` };
    });
    plots.push(() => render(el, traces, layout));
    wrap.append(box);
  }

  const ref = Array.isArray(combined.reference_point)
    ? objectives.map((o, k) => `${aggregateName(o)} = ${num(combined.reference_point[k], 4)} ${metricUnit(o.metric)}`.trim()).join(', ') : 'none';
  wrap.append(section('Fronts (hypervolume w.r.t. one reference point for all)',
    h('p', { 'data-role': 'hv-reference' }, `Reference point (${combined.reference || '?'}): ${ref}`, combined.reference_rule ? h('span.muted', ` — ${combined.reference_rule}`) : null),
    h('div.scroll-x', table(['controller', 'front points', 'in the combined front', 'hypervolume', 'non-dominated on validation (among all)', 'evaluations', 'stop'],
      (combined.per_contender || []).map((p, k) => [p.controller, p.front_points, p.combined_points, num(p.hypervolume, 4),
        p.non_dominated_on_validation ?? '–', result.contenders?.[k]?.evaluations ?? '–', result.contenders?.[k]?.termination?.reason ?? '–']),
      'data compact fronts'))));

  const params = (c) => Object.keys(c.gains || {});
  wrap.append(section(`Combined front (${(combined.points || []).length} points, training; validation with its 95% interval)`,
    h('p.muted', objectives.map((o, k) => `objective ${k + 1}: ${aggregateName(o, true)}`).join(' · ')),
    h('div.scroll-x', table(['contender', 'point', 'evaluation', ...objectives.flatMap((o, k) => [`objective ${k + 1} train`, `objective ${k + 1} validation`]), 'gains'],
      (combined.points || []).map((p) => {
        const fp = fronts[p.contender_index]?.front?.[p.point];
        return [p.contender, p.point, p.evaluation,
          ...objectives.flatMap((o, k) => [num(p.objectives?.[k], 4), fp ? `${num(fp.validation[k], 4)} ${interval([fp.lo[k], fp.hi[k]], (x) => num(x, 3))}` : '–']),
          params(p).map((n) => `${n} ${num(p.gains[n], 4)}`).join(', ')];
      }), 'data compact combined'))));
  wrap.draw = () => Promise.all(plots.map((p) => p()));
  return wrap;
}
