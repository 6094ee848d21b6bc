//! Screen-space setup: near-plane clipping, projection, edge equations, depth and colour
//! planes, and screen-space normals.
//!
//! Every renderer consumes [`ScreenTriangle`]s. A triangle's depth and colour are affine
//! functions of the pixel position (`depth(x, y) = d₀ + d_x·(x − x₀) + d_y·(y − y₀)`, the
//! same form for each colour channel), fitted through the three projected vertices. For
//! pixel-space scenes this is exact. Under a perspective camera depth is exact (it is affine
//! in `1/z`, see [`crate::camera`]); vertex colours, which are a ratio of affine functions
//! there, are made affine to within [`PERSPECTIVE_COLOUR_TOLERANCE`] by subdividing the
//! triangle (`subdivide_for_colour`).
//!
//! **Texture coordinates** ([`ScreenTexture`]) are interpolated perspective-correctly
//! without subdividing. Let `w` be a vertex's clip-space `w`: its view-space depth `z` under
//! a perspective camera (the projection divides by it), 1 under an orthographic camera and
//! in pixel space. A world-space attribute `a` that is affine on the triangle is, at the
//! image point `(x, y)`, `a = (a/w)(x, y) / (1/w)(x, y)`, where `a/w` and `1/w` are affine
//! functions of `(x, y)` (a projective map sends the triangle's plane to the image, and
//! `1/w` and `a/w` are the homogeneous coordinates' ratios; Heckbert & Moreton,
//! "Interpolation for polygon texture mapping and shading", 1991). So the setup fits the three
//! screen-space planes of `u/w`, `v/w` and `1/w` through the projected vertices, and a
//! sample divides. With `w = 1` the `1/w` plane is exactly 1 and the division is exact:
//! plain affine interpolation. Near-plane clipping interpolates `(u, v)` in view space
//! (where they are affine) along the clipped edges, before `w` is taken.

use crate::camera::{Camera, Projection};
use crate::edge::EdgeEquation;
use crate::scene::{Scene, Triangle};
use crate::texture::Texture;
use glam::{DVec2, DVec3};
use std::sync::Arc;

/// An affine function of pixel position for three channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorPlane {
    /// Value at the origin (the triangle's first vertex).
    pub base: DVec3,
    /// Derivative in x.
    pub dx: DVec3,
    /// Derivative in y.
    pub dy: DVec3,
    /// Origin.
    pub origin: DVec2,
    /// The least of the three vertex values, channel by channel: inside the triangle the
    /// plane is a convex combination of them, so it never goes below (see [`Self::clamp`]).
    pub lo: DVec3,
    /// The greatest of the three vertex values, channel by channel.
    pub hi: DVec3,
}

impl ColorPlane {
    /// The plane through `values` at `p`'s first vertex `origin` with slopes `dx`, `dy`,
    /// with its box `[lo, hi]` taken from `values`.
    fn new(base: DVec3, dx: DVec3, dy: DVec3, origin: DVec2, values: [DVec3; 3]) -> Self {
        ColorPlane {
            base,
            dx,
            dy,
            origin,
            lo: values[0].min(values[1]).min(values[2]),
            hi: values[0].max(values[1]).max(values[2]),
        }
    }

    /// `c` clamped to the box of the vertex values `[lo, hi]`. Inside the triangle the plane
    /// lies in that box exactly, so this changes only rounding there (which a sliver's steep
    /// gradient makes large: its plane at a far pixel centre is huge, and a value near the
    /// triangle is the difference of huge numbers); it is for values the plane gives
    /// *outside* the triangle, which no filtered value may take (issue 29: a line sample's
    /// piece read at places that are not its positions, `crate::method::placement`).
    #[inline]
    pub fn clamp(&self, c: DVec3) -> DVec3 {
        c.max(self.lo).min(self.hi)
    }

    /// The value at `(x, y)` clamped to the vertex values' box ([`Self::clamp`]).
    #[inline]
    pub fn at_clamped(&self, x: f64, y: f64) -> DVec3 {
        self.clamp(self.at(x, y))
    }

    /// Value at `(x, y)`.
    #[inline]
    pub fn at(&self, x: f64, y: f64) -> DVec3 {
        self.base + self.dx * (x - self.origin.x) + self.dy * (y - self.origin.y)
    }
    /// True when the colour is constant.
    pub fn is_flat(&self) -> bool {
        self.dx == DVec3::ZERO && self.dy == DVec3::ZERO
    }
}

/// Relative slack of the depth and edge bounds of [`ScreenTriangle::depth_lower_bound`],
/// [`ScreenTriangle::depth_upper_bound`] and [`ScreenTriangle::contains_rect`]: far above
/// the few ulps by which a plane's evaluation may be off, far below any depth difference
/// that matters.
pub const DEPTH_BOUND_SLACK: f64 = 1e-9;

/// Which side of edge `e` the point `(x, y)` is on, beyond the rounding of the edge
/// function there ([`DEPTH_BOUND_SLACK`] times the size of its terms), or `Near` within it.
fn edge_side(e: &EdgeEquation, (x, y): (f64, f64)) -> Side {
    let (u, v) = (e.a * (x - e.origin.x), e.b * (y - e.origin.y));
    let slack = DEPTH_BOUND_SLACK * (u.abs() + v.abs());
    if u + v > slack {
        Side::Inside
    } else if u + v < -slack {
        Side::Outside
    } else {
        Side::Near
    }
}

