//! Each pixel's line sample cut out of its line's visible spans, filtered and weighed.
//!
//! The sample of the pixel centred at `c` along the line is `[c − R, c + R]`; a span `[x₀, x₁]`
//! becomes the local piece `[max(−R, x₀ − c), min(R, x₁ − c)]`, the same numbers the
//! per-pixel engine computes (its segment ends are `X − c`, see
//! [`crate::sample::line`]). A span running past the sample's end is cut there without an
//! edge: only boundaries strictly inside `(−R, R)` add their weight, as in the per-pixel
//! engine, whose pieces meet only inside the sample. The filtering is
//! [`crate::method::line::LineEstimator::filter_visible`]'s: runs of one flat colour are
//! merged (a fully covered footprint gives `c·1` exactly), other pieces use the first moment.
//! A sample inside one flat span skips the filter altogether (same value, bit for bit, since
//! every filter's `T(−R) = 0` and `T(R) = 1` exactly): that is most pixels of most images.

use super::spans::{LineContext, LineSpans};
use crate::filter::{Filter, Kernel};
use crate::method::line::textured::{self, PieceSpan};
use crate::method::placement::{gradient_piece, surface_place, Chain, EdgeExtent, Placement};
use crate::num;
use crate::sample::line::Axis;
use glam::{DVec2, DVec3};

/// Where a line's filtered samples go: `i` counts the line's samples from the first one cut.
pub trait SampleSink {
    /// Number of samples to cut.
    fn samples(&self) -> usize;
    /// Samples `start..end` lie inside one span of flat colour `colour`: that is their value
    /// (exactly), and their edge weight is 0.
    fn flat(&mut self, start: usize, end: usize, colour: [f32; 3]);
    /// Sample `i` has value `value` and edge weight `weight`.
    fn sample(&mut self, i: usize, value: [f32; 3], weight: f32);
}

/// Filters the samples of pixels `first_pixel ..` along one line into `sink`: sample `i` is
/// the pixel centred at `first_pixel + i + 0.5` along the line. The spans must reach past
/// every one of these samples.
///
/// `exact(c)` computes the sample centred at `c` as the per-pixel engine does; it is called
/// for the rare samples that contain a piece too thin to cut consistently (see the module
/// docs).
#[inline(always)]
pub fn filter_line(
    ctx: &LineContext<'_>,
    filter: &Filter,
    line: f64,
    spans: &LineSpans,
    first_pixel: u32,
    sink: &mut impl SampleSink,
    exact: &mut dyn FnMut(f64) -> (DVec3, f64),
) {
    // Each family's lookups are called statically, so the Gaussian's table lookups inline
    // (about a tenth of a 2048² comb render went to dynamic calls once). The longer samples
    // of distance placement use the same Gaussian's tables with their own half-length (a
    // wrapper filter that forwarded the lookups did not inline: 7 % of a 2048² starburst
    // render's instructions).
    let extent = Extent {
        sample: ctx.sample_radius,
        footprint: ctx.footprint,
    };
    match filter {
        Filter::Gaussian(g) => filter_samples(
            ctx,
            g.as_ref(),
            extent,
            line,
            spans,
            first_pixel,
            sink,
            exact,
        ),
        Filter::Separable(f) => {
            filter_samples(ctx, f, extent, line, spans, first_pixel, sink, exact)
        }
    }
}

/// A line sample's half-length and its filter's support radius (they differ under distance
/// placement, see [`crate::method::placement::Placement::sample_half_length`]).
#[derive(Clone, Copy)]
struct Extent {
    sample: f64,
    footprint: f64,
}

