//! Criterion: where the time of line sampling goes on the dense random scenes of issue 18,
//! one thread, beside `regular` (the one-sample-per-pixel scanline render) on the same
//! prepared triangles:
//!
//! - `setup`: the frame both share (`Frame::new`: the triangles projected and set up), which
//!   `linesample bench` times with every render and the parts below leave out;
//! - `regular`: one point sample per pixel by scanlines, the baseline of item 2;
//! - `row-spans`: the visible spans of every row, nothing filtered: the visibility work of
//!   one span-based scanline render;
//! - `rows`: every row's spans and its samples cut and filtered, no columns: one image
//!   antialiased along the rows, the paper's "scanline render" of which line sampling does
//!   two and costs "not much more than twice" (§3.2);
//! - `spans`: the visible spans of every row and every column, nothing filtered;
//! - `line`: the whole render (the spans, then every sample cut, filtered and blended).
//!
//! `line / regular ≤ 2.0` as `linesample bench` times it (issue 18, item 2) is
//! `setup + line ≤ 2·(setup + regular)`: it needs `setup + spans`, the two scanline
//! visibility passes, below `2·(setup + regular)` with room left for the filtering.
//! docs/benchmarks.md, "Issue 18, item 2: where line's time goes", has the measured table.
//!
//! `cargo bench -p linesample-bench --bench stages -- --noplot` (all six cases; the 10⁶
//! triangle ones take minutes), or `-- 1e5` for some of them.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use linesample::engine::scanline::{centres::render_regular, render_line_stages};
use linesample::engine::scanline::{LineSetup, Stages};
use linesample::method::placement::Placement;
use linesample::{FilterSpec, Frame};
use linesample_bench::suite::suite;
use std::hint::black_box;

/// The dense cases of `linesample bench --scenes` that item 2 names.
const CASES: [&str; 6] = [
    "random1e4-1024",
    "random1e5-1024",
    "random1e6-1024",
    "random1e4-2048",
    "random1e5-2048",
    "random1e6-2048",
];

fn stages(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let cases = suite();
    let mut group = c.benchmark_group("stages");
    group.sample_size(10);
    for name in CASES {
        let case = cases
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("{name} is a bench case"));
        let scene = case.scene().unwrap_or_else(|e| panic!("{name}: {e}"));
        let spec = FilterSpec::default();
        let frame = Frame::new(&scene, &spec).expect("the default filter");
        let size = (frame.width(), frame.height());
        let setup = LineSetup {
            tris: frame.triangles(),
            filter: frame.filter(),
            placement: Placement::AlongSample,
            background: frame.background(),
        };
        let id = |part: &str| BenchmarkId::new(part, name);
        // The setup every method shares, which `linesample bench` times with each render
        // (`linesample::render` prepares the frame first).
        group.bench_function(id("setup"), |b| {
            b.iter(|| one.install(|| black_box(Frame::new(&scene, &spec))))
        });
        group.bench_function(id("regular"), |b| {
            b.iter(|| {
                one.install(|| black_box(render_regular(setup.tris, size, setup.background, None)))
            })
        });
        for (part, stage) in [
            ("row-spans", Stages::RowSpans),
            ("rows", Stages::Rows),
            ("spans", Stages::Spans),
            ("line", Stages::All),
        ] {
            group.bench_function(id(part), |b| {
                b.iter(|| one.install(|| black_box(render_line_stages(&setup, size, stage))))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, stages);
criterion_main!(benches);