/// A point's side of an edge ([`edge_side`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Inside,
    Near,
    Outside,
}

/// The four corners `(x, y)` of the rectangle `r` (`[x0, y0, x1, y1]`), where a plane takes
/// its extremes over it.
#[inline]
pub fn rect_corners(r: [f64; 4]) -> [(f64, f64); 4] {
    [(r[0], r[1]), (r[2], r[1]), (r[0], r[3]), (r[2], r[3])]
}

/// A triangle ready for sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenTriangle {
    /// Index of the source triangle in the scene (after clipping several screen triangles
    /// may share one). Exact depth ties are broken towards the lower index.
    pub source: u32,
    /// Projected vertices in pixel space.
    pub p: [DVec2; 3],
    /// Edge `k` joins `p[k]` and `p[(k + 1) % 3]`; each is positive inside.
    pub edges: [EdgeEquation; 3],
    /// Depth plane: `depth = depth0 + depth_dx·(x − p₀ₓ) + depth_dy·(y − p₀ᵧ)`.
    pub depth0: f64,
    /// ∂depth/∂x.
    pub depth_dx: f64,
    /// ∂depth/∂y.
    pub depth_dy: f64,
    /// Colour plane.
    pub color: ColorPlane,
    /// Axis-aligned bounds `[x_min, y_min, x_max, y_max]`.
    pub bounds: [f64; 4],
    /// Its texture and perspective-correct texture coordinates, if it is textured: the
    /// colour seen is then the colour plane's times the texture's ([`Self::shade`]). Boxed,
    /// so that untextured triangles stay one pointer larger than they were.
    pub tex: Option<Box<ScreenTexture>>,
}

/// A screen triangle's texture: the texture and the affine screen-space planes of `u/w`,
/// `v/w` and `1/w` (see the module docs for the derivation).
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenTexture {
    /// The texture (shared with the scene).
    pub texture: Arc<Texture>,
    /// `(u/w, v/w, 1/w)` as affine functions of the pixel position, in the three channels of
    /// a [`ColorPlane`].
    pub planes: ColorPlane,
}

impl ScreenTexture {
    /// Fits the planes through three projected vertices `p` with texture coordinates `uv`
    /// and clip-space `w` (each `w > 0`). `None` when the triangle has zero screen area.
    pub fn new(texture: Arc<Texture>, p: [DVec2; 3], uv: [DVec2; 3], w: [f64; 3]) -> Option<Self> {
        let values = [0, 1, 2].map(|k| DVec3::new(uv[k].x / w[k], uv[k].y / w[k], 1.0 / w[k]));
        let mut planes = fit_plane(p, values)?;
        if w[0] == w[1] && w[1] == w[2] {
            // Exactly constant `1/w` (pixel space, orthographic, or a face at one depth): no
            // rounding in its slope, so that the division is by one value everywhere.
            planes.dx.z = 0.0;
            planes.dy.z = 0.0;
        }
        Some(ScreenTexture { texture, planes })
    }

    /// The texture coordinates `(u, v)` at the image point `(x, y)`: `(u/w)/(1/w)`, `(v/w)/(1/w)`.
    #[inline]
    pub fn uv(&self, x: f64, y: f64) -> DVec2 {
        let q = self.planes.at(x, y);
        DVec2::new(q.x / q.z, q.y / q.z)
    }

    /// The derivative of `(u, v)` along the unit image direction `d` at `(x, y)`, by the
    /// quotient rule on `a = A/Q`: `∂a = (∂A·Q − A·∂Q)/Q²` with `A = a/w`, `Q = 1/w`.
    #[inline]
    pub fn uv_derivative(&self, x: f64, y: f64, d: DVec2) -> DVec2 {
        let q = self.planes.at(x, y);
        let dq = self.planes.dx * d.x + self.planes.dy * d.y;
        let q2 = q.z * q.z;
        DVec2::new(
            (dq.x * q.z - q.x * dq.z) / q2,
            (dq.y * q.z - q.y * dq.z) / q2,
        )
    }

    /// The texture at `(x, y)` as a point sample sees it: level 0 with the sampler's
    /// magnification filter ([`Texture::sample`]).
    #[inline]
    pub fn sample(&self, x: f64, y: f64) -> DVec3 {
        let uv = self.uv(x, y);
        self.texture.sample(uv.x, uv.y)
    }

    /// The size of texture level 0 in texels, as a vector `(width, height)`: `uv` times it
    /// is in texels.
    pub fn texel_scale(&self) -> DVec2 {
        let (w, h) = self.texture.size();
        DVec2::new(f64::from(w), f64::from(h))
    }
}

/// The affine function through three points `p` with three-channel values `values`, with its
/// origin at `p[0]` (the same fit as [`ScreenTriangle::new`]'s planes). `None` for zero area.
fn fit_plane(p: [DVec2; 3], values: [DVec3; 3]) -> Option<ColorPlane> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let area2 = e1.perp_dot(e2);
    if !area2.is_finite() || area2 == 0.0 {
        return None;
    }
    let (d1, d2) = (values[1] - values[0], values[2] - values[0]);
    Some(ColorPlane::new(
        values[0],
        (d1 * e2.y - d2 * e1.y) / area2,
        (d2 * e1.x - d1 * e2.x) / area2,
        p[0],
        values,
    ))
}