/// [`filter_line`] for one filter type.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn filter_samples<F: Kernel>(
    ctx: &LineContext<'_>,
    filter: &F,
    extent: Extent,
    line: f64,
    spans: &LineSpans,
    first_pixel: u32,
    sink: &mut impl SampleSink,
    exact: &mut dyn FnMut(f64) -> (DVec3, f64),
) {
    let r = extent.sample;
    let n = sink.samples();
    // The span arrays cut to their lengths, as in `sample`, so the indices below fold their
    // bounds checks.
    let spans_n = spans.owner.len();
    let (xs, flats) = (&spans.x[..spans_n + 1], &spans.flat[..spans_n]);
    let mut first = 0; // first span that can reach the current sample
    let mut centre = 0; // the span holding the current sample's centre (distance placement)
    let mut i = 0;
    while i < n {
        let c = pixel_centre(first_pixel, i);
        while first + 1 < spans_n && xs[first + 1] - c <= -r {
            first += 1;
        }
        // Fast path: samples inside one span of constant colour. The general path would give
        // `0 + colour·(T(R) − T(−R)) = colour·1`, exactly this, and no weight. The test is
        // the general path's own (`x₀ − c ≤ −R` and `x₁ − c ≥ R`), and once it holds the
        // first part holds for every later pixel, so the run ends where the second fails.
        if let Some(colour) = flats[first] {
            let (x0, x1) = (xs[first], xs[first + 1]);
            if x0 - c <= -r && x1 - c >= r {
                let end = run_end(i, n, first_pixel, x1, r);
                sink.flat(i, end, [colour.x as f32, colour.y as f32, colour.z as f32]);
                i = end;
                continue;
            }
        }
        // Under distance placement a sample is flat where every boundary it meets is placed
        // outside the filter's support (`LineSpans::flat_lo`): near an oblique edge that is
        // most of the longer sample's reach. The run lasts while `c ≤ flat_hi`.
        if !spans.flat_lo.is_empty() {
            // Centres only increase, so the span holding them is found by stepping on from
            // the last one (restarting from `first` each time, two spans back on average,
            // mispredicted a tenth of the cut's branches).
            let mut k = centre.max(first);
            while k + 1 < spans_n && xs[k + 1] <= c {
                k += 1;
            }
            centre = k;
            if let Some(colour) = flats[k] {
                if c >= spans.flat_lo[k] && c <= spans.flat_hi[k] {
                    let end = run_end(i, n, first_pixel, spans.flat_hi[k], 0.0);
                    sink.flat(i, end, [colour.x as f32, colour.y as f32, colour.z as f32]);
                    i = end;
                    continue;
                }
            }
        }
        let (value, weight) =
            sample(ctx, filter, line, c, extent, spans, first).unwrap_or_else(|| exact(c));
        let value = [value.x as f32, value.y as f32, value.z as f32];
        sink.sample(i, value, weight as f32);
        i += 1;
    }
}

/// The centre of the line's pixel `first_pixel + i`. Converted from a signed integer: the
/// unsigned conversion takes several instructions on x86-64, and this one runs per sample.
#[inline(always)]
fn pixel_centre(first_pixel: u32, i: usize) -> f64 {
    (first_pixel as i64 + i as i64) as f64 + 0.5
}

/// One past the last pixel `p` of `i..n` whose sample ends inside a span ending at `x1`
/// (`x1 − c ≥ R` with `c = first_pixel + p + 0.5`), given that pixel `i`'s does: the estimate
/// from `x1 − R` settled by the test itself, so the answer is the pixel-by-pixel scan's.
#[inline]
fn run_end(i: usize, n: usize, first_pixel: u32, x1: f64, r: f64) -> usize {
    let inside = |p: usize| x1 - pixel_centre(first_pixel, p) >= r;
    // `⌊x1 − R + 0.5⌋ − first_pixel`: the cast truncates, which is the floor for the
    // non-negative values that matter (it saturates below 0, and the clamp and the loops
    // settle the rest) without a call to `floor` (no SSE4.1 in the baseline target).
    let estimate = x1 - r + 0.5 - first_pixel as f64;
    let mut end = if estimate >= n as f64 {
        n
    } else {
        (estimate as usize).clamp(i + 1, n)
    };
    while end > i + 1 && !inside(end - 1) {
        end -= 1;
    }
    while end < n && inside(end) {
        end += 1;
    }
    end
}

