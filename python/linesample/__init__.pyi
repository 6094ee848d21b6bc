"""Type stubs of linesample (the public API; see __init__.py for the docs)."""

import os
from typing import Any, Literal, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import metrics as metrics
from .errors import (
    ArgumentError as ArgumentError,
    Error as Error,
    FilterError as FilterError,
    FormatError as FormatError,
    ImageError as ImageError,
    MethodError as MethodError,
    SceneError as SceneError,
)

__version__: str
MAX_SIDE: int

_Path = Union[str, os.PathLike[str]]
_Vec3 = Union[Sequence[float], npt.NDArray[Any]]
_Image = npt.NDArray[np.float32]
_FilterName = Literal["gaussian", "box", "tent", "mitchell"]
_EngineName = Literal["scanline", "pixel", "bands"]

class Scene:
    """A validated scene (immutable; picklable, exactly)."""

    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def background(self) -> Tuple[float, float, float]: ...
    @property
    def has_camera(self) -> bool: ...
    @property
    def cull_backfaces(self) -> bool: ...
    def __len__(self) -> int: ...
    def vertices(self) -> npt.NDArray[np.float64]: ...
    def colors(self) -> npt.NDArray[np.float64]: ...
    def to_json(self) -> str: ...
    def with_size(self, width: int, height: int) -> Scene: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> Scene: ...
    @staticmethod
    def from_triangles(
        vertices: npt.ArrayLike,
        colors: npt.ArrayLike,
        width: int,
        height: int,
        background: _Vec3 = ...,
        camera: Optional[dict[str, Any]] = ...,
        cull_backfaces: bool = ...,
        vertices_end: Optional[npt.ArrayLike] = ...,
    ) -> Scene: ...
    @staticmethod
    def from_json(text: str) -> Scene: ...

class Frame:
    """A scene prepared for one filter."""

    @property
    def scene(self) -> Scene: ...
    @property
    def filter(self) -> str: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    def render(
        self,
        method: str = ...,
        *,
        spp: Optional[int] = ...,
        sampler: Optional[Literal["stratified", "random", "grid"]] = ...,
        seed: int = ...,
        engine: Optional[_EngineName] = ...,
        threads: Optional[int] = ...,
    ) -> _Image: ...
    def chunk_rows(
        self,
        method: str = ...,
        *,
        spp: Optional[int] = ...,
        sampler: Optional[Literal["stratified", "random", "grid"]] = ...,
        engine: Optional[_EngineName] = ...,
    ) -> int: ...
    def render_rows(
        self,
        start: int,
        stop: int,
        method: str = ...,
        *,
        spp: Optional[int] = ...,
        sampler: Optional[Literal["stratified", "random", "grid"]] = ...,
        seed: int = ...,
        engine: Optional[_EngineName] = ...,
        threads: Optional[int] = ...,
    ) -> _Image: ...

class Animation:
    """An animation: a base scene moved frame by frame."""

    @property
    def frames(self) -> int: ...
    @property
    def base(self) -> Scene: ...
    def __len__(self) -> int: ...
    def frame(self, i: int) -> Scene: ...
    def to_json(self) -> str: ...
    @property
    def shutter(self) -> Optional[float]: ...
    def with_shutter(self, fraction: float) -> Animation: ...
    @staticmethod
    def from_json(text: str, shutter: Optional[float] = ...) -> Animation: ...
    @staticmethod
    def load(
        path: _Path,
        frames: Optional[int] = ...,
        *,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
        angle: Optional[float] = ...,
        step: Optional[float] = ...,
        count: Optional[int] = ...,
    ) -> Animation: ...

def load(
    path: _Path,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    *,
    camera: Optional[Literal["perspective", "orthographic"]] = ...,
    eye: Optional[_Vec3] = ...,
    target: Optional[_Vec3] = ...,
    up: Optional[_Vec3] = ...,
    fov: Optional[float] = ...,
    fit: bool = ...,
    shade: Literal["none", "headlight"] = ...,
    cull: bool = ...,
    angle: Optional[float] = ...,
    offset: Optional[float] = ...,
    count: Optional[int] = ...,
    scale: Optional[float] = ...,
    view: Optional[Literal["front", "back", "left", "right", "top", "bottom", "iso"]] = ...,
) -> Scene: ...
def builtin(
    name: str,
    width: Optional[int] = ...,
    height: Optional[int] = ...,
    *,
    angle: Optional[float] = ...,
    offset: Optional[float] = ...,
    count: Optional[int] = ...,
    scale: Optional[float] = ...,
) -> Scene: ...
def builtins() -> dict[str, str]: ...
def methods() -> dict[str, str]: ...
def prepare(
    scene: Scene,
    filter: _FilterName = ...,
    *,
    sigma: Optional[float] = ...,
    radius: Optional[float] = ...,
) -> Frame: ...
def render(
    scene: Scene,
    method: str = ...,
    filter: _FilterName = ...,
    *,
    sigma: Optional[float] = ...,
    radius: Optional[float] = ...,
    spp: Optional[int] = ...,
    sampler: Optional[Literal["stratified", "random", "grid"]] = ...,
    seed: int = ...,
    engine: Optional[_EngineName] = ...,
    threads: Optional[int] = ...,
) -> _Image: ...
def save(path: _Path, image: npt.ArrayLike) -> None: ...
def png_bytes(image: npt.ArrayLike) -> bytes: ...
def read_exr(path: _Path) -> _Image: ...

class EdgeStudy(NamedTuple):
    angles: npt.NDArray[np.float64]
    distances: npt.NDArray[np.float64]
    line: npt.NDArray[np.float64]
    reference: npt.NDArray[np.float64]
    @property
    def error(self) -> npt.NDArray[np.float64]: ...

def edge_study(
    angles: npt.ArrayLike = ...,
    distances: Optional[npt.ArrayLike] = ...,
    *,
    step: float = ...,
    method: str = ...,
    reference: str = ...,
    filter: _FilterName = ...,
    sigma: Optional[float] = ...,
    radius: Optional[float] = ...,
) -> EdgeStudy: ...
