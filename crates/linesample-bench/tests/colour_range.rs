//! The colour-range invariant (issue 29): with a non-negative filter (Gaussian, box, tent),
//! every pixel of every method and engine lies within the range, channel by channel, of the
//! colours that can reach its footprint: the vertex colours of the triangles whose screen
//! bounds come within the farthest any estimator looks (`line:corrected`'s samples,
//! `√2·R` from the centre, the longest), and the background. A filtered value is a
//! non-negative combination of the colours seen with weights summing to 1, and a colour seen
//! on a triangle is a convex combination of its vertex colours; so a pixel outside that
//! range is a colour read where its triangle is not (a plane extrapolated), the class of
//! bug of the silhouette overshoot (`line:corrected` painted 22 on a mesh whose colours are
//! at most 1).
//!
//! Tolerance: the image is `f32`, so the bounds are rounded to `f32` too (rounding is
//! monotonic: a value inside the `f64` range rounds inside the rounded range), then widened
//! by 1e-9, the tolerance for the arithmetic of the filter tables.
//!
//! The scenes are the ones that broke it — a smooth-shaded torus under a camera, a fan of
//! triangles seen edge-on, slivers with steep colour gradients — and random ones (proptest).

use glam::{DVec2, DVec3};
use linesample::scene::TriangleDesc;
use linesample::texture::{Sampler, TexelFilter, Texture};
use linesample::visibility::cap::PieceCap;
use linesample::{Engine, Frame, Method, Renderer, Scene, SceneDesc};
use linesample::{FilterKind, FilterSpec};
use linesample_bench::meshes::{edge_on_fan, noise_texture, smooth_torus, textured};
use proptest::prelude::*;
use std::f64::consts::PI;
use std::sync::Arc;

/// Slack above the `f32` rounding of the bounds (see the module docs).
const TOLERANCE: f32 = 1e-9;

/// The methods checked, every family and placement.
const METHODS: [&str; 10] = [
    "line",
    "line:corrected",
    "line:hybrid",
    "line:4",
    "line:corrected:4:stochastic",
    "regular",
    "point:4",
    "point:4:random",
    "point:4:grid",
    "analytic",
];

/// The non-negative filters.
const FILTERS: [FilterKind; 3] = [FilterKind::Gaussian, FilterKind::Box, FilterKind::Tent];

/// Per pixel, the channel-wise range of the colours that can reach its footprint.
fn footprint_ranges(scene: &Scene, reach: f64) -> Vec<(DVec3, DVec3)> {
    let (w, h) = (scene.width as usize, scene.height as usize);
    let mut ranges = vec![(scene.background, scene.background); w * h];
    for t in &scene.triangles {
        let p: Vec<DVec2> = match &scene.camera {
            None => t.v.iter().map(|v| v.truncate()).collect(),
            Some(cam) => {
                t.v.iter()
                    .map(|v| {
                        let view = cam.to_view(*v);
                        assert!(view.z > cam.near(), "test scenes stay in front of the eye");
                        cam.project(view).truncate()
                    })
                    .collect()
            }
        };
        let lo = p.iter().fold(DVec2::INFINITY, |a, q| a.min(*q)) - reach;
        let hi = p.iter().fold(DVec2::NEG_INFINITY, |a, q| a.max(*q)) + reach;
        let (cmin, cmax) = (
            t.colors[0].min(t.colors[1]).min(t.colors[2]),
            t.colors[0].max(t.colors[1]).max(t.colors[2]),
        );
        // A textured triangle's colour is its vertex colour times a texel (every filtered
        // texel is a mean of texels): both non-negative here, so the products' range is
        // the product of the ranges.
        let (cmin, cmax) = match &t.tex {
            None => (cmin, cmax),
            Some(tex) => {
                let (lo, hi) = texel_range(&scene.textures[tex.texture as usize]);
                assert!(cmin.min_element() >= 0.0 && lo.min_element() >= 0.0);
                (cmin * lo, cmax * hi)
            }
        };
        // Pixel centres `i + 0.5` within `[lo, hi]`.
        let first = |x: f64| (x - 0.5).ceil().max(0.0) as usize;
        let last = |x: f64, n: usize| ((x - 0.5).floor()).min(n as f64 - 1.0);
        let (i1, j1) = (last(hi.x, w), last(hi.y, h));
        if i1 < 0.0 || j1 < 0.0 {
            continue;
        }
        for j in first(lo.y)..=j1 as usize {
            for i in first(lo.x)..=i1 as usize {
                let r = &mut ranges[j * w + i];
                *r = (r.0.min(cmin), r.1.max(cmax));
            }
        }
    }
    ranges
}

/// The channel-wise range of a texture's level-0 texels (each read at its centre, where
/// either sampler gives the texel itself).
fn texel_range(texture: &Texture) -> (DVec3, DVec3) {
    let (w, h) = texture.size();
    let mut range = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for j in 0..h {
        for i in 0..w {
            let u = (f64::from(i) + 0.5) / f64::from(w);
            let v = (f64::from(j) + 0.5) / f64::from(h);
            let c = texture.sample(u, v);
            range = (range.0.min(c), range.1.max(c));
        }
    }
    range
}