impl ScreenTriangle {
    /// Depth at `(x, y)`.
    #[inline]
    pub fn depth_at(&self, x: f64, y: f64) -> f64 {
        self.depth0 + self.depth_dx * (x - self.p[0].x) + self.depth_dy * (y - self.p[0].y)
    }

    /// Whether `(x, y)` is inside, with the top-left rule on edges.
    #[inline]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        self.edges.iter().all(|e| e.contains(x, y))
    }

    /// Whether the rectangle `r` (`[x0, y0, x1, y1]`) lies inside the triangle, each corner
    /// inside every edge by more than the rounding of the edge function there
    /// ([`DEPTH_BOUND_SLACK`] times the size of its terms): a triangle is convex, so its
    /// corners inside put the whole rectangle inside. Conservative: a rectangle touching an
    /// edge is not inside.
    pub fn contains_rect(&self, r: [f64; 4]) -> bool {
        let b = self.bounds;
        if r[0] < b[0] || r[1] < b[1] || r[2] > b[2] || r[3] > b[3] {
            return false;
        }
        let corners = rect_corners(r);
        (self.edges.iter()).all(|e| corners.iter().all(|&p| edge_side(e, p) == Side::Inside))
    }

    /// The depth at `(x, y)` as [`Self::depth_at`] computes it, and how far that may be off
    /// by rounding (generously: [`DEPTH_BOUND_SLACK`] times the size of its terms, plus as
    /// much again absolutely).
    #[inline]
    fn depth_with_slack(&self, x: f64, y: f64) -> (f64, f64) {
        let (dx, dy) = (
            self.depth_dx * (x - self.p[0].x),
            self.depth_dy * (y - self.p[0].y),
        );
        let slack = DEPTH_BOUND_SLACK * (1.0 + self.depth0.abs() + dx.abs() + dy.abs());
        (self.depth0 + dx + dy, slack)
    }

    /// Whether the rectangle `r` (`[x0, y0, x1, y1]`) lies outside the triangle: all four
    /// corners outside one edge by more than the rounding of the edge function there (a
    /// separating line). Conservative: a rectangle that touches the triangle, or nearly, is
    /// not outside.
    pub fn misses_rect(&self, r: [f64; 4]) -> bool {
        let b = self.bounds;
        if r[2] < b[0] || r[3] < b[1] || r[0] > b[2] || r[1] > b[3] {
            return true;
        }
        let corners = rect_corners(r);
        (self.edges.iter()).any(|e| corners.iter().all(|&p| edge_side(e, p) == Side::Outside))
    }

    /// A lower bound of the depth [`Self::depth_at`] gives anywhere on the part of the
    /// triangle inside the rectangle `r` (`[x0, y0, x1, y1]`): the larger of its vertices'
    /// least depth and its plane's least over `r`'s corners (a plane's least value on a
    /// rectangle is at a corner, on the triangle at a vertex, and the part is inside both),
    /// less the rounding. What occlusion culling compares ([`crate::visibility::region`],
    /// the point sampler's early z).
    pub fn depth_lower_bound(&self, r: [f64; 4]) -> f64 {
        let low = |(x, y): (f64, f64)| {
            let (z, slack) = self.depth_with_slack(x, y);
            z - slack
        };
        let vertices = self
            .p
            .iter()
            .map(|q| low((q.x, q.y)))
            .fold(f64::INFINITY, f64::min);
        vertices.max(self.corner_lower_bound(r))
    }

    /// The plane's part of [`Self::depth_lower_bound`]: its least over `r`'s corners, less
    /// the rounding (a lower bound by itself, and the cheaper half).
    pub fn corner_lower_bound(&self, r: [f64; 4]) -> f64 {
        rect_corners(r)
            .map(|(x, y)| {
                let (z, slack) = self.depth_with_slack(x, y);
                z - slack
            })
            .into_iter()
            .fold(f64::INFINITY, f64::min)
    }

    /// An upper bound of the depth [`Self::depth_at`] gives anywhere in the rectangle `r`
    /// (its plane's greatest over the corners, plus the rounding): for a triangle that
    /// [contains](Self::contains_rect) `r`, how deep it may be there.
    pub fn depth_upper_bound(&self, r: [f64; 4]) -> f64 {
        rect_corners(r)
            .map(|(x, y)| {
                let (z, slack) = self.depth_with_slack(x, y);
                z + slack
            })
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The colour seen at `(x, y)`: the colour plane's, clamped to its vertex colours
    /// ([`ColorPlane::at_clamped`]: rounding only, at a point inside), times the texture's
    /// where the triangle is textured ([`ScreenTexture::sample`]). A flat untextured
    /// triangle returns `color.at(x, y)` itself, bit for bit (the box is one point, the
    /// base, and `at` gives the base: see `engine::bands::subrows::constant_colour`).
    #[inline]
    pub fn shade(&self, x: f64, y: f64) -> DVec3 {
        let c = self.color.at_clamped(x, y);
        match &self.tex {
            None => c,
            Some(t) => c * t.sample(x, y),
        }
    }

    /// The same triangle with a texture: `uv` and clip-space `w` at its vertices `p` (see
    /// [`ScreenTexture::new`]).
    pub fn with_texture(mut self, texture: Arc<Texture>, uv: [DVec2; 3], w: [f64; 3]) -> Self {
        self.tex = ScreenTexture::new(texture, self.p, uv, w).map(Box::new);
        self
    }

    /// The two ends of edge `k`, `p[k]` and `p[(k + 1) % 3]` (the edge of [`Self::edges`]).
    #[inline]
    pub fn edge_ends(&self, k: u8) -> [DVec2; 2] {
        let k = k as usize;
        [self.p[k], self.p[(k + 1) % 3]]
    }

    /// The normal of the screen-space plane `(x, y, depth)`, `(−d_x, −d_y, 1)`. The image of
    /// the line where two such planes meet runs along the xy part of the cross product of
    /// their normals (Jones & Perry §3.1, "created edges").
    pub fn normal(&self) -> DVec3 {
        DVec3::new(-self.depth_dx, -self.depth_dy, 1.0)
    }

    /// `sin²θ` between the x axis and the created edge where this triangle's plane meets
    /// `other`'s: the xy part of the cross product of the two [`normal`](Self::normal)s;
    /// 0 when the planes are parallel (no edge).
    pub fn created_edge_sin2_to_x_axis(&self, other: &ScreenTriangle) -> f64 {
        let d = self.normal().cross(other.normal());
        let len2 = d.x * d.x + d.y * d.y;
        if len2 == 0.0 {
            0.0
        } else {
            d.y * d.y / len2
        }
    }

    /// Builds a screen triangle from projected vertices `(x, y, depth)` and colours.
    /// Returns `None` for a triangle of zero screen area (seen edge-on) or a non-finite one.
    pub fn new(source: u32, v: [DVec3; 3], colors: [DVec3; 3]) -> Option<Self> {
        // Written out rather than `array::map`, which is not inlined here and was 9 % of a
        // moving render that sets triangles up at every time it looks (the same arithmetic).
        let p = [v[0].truncate(), v[1].truncate(), v[2].truncate()];
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let area2 = e1.perp_dot(e2);
        if !area2.is_finite() || area2 == 0.0 || v.iter().any(|q| !q.is_finite()) {
            return None;
        }
        let inside = area2.signum();
        let edges = [
            EdgeEquation::new(p[0], p[1], inside),
            EdgeEquation::new(p[1], p[2], inside),
            EdgeEquation::new(p[2], p[0], inside),
        ];
        // Plane through three points: solve [e1; e2]·(dx, dy) = (f1 − f0, f2 − f0).
        let plane = |f0: f64, f1: f64, f2: f64| -> (f64, f64) {
            let (d1, d2) = (f1 - f0, f2 - f0);
            (
                (d1 * e2.y - d2 * e1.y) / area2,
                (d2 * e1.x - d1 * e2.x) / area2,
            )
        };
        let (depth_dx, depth_dy) = plane(v[0].z, v[1].z, v[2].z);
        let mut dx = DVec3::ZERO;
        let mut dy = DVec3::ZERO;
        for c in 0..3 {
            let (gx, gy) = plane(colors[0][c], colors[1][c], colors[2][c]);
            dx[c] = gx;
            dy[c] = gy;
        }
        if colors[0] == colors[1] && colors[1] == colors[2] {
            // Exactly flat, whatever rounding the plane fit would leave.
            dx = DVec3::ZERO;
            dy = DVec3::ZERO;
        }
        let bounds = [
            p[0].x.min(p[1].x).min(p[2].x),
            p[0].y.min(p[1].y).min(p[2].y),
            p[0].x.max(p[1].x).max(p[2].x),
            p[0].y.max(p[1].y).max(p[2].y),
        ];
        Some(ScreenTriangle {
            source,
            p,
            edges,
            depth0: v[0].z,
            depth_dx,
            depth_dy,
            color: ColorPlane::new(colors[0], dx, dy, p[0], colors),
            bounds,
            tex: None,
        })
    }
}

