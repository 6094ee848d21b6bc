//! Visible spans along one whole scanline: each active triangle's interval on the line,
//! then the lower envelope of their depth lines, exact (Jones & Perry §3.2).
//!
//! **Intervals.** A triangle's interval on the line `y = line` (or `x = line`) is bounded by
//! the crossings [`line_crossing`] of its edges, the very numbers the per-pixel engine cuts
//! its samples from ([`crate::sample::line::intersect`] takes `t = X − c`); ties between two
//! edges at one crossing go to the lower edge index, as there.
//!
//! **Visibility** is a sweep over the sorted interval ends. Between two consecutive ends the
//! set of covering triangles is fixed and each depth is linear, so the visible surface is the
//! lower envelope of a fixed set of lines: start from the nearest just right of the interval's
//! start (ties: smaller slope, then lower source, then lower index — the per-pixel engine's
//! order at a point just inside), then jump to the earliest crossing with a line of smaller
//! slope, repeatedly. Each jump lowers the owner's slope, so an interval with `k` covering
//! triangles costs at most `k` jumps of `O(k)`; the envelope is exact up to the rounding of
//! the crossing positions (no sampling of depth anywhere).
//!
//! **Boundaries** between visible spans are classified exactly as
//! [`crate::visibility::resolve`] classifies them (an edge ending the left span or starting
//! the right one, the nearer one's edge when both, a created edge where two surfaces swap);
//! the colour-jump rule and `sin²θ` of [`crate::method::line`] are applied once per
//! boundary here, so the per-pixel step only sums weights.

use crate::method::line::textured::Cells;
use crate::method::line::{edge_share, COLOR_JUMP_EPS};
use crate::method::placement::{EdgeExtent, Placement};
use crate::sample::line::{line_crossing, Axis, LineCrossing};
use crate::setup::ScreenTriangle;
use crate::visibility;
use crate::visibility::cull::{self, CullScratch, DepthSpan};
use glam::{DVec2, DVec3};

/// Owner value of a background span.
pub const BACKGROUND: u32 = u32::MAX;

/// A triangle's interval on the line, with its depth along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineSeg {
    /// Start coordinate along the line.
    pub x0: f64,
    /// End coordinate.
    pub x1: f64,
    /// Edge crossed at `x0` (`None`: cut by the line's domain).
    pub e0: Option<u8>,
    /// Edge crossed at `x1`.
    pub e1: Option<u8>,
    /// Screen-triangle index.
    pub tri: u32,
    /// Source index (depth ties).
    pub source: u32,
    /// Depth at `z_origin`.
    z_base: f64,
    /// Depth slope along the line.
    z_slope: f64,
    /// Where `z_base` is taken.
    z_origin: f64,
    /// `sin²θ` against the line of edge `e0` (0 if none), as [`LineContext::sin2`] computes
    /// it: taken while the triangle is in cache, so that classifying a boundary does not
    /// read the triangle again (on dense scenes those reads missed the cache: `sin2` was 3–6 %
    /// of a render, 93 % of it on the load of the edge).
    sin2_0: f64,
    /// `sin²θ` of edge `e1` (0 if none).
    sin2_1: f64,
    /// The triangle's colour if its plane is flat ([`crate::setup::ColorPlane::is_flat`]),
    /// for the same reason (the test was most of `classify`'s time on dense scenes).
    flat: Option<DVec3>,
}

impl LineSeg {
    /// Depth at `x`.
    #[inline]
    pub fn depth(&self, x: f64) -> f64 {
        self.z_base + self.z_slope * (x - self.z_origin)
    }
}

/// The interval of `tri` on the line `line` of `axis`, cut to `[lo, hi]`; `None` if empty or
/// a point. Mirrors [`crate::sample::line::intersect`] with the sample replaced by the line.
#[inline]
pub fn clip_to_line(
    tri: &ScreenTriangle,
    index: u32,
    axis: Axis,
    line: f64,
    lo: f64,
    hi: f64,
) -> Option<LineSeg> {
    let (mut x0, mut x1) = (lo, hi);
    let (mut e0, mut e1) = (None, None);
    for (k, e) in tri.edges.iter().enumerate() {
        match line_crossing(e, axis, line) {
            LineCrossing::Enter(x) => {
                if x > x0 {
                    x0 = x;
                    e0 = Some(k as u8);
                }
            }
            LineCrossing::Leave(x) => {
                if x < x1 {
                    x1 = x;
                    e1 = Some(k as u8);
                }
            }
            LineCrossing::Inside => {}
            LineCrossing::Outside => return None,
        }
    }
    if x0 >= x1 {
        return None;
    }
    let sin2 = |e: Option<u8>| e.map_or(0.0, |e| edge_sin2(tri, e, axis));
    let (z_base, z_slope, z_origin) = match axis {
        Axis::Horizontal => (
            tri.depth0 + tri.depth_dy * (line - tri.p[0].y),
            tri.depth_dx,
            tri.p[0].x,
        ),
        Axis::Vertical => (
            tri.depth0 + tri.depth_dx * (line - tri.p[0].x),
            tri.depth_dy,
            tri.p[0].y,
        ),
    };
    Some(LineSeg {
        x0,
        x1,
        e0,
        e1,
        tri: index,
        source: tri.source,
        z_base,
        z_slope,
        z_origin,
        sin2_0: sin2(e0),
        sin2_1: sin2(e1),
        flat: (tri.color.is_flat() && tri.tex.is_none()).then_some(tri.color.base),
    })
}

/// `sin²θ` between a line of `axis` and edge `edge` of `tri` (the per-pixel engine's
/// `boundary_sin2` for an image edge).
#[inline]
fn edge_sin2(tri: &ScreenTriangle, edge: u8, axis: Axis) -> f64 {
    axis.sin2_from_x(tri.edges[edge as usize].sin2_to_x_axis())
}

/// What separates two visible spans, with the triangles it refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// Edge `edge` of triangle `tri`.
    Edge {
        /// Screen-triangle index.
        tri: u32,
        /// Edge index.
        edge: u8,
    },
    /// Where triangles `a` (left) and `b` (right) interpenetrate.
    Created {
        /// Visible on the left.
        a: u32,
        /// Visible on the right.
        b: u32,
    },
}

