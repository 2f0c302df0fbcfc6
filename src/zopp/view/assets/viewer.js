// SPDX-License-Identifier: MIT
// The zopp viewer (docs/viewer.md). The data sit in the page: #zopp-meta (JSON), and per frame
// f the blocks #zp<f> (points, base64), #zb<f> (boxes, JSON) and #zi<f>_<camera> (JPEG, base64).
// A frame's blocks are decoded the first time it is shown, so opening costs one frame. This
// script runs before the frames' blocks: the parser calls zoppFrameParsed(f) after each frame's
// blocks, the start frame is drawn as soon as its blocks are in, and the later frames join the
// slider as the rest of the file is parsed (a 200-frame file's tens of megabytes).
// Every text from the data reaches the page through textContent, never as HTML.
'use strict';
(function () {
  const meta = JSON.parse(document.getElementById('zopp-meta').textContent);
  const status = document.getElementById('zopp-status');
  const $ = (id) => document.getElementById(id);
  const BACKGROUND = 0x111418;
  const classById = new Map(meta.classes.map((c) => [c.id, c]));
  const hidden = new Set();  // class ids filtered out
  const state = { frame: 0, playing: false, timer: null, selected: null, mode: 'class' };
  let parsed = 0;  // frames whose blocks the parser has reached

  // ---- decoding -------------------------------------------------------------------------
  function bytesOf(id) {
    const text = atob($(id).textContent.trim());
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
    return bytes;
  }
  const frameCache = new Map();
  function frameData(f) {
    if (frameCache.has(f)) return frameCache.get(f);
    const n = meta.frames[f].n;
    const bytes = n > 0 ? bytesOf('zp' + f) : new Uint8Array(0);
    const buffer = bytes.buffer;
    const data = {
      xyz: new Int16Array(buffer, 0, 3 * n),  // centimetres, vehicle frame
      instance: new Uint16Array(buffer, 6 * n, n),
      intensity: new Uint8Array(buffer, 8 * n, n),
      cls: new Uint8Array(buffer, 9 * n, n),
      boxes: JSON.parse($('zb' + f).textContent),
    };
    frameCache.set(f, data);
    return data;
  }
  function poseMatrix(f) {
    const p = meta.frames[f].pose;  // T_scene_vehicle, 3x4 row-major
    const m = new THREE.Matrix4();
    m.set(p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11], 0, 0, 0, 1);
    return m;
  }

  // ---- colours ----------------------------------------------------------------------------
  function classRgb(id) {
    const c = classById.get(id);
    return c ? c.color : [128, 128, 128];
  }
  function hsv(h, s, v) {  // h in [0, 1)
    const i = Math.floor(h * 6), f = h * 6 - i, p = v * (1 - s), q = v * (1 - f * s),
      t = v * (1 - (1 - f) * s);
    const rgb = [[v, t, p], [q, v, p], [p, v, t], [p, q, v], [t, p, v], [v, p, q]][i % 6];
    return rgb.map((x) => Math.round(x * 255));
  }
  function instanceRgb(id) {  // golden-ratio hues, as zopp's PNG renderer; 0 is grey
    if (id === 0) return [90, 90, 90];
    return hsv((id * 0.618033988749895) % 1, 0.75, 1.0);
  }
  function rampRgb(u) {  // blue -> cyan -> green -> yellow -> red over [0, 1]
    u = Math.min(1, Math.max(0, u));
    return hsv((1 - u) * 0.66, 0.9, 1.0);
  }
  function css(rgb) { return 'rgb(' + rgb[0] + ',' + rgb[1] + ',' + rgb[2] + ')'; }
  function pointColors(d) {
    const n = d.cls.length, out = new Uint8Array(3 * n);
    for (let i = 0; i < n; i++) {
      let c;
      if (state.mode === 'class') c = hidden.has(d.cls[i]) ? [45, 45, 45] : classRgb(d.cls[i]);
      else if (state.mode === 'instance') c = instanceRgb(d.instance[i]);
      else if (state.mode === 'height') c = rampRgb((d.xyz[3 * i + 2] / 100 + 2.5) / 6.0);
      else c = rampRgb(d.intensity[i] / 255);
      out[3 * i] = c[0]; out[3 * i + 1] = c[1]; out[3 * i + 2] = c[2];
    }
    return out;
  }

  // ---- the 3D scene -------------------------------------------------------------------------
  const canvas = $('gl');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    $('notice').textContent = 'WebGL is not available: ' + e.message;
    console.error('zopp view: WebGL is not available: ' + e.message);
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  const camera = new THREE.PerspectiveCamera(55, 1, 0.1, 3000);
  camera.up.set(0, 0, 1);
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.enableDamping = false;
  controls.addEventListener('change', () => draw());

  const points = new THREE.Points(new THREE.BufferGeometry(),
    new THREE.PointsMaterial({ size: 2, sizeAttenuation: false,
      vertexColors: THREE.VertexColors }));
  points.frustumCulled = false;
  points.matrixAutoUpdate = false;
  scene.add(points);
  const runBoxes = new THREE.LineSegments(new THREE.BufferGeometry(),
    new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
  const truthBoxes = new THREE.LineSegments(new THREE.BufferGeometry(),
    new THREE.LineDashedMaterial({ color: 0xffffff, dashSize: 0.3, gapSize: 0.2 }));
  const selection = new THREE.LineSegments(new THREE.BufferGeometry(),
    new THREE.LineBasicMaterial({ color: 0xffff00 }));
  const trackPath = new THREE.Line(new THREE.BufferGeometry(),
    new THREE.LineBasicMaterial({ color: 0xffff00 }));
  for (const o of [runBoxes, truthBoxes, selection]) {
    o.frustumCulled = false;
    o.matrixAutoUpdate = false;
    scene.add(o);
  }
  trackPath.frustumCulled = false;
  scene.add(trackPath);
  // The ego path (scene frame) and the ego vehicle (a 4.8 x 2.0 x 1.6 m box at the origin).
  const egoPath = new THREE.Line(new THREE.BufferGeometry(),
    new THREE.LineBasicMaterial({ color: 0xf7c46c }));
  egoPath.geometry.setAttribute('position', new THREE.Float32BufferAttribute(
    meta.frames.flatMap((f) => [f.pose[3], f.pose[7], f.pose[11]]), 3));
  egoPath.frustumCulled = false;
  scene.add(egoPath);
  const ego = new THREE.LineSegments(new THREE.BufferGeometry(),
    new THREE.LineBasicMaterial({ color: 0xf7c46c }));
  ego.geometry.setAttribute('position', new THREE.Float32BufferAttribute(
    boxEdges([0, 0, 0.8], [4.8, 2.0, 1.6], 0), 3));
  ego.matrixAutoUpdate = false;
  scene.add(ego);
  const grid = new THREE.GridHelper(200, 20, 0x2c323a, 0x22272e);
  grid.rotation.x = Math.PI / 2;
  scene.add(grid);

  // The 12 edges and a heading mark of a box, as segment end points, in its parent frame.
  function boxCorners(c, s, h) {
    const cos = Math.cos(h), sin = Math.sin(h), out = [];
    for (const z of [-s[2] / 2, s[2] / 2]) {
      for (const [a, b] of [[1, 1], [-1, 1], [-1, -1], [1, -1]]) {
        const x = a * s[0] / 2, y = b * s[1] / 2;
        out.push([c[0] + cos * x - sin * y, c[1] + sin * x + cos * y, c[2] + z]);
      }
    }
    return out;
  }
  function boxEdges(c, s, h) {
    const k = boxCorners(c, s, h), out = [];
    const edges = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4],
      [0, 4], [1, 5], [2, 6], [3, 7]];
    for (const [a, b] of edges) out.push(...k[a], ...k[b]);
    const front = [(k[0][0] + k[3][0]) / 2, (k[0][1] + k[3][1]) / 2, k[0][2]];
    out.push(c[0], c[1], c[2] - s[2] / 2, ...front);
    return out;
  }
  function boxVisible(box) {
    const track = meta.tracks[box.t];
    if (hidden.has(track.cls)) return false;
    return track.truth ? $('show-truth').checked : $('show-run').checked;
  }
  function setLines(object, positions, colors) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    if (colors) g.setAttribute('color', new THREE.Uint8BufferAttribute(colors, 3, true));
    object.geometry.dispose();
    object.geometry = g;
    if (object.material.isLineDashedMaterial) object.computeLineDistances();
  }

  // ---- one frame ----------------------------------------------------------------------------
  let drawn = { run: 0, truth: 0 };
  function showFrame(f) {
    state.frame = f;
    const d = frameData(f);
    const pose = poseMatrix(f);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Int16BufferAttribute(d.xyz, 3));
    g.setAttribute('color', new THREE.Uint8BufferAttribute(pointColors(d), 3, true));
    points.geometry.dispose();
    points.geometry = g;
    points.matrix.copy(pose).multiply(new THREE.Matrix4().makeScale(0.01, 0.01, 0.01));
    const run = [], runColors = [], truth = [];
    drawn = { run: 0, truth: 0 };
    for (const box of d.boxes) {
      if (!boxVisible(box)) continue;
      const track = meta.tracks[box.t];
      const edges = boxEdges(box.c, box.s, box.h);
      if (track.truth) {
        truth.push(...edges);
        drawn.truth++;
      } else {
        run.push(...edges);
        const rgb = classRgb(track.cls);
        for (let i = 0; i < edges.length / 3; i++) runColors.push(...rgb);
        drawn.run++;
      }
    }
    setLines(runBoxes, run, runColors);
    setLines(truthBoxes, truth, null);
    for (const o of [runBoxes, truthBoxes, selection, ego]) o.matrix.copy(pose);
    if ($('follow').checked) followEgo(f);
    showSelection();
    showCameras(f);
    $('slider').value = String(f);
    const info = meta.frames[f];
    $('frame-label').textContent = 'frame ' + info.index + ' (' + (f + 1) + '/' +
      meta.frames.length + ') t=' + info.t.toFixed(2) + ' s, ' + info.n + '/' + info.total +
      ' pts';
    draw();
    report();
  }
  let lastEgo = null;
  function followEgo(f) {  // keep the orbit's offset, move its target with the ego
    const p = meta.frames[f].pose, target = new THREE.Vector3(p[3], p[7], p[11]);
    if (lastEgo) camera.position.add(target.clone().sub(lastEgo));
    controls.target.copy(target);
    lastEgo = target;
    controls.update();
  }

  // Track ids at each box's top, and the legend, on the 2D canvas over the 3D one.
  const labels = $('labels');
  function drawLabels() {
    const ctx = labels.getContext('2d');
    const w = labels.clientWidth, h = labels.clientHeight, r = window.devicePixelRatio || 1;
    if (labels.width !== Math.round(w * r)) { labels.width = Math.round(w * r); labels.height = Math.round(h * r); }
    ctx.setTransform(r, 0, 0, r, 0, 0);
    ctx.clearRect(0, 0, w, h);
    if (!$('show-ids').checked) return;
    ctx.font = '11px system-ui, sans-serif';
    const pose = poseMatrix(state.frame);
    for (const box of frameData(state.frame).boxes) {
      if (!boxVisible(box)) continue;
      const track = meta.tracks[box.t];
      const v = new THREE.Vector3(box.c[0], box.c[1], box.c[2] + box.s[2] / 2)
        .applyMatrix4(pose).project(camera);
      if (v.z > 1 || v.z < -1) continue;
      const x = (v.x + 1) / 2 * w, y = (1 - v.y) / 2 * h;
      ctx.fillStyle = track.truth ? '#ffffff' : css(classRgb(track.cls));
      ctx.fillText((track.truth ? 'gt ' : '') + track.id, x + 3, y - 3);
    }
  }
  function draw() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (w === 0 || h === 0) return;
    const size = renderer.getSize(new THREE.Vector2());
    if (size.x !== w || size.y !== h) {
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    egoPath.visible = $('show-path').checked;
    renderer.render(scene, camera);
    drawLabels();
  }

  // ---- cameras --------------------------------------------------------------------------------
  const cameraViews = meta.cameras.map((cam, c) => {
    const div = document.createElement('div');
    div.className = 'cam';
    const img = document.createElement('img');
    img.alt = cam.name;
    const overlay = document.createElement('canvas');
    overlay.width = cam.width;
    overlay.height = cam.height;
    const name = document.createElement('span');
    name.className = 'name';
    name.textContent = cam.name;
    div.append(img, overlay, name);
    $('cameras').append(div);
    img.addEventListener('error', () => { div.hidden = true; });
    img.addEventListener('load', () => { div.hidden = false; });
    return { img, overlay, c, div };
  });
  function showCameras(f) {
    const boxes = frameData(f).boxes;
    for (const view of cameraViews) {
      const block = $('zi' + f + '_' + view.c);
      view.div.hidden = !block;
      if (block) view.img.src = 'data:image/jpeg;base64,' + block.textContent.trim();
      const ctx = view.overlay.getContext('2d');
      ctx.clearRect(0, 0, view.overlay.width, view.overlay.height);
      for (const box of boxes) {
        const segments = box.p[String(view.c)];
        if (!segments || !boxVisible(box)) continue;
        const track = meta.tracks[box.t];
        const selected = state.selected && state.selected.t === box.t;
        ctx.strokeStyle = selected ? '#ffff00' : track.truth ? '#ffffff' : css(classRgb(track.cls));
        ctx.lineWidth = selected ? 2.5 : 1.2;
        ctx.setLineDash(track.truth ? [4, 3] : []);
        ctx.beginPath();
        for (let i = 0; i + 3 < segments.length; i += 4) {
          ctx.moveTo(segments[i], segments[i + 1]);
          ctx.lineTo(segments[i + 2], segments[i + 3]);
        }
        ctx.stroke();
      }
    }
  }

  // ---- click to inspect -------------------------------------------------------------------
  // Ray against each visible box of the frame, in the box's own frame (slab test).
  function pick(event) {
    const rect = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2((event.clientX - rect.left) / rect.width * 2 - 1,
      -(event.clientY - rect.top) / rect.height * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, camera);
    const toVehicle = new THREE.Matrix4().getInverse(poseMatrix(state.frame));
    const origin = ray.ray.origin.clone().applyMatrix4(toVehicle);
    const dir = ray.ray.direction.clone().transformDirection(toVehicle);
    let best = null, bestT = Infinity;
    for (const box of frameData(state.frame).boxes) {
      if (!boxVisible(box)) continue;
      const cos = Math.cos(-box.h), sin = Math.sin(-box.h);
      const ox = origin.x - box.c[0], oy = origin.y - box.c[1], oz = origin.z - box.c[2];
      const o = [cos * ox - sin * oy, sin * ox + cos * oy, oz];
      const v = [cos * dir.x - sin * dir.y, sin * dir.x + cos * dir.y, dir.z];
      let near = -Infinity, far = Infinity;
      for (let a = 0; a < 3; a++) {
        const half = box.s[a] / 2;
        if (Math.abs(v[a]) < 1e-12) {
          if (Math.abs(o[a]) > half) { near = Infinity; break; }
          continue;
        }
        let t1 = (-half - o[a]) / v[a], t2 = (half - o[a]) / v[a];
        if (t1 > t2) [t1, t2] = [t2, t1];
        near = Math.max(near, t1);
        far = Math.min(far, t2);
      }
      if (near <= far && far > 0 && near < bestT) { bestT = near; best = box; }
    }
    state.selected = best;
    showSelection();
    showCameras(state.frame);
    draw();
  }
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { down = [e.clientX, e.clientY]; });
  canvas.addEventListener('pointerup', (e) => {
    if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) < 4) pick(e);
    down = null;
  });

  // The selected box follows its track from frame to frame.
  function showSelection() {
    const panel = $('inspector');
    panel.replaceChildren();
    const h2 = document.createElement('h2');
    h2.textContent = 'Inspect';
    panel.append(h2);
    let box = null;
    if (state.selected) {
      box = frameData(state.frame).boxes.find((b) => b.t === state.selected.t) || null;
      if (box) state.selected = box;
    }
    setLines(selection, box ? boxEdges(box.c, box.s, box.h) : [], null);
    const track = state.selected ? meta.tracks[state.selected.t] : null;
    const path = track ? track.c : [];
    trackPath.geometry.dispose();
    trackPath.geometry = new THREE.BufferGeometry();
    trackPath.geometry.setAttribute('position', new THREE.Float32BufferAttribute(path, 3));
    if (!track) {
      const p = document.createElement('p');
      p.className = 'hint';
      p.textContent = 'Click a box to see its size, score, motion state and track history.';
      panel.append(p);
      return;
    }
    const rows = [
      ['track', (track.truth ? 'truth ' : 'run ') + track.id],
      ['class', classById.has(track.cls) ? classById.get(track.cls).name : String(track.cls)],
      ['motion', track.motion],
    ];
    if (box) {
      rows.push(['size l x w x h', box.s.map((v) => v.toFixed(2)).join(' x ') + ' m']);
      rows.push(['centre (vehicle)', box.c.map((v) => v.toFixed(2)).join(', ') + ' m']);
      rows.push(['heading', (box.h * 180 / Math.PI).toFixed(1) + ' deg']);
      rows.push(['score', box.sc.toFixed(3)]);
      rows.push(['LiDAR points', String(box.n)]);
    } else {
      rows.push(['this frame', 'no box']);
    }
    const n = track.f.length, first = meta.frames[track.f[0]].index,
      last = meta.frames[track.f[n - 1]].index;
    rows.push(['history', n + ' boxes, frames ' + first + '-' + last]);
    let travelled = 0;
    for (let i = 1; i < n; i++) {
      travelled += Math.hypot(path[3 * i] - path[3 * i - 3], path[3 * i + 1] - path[3 * i - 2]);
    }
    rows.push(['travelled', travelled.toFixed(1) + ' m']);
    for (const [a, name] of [[0, 'length'], [1, 'width'], [2, 'height']]) {
      const v = [];
      for (let i = 0; i < n; i++) v.push(track.s[3 * i + a]);
      rows.push([name + ' over track', 'min ' + Math.min(...v).toFixed(2) + ', max ' +
        Math.max(...v).toFixed(2) + ' m']);
    }
    const table = document.createElement('table');
    for (const [k, v] of rows) {
      const tr = table.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
    panel.append(table, historyChart(track));
  }
  // Score over the track's frames, the current frame marked.
  function historyChart(track) {
    const ns = 'http://www.w3.org/2000/svg', W = 300, H = 70, nf = Math.max(1, meta.frames.length - 1);
    const svg = document.createElementNS(ns, 'svg');
    svg.setAttribute('width', W);
    svg.setAttribute('height', H);
    const x = (f) => 4 + (W - 8) * f / nf, y = (s) => H - 12 - (H - 20) * s;
    const line = document.createElementNS(ns, 'polyline');
    line.setAttribute('points', track.f.map((f, i) => x(f) + ',' + y(track.sc[i])).join(' '));
    line.setAttribute('fill', 'none');
    line.setAttribute('stroke', track.truth ? '#ffffff' : css(classRgb(track.cls)));
    const now = document.createElementNS(ns, 'line');
    for (const [k, v] of [['x1', x(state.frame)], ['x2', x(state.frame)], ['y1', 4], ['y2', H - 12]])
      now.setAttribute(k, v);
    now.setAttribute('stroke', '#ffff00');
    const caption = document.createElementNS(ns, 'text');
    caption.setAttribute('x', 4);
    caption.setAttribute('y', H - 2);
    caption.setAttribute('fill', '#8a939e');
    caption.setAttribute('font-size', '10');
    caption.textContent = 'score per frame (0-1) over the sequence';
    svg.append(line, now, caption);
    return svg;
  }

  // ---- controls -----------------------------------------------------------------------------
  function setPlaying(on) {
    state.playing = on;
    $('play').innerHTML = on ? '&#10074;&#10074;' : '&#9654;';
    clearInterval(state.timer);
    if (on) {
      state.timer = setInterval(() => showFrame((state.frame + 1) % Math.max(1, parsed)),
        1000 / (meta.rate_hz || 10));
    }
  }
  $('play').addEventListener('click', () => setPlaying(!state.playing));
  $('slider').max = '0';
  $('slider').addEventListener('input', (e) => showFrame(Number(e.target.value)));
  $('color-mode').addEventListener('change', (e) => { state.mode = e.target.value; showFrame(state.frame); });
  for (const id of ['show-run', 'show-truth', 'show-ids', 'show-path', 'follow'])
    $(id).addEventListener('change', () => showFrame(state.frame));
  document.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'INPUT' && e.target.type !== 'checkbox') return;
    if (e.key === ' ') { setPlaying(!state.playing); e.preventDefault(); }
    if (e.key === 'ArrowRight') showFrame(Math.min(Math.max(0, parsed - 1), state.frame + 1));
    if (e.key === 'ArrowLeft') showFrame(Math.max(0, state.frame - 1));
  });
  window.addEventListener('resize', () => draw());
  // The class filter lists the classes that occur in the tracks or the point labels.
  const present = new Set(meta.tracks.map((t) => t.cls));
  for (const c of meta.classes) {
    if (!present.has(c.id) && !(meta.label_source && c.id !== 0)) continue;
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.addEventListener('change', () => {
      if (box.checked) hidden.delete(c.id); else hidden.add(c.id);
      showFrame(state.frame);
    });
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = css(c.color);
    label.append(box, swatch, document.createTextNode(c.name));
    $('class-list').append(label);
  }
  $('title').textContent = meta.sequence + (meta.run ? ' / ' + meta.run : '');
  $('show-truth').parentElement.hidden = !meta.tracks.some((t) => t.truth);
  $('show-run').parentElement.hidden = !meta.tracks.some((t) => !t.truth);
  $('legend').textContent = (meta.label_source ? 'points labelled by the ' + meta.label_source +
    '; ' : 'no point labels; ') + 'run boxes in class colour, truth boxes dashed white';

  // ---- what the browser test reads ----------------------------------------------------------
  // #zopp-status carries the frame shown, the boxes drawn in it, the errors counted, and
  // whether the canvas shows anything but background.
  function nonBackgroundPixels() {
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const pixels = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    const bg = [(BACKGROUND >> 16) & 255, (BACKGROUND >> 8) & 255, BACKGROUND & 255];
    let count = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      if (Math.abs(pixels[i] - bg[0]) + Math.abs(pixels[i + 1] - bg[1]) +
        Math.abs(pixels[i + 2] - bg[2]) > 24) count++;
    }
    return count;
  }
  function report() {
    status.dataset.frame = String(state.frame);
    status.dataset.sequenceFrame = String(meta.frames[state.frame].index);
    status.dataset.boxes = String(drawn.run);
    status.dataset.truthBoxes = String(drawn.truth);
    status.dataset.points = String(meta.frames[state.frame].n);
    status.dataset.errors = String(window.zoppErrors.length);
    status.dataset.errorText = window.zoppErrors.join(' | ');
  }

  const hash = new URLSearchParams(location.hash.slice(1));
  const start = Math.min(meta.frames.length - 1, Math.max(0, Number(hash.get('frame')) || 0));
  const ego0 = meta.frames.length ? meta.frames[start].pose : [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0];
  camera.position.set(ego0[3] - 28 * ego0[0], ego0[7] - 28 * ego0[4], ego0[11] + 22);
  function opened() {
    status.dataset.openMs = String(Math.round(performance.now()));
    status.dataset.nonblank = String(nonBackgroundPixels());
    report();
    status.dataset.ready = '1';
  }
  window.zoppFrameParsed = function (f) {
    parsed = f + 1;
    $('slider').max = String(f);
    if (f === start) {
      showFrame(start);
      opened();
    }
    if (f === meta.frames.length - 1) status.dataset.parsedMs = String(Math.round(performance.now()));
  };
  if (!meta.frames.length) {
    $('notice').textContent = 'This view has no frames.';
    opened();
  }
  window.zoppView = { showFrame, meta, drawn: () => drawn, nonBackgroundPixels };
})();
