//! The scanline engines against the per-pixel ones: line sampling agrees to 1e-5 (the
//! scanline engine keeps its intermediate images in `f32`, whose rounding is ~6e-8, and
//! depth crossings are located by a different but equally exact formula), regular sampling
//! is bit-identical; and neither depends on the thread count.

use crate::builtin::{generate, BuiltinOptions, BUILTINS};
use crate::engine::Engine;
use crate::filter::{FilterKind, FilterSpec, Support};
use crate::method::placement::Placement;
use crate::method::Method;
use crate::render::{render, RenderOptions};
use crate::scene::{Scene, TriangleDesc};
use crate::testutil::{on_threads, scene_2d};
use proptest::prelude::*;

/// Tolerance of line sampling between engines (see the module docs).
const TOL: f32 = 1e-5;

fn both(scene: &Scene, method: Method, filter: FilterSpec) -> (crate::Image, crate::Image) {
    let opts = |engine| RenderOptions {
        method,
        filter,
        engine,
        ..Default::default()
    };
    (
        render(scene, &opts(Some(Engine::Scanline)), None).unwrap(),
        render(scene, &opts(Some(Engine::Pixel)), None).unwrap(),
    )
}

/// The scanline line engine with strips of `rows` rows.
fn in_strips(scene: &Scene, filter: FilterSpec, placement: Placement, rows: u32) -> crate::Image {
    let f = filter.build().unwrap();
    let tris = crate::setup::prepare(scene, placement.sample_half_length(f.radius()));
    let setup = super::LineSetup {
        tris: &tris,
        filter: &f,
        placement,
        background: scene.background,
    };
    super::render_line_in_strips(&setup, (scene.width, scene.height), rows, None)
}

/// The line-sampling methods `filter` supports: the paper's, and the corrected one where
/// the filter is radially symmetric.
fn line_methods(filter: FilterSpec) -> Vec<Method> {
    let radial = filter.build().unwrap().support() == Support::Disk;
    let corrected = radial.then_some(Method::LineCorrected);
    std::iter::once(Method::Line).chain(corrected).collect()
}

/// Asserts agreement of every line method, with the default strips and with strips of 1 and
/// 3 rows (so that pieces of column start and end everywhere, and the last strip is short),
/// and reports the worst pixel.
fn assert_agree(scene: &Scene, filter: FilterSpec, what: &str) {
    for method in line_methods(filter) {
        let (a, b) = both(scene, method, filter);
        let what = format!("{what}, {method}");
        assert_close(&a, &b, filter, &what);
        for rows in [1, 3] {
            let placement = method.placement().unwrap();
            let a = in_strips(scene, filter, placement, rows);
            assert_close(&a, &b, filter, &format!("{what}, strips of {rows} rows"));
        }
    }
    let (ra, rb) = both(scene, Method::Regular, filter);
    assert_eq!(ra, rb, "{what}: regular engines differ");
}

/// Asserts that the scanline image `a` is within [`TOL`] of the per-pixel image `b`.
fn assert_close(a: &crate::Image, b: &crate::Image, filter: FilterSpec, what: &str) {
    let (mut worst, mut at) = (0.0f32, 0);
    for (k, (p, q)) in a.pixels.iter().zip(&b.pixels).enumerate() {
        let d = (0..3).map(|c| (p[c] - q[c]).abs()).fold(0.0, f32::max);
        if d > worst {
            (worst, at) = (d, k);
        }
    }
    let (i, j) = (at as u32 % a.width, at as u32 / a.width);
    assert!(
        worst <= TOL,
        "{what}, {filter:?}: max diff {worst} at pixel ({i}, {j}): scanline {:?}, pixel {:?}",
        a.pixels[at],
        b.pixels[at]
    );
}

fn filters() -> [FilterSpec; 4] {
    FilterKind::ALL.map(FilterSpec::of)
}

#[test]
fn every_builtin_agrees_at_several_angles_and_offsets() {
    for (name, _) in BUILTINS {
        for (angle, offset) in [
            (0.0, 0.0),
            (0.0, 0.5),
            (17.0, 0.25),
            (45.0, 0.5),
            (90.0, 1.0),
        ] {
            let o = BuiltinOptions {
                width: Some(48),
                height: Some(40),
                angle,
                offset,
                // The random and deep scenes' default 1000 triangles would be slow in the per-pixel engine.
                count: match name {
                    "random" => Some(150),
                    "deep" => Some(30),
                    _ => None,
                },
            };
            let scene = generate(name, &o).unwrap().validate().unwrap();
            for f in filters() {
                assert_agree(&scene, f, &format!("{name} angle {angle} offset {offset}"));
            }
        }
    }
}

