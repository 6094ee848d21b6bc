//! The fast supersampler for the grid pattern (`point:N:grid`,
//! [`Sampler::Grid`](crate::sample::stratified::Sampler::Grid)): visibility by sub-scanlines,
//! the filter splat as a gather through one weight table. Bit-identical to the bands
//! engine's per-sample splat on the same pattern (`tests/subrows.rs`).
//!
//! **Why one weight table.** The grid pattern puts the same offsets `(u, v)` in every pixel,
//! multiples of `2⁻²⁰` ([`crate::sample::stratified`], "Grid"), so a sample's position
//! `i + u` and its offset from any pixel centre, `(i + di + u) − (i + ½) = di + u − ½`, are
//! exact in `f64` and the same bits for every target pixel `i`. The reference (the bands
//! engine, [`super`]) adds to target pixel `(i, j)`, in source rows `j + dj` increasing, then
//! source pixels `i + di` increasing, then sample order, the terms `f(dx, dy)·L` of the
//! samples whose target range `⌈x − ½ − R⌉ ≤ i ≤ ⌊x − ½ + R⌋` (and the same in y) holds
//! and whose weight is not zero. Both the weights and (checked below) the range tests are
//! then the same for every pixel: [`Plan::new`] lists the terms `(dj, di, k, w)` once, in
//! that order, with their denominator `Σw` summed in that order. Each output row is
//! `acc[i] += w · L[j + dj][k][i + di]` over the terms, every pixel doing the reference's
//! floating-point operations in the reference's order, so the sums are the same bits.
//!
//! **The range tests.** `x − ½` is exact, but `(x − ½) − R` rounds at the magnitude of `x`,
//! so for a radius that is not a multiple of `2⁻²⁰` a sample lying within a rounding of the
//! support's edge could be inside for some pixels and outside for others. [`Plan::new`]
//! evaluates the reference's test for every target column and row (`O((W + H)·√N·R)`, once
//! per render) and, should any differ from the first pixel's, gives no plan: the engine
//! then renders with the bands engine (same bits, its speed). The same happens when the
//! buffers below would exceed [`MAX_BUFFER_BYTES`].
//!
//! **Empty weight.** `Σw` is the same for every pixel; when it is not positive every pixel
//! takes its own samples' unweighted mean, which the reference sums in sample order from
//! zero: the plan becomes the terms `(0, 0, k, 1)` (`1·L = L` exactly) and a factor `1/N`.
//!
//! **Visibility by sub-scanlines.** Row `r` of the pattern (offset `v_r`, `k_r` cells) is,
//! in source row `sj`, one line `y = sj + v_r` through the samples `x = si + u_c` of the
//! source pixels `si` in `−⌈R⌉ .. W + ⌈R⌉` (the halo), an increasing sequence. Triangle by
//! triangle (increasing index, those whose y-bounds hold `y`), the samples inside its x-bounds
//! and each edge are found as in [`crate::engine::scanline::centres`]: from the edge's
//! crossing with the line, settled by [`crate::edge::EdgeEquation::contains`] itself, which
//! is monotone along the line. Each sample inside keeps the nearest triangle by the strict
//! `(depth, source)` comparison of [`crate::sample::nearest::shade_point`] (the first
//! triangle always taken), and is shaded with the winner's `shade(x, y)`. Any triangle
//! containing a sample that the reference needs is in the reference's candidate list, and
//! the winner is the first of the triangles of least key whatever other triangles are
//! tested, so each sample's colour is the reference's.
//!
//! **Order of work.** Bands of [`BAND`] rows are the unit of parallel work
//! (`for_each_chunk_weighted`, largest first by the triangles they list); within a band,
//! source rows go top to bottom. Each is resolved once (every sample's winner), then taken
//! in tiles of 32 pixels: a tile's samples are shaded into planar buffers
//! (`L[channel][k][si]`, small enough for L1) and gathered into the `2⌈R⌉+1` output rows the
//! row reaches (a ring of sums, each row finished when its last source row has been added);
//! a tile whose samples all have one flat colour is not shaded, and each of its terms adds
//! the one product `c·w` (the same bits). The halo rows of a band are resolved and shaded
//! twice: `2⌈R⌉/BAND` more (3 % for the paper's filter).
//!
//! **Memory**, per worker: the samples' x (in the plan) and winners of one source row,
//! `N·(W + 2⌈R⌉)` `f64` and `u32`; the z-buffer of one sub-row; the colours of one tile,
//! `3·N·(TILE + 2⌈R⌉)` `f64`; the ring, `3·(2⌈R⌉+1)·W` `f64`; the table, `(2⌈R⌉+1)²·N`
//! terms at most. Above [`MAX_BUFFER_BYTES`] (about `N > 1200` at 2048 px wide) the bands
//! engine renders instead.

