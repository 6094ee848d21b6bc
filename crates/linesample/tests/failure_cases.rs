//! The paper's failure cases (§4.3), traced to the sample: the largest steps the temporal
//! study reports are pinned here with their mechanism, so that a change to the estimator
//! that moves them is seen, and so that `docs/results.md`'s explanation stays true.

use linesample::animation::{builtin_animation, Animation, AnimationOptions};
use linesample::blend::cubic_blend;
use linesample::frame::Frame;
use linesample::method::line::{LineEstimator, PixelResult};
use linesample::{render, FilterSpec, Method, RenderOptions, Scene};

fn line_pixel(scene: &Scene, i: u32, j: u32) -> PixelResult {
    let frame = Frame::new(scene, &FilterSpec::default()).unwrap();
    let grid = frame.grid(frame.filter().radius());
    let est = LineEstimator::new(frame.triangles(), &grid, frame.filter(), frame.background());
    est.pixel(i, j, &mut Default::default())
}

fn analytic(scene: &Scene, i: u32, j: u32) -> f64 {
    let o = RenderOptions {
        method: Method::Analytic,
        ..Default::default()
    };
    render(scene, &o, None).unwrap().get(i, j)[0] as f64
}

/// `starburst-rotate`'s largest line step, 0.466 at pixel (64, 89) from frame 0 to 1, is the
/// paper's "endpoints on thin rectangular polygons". Spike 18 points straight down; its
/// square end crosses the pixel's vertical sample near the sample's end (y ≈ 90.47 of
/// [88.5, 90.5]), nearly perpendicularly, which gives that sample a weight of 1. The
/// spike's right side runs 1.2° from the same sample: turning the spike 0.1° moves the side
/// by 0.04 px, which sweeps its crossing along the whole sample, so the vertical sample
/// goes from inside the spike (0.999) to almost outside (0.106) in one frame while its
/// weight stays 1, and the blend follows it by half. The horizontal sample and the exact
/// value move by 0.04. Two frames on, the vertical sample leaves the spike and crosses
/// nothing (weight 0): line sampling is back on the exact value.
#[test]
fn the_starburst_step_is_a_thin_spikes_end_on_the_vertical_sample() {
    let desc = builtin_animation("starburst-rotate", &AnimationOptions::default()).unwrap();
    let anim = Animation::from_json(&serde_json::to_string(&desc).unwrap()).unwrap();
    let (i, j) = (64, 89);
    let frames: Vec<Scene> = (0..3).map(|f| anim.frame(f)).collect();
    let p: Vec<PixelResult> = frames.iter().map(|s| line_pixel(s, i, j)).collect();
    let exact: Vec<f64> = frames.iter().map(|s| analytic(s, i, j)).collect();
    for q in &p {
        let blended = cubic_blend(
            q.horizontal.value,
            q.vertical.value,
            q.horizontal.weight,
            q.vertical.weight,
        );
        assert_eq!(
            q.value, blended,
            "the pixel is the paper's blend of its samples"
        );
    }
    let (v0, v1) = (p[0].vertical, p[1].vertical);
    assert!(v0.value.x > 0.99 && v1.value.x < 0.15, "{v0:?} → {v1:?}");
    assert!((v0.weight - 1.0).abs() < 0.01 && (v1.weight - 1.0).abs() < 0.01);
    let step = p[1].value.x - p[0].value.x;
    assert!((step + 0.466).abs() < 0.001, "the study's max step: {step}");
    assert!((exact[1] - exact[0]).abs() < 0.05, "{exact:?}");
    let h_move = (p[1].horizontal.value.x - p[0].horizontal.value.x).abs();
    assert!(h_move < 0.05, "{h_move}");
    // Frame 2: the vertical sample crosses nothing; line sampling equals its horizontal
    // sample and is within 0.001 of the exact value.
    assert_eq!(p[2].vertical.weight, 0.0);
    assert!(
        (p[2].value.x - exact[2]).abs() < 1e-3,
        "{} vs {}",
        p[2].value.x,
        exact[2]
    );
}

