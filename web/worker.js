// A render worker: one render at a time, off the page's thread. The page posts
// {init: WebAssembly.Module} once, then {id, scene, options}; the worker answers
// {id, width, height, rgba, linear, ms, warnings} (the arrays' buffers transferred) or
// {id, error}.
// A render in progress cannot be interrupted from inside (wasm runs to completion), so the
// page cancels a stale one by terminating the worker and starting another.
import init, { render } from './linesample.js';

let ready = null;

self.onmessage = async (event) => {
  const msg = event.data;
  if (msg.init) {
    ready = init(msg.init);
    return;
  }
  try {
    await (ready ?? (ready = init()));
    const t0 = performance.now();
    const out = render(msg.scene, msg.options);
    const ms = performance.now() - t0;
    self.postMessage(
      { id: msg.id, width: out.width, height: out.height, rgba: out.rgba, linear: out.linear, ms, warnings: out.warnings },
      [out.rgba.buffer, out.linear.buffer],
    );
  } catch (e) {
    self.postMessage({ id: msg.id, error: String(e && e.message ? e.message : e) });
  }
};