use super::runs::{ceil_i64, floor_i64};
use crate::engine::scanline::bands::{bin_all, prefetching};
use crate::engine::scanline::centres::settle;
use crate::engine::{for_each_chunk_weighted, Progress};
use crate::film::{to_pixel, Image};
use crate::filter::Filter;
use crate::sample::line::{line_crossing, Axis, LineCrossing};
use crate::sample::stratified::{grid_rows, GridRow};
use crate::setup::ScreenTriangle;
use crate::simd::{Isa, Kernel};
use glam::DVec3;
use std::ops::Range;

/// Rows per band, the unit of parallel work: 64 (the most
/// [`crate::frame::MemoryEstimate::streamed`] allows) re-shades a quarter of the halo rows
/// the bands engine's 16 would.
pub const BAND: u32 = 64;

/// Most bytes of a worker's buffers (colours, z-buffer, ring, table) for the sub-row path;
/// beyond it the bands engine renders (see the module docs).
pub const MAX_BUFFER_BYTES: u64 = 32 << 20;

/// No triangle.
const NONE: u32 = u32::MAX;

/// Source rows per bin of the triangle lists.
const BIN_ROWS: i64 = 16;

/// One term of the gather: sample `k` of source pixel `(i + di, j + dj)` with weight `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Term {
    /// `di + ⌈R⌉`: the term's offset into a source row's buffer.
    col: usize,
    /// The sample's index in the pixel's sample order.
    k: usize,
    /// `f(dx, dy)`.
    w: f64,
}

/// How a pixel's sums become its value.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Norm {
    /// `Σ w·L / Σ w`.
    Weight(f64),
    /// `Σ L · (1/N)` over the pixel's own samples (the empty-weight rule).
    Own(f64),
}

/// What a render of `point:N:grid` at one size and filter computes once: the pattern, the
/// terms by source-row offset, the normalisation. `None` from [`Plan::new`] when the
/// sub-row path would not be exact or would exceed its memory (see the module docs).
#[derive(Clone, Debug)]
pub struct Plan {
    rows: Vec<GridRow>,
    n: usize,
    halo: i64,
    width: usize,
    /// Per pattern row, its samples' x in source pixels `−⌈R⌉ .. W + ⌈R⌉`:
    /// `xs[(si + ⌈R⌉)·k + c] = si + u_c` (exact, see the module docs).
    xs: Vec<Vec<f64>>,
    /// `terms[dj + ⌈R⌉]`, in the reference's order.
    terms: Vec<Vec<Term>>,
    norm: Norm,
}

impl Plan {
    /// The plan for `n` grid samples per pixel, `filter`, an image `width × height`; `None`
    /// where the bands engine must render (inexact range tests, or buffers over
    /// [`MAX_BUFFER_BYTES`]).
    pub fn new(filter: &Filter, n: u32, (width, height): (u32, u32)) -> Option<Plan> {
        let n = n.max(1);
        let r = filter.radius();
        let halo = r.ceil() as i64;
        let rows = grid_rows(n);
        let stride = width as u64 + 2 * halo as u64;
        let side = (2 * halo + 1) as u64;
        let widest = rows.iter().map(|g| g.u.len() as u64).max().unwrap_or(1);
        let bytes = 12 * n as u64 * stride
            + 12 * widest * stride
            + 24 * n as u64 * (TILE as u64 + 2 * halo as u64)
            + 24 * side * width as u64
            + 24 * side * side * n as u64;
        if width == 0 || height == 0 || bytes > MAX_BUFFER_BYTES {
            return None;
        }
        // The offsets along each axis, each with the reference's range test decided once.
        let mut us: Vec<f64> = rows.iter().flat_map(|g| g.u.iter().copied()).collect();
        us.sort_by(f64::total_cmp);
        us.dedup();
        let vs: Vec<f64> = rows.iter().map(|g| g.v).collect();
        let xs = axis_tests(&us, halo, r, width)?;
        let ys = axis_tests(&vs, halo, r, height)?;
        let find = |u: f64| us.iter().position(|&q| q == u).unwrap_or(0);
        let mut terms = vec![Vec::new(); side as usize];
        let mut sum = 0.0;
        for dj in -halo..=halo {
            for di in -halo..=halo {
                for (ri, g) in rows.iter().enumerate() {
                    let Some(dy) = ys[(dj + halo) as usize][ri] else {
                        continue;
                    };
                    for (c, &u) in g.u.iter().enumerate() {
                        let Some(dx) = xs[(di + halo) as usize][find(u)] else {
                            continue;
                        };
                        let w = filter.evaluate(dx, dy);
                        if w != 0.0 {
                            sum += w;
                            let (col, k) = ((di + halo) as usize, g.first + c);
                            terms[(dj + halo) as usize].push(Term { col, k, w });
                        }
                    }
                }
            }
        }
        let norm = if sum > 0.0 {
            Norm::Weight(sum)
        } else {
            for t in terms.iter_mut() {
                t.clear();
            }
            let own = (0..n as usize).map(|k| Term {
                col: halo as usize,
                k,
                w: 1.0,
            });
            terms[halo as usize].extend(own);
            Norm::Own(1.0 / n as f64)
        };
        let sample_xs = |g: &GridRow| {
            let sources = -halo..width as i64 + halo;
            sources
                .flat_map(|si| g.u.iter().map(move |&u| si as f64 + u))
                .collect()
        };
        Some(Plan {
            xs: rows.iter().map(sample_xs).collect(),
            rows,
            n: n as usize,
            halo,
            width: width as usize,
            terms,
            norm,
        })
    }
}

