//! The engine table: refusals at construction, defaults, and the frame shared by methods.

use super::*;
use crate::builtin::{generate, BuiltinOptions};
use crate::engine::scanline::centres::render_regular;
use crate::filter::{FilterKind, FilterSpec};
use crate::scene::{Scene, TriangleDesc};
use crate::setup::prepare;
use crate::testutil::scene_2d;
use std::sync::atomic::{AtomicU64, Ordering};

fn starburst() -> Scene {
    builtin_scene("starburst", 24, 20, None)
}

/// The `deep` built-in: `count` large sloped triangles over a `w × h` image.
fn deep_scene(count: u32, w: u32, h: u32) -> Scene {
    builtin_scene("deep", w, h, Some(count))
}

/// The built-in scene `name` at `w × h`, with its count if given.
fn builtin_scene(name: &str, w: u32, h: u32, count: Option<u32>) -> Scene {
    let o = BuiltinOptions {
        width: Some(w),
        height: Some(h),
        count,
        ..Default::default()
    };
    generate(name, &o).unwrap().validate().unwrap()
}

fn point(spp: u32) -> Method {
    Method::Point {
        spp,
        sampler: Sampler::Stratified,
    }
}

/// The grid pattern, which the `subrows` engine runs.
fn grid(spp: u32) -> Method {
    Method::Point {
        spp,
        sampler: Sampler::Grid,
    }
}

#[test]
fn every_method_has_a_default_engine_that_runs_it() {
    for m in [
        Method::Line,
        Method::LineCorrected,
        Method::Regular,
        point(16),
        grid(16),
        Method::Analytic,
    ] {
        let e = Engine::default_for(m);
        assert!(e.runs(m), "{m} on {}", e.name());
    }
    assert_eq!(Engine::default_for(Method::Line), Engine::Scanline);
    assert_eq!(Engine::default_for(Method::Analytic), Engine::Pixel);
    assert_eq!(Engine::default_for(point(4)), Engine::Bands);
}

#[test]
fn an_engine_that_does_not_run_a_method_is_refused_at_construction() {
    let frame = Frame::new(&starburst(), &FilterSpec::default()).unwrap();
    let e = Renderer::new(&frame, Method::Analytic, Some(Engine::Scanline), 0).unwrap_err();
    assert_eq!(
        e,
        MethodError::Engine {
            method: "analytic".into(),
            engine: "scanline",
            supported: "pixel".into()
        }
    );
    assert!(Renderer::new(&frame, point(4), Some(Engine::Pixel), 0).is_err());
    assert!(Renderer::new(&frame, Method::Line, Some(Engine::Bands), 0).is_err());
}

#[test]
fn distance_placement_refuses_a_separable_filter_by_name() {
    let frame = Frame::new(&starburst(), &FilterSpec::of(FilterKind::Box)).unwrap();
    for engine in [None, Some(Engine::Pixel)] {
        let e = Renderer::new(&frame, Method::LineCorrected, engine, 0).unwrap_err();
        assert!(
            matches!(&e, MethodError::NeedsRadialFilter { method, .. } if method == "line:corrected"),
            "{e:?}"
        );
        assert!(e.to_string().contains("box (radius 0.5)"), "{e}");
    }
}

#[test]
fn point_sample_counts_out_of_range_are_refused() {
    let frame = Frame::new(&starburst(), &FilterSpec::default()).unwrap();
    for spp in [0, MAX_SPP + 1] {
        let e = Renderer::new(&frame, point(spp), None, 0).unwrap_err();
        assert_eq!(e, MethodError::SamplesPerPixel { spp, max: MAX_SPP });
    }
}

