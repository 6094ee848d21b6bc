// The page: controls, one render worker per image, the magnifier, animation, drag-and-drop
// and the orbit camera. Rendering itself is linesample.js (the wasm module) in worker.js.
import init, { catalog } from './linesample.js';

const $ = (id) => document.getElementById(id);
const MESH_FORMATS = { obj: 'obj', gltf: 'gltf', glb: 'glb', ply: 'ply', stl: 'stl' };
const DISPLAY_WIDTH = 384; // small scenes are shown enlarged (pixelated) to about this width

// The compiled module is shared with every worker (a WebAssembly.Module can be posted), so a
// replacement worker starts without fetching or compiling again.
// compileStreaming needs the server to send application/wasm; any static server will do
// with the fallback.
const wasmUrl = new URL('linesample.wasm', import.meta.url);
const wasmModule = await WebAssembly.compileStreaming(fetch(wasmUrl)).catch(
  async () => WebAssembly.compile(await (await fetch(wasmUrl)).arrayBuffer()),
);
await init(wasmModule);
const cat = catalog();

/** What is rendered: a built-in scene, or a dropped file. */
let source = { type: 'builtin', name: 'starburst' };
const stats = { renders: 0, cancelled: 0 };
let generation = 0;

/** A worker that renders one request at a time; a new request cancels the running one. */
class RenderWorker {
  constructor() {
    this.spawn();
  }

  spawn() {
    this.worker = new Worker(new URL('worker.js', import.meta.url), { type: 'module' });
    this.worker.postMessage({ init: wasmModule });
    this.worker.onmessage = (e) => this.done(e.data);
    this.worker.onerror = (e) => this.done({ id: this.busy?.id, error: e.message || 'the render worker failed' });
    this.busy = null;
    this.nextId = 1;
  }

  request(scene, options) {
    if (this.busy) {
      // wasm runs to completion, so a stale render is stopped by ending its worker.
      this.worker.terminate();
      this.busy.resolve({ cancelled: true });
      stats.cancelled += 1;
      this.spawn();
    }
    return new Promise((resolve) => {
      const id = this.nextId++;
      this.busy = { id, resolve };
      this.worker.postMessage({ id, scene, options });
    });
  }

  done(data) {
    if (!this.busy || data.id !== this.busy.id) return;
    const { resolve } = this.busy;
    this.busy = null;
    if (data.error && /unreachable|RuntimeError|memory/i.test(data.error)) {
      this.worker.terminate(); // a trapped module is not reused
      this.spawn();
    }
    resolve(data);
  }
}

// ---- controls ---------------------------------------------------------------------------

for (const s of cat.scenes) $('scene').add(new Option(s.name, s.name, false, s.name === 'starburst'));
for (const f of cat.filters) $('filter').add(new Option(f.name, f.name));

function number(id) {
  const v = $(id).value.trim();
  return v === '' ? undefined : Number(v);
}

function sceneInfo() {
  return cat.scenes.find((s) => s.name === $('scene').value);
}

function updateShapeControls() {
  const info = sceneInfo();
  const builtin = source.type === 'builtin';
  for (const label of document.querySelectorAll('[data-shape]')) {
    const used = builtin && info[label.dataset.shape];
    label.classList.toggle('unused', !used);
    label.querySelector('input').disabled = !used;
  }
  $('scene-about').textContent = builtin ? info.about : '';
  $('sigma').disabled = $('filter').value !== 'gaussian';
  const mesh = source.type === 'file' && source.format !== 'json';
  $('mesh-controls').hidden = !mesh;
  $('scene').disabled = !builtin;
  $('file-name').hidden = builtin;
  $('back-to-builtin').hidden = builtin;
  const others = builtin ? 0 : Object.keys(source.files ?? {}).length;
  $('file-name').textContent = builtin ? '' : `file: ${source.name}${others ? ` (+ ${others} beside it)` : ''}`;
}

/** The options every panel shares (the CLI's names), without the method. */
function sharedOptions() {
  const o = {
    filter: $('filter').value,
    sigma: $('filter').value === 'gaussian' ? number('sigma') : undefined,
    radius: number('radius'),
    seed: number('seed') ?? 0,
    width: number('width'),
    height: number('height'),
  };
  if (source.type === 'builtin') {
    const info = sceneInfo();
    if (info.angle) o.angle = number('angle') ?? 0;
    if (info.offset) o.offset = number('offset') ?? 0;
    if (info.count) o.count = number('count');
  } else {
    o.name = source.name;
    o.format = source.format;
    if (source.files && Object.keys(source.files).length) o.files = source.files;
    if (source.format !== 'json') {
      o.orbit = [number('azimuth') ?? 0, number('elevation') ?? 0];
      o.shade = $('headlight').checked ? 'headlight' : 'none';
      o.cull = $('cull').checked;
    }
  }
  for (const k of Object.keys(o)) if (o[k] === undefined || Number.isNaN(o[k])) delete o[k];
  return o;
}

