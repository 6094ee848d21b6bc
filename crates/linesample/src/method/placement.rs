//! Where a line sample looks up its visible boundaries in the filter table.
//!
//! **The paper's estimator** ([`Placement::AlongSample`], Jones & Perry §2, Fig. 3) looks a
//! boundary up at its position `t` along the sample: a visible piece `[t₀, t₁]` of colour `c`
//! contributes `c·(T(t₁) − T(t₀))`, with `T` the summed-area table of the filter's marginal.
//! For an edge perpendicular to the sample that is the exact filtered value, but an edge at
//! angle `θ` to the sample crosses it at `t = d / sin θ`, where `d` is the edge's distance
//! from the pixel centre, so the sample sees it `1 / sin θ` times too sharp. That is the
//! paper's Fig. 4 error (0.09 at 45°, [`crate::study`]) and the Moiré it reports near 45°
//! edges (§4.2, "effectively narrower filter").
//!
//! **Distance placement** ([`Placement::Distance`], ours, `line:corrected`) looks each edge
//! boundary up at `t·sin θ` instead: the signed distance from the pixel centre to the edge's
//! line. For a filter that is radially symmetric, the filter's integral over a half-plane
//! depends only on the distance `d` of its boundary from the centre, and it is the marginal's
//! `T(d)` (integrate first along the boundary: that is the marginal in the normal direction,
//! which is the same marginal in every direction). So one straight edge, at any angle, is
//! filtered **exactly** by either sample, and by their blend; the tests check it against the
//! analytic method over a sweep of angles. Pieces still telescope (each boundary has one
//! place, the sample's ends stay put), so a fully covered footprint still sums to exactly
//! its colour.
//!
//! Rules, each with its reason:
//! - Only boundaries across which the colour jumps (an edge of the image) move. A shared edge
//!   inside one surface of continuous colour is not an edge of the image, and moving it would
//!   only shift where two colour planes split the footprint.
//! - **Longer samples.** A sample of half-length `R` meets an edge at angle `θ` only while
//!   `d < R·sin θ`; at 45° it would miss edges at `R/√2 < d < R`, and the value would jump
//!   by the filter's mass beyond `R/√2` (0.044 for the paper's filter) when the edge enters
//!   the sample. So samples are `L = R·√2` long each way ([`Placement::sample_half_length`]): an edge with
//!   `sin θ ≥ 1/√2` is met wherever `d < R`, and enters the sample at a place `≥ R`, where
//!   `T` is already 0 or 1 (continuous).
//! - **Weights** are the paper's `sin²θ`, counted while the edge is placed inside the
//!   filter's support (`|place| < R`; the longer samples also meet edges beyond it, which do
//!   not touch the pixel, and an edge placed behind a nearer one adds nothing either). A
//!   sample that meets an edge filters it exactly, and one that does not gets no weight
//!   from it, so one straight edge is exact whatever the blend, and the value stays
//!   continuous as the edge enters a sample (both samples are exact at that moment). An
//!   earlier weighting, `max(0, sin²θ − cos²θ)`, which gave each edge to one sample only,
//!   was measured and dropped: near 45° both weights vanish and their ratio flips with
//!   rounding, and at a 45° checker vertex, where the samples disagree, the pixel jumped by
//!   0.92 in one frame (`temporal-study builtin:checker-45`). The cubic blend is the paper's.
//! - **Short edges.** The distance assumes an edge that crosses the whole footprint. Where a
//!   vertex lies inside it, the place moves back towards the paper's `t` with the fraction
//!   `c` of the footprint's chord that the edge covers: scale `1 − (1 − sin θ)·c⁴`. Without
//!   it a sample nearly parallel to a thin wedge that enters its tip saw half the filter
//!   covered (the comb's teeth: one pixel read 0.50 where the paper's estimator reads 0.13,
//!   and flicker on `comb-slide` was 3.5× the paper's). Measured when the exponent was
//!   chosen (before the weights counted by place), `temporal-study` flicker F
//!   (and RMSE of Fig. 5 at 256²) for the exponent 2 / 4 / 8: `comb-slide` 0.00257 /
//!   0.00215 / 0.00195 (paper 0.00188), `checker-45` 0.00838 / 0.00894 / 0.00944 (paper
//!   0.01021), `starburst-rotate` 0.00623 / 0.00622 / 0.00628 (paper 0.00788), Fig. 5
//!   0.00574 / 0.00615 / 0.00647 (paper 0.02037): 4 is the middle of that trade.
//! - **Inside a surface** (boundaries across which the colour does not jump: the shared
//!   edges of a smooth mesh), a boundary is placed on the affine map from the surface's
//!   positions `[a, b]` between the image edges (or sample ends) around it onto their places
//!   `[p_a, p_b]` ([`surface_place`]), so that each piece of the surface keeps its share of
//!   the surface's filter mass and a piece's places stand for its own positions. Placing
//!   them all at the last image edge's place (as this crate first did) gave the surface's
//!   whole mass to its last piece, whose colour plane was then read over the positions of
//!   all the others: across a smooth surface the planes nearly agree, but a sliver at the
//!   surface's silhouette extrapolated its steep plane over the surface (issue 29: 856 on a
//!   scanned sphere of colours below 0.9). With the map, `line:corrected` on a smooth torus
//!   went from max error 0.96 / RMSE 0.0099 against `analytic` to 0.040 / 0.0012.
//! - Places are kept non-decreasing along the sample (`max` with the previous place). Two
//!   edges at different angles can otherwise swap order (a near-perpendicular edge at
//!   `t = 0.5` and a shallow one at `t = 1` but distance 0.3), and the piece between would get
//!   a negative weight; with the `max` it gets weight 0, and weights stay in `[0, 1]`.
//! - A colour that varies linearly along a piece is read where the piece **is**
//!   ([`gradient_piece`]): the piece adds `ΔT·c(p)`, its filter mass times its colour at one
//!   position `p` of the piece, the centroid of the filter's mass over its places (`ΔM/ΔT`)
//!   clamped to its positions. Under the paper's placement places are positions and this is
//!   the exact `c₀·ΔT + c₁·ΔM`. Distance placement moves places away from positions, and
//!   the plane read at a place is the plane where the triangle is not: a sliver seen edge-on
//!   at a silhouette, whose colour gradient is steep, read 0.96 past a torus of colours in
//!   `[0, 0.9]`, and 22 on a scanned mesh of colours `≤ 1` (issue 29). Read inside the
//!   piece, every filtered value is a mean of the colours of its footprint.
//! - Only radially symmetric filters (support [`Disk`](crate::filter::Support::Disk): the
//!   paper's Gaussian) are accepted: a separable filter's half-plane integral depends on the
//!   edge's angle as well as its distance, so there is nothing exact to place the boundary at.
//!
//! What remains of the paper's failure cases is what one straight edge does not describe:
//! corners and vertices inside the footprint, sub-pixel triangles.

