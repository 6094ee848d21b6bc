//! Motion blur against independent integrals over the shutter of the static exact image, and
//! its invariants.

use super::*;
use crate::filter::{FilterKind, FilterSpec};
use crate::quadrature::integrate;
use crate::render::{render, RenderOptions};
use crate::scene::{SceneDesc, TriangleDesc};
use crate::setup::prepare;
use crate::testutil::on_threads;
use crate::Method;

/// A `w × h` pixel-space scene of `triangles` on a dark background.
fn scene(w: u32, h: u32, triangles: Vec<TriangleDesc>) -> Scene {
    SceneDesc::screen(w, h, [0.05, 0.0, 0.1], triangles)
        .validate()
        .unwrap()
}

/// A flat triangle moving from `v` to `end`.
fn moving(v: [[f64; 3]; 3], end: [[f64; 3]; 3], color: [f64; 3]) -> TriangleDesc {
    TriangleDesc {
        v_end: Some(end),
        ..TriangleDesc::flat(v, color)
    }
}

/// The axis-aligned square `[x0, x0 + s] × [y0, y0 + s]` at depth `z`, sliding by `dx`.
fn sliding_square(x0: f64, y0: f64, s: f64, dx: f64, z: f64, c: [f64; 3]) -> Vec<TriangleDesc> {
    let q = |x: f64| {
        [
            [x, y0, z],
            [x + s, y0, z],
            [x + s, y0 + s, z],
            [x, y0 + s, z],
        ]
    };
    let (a, b) = (q(x0), q(x0 + dx));
    vec![
        moving([a[0], a[1], a[2]], [b[0], b[1], b[2]], c),
        moving([a[0], a[2], a[3]], [b[0], b[2], b[3]], c),
    ]
}

fn options(method: Method, filter: FilterSpec) -> RenderOptions {
    RenderOptions {
        method,
        filter,
        ..RenderOptions::default()
    }
}

/// `sc` rendered with `method` (a method string) and the paper's filter.
fn rendered(sc: &Scene, method: &str) -> crate::film::Image {
    let o = options(method.parse().unwrap(), FilterSpec::default());
    render(sc, &o, None).unwrap()
}

/// The RMSE of `method` on `sc` against the moving `analytic`.
fn rmse_against_exact(sc: &Scene, method: &str) -> f64 {
    crate::metrics::rmse(&rendered(sc, method), &rendered(sc, "analytic")).unwrap()
}

/// Gauss–Legendre, 3 points on [−1, 1]: exact for polynomials of degree 5.
const GL3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// A square sliding across pixels under the box and tent filters: between the times its
/// vertical edges cross a knot line of some pixel's filter (`x = i + ½ + knot`), every
/// pixel's exact static value is a polynomial of degree ≤ 2 in `t` (the filter's profile
/// integrated to a moving bound), so Gauss–Legendre on those pieces is exact. The moving
/// `analytic` must match that reference, built from static renders alone, to 1e-9.
#[test]
fn analytic_matches_static_renders_split_at_the_events() {
    let (x0, s, dx) = (3.3, 7.4, 13.1);
    let sc = scene(28, 10, sliding_square(x0, 1.6, s, dx, 0.0, [1.0, 0.6, 0.2]));
    for kind in [FilterKind::Box, FilterKind::Tent] {
        let spec = FilterSpec::of(kind);
        let knots: &[f64] = if kind == FilterKind::Box {
            &[-0.5, 0.5]
        } else {
            &[-1.0, 0.0, 1.0]
        };
        let mut events = vec![0.0, 1.0];
        for i in -2..32 {
            for &k in knots {
                for edge in [x0, x0 + s] {
                    let t = (i as f64 + 0.5 + k - edge) / dx;
                    if t > 0.0 && t < 1.0 {
                        events.push(t);
                    }
                }
            }
        }
        events.sort_by(f64::total_cmp);
        let mut reference = vec![DVec3::ZERO; 28 * 10];
        for w in events.windows(2) {
            let (a, b) = (w[0], w[1]);
            for (x, wt) in GL3 {
                let t = 0.5 * (a + b) + 0.5 * (b - a) * x;
                let img = render(&sc.at(t), &options(Method::Analytic, spec), None).unwrap();
                for (r, p) in reference.iter_mut().zip(&img.pixels) {
                    *r += DVec3::from_array(p.map(f64::from)) * (0.5 * (b - a) * wt);
                }
            }
        }
        let moving = render(&sc, &options(Method::Analytic, spec), None).unwrap();
        let worst = moving
            .pixels
            .iter()
            .zip(&reference)
            .map(|(p, r)| {
                (DVec3::from_array(p.map(f64::from)) - *r)
                    .abs()
                    .max_element()
            })
            .fold(0.0, f64::max);
        // The image is f32: its rounding (6e-8 at 1) dominates.
        assert!(worst < 2e-7, "{kind:?}: {worst}");
    }
}