function sceneArgument() {
  return source.type === 'builtin' ? `builtin:${source.name}` : source.bytes;
}

// ---- panels -----------------------------------------------------------------------------

const panels = [];

function addPanel(method, spp) {
  const el = document.createElement('section');
  el.className = 'panel';
  el.innerHTML = `<header>
      <select class="method"></select>
      <label class="spp-label">spp <input class="spp" type="number" min="1" step="1"></label>
      <span class="time">–</span>
      <button type="button" class="remove" title="remove">×</button>
    </header>
    <canvas class="image" width="1" height="1"></canvas>
    <canvas class="error-map" width="1" height="1" hidden></canvas>
    <span class="error-stats" hidden></span>`;
  const select = el.querySelector('.method');
  for (const m of cat.methods) select.add(new Option(m.name, m.name, false, m.name === method));
  select.title = cat.methods.find((m) => m.name === method)?.about ?? '';
  const sppInput = el.querySelector('.spp');
  sppInput.value = spp ?? cat.defaultSpp;
  const panel = {
    el, select, sppInput, canvas: el.querySelector('canvas.image'), time: el.querySelector('.time'),
    errCanvas: el.querySelector('canvas.error-map'), errStats: el.querySelector('.error-stats'),
    worker: new RenderWorker(), last: null,
  };
  const showSpp = () => {
    el.querySelector('.spp-label').hidden = select.value !== 'point';
    select.title = cat.methods.find((m) => m.name === select.value)?.about ?? '';
  };
  showSpp();
  select.addEventListener('change', () => { showSpp(); renderPanel(panel).then(afterRender).then(drawErrorMaps); });
  sppInput.addEventListener('change', () => renderPanel(panel).then(afterRender).then(drawErrorMaps));
  el.querySelector('.remove').addEventListener('click', () => {
    if (panels.length <= 1) return;
    panel.worker.worker.terminate();
    panels.splice(panels.indexOf(panel), 1);
    el.remove();
    drawErrorMaps();
  });
  attachLens(panel);
  attachOrbit(panel);
  $('panels').append(el);
  panels.push(panel);
  return panel;
}

function panelOptions(panel) {
  const o = { ...sharedOptions(), method: panel.select.value };
  if (o.method === 'point') o.spp = Number(panel.sppInput.value) || cat.defaultSpp;
  return o;
}

/** Renders one panel; resolves with the worker's answer (or {cancelled}). */
async function renderPanel(panel) {
  panel.el.classList.add('busy');
  panel.el.classList.remove('error');
  panel.el.dataset.state = 'busy';
  // A render that takes a while says so in its panel (not every frame of an animation).
  const slow = setTimeout(() => { panel.time.textContent = 'rendering…'; }, 200);
  const answer = await panel.worker.request(sceneArgument(), panelOptions(panel));
  clearTimeout(slow);
  if (answer.cancelled) return answer;
  panel.el.classList.remove('busy');
  panel.last = answer;
  if (answer.error) {
    panel.el.classList.add('error');
    panel.el.dataset.state = 'error';
    panel.time.textContent = 'error';
    return answer;
  }
  panel.el.classList.remove('error');
  panel.el.dataset.state = 'done';
  stats.renders += 1;
  const { width, height } = answer;
  const c = panel.canvas;
  if (c.width !== width || c.height !== height) {
    c.width = width;
    c.height = height;
  }
  c.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(answer.rgba), width, height), 0, 0);
  const zoom = Math.max(1, Math.floor(DISPLAY_WIDTH / width));
  c.style.width = `${width * zoom}px`;
  c.style.height = `${height * zoom}px`;
  panel.time.textContent = `${width}×${height} · ${answer.ms.toFixed(1)} ms`;
  panel.el.dataset.ms = answer.ms.toFixed(3);
  return answer;
}

/** Shows the first error (the library's message) and any warnings after a render. */
function afterRender(answers) {
  const list = Array.isArray(answers) ? answers : [answers];
  if (list.some((a) => a.cancelled)) return;
  const err = list.find((a) => a.error);
  $('error').hidden = !err;
  $('error').textContent = err ? err.error : '';
  const warnings = [...new Set(list.flatMap((a) => a.warnings ?? []))];
  $('warnings').hidden = warnings.length === 0;
  $('warnings').textContent = warnings.map((w) => `warning: ${w}`).join('\n');
}

