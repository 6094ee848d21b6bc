//! The hybrid against the exact method where it flags, its mask against brute force, and
//! its engines against each other.

use super::HybridMask;
use crate::builtin::{generate, BuiltinOptions};
use crate::engine::Engine;
use crate::filter::FilterSpec;
use crate::frame::Frame;
use crate::method::Method;
use crate::render::{render, RenderOptions};
use crate::scene::{Scene, TriangleDesc};
use crate::testutil::scene_2d;
use glam::DVec2;
use proptest::prelude::*;

/// Flagged pixels are computed by the analytic method itself (the same `f64` arithmetic,
/// the same `f32` rounding), so they agree far inside 1e-6.
const EXACT_TOL: f32 = 1e-6;

/// The engines differ by `line:corrected`'s own tolerance in unflagged pixels (the scanline
/// engine keeps `f32` intermediates, `engine/scanline/tests.rs`).
const ENGINE_TOL: f32 = 1e-5;

fn image(scene: &Scene, method: Method, engine: Engine) -> crate::Image {
    let opts = RenderOptions {
        method,
        engine: Some(engine),
        ..Default::default()
    };
    render(scene, &opts, None).unwrap()
}

fn mask_of(scene: &Scene) -> HybridMask {
    let frame = Frame::new(scene, &FilterSpec::default()).unwrap();
    let r = frame.filter().radius();
    HybridMask::new(
        frame.triangles(),
        &frame.grid(r),
        scene.width,
        scene.height,
        r,
    )
}

fn max_diff_where(a: &crate::Image, b: &crate::Image, keep: impl Fn(u32, u32) -> bool) -> f32 {
    let mut worst = 0.0f32;
    for j in 0..a.height {
        for i in 0..a.width {
            if keep(i, j) {
                let (p, q) = (a.get(i, j), b.get(i, j));
                worst = (0..3).map(|c| (p[c] - q[c]).abs()).fold(worst, f32::max);
            }
        }
    }
    worst
}

/// Thin triangles at random places and depths, some tilted in depth so that they
/// interpenetrate.
fn random_scene(seed: u64, n: u32, size: u32) -> Scene {
    let o = BuiltinOptions {
        width: Some(size),
        height: Some(size),
        count: Some(n),
        offset: seed as f64 * 0.37,
        ..Default::default()
    };
    let mut desc = generate("random", &o).unwrap();
    for (k, t) in desc
        .triangles
        .iter_mut()
        .enumerate()
        .filter(|(k, _)| k % 3 == 0)
    {
        for (m, v) in t.v.iter_mut().enumerate() {
            v[2] += 0.3 * (m as f64 - 1.0) * if k % 2 == 0 { 1.0 } else { -1.0 };
        }
    }
    desc.validate().unwrap()
}

#[test]
fn flagged_pixels_are_the_analytic_values_and_the_rest_line_corrected() {
    let scene = random_scene(1, 40, 40);
    let mask = mask_of(&scene);
    let n = (scene.width * scene.height) as usize;
    assert!(
        mask.flagged() > 0 && mask.flagged() < n,
        "{} of {n}",
        mask.flagged()
    );
    let exact = image(&scene, Method::Analytic, Engine::Pixel);
    let corrected = image(&scene, Method::LineCorrected, Engine::Pixel);
    for engine in [Engine::Pixel, Engine::Scanline] {
        let hybrid = image(&scene, Method::LineHybrid, engine);
        let flagged = max_diff_where(&hybrid, &exact, |i, j| mask.is_flagged(i, j));
        assert!(
            flagged <= EXACT_TOL,
            "{engine:?}: flagged pixels off by {flagged}"
        );
        let rest = max_diff_where(&hybrid, &corrected, |i, j| !mask.is_flagged(i, j));
        let tol = if engine == Engine::Pixel {
            0.0
        } else {
            ENGINE_TOL
        };
        assert!(rest <= tol, "{engine:?}: other pixels off by {rest}");
    }
}

