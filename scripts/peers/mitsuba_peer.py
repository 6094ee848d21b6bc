#!/usr/bin/env python3
"""Mitsuba 3 beside linesample: time at equal RMSE against `analytic`, box filter.

    scripts/peers/mitsuba_peer.py [--linesample BIN] [--scenes fig5,fig6,dense]
                             [--spp 1,4,16,64,256] [--methods line,regular,point:16,point:64]
                             [--threads 1] [--out out/peers] [--clock wall|cpu]

Needs `pip install mitsuba numpy` (Mitsuba 3 from the package index; its `scalar_rgb`
variant: `llvm_ad_rgb` aborts inside this machine's LLVM 15).

Scenes (`--scenes`, each a built-in scene of `linesample scene`, in pixel space):
- fig5: `starburst` at 256x256 (the paper's Fig. 5); fig6: `comb` at 128x112 (Fig. 6);
  dense: `random --count 20000` at 1024x1024 (the frontier's scenes, docs/results.md);
- deep1000, deep4000, deep20000: `deep --count 1000 / 4000 / 20000` at 256x256: large
  sloped triangles with depths 1-100 per vertex, interpenetrating, most of them hidden.

For each scene:
- the reference is `linesample render --method analytic --filter box` (EXR, linear);
- each linesample method is rendered with `--filter box` as a whole CLI process (parsing
  and setup included), one warm-up, then the median of `--runs`;
- Mitsuba renders the same triangles as a flat-colour image: one mesh whose vertex colours
  are the triangle colours (`mesh_attribute` reflectance of a diffuse BSDF), seen through an
  orthographic camera that maps pixel space onto the film (x right, y down, looking along
  +z so that smaller depths are nearer, as in linesample; the vertices keep their own
  depths, so sloped and interpenetrating triangles are resolved per ray as linesample
  resolves them per point: on the deep scenes Mitsuba's RMSE at 16 spp is within 2 % of
  `point:16`'s, and falls about 2.7x per 4x the samples), the `albedo` AOV of the `aov`
  integrator (emitters with mesh-attribute radiance crash `scalar_rgb` here), the box
  reconstruction filter and the stratified sampler at each `--spp`. Timed: `mi.render` only
  (the scene is built once per scene), median of `--runs` after a warm-up.
- RMSE is over every pixel and channel of the linear image.
- A method linesample refuses (`line:hybrid` and `line:corrected` need the gaussian filter,
  and this comparison is under the box filter) is listed as not run, with linesample's
  message, and the others go on.

"Time at equal RMSE" is Mitsuba's time interpolated (log–log, between the two sample
counts that bracket it) at each linesample method's RMSE: what Mitsuba needs to be as good.
Prints a Markdown table and writes it to OUT/peers.md with OUT/peers.csv.
"""

import argparse
import csv
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

SCENES = {
    # name: (built-in, options): the frontier's scenes (docs/results.md).
    "fig5": ("starburst", ["--width", "256", "--height", "256"]),
    "fig6": ("comb", ["--width", "128", "--height", "112"]),
    "dense": ("random", ["--count", "20000", "--width", "1024", "--height", "1024"]),
    # Deep scenes: ~120 sloped, interpenetrating layers (depths 1-100 per vertex).
    "deep1000": ("deep", ["--count", "1000", "--width", "256", "--height", "256"]),
    "deep4000": ("deep", ["--count", "4000", "--width", "256", "--height", "256"]),
    "deep20000": ("deep", ["--count", "20000", "--width", "256", "--height", "256"]),
}


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def read_exr(mi, path, threads):
    """An EXR image as linear RGB. Mitsuba's EXR reader waits on its thread pool, which
    deadlocks at one thread: reads run with two, renders with `threads`."""
    import drjit as dr
    dr.set_thread_count(max(2, threads))
    img = np.array(mi.Bitmap(path), dtype=np.float64)[..., :3]
    dr.set_thread_count(threads)
    return img


