//! Textured triangles in the analytic reference: a converged quadrature, not a closed form.
//!
//! The image of a textured triangle is `c(x)·T(x)`, `c` its affine colour and `T` the
//! texture on level 0 with the sampler's magnification filter (what a point sample sees,
//! [`ScreenTexture::sample`]): the continuous picture every estimator approximates. Its
//! filter integral over a visible polygon `P` is split as
//!
//! ```text
//! ∫∫_P c·T·f = T_a·∫∫_P c·f + ∫∫_P c·(T − T_a)·f,
//! ```
//!
//! `T_a` the texture at the pixel centre: the first part is exact (the polygon's filter
//! moments, as for untextured triangles), the second, the deviation, is integrated here:
//! each convex polygon is fanned into triangles, each triangle mapped from the unit square
//! (Duffy: `x = A + s·(B − A) + s·t·(C − B)`, Jacobian `s·|(B − A)×(C − B)|`), and the
//! square cut into `n × n` panels of 3×3-point Gauss–Legendre, with
//! `n = clamp(⌈PANELS_PER_TEXEL · ℓ⌉, 1, MAX_PANELS)` for `ℓ` the triangle's longest edge in
//! level-0 texels, so that no panel is longer than `1/PANELS_PER_TEXEL` texel.
//!
//! **Accuracy.** The integrand is smooth inside texel cells and kinked (linear sampler) or
//! broken (nearest) on texel lines, so the rule converges like `O(h²)` (`O(h)` across
//! breaks) in the panel size `h`, its errors of both signs averaging out over many texels.
//! Measured in `engine::tests::textures` (`the_textured_analytic_reference_converges`):
//! doubling `PANELS_PER_TEXEL` changes a pixel by at most the tolerance stated there. A
//! constant texture gives a deviation of exactly 0 with a nearest sampler (so the value is
//! the untextured one's, bit for bit) and of rounding size with a linear one.

use crate::setup::{ColorPlane, ScreenTexture};
use glam::{DVec2, DVec3};

/// Panels per level-0 texel along a fan triangle's longest edge.
pub const PANELS_PER_TEXEL: f64 = 4.0;

/// The most panels along each side of the unit square (`MAX_PANELS²` panels per triangle).
pub const MAX_PANELS: u32 = 96;

/// The 3-point Gauss–Legendre rule on `[0, 1]`: nodes `(1 ± √(3/5))/2, 1/2`, weights
/// `5/18, 8/18, 5/18` (Abramowitz & Stegun 25.4.29, mapped).
const GAUSS3_UNIT: [(f64, f64); 3] = [
    (0.112_701_665_379_258_3, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// `∫∫_P c·(T − T_a)·f` over the convex polygon `p` (pixel-local coordinates about
/// `centre`), `f = density` in pixel-local coordinates (see the module docs); `panels`
/// overrides the rule's panel count (for the convergence test).
pub fn deviation(
    p: &[DVec2],
    centre: DVec2,
    color: &ColorPlane,
    tex: &ScreenTexture,
    anchor: DVec3,
    density: &dyn Fn(f64, f64) -> f64,
    panels_per_texel: Option<f64>,
) -> DVec3 {
    let mut sum = DVec3::ZERO;
    for k in 1..p.len().saturating_sub(1) {
        sum += triangle(
            [p[0], p[k], p[k + 1]],
            centre,
            color,
            tex,
            anchor,
            density,
            panels_per_texel.unwrap_or(PANELS_PER_TEXEL),
        );
    }
    sum
}

/// [`deviation`] over one triangle of the fan.
fn triangle(
    [a, b, c]: [DVec2; 3],
    centre: DVec2,
    color: &ColorPlane,
    tex: &ScreenTexture,
    anchor: DVec3,
    density: &dyn Fn(f64, f64) -> f64,
    per_texel: f64,
) -> DVec3 {
    let (ab, bc) = (b - a, c - b);
    let jacobian = ab.perp_dot(bc).abs();
    if jacobian == 0.0 || !jacobian.is_finite() {
        return DVec3::ZERO;
    }
    let texels = |q: DVec2, r: DVec2| {
        let (q, r) = (centre + q, centre + r);
        ((tex.uv(r.x, r.y) - tex.uv(q.x, q.y)) * tex.texel_scale()).length()
    };
    let longest = texels(a, b).max(texels(b, c)).max(texels(c, a));
    let n = if longest.is_finite() {
        (longest * per_texel)
            .ceil()
            .clamp(1.0, f64::from(MAX_PANELS)) as u32
    } else {
        MAX_PANELS
    };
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
