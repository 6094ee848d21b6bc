//! Line sampling by scanlines: the paper's fast engine (Jones & Perry §3.2).
//!
//! The horizontal samples of one row of pixels are pieces of one horizontal line through the
//! pixel centres, `y = j + 0.5`; the vertical samples of a column are pieces of `x = i + 0.5`.
//! For each such line this engine
//! 1. takes the triangles active on it ([`bands`]: per-band lists, exact per-line test),
//! 2. computes their intervals on the line from the edge equations and the visible spans by
//!    an exact sweep with splits where depths cross ([`spans`]),
//! 3. cuts every pixel's sample `[c − R, c + R]` out of the span list, filters it with the
//!    1D tables and sums the edge weights of the boundaries inside it ([`cut`]).
//!
//! **Strips.** The image is made in strips of [`strip_rows`] rows, each finished before the
//! next: the strip's rows (whole horizontal lines) write their values into the image and
//! their weights into a strip-sized plane ([`sinks::Row`]); then every column's vertical
//! line is swept over the strip only (from `R + 1` above its first centre to `R + 1` below
//! its last, so no sample of the strip reaches the ends of that piece of line), and its
//! samples are cut and blended ([`crate::blend::cubic_blend`]) straight into the strip's
//! pixels ([`sinks::BlendColumn`]), which are still in the L2 cache (a strip's pixels and
//! weights are `rows × width × 16` bytes, at most [`STRIP_BYTES`]). The triangles a piece of
//! column can meet come from per-strip bins ([`StripColumns`], then bands of columns that
//! keep a triangle only where it meets the band's rectangle). Samples inside one flat span
//! are the common case and cost least: a row records them as bits, and a column's flat run
//! over rows that were flat too reads one word ([`sinks`]).
//!
//! Measured design decisions (Fig. 5 at 2048², one thread, docs/benchmarks.md): an earlier
//! layout swept whole columns, 32 at a time, into a band buffer and blended it into the
//! full-height image; that blend read every image row once per band from memory and took
//! 30 % of the render, and the strips removed it (159 → 130 ms). Binning the pieces of
//! column by the band's rectangle instead of the triangles' bounding boxes (a starburst
//! wedge's box covers much of the image) saved another 5 %; skipping flat-both-ways pixels
//! ~20 %. Strips of 64 rows were no faster than 32 at 2048², strips of 16 slower (7 %: more,
//! shorter pieces of column). Strips of 64 rows were tried again after the cut had been
//! made leaner: 9 % fewer instructions (fewer pieces of column), no faster in interleaved
//! runs (the 2 MiB strip fills the L2). Most pieces of column meet no triangle (two thirds
//! on Fig. 5, nineteen in twenty on Fig. 6); they are written as one background run
//! without building spans, which took 7–9 % of the instructions of a render.
//!
//! Storage is the image, per thread one strip of weights and flat bits and one line's spans,
//! and the bins (`O(triangles)` for triangles smaller than a strip): `O(width × height +
//! triangles)`, nothing per pixel that grows with depth complexity. Strips are independent,
//! so they run in parallel and the output does not depend on the thread count; they start
//! largest first by an estimate of their work (`Strips::cost`), so that a few heavy strips
//! (Fig. 6's teeth fill three of 64) do not end up on one thread. A span on a
//! piece of column is the span of the whole column cut to the piece: depths along a line are
//! taken from the triangle's own origin, not from where it is clipped.
//!
//! **Agreement with the per-pixel engine** ([`crate::engine::pixel`] over
//! [`crate::method::line`]). Both cut their
//! samples from the same line crossings (`t = X − c`, [`crate::sample::line::line_crossing`]),
//! use the same tie rules for edges, depths and boundary kinds, and the same colour-jump rule,
//! so they make the same discrete decisions; the remaining differences are roundings of
//! depth-crossing positions and of the summation (tested below 1e-5, the intermediate
//! images are `f32`). One case is left to the per-pixel engine itself: a sample containing
//! a piece of at most one ulp in the pixel's local coordinate (the two edges at a vertex
//! lying on the line, or a span that ends a rounding inside the sample's end). There the
//! per-pixel engine's visibility takes the owner at the interval's midpoint, which rounds
//! onto an end, so the piece goes to whatever surface lies *behind* it, or the background,
//! which the spans do not record. Such samples (vertices snapped onto pixel centres and
//! sample ends) are computed by [`crate::method::line::LineEstimator::sample`] from the
//! line's triangles: the same image, at a cost that does not matter for how rare they are.
//! An earlier rule (skip the piece, merge its neighbours) missed the background case and
//! left differences of ~1e-3 in one snapped scene in a few hundred.
//!
//! [`centres`] is the one-sample-per-pixel renderer built the same way, the baseline that
//! the paper's "about twice a scanline render" is measured against.

