"""Image metrics on numpy arrays: the library's RMSE, PSNR, SSIM and FLIP, and heat maps.

Images are (height, width, 3) arrays of linear RGB (any real dtype; converted to float32,
as the renderer stores them). These are the functions ``linesample compare`` reports.
"""

from __future__ import annotations

import numpy as _np

from . import _native
from .errors import ArgumentError, ImageError

__all__ = [
    "rmse",
    "psnr",
    "ssim",
    "flip",
    "mean_abs",
    "max_abs",
    "abs_error_map",
    "flip_map",
    "ssim_map",
    "heatmap",
    "DEFAULT_PIXELS_PER_DEGREE",
]

#: FLIP's default viewing condition (pixels per degree of visual angle).
DEFAULT_PIXELS_PER_DEGREE = 67.0


def _pair(test, reference):
    from . import _image

    a, b = _image("test", test), _image("reference", reference)
    if a.shape != b.shape:
        raise ImageError(
            f"image sizes differ: {a.shape[1]}×{a.shape[0]} against {b.shape[1]}×{b.shape[0]}"
        )
    return a, b


def _ppd(ppd):
    from . import _float

    ppd = _float("ppd", ppd, none=True)
    if ppd is not None and ppd <= 0:
        raise ArgumentError(f"ppd: must be positive, got {ppd}")
    return ppd


def rmse(test, reference):
    """Root-mean-square error over every channel of every pixel."""
    return _native.metric("rmse", *_pair(test, reference))


def psnr(test, reference):
    """Peak signal-to-noise ratio in dB (peak 1.0); ``inf`` for identical images."""
    return _native.metric("psnr", *_pair(test, reference))


def ssim(test, reference):
    """Mean SSIM of the luminance (11×11 Gaussian window; images at least 11×11)."""
    return _native.metric("ssim", *_pair(test, reference))


def flip(test, reference, ppd=None):
    """Mean LDR-FLIP (0: identical, 1: most different) at ``ppd`` pixels per degree."""
    return _native.metric("flip", *_pair(test, reference), _ppd(ppd))


def mean_abs(test, reference):
    """Mean absolute error over every channel of every pixel."""
    return _native.metric("mean_abs", *_pair(test, reference))


def max_abs(test, reference):
    """Largest absolute error of any channel of any pixel."""
    return _native.metric("max_abs", *_pair(test, reference))


def abs_error_map(test, reference):
    """Per pixel, the largest absolute channel error: float64 (height, width)."""
    return _native.metric_map("abs", *_pair(test, reference))


def flip_map(test, reference, ppd=None):
    """Per-pixel FLIP error: float64 (height, width)."""
    return _native.metric_map("flip", *_pair(test, reference), _ppd(ppd))


def ssim_map(test, reference):
    """Per-window SSIM: float64 (height − 10, width − 10)."""
    return _native.metric_map("ssim", *_pair(test, reference))


def heatmap(values, scale=None, colormap="viridis"):
    """A heat map of a 2D map as a linear RGB float32 image (height, width, 3): each value
    divided by ``scale`` (default: the largest value, or 1 where all are 0), clamped to
    [0, 1], through ``colormap`` (``viridis`` or ``heat``: black, red, yellow, white). Save it
    with :func:`linesample.save`."""
    try:
        v = _np.asarray(values)
    except (TypeError, ValueError) as e:
        raise ImageError(f"values: not an array of numbers ({e})") from None
    if v.dtype.kind not in "fiu" or v.ndim != 2 or 0 in v.shape:
        raise ImageError(f"values: expected a 2D array of numbers, got {v.dtype} {v.shape}")
    v = _np.ascontiguousarray(v, dtype=_np.float64)
    if scale is None:
        m = float(_np.nanmax(v)) if _np.isfinite(v).any() else 0.0
        scale = m if m > 0 else 1.0
    from . import _float

    scale = _float("scale", scale)
    if not isinstance(colormap, str):
        raise ArgumentError(f"colormap: expected a string, got {colormap!r}")
    return _native.heatmap(v, scale, colormap)
