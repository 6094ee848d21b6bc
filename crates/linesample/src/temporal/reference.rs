//! Reference renderers that need no exact analytic method, for temporal studies and tests
//! before `analytic` is available (and as independent cross-checks after).
//!
//! - [`edge_exact`]: exact for one straight edge under a radially symmetric filter. The
//!   filter integral over a half-plane whose boundary lies at signed distance `d` from the
//!   pixel centre (positive when the centre is inside) is the marginal's summed-area table
//!   at `d`, `T(d) = ∫_{−R}^{d} m` (Jones & Perry §2; `m` is the projection of `f` on the
//!   boundary's normal, the same for every direction when `f` is radial). A triangle whose
//!   other two edge lines stay at least `R` from the centre meets the footprint exactly as
//!   that half-plane does (or not at all), so the value is `bg + (c − bg)·T(d)`.
//! - [`grid_reference`]: `K × K` point samples on a regular grid over the footprint square
//!   `[−R, R]²`, each weighted by the filter and normalized by the summed weights. Its error
//!   falls like `1/K` at edges (a regular grid aliases), which is why it is a stand-in: with
//!   `K = 32` (about 800 samples in the paper filter's unit disk) it is far finer than the
//!   methods it judges, deterministic, and needs no seed.

use crate::engine::for_each_chunk;
use crate::error::FilterError;
use crate::film::{to_pixel, Image};
use crate::filter::{FilterSpec, Support};
use crate::frame::Frame;
use crate::sample::nearest::shade_point;
use crate::scene::Scene;
use glam::DVec3;

/// Largest `K` of [`grid_reference`] (K² point samples per pixel).
pub const MAX_GRID: u32 = 256;

/// Why a reference image could not be rendered.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReferenceError {
    /// [`grid_reference`] with `K` outside `1..=MAX_GRID`.
    #[error("grid size must be between 1 and {MAX_GRID}, got {0}")]
    GridSize(u32),
    /// [`grid_reference`]: the filter request is invalid (the message names the filter).
    #[error("filter: {0}")]
    GridFilter(FilterError),
    /// [`edge_exact`]: the filter request is invalid (the filter's own message).
    #[error(transparent)]
    EdgeFilter(FilterError),
    /// [`edge_exact`] with a filter that is not radially symmetric (described).
    #[error("edge-exact needs a radially symmetric filter (gaussian), not {0}")]
    NotRadial(String),
    /// [`edge_exact`] on a scene that is not one flat-coloured pixel-space triangle.
    #[error(
        "edge-exact needs a pixel-space scene of one flat-coloured triangle (like builtin:edge)"
    )]
    NotOneTriangle,
    /// [`edge_exact`]: a pixel's footprint meets two of the triangle's edge lines.
    #[error(
        "edge-exact: pixel ({i}, {j}) is within the filter radius of two edges of the triangle"
    )]
    TwoEdges {
        /// Column.
        i: u32,
        /// Row.
        j: u32,
    },
}

/// Fills `image` row by row with `f(i, j)`, in parallel under the `parallel` feature (rows
/// are independent, so the result does not depend on the thread count).
fn fill(image: &mut Image, f: impl Fn(u32, u32) -> DVec3 + Sync) {
    let w = image.width as usize;
    let row = |j: usize, out: &mut [[f32; 3]], _: &mut ()| {
        for (i, px) in out.iter_mut().enumerate() {
            *px = to_pixel(f(i as u32, j as u32));
        }
    };
    for_each_chunk(&mut image.pixels, w, row);
}

/// The `K × K` filter-weighted regular-grid supersampling of `scene` (module docs).
pub fn grid_reference(scene: &Scene, filter: &FilterSpec, k: u32) -> Result<Image, ReferenceError> {
    if k == 0 || k > MAX_GRID {
        return Err(ReferenceError::GridSize(k));
    }
    let frame = Frame::new(scene, filter).map_err(ReferenceError::GridFilter)?;
    let f = frame.filter();
    let r = f.radius();
    let grid = frame.grid(r);
    let step = 2.0 * r / k as f64;
    let offsets: Vec<f64> = (0..k).map(|a| -r + (a as f64 + 0.5) * step).collect();
    let mut image = Image::new(scene.width, scene.height);
    fill(&mut image, |i, j| {
        let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
        let cands = grid.candidates(i, j);
        let (mut sum, mut wsum) = (DVec3::ZERO, 0.0);
        for &dy in &offsets {
            for &dx in &offsets {
                let w = f.evaluate(dx, dy);
                if w == 0.0 {
                    continue;
                }
                let c = shade_point(
                    frame.triangles(),
                    cands.iter().copied(),
                    cx + dx,
                    cy + dy,
                    scene.background,
                );
                sum += c * w;
                wsum += w;
            }
        }
        if wsum > 0.0 {
            sum / wsum
        } else {
            scene.background
        }
    });
    Ok(image)
}