impl Plan {
    /// The table's denominator `Σw`, `None` under the empty-weight rule.
    #[cfg(test)]
    pub(super) fn weight_sum(&self) -> Option<f64> {
        match self.norm {
            Norm::Weight(w) => Some(w),
            Norm::Own(_) => None,
        }
    }
}

/// For each source offset `d` in `−halo..=halo` (outer index `d + halo`) and each sample
/// offset `o` in `offsets`: the filter offset `d + o − ½` of a target pixel from a sample of
/// its neighbour `d` away, when the reference's range test admits it, else `None`. The
/// test `⌈x − ½ − R⌉ ≤ t ≤ ⌊x − ½ + R⌋` (x the sample, `t` the target, both along this
/// axis) and the offset `x − (t + ½)` are evaluated as the reference does for every target
/// `t` in `0..len`; `None` overall if they differ anywhere from target 0's.
fn axis_tests(offsets: &[f64], halo: i64, r: f64, len: u32) -> Option<Vec<Vec<Option<f64>>>> {
    let test = |t: i64, d: i64, o: f64| {
        let x = (t + d) as f64 + o;
        let inside = ceil_i64(x - 0.5 - r) <= t && t <= floor_i64(x - 0.5 + r);
        (inside, (x - (t as f64 + 0.5)).to_bits())
    };
    let mut out = Vec::new();
    for d in -halo..=halo {
        let mut row = Vec::new();
        for &o in offsets {
            let first = test(0, d, o);
            if (1..len as i64).any(|t| test(t, d, o) != first) {
                return None;
            }
            row.push(first.0.then_some(f64::from_bits(first.1)));
        }
        out.push(row);
    }
    Some(out)
}

/// A render of `point:N:grid` through a [`Plan`].
pub struct Subrows<'a> {
    /// Screen triangles.
    pub tris: &'a [ScreenTriangle],
    /// Background colour.
    pub background: DVec3,
    /// The plan.
    pub plan: &'a Plan,
}

/// One worker's buffers, kept from band to band.
#[derive(Default)]
struct Scratch {
    /// Colours of one tile of a source row, planar: `L[(ch·N + k)·ts + col]`.
    colour: Vec<f64>,
    /// Z-buffer of one sub-row: depth and source.
    depth: Vec<f64>,
    source: Vec<u32>,
    /// The winning triangle of every sample of one source row (see [`Subrows::resolve_row`]).
    tri: Vec<u32>,
    /// The ring of output rows' sums, planar: `acc[(slot·3 + ch)·W + i]`.
    acc: Vec<f64>,
}

/// Triangle lists for bins of [`BIN_ROWS`] source rows from `first`.
struct RowBins {
    first: i64,
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl RowBins {
    /// Bins `tris` by the source rows `rows` their y-bounds may reach (widened by a row
    /// against rounding; each sub-row makes the exact test).
    fn new(tris: &[ScreenTriangle], rows: Range<i64>) -> Self {
        let bins = ((rows.end - rows.start).max(1) + BIN_ROWS - 1) / BIN_ROWS;
        let (first, last) = (rows.start, rows.end - 1);
        let range = |k: u32| {
            let b = tris[k as usize].bounds;
            let lo = floor_i64(b[1]).saturating_sub(1).max(first);
            let hi = floor_i64(b[3]).saturating_add(1).min(last);
            (lo <= hi).then(|| {
                (
                    ((lo - first) / BIN_ROWS) as u32,
                    ((hi - first) / BIN_ROWS) as u32,
                )
            })
        };
        let (offsets, items) = bin_all(tris.len() as u32, bins as usize, range);
        RowBins {
            first,
            offsets,
            items,
        }
    }

    /// The triangles that may reach source row `sj`, increasing.
    fn candidates(&self, sj: i64) -> &[u32] {
        let b = (((sj - self.first) / BIN_ROWS) as usize).min(self.offsets.len() - 2);
        &self.items[self.offsets[b] as usize..self.offsets[b + 1] as usize]
    }
}

impl Subrows<'_> {
    /// Renders the rows `rows` (starting on a band of [`BAND`] rows, ending on one or at the
    /// last row): a `width × rows.len()` image. `progress` is told of each row finished.
    pub fn render_rows(&self, rows: Range<u32>, progress: Progress<'_>) -> Image {
        let p = self.plan;
        let mut image = Image::new(p.width as u32, rows.len() as u32);
        if rows.is_empty() {
            return image;
        }
        let h = p.halo;
        let bins = RowBins::new(self.tris, rows.start as i64 - h..rows.end as i64 + h);
        let work = |b: usize, out: &mut [[f32; 3]], s: &mut Scratch| {
            self.band(&bins, b as u32 * BAND, out, s, progress);
        };
        // Bands start largest first by the triangles their rows list (what makes a tile
        // other than uniform): on Fig. 6 the teeth fill two of 32 bands. Only the order
        // changes, never a pixel.
        let cost = |b: usize| {
            let j0 = (b as u32 * BAND).max(rows.start) as i64;
            let j1 = ((b as u32 + 1) * BAND).min(rows.end) as i64;
            (j0..j1).map(|j| bins.candidates(j).len() as u64).sum()
        };
        let first = (rows.start / BAND) as usize;
        for_each_chunk_weighted(
            &mut image.pixels,
            BAND as usize * p.width,
            first,
            cost,
            work,
        );
        image
    }