pub mod bands;
pub mod centres;
pub mod cut;
pub mod sinks;
pub mod spans;

use super::{for_each_chunk_weighted, Progress};
use crate::accel::TriangleGrid;
use crate::film::Image;
use crate::filter::Filter;
use crate::method::line::{textured, LineEstimator};
use crate::method::placement::Placement;
use crate::sample::line::Axis;
use crate::sample::line::LineSample;
use crate::setup::ScreenTriangle;
use bands::LineBands;
use cut::SampleSink;
use glam::{DVec2, DVec3};
use spans::{clip_to_line, LineContext, LineSeg, LineSpans, SweepScratch};

/// Largest strip, in bytes of pixels and weights (16 per pixel): half the 2 MiB L2 cache of
/// the machine in docs/benchmarks.md, leaving room for the lines' spans and the tables.
pub const STRIP_BYTES: usize = 1 << 20;

/// Rows per strip for an image `width` pixels wide: a power of two between 4 and 64 that
/// keeps the strip within [`STRIP_BYTES`]. Fewer rows mean more, shorter pieces of column.
pub fn strip_rows(width: u32) -> u32 {
    let fit = (STRIP_BYTES / (16 * width.max(1) as usize)).max(1);
    let largest_power_of_two = 1usize << (usize::BITS - 1 - fit.leading_zeros());
    largest_power_of_two.clamp(4, 64) as u32
}

/// Per-thread buffers of one line.
#[derive(Debug, Default)]
pub struct LineScratch {
    sweep: SweepScratch,
    /// The line's triangles, listed before they are clipped so that each can be asked for
    /// ahead of its turn ([`bands::prefetching`]).
    active: Vec<u32>,
    spans: LineSpans,
}

/// Per-thread buffers of one strip.
#[derive(Debug, Default)]
struct StripScratch {
    line: LineScratch,
    /// Horizontal edge weights of the strip, row-major (written for the samples that were
    /// not flat only).
    weights: Vec<f32>,
    /// Per column, bit `k` set if row `k`'s horizontal sample was flat ([`sinks::Row`]).
    flat: Vec<u64>,
}

/// For each strip, the triangles that can reach its pieces of column, binned by bands of
/// columns.
#[derive(Debug)]
pub struct StripColumns {
    /// Triangles per strip (compressed rows over strips).
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl StripColumns {
    /// Lists every triangle in the strips of `rows` rows whose pieces of column (the strip
    /// widened by `reach` on both sides) its vertical bounds meet.
    pub fn new(tris: &[ScreenTriangle], rows: u32, strips: u32, reach: f64) -> Self {
        let range = |k: u32| -> Option<(u32, u32)> {
            let (lo, hi) = bands::across_bounds(&tris[k as usize], Axis::Horizontal);
            // Strip s covers [s·rows − reach, (s + 1)·rows + reach]; one strip more each way
            // against rounding (the exact test is the clip).
            let s0 = ((lo - reach) / rows as f64).floor() - 1.0;
            let s1 = ((hi + reach) / rows as f64).floor() + 1.0;
            let (s0, s1) = (s0.max(0.0), s1.min(strips as f64 - 1.0));
            (s0 <= s1).then_some((s0 as u32, s1 as u32))
        };
        let (offsets, items) = bands::bin_all(tris.len() as u32, strips as usize, range);
        StripColumns { offsets, items }
    }

    /// The triangles of strip `s`, increasing.
    pub fn strip(&self, s: u32) -> &[u32] {
        &self.items[self.offsets[s as usize] as usize..self.offsets[s as usize + 1] as usize]
    }
}

/// What a strip needs: the scene, the filter and the row bands.
struct Strips<'a> {
    tris: &'a [ScreenTriangle],
    filter: &'a Filter,
    /// Half-length of the samples ([`Placement::sample_half_length`]).
    half_length: f64,
    background: DVec3,
    placement: Placement,
    rows: &'a LineBands,
    columns: &'a StripColumns,
    /// An empty grid: the per-pixel engine of [`Self::exact_sample`] is given its triangles.
    no_grid: TriangleGrid,
    /// Rows per strip.
    strip: u32,
    width: u32,
    /// How much of the render to do.
    stages: Stages,
    /// The cells textured pieces read their texture in ([`textured::by_cells`]).
    cells: textured::Cells,
}