#[test]
fn output_is_identical_for_every_thread_count() {
    let o = BuiltinOptions {
        width: Some(2100),
        height: Some(90),
        angle: 11.0,
        offset: 0.3,
        ..Default::default()
    };
    let scene = generate("starburst", &o).unwrap().validate().unwrap();
    assert!(
        super::strip_rows(2100) < 90,
        "the image must span several strips"
    );
    for method in [Method::Line, Method::LineCorrected, Method::Regular] {
        let opts = RenderOptions {
            method,
            ..Default::default()
        };
        let with = |n: usize| on_threads(n, || render(&scene, &opts, None).unwrap());
        let one = with(1);
        assert_eq!(one, with(2), "{method:?}");
        assert_eq!(one, with(3), "{method:?}");
    }
}

/// A coordinate: random, or snapped to a multiple of 1/2 (pixel-centre lines and, for the
/// radius-1 and radius-1/2 filters, sample ends), or to a quarter.
fn coord(lo: f64, hi: f64, snap: bool) -> BoxedStrategy<f64> {
    if snap {
        prop_oneof![
            (lo..hi),
            (lo..hi).prop_map(|v| (v * 2.0).round() / 2.0),
            (lo..hi).prop_map(|v| (v * 4.0).round() / 4.0),
        ]
        .boxed()
    } else {
        (lo..hi).boxed()
    }
}

fn colour() -> impl Strategy<Value = [f64; 3]> {
    prop_oneof![
        Just([1.0, 1.0, 1.0]),
        Just([0.2, 0.5, 0.9]),
        [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64],
    ]
}

/// One triangle: anywhere (large or small), sub-pixel, or with an edge along a pixel-centre
/// row or column. Depth is constant (exact ties, like the built-ins) or per vertex (tilted
/// planes that interpenetrate); colour flat or per vertex.
fn triangle(w: f64, h: f64, snap: bool) -> impl Strategy<Value = TriangleDesc> {
    let anywhere = [
        (coord(-3.0, w + 3.0, snap), coord(-3.0, h + 3.0, snap)),
        (coord(-3.0, w + 3.0, snap), coord(-3.0, h + 3.0, snap)),
        (coord(-3.0, w + 3.0, snap), coord(-3.0, h + 3.0, snap)),
    ]
    .prop_map(|v| v.map(|(x, y)| [x, y]));
    let tiny = (
        coord(0.0, w, snap),
        coord(0.0, h, snap),
        [(-0.8..0.8f64, -0.8..0.8f64), (-0.8..0.8f64, -0.8..0.8f64)],
    )
        .prop_map(|(x, y, d)| [[x, y], [x + d[0].0, y + d[0].1], [x + d[1].0, y + d[1].1]]);
    let on_centre_line = (
        0..h as i32,
        coord(-3.0, w + 3.0, snap),
        coord(-3.0, w + 3.0, snap),
        (coord(-3.0, w + 3.0, snap), coord(-3.0, h + 3.0, snap)),
        any::<bool>(),
    )
        .prop_map(|(j, x0, x1, (x2, y2), columns)| {
            let c = j as f64 + 0.5;
            let v = [[x0, c], [x1, c], [x2, y2]];
            if columns {
                v.map(|p| [p[1], p[0]])
            } else {
                v
            }
        });
    let shape = prop_oneof![anywhere, tiny, on_centre_line];
    let depth = prop_oneof![
        (0.0..1.0f64).prop_map(|d| [d; 3]),
        [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64],
    ];
    let colours = prop_oneof![
        colour().prop_map(|c| [c; 3]),
        [colour(), colour(), colour()]
    ];
    (shape, depth, colours).prop_map(|(p, z, c)| TriangleDesc {
        v_end: None,
        v: [0, 1, 2].map(|k| [p[k][0], p[k][1], z[k]]),
        color: c[0],
        colors: Some(c),
    })
}