/// A vertex during clipping: view-space position, colour and texture coordinates (zero
/// for an untextured triangle).
#[derive(Clone, Copy, Debug)]
struct ClipVertex {
    pos: DVec3,
    color: DVec3,
    uv: DVec2,
}

/// Clips a view-space triangle to `z ≥ near` (Sutherland–Hodgman against one plane).
/// Returns the 0, 3 or 4 vertices of the kept polygon, in order. Colours are interpolated
/// linearly in view space, which is where they are linear; so are texture coordinates.
fn clip_near(tri: [ClipVertex; 3], near: f64) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(4);
    for i in 0..3 {
        let (a, b) = (tri[i], tri[(i + 1) % 3]);
        let (a_in, b_in) = (a.pos.z >= near, b.pos.z >= near);
        if a_in {
            out.push(a);
        }
        if a_in != b_in {
            let s = (near - a.pos.z) / (b.pos.z - a.pos.z);
            let mut pos = a.pos.lerp(b.pos, s);
            pos.z = near; // exactly on the plane, whatever the rounding of the lerp
            out.push(ClipVertex {
                pos,
                color: a.color.lerp(b.color, s),
                uv: a.uv.lerp(b.uv, s),
            });
        }
    }
    out
}

/// Transforms, clips and sets up every triangle of the scene, dropping those entirely
/// outside the image expanded by `margin` (the filter radius), those behind the camera,
/// back faces when culling, and those of zero screen area.
///
/// The output is in source order. With the `parallel` feature, consecutive chunks of
/// [`PREPARE_CHUNK`] source triangles are set up on the threads, a few chunks per thread at a
/// time, each into a buffer of its own, and the buffers are then moved onto the end of the
/// output in order, on the threads too: the same output as one pass, and at most a few chunks'
/// worth of memory beyond it (a parallel map collected into one vector and then concatenated
/// held the whole scene twice: 10⁶ triangles peaked at 754 MiB instead of 607,
/// `docs/benchmarks.md`).
///
/// The move is parallel and the buffers are reused from group to group because of page
/// faults, not copying: the first write to each page of a fresh allocation faults it in,
/// 2.5–3.3 µs a 4 KiB page on the development VM, so 10⁵ triangles (33 MB) took 22 ms to
/// append on one thread into fresh pages and 3 ms into mapped ones. Appended on one thread,
/// as before, that kept the whole setup at one thread's speed (`docs/benchmarks.md`,
/// "Issue 18, item 5 again").
pub fn prepare(scene: &Scene, margin: f64) -> Vec<ScreenTriangle> {
    let n = scene.triangles.len();
    let mut out = Vec::with_capacity(n);
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let mut parts: Vec<Vec<ScreenTriangle>> = (0..2 * rayon::current_num_threads())
            .map(|_| Vec::new())
            .collect();
        let group = PREPARE_CHUNK * parts.len();
        for start in (0..n).step_by(group) {
            let end = (start + group).min(n);
            parts.par_iter_mut().enumerate().for_each(|(c, part)| {
                let s = (start + c * PREPARE_CHUNK).min(end);
                prepare_range(scene, margin, s..(s + PREPARE_CHUNK).min(end), part);
            });
            for part in &mut parts {
                // Drained, so the buffer keeps its capacity (and its pages) for the next group.
                out.par_extend(part.par_drain(..));
            }
        }
    }
    #[cfg(not(feature = "parallel"))]
    prepare_range(scene, margin, 0..n, &mut out);
    out
}

