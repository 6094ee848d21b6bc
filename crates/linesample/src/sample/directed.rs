//! Line samples at any angle (Jones & Perry §5, "more samples per pixel" and "stochastic
//! orientations"), and the geometry every line sample answers to.
//!
//! A directed sample is the segment `c + t·u`, `t ∈ [−R, R]`, through the pixel centre `c`
//! along a unit direction `u = (cos φ, sin φ)` (image coordinates: x right, y down, so `φ`
//! turns from +x towards +y). Each edge equation `E(p) = a·(x − oₓ) + b·(y − o_y)` is linear
//! along it, `E(t) = E(c) + t·(a·uₓ + b·u_y)`, so the part inside a triangle is found, as
//! for the axis samples of [`super::line`], from the values at the centre and the slopes:
//! an edge with slope `s > 0` is entered at `t = −E(c)/s`, one with `s < 0` left there, and a
//! parallel one (`s = 0`) keeps the whole line inside or outside (the top-left rule of
//! [`crate::edge`] on the edge itself). Unlike the axis samples, no crossing is shared with
//! the scanline engine: directed samples run on the per-pixel engine only.
//!
//! [`SampleLine`] is what the line estimator's filtering reads of a sample (centre,
//! direction, half-length, a colour plane's slope along it, `sin²θ` of an edge against it);
//! [`LineSample`] answers it with exactly the arithmetic the axis estimator always used, so
//! images of the axis samples do not change bit for bit.

use super::line::{Axis, LineSample, Segment};
use crate::edge::EdgeEquation;
use crate::setup::{ColorPlane, ScreenTriangle};
use glam::{DVec2, DVec3};

/// What the line estimator's filtering reads of a line sample.
pub trait SampleLine {
    /// The centre (a pixel centre).
    fn center(&self) -> DVec2;
    /// The unit direction, `t` increasing along it.
    fn unit(&self) -> DVec2;
    /// Half-length.
    fn radius(&self) -> f64;
    /// The derivative of a colour plane along the sample.
    fn color_slope(&self, plane: &ColorPlane) -> DVec3;
    /// `sin²θ` between the sample and the edge of equation `e`.
    fn edge_sin2(&self, e: &EdgeEquation) -> f64;
    /// `sin²θ` between the sample and the created edge where the planes of `a` and `b` meet
    /// (0 when they are parallel).
    fn created_sin2(&self, a: &ScreenTriangle, b: &ScreenTriangle) -> f64;
}

impl SampleLine for LineSample {
    #[inline]
    fn center(&self) -> DVec2 {
        self.center
    }
    #[inline]
    fn unit(&self) -> DVec2 {
        self.axis.unit()
    }
    #[inline]
    fn radius(&self) -> f64 {
        self.radius
    }
    #[inline]
    fn color_slope(&self, plane: &ColorPlane) -> DVec3 {
        match self.axis {
            Axis::Horizontal => plane.dx,
            Axis::Vertical => plane.dy,
        }
    }
    #[inline]
    fn edge_sin2(&self, e: &EdgeEquation) -> f64 {
        self.axis.sin2_from_x(e.sin2_to_x_axis())
    }
    #[inline]
    fn created_sin2(&self, a: &ScreenTriangle, b: &ScreenTriangle) -> f64 {
        self.axis.sin2_from_x(a.created_edge_sin2_to_x_axis(b))
    }
}

/// A line sample through `center` along the unit vector `unit`, spanning `[−radius, radius]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectedSample {
    /// Centre (a pixel centre).
    pub center: DVec2,
    /// Unit direction.
    pub unit: DVec2,
    /// Half-length.
    pub radius: f64,
}

impl DirectedSample {
    /// The sample through `center` at angle `phi` (radians from +x towards +y).
    pub fn at_angle(center: DVec2, phi: f64, radius: f64) -> Self {
        let (sin, cos) = phi.sin_cos();
        DirectedSample {
            center,
            unit: DVec2::new(cos, sin),
            radius,
        }
    }

