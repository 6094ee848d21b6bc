//! `line:hybrid` by scanlines: `line:corrected` by the scanline engine, then the pixels the
//! mask flags overwritten with the analytic values, row by row in parallel (see
//! [`crate::method::hybrid`]). The per-pixel engine runs the hybrid as an ordinary
//! [`Estimator`](crate::method::Estimator).

use super::{for_each_chunk_from, scanline, Progress};
use crate::accel::TriangleGrid;
use crate::film::{to_pixel, Image};
use crate::filter::Filter;
use crate::method::analytic::{self, Analytic};
use crate::method::hybrid::HybridMask;
use crate::method::placement::Placement;
use crate::setup::ScreenTriangle;
use glam::DVec3;

/// What the scanline hybrid reads beyond the frame.
pub struct HybridParts<'a> {
    /// The frame's triangles.
    pub tris: &'a [ScreenTriangle],
    /// The filter.
    pub filter: &'a Filter,
    /// The triangles binned with margin at least the filter's radius, for the analytic value.
    pub grid: &'a TriangleGrid,
    /// The flagged pixels.
    pub mask: &'a HybridMask,
    /// Background colour.
    pub background: DVec3,
}

/// The rows `rows` of the hybrid's image, `width × rows.len()`.
pub fn render_rows(
    parts: &HybridParts<'_>,
    size: (u32, u32),
    rows: std::ops::Range<u32>,
    progress: Progress<'_>,
) -> Image {
    let (tris, filter, bg) = (parts.tris, parts.filter, parts.background);
    let mut image = scanline::render_line_rows(
        tris,
        filter,
        Placement::Distance,
        size,
        rows.clone(),
        bg,
        progress,
    );
    if image.pixels.is_empty() {
        return image;
    }
    let exact = Analytic::new(tris, parts.grid, filter, bg);
    let fix = |j: usize, out: &mut [[f32; 3]], scratch: &mut analytic::Scratch| {
        for (i, (px, &flag)) in out.iter_mut().zip(parts.mask.row(j as u32)).enumerate() {
            if flag {
                *px = to_pixel(exact.pixel(i as u32, j as u32, scratch));
            }
        }
    };
    let width = size.0 as usize;
    for_each_chunk_from(&mut image.pixels, width, rows.start as usize, fix);
    image
}
