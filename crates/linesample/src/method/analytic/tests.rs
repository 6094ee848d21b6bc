//! The analytic method against an independent numerical 2D integration, and invariants.
//!
//! **Reference.** [`reference`] never clips polygons: it integrates the image times the
//! filter as an iterated integral. For each `y`, the visible spans along the horizontal
//! line are found in 1D from the triangles' edge equations and depth planes (span ends
//! and pairwise depth crossings, nearest surface at each sub-interval's midpoint, ties to
//! the lower source then index), and `∫ f·c dx` over each is taken by adaptive
//! Gauss–Kronrod split at the profile's knots; the outer integral in `y` is adaptive
//! Gauss–Kronrod split at every height where the inner integral can have a kink
//! ([`kink_heights`]), inner tolerance 1e-13, outer 1e-12. Transposing a scene (which
//! changes the reference's path but not the value) moves it by below 1e-15.

use super::*;
use crate::builtin::{generate, BuiltinOptions, TILES_COLOR};
use crate::filter::{FilterKind, FilterSpec, Support};
use crate::quadrature::gk15;
use crate::scene::Scene;

/// Filters under test: every family, default parameters, plus non-default Gaussians and a
/// rescaled separable filter.
fn filters() -> Vec<Filter> {
    let mut v: Vec<Filter> = FilterKind::ALL
        .into_iter()
        .map(|k| FilterSpec::of(k).build().unwrap())
        .collect();
    for (kind, sigma, radius) in [
        (FilterKind::Gaussian, Some(0.3), Some(1.5)),
        (FilterKind::Gaussian, Some(0.8), Some(1.7)),
        (FilterKind::Tent, None, Some(1.5)),
    ] {
        v.push(
            FilterSpec {
                kind,
                sigma,
                radius,
            }
            .build()
            .unwrap(),
        );
    }
    v
}

/// xorshift64*, so the random cases are reproducible without a dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    fn color(&mut self) -> DVec3 {
        DVec3::new(self.next(), self.next(), self.next())
    }
}

// ---------- independent reference: iterated adaptive Gauss–Kronrod ----------

/// Adaptive G7–K15 for three components at once: [`gk15`] on each component, the error
/// the largest of the three. The integrand is evaluated once per node: the first pass
/// records the vectors, the next two replay them (`gk15` visits its nodes in a fixed
/// order).
fn integrate3(f: &dyn Fn(f64) -> DVec3, a: f64, b: f64, tol: f64, depth: u32) -> DVec3 {
    use std::cell::RefCell;
    if b <= a {
        return DVec3::ZERO;
    }
    let memo = RefCell::new((Vec::with_capacity(15), 0usize));
    let (kx, ex) = gk15(
        &|t| {
            let v = f(t);
            memo.borrow_mut().0.push(v);
            v.x
        },
        a,
        b,
    );
    let replay = |c: usize| {
        memo.borrow_mut().1 = 0;
        gk15(
            &|_| {
                let mut m = memo.borrow_mut();
                let v = m.0[m.1];
                m.1 += 1;
                v[c]
            },
            a,
            b,
        )
    };
    let (ky, ey) = replay(1);
    let (kz, ez) = replay(2);
    if ex.max(ey).max(ez) <= tol || depth >= 40 {
        return DVec3::new(kx, ky, kz);
    }
    let m = 0.5 * (a + b);
    integrate3(f, a, m, 0.5 * tol, depth + 1) + integrate3(f, m, b, 0.5 * tol, depth + 1)
}

/// `∫ g` over `[a, b]` split at `cuts`.
fn integrate3_split(g: &dyn Fn(f64) -> DVec3, a: f64, b: f64, cuts: &[f64], tol: f64) -> DVec3 {
    let mut pts = vec![a, b];
    pts.extend(cuts.iter().copied().filter(|&c| c > a && c < b));
    pts.sort_by(f64::total_cmp);
    let total = (b - a).max(1e-300);
    pts.windows(2)
        .map(|w| integrate3(g, w[0], w[1], tol * (w[1] - w[0]) / total, 0))
        .sum()
}

