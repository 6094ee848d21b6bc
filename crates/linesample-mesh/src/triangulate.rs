//! Polygon triangulation by ear clipping, for OBJ faces with more than three vertices.
//!
//! `tobj`'s own triangulation is a fan from the first vertex, which is only right for convex
//! polygons: a fan over a concave polygon covers area outside it and leaves part of it
//! uncovered. We therefore load faces untriangulated and clip ears here.
//!
//! Method: project the polygon onto its best-fit plane, the plane whose normal is Newell's
//! normal (`n = Σ (yᵢ − yᵢ₊₁)(zᵢ + zᵢ₊₁), …`, which is exact for planar polygons and a
//! least-squares-like average for slightly warped ones; Newell, as given in Sutherland,
//! Sproull & Schumacker 1974), with the polygon counter-clockwise in the plane's 2D
//! coordinates. Then repeatedly cut off an *ear*: a convex vertex whose triangle with its two
//! neighbours contains no other polygon vertex (Meisters 1975: every simple polygon with
//! more than three vertices has two ears). Cost O(n²) for n vertices; faces are capped at
//! [`MAX_FACE_VERTICES`]. For a polygon that is not simple (self-intersecting, or degenerate
//! after projection) an ear may not exist; then the convex vertex with the largest triangle
//! is cut anyway, so the loop always ends with n − 2 triangles.

use glam::{DVec2, DVec3};

/// Largest polygon accepted (O(n²) clipping: 4096² ≈ 1.7·10⁷ steps at most).
pub const MAX_FACE_VERTICES: usize = 4096;

