"""linesample: antialias triangle scenes with line sampling (Jones & Perry 2000).

Renders scenes of triangles by line sampling and by the reference methods (regular, point
supersampling, the exact analytic method) into float32 numpy arrays in linear light. The
renderer is the Rust library the ``linesample`` CLI uses; the same scene, method, filter
and seed give the same image, bit for bit, from either.

Quick start::

    import linesample as ls
    scene = ls.builtin("starburst", 256, 256)
    image = ls.render(scene, method="line")          # (256, 256, 3) float32, linear
    ls.save("starburst.png", image)                   # 8-bit sRGB, as the CLI writes it

See ``docs/python.md`` in the repository for the full guide.
"""

from __future__ import annotations

import json as _json
import math as _math
import numbers as _numbers
import os as _os
import warnings as _warnings
from typing import NamedTuple as _NamedTuple

import numpy as _np

from . import _native
from . import metrics
from .errors import (
    ArgumentError,
    Error,
    FilterError,
    FormatError,
    ImageError,
    MethodError,
    SceneError,
)

__version__ = _native.__version__

__all__ = [
    "Scene",
    "Frame",
    "Animation",
    "render",
    "prepare",
    "load",
    "builtin",
    "builtins",
    "methods",
    "save",
    "read_exr",
    "png_bytes",
    "edge_study",
    "EdgeStudy",
    "metrics",
    "Error",
    "SceneError",
    "FormatError",
    "FilterError",
    "MethodError",
    "ImageError",
    "ArgumentError",
]

Scene = _native.Scene
Animation = _native.Animation

#: The largest image side the renderer accepts (the scene format's limit).
MAX_SIDE = 32_768


# ----------------------------------------------------------------------------------------
# Argument checks: every bad argument is a linesample.Error naming the argument.


def _int(name, value, *, minimum=0, maximum=2**64 - 1, error=ArgumentError, none=False):
    if value is None and none:
        return None
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise error(f"{name}: expected an integer, got {value!r}")
    value = int(value)
    # Only the bound that is broken is stated: the range passed here may be wider than what
    # the core then accepts (a u32 argument), so "in 0..=4294967295" would be untrue.
    if value < minimum:
        raise error(f"{name}: must be at least {minimum}, got {value}")
    if value > maximum:
        raise error(f"{name}: must be at most {maximum}, got {value}")
    return value


def _side(name, value, none=False):
    """An image side: a whole number in 1..=MAX_SIDE, refused as the core refuses one (the
    same message as the CLI's and the page's)."""
    value = _int(name, value, minimum=-(2**63), maximum=2**63 - 1, error=SceneError, none=none)
    if value is not None and not 1 <= value <= _native.MAX_SIDE:
        raise SceneError(f"{name}: must be between 1 and {_native.MAX_SIDE}, got {value}")
    return value


def _float(name, value, *, error=ArgumentError, none=False):
    if value is None and none:
        return None
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise error(f"{name}: expected a number, got {value!r}")
    value = float(value)
    if not _math.isfinite(value):
        raise error(f"{name}: must be finite, got {value}")
    return value


def _str(name, value, *, error=ArgumentError, none=False):
    if value is None and none:
        return None
    if not isinstance(value, str):
        raise error(f"{name}: expected a string, got {value!r}")
    return value


def _vec3(name, value, *, error=SceneError, none=True):
    if value is None and none:
        return None
    a = _numbers_array(name, value, error)
    if a.shape != (3,):
        raise error(f"{name}: expected three numbers x, y, z, got shape {a.shape}")
    if not _np.isfinite(a).all():
        raise error(f"{name}: expected three finite numbers, got {a.tolist()}")
    return [float(x) for x in a]


def _numbers_array(name, value, error):
    """`value` as a numpy array of real numbers (any int or float dtype), not yet converted."""
    try:
        a = _np.asarray(value)
    except (ValueError, TypeError) as e:
        raise error(f"{name}: not an array of numbers ({e})") from None
    if a.dtype.kind not in "fiu":
        raise error(f"{name}: expected real numbers, got an array of dtype {a.dtype}")
    return a