use crate::filter::{Filter, Support};
use crate::num;
use crate::setup::ColorPlane;
use glam::{DVec2, DVec3};

/// The filtered value of a visible piece of a triangle whose colour along the sample is
/// `c0 + c1·t` at position `t` (`c0` the plane at the sample's centre, `c1` its slope along
/// the sample), between the places `(τ₀, τ₁)` and at the positions `(a, b)` of `piece`, with
/// `(dt, dm) = (T(τ₁) − T(τ₀), M(τ₁) − M(τ₀))` the filter table's mass and first moment
/// between the places (see the module docs).
///
/// The piece's places stand for its positions on the affine map `[τ₀, τ₁] → [a, b]`, so
/// `∫_{τ₀}^{τ₁} c(a + (τ − τ₀)·k)·m(τ) dτ` with `k = (b − a)/(τ₁ − τ₀)`, which is
/// `dt·c(p)` with `p = a + (ū − τ₀)·k` and `ū = dm/dt`, the centroid of the filter's mass
/// between the places (the integrand is affine in `τ`). For a non-negative filter
/// (`non_negative`) `ū` lies in `[τ₀, τ₁]`, so `p` in `[a, b]`: `p` is clamped there and
/// `c(p)` to the plane's vertex colours ([`ColorPlane::clamp`]), which changes only
/// rounding (which a sliver's steep plane, read from the sample's centre, makes large).
/// Where places are positions (the paper's placement) `p = ū` and the value is
/// `c0·dt + c1·dm`, Jones & Perry §2 with the first moment for the gradient. A signed
/// filter, never distance-placed ([`Placement::accepts`]), takes `c0·dt + c1·dm` as it is:
/// its centroid may leave the piece.
#[inline]
pub fn gradient_piece(
    (c0, c1): (DVec3, DVec3),
    (dt, dm): (f64, f64),
    ((t0, t1), (a, b)): ((f64, f64), (f64, f64)),
    plane: &ColorPlane,
    non_negative: bool,
) -> DVec3 {
    if !non_negative {
        return c0 * dt + c1 * dm;
    }
    if dt <= 0.0 {
        return DVec3::ZERO;
    }
    let p = position_of(dm / dt, (t0, t1), (a, b));
    plane.clamp(c0 + c1 * num::min(num::max(p, a), b)) * dt
}

