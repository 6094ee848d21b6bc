#!/usr/bin/env bash
# Builds the web page into web/dist/: the renderer compiled to WebAssembly
# (crates/linesample-wasm), wrapped by wasm-bindgen, and the page's own files from web/.
# Installs what it needs on a fresh machine: the wasm32-unknown-unknown target (rustup) and
# wasm-bindgen-cli at exactly the wasm-bindgen version in Cargo.lock (built from source into
# target/tools, once). Serve the result with `python3 -m http.server -d web/dist`; it is
# also the npm package (`npm pack web/dist`: linesample.js, its types, the module).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1 && [ -x "$HOME/.cargo/bin/cargo" ]; then
  export PATH="$HOME/.cargo/bin:$PATH"
fi
if command -v rustup >/dev/null 2>&1; then
  rustup target list --installed | grep -qx wasm32-unknown-unknown ||
    rustup target add wasm32-unknown-unknown
fi

# wasm-bindgen-cli must be the version of the wasm-bindgen crate the module was built with.
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
tools="${LINESAMPLE_TOOLS:-$PWD/target/tools}"  # where wasm-bindgen-cli is installed when missing
bindgen=""
for b in "$(command -v wasm-bindgen || true)" "$HOME/.cargo/bin/wasm-bindgen" "$tools/bin/wasm-bindgen"; do
  if [ -n "$b" ] && [ -x "$b" ] && [ "$("$b" --version 2>/dev/null)" = "wasm-bindgen $version" ]; then
    bindgen="$b"
    break
  fi
done
if [ -z "$bindgen" ]; then
  echo "== installing wasm-bindgen-cli $version into $tools (once; a few minutes)"
  # Only the wasm-bindgen binary, without TLS (the default features add rustls, for the
  # test runner's downloads): measured here, 4 min instead of about 15. --locked first, for
  # the dependencies the release was tested with; the registry here may lack one of them
  # (webpki-roots 1.0.11 was missing), and then the newest compatible ones.
  args=(wasm-bindgen-cli --version "=$version" --no-default-features --bin wasm-bindgen --root "$tools")
  cargo install "${args[@]}" --locked || cargo install "${args[@]}"
  bindgen="$tools/bin/wasm-bindgen"
fi

echo "== cargo build -p linesample-wasm (wasm32-unknown-unknown, release)"
cargo build --release --locked -p linesample-wasm --target wasm32-unknown-unknown

dist=web/dist
rm -rf "$dist"
mkdir -p "$dist"
# The generated glue is linesample_glue.js; web/linesample.js, the API, imports it. The
# module is renamed linesample.wasm, which linesample.js loads next to itself.
"$bindgen" --target web --no-typescript --out-dir "$dist" --out-name linesample_glue \
  target/wasm32-unknown-unknown/release/linesample_wasm.wasm
mv "$dist/linesample_glue_bg.wasm" "$dist/linesample.wasm"
cp web/index.html web/style.css web/app.js web/worker.js web/linesample.js "$dist/"
# The npm package's own files (`npm pack web/dist` packs the API, its types and the module;
# package.json's `files` leaves the page out).
cp web/package.json web/linesample.d.ts web/README.md "$dist/"
echo "built $dist: $(ls "$dist" | tr '\n' ' ')($(stat -c %s "$dist/linesample.wasm") bytes of wasm)"