def _finite_f64(name, a, error, what):
    """`a` as float64 C order, refusing NaN and infinities (naming the first `what`)."""
    a = _np.ascontiguousarray(a, dtype=_np.float64)
    if a.size and not _np.isfinite(a).all():
        bad = _np.argwhere(~_np.isfinite(a))[0]
        raise error(
            f"{name}: {what} {int(bad[0])} is not finite ({a[tuple(bad)]!r} at index "
            f"{tuple(int(i) for i in bad)})"
        )
    return a


def _image(name, value):
    """An image argument as float32 C order (H, W, 3)."""
    a = _numbers_array(name, value, ImageError)
    if a.ndim != 3 or a.shape[2] != 3 or a.shape[0] < 1 or a.shape[1] < 1:
        raise ImageError(f"{name}: expected an image of shape (height, width, 3), got {a.shape}")
    return _np.ascontiguousarray(a, dtype=_np.float32)


def _image_to_write(name, value):
    """An image to write (:func:`save`, :func:`png_bytes`): linear float RGB, finite. An
    integer array is refused rather than guessed at: a uint8 128 read as linear 128 was
    written as white, and NaN as black (issue 33)."""
    a = _numbers_array(name, value, ImageError)
    if a.dtype.kind in "iu":
        raise ImageError(
            f"{name}: an array of dtype {a.dtype}; images are linear RGB floats (for 8-bit "
            "sRGB codes, divide by 255 and decode them to linear first)"
        )
    a = _image(name, a)
    if not _np.isfinite(a).all():
        bad = tuple(int(i) for i in _np.argwhere(~_np.isfinite(a))[0])
        raise ImageError(
            f"{name}: pixel (row {bad[0]}, column {bad[1]}) channel {bad[2]} is "
            f"{float(a[bad])}, not a finite number"
        )
    return a


# ----------------------------------------------------------------------------------------
# Scenes


def _from_triangles(vertices, colors, width, height, background=(0, 0, 0), camera=None,
                    cull_backfaces=False, vertices_end=None):
    """A scene from numpy arrays.

    ``vertices``: (N, 3, 3), triangle × vertex × (x, y, z); ``colors``: (N, 3), one linear
    RGB colour per triangle, or (N, 3, 3), one per vertex. Any integer or float dtype, C or
    Fortran order (the values are converted to float64 exactly). Without ``camera`` the
    vertices are in pixel space (x right, y down, z depth: smaller is nearer); ``camera`` is
    a dict in the scene format's camera form, e.g. ``{"type": "perspective", "eye": [0, 0, 5],
    "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45}``. The scene is validated as the
    same scene written in JSON would be; a bad argument raises :class:`SceneError` naming it.

    ``vertices_end``: (N, 3, 3) or None, the vertices at shutter close (the JSON's ``v_end``):
    each triangle moves linearly from ``vertices`` to them over the shutter and the image is
    the box-shutter average (``docs/motion-blur.md``).
    """
    v = _numbers_array("vertices", vertices, SceneError)
    if v.ndim != 3 or v.shape[1:] != (3, 3):
        raise SceneError(f"vertices: expected shape (N, 3, 3), got {v.shape}")
    c = _numbers_array("colors", colors, SceneError)
    n = v.shape[0]
    if c.shape == (n, 3):
        c = _np.repeat(c[:, None, :], 3, axis=1)
    elif c.shape != (n, 3, 3):
        raise SceneError(
            f"colors: expected shape ({n}, 3) or ({n}, 3, 3) for {n} triangles, got {c.shape}"
        )
    v = _finite_f64("vertices", v, SceneError, "triangle")
    c = _finite_f64("colors", c, SceneError, "triangle")
    width = _side("width", width)
    height = _side("height", height)
    bg = _vec3("background", background, none=False)
    if camera is not None and not isinstance(camera, dict):
        raise SceneError(f"camera: expected a dict in the scene format's camera form, got {camera!r}")
    if not isinstance(cull_backfaces, bool):
        raise SceneError(f"cull_backfaces: expected a bool, got {cull_backfaces!r}")
    camera_json = None if camera is None else _json.dumps(camera, allow_nan=True)
    end = None
    if vertices_end is not None:
        end = _numbers_array("vertices_end", vertices_end, SceneError)
        if end.shape != v.shape:
            raise SceneError(f"vertices_end: expected shape {v.shape} as vertices, got {end.shape}")
        end = _finite_f64("vertices_end", end, SceneError, "triangle")
    return _native.scene_from_arrays(v, c, width, height, bg, camera_json, cull_backfaces, end)


