"""The installed wheel without a Rust toolchain (scripts/test-python.sh runs it in a fresh
venv with only the system's bin folders on PATH): it imports, renders, saves and refuses a
bad argument with its typed error. Not a pytest module (no test_ prefix): it runs alone, and
exits non-zero on a failure."""

import os
import shutil
import sys
import tempfile

assert shutil.which("cargo") is None and shutil.which("rustc") is None, "a Rust toolchain is on PATH"

import linesample as ls  # noqa: E402

assert "site-packages" in ls.__file__, ls.__file__
img = ls.render(ls.builtin("starburst", 64, 48), "line")
assert img.shape == (48, 64, 3) and img.dtype.name == "float32", (img.shape, img.dtype)
assert 0.05 < float(img.mean()) < 0.95, img.mean()
with tempfile.TemporaryDirectory() as d:
    for name in ["s.png", "s.exr"]:
        ls.save(os.path.join(d, name), img)
        assert os.path.getsize(os.path.join(d, name)) > 100, name
    assert ls.read_exr(os.path.join(d, "s.exr")).tolist() == img.tolist()
try:
    ls.render(ls.builtin("edge", 8, 8), "bogus")
except ls.MethodError as e:
    assert "unknown method 'bogus'" in str(e), e
else:
    sys.exit("an unknown method was accepted")
print(f"wheel smoke test: ok ({ls.__file__})")
