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
  $('file-name').textContent = builtin ? '' : `file: ${source.name}`;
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
    <canvas width="1" height="1"></canvas>`;
  const select = el.querySelector('.method');
  for (const m of cat.methods) select.add(new Option(m.name, m.name, false, m.name === method));
  select.title = cat.methods.find((m) => m.name === method)?.about ?? '';
  const sppInput = el.querySelector('.spp');
  sppInput.value = spp ?? cat.defaultSpp;
  const panel = { el, select, sppInput, canvas: el.querySelector('canvas'), time: el.querySelector('.time'), worker: new RenderWorker() };
  const showSpp = () => {
    el.querySelector('.spp-label').hidden = select.value !== 'point';
    select.title = cat.methods.find((m) => m.name === select.value)?.about ?? '';
  };
  showSpp();
  select.addEventListener('change', () => { showSpp(); renderPanel(panel).then(afterRender); });
  sppInput.addEventListener('change', () => renderPanel(panel).then(afterRender));
  el.querySelector('.remove').addEventListener('click', () => {
    if (panels.length <= 1) return;
    panel.worker.worker.terminate();
    panels.splice(panels.indexOf(panel), 1);
    el.remove();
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
    for (const p of panels) {
      p.canvas.getContext('2d').clearRect(0, 0, p.canvas.width, p.canvas.height);
      p.time.textContent = '';
    }
  }
  lastRender = Promise.all(panels.map(renderPanel)).then((answers) => {
    afterRender(answers);
    if (mine === generation) {
      document.body.dataset.state = 'idle';
      document.body.dataset.generation = String(mine);
    }
    return answers;
  });
  return lastRender;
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

// ---- drag and drop --------------------------------------------------------------------------

/** Renders a file's bytes: `name` picks the format by its extension (else JSON). */
async function loadFile(name, bytes) {
  const ext = name.split('.').pop().toLowerCase();
  source = { type: 'file', name, format: MESH_FORMATS[ext] ?? 'json', bytes };
  return renderAll();
}

let dragDepth = 0;
document.addEventListener('dragenter', (e) => { e.preventDefault(); dragDepth += 1; $('drop-hint').hidden = false; });
document.addEventListener('dragleave', () => { dragDepth = Math.max(0, dragDepth - 1); if (!dragDepth) $('drop-hint').hidden = true; });
document.addEventListener('dragover', (e) => e.preventDefault());
document.addEventListener('drop', async (e) => {
  e.preventDefault();
  dragDepth = 0;
  $('drop-hint').hidden = true;
  const file = e.dataTransfer?.files?.[0];
  if (file) loadFile(file.name, new Uint8Array(await file.arrayBuffer()));
});

// ---- wiring ---------------------------------------------------------------------------------

$('scene').addEventListener('change', () => { source = { type: 'builtin', name: $('scene').value }; renderAll(); });
$('back-to-builtin').addEventListener('click', () => { source = { type: 'builtin', name: $('scene').value }; renderAll(); });
for (const id of ['angle', 'offset', 'count', 'width', 'height', 'filter', 'sigma', 'radius', 'seed', 'azimuth', 'elevation', 'headlight', 'cull']) {
  $(id).addEventListener('change', () => renderAll());
}
$('animate').addEventListener('change', () => { if ($('animate').checked) animate(); });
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
window.app = { renderAll, loadFile, stats, panels, get source() { return source; } };
await renderAll();
document.body.dataset.ready = 'true';