def _from_json(text):
    """A scene from JSON text in the scene format (``docs/scene-format.md``)."""
    return _native.scene_from_json(_str("text", text, error=SceneError))


Scene.from_triangles = staticmethod(_from_triangles)
Scene.from_json = staticmethod(_from_json)


def load(path, width=None, height=None, *, camera=None, eye=None, target=None, up=None,
         fov=None, fit=False, shade="none", cull=False, angle=None, offset=None, count=None,
         scale=None, view=None):
    """Loads a scene as ``linesample render`` does.

    ``path``: a JSON scene, a mesh file (``.obj``, ``.gltf``, ``.glb``, ``.ply``, ``.stl``) or ``"builtin:NAME"``.
    ``width``/``height`` override the image size. For world-space sources (a JSON scene with
    a camera or meshes, mesh files): ``camera`` ("perspective" or "orthographic"), ``eye``,
    ``target``, ``up`` (three numbers each), ``fov`` (degrees), ``fit`` (frame the whole
    scene), ``view`` (the CLI's ``--view``: "front", "back", "left", "right", "top",
    "bottom" or "iso", framed to the scene with the format's up axis; not with ``eye``),
    ``shade`` ("none" or "headlight"), ``cull`` (drop back faces). For built-ins:
    ``angle``, ``offset``, ``count``. ``scale`` resizes any source with its content (the
    CLI's ``--scale``: a pixel-space scene's vertices follow the frame, a camera keeps its
    view). The loaders' warnings are issued as ``UserWarning``.
    Raises :class:`FormatError` for a file that cannot be read or parsed, :class:`SceneError`
    for anything else wrong with the scene or the options.
    """
    if isinstance(path, _os.PathLike):
        path = _os.fspath(path)
    spec = _str("path", path, error=SceneError)
    scene, warnings = _native.load(
        spec,
        _side("width", width, none=True),
        _side("height", height, none=True),
        _float("angle", angle, error=SceneError, none=True),
        _float("offset", offset, error=SceneError, none=True),
        _int("count", count, minimum=0, maximum=2**32 - 1, error=SceneError, none=True),
        _str("camera", camera, error=SceneError, none=True),
        _vec3("eye", eye),
        _vec3("target", target),
        _vec3("up", up),
        _float("fov", fov, error=SceneError, none=True),
        bool(fit),
        _str("shade", shade, error=SceneError),
        bool(cull),
        _float("scale", scale, error=SceneError, none=True),
        _str("view", view, error=SceneError, none=True),
    )
    for w in warnings:
        _warnings.warn(w, UserWarning, stacklevel=2)
    return scene


def builtin(name, width=None, height=None, **params):
    """A built-in scene (``linesample scene --help`` lists them; :func:`builtins` too).

    ``params`` are the CLI's shaping options: ``angle`` (degrees), ``offset`` (pixels) and
    ``count`` (spikes, teeth, square size, cell size or triangles, per scene); and
    ``scale``, as :func:`load`.
    """
    unknown = set(params) - {"angle", "offset", "count", "scale"}
    if unknown:
        raise TypeError(
            f"builtin() got unexpected keyword arguments {sorted(unknown)} "
            "(the shaping parameters are angle, offset and count)"
        )
    name = _str("name", name, error=SceneError)
    return load("builtin:" + name, width, height, **params)


def builtins():
    """The built-in scenes: a dict of name → description."""
    return dict(_native.builtins())


def methods():
    """The methods: a dict of syntax → description (the CLI's ``--method`` list)."""
    return dict(_native.methods())


# ----------------------------------------------------------------------------------------
# Rendering