impl Strips<'_> {
    /// The sample centred at `c` along line `j`, computed by the per-pixel engine from the
    /// triangles on the line (`segs`): the cut's fallback for samples with a piece too thin
    /// to cut the same way (see the module docs).
    fn exact_sample(
        &self,
        ctx: &LineContext<'_>,
        j: u32,
        c: f64,
        segs: &[LineSeg],
    ) -> (DVec3, f64) {
        let line = j as f64 + 0.5;
        let center = match ctx.axis {
            Axis::Horizontal => DVec2::new(c, line),
            Axis::Vertical => DVec2::new(line, c),
        };
        let sample = LineSample {
            center,
            axis: ctx.axis,
            radius: self.half_length,
        };
        let candidates: Vec<u32> = segs.iter().map(|g| g.tri).collect();
        let (tris, filter, bg) = (self.tris, self.filter, self.background);
        let engine = LineEstimator::with_cells(tris, &self.no_grid, filter, bg, self.cells)
            .with_placement(self.placement);
        let result = engine.sample(&sample, &candidates, &mut Default::default());
        (result.value, result.weight)
    }

    /// An estimate of strip `s`'s work, for the order in which strips start
    /// ([`for_each_chunk_weighted`], largest first): the triangles listed for each of its
    /// rows (`height` rows in the image) plus those binned for its pieces of column. It
    /// decides only when the strip starts, never a pixel. On Fig. 6 at 2048² the three strips
    /// whose rows all list the 2023 teeth hold two thirds of the work (45–50 ms each of a
    /// 210 ms one-thread render, docs/benchmarks.md "Threads"); they start first.
    fn cost(&self, s: u32, height: u32) -> u64 {
        let y0 = s * self.strip;
        let y1 = (y0 + self.strip).min(height);
        let rows: usize = (y0..y1).map(|j| self.rows.candidates(j).len()).sum();
        (rows + self.columns.strip(s).len()) as u64
    }

    /// Renders the strip `s`, whose pixels are `px` (row-major, full rows).
    fn render(&self, s: u32, px: &mut [[f32; 3]], scratch: &mut StripScratch) {
        let w = self.width as usize;
        let n = px.len() / w;
        let y0 = s * self.strip;
        let r = self.half_length;
        let StripScratch {
            line,
            weights,
            flat,
        } = scratch;
        // A line that meets no triangle is one background span: every sample of it takes
        // the cut's first fast path (the span runs `R + 1` past the first and last centres),
        // so it is written as one flat run without building the span. Most pieces of column
        // are such lines (two thirds on Fig. 5 at 2048², nineteen in twenty on Fig. 6).
        let b = self.background;
        let background = [b.x as f32, b.y as f32, b.z as f32];
        weights.resize(n * w, 0.0);
        flat.clear();
        flat.resize(w, 0);
        // Rows: values straight into the image, weights into the strip's plane.
        let ctx = LineContext {
            tris: self.tris,
            axis: Axis::Horizontal,
            background: self.background,
            placement: self.placement,
            sample_radius: r,
            footprint: self.filter.radius(),
            non_negative: self.filter.is_non_negative(),
            cells: self.cells,
        };
        let (lo, hi) = (-r - 1.0, self.width as f64 + r + 1.0);
        for (k, (row, wt)) in px.chunks_mut(w).zip(weights.chunks_mut(w)).enumerate() {
            let j = y0 + k as u32;
            let active = self.rows.active(j);
            let mut store = sinks::Row {
                values: row,
                weights: wt,
                flat,
                bit: 1 << k,
            };
            if !sweep_line(&ctx, active, j, (lo, hi), line) {
                store.flat(0, w, background);
                continue;
            }
            if !self.stages.cuts() {
                continue;
            }
            let mut exact = |c| self.exact_sample(&ctx, j, c, &line.sweep.segs);
            let (spans, line_at) = (&line.spans, j as f64 + 0.5);
            cut::filter_line(&ctx, self.filter, line_at, spans, 0, &mut store, &mut exact);
        }
        if !self.stages.columns() {
            return;
        }
        // Columns over the strip, blended into it as they are cut.
        let ctx = LineContext {
            axis: Axis::Vertical,
            ..ctx
        };
        let (lo, hi) = (y0 as f64 - r - 1.0, (y0 as usize + n) as f64 + r + 1.0);
        // The strip's triangles are scattered over the list too (read for their bounds).
        let subset = bands::prefetching(self.tris, self.columns.strip(s));
        let bands =
            LineBands::from_indices_within(self.tris, subset, Axis::Vertical, self.width, (lo, hi));
        for (i, &flat_rows) in flat.iter().enumerate() {
            let active = bands.active(i as u32);
            let mut sink = sinks::BlendColumn {
                px,
                horizontal_weights: weights,
                flat_rows,
                width: w,
                column: i,
                rows: n,
            };
            if !sweep_line(&ctx, active, i as u32, (lo, hi), line) {
                sink.flat(0, n, background);
                continue;
            }
            if !self.stages.cuts() {
                continue;
            }
            let mut exact = |c| self.exact_sample(&ctx, i as u32, c, &line.sweep.segs);
            let (spans, line_at) = (&line.spans, i as f64 + 0.5);
            cut::filter_line(&ctx, self.filter, line_at, spans, y0, &mut sink, &mut exact);
        }
    }
}

