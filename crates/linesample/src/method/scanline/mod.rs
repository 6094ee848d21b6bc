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
//! images are `f32`). Cases where they can still differ need two distinct crossings closer
//! than one ulp of the pixel coordinate, or a triangle whose computed crossing lies outside
//! its own bounding box by rounding with a sample end in between.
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

/// Columns per band of the vertical pass: bounds the column buffer to
/// `COLUMN_BAND × height × 16` bytes while leaving every thread many columns.
pub const COLUMN_BAND: usize = 256;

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
    fn line(&self, j: u32, s: &mut LineScratch, out: &mut [([f32; 3], f32)]) {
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
        cut::filter_line(&self.ctx, self.filter, line, &s.spans, out);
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
    // Horizontal pass: values and weights of each row.
    let mut horizontal = vec![([0.0f32; 3], 0.0f32); w * h];
    {
        let pass = Pass::new(tris, filter, background, Axis::Horizontal, (width, height));
        for_each_chunk(&mut horizontal, w, |j, row, s| pass.line(j as u32, s, row));
    }
    // Progress is counted in rows: the first half for the row pass, the rest by column bands.
    let half = height as u64 / 2;
    let mut reported = half;
    if let Some(p) = progress {
        p(half);
    }
    // Vertical pass in bands of columns, each blended into the image.
    let pass = Pass::new(tris, filter, background, Axis::Vertical, (width, height));
    let mut columns = vec![([0.0f32; 3], 0.0f32); COLUMN_BAND.min(w) * h];
    for band in (0..w).step_by(COLUMN_BAND) {
        let n = COLUMN_BAND.min(w - band);
        let buf = &mut columns[..n * h];
        for_each_chunk(buf, h, |k, col, s| pass.line((band + k) as u32, s, col));
        let buf = &columns[..n * h];
        let blend_row = |j: usize, px: &mut [[f32; 3]], _: &mut ()| {
            for k in 0..n {
                let i = band + k;
                let (vh, wh) = horizontal[j * w + i];
                let (vv, wv) = buf[k * h + j];
                let c = cubic_blend(
                    DVec3::from_array(vh.map(f64::from)),
                    DVec3::from_array(vv.map(f64::from)),
                    wh as f64,
                    wv as f64,
                );
                px[i] = [c.x as f32, c.y as f32, c.z as f32];
            }
        };
        for_each_chunk(&mut image.pixels, w, blend_row);
        if let Some(p) = progress {
            let done = half + (height as u64 - half) * (band + n) as u64 / w as u64;
            p(done - reported);
            reported = done;
        }
    }
    image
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
