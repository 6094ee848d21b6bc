"""Type stubs of linesample.distributed."""

import os
from typing import Any, Iterable, List, Literal, Optional, Union

import numpy as np
import numpy.typing as npt

from . import Animation, Scene

def frame_name(i: int, n: int, ext: str) -> str: ...
def render_frames(
    animation: Animation,
    frames: Optional[Iterable[int]] = ...,
    client: Any = ...,
    out_dir: Optional[Union[str, os.PathLike[str]]] = ...,
    *,
    format: Literal["exr", "png"] = ...,
    **render_options: Any,
) -> List[Any]: ...
def render_tiles(
    scene: Scene,
    tile: int = ...,
    client: Any = ...,
    **render_options: Any,
) -> npt.NDArray[np.float32]: ...