    /// Whether the sample's bounding box meets the bounds `[x0, y0, x1, y1]` (a cheap test
    /// before [`intersect_directed`]).
    #[inline]
    pub fn may_hit(&self, b: &[f64; 4]) -> bool {
        let reach = self.unit.abs() * self.radius;
        let (lo, hi) = (self.center - reach, self.center + reach);
        hi.x >= b[0] && lo.x <= b[2] && hi.y >= b[1] && lo.y <= b[3]
    }
}

impl SampleLine for DirectedSample {
    #[inline]
    fn center(&self) -> DVec2 {
        self.center
    }
    #[inline]
    fn unit(&self) -> DVec2 {
        self.unit
    }
    #[inline]
    fn radius(&self) -> f64 {
        self.radius
    }
    #[inline]
    fn color_slope(&self, plane: &ColorPlane) -> DVec3 {
        plane.dx * self.unit.x + plane.dy * self.unit.y
    }
    /// The edge runs along `(−b, a)`, perpendicular to its normal `(a, b)`, so the sine of its
    /// angle to `u` is the cosine between `u` and the normal: `(a·uₓ + b·u_y)² / (a² + b²)`.
    #[inline]
    fn edge_sin2(&self, e: &EdgeEquation) -> f64 {
        let along = e.a * self.unit.x + e.b * self.unit.y;
        along * along / (e.a * e.a + e.b * e.b)
    }
    /// The created edge runs along the xy part `d` of the cross product of the planes'
    /// normals ([`ScreenTriangle::normal`]): `sin²θ = (u × d)² / |d|²`.
    #[inline]
    fn created_sin2(&self, a: &ScreenTriangle, b: &ScreenTriangle) -> f64 {
        let d = a.normal().cross(b.normal());
        let len2 = d.x * d.x + d.y * d.y;
        if len2 == 0.0 {
            return 0.0;
        }
        let cross = self.unit.x * d.y - self.unit.y * d.x;
        cross * cross / len2
    }
}