/// A watertight fan of `n` triangles around `c`, alternately two colours or all one: shared
/// edges inside one colour carry no weight, between colours they do, in both engines alike.
fn fan(c: [f64; 2], n: usize, r: f64, one_colour: bool) -> Vec<TriangleDesc> {
    let at = |k: usize| {
        let a = std::f64::consts::TAU * (k % n) as f64 / n as f64 + 0.3;
        [c[0] + r * a.cos(), c[1] + r * a.sin()]
    };
    (0..n)
        .map(|k| {
            let col = if one_colour || k % 2 == 0 {
                [0.9, 0.6, 0.1]
            } else {
                [0.1, 0.3, 0.8]
            };
            let (p, q) = (at(k), at(k + 1));
            TriangleDesc::flat(
                [[c[0], c[1], 0.5], [p[0], p[1], 0.5], [q[0], q[1], 0.5]],
                col,
            )
        })
        .collect()
}

/// A smooth-shaded patch: an `n × m` grid of cells over `[x0, x0 + w] × [y0, y0 + h]`, its
/// inner vertices jittered by `jitter` of a cell (within ±0.2 each way, every cell stays
/// convex: no corner moves across the diagonal of its neighbours, 0.8 of its distance to it
/// at most, so the triangles never overlap, and their depths never tie), each cell two triangles sharing
/// their vertices' colours, a smooth function of position with gradient `g` per pixel
/// (channel by channel, a sine along each axis). Every shared edge inside is continuous in
/// colour but not in slope: under distance placement those boundaries are placed on the
/// surface's affine map (`method::placement::surface_place`), which both engines must
/// find alike, and the patch's border is a silhouette over the background.
fn smooth_patch(
    (x0, y0, w, h): (f64, f64, f64, f64),
    (n, m): (usize, usize),
    jitter: &[f64],
    g: [f64; 3],
) -> Vec<TriangleDesc> {
    let vertex = |i: usize, j: usize| {
        let inner = i > 0 && i < n && j > 0 && j < m;
        let k = (j * (n + 1) + i) % jitter.len();
        let (dx, dy) = if inner {
            (jitter[k], jitter[(k + 7) % jitter.len()])
        } else {
            (0.0, 0.0)
        };
        let x = x0 + w * (i as f64 + dx) / n as f64;
        let y = y0 + h * (j as f64 + dy) / m as f64;
        let colour = [0, 1, 2].map(|c| 0.5 + 0.45 * (g[c] * x + 0.7 * (c as f64 + 1.0) * y).sin());
        ([x, y, 0.5 + 0.01 * x], colour)
    };
    let mut tris = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let q = [
                vertex(i, j),
                vertex(i + 1, j),
                vertex(i + 1, j + 1),
                vertex(i, j + 1),
            ];
            for idx in [[0, 1, 2], [0, 2, 3]] {
                tris.push(TriangleDesc {
                    v_end: None,
                    v: idx.map(|k| q[k].0),
                    color: q[idx[0]].1,
                    colors: Some(idx.map(|k| q[k].1)),
                });
            }
        }
    }
    tris
}