#[test]
fn a_scene_made_only_of_flagged_pixels_is_the_analytic_image() {
    // A sub-pixel triangle every 2 px: every footprint (radius > 1) holds a vertex.
    let mut tris = Vec::new();
    for y in 0..8 {
        for x in 0..8 {
            let (px, py) = (2.0 * x as f64 + 0.3, 2.0 * y as f64 + 0.6);
            let c = [0.1 * x as f64, 0.9, 0.1 * y as f64];
            tris.push(TriangleDesc::flat(
                [
                    [px, py, 0.0],
                    [px + 0.8, py + 0.1, 0.0],
                    [px + 0.2, py + 0.7, 0.0],
                ],
                c,
            ));
        }
    }
    let scene = scene_2d(tris, 16, 16).unwrap();
    assert_eq!(mask_of(&scene).flagged(), 256);
    let exact = image(&scene, Method::Analytic, Engine::Pixel);
    for engine in [Engine::Pixel, Engine::Scanline] {
        let d = image(&scene, Method::LineHybrid, engine).max_abs_diff(&exact);
        assert!(d <= EXACT_TOL, "{engine:?}: {d}");
    }
}

#[test]
fn both_engines_give_the_same_hybrid_image_on_the_paper_scenes() {
    for name in ["starburst", "comb", "checker", "tiles"] {
        let o = BuiltinOptions {
            width: Some(48),
            height: Some(40),
            angle: 17.0,
            offset: 0.25,
            ..Default::default()
        };
        let scene = generate(name, &o).unwrap().validate().unwrap();
        let a = image(&scene, Method::LineHybrid, Engine::Scanline);
        let b = image(&scene, Method::LineHybrid, Engine::Pixel);
        let d = a.max_abs_diff(&b);
        assert!(d <= ENGINE_TOL, "{name}: engines differ by {d}");
    }
}

#[test]
fn the_created_edge_of_interpenetrating_triangles_is_flagged_along_its_length() {
    // A flat square at depth 0.5 (x 2..30, y 4..28) and a quad over the whole image whose
    // depth is x / 20, so the two cross at x = 10 in rows 4..28. In rows 10..20 no vertex is
    // near, and the only edge crossings are on x = 10 or farther than R from x = 16 and 24.
    let flat = |v: [[f64; 3]; 3], c: [f64; 3]| TriangleDesc::flat(v, c);
    let tris = vec![
        flat(
            [[2.0, 4.0, 0.5], [30.0, 4.0, 0.5], [30.0, 28.0, 0.5]],
            [1.0; 3],
        ),
        flat(
            [[2.0, 4.0, 0.5], [30.0, 28.0, 0.5], [2.0, 28.0, 0.5]],
            [1.0; 3],
        ),
        flat(
            [[0.0, 0.0, 0.0], [20.0, 0.0, 1.0], [20.0, 32.0, 1.0]],
            [0.2, 0.4, 0.9],
        ),
        flat(
            [[0.0, 0.0, 0.0], [20.0, 32.0, 1.0], [0.0, 32.0, 0.0]],
            [0.2, 0.4, 0.9],
        ),
    ];
    let scene = scene_2d(tris, 32, 32).unwrap();
    let mask = mask_of(&scene);
    let r = Frame::new(&scene, &FilterSpec::default())
        .unwrap()
        .filter()
        .radius();
    for j in 10..20 {
        for i in 0..32u32 {
            let near = (i as f64 + 0.5 - 10.0).abs() <= r;
            if near {
                assert!(mask.is_flagged(i, j), "({i}, {j})");
            }
        }
        // Far from the created edge and every vertex and crossing, nothing is flagged.
        assert!(
            !mask.is_flagged(16, j) && !mask.is_flagged(24, j),
            "row {j}"
        );
    }
}

