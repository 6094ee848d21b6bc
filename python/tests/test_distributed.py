"""linesample.distributed on a LocalCluster of two worker processes: frames equal the local
renders bit for bit, files are resumable, a killed worker loses and duplicates no frame,
and the animation reaches each worker once (scattered), not once per task."""

from __future__ import annotations

import os
import threading
import time

import numpy as np
import pytest

import linesample as ls

distributed = pytest.importorskip("distributed")
import dask  # noqa: E402

import linesample.distributed as lsd  # noqa: E402


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


@pytest.fixture(scope="module")
def client():
    # The scheduler's Active Memory Manager (on by default, every 2 s) drops the replicas of
    # a key that no task waiting on a worker needs (its ReduceReplicas policy), so whether a
    # worker still holds the broadcast scene when its tiles start would be a race with that
    # timer: seen twice in fresh-clone CI runs, as one holder of two and as a transfer. The
    # tests check what render_tiles sends, so the cluster runs without it.
    with dask.config.set({"distributed.scheduler.active-memory-manager.start": False}):
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
    c = distributed.Client(cluster)
    # Both workers must be up before a test counts them.
    c.wait_for_workers(2)
    yield c
    c.close()
    cluster.close()


ANIM = ls.Animation.load("builtin:starburst-rotate", frames=6, width=32, height=24)


def test_an_animation_pickles_exactly():
    import pickle

    again = pickle.loads(pickle.dumps(ANIM))
    assert again == ANIM
    for i in range(ANIM.frames):
        assert again.frame(i) == ANIM.frame(i)


def test_frames_equal_local_renders(client):
    opts = {"method": "point:4:random", "seed": 3}
    images = lsd.render_frames(ANIM, client=client, **opts)
    assert len(images) == ANIM.frames
    for i, im in enumerate(images):
        assert np.array_equal(bits(im), bits(ls.render(ANIM.frame(i), **opts)))
    some = lsd.render_frames(ANIM, frames=[4, 1], client=client, method="analytic")
    assert np.array_equal(bits(some[0]), bits(ls.render(ANIM.frame(4), "analytic")))
    assert np.array_equal(bits(some[1]), bits(ls.render(ANIM.frame(1), "analytic")))


def test_bad_options_are_refused_before_anything_is_sent(client):
    with pytest.raises(ls.MethodError) as e:
        lsd.render_frames(ANIM, client=client, method="bogus")
    assert str(e.value).startswith("method: unknown method 'bogus'")


def test_the_animation_is_sent_once_per_worker(client, monkeypatch):
    scattered = []
    real = client.scatter

    def spy(data, **kw):
        futures = real(data, **kw)
        scattered.append((data, kw, futures))  # (keeps the futures alive for the check)
        return futures

    monkeypatch.setattr(client, "scatter", spy)
    with distributed.get_task_stream(client) as ts:
        lsd.render_frames(ANIM, client=client)
    # One scatter of the animation, to every worker.
    assert len(scattered) == 1
    data, kw, futures = scattered[0]
    assert data == [ANIM] and kw.get("broadcast") is True
    workers = set(client.scheduler_info()["workers"])
    assert set(client.who_has(futures)[futures[0].key]) == workers
    # The tasks name the animation by its key and found it on their worker: no transfers,
    # and it is the only dependency of every frame task.
    frames = [t for t in ts.data if str(t["key"]).startswith("linesample-frame-")]
    assert len(frames) == ANIM.frames
    transfers = [s for t in frames for s in t["startstops"] if s["action"] == "transfer"]
    assert transfers == []


def test_files_are_written_like_animate_and_resumed(client, tmp_path, run_cli):
    out = tmp_path / "frames"
    paths = lsd.render_frames(ANIM, client=client, out_dir=out)
    assert [os.path.basename(p) for p in paths] == [f"frame-{i:04d}.exr" for i in range(6)]
    cli_out = tmp_path / "cli"
    run_cli("animate", "builtin:starburst-rotate", "--frames", 6, "--width", 32, "--height",
            24, "--format", "exr", "-o", cli_out, "--quiet")
    for i, p in enumerate(paths):
        assert open(p, "rb").read() == (cli_out / f"frame-{i:04d}.exr").read_bytes()
    # Resumed: a removed frame is rendered again, the others are left alone.
    os.remove(paths[2])
    before = {p: os.stat(p).st_mtime_ns for p in paths if os.path.exists(p)}
    with distributed.get_task_stream(client) as ts:
        lsd.render_frames(ANIM, client=client, out_dir=out)
    keys = [t["key"] for t in ts.data if str(t["key"]).startswith("linesample-frame-")]
    assert len(keys) == 1 and keys[0].endswith("-2")
    for p, t in before.items():
        assert os.stat(p).st_mtime_ns == t
    assert os.path.exists(paths[2])


