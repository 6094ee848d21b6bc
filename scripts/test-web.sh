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

echo "== cargo build --profile test -p linesample-cli (the PNGs the page must equal; the profile cargo test built it with)"
cargo build --profile test --locked -p linesample-cli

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