/// The visible spans of one line: span `k` is `[x[k], x[k + 1]]`, seen owner `owner[k]`
/// ([`BACKGROUND`] or a triangle index); `weight[k]` is the edge weight (`sin²θ` against the
/// line, 0 where the colour does not jump) of the boundary at `x[k + 1]`, and `edges[k]` what
/// placing it in the filter table needs ([`crate::method::placement`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LineSpans {
    /// Span ends, increasing, `owner.len() + 1` of them.
    pub x: Vec<f64>,
    /// Visible triangle of each span.
    pub owner: Vec<u32>,
    /// Boundary between each span and the next.
    pub bound: Vec<Option<Bound>>,
    /// Edge weight of each boundary.
    pub weight: Vec<f64>,
    /// What placement needs of each boundary's edge.
    pub edges: Vec<EdgeExtent>,
    /// Under [`Placement::Distance`], per span the pixel centres `[flat_lo, flat_hi]` whose
    /// sample sees only that span inside the filter table: every boundary within the
    /// sample is placed outside `(−R, R)` (empty under the paper's placement).
    pub flat_lo: Vec<f64>,
    /// See [`LineSpans::flat_lo`].
    pub flat_hi: Vec<f64>,
    /// Scratch of [`LineContext::sweep`]: each boundary's reach.
    reach: Vec<f64>,
    /// The constant colour of each span whose owner is the background or a flat triangle.
    pub flat: Vec<Option<DVec3>>,
}

/// Reusable buffers of the sweep.
#[derive(Debug, Default)]
pub struct SweepScratch {
    /// The segments of the current line.
    pub segs: Vec<LineSeg>,
    /// Segment starts as sort keys ([`event_key`]).
    events: Vec<u128>,
    active: Vec<Active>,
    /// Visible pieces before classification: (start, segment index or BACKGROUND).
    pieces: Vec<(f64, u32)>,
    /// The segments' depth lines for [`cull_hidden`], its verdicts and its buffers.
    depths: Vec<DepthSpan>,
    hidden: Vec<bool>,
    cull: CullScratch,
}

/// Drops from `scratch.segs` the segments hidden everywhere along them by nearer ones
/// ([`crate::visibility::cull`]), on lines worth it over `[lo, hi]`
/// ([`cull::worth_culling`]); keeps the others in their order. Returns how many went.
///
/// A hidden segment is never the nearest at any point the sweep evaluates (it is behind a
/// kept one by far more than a rounding), so the sweep of what is left gives the same
/// visible pieces with the same owners and boundaries. What can change is where the sweep's
/// intervals start, which moves the rounding of a crossing between two interpenetrating
/// surfaces (a created boundary) by an ulp or so: images stay the same to rounding (tested
/// against the unculled sweep), and bit for bit on lines where nothing is culled.
pub fn cull_hidden(scratch: &mut SweepScratch, (lo, hi): (f64, f64)) -> usize {
    let SweepScratch {
        segs,
        depths,
        hidden,
        cull: buffers,
        ..
    } = scratch;
    let covered: f64 = segs.iter().map(|g| g.x1 - g.x0).sum();
    if !cull::worth_culling(segs.len(), covered, hi - lo) {
        return 0;
    }
    depths.clear();
    depths.extend(segs.iter().map(|g| DepthSpan {
        x0: g.x0,
        x1: g.x1,
        base: g.z_base,
        slope: g.z_slope,
        origin: g.z_origin,
    }));
    let gone = cull::cull(depths, (lo, hi), buffers, hidden);
    if gone > 0 {
        cull::retain_visible(segs, hidden);
    }
    gone
}

/// A segment covering the current interval of the sweep, with the copy of its depth line
/// that [`envelope`] reads: the segments themselves are scattered over a list that on dense
/// scenes outgrows the L1 cache (reading their depths was a fifth of `envelope`'s time at
/// 10⁶ triangles on 1024²).
#[derive(Clone, Copy, Debug)]
struct Active {
    /// Segment index.
    s: u32,
    source: u32,
    /// Where the segment ends.
    x1: f64,
    z_base: f64,
    z_slope: f64,
    z_origin: f64,
}

impl Active {
    fn of(segs: &[LineSeg], s: u32) -> Self {
        let g = &segs[s as usize];
        Active {
            s,
            source: g.source,
            x1: g.x1,
            z_base: g.z_base,
            z_slope: g.z_slope,
            z_origin: g.z_origin,
        }
    }

    /// [`LineSeg::depth`], the same expression.
    #[inline]
    fn depth(&self, x: f64) -> f64 {
        self.z_base + self.z_slope * (x - self.z_origin)
    }
}

/// The sort key of the event `e` at `x`: ordered as `(x.total_cmp, e)` (the bits of `x`
/// mapped so that unsigned order is `total_cmp`'s, above the event), so that the events
/// sort as one integer each. The keys are distinct (each event names its segment once), so
/// any sort gives the one order the comparator gave. Sorting `(f64, u32)` pairs with that
/// comparator was 4–8 % of a dense render.
#[inline]
fn event_key(x: f64, e: u32) -> u128 {
    (cull::ordered_bits(x) as u128) << 32 | e as u128
}

/// The event's position and value back from [`event_key`] (bit for bit).
#[inline]
fn event_of(key: u128) -> (f64, u32) {
    (cull::from_ordered_bits((key >> 32) as u64), key as u32)
}

/// Everything a line needs to know about the scene.
#[derive(Clone, Copy)]
pub struct LineContext<'a> {
    /// Screen triangles.
    pub tris: &'a [ScreenTriangle],
    /// Line orientation.
    pub axis: Axis,
    /// Background colour.
    pub background: DVec3,
    /// Where boundaries are looked up in the filter table.
    pub placement: Placement,
    /// Half-length of the samples ([`Placement::sample_half_length`]).
    pub sample_radius: f64,
    /// Radius of the filter's support.
    pub footprint: f64,
    /// Whether the filter is non-negative ([`crate::filter::Filter::is_non_negative`]):
    /// gradient pieces are then read inside themselves
    /// ([`crate::method::placement::gradient_piece`]).
    pub non_negative: bool,
    /// The cells a textured piece reads its texture in ([`crate::method::line::textured::by_cells`]).
    pub cells: Cells,
}