/// The exact image of a one-triangle pixel-space scene where every pixel's filter footprint
/// meets at most one of the triangle's edge lines (module docs). Errors name what does not
/// fit: a camera, several triangles, vertex colours, a non-radial filter, or a pixel near
/// two edges.
pub fn edge_exact(scene: &Scene, filter: &FilterSpec) -> Result<Image, ReferenceError> {
    let f = filter.build().map_err(ReferenceError::EdgeFilter)?;
    if f.support() != Support::Disk {
        return Err(ReferenceError::NotRadial(f.describe()));
    }
    if scene.camera.is_some() || scene.triangles.len() != 1 || !scene.triangles[0].is_flat() {
        return Err(ReferenceError::NotOneTriangle);
    }
    let t = &scene.triangles[0];
    let v = t.v;
    let area2 = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    // Each edge line as (unit inward normal, offset): signed distance = n·p + c.
    let lines: Vec<(f64, f64, f64)> = (0..3)
        .map(|e| {
            let (a, b) = (v[e], v[(e + 1) % 3]);
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let len = dx.hypot(dy);
            let s = area2.signum() / len;
            let (nx, ny) = (-dy * s, dx * s);
            (nx, ny, -(nx * a.x + ny * a.y))
        })
        .collect();
    let r = f.radius();
    let (c, bg) = (t.colors[0], scene.background);
    let mut bad: Option<(u32, u32)> = None;
    let mut image = Image::new(scene.width, scene.height);
    let value = |i: u32, j: u32| -> Option<DVec3> {
        let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
        let d: Vec<f64> = lines.iter().map(|l| l.0 * x + l.1 * y + l.2).collect();
        let near: Vec<f64> = d.iter().copied().filter(|d| d.abs() < r).collect();
        let inside_far = d.iter().all(|&d| d > -r);
        match near.as_slice() {
            [] => Some(if inside_far { c } else { bg }),
            [d0] => Some(if inside_far {
                bg + (c - bg) * f.cdf(*d0)
            } else {
                bg
            }),
            _ => None,
        }
    };
    // One pass to find a pixel that does not fit; the image is filled only when all do.
    'rows: for j in 0..scene.height {
        for i in 0..scene.width {
            if value(i, j).is_none() {
                bad = Some((i, j));
                break 'rows;
            }
        }
    }
    if let Some((i, j)) = bad {
        return Err(ReferenceError::TwoEdges { i, j });
    }
    fill(&mut image, |i, j| value(i, j).unwrap_or(bg));
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::{generate, BuiltinOptions};
    use crate::render::{render, RenderOptions};

    fn edge(angle: f64, offset: f64) -> Scene {
        let o = BuiltinOptions {
            width: Some(8),
            height: Some(8),
            angle,
            offset,
            count: None,
        };
        generate("edge", &o).unwrap().validate().unwrap()
    }

    /// Jones & Perry §4 (Fig. 4): at 0° and 90° line sampling equals analytic antialiasing.
    /// Both are computed independently here (line sampling through the full engine, the
    /// reference from `T(d)`), so agreement to f32 precision (1e-6) checks both.
    #[test]
    fn edge_exact_equals_line_sampling_for_axis_aligned_edges() {
        for (angle, offset) in [(0.0, 0.3), (90.0, -0.17), (0.0, 0.0)] {
            let scene = edge(angle, offset);
            let exact = edge_exact(&scene, &FilterSpec::default()).unwrap();
            let line = render(&scene, &RenderOptions::default(), None).unwrap();
            let diff = exact.max_abs_diff(&line);
            assert!(diff < 1e-6, "angle {angle}: {diff}");
            // The edge passes through the image, so some pixels are partial.
            assert!(exact.pixels.iter().any(|p| p[0] > 0.05 && p[0] < 0.95));
        }
    }

    /// The grid reference converges to the exact value at a 30° edge: a regular grid's
    /// error at an edge is at most a fraction of one grid cell's weight, so halving the cell
    /// roughly halves it. Tolerances: K = 64 within 0.01 (observed ~1e-3).
    #[test]
    fn grid_reference_converges_to_edge_exact() {
        let scene = edge(30.0, 0.21);
        let exact = edge_exact(&scene, &FilterSpec::default()).unwrap();
        let coarse = grid_reference(&scene, &FilterSpec::default(), 8).unwrap();
        let fine = grid_reference(&scene, &FilterSpec::default(), 64).unwrap();
        let (ec, ef) = (exact.max_abs_diff(&coarse), exact.max_abs_diff(&fine));
        assert!(ef < 0.01, "K = 64: {ef}");
        assert!(ef < ec, "K = 64 ({ef}) not better than K = 8 ({ec})");
    }

    #[test]
    fn edge_exact_refuses_what_it_cannot_do() {
        let scene = edge(0.0, 0.0);
        let boxed = FilterSpec::of(crate::filter::FilterKind::Box);
        assert_eq!(
            edge_exact(&scene, &boxed).unwrap_err().to_string(),
            "edge-exact needs a radially symmetric filter (gaussian), not box (radius 0.5)"
        );
        let star = generate("starburst", &BuiltinOptions::default())
            .unwrap()
            .validate()
            .unwrap();
        assert_eq!(
            edge_exact(&star, &FilterSpec::default()).unwrap_err(),
            ReferenceError::NotOneTriangle
        );
        let mut desc = generate("edge", &BuiltinOptions::default()).unwrap();
        desc.triangles[0].v = [[10.0, 10.0, 0.0], [11.0, 10.0, 0.0], [10.0, 11.0, 0.0]];
        let small = desc.validate().unwrap();
        assert!(edge_exact(&small, &FilterSpec::default())
            .unwrap_err()
            .to_string()
            .contains("is within the filter radius of two edges"));
        assert_eq!(
            grid_reference(&scene, &FilterSpec::default(), 0)
                .unwrap_err()
                .to_string(),
            "grid size must be between 1 and 256, got 0"
        );
    }
}
