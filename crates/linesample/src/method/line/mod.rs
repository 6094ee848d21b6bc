//! Line sampling, per pixel: the paper's estimator (Jones & Perry §2–3.1), computed one
//! pixel at a time (the reference for the scanline engine, [`crate::engine::scanline`]).
//!
//! For each pixel, two line samples through its centre (horizontal and vertical) spanning
//! the filter footprint are intersected with the nearby triangles ([`crate::sample::line`]),
//! visibility is resolved along each ([`crate::visibility`]), each visible piece is filtered
//! exactly in 1D with the marginal's summed-area table and first moment
//! ([`crate::filter`]), and the two values are blended by edge weights ([`crate::blend`]).
//!
//! **Edge weights.** A sample's weight is the sum, over the visible boundaries inside it,
//! of `sin²θ` between the sample and the boundary's direction (a triangle edge's own
//! direction, or for a created (interpenetration) edge the image of the cross product of
//! the two screen-space plane normals), times the boundary's *share* ([`edge_share`]):
//!
//! - A boundary across which the colour does not change (`Δ ≤` [`COLOR_JUMP_EPS`], `Δ` the
//!   largest channel's jump at the crossing) is not an edge of the image: weight 0. This is
//!   what makes a watertight one-colour mesh render as a constant image.
//! - A **shared edge** (the paper's §3.1: "shared between adjacent triangles in an object,
//!   and should contribute to the weights according to the change in color across the
//!   shared edge", a heuristic the paper leaves open) carries `sin²θ · min(1, Δ/Δ₁)` with
//!   `Δ₁ =` [`SHARED_EDGE_FULL_JUMP`] `= 1`, a black-to-white step in linear light. It is
//!   found as the paper says, by equal segment endpoints: the piece on the left is a
//!   triangle's segment ending exactly (bitwise) at the boundary on one of its edges, the
//!   piece on the right another triangle's segment starting exactly there on one of its
//!   edges ([`crate::sample::line`] gives both triangles of an edge the identical crossing),
//!   and the two depths meet there ([`visibility::depths_meet`]), so it is one surface and
//!   not a silhouette over an edge that happens to lie behind it.
//! - Every other image edge (a silhouette, against the background or another surface; a
//!   created edge; a T-junction, where only one side's segment ends on an edge) carries
//!   `sin²θ`, the paper's rule.
//!
//! Tie cases: `Δ` exactly [`COLOR_JUMP_EPS`] is no edge; `Δ ≥ Δ₁` (also HDR jumps) a full
//! edge; a shared edge whose clipped ends differ by rounding (near-plane clipping) is not
//! found shared and counts fully. The share is continuous in `Δ` on shared edges (it tends
//! to 0 with the jump), so a faceted surface whose neighbouring faces differ little —
//! flat-shaded tessellations — no longer hands its facets' edges full say in the blend.
//! Scenes with no shared edges (single triangles, disjoint polygons) are unchanged.
//!
//! **Exactness.** Adjacent visible pieces of the same constant colour are merged before
//! filtering, so a fully covered footprint evaluates `c·(T(R) − T(−R)) = c·1` exactly.
//!
//! **Textures.** A visible piece of a textured triangle is filtered by
//! [`textured::by_cells`]: the texture read in cells of equal filter mass along the sample,
//! at several places across it, mip-mapped over each read's footprint; it is never merged
//! with its neighbours. The scanline engine's cut calls the same function. The colour jump that decides
//! whether a boundary is an image edge compares colour × texture (level 0) on both sides.
//! Untextured pieces take the same arithmetic as before, bit for bit.

use crate::accel::TriangleGrid;
use crate::blend::cubic_blend;
use crate::error::MethodError;
use crate::filter::Filter;
use crate::method::placement::{fill_surface_places, gradient_piece, Chain, EdgeExtent, Placement};
use crate::method::{Estimator, Method, MethodInfo};
use crate::sample::directed::SampleLine;
use crate::sample::line::{intersect, Axis, LineSample, Segment};
use crate::setup::ScreenTriangle;
use crate::visibility::cap::PieceCap;
use crate::visibility::{self, BoundaryKind, Visible};
use glam::{DVec2, DVec3};

pub mod directions;
pub mod textured;

/// Colour change below which a boundary is not an image edge (see the module docs).
pub const COLOR_JUMP_EPS: f64 = 1e-9;