impl LineContext<'_> {
    /// Computes the visible spans of the line `line` over `[lo, hi]` from the segments in
    /// `scratch.segs` (filled by the caller with [`clip_to_line`], in increasing triangle
    /// order).
    pub fn sweep(
        &self,
        line: f64,
        lo: f64,
        hi: f64,
        scratch: &mut SweepScratch,
        out: &mut LineSpans,
    ) {
        let SweepScratch {
            segs,
            events,
            active,
            pieces,
            ..
        } = scratch;
        events.clear();
        active.clear();
        pieces.clear();
        // Segments that follow one another without overlapping (a comb's row, a piece of
        // column that meets one triangle) are their own envelope: the sweep below would give
        // these same pieces (no two segments are ever active together, and where one ends
        // as the next starts the end is taken first), without sorting events. Over half the
        // instructions of a 2048² comb render were in this sweep.
        if segs.windows(2).all(|w| w[0].x1 <= w[1].x0) {
            let mut pos = lo;
            for (i, s) in segs.iter().enumerate() {
                if s.x0 > pos {
                    push(pieces, pos, BACKGROUND);
                }
                push(pieces, s.x0, i as u32);
                pos = s.x1;
            }
            if hi > pos {
                push(pieces, pos, BACKGROUND);
            }
            return self.classify(line, segs, pieces, hi, out);
        }
        // Only the starts are sorted: the next end is the nearest end of the few active
        // segments, found by a scan. Positions are taken in `total_cmp` order and grouped by
        // `==` (−0 with +0), and every event at a position is handled before the envelope
        // that follows it, whose result does not depend on the order of `active`; so this
        // gives the pieces of sorting the ends with the starts (as an earlier version did),
        // with half the keys to sort (the sort was 15 % of a row's instructions at 10⁵
        // triangles on 1024², `callgrind`).
        for (i, s) in segs.iter().enumerate() {
            events.push(event_key(s.x0, i as u32));
        }
        events.sort_unstable();
        let mut pos = lo;
        // The next start, decoded once (decoding each key for the test and again for the
        // push was a tenth of the sweep's own instructions).
        let mut starts = events.iter().map(|&e| event_of(e)).peekable();
        // The nearest end of the active segments (`total_cmp` order), kept as segments come
        // and go instead of scanned for at every event: the events between two ends are
        // starts, which remove nothing. (Scanning `active` for the nearest end and again to
        // remove it at every event were a third of a line's instructions outside `envelope`
        // at 10⁶ triangles on 1024², where a line crosses some seventeen surfaces at a time.
        // Keeping `active` sorted by its ends saved more there and cost more on shallower
        // lines, where most of the events are.)
        let mut next_end: Option<f64> = None;
        loop {
            let start = starts.peek().map(|&(x, _)| x);
            let Some(x) = start.into_iter().chain(next_end).min_by(f64::total_cmp) else {
                break;
            };
            if x > pos {
                envelope(active, segs, pos, x, pieces);
                pos = x;
            }
            if next_end.is_some_and(|e| e == x) {
                // The segments ending here go, and the nearest end of the rest is found in
                // the same pass.
                let mut nearest: Option<f64> = None;
                active.retain(|a| {
                    let stays = a.x1 != x;
                    if stays {
                        nearest = nearer(nearest, a.x1);
                    }
                    stays
                });
                next_end = nearest;
            }
            while let Some((_, s)) = starts.next_if(|&(at, _)| at == x) {
                let a = Active::of(segs, s);
                next_end = nearer(next_end, a.x1);
                active.push(a);
            }
        }
        if hi > pos {
            envelope(active, segs, pos, hi, pieces);
        }
        self.classify(line, segs, pieces, hi, out);
    }

    /// Turns pieces into spans and classifies and weighs each boundary.
    ///
    /// One pass over the pieces: each piece's segment and colour are read once and carried
    /// to the boundary after it, where it is the left piece (an earlier version read the
    /// pieces again for the boundaries, looking each segment up three times and each colour
    /// back out of the spans: a fifth of a dense line's instructions were in `classify`).
    fn classify(
        &self,
        line: f64,
        segs: &[LineSeg],
        pieces: &[(f64, u32)],
        hi: f64,
        out: &mut LineSpans,
    ) {
        out.x.clear();
        out.owner.clear();
        out.bound.clear();
        out.weight.clear();
        out.edges.clear();
        out.flat.clear();
        let piece = |s: u32| -> (Option<&LineSeg>, u32, Option<DVec3>) {
            if s == BACKGROUND {
                (None, BACKGROUND, Some(self.background))
            } else {
                let g = &segs[s as usize];
                (Some(g), g.tri, g.flat)
            }
        };
        let Some((&(x0, s0), rest)) = pieces.split_first() else {
            out.x.push(hi);
            return self.flat_ranges(out);
        };
        let (mut left, owner, mut left_flat) = piece(s0);
        out.x.push(x0);
        out.owner.push(owner);
        out.flat.push(left_flat);
        for &(x, s) in rest {
            let (right, owner, right_flat) = piece(s);
            out.x.push(x);
            out.owner.push(owner);
            out.flat.push(right_flat);
            let (bound, weight, edge) =
                self.boundary(line, x, (left, right), (left_flat, right_flat));
            out.bound.push(bound);
            out.weight.push(weight);
            out.edges.push(edge);
            (left, left_flat) = (right, right_flat);
        }
        out.x.push(hi);
        self.flat_ranges(out);
    }

    /// The boundary at `x` between the visible pieces of segments `l` and `r` (`None`: the
    /// background), whose constant colours, if any, are `flat`: what separates them, its edge
    /// weight and what placing it needs.
    #[inline(always)]
    fn boundary(
        &self,
        line: f64,
        x: f64,
        (l, r): (Option<&LineSeg>, Option<&LineSeg>),
        flat: (Option<DVec3>, Option<DVec3>),
    ) -> (Option<Bound>, f64, EdgeExtent) {
        let ends = l.and_then(|a| (a.x1 == x).then_some(()).and(a.e1.map(|e| (a, e))));
        let starts = r.and_then(|b| (b.x0 == x).then_some(()).and(b.e0.map(|e| (b, e))));
        let bound = match (ends, starts) {
            (Some((a, ea)), Some((b, eb))) => {
                if a.depth(x) <= b.depth(x) {
                    Some(Bound::Edge {
                        tri: a.tri,
                        edge: ea,
                    })
                } else {
                    Some(Bound::Edge {
                        tri: b.tri,
                        edge: eb,
                    })
                }
            }
            (Some((a, ea)), None) => Some(Bound::Edge {
                tri: a.tri,
                edge: ea,
            }),
            (None, Some((b, eb))) => Some(Bound::Edge {
                tri: b.tri,
                edge: eb,
            }),
            (None, None) => match (l, r) {
                (Some(a), Some(b)) => Some(Bound::Created { a: a.tri, b: b.tri }),
                _ => None,
            },
        };
        let Some(b) = bound else {
            return (None, 0.0, EdgeExtent::NOT_AN_EDGE);
        };
        let jump = self.jump_between(line, x, (l.map(|g| g.tri), r.map(|g| g.tri)), flat);
        if jump <= COLOR_JUMP_EPS || jump.is_nan() {
            return (bound, 0.0, EdgeExtent::NOT_AN_EDGE);
        }
        // A shared edge of one surface: both segments meet on an edge here at one depth (the
        // per-pixel engine's `is_shared_edge`); asked of image edges only, as there.
        let shared = matches!(
            (ends, starts),
            (Some((a, _)), Some((c, _))) if visibility::depths_meet(a.depth(x), c.depth(x))
        );
        // An image edge's `sin²θ` was taken with its segment (the same number).
        let sin2 = match (ends, starts, b) {
            (Some((a, ea)), _, Bound::Edge { tri, edge }) if a.tri == tri && ea == edge => a.sin2_1,
            (_, Some((c, ec)), Bound::Edge { tri, edge }) if c.tri == tri && ec == edge => c.sin2_0,
            _ => self.sin2(b),
        };
        let e = self.extent(b, sin2, line, x);
        (
            bound,
            sin2 * edge_share(shared, jump),
            e.covering_within(self.sample_radius, self.footprint),
        )
    }

    /// [`LineSpans::flat_lo`] and [`LineSpans::flat_hi`]. A boundary at `x` with `sin θ = s`
    /// is placed at `|x − c|·s` or further out (the chord's easing only raises the scale, the
    /// chain only moves places outwards there), so it stays outside `(−R, R)` for centres at
    /// least `R/s` away (a relative margin of 1e-9 covers the rounding of the product), and
    /// it cannot be met beyond the sample's half-length `L`. A boundary that is not an image
    /// edge may sit next to a colour gradient and always counts, out to `L`. With every
    /// boundary outside, the general path's table values are all exactly 0 or 1, so its
    /// value is the span's colour exactly and its weight 0: the fast path is bit-identical.
    fn flat_ranges(&self, out: &mut LineSpans) {
        out.flat_lo.clear();
        out.flat_hi.clear();
        if self.placement != Placement::Distance {
            return;
        }
        let (l, r) = (self.sample_radius, self.footprint);
        let reach = |e: &EdgeExtent| {
            if e.scale * l > r {
                r / e.scale * (1.0 + 1e-9)
            } else {
                l
            }
        };
        out.reach.clear();
        out.reach.extend(out.edges.iter().map(reach));
        let n = out.owner.len();
        let mut lo = f64::NEG_INFINITY;
        for k in 0..n {
            if k > 0 {
                lo = lo.max(out.x[k] + out.reach[k - 1]);
            }
            out.flat_lo.push(lo);
        }
        out.flat_hi.resize(n, f64::INFINITY);
        let mut hi = f64::INFINITY;
        for k in (0..n).rev() {
            if k + 1 < n {
                hi = hi.min(out.x[k + 1] - out.reach[k]);
            }
            out.flat_hi[k] = hi;
        }
    }

    /// The colour of `owner` at coordinate `x` along line `line`.
    #[inline]
    pub fn colour_at(&self, owner: Option<u32>, line: f64, x: f64) -> DVec3 {
        match owner {
            None => self.background,
            Some(t) => {
                let tri = &self.tris[t as usize];
                let (px, py) = match self.axis {
                    Axis::Horizontal => (x, line),
                    Axis::Vertical => (line, x),
                };
                let c = tri.color.at(px, py);
                // A textured surface's colour there includes its texture (level 0), as in
                // the per-pixel engine's colour-jump rule.
                match tri.tex.as_deref() {
                    None => c,
                    Some(tex) => c * tex.sample(px, py),
                }
            }
        }
    }

    /// The colour change across a boundary at `x`, the largest channel's (see
    /// [`crate::method::line`]'s module docs on edge weights).
    pub(crate) fn colour_jump(&self, line: f64, x: f64, l: Option<u32>, r: Option<u32>) -> f64 {
        (self.colour_at(l, line, x) - self.colour_at(r, line, x))
            .abs()
            .max_element()
    }

    /// [`Self::colour_jump`] between the triangles `l` and `r` (`None`: the background)
    /// meeting at `x`, whose constant colours, if any, are `flat`. Between two flat colours
    /// the jump is read from them: a flat plane's `at` is its base exactly (it adds
    /// `0·(x − o)`), so the answer is the same (a fifth of the sweep's instructions on the
    /// comb went to evaluating the two planes).
    #[inline]
    fn jump_between(
        &self,
        line: f64,
        x: f64,
        (l, r): (Option<u32>, Option<u32>),
        flat: (Option<DVec3>, Option<DVec3>),
    ) -> f64 {
        if let (Some(a), Some(b)) = flat {
            return (a - b).abs().max_element();
        }
        self.colour_jump(line, x, l, r)
    }

    /// What placement needs of the image edge `b` crossing the line `line` at `x` (the
    /// per-pixel engine's `boundary_extent`).
    fn extent(&self, b: Bound, sin2: f64, line: f64, x: f64) -> EdgeExtent {
        self.placement.extent(sin2, true, self.axis.unit(), || {
            let ends = match b {
                Bound::Edge { tri, edge } => Some(self.tris[tri as usize].edge_ends(edge)),
                Bound::Created { .. } => None,
            };
            let crossing = match self.axis {
                Axis::Horizontal => DVec2::new(x, line),
                Axis::Vertical => DVec2::new(line, x),
            };
            (ends, crossing)
        })
    }

    /// `sin²θ` between the line and a boundary (the per-pixel engine's `boundary_sin2`).
    pub(crate) fn sin2(&self, b: Bound) -> f64 {
        let to_x = match b {
            Bound::Edge { tri, edge } => {
                return edge_sin2(&self.tris[tri as usize], edge, self.axis)
            }
            Bound::Created { a, b } => {
                self.tris[a as usize].created_edge_sin2_to_x_axis(&self.tris[b as usize])
            }
        };
        self.axis.sin2_from_x(to_x)
    }
}

