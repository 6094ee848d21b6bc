#!/usr/bin/env python3
"""The error a piece cap (`--max-pieces K`) adds, for docs/benchmarks.md ("A cap on the
pieces a sample keeps"): each cell is the RMSE of the capped render against the same method
uncapped on the pixel engine, and in brackets against `analytic`.

    target/python-venv/bin/python scripts/piece-cap.py [METHODS] > table.md

Run from the repository root after `cargo build --release -p linesample-cli` and
`python3 scripts/real-meshes.py out/real-meshes` (the torus); it needs the Python package
(`linesample.read_exr`) and numpy, as `scripts/test-python.sh` installs them.
"""
import os, subprocess, sys, tempfile, time
import numpy as np
import linesample as ls
B = 'target/release/linesample'
TMP = tempfile.mkdtemp()
SCENES = {
  'deep 1 000': ['builtin:deep', '--count', '1000'],
  'deep 4 000': ['builtin:deep', '--count', '4000'],
  'Fig. 5 (starburst)': ['builtin:starburst', '--width', '256', '--height', '256'],
  'Fig. 6 (comb)': ['builtin:comb'],
  'random 10⁴, 512²': ['builtin:random', '--count', '10000', '--width', '512', '--height', '512'],
  'torus (headlight, 256²)': ['out/real-meshes/torus.obj', '--shade', 'headlight', '--width', '256', '--height', '256'],
}
METHODS = sys.argv[1].split(',') if len(sys.argv) > 1 else ['line', 'line:corrected', 'analytic']
CAPS = [2, 3, 4, 8, 16]
def render(args, method, extra, out):
    t = time.perf_counter()
    subprocess.run([B, 'render', *args, '--method', method, '--threads', '2', '-o', out, '--quiet', *extra], check=True)
    return time.perf_counter() - t, ls.read_exr(out).astype(np.float64)
rmse = lambda a, b: float(np.sqrt(np.mean((a - b) ** 2)))
print('| scene | method | uncapped vs analytic | ' + ' | '.join(f'K = {k}' for k in CAPS) + ' |')
print('|---|---|---:|' + '---:|' * len(CAPS))
for name, args in SCENES.items():
    _, ref = render(args, 'analytic', [], os.path.join(TMP, 'ref.exr'))
    for m in METHODS:
        t0, full = render(args, m, ['--engine', 'pixel'], os.path.join(TMP, 'full.exr'))
        cells = []
        for k in CAPS:
            t, img = render(args, m, ['--max-pieces', str(k)], os.path.join(TMP, 'k.exr'))
            cells.append(f'{rmse(img, full):.2g} ({rmse(img, ref):.2g})')
        print(f'| {name} | `{m}` | {rmse(full, ref):.2g} | ' + ' | '.join(cells) + ' |', flush=True)
