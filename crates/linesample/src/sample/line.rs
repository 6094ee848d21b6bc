//! One line sample and its intersection with a triangle (Jones & Perry §2, Fig. 1).
//!
//! A line sample is the segment `c + t·u`, `t ∈ [−R, R]`, centred on the pixel centre `c`
//! with `u` the unit x or y axis and `R` the filter radius. Each edge equation is linear
//! along it, `E_k(t) = E_k(c) + t·s_k` with `s_k = a_k` (horizontal) or `b_k` (vertical), so
//! the part inside the triangle is the interval where all three are non-negative, found from
//! the values at the centre and the slopes alone. When the sample is collinear with an edge
//! (`s_k = 0` and `E_k(c) = 0`) the top-left rule of [`crate::edge`] decides (footnote 3).
//!
//! **Shared arithmetic.** The parameter where edge `k` crosses the sample is computed as
//! `t_k = X_k − c` from the crossing `X_k` of the edge with the *whole* line through the
//! sample ([`line_crossing`]), a quantity that depends only on the line, not on the pixel.
//! The scanline engine ([`crate::engine::scanline`]) cuts every pixel's sample out of the
//! same `X_k`, so both engines see bit-identical segment ends and make the same discrete
//! decisions (which edge bounds a segment, whether a segment reaching a vertex on the line
//! is empty, whether a segment ends exactly at the sample's end), and the crossing is the
//! same for every pixel along the line. `X_k` is built from the canonical edge equation, so
//! a shared edge still gives both of its triangles the identical crossing.

use crate::edge::EdgeEquation;
use crate::setup::ScreenTriangle;
use glam::DVec2;

/// The orientation of a line sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Along +x.
    Horizontal,
    /// Along +y (downwards in the image).
    Vertical,
}

impl Axis {
    /// `sin²θ` to this axis of a direction whose `sin²θ` to the x axis is `to_x`
    /// (the two add to 1).
    #[inline]
    pub fn sin2_from_x(self, to_x: f64) -> f64 {
        match self {
            Axis::Horizontal => to_x,
            Axis::Vertical => 1.0 - to_x,
        }
    }

    /// The unit vector along the axis.
    #[inline]
    pub fn unit(self) -> DVec2 {
        match self {
            Axis::Horizontal => DVec2::X,
            Axis::Vertical => DVec2::Y,
        }
    }

    /// The other axis.
    pub fn other(self) -> Axis {
        match self {
            Axis::Horizontal => Axis::Vertical,
            Axis::Vertical => Axis::Horizontal,
        }
    }
}

/// A line sample centred at `center`, spanning `[−radius, radius]` along `axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSample {
    /// Centre (a pixel centre).
    pub center: DVec2,
    /// Direction.
    pub axis: Axis,
    /// Half-length, the filter radius.
    pub radius: f64,
}

impl LineSample {
    /// The point at parameter `t`.
    #[inline]
    pub fn point(&self, t: f64) -> DVec2 {
        match self.axis {
            Axis::Horizontal => DVec2::new(self.center.x + t, self.center.y),
            Axis::Vertical => DVec2::new(self.center.x, self.center.y + t),
        }
    }

    /// Whether the sample can touch the bounds `[x0, y0, x1, y1]`.
    #[inline]
    pub fn may_hit(&self, b: &[f64; 4]) -> bool {
        let (c, r) = (self.center, self.radius);
        match self.axis {
            Axis::Horizontal => c.y >= b[1] && c.y <= b[3] && c.x + r >= b[0] && c.x - r <= b[2],
            Axis::Vertical => c.x >= b[0] && c.x <= b[2] && c.y + r >= b[1] && c.y - r <= b[3],
        }
    }
}

/// The part of a line sample inside one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start parameter, `≥ −R`.
    pub t0: f64,
    /// End parameter, `≤ R`, `> t0`.
    pub t1: f64,
    /// Depth at `t = 0` (the pixel centre), extrapolated along the sample.
    pub depth_c: f64,
    /// Depth slope `d depth / dt` along the sample.
    pub depth_slope: f64,
    /// Index of the triangle in the screen-triangle list.
    pub tri: u32,
    /// Source triangle index (for tie-breaking).
    pub source: u32,
    /// The edge (0..3) crossed at `t0`, or `None` where the sample's own end cut it.
    pub edge0: Option<u8>,
    /// The edge crossed at `t1`, or `None` where the sample's own end cut it.
    pub edge1: Option<u8>,
}

impl Segment {
    /// Depth at parameter `t`.
    #[inline]
    pub fn depth(&self, t: f64) -> f64 {
        self.depth_c + self.depth_slope * t
    }
}

