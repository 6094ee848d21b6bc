//! Visible segments along one line sample (Jones & Perry §2, Fig. 2).
//!
//! Depth is linear along a sample, so two segments can change order only where their depth
//! lines cross. The reference algorithm here cuts the sample at every segment end and every
//! pairwise crossing inside a common range, takes the nearest segment at the midpoint of each
//! elementary interval (exact depth ties go to the lower source index, then the lower list
//! index, so the result never depends on input order), and merges neighbours with the same
//! owner. It is `O(n² log n)` in the number of segments on the sample, which is fine for the
//! per-pixel reference engine; the scanline engine uses an incremental method and is tested
//! against this one.
//!
//! Each boundary between visible pieces is classified, for the edge weights of §3.1:
//! - an **edge** of the triangle that ends or starts there, visible because the piece on its
//!   side is in front (edges hidden behind nearer segments never become boundaries, which is
//!   the paper's culling of obscured edges);
//! - a **created** edge where two interpenetrating segments swap order.

pub mod cap;
pub mod cull;
pub mod region;

use crate::sample::line::Segment;

/// One visible piece `[t0, t1]`; `seg` indexes the input segments, `None` is background.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// Start.
    pub t0: f64,
    /// End.
    pub t1: f64,
    /// The visible segment, or `None` for background.
    pub seg: Option<usize>,
}

/// What makes a boundary between two visible pieces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoundaryKind {
    /// Edge `edge` of the triangle of segment `seg`.
    Edge {
        /// Segment index.
        seg: usize,
        /// Edge index in its triangle.
        edge: u8,
    },
    /// The line where segments `a` and `b` interpenetrate.
    Created {
        /// Visible on the left.
        a: usize,
        /// Visible on the right.
        b: usize,
    },
}

/// A boundary at `t` between `pieces[i]` and `pieces[i + 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    /// Where along the sample.
    pub t: f64,
    /// Why the visible surface changes there.
    pub kind: BoundaryKind,
}

/// The visible pieces of a sample, covering `[−R, R]` in order, and their boundaries.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Visible {
    /// Pieces in increasing `t`, contiguous, covering the whole sample.
    pub pieces: Vec<Piece>,
    /// `boundaries[i]` separates `pieces[i]` and `pieces[i + 1]` (`None` when the boundary has
    /// no edge to report, e.g. two background-free segments meeting without an edge).
    pub boundaries: Vec<Option<Boundary>>,
}

/// Relative depth difference below which two segments meeting at a point are taken to be
/// continuous (one surface split into triangles).
pub const DEPTH_CONTINUITY_EPS: f64 = 1e-9;

/// Reusable buffers, so per-sample work allocates nothing once warm.
#[derive(Debug, Default)]
pub struct Scratch {
    cuts: Vec<f64>,
    depths: Vec<cull::DepthSpan>,
    hidden: Vec<bool>,
    cull: cull::CullScratch,
    /// The piece cap's selection ([`cap`]).
    least: cap::Least,
}

/// Drops from `segs` the segments hidden everywhere along a sample of half-length `radius`
/// by nearer ones ([`cull::cull`]), when the sample is worth it ([`cull::worth_culling`]);
/// keeps the others in their order. Returns how many went.
///
/// [`resolve`] of what is left gives the same pieces, bit for bit: its cuts are the ends of
/// the kept segments and the crossings of kept pairs (the same numbers), a hidden segment is
/// never the nearest at a cut's midpoint (it is behind a kept one by far more than a
/// rounding there), and its exact ties go by list order, which the kept segments keep. It
/// turns `resolve`'s `O(k² log k)` in the `k` segments of a sample into that of the few
/// that can be seen (issue 30's deep scenes).
pub fn cull_hidden(segs: &mut Vec<Segment>, radius: f64, scratch: &mut Scratch) -> usize {
    let covered: f64 = segs.iter().map(|g| g.t1 - g.t0).sum();
    if !cull::worth_culling(segs.len(), covered, 2.0 * radius) {
        return 0;
    }
    cull_segments(segs, radius, scratch)
}

