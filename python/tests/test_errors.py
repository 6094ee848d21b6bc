"""Bad input from Python: a linesample.Error of the right class (also a ValueError or an
OSError), with the CLI's message where the CLI refuses the same thing (the CLI's `--flag: `
prefix is the Python argument's `flag: `), never a crash."""

from __future__ import annotations

import math

import numpy as np
import pytest

import linesample as ls
from conftest import cli_error

SCENE = ls.builtin("starburst", 24, 20)
V = np.array([[[0, 0, 0], [10, 0, 0], [0, 10, 0]]], dtype=np.float64)
C = np.array([[1, 1, 1]], dtype=np.float64)


def test_the_hierarchy():
    for cls, builtin in [(ls.SceneError, ValueError), (ls.FilterError, ValueError),
                         (ls.MethodError, ValueError), (ls.ImageError, ValueError),
                         (ls.ArgumentError, ValueError), (ls.FormatError, OSError)]:
        assert issubclass(cls, ls.Error) and issubclass(cls, builtin)


# ---- MethodError


@pytest.mark.parametrize("args, kwargs", [
    (["--method", "bogus"], {"method": "bogus"}),
    (["--method", "point:0"], {"method": "point:0"}),
    (["--method", "line", "--engine", "bands"], {"method": "line", "engine": "bands"}),
    (["--method", "line:corrected", "--filter", "box"],
     {"method": "line:corrected", "filter": "box"}),
])
def test_method_errors_have_the_cli_s_message(run_cli, tmp_path, args, kwargs):
    expected = cli_error(run_cli, "render", "builtin:starburst", "--width", 24, "--height", 20,
                         *args, "-o", tmp_path / "x.png")
    with pytest.raises(ls.MethodError) as e:
        ls.render(SCENE, **kwargs)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == expected.replace("--", "", 1) if expected.startswith("--") \
        else str(e.value) == expected


def test_an_unknown_sampler_has_the_library_s_message():
    # (The CLI's argument parser refuses it before the library sees it.)
    with pytest.raises(ls.MethodError) as e:
        ls.render(SCENE, "point", sampler="sobol")
    assert str(e.value) == "sampler: unknown sampler 'sobol' (expected stratified, random or grid)"


def test_a_non_string_method_is_a_method_error():
    with pytest.raises(ls.MethodError, match="method"):
        ls.render(SCENE, method=3)


# ---- FilterError


@pytest.mark.parametrize("args, kwargs", [
    (["--sigma", "-1"], {"sigma": -1}),
    (["--radius", "0"], {"radius": 0}),
    (["--filter", "box", "--radius", "-2"], {"filter": "box", "radius": -2}),
])
def test_filter_errors_have_the_cli_s_message(run_cli, tmp_path, args, kwargs):
    expected = cli_error(run_cli, "render", "builtin:starburst", *args, "-o",
                         tmp_path / "x.png")
    with pytest.raises(ls.FilterError) as e:
        ls.render(SCENE, **kwargs)
    assert str(e.value) == expected


def test_an_unknown_filter_and_nan_sigma_are_filter_errors():
    with pytest.raises(ls.FilterError, match="filter"):
        ls.prepare(SCENE, "lanczos")
    with pytest.raises(ls.FilterError, match="sigma"):
        ls.prepare(SCENE, sigma=math.nan)


# ---- SceneError


def test_an_unknown_builtin_has_the_cli_s_message(run_cli, tmp_path):
    expected = cli_error(run_cli, "render", "builtin:nope", "-o", tmp_path / "x.png")
    with pytest.raises(ls.SceneError) as e:
        ls.builtin("nope")
    assert str(e.value) == expected


def test_view_options_on_a_builtin_have_the_cli_s_message(run_cli, tmp_path):
    expected = cli_error(run_cli, "render", "builtin:edge", "--fit", "-o", tmp_path / "x.png")
    with pytest.raises(ls.SceneError) as e:
        ls.load("builtin:edge", fit=True)
    assert str(e.value) == expected


def test_a_too_large_size_has_the_cli_s_message(run_cli, tmp_path):
    expected = cli_error(run_cli, "render", "builtin:edge", "--width", 40000, "-o",
                         tmp_path / "x.png")
    with pytest.raises(ls.SceneError) as e:
        ls.builtin("edge", 40000)
    assert str(e.value) == expected