/// Two triangles that cross in depth and one that turns about a point, under the paper's
/// Gaussian: every pixel of the moving `analytic` against a scalar adaptive quadrature in
/// `t` of the static exact value (the static setup and `filter_triangles`, not the motion
/// code), to 1e-6 (the bar; measured 2.7e-8, the f32 image's rounding).
#[test]
fn analytic_matches_quadrature_in_time_of_the_static_value() {
    let turn = |a: f64| {
        let (c, r) = (DVec2::new(7.0, 6.0), 5.5);
        [0.0, 2.1, 4.2].map(|k: f64| {
            let p = c + r * DVec2::from_angle(a + k);
            [p.x, p.y, 3.0]
        })
    };
    let tris = vec![
        // Tilted in depth one way, then the other: they swap order mid-shutter.
        moving(
            [[1.0, 1.0, 1.0], [13.0, 2.0, 5.0], [6.0, 11.0, 1.0]],
            [[1.5, 1.0, 5.0], [13.0, 2.5, 1.0], [6.0, 11.0, 5.0]],
            [0.9, 0.2, 0.1],
        ),
        TriangleDesc::flat(
            [[2.0, 9.0, 3.0], [12.0, 10.5, 3.0], [9.0, 1.5, 3.0]],
            [0.1, 0.8, 0.3],
        ),
        moving(turn(0.0), turn(0.6), [0.3, 0.4, 1.0]),
    ];
    let sc = scene(14, 12, tris);
    let spec = FilterSpec::default();
    let filter = spec.build().unwrap();
    let integrator = FilterIntegrator::new(&filter);
    let moving = render(&sc, &options(Method::Analytic, spec), None).unwrap();
    let mut worst: f64 = 0.0;
    for j in (0..12).step_by(3) {
        for i in 0..14 {
            let centre = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
            let value = |t: f64| {
                let tris = prepare(&sc.at(t), 2.0);
                let n = tris.len() as u32;
                let s = &mut analytic::Scratch::default();
                analytic::filter_triangles(&tris, 0..n, centre, &integrator, sc.background, s).x
            };
            let reference = integrate(&value, 0.0, 1.0, 1e-10);
            let got = moving.pixels[(j * 14 + i) as usize][0] as f64;
            worst = worst.max((got - reference).abs());
        }
    }
    assert!(worst < 1e-6, "{worst}");
}

/// A scene whose `v_end` equal `v` does not move, and renders bit for bit as without them
/// under every method.
#[test]
fn a_scene_that_does_not_move_renders_as_the_static_one() {
    let still = crate::builtin::generate(
        "starburst",
        &crate::builtin::BuiltinOptions {
            width: Some(24),
            height: Some(24),
            ..Default::default()
        },
    )
    .unwrap()
    .validate()
    .unwrap();
    let mut marked = still.clone();
    for t in &mut marked.triangles {
        t.v_end = Some(t.v);
    }
    assert!(!marked.is_moving());
    for m in [
        "line",
        "line:corrected",
        "line:hybrid",
        "regular",
        "analytic",
        "point:16",
    ] {
        assert_eq!(
            rendered(&still, m).pixels,
            rendered(&marked, m).pixels,
            "{m}"
        );
    }
}