/// `scene` with each triangle textured by one 8×8 texture of hashed texels (nearest or
/// bilinear), its texture coordinates an affine map of its vertices' positions scaled by
/// `scale` texture units per pixel (below 1/8 magnified, above minified) and turned by
/// `turn` radians, so that the texel lattice crosses the lines at every angle.
fn textured(mut scene: Scene, scale: f64, turn: f64, linear: bool) -> Scene {
    use crate::scene::TexCoords;
    use crate::texture::{Sampler, TexelFilter, Texture};
    let texels = (0..64u32)
        .map(|k| {
            let h = k.wrapping_mul(2_654_435_761);
            [0, 8, 16].map(|s| 0.1 + 0.9 * ((h >> s) & 255) as f32 / 255.0)
        })
        .collect();
    let mag = if linear {
        TexelFilter::Linear
    } else {
        TexelFilter::Nearest
    };
    let sampler = Sampler {
        mag,
        ..Sampler::default()
    };
    let texture = Texture::new(8, 8, texels, sampler).unwrap();
    let (s, c) = turn.sin_cos();
    for t in &mut scene.triangles {
        let uv =
            t.v.map(|p| glam::DVec2::new(c * p.x - s * p.y, s * p.x + c * p.y) * scale);
        t.tex = Some(TexCoords { texture: 0, uv });
    }
    scene.textures = vec![std::sync::Arc::new(texture)];
    scene
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Textured triangles, magnified and minified, nearest and bilinear, over every filter:
    /// the scanline engine reads textured pieces as the per-pixel engine does (the same
    /// cells, the colour jump of colour × texture at boundaries), to the engines' tolerance.
    #[test]
    fn textured_scenes_agree(
        tris in prop::collection::vec(triangle(20.0, 16.0, false), 1..10),
        scale in 0.01..2.0f64,
        turn in 0.0..3.2f64,
        linear in any::<bool>(),
        filter in 0..4usize,
    ) {
        if let Some(scene) = scene_2d(tris, 20, 16) {
            let scene = textured(scene, scale, turn, linear);
            assert_agree(&scene, filters()[filter], "textured scene");
        }
    }

    /// The bins of the pieces of column are conservative: every triangle that meets a
    /// column's piece of a strip (a non-empty clip) is listed for it, whatever the strip
    /// height, with vertices snapped onto centres and sample ends.
    #[test]
    fn strip_bins_list_every_triangle_a_piece_of_column_meets(
        tris in prop::collection::vec(triangle(40.0, 24.0, true), 1..12),
        rows in 1..9u32,
    ) {
        use super::bands::LineBands;
        use super::spans::clip_to_line;
        use crate::sample::line::Axis;
        let Some(scene) = scene_2d(tris, 40, 24) else { return Ok(()) };
        let r = 1.0;
        let st = crate::setup::prepare(&scene, r);
        let strips = scene.height.div_ceil(rows);
        let columns = super::StripColumns::new(&st, rows, strips, r + 2.0);
        for s in 0..strips {
            let y0 = (s * rows) as f64;
            let n = rows.min(scene.height - s * rows) as f64;
            let (lo, hi) = (y0 - r - 1.0, y0 + n + r + 1.0);
            let subset = columns.strip(s).iter().copied();
            let bands = LineBands::from_indices_within(&st, subset, Axis::Vertical, 40, (lo, hi));
            for i in 0..40u32 {
                let listed: Vec<u32> = bands.active(i).collect();
                for (k, t) in st.iter().enumerate() {
                    let k = k as u32;
                    if clip_to_line(t, k, Axis::Vertical, i as f64 + 0.5, lo, hi).is_some() {
                        prop_assert!(listed.contains(&k), "strip {s} column {i}: triangle {k}");
                    }
                }
            }
        }
    }

    #[test]
    fn random_scenes_agree(
        tris in prop::collection::vec(triangle(20.0, 16.0, false), 1..14),
        filter in 0..4usize,
    ) {
        if let Some(scene) = scene_2d(tris, 20, 16) {
            assert_agree(&scene, filters()[filter], "random scene");
        }
    }

    #[test]
    fn meshes_with_shared_edges_agree(
        cx in coord(4.0, 16.0, false),
        cy in coord(4.0, 12.0, false),
        n in 3..12usize,
        r in 1.0..9.0f64,
        one in any::<bool>(),
        extra in prop::collection::vec(triangle(20.0, 16.0, false), 0..4),
        filter in 0..4usize,
    ) {
        let mut tris = fan([cx, cy], n, r, one);
        tris.extend(extra);
        if let Some(scene) = scene_2d(tris, 20, 16) {
            assert_agree(&scene, filters()[filter], "fan");
        }
    }

    #[test]
    fn smooth_shaded_meshes_agree(
        x0 in -4.0..6.0f64,
        y0 in -4.0..5.0f64,
        size in (6.0..20.0f64, 5.0..16.0f64),
        cells in (1..9usize, 1..8usize),
        jitter in prop::collection::vec(-0.2..0.2f64, 13),
        g in [0.05..2.0f64, 0.05..2.0f64, 0.05..2.0f64],
        extra in prop::collection::vec(triangle(20.0, 16.0, false), 0..3),
        filter in 0..4usize,
    ) {
        let mut tris = smooth_patch((x0, y0, size.0, size.1), cells, &jitter, g);
        tris.extend(extra);
        if let Some(scene) = scene_2d(tris, 20, 16) {
            assert_agree(&scene, filters()[filter], "smooth patch");
        }
    }

    /// The same with coordinates snapped to halves and quarters, so that vertices land on
    /// pixel centres and exactly on sample ends: the samples with pieces of one ulp that the
    /// cut hands to the per-pixel engine (the saved regressions include a single white
    /// triangle with a vertex at the pixel centre (0.5, 2.5), Mitchell filter, pixel (2, 2),
    /// which differed by 1e-3 before).
    #[test]
    fn snapped_scenes_agree(
        tris in prop::collection::vec(triangle(20.0, 16.0, true), 1..14),
        cx in coord(4.0, 16.0, true),
        cy in coord(4.0, 12.0, true),
        n in 3..12usize,
        r in 1.0..9.0f64,
        filter in 0..4usize,
    ) {
        if let Some(scene) = scene_2d(tris.clone(), 20, 16) {
            assert_agree(&scene, filters()[filter], "snapped random scene");
        }
        let mut fan_tris = fan([cx, cy], n, r, false);
        fan_tris.extend(tris.into_iter().take(2));
        if let Some(scene) = scene_2d(fan_tris, 20, 16) {
            assert_agree(&scene, filters()[filter], "snapped fan");
        }
    }
}

