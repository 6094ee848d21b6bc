//! Convex polygons for exact visibility: half-plane splitting and convex subtraction.
//!
//! Polygons are vertex lists in pixel-local coordinates (origin at the pixel centre),
//! oriented with positive signed area `½ Σ vₖ × vₖ₊₁` (the integrators' Green's-theorem
//! formulas assume that orientation). Every operation keeps polygons convex.
//!
//! **Tolerance.** A vertex within [`dist_eps`] of a cutting line counts as *on* it and goes
//! to both sides, so a cut that only grazes a polygon (two triangles sharing an edge, a
//! vertex on another's edge) creates no slivers. Dropping a sliver of width `ε` changes a
//! pixel by at most `ε · perimeter · max|f|`, below 1e-11 for every filter here.

use glam::DVec2;

/// Distance below which a vertex is on a cutting line: `1e-12·max(R, 1)` for footprint
/// radius `R` (coordinates are at most `R√2` in size, so this is ~4 orders above rounding).
pub fn dist_eps(radius: f64) -> f64 {
    1e-12 * radius.max(1.0)
}

/// Pieces with area below `1e-15·R²` are dropped (their weight is below 1e-15).
pub fn area_eps(radius: f64) -> f64 {
    1e-15 * radius * radius
}

/// Signed area, positive for the orientation used throughout.
pub fn signed_area(p: &[DVec2]) -> f64 {
    let n = p.len();
    (0..n).map(|k| p[k].perp_dot(p[(k + 1) % n])).sum::<f64>() * 0.5
}

/// The half-plane `n·v + c ≥ 0`, `n` a unit vector so that `eval` is a signed distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    n: DVec2,
    c: f64,
}

impl HalfPlane {
    /// `a·x + b·y + c ≥ 0`; `None` when `(a, b) = 0` (no line) or not finite.
    pub fn new(a: f64, b: f64, c: f64) -> Option<Self> {
        let len = a.hypot(b);
        (len > 0.0 && len.is_finite() && c.is_finite()).then(|| HalfPlane {
            n: DVec2::new(a, b) / len,
            c: c / len,
        })
    }

    /// The side of the directed line `p → q` that is interior for positively oriented
    /// polygons (`(q − p) × (v − p) ≥ 0`); `None` for `p = q`.
    pub fn left_of(p: DVec2, q: DVec2) -> Option<Self> {
        let d = q - p;
        // (q − p) × (v − p) = d.x (v.y − p.y) − d.y (v.x − p.x).
        HalfPlane::new(-d.y, d.x, d.y * p.x - d.x * p.y)
    }

    /// Signed distance of `v` from the line, positive inside.
    #[inline]
    pub fn eval(&self, v: DVec2) -> f64 {
        self.n.dot(v) + self.c
    }
}

/// Vertex classification against a line.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    In,
    On,
    Out,
}

/// Splits convex `poly` by `h` into the part inside (`inside`) and outside (`outside`),
/// each cleared first and left empty when that part has no area (Sutherland–Hodgman with
/// the on-line tolerance `eps`).
pub fn split(
    poly: &[DVec2],
    h: &HalfPlane,
    eps: f64,
    inside: &mut Vec<DVec2>,
    outside: &mut Vec<DVec2>,
) {
    split_opt(poly, h, eps, inside, Some(outside));
}

/// [`split`], the outside part optional.
fn split_opt(
    poly: &[DVec2],
    h: &HalfPlane,
    eps: f64,
    inside: &mut Vec<DVec2>,
    mut outside: Option<&mut Vec<DVec2>>,
) {
    inside.clear();
    if let Some(o) = outside.as_deref_mut() {
        o.clear();
    }
    let side = |s: f64| {
        if s > eps {
            Side::In
        } else if s < -eps {
            Side::Out
        } else {
            Side::On
        }
    };
    let (mut any_in, mut any_out) = (false, false);
    for v in poly {
        match side(h.eval(*v)) {
            Side::In => any_in = true,
            Side::Out => any_out = true,
            Side::On => {}
        }
    }
    if !any_in {
        if let Some(o) = outside {
            o.extend_from_slice(poly);
        }
        return;
    }
    if !any_out {
        inside.extend_from_slice(poly);
        return;
    }
    let n = poly.len();
    for k in 0..n {
        let (a, b) = (poly[k], poly[(k + 1) % n]);
        let (sa, sb) = (h.eval(a), h.eval(b));
        let (ca, cb) = (side(sa), side(sb));
        if ca != Side::Out {
            inside.push(a);
        }
        if ca != Side::In {
            if let Some(o) = outside.as_deref_mut() {
                o.push(a);
            }
        }
        if (ca == Side::In && cb == Side::Out) || (ca == Side::Out && cb == Side::In) {
            let q = a + (b - a) * (sa / (sa - sb));
            inside.push(q);
            if let Some(o) = outside.as_deref_mut() {
                o.push(q);
            }
        }
    }
}

/// Clips convex `poly` to `h` in place (`tmp` is scratch).
pub fn clip(poly: &mut Vec<DVec2>, h: &HalfPlane, eps: f64, tmp: &mut Vec<DVec2>) {
    split_opt(poly, h, eps, tmp, None);
    std::mem::swap(poly, tmp);
}

/// Clips convex `poly` to the square `[−r, r]²` in place.
pub fn clip_to_square(poly: &mut Vec<DVec2>, r: f64, eps: f64, tmp: &mut Vec<DVec2>) {
    for (a, b) in [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)] {
        if poly.is_empty() {
            return;
        }
        // −x + r ≥ 0, x + r ≥ 0, −y + r ≥ 0, y + r ≥ 0.
        let h = HalfPlane::new(a, b, r).expect("axis lines are valid");
        clip(poly, &h, eps, tmp);
    }
}