/// The x-interval `[lo, hi]` of triangle `t` on the line at height `y`, from its edge
/// equations alone.
fn span_at(t: &ScreenTriangle, y: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for e in &t.edges {
        // a·(x − oₓ) + b·(y − o_y) ≥ 0.
        let rest = e.b * (y - e.origin.y);
        if e.a > 0.0 {
            lo = lo.max(e.origin.x - rest / e.a);
        } else if e.a < 0.0 {
            hi = hi.min(e.origin.x - rest / e.a);
        } else if rest < 0.0 {
            return None;
        }
    }
    (hi > lo).then_some((lo, hi))
}

/// The nearest triangle at `(x, y)` among `on` (indices covering the point's interval).
fn nearest(tris: &[ScreenTriangle], on: &[usize], x: f64, y: f64) -> Option<usize> {
    on.iter().copied().min_by(|&a, &b| {
        let ka = (tris[a].depth_at(x, y), tris[a].source, a);
        let kb = (tris[b].depth_at(x, y), tris[b].source, b);
        ka.partial_cmp(&kb).unwrap()
    })
}

/// The filtered value of `tris` over `background` at `centre`, by iterated integration.
fn reference(tris: &[ScreenTriangle], centre: DVec2, filter: &Filter, background: DVec3) -> DVec3 {
    reference_tol(tris, centre, filter, background, 1e-13, 1e-12)
}