/// Intersects a directed sample with a triangle (see the module docs); `None` when the
/// intersection is empty or a single point. As for the axis samples, the segment starts at
/// the last entering crossing and ends at the first leaving one (ties to the lower edge
/// index), and a crossing at or beyond `±R` is the sample's own end, not an edge.
#[inline]
pub fn intersect_directed(tri: &ScreenTriangle, index: u32, s: &DirectedSample) -> Option<Segment> {
    let c = s.center;
    let (mut lo, mut hi) = (-s.radius, s.radius);
    let (mut e_lo, mut e_hi) = (None, None);
    for (k, e) in tri.edges.iter().enumerate() {
        let value = e.eval(c.x, c.y);
        let slope = e.a * s.unit.x + e.b * s.unit.y;
        if slope > 0.0 {
            let t = -value / slope;
            if t > lo {
                (lo, e_lo) = (t, Some(k as u8));
            }
        } else if slope < 0.0 {
            let t = -value / slope;
            if t < hi {
                (hi, e_hi) = (t, Some(k as u8));
            }
        } else if value < 0.0 || (value == 0.0 && !e.owns_boundary) {
            return None;
        }
    }
    if lo >= hi {
        return None;
    }
    Some(Segment {
        t0: lo,
        t1: hi,
        depth_c: tri.depth_at(c.x, c.y),
        depth_slope: tri.depth_dx * s.unit.x + tri.depth_dy * s.unit.y,
        tri: index,
        source: tri.source,
        edge0: e_lo,
        edge1: e_hi,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::line::intersect;

    fn triangle() -> ScreenTriangle {
        let v = [
            DVec3::new(1.2, 0.7, 0.3),
            DVec3::new(4.9, 1.6, 0.5),
            DVec3::new(2.1, 4.4, 0.9),
        ];
        let c = [DVec3::X, DVec3::Y, DVec3::Z];
        ScreenTriangle::new(0, v, c).unwrap()
    }

    #[test]
    fn an_axis_direction_cuts_the_segment_the_axis_sample_cuts() {
        // Same interval, edges and depth as the axis intersection, to rounding (the axis
        // sample computes its crossings from the whole line, this one from the centre).
        let tri = triangle();
        for (axis, phi) in [
            (Axis::Horizontal, 0.0),
            (Axis::Vertical, std::f64::consts::FRAC_PI_2),
        ] {
            for k in 0..40 {
                let c = DVec2::new(0.5 + 0.13 * k as f64, 0.4 + 0.11 * k as f64);
                let a = intersect(
                    &tri,
                    0,
                    &LineSample {
                        center: c,
                        axis,
                        radius: 1.5,
                    },
                );
                let d = intersect_directed(&tri, 0, &DirectedSample::at_angle(c, phi, 1.5));
                match (a, d) {
                    (None, None) => {}
                    (Some(a), Some(d)) => {
                        assert!((a.t0 - d.t0).abs() < 1e-12 && (a.t1 - d.t1).abs() < 1e-12);
                        assert_eq!((a.edge0, a.edge1), (d.edge0, d.edge1));
                        assert!((a.depth_slope - d.depth_slope).abs() < 1e-12);
                    }
                    // A segment a rounding long may exist on one side only.
                    (Some(s), None) | (None, Some(s)) => assert!(s.t1 - s.t0 < 1e-12),
                }
            }
        }
    }

    #[test]
    fn segment_ends_lie_on_the_edges_and_the_inside_is_inside() {
        let tri = triangle();
        for k in 0..64 {
            let phi = k as f64 * 0.37;
            let s = DirectedSample::at_angle(DVec2::new(2.6, 2.1), phi, 2.0);
            let seg = intersect_directed(&tri, 0, &s).expect("the centre is inside");
            let at = |t: f64| s.center + s.unit * t;
            for (t, e) in [(seg.t0, seg.edge0), (seg.t1, seg.edge1)] {
                match e {
                    Some(e) => assert!(tri.edges[e as usize].eval(at(t).x, at(t).y).abs() < 1e-12),
                    None => assert_eq!(t.abs(), s.radius),
                }
            }
            let mid = at(0.5 * (seg.t0 + seg.t1));
            assert!(tri.contains(mid.x, mid.y));
        }
    }

    #[test]
    fn sin2_of_a_direction_matches_the_angle_between_the_lines() {
        // An edge along angle α met by a sample at angle φ: sin²(α − φ).
        for (alpha, phi) in [(0.3f64, 1.1f64), (1.0, 1.0), (2.0, 0.25), (0.7, 2.27)] {
            let dir = DVec2::new(alpha.cos(), alpha.sin());
            let e = EdgeEquation::new(DVec2::ZERO, dir * 3.0, 1.0);
            let s = DirectedSample::at_angle(DVec2::ZERO, phi, 1.0);
            assert!((s.edge_sin2(&e) - (alpha - phi).sin().powi(2)).abs() < 1e-14);
        }
    }

    #[test]
    fn axis_samples_answer_with_the_axis_arithmetic() {
        let tri = triangle();
        let e = &tri.edges[1];
        for axis in [Axis::Horizontal, Axis::Vertical] {
            let s = LineSample {
                center: DVec2::ONE,
                axis,
                radius: 1.0,
            };
            let d = DirectedSample {
                center: DVec2::ONE,
                unit: axis.unit(),
                radius: 1.0,
            };
            assert_eq!(s.edge_sin2(e), axis.sin2_from_x(e.sin2_to_x_axis()));
            assert!((s.edge_sin2(e) - d.edge_sin2(e)).abs() < 1e-15);
            assert_eq!(s.color_slope(&tri.color), d.color_slope(&tri.color));
        }
    }
}
