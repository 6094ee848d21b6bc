"""The web page in a real browser: headless Chromium (Debian's package) driven by Playwright.

Serves web/dist on 127.0.0.1 (an ephemeral port) and checks:
- the page loads, renders its three panels, and logs no console error or page error;
- `render` of the JS API equals the CLI's PNG byte for byte, for every built-in scene (the
  moving ones too) and
  several methods and filters (both decoded: the PNG's 8-bit RGB against `rgba`'s RGB, and
  alpha 255); exact, since both run the same code on the same floats (IEEE arithmetic, libm
  in Rust, no platform maths) and encode with the same function;
- OBJ and glTF bytes render as the CLI renders the same files, byte for byte;
- the API's errors are JS Errors with the library's message (the CLI's, after `error: `);
- switching a panel's method changes its image; a new request cancels a running one;
- the magnifier shows whole pixels enlarged (8x8 blocks of one colour: no smoothing); the
  animation advances the angle and changes the image, and angle 0 gives the first image back;
- a dropped OBJ renders (no error, pixels lit) and an orbit drag changes the view; a broken
  OBJ shows the library's error on the page, the CLI's message exactly;
- several files dropped or picked at once render together (an OBJ with its MTL, a .gltf with
  its .bin), as the CLI renders the folder, and files with no model among them say so;
- error maps against analytic: on one colour scale with its legend, each panel's RMSE and
  max the CLI's `compare` figures (to 1e-6: the page's images are f32), analytic's own 0.
A failing check saves a screenshot to OUT/FAIL-<check>.png. With --screenshots DIR it also
saves the page's screenshots for the docs.

Usage: browser_test.py --dist web/dist --cli target/debug/linesample --out DIR
       [--chromium /usr/bin/chromium] [--screenshots docs/images]
Closes with 'web: N passed, M failed'; exits 1 if any failed.
"""

import argparse
import base64
import functools
import http.server
import os
import subprocess
import sys
import tempfile
import threading
import time
import traceback

import png
from playwright.sync_api import sync_playwright

TETRA_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
BROKEN_OBJ = "v 0 0 0\nf 1 2 3\n"  # face indices past the one vertex
# The same tetrahedron as ASCII PLY and ASCII STL (the wasm side reads both; the JS API
# once refused their formats before handing the bytes over).
TETRA_PLY = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
             "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
             "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
TETRA_STL = "solid tetra\n" + "".join(
    "facet normal 0 0 0\nouter loop\n" + "".join(f"vertex {p}\n" for p in face)
    + "endloop\nendfacet\n"
    for face in [("0 0 0", "0 1 0", "1 0 0"), ("0 0 0", "1 0 0", "0 0 1"),
                 ("0 0 0", "0 0 1", "0 1 0"), ("1 0 0", "0 1 0", "0 0 1")]) + "endsolid tetra\n"


def triangle_gltf(bin_name=None):
    """A glTF file with one triangle, its buffer embedded as a data: URI, or with
    `bin_name` in that external file: returns the glTF text, and the buffer's bytes."""
    import json
    import struct
    data = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0.5)
    uri = bin_name or "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    return json.dumps({
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": len(data), "uri": uri}],
        "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0.5]}],
    }), data

# (scene, CLI arguments, JS options): every built-in at its default size with line sampling,
# and methods and filters that take other paths (scanline and bands engines, the analytic
# integrator, separable filters, a sampler's seed) at sizes that keep the test short.
CASES = [(f"builtin:{s}", [], {}) for s in ["edge", "starburst", "comb", "checker", "tiles", "random"]]
CASES += [
    ("builtin:starburst", ["--method", "line:corrected", "--width", "96", "--height", "96"],
     {"method": "line:corrected", "width": 96, "height": 96}),
    ("builtin:comb", ["--method", "regular"], {"method": "regular"}),
    ("builtin:checker", ["--method", "point", "--spp", "9", "--sampler", "random", "--seed", "7", "--angle", "20"],
     {"method": "point", "spp": 9, "sampler": "random", "seed": 7, "angle": 20}),
    ("builtin:tiles", ["--method", "analytic", "--filter", "mitchell"], {"method": "analytic", "filter": "mitchell"}),
    ("builtin:edge", ["--filter", "box", "--angle", "33", "--offset", "0.3"],
     {"filter": "box", "angle": 33, "offset": 0.3}),
    ("builtin:starburst", ["--filter", "gaussian", "--sigma", "0.4", "--radius", "1.2", "--count", "40", "--width", "80", "--height", "64"],
     {"filter": "gaussian", "sigma": 0.4, "radius": 1.2, "count": 40, "width": 80, "height": 64}),
    # Moving scenes (motion blur, issue 31): line samples and point samples in time.
    ("builtin:spin", ["--width", "64", "--height", "64"], {"width": 64, "height": 64}),
    ("builtin:slide", ["--method", "line:corrected", "--width", "64", "--height", "56"],
     {"method": "line:corrected", "width": 64, "height": 56}),
    ("builtin:swap", ["--method", "point", "--spp", "16", "--seed", "3"],
     {"method": "point", "spp": 16, "seed": 3}),
]


