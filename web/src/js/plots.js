// Plotly with the page's look. Plotly is loaded by index.html as a classic
// script (vendor/plotly.min.js, copied from npm by build.mjs): window.Plotly.
import { h } from './dom.js';
import { controllerIndex } from './controllers.js';
import { pct, quantity, fieldUnit } from './format.js';
import { faultLabel } from './trace.js';

const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf'];
// Success rate: red at 0, amber at 0.5, green at 1.
export const SUCCESS_SCALE = [[0, '#c62828'], [0.5, '#f9d55b'], [1, '#1a9850']];
// The colour of v in [0, 1] on such a scale, linear between its stops (#rrggbb).
export function scaleColor(scale, v) {
  const x = Math.min(1, Math.max(0, v));
  const k = Math.max(1, scale.findIndex(([s]) => s >= x));
  const [[s0, c0], [s1, c1]] = [scale[k - 1], scale[k]];
  const f = s1 > s0 ? (x - s0) / (s1 - s0) : 0;
  const rgb = (c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16));
  const a = rgb(c0), b = rgb(c1);
  return '#' + a.map((ch, i) => Math.round(ch + (b[i] - ch) * f).toString(16).padStart(2, '0')).join('');
}
// Series that are no registered controller (a campaign's contender objects,
// named by the user) take these, so that they never share a controller's colour.
const OTHER_PALETTE = ['#393b79', '#637939', '#8c6d31', '#843c39', '#7b4173', '#3182bd', '#e6550d', '#31a354'];
// A controller's colour follows its place in the registry, a contender's its
// k-th of their own; an unnamed series (a joint's) takes the k-th.
export const color = (name, k = 0) => {
  const i = controllerIndex(name);
  if (i >= 0) return PALETTE[i % PALETTE.length];
  return name ? OTHER_PALETTE[k % OTHER_PALETTE.length] : PALETTE[k % PALETTE.length];
};

// Hover labels in the page's one number rule (format.js num() with the unit),
// not plotly's d3 formats: one string per point, for a trace's `customdata` or
// `text`, which its hovertemplate shows as %{customdata}, %{customdata[k]}, %{text}.
export const hoverValues = (values, unit = '', digits = 4) => Array.from(values, (v) => quantity(v, unit, digits));
export const hoverShares = (values, digits = 1) => Array.from(values, (v) => pct(v, digits));
// Several labels per point: [[a0, b0, …], [a1, b1, …], …] from columns [a, b, …].
export const hoverColumns = (...columns) => (columns.length ? columns[0].map((_, i) => columns.map((c) => c[i])) : []);

const BASE_LAYOUT = {
  margin: { l: 64, r: 16, t: 36, b: 44 },
  font: { family: 'system-ui, sans-serif', size: 12 },
  paper_bgcolor: '#fff',
  plot_bgcolor: '#fff',
  hovermode: 'closest',
  legend: { orientation: 'h', x: 0, y: 1.02, yanchor: 'bottom' },
};

// A plot in a titled box; `id` lets tests and links find it.
export function plotBox(id, title, height = 300) {
  const el = h('div.plot', { id, style: `height:${height}px`, 'data-plot': id });
  return { el, box: h('figure.plot-box', h('figcaption', title), el) };
}

// A value axis: logarithmic when the values are positive and span more than a
// decade (plotly's power labels), else linear with 3 significant digits (a
// log axis over a narrow range repeats one rounded label on every tick).
export function valueAxis(values) {
  const v = values.filter(Number.isFinite);
  return v.length > 1 && Math.min(...v) > 0 && Math.max(...v) / Math.min(...v) > 10
    ? { type: 'log', exponentformat: 'power' } : { type: 'linear', tickformat: '.3~g' };
}

export function render(el, traces, layout = {}) {
  const L = { ...BASE_LAYOUT, ...layout };
  if (layout.xaxis) L.xaxis = { automargin: true, ...layout.xaxis };
  if (layout.yaxis) L.yaxis = { automargin: true, ...layout.yaxis };
  return window.Plotly.react(el, traces, L, { responsive: true, displaylogo: false, modeBarButtonsToRemove: ['select2d', 'lasso2d'] });
}

