// The page of `modyn view` (docs/cli.md). Every pose comes from the data
// modyn wrote into the page (its own kinematics, loops closed): open trees
// multiply the parent_T_body factors sampled per joint along the tree, models
// with loops and trajectories look whole poses up. No kinematics here.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('modyn-data').textContent);
const nb = data.bodies.length;
const scale = data.scale;

// --- transforms: 12 numbers, column-major 3 x 4 (R's columns, then p) ---
function slice12(a, body) {
  return a.slice(12 * body, 12 * body + 12);
}
function mul12(a, b) {
  const c = new Array(12);
  for (let col = 0; col < 4; ++col) {
    for (let r = 0; r < 3; ++r) {
      let s = a[r] * b[3 * col] + a[3 + r] * b[3 * col + 1] + a[6 + r] * b[3 * col + 2];
      if (col === 3) s += a[9 + r];
      c[3 * col + r] = s;
    }
  }
  return c;
}
function to16(t) {
  return [t[0], t[1], t[2], 0, t[3], t[4], t[5], 0, t[6], t[7], t[8], 0, t[9], t[10], t[11], 1];
}
function matrix4(t) {
  return new THREE.Matrix4().fromArray(to16(t));
}
function point(t, p) {
  return new THREE.Vector3(
    t[0] * p[0] + t[3] * p[1] + t[6] * p[2] + t[9],
    t[1] * p[0] + t[4] * p[1] + t[7] * p[2] + t[10],
    t[2] * p[0] + t[5] * p[1] + t[8] * p[2] + t[11],
  );
}

// --- the scene ---
const container = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(window.innerWidth, window.innerHeight);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f5f7);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8088a0, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1, -2, 3);
scene.add(sun);

// The camera looks at the model's middle from a distance set by its extent (z up).
const lo = new THREE.Vector3(Infinity, Infinity, Infinity);
const hi = new THREE.Vector3(-Infinity, -Infinity, -Infinity);
for (let i = 0; i < nb; ++i) {
  const p = new THREE.Vector3(data.base[12 * i + 9], data.base[12 * i + 10], data.base[12 * i + 11]);
  lo.min(p);
  hi.max(p);
}
for (const f of data.frames) {
  const p = point(slice12(data.base, f.body), [f.T[9], f.T[10], f.T[11]]);
  lo.min(p);
  hi.max(p);
}
for (let k = 0; k + 2 < data.points.length; k += 3) {  // a point cloud is in view too
  const p = new THREE.Vector3(data.points[k], data.points[k + 1], data.points[k + 2]);
  lo.min(p);
  hi.max(p);
}
const middle = lo.clone().add(hi).multiplyScalar(0.5);
const extent = Math.max(scale, lo.distanceTo(hi));
const camera = new THREE.PerspectiveCamera(40, window.innerWidth / window.innerHeight, scale / 100, scale * 1000);
camera.up.set(0, 0, 1);
camera.position.copy(middle).add(new THREE.Vector3(1.0, -1.5, 0.7).multiplyScalar(1.2 * extent));
// The panel covers the left: the picture's centre moves right by half its width.
const panelWidth = 290;
function frameView() {
  const w = window.innerWidth, h = window.innerHeight;
  camera.aspect = w / h;
  if (w > 2 * panelWidth) camera.setViewOffset(w, h, -panelWidth / 2, 0, w, h);
  camera.updateProjectionMatrix();
}
frameView();
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(middle);
controls.update();

const grid = new THREE.GridHelper(Math.max(1, Math.ceil(3 * scale)), Math.max(10, Math.ceil(30 * scale)) , 0x9099aa, 0xd0d4dc);
grid.rotation.x = Math.PI / 2;  // the XY plane (z up)
scene.add(grid);

const palette = [0x4c78a8, 0xf58518, 0x54a24b, 0xb279a2, 0x72b7b2, 0xeeca3b, 0x9d755d, 0xe45756];
const bodyGroups = [];
const axisObjects = [];
const frameObjects = [];