    /// The values (before conversion to the film's `f32`) of the rows `rows`, any rows, in
    /// one band: for the tests against the reference's sums.
    #[cfg(test)]
    pub(super) fn values(&self, rows: Range<u32>) -> Vec<DVec3> {
        let h = self.plan.halo;
        let bins = RowBins::new(self.tris, rows.start as i64 - h..rows.end as i64 + h);
        let mut out = vec![DVec3::ZERO; rows.len() * self.plan.width];
        self.band(&bins, rows.start, &mut out, &mut Scratch::default(), None);
        out
    }

    /// Computes the rows `j0 .. j0 + out.len()/width` into `out`: each source row of the
    /// band and its halo resolved once, then tile by tile ([`TILE`] pixels) shaded and
    /// gathered into the output rows it reaches.
    fn band<T: Value>(
        &self,
        bins: &RowBins,
        j0: u32,
        out: &mut [T],
        s: &mut Scratch,
        progress: Progress<'_>,
    ) {
        let p = self.plan;
        let (w, h) = (p.width, p.halo);
        let (j0, j1) = (j0 as i64, j0 as i64 + (out.len() / w) as i64);
        let slots = (2 * h + 1) as usize;
        s.acc.resize(slots * 3 * w, 0.0);
        let (widest, stride) = (TILE + 2 * h as usize, w + 2 * h as usize);
        s.colour.resize(3 * p.n * widest, 0.0);
        for sj in j0 - h..j1 + h {
            self.resolve_row(bins, sj, s);
            // The output rows this source row reaches, each with its slot of the ring and
            // the terms of its offset; a row's sums start here when it is the first source
            // row it reaches.
            let targets = (sj - h).max(j0)..=(sj + h).min(j1 - 1);
            let mut rows: Vec<(&[Term], &mut [f64])> = Vec::with_capacity(slots);
            for (slot, acc) in s.acc.chunks_exact_mut(3 * w).enumerate() {
                let Some(j) = targets
                    .clone()
                    .find(|j| ((j - j0) as usize) % slots == slot)
                else {
                    continue;
                };
                let dj = sj - j;
                if dj == -h {
                    acc.fill(0.0);
                }
                rows.push((&p.terms[(dj + h) as usize], acc));
            }
            for t0 in (0..w).step_by(TILE) {
                let tile = t0..(t0 + TILE).min(w);
                // Source columns `t0 − ⌈R⌉ .. t1 + ⌈R⌉`, buffer indices `t0 .. t1 + 2⌈R⌉`.
                let columns = tile.start..tile.end + 2 * h as usize;
                let ts = columns.len();
                if let Some(c) = self.uniform_tile(&s.tri, stride, columns.clone()) {
                    gather_uniform(&mut rows, c, tile);
                    continue;
                }
                for (g, xs) in p.rows.iter().zip(&p.xs) {
                    let tri = &s.tri[g.first * stride..];
                    let y = sj as f64 + g.v;
                    self.shade_tile(tri, xs, g, y, &mut s.colour, columns.clone());
                }
                gather(&mut rows, &s.colour[..3 * p.n * ts], (ts, p.n * ts), tile);
            }
            for j in targets.filter(|j| sj - j == h) {
                let slot = ((j - j0) as usize) % slots;
                let row = (j - j0) as usize * w;
                let acc = &s.acc[slot * 3 * w..(slot + 1) * 3 * w];
                finish(acc, p.norm, &mut out[row..row + w]);
                if let Some(pr) = progress {
                    pr(1);
                }
            }
        }
    }