/// The position along the sample that place `tau` of a piece stands for: the affine map
/// from its places `(t0, t1)` onto its positions `(a, b)`, the identity (bit for bit) where
/// they are the same, the positions' midpoint for a piece of no width in places.
#[inline]
pub fn position_of(tau: f64, (t0, t1): (f64, f64), (a, b): (f64, f64)) -> f64 {
    if (t0, t1) == (a, b) {
        return tau;
    }
    let s = if t1 > t0 { (tau - t0) / (t1 - t0) } else { 0.5 };
    a + (b - a) * s
}

/// Where a line sample's boundaries are looked up in the filter table (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Placement {
    /// At their position along the sample: the paper's estimator.
    #[default]
    AlongSample,
    /// At their distance from the pixel centre: exact for every straight edge.
    Distance,
}

/// Exponent of the edge's coverage of the footprint's chord in the effective scale (see
/// [`Placement::place`]).
pub const COVERAGE_POWER: i32 = 4;

/// What placement needs to know of the boundary's edge: its `sin θ` against the sample and
/// where the edge segment lies along its own line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeExtent {
    /// `sin θ` against the sample, 1 under the paper's placement, negative where the colour
    /// does not jump (not an edge of the image).
    pub scale: f64,
    /// `a·u`: the cosine between the sample's axis `a` and the edge's unit direction `u`.
    pub along: f64,
    /// The edge's two ends as positions along `u` from the point where it crosses the
    /// sample, `lo ≤ hi` (infinite for a created edge, whose extent is not tracked).
    pub lo: f64,
    /// See [`EdgeExtent::lo`].
    pub hi: f64,
    /// Whether the edge is known to cover the footprint's chord for every sample that can
    /// place it ([`EdgeExtent::covering_within`]), so that placement skips
    /// [`EdgeExtent::coverage`], which would give 1.
    pub covers: bool,
}

impl EdgeExtent {
    /// A boundary that is not an edge of the image.
    pub const NOT_AN_EDGE: EdgeExtent = EdgeExtent {
        scale: -1.0,
        along: 0.0,
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
        covers: true,
    };

    /// An edge of unknown extent (taken as crossing the whole footprint).
    pub fn unbounded(scale: f64) -> Self {
        EdgeExtent {
            scale,
            ..EdgeExtent::NOT_AN_EDGE
        }
    }

    /// The edge segment `ends`, whose `sin²θ` against the sample is `sin2`, crossing a
    /// sample of unit direction `axis` at `crossing`. `sin θ` is `|u × a|` of the edge's unit
    /// direction `u` (one square root for both; equal to `√sin2` up to rounding).
    pub fn segment(sin2: f64, axis: DVec2, crossing: DVec2, ends: [DVec2; 2]) -> Self {
        let d = ends[1] - ends[0];
        let len = d.length();
        if len.is_nan() || len <= 0.0 {
            return EdgeExtent::unbounded(sin2.sqrt());
        }
        let u = d / len;
        let (a, b) = ((ends[0] - crossing).dot(u), (ends[1] - crossing).dot(u));
        EdgeExtent {
            scale: u.perp_dot(axis).abs(),
            along: axis.dot(u),
            lo: num::min(a, b),
            hi: num::max(a, b),
            covers: false,
        }
    }