/// A scene whose triangles lie outside the image by between `R` and `R·√2` on every side
/// (kept by the frame for `line:corrected`, never kept before for the other methods), plus
/// one crossing the image so that lines are not empty.
fn scene_with_triangles_beyond_the_footprint() -> Scene {
    let (w, h) = (21.0, 13.0);
    let d = 1.2; // between R = 1 and R·√2 ≈ 1.414 outside
    let c = [0.8, 0.3, 0.1];
    let tris = vec![
        TriangleDesc::flat(
            [[-d - 3.0, 2.0, 0.0], [-d, 5.0, 0.0], [-d - 2.0, 9.0, 0.0]],
            c,
        ),
        TriangleDesc::flat(
            [
                [w + d, 1.0, 0.0],
                [w + d + 4.0, 6.0, 0.0],
                [w + d, 11.0, 0.0],
            ],
            c,
        ),
        TriangleDesc::flat(
            [[3.0, -d - 2.0, 0.0], [9.0, -d, 0.0], [15.0, -d - 3.0, 0.0]],
            c,
        ),
        TriangleDesc::flat(
            [
                [4.0, h + d, 0.0],
                [18.0, h + d, 0.0],
                [9.0, h + d + 2.0, 0.0],
            ],
            c,
        ),
        TriangleDesc::flat(
            [[2.3, 1.7, 0.5], [19.1, 4.2, 0.5], [7.7, 11.6, 0.5]],
            [0.2, 0.9, 0.4],
        ),
    ];
    scene_2d(tris, w as u32, h as u32).unwrap()
}

/// Regression for the frame's shared reach: the methods that look only to `R` get the
/// triangles out to `R·√2` too, and must give the image they gave from their own setup.
#[test]
fn frame_reach_does_not_change_images() {
    let scene = scene_with_triangles_beyond_the_footprint();
    let spec = FilterSpec::default();
    let frame = Frame::new(&scene, &spec).unwrap();
    let filter = frame.filter();
    let r = filter.radius();
    let own = prepare(&scene, r);
    assert!(
        frame.triangles().len() > own.len(),
        "the scene must have triangles between R and R·√2 outside"
    );
    let size = (scene.width, scene.height);
    let bg = scene.background;
    let bits =
        |img: &Image| -> Vec<u32> { img.pixels.iter().flatten().map(|v| v.to_bits()).collect() };
    let via = |m: Method, e: Engine| Renderer::new(&frame, m, Some(e), 3).unwrap().render(None);
    // Scanline line sampling and regular sampling from their own setup.
    let line = scanline::render_line(&own, filter, Placement::AlongSample, size, bg, None);
    assert_eq!(bits(&via(Method::Line, Engine::Scanline)), bits(&line));
    let centres = render_regular(&own, size, bg, None);
    assert_eq!(
        bits(&via(Method::Regular, Engine::Scanline)),
        bits(&centres)
    );
    // The per-pixel estimators from their own setup and grid.
    let grid = TriangleGrid::new(&own, size.0, size.1, r);
    let e = LineEstimator::new(&own, &grid, filter, bg);
    assert_eq!(
        bits(&via(Method::Line, Engine::Pixel)),
        bits(&pixel::sweep(&e, size, None))
    );
    let e = Regular {
        tris: &own,
        grid: &grid,
        background: bg,
    };
    assert_eq!(
        bits(&via(Method::Regular, Engine::Pixel)),
        bits(&pixel::sweep(&e, size, None))
    );
    let e = Analytic::new(&own, &grid, filter, bg);
    assert_eq!(
        bits(&via(Method::Analytic, Engine::Pixel)),
        bits(&pixel::sweep(&e, size, None))
    );
    // Point sampling from its own setup and grid.
    let grid = TriangleGrid::new(&own, size.0, size.1, bands::grid_margin(r));
    let own_point = bands::Supersampler {
        tris: &own,
        grid: &grid,
        filter,
        background: bg,
        size,
        spp: 16,
        sampler: Sampler::Random,
        seed: 3,
    };
    let m = Method::Point {
        spp: 16,
        sampler: Sampler::Random,
    };
    assert_eq!(bits(&via(m, Engine::Bands)), bits(&own_point.render(None)));
}

