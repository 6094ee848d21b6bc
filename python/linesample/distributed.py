"""Rendering on a Dask cluster (``pip install linesample[dask]``).

:func:`render_tiles` cuts one image into tiles, bands of whole rows, renders them on the
workers and assembles them: the image equals a single render bit for bit (each tile is made
of the engine's own chunks of rows, computed from the whole prepared frame, so the filter's
margin beyond the tile is always there). Each worker gets the scene once and prepares its
frame once.

:func:`render_frames` spreads an animation's frames over the workers of a
``dask.distributed`` cluster, returning the images or writing numbered files as
``linesample animate`` does (resumable: frames already written are skipped).

The animation is sent to the workers once, scattered to each (``broadcast=True``); each
task carries only its key and the frame number. A frame file is written atomically (a
temporary file renamed into place), so a worker killed while writing leaves no partial file;
Dask re-runs the tasks of a lost worker elsewhere, and a frame's file is the same whoever
renders it, so no frame is lost or duplicated.

Render options are :func:`linesample.render`'s (``method``, ``filter``, ``sigma``,
``radius``, ``spp``, ``sampler``, ``seed``, ``engine``, ``threads``); they are checked here,
before anything is sent, with the same errors.
"""

from __future__ import annotations

import os
import uuid

import numpy as np

import linesample as _ls
from .errors import ArgumentError

__all__ = ["render_frames", "render_tiles", "frame_name"]

_RENDER_OPTIONS = {"method", "filter", "sigma", "radius", "spp", "sampler", "seed", "engine",
                   "threads"}


def frame_name(i, n, ext):
    """The file name ``linesample animate`` gives frame ``i`` of ``n``: ``frame-0007.exr``
    (at least four digits, more when the count needs them)."""
    digits = max(len(str(max(n - 1, 1))), 4)
    return f"frame-{i:0{digits}d}.{ext}"


def _client(client):
    if client is not None:
        return client
    from distributed import get_client

    try:
        return get_client()
    except ValueError:
        raise ArgumentError(
            "client: no Dask client given and none running (make one with "
            "distributed.Client(...) or pass client=)"
        ) from None


def _check_options(options):
    unknown = set(options) - _RENDER_OPTIONS
    if unknown:
        raise TypeError(f"unexpected render options {sorted(unknown)}")
    # The same checks and errors as a local render, on a tiny scene.
    _ls.render(_ls.builtin("edge", 4, 4), **options)


def _render_frame(animation, i, path, options):
    image = _ls.render(animation.frame(i), **options)
    if path is None:
        return image
    _ls.save(path, image)
    return path


def render_frames(animation, frames=None, client=None, out_dir=None, *, format="exr",
                  **render_options):
    """Renders frames of ``animation`` (a :class:`linesample.Animation`) on a Dask cluster.

    ``frames``: the frame numbers (default all); ``client``: a ``distributed.Client``
    (default the current one). Without ``out_dir``, returns the images, a list of float32
    (height, width, 3) arrays in the order of ``frames``. With ``out_dir`` (created if
    missing), writes each frame as ``out_dir/frame-NNNN.<format>`` (``exr`` or ``png``),
    skips the frames whose file is already there, and returns the list of paths.
    """
    if not isinstance(animation, _ls.Animation):
        raise ArgumentError(f"animation: expected a linesample.Animation, got "
                            f"{type(animation).__name__}")
    n = animation.frames
    if frames is None:
        frames = range(n)
    frames = [int(_ls._int("frames", f, maximum=n - 1)) for f in frames]
    if format not in ("exr", "png"):
        raise ArgumentError(f"format: expected exr or png, got {format!r}")
    _check_options(render_options)
    paths = [None] * len(frames)
    todo = list(range(len(frames)))
    if out_dir is not None:
        out_dir = os.fspath(out_dir)
        os.makedirs(out_dir, exist_ok=True)
        paths = [os.path.join(out_dir, frame_name(f, n, format)) for f in frames]
        todo = [k for k in todo if not os.path.isfile(paths[k])]
    if not todo:
        return paths
    client = _client(client)
    # A fresh key each run (hash=False): the same animation scattered again while the last
    # run's copy is being released must not be caught in that release.
    [anim] = client.scatter([animation], broadcast=True, hash=False)
    run = uuid.uuid4().hex[:8]
    futures = [
        client.submit(_render_frame, anim, frames[k], paths[k], render_options,
                      key=f"linesample-frame-{run}-{frames[k]}", retries=2)
        for k in todo
    ]
    results = client.gather(futures)
    if out_dir is not None:
        return paths
    images = [None] * len(frames)
    for k, image in zip(todo, results):
        images[k] = np.asarray(image)
    return images


_FRAMES = {}  # per worker process: (id(scene), filter options) -> (scene, Frame), the latest few

_FILTER_OPTIONS = ("filter", "sigma", "radius")


def _frame(scene, options):
    key = (id(scene), tuple(options.get(k) for k in _FILTER_OPTIONS))
    hit = _FRAMES.get(key)
    if hit is None or hit[0] is not scene:
        if len(_FRAMES) >= 4:
            _FRAMES.pop(next(iter(_FRAMES)))
        frame = _ls.prepare(scene, options.get("filter", "gaussian"),
                            sigma=options.get("sigma"), radius=options.get("radius"))
        hit = _FRAMES[key] = (scene, frame)
    return hit[1]


def _render_tile(scene, start, stop, options):
    frame = _frame(scene, options)
    rest = {k: v for k, v in options.items() if k not in _FILTER_OPTIONS}
    method = rest.pop("method", "line")
    return start, frame.render_rows(start, stop, method, **rest)


def render_tiles(scene, tile=1024, client=None, **render_options):
    """Renders ``scene`` (a :class:`linesample.Scene`) on a Dask cluster in tiles and
    assembles them into one float32 (height, width, 3) array, equal bit for bit to
    ``linesample.render(scene, **render_options)``.

    Tiles are bands of whole rows, ``tile`` rows high, rounded down to the engine's unit of
    work (:meth:`linesample.Frame.chunk_rows`: 1 row, a 16-row band or a strip of up to 64
    rows; at least one unit). The scene is scattered to every worker once; each worker
    prepares its frame once and renders its tiles from it.
    """
    if not isinstance(scene, _ls.Scene):
        raise ArgumentError(f"scene: expected a linesample.Scene, got {type(scene).__name__}")
    tile = _ls._int("tile", tile, minimum=1, maximum=2**32 - 1)
    _check_options(render_options)
    probe = _ls.prepare(_ls.builtin("edge", scene.width, 1),
                        render_options.get("filter", "gaussian"),
                        sigma=render_options.get("sigma"), radius=render_options.get("radius"))
    chunk = probe.chunk_rows(render_options.get("method", "line"),
                             spp=render_options.get("spp"),
                             sampler=render_options.get("sampler"),
                             engine=render_options.get("engine"))
    rows = max(chunk, tile // chunk * chunk)
    h = scene.height
    bands = [(j, min(j + rows, h)) for j in range(0, h, rows)]
    client = _client(client)
    [remote] = client.scatter([scene], broadcast=True, hash=False)
    run = uuid.uuid4().hex[:8]
    futures = [
        client.submit(_render_tile, remote, a, b, render_options,
                      key=f"linesample-tile-{run}-{a}", retries=2)
        for a, b in bands
    ]
    from distributed import as_completed

    image = np.empty((h, scene.width, 3), dtype=np.float32)
    for future in as_completed(futures):
        start, part = future.result()
        image[start:start + part.shape[0]] = part
        future.release()
    return image
