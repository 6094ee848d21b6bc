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
//! Rows fill the horizontal image and its weight plane; columns are done in bands of
//! [`COLUMN_BAND`] columns into a column-major buffer that is blended
//! ([`crate::blend::cubic_blend`]) into the image before the next band. Storage is the image,
//! one `f32` weight plane, the band buffer and the line lists: `O(width × height +
//! triangles)`, nothing per pixel that grows with depth complexity. Lines are independent, so
//! they run in parallel and the output does not depend on the thread count.
//!
//! **Agreement with the per-pixel engine** ([`crate::method::line_pixel`]). Both cut their
//! samples from the same line crossings (`t = X − c`, [`crate::sample::line::line_crossing`]),
//! use the same tie rules for edges, depths and boundary kinds, and the same colour-jump rule,
//! so they make the same discrete decisions; the remaining differences are roundings of
//! depth-crossing positions and of the summation (tested below 1e-5, the intermediate
//! images are `f32`). The cut also reproduces two artefacts of the per-pixel engine's
//! arithmetic: a span of at most one ulp in the pixel's local coordinate (the two edges at a
//! vertex lying on the line) is invisible to it, so it is skipped with its boundaries.
//! **Known residual:** with vertices snapped exactly onto pixel centres and sample ends the
//! engines still differ, by up to ~1e-3, in about one random scene in a few hundred (the
//! ignored test `snapped_scenes_agree` records minimal inputs); not yet explained.
//!
//! [`regular`] is the one-sample-per-pixel renderer built the same way, the baseline that
//! the paper's "about twice a scanline render" is measured against.

pub mod bands;
pub mod cut;
pub mod regular;
pub mod spans;

use crate::blend::cubic_blend;
use crate::film::Image;
use crate::filter::Filter;
use crate::sample::line::Axis;
use crate::setup::ScreenTriangle;
use bands::LineBands;
use glam::DVec3;
use spans::{clip_to_line, LineContext, LineSpans, SweepScratch};

/// Columns per band of the vertical pass. The band's buffer (`COLUMN_BAND × height × 16`
/// bytes: 512 KiB at a height of 1024) stays in the L2 cache between the column pass that
/// writes it and the blend that reads it; with 256 columns it did not, and the 2048² Fig. 5
/// render spent most of its time in memory stalls (`perf`, see docs/benchmarks.md).
pub const COLUMN_BAND: usize = 32;

/// Per-thread buffers of one line.
#[derive(Debug, Default)]
pub struct LineScratch {
    sweep: SweepScratch,
    spans: LineSpans,
}

/// Everything one pass over lines of one orientation needs.
struct Pass<'a> {
    ctx: LineContext<'a>,
    bands: LineBands,
    filter: &'a dyn Filter,
    /// Extent of the lines: pixel centres `0.5 .. len − 0.5` along them.
    len: u32,
}

impl Pass<'_> {
    fn new<'a>(
        tris: &'a [ScreenTriangle],
        filter: &'a dyn Filter,
        background: DVec3,
        axis: Axis,
        (width, height): (u32, u32),
    ) -> Pass<'a> {
        let (lines, len) = match axis {
            Axis::Horizontal => (height, width),
            Axis::Vertical => (width, height),
        };
        Pass {
            ctx: LineContext {
                tris,
                axis,
                background,
            },
            bands: LineBands::new(tris, axis, lines),
            filter,
            len,
        }
    }

    /// Filters every sample on line `j` into `out`.
    fn line(&self, j: u32, s: &mut LineScratch, values: &mut [[f32; 3]], weights: &mut [f32]) {
        let line = j as f64 + 0.5;
        let r = self.filter.radius();
        // The domain reaches past every sample on the line, so its ends are never inside one.
        let (lo, hi) = (-r - 1.0, self.len as f64 + r + 1.0);
        s.sweep.segs.clear();
        for k in self.bands.active(self.ctx.tris, j) {
            let t = &self.ctx.tris[k as usize];
            if let Some(g) = clip_to_line(t, k, self.ctx.axis, line, lo, hi) {
                s.sweep.segs.push(g);
            }
        }
        self.ctx.sweep(line, lo, hi, &mut s.sweep, &mut s.spans);
        cut::filter_line(&self.ctx, self.filter, line, &s.spans, values, weights);
    }
}