#[test]
fn one_frame_renders_every_method_as_a_fresh_setup_does() {
    let scene = starburst();
    let spec = FilterSpec::default();
    let frame = Frame::new(&scene, &spec).unwrap();
    for method in [
        Method::Line,
        Method::LineCorrected,
        Method::Regular,
        point(4),
        grid(4),
        Method::Analytic,
    ] {
        let options = crate::RenderOptions {
            method,
            filter: spec,
            seed: 1,
            engine: None,
            max_pieces: None,
        };
        let shared = crate::render_frame(&frame, &options, None).unwrap();
        let fresh = crate::render(&scene, &options, None).unwrap();
        assert_eq!(shared.pixels, fresh.pixels, "{method}");
    }
    let other = crate::RenderOptions {
        filter: FilterSpec::of(FilterKind::Tent),
        ..Default::default()
    };
    assert_eq!(
        crate::render_frame(&frame, &other, None).unwrap_err(),
        crate::RenderError::FilterMismatch
    );
}

/// A progress callback that panics cancels the render: once it has panicked, no further
/// chunk of rows is started, so only the chunks already running call it (at most one per
/// thread), out of the image's 8 strips (scanline), 32 bands or 512 rows (pixel). Without
/// the fuse every chunk would still run and call it.
#[test]
fn a_panicking_progress_callback_stops_the_render() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let o = BuiltinOptions {
        width: Some(96),
        height: Some(512),
        ..Default::default()
    };
    let desc = generate("starburst", &o).unwrap();
    let scene = desc.validate().unwrap();
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    for method in [
        Method::Line,
        Method::Regular,
        point(4),
        grid(4),
        Method::Analytic,
    ] {
        for engine in Engine::ALL.into_iter().filter(|e| e.runs(method)) {
            let renderer = Renderer::new(&frame, method, Some(engine), 0).unwrap();
            let calls = AtomicUsize::new(0);
            let cancel = |_: u64| {
                calls.fetch_add(1, Ordering::SeqCst);
                std::panic::resume_unwind(Box::new("cancelled"));
            };
            let threads = 2;
            let result = crate::testutil::on_threads(threads, || {
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    renderer.render(Some(&cancel))
                }))
            });
            let payload = result.expect_err("the render must end in the callback's panic");
            assert_eq!(payload.downcast_ref::<&str>(), Some(&"cancelled"));
            let n = calls.load(Ordering::SeqCst);
            assert!(
                (1..=threads).contains(&n),
                "{method} on {}: {n} progress calls after cancelling",
                engine.name()
            );
        }
    }
}

/// Windows of whole chunks of rows, rendered apart and stacked, are the whole render bit for
/// bit, for every method on every engine that runs it (the image is 100 rows, not a multiple
/// of the strips' or bands' rows, so the last window is a short chunk).
#[test]
fn windows_of_rows_stack_into_the_whole_image() {
    let o = BuiltinOptions {
        width: Some(72),
        height: Some(100),
        ..Default::default()
    };
    let scene = generate("starburst", &o).unwrap().validate().unwrap();
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    for method in [
        Method::Line,
        Method::LineCorrected,
        Method::Regular,
        point(4),
        grid(4),
        Method::Analytic,
    ] {
        for engine in Engine::ALL.into_iter().filter(|e| e.runs(method)) {
            let r = Renderer::new(&frame, method, Some(engine), 5).unwrap();
            let whole = r.render(None);
            let c = r.chunk_rows();
            for per in [1, 2, 3] {
                let step = c * per;
                let mut stacked = Vec::new();
                let mut j = 0;
                while j < 100 {
                    let end = (j + step).min(100);
                    let part = r.render_rows(j..end, None);
                    assert_eq!((part.width, part.height), (72, end - j));
                    stacked.extend(part.pixels);
                    j = end;
                }
                assert!(
                    stacked
                        .iter()
                        .zip(&whole.pixels)
                        .all(|(a, b)| a.map(f32::to_bits) == b.map(f32::to_bits)),
                    "{method} on {} in windows of {step} rows",
                    engine.name()
                );
            }
        }
    }
}

#[test]
#[should_panic(expected = "not whole chunks")]
fn a_window_that_splits_a_chunk_is_refused() {
    let o = BuiltinOptions {
        width: Some(16),
        height: Some(40),
        ..Default::default()
    };
    let scene = generate("edge", &o).unwrap().validate().unwrap();
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    let r = Renderer::new(&frame, point(4), None, 0).unwrap();
    r.render_rows(3..20, None);
}

