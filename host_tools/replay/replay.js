// The replay page's script (inlined by build.mjs). World frame: the robot's base_footprint (x forward, y left, z up),
// metres and seconds, exactly as in the export. Closed-loop (perception "stereo") throws also draw the predicted
// landing of the latest update with its 1-sigma ellipse, the goal of the motion in force, and the replans in the
// overlay; data-predicted / data-replans-shown on <body> say what is drawn (for the test). URL parameters: ?throw=K (0-based) &t=SECONDS (starts paused there).
import * as THREE from 'three';

const overlay = document.getElementById('overlay');

function reportError(message) {
  overlay.textContent = `replay error: ${message}`;
  document.body.dataset.error = String(message);
  document.title = 'pavise replay: error';
}
window.addEventListener('error', (e) => reportError(e.message || String(e)));
window.addEventListener('unhandledrejection', (e) => reportError(String(e.reason)));

const data = JSON.parse(document.getElementById('replay-data').textContent);
const throws = Array.isArray(data.throws) ? data.throws : [];
const params = new URLSearchParams(location.search);

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const v3 = (a, i = 0) => new THREE.Vector3(a[i], a[i + 1], a[i + 2]);
const Y = new THREE.Vector3(0, 1, 0);

// ---- renderer, camera, lights -------------------------------------------------------------------------------
const view = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(window.innerWidth, window.innerHeight);
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2530);
const camera = new THREE.PerspectiveCamera(38, window.innerWidth / window.innerHeight, 0.05, 100);
camera.position.set(3.3, -2.0, 1.75);  // front-right of the robot, a little above the shoulder
camera.lookAt(0.3, -0.2, 0.85);
scene.add(new THREE.HemisphereLight(0xe8f0ff, 0x30343a, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(3, -2, 5);
scene.add(sun);

const floor = new THREE.GridHelper(10, 40, 0x52606d, 0x323f4b);
floor.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the floor is z = 0
scene.add(floor);

// ---- static robot body: the URDF's collision primitives of every link neither arm moves ---------------------------
const bodyMaterial = new THREE.MeshStandardMaterial({ color: 0x9aa5b1, roughness: 0.7, metalness: 0.1 });
for (const e of (data.robot && data.robot.body) || []) {
  let g = null;
  if (e.type === 'box') g = new THREE.BoxGeometry(e.size[0], e.size[1], e.size[2]);
  else if (e.type === 'cylinder') g = new THREE.CylinderGeometry(e.radius, e.radius, e.length, 32).rotateX(Math.PI / 2);
  else if (e.type === 'sphere') g = new THREE.SphereGeometry(e.radius, 24, 16);
  if (!g) continue;
  const m = new THREE.Mesh(g, bodyMaterial);
  m.position.copy(v3(e.p));
  m.quaternion.set(e.q[0], e.q[1], e.q[2], e.q[3]);
  scene.add(m);
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(g), new THREE.LineBasicMaterial({ color: 0x616e7c }));
  edges.position.copy(m.position);
  edges.quaternion.copy(m.quaternion);
  scene.add(edges);
}

// ---- the protective cap (translucent; the right half y < 0, where the goals live, darker) ------------------------
const capGroup = new THREE.Group();
scene.add(capGroup);
function buildCap(surface) {
  capGroup.clear();
  if (!surface) return;
  const c = v3(surface.centre), a = v3(surface.axis).normalize(), r = surface.radius, alpha = surface.half_angle;
  const u = new THREE.Vector3().crossVectors(a, Math.abs(a.z) < 0.9 ? new THREE.Vector3(0, 0, 1) : new THREE.Vector3(1, 0, 0)).normalize();
  const w = new THREE.Vector3().crossVectors(a, u);
  const nt = 24, np = 96, pos = [], col = [], idx = [];
  const point = (th, ph) => c.clone()
    .addScaledVector(a, r * Math.cos(th))
    .addScaledVector(u, r * Math.sin(th) * Math.cos(ph))
    .addScaledVector(w, r * Math.sin(th) * Math.sin(ph));
  for (let i = 0; i <= nt; ++i) {
    for (let j = 0; j <= np; ++j) {
      const p = point((alpha * i) / nt, (2 * Math.PI * j) / np);
      pos.push(p.x, p.y, p.z);
      if (p.y < 0) col.push(0.10, 0.40, 0.80); else col.push(0.55, 0.78, 0.98);
    }
  }
  for (let i = 0; i < nt; ++i) {
    for (let j = 0; j < np; ++j) {
      const k = i * (np + 1) + j;
      idx.push(k, k + np + 1, k + 1, k + 1, k + np + 1, k + np + 2);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
  g.setIndex(idx);
  g.computeVertexNormals();
  capGroup.add(new THREE.Mesh(g, new THREE.MeshBasicMaterial({
    vertexColors: true, transparent: true, opacity: 0.3, side: THREE.DoubleSide, depthWrite: false })));
  // Rim and a few meridians so the shape reads in a still picture.
  const lineMat = new THREE.LineBasicMaterial({ color: 0x9ccff5, transparent: true, opacity: 0.7 });
  const rim = [];
  for (let j = 0; j <= np; ++j) rim.push(point(alpha, (2 * Math.PI * j) / np));
  capGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(rim), lineMat));
  for (let m = 0; m < 8; ++m) {
    const mer = [];
    for (let i = 0; i <= nt; ++i) mer.push(point((alpha * i) / nt, (2 * Math.PI * m) / 8));
    capGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(mer), lineMat));
  }
}