/// Source triangles per task of [`prepare`]: large enough that a task outweighs its
/// scheduling, small enough that a few per thread stay a few MiB.
pub const PREPARE_CHUNK: usize = 2048;

/// [`prepare`] of the source triangles `range`, appended to `out` in order.
fn prepare_range(
    scene: &Scene,
    margin: f64,
    range: std::ops::Range<usize>,
    out: &mut Vec<ScreenTriangle>,
) {
    let setup = Setup::new(scene, margin);
    for (i, tri) in scene.triangles[range.clone()].iter().enumerate() {
        setup.triangle((range.start + i) as u32, tri, out);
    }
}

/// The setup of one scene's triangles, one at a time: what [`prepare`] does to each, for a
/// caller that sets triangles up itself (motion blur sets each moving triangle up where it is
/// at a shutter time, [`crate::method::motion`]).
#[derive(Clone, Debug)]
pub struct Setup<'s> {
    scene: &'s Scene,
    /// The camera at the image's aspect, once rather than per triangle.
    camera: Option<Camera>,
    margin: f64,
}

impl<'s> Setup<'s> {
    /// The setup of `scene`'s triangles, keeping those that reach within `margin` pixels of
    /// the image.
    pub fn new(scene: &'s Scene, margin: f64) -> Self {
        Setup {
            scene,
            camera: scene.camera.map(|c| c.resized(scene.width, scene.height)),
            margin,
        }
    }

    /// The camera at the image's aspect, if the scene has one.
    pub fn camera(&self) -> Option<&Camera> {
        self.camera.as_ref()
    }

    /// Appends to `out` the screen triangles of `tri` (the scene's source triangle `source`,
    /// or a triangle standing where it is at some shutter time): none if it is degenerate,
    /// clipped away, culled or beyond the margin, several where the near plane or a
    /// perspective colour subdivision cuts it. Its `v_end` is not read.
    pub fn triangle(&self, source: u32, tri: &Triangle, out: &mut Vec<ScreenTriangle>) {
        self.triangle_at(source, tri, &tri.v, out);
    }

