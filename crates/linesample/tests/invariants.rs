//! Whole-image invariants of line sampling.

use linesample::builtin::{generate, BuiltinOptions, TILES_COLOR};
use linesample::filter::{FilterKind, FilterSpec};
use linesample::{render, Method, RenderOptions, Scene};

fn builtin(name: &str, angle: f64, offset: f64) -> Scene {
    let o = BuiltinOptions {
        angle,
        offset,
        ..Default::default()
    };
    generate(name, &o).unwrap().validate().unwrap()
}

#[test]
fn watertight_tiles_render_constant_at_offsets_and_rotations() {
    // Every interior edge is shared by two triangles of one colour: any crack would show
    // background, any double coverage would change nothing in colour but would change the
    // merged-run structure; the image must be exactly the tile colour everywhere.
    let expected = TILES_COLOR.map(|c| c as f32);
    for angle in [0.0, 7.5, 30.0, 45.0, 90.0, 123.4] {
        for offset in [0.0, 0.25, 0.5, 1.0 / 3.0] {
            let scene = builtin("tiles", angle, offset);
            for kind in FilterKind::ALL {
                let opts = RenderOptions {
                    method: Method::Line,
                    filter: FilterSpec::of(kind),
                    ..Default::default()
                };
                let img = render(&scene, &opts, None).unwrap();
                let bad = img.pixels.iter().position(|p| *p != expected);
                assert!(
                    bad.is_none(),
                    "angle {angle}, offset {offset}, {kind:?}: pixel {:?} = {:?}",
                    bad.map(|k| (k as u32 % img.width, k as u32 / img.width)),
                    bad.map(|k| img.pixels[k])
                );
            }
            let regular = render(
                &scene,
                &RenderOptions {
                    method: Method::Regular,
                    ..Default::default()
                },
                None,
            )
            .unwrap();
            assert!(
                regular.pixels.iter().all(|p| *p == expected),
                "regular: crack at {angle}, {offset}"
            );
        }
    }
}

#[test]
fn output_does_not_depend_on_the_thread_count() {
    let scene = builtin("starburst", 3.0, 0.1);
    let opts = RenderOptions::default();
    let with = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| render(&scene, &opts, None).unwrap())
    };
    let one = with(1);
    assert_eq!(one, with(2));
    assert_eq!(one, with(5));
}

#[test]
fn line_sampling_keeps_thin_features_that_regular_sampling_aliases() {
    // The comb's teeth are 1.01 px wide and touch: the true image is a smooth vertical ramp.
    // Regular sampling turns it into big triangles, so along a row the line-sampled values
    // should vary far less than the regular ones.
    let scene = builtin("comb", 0.0, 0.0);
    let line = render(&scene, &RenderOptions::default(), None).unwrap();
    let regular = render(
        &scene,
        &RenderOptions {
            method: Method::Regular,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    let row_spread = |img: &linesample::Image, j: u32| {
        let vals: Vec<f32> = (10..118).map(|i| img.get(i, j)[0]).collect();
        vals.iter().cloned().fold(f32::MIN, f32::max)
            - vals.iter().cloned().fold(f32::MAX, f32::min)
    };
    let j = 56; // halfway up the teeth
    assert!(
        row_spread(&line, j) < 0.1,
        "line spread {}",
        row_spread(&line, j)
    );
    assert!(
        row_spread(&regular, j) > 0.9,
        "regular spread {}",
        row_spread(&regular, j)
    );
}
