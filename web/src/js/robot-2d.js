// The planar robot drawn in SVG, in the x-y plane with one scale on both axes
// and the whole trace's reach in view: the base as a square, links as rods,
// mass centres as discs growing with mass, joints as discs coloured by ρ.
import { bounds, partSizes } from './robot-kinematics.js';

const NS = 'http://www.w3.org/2000/svg';
function svg(tag, attrs = {}, ...children) {
  const el = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  el.append(...children);
  return el;
}
const f = (v) => (Number.isFinite(v) ? v.toFixed(4) : '0');

// {el, draw(poses, points, colors)}: `points` are kinematics' worldPoints,
// `colors` one per joint (robot.joints order).
export function planarDrawing(robot, trace) {
  const { min, max } = bounds(robot, trace);
  const span0 = Math.max(max[0] - min[0], max[1] - min[1], 1e-3);
  const sizes = partSizes(robot, span0);
  const pad = sizes.base + 0.06 * span0;
  const [x0, x1, y0, y1] = [min[0] - pad, max[0] + pad, min[1] - pad, max[1] + pad];
  const span = Math.max(x1 - x0, y1 - y0);
  // SVG's y points down: world y is drawn as -y.
  const el = svg('svg', { viewBox: `${f(x0)} ${f(-y1)} ${f(x1 - x0)} ${f(y1 - y0)}`, preserveAspectRatio: 'xMidYMid meet',
    role: 'img', 'aria-label': 'the robot in the x-y plane', 'data-role': 'robot-canvas' });

  // A grid of round metres (past the view box, to the stage's edges), the origin (the
  // system's mass centre) and a scale bar: the drawing is to scale.
  const step = sizes.grid;
  const grid = svg('g', { stroke: '#e3e7ee', 'stroke-width': 1 });
  const [gx0, gx1, gy0, gy1] = [x0 - span, x1 + span, y0 - span, y1 + span].map((v) => Math.round(v / step) * step);
  for (let x = gx0; x <= gx1; x += step) grid.append(svg('line', { x1: f(x), x2: f(x), y1: f(-gy1), y2: f(-gy0), 'vector-effect': 'non-scaling-stroke' }));
  for (let y = gy0; y <= gy1; y += step) grid.append(svg('line', { x1: f(gx0), x2: f(gx1), y1: f(-y), y2: f(-y), 'vector-effect': 'non-scaling-stroke' }));
  const c = 2.5 * sizes.joint;
  const origin = svg('path', { d: `M${f(-c)} 0H${f(c)}M0 ${f(-c)}V${f(c)}`, stroke: '#b35900', 'stroke-width': 2, 'vector-effect': 'non-scaling-stroke' },
    svg('title', 'the system\'s mass centre (the origin)'));
  const font = 0.028 * span;
  const bar = svg('g', { transform: `translate(${f(x0 + 0.03 * span)} ${f(-y0 - 0.03 * span)})` },
    svg('path', { d: `M0 0H${f(step)}M0 ${f(-font / 3)}V${f(font / 3)}M${f(step)} ${f(-font / 3)}V${f(font / 3)}`, stroke: '#1d2330', 'stroke-width': 1.5, 'vector-effect': 'non-scaling-stroke' }),
    svg('text', { x: f(step / 2), y: f(-font * 0.6), 'font-size': f(font), 'text-anchor': 'middle', fill: '#1d2330' }, `${step} m`));

  const b = sizes.base;
  const base = svg('rect', { x: f(-b), y: f(-b), width: f(2 * b), height: f(2 * b), fill: '#dbe3f0', stroke: '#34405a', 'stroke-width': 1.5, 'vector-effect': 'non-scaling-stroke' });
  const rodStyle = { stroke: '#34405a', 'stroke-width': f(sizes.rod * 2), 'stroke-linecap': 'round' };
  const rods = robot.bodies.map((body) => body.ends.map(() => svg('line', rodStyle)));
  const coms = robot.bodies.map((body, k) => svg('circle', { r: f(sizes.com[k]), fill: '#667085', stroke: '#fff', 'stroke-width': 1, 'vector-effect': 'non-scaling-stroke' }));
  const joints = robot.bodies.map((body) => (body.joint === null ? null
    : svg('circle', { r: f(sizes.joint), stroke: '#1d2330', 'stroke-width': 1.5, 'vector-effect': 'non-scaling-stroke', 'data-role': 'robot-joint', 'data-joint': body.joint })));
  el.append(grid, bar, base, ...rods.flat(), ...coms, ...joints.filter(Boolean), origin);

  function draw(poses, points, colors) {
    const [w, , , z] = poses[0].q;
    const base0 = points[0];
    // The base turns about z: its angle from the quaternion (planar traces rotate about z only).
    base.setAttribute('transform', `translate(${f(base0.com[0])} ${f(-base0.com[1])}) rotate(${f((-2 * Math.atan2(z, w) * 180) / Math.PI)})`);
    points.forEach((p, k) => {
      const from = k === 0 ? p.com : p.origin;  // the base's rods start at its mass centre
      p.ends.forEach((e, m) => {
        const line = rods[k][m];
        line.setAttribute('x1', f(from[0])); line.setAttribute('y1', f(-from[1]));
        line.setAttribute('x2', f(e[0])); line.setAttribute('y2', f(-e[1]));
      });
      coms[k].setAttribute('cx', f(p.com[0])); coms[k].setAttribute('cy', f(-p.com[1]));
      const j = joints[k];
      if (j) { j.setAttribute('cx', f(p.origin[0])); j.setAttribute('cy', f(-p.origin[1])); j.setAttribute('fill', colors[robot.bodies[k].joint]); }
    });
  }
  return { el, draw };
}
