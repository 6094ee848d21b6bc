//! Textured pieces of a line sample: the texture integrated along the piece against the
//! filter's marginal.
//!
//! A visible piece of a textured triangle covers a stretch of texture (a straight one: a
//! projective map sends lines to lines). Its filtered value is
//!
//! ```text
//! ∫ (c₀ + c₁·τ) · T(uv(τ), λ(τ)) · f(τ) dτ   over the piece's places [τ₀, τ₁],
//! ```
//!
//! with `c₀ + c₁·τ` the colour plane along the sample (as untextured pieces have it), `f`
//! the filter's marginal density, `T` the texture filtered trilinearly
//! ([`Texture::sample_lod`](crate::texture::Texture::sample_lod)) on the mip level `λ` of the
//! footprint *across* the sample: `λ = log₂ |∂(u·W, v·H)/∂n|`, the number of level-0 texels
//! that one pixel's width spans perpendicular to the sample (`n` the unit normal of the
//! sample; `W × H` the texture's size). Along the sample nothing is prefiltered: the
//! quadrature integrates the texture there.
//!
//! **The rule.** The integral is split as `T_a·(exact) + Σ (quadrature of T − T_a)`: `T_a`
//! is the texture at the piece's midpoint, whose part `(c₀·T_a)·(F(τ₁) − F(τ₀)) +
//! (c₁·T_a)·(M(τ₁) − M(τ₀))` the filter's tables give exactly (`F` the marginal's cdf, `M`
//! its first moment, as for untextured pieces), and only the deviation `T − T_a` goes to the
//! quadrature: 3-point Gauss–Legendre panels at most [`MAX_PANEL_PX`] long on each stretch
//! between the lines where the texture is not smooth — the texel edges (nearest) or centres
//! (linear) of level 0 when the texture is magnified (`λ ≤ 0`), the texel centres of the two
//! levels blended when it is minified — found exactly on the projective map (`breaks`);
//! between them the integrand is smooth (a polynomial of degree 2 in texture space times
//! the filter). A piece
//! that crosses more than [`MAX_BREAKS`] lines (long, at a grazing angle, where the footprint
//! across is much smaller than along) takes `n = clamp(⌈PANELS_PER_TEXEL · ℓ⌉, 1,
//! MAX_PANELS)` uniform panels instead, `ℓ` its length in texels of its level. A constant
//! texture thus gives the untextured value times the constant, up to rounding (the
//! deviation is 0 or an ulp). The filter's own non-smooth places are handled too: a
//! separable profile's knots split the stretches, and the Gaussian's marginal, which goes
//! like `√(R² − τ²)` at the ends of its support, is integrated in `θ = asin(τ/R)`
//! (`panel`). The error of the rule against the same stretches cut into 64 panels each is
//! measured in `engine::tests::textures::texture_quadrature_error`.
//!
//! Under [`Placement::Distance`](crate::method::placement::Placement) a boundary's place is
//! not its position (an image edge is placed at its distance from the centre, a boundary
//! inside a surface on the surface's affine map between them): a piece's places stand for
//! its positions on the affine map between them ([`PieceSpan`]), and the texture and the
//! colour are read at those positions, inside the piece, never where its triangle is not
//! (issue 29). (When a boundary inside a surface was placed at the last image edge's place,
//! the map stretched the last piece over the surface, and the texture was read at the
//! places themselves instead; since the surface map, the two give the same RMSE on
//! `builtin:texture-checker`.)

use crate::filter::{Filter, Support};
use crate::method::placement::{gradient_piece, position_of};
use crate::setup::{ColorPlane, ScreenTexture};
use crate::texture::{TexelFilter, Texture};
use glam::{DVec2, DVec3};

/// Gauss–Legendre panels per texel of the piece's length (see the module docs).
pub const PANELS_PER_TEXEL: f64 = 2.0;

/// The most panels on one piece (a piece across 32 or more texels of its level).
pub const MAX_PANELS: u32 = 64;

/// The 3-point Gauss–Legendre rule on `[−1, 1]`: nodes `0, ±√(3/5)`, weights `8/9, 5/9`
/// (exact for polynomials of degree 5; Abramowitz & Stegun 25.4.29).
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// Where a piece lies: the sample's centre and unit direction, the piece's places (where
/// the filter is looked up) and its positions along the sample (where the texture is read).
#[derive(Clone, Copy, Debug)]
pub struct PieceSpan {
    /// The sample's centre.
    pub center: DVec2,
    /// The sample's unit direction.
    pub unit: DVec2,
    /// The piece's places `[τ₀, τ₁]`.
    pub places: (f64, f64),
    /// The piece's positions `[a, b]` along the sample.
    pub positions: (f64, f64),
}

impl PieceSpan {
    /// The position along the sample of place `tau` ([`position_of`]).
    fn position(&self, tau: f64) -> f64 {
        position_of(tau, self.places, self.positions)
    }