    /// [`Setup::triangle`] of `tri` with its vertices at `v` (where a moving triangle is at
    /// some shutter time), its colours and texture its own.
    pub fn triangle_at(
        &self,
        source: u32,
        tri: &Triangle,
        v: &[DVec3; 3],
        out: &mut Vec<ScreenTriangle>,
    ) {
        let (scene, margin) = (self.scene, self.margin);
        let (w, h) = (scene.width as f64, scene.height as f64);
        let visible = |t: &ScreenTriangle| {
            t.bounds[2] >= -margin
                && t.bounds[0] <= w + margin
                && t.bounds[3] >= -margin
                && t.bounds[1] <= h + margin
        };
        // The texture of a textured triangle (validation checked the index).
        let texture = tri
            .tex
            .and_then(|t| scene.textures.get(t.texture as usize).cloned());
        let uv = tri.tex.map_or([DVec2::ZERO; 3], |t| t.uv);
        match &self.camera {
            None => match (ScreenTriangle::new(source, *v, tri.colors), &texture) {
                // Untextured, pushed straight from where it was built: each move of a screen
                // triangle is a copy of some 400 bytes, which a moving render pays at every
                // time it looks.
                (Some(t), None) if visible(&t) => out.push(t),
                (Some(t), Some(tex)) => {
                    let t = t.with_texture(tex.clone(), uv, [1.0; 3]);
                    if visible(&t) {
                        out.push(t);
                    }
                }
                _ => {}
            },
            Some(cam) => {
                let verts = [0, 1, 2].map(|k| ClipVertex {
                    pos: cam.to_view(v[k]),
                    color: tri.colors[k],
                    uv: uv[k],
                });
                let poly = clip_near(verts, cam.near());
                if poly.len() < 3 {
                    return;
                }
                let proj: Vec<DVec3> = poly.iter().map(|v| cam.project(v.pos)).collect();
                if scene.cull_backfaces && is_back_face(&proj) {
                    return;
                }
                for k in 1..poly.len() - 1 {
                    let idx = [0, k, k + 1];
                    let flat = idx.iter().all(|&j| poly[j].color == poly[0].color);
                    let perspective = matches!(cam.projection, Projection::Perspective { .. });
                    let tex = texture.as_ref();
                    if flat || !perspective {
                        let v = idx.map(|j| proj[j]);
                        let c = idx.map(|j| poly[j].color);
                        if let Some(t) = ScreenTriangle::new(source, v, c) {
                            let t = textured(t, cam, tex, idx.map(|j| poly[j]));
                            if visible(&t) {
                                out.push(t);
                            }
                        }
                    } else {
                        let tri = idx.map(|j| poly[j]);
                        subdivide_for_colour(cam, source, tri, tex, 0, &mut |t| {
                            if visible(&t) {
                                out.push(t);
                            }
                        });
                    }
                }
            }
        }
    }
}

/// `t` with `texture` attached (if any), its coordinates those of the view-space vertices
/// `verts` and `w` their clip-space `w` under `cam` (see the module docs).
fn textured(
    t: ScreenTriangle,
    cam: &Camera,
    texture: Option<&Arc<Texture>>,
    verts: [ClipVertex; 3],
) -> ScreenTriangle {
    match texture {
        None => t,
        Some(tex) => {
            let w = verts.map(|v| clip_w(cam, v.pos));
            t.with_texture(tex.clone(), verts.map(|v| v.uv), w)
        }
    }
}

/// The clip-space `w` of a view-space point: the depth `z` that a perspective projection
/// divides by ([`Camera::project`]), 1 for an orthographic one.
fn clip_w(cam: &Camera, view: DVec3) -> f64 {
    match cam.projection {
        Projection::Perspective { .. } => view.z,
        Projection::Orthographic { .. } => 1.0,
    }
}

/// Largest error, in colour units, of vertex colours interpolated affinely in screen space
/// against perspective-correct interpolation, that `subdivide_for_colour` leaves.
pub const PERSPECTIVE_COLOUR_TOLERANCE: f64 = 1e-3;

/// Deepest 4-way subdivision (4⁷ = 16384 pieces per triangle at most).
const MAX_COLOUR_SUBDIVISION: u32 = 7;

/// Emits a view-space triangle with vertex colours as screen triangles whose affine colour
/// planes are within [`PERSPECTIVE_COLOUR_TOLERANCE`] of perspective-correct interpolation.
///
/// Under a perspective camera a colour that is affine on the world-space triangle is a
/// ratio of two affine functions of pixel position, which the engines' affine colour planes
/// (exact with the first-moment table) cannot hold. The deviation of the affine screen-space
/// interpolant is largest inside the triangle and shrinks 4× per midpoint subdivision (it is
/// second order in the size), so the triangle is split in world space — every engine then
/// sees the same, consistent geometry — until the deviation measured at the three edge
/// midpoints and the centroid is below the tolerance. Shared edges split at the same world
/// midpoints, so neighbours stay watertight up to rounding.
fn subdivide_for_colour(
    cam: &Camera,
    source: u32,
    tri: [ClipVertex; 3],
    texture: Option<&Arc<Texture>>,
    depth: u32,
    emit: &mut dyn FnMut(ScreenTriangle),
) {
    let proj = tri.map(|v| cam.project(v.pos));
    let Some(t) = ScreenTriangle::new(source, proj, tri.map(|v| v.color)) else {
        return;
    };
    let t = textured(t, cam, texture, tri);
    let mid = |a: ClipVertex, b: ClipVertex| ClipVertex {
        pos: (a.pos + b.pos) * 0.5,
        color: (a.color + b.color) * 0.5,
        uv: (a.uv + b.uv) * 0.5,
    };
    let centroid = ClipVertex {
        pos: (tri[0].pos + tri[1].pos + tri[2].pos) / 3.0,
        color: (tri[0].color + tri[1].color + tri[2].color) / 3.0,
        uv: (tri[0].uv + tri[1].uv + tri[2].uv) / 3.0,
    };
    let probes = [
        mid(tri[0], tri[1]),
        mid(tri[1], tri[2]),
        mid(tri[2], tri[0]),
        centroid,
    ];
    let deviation = probes
        .iter()
        .map(|p| {
            let q = cam.project(p.pos);
            (t.color.at(q.x, q.y) - p.color).abs().max_element()
        })
        .fold(0.0, f64::max);
    if deviation <= PERSPECTIVE_COLOUR_TOLERANCE || depth >= MAX_COLOUR_SUBDIVISION {
        emit(t);
        return;
    }
    let [a, b, c] = tri;
    let (ab, bc, ca) = (probes[0], probes[1], probes[2]);
    for sub in [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]] {
        subdivide_for_colour(cam, source, sub, texture, depth + 1, emit);
    }
}

