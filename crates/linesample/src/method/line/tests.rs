//! The per-pixel engine against hand-worked cases and closed forms.

use super::*;
use crate::accel::TriangleGrid;
use crate::filter::{FilterKind, FilterSpec};
use crate::setup::flat_triangle;
use crate::testutil::mass_left_of;

struct Fixture {
    tris: Vec<ScreenTriangle>,
    grid: TriangleGrid,
    filter: Filter,
}

impl Fixture {
    fn new(tris: Vec<ScreenTriangle>, spec: FilterSpec) -> Self {
        let filter = spec.build().unwrap();
        let grid = TriangleGrid::new(&tris, 64, 64, filter.radius());
        Fixture { tris, grid, filter }
    }
    fn engine(&self) -> LineEstimator<'_> {
        LineEstimator::new(&self.tris, &self.grid, &self.filter, DVec3::ZERO)
    }
}

fn paper() -> FilterSpec {
    FilterSpec::default()
}

#[test]
fn fully_covered_pixel_is_exactly_its_colour() {
    let color = [0.3, 0.6, 0.9];
    for kind in FilterKind::ALL {
        let t = flat_triangle(
            0,
            [
                [-100.0, -100.0, 0.0],
                [300.0, -100.0, 0.0],
                [-100.0, 300.0, 0.0],
            ],
            color,
        );
        let fx = Fixture::new(vec![t.unwrap()], FilterSpec::of(kind));
        let mut s = Scratch::default();
        for (i, j) in [(0, 0), (10, 20), (63, 63)] {
            let p = fx.engine().pixel(i, j, &mut s);
            assert_eq!(p.value, DVec3::from_array(color), "{kind:?}");
            assert_eq!(p.horizontal.weight + p.vertical.weight, 0.0);
        }
    }
}

/// A half-plane `y > y0` lit white, as one huge triangle.
fn horizontal_edge(y0: f64) -> ScreenTriangle {
    flat_triangle(
        0,
        [[-500.0, y0, 0.0], [500.0, y0, 0.0], [0.0, y0 + 500.0, 0.0]],
        [1.0; 3],
    )
    .unwrap()
}

/// A half-plane `x > x0` lit white.
fn vertical_edge(x0: f64) -> ScreenTriangle {
    flat_triangle(
        0,
        [[x0, -500.0, 0.0], [x0, 500.0, 0.0], [x0 + 500.0, 0.0, 0.0]],
        [1.0; 3],
    )
    .unwrap()
}

#[test]
fn edge_parallel_to_a_sample_is_analytic_to_1e6() {
    // Pixel (20, 20) has its centre at (20.5, 20.5). With the lit side at distance d past
    // the centre, the exact pixel value is the filter's mass beyond d, computed here by 2D
    // quadrature of f itself: mass{y ≥ d} = mass{x ≤ −d} by the filter's symmetry.
    for kind in FilterKind::ALL {
        let spec = FilterSpec::of(kind);
        let r = spec.build().unwrap().radius();
        for k in 0..=60 {
            let d = -1.3 * r + 2.6 * r * k as f64 / 60.0 + 0.0123;
            let exact = mass_left_of(&spec.build().unwrap(), -d);
            for tri in [horizontal_edge(20.5 + d), vertical_edge(20.5 + d)] {
                let fx = Fixture::new(vec![tri], spec);
                let v = fx.engine().pixel(20, 20, &mut Scratch::default()).value.x;
                assert!((v - exact).abs() < 1e-6, "{kind:?} d={d}: {v} vs {exact}");
            }
        }
    }
}

#[test]
fn edge_exactly_on_the_pixel_centre_is_owned_by_one_side() {
    // Two triangles share the horizontal line y = 20.5, the horizontal sample of pixel
    // (20, 20) lies exactly along it. The top-left rule gives the sample to the triangle
    // below (interior at larger y); the sum of both colours is still exact coverage.
    let below = flat_triangle(
        0,
        [[-500.0, 20.5, 0.0], [500.0, 20.5, 0.0], [0.0, 520.5, 0.0]],
        [1.0, 0.0, 0.0],
    );
    let above = flat_triangle(
        1,
        [[-500.0, 20.5, 0.0], [0.0, -479.5, 0.0], [500.0, 20.5, 0.0]],
        [0.0, 1.0, 0.0],
    );
    let fx = Fixture::new(vec![below.unwrap(), above.unwrap()], paper());
    let e = fx.engine();
    let mut segs = vec![];
    let s = e.sample_of(20, 20, Axis::Horizontal);
    e.segments(&s, &[0, 1], &mut segs);
    assert_eq!(segs.len(), 1, "{segs:?}");
    assert_eq!(segs[0].tri, 0);
    let p = e.pixel(20, 20, &mut Scratch::default());
    assert_eq!(p.horizontal.value, DVec3::new(1.0, 0.0, 0.0));
    assert!((p.vertical.value.x + p.vertical.value.y - 1.0).abs() < 1e-15);
    // The vertical sample crosses the edge perpendicularly: it alone has weight.
    assert_eq!(p.horizontal.weight, 0.0);
    assert_eq!(p.vertical.weight, 1.0);
    assert_eq!(p.value, p.vertical.value);
}

