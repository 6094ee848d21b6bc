//! Textured triangles in the analytic reference: exact moments on texel cells plus a
//! converged quadrature, not a closed form.
//!
//! The image of a textured triangle is `c(x)·T(x)`, `c` its affine colour and `T` the
//! texture on level 0 with the sampler's magnification filter (what a point sample sees,
//! [`ScreenTexture::sample`]): the continuous picture every estimator approximates. Its
//! filter integral over a visible polygon `P` is `T_a·∫∫_P c·f + ∫∫_P c·(T − T_a)·f`, `T_a`
//! the texture at the pixel centre, the first part exact (the polygon's moments, as for
//! untextured triangles). The deviation is integrated cell by cell ([`deviation`]):
//!
//! - `P` is cut along the texture's lattice lines — texel edges for a nearest sampler,
//!   texel centres for a linear one, so that `T` is smooth (constant, or bilinear in texture
//!   space) on each cell. A lattice line `u·W = X` is the image line `W·(u/w) − X·(1/w) = 0`,
//!   affine in the pixel position, so cells are convex polygons, also under perspective.
//! - On each cell piece `C`: `(T(x_C) − T_a)·∫∫_C c·f` exactly (the moments, which handle the
//!   filter's truncation exactly), `x_C` the piece's centroid, plus `∫∫_C c·(T − T(x_C))·f`
//!   by quadrature — 0 for a nearest sampler (the value of a constant texel is exact up to
//!   the clipping tolerance), small and smooth for a linear one: the piece fanned into
//!   triangles, each mapped from the unit square (Duffy: `x = A + s·(B − A) + s·t·(C − B)`,
//!   Jacobian `s·|(B − A)×(C − B)|`) on `n × n` panels of 3×3-point Gauss–Legendre,
//!   `n = clamp(⌈ℓ / MAX_PANEL_PX⌉, 1, …)` for `ℓ` its longest edge in pixels, times a
//!   refinement factor (1 in the renderer).
//! - A polygon over more than [`MAX_CELLS`] cells (a grazing view of a fine texture) takes
//!   the Duffy quadrature of `c·(T − T_a)·f` on the whole polygon, its panels at most
//!   `1/PANELS_PER_TEXEL` level-0 texel long (at most [`MAX_PANELS`] a side).
//!
//! **Accuracy.** Nearest sampler: exact up to the polygon clipping tolerance (~1e-11).
//! Linear: the quadrature of a continuous, cell-wise smooth remainder; measured in
//! `engine::tests::textures::the_textured_analytic_reference_converges` (refinement 1
//! against 4). A constant texture gives a deviation of exactly 0 with a nearest sampler (so
//! the value is the untextured one's, bit for bit) and of rounding size with a linear one.

use super::polygon::{self, HalfPlane};
use super::FilterIntegrator;
use crate::setup::{ColorPlane, ScreenTexture};
use glam::{DVec2, DVec3};

/// Panels per level-0 texel along a fan triangle's longest edge (the fallback's rule).
pub const PANELS_PER_TEXEL: f64 = 4.0;

/// The most texel cells a polygon is cut into before the fallback quadrature.
pub const MAX_CELLS: usize = 4096;

/// The longest quadrature panel on a cell piece, in pixels (the filter varies over its σ).
pub const MAX_PANEL_PX: f64 = 0.25;

/// The most panels along each side of the unit square (`MAX_PANELS²` panels per triangle).
pub const MAX_PANELS: u32 = 96;