    /// The image point at place `tau`.
    fn point(&self, tau: f64) -> DVec2 {
        self.center + self.unit * self.position(tau)
    }
}

/// The mip level of the footprint across the sample at `p` (see the module docs).
fn lod_at(tex: &ScreenTexture, p: DVec2, across: DVec2) -> f64 {
    (tex.uv_derivative(p.x, p.y, across) * tex.texel_scale())
        .length()
        .log2()
}

/// The texture at `p`, on the level of the footprint across the sample there.
fn texel_at(tex: &ScreenTexture, p: DVec2, across: DVec2) -> DVec3 {
    let uv = tex.uv(p.x, p.y);
    tex.texture.sample_lod(uv.x, uv.y, lod_at(tex, p, across))
}

/// The number of uniform panels for a piece `texels` long at its level, when it crosses
/// more than [`MAX_BREAKS`] lattice lines.
pub fn panels(texels: f64) -> u32 {
    if texels.is_nan() {
        return MAX_PANELS;
    }
    (texels * PANELS_PER_TEXEL)
        .ceil()
        .clamp(1.0, f64::from(MAX_PANELS)) as u32
}

/// The most lattice lines a piece is split at; beyond, uniform panels ([`panels`]).
pub const MAX_BREAKS: usize = 32;

/// The lines where the texture seen at level of detail `lod` is not smooth, each as
/// `(spacing in u, spacing in v, offset)` in level-0 texels (lines at `(k + offset)·spacing`):
/// at `lod ≤ 0` the texel edges (nearest) or centres (linear) of level 0; above, the texel
/// centres of the two levels that trilinear filtering blends.
fn lattices(texture: &Texture, lod: f64) -> ([(f64, f64, f64); 2], usize) {
    let (w0, h0) = texture.level_size(0);
    let (w0, h0) = (f64::from(w0), f64::from(h0));
    if lod.is_nan() || lod <= 0.0 {
        let offset = match texture.sampler.mag {
            TexelFilter::Nearest => 0.0,
            TexelFilter::Linear => 0.5,
        };
        return ([(1.0, 1.0, offset); 2], 1);
    }
    let top = (texture.level_count() - 1) as f64;
    let lod = lod.min(top);
    let level = lod.floor() as usize;
    let at = |l: usize| {
        let (w, h) = texture.level_size(l);
        (w0 / f64::from(w), h0 / f64::from(h), 0.5)
    };
    let both = lod > lod.floor();
    ([at(level), at(level + 1)], if both { 2 } else { 1 })
}

/// The places inside `(τ₀, τ₁)` where the piece crosses a lattice line of the texture at
/// level of detail `lod` ([`lattices`]), sorted, in `out[1..n - 1]` with `out[0] = τ₀` and
/// `out[n - 1] = τ₁`; `None` when there are more than [`MAX_BREAKS`]. A lattice line
/// `u·W = X` is the image line `W·(u/w) = X·(1/w)`, met where the affine planes along the
/// piece give `s = (X·Q₀ − W·A₀)/(W·A′ − X·Q′)` (`A = u/w`, `Q = 1/w` and their slopes).
fn breaks(
    tex: &ScreenTexture,
    span: &PieceSpan,
    lod: f64,
    out: &mut [f64; MAX_BREAKS + 2],
) -> Option<usize> {
    let (t0, t1) = span.places;
    let (a, b) = span.positions;
    let start = span.center + span.unit * a;
    let q0 = tex.planes.at(start.x, start.y);
    let dq = (tex.planes.dx * span.unit.x + tex.planes.dy * span.unit.y) * (b - a);
    let scale = tex.texel_scale();
    let (lines, count) = lattices(&tex.texture, lod);
    let mut n = 1;
    out[0] = t0;
    for &(su, sv, offset) in &lines[..count] {
        for (size, spacing, a0, da) in [(scale.x, su, q0.x, dq.x), (scale.y, sv, q0.y, dq.y)] {
            let at = |s: f64| size * (a0 + s * da) / (q0.z + s * dq.z);
            let (x0, x1) = (at(0.0), at(1.0));
            let (lo, hi) = (x0.min(x1) / spacing - offset, x0.max(x1) / spacing - offset);
            if !(lo.is_finite() && hi.is_finite()) || hi - lo > MAX_BREAKS as f64 {
                return None;
            }
            for k in (lo.ceil() as i64)..=(hi.floor() as i64) {
                let x = (k as f64 + offset) * spacing;
                let s = (x * q0.z - size * a0) / (size * da - x * dq.z);
                if s > 0.0 && s < 1.0 {
                    if n > MAX_BREAKS {
                        return None;
                    }
                    out[n] = t0 + s * (t1 - t0);
                    n += 1;
                }
            }
        }
    }
    out[1..n].sort_unstable_by(f64::total_cmp);
    out[n] = t1;
    Some(n + 1)
}