    /// This extent, marked [`covers`](EdgeExtent::covers) if [`EdgeExtent::coverage`] is 1
    /// wherever the boundary lies at most `reach` from a sample's centre, for a filter of
    /// radius `footprint`. The foot of the centre is then within `reach·|along|` of the
    /// crossing, so its chord lies within `reach·|along| + R` of it (the rounded products and
    /// sums are monotonic, so `coverage`'s own test passes too). The scanline engine marks
    /// each boundary once per line with the sample's half-length: most edges are long, and
    /// their places then cost a product.
    pub fn covering_within(mut self, reach: f64, footprint: f64) -> Self {
        let half = reach * self.along.abs() + footprint;
        self.covers = self.lo <= -half && self.hi >= half;
        self
    }

    /// The fraction of the chord that the filter's disk (radius `footprint`) cuts from the
    /// edge's line which the edge segment covers, for a boundary at `t` from the centre.
    /// The foot of the centre on the line is at `−t·along` from the crossing point, the
    /// chord's half-length is `√(R² − d²)` with `d = t·sin θ`. 1 where the line misses the
    /// disk (then the place is outside it whatever the scale).
    #[inline]
    pub fn coverage(&self, t: f64, footprint: f64) -> f64 {
        let foot = -t * self.along;
        // The chord lies within `foot ± R`: an edge that long covers it (most edges, and
        // every created edge), without the square root.
        if self.lo <= foot - footprint && self.hi >= foot + footprint {
            return 1.0;
        }
        let d = t * self.scale;
        let h2 = footprint * footprint - d * d;
        if h2.is_nan() || h2 <= 0.0 {
            return 1.0;
        }
        let h = h2.sqrt();
        let covered = (foot + h).min(self.hi) - (foot - h).max(self.lo);
        (covered / (2.0 * h)).clamp(0.0, 1.0)
    }
}

/// The place of a boundary at position `t` inside one surface of continuous colour, between
/// the image edges (or sample ends) at positions `a < t < b` placed at `pa ≤ pb`: the affine
/// map from `[a, b]` onto `[pa, pb]`, clamped into `[pa, pb]` (see the module docs).
/// Degenerate `a = b` gives `pa`.
#[inline]
pub fn surface_place(t: f64, (a, pa): (f64, f64), (b, pb): (f64, f64)) -> f64 {
    let span = b - a;
    if span <= 0.0 {
        return pa;
    }
    num::min(num::max(pa + (t - a) * ((pb - pa) / span), pa), pb)
}

/// Places the boundaries marked `NaN` in `places` (those inside a surface of continuous
/// colour, under [`Placement::Distance`]) by [`surface_place`] between the unmarked places
/// around them; `position(k)` is the position of the boundary of `places[k]`. The first and
/// last entries (the sample's ends) are never marked.
pub fn fill_surface_places(places: &mut [f64], position: impl Fn(usize) -> f64) {
    let mut k = 1;
    while k < places.len() {
        if !places[k].is_nan() {
            k += 1;
            continue;
        }
        let a = k - 1;
        let b = (k..places.len())
            .find(|&m| !places[m].is_nan())
            .expect("the sample's end is placed");
        let (from, to) = ((position(a), places[a]), (position(b), places[b]));
        for (m, place) in places[k..b].iter_mut().enumerate() {
            *place = surface_place(position(k + m), from, to);
        }
        k = b + 1;
    }
}

/// The last image edge placed along a sample: its position and its place (the sample's start
/// `(−r, −r)` before the first).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chain {
    t: f64,
    place: f64,
    start: f64,
}

impl Chain {
    /// Records an image edge at `t` known to be placed at or before `−footprint` without
    /// placing it: [`Placement::place`] would place it at exactly `−footprint`.
    #[inline]
    pub fn pass_outside(&mut self, t: f64, footprint: f64) {
        (self.t, self.place) = (t, -footprint);
    }

    /// The place of the last image edge (the sample's start before the first).
    #[inline]
    pub fn place(&self) -> f64 {
        self.place
    }

    /// The last image edge's position and place (the sample's start before the first): where
    /// the surface after it begins, for [`surface_place`].
    #[inline]
    pub fn last(&self) -> (f64, f64) {
        (self.t, self.place)
    }

    /// The chain of a sample of half-length `r`.
    #[inline]
    pub fn new(r: f64) -> Self {
        Chain {
            t: -r,
            place: -r,
            start: -r,
        }
    }
}