/// Where nothing that moves reaches a pixel's footprint, the moving estimators give the
/// static value (one evaluation): a square sliding in the left half leaves the right half's
/// pixels as the static render of the scene at mid-shutter has them, to rounding.
#[test]
fn pixels_nothing_moves_in_keep_their_static_values() {
    let mut tris = sliding_square(1.0, 2.0, 4.0, 3.0, 1.0, [1.0, 0.3, 0.3]);
    tris.push(TriangleDesc::flat(
        [[14.0, 1.0, 0.0], [22.5, 3.0, 0.0], [16.0, 11.3, 0.0]],
        [0.2, 0.9, 0.5],
    ));
    let sc = scene(24, 12, tris);
    for m in [
        "line",
        "line:corrected",
        "line:4",
        "line:corrected:8:stochastic",
        "line:hybrid",
        "analytic",
    ] {
        let (moving, still) = (rendered(&sc, m), rendered(&sc.at(0.5), m));
        for j in 0..12 {
            for i in 12..24 {
                let k = j * 24 + i;
                let (a, b) = (moving.pixels[k], still.pixels[k]);
                let d = (0..3).map(|c| (a[c] - b[c]).abs()).fold(0.0, f32::max);
                assert!(d <= 1e-6, "{m} at ({i}, {j}): {a:?} vs {b:?}");
            }
        }
    }
}

/// The same image at 1 and 3 threads, every moving method.
#[test]
fn motion_blur_does_not_depend_on_the_thread_count() {
    let sc = scene(
        20,
        36,
        sliding_square(2.0, 3.0, 9.0, 8.0, 0.0, [0.8, 0.8, 0.1]),
    );
    for m in [
        "line",
        "line:corrected",
        "line:4:stochastic",
        "line:hybrid",
        "analytic",
        "point:16",
        "regular",
    ] {
        let one = on_threads(1, || rendered(&sc, m));
        let three = on_threads(3, || rendered(&sc, m));
        assert_eq!(one.pixels, three.pixels, "{m}");
    }
}

/// With a non-negative filter, no moving pixel leaves the range of the colours that reach
/// it (here the square's and the background), whatever the method.
#[test]
fn moving_pixels_stay_in_the_range_of_their_colours() {
    let sc = scene(
        30,
        14,
        sliding_square(2.0, 2.0, 9.0, 15.0, 0.0, [1.0, 0.5, 0.25]),
    );
    let (lo, hi) = (
        DVec3::new(0.05, 0.0, 0.1).min(DVec3::new(1.0, 0.5, 0.25)),
        DVec3::new(0.05, 0.0, 0.1).max(DVec3::new(1.0, 0.5, 0.25)),
    );
    for m in [
        "line",
        "line:corrected",
        "line:4",
        "line:8:stochastic",
        "line:hybrid",
        "analytic",
        "point:16",
    ] {
        for p in &rendered(&sc, m).pixels {
            let c = DVec3::from_array(p.map(f64::from));
            assert!(
                c.cmpge(lo - 1e-6).all() && c.cmple(hi + 1e-6).all(),
                "{m}: {c}"
            );
        }
    }
}

/// Point sampling in time converges to the exact image: its RMSE at 256 samples is below
/// half its RMSE at 16, and below 0.02.
#[test]
fn point_sampling_in_time_converges_to_analytic() {
    let sc = scene(
        32,
        16,
        sliding_square(3.0, 3.0, 8.0, 16.0, 0.0, [1.0, 1.0, 1.0]),
    );
    let (e16, e256) = (
        rmse_against_exact(&sc, "point:16"),
        rmse_against_exact(&sc, "point:256"),
    );
    assert!(e256 < 0.5 * e16, "{e16} → {e256}");
    assert!(e256 < 0.02, "{e256}");
}

/// On a sliding square, line sampling in time is nearer the exact image than point
/// sampling with 64 samples (the comparison, on its simplest case).
#[test]
fn line_sampling_in_time_beats_point_64_on_a_sliding_square() {
    let sc = scene(
        40,
        20,
        sliding_square(3.0, 3.0, 12.0, 20.0, 0.0, [1.0, 0.7, 0.3]),
    );
    let (line, point) = (
        rmse_against_exact(&sc, "line"),
        rmse_against_exact(&sc, "point:64"),
    );
    assert!(line < point, "line {line} vs point:64 {point}");
}

