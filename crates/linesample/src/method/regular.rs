//! Regular sampling: one point sample at each pixel centre, no antialiasing.

use crate::accel::TriangleGrid;
use crate::method::{Estimator, Method, MethodInfo};
use crate::sample::nearest::shade_point;
use crate::setup::ScreenTriangle;
use glam::DVec3;

/// The registry entry.
pub const INFO: MethodInfo = MethodInfo {
    name: "regular",
    syntax: "regular",
    about: "one point sample at each pixel centre (no antialiasing)",
    parse: |s| crate::method::exactly(s, "regular", Method::Regular),
};

/// The estimator over screen triangles binned in a grid.
pub struct Regular<'a> {
    /// Screen triangles.
    pub tris: &'a [ScreenTriangle],
    /// Their grid (any margin: only pixel centres are sampled).
    pub grid: &'a TriangleGrid,
    /// Background colour.
    pub background: DVec3,
}

impl Estimator for Regular<'_> {
    type Scratch = ();
    #[inline]
    fn pixel(&self, i: u32, j: u32, _: &mut ()) -> DVec3 {
        pixel(self.tris, self.grid, i, j, self.background)
    }
}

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