// ---- the arm (a stick figure through the 9 frame origins), the shield, the object -----------------------------------
const armMaterial = new THREE.MeshStandardMaterial({ color: 0xcbd2d9, roughness: 0.5, metalness: 0.2 });
const jointMaterial = new THREE.MeshStandardMaterial({ color: 0x3e4c59, roughness: 0.6 });
const segmentRadius = [0.06, 0.06, 0.05, 0.05, 0.045, 0.035, 0.025, 0.012];  // drawing choice, not the model's
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 20);
// A stick figure: 8 segments between the 9 frame origins and a ball at each joint.
function makeFigure(segmentMaterial, ballMaterial) {
  const segments = segmentRadius.map((rad) => {
    const m = new THREE.Mesh(unitCylinder, segmentMaterial);
    m.userData.radius = rad;
    scene.add(m);
    return m;
  });
  const joints = Array.from({ length: 8 }, (_, k) => {
    const m = new THREE.Mesh(new THREE.SphereGeometry(segmentRadius[Math.min(k, 7)] * 1.15, 16, 12), ballMaterial);
    scene.add(m);
    return m;
  });
  return { segments, joints, origins: null };
}
// The moving arm (right or left, the plan's arm_side) and the other arm at rest (the table's world: the left arm
// tucked or at the home's mirror; the right arm at the home while the left one moves), drawn darker.
const movingFigure = makeFigure(armMaterial, jointMaterial);
const restingFigure = makeFigure(new THREE.MeshStandardMaterial({ color: 0x7b8794, roughness: 0.7, metalness: 0.1 }),
  new THREE.MeshStandardMaterial({ color: 0x323f4b, roughness: 0.7 }));
const shieldRadius = (data.robot && data.robot.shield_radius) || 0.08;
const discGeometry = new THREE.CylinderGeometry(shieldRadius, shieldRadius, 0.008, 48);
const shield = new THREE.Mesh(discGeometry, new THREE.MeshStandardMaterial({
  color: 0xff9f1c, roughness: 0.4, side: THREE.DoubleSide, emissive: 0x402000 }));
scene.add(shield);
const restingShield = new THREE.Mesh(discGeometry, new THREE.MeshStandardMaterial({
  color: 0xa8743c, roughness: 0.6, side: THREE.DoubleSide }));
scene.add(restingShield);
const goalDisc = new THREE.Mesh(discGeometry, new THREE.MeshBasicMaterial({
  color: 0xff9f1c, transparent: true, opacity: 0.35, depthWrite: false }));
scene.add(goalDisc);
const object = new THREE.Mesh(new THREE.SphereGeometry(0.035, 24, 16),
  new THREE.MeshStandardMaterial({ color: 0xe63946, emissive: 0x501015 }));
scene.add(object);
const landingMark = new THREE.Mesh(new THREE.SphereGeometry(0.018, 16, 12), new THREE.MeshBasicMaterial({ color: 0xffe66d }));
scene.add(landingMark);
let pathLine = null, pastLine = null;
// Closed-loop (stereo) throws: the blocker's predicted landing at the latest update, with its 1-sigma tangent-plane
// ellipse (a unit circle mapped by the matrix [axis1 axis2 normal | p]).
const predictedMark = new THREE.Mesh(new THREE.SphereGeometry(0.022, 16, 12), new THREE.MeshBasicMaterial({ color: 0x4cc9f0 }));
scene.add(predictedMark);
const ellipse = new THREE.Mesh(new THREE.CircleGeometry(1, 48), new THREE.MeshBasicMaterial({
  color: 0x4cc9f0, transparent: true, opacity: 0.35, side: THREE.DoubleSide, depthWrite: false }));
