//! The moving-edge claim of issue 6: an edge moving 1/100 pixel a frame changes line
//! sampling's pixels every frame by a small amount, never by more than a derived bound.
//!
//! **The bound.** For one straight edge at 45° to both line samples, each sample meets the
//! edge at `d/sin 45° = √2·d` from the pixel centre (`d` the signed distance from the centre
//! to the edge; Jones & Perry footnote 5), so both samples see `T(√2 d)`, `T` the marginal's
//! summed-area table. Their weights are equal (`sin² 45°` each), and they enter and leave the
//! footprint together, so the cubic blend's factor is constant (1/2) and the pixel is
//! `v(d) = T(√2 d)`. Then `|dv/dd| = √2·m(√2 d) ≤ √2·max m`, and a step of `δ = 0.01` px
//! changes a pixel by at most `√2·max m·δ` (mean value theorem). For the paper's filter
//! (Gaussian σ = 0.5 truncated at R = 1), `max m = m(0) ≈ 0.881`, so the bound is ≈ 0.01246.
//! Pixel values are stored as f32 (relative rounding 6e-8), hence the 1e-6 slack.
//!
//! At another angle θ between the edge and the horizontal sample, the weights are
//! `w_h = sin²θ`, `w_v = cos²θ`, the blend factor `b = 3x² − 2x³` with `x = cos²θ`, and
//! `v = (1 − b)·T(d/sin θ) + b·T(d/cos θ)`, so `|dv/dd| ≤ max m·((1 − b)/sin θ + b/cos θ)`
//! (the first term is absent at θ = 0, where b = 1). At 30° this is `1.2868·max m`, a step
//! of at most 0.01133 for the paper's filter.

use linesample::animation::{builtin_animation, Animation, AnimationOptions};
use linesample::temporal::{self, reference};
use linesample::{render, FilterSpec, Method, RenderOptions};

fn creep(angle: f64, frames: u32, size: u32) -> Animation {
    let o = AnimationOptions {
        frames: Some(frames),
        width: Some(size),
        height: Some(size),
        angle: Some(angle),
        ..Default::default()
    };
    builtin_animation("edge-creep", &o)
        .unwrap()
        .validate()
        .unwrap()
}

fn sequence(anim: &Animation, method: Method) -> Vec<Vec<f64>> {
    let opts = RenderOptions {
        method,
        filter: FilterSpec::default(),
        ..Default::default()
    };
    (0..anim.frames())
        .map(|f| temporal::luminance(&render(&anim.frame(f), &opts, None).unwrap()))
        .collect()
}

/// `max_t m(t)` of the paper filter, on a fine grid (the marginal is smooth).
fn max_marginal() -> f64 {
    let f = FilterSpec::default().build().unwrap();
    (0..=4000)
        .map(|k| f.marginal(-1.0 + k as f64 / 2000.0))
        .fold(0.0, f64::max)
}

/// Signed distance of pixel `k`'s centre from frame `f`'s edge (vertices 0 → 1).
fn distance(anim: &Animation, f: u32, k: usize) -> f64 {
    let w = anim.base().width as usize;
    let (x, y) = ((k % w) as f64 + 0.5, (k / w) as f64 + 0.5);
    let v = anim.frame(f).triangles[0].v;
    let d = (v[1] - v[0]).normalize();
    d.x * (y - v[0].y) - d.y * (x - v[0].x)
}

/// The bound of the module docs for an edge at `angle` degrees, per unit of `max m · δ`.
fn slope_factor(angle: f64) -> f64 {
    let (s, c) = angle.to_radians().sin_cos();
    let x = c * c;
    let b = x * x * (3.0 - 2.0 * x);
    let h = if s.abs() < 1e-12 { 0.0 } else { (1.0 - b) / s };
    h + b / c
}

#[test]
fn the_step_bound_holds_and_is_reached_at_other_angles() {
    let max_m = max_marginal();
    // 45° is the next test; 0° is exact (edge-exact equals line sampling there).
    let angle = 30.0;
    let m = sequence(&creep(angle, 101, 6), Method::Line);
    let bound = slope_factor(angle) * max_m * 0.01;
    let step = temporal::max_step(&m);
    assert!(
        step <= bound + 1e-6,
        "{angle}°: max step {step} > bound {bound}"
    );
    assert!(
        step > 0.97 * bound,
        "{angle}°: max step {step} far below bound {bound}"
    );
    assert!((slope_factor(45.0) - 2f64.sqrt()).abs() < 1e-12);
    assert!((slope_factor(30.0) - 1.286_78).abs() < 1e-5);
    assert_eq!(slope_factor(0.0), 1.0);
}

#[test]
fn line_sampling_steps_are_small_bounded_and_never_zero_near_the_edge() {
    let anim = creep(45.0, 101, 8);
    let m = sequence(&anim, Method::Line);
    let max_m = max_marginal();
    assert!((max_m - 0.8808).abs() < 0.0001, "max m = {max_m}");
    let bound = 2f64.sqrt() * max_m * 0.01;
    let step = temporal::max_step(&m);
    assert!(step <= bound + 1e-6, "max step {step} > bound {bound}");
    // The bound is tight: some pixel centre passes close to the edge, where v' ≈ √2·m(0).
    assert!(
        step > 0.97 * bound,
        "max step {step} far below bound {bound}"
    );
    // Every frame, every pixel whose centre is within 0.6 px of the edge (both samples
    // cross it: √2·0.6 < R = 1) changes. There the slope is at least √2·m(0.85) ≈ 0.22, so
    // a step changes it by ≳ 0.002; the threshold 1e-4 is far above f32 rounding (6e-8).
    for (t, pair) in m.windows(2).enumerate() {
        let t = t as u32;
        for (k, (a, b)) in pair[0].iter().zip(&pair[1]).enumerate() {
            let d = distance(&anim, t, k)
                .abs()
                .min(distance(&anim, t + 1, k).abs());
            let dv = (b - a).abs();
            assert!(
                d >= 0.6 || dv > 1e-4,
                "frame {t}, pixel {k} (d = {d:.3}) changed by {dv}"
            );
        }
    }
}

/// Against the exact sequence (edge-exact), line sampling's flicker is far below regular
/// sampling's, whose pixels jump by the full contrast when the edge crosses their centre.
#[test]
fn line_flickers_far_less_than_regular_on_the_creeping_edge() {
    let anim = creep(45.0, 101, 8);
    let r: Vec<Vec<f64>> = (0..anim.frames())
        .map(|f| {
            let img = reference::edge_exact(&anim.frame(f), &FilterSpec::default()).unwrap();
            temporal::luminance(&img)
        })
        .collect();
    let line = temporal::flicker(&sequence(&anim, Method::Line), &r).unwrap();
    let regular_seq = sequence(&anim, Method::Regular);
    let regular = temporal::flicker(&regular_seq, &r).unwrap();
    // Over 1 px of travel the edge crosses pixel centres (they lie 1/√2 px apart across it).
    assert_eq!(temporal::max_step(&regular_seq), 1.0);
    assert!(line < regular / 10.0, "line {line}, regular {regular}");
}