/// One Gauss–Legendre panel of the deviation on the places `[lo, hi]`. For a disk-supported
/// filter (the Gaussian), whose marginal behaves like `√(R² − τ²)` at the support's ends,
/// the panel is integrated in `θ` with `τ = R·sin θ` (`dτ = R·cos θ dθ`), which makes the
/// integrand smooth there; separable filters are split at their profile's knots by the
/// caller.
fn panel(filter: &Filter, lo: f64, hi: f64, integrand: &impl Fn(f64) -> DVec3) -> DVec3 {
    let r = filter.radius();
    let mut sum = DVec3::ZERO;
    if filter.support() == Support::Disk {
        let (a, b) = (
            (lo / r).clamp(-1.0, 1.0).asin(),
            (hi / r).clamp(-1.0, 1.0).asin(),
        );
        if b <= a {
            return DVec3::ZERO;
        }
        for (x, w) in GAUSS3 {
            let theta = a + 0.5 * (b - a) * (x + 1.0);
            let tau = r * theta.sin();
            sum += integrand(tau) * (w * r * theta.cos());
        }
        return sum * (0.5 * (b - a));
    }
    for (x, w) in GAUSS3 {
        sum += integrand(lo + 0.5 * (hi - lo) * (x + 1.0)) * w;
    }
    sum * (0.5 * (hi - lo))
}

/// The longest panel, in pixels (places): the filter itself varies on the scale of its σ
/// (0.5 px by default), over which one 3-point panel is accurate to about 1e-6 (measured in
/// `texture_quadrature_error`; a whole 2 px stretch in one panel was off by 2e-3).
pub const MAX_PANEL_PX: f64 = 0.5;

/// `[lo, hi]` in panels: split at the separable profile's knots inside it, each part cut into
/// `refine` times as many equal panels as make them at most [`MAX_PANEL_PX`] long.
fn panels_between(
    filter: &Filter,
    lo: f64,
    hi: f64,
    refine: u32,
    integrand: &impl Fn(f64) -> DVec3,
) -> DVec3 {
    let mut sum = DVec3::ZERO;
    let mut from = lo;
    let knots = filter.profile().map_or(&[][..], |p| p.knots());
    for &k in knots.iter().filter(|&&k| k > lo && k < hi).chain([&hi]) {
        let pieces = ((k - from) / MAX_PANEL_PX).ceil().clamp(1.0, 64.0) as u32;
        let refine = pieces * refine;
        let h = (k - from) / f64::from(refine);
        for i in 0..refine {
            let a = from + h * f64::from(i);
            let b = if i + 1 == refine { k } else { a + h };
            sum += panel(filter, a, b, integrand);
        }
        from = k;
    }
    sum
}

/// The filtered value of a textured piece with colour `c0 + c1·τ` (see the module docs):
/// each stretch between the texture's lattice lines in `refine` panels (1 for the rule; more
/// for the measurement's fine reference), or uniform panels when the piece crosses too many
/// lines.
pub fn filtered(
    filter: &Filter,
    tex: &ScreenTexture,
    span: &PieceSpan,
    (colour, (c0, c1)): (&ColorPlane, (DVec3, DVec3)),
    refine: u32,
) -> DVec3 {
    let (t0, t1) = span.places;
    if t1 <= t0 {
        return DVec3::ZERO;
    }
    let across = DVec2::new(-span.unit.y, span.unit.x);
    let mid = span.point(0.5 * (t0 + t1));
    let anchor = texel_at(tex, mid, across);
    // The colour's part, as an untextured piece has it (read inside the piece), times the
    // anchor texel.
    let mass = (
        filter.cdf(t1) - filter.cdf(t0),
        filter.moment(t1) - filter.moment(t0),
    );
    let pieces = (span.places, span.positions);
    let exact = anchor * gradient_piece((c0, c1), mass, pieces, colour, filter.is_non_negative());
    let lod = lod_at(tex, mid, across);
    let integrand = |tau: f64| {
        let density = filter.marginal(tau);
        if density == 0.0 {
            return DVec3::ZERO;
        }
        let t = texel_at(tex, span.point(tau), across) - anchor;
        colour.clamp(c0 + c1 * span.position(tau)) * t * density
    };
    let mut edges = [0.0; MAX_BREAKS + 2];
    let mut deviation = DVec3::ZERO;
    match breaks(tex, span, lod, &mut edges) {
        Some(count) => {
            for w in edges[..count].windows(2) {
                deviation += panels_between(filter, w[0], w[1], refine, &integrand);
            }
        }
        None => {
            let (pa, pb) = (span.point(t0), span.point(t1));
            let scale = tex.texel_scale();
            let length = ((tex.uv(pb.x, pb.y) - tex.uv(pa.x, pa.y)) * scale).length();
            let n = panels(length / lod.max(0.0).exp2()) * refine;
            let h = (t1 - t0) / f64::from(n);
            for k in 0..n {
                let lo = t0 + h * f64::from(k);
                deviation += panels_between(filter, lo, lo + h, 1, &integrand);
            }
        }
    }
    exact + deviation
}