class Quiet(http.server.SimpleHTTPRequestHandler):
    extensions_map = {**http.server.SimpleHTTPRequestHandler.extensions_map,
                      ".wasm": "application/wasm", ".js": "text/javascript"}

    def log_message(self, *args):
        pass


def serve(directory):
    handler = functools.partial(Quiet, directory=directory)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def cli_png(cli, scene, args, workdir):
    out = os.path.join(workdir, "cli.png")
    subprocess.run([cli, "render", scene, "-o", out, "-q", *args], check=True, cwd=workdir)
    w, h, rows, info = png.Reader(filename=out).read_flat()
    assert info["planes"] == 3 and info["bitdepth"] == 8, info
    return w, h, bytes(rows)


def cli_error(cli, scene, workdir):
    p = subprocess.run([cli, "render", scene, "-o", "x.png", "-q"], cwd=workdir, capture_output=True, text=True)
    assert p.returncode != 0
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("error: "), line
    return line[len("error: "):]


API_RENDER = """async ([scene, options]) => {
  const m = await import('./linesample.js');
  await m.default();
  const r = m.render(scene, options);
  let s = '';
  for (let i = 0; i < r.rgba.length; i += 0x8000) s += String.fromCharCode(...r.rgba.subarray(i, i + 0x8000));
  return { width: r.width, height: r.height, rgba: btoa(s), isClamped: r.rgba instanceof Uint8ClampedArray,
           linear: r.linear.length, isFloat: r.linear instanceof Float32Array };
}"""

API_RENDER_BYTES = """async ([text, options]) => {
  const m = await import('./linesample.js');
  await m.default();
  const r = m.render(new TextEncoder().encode(text), options);
  let s = '';
  for (let i = 0; i < r.rgba.length; i += 0x8000) s += String.fromCharCode(...r.rgba.subarray(i, i + 0x8000));
  return { width: r.width, height: r.height, rgba: btoa(s) };
}"""

API_ERROR = """async ([scene, options]) => {
  const m = await import('./linesample.js');
  await m.default();
  try { m.render(scene, options); return null; } catch (e) { return { isError: e instanceof Error, message: e.message }; }
}"""

CANVAS_PIXELS = """(i) => {
  const c = document.querySelectorAll('.panel canvas.image')[i];
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let lit = 0, sum = 0;
  for (let k = 0; k < d.length; k += 4) { if (d[k] + d[k+1] + d[k+2] > 30) lit++; sum = (sum * 31 + d[k] + 7 * d[k+1] + 13 * d[k+2]) % 1000000007; }
  return { w: c.width, h: c.height, lit, hash: sum };
}"""

DROP = """([name, text]) => {
  const dt = new DataTransfer();
  dt.items.add(new File([text], name));
  document.body.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
}"""

# Several files at once (issue 33): [[name, base64 bytes], ...] as one drop.
DROP_MANY = """(files) => {
  const dt = new DataTransfer();
  for (const [name, b64] of files) dt.items.add(new File([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], name));
  document.body.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
}"""

# The JS API with files beside the scene: [main name, {name: base64}, options].
API_RENDER_WITH_FILES = """async ([main, files, options]) => {
  const m = await import('./linesample.js');
  await m.default();
  const bytes = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
  const beside = {};
  for (const [name, b64] of Object.entries(files)) if (name !== main) beside[name] = bytes(b64);
  const r = m.render(bytes(files[main]), { ...options, files: beside });
  let s = '';
  for (let i = 0; i < r.rgba.length; i += 0x8000) s += String.fromCharCode(...r.rgba.subarray(i, i + 0x8000));
  return { width: r.width, height: r.height, rgba: btoa(s), warnings: r.warnings };
}"""

# Per-channel maxima of a panel's image canvas.
CANVAS_MAX = """(i) => {
  const c = document.querySelectorAll('.panel canvas.image')[i];
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  const m = [0, 0, 0];
  for (let k = 0; k < d.length; k += 4) for (let j = 0; j < 3; j++) m[j] = Math.max(m[j], d[k + j]);
  return m;
}"""


