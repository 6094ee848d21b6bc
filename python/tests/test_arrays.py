"""Arrays in, from every supported dtype and order, give the same scene as JSON in.

The values are multiples of 1/8 below 64 (and colours k/16 in [0, 1]), which every dtype
tested holds exactly (float16 has 11 significant bits) and which JSON text carries exactly,
so the scenes must be equal, not close; the renders are then equal bit for bit."""

from __future__ import annotations

import json

import numpy as np
import pytest

import linesample as ls

rng = np.random.default_rng(1)
N = 12
VERTS = rng.integers(0, 48 * 8, size=(N, 3, 3)) / 8.0
VERTS[:, :, 2] = rng.integers(0, 8, size=(N, 3)) / 8.0  # depths
FLAT = rng.integers(0, 17, size=(N, 3)) / 16.0
PER_VERTEX = rng.integers(0, 17, size=(N, 3, 3)) / 16.0


def json_scene(colors, per_vertex):
    tris = []
    for i in range(N):
        t = {"v": VERTS[i].tolist()}
        if per_vertex:
            t["colors"] = colors[i].tolist()
        else:
            t["color"] = colors[i].tolist()
        tris.append(t)
    return ls.Scene.from_json(json.dumps(
        {"width": 48, "height": 40, "background": [0.25, 0, 0.5], "triangles": tris}))


@pytest.mark.parametrize("per_vertex", [False, True])
@pytest.mark.parametrize("dtype", [np.float16, np.float32, np.float64, np.longdouble,
                                   np.int64])
@pytest.mark.parametrize("order", ["C", "F"])
def test_arrays_give_the_json_scene(dtype, order, per_vertex):
    colors = PER_VERTEX if per_vertex else FLAT
    if np.dtype(dtype).kind == "i":
        # Integers: scale everything to whole numbers (a scene in pixels ×8).
        v = np.asarray(VERTS * 8, dtype=dtype, order=order)
        expected_v = VERTS * 8
    else:
        v = np.asarray(VERTS, dtype=dtype, order=order)
        expected_v = VERTS
    c = np.asarray(colors, dtype=np.float64 if np.dtype(dtype).kind == "i" else dtype,
                   order=order)
    assert v.flags["F_CONTIGUOUS" if order == "F" else "C_CONTIGUOUS"]
    if np.dtype(dtype).kind == "i":
        scene = ls.Scene.from_triangles(v, c, 48 * 8, 40 * 8, background=(0.25, 0, 0.5))
        assert np.array_equal(scene.vertices(), expected_v)
        assert np.array_equal(scene.colors(), c if per_vertex else np.repeat(
            c[:, None, :], 3, axis=1))
        return
    scene = ls.Scene.from_triangles(v, c, 48, 40, background=(0.25, 0, 0.5))
    reference = json_scene(colors, per_vertex)
    assert scene == reference
    assert np.array_equal(scene.vertices(), VERTS)
    assert np.array_equal(ls.render(scene).view(np.uint32),
                          ls.render(reference).view(np.uint32))


def test_non_contiguous_views_give_the_same_scene():
    big = np.zeros((N, 3, 6))
    big[:, :, ::2] = VERTS
    view = big[:, :, ::2]
    assert not view.flags["C_CONTIGUOUS"]
    a = ls.Scene.from_triangles(view, FLAT, 48, 40)
    b = ls.Scene.from_triangles(VERTS, FLAT, 48, 40)
    assert a == b


def test_lists_work_too():
    a = ls.Scene.from_triangles(VERTS.tolist(), FLAT.tolist(), 48, 40)
    assert a == ls.Scene.from_triangles(VERTS, FLAT, 48, 40)


def test_a_camera_scene_from_arrays_equals_its_json():
    cam = {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
           "height": 4}
    v = np.array([[[-1, -1, 0], [1, -1, 0], [0, 1, 0]]], dtype=np.float32)
    scene = ls.Scene.from_triangles(v, [[1, 0.5, 0]], 32, 24, camera=cam)
    text = json.dumps({"width": 32, "height": 24, "camera": cam,
                       "triangles": [{"v": v[0].tolist(), "color": [1, 0.5, 0]}]})
    assert scene == ls.Scene.from_json(text)
    assert scene.has_camera


def test_pickle_round_trips_exactly():
    import pickle

    for scene in [ls.builtin("random", 30, 20, count=50),
                  ls.Scene.from_triangles(VERTS, PER_VERTEX, 48, 40),
                  ls.load("builtin:starburst")]:
        again = pickle.loads(pickle.dumps(scene))
        assert again == scene
        assert np.array_equal(ls.render(again).view(np.uint32),
                              ls.render(scene).view(np.uint32))
    with pytest.raises(ls.SceneError):
        ls.Scene.from_bytes(b"not a scene")


def test_arbitrary_doubles_give_the_json_scene_bit_for_bit():
    """Doubles of every magnitude, written to JSON in their shortest round-trip form
    (``repr``), read back as the same bits: the scene equals the one from arrays, and every
    method renders them alike (issue 33: up to 4.5e-17 apart, because the library's JSON
    reader could be an ulp off outside the tests, which enabled exact parsing only through
    a test dependency)."""
    r = np.random.default_rng(7)
    v = r.uniform(-8, 56, size=(40, 3, 3)) * 2.0 ** r.integers(-20, 1, size=(40, 3, 3))
    v[:, :, :2] = r.uniform(-4, 52, size=(40, 3, 2))
    c = r.uniform(0, 1, size=(40, 3, 3)) * 2.0 ** r.integers(-30, 1, size=(40, 3, 3))
    arrays = ls.Scene.from_triangles(v, c, 48, 40)
    text = json.dumps({"width": 48, "height": 40, "triangles": [
        {"v": v[i].tolist(), "colors": c[i].tolist()} for i in range(len(v))]})
    parsed = ls.Scene.from_json(text)
    assert np.array_equal(parsed.vertices().view(np.uint64), v.view(np.uint64))
    assert np.array_equal(parsed.colors().view(np.uint64), c.view(np.uint64))
    for method in ["line", "line:corrected", "line:hybrid", "regular", "point:4", "analytic"]:
        assert np.array_equal(ls.render(arrays, method).view(np.uint32),
                              ls.render(parsed, method).view(np.uint32)), method