def rmse(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


def cpu_seconds():
    """CPU time of this process and its finished children (user + system): with one
    thread per renderer it equals the wall time of a quiet machine, and it barely moves
    when other work shares the cores, which wall time does not."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


CLOCKS = {"wall": time.perf_counter, "cpu": cpu_seconds}


def median_time(f, runs, clock="wall"):
    now = CLOCKS[clock]
    f()  # warm-up
    times = []
    for _ in range(runs):
        t0 = now()
        f()
        times.append(now() - t0)
    return statistics.median(times)


def mitsuba_scene(mi, desc, spp):
    """The scene of `desc` (linesample JSON, pixel space) for Mitsuba at `spp` samples."""
    w, h = desc["width"], desc["height"]
    tris = desc["triangles"]
    n = len(tris)
    pos = np.array([t["v"] for t in tris], dtype=np.float64).reshape(-1, 3)
    cols = np.array(
        [t.get("colors") or [t.get("color", [1.0, 1.0, 1.0])] * 3 for t in tris],
        dtype=np.float64,
    ).reshape(-1, 3)
    bg = desc.get("background", [0.0, 0.0, 0.0])
    if any(bg):
        # The background as a far quad in its colour (the albedo AOV is 0 where nothing is hit).
        far = pos[:, 2].max() + 1.0
        m = 4.0 * max(w, h)
        quad = [[-m, -m, far], [w + m, -m, far], [w + m, h + m, far],
                [-m, -m, far], [w + m, h + m, far], [-m, h + m, far]]
        pos = np.vstack([pos, quad])
        cols = np.vstack([cols, [bg] * 6])
        n += 2
    # Depth range: the camera sits in front of the nearest triangle, looking along +z.
    z0, z1 = pos[:, 2].min(), pos[:, 2].max()
    props = mi.Properties()
    props["bsdf"] = mi.load_dict({
        "type": "diffuse",
        "reflectance": {"type": "mesh_attribute", "name": "vertex_color"},
    })
    mesh = mi.Mesh("triangles", 3 * n, n, props=props,
                   has_vertex_normals=False, has_vertex_texcoords=False)
    mesh.add_attribute("vertex_color", 3, cols.reshape(-1).astype(np.float32))
    params = mi.traverse(mesh)
    params["vertex_positions"] = pos.reshape(-1).astype(np.float32)
    params["faces"] = np.arange(3 * n, dtype=np.uint32)
    params.update()
    back = 1.0 + (z1 - z0)
    to_world = mi.ScalarTransform4f().look_at(
        origin=[w / 2, h / 2, z0 - 1.0], target=[w / 2, h / 2, z0], up=[0, -1, 0]
    ) @ mi.ScalarTransform4f().scale([w / 2, w / 2, 1.0])
    return mi.load_dict({
        "type": "scene",
        "integrator": {"type": "aov", "aovs": "albedo:albedo"},
        "sensor": {
            "type": "orthographic",
            "to_world": to_world,
            "near_clip": 0.5,
            "far_clip": back + 1.0,
            "film": {"type": "hdrfilm", "width": w, "height": h,
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"},
            "sampler": {"type": "stratified", "sample_count": spp},
        },
        "mesh": mesh,
    })


def time_at(curve, target):
    """Mitsuba's time at RMSE `target`, log–log between the bracketing points of `curve`
    ((spp, time, rmse) by increasing spp), as text: "> T" when even the most samples
    measured do not reach it, "< T" when one sample beats it."""
    for (_, t0, e0), (_, t1, e1) in zip(curve, curve[1:]):
        if e1 <= target <= e0 and e0 > e1 > 0:
            s = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return f"{math.exp(math.log(t0) + s * (math.log(t1) - math.log(t0))):.3f}"
    if target < curve[-1][2]:
        return f"> {curve[-1][1]:.3f}"
    return f"< {curve[0][1]:.3f}"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--linesample", default="target/release/linesample")
    p.add_argument("--scenes", default="fig5,fig6,dense")
    p.add_argument("--spp", default="1,4,16,64,256")
    p.add_argument("--methods", default="line,regular,point:16,point:64")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--out", default="out/peers")
    p.add_argument("--clock", choices=sorted(CLOCKS), default="wall",
                   help="wall time, or CPU seconds (robust on a shared machine; one thread)")
    a = p.parse_args()

    import drjit as dr
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    dr.set_thread_count(a.threads)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for name in a.scenes.split(","):
        builtin, opts = SCENES[name]
        scene_json = os.path.join(a.out, f"{name}.json")
        with open(scene_json, "w") as f:
            subprocess.run([a.linesample, "scene", builtin, *opts], check=True, stdout=f)
        import json
        with open(scene_json) as f:
            desc = json.load(f)
        ref_path = os.path.join(a.out, f"{name}-analytic.exr")
        common = ["--filter", "box", "--threads", str(a.threads), "-q"]
        run([a.linesample, "render", scene_json, "--method", "analytic", *common, "-o", ref_path])
        ref = read_exr(mi, ref_path, a.threads)
        curve = []
        for spp in [int(s) for s in a.spp.split(",")]:
            scene = mitsuba_scene(mi, desc, spp)
            img = None

            def render():
                nonlocal img
                img = np.array(mi.render(scene, spp=spp), dtype=np.float64)[..., :3]

            t = median_time(render, a.runs, a.clock)
            curve.append((spp, t, rmse(img, ref)))
            rows.append((name, f"mitsuba:{spp}spp", t, curve[-1][2], ""))
            print(f"{name} mitsuba {spp} spp: {t:.3f} s, RMSE {curve[-1][2]:.5f}", file=sys.stderr)
        for m in a.methods.split(","):
            out = os.path.join(a.out, f"{name}-{m.replace(':', '_')}.exr")
            cmd = [a.linesample, "render", scene_json, "--method", m, *common, "-o", out]
            try:
                t = median_time(lambda: run(cmd), a.runs, a.clock)
            except subprocess.CalledProcessError as err:
                why = (err.stderr or b"").decode(errors="replace").strip().splitlines()
                why = why[-1] if why else f"exit status {err.returncode}"
                rows.append((name, m, None, None, f"not run: {why}"))
                print(f"{name} {m}: not run: {why}", file=sys.stderr)
                continue
            e = rmse(read_exr(mi, out, a.threads), ref)
            tm = time_at(curve, e)
            rows.append((name, m, t, e, tm))
            print(f"{name} {m}: {t:.3f} s, RMSE {e:.5f}, mitsuba at equal RMSE {tm}",
                  file=sys.stderr)
    with open(os.path.join(a.out, "peers.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scene", "method", "seconds", "rmse", "mitsuba_seconds_at_equal_rmse"])
        w.writerows(rows)
    lines = [
        f"# {a.threads} thread(s), box filter, RMSE against linesample analytic; "
        f"median of {a.runs} after a warm-up, {a.clock} seconds",
        "| scene | renderer / method | time (s) | RMSE | Mitsuba's time at this RMSE (s) | ratio |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for scene, m, t, e, tm in rows:
        if t is None:
            lines.append(f"| {scene} | {m} | | | {tm.replace('|', '/')} | |")
            continue
        ratio = f"{float(tm.lstrip('<> ')) / t:.1f}×" if tm else ""
        if tm and tm[0] in "<>":
            ratio = tm[0] + " " + ratio
        lines.append(f"| {scene} | {m} | {t:.3f} | {e:.5f} | {tm} | {ratio} |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "peers.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