function shapeMesh(s, material) {
  let geometry;
  const m = matrix4(s.T);
  if (s.kind === 'box') {
    geometry = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
  } else if (s.kind === 'cylinder') {
    geometry = new THREE.CylinderGeometry(s.radius, s.radius, s.length, 32);
    geometry.rotateX(Math.PI / 2);  // URDF cylinders lie along z, three's along y
  } else if (s.kind === 'sphere') {
    geometry = new THREE.SphereGeometry(s.radius, 32, 16);
  } else if (s.kind === 'capsule') {
    const a = new THREE.Vector3(s.T[9], s.T[10], s.T[11]);
    const b = new THREE.Vector3(s.end[0], s.end[1], s.end[2]);
    const d = b.clone().sub(a);
    geometry = new THREE.CapsuleGeometry(s.radius, d.length(), 6, 16);
    const q = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.clone().normalize());
    m.compose(a.clone().add(b).multiplyScalar(0.5), q, new THREE.Vector3(1, 1, 1));
  } else if (s.kind === 'mesh') {
    geometry = new THREE.BufferGeometry();
    const v = new Float32Array(s.vertices.length);
    for (let k = 0; k < v.length; ++k) v[k] = s.vertices[k] * s.scale[k % 3];
    geometry.setAttribute('position', new THREE.BufferAttribute(v, 3));
    geometry.computeVertexNormals();
  } else {
    throw new Error('unknown shape ' + s.kind);
  }
  const mesh = new THREE.Mesh(geometry, material);
  mesh.matrixAutoUpdate = false;
  mesh.matrix.copy(m);
  return mesh;
}

for (let i = 0; i < nb; ++i) {
  const g = new THREE.Group();
  g.matrixAutoUpdate = false;
  g.name = data.bodies[i].name;
  const material = new THREE.MeshStandardMaterial({
    color: i === 0 ? 0x8a8f99 : palette[(i - 1) % palette.length],
    roughness: 0.6,
    metalness: 0.1,
    side: THREE.DoubleSide,
  });
  // Shapes derived from the inertia are see-through, so the bones, axes and
  // frames inside them show; URDF visuals are solid.
  const derived = material.clone();
  derived.transparent = true;
  derived.opacity = 0.45;
  derived.depthWrite = false;
  for (const s of data.bodies[i].shapes) g.add(shapeMesh(s, s.visual || s.kind === 'capsule' ? material : derived));
  scene.add(g);
  bodyGroups.push(g);
}
for (const a of data.axes) {
  const dir = new THREE.Vector3(a.axis[0], a.axis[1], a.axis[2]).normalize();
  const arrow = new THREE.ArrowHelper(dir, new THREE.Vector3(), 0.12 * scale, a.prismatic ? 0x8e44ad : 0xd35400,
                                      0.03 * scale, 0.015 * scale);
  bodyGroups[a.body].add(arrow);
  axisObjects.push(arrow);
}
for (const f of data.frames) {
  const triad = new THREE.AxesHelper(0.05 * scale);
  triad.matrixAutoUpdate = false;
  triad.matrix.copy(matrix4(f.T));
  bodyGroups[f.body].add(triad);
  frameObjects.push(triad);
}

// Bones: a cylinder between the origins of a body and its parent (consecutive
// joint origins), for bodies without URDF visuals; placed from the poses.
const boneRadius = 0.015 * scale;
const bones = [];
const boneMaterial = new THREE.MeshStandardMaterial({ color: 0x5d6470, roughness: 0.5 });
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 16);
for (let i = 1; i < nb; ++i) {
  const p = data.bodies[i].parent;
  if (p < 0 || data.bodies[p].visual) continue;
  const mesh = new THREE.Mesh(unitCylinder, boneMaterial);
  mesh.matrixAutoUpdate = false;
  scene.add(mesh);
  bones.push({ parent: p, child: i, mesh });
}
const jointBall = new THREE.SphereGeometry(1, 16, 8);
const jointBalls = [];
for (const a of data.axes) {
  if (data.bodies[a.body].visual) continue;
  const mesh = new THREE.Mesh(jointBall, boneMaterial);
  mesh.scale.setScalar(1.6 * boneRadius);
  bodyGroups[a.body].add(mesh);
  jointBalls.push(mesh);
}

