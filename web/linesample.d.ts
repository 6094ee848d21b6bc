// Types of the linesample JS API (linesample.js): see that file's header and the README's
// "In the browser" section. Kept by hand beside linesample.js; the web test type-checks a
// use of every export against it (web/test/types-check.ts, `tsc --strict`).

/** Where the WebAssembly module is: by default `linesample.wasm` beside linesample.js. */
export type ModuleSource = URL | string | WebAssembly.Module | Response | BufferSource;

/**
 * Loads and instantiates the WebAssembly module (once; later calls return the same promise).
 * A compiled `WebAssembly.Module` (as a worker receives it) is instantiated without fetching.
 */
export default function init(module?: ModuleSource): Promise<unknown>;

/** The formats of a file's bytes. */
export type Format = 'json' | 'obj' | 'gltf' | 'glb' | 'ply' | 'stl';

/** A render's options: the CLI's `render` options, with its names and defaults. */
export interface RenderOptions {
  /** `line` (default), `line:corrected`, `line:hybrid`, `line:N[:stochastic]`, `regular`,
   * `point[:SPP[:SAMPLER]]` or `analytic`. */
  method?: string;
  /** Samples per pixel of `method: 'point'` (default 16). */
  spp?: number;
  /** Pattern of `method: 'point'`: `stratified` (default), `random` or `grid`. */
  sampler?: 'stratified' | 'random' | 'grid';
  /** Seed of point sampling's samples (default 0). */
  seed?: number;
  /** `gaussian` (default, the paper's: sigma 0.5, radius 1), `box`, `tent`, `mitchell`. */
  filter?: 'gaussian' | 'box' | 'tent' | 'mitchell';
  /** Gaussian standard deviation in pixels. */
  sigma?: number;
  /** Filter radius in pixels. */
  radius?: number;
  /** Image width override, in pixels. */
  width?: number;
  /** Image height override, in pixels. */
  height?: number;
  /** Resize the image by this factor, content and all. */
  scale?: number;
  /** Built-in scenes: rotation or edge direction in degrees. */
  angle?: number;
  /** Built-in scenes: sub-pixel shift in pixels. */
  offset?: number;
  /** Built-in scenes: spikes, teeth, square size, cell size or triangles. */
  count?: number;
  /** World-space scenes: the projection. */
  camera?: 'perspective' | 'orthographic';
  /** Eye position. */
  eye?: [number, number, number];
  /** Point looked at. */
  target?: [number, number, number];
  /** Up direction. */
  up?: [number, number, number];
  /** Vertical field of view in degrees (perspective). */
  fov?: number;
  /** Frame the whole scene, keeping the view direction. */
  fit?: boolean;
  /** `none` (default) or `headlight`. */
  shade?: 'none' | 'headlight';
  /** Drop back faces. */
  cull?: boolean;
  /** A camera circling the scene's bounds: `[azimuth, elevation]` in degrees; a positive
   * elevation looks down from above the file's up axis (+Z for STL, +Y otherwise). */
  orbit?: [number, number];
  /** The file named in messages. */
  name?: string;
  /** What a `Uint8Array` scene is (default `json`). */
  format?: Format;
  /** The files a file's bytes name (an OBJ's MTL and textures, a .gltf's .bin and images, a
   * scene's meshes), by name: found by path, else by file name. */
  files?: Record<string, Uint8Array | ArrayBuffer>;
}

/** A rendered image. */
export interface Rendered {
  width: number;
  height: number;
  /** 8-bit sRGB RGBA, rows top to bottom, alpha 255: the CLI's PNG bytes, ready for
   * `new ImageData(rgba, width, height)`. */
  rgba: Uint8ClampedArray;
  /** Linear RGB, rows top to bottom. */
  linear: Float32Array;
  /** The loaders' warnings. */
  warnings: string[];
}

/** A scene: a scene-format JSON string or object, `builtin:NAME`, or a file's bytes. */
export type Scene = string | object | Uint8Array;

/** Renders a scene; throws an `Error` with the library's message. */
export function render(scene: Scene, options?: RenderOptions): Rendered;

/** For benchmarks: the milliseconds of each of `runs` renders after a warm-up. */
export function timeRender(scene: Scene, options?: RenderOptions, runs?: number): Float64Array;

/** A method of the catalog. */
export interface CatalogMethod {
  name: string;
  syntax: string;
  about: string;
}

/** A filter of the catalog, with its default radius in pixels. */
export interface CatalogFilter {
  name: string;
  radius: number;
}

/** A built-in scene of the catalog, and which shaping options it reads. */
export interface CatalogScene {
  name: string;
  about: string;
  angle: boolean;
  offset: boolean;
  count: boolean;
}

/** What the renderer offers, from the library's registries. */
export interface Catalog {
  methods: CatalogMethod[];
  filters: CatalogFilter[];
  scenes: CatalogScene[];
  defaultSpp: number;
}

/** The methods, filters and built-in scenes. */
export function catalog(): Catalog;