/// Appends a visible piece starting at `x`, merging with the previous one of the same owner.
#[inline]
fn push(pieces: &mut Vec<(f64, u32)>, x: f64, owner: u32) {
    if pieces.last().is_none_or(|p| p.1 != owner) {
        pieces.push((x, owner));
    }
}

/// The nearer of the end `end` (if any) and `x`, in `total_cmp` order (the one
/// `min_by(f64::total_cmp)` keeps).
#[inline]
fn nearer(end: Option<f64>, x: f64) -> Option<f64> {
    Some(end.map_or(x, |e| if x.total_cmp(&e).is_lt() { x } else { e }))
}

/// The surface of the last piece, if it is still active at `pos` (it is unless it ended
/// there): [`envelope`]'s guess of the owner just right of `pos`. Only the cost depends on it.
#[inline]
fn guess(segs: &[LineSeg], pieces: &[(f64, u32)], pos: f64) -> Option<Active> {
    let &(_, s) = pieces.last()?;
    (s != BACKGROUND && segs[s as usize].x1 != pos).then(|| Active::of(segs, s))
}

/// A line's key for the choice of the nearest surface just right of a point: depth there,
/// then slope (`+ 0.0` turns −0 into +0: `total_cmp` orders them, the per-pixel engine's `<`
/// does not, and a flat triangle's slope is −0 or +0 by the sign of its plane's
/// coefficients; a fan with a vertex on the line gave its sliver to the wrong triangle), then
/// source, then index. A crossing candidate has the same shape with the crossing's position
/// in place of the depth.
type Key = (f64, f64, u32, u32);