impl Placement {
    /// What placement needs of a boundary whose `sin²θ` against the sample is `sin2`, across
    /// which the colour jumps or not, on a sample of unit direction `axis`. `edge` gives the
    /// edge segment's ends (`None` for a created edge) and the point where it crosses the
    /// sample; it is called only under [`Placement::Distance`], the one placement that reads
    /// them, so the paper's estimator pays nothing for it.
    #[inline]
    pub fn extent(
        self,
        sin2: f64,
        colour_jumps: bool,
        axis: DVec2,
        edge: impl FnOnce() -> (Option<[DVec2; 2]>, DVec2),
    ) -> EdgeExtent {
        match self {
            _ if !colour_jumps => EdgeExtent::NOT_AN_EDGE,
            Placement::AlongSample => EdgeExtent::unbounded(1.0),
            Placement::Distance => match edge() {
                (None, _) => EdgeExtent::unbounded(sin2.sqrt()),
                (Some(ends), crossing) => EdgeExtent::segment(sin2, axis, crossing, ends),
            },
        }
    }

    /// The place of the next boundary along the sample, at `t` on the edge `e`, in a sample
    /// whose filter has footprint radius `footprint`:
    /// - the paper's placement: `t` itself;
    /// - [`Placement::Distance`], an image edge: `t·s`, with the effective scale
    ///   `s = 1 − (1 − sin θ)·c⁴` and `c` the edge's [`EdgeExtent::coverage`] of the
    ///   footprint's chord. The distance is exact for an edge that crosses the whole
    ///   footprint (`c = 1`); where a vertex lies inside it (the tip of a thin wedge that a
    ///   sample nearly parallel to it enters), the infinite line the distance assumes is not
    ///   there, and the place returns smoothly to the paper's `t`. The place is kept at least
    ///   the last image edge's place (places never go back) and, after a first image edge,
    ///   at most that place plus the distance travelled since it along the sample: a stretch
    ///   of sample is never placed wider than it is, so that a crack of a few ulps between
    ///   two edges at different angles (the seam of two tiles at a corner on the sample)
    ///   keeps its few ulps instead of the filter mass between the two edges' distances.
    ///   Places before `−R` are `−R` (the table is 0 there either way);
    /// - [`Placement::Distance`], not an image edge: the last image edge's place, without
    ///   moving the chain (so that it is neither a floor nor a cap for the image edges after
    ///   it). The estimators replace it by its place on its surface's affine map
    ///   ([`surface_place`]) once the image edge after it is placed.
    #[inline]
    pub fn place(self, t: f64, e: &EdgeExtent, footprint: f64, chain: &mut Chain) -> f64 {
        match self {
            Placement::AlongSample => t,
            Placement::Distance if e.scale < 0.0 => chain.place,
            Placement::Distance => {
                // A full chord gives `sin θ` itself (`1 − (1 − s)·1` would round); so does a
                // perpendicular edge at any coverage.
                let s = if e.covers || e.scale == 1.0 {
                    e.scale
                } else {
                    let c = e.coverage(t, footprint);
                    if c == 1.0 {
                        e.scale
                    } else {
                        1.0 - (1.0 - e.scale) * c.powi(COVERAGE_POWER)
                    }
                };
                let mut p = num::max(t * s, chain.place);
                if chain.t > chain.start {
                    // Where the places have followed the positions so far (the last place is
                    // its own position), the cap is the position itself, exactly: the sum
                    // rounds, and an edge at exactly `±R` was then placed an ulp inside the
                    // support or not by the rounding of an earlier crossing, which the two
                    // engines compute differently (their weights differed by 1).
                    let cap = if chain.place == chain.t {
                        t
                    } else {
                        chain.place + (t - chain.t)
                    };
                    p = num::min(p, cap);
                }
                // Every table value before `−R` is 0: places there are all `−R`, which lets
                // the scanline cut pass such boundaries without placing them
                // (`Chain::pass_outside`).
                let p = num::max(p, -footprint);
                (chain.t, chain.place) = (t, p);
                p
            }
        }
    }

    /// Whether a boundary placed at `place` counts towards its sample's weight, for a filter
    /// of footprint radius `footprint`: always inside the paper's samples (which are the
    /// footprint), and while it is placed inside the filter's support under
    /// [`Placement::Distance`]. Places never go back, so once one is at `R` or beyond,
    /// nothing after it adds value or weight (the scanline cut stops there).
    #[inline]
    pub fn counts(self, place: f64, footprint: f64) -> bool {
        match self {
            Placement::AlongSample => true,
            Placement::Distance => place.abs() < footprint,
        }
    }

