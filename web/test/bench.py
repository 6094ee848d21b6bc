"""Times the WebAssembly build in headless Chromium, on the page's thread, per case:
- `render`: `timeRender` of the JS API, frame setup and the render, the scene generated once:
  what `linesample bench` times natively;
- `api`: the whole `render(scene, options)` call a page makes, which adds the scene's
  generation, the sRGB encoding and the copies out of wasm memory.
One warm-up and RUNS timed calls of each; median and range in seconds.

Usage: bench.py --dist web/dist [--chromium /usr/bin/chromium] [--runs 5]
       [--cases starburst:512:line,starburst:2048:line,...]
Prints `wasm CASE METHOD render MEDIAN MIN MAX api MEDIAN MIN MAX` per case; JSON with --json.
"""

import argparse
import functools
import http.server
import json
import threading

from playwright.sync_api import sync_playwright

DEFAULT = ",".join(
    [f"starburst:512:{m}" for m in ["line", "line:corrected", "regular", "point:16"]]
    + [f"starburst:2048:{m}" for m in ["line", "line:corrected", "regular"]]
)

TIME = """async ([scene, options, runs]) => {
  const m = await import('./linesample.js');
  await m.default();
  const render = Array.from(m.timeRender(scene, options, runs), (ms) => ms / 1000);
  m.render(scene, options);  // warm-up
  const api = [];
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    m.render(scene, options);
    api.push((performance.now() - t0) / 1000);
  }
  return { render, api };
}"""


class Quiet(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript"}

    def log_message(self, *args):
        pass


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dist", default="web/dist")
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--cases", default=DEFAULT)
    ap.add_argument("--json")
    a = ap.parse_args()
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=a.dist))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    results = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=a.chromium, headless=True)
        page = browser.new_page()
        page.goto(f"http://127.0.0.1:{server.server_address[1]}/linesample.js")
        for case in a.cases.split(","):
            scene, size, method = case.split(":", 2)
            options = {"width": int(size), "height": int(size), "method": method}
            r = page.evaluate(TIME, [f"builtin:{scene}", options, a.runs])
            row = {"case": f"{scene}-{size}", "method": method}
            line = f"wasm {scene}-{size} {method}"
            for what in ["render", "api"]:
                t = sorted(r[what])
                row[what] = {"median": t[len(t) // 2], "min": t[0], "max": t[-1]}
                line += f" {what} {t[len(t) // 2]:.4f} {t[0]:.4f} {t[-1]:.4f}"
            results.append(row)
            print(line, flush=True)
        browser.close()
    server.shutdown()
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