#[test]
fn strips_fit_the_cache_budget() {
    for (width, rows) in [
        (1, 64),
        (512, 64),
        (1024, 64),
        (2048, 32),
        (4096, 16),
        (1 << 20, 4),
    ] {
        assert_eq!(super::strip_rows(width), rows, "width {width}");
    }
    for width in [100, 300, 2048, 3000] {
        let rows = super::strip_rows(width) as usize;
        assert!(rows * width as usize * 16 <= super::STRIP_BYTES);
    }
}

/// Regression: a fan whose centre lies on the column line `x = 12.5` gives that line a
/// sliver of one triangle (two ulps) between two others of the same depth. The sweep
/// ordered the tied triangles by `total_cmp` of their depth slopes, `−0 < +0`, and gave the
/// sliver to the wrong one; the per-pixel engine, by source index, saw another edge and a
/// weight 20× larger (pixel (12, 3) differed by 0.09).
#[test]
fn signed_zero_slopes_tie_by_source_at_a_fan_centre_on_the_line() {
    let white = |v: [[f64; 2]; 3]| TriangleDesc::flat(v.map(|p| [p[0], p[1], 0.0]), [1.0; 3]);
    let mut tris = fan([12.5, 4.0], 9, 8.210260774452788, false);
    tris.push(white([
        [0.0, 0.0],
        [0.0, -0.7619573505190654],
        [0.5593467845692315, 0.0],
    ]));
    tris.push(white([
        [0.0, 0.0],
        [0.0, 17.693384069967575],
        [12.263264007955433, 0.0],
    ]));
    let scene = scene_2d(tris, 20, 16).unwrap();
    for f in filters() {
        assert_agree(&scene, f, "fan centred on a column line");
    }
}

/// Regression: a vertex on the pixel centre (0.5, 2.5) leaves the horizontal sample of pixel
/// (2, 2) (Mitchell, radius 2) a background piece of one ulp at its start: the per-pixel
/// engine keeps it, with the boundary after it; the cut skipped it and lost that edge's
/// weight (1e-3). Such samples now go to the per-pixel engine.
#[test]
fn one_ulp_background_piece_at_a_sample_end_keeps_its_boundary() {
    let v = [
        [-1.5884215861833189, -0.4408832592072416, 0.0],
        [0.5, 2.5, 0.0],
        [13.645911181408383, 17.453389639810457, 0.0],
    ];
    let scene = scene_2d(vec![TriangleDesc::flat(v, [1.0; 3])], 20, 16).unwrap();
    for f in filters() {
        assert_agree(&scene, f, "vertex on a pixel centre");
    }
}

/// Regression: distance placement once gave a crack of two ulps between two tiles, at a
/// corner on the vertical sample of pixel (36, 2), the filter mass between the distances of
/// the two tiles' near-vertical edges (3.6e-4 of the pixel), while the scanline engine saw no
/// crack: the engines differed by 1.4e-4. A piece is now never placed wider than it is.
#[test]
fn a_crack_at_a_corner_on_the_sample_keeps_its_width() {
    let o = BuiltinOptions {
        width: Some(48),
        height: Some(40),
        angle: 90.0,
        offset: 1.0,
        count: None,
    };
    let scene = generate("tiles", &o).unwrap().validate().unwrap();
    let frame = crate::frame::Frame::new(&scene, &FilterSpec::default()).unwrap();
    let grid = frame.grid(frame.reach());
    let (tris, filter, bg) = (frame.triangles(), frame.filter(), frame.background());
    let engine = crate::method::line::LineEstimator::new(tris, &grid, filter, bg)
        .with_placement(Placement::Distance);
    let pixel = engine.pixel(36, 2, &mut Default::default());
    let tile = glam::DVec3::new(0.8, 0.45, 0.2);
    let err = (pixel.vertical.value - tile).abs().max_element();
    assert!(err < 1e-12, "{pixel:?}");
}