/// How one edge equation meets a whole line `y = line` (horizontal) or `x = line` (vertical).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LineCrossing {
    /// The line enters the triangle's side of the edge at coordinate `X` along it (the edge
    /// bounds the inside from below: inside for coordinates `> X`).
    Enter(f64),
    /// The line leaves the inside at `X` (inside for coordinates `< X`).
    Leave(f64),
    /// The edge is parallel to the line, which lies on its inner side (or on it, owned).
    Inside,
    /// Parallel, on the outer side (or on it, not owned): the line misses the triangle.
    Outside,
}

/// Where edge `e` crosses the line at `line` (a `y` for [`Axis::Horizontal`], an `x` for
/// [`Axis::Vertical`]).
///
/// From `E = a·(x − oₓ) + b·(y − o_y) = 0` on `y = line`: `X = oₓ − b·(line − o_y)/a`, and
/// the same with the roles of x, y and a, b swapped. A shared edge has `(a, b)` negated in its
/// other triangle and the same origin, so both get the same `X` bit for bit (negation is
/// exact). For a parallel edge the value of `E` on the line is `b·(line − o_y)` (resp.
/// `a·(line − oₓ)`), exactly what [`crate::edge::EdgeEquation::eval`] gives there.
#[inline]
pub fn line_crossing(e: &EdgeEquation, axis: Axis, line: f64) -> LineCrossing {
    let (slope, across, o_along, o_across) = match axis {
        Axis::Horizontal => (e.a, e.b, e.origin.x, e.origin.y),
        Axis::Vertical => (e.b, e.a, e.origin.y, e.origin.x),
    };
    let offset = across * (line - o_across);
    if slope > 0.0 {
        LineCrossing::Enter(o_along - offset / slope)
    } else if slope < 0.0 {
        LineCrossing::Leave(o_along - offset / slope)
    } else if offset < 0.0 || (offset == 0.0 && !e.owns_boundary) {
        LineCrossing::Outside
    } else {
        LineCrossing::Inside
    }
}

/// Intersects a line sample with a triangle; `None` when the intersection is empty or a
/// single point. The segment starts at the last entering crossing and ends at the first
/// leaving one, chosen by comparing the crossings `X` along the whole line (ties to the lower
/// edge index) and only then cut to `[−R, R]`; an edge crossing at or beyond `±R` is the
/// sample's own end, not an edge. Choosing on `X` rather than on `t = X − c` keeps the choice
/// the same for every pixel of the line even where two crossings a rounding apart (the two
/// edges at a vertex on the line) round to one `t`.
///
/// Always inlined: with a second caller (the piece cap's gathering) the compiler stopped
/// inlining it into `LineEstimator::segments`, 4 % more instructions on the per-pixel engine
/// (callgrind, the starburst at 256²).
#[inline(always)]
pub fn intersect(tri: &ScreenTriangle, index: u32, s: &LineSample) -> Option<Segment> {
    let (cx, cy) = (s.center.x, s.center.y);
    let (line, along) = match s.axis {
        Axis::Horizontal => (cy, cx),
        Axis::Vertical => (cx, cy),
    };
    let (mut x_lo, mut x_hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut e_lo, mut e_hi) = (None, None);
    for (k, e) in tri.edges.iter().enumerate() {
        match line_crossing(e, s.axis, line) {
            LineCrossing::Enter(x) => {
                if x > x_lo {
                    x_lo = x;
                    e_lo = Some(k as u8);
                }
            }
            LineCrossing::Leave(x) => {
                if x < x_hi {
                    x_hi = x;
                    e_hi = Some(k as u8);
                }
            }
            LineCrossing::Inside => {}
            // Parallel to the sample: all outside, or on a boundary this triangle does not own.
            LineCrossing::Outside => return None,
        }
    }
    let (mut lo, mut hi) = (-s.radius, s.radius);
    let t_lo = x_lo - along;
    if t_lo > lo {
        lo = t_lo;
    } else {
        e_lo = None;
    }
    let t_hi = x_hi - along;
    if t_hi < hi {
        hi = t_hi;
    } else {
        e_hi = None;
    }
    if lo >= hi {
        return None;
    }
    let (dt_x, dt_y) = match s.axis {
        Axis::Horizontal => (1.0, 0.0),
        Axis::Vertical => (0.0, 1.0),
    };
    Some(Segment {
        t0: lo,
        t1: hi,
        depth_c: tri.depth_at(cx, cy),
        depth_slope: tri.depth_dx * dt_x + tri.depth_dy * dt_y,
        tri: index,
        source: tri.source,
        edge0: e_lo,
        edge1: e_hi,
    })
}