/// The first pixel of any method, engine and non-negative filter outside its range, as a
/// message.
fn first_violation(scene: &Scene) -> Option<String> {
    for kind in FILTERS {
        let frame = Frame::new(scene, &FilterSpec::of(kind)).unwrap();
        let reach = frame.filter().radius() * std::f64::consts::SQRT_2 + 1e-6;
        let ranges = footprint_ranges(scene, reach);
        for method in METHODS {
            let method: Method = method.parse().unwrap();
            // Every engine uncapped, and the pixel engine with a piece cap of 2 (which drops
            // surfaces: what shows instead is still a colour of the footprint).
            let runs = Engine::ALL.into_iter().map(|e| (e, None));
            for (engine, cap) in runs.chain([(Engine::Pixel, PieceCap::new(2))]) {
                let Ok(renderer) = Renderer::with_cap(&frame, method, Some(engine), 7, cap) else {
                    continue; // a pairing the method refuses (engine, or filter)
                };
                let img = renderer.render(None);
                for (k, (px, (lo, hi))) in img.pixels.iter().zip(&ranges).enumerate() {
                    for c in 0..3 {
                        let (lo, hi) = (lo[c] as f32 - TOLERANCE, hi[c] as f32 + TOLERANCE);
                        if !(px[c] >= lo && px[c] <= hi) {
                            return Some(format!(
                                "{method} on {} (cap {cap:?}) with the {kind:?} filter: \
                                 pixel ({}, {}) channel {c} = {} outside [{lo}, {hi}]",
                                engine.name(),
                                k % img.width as usize,
                                k / img.width as usize,
                                px[c]
                            ));
                        }
                    }
                }
            }
        }
    }
    None
}

/// A sliver's two ends `[x0, y0, x1, y1]`, width, depth and vertex colours.
type Sliver = ([f64; 4], f64, f64, [[f64; 3]; 3]);

/// Pixel-space slivers: each triangle's third vertex lies `width` px from the midpoint of its
/// first two, and its vertex colours are far apart, so the colour changes by up to 1 over a
/// fraction of a pixel (a gradient of `1/width` per pixel).
fn slivers(size: u32, specs: &[Sliver]) -> Option<Scene> {
    let triangles = specs
        .iter()
        .map(|&([x0, y0, x1, y1], width, depth, colors)| {
            let (a, b) = (DVec2::new(x0, y0), DVec2::new(x1, y1));
            let normal = (b - a).perp().normalize_or_zero();
            let c = (a + b) * 0.5 + normal * width;
            TriangleDesc {
                v_end: None,
                v: [
                    [a.x, a.y, depth],
                    [b.x, b.y, depth + 0.5],
                    [c.x, c.y, depth],
                ],
                color: [1.0; 3],
                colors: Some(colors),
            }
        })
        .collect();
    SceneDesc {
        width: size,
        height: size,
        background: [0.3, 0.3, 0.3],
        camera: None,
        cull_backfaces: false,
        triangles,
        meshes: Vec::new(),
    }
    .validate_lenient()
}

/// Validates a generated scene, dropping the triangles validation refuses (degenerate ones:
/// a sliver can round to zero area); `None` if none is left.
trait Lenient {
    fn validate_lenient(self) -> Option<Scene>;
}

impl Lenient for SceneDesc {
    fn validate_lenient(mut self) -> Option<Scene> {
        let empty = SceneDesc {
            triangles: Vec::new(),
            ..self.clone()
        };
        self.triangles.retain(|t| {
            let one = SceneDesc {
                triangles: vec![t.clone()],
                ..empty.clone()
            };
            one.validate().is_ok()
        });
        if self.triangles.is_empty() {
            return None;
        }
        Some(self.validate().unwrap())
    }
}

fn valid(desc: SceneDesc) -> Scene {
    desc.validate().expect("the meshes are valid")
}

fn assert_in_range(scene: &Scene) {
    if let Some(message) = first_violation(scene) {
        panic!("{message}");
    }
}

#[test]
fn a_smooth_torus_stays_in_its_colours_at_its_silhouette() {
    assert_in_range(&valid(smooth_torus(40, 24, 12, [0.0, -3.2, 1.6])));
}

#[test]
fn a_textured_torus_stays_in_its_colours_at_its_silhouette() {
    // Magnified (a 4² texture over the torus) and minified (64²), each sampler.
    for (size, mag) in [(4, TexelFilter::Nearest), (64, TexelFilter::Linear)] {
        let scene = textured(
            valid(smooth_torus(24, 16, 8, [0.0, -3.2, 1.6])),
            noise_texture(size, mag),
        );
        assert_in_range(&scene);
    }
}

