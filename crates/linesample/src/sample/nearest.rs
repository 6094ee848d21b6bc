//! Point samples: the nearest triangle covering a point.

use crate::setup::ScreenTriangle;
use glam::DVec3;

/// The colour seen at `(x, y)`: that of the nearest triangle containing the point (top-left
/// rule on edges, exact depth ties to the lower source index), times its texture if it has
/// one ([`ScreenTriangle::shade`]), or `background`.
#[inline]
pub fn shade_point(
    tris: &[ScreenTriangle],
    candidates: impl IntoIterator<Item = u32>,
    x: f64,
    y: f64,
    background: DVec3,
) -> DVec3 {
    let mut best: Option<(f64, u32, usize)> = None;
    for idx in candidates {
        let t = &tris[idx as usize];
        if x < t.bounds[0] || x > t.bounds[2] || y < t.bounds[1] || y > t.bounds[3] {
            continue;
        }
        if !t.contains(x, y) {
            continue;
        }
        let key = (t.depth_at(x, y), t.source, idx as usize);
        if best.is_none_or(|b| (key.0, key.1) < (b.0, b.1)) {
            best = Some(key);
        }
    }
    match best {
        Some((_, _, i)) => tris[i].shade(x, y),
        None => background,
    }
}