#[test]
fn overlapping_triangles_give_the_hand_worked_segments() {
    // Pixel (2, 2), centre (2.5, 2.5), paper filter (R = 1): the horizontal sample spans
    // x ∈ [1.5, 3.5]. A (far, z = 1) covers x ≥ 2 on that line: t ∈ [−0.5, 1], entering
    // through its edge 2 (the vertical edge x = 2). B (near, z = 0.5) covers x ≤ 3:
    // t ∈ [−1, 0.5], leaving through its vertex (3, 2.5).
    let a = flat_triangle(
        0,
        [[2.0, 0.0, 1.0], [8.0, 2.5, 1.0], [2.0, 5.0, 1.0]],
        [1.0, 0.0, 0.0],
    )
    .unwrap();
    let b = flat_triangle(
        1,
        [[0.0, 0.0, 0.5], [3.0, 2.5, 0.5], [0.0, 5.0, 0.5]],
        [0.0, 0.0, 1.0],
    )
    .unwrap();
    let fx = Fixture::new(vec![a, b], paper());
    let e = fx.engine();
    let s = e.sample_of(2, 2, Axis::Horizontal);
    let mut segs = vec![];
    e.segments(&s, &[0, 1], &mut segs);
    assert_eq!(segs.len(), 2);
    assert_eq!(
        (segs[0].t0, segs[0].t1, segs[0].edge0, segs[0].edge1),
        (-0.5, 1.0, Some(2), None)
    );
    assert_eq!((segs[1].t0, segs[1].t1, segs[1].edge0), (-1.0, 0.5, None));
    let mut vis = Visible::default();
    visibility::resolve(&segs, 1.0, &mut visibility::Scratch::default(), &mut vis);
    let pieces: Vec<_> = vis.pieces.iter().map(|p| (p.t0, p.t1, p.seg)).collect();
    // A's entering edge at −0.5 is hidden behind B.
    assert_eq!(pieces, vec![(-1.0, 0.5, Some(1)), (0.5, 1.0, Some(0))]);
    let r = e.filter_visible(&s, &segs, &vis, &mut Vec::new());
    let f = &fx.filter;
    assert!((r.value.z - f.cdf(0.5)).abs() < 1e-15);
    assert!((r.value.x - (1.0 - f.cdf(0.5))).abs() < 1e-15);
    // B's edge (0, 0) → (3, 2.5): sin²θ to the x axis is 2.5² / (3² + 2.5²).
    assert!((r.weight - 6.25 / 15.25).abs() < 1e-15, "{}", r.weight);
}

#[test]
fn interpenetrating_triangles_split_where_they_cross() {
    // A: depth = x − 2.5, B: depth = 2.5 − x; they cross on the vertical line x = 2.5,
    // through the centre of pixel (2, 2). A (red) is nearer left of it, B (blue) right.
    let v = [[-10.0, -10.0], [20.0, -10.0], [-10.0, 20.0]];
    let a = flat_triangle(0, v.map(|p| [p[0], p[1], p[0] - 2.5]), [1.0, 0.0, 0.0]).unwrap();
    let b = flat_triangle(1, v.map(|p| [p[0], p[1], 2.5 - p[0]]), [0.0, 0.0, 1.0]).unwrap();
    let fx = Fixture::new(vec![a, b], paper());
    let e = fx.engine();
    let s = e.sample_of(2, 2, Axis::Horizontal);
    let mut segs = vec![];
    e.segments(&s, &[0, 1], &mut segs);
    let mut vis = Visible::default();
    visibility::resolve(&segs, 1.0, &mut visibility::Scratch::default(), &mut vis);
    let pieces: Vec<_> = vis.pieces.iter().map(|p| (p.t0, p.t1, p.seg)).collect();
    assert_eq!(pieces, vec![(-1.0, 0.0, Some(0)), (0.0, 1.0, Some(1))]);
    assert_eq!(
        vis.boundaries[0].unwrap().kind,
        BoundaryKind::Created { a: 0, b: 1 }
    );
    let p = e.pixel(2, 2, &mut Scratch::default());
    // The created edge is vertical: all weight on the horizontal sample, which sees half red
    // and half blue by the filter's symmetry.
    assert_eq!(p.horizontal.weight, 1.0);
    assert_eq!(p.vertical.weight, 0.0);
    assert!((p.value.x - 0.5).abs() < 1e-12 && (p.value.z - 0.5).abs() < 1e-12);
}

