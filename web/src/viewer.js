// The 3D view of graspmap's pages (report.html, `graspmap view`): the object's points, the top
// grasps as gripper outlines coloured by grade, the support plane. The page carries its data as
// JSON in <script type="application/json" id="graspmap-view-data"> (docs/viewer.md); this file
// is bundled with three.js into one minified script at build time (web/package.json).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

// Grade in [0, 1] to a colour: red (0) through yellow (0.5) to green (1).
export function gradeColor(grade) {
  const g = Math.min(1, Math.max(0, Number.isFinite(grade) ? grade : 0));
  const color = new THREE.Color();
  color.setHSL((g * 120) / 360, 0.85, 0.45);
  return color;
}

function pointsObject(cloud) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(cloud.points, 3));
  const size = Math.max(cloud.radius / 45, 0.001);
  return new THREE.Points(geometry, new THREE.PointsMaterial({ color: 0x1f3b73, size }));
}

// The 12 edges of box [lo, hi] (its local frame), as pairs of corner indices (bit i: axis i at hi).
const EDGES = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];

// One grasp's outline: each box of the gripper (a finger's box moved along its closing axis x by
// the cell's travel), through the box's wrist_from_local and the grasp's pose into the object
// frame. Returns the segments' end points, flat.
export function graspOutline(gripper, grasp) {
  const [w, x, y, z] = grasp.q;  // stored (w, x, y, z); three.js takes (x, y, z, w)
  const pose = new THREE.Matrix4().compose(
    new THREE.Vector3(...grasp.p), new THREE.Quaternion(x, y, z, w), new THREE.Vector3(1, 1, 1));
  const out = [];
  for (const box of gripper.boxes) {
    const shift = box.finger >= 0 ? grasp.travel[box.finger] || 0 : 0;
    const f = box.wrist_from_local;
    const local = new THREE.Matrix4().set(f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], f[9], f[10], f[11], 0, 0, 0, 1);
    const m = pose.clone().multiply(local);
    const corners = [];
    for (let i = 0; i < 8; ++i) {
      corners.push(new THREE.Vector3(
        (i & 1 ? box.hi[0] : box.lo[0]) + shift, i & 2 ? box.hi[1] : box.lo[1], i & 4 ? box.hi[2] : box.lo[2]).applyMatrix4(m));
    }
    for (const [a, b] of EDGES) out.push(corners[a].x, corners[a].y, corners[a].z, corners[b].x, corners[b].y, corners[b].z);
  }
  return out;
}

function outlinesObject(gripper, grasps) {
  const positions = [], colors = [];
  for (const grasp of grasps) {
    const segment = graspOutline(gripper, grasp);
    const c = gradeColor(grasp.grade);
    positions.push(...segment);
    for (let v = 0; v < segment.length / 3; ++v) colors.push(c.r, c.g, c.b);
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
  return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
}

// The support plane n . p + d = 0 as a grid square of side 3 radius around the object's foot.
function planeObject(cloud) {
  const [nx, ny, nz, d] = cloud.plane;
  const normal = new THREE.Vector3(nx, ny, nz).normalize();
  const grid = new THREE.GridHelper(3 * cloud.radius, 12, 0x888888, 0xcccccc);
  grid.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), normal);
  grid.position.copy(normal.clone().multiplyScalar(-d));
  return grid;
}

function buildGroup(data, scene) {
  const cloud = data.clouds[scene.cloud];
  const group = new THREE.Group();
  group.add(pointsObject(cloud));
  if (scene.grasps.length && scene.gripper >= 0) group.add(outlinesObject(data.grippers[scene.gripper], scene.grasps));
  if (cloud.plane) group.add(planeObject(cloud));
  return group;
}

function disposeGroup(group) {
  group.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) o.material.dispose();
  });
}

function options(select, values) {
  select.replaceChildren(...values.map((v) => new Option(v, v)));
}

function unique(values) {
  return [...new Set(values)];
}

export function startViewer(root, data) {
  const canvas = root.querySelector('canvas');
  const caption = root.querySelector('.gm-caption');
  const designSelect = root.querySelector('select.gm-design');
  const objectSelect = root.querySelector('select.gm-object');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xffffff, 1);
  const world = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 100);
  camera.up.set(0, 0, 1);  // object frame: z is up when the object rests on a support
  const controls = new OrbitControls(camera, canvas);
  let current = null;

  const render = () => renderer.render(world, camera);
  const resize = () => {
    const width = canvas.clientWidth || 640, height = canvas.clientHeight || 480;
    renderer.setSize(width, height, false);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
    render();
  };

  const show = (scene) => {
    if (current) {
      world.remove(current);
      disposeGroup(current);
    }
    current = buildGroup(data, scene);
    world.add(current);
    const r = Math.max(data.clouds[scene.cloud].radius, 0.01);
    camera.near = r / 100;
    camera.far = r * 100;
    // The object's sphere fills about half the view; the grasps around it stay in sight.
    const distance = (1.9 * r) / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
    camera.position.set(2.2, -2.6, 1.8).normalize().multiplyScalar(distance);
    controls.target.set(0, 0, 0);
    controls.update();
    caption.textContent = scene.caption;
    root.dataset.scene = scene.design + ' | ' + scene.object;
    resize();
  };

  const scenes = data.scenes;
  const select = () => {
    const found = scenes.find((s) => s.design === designSelect.value && s.object === objectSelect.value);
    if (found) show(found);
    else caption.textContent = 'no map for ' + designSelect.value + ' on ' + objectSelect.value + ' (failed)';
  };
  options(designSelect, unique(scenes.map((s) => s.design)));
  options(objectSelect, unique(scenes.map((s) => s.object)));
  designSelect.hidden = objectSelect.hidden = scenes.length < 2;
  designSelect.addEventListener('change', select);
  objectSelect.addEventListener('change', select);
  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);
  if (scenes.length) show(scenes[0]);
  root.dataset.ready = 'true';
}

function main() {
  const element = document.getElementById('graspmap-view-data');
  const root = document.getElementById('graspmap-view');
  if (!element || !root) return;
  startViewer(root, JSON.parse(element.textContent));
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', main);
else main();