// Loops: a rod as a line between its ends, a cut joint as a red ball at end a.
const closures = [];
const rodMaterial = new THREE.MeshStandardMaterial({ color: 0x2f3440, roughness: 0.4 });
const cutMaterial = new THREE.MeshStandardMaterial({ color: 0xd62728, roughness: 0.4 });
for (const l of data.closures) {
  const rod = l.kind === 'connecting rod';
  const mesh = new THREE.Mesh(rod ? unitCylinder : jointBall, rod ? rodMaterial : cutMaterial);
  mesh.matrixAutoUpdate = false;
  scene.add(mesh);
  closures.push({ loop: l, mesh, rod });
}

let cloud = null;
if (data.points.length > 0) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(data.points), 3));
  // A few pixels each, whatever the distance: a workspace's cells are many and small.
  cloud = new THREE.Points(geometry, new THREE.PointsMaterial({ color: 0x1f77b4, size: 3, sizeAttenuation: false }));
  scene.add(cloud);
}

// --- the poses ---
let world = [];
for (let i = 0; i < nb; ++i) world.push(slice12(data.base, i));
const sliderIndex = data.sliders.map(() => null);  // sample shown per slider (null: the base value)
let mode = 'pose';
let timeIndex = 0;
let frameCount = 0;
let robotVisible = true;

function composeTree() {
  const local = [];
  for (let i = 0; i < nb; ++i) local.push(slice12(data.base_local, i));
  data.sliders.forEach((s, k) => {
    const at = sliderIndex[k];
    if (at === null) return;
    s.bodies.forEach((b, j) => {
      local[b] = s.local.slice(12 * (at * s.bodies.length + j), 12 * (at * s.bodies.length + j) + 12);
    });
  });
  const w = [slice12(data.base, 0)];
  for (let i = 1; i < nb; ++i) w.push(mul12(w[data.bodies[i].parent], local[i]));
  return w;
}

function posesOf(array, sample) {
  const w = [];
  for (let i = 0; i < nb; ++i) w.push(array.slice(12 * (sample * nb + i), 12 * (sample * nb + i) + 12));
  return w;
}

function placeBetween(mesh, a, b, radius) {
  const d = b.clone().sub(a);
  const len = d.length();
  mesh.visible = robotVisible && len > 1e-9;
  if (len <= 1e-9) return;
  const q = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.divideScalar(len));
  mesh.matrix.compose(a.clone().add(b).multiplyScalar(0.5), q, new THREE.Vector3(radius, len, radius));
}

function render() {
  for (let i = 0; i < nb; ++i) bodyGroups[i].matrix.copy(matrix4(world[i]));
  for (const b of bones) {
    placeBetween(b.mesh, point(world[b.parent], [0, 0, 0]), point(world[b.child], [0, 0, 0]), boneRadius);
  }
  for (const c of closures) {
    const a = point(world[c.loop.body_a], c.loop.point_a);
    if (c.rod) {
      placeBetween(c.mesh, a, point(world[c.loop.body_b], c.loop.point_b), 0.6 * boneRadius);
    } else {
      c.mesh.matrix.compose(a, new THREE.Quaternion(), new THREE.Vector3(1, 1, 1).multiplyScalar(2.2 * boneRadius));
    }
  }
  renderer.render(scene, camera);
  ++frameCount;
}

function update() {
  if (mode === 'trajectory') {
    world = posesOf(data.trajectory.poses, timeIndex);
  } else if (!data.loops) {
    world = composeTree();
  } else {
    const k = sliderIndex.findIndex((x) => x !== null);
    if (k < 0) {
      world = posesOf(data.base, 0);
    } else {
      const s = data.sliders[k];
      if (s.closed[sliderIndex[k]]) world = posesOf(s.world, sliderIndex[k]);
    }
  }
  render();
}