/// A triangle textured from one island of an atlas: its texture coordinates reach the
/// island's border exactly along its hypotenuse (at 45°, where `line:corrected` places the
/// edge nearest the pixel centre, at `sin 45°` of its position), and the texel past the
/// border is black. A texture read at the places of the triangle's piece instead of its
/// positions reads the black neighbour before the edge, and darkens the pixels along it:
/// `line:hybrid` was off by 0.044 against `analytic` so, and is within 0.0032 when the
/// texture is read inside the piece (asserted below 0.01: what is left is the corners,
/// which no line sample sees exactly). Not a range check: the error stays inside the range.
#[test]
fn an_atlas_island_is_read_only_inside_its_triangle() {
    let texture = Texture::new(
        2,
        1,
        vec![[0.5; 3], [0.0; 3]],
        Sampler {
            mag: TexelFilter::Nearest,
            ..Sampler::default()
        },
    )
    .unwrap();
    let mut scene = SceneDesc {
        width: 32,
        height: 32,
        background: [0.25; 3],
        camera: None,
        cull_backfaces: false,
        triangles: vec![TriangleDesc::flat(
            [[28.0, 28.0, 0.5], [28.2, 3.7, 0.5], [3.3, 28.1, 0.5]],
            [1.0; 3],
        )],
        meshes: Vec::new(),
    }
    .validate()
    .unwrap();
    // u = 0 at the right angle, just inside the island's border (u = 1/2) on the hypotenuse.
    let border = 0.5 - 1e-12;
    scene.triangles[0].tex = Some(linesample::scene::TexCoords {
        texture: 0,
        uv: [
            DVec2::new(0.0, 0.5),
            DVec2::new(border, 0.5),
            DVec2::new(border, 0.5),
        ],
    });
    scene.textures = vec![Arc::new(texture)];
    let frame = Frame::new(&scene, &FilterSpec::default()).unwrap();
    let reference = Renderer::new(&frame, Method::Analytic, None, 7)
        .unwrap()
        .render(None);
    for engine in [Engine::Scanline, Engine::Pixel] {
        let img = Renderer::new(&frame, Method::LineHybrid, Some(engine), 7)
            .unwrap()
            .render(None);
        let worst = img
            .pixels
            .iter()
            .zip(&reference.pixels)
            .map(|(p, q)| (p[0] - q[0]).abs())
            .fold(0.0f32, f32::max);
        assert!(worst < 0.01, "line:hybrid on {}: {worst}", engine.name());
    }
}

#[test]
fn a_fan_seen_edge_on_stays_in_its_colours() {
    assert_in_range(&valid(edge_on_fan(40, 17)));
}

#[test]
fn slivers_with_steep_gradients_stay_in_their_colours() {
    let specs = [
        (
            [3.2, 4.1, 27.7, 19.3],
            1e-3,
            2.0,
            [[0.0; 3], [1.0; 3], [1.0, 0.0, 0.5]],
        ),
        (
            [20.5, 2.0, 4.25, 28.0],
            2e-5,
            1.0,
            [[1.0; 3], [0.0; 3], [0.0, 1.0, 0.0]],
        ),
        (
            [2.0, 14.3, 29.0, 15.1],
            1e-6,
            3.0,
            [[0.0, 1.0, 0.0], [1.0, 0.0, 1.0], [1.0; 3]],
        ),
        (
            [10.0, 10.0, 10.3, 25.0],
            0.02,
            0.5,
            [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        ),
    ];
    assert_in_range(&slivers(32, &specs).expect("the slivers have area"));
}

/// A random triangle: two ends and a width (a sliver when small), a depth and vertex colours.
fn triangle() -> impl Strategy<Value = Sliver> {
    let coord = -6.0..30.0f64;
    let ends = [coord.clone(), coord.clone(), coord.clone(), coord];
    let width = prop_oneof![1e-7..1e-3f64, 1e-3..0.3f64, 0.3..20.0f64, -20.0..-1e-4f64];
    let colour = [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64];
    (
        ends,
        width,
        0.1..10.0f64,
        [colour.clone(), colour.clone(), colour],
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn random_pixel_space_scenes_stay_in_their_colours(
        specs in prop::collection::vec(triangle(), 1..10),
    ) {
        let scene = slivers(24, &specs);
        prop_assume!(scene.is_some(), "every triangle degenerate");
        let scene = scene.unwrap();
        if let Some(message) = first_violation(&scene) {
            prop_assert!(false, "{}", message);
        }
    }

    #[test]
    fn random_views_of_a_shaded_torus_stay_in_their_colours(
        yaw in 0.0..(2.0 * PI),
        pitch in -1.4..1.4f64,
        distance in 2.6..5.0f64,
        minor in 6u32..14,
        texture in prop::option::of((1u32..6, any::<bool>())),
    ) {
        let eye = [
            distance * pitch.cos() * yaw.cos(),
            distance * pitch.cos() * yaw.sin(),
            distance * pitch.sin(),
        ];
        let mut scene = valid(smooth_torus(24, 2 * minor, minor, eye));
        if let Some((log_size, nearest)) = texture {
            let mag = if nearest { TexelFilter::Nearest } else { TexelFilter::Linear };
            scene = textured(scene, noise_texture(1 << log_size, mag));
        }
        if let Some(message) = first_violation(&scene) {
            prop_assert!(false, "{}", message);
        }
    }
}
