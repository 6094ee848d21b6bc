//! Exact visibility inside one filter footprint by convex-polygon subtraction
//! (Catmull 1978's visibility by clipping, in the robust form that needs no depth order).
//!
//! Every candidate triangle is clipped to the footprint's bounding square `[−R, R]²`
//! (pixel-local coordinates). The visible part of triangle `T` is
//!
//! ```text
//! V(T) = T \ ⋃_{U ≠ T} C(U, T),   C(U, T) = { x ∈ U : U is in front of T at x },
//! ```
//!
//! and since both depth planes are affine, `C(U, T)` is `U` cut by the half-plane
//! `depth_U(x) < depth_T(x)`: one convex polygon. `V(T)` is kept as a list of convex
//! pieces; subtracting a convex `C` splits each piece by `C`'s edge lines
//! ([`super::polygon::subtract`]). No global depth order is needed, cycles of mutually
//! overlapping triangles are handled, and **interpenetrating triangles are split along
//! their intersection line** (the half-plane's boundary) rather than refused.
//!
//! Ties: where two depth planes coincide exactly (`depth_T − depth_U ≡ 0`), the triangle
//! with the lower `source`, then the lower list index, is in front, as in
//! [`crate::visibility`] and [`crate::sample::nearest`]. On a crossing line itself ties
//! have zero area and do not matter.
//!
//! Cost: `O(n²)` polygon subtractions for `n` triangles touching the footprint (pairs whose
//! bounds do not overlap are skipped at once), each `O(|P|·|C|)`; the number of pieces
//! grows with the depth complexity, not with `n` when triangles do not overlap.

use super::polygon::{self, bounds, bounds_overlap, HalfPlane, PolySet, SubtractScratch};
use crate::setup::ScreenTriangle;
use glam::DVec2;

/// A candidate triangle clipped to the footprint.
#[derive(Clone, Copy, Debug)]
struct Clipped {
    /// Index into the triangle list.
    idx: u32,
    source: u32,
    /// Depth plane in pixel-local coordinates: `d0 + dx·x + dy·y`.
    d0: f64,
    dx: f64,
    dy: f64,
    /// Range of its vertices in `Scratch::clipped_pts`.
    start: usize,
    end: usize,
    bounds: [f64; 4],
}

/// Per-thread buffers for [`visible_regions`].
#[derive(Debug, Default)]
pub struct Scratch {
    clipped: Vec<Clipped>,
    clipped_pts: Vec<DVec2>,
    poly: Vec<DVec2>,
    tmp: Vec<DVec2>,
    cover: Vec<DVec2>,
    cur: PolySet,
    next: PolySet,
    sub: SubtractScratch,
}

/// Calls `f(triangle index, visible pieces)` for every triangle of `candidates` with a
/// visible part inside the square of half-width `radius` about `centre`, in candidate
/// order. Pieces are positively oriented convex polygons in coordinates relative to
/// `centre`, disjoint up to the tolerance of [`polygon`].
pub fn visible_regions(
    tris: &[ScreenTriangle],
    candidates: impl IntoIterator<Item = u32>,
    centre: DVec2,
    radius: f64,
    scratch: &mut Scratch,
    mut f: impl FnMut(u32, &PolySet),
) {
    let eps = polygon::dist_eps(radius);
    let min_area = polygon::area_eps(radius);
    clip_candidates(tris, candidates, centre, radius, eps, min_area, scratch);
    let Scratch {
        clipped,
        clipped_pts,
        tmp,
        cover,
        cur,
        next,
        sub,
        ..
    } = scratch;
    for (ti, t) in clipped.iter().enumerate() {
        cur.clear();
        cur.push(&clipped_pts[t.start..t.end]);
        for (ui, u) in clipped.iter().enumerate() {
            if ui == ti || !bounds_overlap(&t.bounds, &u.bounds) {
                continue;
            }
            if !in_front_part(t, u, &clipped_pts[u.start..u.end], eps, cover, tmp) {
                continue;
            }
            next.clear();
            for piece in cur.iter() {
                polygon::subtract(piece, cover, eps, min_area, next, sub);
            }
            std::mem::swap(cur, next);
            if cur.is_empty() {
                break;
            }
        }
        if !cur.is_empty() {
            f(t.idx, cur);
        }
    }
}

/// Clips every candidate to the footprint square, dropping those without area there.
fn clip_candidates(
    tris: &[ScreenTriangle],
    candidates: impl IntoIterator<Item = u32>,
    centre: DVec2,
    radius: f64,
    eps: f64,
    min_area: f64,
    s: &mut Scratch,
) {
    s.clipped.clear();
    s.clipped_pts.clear();
    let (lo, hi) = (centre - radius, centre + radius);
    for idx in candidates {
        let t = &tris[idx as usize];
        if t.bounds[2] < lo.x || t.bounds[0] > hi.x || t.bounds[3] < lo.y || t.bounds[1] > hi.y {
            continue;
        }
        s.poly.clear();
        s.poly.extend(t.p.iter().map(|&v| v - centre));
        if polygon::signed_area(&s.poly) < 0.0 {
            s.poly.reverse();
        }
        polygon::clip_to_square(&mut s.poly, radius, eps, &mut s.tmp);
        if s.poly.len() < 3 || polygon::signed_area(&s.poly) <= min_area {
            continue;
        }
        let start = s.clipped_pts.len();
        s.clipped_pts.extend_from_slice(&s.poly);
        s.clipped.push(Clipped {
            idx,
            source: t.source,
            d0: t.depth_at(centre.x, centre.y),
            dx: t.depth_dx,
            dy: t.depth_dy,
            start,
            end: s.clipped_pts.len(),
            bounds: bounds(&s.poly),
        });
    }
}

/// Writes into `out` the part of `u_poly` where `u` is in front of `t`; returns whether it
/// has area.
fn in_front_part(
    t: &Clipped,
    u: &Clipped,
    u_poly: &[DVec2],
    eps: f64,
    out: &mut Vec<DVec2>,
    tmp: &mut Vec<DVec2>,
) -> bool {
    out.clear();
    // depth_T − depth_U > 0 where U is nearer.
    let (g0, gx, gy) = (t.d0 - u.d0, t.dx - u.dx, t.dy - u.dy);
    match HalfPlane::new(gx, gy, g0) {
        Some(h) => {
            out.extend_from_slice(u_poly);
            polygon::clip(out, &h, eps, tmp);
        }
        None => {
            // Parallel planes: one is in front everywhere; exact ties by (source, index).
            let front = g0 > 0.0 || (g0 == 0.0 && (u.source, u.idx) < (t.source, t.idx));
            if front {
                out.extend_from_slice(u_poly);
            }
        }
    }
    out.len() >= 3
}
