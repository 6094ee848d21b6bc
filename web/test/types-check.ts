// A use of every export of linesample.js, type-checked against linesample.d.ts by the web
// test (`tsc --noEmit --strict`); never run. A wrong option name or type here fails it.
import init, { catalog, render, timeRender, type Rendered, type RenderOptions } from 'linesample';

await init();
const options: RenderOptions = {
  method: 'line:corrected', filter: 'gaussian', sigma: 0.5, width: 64, height: 48, seed: 0,
  angle: 10, offset: 0.25, count: 12, orbit: [30, 20], shade: 'headlight', cull: false,
  files: { 'model.bin': new Uint8Array(4) }, format: 'gltf', name: 'model.gltf',
};
const out: Rendered = render('builtin:starburst', options);
const pixels: Uint8ClampedArray = out.rgba;
const linear: Float32Array = out.linear;
const warnings: string[] = out.warnings;
const ms: Float64Array = timeRender({ width: 8, height: 8, triangles: [] }, {}, 3);
const names: string[] = catalog().methods.map((m) => m.name);
console.log(pixels.length, linear.length, warnings, ms, names, catalog().defaultSpp);
