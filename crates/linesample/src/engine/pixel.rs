//! The per-pixel engine: every pixel on its own, row by row (the reference engine).

use super::{for_each_chunk_from, Progress};
use crate::film::{to_pixel, Image};
use crate::method::Estimator;
use std::ops::Range;

/// Renders a `width × height` image whose pixel `(i, j)` is `estimator.pixel(i, j, ..)`.
/// Rows are the unit of parallel work, each thread with its own scratch.
pub fn sweep<E: Estimator>(
    estimator: &E,
    (width, height): (u32, u32),
    progress: Progress<'_>,
) -> Image {
    sweep_rows(estimator, (width, height), 0..height, progress)
}

/// [`sweep`] of the rows `rows` only: a `width × rows.len()` image.
pub fn sweep_rows<E: Estimator>(
    estimator: &E,
    (width, _height): (u32, u32),
    rows: Range<u32>,
    progress: Progress<'_>,
) -> Image {
    let mut image = Image::new(width, rows.len() as u32);
    if width == 0 || rows.is_empty() {
        return image;
    }
    let row = |j: usize, out: &mut [[f32; 3]], scratch: &mut E::Scratch| {
        for (i, px) in out.iter_mut().enumerate() {
            *px = to_pixel(estimator.pixel(i as u32, j as u32, scratch));
        }
        if let Some(p) = progress {
            p(1);
        }
    };
    for_each_chunk_from(&mut image.pixels, width as usize, rows.start as usize, row);
    image
}
