"""Images from Python equal the CLI's, bit for bit: several scenes (built-ins, a JSON
camera scene, an OBJ mesh under several views, a glTF and a GLB file), every method, the three samplers, other filters
and engines. The CLI writes 32-bit float EXR (the rendered values exactly); Python renders
to arrays, compared with np.array_equal on the float32 bits. Also save() writes the same
file bytes as the CLI for EXR and PNG."""

from __future__ import annotations

import json

import numpy as np
import pytest

import linesample as ls
from conftest import REPO

GLTF = REPO / "fuzz" / "corpus" / "fuzz_gltf"

METHODS = [
    ("line", {}),
    ("line:corrected", {}),
    ("regular", {}),
    ("point", {}),
    ("point", {"spp": 9, "sampler": "random", "seed": 7}),
    ("point:4:random", {}),
    ("point", {"spp": 16, "sampler": "grid"}),
    ("point:4:grid", {}),
    ("analytic", {}),
]

OBJ_CUBE = """v -1 -1 -1
v 1 -1 -1
v 1 1 -1
v -1 1 -1
v -1 -1 1
v 1 -1 1
v 1 1 1
v -1 1 1
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 4 8 7
f 4 7 3
f 1 5 8
f 1 8 4
f 2 3 7
f 2 7 6
"""

CAMERA_SCENE = {
    "width": 40,
    "height": 30,
    "background": [0.1, 0.2, 0.3],
    "camera": {"type": "perspective", "eye": [0.3, 0.4, 4], "target": [0, 0, 0],
               "up": [0, 1, 0], "fov_y_deg": 40},
    "triangles": [
        {"v": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]], "color": [1, 0.5, 0.25]},
        {"v": [[-1.5, 0, -1], [1.5, 0.2, -1], [0, -1.5, 0.5]],
         "colors": [[0, 1, 0], [0, 0, 1], [1, 1, 1]]},
    ],
}


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


def cli_args(method, opts):
    args = ["--method", method]
    for k in ("spp", "sampler", "seed"):
        if k in opts:
            args += [f"--{k}", opts[k]]
    return args


def sources(tmp_path):
    """(CLI source args, the same scene from Python)."""
    obj = tmp_path / "cube.obj"
    obj.write_text(OBJ_CUBE)
    js = tmp_path / "camera.json"
    js.write_text(json.dumps(CAMERA_SCENE))
    return [
        (["builtin:starburst", "--width", 40, "--height", 32], ls.builtin("starburst", 40, 32)),
        (["builtin:comb", "--width", 36, "--height", 24, "--offset", 0.3],
         ls.builtin("comb", 36, 24, offset=0.3)),
        (["builtin:random", "--width", 32, "--height", 32, "--count", 40],
         ls.builtin("random", 32, 32, count=40)),
        ([js], ls.load(js)),
        ([obj, "--width", 40, "--height", 32, "--eye", "2,1.5,3", "--fit", "--shade",
          "headlight"],
         ls.load(obj, 40, 32, eye=(2, 1.5, 3), fit=True, shade="headlight")),
        ([obj, "--width", 32, "--height", 32, "--cull", "--camera", "orthographic"],
         ls.load(obj, 32, 32, cull=True, camera="orthographic")),
        ([GLTF / "embedded.gltf", "--width", 32, "--height", 24, "--shade", "headlight"],
         ls.load(GLTF / "embedded.gltf", 32, 24, shade="headlight")),
        (["builtin:checker", "--width", 20, "--height", 16, "--scale", 1.5],
         ls.builtin("checker", 20, 16, scale=1.5)),
        ([GLTF / "binary.glb", "--width", 30, "--height", 30, "--fov", 30],
         ls.load(GLTF / "binary.glb", 30, 30, fov=30)),
    ]


def test_every_method_on_every_scene_equals_the_cli(tmp_path, run_cli):
    compared = 0
    for k, (args, scene) in enumerate(sources(tmp_path)):
        frame = ls.prepare(scene)
        for method, opts in METHODS:
            out = tmp_path / f"s{k}_{method.replace(':', '-')}_{len(opts)}.exr"
            run_cli("render", *args, *cli_args(method, opts), "-o", out, "--quiet")
            expected = ls.read_exr(out)
            got = frame.render(method, **opts)
            assert got.shape == expected.shape
            assert np.array_equal(bits(got), bits(expected)), (
                f"{args[0]} {method} {opts}: largest difference "
                f"{np.abs(got - expected).max()}"
            )
            # render() is prepare() + Frame.render(): the same bits.
            assert np.array_equal(bits(ls.render(scene, method, **opts)), bits(got))
            compared += 1
    assert compared == 9 * len(METHODS)


@pytest.mark.parametrize(
    "filter_args, filter_kw, method, engine",
    [
        (["--filter", "box"], {"filter": "box"}, "line", None),
        (["--filter", "tent"], {"filter": "tent"}, "analytic", None),
        (["--filter", "mitchell"], {"filter": "mitchell"}, "point", None),
        (["--sigma", 0.4, "--radius", 1.2], {"sigma": 0.4, "radius": 1.2}, "line", "pixel"),
        ([], {}, "line:corrected", "pixel"),
        ([], {}, "regular", "pixel"),
    ],
)
def test_filters_and_engines_equal_the_cli(tmp_path, run_cli, filter_args, filter_kw, method,
                                           engine):
    out = tmp_path / "x.exr"
    eng = ["--engine", engine] if engine else []
    run_cli("render", "builtin:checker", "--width", 40, "--height", 32, "--method", method,
            *filter_args, *eng, "-o", out)
    got = ls.render(ls.builtin("checker", 40, 32), method, engine=engine, **filter_kw)
    assert np.array_equal(bits(got), bits(ls.read_exr(out)))