/// The last value of a table lookup: the end of one piece is the start of the next, so each
/// boundary is looked up once.
struct Memo {
    t: f64,
    value: f64,
}

impl Memo {
    const EMPTY: Memo = Memo {
        t: f64::NAN,
        value: 0.0,
    };

    #[inline]
    fn get(&mut self, t: f64, lookup: impl FnOnce(f64) -> f64) -> f64 {
        if t != self.t {
            (self.t, self.value) = (t, lookup(t));
        }
        self.value
    }
}

/// The surface that a boundary inside it (no image edge) at the end of span `from − 1`
/// belongs to: where it starts, the last image edge placed (`chain`), and where it ends, the
/// next image edge after span `from − 1` with the place [`Placement::place`] will give it
/// (the chain is a copy: boundaries inside a surface do not move it) or the sample's end
/// `(r, r)`. The per-pixel estimator's `fill_surface_places` finds the same two ends.
#[inline]
fn surface_end(
    ctx: &LineContext<'_>,
    (xs, edges): (&[f64], &[EdgeExtent]),
    (c, r, footprint): (f64, f64, f64),
    from: usize,
    mut chain: Chain,
) -> ((f64, f64), (f64, f64)) {
    let start = chain.last();
    for k in from..edges.len() {
        let t = xs[k + 1] - c;
        if t >= r {
            break;
        }
        if edges[k].scale >= 0.0 {
            let place = ctx.placement.place(t, &edges[k], footprint, &mut chain);
            return (start, (t, place));
        }
    }
    (start, (r, r))
}