    /// The half-length of this placement's line samples for a filter of support radius
    /// `footprint`: the footprint itself, or under [`Placement::Distance`] `√2` times longer
    /// (see the module docs, "Longer samples").
    #[inline]
    pub fn sample_half_length(self, footprint: f64) -> f64 {
        match self {
            Placement::AlongSample => footprint,
            Placement::Distance => footprint * std::f64::consts::SQRT_2,
        }
    }

    /// Whether this placement can use `filter`: any under [`Placement::AlongSample`], only a
    /// radially symmetric one (support [`Support::Disk`], the Gaussian) under
    /// [`Placement::Distance`] (see the module docs).
    pub fn accepts(self, filter: &Filter) -> bool {
        match self {
            Placement::AlongSample => true,
            Placement::Distance => filter.support() == Support::Disk,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: f64 = 1.0;

    /// A long edge (covering every footprint) with `sin θ = scale`.
    fn long(scale: f64) -> EdgeExtent {
        EdgeExtent::unbounded(scale)
    }

    #[test]
    fn the_papers_placement_keeps_every_position() {
        let p = Placement::AlongSample;
        let mut chain = Chain::new(R);
        for (t, jumps) in [(-0.75, true), (0.0, false), (0.3, true), (0.99, true)] {
            let e = p.extent(0.5, jumps, DVec2::X, || unreachable!("not read"));
            assert_eq!(p.place(t, &e, R, &mut chain), t);
        }
    }

    #[test]
    fn distance_moves_image_edges_only() {
        let d = Placement::Distance;
        // A 45° edge: sin²θ = ½, the distance is t/√2.
        let e = d.extent(0.5, true, DVec2::X, || (None, DVec2::ZERO));
        let p = d.place(0.6, &e, R, &mut Chain::new(R));
        assert!((p - 0.6 / 2f64.sqrt()).abs() < 1e-15);
        // An edge along the sample passes through the centre: distance 0.
        assert_eq!(d.place(0.8, &long(0.0), R, &mut Chain::new(R)), 0.0);
        let not = d.extent(0.5, false, DVec2::X, || unreachable!("not read"));
        assert_eq!(not, EdgeExtent::NOT_AN_EDGE);
    }

    #[test]
    fn boundaries_that_are_not_edges_neither_move_nor_constrain_edges() {
        // A 45° edge at 0.2, a seam of one colour at 0.5, a 45° edge at 0.6: the second edge
        // is at its distance, as if the seam were not there.
        let d = Placement::Distance;
        let mut chain = Chain::new(R);
        let s = 0.5f64.sqrt();
        let first = d.place(0.2, &long(s), R, &mut chain);
        assert_eq!(d.place(0.5, &EdgeExtent::NOT_AN_EDGE, R, &mut chain), first);
        let second = d.place(0.6, &long(s), R, &mut chain);
        assert!((second - 0.6 * s).abs() < 1e-15, "{second}");
    }

    #[test]
    fn places_never_go_back() {
        // A perpendicular edge at 0.5, then a shallow one at 1.0 whose distance is 0.3.
        let d = Placement::Distance;
        let mut chain = Chain::new(R);
        let first = d.place(0.5, &long(1.0), R, &mut chain);
        assert_eq!(d.place(1.0, &long(0.3), R, &mut chain), first);
    }

    #[test]
    fn a_stretch_is_never_placed_wider_than_it_is() {
        // Two ulps between edges at distances 0.0237 and 0.0233 (scales 0.0237, 0.0233).
        let d = Placement::Distance;
        let (t0, t1) = (-1.0000000000000009, -1.0000000000000007);
        let mut chain = Chain::new(1.5);
        let p0 = d.place(t0, &long(0.0237), R, &mut chain);
        let p1 = d.place(t1, &long(0.0233), R, &mut chain);
        assert!(p1 - p0 <= t1 - t0 + 1e-17, "{p0} {p1}");
    }

    #[test]
    fn a_place_that_follows_the_sample_stays_exact() {
        // A perpendicular edge at −1 puts the chain on the sample; a created edge at `t`
        // (scale 0.98) is capped at its own position; a perpendicular edge at exactly `R`
        // is then placed at `R`, outside the support, however the sum `t + (R − t)` rounds
        // (here to `R − ulp`: the engines round `t` differently and disagreed on its weight).
        let d = Placement::Distance;
        let mut chain = Chain::new(R * std::f64::consts::SQRT_2);
        assert_eq!(d.place(-1.0, &long(1.0), R, &mut chain), -1.0);
        let t = -0.25389482569907706;
        assert_eq!(d.place(t, &long(0.9847169363013591), R, &mut chain), t);
        let p = d.place(1.0, &long(1.0), R, &mut chain);
        assert_eq!(p, R);
        assert!(!d.counts(p, R));
    }

    #[test]
    fn coverage_is_the_covered_fraction_of_the_chord() {
        // A vertical edge x = 0.6 from y = 0 down to y = 5, met by the horizontal sample
        // through the centre (0, 0): the chord is y ∈ [−0.8, 0.8], half of it covered.
        let (axis, crossing) = (DVec2::X, DVec2::new(0.6, 0.0));
        let ends = [DVec2::new(0.6, 0.0), DVec2::new(0.6, 5.0)];
        let e = EdgeExtent::segment(1.0, axis, crossing, ends);
        assert_eq!(e.scale, 1.0);
        assert!((e.coverage(0.6, R) - 0.5).abs() < 1e-15);
        // Reversed, and longer both ways: all of it.
        let e = EdgeExtent::segment(1.0, axis, crossing, [ends[1], DVec2::new(0.6, -3.0)]);
        assert_eq!(e.coverage(0.6, R), 1.0);
        // A 45° edge from the crossing point (0.6, 0) towards (1.6, 1): the foot of the centre
        // is at −0.3√2 along it, the chord half-length √(1 − 0.18); covered from 0 to its end.
        let ends = [crossing, DVec2::new(1.6, 1.0)];
        let e = EdgeExtent::segment(0.5, axis, crossing, ends);
        assert!((e.scale - 0.5f64.sqrt()).abs() < 1e-15);
        let (foot, h) = (-0.3 * 2f64.sqrt(), (1.0f64 - 0.18).sqrt());
        let expected = (foot + h) / (2.0 * h);
        assert!((e.coverage(0.6, R) - expected).abs() < 1e-15);
    }

    #[test]
    fn a_short_edge_is_placed_between_the_papers_place_and_its_distance() {
        let d = Placement::Distance;
        let (axis, crossing) = (DVec2::X, DVec2::new(0.6, 0.0));
        let ends = [crossing, DVec2::new(1.6, 1.0)];
        let e = d.extent(0.5, true, axis, || (Some(ends), crossing));
        let p = d.place(0.6, &e, R, &mut Chain::new(R));
        assert!(0.6 * 0.5f64.sqrt() < p && p < 0.6, "{p}");
    }

    #[test]
    fn an_edge_marked_covering_is_placed_as_its_coverage_would_place_it() {
        // A 30° edge through (0.4, 0) and a sample of half-length √2 along x: marked when it
        // is long enough for every place the sample can give it, and then placed exactly as
        // the unmarked extent is.
        let (axis, crossing) = (DVec2::X, DVec2::new(0.4, 0.0));
        let u = DVec2::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
        let sin2 = u.y * u.y;
        let reach = std::f64::consts::SQRT_2;
        let need = reach * u.x + R; // the chord's farthest point from the crossing
        for (len, marked) in [(need * 1.01, true), (need * 0.99, false), (0.3, false)] {
            let ends = [crossing - u * len, crossing + u * len];
            let plain = EdgeExtent::segment(sin2, axis, crossing, ends);
            let e = plain.covering_within(reach, R);
            assert_eq!(e.covers, marked, "half-length {len}");
            for k in -20..=20 {
                let t = reach * k as f64 / 20.0;
                let d = Placement::Distance;
                let (mut a, mut b) = (Chain::new(reach), Chain::new(reach));
                assert_eq!(
                    d.place(t, &e, R, &mut a),
                    d.place(t, &plain, R, &mut b),
                    "{t}"
                );
            }
        }
    }

    #[test]
    fn edges_count_while_they_pass_through_the_filters_disk() {
        let d = Placement::Distance;
        assert!(d.counts(0.72, R) && !d.counts(1.04, R) && !d.counts(-1.0, R));
        assert!(Placement::AlongSample.counts(1.3, R));
    }
}