@pytest.mark.parametrize("ext", ["exr", "png"])
def test_save_writes_the_cli_s_bytes(tmp_path, run_cli, ext):
    cli_out = tmp_path / f"cli.{ext}"
    py_out = tmp_path / f"py.{ext}"
    run_cli("render", "builtin:starburst", "--width", 48, "--height", 40, "-o", cli_out)
    image = ls.render(ls.builtin("starburst", 48, 40))
    ls.save(py_out, image)
    assert py_out.read_bytes() == cli_out.read_bytes()
    if ext == "png":
        assert ls.png_bytes(image) == cli_out.read_bytes()


def test_scene_json_text_loads_as_the_cli_loads_the_file(tmp_path, run_cli):
    """`linesample scene` prints a built-in's JSON; Scene.from_json of that text is the scene
    the CLI renders from the file (the same image, bit for bit), and load() of the file is
    the same scene. (The printed JSON is not the generator's exact floats, so it is not
    compared with builtin() itself.)"""
    text = run_cli("scene", "tiles", "--width", 30, "--height", 20, "--count", 7).stdout
    path = tmp_path / "tiles.json"
    path.write_text(text)
    scene = ls.Scene.from_json(text)
    assert scene == ls.load(path)
    out = tmp_path / "tiles.exr"
    run_cli("render", path, "-o", out)
    assert np.array_equal(bits(ls.render(scene)), bits(ls.read_exr(out)))
    # to_json() of a pixel-space scene parses back to the same scene
    assert ls.Scene.from_json(scene.to_json()) == scene


def test_the_image_is_the_same_at_every_thread_count():
    scene = ls.builtin("starburst", 64, 64)
    for method in ["line", "point:4:random", "analytic", "regular"]:
        images = [ls.render(scene, method, threads=t) for t in (1, 2, 3, None)]
        for im in images[1:]:
            assert np.array_equal(bits(im), bits(images[0])), method


def test_the_array_is_handed_over_without_a_copy():
    """The array's memory is the renderer's buffer: numpy does not own it (its base is the
    Rust allocation's holder), it is writeable, float32, C order, (H, W, 3)."""
    im = ls.render(ls.builtin("edge", 20, 10))
    assert im.shape == (10, 20, 3) and im.dtype == np.float32
    assert im.flags["C_CONTIGUOUS"] and im.flags["WRITEABLE"]
    assert not im.flags["OWNDATA"] and im.base is not None


# ---- motion blur (issue 31)


@pytest.mark.parametrize("method", ["line", "line:corrected", "point:16", "regular"])
def test_moving_scenes_equal_the_cli_s(tmp_path, run_cli, method):
    out = tmp_path / "spin.exr"
    run_cli("render", "builtin:spin", "--width", 40, "--height", 40, "--method", method,
            "-o", out, "--quiet")
    scene = ls.builtin("spin", 40, 40)
    assert np.array_equal(bits(ls.render(scene, method)), bits(ls.read_exr(out)))


def test_vertices_end_moves_triangles_as_v_end_does(tmp_path, run_cli):
    v = np.array([[[2, 2, 0], [14, 3, 0], [5, 12, 0]]], dtype=float)
    end = v + [6, 1, 0]
    scene = ls.Scene.from_triangles(v, [[1, 0.5, 0.25]], 24, 16, vertices_end=end)
    text = json.dumps({"width": 24, "height": 16, "triangles": [
        {"v": v[0].tolist(), "v_end": end[0].tolist(), "color": [1, 0.5, 0.25]}]})
    path = tmp_path / "moving.json"
    path.write_text(text)
    out = tmp_path / "moving.exr"
    run_cli("render", path, "--method", "line:corrected", "-o", out, "--quiet")
    assert np.array_equal(bits(ls.render(scene, "line:corrected")), bits(ls.read_exr(out)))
    still = ls.Scene.from_triangles(v, [[1, 0.5, 0.25]], 24, 16)
    assert not np.array_equal(ls.render(scene), ls.render(still))
    with pytest.raises(ls.SceneError, match="vertices_end: expected shape"):
        ls.Scene.from_triangles(v, [[1, 0.5, 0.25]], 24, 16, vertices_end=end[:, :2])
    with pytest.raises(ls.SceneError, match="vertices_end: triangle 0 is not finite"):
        ls.Scene.from_triangles(v, [[1, 0.5, 0.25]], 24, 16, vertices_end=end * np.nan)


def test_a_shuttered_animation_equals_the_cli_s(tmp_path, run_cli):
    out = tmp_path / "frames"
    run_cli("animate", "builtin:comb-slide", "--frames", 2, "--width", 24, "--height", 16,
            "--shutter", 0.5, "--format", "exr", "-o", out, "--quiet")
    anim = ls.Animation.load("builtin:comb-slide", frames=2, width=24, height=16)
    blurred = anim.with_shutter(0.5)
    assert blurred.shutter == 0.5 and anim.shutter is None
    for i in range(2):
        expected = ls.read_exr(out / f"frame-{i:04d}.exr")
        assert np.array_equal(bits(ls.render(blurred.frame(i))), bits(expected))
    import pickle
    assert pickle.loads(pickle.dumps(blurred)) == blurred
    with pytest.raises(ls.SceneError, match="shutter: must be in"):
        anim.with_shutter(1.5)
