#!/usr/bin/env bash
# The web page's test in a real browser (web/test/browser_test.py): builds web/dist
# (scripts/build-web.sh) and the CLI, whose PNGs the page's renders must equal, and runs
# headless Chromium through Playwright. Installs what it needs on a fresh machine: Debian's
# chromium (apt; no browser download) and a virtual environment with Playwright for Python
# (target/web-venv, pinned in web/test/requirements.txt). Failure screenshots go to
# target/web-test/. `--screenshots DIR` also saves the page's screenshots (docs/images).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
  export PATH="$HOME/.cargo/bin:$PATH"
fi

bash scripts/build-web.sh

# The CLI as `cargo test --workspace` builds it (target/debug/linesample, the same profile and
# features), so that after scripts/test.sh's tests this builds nothing.
echo "== cargo test --workspace --no-run (the CLI, whose PNGs the page must equal)"
cargo test --workspace --locked --no-run
echo "== cargo doc -p linesample-wasm (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --locked -p linesample-wasm

chromium=$(command -v chromium || true)
if [ -z "$chromium" ]; then
  echo "== installing chromium (Debian package)"
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q chromium
  chromium=$(command -v chromium)
fi

venv=target/web-venv
if ! "$venv/bin/python" -c 'import playwright, png' 2>/dev/null; then
  echo "== installing Playwright for Python into $venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q -r web/test/requirements.txt
fi

echo "== browser test ($("$chromium" --version 2>/dev/null || echo chromium))"
"$venv/bin/python" web/test/browser_test.py --dist web/dist --cli target/debug/linesample \
  --out target/web-test --chromium "$chromium" "$@"