fn render_with(scene: &Scene, method: Method) -> linesample::Image {
    let o = RenderOptions {
        method,
        ..Default::default()
    };
    render(scene, &o, None).unwrap()
}

/// `line:hybrid` takes the exact integral where the §4.3 cases put a vertex in the
/// footprint: the corner entering pixel (8, 8) of `corner-enter` (line sampling reads 0
/// while the corner touches neither sample, then jumps), and the 45° checker's pixel
/// (32, 9) at frame 10, whose vertical sample runs along a white square's diagonal and
/// through a checker vertex (`line:corrected` reads 0.222 there, the exact value 0.512).
/// The tolerance is the f32 rounding of the image (the values are the analytic method's).
#[test]
fn the_hybrid_is_exact_at_the_corner_and_checker_failures() {
    for (name, frame, (i, j)) in [("corner-enter", 22, (8, 8)), ("checker-45", 10, (32, 9))] {
        let desc = builtin_animation(name, &AnimationOptions::default()).unwrap();
        let anim = Animation::from_json(&serde_json::to_string(&desc).unwrap()).unwrap();
        let scene = anim.frame(frame);
        let exact = analytic(&scene, i, j);
        let hybrid = render_with(&scene, Method::LineHybrid).get(i, j)[0] as f64;
        let corrected = render_with(&scene, Method::LineCorrected).get(i, j)[0] as f64;
        assert!((hybrid - exact).abs() < 1e-6, "{name}: {hybrid} vs {exact}");
        assert!(
            (corrected - exact).abs() > 0.1,
            "{name}: the failure is still there for line:corrected ({corrected} vs {exact})"
        );
    }
}

/// The 45° checkerboard's "all-white pixels" (§4.3): with `line` a pixel near a white
/// square's corner reads white while black wedges fill part of its footprint, because
/// neither axis sample crosses them (about 200 such pixels a frame, exact value below 0.99).
/// `line:corrected` leaves none. Its squares' diagonals (axis-aligned at 45°) are shared
/// edges with no colour change, so under the shared-edge rule (`docs/line-sampling.md`)
/// they carry no blend weight: counting them as the paper's literal rule would (every visible
/// edge weighs `sin²θ`) raised `line:corrected`'s RMSE on these frames from 0.0373–0.0379 to
/// 0.0402–0.0412 (measured by patching the rule out), so the bound 0.039 pins the rule.
/// Border pixels (2 px) are left out: the board does not reach past the image.
#[test]
fn the_45_degree_checkers_diagonals_take_no_weight_and_no_pixel_reads_all_white() {
    let desc = builtin_animation("checker-45", &AnimationOptions::default()).unwrap();
    let anim = Animation::from_json(&serde_json::to_string(&desc).unwrap()).unwrap();
    for frame in [0, 5, 10, 15] {
        let scene = anim.frame(frame);
        let exact = render_with(&scene, Method::Analytic);
        let stats = |img: &linesample::Image| {
            let (mut se, mut n, mut white) = (0.0f64, 0usize, 0usize);
            for j in 2..scene.height - 2 {
                for i in 2..scene.width - 2 {
                    let (v, e) = (img.get(i, j)[0] as f64, exact.get(i, j)[0] as f64);
                    se += (v - e) * (v - e);
                    n += 1;
                    white += usize::from(v >= 0.999 && e < 0.99);
                }
            }
            ((se / n as f64).sqrt(), white)
        };
        let (_, line_white) = stats(&render_with(&scene, Method::Line));
        let (rmse, white) = stats(&render_with(&scene, Method::LineCorrected));
        assert!(
            line_white > 100,
            "frame {frame}: line's failure is gone ({line_white})"
        );
        assert_eq!(
            white, 0,
            "frame {frame}: line:corrected reads all-white pixels"
        );
        assert!(rmse < 0.039, "frame {frame}: line:corrected RMSE {rmse}");
    }
}