fn reference_tol(
    tris: &[ScreenTriangle],
    centre: DVec2,
    filter: &Filter,
    background: DVec3,
    tol_in: f64,
    tol_out: f64,
) -> DVec3 {
    let r = filter.radius();
    let knots: Vec<f64> = match filter.profile() {
        Some(p) => p.knots().to_vec(),
        None => vec![],
    };
    let inner = |y: f64| -> DVec3 {
        let ly = y - centre.y;
        let half = match filter.support() {
            Support::Disk => (r * r - ly * ly).max(0.0).sqrt(),
            Support::Square => r,
        };
        let (x0, x1) = (centre.x - half, centre.x + half);
        if x1 <= x0 {
            return DVec3::ZERO;
        }
        // 1D visibility along the line: cut at span ends and depth crossings.
        let spans: Vec<(usize, f64, f64)> = tris
            .iter()
            .enumerate()
            .filter_map(|(k, t)| span_at(t, y).map(|(a, b)| (k, a.max(x0), b.min(x1))))
            .filter(|s| s.2 > s.1)
            .collect();
        let mut cuts = vec![x0, x1];
        for (n, &(ka, a0, a1)) in spans.iter().enumerate() {
            cuts.extend([a0, a1]);
            for &(kb, b0, b1) in &spans[n + 1..] {
                let (ta, tb) = (&tris[ka], &tris[kb]);
                // depth_a(x) − depth_b(x) is linear in x: find its zero.
                let (da0, da1) = (ta.depth_at(x0, y), ta.depth_at(x1, y));
                let (db0, db1) = (tb.depth_at(x0, y), tb.depth_at(x1, y));
                let (g0, g1) = (da0 - db0, da1 - db1);
                if g0 != g1 {
                    let x = x0 + (x1 - x0) * g0 / (g0 - g1);
                    if x > a0.max(b0) && x < a1.min(b1) {
                        cuts.push(x);
                    }
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        let kx: Vec<f64> = knots.iter().map(|k| k + centre.x).collect();
        let mut total = DVec3::ZERO;
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b <= a {
                continue;
            }
            let m = 0.5 * (a + b);
            let on: Vec<usize> = spans
                .iter()
                .filter(|s| s.1 < m && m < s.2)
                .map(|s| s.0)
                .collect();
            let owner = nearest(tris, &on, m, y);
            let g = |x: f64| {
                let c = owner.map_or(background, |k| tris[k].color.at(x, y));
                c * filter.evaluate(x - centre.x, ly)
            };
            total += integrate3_split(&g, a, b, &kx, tol_in);
        }
        total
    };
    let ycuts = kink_heights(tris, centre, filter);
    integrate3_split(&inner, centre.y - r, centre.y + r, &ycuts, tol_out)
}

/// Heights where the inner integral of [`reference`] may have a kink: vertices, knots,
/// crossings of edges with each other, with the support's boundary (circle) or the
/// vertical knot lines, and with the lines where two depth planes cross. (Without these
/// cuts, an unresolved kink fooled the G7/K15 error estimate by up to 5e-9.) Splitting the outer integral
/// there leaves adaptive quadrature smooth pieces only.
fn kink_heights(tris: &[ScreenTriangle], centre: DVec2, filter: &Filter) -> Vec<f64> {
    let r = filter.radius();
    let mut ys: Vec<f64> = match filter.profile() {
        Some(p) => p.knots().iter().map(|k| k + centre.y).collect(),
        None => vec![],
    };
    // Lines `a + s·d`: triangle edges (finite, s ∈ [0, 1]), the square's sides and the
    // depth-crossing lines (infinite).
    let mut lines: Vec<(DVec2, DVec2, bool)> = vec![];
    for (n, a) in tris.iter().enumerate() {
        ys.extend(a.p.iter().map(|p| p.y));
        lines.extend((0..3).map(|k| (a.p[k], a.p[(k + 1) % 3] - a.p[k], true)));
        for b in &tris[n + 1..] {
            // depth_a − depth_b = g0 + gx (x − cx) + gy (y − cy) = 0.
            let g0 = a.depth_at(centre.x, centre.y) - b.depth_at(centre.x, centre.y);
            let (gx, gy) = (a.depth_dx - b.depth_dx, a.depth_dy - b.depth_dy);
            let g2 = gx * gx + gy * gy;
            if g2 > 0.0 {
                let foot = centre - DVec2::new(gx, gy) * (g0 / g2);
                lines.push((foot, DVec2::new(-gy, gx), false));
            }
        }
    }
    if let Some(p) = filter.profile() {
        // The vertical knot lines (the square's sides among them): the inner integrand
        // changes polynomial piece there.
        for &k in p.knots() {
            lines.push((centre + DVec2::new(k, 0.0), DVec2::Y, false));
        }
    }
    let ok = |s: f64, finite: bool| !finite || (0.0..=1.0).contains(&s);
    for (n, &(a, d, fa)) in lines.iter().enumerate() {
        for &(p, e, fb) in &lines[n + 1..] {
            let den = d.perp_dot(e);
            if den != 0.0 {
                let s = (p - a).perp_dot(e) / den;
                let t = (p - a).perp_dot(d) / den;
                if ok(s, fa) && ok(t, fb) {
                    ys.push(a.y + s * d.y);
                }
            }
        }
        if filter.support() == Support::Disk {
            // |a + s d − c|² = R².
            let f = a - centre;
            let (qa, qb, qc) = (d.dot(d), 2.0 * f.dot(d), f.dot(f) - r * r);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                for s in [-1.0, 1.0].map(|sg| (-qb + sg * disc.sqrt()) / (2.0 * qa)) {
                    if ok(s, fa) {
                        ys.push(a.y + s * d.y);
                    }
                }
            }
        }
    }
    ys
}

// ---------- random cases ----------

fn tri(source: u32, p: [DVec2; 3], depth: [f64; 3], colors: [DVec3; 3]) -> ScreenTriangle {
    let v = [0, 1, 2].map(|k| DVec3::new(p[k].x, p[k].y, depth[k]));
    ScreenTriangle::new(source, v, colors).expect("test triangles have area")
}

fn random_point(rng: &mut Rng, c: DVec2, reach: f64) -> DVec2 {
    c + DVec2::new(rng.range(-reach, reach), rng.range(-reach, reach))
}

/// One random scene of `kind` about `c` for footprint radius `r`.
fn random_case(rng: &mut Rng, kind: usize, c: DVec2, r: f64) -> Vec<ScreenTriangle> {
    let reach = 1.6 * r;
    let flat = |rng: &mut Rng| [rng.color(); 3];
    let pts = |rng: &mut Rng| [0, 1, 2].map(|_| random_point(rng, c, reach));
    match kind {
        // A single flat triangle, partially covering the footprint.
        0 => vec![tri(0, pts(rng), [0.0; 3], flat(rng))],
        // A single flat triangle that does not contain the pixel centre.
        1 => loop {
            let t = tri(0, pts(rng), [0.0; 3], flat(rng));
            if !t.contains(c.x, c.y) {
                break vec![t];
            }
        },
        // Three overlapping flat triangles at constant, different depths (occlusion).
        2 => (0..3)
            .map(|k| {
                let d = rng.next();
                tri(k, pts(rng), [d; 3], flat(rng))
            })
            .collect(),
        // Two large triangles whose depth planes cross inside the footprint.
        3 => {
            let big = |rng: &mut Rng| {
                [0, 1, 2].map(|k| {
                    let a = (k as f64 + rng.range(-0.2, 0.2)) * std::f64::consts::TAU / 3.0;
                    c + DVec2::new(a.cos(), a.sin()) * rng.range(1.5, 3.0) * r
                })
            };
            let p1 = big(rng);
            let p2 = big(rng);
            let slope = rng.range(0.5, 2.0);
            let off = rng.range(-0.5, 0.5) * r;
            let dir = DVec2::from_angle(rng.range(0.0, std::f64::consts::TAU));
            let d1 = p1.map(|p| slope * (dir.dot(p - c) - off));
            vec![tri(0, p1, d1, flat(rng)), tri(1, p2, [0.0; 3], flat(rng))]
        }
        // Four triangles with random depths and per-vertex colours.
        _ => (0..4)
            .map(|k| {
                let d = [rng.next(), rng.next(), rng.next()];
                let cs = [rng.color(), rng.color(), rng.color()];
                tri(k, pts(rng), d, cs)
            })
            .collect(),
    }
}

const CASE_NAMES: [&str; 5] = [
    "partial",
    "centre outside",
    "occlusion",
    "interpenetration",
    "vertex colours",
];

#[test]
fn analytic_matches_numerical_2d_integration_for_every_filter() {
    // Tolerance 1e-10, tighter than the method's 1e-9 claim and the 1e-6 bar.
    // Measured: at most 2.4e-15 over every filter and case (printed with --nocapture).
    let background = DVec3::new(0.1, 0.2, 0.3);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut scratch = Scratch::default();
    for f in filters() {
        let integ = FilterIntegrator::new(&f);
        let r = f.radius();
        let mut worst = [0.0f64; 5];
        for kind in 0..5 {
            for _ in 0..6 {
                let c = DVec2::new(rng.range(3.0, 4.0), rng.range(5.0, 6.0));
                let tris = random_case(&mut rng, kind, c, r);
                let got = filter_triangles(
                    &tris,
                    0..tris.len() as u32,
                    c,
                    &integ,
                    background,
                    &mut scratch,
                );
                let want = reference(&tris, c, &f, background);
                let err = (got - want).abs().max_element();
                worst[kind] = worst[kind].max(err);
                assert!(
                    err < 1e-10,
                    "{} {}: centre {c:?}: analytic {got} vs reference {want} (err {err:e})\n{tris:?}",
                    f.describe(),
                    CASE_NAMES[kind]
                );
            }
        }
        eprintln!(
            "{}: max abs error per case {:?}",
            f.describe(),
            CASE_NAMES
                .iter()
                .zip(worst.map(|w| format!("{w:.1e}")))
                .collect::<Vec<_>>()
        );
    }
}

// ---------- invariants ----------

#[test]
fn fully_covered_pixel_is_its_colour() {
    // Tolerance 1e-12: the covered mass is 1 up to rounding (the Gaussian's square edges all
    // lie outside the disk, so no quadrature is involved), and symmetric filters have zero
    // first moments, so an affine colour gives its value at the centre.
    let c = DVec2::new(10.5, 7.5);
    let mut scratch = Scratch::default();
    for f in filters() {
        let integ = FilterIntegrator::new(&f);
        let big = [
            c + DVec2::new(-40.0, -30.0),
            c + DVec2::new(45.0, -25.0),
            c + DVec2::new(3.0, 50.0),
        ];
        let col = DVec3::new(0.8, 0.45, 0.2);
        let flat = [tri(0, big, [1.0; 3], [col; 3])];
        let v = filter_triangles(&flat, [0], c, &integ, DVec3::ONE, &mut scratch);
        assert!(
            (v - col).abs().max_element() < 1e-12,
            "{}: {v}",
            f.describe()
        );
        let cs = [DVec3::X, DVec3::Y, DVec3::new(0.3, 0.3, 1.0)];
        let shaded = [tri(0, big, [1.0; 3], cs)];
        let v = filter_triangles(&shaded, [0], c, &integ, DVec3::ONE, &mut scratch);
        let want = shaded[0].color.at(c.x, c.y);
        assert!(
            (v - want).abs().max_element() < 1e-12,
            "{}: {v} vs {want}",
            f.describe()
        );
    }
}

/// A half-plane `{x : n·(x − c) ≤ d}` of colour 1 over background 0, as one huge triangle.
fn half_plane(c: DVec2, angle: f64, d: f64) -> ScreenTriangle {
    let n = DVec2::from_angle(angle);
    let e = n.perp();
    let p0 = c + n * d;
    let l = 60.0;
    tri(
        0,
        [p0 - e * l, p0 + e * l, p0 - n * l],
        [0.0; 3],
        [DVec3::ONE; 3],
    )
}

#[test]
fn straight_edge_gives_the_filter_cdf_of_the_signed_distance() {
    // The covered mass of a half-plane at signed distance d is the marginal's cdf T(d),
    // along any direction for the radial Gaussian and along the axes for separable
    // filters. Tolerance: 1e-9 for the Gaussian, whose T is a table accurate to 1e-9
    // (filter tests); 1e-12 for separable filters, whose T is exact.
    let c = DVec2::new(5.5, 4.5);
    let mut scratch = Scratch::default();
    for f in filters() {
        let integ = FilterIntegrator::new(&f);
        let r = f.radius();
        let (angles, tol): (Vec<f64>, f64) = match f.support() {
            Support::Disk => ((0..12).map(|k| 0.37 + k as f64 * 0.5).collect(), 1e-9),
            Support::Square => (
                (0..4)
                    .map(|k| k as f64 * std::f64::consts::FRAC_PI_2)
                    .collect(),
                1e-12,
            ),
        };
        for angle in angles {
            for k in 0..=24 {
                let d = -1.1 * r + 2.2 * r * k as f64 / 24.0;
                let t = half_plane(c, angle, d);
                let v = filter_triangles(&[t], [0], c, &integ, DVec3::ZERO, &mut scratch);
                let want = f.cdf(d);
                assert!(
                    (v.x - want).abs() < tol,
                    "{} angle {angle} d {d}: {} vs cdf {want}",
                    f.describe(),
                    v.x
                );
            }
        }
    }
}

fn tiles_scene(angle: f64, offset: f64) -> Scene {
    let o = BuiltinOptions {
        angle,
        offset,
        width: Some(24),
        height: Some(20),
        ..Default::default()
    };
    generate("tiles", &o).unwrap().validate().unwrap()
}

#[test]
fn watertight_tiles_are_constant_to_1e12() {
    // Every pixel is covered by a watertight one-colour mesh: the visible pieces of its
    // triangles partition the footprint, so the value is the tile colour up to rounding
    // and the clipping tolerance.
    let want = DVec3::from_array(TILES_COLOR);
    let mut scratch = Scratch::default();
    for (angle, offset) in [(0.0, 0.0), (30.0, 0.25), (45.0, 1.0 / 3.0), (123.4, 0.5)] {
        let scene = tiles_scene(angle, offset);
        for f in filters() {
            let tris = crate::setup::prepare(&scene, f.radius());
            let grid = TriangleGrid::new(&tris, scene.width, scene.height, f.radius());
            let engine = Analytic::new(&tris, &grid, &f, scene.background);
            let mut worst = 0.0f64;
            for j in 0..scene.height {
                for i in 0..scene.width {
                    let v = engine.pixel(i, j, &mut scratch);
                    worst = worst.max((v - want).abs().max_element());
                }
            }
            assert!(
                worst < 1e-12,
                "angle {angle} offset {offset} {}: off by {worst:e}",
                f.describe()
            );
        }
    }
}

#[test]
fn render_dispatches_analytic() {
    // Through the public entry point: the tiles come out as exactly the tile colour in f32.
    let scene = tiles_scene(22.5, 0.125);
    let opts = crate::RenderOptions {
        method: crate::Method::Analytic,
        filter: FilterSpec::default(),
        ..Default::default()
    };
    let img = crate::render(&scene, &opts, None).unwrap();
    let want = TILES_COLOR.map(|c| c as f32);
    assert!(img.pixels.iter().all(|p| *p == want));
    assert_eq!(
        "analytic".parse::<crate::Method>(),
        Ok(crate::Method::Analytic)
    );
    assert_eq!(crate::Method::Analytic.name(), "analytic");
}

#[test]
fn occluded_triangle_contributes_nothing() {
    // A triangle entirely behind a nearer one that covers the footprint: the value is the
    // near colour alone (1e-12), whatever the list order.
    let c = DVec2::new(2.5, 2.5);
    let near = tri(
        1,
        [
            c + DVec2::new(-9.0, -9.0),
            c + DVec2::new(9.0, -9.0),
            c + DVec2::new(0.0, 9.0),
        ],
        [0.0; 3],
        [DVec3::X; 3],
    );
    let far = tri(
        0,
        [
            c + DVec2::new(-0.3, -0.2),
            c + DVec2::new(0.6, 0.1),
            c + DVec2::new(0.0, 0.7),
        ],
        [1.0; 3],
        [DVec3::Y; 3],
    );
    let mut scratch = Scratch::default();
    for f in filters() {
        let integ = FilterIntegrator::new(&f);
        for tris in [[near.clone(), far.clone()], [far.clone(), near.clone()]] {
            let v = filter_triangles(&tris, [0, 1], c, &integ, DVec3::Z, &mut scratch);
            assert!(
                (v - DVec3::X).abs().max_element() < 1e-12,
                "{}: {v}",
                f.describe()
            );
        }
    }
}

/// The largest `|line − analytic|` over the pixels of the `edge` built-in at `angle`, over
/// sub-pixel offsets `0, 1/20, …, 19/20`, for the paper's filter.
fn edge_line_vs_analytic(angle: f64) -> f64 {
    let mut worst = 0.0f64;
    let mut ls = crate::method::line::Scratch::default();
    let mut s = Scratch::default();
    for k in 0..20 {
        let o = BuiltinOptions {
            angle,
            offset: k as f64 / 20.0,
            width: Some(12),
            height: Some(12),
            ..Default::default()
        };
        let scene = generate("edge", &o).unwrap().validate().unwrap();
        let frame = crate::frame::Frame::new(&scene, &FilterSpec::default()).unwrap();
        let grid = frame.grid(frame.filter().radius());
        let (tris, filter, bg) = (frame.triangles(), frame.filter(), frame.background());
        let line = crate::method::line::LineEstimator::new(tris, &grid, filter, bg);
        let exact = Analytic::new(tris, &grid, filter, bg);
        for j in 0..scene.height {
            for i in 0..scene.width {
                let d = line.pixel(i, j, &mut ls).value - exact.pixel(i, j, &mut s);
                worst = worst.max(d.abs().max_element());
            }
        }
    }
    worst
}

#[test]
fn line_sampling_against_analytic_on_one_edge() {
    // Cross-checks the two methods' conventions end to end (Jones & Perry §4, Fig. 4):
    // an edge parallel to a line sample is filtered exactly by line sampling (to 1e-6, the
    // tabulated T's accuracy is 1e-9); at 45° the paper's worst case is 0.09 (the issue:
    // 0.09 ± 0.005), at 22.5° 0.03 ± 0.005. Offsets in steps of 1/20 px sample the
    // distance finely enough for the maximum (the curve is smooth).
    for angle in [0.0, 90.0] {
        let e = edge_line_vs_analytic(angle);
        assert!(e < 1e-6, "angle {angle}: {e}");
    }
    let e45 = edge_line_vs_analytic(45.0);
    let e22 = edge_line_vs_analytic(22.5);
    eprintln!("line vs analytic, one edge: 45° {e45:.4}, 22.5° {e22:.4}");
    assert!((e45 - 0.09).abs() < 0.005, "45°: {e45}");
    assert!((e22 - 0.03).abs() < 0.005, "22.5°: {e22}");
}
