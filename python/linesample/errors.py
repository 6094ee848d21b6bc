"""The exceptions of linesample.

Every exception the package raises for bad input or a failed read or write is a
:class:`Error`; each class also derives from the Python built-in that fits, so that code
catching ``ValueError`` or ``OSError`` catches them too. The messages are the CLI's
(``linesample render`` prints them after ``error:``), with a Python argument named where the
CLI names its option (``method: ...`` for ``--method: ...``).
"""

from __future__ import annotations

__all__ = [
    "Error",
    "SceneError",
    "FormatError",
    "FilterError",
    "MethodError",
    "ImageError",
    "ArgumentError",
]


class Error(Exception):
    """The base of every linesample exception."""


class SceneError(Error, ValueError):
    """A scene that is not valid: bad vertices or colours (wrong shape, NaN or infinite,
    not numeric), a bad image size, an unknown built-in, camera options that do not apply."""


class FormatError(Error, OSError):
    """A file that cannot be read or written, or is not a valid file of its format (a scene
    or mesh file that does not parse, an unsupported output extension, a missing folder)."""


class FilterError(Error, ValueError):
    """An unknown filter or bad filter parameters (sigma, radius)."""


class MethodError(Error, ValueError):
    """An unknown method, sampler or engine, bad method parameters, or a method that cannot
    run with the filter or engine asked for."""


class ImageError(Error, ValueError):
    """An image array that is not (H, W, 3) numbers, or two images that cannot be compared."""


class ArgumentError(Error, ValueError):
    """Any other bad argument (a thread count, a frame number, a tile size)."""