class Frame:
    """A scene prepared for one filter (screen triangles, grids, the filter's tables), to
    render with several methods without setting it up again. Made by :func:`prepare`."""

    __slots__ = ("_native",)

    def __init__(self, native):
        self._native = native

    @property
    def scene(self):
        """The scene this frame was prepared from."""
        return self._native.scene

    @property
    def filter(self):
        """The filter, described (``"gaussian sigma=0.5 radius=1"`` style)."""
        return self._native.filter

    @property
    def width(self):
        """Image width in pixels."""
        return self._native.width

    @property
    def height(self):
        """Image height in pixels."""
        return self._native.height

    def render(self, method="line", *, spp=None, sampler=None, seed=0, engine=None,
               threads=None):
        """Renders the frame with ``method``; see :func:`render` for the arguments."""
        return self._native.render(
            _str("method", method, error=MethodError),
            _int("spp", spp, minimum=1, maximum=_native.MAX_SPP, error=MethodError, none=True),
            _str("sampler", sampler, error=MethodError, none=True),
            _int("seed", seed),
            _str("engine", engine, error=MethodError, none=True),
            _int("threads", threads, maximum=4096, none=True),
        )

    def chunk_rows(self, method="line", *, spp=None, sampler=None, engine=None):
        """The rows of ``method``'s unit of work on its engine (a strip, a band or one row):
        :meth:`render_rows` windows start and end on multiples of it."""
        return self._native.chunk_rows(
            _str("method", method, error=MethodError),
            _int("spp", spp, minimum=1, maximum=_native.MAX_SPP, error=MethodError, none=True),
            _str("sampler", sampler, error=MethodError, none=True),
            _str("engine", engine, error=MethodError, none=True),
        )

    def render_rows(self, start, stop, method="line", *, spp=None, sampler=None, seed=0,
                    engine=None, threads=None):
        """Renders the rows ``start:stop`` only, (stop − start, width, 3): bit for bit those
        rows of :meth:`render`'s image. ``start`` and ``stop`` are multiples of
        :meth:`chunk_rows` (``stop`` may be the height)."""
        return self._native.render_rows(
            _int("start", start, maximum=2**32 - 1),
            _int("stop", stop, maximum=2**32 - 1),
            _str("method", method, error=MethodError),
            _int("spp", spp, minimum=1, maximum=_native.MAX_SPP, error=MethodError, none=True),
            _str("sampler", sampler, error=MethodError, none=True),
            _int("seed", seed),
            _str("engine", engine, error=MethodError, none=True),
            _int("threads", threads, maximum=4096, none=True),
        )

    def __repr__(self):
        return repr(self._native)


def prepare(scene, filter="gaussian", *, sigma=None, radius=None):
    """Prepares ``scene`` for a filter (``gaussian``, ``box``, ``tent`` or ``mitchell``; the
    CLI's ``--filter/--sigma/--radius``, same defaults: Gaussian σ 0.5, radius per family:
    gaussian 1, box 0.5, tent 1, mitchell 2). Returns a :class:`Frame`."""
    if not isinstance(scene, Scene):
        raise SceneError(f"scene: expected a linesample.Scene, got {type(scene).__name__}")
    return Frame(
        _native.prepare(
            scene,
            _str("filter", filter, error=FilterError),
            _float("sigma", sigma, error=FilterError, none=True),
            _float("radius", radius, error=FilterError, none=True),
        )
    )


def render(scene, method="line", filter="gaussian", *, sigma=None, radius=None, spp=None,
           sampler=None, seed=0, engine=None, threads=None):
    """Renders ``scene``; returns a float32 numpy array (height, width, 3) in linear light.

    The names and defaults are the CLI's (``linesample render --help``):

    - ``method``: ``line`` (default), ``line:corrected``, ``regular``, ``point``,
      ``point:SPP[:SAMPLER]`` or ``analytic`` (:func:`methods` lists them);
    - ``filter``, ``sigma``, ``radius``: as :func:`prepare`;
    - ``spp`` (default 16) and ``sampler`` (``stratified``, the default, ``random`` or
      ``grid``): the samples of ``method="point"``; ``seed`` (default 0): point sampling's
      samples;
    - ``engine``: ``scanline``, ``pixel``, ``bands`` or ``subrows``; default the fastest that runs the
      method (engines that run a method give the same image);
    - ``threads``: worker threads, ``None`` or 0 for all cores; the image is identical for
      every count.

    The GIL is released while rendering, so Python threads render in parallel, and Ctrl-C
    (``KeyboardInterrupt``) stops a render within a chunk of rows. The array owns the
    renderer's buffer (no copy). Raises :class:`MethodError` or :class:`FilterError` with the
    CLI's message for bad options.
    """
    return prepare(scene, filter, sigma=sigma, radius=radius).render(
        method, spp=spp, sampler=sampler, seed=seed, engine=engine, threads=threads
    )


