//! Issue 29's real meshes: a smooth-shaded torus and a scanned-looking sphere full of
//! slivers, under a camera, against the analytic reference. `line:corrected` and
//! `line:hybrid` once read colour planes where their triangles are not (a sliver seen
//! edge-on at a silhouette has a steep plane) and painted a rim: 0.96 on a torus whose
//! colours are at most 0.9. The bounds are the issue's: both below 0.1 max abs error,
//! plain `line` below 0.25 (the paper's edge errors), and `line:hybrid`'s RMSE at or below
//! `point:16`'s. (The edge-on fan of `colour_range.rs` is no such case: seen from the
//! front its 17 triangles overlap, and a pixel holds several edges at several angles and
//! their vertices, which no one edge describes; `line:corrected` errs by 0.11 there, by its
//! placement's rule, not by reading a plane outside its triangle, and `point:16` by 0.09.)

use linesample::metrics::{max_abs_error, rmse};
use linesample::{render, Image, Method, RenderOptions, Scene, SceneDesc};
use linesample_bench::meshes::{scanned_sphere, smooth_torus};

fn image(scene: &Scene, method: &str) -> Image {
    let opts = RenderOptions {
        method: method.parse::<Method>().unwrap(),
        ..Default::default()
    };
    render(scene, &opts, None).unwrap()
}

/// Each method's (max abs error, RMSE) against `analytic`.
fn errors(scene: &Scene) -> Vec<(&'static str, f64, f64)> {
    let reference = image(scene, "analytic");
    ["line", "line:corrected", "line:hybrid", "point:16"]
        .into_iter()
        .map(|m| {
            let img = image(scene, m);
            let max = max_abs_error(&img, &reference).unwrap();
            (m, max, rmse(&img, &reference).unwrap())
        })
        .collect()
}

fn assert_issue_bounds(what: &str, desc: SceneDesc) {
    let e = errors(&desc.validate().expect("the meshes are valid"));
    let of = |m: &str| *e.iter().find(|r| r.0 == m).unwrap();
    let report = format!("{what}: {e:?}");
    assert!(of("line").1 < 0.25, "{report}");
    assert!(of("line:corrected").1 < 0.1, "{report}");
    assert!(of("line:hybrid").1 < 0.1, "{report}");
    assert!(of("line:hybrid").2 <= of("point:16").2, "{report}");
}

#[test]
fn a_smooth_torus_has_no_bright_rim_at_its_silhouette() {
    assert_issue_bounds("torus", smooth_torus(96, 48, 24, [0.0, -3.2, 1.6]));
}

#[test]
fn a_sphere_of_slivers_has_no_bright_rim_at_its_silhouette() {
    assert_issue_bounds(
        "scanned sphere",
        scanned_sphere(96, 24, 12, [0.4, 0.9, 3.2]),
    );
}