/// `a` before `b` in the lexicographic `total_cmp` order of [`Key`]s. The first components
/// have had `+ 0.0` added, so neither is −0, and for two such numbers that are not NaN `<` and
/// `>` say what `total_cmp` says: the plain comparisons decide unless the first components are
/// equal or one is NaN, and then the whole chain does (on dense lines `total_cmp`'s chain was
/// a fifth of `envelope`'s instructions).
#[inline(always)]
fn less(a: Key, b: Key) -> bool {
    if a.0 < b.0 {
        return true;
    }
    if a.0 > b.0 {
        return false;
    }
    a.0.total_cmp(&b.0)
        .then(a.1.total_cmp(&b.1))
        .then(a.2.cmp(&b.2))
        .then(a.3.cmp(&b.3))
        .is_lt()
}

/// The owner's next rival: where it is first overtaken, as a [`Key`], and its place in
/// `active`.
type Rival = Option<(Key, usize)>;

/// Offers `g` (at place `i` in `active`) as the rival of the owner `o` (whose depth at `cur`
/// is `zo`) within `[cur, v)`: the earliest crossing by a line of smaller slope, which is
/// nearer from there on.
#[inline(always)]
fn offer(g: &Active, i: usize, o: &Active, (cur, zo, v): (f64, f64, f64), next: &mut Rival) {
    if g.s == o.s || g.z_slope >= o.z_slope {
        return;
    }
    let gap = g.depth(cur) - zo;
    // A line already level or nearer at `cur` (rounding) takes over at once.
    let x = if gap <= 0.0 {
        cur
    } else {
        cur + gap / (o.z_slope - g.z_slope)
    };
    if x >= v {
        return;
    }
    let cand = (x + 0.0, g.z_slope + 0.0, g.source, g.s);
    if next.is_none_or(|(n, _)| less(cand, n)) {
        *next = Some((cand, i));
    }
}