/// A 24² scene of one thin triangle (10 px long, 3 px wide at its far end) turning a quarter
/// turn about (12, 12) over the shutter (its vertices on chords), whose edges sweep every
/// orientation.
fn turning_sliver() -> Scene {
    let turn = |a: f64| {
        let (s, c) = a.sin_cos();
        [[0.0, 0.0], [10.0, 1.5], [10.0, -1.5]]
            .map(|[x, y]| [12.0 + c * x - s * y, 12.0 + s * x + c * y, 0.0])
    };
    let tri = moving(
        turn(0.0),
        turn(std::f64::consts::FRAC_PI_2),
        [0.9, 0.9, 0.2],
    );
    scene(24, 24, vec![tri])
}

/// `N` directions in time (`line:4`, `line:corrected:4:stochastic`, `line:8:stochastic`)
/// render motion blur as the paper's two do: nearer the exact image than point sampling
/// with 64 samples, on the sliding square and on a thin triangle turning a quarter turn,
/// whose edges sweep every orientation (measured there: `line:4` 0.0021, `line:8:stochastic`
/// 0.0020, `line` 0.0018, `point:64` 0.0044, `point:256` 0.0026).
#[test]
fn directions_in_time_beat_point_64_and_follow_a_turning_edge() {
    let sc = scene(
        40,
        20,
        sliding_square(3.0, 3.0, 12.0, 20.0, 0.0, [1.0, 0.7, 0.3]),
    );
    let point = rmse_against_exact(&sc, "point:64");
    for m in ["line:4", "line:corrected:4:stochastic"] {
        let e = rmse_against_exact(&sc, m);
        assert!(e < point, "{m} {e} vs point:64 {point}");
    }
    let sc = turning_sliver();
    let point = rmse_against_exact(&sc, "point:64");
    for m in ["line:4", "line:8:stochastic"] {
        let e = rmse_against_exact(&sc, m);
        assert!(e < point, "{m} {e} vs point:64 {point}");
    }
}

/// `line:hybrid` in time takes the exact value at the times a vertex or a crossing is in a
/// footprint, so it is nearer the exact image than `line:corrected` where vertices pass
/// through pixels: a thin triangle turning a quarter turn (its apex and ends sweep many
/// pixels) and a square sliding (its corners). Measured: hybrid 0.00126 and 0.00209,
/// `line:corrected` 0.00167 and 0.00269, `point:256` 0.00262 and 0.00387 (what is left is the
/// noise of sampling time); asserted: the hybrid below 0.9 of `line:corrected` and below
/// `point:256`.
#[test]
fn the_hybrid_in_time_is_exact_where_vertices_pass() {
    let turning = turning_sliver();
    let sliding = scene(
        40,
        20,
        sliding_square(3.0, 3.0, 12.0, 20.0, 0.0, [1.0, 0.7, 0.3]),
    );
    for (name, sc) in [("turning", &turning), ("sliding", &sliding)] {
        let corrected = rmse_against_exact(sc, "line:corrected");
        let hybrid = rmse_against_exact(sc, "line:hybrid");
        let point = rmse_against_exact(sc, "point:256");
        assert!(hybrid < 0.9 * corrected, "{name}: {hybrid} vs {corrected}");
        assert!(hybrid < point, "{name}: {hybrid} vs point:256 {point}");
    }
}

/// Engines that do not render motion yet are refused by name, as is a piece cap.
#[test]
fn what_cannot_render_motion_is_refused_by_name() {
    use crate::engine::{Engine, Renderer};
    use crate::error::MethodError;
    use crate::frame::Frame;
    let sc = scene(16, 16, sliding_square(2.0, 2.0, 6.0, 4.0, 0.0, [1.0; 3]));
    let frame = Frame::new(&sc, &FilterSpec::default()).unwrap();
    let err = Renderer::new(&frame, Method::Line, Some(Engine::Scanline), 0).unwrap_err();
    assert!(matches!(err, MethodError::MotionEngine { .. }), "{err}");
    let cap = crate::visibility::cap::PieceCap::new(4);
    let err = Renderer::with_cap(&frame, Method::Analytic, None, 0, cap).unwrap_err();
    assert_eq!(err, MethodError::MotionCap);
    assert!(Renderer::new(&frame, Method::Regular, Some(Engine::Scanline), 0).is_ok());
}
