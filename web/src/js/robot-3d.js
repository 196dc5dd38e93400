// The spatial robot drawn with three.js (WebGL), z up, with orbit and zoom:
// the base as a cube, links as rods, mass centres as balls growing with mass,
// joints as balls coloured by ρ with a short bar along their axis. Drawn on
// demand (a new pose, a camera move, a resize), not in a loop.
import {
  WebGLRenderer, Scene, PerspectiveCamera, Group, Mesh, BoxGeometry, CylinderGeometry, SphereGeometry,
  MeshStandardMaterial, HemisphereLight, DirectionalLight, GridHelper, AxesHelper, Color, Vector3, Quaternion, OrbitControls,
} from '../vendor/three.js';
import { bounds, partSizes } from './robot-kinematics.js';

// Thrown when the browser gives no WebGL 2 context: the view says so.
export class NoWebGL extends Error {}

const UP = new Vector3(0, 1, 0);  // a three.js cylinder's own axis
function rod(from, to, radius, material) {
  const a = new Vector3(...from), d = new Vector3(...to).sub(a);
  const mesh = new Mesh(new CylinderGeometry(radius, radius, d.length(), 16), material);
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(UP, d.clone().normalize());
  return mesh;
}

// {el, draw(poses, points, colors)} in `stage` (sized by the page's CSS).
export function spatialDrawing(robot, trace, stage) {
  if (!document.createElement('canvas').getContext('webgl2')) throw new NoWebGL('this browser gives the page no WebGL 2 context');
  let renderer;
  try {
    renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    throw new NoWebGL(`WebGL did not start (${e.message})`);
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const el = renderer.domElement;
  el.dataset.role = 'robot-canvas';

  const { min, max } = bounds(robot, trace);
  const span = Math.max(max[0] - min[0], max[1] - min[1], max[2] - min[2], 1e-3);
  const sizes = partSizes(robot, span);
  // The camera frames the whole motion, the base's cube included.
  const lo = new Vector3(...min).subScalar(sizes.base), hi = new Vector3(...max).addScalar(sizes.base);
  const centre = lo.clone().add(hi).multiplyScalar(0.5), radius = hi.distanceTo(lo) / 2;
  const scene = new Scene();
  scene.background = new Color('#f8f9fb');
  scene.add(new HemisphereLight('#ffffff', '#8a93a6', 2.2));
  const sun = new DirectionalLight('#ffffff', 1.6);
  sun.position.set(span, -1.5 * span, 2.5 * span);
  scene.add(sun);
  // A floor grid of round metres under the whole motion, and the world axes at the origin (x red, y green, z blue).
  const cells = Math.ceil((1.6 * span) / sizes.grid);
  const grid = new GridHelper(cells * sizes.grid, cells, '#b8c0cc', '#dde2ea');
  grid.rotation.x = Math.PI / 2;
  grid.position.set(centre.x, centre.y, min[2] - sizes.base);
  scene.add(grid, new AxesHelper(sizes.grid));

  const steel = new MeshStandardMaterial({ color: '#34405a', metalness: 0.2, roughness: 0.6 });
  const massMaterial = new MeshStandardMaterial({ color: '#8a93a6', roughness: 0.5 });
  const jointMaterials = robot.joints.map(() => new MeshStandardMaterial({ color: '#98a2b3', roughness: 0.4 }));
  const frames = robot.bodies.map((body, k) => {
    const g = new Group();
    const from = k === 0 ? body.com : [0, 0, 0];  // the base's rods start at its mass centre
    for (const e of body.ends) if (Math.hypot(e[0] - from[0], e[1] - from[1], e[2] - from[2]) > 1e-9) g.add(rod(from, e, sizes.rod, steel));
    const ball = new Mesh(new SphereGeometry(sizes.com[k], 20, 14), massMaterial);
    ball.position.set(...body.com);
    g.add(ball);
    if (k === 0) {
      const box = new Mesh(new BoxGeometry(2 * sizes.base, 2 * sizes.base, 2 * sizes.base),
        new MeshStandardMaterial({ color: '#c9d3e3', roughness: 0.7, transparent: true, opacity: 0.55 }));
      box.position.set(...body.com);
      g.add(box);
    } else if (body.joint !== null) {
      g.add(new Mesh(new SphereGeometry(sizes.joint, 20, 14), jointMaterials[body.joint]));
      const u = body.axis.map((c) => (c * 2.2 * sizes.joint) / Math.hypot(...body.axis));
      g.add(rod(u.map((c) => -c), u, sizes.rod * 0.6, steel));
    }
    scene.add(g);
    return g;
  });

  const camera = new PerspectiveCamera(40, 1, span / 200, span * 50);
  camera.up.set(0, 0, 1);
  // From the front right, above; the box's sphere is loose around a robot, so closer than it needs.
  camera.position.copy(centre).addScaledVector(new Vector3(1, -1.4, 0.9).normalize(), (0.65 * radius) / Math.tan((20 * Math.PI) / 180));
  const controls = new OrbitControls(camera, el);
  controls.target.copy(centre);
  controls.update();
  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);
  const fit = () => {
    const w = stage.clientWidth, h = stage.clientHeight;
    if (!w || !h) return;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  };
  new ResizeObserver(fit).observe(stage);
  fit();

  const q = new Quaternion();
  function draw(poses, points, colors) {
    poses.forEach((pose, k) => {
      frames[k].position.set(...pose.p);
      frames[k].quaternion.copy(q.set(pose.q[1], pose.q[2], pose.q[3], pose.q[0]));  // three.js orders x, y, z, w
    });
    jointMaterials.forEach((m, j) => m.color.set(colors[j]));
    render();
  }
  return { el, draw };
}
