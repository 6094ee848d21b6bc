#!/usr/bin/env bash
# The Python package's tests: makes a virtual environment under target/ (git-ignored),
# installs maturin, numpy, pytest and dask[distributed] from the package index, builds and
# installs ./python with its dask extra (release, once; cargo reuses it on the next run),
# builds the CLI the tests compare against, and runs the pytest suite (python/tests).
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
echo "== python: cargo build --release -p linesample-cli (the CLI the tests compare against)"
cargo build --release --locked -p linesample-cli
echo "== python: pip install ./python[dask] (maturin, release)"
start=$(date +%s)
# The dependencies of the package and its dask extra came with the line above; this builds
# and (re)installs the package itself, whatever version an earlier run left.
"$PY" -m pip install --quiet --disable-pip-version-check --no-build-isolation \
  --force-reinstall --no-deps "./python[dask]"
echo "   built and installed in $(( $(date +%s) - start )) s"
echo "== python: pytest python/tests"
LINESAMPLE_CLI="$PWD/target/release/linesample" "$PY" -m pytest -q python/tests "$@"
