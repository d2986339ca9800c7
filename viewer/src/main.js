// corridor's 3D viewer: draws the scene `corridor view` embedded in the page (the
// corridor-view/1 JSON of src/view/viewer_page.cc, in <script id="corridor-data">) with three.js.
// The map frame is kept as it is (x east, y north, z up, metres): the camera's up is +z.
//
// window.corridorViewer exposes the state the browser test (tests/view) checks, the same state
// the controls show a person: which layers are on, the time on the slider, where the vehicle is.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { Line2 } from 'three/examples/jsm/lines/Line2.js';
import { LineGeometry } from 'three/examples/jsm/lines/LineGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';

const NAVIGATION = ['ins', 'gps', 'optical_flow', 'landmark'];
const NAVIGATION_LABEL = {
  ins: 'INS only', gps: 'GPS/INS', optical_flow: 'optical flow/INS', landmark: 'landmark/INS',
};
const GUIDANCE = ['waypoint', 'wall_following'];
const AVAILABILITY_LABEL = {
  gps: 'GPS', optical_flow: 'optical flow', landmark: 'landmark', wall: 'wall in range',
};

function fail(message) {
  const box = document.getElementById('error');
  box.textContent = message;
  box.style.display = 'block';
  console.error(message);
}

function element(tag, attributes = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function formatNumber(value, digits = 1) {
  if (value === null || value === undefined || !Number.isFinite(value)) return '–';
  return value.toLocaleString('en-US', {
    minimumFractionDigits: digits, maximumFractionDigits: digits,
  });
}

// Symmetric 3 x 3 shape [xx, xy, xz, yy, yz, zz] -> lower Cholesky factor L (L L^T = M), as a
// Matrix4 mapping the unit sphere onto the ellipsoid {x : x^T M^-1 x <= 1} centred at c.
// A semi-definite M (a flat corridor at the start) gets a tiny floor so that the factor exists.
function ellipsoidMatrix(m, c, out) {
  const floor = 1e-6;
  const l11 = Math.sqrt(Math.max(m[0], floor));
  const l21 = m[1] / l11;
  const l31 = m[2] / l11;
  const l22 = Math.sqrt(Math.max(m[3] - l21 * l21, floor));
  const l32 = (m[4] - l31 * l21) / l22;
  const l33 = Math.sqrt(Math.max(m[5] - l31 * l31 - l32 * l32, floor));
  out.set(l11, 0, 0, c[0], l21, l22, 0, c[1], l31, l32, l33, c[2], 0, 0, 0, 1);
  return out;
}

function lerpArray(a, b, s) {
  const out = new Array(a.length);
  for (let i = 0; i < a.length; ++i) out[i] = a[i] + s * (b[i] - a[i]);
  return out;
}

// Node n of a path as {p, t, nav, guid, ex, aug}.
function pathNode(path, n) {
  const at = (array, width) => array ? array.slice(n * width, n * width + width) : null;
  return {
    p: at(path.p, 3), t: path.t[n], nav: path.nav[n], guid: path.guid[n],
    ex: at(path.ex, 6), aug: at(path.aug, 6),
  };
}

// The state along a path at time t: position and shapes interpolated linearly between nodes,
// as the planner's swept-volume test interpolates them (safety.h).
function stateAt(path, t) {
  const count = path.t.length;
  if (count === 1 || t <= path.t[0]) return { ...pathNode(path, 0), edge: 0 };
  for (let n = 1; n < count; ++n) {
    if (t <= path.t[n] || n === count - 1) {
      const a = pathNode(path, n - 1);
      const b = pathNode(path, n);
      const span = b.t - a.t;
      const s = span > 0 ? Math.min(1, Math.max(0, (t - a.t) / span)) : 1;
      return {
        p: lerpArray(a.p, b.p, s), t, nav: b.nav, guid: b.guid, edge: n,
        ex: a.ex && lerpArray(a.ex, b.ex, s), aug: a.aug && lerpArray(a.aug, b.aug, s),
      };
    }
  }
  return { ...pathNode(path, count - 1), edge: count - 1 };
}

// Samples along a path for the corridor tube: every node, and between nodes often enough that
// neighbouring ellipsoids overlap (spacing at most half the smaller semi-axis, at most 48 a
// edge, 6000 in all).
function corridorSamples(path, key) {
  const samples = [];
  const count = path.t.length;
  const budget = 6000;
  for (let n = 0; n < count; ++n) {
    const b = pathNode(path, n);
    if (n > 0) {
      const a = pathNode(path, n - 1);
      const length = Math.hypot(b.p[0] - a.p[0], b.p[1] - a.p[1], b.p[2] - a.p[2]);
      const small = Math.sqrt(Math.max(1e-6, Math.min(a[key][0], a[key][3], a[key][5],
        b[key][0], b[key][3], b[key][5])));
      const steps = Math.min(48, Math.max(1, Math.ceil(length / (0.5 * small))));
      for (let s = 1; s < steps; ++s) {
        samples.push({ p: lerpArray(a.p, b.p, s / steps), m: lerpArray(a[key], b[key], s / steps) });
      }
    }
    samples.push({ p: b.p, m: b[key] });
  }
  if (samples.length <= budget) return samples;
  const thinned = [];
  for (let i = 0; i < budget; ++i) thinned.push(samples[Math.floor(i * samples.length / budget)]);
  return thinned;
}

function decodeBase64(text) {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

class Viewer {
  constructor(data) {
    this.data = data;
    this.layers = new Map();  // name -> {label, objects, checkbox}
    this.time = 0;
    this.playing = false;
    this.container = document.getElementById('view');
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setSize(window.innerWidth, window.innerHeight);
    this.renderer.setClearColor(0xf4f5f7, 1);
    this.container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.5, 1e5);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8470, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(0.4, -0.7, 1.0);
    this.scene.add(sun);
    this.lineMaterials = [];

    this.bounds = this.sceneBounds();
    this.addGround();
    this.addBuildings();
    this.addGpsDenied();
    this.addAvailabilitySlice();
    this.addPaths();
    this.addCorridors();
    this.addMarkers();
    this.addSimulation();
    this.addVehicle();

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.frameCamera();
    this.buildInfo();
    this.buildLayerPanel();
    this.buildLegend();
    this.buildTimeControls();
    window.addEventListener('resize', () => this.resize());
    this.setTime(0);
  }

  sceneBounds() {
    const box = new THREE.Box3();
    const d = this.data;
    if (d.lattice) {
      const o = d.lattice.origin, r = d.lattice.resolution, s = d.lattice.size;
      box.expandByPoint(new THREE.Vector3(o[0] - r[0] / 2, o[1] - r[1] / 2, o[2] - r[2] / 2));
      box.expandByPoint(new THREE.Vector3(o[0] + (s[0] - 0.5) * r[0], o[1] + (s[1] - 0.5) * r[1],
        o[2] + (s[2] - 0.5) * r[2]));
    }
    const path = d.plan.smoothed || d.plan.raw;
    if (path) {
      for (let i = 0; i < path.p.length; i += 3) {
        box.expandByPoint(new THREE.Vector3(path.p[i], path.p[i + 1], path.p[i + 2]));
      }
    }
    for (const p of [d.start, d.goal]) if (p) box.expandByPoint(new THREE.Vector3(...p));
    if (box.isEmpty()) box.set(new THREE.Vector3(-10, -10, 0), new THREE.Vector3(10, 10, 10));
    return box;
  }

  addLayer(name, label, objects, visible, group = 'layers') {
    for (const o of objects) {
      o.visible = visible;
      this.scene.add(o);
    }
    this.layers.set(name, { label, objects, visible, group });
  }

  setLayer(name, visible) {
    const layer = this.layers.get(name);
    if (!layer) throw new Error(`no layer '${name}'`);
    layer.visible = visible;
    for (const o of layer.objects) o.visible = visible;
    if (layer.checkbox) layer.checkbox.checked = visible;
    this.render();
  }

  addGround() {
    const b = this.bounds;
    const size = new THREE.Vector3();
    b.getSize(size);
    const z = this.data.lattice ? b.min.z : 0;
    const grid = new THREE.GridHelper(Math.max(size.x, size.y) * 1.2, 24, 0xb8bcc6, 0xd9dce3);
    grid.rotation.x = Math.PI / 2;
    const centre = new THREE.Vector3();
    b.getCenter(centre);
    grid.position.set(centre.x, centre.y, z - 0.01);
    this.addLayer('grid', 'ground grid', [grid], true);
  }

  boxMesh(flat, colour, opacity) {
    const count = flat.length / 6;
    const geometry = new THREE.BoxGeometry(1, 1, 1);
    const material = new THREE.MeshLambertMaterial({
      color: colour, transparent: opacity < 1, opacity, depthWrite: opacity >= 1,
    });
    const mesh = new THREE.InstancedMesh(geometry, material, Math.max(1, count));
    mesh.count = count;
    const m = new THREE.Matrix4();
    for (let i = 0; i < count; ++i) {
      const [x0, y0, z0, x1, y1, z1] = flat.slice(6 * i, 6 * i + 6);
      m.makeScale(x1 - x0, y1 - y0, z1 - z0);
      m.setPosition((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
      mesh.setMatrixAt(i, m);
    }
    mesh.instanceMatrix.needsUpdate = true;
    return mesh;
  }

  addBuildings() {
    const boxes = this.data.boxes;
    if (!boxes) return;
    const p = this.data.palette;
    const objects = [];
    if (boxes.building.length) objects.push(this.boxMesh(boxes.building, p.building, 1));
    if (boxes.other.length) objects.push(this.boxMesh(boxes.other, p.other, 0.85));
    if (objects.length) this.addLayer('buildings', 'buildings', objects, true);
    if (boxes.ground.length) {
      this.addLayer('terrain', 'terrain', [this.boxMesh(boxes.ground, p.ground, 1)], true);
    }
  }

  addGpsDenied() {
    const boxes = this.data.boxes;
    if (!boxes || !boxes.gps_denied) return;
    const mesh = this.boxMesh(boxes.gps_denied, this.data.palette.gps_denied, 0.28);
    mesh.renderOrder = 1;
    this.addLayer('gps_denied', 'GPS-denied space', [mesh], false);
  }

  // One horizontal layer of the availability maps as a texture: the chosen mode's availability
  // at every free node of layer k (available: its colour; unavailable: grey), occupied nodes
  // clear.
  addAvailabilitySlice() {
    const a = this.data.availability;
    if (!a || !this.data.lattice) return;
    this.availabilityBytes = decodeBase64(a.nodes);
    const s = this.data.lattice.size;
    this.sliceTexture = new THREE.DataTexture(new Uint8Array(s[0] * s[1] * 4), s[0], s[1]);
    this.sliceTexture.magFilter = THREE.NearestFilter;
    this.sliceTexture.minFilter = THREE.NearestFilter;
    const o = this.data.lattice.origin, r = this.data.lattice.resolution;
    const plane = new THREE.Mesh(new THREE.PlaneGeometry(s[0] * r[0], s[1] * r[1]),
      new THREE.MeshBasicMaterial({
        map: this.sliceTexture, transparent: true, side: THREE.DoubleSide, depthWrite: false,
      }));
    plane.position.set(o[0] + (s[0] - 1) * r[0] / 2, o[1] + (s[1] - 1) * r[1] / 2, 0);
    plane.renderOrder = 2;
    this.slicePlane = plane;
    this.sliceMode = 'gps';
    this.sliceLayer = a.default_layer;
    this.addLayer('availability', 'availability slice', [plane], false);
    this.updateSlice();
  }

  updateSlice() {
    if (!this.sliceTexture) return;
    const d = this.data, s = d.lattice.size;
    const bit = d.availability.bits[this.sliceMode];
    const k = this.sliceLayer;
    const on = new THREE.Color(d.palette.availability[this.sliceMode]);
    const pixels = this.sliceTexture.image.data;
    for (let j = 0; j < s[1]; ++j) {
      for (let i = 0; i < s[0]; ++i) {
        const id = (k * s[1] + j) * s[0] + i;
        const value = this.availabilityBytes[id];
        const q = 4 * (j * s[0] + i);
        if (value & d.availability.bits.free) {
          const available = (value & bit) !== 0;
          pixels[q] = available ? on.r * 255 : 150;
          pixels[q + 1] = available ? on.g * 255 : 150;
          pixels[q + 2] = available ? on.b * 255 : 150;
          pixels[q + 3] = available ? 150 : 70;
        } else {
          pixels[q + 3] = 0;
        }
      }
    }
    this.sliceTexture.needsUpdate = true;
    const o = d.lattice.origin, r = d.lattice.resolution;
    this.slicePlane.position.z = o[2] + k * r[2];
    if (this.sliceLabel) {
      this.sliceLabel.textContent = `k ${k}, z ${formatNumber(o[2] + k * r[2], 1)} m`;
    }
    this.render();
  }

  lineFor(points, colour, width, dashed, opacity = 1) {
    const geometry = new LineGeometry();
    geometry.setPositions(points);
    const material = new LineMaterial({
      color: colour, linewidth: width, dashed, dashSize: 2.5, gapSize: 1.8,
      transparent: opacity < 1, opacity, worldUnits: false,
    });
    material.resolution.set(window.innerWidth, window.innerHeight);
    this.lineMaterials.push(material);
    const line = new Line2(geometry, material);
    line.computeLineDistances();
    return line;
  }

  // A path as one line per run of edges with the same modes: the navigation mode's colour,
  // dashed under wall following.
  pathLines(path, width, opacity) {
    const lines = [];
    const count = path.t.length;
    let first = 1;
    for (let n = 1; n <= count; ++n) {
      const same = n < count && path.nav[n] === path.nav[first] && path.guid[n] === path.guid[first];
      if (n < count && same) continue;
      if (n > first || count === 1) {
        const points = path.p.slice(3 * (first - 1), 3 * n);
        if (points.length >= 6) {
          const nav = NAVIGATION[path.nav[first]] || 'ins';
          const dashed = GUIDANCE[path.guid[first]] === 'wall_following';
          lines.push(this.lineFor(points, this.data.palette.navigation[nav], width, dashed, opacity));
        }
      }
      first = n;
    }
    return lines;
  }

  addPaths() {
    const plan = this.data.plan;
    if (plan.raw) this.addLayer('raw', 'raw path', this.pathLines(plan.raw, 2, 0.55), true);
    if (plan.smoothed) {
      this.addLayer('smoothed', 'smoothed path', this.pathLines(plan.smoothed, 4.5, 1), true);
    }
  }

  corridorMesh(path, key, colour, opacity) {
    const samples = corridorSamples(path, key);
    const geometry = new THREE.SphereGeometry(1, 20, 14);
    const material = new THREE.MeshLambertMaterial({
      color: colour, transparent: true, opacity, depthWrite: false,
    });
    const mesh = new THREE.InstancedMesh(geometry, material, Math.max(1, samples.length));
    mesh.count = samples.length;
    const m = new THREE.Matrix4();
    samples.forEach((s, i) => mesh.setMatrixAt(i, ellipsoidMatrix(s.m, s.p, m)));
    mesh.instanceMatrix.needsUpdate = true;
    mesh.renderOrder = 3;
    return mesh;
  }

  addCorridors() {
    const path = this.data.plan.smoothed || this.data.plan.raw;
    if (!path) return;
    const p = this.data.palette;
    this.addLayer('corridor', '2σ execution corridor',
      [this.corridorMesh(path, 'ex', p.corridor, 0.10)], true);
    if (path.aug) {
      this.addLayer('augmented', 'augmented safety corridor',
        [this.corridorMesh(path, 'aug', p.augmented, 0.05)], false);
    }
  }

  marker(position, colour, radius) {
    const mesh = new THREE.Mesh(new THREE.SphereGeometry(radius, 20, 14),
      new THREE.MeshLambertMaterial({ color: colour }));
    mesh.position.set(...position);
    return mesh;
  }

  addMarkers() {
    const d = this.data, p = d.palette;
    const size = new THREE.Vector3();
    this.bounds.getSize(size);
    this.markerRadius = Math.max(0.6, 0.008 * Math.max(size.x, size.y));
    const objects = [];
    if (d.start) objects.push(this.marker(d.start, p.start, 1.6 * this.markerRadius));
    if (d.goal) objects.push(this.marker(d.goal, p.goal, 1.6 * this.markerRadius));
    if (objects.length) this.addLayer('endpoints', 'start and goal', objects, true);
    if (d.landmarks && d.landmarks.length) {
      const count = d.landmarks.length / 3;
      const mesh = new THREE.InstancedMesh(new THREE.OctahedronGeometry(this.markerRadius * 1.3),
        new THREE.MeshLambertMaterial({ color: p.landmark }), count);
      const m = new THREE.Matrix4();
      for (let i = 0; i < count; ++i) {
        m.makeTranslation(d.landmarks[3 * i], d.landmarks[3 * i + 1], d.landmarks[3 * i + 2]);
        mesh.setMatrixAt(i, m);
      }
      mesh.instanceMatrix.needsUpdate = true;
      this.addLayer('landmarks', 'landmarks', [mesh], true);
    }
  }

  addSimulation() {
    const sim = this.data.simulation;
    if (!sim || !sim.trajectories.length) return;
    const p = this.data.palette;
    const lines = [];
    const hits = [];
    for (const track of sim.trajectories) {
      if (track.points.length < 6) continue;
      const colour = track.collided ? p.collision : p.trajectory;
      lines.push(this.lineFor(track.points, colour, track.collided ? 1.6 : 1, false,
        track.collided ? 0.9 : 0.45));
      if (track.collision) hits.push(this.marker(track.collision, p.collision, this.markerRadius));
    }
    this.addLayer('trajectories', 'Monte Carlo trajectories', lines, true);
    if (hits.length) this.addLayer('collisions', 'collisions', hits, true);
  }

  addVehicle() {
    const path = this.data.plan.smoothed || this.data.plan.raw;
    if (!path) return;
    this.vehicle = this.marker(path.p.slice(0, 3), this.data.palette.vehicle, this.markerRadius);
    this.vehicleEllipsoid = new THREE.Mesh(new THREE.SphereGeometry(1, 28, 18),
      new THREE.MeshLambertMaterial({
        color: this.data.palette.vehicle, transparent: true, opacity: 0.35, depthWrite: false,
      }));
    this.vehicleEllipsoid.matrixAutoUpdate = false;
    this.vehicleEllipsoid.renderOrder = 4;
    this.addLayer('vehicle', 'vehicle and its 2σ ellipsoid',
      [this.vehicle, this.vehicleEllipsoid], true);
  }

  setTime(t) {
    const path = this.data.plan.smoothed || this.data.plan.raw;
    if (!path) {
      this.render();
      return;
    }
    const end = path.t[path.t.length - 1];
    this.time = Math.min(Math.max(0, t), end);
    const state = stateAt(path, this.time);
    this.vehicle.position.set(...state.p);
    ellipsoidMatrix(state.ex, state.p, this.vehicleEllipsoid.matrix);
    this.vehicleEllipsoid.matrixWorldNeedsUpdate = true;
    this.vehicleState = state;
    if (this.timeSlider) this.timeSlider.value = String(this.time);
    if (this.timeLabel) {
      const nav = state.nav >= 0 ? NAVIGATION_LABEL[NAVIGATION[state.nav]] : 'start';
      const guid = state.guid >= 0 ? GUIDANCE[state.guid].replace('_', ' ') : '';
      const sigma = Math.sqrt(Math.max(0, (state.ex[0] + state.ex[3] + state.ex[5]) / 4));
      this.timeLabel.textContent = `t ${formatNumber(this.time, 1)} / ${formatNumber(end, 1)} s · ` +
        `${nav}${guid ? ', ' + guid : ''} · position σ ${formatNumber(sigma, 2)} m (√tr E_X)`;
    }
    this.render();
  }

  frameCamera() {
    const centre = new THREE.Vector3();
    const size = new THREE.Vector3();
    this.bounds.getCenter(centre);
    this.bounds.getSize(size);
    const radius = Math.max(10, size.length() / 2);
    const distance = radius / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2)) * 0.8;
    const direction = new THREE.Vector3(0.35, -0.75, 1.25).normalize();
    this.camera.position.copy(centre).addScaledVector(direction, distance);
    this.camera.near = Math.max(0.1, distance / 1000);
    this.camera.far = distance * 20;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(centre);
    this.controls.update();
  }

  buildInfo() {
    const d = this.data, plan = d.plan;
    const info = document.getElementById('info');
    info.appendChild(element('h1', {}, d.title));
    if (d.scenario && d.scenario.description) {
      info.appendChild(element('div', {}, d.scenario.description));
    }
    const table = element('table');
    const row = (name, value) => {
      const tr = element('tr');
      tr.appendChild(element('td', {}, name));
      tr.appendChild(element('td', { class: 'n' }, value));
      table.appendChild(tr);
    };
    row('status', plan.status);
    row('modes', `${plan.modes}, ${plan.execution_model} model`);
    if (plan.smoothed) {
      row('cost', `${formatNumber(plan.cost_m3, 0)} m³`);
      row('length', `${formatNumber(plan.length_m, 1)} m`);
      row('flight time', `${formatNumber(plan.flight_time_s, 1)} s`);
    }
    if (plan.raw) {
      row('raw path', `${formatNumber(plan.raw.cost_m3, 0)} m³, ${formatNumber(plan.raw.length_m, 1)} m`);
    }
    row('search', `${plan.expanded.toLocaleString('en-US')} expanded`);
    info.appendChild(table);
    if (plan.shares) {
      info.appendChild(element('h2', {}, 'share of path length'));
      const shares = element('table');
      for (const [mode, share] of Object.entries(plan.shares.navigation)) {
        const tr = element('tr');
        const swatch = element('span', { class: 'swatch' });
        swatch.style.background = d.palette.navigation[mode];
        const name = element('td');
        name.appendChild(swatch);
        name.appendChild(document.createTextNode(NAVIGATION_LABEL[mode]));
        tr.appendChild(name);
        tr.appendChild(element('td', { class: 'n' }, `${formatNumber(100 * share, 1)} %`));
        shares.appendChild(tr);
      }
      for (const [mode, share] of Object.entries(plan.shares.guidance)) {
        const tr = element('tr');
        tr.appendChild(element('td', {}, mode.replace('_', ' ')));
        tr.appendChild(element('td', { class: 'n' }, `${formatNumber(100 * share, 1)} %`));
        shares.appendChild(tr);
      }
      info.appendChild(shares);
    }
    if (d.simulation) {
      const s = d.simulation;
      info.appendChild(element('h2', {}, 'Monte Carlo'));
      info.appendChild(element('div', {}, `${s.collisions} of ${s.runs} runs touched an obstacle ` +
        `(${formatNumber(100 * s.collision_rate, 2)} %); ${s.trajectories.length} drawn`));
    }
    for (const note of d.notes) info.appendChild(element('div', { class: 'note' }, note));
  }

  buildLayerPanel() {
    const panel = document.getElementById('layers');
    panel.appendChild(element('h2', {}, 'layers'));
    for (const [name, layer] of this.layers) {
      const label = element('label');
      const box = element('input', { type: 'checkbox', 'data-layer': name });
      box.checked = layer.visible;
      box.addEventListener('change', () => this.setLayer(name, box.checked));
      layer.checkbox = box;
      label.appendChild(box);
      label.appendChild(document.createTextNode(' ' + layer.label));
      panel.appendChild(label);
    }
    if (this.sliceTexture) {
      panel.appendChild(element('h2', {}, 'availability slice'));
      const select = element('select', { id: 'slice-mode', 'aria-label': 'mode shown in the slice' });
      for (const mode of Object.keys(this.data.availability.bits)) {
        if (mode === 'free') continue;
        const option = element('option', { value: mode }, AVAILABILITY_LABEL[mode]);
        select.appendChild(option);
      }
      select.addEventListener('change', () => {
        this.sliceMode = select.value;
        if (!this.layers.get('availability').visible) this.setLayer('availability', true);
        this.updateSlice();
      });
      panel.appendChild(select);
      const rowDiv = element('div', { id: 'slice-row' });
      const slider = element('input', {
        id: 'slice-layer', type: 'range', min: '0', max: String(this.data.lattice.size[2] - 1),
        step: '1', value: String(this.sliceLayer), 'aria-label': 'lattice layer of the slice',
      });
      slider.addEventListener('input', () => {
        this.sliceLayer = Number(slider.value);
        this.updateSlice();
      });
      rowDiv.appendChild(slider);
      this.sliceLabel = element('span');
      rowDiv.appendChild(this.sliceLabel);
      panel.appendChild(rowDiv);
      this.updateSlice();
    }
  }

  buildLegend() {
    const d = this.data, p = d.palette;
    const legend = document.getElementById('legend');
    const item = (colour, text, extra = '') => {
      const div = element('div');
      const swatch = element('span', { class: 'swatch ' + extra });
      swatch.style.background = colour;
      div.appendChild(swatch);
      div.appendChild(document.createTextNode(text));
      legend.appendChild(div);
    };
    for (const mode of NAVIGATION) item(p.navigation[mode], `navigation: ${NAVIGATION_LABEL[mode]}`);
    item('#333', 'wall following (dashed)', 'dashed');
    item(p.corridor, '2σ execution corridor (E)');
    if (d.safety_distance) {
      const s = d.safety_distance.map((v) => formatNumber(v, 1)).join('/');
      item(p.augmented, `augmented: 2σ ⊕ safety ${s} m`);
    }
    if (d.boxes) {
      item(p.building, 'building');
      item(p.other, 'other obstacle (no wall following)');
      item(p.gps_denied, 'GPS-denied free space');
    }
    item(p.start, 'start');
    item(p.goal, 'goal');
    if (d.landmarks && d.landmarks.length) item(p.landmark, 'landmark');
    item(p.vehicle, 'vehicle at the slider time');
    if (d.simulation) {
      item(p.trajectory, 'simulated true path');
      item(p.collision, 'simulated path that collided; contact');
    }
  }

  buildTimeControls() {
    const path = this.data.plan.smoothed || this.data.plan.raw;
    this.timeSlider = document.getElementById('time-slider');
    this.timeLabel = document.getElementById('time-label');
    const play = document.getElementById('play');
    if (!path) {
      this.timeSlider.disabled = true;
      play.disabled = true;
      this.timeLabel.textContent = 'no path';
      return;
    }
    const end = path.t[path.t.length - 1];
    this.timeSlider.max = String(end);
    this.timeSlider.step = String(Math.max(0.01, end / 1000));
    this.timeSlider.addEventListener('input', () => {
      this.playing = false;
      play.innerHTML = '&#9654;';
      this.setTime(Number(this.timeSlider.value));
    });
    play.addEventListener('click', () => {
      this.playing = !this.playing;
      play.innerHTML = this.playing ? '&#10074;&#10074;' : '&#9654;';
      if (this.playing) {
        if (this.time >= end) this.setTime(0);
        let last = performance.now();
        const step = (now) => {
          if (!this.playing) return;
          // Twenty seconds of plan per second, so that a minute-long flight plays in seconds.
          const t = this.time + (now - last) / 1000 * Math.max(5, end / 20);
          last = now;
          this.setTime(t);
          if (this.time >= end) {
            this.playing = false;
            play.innerHTML = '&#9654;';
          } else {
            requestAnimationFrame(step);
          }
        };
        requestAnimationFrame(step);
      }
    });
  }

  resize() {
    this.camera.aspect = window.innerWidth / window.innerHeight;
    this.camera.updateProjectionMatrix();
    this.renderer.setSize(window.innerWidth, window.innerHeight);
    for (const m of this.lineMaterials) m.resolution.set(window.innerWidth, window.innerHeight);
    this.render();
  }

  render() {
    if (this.renderPending) return;
    this.renderPending = true;
    requestAnimationFrame(() => {
      this.renderPending = false;
      this.renderer.render(this.scene, this.camera);
      this.frames = (this.frames || 0) + 1;
    });
  }

  renderNow() {
    this.renderer.render(this.scene, this.camera);
  }
}

function start() {
  let data;
  try {
    data = JSON.parse(document.getElementById('corridor-data').textContent);
  } catch (e) {
    fail(`corridor view: the page's data cannot be read: ${e.message}`);
    return;
  }
  if (data.format !== 'corridor-view/1') {
    fail(`corridor view: unknown data format '${data.format}'`);
    return;
  }
  const viewer = new Viewer(data);
  window.corridorViewer = {
    layers: () => [...viewer.layers].map(([name, l]) => ({ name, label: l.label, visible: l.visible })),
    setLayer: (name, visible) => viewer.setLayer(name, visible),
    setTime: (t) => viewer.setTime(t),
    time: () => viewer.time,
    vehiclePosition: () => viewer.vehicle ? viewer.vehicle.position.toArray() : null,
    renderNow: () => viewer.renderNow(),
    frames: () => viewer.frames || 0,
  };
  document.body.dataset.ready = '1';
}

start();