@pytest.mark.parametrize("vertices, colors, match", [
    (np.zeros((2, 3)), C, "vertices: expected shape"),
    (np.zeros((1, 3, 2)), C, "vertices: expected shape"),
    (V, np.ones((2, 3)), "colors: expected shape"),
    (V, np.ones((1, 4)), "colors: expected shape"),
    (np.where(np.arange(9).reshape(1, 3, 3) == 4, np.nan, V), C, "vertices: triangle 0 is not finite"),
    (np.full_like(V, np.inf), C, "vertices: triangle 0 is not finite"),
    (V, [[1, np.nan, 0]], "colors: triangle 0 is not finite"),
    (V.astype(str), C, "vertices: expected real numbers"),
    ([[["a", 1, 2]] * 3], C, "vertices: expected real numbers"),
    ([[[1, 2], [3]]], C, "vertices: not an array of numbers"),
    (V.astype(complex), C, "vertices: expected real numbers"),
    (V, np.array([[True, False, True]]), "colors: expected real numbers"),
    (V, [[-1, 0, 0]], "triangles\\[0\\].color: colour .* has a negative component"),
    (np.zeros((1, 3, 3)), C, "triangles\\[0\\]"),  # degenerate: the library's validation
])
def test_bad_arrays_are_scene_errors_naming_the_argument(vertices, colors, match):
    with pytest.raises(ls.SceneError, match=match) as e:
        ls.Scene.from_triangles(vertices, colors, 16, 16)
    assert isinstance(e.value, ValueError)


@pytest.mark.parametrize("kw, match", [
    ({"width": -1}, "width"), ({"width": 0}, "width"), ({"height": -5}, "height"),
    ({"width": 2.5}, "width"), ({"width": "10"}, "width"), ({"height": 2**40}, "height"),
    ({"width": True}, "width"), ({"background": (1, 2)}, "background"),
    ({"background": (0, math.nan, 0)}, "background"), ({"camera": "perspective"}, "camera"),
    ({"camera": {"type": "fisheye"}}, "camera"),
])
def test_bad_sizes_and_options_are_scene_errors(kw, match):
    args = {"width": 16, "height": 16, **kw}
    with pytest.raises(ls.SceneError, match=match):
        ls.Scene.from_triangles(V, C, **args)


def test_bad_load_options_are_scene_errors():
    with pytest.raises(ls.SceneError, match="width"):
        ls.builtin("edge", -3)
    with pytest.raises(ls.SceneError, match="eye"):
        ls.load("builtin:edge", eye=(1, 2))
    with pytest.raises(ls.SceneError, match="shade"):
        ls.load("builtin:edge", shade="phong")
    with pytest.raises(ls.SceneError, match="angle"):
        ls.builtin("edge", angle=math.inf)
    with pytest.raises(TypeError, match="angel"):
        ls.builtin("edge", angel=3)


# ---- FormatError


def test_a_missing_file_has_the_cli_s_message(run_cli, tmp_path):
    missing = tmp_path / "missing.json"
    expected = cli_error(run_cli, "render", missing, "-o", tmp_path / "x.png")
    with pytest.raises(ls.FormatError) as e:
        ls.load(missing)
    assert isinstance(e.value, OSError)
    assert str(e.value) == expected