# ----------------------------------------------------------------------------------------
# Images


def save(path, image):
    """Writes ``image`` (height, width, 3), linear RGB, as the CLI writes its outputs: by
    extension, ``.png`` (8-bit sRGB) or ``.exr`` (32-bit float, linear), atomically (a
    temporary file renamed into place). Raises :class:`FormatError` (an ``OSError``) for the
    path, :class:`ImageError` for an image that is not finite linear floats (integer arrays
    are refused, not guessed at)."""
    if isinstance(path, _os.PathLike):
        path = _os.fspath(path)
    _native.save(_str("path", path, error=FormatError), _image_to_write("image", image))


def png_bytes(image):
    """The bytes of the PNG that :func:`save` writes for ``image`` (for notebooks)."""
    return _native.png_bytes(_image_to_write("image", image))


def read_exr(path):
    """Reads an RGB OpenEXR file (as :func:`save` or the CLI write it) into a float32
    (height, width, 3) array."""
    if isinstance(path, _os.PathLike):
        path = _os.fspath(path)
    return _native.read_exr(_str("path", path, error=FormatError))


# ----------------------------------------------------------------------------------------
# Animations


def _load_animation(path, frames=None, *, width=None, height=None, angle=None, step=None,
                    count=None):
    """Loads an animation as ``linesample animate`` does: ``"builtin:NAME"`` or an animation
    JSON file; ``frames`` overrides the frame count; ``width``, ``height``, ``angle``,
    ``step`` and ``count`` shape built-in animations."""
    if isinstance(path, _os.PathLike):
        path = _os.fspath(path)
    anim, warnings = _native.load_animation(
        _str("path", path, error=SceneError),
        _int("frames", frames, minimum=1, maximum=2**32 - 1, error=SceneError, none=True),
        _side("width", width, none=True),
        _side("height", height, none=True),
        _float("angle", angle, error=SceneError, none=True),
        _float("step", step, error=SceneError, none=True),
        _int("count", count, minimum=0, maximum=2**32 - 1, error=SceneError, none=True),
    )
    for w in warnings:
        _warnings.warn(w, UserWarning, stacklevel=2)
    return anim


Animation.load = staticmethod(_load_animation)


# ----------------------------------------------------------------------------------------
# The edge study


class EdgeStudy(_NamedTuple):
    """Fig. 4's measurements: ``line[a, d]`` and ``reference[a, d]`` are pixel (1, 1)'s
    value at ``angles[a]`` and signed distance ``distances[d]`` (positive: lit side)."""

    angles: _np.ndarray
    distances: _np.ndarray
    line: _np.ndarray
    reference: _np.ndarray

    @property
    def error(self):
        """``line − reference``."""
        return self.line - self.reference


def edge_study(angles=(0, 22.5, 45, 67.5, 90), distances=None, *, step=0.01, method="line",
               reference="analytic", filter="gaussian", sigma=None, radius=None):
    """The paper's Fig. 4 as ``linesample edge-study`` computes it: one pixel's value against
    the distance from a straight edge to its centre, by ``method`` and by ``reference``.
    ``distances`` default to the filter's footprint and a quarter pixel past it on both
    sides in steps of ``step``. Returns an :class:`EdgeStudy` of numpy arrays."""
    a = _finite_f64("angles", _numbers_array("angles", angles, ArgumentError).reshape(-1),
                    ArgumentError, "angle")
    spec = prepare(builtin("edge", 3, 3), filter, sigma=sigma, radius=radius)
    if distances is None:
        step = _float("step", step)
        if not 1e-4 <= step <= 0.5:
            raise ArgumentError(f"step: must be in [0.0001, 0.5], got {step}")
        d = _native.distances_through(spec._native.radius, step)
    else:
        d = _finite_f64("distances",
                        _numbers_array("distances", distances, ArgumentError).reshape(-1),
                        ArgumentError, "distance")
    line, ref = _native.edge_study(
        a.tolist(), d.tolist(),
        _str("method", method, error=MethodError),
        _str("reference", reference, error=MethodError),
        filter, _float("sigma", sigma, error=FilterError, none=True),
        _float("radius", radius, error=FilterError, none=True),
    )
    return EdgeStudy(a, _np.asarray(d), line, ref)