ellipse.matrixAutoUpdate = false;
scene.add(ellipse);
predictedMark.visible = ellipse.visible = false;

function orientDisc(mesh, centre, normal) {
  mesh.position.copy(centre);
  mesh.quaternion.setFromUnitVectors(Y, normal.clone().normalize());
}

function placeFigure(figure, origins) {
  figure.origins = origins;
  for (let k = 0; k < 8; ++k) {
    const p = v3(origins, 3 * k), q = v3(origins, 3 * (k + 1));
    const d = new THREE.Vector3().subVectors(q, p), len = d.length(), seg = figure.segments[k];
    seg.visible = len > 1e-6;
    if (seg.visible) {
      seg.position.copy(p).addScaledVector(d, 0.5);
      seg.quaternion.setFromUnitVectors(Y, d.divideScalar(len));
      seg.scale.set(seg.userData.radius, len, seg.userData.radius);
    }
    figure.joints[k].position.copy(p);
  }
}
const placeArm = (origins) => placeFigure(movingFigure, origins);

// The arm at rest ({side, origins, shield | null}); hidden when there is none. data-resting on <body> names it.
function placeResting(rest) {
  const ok = !!(rest && rest.origins && rest.origins.length === 27);
  for (const m of [...restingFigure.segments, ...restingFigure.joints]) m.visible = ok;
  if (ok) placeFigure(restingFigure, rest.origins);
  restingShield.visible = ok && !!rest.shield;
  if (restingShield.visible) orientDisc(restingShield, v3(rest.shield.p), v3(rest.shield.normal));
  document.body.dataset.resting = ok ? `${rest.side}${rest.shield ? '+shield' : ''}` : '';
  document.body.dataset.restingOrigins = ok ? rest.origins.join(',') : '';
}

// ---- state ------------------------------------------------------------------------------------------------------
let current = null, t = 0, playing = true, lastNow = null, holdUntil = 0;
const slider = document.getElementById('time');
const tlabel = document.getElementById('tlabel');
const playButton = document.getElementById('play');
const select = document.getElementById('throw');
const speedSelect = document.getElementById('speed');

const fmt = (x) => (x === null || x === undefined ? '-' : Number(x).toFixed(3));
const duration = (th) => Math.max(0, (th.object.length - 1) * th.dt);

function armTimes(th) {
  const exec = th.execution_time || 0;
  return th.arm.map((_, k) => Math.min(k * th.dt, exec));
}

function lerpSamples(samples, times, time, width) {
  if (samples.length === 0) return null;
  if (time <= times[0]) return samples[0];
  const n = samples.length;
  if (time >= times[n - 1]) return samples[n - 1];
  let k = Math.min(n - 2, Math.floor(time / current.dt));
  while (k > 0 && times[k] > time) --k;
  while (k < n - 2 && times[k + 1] < time) ++k;
  const span = times[k + 1] - times[k], f = span > 0 ? (time - times[k]) / span : 0;
  const out = new Array(width);
  for (let i = 0; i < width; ++i) out[i] = samples[k][i] + f * (samples[k + 1][i] - samples[k][i]);
  return out;
}

const isStereo = (th) => th.perception === 'stereo' && Array.isArray(th.estimates);

// The last entry of `list` (sorted by `key`) at or before `time`, or null.
function lastAtOrBefore(list, time, key) {
  let lo = 0, hi = list.length;  // first index with key > time
  while (lo < hi) { const mid = (lo + hi) >> 1; if (list[mid][key] <= time) lo = mid + 1; else hi = mid; }
  return lo > 0 ? list[lo - 1] : null;
}

// The predicted landing at time `time` (the latest update's estimate): marker and ellipse; sets data-predicted.
function placePrediction(time) {
  const e = isStereo(current) ? lastAtOrBefore(current.estimates, time, 't') : null;
  predictedMark.visible = ellipse.visible = !!e;
  document.body.dataset.predicted = e ? e.p.join(',') : '';
  if (!e) return;
  const p = v3(e.p), a1 = v3(e.axes, 0), a2 = v3(e.axes, 3);
  predictedMark.position.copy(p);
  const n = new THREE.Vector3().crossVectors(a1, a2);
  if (n.lengthSq() < 1e-16) { ellipse.visible = false; return; }
  n.normalize().multiplyScalar(1e-3);  // the circle is flat: any small third column keeps the matrix invertible
  ellipse.matrix.makeBasis(a1, a2, n).setPosition(p);
  ellipse.matrixWorldNeedsUpdate = true;
}