def red_obj_folder():
    """An OBJ tetrahedron whose material library colours it red, and a glTF triangle whose
    positions are in an external .bin: files that need the files beside them."""
    gltf, data = triangle_gltf("tri.bin")
    return {
        "red.obj": ("mtllib red.mtl\nusemtl red\n" + TETRA_OBJ).encode(),
        "red.mtl": b"newmtl red\nKd 1 0 0\n",
        "tri.gltf": gltf.encode(),
        "tri.bin": data,
    }


def wait_idle(page, after):
    """Waits until a renderAll started after generation `after` has finished."""
    page.wait_for_function(
        "g => document.body.dataset.state === 'idle' && Number(document.body.dataset.generation) > g",
        arg=after, timeout=60_000)


def generation(page):
    return int(page.evaluate("Number(document.body.dataset.generation || 0)"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dist", required=True)
    ap.add_argument("--cli", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--screenshots")
    ap.add_argument("--tarball", help="the npm package (npm pack web/dist), loaded from a plain page")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    cli = os.path.abspath(a.cli)
    server = serve(os.path.abspath(a.dist))
    url = f"http://127.0.0.1:{server.server_address[1]}/"
    work = tempfile.mkdtemp(prefix="linesample-web-")
    passed, failed = 0, 0
    console_errors = []

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=a.chromium, headless=True)
        page = browser.new_page(viewport={"width": 1360, "height": 900})
        page.on("console", lambda m: console_errors.append(f"console.{m.type}: {m.text}") if m.type == "error" else None)
        page.on("pageerror", lambda e: console_errors.append(f"pageerror: {e}"))

        def check(name):
            def wrap(f):
                nonlocal passed, failed
                t0 = time.time()
                try:
                    f()
                    passed += 1
                    print(f"ok   {name} ({time.time() - t0:.1f} s)")
                except Exception:
                    failed += 1
                    shot = os.path.join(a.out, f"FAIL-{name}.png")
                    try:
                        page.screenshot(path=shot, full_page=True)
                    except Exception as e:  # the page may be gone
                        shot = f"(no screenshot: {e})"
                    print(f"FAIL {name}: screenshot {shot}\n{traceback.format_exc()}")
                return f
            return wrap

        @check("page-loads-without-console-errors")
        def _():
            page.goto(url)
            page.wait_for_function("document.body.dataset.ready === 'true'", timeout=60_000)
            states = page.eval_on_selector_all(".panel", "ps => ps.map(p => p.dataset.state)")
            assert states == ["done"] * 3, states
            times = page.eval_on_selector_all(".panel .time", "ts => ts.map(t => t.textContent)")
            assert all(t.endswith(" ms") for t in times), times
            assert page.is_hidden("#error")
            assert not console_errors, console_errors

        @check("render-equals-the-cli-png")
        def _():
            for scene, args, options in CASES:
                w, h, rgb = cli_png(cli, scene, args, work)
                r = page.evaluate(API_RENDER, [scene, options])
                assert r["isClamped"] and r["isFloat"], r
                assert (r["width"], r["height"]) == (w, h), (scene, args, r["width"], r["height"], w, h)
                assert r["linear"] == 3 * w * h
                rgba = base64.b64decode(r["rgba"])
                assert len(rgba) == 4 * w * h
                assert all(v == 255 for v in rgba[3::4]), f"{scene} {args}: alpha not 255"
                got = bytes(b for i, b in enumerate(rgba) if i % 4 != 3)
                if got != rgb:
                    diff = sum(1 for x, y in zip(got, rgb) if x != y)
                    worst = max(abs(x - y) for x, y in zip(got, rgb))
                    raise AssertionError(f"{scene} {args}: {diff} channels differ from the CLI's PNG, by up to {worst}")
            print(f"     {len(CASES)} renders identical to the CLI's PNGs")

        @check("mesh-files-render-as-the-cli-renders-them")
        def _():
            # The bytes path (OBJ and glTF handed over as a Uint8Array) against the CLI
            # reading the same files: the same framing, shading and pixels.
            for name, text, fmt, args, options in [
                ("tetra.obj", TETRA_OBJ, "obj", ["--shade", "headlight", "--width", "96", "--height", "80"],
                 {"shade": "headlight", "width": 96, "height": 80}),
                ("tetra.obj", TETRA_OBJ, "obj", ["--eye", "-2,-1.5,-3", "--fit", "--cull", "--width", "64", "--height", "64"],
                 {"eye": [-2, -1.5, -3], "fit": True, "cull": True, "width": 64, "height": 64}),
                ("tri.gltf", triangle_gltf()[0], "gltf", ["--width", "72", "--height", "72"], {"width": 72, "height": 72}),
                ("tetra.ply", TETRA_PLY, "ply", ["--shade", "headlight", "--width", "64", "--height", "48"],
                 {"shade": "headlight", "width": 64, "height": 48}),
                ("tetra.stl", TETRA_STL, "stl", ["--shade", "headlight", "--width", "64", "--height", "48"],
                 {"shade": "headlight", "width": 64, "height": 48}),
            ]:
                with open(os.path.join(work, name), "w") as f:
                    f.write(text)
                w, h, rgb = cli_png(cli, name, args, work)
                r = page.evaluate(API_RENDER_BYTES, [text, {**options, "format": fmt, "name": name}])
                assert (r["width"], r["height"]) == (w, h), (name, r["width"], r["height"], w, h)
                rgba = base64.b64decode(r["rgba"])
                got = bytes(b for i, b in enumerate(rgba) if i % 4 != 3)
                assert got != bytes(len(got)), f"{name}: all black"
                assert got == rgb, f"{name} {args}: {sum(x != y for x, y in zip(got, rgb))} channels differ from the CLI's PNG"

        @check("errors-are-js-errors-with-the-librarys-message")
        def _():
            for scene, options, cli_scene in [
                ("builtin:nope", {}, "builtin:nope"),
                ("builtin:edge", {"method": "point:0"}, None),
            ]:
                r = page.evaluate(API_ERROR, [scene, options])
                assert r and r["isError"], r
                if cli_scene:
                    assert r["message"] == cli_error(cli, cli_scene, work), r
            r = page.evaluate(API_ERROR, ["builtin:edge", {"metod": "line"}])
            assert r["message"].startswith("options: unknown field `metod`"), r
            assert not console_errors, console_errors

        @check("timeRender-times-renders")
        def _():
            t = page.evaluate("""async () => {
              const m = await import('./linesample.js');
              await m.default();
              return Array.from(m.timeRender('builtin:edge', { width: 64, height: 64 }, 3));
            }""")
            assert len(t) == 3 and all(x >= 0 for x in t), t

        @check("switching-method-changes-the-image")
        def _():
            before = page.evaluate(CANVAS_PIXELS, 0)
            g = generation(page)
            page.select_option(".panel:nth-child(1) select.method", "regular")
            page.wait_for_function("document.querySelector('.panel').dataset.state === 'done'", timeout=60_000)
            page.wait_for_timeout(50)
            after = page.evaluate(CANVAS_PIXELS, 0)
            assert (after["w"], after["h"]) == (before["w"], before["h"])
            assert after["hash"] != before["hash"], (before, after)
            page.select_option(".panel:nth-child(1) select.method", "line")
            page.wait_for_function("document.querySelector('.panel').dataset.state === 'done'", timeout=60_000)
            page.wait_for_timeout(50)
            assert page.evaluate(CANVAS_PIXELS, 0)["hash"] == before["hash"], "back to line gives the first image"
            del g

        @check("the-menus-offer-directed-samples-and-the-textured-scene")
        def _():
            # Issue 33: the method menu lacked line:N, the scene menu texture-checker.
            methods = page.eval_on_selector(".panel:nth-child(1) select.method",
                                            "s => Array.from(s.options).map(o => o.value)")
            assert "line:4" in methods and "line:corrected:4:stochastic" in methods, methods
            scenes = page.eval_on_selector("#scene", "s => Array.from(s.options).map(o => o.value)")
            assert "texture-checker" in scenes, scenes
            page.select_option(".panel:nth-child(1) select.method", "line:4")
            page.wait_for_function("document.querySelector('.panel').dataset.state === 'done'", timeout=60_000)
            assert page.evaluate(CANVAS_PIXELS, 0)["w"] > 0
            page.select_option(".panel:nth-child(1) select.method", "line")
            page.wait_for_function("document.querySelector('.panel').dataset.state === 'done'", timeout=60_000)

        @check("a-new-request-cancels-a-running-one")
        def _():
            n = page.evaluate("app.stats.cancelled")
            g = generation(page)
            # Two requests back to back: the first is still in its workers when the second
            # comes, so each of the three workers is ended and replaced.
            page.evaluate("() => { document.getElementById('angle').value = '7'; app.renderAll(); document.getElementById('angle').value = '0'; return app.renderAll(); }")
            wait_idle(page, g)
            assert page.evaluate("app.stats.cancelled") == n + 3
            states = page.eval_on_selector_all(".panel", "ps => ps.map(p => p.dataset.state)")
            assert states == ["done"] * 3, states

        @check("the-magnifier-shows-enlarged-pixels-unsmoothed")
        def _():
            page.hover(".panel:nth-child(3) canvas", position={"x": 138, "y": 112})
            assert page.is_visible("#lens")
            # 22 image pixels across 176 lens pixels: each image pixel is an 8x8 block of one
            # colour (smoothing would blend neighbours), and the centre is not all one colour.
            blocks = page.evaluate("""() => {
              const c = document.getElementById('lens-canvas');
              const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
              let uniform = 0, total = 0; const colours = new Set();
              for (let by = 0; by < 22; by++) for (let bx = 0; bx < 22; bx++) {
                const at = (x, y) => { const k = 4 * (y * c.width + x); return d[k] << 16 | d[k+1] << 8 | d[k+2]; };
                const v = at(bx * 8, by * 8); colours.add(v); let same = true;
                for (let y = 0; y < 8; y++) for (let x = 0; x < 8; x++) if (at(bx * 8 + x, by * 8 + y) !== v) same = false;
                uniform += same; total++;
              }
              return { uniform, total, colours: colours.size };
            }""")
            assert blocks["uniform"] == blocks["total"], blocks
            assert blocks["colours"] >= 2, blocks
            page.mouse.move(5, 5)
            assert page.is_hidden("#lens")

        @check("the-animation-rotates-the-scene")
        def _():
            g = generation(page)
            first = page.evaluate(CANVAS_PIXELS, 0)
            page.check("#animate")
            page.wait_for_function("g => Number(document.body.dataset.generation) >= g + 3", arg=g, timeout=60_000)
            page.uncheck("#animate")
            page.wait_for_function("document.body.dataset.state === 'idle'", timeout=60_000)
            angle = float(page.input_value("#angle"))
            assert angle >= 0.75, angle  # three or more steps of 0.25 degrees
            assert page.evaluate(CANVAS_PIXELS, 0)["hash"] != first["hash"]
            g = generation(page)
            page.evaluate("() => { document.getElementById('angle').value = '0'; return app.renderAll(); }")
            wait_idle(page, g)
            assert page.evaluate(CANVAS_PIXELS, 0)["hash"] == first["hash"], "angle 0 again gives the first image"
            assert not console_errors, console_errors

        @check("a-dropped-obj-renders-and-orbits")
        def _():
            g = generation(page)
            page.evaluate(DROP, ["tetra.obj", TETRA_OBJ])
            wait_idle(page, g)
            assert page.is_hidden("#error"), page.inner_text("#error")
            assert page.is_visible("#mesh-controls")
            first = page.evaluate(CANVAS_PIXELS, 0)
            assert (first["w"], first["h"]) == (512, 512), first  # a mesh's default size
            assert first["lit"] > 1000, first
            box = page.locator(".panel canvas").first.bounding_box()
            g = generation(page)
            page.mouse.move(box["x"] + 100, box["y"] + 100)
            page.mouse.down()
            page.mouse.move(box["x"] + 180, box["y"] + 130, steps=4)
            page.mouse.up()
            wait_idle(page, g)
            page.wait_for_function("document.body.dataset.state === 'idle'", timeout=60_000)
            moved = page.evaluate(CANVAS_PIXELS, 0)
            assert moved["lit"] > 1000 and moved["hash"] != first["hash"], (first, moved)
            # Animating a mesh turns its orbit (it re-rendered one frame forever, issue 33).
            azimuth = float(page.input_value("#azimuth"))
            g = generation(page)
            page.check("#animate")
            page.wait_for_function("g => Number(document.body.dataset.generation) >= g + 3", arg=g, timeout=60_000)
            page.uncheck("#animate")
            page.wait_for_function("document.body.dataset.state === 'idle'", timeout=60_000)
            assert float(page.input_value("#azimuth")) >= azimuth + 0.75, page.input_value("#azimuth")
            assert page.evaluate(CANVAS_PIXELS, 0)["hash"] != moved["hash"]
            assert not console_errors, console_errors

        @check("a-broken-obj-shows-the-librarys-error")
        def _():
            g = generation(page)
            page.evaluate(DROP, ["broken.obj", BROKEN_OBJ])
            wait_idle(page, g)
            assert page.is_visible("#error")
            with open(os.path.join(work, "broken.obj"), "w") as f:
                f.write(BROKEN_OBJ)
            expected = cli_error(cli, "broken.obj", work)
            assert expected.startswith("broken.obj: line 2"), expected
            assert page.inner_text("#error") == expected, (page.inner_text("#error"), expected)
            states = page.eval_on_selector_all(".panel", "ps => ps.map(p => p.dataset.state)")
            assert states == ["error"] * 3, states
            # Issue 33: a new request left the old error and "error" labels up while it
            # rendered. They go as it starts (read in the same task as the request).
            g = generation(page)
            hidden, labelled = page.evaluate("""() => {
              app.renderAll();
              return [document.getElementById('error').hidden,
                      document.querySelectorAll('.panel.error').length];
            }""")
            assert hidden and labelled == 0, (hidden, labelled)
            wait_idle(page, g)
            assert page.is_visible("#error"), "the same broken file fails again"

        @check("the-orbit-looks-down-from-above")
        def _():
            # Issue 33 item 1: a positive elevation showed meshes from underneath. A cube with
            # red top vertices and blue bottom ones shows red from above, blue from below.
            verts = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
            obj = "".join(f"v {x} {y} {z} {'1 0 0' if y else '0 0 1'}\n" for x, y, z in verts)
            # Faces, outward (counter-clockwise seen from outside); vertex k = 4x + 2y + z + 1.
            obj += "f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n"
            sums = """() => {
              const c = document.querySelector('.panel canvas.image');
              const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
              let r = 0, b = 0; for (let k = 0; k < d.length; k += 4) { r += d[k]; b += d[k + 2]; }
              return [r, b];
            }"""
            seen = {}
            for elevation in ["20", "-20"]:
                page.fill("#elevation", elevation)
                page.fill("#azimuth", "30")
                g = generation(page)
                page.evaluate(DROP, ["colours.obj", obj])
                wait_idle(page, g)
                assert page.is_hidden("#error"), page.inner_text("#error")
                seen[elevation] = page.evaluate(sums)
            (r_up, b_up), (r_down, b_down) = seen["20"], seen["-20"]
            # The sides shade from red to blue alike either way; the top or bottom face tips it
            # (about 1.3x and 1.2x here; upside down, both would go the other way).
            assert r_up > 1.1 * b_up and b_down > 1.1 * r_down, seen
            if a.screenshots:
                page.fill("#elevation", "20")
                g = generation(page)
                page.evaluate(DROP, ["colours.obj", obj])
                wait_idle(page, g)
                page.screenshot(path=os.path.join(a.screenshots, "web-orbit-from-above.png"))

        @check("a-new-file-clears-the-old-images-at-once")
        def _():
            # Issue 33 item 3: the old scene's images stayed up while a new file rendered.
            g = generation(page)
            page.evaluate(DROP, ["tetra.obj", TETRA_OBJ])
            wait_idle(page, g)
            assert page.evaluate(CANVAS_PIXELS, 0)["lit"] > 1000
            g = generation(page)
            left = page.evaluate("""([text]) => {
              app.loadFile('other.obj', new TextEncoder().encode(text));
              return [...document.querySelectorAll('.panel canvas.image')].map((c) =>
                c.getContext('2d').getImageData(0, 0, c.width, c.height).data.some((v) => v !== 0));
            }""", [TETRA_OBJ])
            assert left == [False] * 3, left
            wait_idle(page, g)

        @check("several-files-render-together")
        def _():
            # Issue 33: only the first dropped file was read, and there was no file picker.
            folder = red_obj_folder()
            for name, data in folder.items():
                with open(os.path.join(work, name), "wb") as f:
                    f.write(data)
            b64 = {n: base64.b64encode(d).decode() for n, d in folder.items()}
            # The JS API with the files beside the model equals the CLI reading the folder.
            for main, args, options in [
                ("red.obj", ["--shade", "headlight", "--width", "64", "--height", "56"],
                 {"format": "obj", "name": "red.obj", "shade": "headlight", "width": 64, "height": 56}),
                ("tri.gltf", ["--width", "48", "--height", "48"],
                 {"format": "gltf", "name": "tri.gltf", "width": 48, "height": 48}),
            ]:
                w, h, rgb = cli_png(cli, main, args, work)
                r = page.evaluate(API_RENDER_WITH_FILES, [main, b64, options])
                assert r["warnings"] == [], r["warnings"]
                rgba = base64.b64decode(r["rgba"])
                got = bytes(b for i, b in enumerate(rgba) if i % 4 != 3)
                assert (r["width"], r["height"]) == (w, h) and got == rgb, f"{main}: differs from the CLI's PNG"
            # Dropped together, in any order: the OBJ is the model, its MTL makes it red.
            g = generation(page)
            page.evaluate(DROP_MANY, [["red.mtl", b64["red.mtl"]], ["red.obj", b64["red.obj"]]])
            wait_idle(page, g)
            assert page.is_hidden("#error"), page.inner_text("#error")
            assert page.is_hidden("#warnings"), page.inner_text("#warnings")
            assert "red.obj (+ 1 beside it)" in page.inner_text("#file-name")
            r, gr, b = page.evaluate(CANVAS_MAX, 0)
            assert r > 100 and gr == 0 and b == 0, (r, gr, b)
            # Alone, the same OBJ is white, with the loader's warning on the page.
            g = generation(page)
            page.evaluate(DROP_MANY, [["red.obj", b64["red.obj"]]])
            wait_idle(page, g)
            assert "material library 'red.mtl' not loaded" in page.inner_text("#warnings")
            assert page.evaluate(CANVAS_MAX, 0)[1] > 100
            # The file picker takes several files: a .gltf and its .bin.
            g = generation(page)
            page.set_input_files("#file-input", [os.path.join(work, "tri.bin"), os.path.join(work, "tri.gltf")])
            wait_idle(page, g)
            assert page.is_hidden("#error"), page.inner_text("#error")
            assert "tri.gltf (+ 1 beside it)" in page.inner_text("#file-name")
            assert page.evaluate(CANVAS_PIXELS, 0)["lit"] > 1000
            # Files with no model among them say so.
            page.evaluate(DROP_MANY, [["red.mtl", b64["red.mtl"]]])
            page.wait_for_function("!document.getElementById('error').hidden", timeout=10_000)
            assert page.inner_text("#error").startswith("no scene or mesh among the files given (red.mtl)")
            if a.screenshots:
                g = generation(page)
                page.evaluate(DROP_MANY, [["red.mtl", b64["red.mtl"]], ["red.obj", b64["red.obj"]]])
                wait_idle(page, g)
                page.screenshot(path=os.path.join(a.screenshots, "web-several-files.png"))
            assert not console_errors, console_errors

        @check("error-maps-with-a-colour-scale")
        def _():
            # Issue 33: error maps, on one scale with its legend, against analytic.
            g = generation(page)
            page.click("#back-to-builtin")
            wait_idle(page, g)
            page.fill("#width", "64")
            page.fill("#height", "64")
            g = generation(page)
            page.evaluate("() => { document.getElementById('width').dispatchEvent(new Event('change')); }")
            wait_idle(page, g)
            g = generation(page)
            page.check("#error-maps")
            wait_idle(page, g)
            assert page.is_visible("#error-legend") and page.is_visible(".panel .error-map")
            stats = page.eval_on_selector_all(".panel", "ps => ps.map(p => [p.querySelector('select.method').value, Number(p.dataset.rmse), Number(p.dataset.maxError)])")
            by = {m: (rmse, mx) for m, rmse, mx in stats}
            assert set(by) == {"line", "point", "regular"}, stats
            assert by["regular"][0] > by["line"][0] > 0, stats
            # The same numbers as the CLI's compare (f32 images in the page: to 1e-6).
            out = os.path.join(work, "cmp")
            subprocess.run([cli, "compare", "builtin:starburst", "--methods", "line,regular", "--width", "64",
                            "--height", "64", "-o", out], check=True, cwd=work, capture_output=True)
            import json
            with open(os.path.join(out, "metrics.json")) as f:
                cli_metrics = {m["method"]: m for m in json.load(f)["methods"]}
            for m in ["line", "regular"]:
                assert abs(by[m][0] - cli_metrics[m]["rmse"]) < 1e-6, (m, by[m], cli_metrics[m])
                assert abs(by[m][1] - cli_metrics[m]["max_abs"]) < 1e-6, (m, by[m], cli_metrics[m])
            # One scale: its top is the largest error of any panel, and the legend says it.
            top = float(page.evaluate("document.body.dataset.errorScale"))
            assert top == max(mx for _, mx in by.values()), (top, by)
            assert float(page.inner_text("#error-scale-max")) == float(f"{top:.3g}")
            # A fixed top, as the CLI's --error-scale: the legend and the maps follow at once.
            page.fill("#error-top", "0.25")
            page.dispatch_event("#error-top", "change")
            assert page.evaluate("document.body.dataset.errorScale") == "0.25"
            assert page.inner_text("#error-scale-max") == "0.250"
            page.fill("#error-top", "")
            page.dispatch_event("#error-top", "change")
            assert float(page.evaluate("document.body.dataset.errorScale")) == top
            # The exact method against itself is exactly 0, its map the scale's bottom colour.
            page.select_option(".panel:nth-child(2) select.method", "analytic")
            page.wait_for_function("document.querySelectorAll('.panel')[1].dataset.rmse === '0'", timeout=60_000)
            bottom = page.evaluate("""() => {
              const c = document.querySelectorAll('.panel canvas.error-map')[1];
              const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
              const s = new Set(); for (let k = 0; k < d.length; k += 4) s.add(`${d[k]},${d[k+1]},${d[k+2]}`);
              return [...s];
            }""")
            assert bottom == ["0,0,4"], bottom
            if a.screenshots:
                page.select_option(".panel:nth-child(2) select.method", "point")
                page.wait_for_function("document.querySelectorAll('.panel')[1].dataset.state === 'done'", timeout=60_000)
                page.wait_for_timeout(100)
                page.screenshot(path=os.path.join(a.screenshots, "web-error-maps.png"))
            page.select_option(".panel:nth-child(2) select.method", "point")
            g = generation(page)
            page.uncheck("#error-maps")
            wait_idle(page, g)
            assert page.is_hidden("#error-legend") and page.is_hidden(".panel .error-map")
            page.fill("#width", "")
            page.fill("#height", "")
            g = generation(page)
            page.evaluate("() => { document.getElementById('width').dispatchEvent(new Event('change')); }")
            wait_idle(page, g)
            assert not console_errors, console_errors

        if a.tarball:
            @check("the-npm-package-loads-from-a-plain-page")
            def _():
                # Issue 34: the tarball `npm pack` makes, unpacked where npm puts it, imported
                # by name through an import map (no bundler), renders as the CLI does.
                import tarfile
                site = tempfile.mkdtemp(prefix="linesample-npm-")
                with tarfile.open(a.tarball) as t:
                    names = t.getnames()
                    # Our own tarball; the safe "data" filter where this Python has it.
                    t.extractall(site, **({"filter": "data"} if hasattr(tarfile, "data_filter") else {}))
                assert {"package/package.json", "package/linesample.js", "package/linesample.d.ts",
                        "package/linesample_glue.js", "package/linesample.wasm"} <= set(names), names
                assert not any(n.endswith(("index.html", "app.js", "worker.js")) for n in names), names
                os.makedirs(os.path.join(site, "node_modules"))
                os.rename(os.path.join(site, "package"), os.path.join(site, "node_modules", "linesample"))
                with open(os.path.join(site, "index.html"), "w") as f:
                    f.write("""<!doctype html><meta charset="utf-8"><title>npm</title>
<script type="importmap">{"imports": {"linesample": "./node_modules/linesample/linesample.js"}}</script>
<script type="module">
  import init, { render } from 'linesample';
  await init();
  const r = render('builtin:comb', { method: 'regular' });
  let s = ''; for (const b of r.rgba) s += String.fromCharCode(b);
  window.result = { width: r.width, height: r.height, rgba: btoa(s) };
</script>""")
                npm_server = serve(site)
                try:
                    other = browser.new_page()
                    other.goto(f"http://127.0.0.1:{npm_server.server_address[1]}/")
                    other.wait_for_function("window.result !== undefined", timeout=60_000)
                    r = other.evaluate("window.result")
                    other.close()
                finally:
                    npm_server.shutdown()
                w, h, rgb = cli_png(cli, "builtin:comb", ["--method", "regular"], work)
                rgba = base64.b64decode(r["rgba"])
                got = bytes(b for i, b in enumerate(rgba) if i % 4 != 3)
                assert (r["width"], r["height"]) == (w, h) and got == rgb, "differs from the CLI's PNG"

        if a.screenshots:
            @check("screenshots")
            def _():
                # A mesh at a size that fits three panels across, orbited a little (the
                # mesh controls show once a mesh is loaded).
                g = generation(page)
                page.evaluate(DROP, ["tetra.obj", TETRA_OBJ])
                wait_idle(page, g)
                page.fill("#width", "320")
                page.fill("#height", "320")
                page.fill("#azimuth", "35")
                page.fill("#elevation", "25")
                g = generation(page)
                page.evaluate(DROP, ["tetra.obj", TETRA_OBJ])
                wait_idle(page, g)
                page.hover(".panel:nth-child(1) canvas", position={"x": 100, "y": 180})
                page.screenshot(path=os.path.join(a.screenshots, "web-mesh.png"))
                page.fill("#width", "")
                page.fill("#height", "")
                g = generation(page)
                page.click("#back-to-builtin")
                wait_idle(page, g)
                # The magnifier over the regular render's centre, where its aliasing is.
                page.hover(".panel:nth-child(3) canvas", position={"x": 138, "y": 112})
                page.screenshot(path=os.path.join(a.screenshots, "web-starburst.png"))
                g = generation(page)
                page.select_option("#scene", "comb")
                wait_idle(page, g)
                page.hover(".panel:nth-child(2) canvas", position={"x": 150, "y": 40})
                page.screenshot(path=os.path.join(a.screenshots, "web-comb.png"))

        browser.close()
    server.shutdown()
    print(f"web: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
