// The robot view of a simulation: the robot at one time of its trace (planar
// in SVG, spatial in WebGL), a time slider with play/pause, and its actuators
// coloured by their effectiveness ρ_i at that time, with a legend. The caller
// hears of every time change (onTime) to move its plots' cursors.
// For tests, the element carries data-state (loading, ready, no-webgl, error),
// data-index, data-t and data-colors (one colour per joint, robot.joints order).
import { h } from './dom.js';
import { num } from './format.js';
import { rowAt } from './trace.js';
import { robotProblem, bodyPoses, worldPoints } from './robot-kinematics.js';
import { planarDrawing } from './robot-2d.js';
import { scaleColor, SUCCESS_SCALE } from './plots.js';

const NO_RHO = '#98a2b3';  // a joint whose trace has no ρ column
const SPEEDS = [0.25, 0.5, 1, 2, 5, 10];
// ρ on the success rate's scale: red at 0 (failed), amber at 0.5, green at 1 (healthy).
const rhoColor = (rho) => (Number.isFinite(rho) ? scaleColor(SUCCESS_SCALE, rho) : NO_RHO);

export function robotView(trace, robot, { onTime = () => {} } = {}) {
  const root = h('section.card.robot-view', { 'data-role': 'robot-view', 'data-kind': robot && robot.kind, 'data-state': 'loading' },
    h('h3', `Robot (${robot && robot.kind === 'spatial' ? '3-D: drag to orbit, wheel to zoom' : 'x-y plane, to scale'})`));
  const problem = trace.data.t.length ? robotProblem(robot, trace) : 'the trace has no rows';
  if (problem) {
    root.dataset.state = 'error';
    root.append(h('p.error.inline', `The robot cannot be drawn: ${problem}`));
    return Object.assign(root, { start: async () => {}, setTime: () => {}, time: () => trace.data.t[0] ?? 0 });
  }

  const T = trace.data.t, last = T.length - 1;
  const rho = robot.joints.map((_, j) => trace.data[`rho${j + 1}`] || null);
  const stage = h('div.robot-stage', { 'data-role': 'robot-stage' });
  const slider = h('input', { type: 'range', min: 0, max: last, step: 1, value: 0, 'data-role': 'robot-time', 'aria-label': 'time' });
  const play = h('button.small', { type: 'button', 'data-role': 'robot-play' }, '▶ play');
  const speed = h('select', { 'aria-label': 'playback speed', 'data-role': 'robot-speed' },
    SPEEDS.map((s) => h('option', { value: s, selected: s === 1 }, `${s}× real time`)));
  const clock = h('span.robot-clock', { 'data-role': 'robot-clock' });
  const swatches = robot.joints.map(() => h('span.swatch'));
  const rhoText = robot.joints.map(() => h('span'));
  const legend = h('div.robot-legend',
    h('h4', 'Actuator effectiveness ρ'),
    h('div.rho-scale'), h('div.rho-scale-labels', h('span', '0 failed'), h('span', '0.5'), h('span', '1 healthy')),
    h('ul.robot-joints', robot.joints.map((name, j) => h('li', swatches[j], ` ${name}: `, rhoText[j]))),
    h('ul.robot-key',
      h('li', h('span.key-joint'), ' joint, coloured by ρ'),
      h('li', h('span.key-mass'), ' mass centre (size ∝ ∛mass)'),
      h('li', h('span.key-base'), ' base, and the rods of the links'),
      h('li', robot.kind === 'planar' ? h('span', h('b.key-origin', '+'), ' the system\'s mass centre (the origin); grid in round metres')
        : 'axes at the origin (x red, y green, z blue); floor grid in round metres')));
  root.append(h('div.robot-body', stage, legend), h('div.robot-controls', play, slider, clock, speed));

  let drawing = null, index = 0;
  function setIndex(i) {
    index = Math.min(last, Math.max(0, i));
    slider.value = index;
    const colors = rho.map((r) => rhoColor(r ? r[index] : NaN));
    clock.textContent = `t = ${T[index].toFixed(3)} s`;
    rho.forEach((r, j) => { swatches[j].style.background = colors[j]; rhoText[j].textContent = r ? num(r[index], 3) : 'no ρ in the trace'; });
    Object.assign(root.dataset, { index, t: T[index], colors: colors.join(',') });
    if (drawing) {
      const poses = bodyPoses(robot, trace, index);
      drawing.draw(poses, worldPoints(robot, poses), colors);
    }
    onTime(T[index]);
  }

  // Plays in the trace's own time, scaled by the speed; stops at the end or when the view leaves the page.
  let playing = false, clockT = 0, wall = 0;
  const stop = () => { playing = false; play.textContent = '▶ play'; root.dataset.playing = 'false'; };
  function frame(now) {
    if (!playing) return;
    if (!root.isConnected) return stop();
    clockT += ((now - wall) / 1000) * Number(speed.value);
    wall = now;
    const i = rowAt(trace, clockT);
    if (i !== index) setIndex(i);
    if (i >= last) return stop();
    requestAnimationFrame(frame);
  }
  play.addEventListener('click', () => {
    if (playing) return stop();
    if (index >= last) setIndex(0);
    playing = true; clockT = T[index]; wall = performance.now();
    play.textContent = '❚❚ pause'; root.dataset.playing = 'true';
    requestAnimationFrame(frame);
  });
  slider.addEventListener('input', () => { setIndex(Number(slider.value)); clockT = T[index]; });

  // The drawing needs the page's layout (the 3-D canvas its size): made once the view is in the document.
  root.start = async () => {
    let three = null;  // robot-3d.js and its three.js bundle load only for a spatial robot
    try {
      if (robot.kind === 'planar') drawing = planarDrawing(robot, trace);
      else drawing = (three = await import('./robot-3d.js')).spatialDrawing(robot, trace, stage);
      stage.append(drawing.el);
      root.dataset.state = 'ready';
    } catch (e) {
      const noGl = three !== null && e instanceof three.NoWebGL;
      stage.append(h('p.robot-message', { role: 'alert' }, noGl
        ? `The 3-D robot view needs WebGL, which this browser does not give the page: ${e.message}. The plots below are unaffected.`
        : `The robot view failed: ${e.message || e}`));
      root.dataset.state = noGl ? 'no-webgl' : 'error';
    }
    setIndex(index);
  };
  root.setTime = (t) => { setIndex(rowAt(trace, t)); clockT = T[index]; };
  root.time = () => T[index];
  Object.assign(root.dataset, { index: 0, t: T[0] });
  return root;
}