    /// Resolves every sample of source row `sj` (halo columns included) into `s.tri`, one
    /// sub-row per pattern row: pattern row `g`'s winners at `g.first·stride + col·k + c`.
    fn resolve_row(&self, bins: &RowBins, sj: i64, s: &mut Scratch) {
        let p = self.plan;
        let stride = p.width + 2 * p.halo as usize;
        s.tri.resize(p.n * stride, NONE);
        let candidates = bins.candidates(sj);
        for (g, xs) in p.rows.iter().zip(&p.xs) {
            let k = g.u.len();
            let y = sj as f64 + g.v;
            let tri = &mut s.tri[g.first * stride..(g.first + k) * stride];
            self.resolve(candidates, xs, y, k, tri, (&mut s.depth, &mut s.source));
        }
    }

    /// The colour of every sample of the source columns `columns` of the resolved row
    /// (`tri`, pattern row `g` at `g.first·stride`) when they all have one triangle, or all
    /// none, whose colour is a constant that `shade` returns to the bit
    /// ([`constant_colour`], or the background): then every pixel of the tile adds the same
    /// products `c·w` in the same order, and the tile needs neither shading nor loads.
    fn uniform_tile(&self, tri: &[u32], stride: usize, columns: Range<usize>) -> Option<DVec3> {
        // The first sample of the tile (pattern row 0 starts the row's winners).
        let t = tri[columns.start * self.plan.rows[0].u.len()];
        let same = self.plan.rows.iter().all(|g| {
            let k = g.u.len();
            let at = g.first * stride;
            tri[at + columns.start * k..at + columns.end * k]
                .iter()
                .all(|&q| q == t)
        });
        if !same {
            return None;
        }
        self.flat_colour(t)
    }

    /// The colour of winner `t` when it is one constant that `shade` returns to the bit: the
    /// background for no triangle, else [`constant_colour`].
    #[inline]
    fn flat_colour(&self, t: u32) -> Option<DVec3> {
        match t {
            NONE => Some(self.background),
            t => constant_colour(&self.tris[t as usize]),
        }
    }

    /// Shades the samples of one sub-row in the source columns `columns` (buffer indices;
    /// `tri[col·k + c]` the winner of sample `c` of column `col`, at `xs[col·k + c]`, `y`)
    /// into the planes of the tile's `colour` (`L[ch][k][col − columns.start]`). Runs of
    /// columns whose `k` samples all have one triangle (most of a row) take it once, and are
    /// filled plane by plane where its colour is a constant that [`ScreenTriangle::shade`]
    /// returns to the bit ([`constant_colour`], or the background); every other sample is
    /// shaded on its own, with `shade(x, y)` itself.
    fn shade_tile(
        &self,
        tri: &[u32],
        xs: &[f64],
        g: &GridRow,
        y: f64,
        colour: &mut [f64],
        columns: Range<usize>,
    ) {
        let k = g.u.len();
        let (c0, ts) = (columns.start, columns.len());
        let plane = self.plan.n * ts;
        let colour_of = |t: u32| self.flat_colour(t);
        let put = |colour: &mut [f64], col: usize, c: usize, v: DVec3| {
            let at = (g.first + c) * ts + col - c0;
            colour[at] = v.x;
            colour[plane + at] = v.y;
            colour[2 * plane + at] = v.z;
        };
        // The run of uniform columns `[start, end)` of triangle `t`, filled.
        let fill_run = |colour: &mut [f64], (start, end): (usize, usize), t: u32| match colour_of(t)
        {
            Some(v) => {
                let (start, end) = (start - c0, end - c0);
                for c in 0..k {
                    let at = (g.first + c) * ts;
                    for (ch, value) in v.to_array().into_iter().enumerate() {
                        colour[ch * plane + at + start..ch * plane + at + end].fill(value);
                    }
                }
            }
            None => {
                let tr = &self.tris[t as usize];
                for q in start..end {
                    for c in 0..k {
                        put(colour, q, c, tr.shade(xs[q * k + c], y));
                    }
                }
            }
        };
        let mut run: Option<(usize, u32)> = None;
        let groups = tri[c0 * k..columns.end * k].chunks_exact(k);
        for (col, group) in columns.clone().zip(groups) {
            let t = group[0];
            let uniform = group.iter().all(|&q| q == t);
            if uniform && run.is_some_and(|(_, rt)| rt == t) {
                continue;
            }
            if let Some((start, rt)) = run.take() {
                fill_run(colour, (start, col), rt);
            }
            if uniform {
                run = Some((col, t));
                continue;
            }
            for (c, &q) in group.iter().enumerate() {
                let v =
                    colour_of(q).unwrap_or_else(|| self.tris[q as usize].shade(xs[col * k + c], y));
                put(colour, col, c, v);
            }
        }
        if let Some((start, rt)) = run {
            fill_run(colour, (start, columns.end), rt);
        }
    }