/// The visible spans of line `j` (centre `j + 0.5`) over `[lo, hi]` into `s.spans`, from the
/// triangles `active` (increasing); `false`, with the spans left as they were, if no
/// triangle meets the line (it is all background).
fn sweep_line(
    ctx: &LineContext<'_>,
    active: impl Iterator<Item = u32>,
    j: u32,
    (lo, hi): (f64, f64),
    s: &mut LineScratch,
) -> bool {
    let line = j as f64 + 0.5;
    s.sweep.segs.clear();
    s.active.clear();
    s.active.extend(active);
    for k in bands::prefetching(ctx.tris, &s.active) {
        if let Some(g) = clip_to_line(&ctx.tris[k as usize], k, ctx.axis, line, lo, hi) {
            s.sweep.segs.push(g);
        }
    }
    if s.sweep.segs.is_empty() {
        return false;
    }
    spans::cull_hidden(&mut s.sweep, (lo, hi));
    ctx.sweep(line, lo, hi, &mut s.sweep, &mut s.spans);
    true
}

/// Renders with line sampling by scanlines (see the module docs).
///
/// `placement` says where boundaries are looked up in the filter table (the paper's
/// [`Placement::AlongSample`], or [`Placement::Distance`]; see [`crate::method::placement`]).
pub fn render_line(
    tris: &[ScreenTriangle],
    filter: &Filter,
    placement: Placement,
    (width, height): (u32, u32),
    background: DVec3,
    progress: Progress<'_>,
) -> Image {
    render_line_rows(
        tris,
        filter,
        placement,
        (width, height),
        0..height,
        background,
        progress,
    )
}

/// [`render_line`] of the rows `rows` only (starting and ending on strips of
/// [`strip_rows`], or at the last row): a `width × rows.len()` image.
pub fn render_line_rows(
    tris: &[ScreenTriangle],
    filter: &Filter,
    placement: Placement,
    (width, height): (u32, u32),
    rows: std::ops::Range<u32>,
    background: DVec3,
    progress: Progress<'_>,
) -> Image {
    let size = (width, height);
    let lists = LineLists::new(tris, filter, placement, size, strip_rows(width));
    render_line_rows_with(
        &lists, tris, filter, placement, size, rows, background, progress,
    )
}

/// [`render_line_rows`] with the lists already built for the whole image
/// ([`LineLists::new`] of the same triangles, filter, placement and size, with
/// [`strip_rows`]): what a renderer asked for window after window of rows uses, so that the
/// triangles are binned once, not once a window (128 windows in a streamed render at
/// 16384²). The image is the same: the lists are.
#[allow(clippy::too_many_arguments)]
pub fn render_line_rows_with(
    lists: &LineLists,
    tris: &[ScreenTriangle],
    filter: &Filter,
    placement: Placement,
    size: (u32, u32),
    rows: std::ops::Range<u32>,
    background: DVec3,
    progress: Progress<'_>,
) -> Image {
    let setup = LineSetup {
        tris,
        filter,
        placement,
        background,
    };
    render_strips(&setup, lists, size, rows, Stages::All, progress)
}

/// How much of a line render to do. Renders do all of it; the other stages are there to
/// measure what each part of the engine costs (`cargo bench -p linesample-bench --bench
/// stages`, docs/benchmarks.md "Issue 18, item 2: where line's time goes"). Their images are
/// not line-sampled images: a stage that does not cut writes only the lines that met no
/// triangle (background runs), and [`Stages::Rows`] is the horizontal samples alone.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Stages {
    /// Rows and columns swept, cut, filtered and blended: the render.
    #[default]
    All,
    /// Every row swept, cut and filtered, no columns: one image antialiased along the rows
    /// only, the "scanline render" of which line sampling is "equivalent to generating
    /// two" and costs "not much more than twice" (the paper's §3.2).
    Rows,
    /// The visible spans of every row and of every strip's pieces of column (the bands, the
    /// clip, the sweep with its boundary kinds and weights), nothing cut or filtered.
    Spans,
    /// The visible spans of every row only: the visibility work of one span-based scanline
    /// render.
    RowSpans,
}