/// Where segments `p0p1` and `q0q1` cross, by Cramer's rule on `p0 + s·u = q0 + t·v`
/// (independent of the mask's orientation test).
fn crossing(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2) -> Option<DVec2> {
    let (u, v, w) = (p1 - p0, q1 - q0, q0 - p0);
    let det = u.x * (-v.y) - (-v.x) * u.y;
    if det.abs() < 1e-12 {
        return None;
    }
    let s = (w.x * (-v.y) - (-v.x) * w.y) / det;
    let t = (u.x * w.y - w.x * u.y) / det;
    ((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t)).then(|| p0 + u * s)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Brute force: every pixel whose footprint disk holds a vertex, or a crossing of two
    /// triangles' edges, is flagged.
    #[test]
    fn the_mask_never_misses_a_vertex_or_a_crossing(seed in 0u64..1000, n in 2u32..30) {
        assert_mask_holds_every_feature(&random_scene(seed, n, 24));
    }

    /// The same on deep scenes: up to 120 large triangles overlapping everywhere, so that a
    /// cell holds more pairs than the stop's 32 rows and all its pixels are flagged before
    /// its pairs are done (the pass stops there; issue 30).
    #[test]
    fn the_mask_of_a_deep_scene_never_misses_a_feature(
        tris in prop::collection::vec(
            (
                [
                    (-20.0..44.0f64, -20.0..44.0f64),
                    (-20.0..44.0f64, -20.0..44.0f64),
                    (-20.0..44.0f64, -20.0..44.0f64),
                ],
                0.0..1.0f64,
            ),
            40..120,
        ),
    ) {
        let triangles = tris
            .iter()
            .map(|(v, z)| TriangleDesc::flat(v.map(|(x, y)| [x, y, *z]), [1.0, 0.5, 0.2]))
            .collect();
        if let Some(scene) = scene_2d(triangles, 24, 24) {
            assert_mask_holds_every_feature(&scene);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The one-pixel test the moving hybrid asks at each time flags every pixel the frame's
    /// mask flags (it sees all the triangles, hidden or not, and the whole created edges), on
    /// random scenes with interpenetrating triangles: where nothing moves, the moving
    /// hybrid is never less exact than the static one.
    #[test]
    fn the_one_pixel_feature_test_flags_all_the_mask_flags(seed in 0u64..1000, n in 2u32..30) {
        let scene = random_scene(seed, n, 24);
        let mask = mask_of(&scene);
        let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
        let r = frame.filter().radius();
        let mut scratch = Vec::new();
        for j in 0..24 {
            for i in 0..24 {
                let centre = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
                let one = super::footprint_has_features(frame.triangles(), centre, r, &mut scratch);
                prop_assert!(one || !mask.is_flagged(i, j), "pixel ({i}, {j})");
            }
        }
    }
}

/// Brute force: every pixel whose footprint disk holds a vertex of a triangle seen in its
/// footprint, or a crossing of the edges of two triangles both seen there, is flagged.
/// "Seen" is the nearest triangle at one of 31 × 31 points over the footprint's box (so
/// the brute force may miss a sliver, never invent one): the mask may leave out features of
/// triangles hidden in the whole footprint by one that contains it (issue 30), and nothing
/// else.
fn assert_mask_holds_every_feature(scene: &Scene) {
    let frame = Frame::new(scene, &FilterSpec::default()).unwrap();
    let r = frame.filter().radius();
    let tris = frame.triangles();
    let mask = HybridMask::new(tris, &frame.grid(r), 24, 24, r);
    // Features with the triangles they belong to.
    let mut features: Vec<(DVec2, usize, usize)> = tris
        .iter()
        .enumerate()
        .flat_map(|(k, t)| t.p.map(|p| (p, k, k)))
        .collect();
    for (a, ta) in tris.iter().enumerate() {
        for (b, tb) in tris.iter().enumerate().skip(a + 1) {
            for ka in 0..3 {
                for kb in 0..3 {
                    let (p0, p1) = (ta.p[ka], ta.p[(ka + 1) % 3]);
                    let (q0, q1) = (tb.p[kb], tb.p[(kb + 1) % 3]);
                    features.extend(crossing(p0, p1, q0, q1).map(|x| (x, a, b)));
                }
            }
        }
    }
    let nearest = |x: f64, y: f64| {
        (0..tris.len())
            .filter(|&k| tris[k].contains(x, y))
            .min_by(|&p, &q| {
                (tris[p].depth_at(x, y), tris[p].source)
                    .partial_cmp(&(tris[q].depth_at(x, y), tris[q].source))
                    .unwrap()
            })
    };
    for j in 0..24 {
        for i in 0..24 {
            let c = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
            let mut seen = vec![false; tris.len()];
            for a in 0..=30 {
                for b in 0..=30 {
                    let x = c.x - r + 2.0 * r * a as f64 / 30.0;
                    let y = c.y - r + 2.0 * r * b as f64 / 30.0;
                    if let Some(k) = nearest(x, y) {
                        seen[k] = true;
                    }
                }
            }
            if let Some(f) = features
                .iter()
                .find(|(p, a, b)| p.distance(c) <= r && seen[*a] && seen[*b])
            {
                assert!(mask.is_flagged(i, j), "pixel ({i}, {j}) misses {f:?}");
            }
        }
    }
}