/// Newell's normal of a polygon (not normalized; zero for a degenerate polygon).
pub fn newell_normal(pts: &[DVec3]) -> DVec3 {
    let mut n = DVec3::ZERO;
    for (i, a) in pts.iter().enumerate() {
        let b = pts[(i + 1) % pts.len()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    n
}

/// Triangulates the polygon `pts` (in order), returning index triples into `pts` that keep
/// the polygon's winding. Fewer than three points give nothing.
pub fn triangulate(pts: &[DVec3]) -> Vec<[usize; 3]> {
    let n = pts.len();
    if n < 3 {
        return Vec::new();
    }
    if n == 3 {
        return vec![[0, 1, 2]];
    }
    let normal = newell_normal(pts);
    let Some(w) = normal.try_normalize() else {
        // No plane at all (all points collinear): a fan, whose triangles are all degenerate
        // and will be skipped by the caller.
        return (1..n - 1).map(|k| [0, k, k + 1]).collect();
    };
    // An orthonormal basis (u, v) of the plane with u × v = w: the polygon, which winds
    // counter-clockwise about its Newell normal, is counter-clockwise in (u, v).
    let u = w.any_orthonormal_vector();
    let v = w.cross(u);
    let p2: Vec<DVec2> = pts.iter().map(|p| DVec2::new(p.dot(u), p.dot(v))).collect();
    clip_ears(&p2)
}

/// Twice the signed area of triangle (a, b, c): positive when counter-clockwise.
fn cross(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Whether `p` lies in the closed counter-clockwise triangle (a, b, c).
fn in_triangle(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

/// Ear clipping of a counter-clockwise 2D polygon.
fn clip_ears(p: &[DVec2]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..p.len()).collect();
    let mut out = Vec::with_capacity(p.len() - 2);
    while idx.len() > 3 {
        let m = idx.len();
        let mut best: Option<(usize, f64)> = None;
        let mut ear = None;
        for k in 0..m {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let area = cross(p[a], p[b], p[c]);
            if area <= 0.0 {
                continue; // reflex or flat: not an ear
            }
            if best.is_none_or(|(_, s)| area > s) {
                best = Some((k, area));
            }
            let blocked = idx.iter().any(|&j| {
                // Vertices equal to a corner (a polygon touching itself) do not block.
                j != a
                    && j != b
                    && j != c
                    && p[j] != p[a]
                    && p[j] != p[b]
                    && p[j] != p[c]
                    && in_triangle(p[j], p[a], p[b], p[c])
            });
            if !blocked {
                ear = Some(k);
                break;
            }
        }
        // No ear (not a simple polygon): cut the largest convex corner, or any corner.
        let k = ear.or(best.map(|(k, _)| k)).unwrap_or(0);
        out.push([idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]]);
        idx.remove(k);
    }
    out.push([idx[0], idx[1], idx[2]]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(pts: &[DVec3], tris: &[[usize; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                (pts[t[1]] - pts[t[0]])
                    .cross(pts[t[2]] - pts[t[0]])
                    .length()
                    / 2.0
            })
            .sum()
    }

    /// Shoelace area of a polygon in the xy plane.
    fn shoelace(pts: &[DVec3]) -> f64 {
        let n = pts.len();
        (0..n)
            .map(|i| pts[i].x * pts[(i + 1) % n].y - pts[(i + 1) % n].x * pts[i].y)
            .sum::<f64>()
            / 2.0
    }

    fn is_inside_polygon(q: DVec2, pts: &[DVec3]) -> bool {
        // Even-odd ray cast.
        let mut inside = false;
        let n = pts.len();
        for i in 0..n {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            if (a.y > q.y) != (b.y > q.y) {
                let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if q.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    fn check_polygon(pts: &[DVec3]) {
        for winding in [false, true] {
            let mut pts = pts.to_vec();
            if winding {
                pts.reverse();
            }
            let tris = triangulate(&pts);
            assert_eq!(tris.len(), pts.len() - 2);
            // Areas agree (so no overlap and no gap, given every centroid is inside).
            let want = shoelace(&pts).abs();
            assert!((area(&pts, &tris) - want).abs() < 1e-12 * want.max(1.0));
            for t in &tris {
                let c = (pts[t[0]] + pts[t[1]] + pts[t[2]]) / 3.0;
                assert!(
                    is_inside_polygon(c.truncate(), &pts),
                    "{t:?} leaves the polygon"
                );
                // Winding kept: each triangle turns the same way as the polygon.
                let n = (pts[t[1]] - pts[t[0]]).cross(pts[t[2]] - pts[t[0]]);
                assert!(n.z * shoelace(&pts) > 0.0, "{t:?} flipped");
            }
        }
    }

    #[test]
    fn concave_polygons_are_covered_exactly() {
        let v = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        // An arrow head whose fan from vertex 0 would leave the polygon.
        check_polygon(&[v(0.0, 0.0), v(4.0, 2.0), v(0.0, 4.0), v(1.0, 2.0)]);
        check_polygon(&[v(1.0, 2.0), v(0.0, 0.0), v(4.0, 2.0), v(0.0, 4.0)]);
        // An L shape and a comb.
        check_polygon(&[
            v(0., 0.),
            v(3., 0.),
            v(3., 1.),
            v(1., 1.),
            v(1., 3.),
            v(0., 3.),
        ]);
        let comb: Vec<DVec3> = [
            (0., 0.),
            (7., 0.),
            (7., 3.),
            (6., 3.),
            (6., 1.),
            (5., 1.),
            (5., 3.),
            (4., 3.),
            (4., 1.),
            (3., 1.),
            (3., 3.),
            (2., 3.),
            (2., 1.),
            (1., 1.),
            (1., 3.),
            (0., 3.),
        ]
        .iter()
        .map(|&(x, y)| v(x, y))
        .collect();
        check_polygon(&comb);
    }

    #[test]
    fn polygons_off_the_axis_planes_use_their_own_plane() {
        // The L shape tilted into 3D: its triangulation has the planar area.
        let l = [(0., 0.), (3., 0.), (3., 1.), (1., 1.), (1., 3.), (0., 3.)];
        // Two orthonormal vectors spanning a plane through no coordinate axis.
        let a = DVec3::new(1.0, 1.0, 0.0) / 2f64.sqrt();
        let b = DVec3::new(-1.0, 1.0, 1.0) / 3f64.sqrt();
        let pts: Vec<DVec3> = l.iter().map(|&(x, y)| a * x + b * y).collect();
        let tris = triangulate(&pts);
        assert_eq!(tris.len(), 4);
        assert!(
            (area(&pts, &tris) - 5.0).abs() < 1e-12,
            "{}",
            area(&pts, &tris)
        );
        let n = newell_normal(&pts).normalize();
        for t in &tris {
            let tn = (pts[t[1]] - pts[t[0]])
                .cross(pts[t[2]] - pts[t[0]])
                .normalize();
            assert!(tn.dot(n) > 1.0 - 1e-12);
        }
    }

    #[test]
    fn non_simple_polygons_still_terminate() {
        let v = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        // A bow tie and a collinear "polygon".
        assert_eq!(
            triangulate(&[v(0., 0.), v(2., 2.), v(2., 0.), v(0., 2.)]).len(),
            2
        );
        assert_eq!(
            triangulate(&[v(0., 0.), v(1., 0.), v(2., 0.), v(3., 0.)]).len(),
            2
        );
        assert!(triangulate(&[v(0., 0.), v(1., 0.)]).is_empty());
    }
}