let lastRender = Promise.resolve();

/** The source whose images the panels show: a new one clears them (see renderAll). */
let shownSource = null;

/**
 * Renders every panel with the current controls; stale renders are cancelled. The previous
 * request's error and warnings go at once, and a new scene or file clears the old one's
 * images, so that nothing stale stays up while it renders (issue 33: for 30 s with
 * `analytic` on a textured GLB).
 */
function renderAll() {
  updateShapeControls();
  const mine = ++generation;
  document.body.dataset.state = 'rendering';
  $('error').hidden = true;
  $('error').textContent = '';
  $('warnings').hidden = true;
  if (source !== shownSource) {
    shownSource = source;
    sourceSerial += 1;
    for (const p of panels) {
      p.canvas.getContext('2d').clearRect(0, 0, p.canvas.width, p.canvas.height);
      p.errCanvas.getContext('2d').clearRect(0, 0, p.errCanvas.width, p.errCanvas.height);
      p.errStats.textContent = '';
      p.time.textContent = '';
      p.last = null;
    }
  }
  lastRender = Promise.all([Promise.all(panels.map(renderPanel)), renderReference()]).then(([answers]) => {
    afterRender(answers);
    drawErrorMaps();
    if (mine === generation) {
      document.body.dataset.state = 'idle';
      document.body.dataset.generation = String(mine);
    }
    return answers;
  });
  return lastRender;
}

// ---- error maps ---------------------------------------------------------------------------

/** The exact image the error maps are taken against, and what it was rendered for. */
let reference = null;
const referenceWorker = new RenderWorker();
let sourceSerial = 0;

/** What the reference depends on: the source and the shared options (files aside: they
 * belong to the source). */
function referenceKey() {
  const { files, ...o } = sharedOptions();
  return `${sourceSerial} ${JSON.stringify(o)}`;
}

/** Renders the reference (`analytic`, the panels' shared options) when the error maps are
 * on and it is not current; resolves when it is (or was cancelled by a newer request). */
async function renderReference() {
  if (!$('error-maps').checked) return;
  const key = referenceKey();
  if (reference?.key === key) return;
  reference = null;
  $('error-reference').textContent = 'rendering the exact image…';
  const answer = await referenceWorker.request(sceneArgument(), { ...sharedOptions(), method: 'analytic' });
  if (answer.cancelled) return;
  reference = { key, answer };
}

// A perceptual colour scale (magma's stops, 0 → black, 1 → pale yellow), linear between them.
const SCALE = [[0, 0, 0, 4], [0.25, 81, 18, 124], [0.5, 183, 55, 121], [0.75, 252, 137, 97], [1, 252, 253, 191]];
function scaleColour(t) {
  const x = Math.min(1, Math.max(0, t));
  let k = 1;
  while (k < SCALE.length - 1 && SCALE[k][0] < x) k += 1;
  const [a, b] = [SCALE[k - 1], SCALE[k]];
  const f = (x - a[0]) / (b[0] - a[0]);
  return [1, 2, 3].map((c) => Math.round(a[c] + f * (b[c] - a[c])));
}

/** A panel's error against the reference: per pixel the largest channel's |difference|
 * (linear light), its maximum, and the RMSE over every channel (the CLI's `compare`). */
function errorOf(answer, ref) {
  if (!answer?.linear || !ref?.linear || answer.width !== ref.width || answer.height !== ref.height) return null;
  const n = answer.width * answer.height;
  const perPixel = new Float32Array(n);
  let sq = 0;
  let max = 0;
  for (let i = 0; i < n; i++) {
    let m = 0;
    for (let c = 0; c < 3; c++) {
      const d = answer.linear[3 * i + c] - ref.linear[3 * i + c];
      sq += d * d;
      m = Math.max(m, Math.abs(d));
    }
    perPixel[i] = m;
    max = Math.max(max, m);
  }
  return { perPixel, max, rmse: Math.sqrt(sq / (3 * n)) };
}

/** Shows each panel's error map on one scale (0 to the largest error of any panel, or to the
 * `scale top` asked for, larger errors clipped to it), with the scale's legend; hides them
 * when the maps are off. */