// Vertical dashed lines at fault times with a label, for every time plot.
export function faultShapes(marks) {
  const shapes = marks.map((m) => ({
    type: 'line', xref: 'x', yref: 'paper', x0: m.t, x1: m.t, y0: 0, y1: 1,
    line: { color: '#b35900', width: 1, dash: 'dash' },
  }));
  const annotations = marks.map((m, k) => ({
    x: m.t, xref: 'x', y: 1 - 0.08 * (k % 3), yref: 'paper', yanchor: 'top', xanchor: 'left', showarrow: false,
    text: faultLabel(m), font: { size: 10, color: '#b35900' }, bgcolor: 'rgba(255,255,255,0.7)',
  }));
  return { shapes, annotations };
}

const REQ_COLOR = '#2e7d32';
const reqLabel = (extra) => ({ showarrow: false, font: { size: 11, color: REQ_COLOR }, bgcolor: 'rgba(255,255,255,0.8)', ...extra });

// The requirement on a time plot of tracking error: the settle time as a
// vertical line and, after it, the tolerance band ±tol (on a log plot of |e|,
// the line |e| = tol), each labelled with its value and unit. Not dashed like
// the fault marks (dashed lines are the faults).
export function requirementMarks(settle, tol, tEnd, log = false) {
  const shapes = [
    { type: 'line', name: 'settle time', xref: 'x', yref: 'paper', x0: settle, x1: settle, y0: 0, y1: 1, line: { color: REQ_COLOR, width: 1.5, dash: 'dashdot' } },
    log ? { type: 'line', name: 'tolerance', xref: 'x', yref: 'y', x0: settle, x1: tEnd, y0: tol, y1: tol, line: { color: REQ_COLOR, width: 2, dash: 'dot' } }
      : { type: 'rect', name: 'tolerance', xref: 'x', yref: 'y', x0: settle, x1: tEnd, y0: -tol, y1: tol, fillcolor: 'rgba(46,125,50,0.18)', line: { color: REQ_COLOR, width: 1 }, layer: 'below' },
  ];
  const annotations = [
    reqLabel({ x: settle, xref: 'x', y: 0, yref: 'paper', yanchor: 'bottom', xanchor: 'left', text: `settle time ${quantity(settle, fieldUnit('/evaluation/settle_time'))}` }),
    // Annotations on a log axis take log10 of the value (plotly), shapes the value itself.
    // Linear plot: under the band, clear of the fault labels along the top.
    reqLabel({ x: tEnd, xref: 'x', y: log ? Math.log10(tol) : -tol, yref: 'y', yanchor: log ? 'bottom' : 'top', xanchor: 'right', text: `tolerance ${log ? '|e| ≤ ' : '±'}${quantity(tol, fieldUnit('/evaluation/tolerance'))}` }),
  ];
  return { shapes, annotations };
}

// A metric's threshold on a plot whose y axis is the metric (the metric per
// evaluation): a horizontal line with its label, value and unit.
export function levelMark(y, label, logAxis = false) {
  return {
    shape: { type: 'line', name: label, xref: 'paper', yref: 'y', x0: 0, x1: 1, y0: y, y1: y, line: { color: REQ_COLOR, width: 2, dash: 'dot' } },
    annotation: reqLabel({ x: 1, xref: 'paper', y: logAxis ? Math.log10(y) : y, yref: 'y', yanchor: 'bottom', xanchor: 'right', text: label }),
  };
}

// A metric's threshold on a plot whose x axis is the metric (an ECDF, a
// histogram): a vertical line with its label, value and unit.
export function thresholdMark(x, label, logAxis = false) {
  return {
    shape: { type: 'line', name: label, xref: 'x', yref: 'paper', x0: x, x1: x, y0: 0, y1: 1, line: { color: REQ_COLOR, width: 2, dash: 'dot' } },
    annotation: reqLabel({ x: logAxis ? Math.log10(x) : x, xref: 'x', y: 0.02, yref: 'paper', yanchor: 'bottom', xanchor: 'left', text: label }),
  };
}
