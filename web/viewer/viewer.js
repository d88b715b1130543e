// twip viewer (docs/viewer.md): the robot of each embedded trajectory in 3-D (three.js, global
// THREE) and linked plots (uPlot). Frames follow docs/conventions.md: ground x, y, z up (the
// scene's up is +z); heading about +z; pitch about the axle a2 (> 0 leans forward); wheel
// angles about +a2 relative to the axle frame; a slope rises along +x and the robot is drawn in
// the slope's frame. The page's data (#twip-data) is what viewer_trajectory() (C++) wrote.
(function () {
  'use strict';
  const scriptStartMs = performance.now();  // the libraries are parsed by now
  const COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];
  const trajs = JSON.parse(document.getElementById('twip-data').textContent);
  const $ = (id) => document.getElementById(id);
  const col = (tr, name) => tr.columns[name];
  const fmt = (v) => (v == null ? '–' : Math.abs(v) >= 1e5 || (v !== 0 && Math.abs(v) < 1e-3) ? v.toExponential(4) : String(+v.toPrecision(6)));

  // ---------------------------------------------------------------- time base
  // The union of every trajectory's sample times: the slider's steps are these instants, so a
  // slider position is always a sample time of the CSVs (identical grids give the grid itself).
  function unionTimes() {
    const all = new Set();
    for (const tr of trajs) for (const t of col(tr, 't')) all.add(t);
    return Float64Array.from(all).sort();
  }
  const times = unionTimes();
  /// The last sample of `t` at or before T (the first sample before the trajectory starts).
  function indexAt(t, T) {
    let lo = 0, hi = t.length - 1;
    if (T <= t[0]) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (t[mid] <= T) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // ---------------------------------------------------------------- scene
  const canvas = $('scene');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  const scene = new THREE.Scene();
  scene.background = new THREE.Color('#dfe6ee');
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 500);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, -3, 5);
  scene.add(sun);

  function extent() {
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const tr of trajs) {
      for (const x of col(tr, 'x')) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); }
      for (const y of col(tr, 'y')) { y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
    }
    return { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, size: Math.max(x1 - x0, y1 - y0) };
  }

  /// The ground of the first trajectory's slope: a plane and a grid (0.1 m cells, 0.5 m when
  /// the run covers more than 4 m), centred on the area the robots cover.
  function addGround(slopeGroup) {
    const e = extent();
    const cell = e.size > 4 ? 0.5 : 0.1;
    const size = Math.max(2, Math.ceil((e.size + 1) / cell) * cell);
    const divisions = Math.round(size / cell);
    const plane = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
      new THREE.MeshLambertMaterial({ color: 0xf3f1ea }));
    plane.position.set(e.cx, e.cy, -0.0005);
    const grid = new THREE.GridHelper(size, divisions, 0x9aa3ad, 0xc9ced4);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the ground is x-y
    grid.position.set(e.cx, e.cy, 0);
    slopeGroup.add(plane, grid);
  }

  function slopeGroup(tr) {
    const g = new THREE.Group();
    g.rotation.y = -(tr.scenario.slope || 0);  // +x rises: x -> (cos a, 0, sin a)
    scene.add(g);
    return g;
  }

  function arrow(color) {
    const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, color, 0.02, 0.012);
    a.visible = false;
    return a;
  }

  /// A wheel of radius r: a disc about +y (CylinderGeometry's axis) with a spoke, so its angle shows.
  function wheel(r, color) {
    const g = new THREE.Group();
    const mat = new THREE.MeshLambertMaterial({ color: 0x333a44, emissive: 0x000000 });
    const tire = new THREE.Mesh(new THREE.CylinderGeometry(r, r, 0.018, 40), mat);
    const spoke = new THREE.Mesh(new THREE.BoxGeometry(1.9 * r, 0.02, 0.18 * r),
      new THREE.MeshLambertMaterial({ color }));
    g.add(tire, spoke);
    g.userData.material = mat;
    return g;
  }

  function trackLine(n, color) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * n), 3));
    geometry.setDrawRange(0, 1);
    return new THREE.Line(geometry, new THREE.LineBasicMaterial({ color }));
  }

  /// One robot: body (axle midpoint on the ground, yawed by heading), its chassis pitched about
  /// the axle, both wheels turned by their own angles, force arrows at the contact points.
  function makeRobot(tr, k) {
    const p = tr.robot, r = p.wheel_radius, D = p.wheel_track, l = p.com_height;
    const color = COLORS[k % COLORS.length];
    const group = slopeGroup(tr);
    if (k === 0) addGround(group);
    const body = new THREE.Group();
    const chassis = new THREE.Group();
    chassis.position.z = r;
    const box = new THREE.Mesh(new THREE.BoxGeometry(0.045, 0.62 * D, 2 * l),
      new THREE.MeshLambertMaterial({ color, transparent: true, opacity: 0.85 }));
    box.position.z = l;
    const com = new THREE.Mesh(new THREE.SphereGeometry(0.011, 16, 12),
      new THREE.MeshLambertMaterial({ color: 0xffd400 }));
    com.position.z = l;
    chassis.add(box, com);
    const axle = new THREE.Mesh(new THREE.CylinderGeometry(0.005, 0.005, D, 12),
      new THREE.MeshLambertMaterial({ color: 0x777777 }));
    axle.position.z = r;
    const wheels = [wheel(r, color), wheel(r, color)];  // R, L
    wheels[0].position.set(0, -D / 2, r);
    wheels[1].position.set(0, D / 2, r);
    const forces = { N: [arrow(0x0b7a3b), arrow(0x0b7a3b)], T: [arrow(0xb5179e), arrow(0xb5179e)],
      lateral: arrow(0xe07a00), push: arrow(0x5b3cc4) };
    forces.N.concat(forces.T, [forces.lateral, forces.push]).forEach((a) => body.add(a));
    body.add(chassis, axle, ...wheels);
    const n = col(tr, 't').length;
    const tracks = [trackLine(n, color), trackLine(n, color)];
    fillTracks(tr, tracks, D);
    group.add(body, ...tracks);
    return { tr, body, chassis, wheels, forces, tracks, color, index: -1,
      weight: (p.chassis_mass + 2 * p.wheel_mass) * p.gravity };
  }

  /// The wheels' ground contact points O -+ (D/2) a2 at every sample, for the traced tracks.
  function fillTracks(tr, tracks, D) {
    const x = col(tr, 'x'), y = col(tr, 'y'), h = col(tr, 'heading');
    const pos = tracks.map((l) => l.geometry.attributes.position.array);
    for (let i = 0; i < x.length; i++) {
      const ax = -Math.sin(h[i]) * D / 2, ay = Math.cos(h[i]) * D / 2;
      pos[0].set([x[i] - ax, y[i] - ay, 0.0008], 3 * i);
      pos[1].set([x[i] + ax, y[i] + ay, 0.0008], 3 * i);
    }
  }

  const robots = trajs.map(makeRobot);

  // ---------------------------------------------------------------- forces and alerts
  /// Sets arrow `a` at `origin` (body frame) along `dir` with length |F| scaled so the robot's
  /// weight is 0.15 m; hidden below 0.5 % of the weight.
  function setForce(a, origin, dir, F, robot, show) {
    const len = 0.15 * Math.abs(F) / robot.weight;
    a.visible = show && Math.abs(F) > 0.005 * robot.weight;
    if (!a.visible) return;
    const d = dir.clone().multiplyScalar(Math.sign(F));
    a.position.copy(origin);
    a.setDirection(d);
    a.setLength(Math.max(len, 0.02), Math.min(0.02, 0.5 * len + 0.005), 0.012);
  }

  /// The disturbances acting at time T (docs/experiment_files.md: force_pulse, impulse,
  /// torque_step, torque_pulse), each as {kind, value, height}.
  function activeDisturbances(tr, T) {
    const out = [];
    for (const d of tr.scenario.disturbances || []) {
      const width = d.type === 'impulse' ? (d.width || 0.001) : d.duration;
      const end = d.type === 'torque_step' ? Infinity : d.t + width;
      if (T < d.t || T >= end) continue;
      if (d.type === 'force_pulse') out.push({ kind: 'push', F: d.force, h: d.height || 0 });
      else if (d.type === 'impulse') out.push({ kind: 'push', F: d.impulse / width, h: d.height || 0 });
      else out.push({ kind: 'torque', M: d.torque });
    }
    return out;
  }

  function showForces(robot, i, T) {
    const tr = robot.tr, D = tr.robot.wheel_track, show = $('forces').checked;
    // Drawn 3 cm outside each wheel's contact point, so the wheel does not hide them.
    const contact = [new THREE.Vector3(0, -D / 2 - 0.03, 0), new THREE.Vector3(0, D / 2 + 0.03, 0)];
    const ez = new THREE.Vector3(0, 0, 1), ex = new THREE.Vector3(1, 0, 0), ey = new THREE.Vector3(0, 1, 0);
    const has = 'normal_force_R_N' in tr.columns;
    ['R', 'L'].forEach((w, j) => {
      setForce(robot.forces.N[j], contact[j], ez, has ? col(tr, 'normal_force_' + w + '_N')[i] : 0, robot, show);
      setForce(robot.forces.T[j], contact[j], ex, has ? col(tr, 'long_force_' + w + '_N')[i] : 0, robot, show);
    });
    setForce(robot.forces.lateral, new THREE.Vector3(), ey, has ? col(tr, 'lateral_force_N')[i] : 0, robot, show);
    const pushes = activeDisturbances(tr, T).filter((d) => d.kind === 'push');
    const F = pushes.reduce((s, d) => s + d.F, 0);
    if (pushes.length) {
      const th = col(tr, 'pitch')[i], h = pushes[0].h, r = tr.robot.wheel_radius;
      const at = new THREE.Vector3(h * Math.sin(th), 0, r + h * Math.cos(th));
      const len = Math.max(0.03, 0.15 * Math.abs(F) / robot.weight);
      at.x -= Math.sign(F) * len;  // the arrow ends at the point of application
      setForce(robot.forces.push, at, ex, F, robot, true);
    } else robot.forces.push.visible = false;
  }

  /// The page's alerts at sample i of each trajectory: a lifted wheel (normal force <= 0, the
  /// run's `lifted` verdict), a friction demand above the robot's wheel_friction, a disturbance.
  function alertsAt(robot, k, i, T) {
    const tr = robot.tr, out = [];
    if ('normal_force_R_N' in tr.columns) {
      ['R', 'L'].forEach((w, j) => {
        const N = col(tr, 'normal_force_' + w + '_N')[i];
        const lifted = N <= 0;
        robot.wheels[j].userData.material.emissive.set(lifted ? 0xd0002a : 0x000000);
        if (lifted) out.push({ id: `lift-${k}-${w}`, cls: 'lift', text: `${tr.label}: ${w === 'R' ? 'right' : 'left'} wheel lifted (N = ${fmt(N)} N)` });
      });
      const mu = tr.robot.wheel_friction, need = col(tr, 'friction_required')[i];
      if (mu > 0 && need > mu) out.push({ id: `slip-${k}`, cls: 'warn', text: `${tr.label}: friction demand ${fmt(need)} > wheel_friction ${fmt(mu)}` });
    }
    for (const d of activeDisturbances(tr, T))
      out.push({ id: `push-${k}`, cls: 'push', text: `${tr.label}: ` + (d.kind === 'push' ? `push ${fmt(d.F)} N at ${fmt(d.h)} m` : `pitch torque ${fmt(d.M)} N m`) });
    return out;
  }

  // ---------------------------------------------------------------- camera (orbit, pan, zoom, follow)
  const view = { target: new THREE.Vector3(), azimuth: -2.2, elevation: 0.45, radius: 1.0 };
  function resetCamera() {
    const D = trajs[0].robot.wheel_track;
    view.azimuth = -2.2; view.elevation = 0.45; view.radius = Math.max(0.5, 3.5 * D);
    const e = extent();
    if (!$('follow').checked) view.target.set(e.cx, e.cy, 0);
  }
  function placeCamera() {
    if ($('follow').checked) robots[0].body.getWorldPosition(view.target);
    const c = Math.cos(view.elevation);
    camera.position.set(view.target.x + view.radius * c * Math.cos(view.azimuth),
      view.target.y + view.radius * c * Math.sin(view.azimuth), view.target.z + view.radius * Math.sin(view.elevation));
    camera.lookAt(view.target);
  }
  function bindOrbit() {
    let drag = null;
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    canvas.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey };
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointerup', () => { drag = null; });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        $('follow').checked = false;
        const s = view.radius / canvas.clientHeight;
        const right = new THREE.Vector3(-Math.sin(view.azimuth), Math.cos(view.azimuth), 0);
        const fwd = new THREE.Vector3(Math.cos(view.azimuth), Math.sin(view.azimuth), 0);
        view.target.addScaledVector(right, dx * s).addScaledVector(fwd, dy * s);
      } else {
        view.azimuth -= dx * 0.008;
        view.elevation = Math.min(1.5, Math.max(-0.05, view.elevation + dy * 0.008));
      }
      render();
    });
    canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      view.radius = Math.min(200, Math.max(0.1, view.radius * Math.exp(e.deltaY * 0.001)));
      render();
    }, { passive: false });
  }

  // ---------------------------------------------------------------- pose, readouts, alerts
  const READOUT = ['t', 's', 'v', 'pitch', 'heading', 'heading_rate', 'V_R', 'V_L', 'normal_force_R_N', 'normal_force_L_N', 'friction_required'];
  function buildReadouts() {
    const table = $('readout');
    const unit = (name) => (trajs.find((tr) => tr.units[name]) || { units: {} }).units[name] || '';
    let html = '<tr><th></th>' + READOUT.map((c) => `<th>${c}<br><small>${unit(c).split(' ')[0]}</small></th>`).join('') + '</tr>';
    trajs.forEach((tr, k) => {
      html += `<tr data-traj="${k}"><th style="color:${robots[k].color}">${escapeHtml(tr.label)}</th>` +
        READOUT.map((c) => `<td data-col="${c}"></td>`).join('') + '</tr>';
    });
    table.innerHTML = html;
  }
  function escapeHtml(s) { return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]); }

  function poseRobot(robot, i) {
    const tr = robot.tr;
    robot.index = i;
    robot.body.position.set(col(tr, 'x')[i], col(tr, 'y')[i], 0);
    robot.body.rotation.z = col(tr, 'heading')[i];
    robot.chassis.rotation.y = col(tr, 'pitch')[i];  // +a2 is the body's +y: COM at l (sin, 0, cos)
    robot.wheels[0].rotation.y = col(tr, 'wheel_angle_R')[i];
    robot.wheels[1].rotation.y = col(tr, 'wheel_angle_L')[i];
    robot.tracks.forEach((l) => l.geometry.setDrawRange(0, i + 1));
  }

  function showReadouts(robot, k, i) {
    for (const td of document.querySelectorAll(`#readout tr[data-traj="${k}"] td`)) {
      const values = robot.tr.columns[td.dataset.col];
      const v = values ? values[i] : null;
      td.dataset.value = v == null ? '' : String(v);
      td.textContent = fmt(v);
      td.title = v == null ? 'not in this trajectory' : String(v) + ' ' + (robot.tr.units[td.dataset.col] || '');
      td.classList.toggle('lifted', td.dataset.col.startsWith('normal_force') && v != null && v <= 0);
    }
  }

  const state = { i: 0, playing: false, last: 0, t: 0 };
  function seekIndex(i) {
    state.i = Math.max(0, Math.min(times.length - 1, i));
    state.t = times[state.i];
    const T = state.t;
    $('slider').value = String(state.i);
    $('time').textContent = `t = ${fmt(T)} s`;
    const alerts = [];
    robots.forEach((robot, k) => {
      const i = indexAt(col(robot.tr, 't'), T);
      poseRobot(robot, i);
      showForces(robot, i, T);
      showReadouts(robot, k, i);
      alerts.push(...alertsAt(robot, k, i, T));
    });
    $('alerts').innerHTML = alerts.map((a) => `<div class="alert ${a.cls}" id="alert-${a.id}">${escapeHtml(a.text)}</div>`).join('');
    plots.forEach((u) => u.setCursor({ left: u.valToPos(T, 'x'), top: u.cursor.top > 0 ? u.cursor.top : 10 }, false));
    render();
  }
  const seekTime = (T) => seekIndex(indexAt(times, T));

  function render() {
    placeCamera();
    renderer.render(scene, camera);
  }

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    render();
  }

  // ---------------------------------------------------------------- playback
  function setPlaying(on) {
    state.playing = on && state.i < times.length - 1;
    $('play').innerHTML = state.playing ? '&#10073;&#10073;' : '&#9654;';
    state.last = performance.now();
    if (state.playing) requestAnimationFrame(tick);
  }
  function tick(now) {
    if (!state.playing) return;
    const speed = Number($('speed').value);
    const T = state.t + speed * (now - state.last) / 1000;
    state.last = now;
    const i = indexAt(times, T);
    if (i !== state.i) seekIndex(i);
    state.t = T;  // keep the fractional time between samples
    if (i >= times.length - 1) setPlaying(false);
    else requestAnimationFrame(tick);
  }

  function bindControls() {
    const slider = $('slider');
    slider.max = String(times.length - 1);
    slider.addEventListener('input', () => { setPlaying(false); seekIndex(Number(slider.value)); });
    $('play').addEventListener('click', () => {
      if (state.i >= times.length - 1) seekIndex(0);
      setPlaying(!state.playing);
    });
    $('back').addEventListener('click', () => { setPlaying(false); seekIndex(state.i - 1); });
    $('fwd').addEventListener('click', () => { setPlaying(false); seekIndex(state.i + 1); });
    $('follow').addEventListener('change', () => { if (!$('follow').checked) view.target.copy(robots[0].body.getWorldPosition(new THREE.Vector3())); render(); });
    $('forces').addEventListener('change', () => seekIndex(state.i));
    $('reset').addEventListener('click', () => { resetCamera(); render(); });
    document.addEventListener('keydown', (e) => {
      if (e.target.tagName === 'SELECT' || e.target.tagName === 'INPUT' && e.target.type !== 'checkbox') return;
      if (e.key === ' ') { e.preventDefault(); $('play').click(); }
      if (e.key === 'ArrowLeft') $('back').click();
      if (e.key === 'ArrowRight') $('fwd').click();
    });
    new ResizeObserver(resize).observe(canvas);
  }

  // ---------------------------------------------------------------- legend and plots
  function buildLegend() {
    $('title').textContent = document.title;
    $('legend').innerHTML = trajs.map((tr, k) => {
      const bad = tr.status !== 'ok';
      const lift = firstLift(tr);
      return `<li><span class="swatch" style="background:${robots[k].color}"></span>` +
        `<b>${escapeHtml(tr.label)}</b> <span>${escapeHtml(tr.file)}</span>` +
        `<span class="status${bad ? ' bad' : ''}" title="${escapeHtml(tr.reason)}">${escapeHtml(tr.status)}${tr.reason ? ': ' + escapeHtml(tr.reason) : ''}</span>` +
        (lift == null ? '' : ` <button type="button" data-seek="${lift}">go to lift-off (t = ${fmt(lift)} s)</button>`) + '</li>';
    }).join('');
    for (const b of document.querySelectorAll('#legend button[data-seek]'))
      b.addEventListener('click', () => { setPlaying(false); seekTime(Number(b.dataset.seek)); });
  }
  /// The first sample time with a wheel's normal force <= 0 (what the run's `lifted` verdict
  /// reports), or null.
  function firstLift(tr) {
    if (!('normal_force_R_N' in tr.columns)) return null;
    const R = col(tr, 'normal_force_R_N'), L = col(tr, 'normal_force_L_N'), t = col(tr, 't');
    for (let i = 0; i < t.length; i++) if (R[i] <= 0 || L[i] <= 0) return t[i];
    return null;
  }

  /// One trajectory column on the union time base (null where it has no sample).
  function onTimes(tr, name) {
    const t = col(tr, 't'), v = col(tr, name);
    if (t.length === times.length) return v;
    const out = new Array(times.length).fill(null);
    let j = 0;
    for (let i = 0; i < times.length && j < t.length; i++) if (times[i] === t[j]) out[i] = v[j++];
    return out;
  }

  function plotSpecs() {
    const specs = [['pitch', 'rad', ['pitch']], ['s', 'm', ['s']], ['heading', 'rad', ['heading']],
      ['voltages', 'V', ['V_R', 'V_L']]];
    if (trajs.some((tr) => 'normal_force_R_N' in tr.columns))
      specs.push(['normal forces', 'N', ['normal_force_R_N', 'normal_force_L_N']]);
    return specs;
  }

  function makePlot([title, unit, names], width) {
    const box = document.createElement('div');
    box.className = 'plot';
    box.innerHTML = `<h2>${title} (${unit})</h2>`;
    $('plots').appendChild(box);
    const data = [Array.from(times)];
    const series = [{ label: 't', value: (u, v) => (v == null ? '–' : fmt(v) + ' s') }];
    trajs.forEach((tr, k) => names.forEach((name, j) => {
      if (!(name in tr.columns)) return;
      data.push(onTimes(tr, name));
      series.push({ label: `${tr.label} ${name}`, stroke: robots[k].color, width: 1.5, dash: j ? [6, 3] : undefined,
        spanGaps: true, value: (u, v) => (v == null ? '–' : fmt(v) + ' ' + unit) });
    }));
    if (title === 'voltages') supplyLimits(data, series);
    return new uPlot({ width, height: 190, series, cursor: { sync: { key: 'twip' }, drag: { x: false, y: false } },
      scales: { x: { time: false } }, axes: [{ label: 't (s)' }, { label: unit, size: 64, values: (u, ticks) => ticks.map(fmt) }], legend: { live: true } }, data, box);
  }
  /// The supply limits +-motor_supply_voltage of each robot that declares one (> 0).
  function supplyLimits(data, series) {
    const seen = new Set();
    for (const tr of trajs) {
      const Vs = tr.robot.motor_supply_voltage;
      if (!(Vs > 0) || seen.has(Vs)) continue;
      seen.add(Vs);
      for (const sign of [1, -1]) {
        data.push(new Array(times.length).fill(sign * Vs));
        series.push({ label: `supply ${sign > 0 ? '+' : '-'}${fmt(Vs)} V`, stroke: '#888', dash: [2, 4], width: 1 });
      }
    }
  }

  const plots = [];
  function buildPlots() {
    const width = Math.max(400, Math.min(760, $('plots').clientWidth / 2 - 16));
    for (const spec of plotSpecs()) {
      const u = makePlot(spec, width);
      u.over.addEventListener('click', () => {
        const T = u.posToVal(u.cursor.left, 'x');
        if (Number.isFinite(T)) { setPlaying(false); seekTime(T); }
      });
      plots.push(u);
    }
  }

  buildReadouts();
  buildLegend();
  buildPlots();
  bindOrbit();
  bindControls();
  resetCamera();
  resize();
  seekIndex(0);
  // For tests and scripts: what is drawn, and when the page became interactive.
  window.twipViewer = {
    scriptStartMs, interactiveMs: performance.now(), times, seekIndex, seekTime, plots,
    index: () => state.i,
    showRobot: (k, on) => { robots[k].body.visible = on; robots[k].tracks.forEach((l) => { l.visible = on; }); render(); },
    poses: () => robots.map((r) => ({ index: r.index, x: r.body.position.x, y: r.body.position.y,
      heading: r.body.rotation.z, pitch: r.chassis.rotation.y, wheel_R: r.wheels[0].rotation.y, wheel_L: r.wheels[1].rotation.y })),
  };
  document.body.dataset.ready = '1';
})();