/// Counter-clockwise as seen by the camera (y up) is clockwise in y-down pixel space, i.e.
/// a negative signed area there; a positive one faces away.
fn is_back_face(proj: &[DVec3]) -> bool {
    let a = DVec2::new(proj[1].x - proj[0].x, proj[1].y - proj[0].y);
    let b = DVec2::new(proj[2].x - proj[0].x, proj[2].y - proj[0].y);
    a.perp_dot(b) > 0.0
}

/// Convenience for tests and generators: a pixel-space triangle with a flat colour.
pub fn flat_triangle(source: u32, v: [[f64; 3]; 3], color: [f64; 3]) -> Option<ScreenTriangle> {
    let c = DVec3::from_array(color);
    ScreenTriangle::new(source, v.map(DVec3::from_array), [c; 3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::CameraDesc;

    #[test]
    fn depth_and_colour_planes_reproduce_vertices() {
        let v = [
            DVec3::new(1.0, 2.0, 0.5),
            DVec3::new(9.0, 3.0, 1.5),
            DVec3::new(4.0, 8.0, -1.0),
        ];
        let c = [DVec3::X, DVec3::Y, DVec3::Z];
        let t = ScreenTriangle::new(0, v, c).unwrap();
        for k in 0..3 {
            assert!((t.depth_at(v[k].x, v[k].y) - v[k].z).abs() < 1e-14);
            assert!((t.color.at(v[k].x, v[k].y) - c[k]).length() < 1e-14);
        }
    }

    #[test]
    fn both_windings_have_the_same_interior() {
        let a = flat_triangle(
            0,
            [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]],
            [1.0; 3],
        )
        .unwrap();
        let b = flat_triangle(
            0,
            [[0.0, 0.0, 0.0], [0.0, 4.0, 0.0], [4.0, 0.0, 0.0]],
            [1.0; 3],
        )
        .unwrap();
        for (x, y) in [(1.0, 1.0), (3.0, 3.0), (0.5, 2.0)] {
            assert_eq!(a.contains(x, y), b.contains(x, y));
        }
        assert!(a.contains(1.0, 1.0) && !a.contains(3.0, 3.0));
    }

    #[test]
    fn zero_area_triangle_is_dropped() {
        assert!(flat_triangle(
            0,
            [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 2.0, 0.0]],
            [1.0; 3]
        )
        .is_none());
    }

    #[test]
    fn near_plane_clips_instead_of_dropping() {
        // One vertex behind the eye, two in front: clipping keeps a quad.
        let verts = [
            ClipVertex {
                pos: DVec3::new(-1.0, 0.0, -1.0),
                color: DVec3::ZERO,
                uv: DVec2::ZERO,
            },
            ClipVertex {
                pos: DVec3::new(1.0, 0.0, 5.0),
                color: DVec3::ONE,
                uv: DVec2::ZERO,
            },
            ClipVertex {
                pos: DVec3::new(0.0, 1.0, 5.0),
                color: DVec3::ONE,
                uv: DVec2::ZERO,
            },
        ];
        let poly = clip_near(verts, 0.1);
        assert_eq!(poly.len(), 4);
        assert!(poly.iter().all(|v| v.pos.z >= 0.1));
        // The clip point on edge 0 → 1 comes first, at at z = near with the colour interpolated there.
        let s = (0.1 - -1.0) / 6.0;
        assert_eq!(poly[0].pos.z, 0.1);
        assert!((poly[0].color.x - s).abs() < 1e-15);
        // Two vertices behind: a smaller triangle.
        let mut two = verts;
        two[1].pos.z = -3.0;
        assert_eq!(clip_near(two, 0.1).len(), 3);
        // Entirely behind: nothing.
        let behind = verts.map(|mut v| {
            v.pos.z = -2.0;
            v
        });
        assert!(clip_near(behind, 0.1).is_empty());
    }

    #[test]
    fn prepare_does_not_depend_on_the_thread_count() {
        // Several chunks of triangles around a perspective eye: some behind it, some across
        // the near plane (clipped to two), some with vertex colours (subdivided), some off
        // screen, so that chunks give different numbers of screen triangles.
        use crate::scene::{SceneDesc, TriangleDesc};
        let mut state = 12345u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        // Enough chunks for several groups at two threads (groups of four chunks), so the
        // reused buffers are tested as well as the order of the parts.
        let n = 9 * PREPARE_CHUNK + 17;
        let triangles = (0..n)
            .map(|k| {
                let c = [next() * 8.0 - 4.0, next() * 6.0 - 3.0, next() * 12.0 - 10.0];
                let v = [0, 1, 2].map(|_| [0, 1, 2].map(|a| c[a] + next() * 1.5 - 0.75));
                let colors =
                    (k % 3 == 0).then_some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
                TriangleDesc {
                    v_end: None,
                    v,
                    color: [0.5; 3],
                    colors,
                }
            })
            .collect();
        let desc = SceneDesc {
            width: 64,
            height: 48,
            background: [0.0; 3],
            camera: Some(CameraDesc::Perspective {
                eye: [0.0, 0.0, 0.0],
                target: [0.0, 0.0, -1.0],
                up: [0.0, 1.0, 0.0],
                fov_y_deg: 60.0,
                near: None,
            }),
            cull_backfaces: false,
            triangles,
            meshes: Vec::new(),
        };
        let scene = desc.validate().unwrap();
        let mut serial = Vec::new();
        prepare_range(&scene, 1.0, 0..n, &mut serial);
        assert!(
            serial.len() > n / 4 && serial.len() != n,
            "{} of {n}",
            serial.len()
        );
        assert!(serial.windows(2).all(|w| w[0].source <= w[1].source));
        for threads in [1, 2, 3] {
            let parallel = crate::testutil::on_threads(threads, || prepare(&scene, 1.0));
            assert!(parallel == serial, "{threads} threads changed the setup");
        }
    }

    #[test]
    fn vertex_colours_are_perspective_correct_to_the_stated_tolerance() {
        // A floor triangle seen at a grazing angle, red at the near vertex, blue far away:
        // the colour at each pixel centre (regular sampling reads the colour plane there) must
        // match the colour found by casting the pixel's ray into the world-space triangle.
        use crate::scene::{SceneDesc, TriangleDesc};
        let (w, h) = (48u32, 32u32);
        let v = [[-3.0, -1.0, -1.0], [3.0, -1.0, -1.0], [0.0, -1.0, -40.0]];
        let colors = [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
        let desc = SceneDesc {
            width: w,
            height: h,
            background: [0.0; 3],
            camera: Some(CameraDesc::Perspective {
                eye: [0.0, 0.0, 0.0],
                target: [0.0, -0.3, -1.0],
                up: [0.0, 1.0, 0.0],
                fov_y_deg: 60.0,
                near: None,
            }),
            cull_backfaces: false,
            triangles: vec![TriangleDesc {
                v_end: None,
                v,
                color: [1.0; 3],
                colors: Some(colors),
            }],
            meshes: Vec::new(),
        };
        let scene = desc.validate().unwrap();
        let cam = scene.camera.unwrap();
        let tris = prepare(&scene, 1.0);
        assert!(
            tris.len() > 4,
            "the triangle should have been subdivided: {}",
            tris.len()
        );
        let (p0, p1, p2) = (
            DVec3::from_array(v[0]),
            DVec3::from_array(v[1]),
            DVec3::from_array(v[2]),
        );
        let normal = (p1 - p0).cross(p2 - p0);
        let Projection::Perspective { tan_half_fov, .. } = cam.projection else {
            unreachable!()
        };
        let mut checked = 0;
        for j in 0..h {
            for i in 0..w {
                let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
                let Some(t) = tris.iter().find(|t| t.contains(x, y)) else {
                    continue;
                };
                let ndc = DVec2::new(x / w as f64 * 2.0 - 1.0, 1.0 - y / h as f64 * 2.0);
                let dir = cam.forward
                    + cam.right * (ndc.x * tan_half_fov * cam.aspect)
                    + cam.up * (ndc.y * tan_half_fov);
                let s = (p0 - cam.eye).dot(normal) / dir.dot(normal);
                let hit = cam.eye + dir * s;
                // Barycentric weight of the far (blue) vertex.
                let area = normal.length();
                let w2 = (p1 - p0).cross(hit - p0).length() / area;
                let exact = DVec3::new(1.0 - w2, 0.0, w2);
                let got = t.color.at(x, y);
                assert!(
                    (got - exact).abs().max_element() <= PERSPECTIVE_COLOUR_TOLERANCE + 1e-9,
                    "pixel ({i}, {j}): {got} vs {exact}"
                );
                checked += 1;
            }
        }
        assert!(checked > 200, "{checked}");
    }

    #[test]
    fn perspective_projects_the_target_to_the_image_centre() {
        let cam = CameraDesc::Perspective {
            eye: [0.0, 0.0, 5.0],
            target: [0.0, 0.0, 0.0],
            up: [0.0, 1.0, 0.0],
            fov_y_deg: 90.0,
            near: None,
        }
        .validate(200, 100)
        .unwrap();
        let c = cam.project(cam.to_view(DVec3::ZERO));
        assert!((c.x - 100.0).abs() < 1e-12 && (c.y - 50.0).abs() < 1e-12);
        // y up in the world is up (smaller y) in the image.
        let top = cam.project(cam.to_view(DVec3::new(0.0, 1.0, 0.0)));
        assert!(top.y < 50.0);
        // At distance 5 with fov 90°, y = 5 reaches the top edge.
        let edge = cam.project(cam.to_view(DVec3::new(0.0, 5.0, 0.0)));
        assert!(edge.y.abs() < 1e-9);
        // Depth grows with distance.
        let near = cam.project(cam.to_view(DVec3::new(0.0, 0.0, 4.0)));
        assert!(near.z < c.z);
    }
}