/// The lower envelope of the depth lines of `active` over `[u, v]` (see the module docs).
///
/// The guess is the owner just left of `u` if it is still active (the last piece's surface):
/// most intervals of a deep line start where another surface starts behind the one seen, or
/// one ends that was not seen, and their owner is the one before. Its first rival is then
/// offered in the same pass over `active` as the choice of the owner, the very numbers the
/// separate pass would compute (the same expressions of the same copies); when the owner
/// turns out to be another, that pass's rival is dropped and the owner's own is sought. (Two
/// passes of every interval were most of a line's instructions at 10⁶ triangles on 1024²,
/// seventeen surfaces deep.)
fn envelope(active: &[Active], segs: &[LineSeg], u: f64, v: f64, pieces: &mut Vec<(f64, u32)>) {
    let first = match *active {
        [] => return push(pieces, u, BACKGROUND),
        // One surface is the envelope (most intervals of most lines: a comb's row has two
        // per tooth, and this was a third of the sweep's calls' cost).
        [only] => return push(pieces, u, only.s),
        [first, ..] => first,
    };
    let guess = guess(segs, pieces, u);
    let key = |g: &Active, x: f64| (g.depth(x) + 0.0, g.z_slope + 0.0, g.source, g.s);
    // The owner as its place in `active`, and the guessed owner's first rival.
    let mut owner = 0;
    let mut best = key(&first, u);
    let mut choose = |i: usize, g: &Active| {
        let k = key(g, u);
        if less(k, best) {
            owner = i;
            best = k;
        }
    };
    let mut ahead: Rival = None;
    // Two loops, so that the pass without a guess does not test for one (one loop that did
    // took 2 % more instructions on 2.5·10⁵ triangles at 512²).
    match guess {
        Some(o) => {
            let at = (u, o.depth(u), v);
            offer(&first, 0, &o, at, &mut ahead);
            for (i, g) in active.iter().enumerate().skip(1) {
                choose(i, g);
                offer(g, i, &o, at, &mut ahead);
            }
        }
        None => active
            .iter()
            .enumerate()
            .skip(1)
            .for_each(|(i, g)| choose(i, g)),
    }
    // The rival found is the owner's only if the guess was right.
    let mut known = guess.is_some_and(|o| active[owner].s == o.s);
    let mut cur = u;
    loop {
        let o = active[owner];
        push(pieces, cur, o.s);
        let next = if known {
            known = false;
            ahead
        } else {
            let at = (cur, o.depth(cur), v);
            let mut next: Rival = None;
            for (i, g) in active.iter().enumerate() {
                offer(g, i, &o, at, &mut next);
            }
            next
        };
        let Some(((x, ..), i)) = next else {
            return;
        };
        let x = x.max(cur);
        if x > cur {
            cur = x;
        } else if let Some(last) = pieces.last_mut() {
            // Zero-length piece: the new owner takes over at the same point.
            if last.0 == cur && last.1 == o.s {
                pieces.pop();
            }
        }
        owner = i;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::flat_triangle;

    fn ctx(tris: &[ScreenTriangle]) -> LineContext<'_> {
        LineContext {
            tris,
            axis: Axis::Horizontal,
            background: DVec3::ZERO,
            placement: Placement::AlongSample,
            sample_radius: 1.0,
            footprint: 1.0,
            non_negative: true,
            cells: Cells::new(&crate::filter::FilterSpec::default().build().unwrap()),
        }
    }

    fn spans(tris: &[ScreenTriangle], line: f64) -> LineSpans {
        let c = ctx(tris);
        let mut s = SweepScratch::default();
        for (i, t) in tris.iter().enumerate() {
            if let Some(g) = clip_to_line(t, i as u32, Axis::Horizontal, line, -10.0, 30.0) {
                s.segs.push(g);
            }
        }
        let mut out = LineSpans::default();
        c.sweep(line, -10.0, 30.0, &mut s, &mut out);
        out
    }

    /// The envelope as it was before its passes were fused and its comparisons took the plain
    /// floating-point path first: the reference of the property test below.
    fn envelope_reference(active: &[Active], u: f64, v: f64, pieces: &mut Vec<(f64, u32)>) {
        let first = match *active {
            [] => return push(pieces, u, BACKGROUND),
            // One surface is the envelope (most intervals of most lines: a comb's row has two
            // per tooth, and this was a third of the sweep's calls' cost).
            [only] => return push(pieces, u, only.s),
            [first, ..] => first,
        };
        // Nearest just right of u: depth, then slope, then source, then index. `+ 0.0` turns
        // −0 into +0: `total_cmp` orders them, the per-pixel engine's `<` does not, and a flat
        // triangle's slope is −0 or +0 by the sign of its plane's coefficients (a fan with a
        // vertex on the line gave its sliver to the wrong triangle).
        let key = |g: &Active, x: f64| (g.depth(x) + 0.0, g.z_slope + 0.0, g.source, g.s);
        let less = |a: (f64, f64, u32, u32), b: (f64, f64, u32, u32)| {
            a.0.total_cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.cmp(&b.2))
                .then(a.3.cmp(&b.3))
                .is_lt()
        };
        // The owner as its place in `active`.
        let mut owner = 0;
        let mut best = key(&first, u);
        for (i, g) in active.iter().enumerate().skip(1) {
            let k = key(g, u);
            if less(k, best) {
                owner = i;
                best = k;
            }
        }
        let mut cur = u;
        loop {
            let o = active[owner];
            push(pieces, cur, o.s);
            let zo = o.depth(cur);
            // Earliest crossing by a line of smaller slope (it is nearer from there on).
            let mut next: Option<(f64, f64, u32, u32, usize)> = None;
            for (i, g) in active.iter().enumerate() {
                if i == owner || g.z_slope >= o.z_slope {
                    continue;
                }
                let gap = g.depth(cur) - zo;
                // A line already level or nearer at `cur` (rounding) takes over at once.
                let x = if gap <= 0.0 {
                    cur
                } else {
                    cur + gap / (o.z_slope - g.z_slope)
                };
                if x >= v {
                    continue;
                }
                let cand = (x + 0.0, g.z_slope + 0.0, g.source, g.s);
                if next.is_none_or(|n| less(cand, (n.0, n.1, n.2, n.3))) {
                    next = Some((cand.0, cand.1, cand.2, cand.3, i));
                }
            }
            match next {
                None => return,
                Some((x, _, _, _, i)) => {
                    let x = x.max(cur);
                    if x > cur {
                        cur = x;
                    } else if let Some(last) = pieces.last_mut() {
                        // Zero-length piece: the new owner takes over at the same point.
                        if last.0 == cur && last.1 == o.s {
                            pieces.pop();
                        }
                    }
                    owner = i;
                }
            }
        }
    }

    /// The pieces of the sweep as it was before only the starts were sorted: every start and
    /// end as one sorted key, the events at one position (grouped by `==`) taken together,
    /// ends found in `active` by index.
    fn pieces_sorting_every_event(segs: &[LineSeg], lo: f64, hi: f64) -> Vec<(f64, u32)> {
        const START: u32 = 1 << 31;
        let mut events: Vec<u128> = segs
            .iter()
            .enumerate()
            .flat_map(|(i, s)| [event_key(s.x0, i as u32 | START), event_key(s.x1, i as u32)])
            .collect();
        events.sort_unstable();
        let (mut active, mut pieces) = (Vec::new(), Vec::new());
        let (mut pos, mut k) = (lo, 0);
        while k < events.len() {
            let x = event_of(events[k]).0;
            if x > pos {
                envelope_reference(&active, pos, x, &mut pieces);
                pos = x;
            }
            while k < events.len() && event_of(events[k]).0 == x {
                let e = event_of(events[k]).1;
                if e & START != 0 {
                    active.push(Active::of(segs, e & !START));
                } else if let Some(p) = active.iter().position(|a: &Active| a.s == e) {
                    active.swap_remove(p);
                }
                k += 1;
            }
        }
        if hi > pos {
            envelope_reference(&active, pos, hi, &mut pieces);
        }
        pieces
    }

    proptest::proptest! {
        /// Sorting only the starts and scanning the active segments for the next end gives
        /// the pieces of sorting every event, bit for bit: overlapping triangles with
        /// vertices on a small integer grid (so that ends meet starts and each other exactly,
        /// and triangles share vertices), at random and often equal depths (ties broken by
        /// source and index), on lines through grid vertices and between them. The reference
        /// also keeps the envelope as it was before its two passes were fused
        /// ([`envelope_reference`]), and finds ends by scanning `active`, as the sweep did
        /// before it kept the nearest end. (A mutant that took the
        /// first of two active segments without the envelope failed it, and so did one that
        /// kept the guessed owner's rival when the owner was another.)
        #[test]
        fn sorting_only_the_starts_gives_the_pieces_of_sorting_every_event(
            tris in proptest::collection::vec(
                (proptest::array::uniform3((0i32..12, 0i32..6, 1i32..5)), 0u32..4),
                1..40,
            ),
            line in proptest::sample::select(vec![2.0, 2.5, 3.0]),
        ) {
            let tris: Vec<ScreenTriangle> = tris
                .iter()
                .enumerate()
                .filter_map(|(i, (v, src))| {
                    let v = v.map(|(x, y, z)| [x as f64 - 1.0, y as f64, z as f64]);
                    flat_triangle(*src + i as u32 % 2, v, [0.1 * i as f64, 0.5, 0.0])
                })
                .collect();
            let (lo, hi) = (0.0, 10.0);
            let mut s = SweepScratch::default();
            for (i, t) in tris.iter().enumerate() {
                s.segs.extend(clip_to_line(t, i as u32, Axis::Horizontal, line, lo, hi));
            }
            let expected = pieces_sorting_every_event(&s.segs, lo, hi);
            ctx(&tris).sweep(line, lo, hi, &mut s, &mut LineSpans::default());
            let bits = |p: &[(f64, u32)]| p.iter().map(|&(x, s)| (x.to_bits(), s)).collect::<Vec<_>>();
            proptest::prop_assert_eq!(bits(&s.pieces), bits(&expected));
        }
    }

    /// A line's spans without the slivers narrower than 1e-9 (merged into their
    /// neighbours): (start, owner) of each piece.
    fn without_slivers(spans: &LineSpans) -> Vec<(f64, u32)> {
        let mut out: Vec<(f64, u32)> = Vec::new();
        for (k, &o) in spans.owner.iter().enumerate() {
            let (x0, x1) = (spans.x[k], spans.x[k + 1]);
            if x1 - x0 <= 1e-9 * (1.0 + x0.abs()) {
                continue;
            }
            if out.last().is_none_or(|p| p.1 != o) {
                out.push((x0, o));
            }
        }
        out
    }

    /// Culling hidden segments before the sweep leaves its spans as they were, on deep lines
    /// of sloped, interpenetrating triangles, some with exact depth ties: the same owners and
    /// weights on nearly every line, at the same places to rounding (a crossing between two
    /// surfaces is computed from where the sweep's interval starts, which culling moves, so
    /// it may move by an ulp; the images of the deep scenes are the same bits). The
    /// exception is a rounding sliver: where three depth lines meet at one point, the
    /// envelope's walk may leave a piece a few ulps wide there or not, again by where its
    /// interval started; the sweep makes such slivers with or without culling. So the
    /// pieces wider than 1e-9 must agree everywhere (to 1e-9 relative), the owners must be
    /// the same on every line without exact ties, and lines whose owners differ at all must
    /// be few among those with ties. And culling must pay: most segments go.
    #[test]
    fn culling_hidden_segments_keeps_the_spans_of_the_full_sweep() {
        use crate::sample::rng::SplitMix64;
        let mut rng = SplitMix64::new(3030);
        let (mut dropped, mut total, mut lines, mut differ) = (0, 0, 0, 0);
        for round in 0..60 {
            let n = 20 + round * 3;
            let tris: Vec<ScreenTriangle> = (0..n)
                .filter_map(|i| {
                    let mut v = || {
                        let z = if round % 3 == 0 {
                            // Few depth values: exact ties along whole segments.
                            (1 + (rng.next_u64() % 4)) as f64
                        } else {
                            1.0 + 99.0 * rng.next_f64()
                        };
                        [-20.0 + 70.0 * rng.next_f64(), 5.0 * rng.next_f64(), z]
                    };
                    let v = [v(), v(), v()];
                    flat_triangle(i as u32 % 7, v, [0.01 * i as f64, 0.5, 0.0])
                })
                .collect();
            for line in [1.5, 2.5, 3.5] {
                let (lo, hi) = (-10.0, 30.0);
                let fill = |s: &mut SweepScratch| {
                    for (i, t) in tris.iter().enumerate() {
                        s.segs
                            .extend(clip_to_line(t, i as u32, Axis::Horizontal, line, lo, hi));
                    }
                };
                let c = ctx(&tris);
                let (mut full, mut culled) = (SweepScratch::default(), SweepScratch::default());
                fill(&mut full);
                fill(&mut culled);
                total += culled.segs.len();
                dropped += cull_hidden(&mut culled, (lo, hi));
                let (mut a, mut b) = (LineSpans::default(), LineSpans::default());
                c.sweep(line, lo, hi, &mut full, &mut a);
                c.sweep(line, lo, hi, &mut culled, &mut b);
                lines += 1;
                let ties = round % 3 == 0;
                if a.owner != b.owner {
                    assert!(
                        ties,
                        "round {round} line {line}: {:?} {:?}",
                        a.owner, b.owner
                    );
                    differ += 1;
                }
                for (x, y) in a.weight.iter().zip(&b.weight) {
                    assert!(a.owner != b.owner || (x - y).abs() <= 1e-9, "{x} {y}");
                }
                let (pa, pb) = (without_slivers(&a), without_slivers(&b));
                assert_eq!(
                    pa.len(),
                    pb.len(),
                    "round {round} line {line}: {pa:?} {pb:?}"
                );
                for (p, q) in pa.iter().zip(&pb) {
                    assert_eq!(p.1, q.1, "round {round} line {line}: {pa:?} {pb:?}");
                    assert!((p.0 - q.0).abs() <= 1e-9 * (1.0 + p.0.abs()), "{p:?} {q:?}");
                }
            }
        }
        // 9 of the 60 lines with ties differ.
        assert!(
            differ * 4 <= lines / 3,
            "{differ} of {} lines differ",
            lines / 3
        );
        assert!(2 * dropped > total, "{dropped} of {total} dropped");
    }

    /// The sweep's shortcut for segments that follow one another gives the spans of the full
    /// sweep, which runs when the same segments come in the other order.
    #[test]
    fn segments_that_follow_one_another_give_the_spans_of_the_full_sweep() {
        // Three apart, then two sharing the edge x = 12 (they touch on the line y = 2.5), in
        // two colours and at two angles each, so that weights and extents differ too.
        let tri = |src: u32, v: [[f64; 2]; 3], c: f64| {
            flat_triangle(
                src,
                v.map(|p| [p[0], p[1], 1.0 + src as f64]),
                [c, 0.5, 0.0],
            )
            .unwrap()
        };
        let tris = [
            tri(0, [[0.0, 0.0], [3.0, 5.0], [-1.0, 5.0]], 0.1),
            tri(1, [[4.0, 0.0], [6.5, 2.5], [4.0, 5.0]], 0.2),
            tri(2, [[8.0, 1.0], [12.0, 0.0], [12.0, 5.0]], 0.3),
            tri(3, [[12.0, 0.0], [15.0, 2.5], [12.0, 5.0]], 0.4),
            tri(4, [[16.0, 0.0], [20.0, 5.0], [17.0, 5.0]], 0.3),
        ];
        let c = LineContext {
            placement: Placement::Distance,
            sample_radius: std::f64::consts::SQRT_2,
            ..ctx(&tris)
        };
        let spans_of = |order: &mut dyn Iterator<Item = usize>| {
            let mut s = SweepScratch::default();
            for i in order {
                let g = clip_to_line(&tris[i], i as u32, Axis::Horizontal, 2.5, -10.0, 30.0);
                s.segs.extend(g);
            }
            let mut out = LineSpans::default();
            c.sweep(2.5, -10.0, 30.0, &mut s, &mut out);
            out
        };
        let forward = spans_of(&mut (0..tris.len()));
        let backward = spans_of(&mut (0..tris.len()).rev());
        assert_eq!(
            forward.owner,
            vec![BACKGROUND, 0, BACKGROUND, 1, BACKGROUND, 2, 3, BACKGROUND, 4, BACKGROUND]
        );
        assert_eq!(forward, backward);
    }

    #[test]
    fn nearer_triangle_hides_the_farther_ones_edge() {
        // A (far) covers x ∈ [2, 8] on y = 2.5 (its left edge x = 2); B (near) covers [0, 3].
        let a = flat_triangle(
            0,
            [[2.0, 0.0, 1.0], [8.0, 2.5, 1.0], [2.0, 5.0, 1.0]],
            [1.0, 0.0, 0.0],
        )
        .unwrap();
        let b = flat_triangle(
            1,
            [[0.0, 0.0, 0.5], [3.0, 2.5, 0.5], [0.0, 5.0, 0.5]],
            [0.0, 0.0, 1.0],
        )
        .unwrap();
        let s = spans(&[a, b], 2.5);
        assert_eq!(s.x, vec![-10.0, 0.0, 3.0, 8.0, 30.0]);
        assert_eq!(s.owner, vec![BACKGROUND, 1, 0, BACKGROUND]);
        // B's vertex at x = 3 ends it on its edge 1 or 0 (both reach the vertex; ties go to
        // the lower index); A's hidden left edge at x = 2 never appears.
        assert!(matches!(s.bound[1], Some(Bound::Edge { tri: 1, .. })));
        assert!(matches!(s.bound[2], Some(Bound::Edge { tri: 0, .. })));
        assert!(s.weight.iter().all(|&w| w > 0.0));
    }

    #[test]
    fn interpenetrating_planes_swap_at_their_crossing() {
        // depth_A = x − 2.5, depth_B = 2.5 − x: A nearer left of x = 2.5.
        let v = [[-10.0, -10.0], [20.0, -10.0], [-10.0, 20.0]];
        let a = flat_triangle(0, v.map(|p| [p[0], p[1], p[0] - 2.5]), [1.0, 0.0, 0.0]).unwrap();
        let b = flat_triangle(1, v.map(|p| [p[0], p[1], 2.5 - p[0]]), [0.0, 0.0, 1.0]).unwrap();
        let s = spans(&[a, b], 2.5);
        let k = s.owner.iter().position(|&o| o == 1).unwrap();
        assert_eq!(s.owner[k - 1], 0);
        assert_eq!(s.x[k], 2.5);
        assert_eq!(s.bound[k - 1], Some(Bound::Created { a: 0, b: 1 }));
        // The created edge is vertical: weight 1 against a horizontal line.
        assert_eq!(s.weight[k - 1], 1.0);
    }

    #[test]
    fn envelope_of_a_fan_of_lines_visits_each_in_slope_order() {
        // Three planes crossing pairwise inside one interval: z = 0.3x, 1 − 0.1x (crosses the
        // first at 2.5), 3 − 0.5x (crosses the second at 5).
        let big = [[-20.0, -20.0], [40.0, -20.0], [-20.0, 40.0]];
        let plane = |src: u32, z0: f64, m: f64| {
            flat_triangle(
                src,
                big.map(|p| [p[0], p[1], z0 + m * p[0]]),
                [src as f64; 3],
            )
            .unwrap()
        };
        let s = spans(
            &[plane(0, 0.0, 0.3), plane(1, 1.0, -0.1), plane(2, 3.0, -0.5)],
            1.5,
        );
        // The planes cover the line from its start at −10 to their hypotenuse at x = 18.5.
        assert_eq!(s.owner, vec![0, 1, 2, BACKGROUND]);
        assert!(
            (s.x[1] - 2.5).abs() < 1e-12 && (s.x[2] - 5.0).abs() < 1e-12,
            "{:?}",
            s.x
        );
        assert_eq!(s.x[3], 18.5);
        assert_eq!(
            s.bound[..2],
            [
                Some(Bound::Created { a: 0, b: 1 }),
                Some(Bound::Created { a: 1, b: 2 })
            ]
        );
    }
}
