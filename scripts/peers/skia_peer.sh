#!/bin/sh
# tiny-skia beside linesample: time at equal RMSE against `analytic`, box filter, one
# thread each. The comparison is the Rust example
# crates/linesample-bench/examples/skia_peer.rs (its doc comment states the method);
# arguments pass through, e.g. --scenes fig5,fig6,dense --scales 1,2,4,8 --runs 3.
set -eu
cd "$(dirname "$0")/../.."
exec cargo run --release --locked -q -p linesample-bench --example skia_peer -- "$@"