/// Bands of any height, handed over by `render_bands`, are the whole render bit for bit, in
/// order, for every method on every engine that runs it: bands of 1 and 7 rows end inside
/// the engines' chunks (strips of 64 rows at this width, point bands of 16), 64 matches the
/// strips, 1000 is one band larger than the image. The image is 100 rows, so the last band
/// is short. The tolerance is zero: the bands are meant to be the same computation.
#[test]
fn bands_of_any_height_are_the_whole_render_bit_for_bit() {
    let o = BuiltinOptions {
        width: Some(72),
        height: Some(100),
        ..Default::default()
    };
    let scene = generate("starburst", &o).unwrap().validate().unwrap();
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    for method in [
        Method::Line,
        Method::LineCorrected,
        Method::LineHybrid,
        Method::Regular,
        point(16),
        grid(16),
        Method::Analytic,
    ] {
        for engine in Engine::ALL.into_iter().filter(|e| e.runs(method)) {
            let r = Renderer::new(&frame, method, Some(engine), 5).unwrap();
            let whole = r.render(None);
            for band in [1, 7, 64, 1000] {
                let mut stacked = Vec::new();
                let mut next = 0;
                r.render_bands(band, None, |rows, px| {
                    assert_eq!(rows.start, next, "{method}: bands in order");
                    assert!(rows.len() as u32 == band || rows.end == 100, "{rows:?}");
                    assert_eq!(px.len(), 72 * rows.len());
                    next = rows.end;
                    stacked.extend_from_slice(px);
                    Ok::<(), ()>(())
                })
                .unwrap();
                assert_eq!(next, 100);
                assert!(
                    stacked
                        .iter()
                        .zip(&whole.pixels)
                        .all(|(a, b)| a.map(f32::to_bits) == b.map(f32::to_bits)),
                    "{method} on {} in bands of {band} rows",
                    engine.name()
                );
            }
        }
    }
}

/// A sink's error stops a banded render at once: no further band is rendered or handed
/// over, and the error is returned.
#[test]
fn a_sink_error_stops_the_bands() {
    let frame = Frame::new(&starburst(), &FilterSpec::default()).unwrap();
    let r = Renderer::new(&frame, Method::Line, None, 0).unwrap();
    let rows_done = std::sync::atomic::AtomicU64::new(0);
    let count = |n| {
        rows_done.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
    };
    // From outside a pool (a helper thread renders ahead) and inside one (in turn).
    for in_pool in [false, true] {
        rows_done.store(0, std::sync::atomic::Ordering::Relaxed);
        let run = || {
            let mut calls = 0;
            let e = r.render_bands(4, Some(&count), |rows, _| {
                calls += 1;
                if rows.start >= 4 {
                    Err("full disk")
                } else {
                    Ok(())
                }
            });
            (e, calls)
        };
        let (e, calls) = if in_pool {
            crate::testutil::on_threads(2, run)
        } else {
            run()
        };
        assert_eq!(e, Err("full disk"));
        assert_eq!(calls, 2);
        // The image is 24 wide: strips of 64 rows, so the 20 rows are one window, rendered
        // once.
        assert_eq!(rows_done.load(std::sync::atomic::Ordering::Relaxed), 20);
    }
}

/// A progress callback that panics cancels a banded render too, with its own payload, from
/// outside a pool (the panic crosses from the helper thread that renders ahead) and inside
/// one; no band is handed over after it.
#[test]
fn a_panicking_progress_callback_stops_the_bands() {
    let o = BuiltinOptions {
        width: Some(96),
        height: Some(512),
        ..Default::default()
    };
    let scene = generate("starburst", &o).unwrap().validate().unwrap();
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    let r = Renderer::new(&frame, Method::Line, None, 0).unwrap();
    let cancel = |_: u64| std::panic::resume_unwind(Box::new("cancelled"));
    for in_pool in [false, true] {
        let mut bands = 0;
        let mut run = || {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                r.render_bands(64, Some(&cancel), |_, _| {
                    bands += 1;
                    Ok::<(), ()>(())
                })
            }))
        };
        let result = if in_pool {
            crate::testutil::on_threads(2, run)
        } else {
            run()
        };
        let payload = result.expect_err("the render must end in the callback's panic");
        assert_eq!(payload.downcast_ref::<&str>(), Some(&"cancelled"));
        assert_eq!(bands, 0, "in a pool: {in_pool}");
    }
}

