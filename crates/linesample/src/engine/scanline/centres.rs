//! Regular sampling by scanlines: one point sample at each pixel centre, the fast baseline.
//!
//! Per row `y = j + 0.5`: the active triangles ([`super::bands`]), for each the run of pixel
//! centres inside it, found from the edge crossings and then settled by the exact inside
//! test, then a depth test against a one-row z-buffer. The result is bit-identical to
//! [`crate::method::regular`]: the inside test is [`crate::edge::EdgeEquation::contains`]
//! itself (its floating-point value is monotone along the row, so the inside pixels of each
//! edge form one run whose ends can be found by stepping from the estimate), the bounding-box
//! test is the same, depths are [`ScreenTriangle::depth_at`], triangles are visited in
//! increasing index with a strict `(depth, source)` comparison, and the colour is evaluated at
//! the pixel centre from the winning triangle.

use super::bands::LineBands;
use crate::engine::{for_each_chunk_from, Progress};
use crate::film::{to_pixel, Image};
use crate::sample::line::{line_crossing, Axis, LineCrossing};
use crate::setup::ScreenTriangle;
use glam::DVec3;

/// Per-thread buffers of a row: the z-buffer, (depth, source, triangle) per pixel, and the
/// row's triangles, listed before they are visited so that each can be asked for ahead of its
/// turn ([`super::bands::prefetching`], as the line engine does).
#[derive(Debug, Default)]
struct ZRow {
    z: Vec<(f64, u32, u32)>,
    active: Vec<u32>,
}

const NONE: u32 = u32::MAX;

/// Renders one sample per pixel by scanlines.
pub fn render_regular(
    tris: &[ScreenTriangle],
    (width, height): (u32, u32),
    background: DVec3,
    progress: Progress<'_>,
) -> Image {
    render_regular_rows(tris, (width, height), 0..height, background, progress)
}

/// [`render_regular`] of the rows `rows` only: a `width × rows.len()` image.
pub fn render_regular_rows(
    tris: &[ScreenTriangle],
    (width, height): (u32, u32),
    rows: std::ops::Range<u32>,
    background: DVec3,
    progress: Progress<'_>,
) -> Image {
    let bands = LineBands::new(tris, Axis::Horizontal, height);
    render_regular_rows_with(&bands, tris, (width, height), rows, background, progress)
}

/// [`render_regular_rows`] with the row bands already built for the whole image
/// (`LineBands::new(tris, Axis::Horizontal, height)`), as a renderer asked for window after
/// window of rows keeps them: the same image.
pub fn render_regular_rows_with(
    bands: &LineBands,
    tris: &[ScreenTriangle],
    (width, _): (u32, u32),
    rows: std::ops::Range<u32>,
    background: DVec3,
    progress: Progress<'_>,
) -> Image {
    let mut image = Image::new(width, rows.len() as u32);
    if width == 0 || rows.is_empty() {
        return image;
    }
    let row = |j: usize, out: &mut [[f32; 3]], z: &mut ZRow| {
        render_row(tris, bands, j as u32, background, out, z);
        if let Some(p) = progress {
            p(1);
        }
    };
    for_each_chunk_from(&mut image.pixels, width as usize, rows.start as usize, row);
    image
}

/// The inclusive range of pixels `i` whose centre `i + 0.5` satisfies `pred`, which must be
/// monotone in `i` (true then false if `!rising`, false then true if `rising`), searched in
/// `[lo, hi]` (`lo ≤ hi`) starting from the estimate `guess`. Any monotone sequence will do:
/// [`crate::engine::bands::subrows`] settles grid samples along a sub-row with it.
#[inline]
pub(crate) fn settle(
    lo: i64,
    hi: i64,
    guess: f64,
    rising: bool,
    pred: impl Fn(i64) -> bool,
) -> i64 {
    // For rising predicates return the first true index (hi + 1 if none); otherwise the
    // last true index (lo − 1 if none).
    let g = if guess.is_finite() {
        (guess.clamp(lo as f64 - 1.0, hi as f64 + 1.0)) as i64
    } else {
        lo
    };
    let g = g.clamp(lo, hi);
    if rising {
        let mut i = g;
        if pred(i) {
            while i > lo && pred(i - 1) {
                i -= 1;
            }
            i
        } else {
            while i <= hi && !pred(i) {
                i += 1;
            }
            i
        }
    } else {
        let mut i = g;
        if pred(i) {
            while i < hi && pred(i + 1) {
                i += 1;
            }
            i
        } else {
            while i >= lo && !pred(i) {
                i -= 1;
            }
            i
        }
    }
}

fn render_row(
    tris: &[ScreenTriangle],
    bands: &LineBands,
    j: u32,
    background: DVec3,
    out: &mut [[f32; 3]],
    z: &mut ZRow,
) {
    let w = out.len() as i64;
    let y = j as f64 + 0.5;
    let ZRow { z, active } = z;
    z.clear();
    z.resize(out.len(), (f64::INFINITY, NONE, NONE));
    active.clear();
    active.extend(bands.active(j));
    let centre = |i: i64| i as f64 + 0.5;
    'tris: for k in super::bands::prefetching(tris, active) {
        let t = &tris[k as usize];
        // Pixels whose centre is inside the bounding box along x (shade_point's test).
        let (b0, b2) = (t.bounds[0], t.bounds[2]);
        let mut lo = settle(0, w - 1, b0 - 0.5, true, |i| centre(i) >= b0);
        let mut hi = settle(0, w - 1, b2 - 0.5, false, |i| centre(i) <= b2);
        for e in &t.edges {
            if lo > hi {
                continue 'tris;
            }
            let inside = |i: i64| e.contains(centre(i), y);
            match line_crossing(e, Axis::Horizontal, y) {
                LineCrossing::Enter(x) => lo = lo.max(settle(lo, hi, x - 0.5, true, inside)),
                LineCrossing::Leave(x) => hi = hi.min(settle(lo, hi, x - 0.5, false, inside)),
                LineCrossing::Inside => {}
                LineCrossing::Outside => continue 'tris,
            }
        }
        for i in lo.max(0)..=hi.min(w - 1) {
            let d = t.depth_at(centre(i), y);
            let cell = &mut z[i as usize];
            if (d, t.source) < (cell.0, cell.1) {
                *cell = (d, t.source, k);
            }
        }
    }
    for (i, px) in out.iter_mut().enumerate() {
        let k = z[i].2;
        *px = if k == NONE {
            to_pixel(background)
        } else {
            to_pixel(tris[k as usize].shade(i as f64 + 0.5, y))
        };
    }
}