    /// The nearest triangle of every sample of one sub-row at `y` (`xs`, `k` per source
    /// pixel), into the z-buffer: [`crate::sample::nearest::shade_point`]'s tests and
    /// comparison, triangle by triangle over the runs of samples inside each.
    fn resolve(
        &self,
        candidates: &[u32],
        xs: &[f64],
        y: f64,
        k: usize,
        tri: &mut [u32],
        (depth, source): (&mut Vec<f64>, &mut Vec<u32>),
    ) {
        let m_len = xs.len();
        tri.fill(NONE);
        depth.resize(m_len, 0.0);
        source.resize(m_len, 0);
        let hi_m = m_len as i64 - 1;
        let h = self.plan.halo as f64;
        // The sample index near x (the samples are about 1/k apart, from −⌈R⌉).
        let guess = |x: f64| (x + h) * k as f64;
        // The candidates are scattered over the triangle list: each is asked for ahead of its
        // turn, as the scanline engines do (asking on the first sub-row of a source row only,
        // when the others should find them in the cache, was slower at 10⁵ triangles on
        // 1024²: 0.74 → 0.84 s).
        'tris: for idx in prefetching(self.tris, candidates) {
            let t = &self.tris[idx as usize];
            let b = t.bounds;
            if y < b[1] || y > b[3] {
                continue;
            }
            let mut lo = settle(0, hi_m, guess(b[0]), true, |m| xs[m as usize] >= b[0]);
            let mut hi = settle(0, hi_m, guess(b[2]), false, |m| xs[m as usize] <= b[2]);
            for e in &t.edges {
                if lo > hi {
                    continue 'tris;
                }
                let inside = |m: i64| e.contains(xs[m as usize], y);
                match line_crossing(e, Axis::Horizontal, y) {
                    LineCrossing::Enter(x) => lo = lo.max(settle(lo, hi, guess(x), true, inside)),
                    LineCrossing::Leave(x) => hi = hi.min(settle(lo, hi, guess(x), false, inside)),
                    LineCrossing::Inside => {}
                    LineCrossing::Outside => continue 'tris,
                }
            }
            for m in lo.max(0) as usize..(hi + 1).max(lo.max(0)) as usize {
                let d = t.depth_at(xs[m], y);
                if tri[m] == NONE || (d, t.source) < (depth[m], source[m]) {
                    depth[m] = d;
                    source[m] = t.source;
                    tri[m] = idx;
                }
            }
        }
    }
}

/// `t`'s colour where it is one constant that [`ScreenTriangle::shade`] returns exactly at
/// every sample of the image and its halo: untextured, a flat plane
/// ([`crate::setup::ColorPlane::is_flat`]) and no channel `−0.0`. Then `at(x, y)` is
/// `(base + dx·(x − x₀)) + dy·(y − y₀)` with `dx, dy = ±0` and finite offsets (the plane's
/// origin is a vertex, bounded here so that the offsets cannot overflow), so each product is
/// `±0`, and `base + ±0` is `base` for a nonzero `base` and `+0` for `base = +0`: the base's
/// bits. (For `base = −0`, `−0 + +0 = +0`, hence the exclusion.)
fn constant_colour(t: &ScreenTriangle) -> Option<DVec3> {
    let plane = &t.color;
    let bounded = plane.origin.abs().max_element() < 1e300;
    let no_negative_zero = plane
        .base
        .to_array()
        .iter()
        .all(|c| c.to_bits() != (-0.0f64).to_bits());
    (t.tex.is_none() && plane.is_flat() && bounded && no_negative_zero).then_some(plane.base)
}

/// Pixels per register block of [`gather_blocked`]: sixteen `f64` a channel, in AVX-512
/// two registers (six for the three channels), in AVX2 four (twelve of its sixteen).
const LANES: usize = 16;

/// Pixels per tile: a source row is shaded and gathered tile by tile, so that the colours of
/// a tile (`3·N` planes of `TILE + 2⌈R⌉` values, 13 KiB for `N = 16`, `R = 1`) are written
/// and read by every output row the source row reaches within the L1 cache (shading a whole
/// row first, 0.8 MB at 2048 px in L2, cost a sixth of the render more), and a tile whose
/// samples are all one flat colour is neither shaded nor loaded ([`gather_uniform`]: 30 %
/// of Fig. 5's render, 40 % of Fig. 6's). 32 pixels: 64 found fewer uniform tiles, 16 paid
/// more in per-tile work (Fig. 5, 6 and 10⁴ triangles at 2048², docs/benchmarks.md).
const TILE: usize = 32;

/// Adds the terms of one source row to the sums of the output rows it reaches (`rows`:
/// each its terms and its planar sums `acc[ch·W + i]`): the reference's `sum += c · w` for
/// each pixel and term in the plan's order, compiled for the widest instruction set the CPU
/// has ([`crate::simd`]: AVX2 or AVX-512F, no FMA, so the same roundings and bits as the
/// baseline build; the test below runs every set the CPU has).
fn gather<'r>(
    rows: &mut [(&'r [Term], &'r mut [f64])],
    colour: &[f64],
    (stride, plane): (usize, usize),
    tile: Range<usize>,
) {
    gather_with(Isa::detect(), rows, colour, (stride, plane), tile);
}