/// The colour jump `Δ₁` at which a shared edge carries its full `sin²θ` (see the module
/// docs): a black-to-white step in linear light.
pub const SHARED_EDGE_FULL_JUMP: f64 = 1.0;

/// The share of its `sin²θ` an image edge carries in the blend (see the module docs): 1,
/// or `min(1, jump / Δ₁)` for an edge shared by two triangles of one surface. `jump` is the
/// largest channel's colour change across the edge, already above [`COLOR_JUMP_EPS`].
#[inline]
pub fn edge_share(shared: bool, jump: f64) -> f64 {
    if shared {
        (jump / SHARED_EDGE_FULL_JUMP).min(1.0)
    } else {
        1.0
    }
}

/// The filtered value of one line sample and its edge weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleResult {
    /// Filtered colour.
    pub value: DVec3,
    /// Sum of `sin²θ` over visible edges crossed.
    pub weight: f64,
}

/// Both samples of a pixel and their blend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelResult {
    /// The horizontal sample.
    pub horizontal: SampleResult,
    /// The vertical sample.
    pub vertical: SampleResult,
    /// The cubic blend of the two.
    pub value: DVec3,
}

/// Per-thread buffers.
#[derive(Debug, Default)]
pub struct Scratch {
    segments: Vec<Segment>,
    visible: Visible,
    vis: visibility::Scratch,
    /// The boundaries' places ([`LineEstimator::filter_visible`]).
    places: Vec<f64>,
}

/// Whether the boundary at `t` between segment `a` (on its left) and `b` (on its right) is
/// a shared edge of one surface, by the module docs' rule: `a` ends on an edge exactly at
/// `t`, `b` starts on an edge exactly there, and their depths meet.
#[inline]
pub fn is_shared_edge(a: &Segment, b: &Segment, t: f64) -> bool {
    a.t1 == t
        && a.edge1.is_some()
        && b.t0 == t
        && b.edge0.is_some()
        && visibility::depths_meet(a.depth(t), b.depth(t))
}

/// The registry entry of `line`.
pub const INFO: MethodInfo = MethodInfo {
    name: "line",
    syntax: "line[:N[:ORIENTATION]]",
    about: "the paper's line sampling: two perpendicular line samples, filtered exactly in 1D, blended by edge orientation",
    parse: directions::parse,
};

/// The registry entry of `line:corrected`.
pub const CORRECTED_INFO: MethodInfo = MethodInfo {
    name: "line:corrected",
    syntax: "line:corrected[:N[:ORIENTATION]]",
    about: "line sampling with each edge looked up at its distance from the pixel centre: exact for straight edges (gaussian filter only)",
    parse: |s| crate::method::exactly(s, "line:corrected", Method::LineCorrected),
};

/// Refuses a filter that `placement` cannot use (see [`Placement::accepts`]).
pub fn check_filter(
    method: Method,
    placement: Placement,
    filter: &Filter,
) -> Result<(), MethodError> {
    if placement.accepts(filter) {
        return Ok(());
    }
    Err(MethodError::NeedsRadialFilter {
        method: method.to_string(),
        filter: filter.describe(),
    })
}

/// The per-pixel line-sampling estimator over a set of screen triangles.
pub struct LineEstimator<'a> {
    tris: &'a [ScreenTriangle],
    grid: &'a TriangleGrid,
    filter: &'a Filter,
    background: DVec3,
    placement: Placement,
    /// Half-length of the samples ([`Placement::sample_half_length`]).
    half_length: f64,
    /// The filter's support radius.
    footprint: f64,
    /// The cells textured pieces are read in ([`textured::by_cells`]).
    cells: textured::Cells,
    /// The most segments a sample keeps ([`visibility::cap`]); `None`: all of them.
    cap: Option<PieceCap>,
}

impl<'a> LineEstimator<'a> {
    /// The paper's estimator over `tris`, binned in `grid` with margin at least the samples'
    /// half-length.
    pub fn new(
        tris: &'a [ScreenTriangle],
        grid: &'a TriangleGrid,
        filter: &'a Filter,
        background: DVec3,
    ) -> Self {
        Self::with_cells(tris, grid, filter, background, textured::Cells::new(filter))
    }

