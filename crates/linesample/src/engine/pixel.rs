//! The per-pixel engine: every pixel on its own, row by row (the reference engine).

use super::{for_each_chunk, Progress};
use crate::film::{to_pixel, Image};
use crate::method::Estimator;

/// Renders a `width × height` image whose pixel `(i, j)` is `estimator.pixel(i, j, ..)`.
/// Rows are the unit of parallel work, each thread with its own scratch.
pub fn sweep<E: Estimator>(
    estimator: &E,
    (width, height): (u32, u32),
    progress: Progress<'_>,
) -> Image {
    let mut image = Image::new(width, height);
    if width == 0 || height == 0 {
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
    for_each_chunk(&mut image.pixels, width as usize, row);
    image
}
