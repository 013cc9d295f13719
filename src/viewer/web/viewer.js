// ctamp's plan viewer: plays the plan written into #ctamp-data by
// ctamp::viewer::plan_html (metres, radians, seconds; z up). Poses are
// [x, y, z, qx, qy, qz, qw]; the robot's links and moved objects are sampled
// along the plan in data.frames and interpolated between samples.
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('ctamp-data').textContent);
  const errors = [];
  window.addEventListener('error', (e) => errors.push(String(e.message)));
  const consoleError = console.error.bind(console);
  console.error = (...a) => { errors.push(a.join(' ')); consoleError(...a); };

  const COLORS = { wall: 0x8a8f98, surface: 0xc9a46b, movable: 0xe8833a, moved: 0xd64541, robot: 0x3d7edb,
                   location: 0x2e9e5b, floor: 0xf2f2f2, background: 0xfafafa };
  const LEGEND = [['robot', COLORS.robot], ['fixed object / wall', COLORS.wall], ['surface', COLORS.surface],
                  ['movable object', COLORS.movable], ['object the plan moves', COLORS.moved],
                  ['location', COLORS.location]];

  // ---- three.js scene ----
  const canvas = document.getElementById('canvas');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setClearColor(COLORS.background);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 200);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 0.5);
  sun.position.set(3, -4, 8);
  scene.add(sun);

  function geometryOf(shape) {
    let g;
    if (shape.type === 'box') g = new THREE.BoxBufferGeometry(shape.size[0], shape.size[1], shape.size[2]);
    else if (shape.type === 'cylinder') {
      g = new THREE.CylinderBufferGeometry(shape.radius, shape.radius, shape.length, 32);
      g.rotateX(Math.PI / 2);  // three's cylinders stand along y, ctamp's along z
    } else if (shape.type === 'sphere') g = new THREE.SphereBufferGeometry(shape.radius, 24, 16);
    else {
      const m = data.meshes[shape.mesh];
      g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(m.vertices, 3));
      g.setIndex(m.triangles);
      g.computeVertexNormals();
    }
    return g;
  }
  function setPose(obj, p) {
    obj.position.set(p[0], p[1], p[2]);
    obj.quaternion.set(p[3], p[4], p[5], p[6]);
  }
  function meshOf(shape, color, opacity) {
    const mat = new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity });
    return new THREE.Mesh(geometryOf(shape), mat);
  }
  function label(text, color) {
    const c = document.createElement('canvas');
    const ctx = c.getContext('2d');
    ctx.font = 'bold 28px sans-serif';
    c.width = Math.ceil(ctx.measureText(text).width) + 16;
    c.height = 40;
    ctx.font = 'bold 28px sans-serif';
    ctx.fillStyle = 'rgba(255,255,255,0.8)';
    ctx.fillRect(0, 0, c.width, c.height);
    ctx.fillStyle = color;
    ctx.fillText(text, 8, 30);
    const texture = new THREE.CanvasTexture(c);
    texture.minFilter = THREE.LinearFilter;  // no mipmaps: a label's size need not be a power of two
    texture.generateMipmaps = false;
    // The same size on screen at any zoom (a fraction of the view's height).
    const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: texture, depthTest: false, sizeAttenuation: false }));
    s.scale.set(0.03 * c.width / c.height, 0.03, 1);
    return s;
  }

  // Floor and workspace.
  const [x0, x1, y0, y1] = data.workspace;
  const floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(x1 - x0, y1 - y0),
                               new THREE.MeshLambertMaterial({ color: COLORS.floor }));
  floor.position.set((x0 + x1) / 2, (y0 + y1) / 2, -0.001);
  scene.add(floor);
  const grid = new THREE.GridHelper(Math.max(x1 - x0, y1 - y0), Math.round(Math.max(x1 - x0, y1 - y0)), 0xbbbbbb, 0xdddddd);
  grid.rotateX(Math.PI / 2);
  grid.position.set((x0 + x1) / 2, (y0 + y1) / 2, 0);
  scene.add(grid);

  // Objects: fixed ones once; movable ones follow the frames.
  const world = new THREE.Group();
  const objects = {};
  const scenery = new THREE.Group();  // everything but the robot, for the self test
  scene.add(scenery);
  scenery.add(floor, grid);
  for (const o of data.objects) {
    const color = o.surface ? COLORS.surface : !o.movable ? COLORS.wall : data.moved.includes(o.name) ? COLORS.moved : COLORS.movable;
    const m = meshOf(o.shape, color, 1);
    setPose(m, o.pose);
    objects[o.name] = m;
    world.add(m);
    if (o.movable || o.surface) {
      const l = label(o.name, '#333');
      m.userData.label = l;
      m.userData.labelDz = o.top + 0.15;  // above its top
      world.add(l);
    }
  }
  scenery.add(world);
  for (const l of data.locations) {
    const disc = new THREE.Mesh(new THREE.CircleBufferGeometry(0.25, 32),
                                new THREE.MeshBasicMaterial({ color: COLORS.location, transparent: true, opacity: 0.35 }));
    disc.position.set(l.base[0], l.base[1], 0.002);
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(Math.cos(l.base[2]), Math.sin(l.base[2]), 0),
                                        new THREE.Vector3(l.base[0], l.base[1], 0.01), 0.4, COLORS.location);
    const t = label(l.name, '#1d6b3c');
    t.position.set(l.base[0], l.base[1], 0.3);
    scenery.add(disc, arrow, t);
  }

  // The robot: one group per link with bodies, posed by the frames.
  const robot = new THREE.Group();
  const links = data.robot.links.map((link) => {
    const g = new THREE.Group();
    for (const b of link.bodies) {
      const m = meshOf(b.shape, COLORS.robot, 1);
      setPose(m, b.origin);
      g.add(m);
    }
    robot.add(g);
    return g;
  });
  scene.add(robot);

  // ---- the plan in time ----
  const frames = data.frames;
  const duration = frames.t.length ? frames.t[frames.t.length - 1] : 0;
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  function lerpPose(obj, a, b, s) {
    obj.position.set(a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s, a[2] + (b[2] - a[2]) * s);
    qa.set(a[3], a[4], a[5], a[6]);
    qb.set(b[3], b[4], b[5], b[6]);
    THREE.Quaternion.slerp(qa, qb, obj.quaternion, s);
  }
  function frameAt(t) {
    const ts = frames.t;
    let lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return [0, 0, 0];
    if (t >= ts[hi]) return [hi, hi, 0];
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid;
    }
    const span = ts[hi] - ts[lo];
    return [lo, hi, span > 0 ? (t - ts[lo]) / span : 0];
  }
  function showTime(t) {
    if (!frames.t.length) return;
    const [a, b, s] = frameAt(t);
    links.forEach((g, k) => lerpPose(g, frames.links[a][k], frames.links[b][k], s));
    for (const [name, poses] of Object.entries(frames.objects)) {
      const m = objects[name];
      // null: the object is not there at that time (it appears later, in an execution).
      const here = poses[a] !== null && poses[b] !== null;
      m.visible = here;
      if (m.userData.label) m.userData.label.visible = here;
      if (!here) continue;
      lerpPose(m, poses[a], poses[b], s);
      if (m.userData.label) m.userData.label.position.set(m.position.x, m.position.y, m.position.z + m.userData.labelDz);
    }
  }
  for (const m of Object.values(objects)) {
    if (m.userData.label) m.userData.label.position.set(m.position.x, m.position.y, m.position.z + m.userData.labelDz);
  }

  // ---- the panel ----
  document.getElementById('title').textContent = data.title;
  document.getElementById('summary').textContent =
      `${data.status}; ${data.mode} mode; total effort ${data.total_effort === null ? '-' : data.total_effort.toFixed(2)}` +
      ` (${data.effort_model === 'time' ? 's' : 'J'}); ${data.actions.length} actions` + (data.message ? `. ${data.message}` : '');
  const rows = data.actions.map((a, i) => {
    const tr = document.createElement('tr');
    tr.innerHTML = `<td>${i + 1}</td><td>${a.name} ${a.args.join(' ')}</td><td>${a.duration.toFixed(2)}</td>` +
                   `<td>${a.effort.toFixed(2)}</td><td>${a.cumulative.toFixed(2)}</td>`;
    tr.addEventListener('click', () => seek(a.start));
    document.querySelector('#actions tbody').appendChild(tr);
    return tr;
  });
  const legend = document.getElementById('legend');
  legend.innerHTML = LEGEND.map(([n, c]) => `<div><span class="sw" style="background:#${c.toString(16).padStart(6, '0')}"></span>${n}</div>`).join('') +
                     '<div>grid: 1 m</div>';
  const failures = document.getElementById('failures');
  for (const f of data.failures) {
    const li = document.createElement('li');
    li.innerHTML = `<b>${f.step}</b> <span class="${f.kind}">(${f.kind})</span>: `;
    li.appendChild(document.createTextNode(f.why));
    failures.appendChild(li);
  }
  if (!data.failures.length) document.getElementById('failures-title').textContent = 'Failures: none';
  const events = document.getElementById('events');
  for (const e of data.events) {
    const li = document.createElement('li');
    li.innerHTML = `<b>${e.time.toFixed(1)} s</b> <span class="${e.kind}">${e.kind}</span>: `;
    li.appendChild(document.createTextNode(e.what));
    li.addEventListener('click', () => seek(e.time));
    events.appendChild(li);
  }
  document.getElementById('events-title').hidden = !data.events.length;
  document.getElementById('ktree-title').hidden = !data.ktree.length;
  document.getElementById('ktree-info').hidden = !data.ktree.length;
  drawKTree();

  function drawKTree() {
    const nodes = data.ktree;
    if (!nodes.length) return;
    const depth = {}, rowsAt = {};
    for (const n of nodes) depth[n.id] = n.parents.length ? depth[n.parents[0]] + 1 : 0;
    for (const n of nodes) (rowsAt[depth[n.id]] = rowsAt[depth[n.id]] || []).push(n);
    const dx = 34, dy = 46, w = Math.max(...Object.values(rowsAt).map((r) => r.length)) * dx + 20;
    const h = (Math.max(...Object.values(depth)) + 1) * dy + 10;
    const pos = {};
    for (const [d, r] of Object.entries(rowsAt)) r.forEach((n, i) => { pos[n.id] = [15 + i * dx + (w - r.length * dx) / 2, 15 + d * dy]; });
    let svg = `<svg viewBox="0 0 ${w} ${h}" xmlns="http://www.w3.org/2000/svg">`;
    for (const n of nodes) for (const p of n.parents) {
      const on = n.on_solution && nodes[p] && nodes[p].on_solution;
      svg += `<line x1="${pos[p][0]}" y1="${pos[p][1]}" x2="${pos[n.id][0]}" y2="${pos[n.id][1]}" stroke="${on ? '#d64541' : '#bbb'}" stroke-width="${on ? 2.5 : 1}"/>`;
    }
    for (const n of nodes) {
      svg += `<circle data-id="${n.id}" cx="${pos[n.id][0]}" cy="${pos[n.id][1]}" r="8" fill="${n.on_solution ? '#d64541' : '#ccc'}" stroke="#555"><title>${n.label}</title></circle>`;
    }
    svg += '</svg>';
    const box = document.getElementById('ktree');
    box.innerHTML = svg;
    box.querySelectorAll('circle').forEach((c) => c.addEventListener('click', () => {
      const n = nodes[Number(c.dataset.id)];
      document.getElementById('ktree-info').textContent =
          `node ${n.id}: ${n.label}; cost so far ${n.cost.toFixed(2)}` + (n.edge ? `; reached by ${n.edge}` : '') +
          (n.on_solution ? '; on the solution' : '; not on the solution (pruned or worse)');
    }));
  }

  // ---- playback ----
  let time = 0, playing = false, last = null;
  const slider = document.getElementById('slider');
  function current() {
    let k = -1;
    data.actions.forEach((a, i) => { if (a.start <= time + 1e-9) k = i; });
    return k;
  }
  function seek(t) {
    time = Math.min(Math.max(t, 0), duration);
    showTime(time);
    slider.value = duration > 0 ? Math.round(1000 * time / duration) : 0;
    document.getElementById('clock').textContent = `${time.toFixed(1)} / ${duration.toFixed(1)} s`;
    const k = current();
    rows.forEach((r, i) => r.classList.toggle('current', i === k));
    render();
  }
  slider.addEventListener('input', () => seek(duration * slider.value / 1000));
  document.getElementById('play').addEventListener('click', () => {
    playing = !playing;
    if (playing && time >= duration) seek(0);
    document.getElementById('play').innerHTML = playing ? '&#10074;&#10074;' : '&#9654;';
    last = null;
    if (playing) requestAnimationFrame(tick);
  });
  document.getElementById('next').addEventListener('click', () => {
    const a = data.actions[current() + 1];
    seek(a ? a.start : duration);
  });
  document.getElementById('prev').addEventListener('click', () => {
    const k = current();
    const a = data.actions[data.actions[k] && time - data.actions[k].start < 0.2 ? k - 1 : k];
    seek(a ? a.start : 0);
  });
  function tick(now) {
    if (!playing) return;
    if (last !== null) seek(time + (now - last) / 1000 * Number(document.getElementById('speed').value));
    last = now;
    if (time >= duration) {
      playing = false;
      document.getElementById('play').innerHTML = '&#9654;';
      return;
    }
    requestAnimationFrame(tick);
  }

  // ---- camera ----
  const controls = new THREE.OrbitControls(camera, canvas);
  const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2, span = Math.max(x1 - x0, y1 - y0);
  controls.target.set(cx, cy, 0);
  camera.position.set(cx, cy - 0.55 * span, 0.95 * span);  // from the south, high: the whole floor in view
  controls.update();  // takes the camera as placed; it fires 'change' when the user moves it
  controls.addEventListener('change', render);
  function render() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== w || canvas.height !== h) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
    }
    renderer.render(scene, camera);
  }
  window.addEventListener('resize', render);

  // #t=SECONDS or #t=mid: open paused at that time (screenshots).
  const hash = new URLSearchParams(location.hash.slice(1));
  const at = hash.get('t');
  seek(at === 'mid' ? duration / 2 : at ? Number(at) : 0);

  // #selftest: renders the robot alone at the start and halfway through, and
  // writes what a browser test asserts into <pre id="selftest">.
  if (hash.has('selftest')) {
    const pixels = () => {
      render();
      const c = document.createElement('canvas');
      c.width = canvas.width, c.height = canvas.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(canvas, 0, 0);
      return ctx.getImageData(0, 0, c.width, c.height).data;
    };
    const bg = [0xfa, 0xfa, 0xfa];
    const isBg = (d, i) => Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) < 6;
    seek(0);
    const full = pixels();
    scenery.visible = false;
    const r0 = pixels();
    seek(duration / 2);
    const r1 = pixels();
    scenery.visible = true;
    let drawn = 0, robot0 = 0, robot1 = 0, moved = 0;
    for (let i = 0; i < full.length; i += 4) {
      drawn += !isBg(full, i);
      const a = !isBg(r0, i), b = !isBg(r1, i);
      robot0 += a, robot1 += b, moved += a !== b;
    }
    const out = document.createElement('pre');
    out.id = 'selftest';
    out.textContent = JSON.stringify({ pixels: full.length / 4, drawn, robot0, robot1, moved, duration,
                                       actions: data.actions.length, events: data.events.length, errors });
    document.body.appendChild(out);
    seek(0);
  }
})();
