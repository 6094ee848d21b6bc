#!/usr/bin/env bash
# Every test of the project: formatting, lints (warnings are errors), the libraries' docs,
# unit, integration, golden-image and CLI tests. Installs what it needs (the rustfmt and
# clippy components) on a fresh machine.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1; then
  if [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
  else
    echo "error: cargo not found; install Rust with rustup (https://rustup.rs)" >&2
    exit 1
  fi
fi
if command -v rustup >/dev/null 2>&1; then
  for c in rustfmt clippy; do
    rustup component list --installed 2>/dev/null | grep -q "^$c" || rustup component add "$c"
  done
fi

# Each step is named and timed: `step NAME COMMAND...` prints "== NAME", runs the command,
# and "   NAME: N s"; the total is printed at the end.
started=$SECONDS
step() {
  local name=$1 t=$SECONDS
  shift
  echo "== $name"
  "$@"
  echo "   $name: $((SECONDS - t)) s"
}

step "cargo fmt --check" cargo fmt --all -- --check
step "cargo clippy (-D warnings)" cargo clippy --workspace --all-targets --locked -- -D warnings
# The libraries' docs: warnings are errors (broken links, links to private items).
RUSTDOCFLAGS="-D warnings" step "cargo doc of the libraries" \
  cargo doc --no-deps --locked -p linesample -p linesample-mesh -p linesample-io -p linesample-bench
step "cargo test" cargo test --workspace --locked
# Every crate as a registry would take it (metadata, licence and readme files, versioned path
# dependencies); `--no-verify`: the workspace build above is the build check.
step "cargo package --workspace" cargo package --workspace --no-verify --allow-dirty --quiet
# The Python package (python/): its own venv, build and pytest.
step "python (scripts/test-python.sh)" bash scripts/test-python.sh
step "web page (scripts/test-web.sh)" bash scripts/test-web.sh
echo "== all tests passed in $((SECONDS - started)) s"