#[test]
fn hidden_edges_carry_no_weight() {
    // A small triangle entirely behind a full-screen one: its edges are obscured.
    let front = flat_triangle(
        0,
        [
            [-100.0, -100.0, 0.0],
            [300.0, -100.0, 0.0],
            [-100.0, 300.0, 0.0],
        ],
        [0.5; 3],
    )
    .unwrap();
    let back = flat_triangle(
        1,
        [[19.0, 19.0, 1.0], [22.0, 20.0, 1.0], [20.0, 22.0, 1.0]],
        [1.0; 3],
    )
    .unwrap();
    let fx = Fixture::new(vec![front, back], paper());
    let p = fx.engine().pixel(20, 20, &mut Scratch::default());
    assert_eq!(p.value, DVec3::splat(0.5));
    assert_eq!(p.horizontal.weight + p.vertical.weight, 0.0);
}

#[test]
fn vertex_colours_are_integrated_exactly_along_the_sample() {
    // Colour = x/64 across a full-screen triangle: linear, so the filtered value at a pixel
    // is the colour at its centre (the filter is symmetric).
    let v = [
        [-64.0, -64.0, 0.0],
        [192.0, -64.0, 0.0],
        [-64.0, 192.0, 0.0],
    ];
    let colors = v.map(|p| DVec3::splat(p[0] / 64.0 + 2.0));
    let t = ScreenTriangle::new(0, v.map(DVec3::from_array), colors).unwrap();
    let fx = Fixture::new(vec![t], paper());
    let p = fx.engine().pixel(10, 5, &mut Scratch::default());
    assert!(
        (p.value.x - (10.5 / 64.0 + 2.0)).abs() < 1e-12,
        "{}",
        p.value.x
    );
}

/// Pixel (10, 10) of a surface of two rectangles that share the horizontal edge `y = 10.7`
/// (colours `0.5` above, `0.5 + jump` below; the bottom one at depth `bottom_depth`, the top
/// at 0), each split by a diagonal far from the pixel, with a black triangle in front whose
/// vertical edge `x = 10.3` the horizontal sample crosses. The vertical sample crosses only
/// the shared edge.
fn shared_edge_pixel(jump: f64, bottom_depth: f64) -> PixelResult {
    let (top, bottom) = ([0.5; 3], [0.5 + jump; 3]);
    let d = bottom_depth;
    let tri = |k: u32, v: [[f64; 3]; 3], c: [f64; 3]| flat_triangle(k, v, c).unwrap();
    let tris = vec![
        tri(
            0,
            [
                [-100.0, -100.0, -1.0],
                [10.3, -100.0, -1.0],
                [10.3, 100.0, -1.0],
            ],
            [0.0; 3],
        ),
        tri(
            1,
            [[0.0, 0.0, 0.0], [30.0, 0.0, 0.0], [30.0, 10.7, 0.0]],
            top,
        ),
        tri(
            2,
            [[0.0, 0.0, 0.0], [30.0, 10.7, 0.0], [0.0, 10.7, 0.0]],
            top,
        ),
        tri(
            3,
            [[0.0, 10.7, d], [30.0, 10.7, d], [30.0, 30.0, d]],
            bottom,
        ),
        tri(4, [[0.0, 10.7, d], [30.0, 30.0, d], [0.0, 30.0, d]], bottom),
    ];
    let fx = Fixture::new(tris, paper());
    fx.engine().pixel(10, 10, &mut Scratch::default())
}

#[test]
fn a_shared_edge_weighs_in_proportion_to_its_colour_change() {
    // sin²θ = 1 for both edges against the sample crossing them; the silhouette counts
    // fully, the shared edge by its jump (exact: sin² of an axis-aligned edge is 1 exactly).
    for jump in [0.5, 0.01, 1e-6] {
        let p = shared_edge_pixel(jump, 0.0);
        assert_eq!(p.horizontal.weight, 1.0, "jump {jump}");
        assert!(
            (p.vertical.weight - jump).abs() <= 1e-15,
            "jump {jump}: vertical weight {}",
            p.vertical.weight
        );
    }
    // A jump of 1 or more (black to white, or HDR) counts fully.
    assert_eq!(shared_edge_pixel(1.5, 0.0).vertical.weight, 1.0);
}

