"""`load(view=...)` is the CLI's `--view` (same images, bit for bit; same refusals), and a
textured scene (an OBJ with `map_Kd`, its PNG written here by hand with zlib) pickles whole:
its textures travel with it, so what a Dask worker renders is what the client would."""

from __future__ import annotations

import pickle
import struct
import zlib

import numpy as np
import pytest

import linesample as ls
from test_same_as_cli import OBJ_CUBE, bits


def png(width, height, rows):
    """An 8-bit RGB PNG of `rows` (lists of (r, g, b) from the top), written by hand."""

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    raw = b"".join(b"\0" + bytes(c for px in row for c in px) for row in rows)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw))
            + chunk(b"IEND", b""))


TEXTURED_QUAD = """mtllib m.mtl
v 0 0 0
v 2 0 0
v 2 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
usemtl tex
f 1/1 2/2 3/3
f 1/1 3/3 4/4
"""


def textured_obj(tmp_path, pixel=(200, 10, 30)):
    (tmp_path / "c.png").write_bytes(png(2, 2, [[pixel, (0, 255, 0)], [(0, 0, 255), (9, 9, 9)]]))
    (tmp_path / "m.mtl").write_text("newmtl tex\nKd 1 1 1\nmap_Kd -clamp on c.png\n")
    obj = tmp_path / "quad.obj"
    obj.write_text(TEXTURED_QUAD)
    return obj


@pytest.mark.parametrize("view", ["front", "top", "left", "iso"])
def test_views_equal_the_cli(tmp_path, run_cli, view):
    obj = tmp_path / "cube.obj"
    obj.write_text(OBJ_CUBE)
    out = tmp_path / "v.exr"
    run_cli("render", obj, "--width", 32, "--height", 24, "--view", view, "-o", out, "--quiet")
    got = ls.render(ls.load(obj, 32, 24, view=view))
    assert np.array_equal(bits(got), bits(ls.read_exr(out)))


def test_bad_views_are_refused_as_the_cli_refuses_them(tmp_path):
    obj = tmp_path / "cube.obj"
    obj.write_text(OBJ_CUBE)
    with pytest.raises(ls.SceneError, match="view: unknown view 'sideways' "
                       r"\(expected one of front, back, left, right, top, bottom, iso\)"):
        ls.load(obj, view="sideways")
    with pytest.raises(ls.SceneError, match="view: give either view or eye, not both"):
        ls.load(obj, view="top", eye=(1, 2, 3))
    # Built-ins are in pixel space: a view does not apply, as for the CLI.
    with pytest.raises(ls.SceneError, match="pixel space"):
        ls.load("builtin:edge", view="top")


def test_a_textured_scene_pickles_with_its_textures(tmp_path):
    scene = ls.load(textured_obj(tmp_path), 24, 16)
    data = scene.to_bytes()
    again = pickle.loads(pickle.dumps(scene))
    assert again == scene
    assert np.array_equal(bits(ls.render(again)), bits(ls.render(scene)))
    # The texels are in the bytes: a scene whose texture differs in one texel differs.
    other_dir = tmp_path / "other"
    other_dir.mkdir()
    other = ls.load(textured_obj(other_dir, pixel=(201, 10, 30)), 24, 16)
    assert other != scene
    assert pickle.loads(pickle.dumps(other)) == other
    # Truncated bytes (a texture cut short) are refused, not read past.
    with pytest.raises(ls.SceneError, match="not the bytes of a linesample scene"):
        ls.Scene.from_bytes(data[:-5])


def test_a_textured_scene_is_not_written_as_json_without_its_textures(tmp_path):
    # The JSON scene format has no textures: to_json refuses rather than drop them (the
    # scene read back would render flat), and says what keeps the scene whole.
    scene = ls.load(textured_obj(tmp_path), 24, 16)
    with pytest.raises(ls.SceneError, match=r"2 of the scene's 2 triangles are textured.*pickle"):
        scene.to_json()
    # An untextured scene still round-trips.
    plain = ls.load("builtin:edge", 24, 16)
    assert ls.Scene.from_json(plain.to_json()) == plain