function selectThrow(i) {
  current = throws[i];
  current.armTimes = armTimes(current);
  current.objectTimes = current.object.map((_, k) => k * current.dt);
  const table = (data.tables && data.tables[current.table]) || {};
  buildCap(table.surface || data.surface);
  if (pathLine) scene.remove(pathLine, pastLine);
  const pts = current.object.map((p) => v3(p));
  const g = new THREE.BufferGeometry().setFromPoints(pts);
  pathLine = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0xe63946, transparent: true, opacity: 0.45 }));
  pastLine = new THREE.Line(g.clone(), new THREE.LineBasicMaterial({ color: 0xff6b6b }));
  scene.add(pathLine, pastLine);
  landingMark.visible = !!current.landing;
  if (current.landing) landingMark.position.copy(v3(current.landing.p));
  goalDisc.visible = !!current.goal;
  if (current.goal) orientDisc(goalDisc, v3(current.goal.p), v3(current.goal.normal));
  if (!isStereo(current)) predictedMark.visible = ellipse.visible = false;
  document.body.dataset.arm = current.arm_side || 'right';
  placeResting(current.resting_arm || table.other_arm);
  select.value = String(i);
  setTime(0);
}

function setTime(time) {
  if (!current) return;
  const T = duration(current);
  t = Math.min(Math.max(time, 0), T);
  const table = (data.tables && data.tables[current.table]) || {};
  const arm = lerpSamples(current.arm, current.armTimes, t, 27) || (table.home && table.home.origins);
  const sh = lerpSamples(current.shield, current.armTimes, t, 6);
  if (arm && arm.length === 27) placeArm(arm);
  document.body.dataset.armOrigins = movingFigure.origins ? movingFigure.origins.join(',') : '';
  if (sh) orientDisc(shield, v3(sh, 0), v3(sh, 3));
  else if (table.home && table.home.shield) orientDisc(shield, v3(table.home.shield.p), v3(table.home.shield.normal));
  const o = lerpSamples(current.object, current.objectTimes, t, 3);
  if (o) object.position.copy(v3(o));
  if (isStereo(current)) {
    placePrediction(t);
    // The goal of the motion in force: it moves at every replan (the shield changing course).
    const m = lastAtOrBefore(current.motions || [], t, 'start');
    goalDisc.visible = !!m;
    if (m) orientDisc(goalDisc, v3(m.goal.p), v3(m.goal.normal));
    document.body.dataset.replansShown = String(current.replans.filter((r) => r.t <= t).length);
  }
  pastLine.geometry.setDrawRange(0, Math.min(current.object.length, Math.floor(t / current.dt) + 1));
  slider.value = String(T > 0 ? Math.round((1000 * t) / T) : 0);
  tlabel.textContent = `t = ${t.toFixed(3)} s`;
  updateOverlay();
}

