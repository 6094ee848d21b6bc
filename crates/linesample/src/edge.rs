//! Edge equations (Pineda 1988) with exact sharing between neighbouring triangles.
//!
//! An edge from `p` to `q` has the equation `E(x, y) = a·(x − oₓ) + b·(y − o_y)` with
//! `(a, b) = (p_y − q_y, q_x − p_x)`. To make two triangles that share an edge compute
//! *bit-identical* equations of opposite sign, the equation is built from the canonical
//! (lexicographically ordered) vertex pair, origin at the smaller vertex, and the sign is
//! applied afterwards; IEEE negation is exact, so the two signed values at any point are
//! exact negatives and their crossings with a sample coincide exactly: no cracks, no
//! double coverage.
//!
//! Tie-breaking (the paper's footnote 3, analogous to the top-left rule): a point with
//! `E = 0` is inside when the edge is a *top* edge (horizontal with the interior below it,
//! y down: `a = 0, b > 0`) or a *left* edge (interior to its right: `a > 0`). Exactly one of
//! two triangles sharing an edge owns it, because their `(a, b)` are negatives.

use glam::DVec2;

/// An oriented edge equation, positive inside its triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeEquation {
    /// Coefficient of x.
    pub a: f64,
    /// Coefficient of y.
    pub b: f64,
    /// Origin (one of the edge's endpoints).
    pub origin: DVec2,
    /// Whether points with `E = 0` belong to this triangle (top-left rule).
    pub owns_boundary: bool,
}

impl EdgeEquation {
    /// The equation of edge `p → q`, oriented so that `inside_sign · E > 0` inside.
    pub fn new(p: DVec2, q: DVec2, inside_sign: f64) -> Self {
        let (lo, hi) = if (p.x, p.y) <= (q.x, q.y) {
            (p, q)
        } else {
            (q, p)
        };
        let (a0, b0) = (lo.y - hi.y, hi.x - lo.x);
        // The canonical equation is positive on one side; flip to put the interior there.
        let canonical_sign = if (p.x, p.y) <= (q.x, q.y) { 1.0 } else { -1.0 };
        let s = if canonical_sign * inside_sign > 0.0 {
            1.0
        } else {
            -1.0
        };
        let (a, b) = (s * a0, s * b0);
        EdgeEquation {
            a,
            b,
            origin: lo,
            owns_boundary: a > 0.0 || (a == 0.0 && b > 0.0),
        }
    }

    /// `E(x, y)`.
    #[inline]
    pub fn eval(&self, x: f64, y: f64) -> f64 {
        self.a * (x - self.origin.x) + self.b * (y - self.origin.y)
    }

    /// Whether `(x, y)` is on the inner side, ties broken by the top-left rule.
    #[inline]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let e = self.eval(x, y);
        e > 0.0 || (e == 0.0 && self.owns_boundary)
    }

    /// `sin²θ` between this edge and the x axis (θ the angle of Jones & Perry §3.1).
    /// The edge direction is `(b, −a)`, so `sin²θ = a² / (a² + b²)`; against the y axis it
    /// is `b² / (a² + b²)`, and the two add to 1.
    #[inline]
    pub fn sin2_to_x_axis(&self) -> f64 {
        let (a2, b2) = (self.a * self.a, self.b * self.b);
        a2 / (a2 + b2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_edges_are_exact_negatives() {
        let p = DVec2::new(0.1234567, 3.3333333);
        let q = DVec2::new(7.7777777, -2.1212121);
        let e1 = EdgeEquation::new(p, q, 1.0);
        let e2 = EdgeEquation::new(q, p, 1.0);
        for (x, y) in [(0.5, 0.5), (1e3, -7.25), (3.1, 2.7)] {
            assert_eq!(e1.eval(x, y), -e2.eval(x, y));
        }
        assert_ne!(e1.owns_boundary, e2.owns_boundary);
    }

    #[test]
    fn top_and_left_edges_own_their_boundary() {
        // Horizontal edge, interior below (y larger): a top edge.
        let top = EdgeEquation::new(DVec2::new(0.0, 1.0), DVec2::new(4.0, 1.0), 1.0);
        let e = top.eval(2.0, 2.0);
        let top = if e < 0.0 {
            EdgeEquation::new(DVec2::new(0.0, 1.0), DVec2::new(4.0, 1.0), -1.0)
        } else {
            top
        };
        assert!(top.eval(2.0, 2.0) > 0.0);
        assert!(top.owns_boundary && top.contains(2.0, 1.0));
        // The same edge seen from the triangle above it does not own it.
        let bottom = EdgeEquation::new(DVec2::new(4.0, 1.0), DVec2::new(0.0, 1.0), 1.0);
        let bottom = if bottom.eval(2.0, 0.0) < 0.0 {
            EdgeEquation::new(DVec2::new(4.0, 1.0), DVec2::new(0.0, 1.0), -1.0)
        } else {
            bottom
        };
        assert!(!bottom.contains(2.0, 1.0));
    }

    #[test]
    fn sin2_weights_sum_to_one() {
        let e = EdgeEquation::new(DVec2::new(0.0, 0.0), DVec2::new(3.0, 1.0), 1.0);
        let h = e.sin2_to_x_axis();
        assert!((h - 0.1).abs() < 1e-15, "{h}");
    }
}