function drawErrorMaps() {
  const on = $('error-maps').checked;
  $('error-legend').hidden = !on;
  for (const p of panels) {
    p.errCanvas.hidden = !on;
    p.errStats.hidden = !on;
  }
  if (!on) return;
  const ref = reference?.key === referenceKey() ? reference.answer : null;
  if (!ref) return; // still rendering
  if (ref.error) {
    $('error-reference').textContent = `no exact image: ${ref.error}`;
    return;
  }
  $('error-reference').textContent = 'per pixel max |Δ| of R, G, B, linear; against analytic';
  const errors = panels.map((p) => errorOf(p.last, ref));
  const fixed = number('error-top');
  const top = fixed > 0 ? fixed : Math.max(0, ...errors.filter(Boolean).map((e) => e.max));
  $('error-scale-max').textContent = top.toPrecision(3);
  document.body.dataset.errorScale = String(top);
  const sc = $('error-scale');
  const sctx = sc.getContext('2d');
  for (let x = 0; x < sc.width; x++) {
    const [r, g, b] = scaleColour(x / (sc.width - 1));
    sctx.fillStyle = `rgb(${r},${g},${b})`;
    sctx.fillRect(x, 0, 1, sc.height);
  }
  panels.forEach((p, k) => {
    const e = errors[k];
    const c = p.errCanvas;
    if (!e) {
      c.width = 1;
      c.height = 1;
      p.errStats.textContent = p.last?.error ? '' : 'no error map (sizes differ)';
      delete p.el.dataset.rmse;
      return;
    }
    const { width, height } = p.last;
    c.width = width;
    c.height = height;
    const img = new ImageData(width, height);
    for (let i = 0; i < e.perPixel.length; i++) {
      const [r, g, b] = scaleColour(top > 0 ? e.perPixel[i] / top : 0);
      img.data.set([r, g, b, 255], 4 * i);
    }
    c.getContext('2d').putImageData(img, 0, 0);
    c.style.width = p.canvas.style.width;
    c.style.height = p.canvas.style.height;
    p.errStats.textContent = `RMSE ${e.rmse.toPrecision(3)} · max ${e.max.toPrecision(3)}`;
    p.el.dataset.rmse = String(e.rmse);
    p.el.dataset.maxError = String(e.max);
  });
}

// ---- magnifier --------------------------------------------------------------------------

const LENS_PIXELS = 22; // image pixels across the lens
function attachLens(panel) {
  const lens = $('lens');
  const lc = $('lens-canvas');
  const ctx = lc.getContext('2d');
  panel.canvas.addEventListener('mousemove', (e) => {
    const c = panel.canvas;
    const r = c.getBoundingClientRect();
    const x = ((e.clientX - r.left) / r.width) * c.width;
    const y = ((e.clientY - r.top) / r.height) * c.height;
    ctx.imageSmoothingEnabled = false; // enlarged pixels, not a smoothed picture
    ctx.fillStyle = '#000';
    ctx.fillRect(0, 0, lc.width, lc.height);
    const sx = Math.floor(x - LENS_PIXELS / 2);
    const sy = Math.floor(y - LENS_PIXELS / 2);
    ctx.drawImage(c, sx, sy, LENS_PIXELS, LENS_PIXELS, 0, 0, lc.width, lc.height);
    lens.hidden = false;
    lens.style.left = `${e.clientX + 18}px`;
    lens.style.top = `${e.clientY + 18}px`;
  });
  panel.canvas.addEventListener('mouseleave', () => { lens.hidden = true; });
}

// ---- orbit camera for meshes --------------------------------------------------------------

function attachOrbit(panel) {
  let drag = null;
  panel.canvas.addEventListener('pointerdown', (e) => {
    if (source.type !== 'file' || source.format === 'json') return;
    drag = { x: e.clientX, y: e.clientY, az: number('azimuth') ?? 0, el: number('elevation') ?? 0 };
    panel.canvas.setPointerCapture(e.pointerId);
  });
  panel.canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    $('azimuth').value = (drag.az - (e.clientX - drag.x) * 0.5).toFixed(1);
    $('elevation').value = Math.max(-89, Math.min(89, drag.el + (e.clientY - drag.y) * 0.5)).toFixed(1);
    renderAll();
  });
  const end = () => { drag = null; };
  panel.canvas.addEventListener('pointerup', end);
  panel.canvas.addEventListener('pointercancel', end);
}

// ---- animation --------------------------------------------------------------------------

async function animate() {
  let frames = 0;
  let t0 = performance.now();
  while ($('animate').checked) {
    // A mesh has no angle or offset to move (it re-rendered the same frame, issue 33): its
    // orbit turns instead, `step` degrees of azimuth a frame.
    const mesh = source.type === 'file' && source.format !== 'json';
    const field = mesh ? 'azimuth' : $('motion').value === 'rotation' ? 'angle' : 'offset';
    const step = number('step') ?? 0.25;
    $(field).value = String(Math.round(((number(field) ?? 0) + step) * 1000) / 1000);
    await renderAll();
    await new Promise(requestAnimationFrame);
    frames += 1;
    const t = performance.now();
    if (t - t0 > 1000) {
      $('fps').textContent = `${((frames * 1000) / (t - t0)).toFixed(1)} frames/s`;
      frames = 0;
      t0 = t;
    }
  }
  $('fps').textContent = '';
}