/// [`gather`] on `isa`: output pixels `tile` from the tile's colours, `(stride, plane)`
/// their layout (`L[ch][k][si − tile.start]` at `ch·plane + k·stride + si − tile.start`,
/// `si` the source buffer index `i + di + ⌈R⌉`).
fn gather_with<'r>(
    isa: Isa,
    rows: &mut [(&'r [Term], &'r mut [f64])],
    colour: &[f64],
    (stride, plane): (usize, usize),
    tile: Range<usize>,
) {
    let kernel = Gather {
        rows,
        colour,
        stride,
        plane,
        tile,
    };
    isa.run(kernel);
}

/// [`gather_blocked`]'s inputs, as a [`Kernel`].
struct Gather<'a, 'r> {
    rows: &'a mut [(&'r [Term], &'r mut [f64])],
    colour: &'a [f64],
    stride: usize,
    plane: usize,
    tile: Range<usize>,
}

impl Kernel for Gather<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        for (terms, acc) in self.rows.iter_mut() {
            let layout = (self.stride, self.plane, acc.len() / 3);
            gather_blocked(terms, self.colour, acc, layout, self.tile.clone());
        }
    }
}

/// [`gather`] for a tile whose samples all have the colour `c` ([`Subrows::uniform_tile`]):
/// each term adds `c·w` (the product [`gather_blocked`] would form from every sample, the
/// same bits) to every pixel, in the plan's order; no colour is read.
fn gather_uniform<'r>(rows: &mut [(&'r [Term], &'r mut [f64])], c: DVec3, tile: Range<usize>) {
    gather_uniform_with(Isa::detect(), rows, c, tile);
}

/// [`gather_uniform`] on `isa`.
fn gather_uniform_with<'r>(
    isa: Isa,
    rows: &mut [(&'r [Term], &'r mut [f64])],
    c: DVec3,
    tile: Range<usize>,
) {
    isa.run(GatherUniform { rows, c, tile });
}

/// [`gather_uniform`]'s inputs, as a [`Kernel`].
struct GatherUniform<'a, 'r> {
    rows: &'a mut [(&'r [Term], &'r mut [f64])],
    c: DVec3,
    tile: Range<usize>,
}

impl Kernel for GatherUniform<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let c = self.c.to_array();
        for (terms, acc) in self.rows.iter_mut() {
            let w = acc.len() / 3;
            let tile = self.tile.clone();
            let full = tile.start + (tile.len() - tile.len() % LANES);
            for i0 in (tile.start..full).step_by(LANES) {
                let mut a = [[0.0f64; LANES]; 3];
                for (ch, block) in a.iter_mut().enumerate() {
                    block.copy_from_slice(&acc[ch * w + i0..ch * w + i0 + LANES]);
                }
                for t in terms.iter() {
                    for (ch, block) in a.iter_mut().enumerate() {
                        let product = c[ch] * t.w;
                        for s in block.iter_mut() {
                            *s += product;
                        }
                    }
                }
                for (ch, block) in a.iter().enumerate() {
                    acc[ch * w + i0..ch * w + i0 + LANES].copy_from_slice(block);
                }
            }
            for i in full..tile.end {
                for t in terms.iter() {
                    for (ch, &v) in c.iter().enumerate() {
                        acc[ch * w + i] += v * t.w;
                    }
                }
            }
        }
    }
}

/// The gather of the pixels `tile` of one output row, by blocks of [`LANES`] pixels held in
/// registers over all the terms (one load of the colours per term and channel, instead of a
/// load and a store of the sums too), then the remaining pixels one by one. Each pixel's
/// sum takes the terms in the plan's order either way, so neither tiling nor blocking
/// changes a result.
#[inline(always)]
fn gather_blocked(
    terms: &[Term],
    colour: &[f64],
    acc: &mut [f64],
    (stride, plane, w): (usize, usize, usize),
    tile: Range<usize>,
) {
    let full = tile.start + (tile.len() - tile.len() % LANES);
    for i0 in (tile.start..full).step_by(LANES) {
        let mut a = [[0.0f64; LANES]; 3];
        for (ch, block) in a.iter_mut().enumerate() {
            block.copy_from_slice(&acc[ch * w + i0..ch * w + i0 + LANES]);
        }
        for t in terms {
            let at = t.k * stride + t.col + i0 - tile.start;
            for (ch, block) in a.iter_mut().enumerate() {
                let src: &[f64; LANES] = colour[ch * plane + at..][..LANES].try_into().unwrap();
                for (s, &l) in block.iter_mut().zip(src) {
                    *s += l * t.w;
                }
            }
        }
        for (ch, block) in a.iter().enumerate() {
            acc[ch * w + i0..ch * w + i0 + LANES].copy_from_slice(block);
        }
    }
    for i in full..tile.end {
        for t in terms {
            let at = t.k * stride + t.col + i - tile.start;
            for ch in 0..3 {
                acc[ch * w + i] += colour[ch * plane + at] * t.w;
            }
        }
    }
}