    /// [`Self::new`] with the filter's textured-piece cells already computed (they cost
    /// thousands of filter evaluations: a caller that builds estimators often, as the
    /// scanline engine's fallback for single samples does, computes them once).
    pub fn with_cells(
        tris: &'a [ScreenTriangle],
        grid: &'a TriangleGrid,
        filter: &'a Filter,
        background: DVec3,
        cells: textured::Cells,
    ) -> Self {
        let footprint = filter.radius();
        LineEstimator {
            tris,
            grid,
            filter,
            background,
            placement: Placement::AlongSample,
            half_length: footprint,
            footprint,
            cells,
            cap: None,
        }
    }

    /// The same estimator with at most `cap` segments kept per sample
    /// ([`visibility::cap`]); `None` keeps all (the paper's estimator).
    pub fn with_cap(self, cap: Option<PieceCap>) -> Self {
        LineEstimator { cap, ..self }
    }

    /// The same estimator with boundaries placed by `placement` (the paper's by default; see
    /// [`crate::method::placement`]), and its samples as long as the placement needs. Under
    /// [`Placement::Distance`] the filter must be radially symmetric
    /// ([`Placement::accepts`]).
    pub fn with_placement(self, placement: Placement) -> Self {
        LineEstimator {
            placement,
            half_length: placement.sample_half_length(self.footprint),
            ..self
        }
    }

    /// Half-length of the samples.
    pub fn half_length(&self) -> f64 {
        self.half_length
    }

    /// The line sample of pixel `(i, j)` along `axis`.
    pub fn sample_of(&self, i: u32, j: u32, axis: Axis) -> LineSample {
        LineSample {
            center: DVec2::new(i as f64 + 0.5, j as f64 + 0.5),
            axis,
            radius: self.half_length,
        }
    }

    /// Intersects a sample with the candidate triangles, in candidate order.
    pub fn segments(&self, s: &LineSample, candidates: &[u32], out: &mut Vec<Segment>) {
        out.clear();
        for &idx in candidates {
            let t = &self.tris[idx as usize];
            if s.may_hit(&t.bounds) {
                if let Some(seg) = intersect(t, idx, s) {
                    out.push(seg);
                }
            }
        }
    }

    /// [`Self::segments`] under a piece cap ([`visibility::cap::collect`]). Kept out of line:
    /// inlined into [`Self::sample`], it slowed the uncapped per-pixel engine by 4–11 %.
    #[inline(never)]
    fn capped_segments(
        &self,
        s: &LineSample,
        candidates: &[u32],
        cap: PieceCap,
        out: &mut Vec<Segment>,
        scratch: &mut visibility::Scratch,
    ) {
        visibility::cap::collect(self.hits(s, candidates), cap, s.radius, out, scratch);
    }

