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

# The npm package: the tarball `npm pack` makes of web/dist (the browser test loads it from
# a plain page through an import map), and its types checked by TypeScript (`--strict`)
# against a use of every export (web/test/types-check.ts). TypeScript comes from the npm
# registry into target/ts (once).
mkdir -p target/web-test
rm -f target/web-test/linesample-*.tgz
echo "== npm pack web/dist"
root=$PWD
tarball=$(cd web/dist && npm pack --silent --pack-destination "$root/target/web-test")
tarball="target/web-test/$tarball"
echo "   $tarball: $(tar -tzf "$tarball" | tr '\n' ' ')"
if [ ! -x target/ts/node_modules/.bin/tsc ]; then
  echo "== installing TypeScript into target/ts"
  npm install --silent --no-save --no-audit --no-fund --prefix target/ts typescript@5
fi
echo "== tsc --strict web/test/types-check.ts against web/dist/linesample.d.ts"
cat > target/web-test/tsconfig.json <<JSON
{"compilerOptions": {"strict": true, "noEmit": true, "target": "es2022", "module": "es2022",
  "moduleResolution": "bundler", "lib": ["es2022", "dom"], "skipLibCheck": false,
  "paths": {"linesample": ["$PWD/web/dist/linesample.d.ts"]}},
 "files": ["$PWD/web/test/types-check.ts"]}
JSON
target/ts/node_modules/.bin/tsc -p target/web-test/tsconfig.json

echo "== browser test ($("$chromium" --version 2>/dev/null || echo chromium))"
"$venv/bin/python" web/test/browser_test.py --dist web/dist --cli target/debug/linesample \
  --out target/web-test --chromium "$chromium" --tarball "$tarball" "$@"