impl Stages {
    /// The samples are cut, filtered and written.
    fn cuts(self) -> bool {
        matches!(self, Stages::All | Stages::Rows)
    }

    /// The pieces of column are swept.
    fn columns(self) -> bool {
        matches!(self, Stages::All | Stages::Spans)
    }
}

/// [`render_line`] up to `stages` (see [`Stages`]); with [`Stages::All`] the same image.
/// Every stage builds the whole [`LineLists`], the strips' column bins too (a few percent
/// of a dense render), since the strips' order is decided from them.
pub fn render_line_stages(setup: &LineSetup<'_>, size: (u32, u32), stages: Stages) -> Image {
    render_whole(setup, size, strip_rows(size.0), stages, None)
}

/// The lists a line-sampling render reads, for the whole image: the triangles by bands of
/// rows, and for each strip of rows the triangles its pieces of column can meet.
#[derive(Debug)]
pub struct LineLists {
    rows: LineBands,
    columns: StripColumns,
    /// Rows per strip (at most [`sinks::MAX_ROWS`]).
    strip: u32,
}

impl LineLists {
    /// Bins `tris` for line samples of `filter` under `placement` on an image of `size`, in
    /// strips of `strip` rows (clamped to what the per-column flat masks hold).
    pub fn new(
        tris: &[ScreenTriangle],
        filter: &Filter,
        placement: Placement,
        (_, height): (u32, u32),
        strip: u32,
    ) -> Self {
        // At most 64 rows, one bit each in the per-column flat masks.
        let strip = strip.clamp(1, sinks::MAX_ROWS);
        let strips = height.div_ceil(strip);
        let half_length = placement.sample_half_length(filter.radius());
        LineLists {
            rows: LineBands::new(tris, Axis::Horizontal, height),
            columns: StripColumns::new(tris, strip, strips, half_length + 2.0),
            strip,
        }
    }
}

/// The scene and the estimator of a line-sampling render.
#[derive(Clone, Copy)]
pub struct LineSetup<'a> {
    /// Screen triangles.
    pub tris: &'a [ScreenTriangle],
    /// The filter.
    pub filter: &'a Filter,
    /// Where boundaries are placed in the filter table.
    pub placement: Placement,
    /// Background colour.
    pub background: DVec3,
}

/// [`render_line`] with strips of `strip` rows (tests vary it; the output depends on it only
/// through the rounding of depth crossings).
pub fn render_line_in_strips(
    setup: &LineSetup<'_>,
    size: (u32, u32),
    strip: u32,
    progress: Progress<'_>,
) -> Image {
    render_whole(setup, size, strip, Stages::All, progress)
}

/// The whole image up to `stages`, in strips of `strip` rows, its lists built here.
fn render_whole(
    setup: &LineSetup<'_>,
    size: (u32, u32),
    strip: u32,
    stages: Stages,
    progress: Progress<'_>,
) -> Image {
    let lists = LineLists::new(setup.tris, setup.filter, setup.placement, size, strip);
    render_strips(setup, &lists, size, 0..size.1, stages, progress)
}

/// [`render_line_in_strips`] of the rows `rows` only, which start on a strip of `lists` (a
/// multiple of its rows) and end on one or at the last row.
fn render_strips(
    setup: &LineSetup<'_>,
    lists: &LineLists,
    (width, height): (u32, u32),
    rows: std::ops::Range<u32>,
    stages: Stages,
    progress: Progress<'_>,
) -> Image {
    let &LineSetup {
        tris,
        filter,
        placement,
        background,
    } = setup;
    let w = width as usize;
    let mut image = Image::new(width, rows.len() as u32);
    if w == 0 || rows.is_empty() {
        return image;
    }
    let strip = lists.strip;
    let half_length = placement.sample_half_length(filter.radius());
    let job = Strips {
        tris,
        filter,
        half_length,
        background,
        placement,
        rows: &lists.rows,
        columns: &lists.columns,
        no_grid: TriangleGrid::empty(),
        strip,
        width,
        stages,
        cells: textured::Cells::new(filter),
    };
    let f = |s: usize, px: &mut [[f32; 3]], scratch: &mut StripScratch| {
        job.render(s as u32, px, scratch);
        if let Some(p) = progress {
            p((px.len() / w) as u64);
        }
    };
    let first = (rows.start / strip) as usize;
    let cost = |s: usize| job.cost(s as u32, height);
    for_each_chunk_weighted(&mut image.pixels, strip as usize * w, first, cost, f);
    image
}

#[cfg(test)]
mod tests;