function updateOverlay() {
  const th = current, i = throws.indexOf(th);
  const exec = th.execution_time, arr = th.arrival_time;
  const verdict = th.has_plan
    ? (th.in_time ? `<span class="ok">in time</span>, ${fmt(th.margin)} s to spare`
                  : `<span class="late">late</span> by ${fmt(-th.margin)} s`)
    : `<span class="late">no plan</span>`;
  const armState = exec === null ? 'no motion' : (t >= exec ? 'shield at goal' : 'shield moving');
  const objState = t >= arr ? 'object has reached the surface' : 'object in flight';
  if (isStereo(th)) {
    const e = lastAtOrBefore(th.estimates, t, 't');
    const first = th.motions && th.motions.length ? th.motions[0].start : null;
    const replans = th.replans.map((r) => (r.t <= t ? `<span class="ok">replan ${r.k} at t = ${fmt(r.t)} s</span>`
                                                    : `replan ${r.k} at t = ${fmt(r.t)} s`)).join('\n');
    const moving = first === null ? 'no motion' : (t < first ? 'arm at home' : armState);
    overlay.innerHTML =
      `<b>throw ${i + 1} / ${throws.length}</b> (sequence #${th.index}) on table ${th.table}: stereo closed loop, ` +
      `blocker\n` +
      `${th.blocked ? '<span class="ok">blocked</span>' : '<span class="late">not blocked</span>'}, ` +
      `${th.in_time ? '<span class="ok">in time</span>' : '<span class="late">not in time</span>'}; ` +
      `${th.replans.length} replan(s); first plan: ${th.status}\n` +
      `detected at ${fmt(th.detection_time)} s, arm starts at ${fmt(first)} s, object arrives at ${fmt(arr)} s, ` +
      `shield at its last goal at ${fmt(exec)} s\n` +
      (e ? `predicted landing (update at ${fmt(e.t)} s): [${e.p.map(fmt).join(', ')}] m, std ${fmt(e.std)} m`
         : 'no landing estimate yet') + '\n' +
      `${replans}\n` +
      `t = ${t.toFixed(3)} s: ${moving}, ${objState}`;
    return;
  }
  const side = th.arm_side === 'left' ? 'the <b>left</b> arm (through the mirror)' : 'the right arm';
  const rest = th.resting_arm ? `, the ${th.resting_arm.side} arm at rest` : '';
  overlay.innerHTML =
    `<b>throw ${i + 1} / ${throws.length}</b> (sequence #${th.index}) on table ${th.table}: ${side}${rest}\n` +
    `status: ${th.status} (${th.message}) - ${verdict}\n` +
    `object arrives at ${fmt(arr)} s, shield at goal at ${fmt(exec)} s; planned in ${Number(th.plan_us).toFixed(0)} us\n` +
    `t = ${t.toFixed(3)} s: ${armState}, ${objState}`;
}

// ---- controls ---------------------------------------------------------------------------------------------------
throws.forEach((th, i) => {
  const opt = document.createElement('option');
  opt.value = String(i);
  opt.textContent = isStereo(th) ? `#${i + 1} ${th.table} stereo, ${th.replans.length} replan(s)`
                                 : `#${i + 1} ${th.table} ${th.status}`;
  select.appendChild(opt);
});
select.addEventListener('change', () => selectThrow(Number(select.value)));
playButton.addEventListener('click', () => {
  playing = !playing;
  playButton.textContent = playing ? 'pause' : 'play';
  if (playing && current && t >= duration(current)) setTime(0);
});
slider.addEventListener('input', () => {
  playing = false;
  playButton.textContent = 'play';
  if (current) setTime((Number(slider.value) / 1000) * duration(current));
});
window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

// ---- start ------------------------------------------------------------------------------------------------------
let frames = 0;
function frame(now) {
  if (current && playing && lastNow !== null) {
    const T = duration(current);
    if (t < T) setTime(t + ((now - lastNow) / 1000) * Number(speedSelect.value));
    else if (holdUntil === 0) holdUntil = now + 800;  // rest at the end, then loop
    else if (now >= holdUntil) { holdUntil = 0; setTime(0); }
  }
  lastNow = now;
  renderer.render(scene, camera);
  if (++frames === 1) {
    const gl = renderer.getContext();
    const ok = gl && !gl.isContextLost();
    document.body.dataset.rendered = ok ? '1' : '0';
    document.body.dataset.throws = String(throws.length);
    document.title = ok && current ? `pavise replay: rendered ${throws.length} throws` : 'pavise replay: nothing to replay';
  }
  requestAnimationFrame(frame);
}

if (throws.length === 0) {
  buildCap(data.surface);
  const table = data.tables && data.tables[data.default_table];
  if (table) placeResting(table.other_arm);
  if (table && table.home) {
    if (table.home.origins && table.home.origins.length === 27) placeArm(table.home.origins);
    if (table.home.shield) orientDisc(shield, v3(table.home.shield.p), v3(table.home.shield.normal));
  }
  object.visible = landingMark.visible = goalDisc.visible = predictedMark.visible = ellipse.visible = false;
  overlay.textContent = 'this replay file holds no throws';
  playing = false;
  playButton.textContent = 'play';
  playButton.disabled = slider.disabled = select.disabled = true;
} else {
  const first = Math.min(Math.max(Number(params.get('throw') || 0) | 0, 0), throws.length - 1);
  selectThrow(first);
  if (params.has('t')) {
    playing = false;
    playButton.textContent = 'play';
    setTime(Number(params.get('t')));
  }
}
requestAnimationFrame(frame);