/// Renders with line sampling by scanlines (see the module docs).
pub fn render_line(
    tris: &[ScreenTriangle],
    filter: &dyn Filter,
    width: u32,
    height: u32,
    background: DVec3,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Image {
    let (w, h) = (width as usize, height as usize);
    let mut image = Image::new(width, height);
    if w == 0 || h == 0 {
        return image;
    }
    // Horizontal pass: values straight into the image, weights into their own plane.
    let mut horizontal_weight = vec![0.0f32; w * h];
    {
        let pass = Pass::new(tris, filter, background, Axis::Horizontal, (width, height));
        let f = |j: usize, px: &mut [[f32; 3]], wt: &mut [f32], s: &mut LineScratch| {
            pass.line(j as u32, s, px, wt)
        };
        for_each_pair(&mut image.pixels, &mut horizontal_weight, w, 1, f);
    }
    // Progress is counted in rows: the first half for the row pass, the rest by column bands.
    let half = height as u64 / 2;
    let mut reported = half;
    if let Some(p) = progress {
        p(half);
    }
    // Vertical pass in bands of columns, each blended into the image.
    let pass = Pass::new(tris, filter, background, Axis::Vertical, (width, height));
    let band_len = COLUMN_BAND.min(w) * h;
    let mut column_values = vec![[0.0f32; 3]; band_len];
    let mut column_weights = vec![0.0f32; band_len];
    for band in (0..w).step_by(COLUMN_BAND) {
        let n = COLUMN_BAND.min(w - band);
        let f = |k: usize, px: &mut [[f32; 3]], wt: &mut [f32], s: &mut LineScratch| {
            pass.line((band + k) as u32, s, px, wt)
        };
        for_each_pair(
            &mut column_values[..n * h],
            &mut column_weights[..n * h],
            h,
            1,
            f,
        );
        let (vv, wv) = (&column_values[..n * h], &column_weights[..n * h]);
        // Rows of a band are short: hand them to threads 64 at a time.
        for_each_pair(
            &mut image.pixels,
            &mut horizontal_weight,
            w,
            64,
            |j, px, wh, _: &mut ()| {
                for k in 0..n {
                    let i = band + k;
                    let (v, wgt) = (vv[k * h + j], wv[k * h + j]);
                    // Equal values blend to themselves exactly (v + (v − v)·s = v).
                    if v != px[i] {
                        px[i] = blend(px[i], v, wh[i], wgt);
                    }
                }
            },
        );
        if let Some(p) = progress {
            let done = half + (height as u64 - half) * (band + n) as u64 / w as u64;
            p(done - reported);
            reported = done;
        }
    }
    image
}

/// The cubic blend of a pixel's two samples, in `f64`.
#[inline]
fn blend(vh: [f32; 3], vv: [f32; 3], wh: f32, wv: f32) -> [f32; 3] {
    let c = cubic_blend(
        DVec3::from_array(vh.map(f64::from)),
        DVec3::from_array(vv.map(f64::from)),
        wh as f64,
        wv as f64,
    );
    [c.x as f32, c.y as f32, c.z as f32]
}

/// Runs `f(index, a_chunk, b_chunk, scratch)` over matching chunks of `len` items of `a`
/// and `b` (one line of values and of weights), in parallel when the `parallel` feature is
/// on, at least `min_len` chunks per task. Chunks are independent, so the result does not
/// depend on the thread count or the scheduling.
fn for_each_pair<A: Send, B: Send, S: Default + Send>(
    a: &mut [A],
    b: &mut [B],
    len: usize,
    min_len: usize,
    f: impl Fn(usize, &mut [A], &mut [B], &mut S) + Sync,
) {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        a.par_chunks_mut(len)
            .zip(b.par_chunks_mut(len))
            .enumerate()
            .with_min_len(min_len)
            .for_each_init(S::default, |s, (j, (x, y))| f(j, x, y, s));
    }
    #[cfg(not(feature = "parallel"))]
    {
        let _ = min_len;
        let mut s = S::default();
        for (j, (x, y)) in a.chunks_mut(len).zip(b.chunks_mut(len)).enumerate() {
            f(j, x, y, &mut s);
        }
    }
}

/// Runs `f(index, chunk, scratch)` over consecutive chunks of `len` items, in parallel
/// when the `parallel` feature is on. Chunks are independent, so the result does not depend
/// on the thread count or the scheduling.
pub(crate) fn for_each_chunk<T: Send, S: Default + Send>(
    items: &mut [T],
    len: usize,
    f: impl Fn(usize, &mut [T], &mut S) + Sync,
) {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items
            .par_chunks_mut(len)
            .enumerate()
            .for_each_init(S::default, |s, (j, c)| f(j, c, s));
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut s = S::default();
        for (j, c) in items.chunks_mut(len).enumerate() {
            f(j, c, &mut s);
        }
    }
}

#[cfg(test)]
mod tests;
