// The parts of three.js the 3-D robot view uses, bundled by build.mjs (esbuild)
// into dist/vendor/three.js, one ES module: src/js/robot-3d.js imports it.
export {
  WebGLRenderer, Scene, PerspectiveCamera, Group, Mesh, BoxGeometry, CylinderGeometry, SphereGeometry,
  MeshStandardMaterial, HemisphereLight, DirectionalLight, GridHelper, AxesHelper, Color, Vector3, Quaternion,
} from 'three';
export { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