// ---- files: drag and drop, the file picker ---------------------------------------------------

const extension = (name) => name.split('.').pop().toLowerCase();

/**
 * Which of several files is the one to render: a scene JSON (it names meshes), else a
 * glTF, GLB, OBJ, PLY or STL, in that order; the first by name among equals. The others
 * (MTL, .bin, textures, further meshes) are handed over beside it for its references.
 */
const MAIN_ORDER = ['json', 'gltf', 'glb', 'obj', 'ply', 'stl'];
function mainFile(names) {
  const rank = (n) => { const k = MAIN_ORDER.indexOf(extension(n)); return k < 0 ? Infinity : k; };
  const sorted = [...names].sort((a, b) => rank(a) - rank(b) || (a < b ? -1 : a > b ? 1 : 0));
  return sorted.length && rank(sorted[0]) < Infinity ? sorted[0] : null;
}

/** Renders a file's bytes: `name` picks the format by its extension (else JSON); `files`
 * ({name: Uint8Array}) are the files beside it. */
async function loadFile(name, bytes, files = {}) {
  source = { type: 'file', name, format: MESH_FORMATS[extension(name)] ?? 'json', bytes, files };
  return renderAll();
}

/** Renders the main one of several files (`File`s from a drop or the picker), the others
 * beside it; with no model among them, says so. */
async function loadFiles(fileList) {
  const list = [...fileList];
  if (list.length === 0) return undefined;
  // A picked folder keeps its structure in webkitRelativePath; a drop gives names alone.
  const nameOf = (f) => f.webkitRelativePath ? f.webkitRelativePath.split('/').slice(1).join('/') : f.name;
  const main = mainFile(list.map(nameOf));
  if (main === null) {
    $('error').hidden = false;
    $('error').textContent = `no scene or mesh among the files given (${list.map(nameOf).join(', ')}): `
      + 'expected a .json, .gltf, .glb, .obj, .ply or .stl file';
    return undefined;
  }
  const files = {};
  let bytes = null;
  for (const f of list) {
    const data = new Uint8Array(await f.arrayBuffer());
    if (nameOf(f) === main && bytes === null) bytes = data;
    else files[nameOf(f)] = data;
  }
  return loadFile(main, bytes, files);
}

let dragDepth = 0;
document.addEventListener('dragenter', (e) => { e.preventDefault(); dragDepth += 1; $('drop-hint').hidden = false; });
document.addEventListener('dragleave', () => { dragDepth = Math.max(0, dragDepth - 1); if (!dragDepth) $('drop-hint').hidden = true; });
document.addEventListener('dragover', (e) => e.preventDefault());
document.addEventListener('drop', async (e) => {
  e.preventDefault();
  dragDepth = 0;
  $('drop-hint').hidden = true;
  const files = e.dataTransfer?.files;
  if (files?.length) loadFiles(files);
});
$('file-input').addEventListener('change', () => {
  const files = $('file-input').files;
  if (files?.length) loadFiles(files).then(() => { $('file-input').value = ''; });
});

// ---- wiring ---------------------------------------------------------------------------------

$('scene').addEventListener('change', () => { source = { type: 'builtin', name: $('scene').value }; renderAll(); });
$('back-to-builtin').addEventListener('click', () => { source = { type: 'builtin', name: $('scene').value }; renderAll(); });
for (const id of ['angle', 'offset', 'count', 'width', 'height', 'filter', 'sigma', 'radius', 'seed', 'azimuth', 'elevation', 'headlight', 'cull']) {
  $(id).addEventListener('change', () => renderAll());
}
$('animate').addEventListener('change', () => { if ($('animate').checked) animate(); });
$('error-maps').addEventListener('change', () => renderAll());
$('error-top').addEventListener('change', () => drawErrorMaps());
$('add-panel').addEventListener('click', () => {
  const used = new Set(panels.map((p) => p.select.value));
  const next = cat.methods.find((m) => !used.has(m.name))?.name ?? 'line';
  renderPanel(addPanel(next)).then(afterRender);
});
$('controls').addEventListener('submit', (e) => e.preventDefault());

addPanel('line');
addPanel('point');
addPanel('regular');

// For scripts and the browser test: the page's state and entry points.
window.app = { renderAll, loadFile, loadFiles, stats, panels, get source() { return source; } };
await renderAll();
document.body.dataset.ready = 'true';
