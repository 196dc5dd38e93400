// One run's figures, as in the source paper: joint angles against their
// references, tracking errors (linear and log), torques, base attitude (θ0 of a
// planar robot; a spatial one's quaternion and roll, pitch, yaw), and for
// AFTC the estimates 1 − b̂ and K̂; fault times marked on every plot. With the
// robot's geometry, the robot animated along the trace above them, its time a
// cursor on every plot (a click on a plot moves it there).
import { h, table, section, verdictLine } from './dom.js';
import { simulationVerdict, settleTime, tolerance } from './verdict.js';
import { num, quantity, metricUnit, fieldUnit, withUnitLabel } from './format.js';
import { plotBox, render, faultShapes, color, requirementMarks, hoverValues, hoverColumns } from './plots.js';
import { jointCount, hasColumns, faultTimes, traceToCsv } from './trace.js';
import { decimate } from './stats.js';
import { downloads, blobDownload } from './download.js';
import { robotView } from './robot-view.js';
import { baseAttitude, hasQuaternion } from './attitude.js';

// A time series; its hover in the page's number rule, with the plot's unit.
const line = (x, y, name, unit, extra = {}) => ({
  type: 'scatter', mode: 'lines', x, y, name,
  customdata: hoverColumns(hoverValues(x, fieldUnit('/simulation/duration')), hoverValues(y, unit)),
  hovertemplate: `${name}<br>t = %{customdata[0]}<br>%{customdata[1]}<extra></extra>`, ...extra,
});

// The figures of one trace; returns the container. `title` names the run,
// `metrics` (optional) is the core's metrics object, `extraDownloads` adds links,
// `robot` (optional) the geometry the robot view draws (docs/web.md, "Robot view").
export function simulationView(trace, { title = 'Simulation', metrics = null, extraDownloads = [], fileBase = 'trace', robot = null, scenario = null, controller = null } = {}) {
  const n = jointCount(trace);
  const marks = faultTimes(trace);
  const { shapes, annotations } = faultShapes(marks);
  const D = trace.data;
  const joints = [...Array(n).keys()].map((i) => i + 1);

  const wrap = h('div.sim-view');
  wrap.append(h('h2', title));
  // The rule of the run's scenario (defaults when the view has none) and whether this run meets it.
  if (metrics) wrap.append(verdictLine(simulationVerdict(metrics, scenario, controller)));
  wrap.append(downloads(
    blobDownload('trace JSON', `${fileBase}.json`, () => JSON.stringify({ columns: trace.columns, data: trace.data }), 'application/json'),
    blobDownload('trace CSV', `${fileBase}.csv`, () => traceToCsv(trace), 'text/csv'),
    metrics && blobDownload('metrics JSON', `${fileBase}-metrics.json`, () => JSON.stringify({ metrics }, null, 2), 'application/json'),
    ...extraDownloads));

  const top = h('div.row');
  // The right-hand column: fault times, and what a caller adds (wrap.side).
  wrap.side = h('div', section('Fault times (first trace row with the new ρ)', marks.length
    ? table(['joint', withUnitLabel('t', fieldUnit('/faults/0/start')), 'effectiveness ρ after'], marks.map((m) => [m.joint, num(m.t, 4), num(m.to, 3)]))
    : h('p.muted', 'no actuator fault in this run')));
  if (metrics) top.append(section('Metrics', metricsTable(metrics)));
  top.append(wrap.side);
  wrap.append(top);

  const cursor = robot ? timeCursor() : null;
  const panel = robot ? robotView(trace, robot, { onTime: (t) => cursor.move(t) }) : null;
  if (panel) wrap.append(panel);

  const grid = h('div.plot-grid');
  wrap.append(grid);
  const plots = [];
  const add = (id, title, traces, yaxis = {}, more = {}) => {
    const { el, box } = plotBox(id, title);
    grid.append(box);
    plots.push(async () => {
      // This plot's own marks (the requirement on the error plots), then the cursor, last.
      const { marks = { shapes: [], annotations: [] }, ...rest } = more;
      const own = [...shapes, ...marks.shapes];
      await render(el, traces, { shapes: cursor ? [...own, cursor.shape(panel.time())] : own,
        annotations: [...annotations, ...marks.annotations], xaxis: { title: { text: withUnitLabel('t', fieldUnit('/simulation/duration')) } }, yaxis, ...rest });
      if (!cursor) return;
      cursor.plots.push({ el, at: own.length });
      el.on('plotly_click', (ev) => ev.points.length && panel.setTime(ev.points[0].x));
    });
  };
  const dec = (cols) => decimate(D.t, cols.map((c) => D[c]));

  // The trace's units: its columns are scenario quantities (angles as the
  // initial joint angles, torques as the actuators' limits) and AFTC estimates.
  const angle = fieldUnit('/initial/joint_angles/0'), torque = fieldUnit('/actuators/torque_limit/0');
  const tolText = (tol, settle) => `tolerance ${quantity(tol, fieldUnit('/evaluation/tolerance'))} after ${quantity(settle, fieldUnit('/evaluation/settle_time'))}`;
  { const cols = joints.flatMap((j) => [`q${j}`, `q${j}_ref`]); const d = dec(cols);
    add('plot-angles', withUnitLabel('Joint angles q and references q_ref', angle),
      cols.map((c, k) => line(d.t, d.ys[k], c, angle, { line: { color: color('', Math.floor(k / 2)), dash: c.endsWith('_ref') ? 'dot' : 'solid' } })),
      { title: { text: angle } }); }
  { const cols = joints.map((j) => `e${j}`); const d = dec(cols);
    // The requirement: |e_i| within the tolerance from the settle time on (the scenario's, or the defaults).
    const settle = settleTime(scenario), tol = tolerance(scenario), tEnd = D.t[D.t.length - 1];
    add('plot-errors', `${withUnitLabel('Tracking errors e = q − q_ref', angle)}, ${tolText(tol, settle)}`, cols.map((c, k) => line(d.t, d.ys[k], c, angle, { line: { color: color('', k) } })),
      { title: { text: angle } }, { marks: requirementMarks(settle, tol, tEnd) });
    const abs = d.ys.map((y) => y.map((v) => Math.max(Math.abs(v), 1e-10)));
    add('plot-errors-log', `${withUnitLabel('Tracking errors |e| (log scale)', angle)}, ${tolText(tol, settle)}`, cols.map((c, k) => line(d.t, abs[k], `|${c}|`, angle, { line: { color: color('', k) } })),
      { type: 'log', title: { text: angle }, exponentformat: 'power' }, { marks: requirementMarks(settle, tol, tEnd, true) }); }
  { const cols = joints.map((j) => `tau${j}`); const d = dec(cols);
    add('plot-torques', withUnitLabel('Commanded torques τ', torque), cols.map((c, k) => line(d.t, d.ys[k], c, torque, { line: { color: color('', k) } })), { title: { text: torque } }); }
  if (hasQuaternion(trace.columns)) {
    // A spatial base: its attitude is a rotation in 3-D, not one angle (θ0 is
    // the planar model's; its sign would follow qz and jump).
    const a = baseAttitude(D);
    const q = decimate(D.t, [a.q.w, a.q.x, a.q.y, a.q.z]);
    add('plot-base-quat', 'Base attitude quaternion (qw, qx, qy, qz; the sign kept continuous)',
      ['qw', 'qx', 'qy', 'qz'].map((c, k) => line(q.t, q.ys[k], c, '', { line: { color: color('', k) } })), { title: { text: 'component' } });
    const e = decimate(D.t, [a.roll, a.pitch, a.yaw]);
    const u = fieldUnit('/initial/base_angle');
    add('plot-base-rpy', `${withUnitLabel('Base attitude roll, pitch, yaw', u)} (z-y′-x″, unwrapped)`,
      ['roll', 'pitch', 'yaw'].map((c, k) => line(e.t, e.ys[k], c, u, { line: { color: color('', k) } })), { title: { text: u } });
  } else {
    const d = dec(['base_angle']);
    const u = fieldUnit('/initial/base_angle');
    add('plot-base', withUnitLabel('Base attitude θ0', u), [line(d.t, d.ys[0], 'θ0', u, { line: { color: '#444' } })], { title: { text: u } });
  }
  if (hasColumns(trace, 'b_hat', 'k_hat')) {
    const d = dec(['b_hat', 'k_hat']);
    const kUnit = metricUnit('k_hat_final');
    add('plot-aftc', `AFTC estimates 1 − b̂ and ${withUnitLabel('K̂', kUnit)}`, [
      line(d.t, d.ys[0].map((b) => 1 - b), '1 − b_hat', metricUnit('effectiveness_estimate_final'), { line: { color: '#9467bd' } }),
      line(d.t, d.ys[1], 'K_hat', kUnit, { line: { color: '#ff7f0e' }, yaxis: 'y2' }),
    ], { title: { text: '1 − b_hat' } }, { yaxis2: { overlaying: 'y', side: 'right', title: { text: withUnitLabel('K_hat', kUnit) }, automargin: true } });
  }
  const rhoCols = joints.map((j) => `rho${j}`).filter((c) => trace.columns.includes(c));
  if (rhoCols.length) {
    const d = dec(rhoCols);
    add('plot-rho', 'Actuator effectiveness ρ (the faults)', rhoCols.map((c, k) => line(d.t, d.ys[k], c, fieldUnit('/faults/0/effectiveness'), { line: { color: color('', k), shape: 'hv' } })),
      { range: [-0.05, 1.05] });
  }
  // Plotly needs the elements in the document to size them: draw on the next frame.
  wrap.draw = () => Promise.all([...plots.map((p) => p()), panel && panel.start()]);
  return wrap;
}

