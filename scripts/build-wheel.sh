#!/usr/bin/env bash
# The Python package as a user installs it: an abi3 wheel for this platform (one wheel for
# every CPython >= 3.9) and a source distribution, into target/wheels/. maturin chooses the
# most portable platform tag its bundled auditwheel check allows (a manylinux tag when the
# extension links nothing newer than that glibc), offline. Needs maturin (pip install
# "maturin>=1.5,<2") and a Rust toolchain; the wheel then installs without either:
#   pip install target/wheels/linesample-*-abi3-*.whl
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
  export PATH="$HOME/.cargo/bin:$PATH"
fi
maturin=${MATURIN:-maturin}
rm -f target/wheels/linesample-*
"$maturin" build --quiet --release --locked -m python/Cargo.toml --out target/wheels
"$maturin" sdist -m python/Cargo.toml --out target/wheels
ls -l target/wheels/linesample-*