#[test]
fn a_shared_edge_with_no_colour_change_gives_no_weight_and_the_blend_is_continuous() {
    assert_eq!(shared_edge_pixel(0.0, 0.0).vertical.weight, 0.0);
    // As the jump tends to 0 the pixel tends to the no-jump value (the earlier all-or-nothing
    // rule jumped by a quarter of the samples' difference here, 0.5·|v_v − v_h| ≈ 0.1, as
    // soon as the jump passed 1e-9). Bound: the horizontal sample does not see the bottom
    // rectangle; the vertical one moves by ≤ jump (its colour there moves by jump, on
    // filter mass ≤ 1); the blend factor is g(x) ≤ 3x² with x = jump/(1 + jump) ≤ jump.
    // So the pixel moves by at most jump + 3·jump²·|v_v − v_h| ≤ 2·jump.
    let flat = shared_edge_pixel(0.0, 0.0).value;
    for jump in [1e-3, 1e-6, 1e-8] {
        let v = shared_edge_pixel(jump, 0.0).value;
        assert!(
            (v - flat).abs().max_element() <= 2.0 * jump,
            "jump {jump}: {v} against {flat}"
        );
    }
}

#[test]
fn a_silhouette_over_an_aligned_edge_keeps_its_full_weight() {
    // The same geometry with the bottom rectangle behind (depth 1): the edge at y = 10.7 is
    // now the top rectangle's silhouette over the bottom one, not a shared edge: sin²θ = 1
    // whatever the jump.
    for jump in [0.5, 0.01] {
        let p = shared_edge_pixel(jump, 1.0);
        assert_eq!(p.vertical.weight, 1.0, "jump {jump}");
    }
}

#[test]
fn is_shared_edge_needs_both_ends_on_edges_at_one_depth() {
    let seg = |t0: f64, t1: f64, depth_c: f64, e0: Option<u8>, e1: Option<u8>| Segment {
        t0,
        t1,
        depth_c,
        depth_slope: 0.0,
        tri: 0,
        source: 0,
        edge0: e0,
        edge1: e1,
    };
    let left = seg(-1.0, 0.25, 0.0, None, Some(1));
    assert!(is_shared_edge(
        &left,
        &seg(0.25, 1.0, 0.0, Some(2), None),
        0.25
    ));
    // The right segment does not start on an edge there (a T-junction: it continues).
    assert!(!is_shared_edge(
        &left,
        &seg(0.25, 1.0, 0.0, None, None),
        0.25
    ));
    // It starts an ulp later: not the same endpoint.
    let later = f64::from_bits(0.25f64.to_bits() + 1);
    assert!(!is_shared_edge(
        &left,
        &seg(later, 1.0, 0.0, Some(2), None),
        0.25
    ));
    // Another depth: a silhouette over an edge behind.
    assert!(!is_shared_edge(
        &left,
        &seg(0.25, 1.0, 0.5, Some(2), None),
        0.25
    ));
}

#[test]
fn overlapping_triangles_make_no_shared_edges_so_their_weights_are_the_papers() {
    // A boundary against the background is never shared (both sides must be segments), so
    // single triangles and disjoint ones weigh every edge by sin²θ·1, the paper's rule, by
    // construction. What could go wrong is a silhouette over another triangle (a T-junction)
    // or two crossing edges taken for a shared edge: random triples of overlapping triangles
    // at random depths give hundreds of triangle-to-triangle boundaries (896), none shared.
    let mut rng = crate::sample::rng::SplitMix64::new(7);
    let mut checked = 0;
    for case in 0..20 {
        let tris: Vec<_> = (0..3)
            .filter_map(|k| {
                let mut c = |lo: f64, hi: f64| lo + (hi - lo) * rng.next_f64();
                let v = [0, 1, 2].map(|_| [c(-2.0, 26.0), c(-2.0, 26.0), c(0.0, 1.0)]);
                flat_triangle(k, v, [c(0.1, 1.0); 3])
            })
            .collect();
        let fx = Fixture::new(tris, paper());
        let e = fx.engine();
        let (mut segs, mut vis) = (vec![], Visible::default());
        let mut scratch = visibility::Scratch::default();
        for j in 0..24 {
            for i in 0..24 {
                for axis in [Axis::Horizontal, Axis::Vertical] {
                    let s = e.sample_of(i, j, axis);
                    e.segments(&s, fx.grid.candidates(i, j), &mut segs);
                    visibility::resolve(&segs, s.radius, &mut scratch, &mut vis);
                    for (k, b) in vis.boundaries.iter().enumerate() {
                        let (Some(b), Some(a), Some(c)) =
                            (b, vis.pieces[k].seg, vis.pieces[k + 1].seg)
                        else {
                            continue;
                        };
                        checked += 1;
                        assert!(
                            !is_shared_edge(&segs[a], &segs[c], b.t),
                            "case {case}, pixel ({i}, {j}) {axis:?}"
                        );
                    }
                }
            }
        }
    }
    assert!(
        checked > 500,
        "only {checked} triangle-to-triangle boundaries"
    );
}