def test_a_killed_worker_loses_and_duplicates_no_frame(client, tmp_path):
    """A worker process killed mid-run: Dask re-runs its tasks on the other worker (and on
    the restarted one); every frame is there once, equal to the local render, and no
    temporary file is left."""
    anim = ls.Animation.load("builtin:starburst-rotate", frames=24, width=200, height=150)
    out = tmp_path / "killed"
    result = {}

    def run():
        result["paths"] = lsd.render_frames(anim, client=client, out_dir=out,
                                            method="analytic")

    t = threading.Thread(target=run)
    t.start()
    deadline = time.time() + 120
    while not (out.is_dir() and any(out.iterdir())) and time.time() < deadline:
        time.sleep(0.02)
    at_kill = len(list(out.iterdir()))
    victim = sorted(client.scheduler_info()["workers"])[0]
    try:
        client.run(os._exit, 1, workers=[victim], wait=False)
    except Exception:
        pass
    t.join(timeout=300)
    assert not t.is_alive()
    # The kill came mid-run (24 frames of about 0.15 s each on two workers).
    assert 0 < at_kill < 24
    names = sorted(os.listdir(out))
    assert names == [f"frame-{i:04d}.exr" for i in range(24)], names
    for i in range(24):
        assert np.array_equal(bits(ls.read_exr(out / names[i])),
                              bits(ls.render(anim.frame(i), "analytic")))
    client.wait_for_workers(2, timeout=60)


@pytest.mark.parametrize("opts", [
    {"method": "line"},
    {"method": "line:corrected", "sigma": 0.4},
    {"method": "regular"},
    {"method": "point:4:random", "seed": 11},
    {"method": "point", "filter": "mitchell"},
    {"method": "analytic", "filter": "box"},
    {"method": "line", "engine": "pixel"},
])
def test_tiles_assemble_into_the_single_render(client, opts):
    scene = ls.builtin("starburst", 72, 150)
    image = lsd.render_tiles(scene, tile=20, client=client, **opts)
    assert np.array_equal(bits(image), bits(ls.render(scene, **opts)))


def test_tiles_are_whole_chunks_and_the_scene_is_sent_once(client, monkeypatch):
    scattered = []
    real = client.scatter

    def spy(data, **kw):
        futures = real(data, **kw)
        scattered.append((data, kw, futures))
        return futures

    monkeypatch.setattr(client, "scatter", spy)
    scene = ls.builtin("comb", 96, 150)
    with distributed.get_task_stream(client) as ts:
        image = lsd.render_tiles(scene, tile=20, client=client, method="point")
    assert np.array_equal(bits(image), bits(ls.render(scene, "point")))
    # point sampling's unit is a band of 16 rows: tiles of 16 rows, 10 of them (the last 6).
    tiles = [t for t in ts.data if str(t["key"]).startswith("linesample-tile-")]
    assert len(tiles) == 10
    assert [s for t in tiles for s in t["startstops"] if s["action"] == "transfer"] == []
    assert len(scattered) == 1
    data, kw, futures = scattered[0]
    assert data == [scene] and kw.get("broadcast") is True
    workers = set(client.scheduler_info()["workers"])
    assert set(client.who_has(futures)[futures[0].key]) == workers


def test_a_window_that_splits_a_chunk_is_an_argument_error():
    frame = ls.prepare(ls.builtin("edge", 16, 40))
    assert frame.chunk_rows("point") == 16
    with pytest.raises(ls.ArgumentError, match="whole chunks of 16 rows"):
        frame.render_rows(3, 20, "point")
    part = frame.render_rows(16, 40, "point")
    assert np.array_equal(bits(part), bits(frame.render("point")[16:40]))