// --- the panel ---
const panel = document.getElementById('panel');
function el(tag, attributes = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}
function fmt(x) {
  return Math.abs(x) >= 1000 || (Math.abs(x) < 1e-3 && x !== 0) ? x.toExponential(2) : x.toFixed(3);
}
panel.appendChild(el('h1', {}, 'modyn view: ' + data.name));
panel.appendChild(el('div', { class: 'note' },
  `${nb - 1} bodies, ${data.frames.length} frames, ${data.closures.length} loop elements. Drag to orbit, scroll to zoom.`));

const toggles = el('div');
for (const [name, objects, on] of [['frames', frameObjects, data.frames.length <= 40], ['joint axes', axisObjects, true], ['grid', [grid], true]]) {
  const box = el('input', { type: 'checkbox' });
  box.checked = on;
  for (const o of objects) o.visible = on;
  box.addEventListener('change', () => { for (const o of objects) o.visible = box.checked; render(); });
  const label = el('label');
  label.appendChild(box);
  label.appendChild(document.createTextNode(' ' + name + '  '));
  toggles.appendChild(label);
}
panel.appendChild(toggles);

const sliderInputs = [];
const sliderLabels = [];
function sampleValue(s, k) {
  return s.samples < 2 ? s.lower : s.lower + ((s.upper - s.lower) * k) / (s.samples - 1);
}
function showSlider(k) {
  const s = data.sliders[k];
  const at = sliderIndex[k];
  const value = at === null ? s.base : sampleValue(s, at);
  sliderInputs[k].value = String(at === null ? Math.round(((s.base - s.lower) / (s.upper - s.lower || 1)) * (s.samples - 1)) : at);
  const closed = !data.loops || at === null || s.closed[at];
  sliderLabels[k].textContent = closed ? fmt(value) : 'open';
}
function moveSlider(k, at) {
  if (data.loops) for (let j = 0; j < sliderIndex.length; ++j) if (j !== k) sliderIndex[j] = null;
  sliderIndex[k] = at;
  mode = 'pose';
  sliderIndex.forEach((_, j) => showSlider(j));
  update();
}
if (data.sliders.length > 0) {
  panel.appendChild(el('h2', {}, 'Joints'));
  panel.appendChild(el('div', { class: 'note' }, data.loops
    ? 'Loops closed by modyn: one joint at a time, the others at the base configuration (moving one resets the others); "open": the loops do not close there.'
    : 'Each joint sampled over its range; the poses are modyn\'s, composed along the tree.'));
  data.sliders.forEach((s, k) => {
    const row = el('label', { class: 'row' });
    row.appendChild(el('span', { title: s.joint }, s.joint));
    const input = el('input', { type: 'range', min: '0', max: String(s.samples - 1), step: '1' });
    const value = el('span', { class: 'value' });
    input.addEventListener('input', () => moveSlider(k, Number(input.value)));
    row.appendChild(input);
    row.appendChild(value);
    panel.appendChild(row);
    sliderInputs.push(input);
    sliderLabels.push(value);
    showSlider(k);
  });
}

