"""Benchmarks of the Python package (figures in docs/benchmarks.md).

1. GIL release: two Python threads each rendering a scene (one worker thread each, so that
   the two renders would share one core if the GIL were held) against the same two renders
   one after the other. Ratio > 1: the threads rendered in parallel.
2. Call overhead: `linesample.render(scene)` timed from Python against the Rust library's
   own time for the same render (`linesample::render`, timed inside Rust, in the same
   process), on a 1024² scene; and `Frame.render` against that.

Every figure is a median over rounds, measured in this one run; only ratios are meant to be
compared. Usage: python python/bench/gil.py [--rounds N] [--size S]
"""

from __future__ import annotations

import argparse
import os
import statistics
import threading
import time

import linesample as ls
from linesample import _native


def timed(f):
    """Seconds `f()` takes; its result is freed after the clock stops (as the Rust timing
    frees its image after its clock stops)."""
    t = time.perf_counter()
    result = f()
    elapsed = time.perf_counter() - t
    del result
    return elapsed


def gil(rounds, size):
    scenes = [ls.builtin("starburst", size, size), ls.builtin("comb", size, size)]
    frames = [ls.prepare(s) for s in scenes]

    def one(k):
        frames[k].render("analytic", threads=1)

    def sequential():
        one(0)
        one(1)

    def parallel():
        ts = [threading.Thread(target=one, args=(k,)) for k in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    one(0)  # warm up
    seq, par = [], []
    for _ in range(rounds):
        seq.append(timed(sequential))
        par.append(timed(parallel))
    s, p = statistics.median(seq), statistics.median(par)
    print(f"GIL: two analytic renders of {size}², one worker thread each: "
          f"sequential {s * 1e3:.0f} ms, two Python threads {p * 1e3:.0f} ms, "
          f"ratio {s / p:.2f}×")


def overhead(rounds, size):
    scene = ls.builtin("starburst", size, size)
    frame = ls.prepare(scene)
    ls.render(scene)  # warm up
    rust, rust_frame, py_render, py_frame = [], [], [], []
    for k in range(rounds):
        # Rotate the order each round, so that no variant always runs first or last.
        steps = [
            lambda: rust.append(_native.rust_render_seconds(scene, "line")),
            lambda: rust_frame.append(_native.rust_render_seconds(scene, "line", True)),
            lambda: py_render.append(timed(lambda: ls.render(scene))),
            lambda: py_frame.append(timed(lambda: frame.render())),
        ]
        for step in steps[k % 4:] + steps[:k % 4]:
            step()
    for name, f in [("median", statistics.median), ("min", min)]:
        r, rf, a, b = f(rust), f(rust_frame), f(py_render), f(py_frame)
        print(f"Call overhead ({name} of {rounds}), line on starburst {size}²: "
              f"linesample.render {a * 1e3:.2f} ms against Rust linesample::render "
              f"{r * 1e3:.2f} ms ({(a - r) * 1e3:+.2f} ms, {a / r:.3f}×); Frame.render "
              f"{b * 1e3:.2f} ms against Rust render_frame {rf * 1e3:.2f} ms "
              f"({(b - rf) * 1e3:+.2f} ms, {b / rf:.3f}×)")


def python_runs_meanwhile(size):
    """Iterations per second of a pure-Python loop in a second thread, alone and while the
    main thread renders (one worker thread): were the GIL held through the render, the loop
    would stop for its whole length."""
    frame = ls.prepare(ls.builtin("starburst", size, size))
    stop = threading.Event()
    count = [0]

    def loop():
        while not stop.is_set():
            count[0] += 1

    def rate(during):
        count[0] = 0
        stop.clear()
        t = threading.Thread(target=loop)
        start = time.perf_counter()
        t.start()
        during()
        stop.set()
        t.join()
        return count[0] / (time.perf_counter() - start)

    def render():
        frame.render("analytic", threads=1)

    render_s = timed(render)
    alone = rate(lambda: time.sleep(render_s))
    meanwhile = rate(render)
    print(f"A Python thread while an analytic {size}² render ({render_s * 1e3:.0f} ms, one "
          f"worker) runs: {meanwhile / alone:.2f} of its speed alone")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--gil-size", type=int, default=192)
    a = ap.parse_args()
    print(f"linesample {ls.__version__}, {os.cpu_count()} CPUs")
    gil(a.rounds, a.gil_size)
    python_runs_meanwhile(a.gil_size)
    overhead(a.rounds, a.size)


if __name__ == "__main__":
    main()