// The robot view's time as a vertical line on every time plot: each plot's last
// shape (`at`, after its fault and requirement marks). Plotly takes a few ms a
// plot, so while one move is drawn the next waits, and only the latest is drawn.
function timeCursor() {
  const plots = [];
  let next = null, moving = false;
  async function move(t) {
    next = t;
    if (moving) return;
    moving = true;
    while (next !== null) {
      const x = next;
      next = null;
      await Promise.all(plots.map(({ el, at }) => window.Plotly.relayout(el, { [`shapes[${at}].x0`]: x, [`shapes[${at}].x1`]: x })));
    }
    moving = false;
  }
  const shape = (x) => ({ type: 'line', xref: 'x', yref: 'paper', x0: x, x1: x, y0: 0, y1: 1, line: { color: '#1d2330', width: 1.5 } });
  return { plots, move, shape };
}

// The metrics that decide the requirement (docs/scenario.md, `evaluation`) come first, marked.
const DECIDING = ['success', 'max_error_after_settle', 'diverged', 'diverged_at'];
export function metricsTable(m) {
  const keys = [...DECIDING.filter((k) => k in m), ...Object.keys(m).filter((k) => !DECIDING.includes(k))];
  const rows = keys.map((k) => [k, typeof m[k] === 'number' ? quantity(m[k], metricUnit(k), 4) : num(m[k])]);
  const t = table(['metric', 'value'], rows, 'data compact');
  keys.forEach((k, i) => { if (DECIDING.includes(k)) t.tBodies[0].rows[i].classList.add('decides'); });
  t.tBodies[0].rows[0]?.setAttribute('title', 'the first rows decide the requirement');
  return t;
}
