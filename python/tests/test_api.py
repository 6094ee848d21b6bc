"""Metrics, the edge study, animations, prepared frames, threads and Ctrl-C."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import linesample as ls


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


# ---- metrics


def test_metrics_match_numpy():
    """RMSE, mean and max absolute error recomputed with numpy in float64 (the library sums
    in f64 too; a different summation order: relative 1e-12), PSNR from that RMSE."""
    scene = ls.builtin("starburst", 40, 32)
    test, ref = ls.render(scene, "line"), ls.render(scene, "analytic")
    d = test.astype(np.float64) - ref.astype(np.float64)
    rmse = np.sqrt(np.mean(d * d))
    assert ls.metrics.rmse(test, ref) == pytest.approx(rmse, rel=1e-12)
    assert ls.metrics.psnr(test, ref) == pytest.approx(-20 * np.log10(rmse), rel=1e-12)
    assert ls.metrics.mean_abs(test, ref) == pytest.approx(np.abs(d).mean(), rel=1e-12)
    assert ls.metrics.max_abs(test, ref) == np.abs(d).max()
    m = ls.metrics.abs_error_map(test, ref)
    assert m.shape == (32, 40) and np.array_equal(m, np.abs(d).max(axis=2))
    assert 0 < ls.metrics.flip(test, ref) < 1
    assert ls.metrics.flip_map(test, ref).shape == (32, 40)
    assert ls.metrics.flip_map(test, ref).mean() == pytest.approx(ls.metrics.flip(test, ref),
                                                                  rel=1e-9)
    s = ls.metrics.ssim(test, ref)
    assert 0 < s < 1
    assert ls.metrics.ssim_map(test, ref).shape == (22, 30)


def test_identical_images():
    a = ls.render(ls.builtin("checker", 16, 16))
    assert ls.metrics.rmse(a, a) == 0
    assert ls.metrics.psnr(a, a) == np.inf
    assert ls.metrics.ssim(a, a) == pytest.approx(1.0, abs=1e-12)
    assert ls.metrics.flip(a, a) == 0


def test_heatmaps():
    values = np.array([[0.0, 0.5], [1.0, 2.0]])
    h = ls.metrics.heatmap(values, colormap="heat")
    assert h.shape == (2, 2, 3) and h.dtype == np.float32
    assert np.array_equal(h[0, 0], [0, 0, 0])  # 0 → black
    assert np.array_equal(h[1, 1], [1, 1, 1])  # the largest value (default scale) → white
    v = ls.metrics.heatmap(values, scale=1.0)
    assert np.array_equal(v[1, 0], v[1, 1])  # both clamp to the top of viridis
    with pytest.raises(ls.ArgumentError, match="colormap"):
        ls.metrics.heatmap(values, colormap="jet")


# ---- the edge study


def test_the_edge_study_is_the_edge_scene_rendered():
    """Each value is pixel (1, 1) of the 3×3 edge scene whose centre lies at the distance:
    the built-in `edge` with offset −d, rendered by the method (exactly, red channel)."""
    study = ls.edge_study(angles=[0, 30], distances=[-0.3, 0.0, 0.45])
    assert study.line.shape == study.reference.shape == (2, 3)
    for a, angle in enumerate([0, 30]):
        for k, d in enumerate([-0.3, 0.0, 0.45]):
            scene = ls.builtin("edge", 3, 3, angle=angle, offset=-d)
            assert study.line[a, k] == ls.render(scene, "line")[1, 1, 0]
            assert study.reference[a, k] == ls.render(scene, "analytic")[1, 1, 0]
    # Far on the lit side the pixel is white, far in the dark black, by both methods.
    far = ls.edge_study(angles=[10], distances=[-2, 2])
    assert far.line.tolist() == [[0.0, 1.0]] and far.reference.tolist() == [[0.0, 1.0]]
    assert np.array_equal(study.error, study.line - study.reference)


def test_the_edge_study_s_default_distances_cross_the_filter():
    study = ls.edge_study(angles=[0], step=0.25)
    assert study.distances[0] == -1.25 and study.distances[-1] == 1.25


# ---- animations


def test_animation_frames_equal_the_cli_s(tmp_path, run_cli):
    out = tmp_path / "frames"
    run_cli("animate", "builtin:comb-slide", "--frames", 3, "--width", 24, "--height", 16,
            "--format", "exr", "-o", out, "--quiet")
    anim = ls.Animation.load("builtin:comb-slide", frames=3, width=24, height=16)
    assert len(anim) == anim.frames == 3
    for i in range(3):
        expected = ls.read_exr(out / f"frame-{i:04d}.exr")
        assert np.array_equal(bits(ls.render(anim.frame(i))), bits(expected))
    assert anim.frame(-1) == anim.frame(2)
    assert anim.frame(0) != anim.frame(1)


# ---- prepared frames


def test_a_frame_renders_every_method_as_render_does():
    scene = ls.builtin("random", 32, 24, count=30)
    frame = ls.prepare(scene, "gaussian", sigma=0.45)
    assert (frame.width, frame.height) == (32, 24)
    assert frame.scene == scene
    for m in ["line", "line:corrected", "regular", "point", "analytic"]:
        assert np.array_equal(bits(frame.render(m)), bits(ls.render(scene, m, sigma=0.45)))


# ---- threads


def test_two_threads_render_as_one_after_the_other():
    """Python threads rendering at once (the GIL released) give the images rendered one
    after the other (speed: python/bench/gil.py)."""
    scenes = [ls.builtin("starburst", 96, 96), ls.builtin("comb", 96, 96)]
    sequential = [ls.render(s, "analytic") for s in scenes]
    results = [None, None]

    def work(k):
        results[k] = ls.render(scenes[k], "analytic", threads=1)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(results, sequential):
        assert np.array_equal(bits(a), bits(b))


def test_more_threads_than_cores_render_the_same_image():
    """threads=4096 took 20 s (issue 33): no more threads than cores are started, and the
    image is the one of any count."""
    scene = ls.builtin("starburst", 48, 40)
    one = ls.render(scene, "line", threads=1)
    many = ls.render(scene, "line", threads=4096)
    assert np.array_equal(bits(one), bits(many))


# ---- Ctrl-C


CANCEL = textwrap.dedent("""
    import os, signal, subprocess, time
    import linesample as ls
    # Python raises KeyboardInterrupt only if SIGINT was not ignored when it started; a
    # process started in the background by a non-interactive shell (`cmd &`, as CI runners
    # may start the tests) inherits SIGINT ignored. The test is of the render, not of that.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    scene = ls.builtin("starburst", 4096, 4096)
    frame = ls.prepare(scene)
    t0 = time.perf_counter()
    ls.render(ls.builtin("starburst", 256, 256), "analytic")
    small = time.perf_counter() - t0  # 1/256 of the big render's pixels
    # SIGINT from another process, as a terminal's Ctrl-C comes.
    subprocess.Popen(["sh", "-c", f"sleep 0.3; kill -INT {os.getpid()}"])
    t0 = time.perf_counter()
    try:
        frame.render("analytic")
        print("finished")
    except KeyboardInterrupt:
        print("interrupted", time.perf_counter() - t0, small * 256)
    # the package still renders after a cancelled render
    print("after", ls.render(ls.builtin("edge", 8, 8)).shape)
""")


def test_ctrl_c_stops_a_long_render():
    """SIGINT 0.3 s into an analytic 4096² render raises KeyboardInterrupt; the time until
    then must be well below the whole render's, estimated from a 256² render (×256). The
    bound, a quarter of that estimate, is generous: the check is that the render stops,
    not how fast."""
    r = subprocess.run([sys.executable, "-c", CANCEL], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.split("\n")
    words = lines[0].split()
    assert words[0] == "interrupted", r.stdout
    elapsed, whole = float(words[1]), float(words[2])
    assert elapsed < whole / 4, (elapsed, whole)
    assert lines[1] == "after (8, 8, 3)"
