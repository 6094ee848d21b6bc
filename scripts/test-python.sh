#!/usr/bin/env bash
# The Python package's tests: makes a virtual environment under target/ (git-ignored),
# installs maturin, numpy, pytest and dask[distributed] from the package index, builds the
# wheel and the source distribution (scripts/build-wheel.sh: release, the only release
# build; cargo reuses it on the next run), installs the wheel there and, apart, in a fresh
# venv with no Rust toolchain on PATH (a smoke test), and runs the pytest suite
# (python/tests) against the CLI.
# Needs python3 (3.9 or later, with venv) and a Rust toolchain. Called by scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON="${PYTHON:-python3}"
VENV="target/python-venv"
if [ ! -x "$VENV/bin/python" ]; then
  echo "== python: virtual environment $VENV"
  "$PYTHON" -m venv "$VENV"
fi
PY="$VENV/bin/python"
export PATH="$PWD/$VENV/bin:$PATH" # maturin, the build backend, from the environment
echo "== python: pip install maturin numpy pytest dask[distributed]"
"$PY" -m pip install --quiet --disable-pip-version-check --upgrade pip
"$PY" -m pip install --quiet --disable-pip-version-check "maturin>=1.5,<2" numpy pytest "dask[distributed]"
# The CLI the tests compare against: the binary `cargo test --workspace` builds (test profile,
# opt-level 2; the same images bit for bit as a release build, which the tests would catch
# otherwise), so that after scripts/test.sh's cargo test this is no work at all.
echo "== python: cargo build --workspace --bins --profile test (the CLI the tests compare against)"
cargo build --locked --workspace --bins --profile test
echo "== python: the wheel and the source distribution (scripts/build-wheel.sh)"
start=$(date +%s)
bash scripts/build-wheel.sh
wheel=$(ls target/wheels/linesample-*-abi3-*.whl | head -n 1)
# The dependencies of the package and its dask extra came with the line above; this
# (re)installs the package itself from the wheel, whatever version an earlier run left.
"$PY" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheel"
echo "   built and installed in $(( $(date +%s) - start )) s"
# The wheel as a user installs it: a fresh environment with no Rust toolchain on PATH
# (python/tests/wheel_smoke.py checks that cargo is not found), numpy from the index.
echo "== python: the wheel in a fresh venv without cargo on PATH"
rm -rf target/wheel-venv
start=$(date +%s)
env PATH=/usr/local/bin:/usr/bin:/bin "$PYTHON" -m venv target/wheel-venv
env PATH=/usr/local/bin:/usr/bin:/bin target/wheel-venv/bin/python -m pip install --quiet \
  --disable-pip-version-check "$wheel"
echo "   installed in $(( $(date +%s) - start )) s"
env PATH=/usr/local/bin:/usr/bin:/bin target/wheel-venv/bin/python python/tests/wheel_smoke.py
echo "== python: pytest python/tests"
LINESAMPLE_CLI="$PWD/target/debug/linesample" "$PY" -m pytest -q python/tests "$@"