let playing = false;
let timeInput = null;
let timeLabel = null;
function showTime() {
  if (!timeInput) return;
  timeInput.value = String(timeIndex);
  timeLabel.textContent = fmt(data.trajectory.t[timeIndex]) + ' s';
}
function goToSample(k) {
  timeIndex = Math.max(0, Math.min(data.trajectory.t.length - 1, k));
  mode = 'trajectory';
  showTime();
  update();
}
function nearestSample(t) {
  const ts = data.trajectory.t;
  let best = 0;
  for (let k = 1; k < ts.length; ++k) if (Math.abs(ts[k] - t) < Math.abs(ts[best] - t)) best = k;
  return best;
}
if (data.trajectory) {
  panel.appendChild(el('h2', {}, 'Trajectory'));
  const ts = data.trajectory.t;
  panel.appendChild(el('div', { class: 'note' }, `${ts.length} samples, ${fmt(ts[0])} to ${fmt(ts[ts.length - 1])} s`));
  const row = el('label', { class: 'row' });
  const button = el('button', {}, 'play');
  timeInput = el('input', { type: 'range', min: '0', max: String(ts.length - 1), step: '1', value: '0' });
  timeLabel = el('span', { class: 'value' });
  row.appendChild(button);
  row.appendChild(timeInput);
  row.appendChild(timeLabel);
  panel.appendChild(row);
  timeInput.addEventListener('input', () => { playing = false; button.textContent = 'play'; goToSample(Number(timeInput.value)); });
  let startClock = 0;
  let startTime = 0;
  const tick = (now) => {
    if (!playing) return;
    const t = startTime + (now - startClock) / 1000;
    if (t > ts[ts.length - 1]) { startClock = now; startTime = ts[0]; goToSample(0); } else goToSample(nearestSample(t));
    requestAnimationFrame(tick);
  };
  button.addEventListener('click', () => {
    playing = !playing;
    button.textContent = playing ? 'pause' : 'play';
    if (playing) {
      startClock = performance.now();
      startTime = ts[timeIndex] >= ts[ts.length - 1] ? ts[0] : ts[timeIndex];
      requestAnimationFrame(tick);
    }
  });
  showTime();
}
if (data.points.length > 0) panel.appendChild(el('div', { class: 'note' }, `${data.points.length / 3} points drawn.`));
for (const w of data.warnings) panel.appendChild(el('div', { class: 'warn' }, w));

controls.addEventListener('change', render);
window.addEventListener('resize', () => {
  frameView();
  renderer.setSize(window.innerWidth, window.innerHeight);
  render();
});
update();

// For tests and scripts: the state of the page, read back as numbers.
function bodyIndex(name) {
  const i = data.bodies.findIndex((b) => b.name === name);
  if (i < 0) throw new Error('no body ' + name);
  return i;
}
window.modynViewer = {
  ready: true,
  mode: () => mode,
  bodyNames: data.bodies.map((b) => b.name),
  frameNames: data.frames.map((f) => f.name),
  sliders: data.sliders.map((s) => ({ joint: s.joint, lower: s.lower, upper: s.upper, samples: s.samples, base: s.base })),
  times: data.trajectory ? data.trajectory.t.slice() : [],
  // Moves slider i to the sample nearest `value`; returns the joint value shown.
  setJoint(i, value) {
    const s = data.sliders[i];
    const k = Math.max(0, Math.min(s.samples - 1, Math.round(((value - s.lower) / (s.upper - s.lower || 1)) * (s.samples - 1))));
    moveSlider(i, k);
    return sampleValue(s, k);
  },
  // Shows the trajectory sample nearest t; returns its index.
  setTime(t) {
    goToSample(nearestSample(t));
    return timeIndex;
  },
  bodyPose: (name) => to16(world[bodyIndex(name)]),
  framePose(name) {
    const f = data.frames.find((x) => x.name === name);
    if (!f) throw new Error('no frame ' + name);
    return to16(mul12(world[f.body], f.T));
  },
  frameCount: () => frameCount,
  timeIndex: () => timeIndex,
  playing: () => playing,
  // The joint values of slider i's samples where the model can be drawn (all
  // of them for open trees; where the loops closed otherwise).
  closedSamples(i) {
    const s = data.sliders[i];
    const values = [];
    for (let k = 0; k < s.samples; ++k) if (!data.loops || s.closed[k]) values.push(sampleValue(s, k));
    return values;
  },
  pointCount: data.points.length / 3,
  setPointsVisible(on) {
    if (cloud) cloud.visible = on;
    render();
  },
  // Hides the panel (screenshots of the model alone).
  setPanelVisible(on) {
    panel.style.display = on ? '' : 'none';
  },
  // Hides the model (bodies, bones, loops) but not the grid or the points.
  setRobotVisible(on) {
    for (const g of bodyGroups) g.visible = on;
    for (const b of bones) b.mesh.visible = on;
    for (const c of closures) c.mesh.visible = on;
    robotVisible = on;
    render();
  },
};
