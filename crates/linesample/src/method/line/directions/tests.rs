//! `N` directions: the paper's pair bit for bit, determinism of the stochastic orientations,
//! exactness where the placement is exact, refusals.

use super::*;
use crate::builtin::{generate, BuiltinOptions};
use crate::engine::{pixel, Engine, Renderer};
use crate::film::Image;
use crate::filter::{FilterKind, FilterSpec};
use crate::frame::Frame;
use crate::testutil::on_threads;

fn builtin(name: &str, angle: f64) -> Frame {
    let o = BuiltinOptions {
        width: Some(24),
        height: Some(20),
        angle,
        offset: 0.3,
        ..Default::default()
    };
    let scene = generate(name, &o).unwrap().validate().unwrap();
    Frame::new(&scene, &FilterSpec::default()).unwrap()
}

fn render(frame: &Frame, method: &str, seed: u64) -> Image {
    let m: Method = method.parse().unwrap();
    Renderer::new(frame, m, Some(Engine::Pixel), seed)
        .unwrap()
        .render(None)
}

fn bits(image: &Image) -> Vec<[u32; 3]> {
    image.pixels.iter().map(|p| p.map(f32::to_bits)).collect()
}

#[test]
fn two_fixed_directions_are_the_papers_line_bit_for_bit() {
    // The directed estimator itself at N = 2 (the parser maps `line:2` to `line`, so this
    // builds it by hand), against `line` and `line:corrected` on the per-pixel engine.
    for name in ["starburst", "checker"] {
        let frame = builtin(name, 20.0);
        for placement in [Placement::AlongSample, Placement::Distance] {
            let r = frame.filter().radius();
            let grid = frame.grid(placement.sample_half_length(r));
            let (tris, filter, bg) = (frame.triangles(), frame.filter(), frame.background());
            let line = LineEstimator::new(tris, &grid, filter, bg).with_placement(placement);
            let e = DirectedEstimator::new(line, Directions::PAPER, 99);
            let size = (frame.width(), frame.height());
            let directed = pixel::sweep(&e, size, None);
            let paper = Directions::PAPER.method(placement).to_string();
            assert_eq!(
                bits(&directed),
                bits(&render(&frame, &paper, 0)),
                "{name} {paper}"
            );
        }
    }
}

#[test]
fn stochastic_orientations_are_the_same_at_any_thread_count() {
    let frame = builtin("starburst", 0.0);
    for method in ["line:4:stochastic", "line:corrected:3:stochastic"] {
        let one = on_threads(1, || render(&frame, method, 7));
        let two = on_threads(2, || render(&frame, method, 7));
        assert_eq!(bits(&one), bits(&two), "{method}");
        // And the seed is read: another seed rotates the samples elsewhere.
        assert_ne!(bits(&one), bits(&render(&frame, method, 8)), "{method}");
    }
}

#[test]
fn first_angles_cover_the_turn_between_two_directions() {
    let d = Directions {
        count: 4,
        orientation: Orientation::Stochastic,
    };
    let angles: Vec<f64> = (0..64).map(|i| d.first_angle(3, i, 5)).collect();
    assert!(angles.iter().all(|&a| (0.0..PI / 4.0).contains(&a)));
    // Spread over the range: both halves are drawn among 64 pixels.
    assert!(angles.iter().any(|&a| a < PI / 8.0) && angles.iter().any(|&a| a > PI / 8.0));
    let fixed = Directions { count: 4, ..d };
    let fixed = Directions {
        orientation: Orientation::Fixed,
        ..fixed
    };
    assert_eq!(fixed.first_angle(3, 10, 5), 0.0);
}

#[test]
fn one_straight_edge_is_exact_at_any_direction_under_distance_placement() {
    // Distance placement filters one straight edge exactly from any sample that meets it
    // (`method::placement`), so every blend of such samples is exact too: against
    // `analytic` to 1e-6 (its quadrature and f32 film; `line:corrected` meets the same).
    for angle in [17.0, 52.0] {
        let frame = builtin("edge", angle);
        let exact = render(&frame, "analytic", 0);
        for method in ["line:corrected:4", "line:corrected:5:stochastic"] {
            let img = render(&frame, method, 1);
            let worst = img
                .pixels
                .iter()
                .zip(&exact.pixels)
                .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()))
                .fold(0.0f32, f32::max);
            assert!(worst < 1e-6, "{method} at {angle}: {worst}");
        }
        // The paper's placement at an angle is not exact (Fig. 4): the test can fail.
        let paper = render(&frame, "line:4:stochastic", 1);
        assert_ne!(bits(&paper), bits(&exact));
    }
}

#[test]
fn more_directions_trade_the_45_degree_error_for_one_at_the_axes() {
    // The paper's placement at 45°: both axis samples cross the edge at sin²θ = ½ and see
    // it √2 too sharp (Fig. 4). With 4 fixed directions the 135° sample crosses it at right
    // angles, exactly, and holds g(½)/(2·g(¼) + g(½)) = 62 % of the blend: less error.
    // Along an axis the paper's vertical sample alone crosses the edge (exact), while the
    // 45° and 135° samples of `line:4` cross it too and pull the value off: more error.
    let rmse = |frame: &Frame, m: &str| {
        let exact = render(frame, "analytic", 0);
        crate::metrics::rmse(&render(frame, m, 0), &exact).unwrap()
    };
    let diagonal = builtin("edge", 45.0);
    let (two, four) = (rmse(&diagonal, "line"), rmse(&diagonal, "line:4"));
    assert!(four < 0.5 * two, "45°: line {two} line:4 {four}");
    let axis = builtin("edge", 0.0);
    let (two, four) = (rmse(&axis, "line"), rmse(&axis, "line:4"));
    // 1e-5: the paper's estimator is exact for an axis edge up to the f32 film.
    assert!(
        two < 1e-5 && four > 10.0 * two,
        "0°: line {two} line:4 {four}"
    );
}

#[test]
fn a_covered_pixel_is_its_colour_exactly_in_every_direction() {
    let frame = builtin("tiles", 0.35);
    let img = render(&frame, "line:7:stochastic", 5);
    // The tiles are one colour: every pixel the mesh covers is that colour exactly.
    let centre = img.pixels[(10 * 24 + 12) as usize];
    let ref_ = render(&frame, "line", 0).pixels[(10 * 24 + 12) as usize];
    assert_eq!(centre, ref_);
}

#[test]
fn directions_refuse_separable_filters_and_the_scanline_engine() {
    let o = BuiltinOptions {
        width: Some(8),
        height: Some(8),
        ..Default::default()
    };
    let scene = generate("starburst", &o).unwrap().validate().unwrap();
    let boxed = Frame::new(&scene, &FilterSpec::of(FilterKind::Box)).unwrap();
    let m: Method = "line:4".parse().unwrap();
    let e = Renderer::new(&boxed, m, None, 0).unwrap_err();
    assert!(
        matches!(&e, MethodError::NeedsRadialFilter { method, .. } if method == "line:4"),
        "{e:?}"
    );
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    assert_eq!(Engine::default_for(m), Engine::Pixel);
    let e = Renderer::new(&frame, m, Some(Engine::Scanline), 0).unwrap_err();
    assert_eq!(
        e,
        MethodError::Engine {
            method: "line:4".into(),
            engine: "scanline",
            supported: "pixel".into()
        }
    );
}