/// One sample centred at `c`, starting the scan of spans at `first`; `None` if it contains
/// a piece of at most one ulp (see the module docs).
#[inline(always)]
fn sample<F: Kernel>(
    ctx: &LineContext<'_>,
    f: &F,
    line: f64,
    c: f64,
    extent: Extent,
    spans: &LineSpans,
    first: usize,
) -> Option<(DVec3, f64)> {
    let Extent {
        sample: r,
        footprint,
    } = extent;
    let (cx, cy) = match ctx.axis {
        Axis::Horizontal => (c, line),
        Axis::Vertical => (line, c),
    };
    // A span's colour plane at the sample's centre, and its slope along the line.
    let gradient = |owner: u32| -> (DVec3, DVec3) {
        let plane = &ctx.tris[owner as usize].color;
        let slope = match ctx.axis {
            Axis::Horizontal => plane.dx,
            Axis::Vertical => plane.dy,
        };
        (plane.at(cx, cy), slope)
    };
    let mut value = DVec3::ZERO;
    let mut weight = 0.0;
    // The place of the current piece's start in the filter table (see
    // `LineEstimator::filter_visible`, whose loop this is).
    let mut p0 = -r;
    let mut chain = Chain::new(r);
    let distance = ctx.placement == Placement::Distance;
    let (mut cdf_memo, mut moment_memo) = (Memo::EMPTY, Memo::EMPTY);
    let mut cdf = |t: f64| cdf_memo.get(t, |t| f.cdf(t));
    let mut moment = |t: f64| moment_memo.get(t, |t| f.moment(t));
    // The current run of one flat colour: the table value at its start, and the colour.
    // Black stands for "no run" (the per-pixel engine's `None`): a black run adds
    // `0·(T₁ − T₀) = 0` whatever its start, so closing it, or extending it into a black
    // span, adds exactly what starting afresh would, and the loop has one test of colour
    // per span instead of a match (a third of the cut's mispredicted branches were there,
    // `callgrind --branch-sim`).
    let (mut run_start, mut run_colour) = (0.0, DVec3::ZERO);
    // The weight of the boundary at the end of the last piece, if inside the sample (0 if
    // none: adding it then changes nothing).
    let mut pending = 0.0;
    let mut k = first;
    let n = spans.owner.len();
    // The span arrays cut to the lengths they have (`n` spans, `n + 1` ends, `n − 1`
    // boundaries), so that the compiler sees every index below is in bounds (the checks
    // were a twentieth of Fig. 5's instructions).
    let (xs, flats, owners) = (&spans.x[..n + 1], &spans.flat[..n], &spans.owner[..n]);
    let nb = n.saturating_sub(1);
    let (edges, weights) = (&spans.edges[..nb], &spans.weight[..nb]);
    // Under distance placement, boundaries placed at `−R` add nothing: pass them without
    // placing them. `t·sin θ ≤ −R` is enough to know that `Placement::place` gives exactly
    // `−R` (the chord's easing only moves a place outwards there, and the chain's place is
    // `−R` or the sample's start); a boundary that is not an image edge takes the chain's
    // place. The chain records each passed image edge as `place` would.
    // A boundary inside a surface is placed on the surface's affine map, which can reach
    // past `−R` however far back it is, so the pass stops at the first one.
    if distance {
        let skip = -footprint * (1.0 + 1e-9);
        while k + 1 < n {
            let (t, e) = (xs[k + 1] - c, &edges[k]);
            if t >= r || e.scale < 0.0 || t * e.scale > skip {
                break;
            }
            chain.pass_outside(t, footprint);
            k += 1;
        }
        p0 = chain.place();
    }
    // The surface the current span is in, under distance placement, once a boundary inside
    // it has been met: its start (position, place) and its end's, for `surface_place`.
    let mut surface: Option<((f64, f64), (f64, f64))> = None;
    while k < n {
        let t0 = num::max(xs[k] - c, -r);
        if t0 >= r {
            break;
        }
        let t1 = num::min(xs[k + 1] - c, r);
        let mid = 0.5 * (t0 + t1);
        if !(t0 < mid && mid < t1) {
            return None;
        }
        weight += pending;
        // The boundary at the span's end, if it is strictly inside the sample, and its place.
        let inside = t1 < r && k + 1 < n;
        let p1 = if !inside {
            r
        } else if distance && edges[k].scale < 0.0 {
            let ends = *surface.get_or_insert_with(|| {
                surface_end(ctx, (xs, edges), (c, r, footprint), k + 1, chain)
            });
            surface_place(t1, ends.0, ends.1)
        } else {
            surface = None;
            ctx.placement.place(t1, &edges[k], footprint, &mut chain)
        };
        match flats[k] {
            Some(c0) => {
                let same = (run_colour.x == c0.x) & (run_colour.y == c0.y) & (run_colour.z == c0.z);
                if !same {
                    let at = cdf(p0);
                    value += run_colour * (at - run_start);
                    (run_start, run_colour) = (at, c0);
                }
            }
            None => {
                let (c0, c1) = gradient(owners[k]);
                let f0 = cdf(p0);
                value += run_colour * (f0 - run_start);
                run_colour = DVec3::ZERO;
                let tri = &ctx.tris[owners[k] as usize];
                if let Some(tex) = tri.tex.as_deref() {
                    // A textured piece, read as the per-pixel engine reads it.
                    let span = PieceSpan {
                        center: DVec2::new(cx, cy),
                        unit: ctx.axis.unit(),
                        places: (p0, p1),
                        positions: (t0, t1),
                    };
                    value += textured::by_cells(
                        f,
                        &ctx.cells,
                        (tex, &tri.edges),
                        &span,
                        (&tri.color, (c0, c1)),
                    );
                } else {
                    let m0 = moment(p0);
                    let mass = (cdf(p1) - f0, moment(p1) - m0);
                    let piece = ((p0, p1), (t0, t1));
                    value += gradient_piece((c0, c1), mass, piece, &tri.color, ctx.non_negative);
                }
            }
        }
        pending = if inside && ctx.placement.counts(p1, footprint) {
            weights[k]
        } else {
            0.0
        };
        p0 = p1;
        k += 1;
        // Places never go back: past `R` nothing adds value (every table value is 1) or
        // weight ([`Placement::counts`]), bit for bit, so the rest of the sample is skipped.
        if distance && p1 >= footprint {
            break;
        }
    }
    value += run_colour * (cdf(r) - run_start);
    Some((value, weight))
}
