//! Regular sampling: one point sample at each pixel centre, no antialiasing.

use crate::accel::TriangleGrid;
use crate::sample::point::shade_point;
use crate::setup::ScreenTriangle;
use glam::DVec3;

/// The colour of pixel `(i, j)`: the nearest triangle at its centre `(i + 0.5, j + 0.5)`.
#[inline]
pub fn pixel(
    tris: &[ScreenTriangle],
    grid: &TriangleGrid,
    i: u32,
    j: u32,
    background: DVec3,
) -> DVec3 {
    let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
    shade_point(
        tris,
        grid.candidates(i, j).iter().copied(),
        x,
        y,
        background,
    )
}
