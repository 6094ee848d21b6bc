//! Vertex normals for smooth shading: the file's own (glTF `NORMAL`, OBJ `vn`), or computed
//! from the faces with a crease angle.
//!
//! A computed normal at a corner of triangle `t` is the sum of the face normals of the
//! triangles that share the corner's *position* (welded by exact coordinates, since files
//! often repeat a vertex per face) and whose face normal is within the crease angle of
//! `t`'s, each weighted by its angle at that corner (Thürmer and Wüthrich, "Computing vertex
//! normals from polygonal facets", 1998: the weighting makes the normal independent of how a
//! surface is triangulated), normalized. So a curved mesh gets smooth normals, while a
//! box's faces (90° apart, more than the crease) keep their face normal at every corner:
//! a flat face's corners all get its own normal, whatever its triangulation, so its shading
//! is constant and seamless.
//!
//! Face normals follow the winding (counter-clockwise seen from the front, right-handed:
//! `(v1 − v0) × (v2 − v0)`). Neighbours wound the other way round point away and are outside
//! the crease, so they do not smooth into each other.

use glam::DVec3;
use linesample::scene::Triangle;
use std::collections::HashMap;

/// The crease angle used when a file gives no normals, in degrees: faces meeting at a
/// sharper angle keep a hard edge. 30° keeps a box's and a prism's edges hard and smooths a
/// sphere tessellated with 12 or more segments around (30° apart or less).
pub const DEFAULT_CREASE_DEG: f64 = 30.0;

/// The unit normal of a triangle from its winding (zero for a degenerate one).
pub fn face_normal(v: &[DVec3; 3]) -> DVec3 {
    (v[1] - v[0]).cross(v[2] - v[0]).normalize_or_zero()
}

/// The interior angle of triangle `v` at corner `c`, in radians.
fn corner_angle(v: &[DVec3; 3], c: usize) -> f64 {
    let (a, b) = (v[(c + 1) % 3] - v[c], v[(c + 2) % 3] - v[c]);
    a.angle_between(b)
}

/// A position as a hash key: its exact bits, with −0 read as +0.
fn key(p: DVec3) -> [u64; 3] {
    [p.x, p.y, p.z].map(|x| (x + 0.0).to_bits())
}

/// Unit vertex normals for every triangle: `given[i]` where it is `Some` (entries past the
/// end of `given` count as `None`), else computed with the crease angle `crease_deg` (see the
/// module doc). A corner whose neighbours' normals cancel gets its face normal.
pub fn vertex_normals(
    triangles: &[Triangle],
    given: &[Option<[DVec3; 3]>],
    crease_deg: f64,
) -> Vec<[DVec3; 3]> {
    let faces: Vec<DVec3> = triangles.iter().map(|t| face_normal(&t.v)).collect();
    let needed = |i: usize| given.get(i).copied().flatten().is_none();
    // Triangle corners at each position, in triangle order (so the sums are deterministic).
    let mut corners: HashMap<[u64; 3], Vec<(usize, usize)>> = HashMap::new();
    if (0..triangles.len()).any(needed) {
        for (i, t) in triangles.iter().enumerate() {
            for (c, &p) in t.v.iter().enumerate() {
                corners.entry(key(p)).or_default().push((i, c));
            }
        }
    }
    let min_cos = crease_deg.to_radians().cos();
    triangles
        .iter()
        .enumerate()
        .map(|(i, t)| {
            if let Some(n) = given.get(i).copied().flatten() {
                return n;
            }
            let f = faces[i];
            [0, 1, 2].map(|c| {
                let sum: DVec3 = corners[&key(t.v[c])]
                    .iter()
                    .filter(|&&(j, _)| faces[j].dot(f) >= min_cos)
                    .map(|&(j, cj)| faces[j] * corner_angle(&triangles[j].v, cj))
                    .sum();
                sum.try_normalize().unwrap_or(f)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(v: [[f64; 3]; 3]) -> Triangle {
        Triangle {
            v_end: None,
            v: v.map(DVec3::from_array),
            colors: [DVec3::ONE; 3],
            tex: None,
        }
    }

    #[test]
    fn given_normals_are_kept_and_flat_faces_keep_their_own() {
        // A unit square in z = 0 split in two, and a wall folded up 90° along x = 1.
        let ts = [
            tri([[0., 0., 0.], [1., 0., 0.], [1., 1., 0.]]),
            tri([[0., 0., 0.], [1., 1., 0.], [0., 1., 0.]]),
            tri([[1., 0., 0.], [1., 0., 1.], [1., 1., 0.]]),
        ];
        let given = [None, None, Some([DVec3::X, DVec3::Y, DVec3::Z])];
        let n = vertex_normals(&ts, &given, DEFAULT_CREASE_DEG);
        assert_eq!(n[0], [DVec3::Z; 3]);
        assert_eq!(n[1], [DVec3::Z; 3]);
        assert_eq!(n[2], [DVec3::X, DVec3::Y, DVec3::Z]);
        // Without the given normals, the wall keeps its own face normal too (90° > 30°).
        let n = vertex_normals(&ts, &[], DEFAULT_CREASE_DEG);
        assert_eq!(n[2], [face_normal(&ts[2].v); 3]);
        // With a crease above 90°, the shared corners bend towards each other.
        let n = vertex_normals(&ts, &[], 100.0);
        assert!(n[0][1].x < 0.0 && n[0][1].z > 0.0, "{}", n[0][1]);
    }

    /// Angle weighting: a corner's normal does not depend on how the faces around it are
    /// split. A pyramid apex seen by four faces, one of them split in two, gets the same
    /// normal as with four faces (tolerance: rounding of the sums).
    #[test]
    fn computed_normals_do_not_depend_on_the_triangulation_around_a_corner() {
        let apex = [0.0, 0.0, 0.3];
        let base = [[1., 0., 0.], [0., 1., 0.], [-1., 0., 0.], [0., -1., 0.]];
        let mut four = vec![];
        for k in 0..4 {
            four.push(tri([base[k], base[(k + 1) % 4], apex]));
        }
        let mut five = four[1..].to_vec();
        // The first face split at its base edge's midpoint.
        five.push(tri([base[0], [0.5, 0.5, 0.0], apex]));
        five.push(tri([[0.5, 0.5, 0.0], base[1], apex]));
        let a = vertex_normals(&four, &[], 60.0)[0][2];
        let b = vertex_normals(&five, &[], 60.0)[0][2];
        assert!((a - DVec3::Z).length() < 1e-12, "{a}");
        assert!((a - b).length() < 1e-12, "{a} against {b}");
    }
}