/// Regression: the vertical edge `x = 13.5` lies at exactly the filter radius from the centre
/// of pixel (12, 5) (Gaussian, `line:corrected`), after a created edge on the horizontal
/// sample whose crossing the two engines round differently (by an ulp). Its place, capped
/// at the last place plus the distance travelled, rounded to `R` in the scanline cut and to
/// `R − ulp` in the per-pixel engine, so only the per-pixel engine counted its weight: the
/// engines differed by 0.02. Where the places follow the positions, the cap is now the
/// position itself, exactly (`R`, which is outside the support, so neither counts it).
#[test]
fn an_edge_at_exactly_the_filter_radius_is_placed_the_same_by_both_engines() {
    let tri = |v: [[f64; 3]; 3], c: [f64; 3]| TriangleDesc {
        v_end: None,
        v,
        color: c,
        colors: Some([c; 3]),
    };
    let tris = vec![
        tri(
            [
                [11.5, 0.6177973037935632, 0.7502446936122775],
                [11.5, 18.30723762775209, 0.0914080865705942],
                [16.538891090608526, 8.07611220671942, 0.6431127972901722],
            ],
            [1.0; 3],
        ),
        tri(
            [
                [13.5, 5.116997552503775, 0.5916337165618817],
                [13.5, 12.034897097253271, 0.38838994557464207],
                [0.0, 4.859097550426246, 0.742357233272777],
            ],
            [0.2, 0.5, 0.9],
        ),
    ];
    let scene = scene_2d(tris, 20, 16).unwrap();
    assert_agree(
        &scene,
        FilterSpec::of(FilterKind::Gaussian),
        "an edge at the filter radius",
    );
}

/// The stages the `stages` benchmark times: all of them is the render, bit for bit; the
/// span stages stop before any sample is cut, so only the lines that meet no triangle are
/// written (background), and the rows' spans leave the columns alone (a column that meets no
/// triangle would have blended its background into the rows' values); the rows stage is
/// the render's horizontal samples, unblended.
#[test]
fn partial_stages_stop_where_they_say_and_all_stages_are_the_render() {
    let tri = TriangleDesc {
        v_end: None,
        v: [[10.2, 8.7, 1.0], [30.9, 12.1, 1.0], [14.4, 21.3, 1.0]],
        color: [0.9, 0.6, 0.2],
        colors: None,
    };
    let scene = scene_2d(vec![tri], 40, 30).unwrap();
    let f = FilterSpec::default().build().unwrap();
    let placement = Placement::AlongSample;
    let tris = crate::setup::prepare(&scene, placement.sample_half_length(f.radius()));
    let setup = super::LineSetup {
        tris: &tris,
        filter: &f,
        placement,
        background: scene.background,
    };
    let size = (scene.width, scene.height);
    let stage = |s| super::render_line_stages(&setup, size, s);
    let whole = super::render_line(&tris, &f, placement, size, scene.background, None);
    assert_eq!(stage(super::Stages::All), whole);
    let bg = scene.background.as_vec3().to_array();
    // Rows 9..=20 meet the triangle (their lines y = j + 0.5 cross its y range 8.7..21.3);
    // the others are background runs.
    let met = |j: u32| (9..=20).contains(&j);
    for s in [super::Stages::Spans, super::Stages::RowSpans] {
        let img = stage(s);
        for j in 0..scene.height {
            let row = &img.pixels[(j * scene.width) as usize..][..scene.width as usize];
            if !met(j) {
                assert!(row.iter().all(|p| *p == bg), "{s:?}: row {j} is background");
            } else if s == super::Stages::RowSpans {
                assert!(
                    row.iter().all(|p| *p == [0.0; 3]),
                    "{s:?}: row {j} unwritten"
                );
            }
        }
        assert_ne!(img, whole, "{s:?} is not the render");
    }
    // With the columns, the rows that met the triangle get the background blended in by
    // the columns that meet none (left of x = 9, right of x = 32).
    let spans = stage(super::Stages::Spans);
    assert_ne!(spans.get(0, 15), [0.0; 3]);
    assert_eq!(spans.get(20, 15), [0.0; 3]);
    // The rows alone are the render's horizontal samples: where the triangle covers a
    // horizontal sample and the vertical one (its interior), the render's blend keeps that
    // value; at the edges the columns' samples change it.
    let rows = stage(super::Stages::Rows);
    assert_eq!(rows.get(15, 14), whole.get(15, 14));
    assert_eq!(rows.get(15, 14), [0.9, 0.6, 0.2]);
    assert_ne!(rows, whole, "the columns change the edge pixels");
    assert!(
        rows.pixels.iter().all(|p| *p != [0.0; 3]),
        "every row written"
    );
}
