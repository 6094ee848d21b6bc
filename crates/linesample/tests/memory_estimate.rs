//! The memory budget counts what a render allocates (issue 30 item 4): every method on its
//! default engine and on the pixel engine, on deep, thin, tiling and meshed scenes, is
//! rendered on one thread under a counting allocator, and the most bytes it held at once
//! beyond what was held before must be within `render::memory_estimate` plus the per-thread
//! buffers it does not count (`O(width)` rows and one sample's pieces, given here as
//! [`THREAD_SLACK`]).
//!
//! Unsafe code: a `GlobalAlloc` is an unsafe trait; this one only forwards to the system
//! allocator and counts.
#![allow(unsafe_code)]

use linesample::builtin::{generate, BuiltinOptions};
use linesample::render::memory_estimate;
use linesample::setup::ScreenTriangle;
use linesample::visibility::cap::PieceCap;
use linesample::{Engine, Method, RenderOptions, Scene};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static HELD: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn add(n: usize) {
    let now = HELD.fetch_add(n, Ordering::SeqCst) + n;
    PEAK.fetch_max(now, Ordering::SeqCst);
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        add(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        add(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        HELD.fetch_sub(layout.size(), Ordering::SeqCst);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        // Both blocks may be held at once while the old one is copied.
        add(new);
        let p = unsafe { System.realloc(ptr, layout, new) };
        HELD.fetch_sub(layout.size(), Ordering::SeqCst);
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// What the estimate leaves out, per thread: the setup's batches of screen triangles (two
/// of `PREPARE_CHUNK` a thread, and never more than the scene's triangles), buffers of a
/// few rows of the image (the scanline engine's strip sinks, 64 rows of 12-byte pixels at
/// most, the bands engine's band of 16 rows with its halo: 64 rows of 24 bytes a pixel), a
/// sample's pieces, a footprint's polygons and the thread pool's bookkeeping (256 KiB).
fn thread_slack(scene: &Scene) -> usize {
    let batch = (2 * linesample::setup::PREPARE_CHUNK).min(scene.triangles.len());
    batch * size_of::<ScreenTriangle>() + 64 * 24 * scene.width as usize + (1 << 18)
}

fn builtin(name: &str, side: u32, count: Option<u32>) -> Scene {
    let o = BuiltinOptions {
        width: Some(side),
        height: Some(side),
        count,
        ..Default::default()
    };
    generate(name, &o).unwrap().validate().unwrap()
}

/// `scene` with every triangle moving by `(dx, dy)` over the shutter (issue 31).
fn moving(mut scene: Scene, dx: f64, dy: f64) -> Scene {
    for t in &mut scene.triangles {
        t.v_end = Some(t.v.map(|p| p + glam::DVec3::new(dx, dy, 0.0)));
    }
    scene
}

/// The bytes held at the peak of `f`, above those held before it.
fn peak_of(f: impl FnOnce()) -> usize {
    let before = HELD.load(Ordering::SeqCst);
    PEAK.store(before, Ordering::SeqCst);
    f();
    PEAK.load(Ordering::SeqCst) - before
}

#[test]
fn every_render_stays_within_its_estimate() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let scenes = [
        ("deep 4 000", builtin("deep", 192, Some(4000))),
        ("random 4 000", builtin("random", 160, Some(4000))),
        ("starburst", builtin("starburst", 160, None)),
        ("tiles", builtin("tiles", 96, Some(3))),
        (
            "moving random 120",
            moving(builtin("random", 48, Some(120)), 4.0, 3.0),
        ),
    ];
    // Every method on its default engine, the line methods on the pixel engine too (a
    // grid instead of bands), and a capped line and analytic render (pixel engine, capped
    // buffers).
    let pixel = Some(Engine::Pixel);
    let runs = [
        ("line", None, None),
        ("line", pixel, None),
        ("line", None, PieceCap::new(3)),
        ("line:corrected", None, None),
        ("line:corrected", pixel, None),
        ("line:4", None, None),
        ("line:hybrid", None, None),
        ("line:hybrid", pixel, None),
        ("regular", None, None),
        ("regular", pixel, None),
        ("point:16", None, None),
        ("point:16:grid", None, None),
        ("analytic", None, None),
        ("analytic", None, PieceCap::new(3)),
    ];
    let mut worst = 0.0f64;
    for (name, scene) in &scenes {
        for (m, engine, cap) in runs {
            let method: Method = m.parse().unwrap();
            // The per-pixel line samplers are slow on the deep scene (each sample sorts
            // hundreds of segments); `line` on the pixel engine holds what they hold.
            let slow = m == "line:4" || (m == "line:corrected" && engine.is_some());
            if !(slow && name.starts_with("deep")) {
                let options = RenderOptions {
                    method,
                    engine,
                    max_pieces: cap,
                    ..Default::default()
                };
                let estimate = memory_estimate(scene, &options).total() as usize;
                let mut ran = false;
                let peak = pool.install(|| {
                    peak_of(|| ran = linesample::render(scene, &options, None).is_ok())
                });
                if !ran {
                    continue; // a pairing the renderer refuses
                }
                let bound = estimate + thread_slack(scene);
                worst = worst.max(peak as f64 / bound as f64);
                eprintln!(
                    "{name} {m} {engine:?} {cap:?}: {peak} / {estimate} + {}",
                    thread_slack(scene)
                );
                assert!(
                    peak <= bound,
                    "{name}, {m} on {engine:?} (cap {cap:?}): held {peak} B, estimated \
                     {estimate} B + {} B per thread",
                    thread_slack(scene)
                );
            }
        }
    }
    eprintln!("the most held against its bound: {worst:.2}");
}
