//! Criterion: tiny-skia's antialiased path fill beside linesample's line sampling and
//! regular sampling, on the same 2D triangles at the same size, one thread each.
//!
//! `cargo bench -p linesample-bench --bench fill` (add `-- --warm-up-time 1
//! --measurement-time 3` for a shorter run).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use linesample::{Engine, Method, RenderOptions};
use linesample_bench::{scene, SkiaScene};
use std::hint::black_box;

fn fill(c: &mut Criterion) {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let mut group = c.benchmark_group("fill");
    group.sample_size(10);
    for name in ["starburst", "comb"] {
        for size in [512u32, 2048] {
            let s = scene(name, size);
            let skia = SkiaScene::new(&s);
            let id = |m: &str| BenchmarkId::new(m, format!("{name}-{size}"));
            group.bench_function(id("tiny-skia"), |b| b.iter(|| black_box(skia.render())));
            for (m, method) in [("line", Method::Line), ("regular", Method::Regular)] {
                let opts = RenderOptions {
                    method,
                    engine: Some(Engine::Scanline),
                    ..Default::default()
                };
                group.bench_function(id(m), |b| {
                    b.iter(|| one.install(|| black_box(linesample::render(&s, &opts, None))))
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, fill);
criterion_main!(benches);