/// The 3-point Gauss–Legendre rule on `[0, 1]`: nodes `(1 ± √(3/5))/2, 1/2`, weights
/// `5/18, 8/18, 5/18` (Abramowitz & Stegun 25.4.29, mapped).
const GAUSS3_UNIT: [(f64, f64); 3] = [
    (0.112_701_665_379_258_3, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// Buffers for cutting polygons into cells.
#[derive(Debug, Default)]
pub struct CellScratch {
    column: Vec<DVec2>,
    cell: Vec<DVec2>,
    tmp: Vec<DVec2>,
}

/// `∫∫_P c·(T − T_a)·f` over the convex polygon `p` (pixel-local coordinates about
/// `centre`, positively oriented), see the module docs; `refine` multiplies the panels of
/// the quadrature (1 in the renderer; more to measure its convergence).
#[allow(clippy::too_many_arguments)]
pub fn deviation(
    p: &[DVec2],
    centre: DVec2,
    color: &ColorPlane,
    tex: &ScreenTexture,
    anchor: DVec3,
    integrator: &FilterIntegrator,
    refine: u32,
    scratch: &mut CellScratch,
) -> DVec3 {
    let density = |x: f64, y: f64| integrator.evaluate(x, y);
    let scale = tex.texel_scale();
    // The polygon's bounds in level-0 texels (a projective image of a convex polygon is
    // convex, so its vertices bound it).
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for v in p {
        let x = centre + *v;
        let t = tex.uv(x.x, x.y) * scale;
        lo = lo.min(t);
        hi = hi.max(t);
    }
    let offset = match tex.texture.sampler.mag {
        crate::texture::TexelFilter::Nearest => 0.0,
        crate::texture::TexelFilter::Linear => 0.5,
    };
    let first = (lo - offset).floor();
    let last = (hi - offset).floor();
    let cells = (last - first + DVec2::ONE).max(DVec2::ZERO);
    if !(cells.x.is_finite() && cells.y.is_finite()) || cells.x * cells.y > MAX_CELLS as f64 {
        return fallback(p, centre, color, tex, anchor, &density);
    }
    let eps = polygon::dist_eps(integrator.radius());
    let nonflat = !color.is_flat();
    let c0 = color.at(centre.x, centre.y);
    let mut sum = DVec3::ZERO;
    for i in 0..cells.x as i64 {
        let x0 = first.x + i as f64 + offset;
        scratch.column.clear();
        scratch.column.extend_from_slice(p);
        clip_lattice(
            &mut scratch.column,
            tex,
            centre,
            0,
            x0,
            scale.x,
            eps,
            &mut scratch.tmp,
        );
        if scratch.column.len() < 3 {
            continue;
        }
        for j in 0..cells.y as i64 {
            let y0 = first.y + j as f64 + offset;
            scratch.cell.clear();
            scratch.cell.extend_from_slice(&scratch.column);
            clip_lattice(
                &mut scratch.cell,
                tex,
                centre,
                1,
                y0,
                scale.y,
                eps,
                &mut scratch.tmp,
            );
            let cell = &scratch.cell;
            if cell.len() < 3
                || polygon::signed_area(cell) <= polygon::area_eps(integrator.radius())
            {
                continue;
            }
            let mid = cell.iter().copied().sum::<DVec2>() / cell.len() as f64 + centre;
            let t_cell = tex.sample(mid.x, mid.y);
            let m = integrator.moments(cell, nonflat);
            let c_moments = c0 * m[0]
                + if nonflat {
                    color.dx * m[1] + color.dy * m[2]
                } else {
                    DVec3::ZERO
                };
            sum += c_moments * (t_cell - anchor);
            if offset != 0.0 {
                // A linear sampler's smooth remainder on the cell.
                sum += smooth_remainder(cell, centre, color, tex, t_cell, &density, refine);
            }
        }
    }
    sum
}

/// Clips `poly` (pixel-local about `centre`) to the cell strip `x0 ≤ X < x0 + 1` of axis
/// `axis` (0: `X = u·size`, 1: `X = v·size`), both lines `size·(a/w) − X·(1/w) = 0` affine
/// in the pixel position (`1/w > 0`).
#[allow(clippy::too_many_arguments)]
fn clip_lattice(
    poly: &mut Vec<DVec2>,
    tex: &ScreenTexture,
    centre: DVec2,
    axis: usize,
    x0: f64,
    size: f64,
    eps: f64,
    tmp: &mut Vec<DVec2>,
) {
    let planes = &tex.planes;
    let at = planes.at(centre.x, centre.y);
    for (x, sign) in [(x0, 1.0), (x0 + 1.0, -1.0)] {
        // sign·(size·A − X·Q) ≥ 0 with A, Q affine in the pixel-local point.
        let g = |d: DVec3| sign * (size * d[axis] - x * d.z);
        let Some(h) = HalfPlane::new(g(planes.dx), g(planes.dy), g(at)) else {
            return;
        };
        polygon::clip(poly, &h, eps, tmp);
        if poly.len() < 3 {
            return;
        }
    }
}

/// `∫∫_C c·(T − t_cell)·f` on a cell piece by the Duffy quadrature (see the module docs).
fn smooth_remainder(
    cell: &[DVec2],
    centre: DVec2,
    color: &ColorPlane,
    tex: &ScreenTexture,
    t_cell: DVec3,
    density: &dyn Fn(f64, f64) -> f64,
    refine: u32,
) -> DVec3 {
    let mut sum = DVec3::ZERO;
    for k in 1..cell.len() - 1 {
        let tri = [cell[0], cell[k], cell[k + 1]];
        let longest = (tri[1] - tri[0])
            .length()
            .max((tri[2] - tri[1]).length())
            .max((tri[0] - tri[2]).length());
        let n = (longest / MAX_PANEL_PX).ceil().clamp(1.0, 64.0) as u32 * refine;
        sum += triangle(tri, centre, color, tex, t_cell, density, n);
    }
    sum
}

/// The fallback: `∫∫_P c·(T − T_a)·f` by the Duffy quadrature on the fan of `p`, panels at
/// most `1/PANELS_PER_TEXEL` level-0 texel long.
fn fallback(
    p: &[DVec2],
    centre: DVec2,
    color: &ColorPlane,
    tex: &ScreenTexture,
    anchor: DVec3,
    density: &dyn Fn(f64, f64) -> f64,
) -> DVec3 {
    let mut sum = DVec3::ZERO;
    for k in 1..p.len().saturating_sub(1) {
        let tri = [p[0], p[k], p[k + 1]];
        let texels = |q: DVec2, r: DVec2| {
            let (q, r) = (centre + q, centre + r);
            ((tex.uv(r.x, r.y) - tex.uv(q.x, q.y)) * tex.texel_scale()).length()
        };
        let longest = texels(tri[0], tri[1])
            .max(texels(tri[1], tri[2]))
            .max(texels(tri[2], tri[0]));
        let n = if longest.is_finite() {
            (longest * PANELS_PER_TEXEL)
                .ceil()
                .clamp(1.0, f64::from(MAX_PANELS)) as u32
        } else {
            MAX_PANELS
        };
        sum += triangle(tri, centre, color, tex, anchor, density, n);
    }
    sum
}

/// `∫∫ c·(T − anchor)·f` over one triangle by the Duffy map on `n × n` panels.
fn triangle(
    [a, b, c]: [DVec2; 3],
    centre: DVec2,
    color: &ColorPlane,
    tex: &ScreenTexture,
    anchor: DVec3,
    density: &dyn Fn(f64, f64) -> f64,
    n: u32,
) -> DVec3 {
    let (ab, bc) = (b - a, c - b);
    let jacobian = ab.perp_dot(bc).abs();
    if jacobian == 0.0 || !jacobian.is_finite() {
        return DVec3::ZERO;
    }
    let h = 1.0 / f64::from(n);
    let mut sum = DVec3::ZERO;
    for i in 0..n {
        for (xs, ws) in GAUSS3_UNIT {
            let s = h * (f64::from(i) + xs);
            for j in 0..n {
                for (xt, wt) in GAUSS3_UNIT {
                    let t = h * (f64::from(j) + xt);
                    let q = a + ab * s + bc * (s * t);
                    let f = density(q.x, q.y);
                    if f == 0.0 {
                        continue;
                    }
                    let x = centre + q;
                    let dev = tex.sample(x.x, x.y) - anchor;
                    sum += color.at(x.x, x.y) * dev * (ws * wt * s * f);
                }
            }
        }
    }
    sum * (jacobian * h * h)
}