/// A list of convex polygons stored flat.
#[derive(Clone, Debug, Default)]
pub struct PolySet {
    pts: Vec<DVec2>,
    ends: Vec<usize>,
}

impl PolySet {
    /// Removes every polygon.
    pub fn clear(&mut self) {
        self.pts.clear();
        self.ends.clear();
    }
    /// Number of polygons.
    pub fn len(&self) -> usize {
        self.ends.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }
    /// Appends a polygon.
    pub fn push(&mut self, p: &[DVec2]) {
        self.pts.extend_from_slice(p);
        self.ends.push(self.pts.len());
    }
    /// Keeps the first `n` polygons.
    pub fn truncate(&mut self, n: usize) {
        if n < self.ends.len() {
            self.ends.truncate(n);
            self.pts.truncate(self.ends.last().copied().unwrap_or(0));
        }
    }
    /// Polygon `k`.
    pub fn get(&self, k: usize) -> &[DVec2] {
        let start = if k == 0 { 0 } else { self.ends[k - 1] };
        &self.pts[start..self.ends[k]]
    }
    /// All polygons in order.
    pub fn iter(&self) -> impl Iterator<Item = &[DVec2]> + '_ {
        (0..self.len()).map(move |k| self.get(k))
    }
}

/// Buffers for [`subtract`].
#[derive(Debug, Default)]
pub struct SubtractScratch {
    rem: Vec<DVec2>,
    ins: Vec<DVec2>,
    outs: Vec<DVec2>,
}

/// Appends to `out` the pieces of convex `p` outside convex `c` (both positively
/// oriented): `p` is cut successively by the lines of `c`'s edges, the part outside each
/// line is one piece (at most `|c|` pieces), and what remains inside every line lies in
/// `c` and is dropped. If the remainder becomes empty, `p` and `c` are disjoint and `p`
/// is appended whole instead of in fragments.
pub fn subtract(
    p: &[DVec2],
    c: &[DVec2],
    eps: f64,
    min_area: f64,
    out: &mut PolySet,
    s: &mut SubtractScratch,
) {
    let mark = out.len();
    s.rem.clear();
    s.rem.extend_from_slice(p);
    let n = c.len();
    for k in 0..n {
        let Some(h) = HalfPlane::left_of(c[k], c[(k + 1) % n]) else {
            continue;
        };
        split(&s.rem, &h, eps, &mut s.ins, &mut s.outs);
        if s.ins.is_empty() {
            out.truncate(mark);
            out.push(p);
            return;
        }
        if !s.outs.is_empty() && signed_area(&s.outs) > min_area {
            out.push(&s.outs);
        }
        std::mem::swap(&mut s.rem, &mut s.ins);
    }
}

/// Axis-aligned bounds `[x_min, y_min, x_max, y_max]` of a point list.
pub fn bounds(p: &[DVec2]) -> [f64; 4] {
    p.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, v| [b[0].min(v.x), b[1].min(v.y), b[2].max(v.x), b[3].max(v.y)],
    )
}

/// Whether two bounds overlap (touching counts).
pub fn bounds_overlap(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Vec<DVec2> {
        vec![
            DVec2::new(x0, y0),
            DVec2::new(x0 + s, y0),
            DVec2::new(x0 + s, y0 + s),
            DVec2::new(x0, y0 + s),
        ]
    }

    #[test]
    fn split_conserves_area() {
        let p = square(0.0, 0.0, 2.0);
        let h = HalfPlane::new(1.0, 0.3, -1.1).unwrap();
        let (mut a, mut b) = (vec![], vec![]);
        split(&p, &h, 1e-12, &mut a, &mut b);
        let total = signed_area(&a) + signed_area(&b);
        assert!((total - 4.0).abs() < 1e-14, "{total}");
        assert!(signed_area(&a) > 0.0 && signed_area(&b) > 0.0);
        assert!(a.iter().all(|v| h.eval(*v) >= -1e-12));
        assert!(b.iter().all(|v| h.eval(*v) <= 1e-12));
    }

    #[test]
    fn subtraction_conserves_area_and_keeps_disjoint_whole() {
        let p = square(0.0, 0.0, 2.0);
        let c = square(1.0, 0.5, 2.0);
        let (mut out, mut s) = (PolySet::default(), SubtractScratch::default());
        subtract(&p, &c, 1e-12, 0.0, &mut out, &mut s);
        let area: f64 = out.iter().map(signed_area).sum();
        // p ∩ c = [1, 2] × [0.5, 2], area 1.5.
        assert!((area - 2.5).abs() < 1e-14, "{area}");
        out.clear();
        // Sharing only an edge: p comes back whole, as one piece.
        subtract(&p, &square(2.0, 0.0, 1.0), 1e-12, 0.0, &mut out, &mut s);
        assert_eq!(out.len(), 1);
        assert_eq!(out.get(0), &p[..]);
        out.clear();
        // Contained: nothing left.
        subtract(&square(0.5, 0.5, 0.5), &p, 1e-12, 0.0, &mut out, &mut s);
        assert!(out.is_empty());
    }

    #[test]
    fn square_clip_of_a_big_triangle_is_the_square() {
        let mut t = vec![
            DVec2::new(-10.0, -10.0),
            DVec2::new(10.0, -10.0),
            DVec2::new(0.0, 10.0),
        ];
        let mut tmp = vec![];
        clip_to_square(&mut t, 1.0, 1e-12, &mut tmp);
        assert!((signed_area(&t) - 4.0).abs() < 1e-14);
    }
}
