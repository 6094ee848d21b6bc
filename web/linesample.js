// linesample for the browser: the JS API over the WebAssembly build of the renderer.
//
//   import init, { render } from './linesample.js';
//   await init();
//   const { width, height, rgba, linear } = render('builtin:starburst', { method: 'line' });
//
// `scene` is a scene-format JSON string or object, `builtin:NAME`, or a Uint8Array of an
// OBJ, glTF, GLB, PLY or STL file with `options.format` = "json" | "obj" | "gltf" | "glb" |
// "ply" | "stl". The options
// are the CLI's `render` options with its names and defaults: method, filter, sigma, radius,
// spp, sampler, seed, width, height, scale; for built-ins angle, offset, count; for world-space
// scenes camera, eye, target, up, fov, fit, shade, cull, and orbit: [azimuth, elevation]
// (degrees, a camera circling the bounds); name: the file named in messages; files: the
// files handed over beside a file's bytes, `{name: Uint8Array}` (an OBJ's MTL and textures,
// a .gltf's .bin and images, a scene's meshes: several files dropped at once), which its
// references are looked up among, by path and else by file name.
//
// `rgba` is a Uint8ClampedArray encoded exactly as the CLI's PNG (sRGB, 8-bit; alpha 255),
// ready for `new ImageData(rgba, width, height)`; `linear` a Float32Array of linear RGB.
// Errors are thrown as JS Errors carrying the library's message.

import initGlue, * as glue from './linesample_glue.js';

let ready = null;

/**
 * Loads and instantiates the WebAssembly module (once; later calls return the same promise).
 * @param {URL|string|WebAssembly.Module|Response|BufferSource} [module] where the module is:
 *   by default linesample.wasm beside this file; a compiled WebAssembly.Module (as a worker
 *   receives it) is instantiated without fetching.
 */
export default function init(module) {
  if (!ready) {
    ready = initGlue({ module_or_path: module ?? new URL('linesample.wasm', import.meta.url) });
  }
  return ready;
}

const FORMATS = ['json', 'obj', 'gltf', 'glb', 'ply', 'stl'];

/**
 * Renders a scene. See the header of this file for `scene` and `options`.
 * @returns {{width: number, height: number, rgba: Uint8ClampedArray, linear: Float32Array,
 *   warnings: string[]}}
 */
export function render(scene, options = {}) {
  const [kind, bytes, rest, index, blob] = request(scene, options);
  const out = glue.render(kind, bytes, JSON.stringify(rest), index, blob);
  try {
    const rgba = out.rgba();
    return {
      width: out.width,
      height: out.height,
      rgba: new Uint8ClampedArray(rgba.buffer, rgba.byteOffset, rgba.length),
      linear: out.linear(),
      warnings: out.warnings(),
    };
  } finally {
    out.free();
  }
}

/**
 * For benchmarks: the milliseconds of each of `runs` renders of the request after a warm-up
 * (the scene loaded once; frame setup and the render, without the sRGB encoding and the
 * copies that `render` adds), as a Float64Array.
 */
export function timeRender(scene, options = {}, runs = 5) {
  const [kind, bytes, rest, index, blob] = request(scene, options);
  return glue.timeRender(kind, bytes, JSON.stringify(rest), index, blob, runs);
}

/**
 * The glue's arguments for a scene and options: kind, bytes, the options without format and
 * files, and the files packed as the wasm side reads them (an index `[[name, length], …]`
 * as JSON text, and their bytes one after the other).
 */
function request(scene, options) {
  const { format, files, ...rest } = options ?? {};
  const [index, blob] = packFiles(files);
  let kind;
  let bytes;
  if (scene instanceof Uint8Array) {
    kind = format ?? 'json';
    if (!FORMATS.includes(kind)) {
      throw new Error(
        `format: unknown format '${kind}' (expected json, obj, gltf, glb, ply or stl)`);
    }
    bytes = scene;
  } else if (typeof scene === 'string') {
    if (scene.startsWith('builtin:')) {
      kind = 'builtin';
      bytes = new TextEncoder().encode(scene.slice('builtin:'.length));
    } else {
      kind = 'json';
      bytes = new TextEncoder().encode(scene);
    }
  } else if (scene !== null && typeof scene === 'object') {
    kind = 'json';
    bytes = new TextEncoder().encode(JSON.stringify(scene));
  } else {
    throw new Error('scene: expected a JSON string or object, builtin:NAME, or a Uint8Array');
  }
  return [kind, bytes, rest, index, blob];
}

/** `files` ({name: Uint8Array | ArrayBuffer}) as an index and one buffer. */
function packFiles(files) {
  if (files === undefined || files === null) return ['', new Uint8Array(0)];
  if (typeof files !== 'object' || Array.isArray(files)) {
    throw new Error('files: expected an object of file names to Uint8Arrays');
  }
  const entries = Object.entries(files).map(([name, data]) => {
    if (data instanceof ArrayBuffer) return [name, new Uint8Array(data)];
    if (data instanceof Uint8Array) return [name, data];
    throw new Error(`files: '${name}' is not a Uint8Array or an ArrayBuffer`);
  });
  const blob = new Uint8Array(entries.reduce((n, [, d]) => n + d.length, 0));
  let at = 0;
  for (const [, d] of entries) {
    blob.set(d, at);
    at += d.length;
  }
  return [JSON.stringify(entries.map(([name, d]) => [name, d.length])), blob];
}

/**
 * What the renderer offers, from the library's registries: methods (name, syntax, about),
 * filters (name, default radius), built-in scenes (name, about, and which of angle, offset,
 * count shape it), defaultSpp.
 */
export function catalog() {
  return JSON.parse(glue.catalog());
}