/// [`cull_hidden`] whether or not the sample is worth it (the piece cap's exact step).
fn cull_segments(segs: &mut Vec<Segment>, radius: f64, scratch: &mut Scratch) -> usize {
    let Scratch {
        depths,
        hidden,
        cull: buffers,
        ..
    } = scratch;
    depths.clear();
    depths.extend(segs.iter().map(|g| cull::DepthSpan {
        x0: g.t0,
        x1: g.t1,
        base: g.depth_c,
        slope: g.depth_slope,
        origin: 0.0,
    }));
    let gone = cull::cull(depths, (-radius, radius), buffers, hidden);
    if gone > 0 {
        cull::retain_visible(segs, hidden);
    }
    gone
}

/// Resolves visibility among `segs` along a sample of half-length `radius`.
pub fn resolve(segs: &[Segment], radius: f64, scratch: &mut Scratch, out: &mut Visible) {
    out.pieces.clear();
    out.boundaries.clear();
    let cuts = &mut scratch.cuts;
    cuts.clear();
    cuts.push(-radius);
    cuts.push(radius);
    for (i, a) in segs.iter().enumerate() {
        cuts.push(a.t0);
        cuts.push(a.t1);
        for b in &segs[i + 1..] {
            let (lo, hi) = (a.t0.max(b.t0), a.t1.min(b.t1));
            let ds = a.depth_slope - b.depth_slope;
            if hi > lo && ds != 0.0 {
                let t = (b.depth_c - a.depth_c) / ds;
                if t > lo && t < hi {
                    cuts.push(t);
                }
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    for w in cuts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 <= t0 {
            continue;
        }
        let m = 0.5 * (t0 + t1);
        let owner = nearest_at(segs, m);
        match out.pieces.last_mut() {
            Some(p) if p.seg == owner => p.t1 = t1,
            _ => out.pieces.push(Piece { t0, t1, seg: owner }),
        }
    }
    for w in out.pieces.windows(2) {
        out.boundaries.push(classify(segs, w[0], w[1]));
    }
}

/// The nearest segment strictly covering `t`.
fn nearest_at(segs: &[Segment], t: f64) -> Option<usize> {
    let mut best: Option<(f64, u32, usize)> = None;
    for (i, s) in segs.iter().enumerate() {
        if s.t0 < t && t < s.t1 {
            let key = (s.depth(t), s.source, i);
            if best.is_none_or(|b| key < b) {
                best = Some(key);
            }
        }
    }
    best.map(|b| b.2)
}

fn classify(segs: &[Segment], left: Piece, right: Piece) -> Option<Boundary> {
    let t = left.t1;
    let ends = left.seg.and_then(|a| {
        (segs[a].t1 == t)
            .then_some(())
            .and(segs[a].edge1.map(|e| (a, e)))
    });
    let starts = right.seg.and_then(|b| {
        (segs[b].t0 == t)
            .then_some(())
            .and(segs[b].edge0.map(|e| (b, e)))
    });
    let kind = match (ends, starts) {
        (Some((a, ea)), Some((b, eb))) => {
            // Two edges meet here: one shared edge of a surface, or a silhouette over another
            // surface; either way the nearer triangle's edge is the one seen.
            if segs[a].depth(t) <= segs[b].depth(t) {
                BoundaryKind::Edge { seg: a, edge: ea }
            } else {
                BoundaryKind::Edge { seg: b, edge: eb }
            }
        }
        (Some((a, ea)), None) => BoundaryKind::Edge { seg: a, edge: ea },
        (None, Some((b, eb))) => BoundaryKind::Edge { seg: b, edge: eb },
        (None, None) => match (left.seg, right.seg) {
            (Some(a), Some(b)) => BoundaryKind::Created { a, b },
            _ => return None,
        },
    };
    Some(Boundary { t, kind })
}

/// Whether two segments meeting at `t` have the same depth there (a shared edge of one
/// surface rather than a silhouette).
pub fn depth_continuous(a: &Segment, b: &Segment, t: f64) -> bool {
    depths_meet(a.depth(t), b.depth(t))
}

/// Whether two depths at one point are equal to [`DEPTH_CONTINUITY_EPS`] (relative, with an
/// absolute floor of the same size near 0): the test for one surface continuing across a
/// boundary, shared by both engines.
#[inline]
pub fn depths_meet(za: f64, zb: f64) -> bool {
    (za - zb).abs() <= DEPTH_CONTINUITY_EPS * (1.0 + za.abs().max(zb.abs()))
}

#[cfg(test)]
mod tests;
