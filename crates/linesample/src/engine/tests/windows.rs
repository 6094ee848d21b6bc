//! Grid jobs rendered in windows of rows (`Bound::Windowed`, [`GRID_WINDOW_BYTES`]): each
//! window's grid lists the same triangles in the same order for its pixels, so the image is
//! the whole grid's, bit for bit, for every grid job, window height and window of rows
//! asked for.

use super::*;

fn deep(count: u32, w: u32, h: u32) -> Scene {
    deep_scene(count, w, h)
}

#[test]
fn windowed_grids_give_the_whole_grids_image() {
    let scenes = [deep(150, 70, 300), starburst()];
    for scene in &scenes {
        let frame = Frame::new(scene, &FilterSpec::default()).unwrap();
        for m in [
            "line",
            "line:corrected",
            "line:4",
            "regular",
            "analytic",
            "point:4",
        ] {
            let method: Method = m.parse().unwrap();
            let engine = match method {
                Method::Point { .. } => Engine::Bands,
                _ => Engine::Pixel,
            };
            let whole = Renderer::new(&frame, method, Some(engine), 5).unwrap();
            assert!(
                matches!(
                    whole.bound,
                    Bound::PixelLine(..)
                        | Bound::PixelDirected(..)
                        | Bound::PixelRegular(_)
                        | Bound::PixelAnalytic(_)
                        | Bound::Bands { .. }
                ),
                "{m}: not a grid job"
            );
            let job = job(engine, method).unwrap();
            let expected = whole.render(None);
            // One quantum a window, two or so, and one window for the whole image.
            for budget in [1, 40_000, u64::MAX] {
                let windowed = Renderer {
                    frame: &frame,
                    bound: Bound::Windowed {
                        job,
                        budget,
                        by_row: entries_by_cell_row(&frame, grid_margin(&frame, job)),
                    },
                    seed: 5,
                    cap: None,
                };
                assert_eq!(windowed.chunk_rows(), whole.chunk_rows(), "{m}, {budget}");
                assert_eq!(
                    windowed.render(None).pixels,
                    expected.pixels,
                    "{m}, {budget}"
                );
                // A window of rows that starts inside a window of the grid.
                let c = whole.chunk_rows();
                let (j0, j1) = (frame.height() / 3 / c * c, frame.height());
                let part = windowed.render_rows(j0..j1, None);
                let w = frame.width() as usize;
                assert_eq!(
                    part.pixels,
                    expected.pixels[j0 as usize * w..],
                    "{m}, {budget}"
                );
            }
        }
    }
}

/// A job whose whole grid would exceed the window budget is windowed (counted before any
/// grid is built); one that fits is not.
#[test]
fn a_grid_over_the_budget_is_windowed() {
    let frame = Frame::new(&deep(20000, 1024, 1024), &FilterSpec::default()).unwrap();
    match gridded(&frame, Job::PixelAnalytic) {
        Bound::Windowed { budget, .. } => assert_eq!(budget, GRID_WINDOW_BYTES),
        _ => panic!("not windowed"),
    }
    let small = Frame::new(&starburst(), &FilterSpec::default()).unwrap();
    assert!(matches!(
        gridded(&small, Job::PixelAnalytic),
        Bound::PixelAnalytic(_)
    ));
}

/// `line:hybrid` windowed: the mask built window by window is the whole grid's mask, and
/// the image is the same bits, on both engines, for windows of one quantum and a few.
#[test]
fn a_windowed_hybrid_is_the_whole_hybrid() {
    // The starburst is thin triangles (pairs, vertices); the deep scene covered cells.
    for scene in [
        deep_scene(150, 70, 300),
        builtin_scene("starburst", 90, 260, None),
    ] {
        let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
        for engine in [Engine::Scanline, Engine::Pixel] {
            let whole = HybridBound::with_budget(&frame, engine, u64::MAX);
            assert!(matches!(whole.grids, HybridGrids::Whole(..)));
            let expected = Renderer {
                frame: &frame,
                bound: Bound::Hybrid(whole),
                seed: 5,
                cap: None,
            };
            let image = expected.render(None);
            let Bound::Hybrid(whole) = &expected.bound else {
                unreachable!()
            };
            for budget in [1, 3_000] {
                let windowed = HybridBound::with_budget(&frame, engine, budget);
                assert!(
                    matches!(windowed.grids, HybridGrids::Windowed { .. }),
                    "{engine:?} {budget}"
                );
                assert!(
                    windowed.mask == whole.mask,
                    "{engine:?}, {budget}: masks differ"
                );
                let r = Renderer {
                    frame: &frame,
                    bound: Bound::Hybrid(windowed),
                    seed: 5,
                    cap: None,
                };
                assert_eq!(r.render(None).pixels, image.pixels, "{engine:?}, {budget}");
            }
        }
    }
}