def test_a_malformed_obj_has_the_cli_s_message(run_cli, tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    expected = cli_error(run_cli, "render", bad, "-o", tmp_path / "x.png")
    with pytest.raises(ls.FormatError) as e:
        ls.load(bad)
    assert str(e.value) == expected


def test_an_unsupported_output_has_the_cli_s_message(run_cli, tmp_path):
    out = tmp_path / "x.bmp"
    expected = cli_error(run_cli, "render", "builtin:edge", "-o", out)
    with pytest.raises(ls.FormatError) as e:
        ls.save(out, ls.render(ls.builtin("edge", 8, 8)))
    assert str(e.value) == expected


def test_a_missing_folder_is_a_format_error(tmp_path):
    with pytest.raises(ls.FormatError, match="does not exist"):
        ls.save(tmp_path / "no" / "x.png", np.zeros((2, 2, 3), np.float32))
    with pytest.raises(ls.FormatError, match="cannot read"):
        ls.read_exr(tmp_path / "nothing.exr")


# ---- ImageError and ArgumentError


@pytest.mark.parametrize("image", [np.zeros((4, 4)), np.zeros((4, 4, 4)), np.zeros((0, 4, 3)),
                                   np.array([["a"]]), [[1, 2], [3]]])
def test_bad_images_are_image_errors(tmp_path, image):
    with pytest.raises(ls.ImageError, match="image"):
        ls.save(tmp_path / "x.png", image)


@pytest.mark.parametrize("image, match", [
    (np.full((2, 2, 3), 128, np.uint8), "dtype uint8"),
    ([[[0, 1, 2]]], "dtype int"),
    (np.array([[[0.5, np.nan, 0.5]]], np.float32), r"pixel \(row 0, column 0\) channel 1 is nan"),
    (np.array([[[0.5, 0.5, np.inf]]]), "channel 2 is inf"),
])
def test_images_to_write_are_finite_linear_floats(tmp_path, image, match):
    """A uint8 128 was written as white and NaN as black (issue 33)."""
    with pytest.raises(ls.ImageError, match=match):
        ls.save(tmp_path / "x.png", image)
    with pytest.raises(ls.ImageError, match=match):
        ls.png_bytes(image)
    assert not (tmp_path / "x.png").exists()


def test_images_of_different_sizes_cannot_be_compared():
    with pytest.raises(ls.ImageError, match="sizes differ"):
        ls.metrics.rmse(np.zeros((4, 4, 3)), np.zeros((4, 5, 3)))
    with pytest.raises(ls.ImageError, match="at least"):
        ls.metrics.ssim(np.zeros((4, 4, 3)), np.zeros((4, 4, 3)))


@pytest.mark.parametrize("kw, match", [({"threads": -1}, "threads"),
                                       ({"threads": 1.5}, "threads"),
                                       ({"seed": -1}, "seed"), ({"seed": "x"}, "seed")])
def test_bad_render_arguments_are_argument_errors(kw, match):
    with pytest.raises(ls.ArgumentError, match=match):
        ls.render(SCENE, **kw)


def test_a_frame_out_of_range_is_an_argument_error():
    anim = ls.Animation.load("builtin:comb-slide", frames=3, width=16, height=12)
    with pytest.raises(ls.ArgumentError, match="frame 3"):
        anim.frame(3)


# ---- Messages in every front end's words (issue 33 item 8)

FLAG = __import__("re").compile(r"(?<!-)--[a-z{]")


@pytest.mark.parametrize("call, cli_args", [
    (lambda: ls.builtin("edge", 0, 8), ["--width", 0, "--height", 8]),
    (lambda: ls.builtin("edge", 100000, 8), ["--width", 100000, "--height", 8]),
    (lambda: ls.builtin("edge", 8, 2**40), None),
    (lambda: ls.builtin("edge", 8, 8, scale=0), ["--width", 8, "--height", 8, "--scale", 0]),
    (lambda: ls.builtin("starburst", 8, 8, count=0), ["--width", 8, "--height", 8, "--count", 0]),
    (lambda: ls.builtin("edge", 8, 8, angle=math.inf), None),
    (lambda: ls.render(SCENE, engine="nope"), None),
    (lambda: ls.render(SCENE, filter="box", sigma=0.3), ["--filter", "box", "--sigma", 0.3]),
    (lambda: ls.prepare(SCENE).render("point", spp=0), None),
    (lambda: ls.prepare(SCENE).render("point", spp=2**33), None),
])
def test_messages_name_options_not_cli_flags_with_true_ranges(run_cli, tmp_path, call, cli_args):
    # They named --width/--height, --scale, --count and --sigma, said "1..=4294967295" where
    # the limit is 32768, and listed the engines without subrows.
    with pytest.raises(ls.Error) as e:
        call()
    message = str(e.value)
    assert not FLAG.search(message), message
    assert "4294967295" not in message, message
    if cli_args is not None:
        scene = "builtin:starburst" if "--count" in cli_args or "--filter" in cli_args else "builtin:edge"
        expected = cli_error(run_cli, "render", scene, *cli_args, "-o", tmp_path / "x.png")
        assert message == expected


def test_the_sides_and_engines_are_stated_as_the_core_states_them():
    with pytest.raises(ls.SceneError) as e:
        ls.builtin("edge", 0, 8)
    assert str(e.value) == "width: must be between 1 and 32768, got 0"
    with pytest.raises(ls.MethodError) as e:
        ls.render(SCENE, engine="nope")
    assert "(expected scanline, subrows, bands or pixel)" in str(e.value)
    with pytest.raises(ls.MethodError) as e:
        ls.prepare(SCENE).render("point", spp=2**33)
    assert str(e.value) == f"spp: must be at most {2**20}, got {2**33}"
