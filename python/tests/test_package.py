"""The installed package: typed (py.typed and stubs for every public name), documented."""

from __future__ import annotations

import ast
import importlib
import pathlib

import linesample as ls

PKG = pathlib.Path(ls.__file__).parent


def stub_names(module):
    tree = ast.parse((PKG / f"{module}.pyi").read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.ImportFrom):
            names.update(a.asname or a.name for a in node.names)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def test_the_package_is_typed():
    assert (PKG / "py.typed").is_file()
    for module in ["__init__", "metrics", "distributed"]:
        mod = importlib.import_module("linesample" if module == "__init__"
                                      else f"linesample.{module}")
        missing = set(mod.__all__) - stub_names(module)
        assert not missing, f"{module}.pyi lacks {sorted(missing)}"


def test_every_public_name_has_a_docstring():
    for module in [ls, ls.metrics, importlib.import_module("linesample.distributed")]:
        for name in module.__all__:
            obj = getattr(module, name)
            if callable(obj):
                assert obj.__doc__ and obj.__doc__.strip(), f"{module.__name__}.{name}"