/// What a pixel's value is stored as: the film's pixel, or (tests) the value itself.
trait Value: Copy {
    fn from_value(v: DVec3) -> Self;
}

impl Value for [f32; 3] {
    #[inline]
    fn from_value(v: DVec3) -> Self {
        to_pixel(v)
    }
}

impl Value for DVec3 {
    #[inline]
    fn from_value(v: DVec3) -> Self {
        v
    }
}

/// One output row's values from its sums (planar, `3·W`): the reference's `sum / weight`,
/// or `own · (1/N)`.
fn finish<T: Value>(acc: &[f64], norm: Norm, out: &mut [T]) {
    let w = out.len();
    for (i, px) in out.iter_mut().enumerate() {
        let sum = DVec3::new(acc[i], acc[w + i], acc[2 * w + i]);
        let value = match norm {
            Norm::Weight(wsum) => sum / wsum,
            Norm::Own(inv_n) => sum * inv_n,
        };
        *px = T::from_value(value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every build of the gathers the CPU runs gives the baseline's bits, on sums and
    /// colours spread over many binades (with signed zeros) and awkward widths, in one tile
    /// and in two, and the uniform gather the blocked one's: a test that fails if a wider
    /// build contracted a multiply and an add, or reordered the terms. Where the CPU has
    /// only the baseline it compares the baseline with itself (and says so).
    #[test]
    fn every_build_of_the_gathers_has_the_baseline_bits() {
        let isas: Vec<Isa> = Isa::ALL.into_iter().filter(|i| i.available()).collect();
        if isas.len() < Isa::ALL.len() {
            eprintln!("this CPU runs only {isas:?}: the others are not compared");
        }
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let m = (state >> 11) as f64 / (1u64 << 53) as f64;
            let e = ((state >> 3) % 40) as i32 - 20;
            if state % 17 == 0 {
                -0.0
            } else {
                (m - 0.3) * 2f64.powi(e)
            }
        };
        for (n, w, halo) in [(16, 37, 1), (9, 8, 2), (1, 3, 1), (4, 64, 2), (16, 150, 1)] {
            let stride = w + 2 * halo;
            let plane = n * stride;
            let colour: Vec<f64> = (0..3 * plane).map(|_| next()).collect();
            let terms: Vec<Term> = (0..3 * n)
                .map(|q| Term {
                    col: q % (2 * halo + 1),
                    k: (q * 7) % n,
                    w: next(),
                })
                .collect();
            let start: Vec<f64> = (0..3 * w).map(|_| next()).collect();
            let run = |isa| {
                let mut acc = start.clone();
                let mut other = start.clone();
                let half = terms.len() / 2;
                let mut rows = [(&terms[..], &mut acc[..]), (&terms[half..], &mut other[..])];
                // In two tiles, the second from the colours' start as the engine does.
                let cut = (w / 2).next_multiple_of(LANES).min(w);
                gather_with(isa, &mut rows, &colour, (stride, plane), 0..cut);
                let rest = &colour[cut..];
                gather_with(isa, &mut rows, rest, (stride, plane), cut..w);
                let mut bits: Vec<u64> = acc.iter().map(|v| v.to_bits()).collect();
                bits.extend(other.iter().map(|v| v.to_bits()));
                bits
            };
            let want = run(Isa::Baseline);
            for &isa in &isas {
                assert_eq!(run(isa), want, "{isa:?}, n {n}, width {w}");
            }
            // A tile of one colour: the uniform gather has the bits of the blocked one on
            // colours that are all that colour, on every instruction set.
            let c = DVec3::new(next(), next(), next());
            let flat: Vec<f64> = (0..3 * plane).map(|q| c[q / plane]).collect();
            let both = |isa, uniform: bool| {
                let mut acc = start.clone();
                let mut rows = [(&terms[..], &mut acc[..])];
                if uniform {
                    gather_uniform_with(isa, &mut rows, c, 0..w);
                } else {
                    gather_with(isa, &mut rows, &flat, (stride, plane), 0..w);
                }
                acc.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            };
            let blocked = both(Isa::Baseline, false);
            for &isa in &isas {
                assert_eq!(
                    both(isa, true),
                    blocked,
                    "uniform, {isa:?}, n {n}, width {w}"
                );
            }
            // And the baseline is the plain per-pixel sum in term order, for each row.
            let mut bits = Vec::new();
            for terms in [&terms[..], &terms[terms.len() / 2..]] {
                let mut plain = start.clone();
                for i in 0..w {
                    for t in terms {
                        for ch in 0..3 {
                            let at = ch * plane + t.k * stride + t.col + i;
                            plain[ch * w + i] += colour[at] * t.w;
                        }
                    }
                }
                bits.extend(plain.iter().map(|v| v.to_bits()));
            }
            assert_eq!(bits, want);
        }
    }
}