/// The bands engine asks its progress callback at least once per source row of a band (with
/// 0 rows done), so that a callback that cancels stops a render of many samples per pixel
/// within a run of samples, not after a whole band (issue 33: `point:1024` at 2048² went on
/// for 5 s after Ctrl-C). The rows reported still add up to the image.
#[test]
fn point_sampling_asks_its_progress_callback_within_a_band() {
    let o = BuiltinOptions {
        width: Some(40),
        height: Some(2 * crate::engine::bands::BAND),
        ..Default::default()
    };
    let scene = generate("starburst", &o).unwrap().validate().unwrap();
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    let r = Renderer::new(&frame, point(64), Some(Engine::Bands), 0).unwrap();
    let (calls, rows) = (AtomicU64::new(0), AtomicU64::new(0));
    let tell = |n: u64| {
        calls.fetch_add(1, Ordering::Relaxed);
        rows.fetch_add(n, Ordering::Relaxed);
    };
    r.render(Some(&tell));
    assert_eq!(rows.load(Ordering::Relaxed), u64::from(scene.height));
    assert!(
        calls.load(Ordering::Relaxed) >= u64::from(scene.height),
        "{} calls for {} rows",
        calls.load(Ordering::Relaxed),
        scene.height
    );
}

mod cap;
mod textures;
mod windows;

/// The weighted schedule hands every chunk, with its own index and its own slice, to exactly
/// one call, at any thread count; one thread starts them in decreasing cost (ties by index).
/// (What it must not change, the image, is the thread-count tests' business.)
#[test]
fn weighted_chunks_are_each_visited_once_largest_first() {
    use std::sync::Mutex;
    let cost = |j: usize| [3u64, 9, 1, 9, 0, 5, 2][j % 7] + (j / 7) as u64;
    for threads in [1, 2, 3] {
        for (len, items) in [(4, 50), (1, 7), (8, 8), (5, 0)] {
            let mut data: Vec<usize> = (0..items).collect();
            let order = Mutex::new(Vec::new());
            crate::testutil::on_threads(threads, || {
                for_each_chunk_weighted(&mut data, len, 3, cost, |j, c, seen: &mut u32| {
                    *seen += 1;
                    order.lock().unwrap().push(j);
                    for v in c.iter_mut() {
                        assert_eq!(*v / len, j - 3, "chunk {j} got another chunk's items");
                        *v += 1000;
                    }
                })
            });
            assert!(
                data.iter().enumerate().all(|(i, &v)| v == i + 1000),
                "every item once"
            );
            let mut order = order.into_inner().unwrap();
            let chunks = items.div_ceil(len);
            if threads == 1 {
                let mut want: Vec<usize> = (3..3 + chunks).collect();
                want.sort_by(|&a, &b| cost(b).cmp(&cost(a)).then(a.cmp(&b)));
                assert_eq!(order, want, "one thread: largest first");
            }
            order.sort();
            assert_eq!(order, (3..3 + chunks).collect::<Vec<_>>());
        }
    }
}

/// The unknown-engine message lists every engine of the registry, in its order (it once
/// left out `subrows`, which Python users then could not find).
#[test]
fn the_unknown_engine_message_lists_every_engine() {
    let names: Vec<_> = Engine::ALL.iter().map(|e| e.name()).collect();
    let (init, last) = names.split_at(names.len() - 1);
    assert_eq!(
        crate::error::ENGINE_NAMES,
        format!("{} or {}", init.join(", "), last[0])
    );
    let e = "fast".parse::<Engine>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown engine 'fast' (expected scanline, subrows, bands or pixel)"
    );
}