    /// The segments of a sample, in candidate order ([`Self::segments`] as an iterator, for
    /// the piece cap).
    fn hits<'s>(
        &'s self,
        s: &'s LineSample,
        candidates: &'s [u32],
    ) -> impl Iterator<Item = Segment> + 's {
        candidates.iter().filter_map(move |&idx| {
            let t = &self.tris[idx as usize];
            s.may_hit(&t.bounds).then(|| intersect(t, idx, s)).flatten()
        })
    }

    /// Evaluates one line sample.
    pub fn sample(
        &self,
        s: &LineSample,
        candidates: &[u32],
        scratch: &mut Scratch,
    ) -> SampleResult {
        let mut segs = std::mem::take(&mut scratch.segments);
        match self.cap {
            None => self.segments(s, candidates, &mut segs),
            Some(cap) => self.capped_segments(s, candidates, cap, &mut segs, &mut scratch.vis),
        }
        visibility::cull_hidden(&mut segs, s.radius, &mut scratch.vis);
        visibility::resolve(&segs, s.radius, &mut scratch.vis, &mut scratch.visible);
        let result = self.filter_visible(s, &segs, &scratch.visible, &mut scratch.places);
        scratch.segments = segs;
        result
    }

    /// Colour (constant part at the sample centre, slope along the sample) of a piece.
    fn piece_color(&self, s: &impl SampleLine, seg: Option<&Segment>) -> (DVec3, DVec3) {
        match seg {
            None => (self.background, DVec3::ZERO),
            Some(seg) => {
                let plane = &self.tris[seg.tri as usize].color;
                let c = s.center();
                (plane.at(c.x, c.y), s.color_slope(plane))
            }
        }
    }

    /// Filters the visible pieces and sums the edge weights.
    ///
    /// Each boundary between pieces is looked up in the filter table at its place
    /// ([`crate::method::placement`]): its position along the sample, or under
    /// [`Placement::Distance`] its distance from the pixel centre for an image edge, and for
    /// a boundary inside one surface of continuous colour the place its position has on the
    /// affine map between the places of the image edges (or sample ends) around it
    /// ([`fill_surface_places`]). The scanline engine's cut ([`crate::engine::scanline`])
    /// repeats this number for number. Any [`SampleLine`] is filtered so: the axis
    /// samples, and the directed samples of [`directions`]. `places` is a buffer.
    pub fn filter_visible(
        &self,
        s: &impl SampleLine,
        segs: &[Segment],
        vis: &Visible,
        places: &mut Vec<f64>,
    ) -> SampleResult {
        let weight = self.place_boundaries(s, segs, vis, places);
        SampleResult {
            value: self.integrate_pieces(s, segs, vis, places),
            weight,
        }
    }

    /// Places every boundary (`places[k]` after piece `k`, with the sample's ends: `places`
    /// has one more entry than there are pieces) and sums the weights of the image edges
    /// placed inside the support.
    fn place_boundaries(
        &self,
        s: &impl SampleLine,
        segs: &[Segment],
        vis: &Visible,
        places: &mut Vec<f64>,
    ) -> f64 {
        let r = s.radius();
        let mut weight = 0.0;
        let mut chain = Chain::new(r);
        places.clear();
        places.push(-r);
        let mut surface = false;
        for k in 0..vis.pieces.len() {
            let Some(b) = vis.boundaries.get(k) else {
                places.push(r);
                break;
            };
            let (sin2, share, jumps) = self.boundary_edge(s, segs, k, b.as_ref(), vis);
            if !jumps && self.placement == Placement::Distance {
                // A boundary inside a surface is marked, to be placed on the surface's map
                // once the image edge after it is placed (it does not move the chain).
                surface = true;
                places.push(f64::NAN);
                continue;
            }
            let e = self.boundary_extent(s, segs, b.as_ref(), sin2, jumps);
            let place = self
                .placement
                .place(vis.pieces[k].t1, &e, self.footprint, &mut chain);
            if jumps && self.placement.counts(place, self.footprint) {
                weight += sin2 * share;
            }
            places.push(place);
        }
        if surface {
            let position = |k: usize| if k == 0 { -r } else { vis.pieces[k - 1].t1 };
            fill_surface_places(places, position);
        }
        weight
    }

    /// The pieces' filtered colours between the places of [`Self::place_boundaries`].
    fn integrate_pieces(
        &self,
        s: &impl SampleLine,
        segs: &[Segment],
        vis: &Visible,
        places: &[f64],
    ) -> DVec3 {
        let f = self.filter;
        let non_negative = f.is_non_negative();
        let mut value = DVec3::ZERO;
        // A run of merged pieces of one constant colour: (start place, colour).
        let mut run: Option<(f64, DVec3)> = None;
        for (k, p) in vis.pieces.iter().enumerate() {
            let (c0, c1) = self.piece_color(s, p.seg.map(|q| &segs[q]));
            let (t0, t1) = (places[k], places[k + 1]);
            let tri = p.seg.map(|q| &self.tris[segs[q].tri as usize]);
            if let Some(tex) = tri.and_then(|t| t.tex.as_deref()) {
                // A textured piece: its texture read over the footprint (`textured`).
                if let Some((start, c)) = run.take() {
                    value += c * (f.cdf(t0) - f.cdf(start));
                }
                // The texture and colour are read at the piece's positions, its places
                // mapped onto them (`textured`'s module docs).
                let span = textured::PieceSpan {
                    center: s.center(),
                    unit: s.unit(),
                    places: (t0, t1),
                    positions: (p.t0, p.t1),
                };
                let tri = tri.expect("a texture is a triangle's");
                let (surface, colour) = ((tex, &tri.edges), (&tri.color, (c0, c1)));
                value += textured::by_cells(f, &self.cells, surface, &span, colour);
            } else if c1 == DVec3::ZERO {
                match run {
                    Some((_, c)) if c == c0 => {}
                    Some((start, c)) => {
                        value += c * (f.cdf(t0) - f.cdf(start));
                        run = Some((t0, c0));
                    }
                    None => run = Some((t0, c0)),
                }
            } else {
                if let Some((start, c)) = run.take() {
                    value += c * (f.cdf(t0) - f.cdf(start));
                }
                let plane = &tri.expect("a gradient is a triangle's").color;
                let mass = (f.cdf(t1) - f.cdf(t0), f.moment(t1) - f.moment(t0));
                let piece = ((t0, t1), (p.t0, p.t1));
                value += gradient_piece((c0, c1), mass, piece, plane, non_negative);
            }
        }
        if let Some((start, c)) = run {
            value += c * (f.cdf(s.radius()) - f.cdf(start));
        }
        value
    }

    /// The boundary after piece `k`: `sin²θ` against the sample (0 when it has no edge),
    /// its share of the weight ([`edge_share`]), and whether the colour jumps across it,
    /// i.e. whether it is an edge of the image.
    fn boundary_edge(
        &self,
        s: &impl SampleLine,
        segs: &[Segment],
        k: usize,
        b: Option<&visibility::Boundary>,
        vis: &Visible,
    ) -> (f64, f64, bool) {
        let Some(b) = b else { return (0.0, 0.0, false) };
        let (l, r) = (&vis.pieces[k], &vis.pieces[k + 1]);
        let colour_at = |seg: Option<usize>| {
            let (c0, c1) = self.piece_color(s, seg.map(|q| &segs[q]));
            let c = c0 + c1 * b.t;
            // A textured surface's colour there includes its texture (level 0).
            match seg.and_then(|q| self.tris[segs[q].tri as usize].tex.as_deref()) {
                None => c,
                Some(tex) => {
                    let x = s.center() + s.unit() * b.t;
                    c * tex.sample(x.x, x.y)
                }
            }
        };
        let jump = (colour_at(l.seg) - colour_at(r.seg)).abs().max_element();
        if jump <= COLOR_JUMP_EPS {
            return (0.0, 0.0, false);
        }
        let shared = match (l.seg, r.seg) {
            (Some(a), Some(c)) => is_shared_edge(&segs[a], &segs[c], b.t),
            _ => false,
        };
        (
            self.boundary_sin2(s, segs, b.kind),
            edge_share(shared, jump),
            true,
        )
    }

    /// What placement needs of a boundary: the triangle edge it lies on and where that edge
    /// crosses the sample (a created edge has no tracked extent).
    fn boundary_extent(
        &self,
        s: &impl SampleLine,
        segs: &[Segment],
        b: Option<&visibility::Boundary>,
        sin2: f64,
        jumps: bool,
    ) -> EdgeExtent {
        self.placement.extent(sin2, jumps, s.unit(), || {
            let ends = b.and_then(|b| match b.kind {
                BoundaryKind::Edge { seg, edge } => {
                    Some(self.tris[segs[seg].tri as usize].edge_ends(edge))
                }
                BoundaryKind::Created { .. } => None,
            });
            let crossing = s.center() + s.unit() * b.map_or(0.0, |b| b.t);
            (ends, crossing)
        })
    }

    /// `sin²θ` between the sample axis and the boundary's direction in the image.
    fn boundary_sin2(&self, s: &impl SampleLine, segs: &[Segment], kind: BoundaryKind) -> f64 {
        let tri = |seg: usize| &self.tris[segs[seg].tri as usize];
        match kind {
            BoundaryKind::Edge { seg, edge } => s.edge_sin2(&tri(seg).edges[edge as usize]),
            BoundaryKind::Created { a, b } => s.created_sin2(tri(a), tri(b)),
        }
    }

    /// Both samples of pixel `(i, j)` and their blend.
    pub fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> PixelResult {
        self.pixel_of(i, j, self.grid.candidates(i, j), scratch)
    }

    /// [`Self::pixel`] over the triangles `candidates` (which must include every triangle
    /// that meets the pixel's samples) rather than the grid's list.
    pub fn pixel_of(
        &self,
        i: u32,
        j: u32,
        candidates: &[u32],
        scratch: &mut Scratch,
    ) -> PixelResult {
        let horizontal = self.sample(&self.sample_of(i, j, Axis::Horizontal), candidates, scratch);
        let vertical = self.sample(&self.sample_of(i, j, Axis::Vertical), candidates, scratch);
        let value = cubic_blend(
            horizontal.value,
            vertical.value,
            horizontal.weight,
            vertical.weight,
        );
        PixelResult {
            horizontal,
            vertical,
            value,
        }
    }
}

impl Estimator for LineEstimator<'_> {
    type Scratch = Scratch;
    #[inline]
    fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> DVec3 {
        LineEstimator::pixel(self, i, j, scratch).value
    }
}

#[cfg(test)]
mod tests;
