//! Textured pieces of a line sample (issue 29 item 4, textures at line speed): the texture
//! read a few times per piece and filtered along the sample with the marginal's tables,
//! [`by_cells`]. Both engines call it, so the scanline engine line samples textured scenes
//! itself.
//!
//! **What it approximates.** A visible piece of a textured triangle stands for the strip of
//! the pixel's footprint over its places along the sample and the filter's whole extent
//! across it, so its value should be `∫∫ c·T·f` over that strip (`c` the triangle's colour
//! plane, `T` its texture on level 0 with its sampler, what `analytic` integrates, `f` the
//! filter). A line sample is exact across its line only where the image is constant across
//! it; a texture of about a texel per pixel is not, so the piece's texture is read across the
//! line too.
//!
//! **The rule** ([`by_cells`]): the piece is cut where it meets one of [`CELLS`] cells of
//! equal filter mass (and, for a magnified texture, at its texel edges or centres), each
//! stretch worth the texture averaged over the stretch's footprint (reads at the midpoints
//! of equal parts of it along and across, mip-mapped to their size) times the colour at the
//! centroid of the filter's mass on the stretch times that mass. It is exact along the
//! sample for a magnified nearest texture, a weighted mean of colour × texel values (so a
//! non-negative filter keeps the pixel in their range), and measured against the strip
//! integral in `engine::tests::textures::textured_pieces_against_the_strip_integral`.
//!
//! **What it replaced** (before 2026-12-25): a Gauss–Legendre quadrature along the sample,
//! split at every texel line, on the mip level of the footprint across it, and blind to the
//! texture across the line; run on the per-pixel engine only. `linesample frontier --scenes
//! textured-torus --runs 5`, one thread, against analytic: `line` 0.184 s → 0.071 s, RMSE
//! 0.00201 → 0.00132 (`point:16`: 0.093 s, 0.00098). The figures that chose the rule's
//! constants are in their doc comments.
//!
//! Under [`Placement::Distance`](crate::method::placement::Placement) a boundary's place is
//! not its position (an image edge is placed at its distance from the centre, a boundary
//! inside a surface on the surface's affine map between them): a piece's places stand for
//! its positions on the affine map between them ([`PieceSpan`]), and the texture and the
//! colour are read at those positions, inside the piece, never where its triangle is not
//! (issue 29).

use crate::edge::EdgeEquation;
use crate::filter::{Filter, Kernel};
use crate::method::placement::position_of;
use crate::setup::{ColorPlane, ScreenTexture};
use crate::texture::{TexelFilter, Texture};
use glam::{DVec2, DVec3};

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

/// The most lattice lines a piece is split at; beyond, it is read as a minified one
/// ([`by_cells`]).
pub const MAX_BREAKS: usize = 32;

/// The lines where level 0 of `texture` is not smooth, in level-0 texels: the texel edges
/// (offset 0) for a nearest sampler, the texel centres (offset ½) for a linear one.
fn lattice_offset(texture: &Texture) -> f64 {
    match texture.sampler.mag {
        TexelFilter::Nearest => 0.0,
        TexelFilter::Linear => 0.5,
    }
}

/// The places inside `(τ₀, τ₁)` where the piece crosses a lattice line of level 0
/// ([`lattice_offset`]), sorted, in `out[1..n - 1]` with `out[0] = τ₀` and `out[n - 1] = τ₁`;
/// `None` when there are more than [`MAX_BREAKS`]. A lattice line `u·W = X` is the image
/// line `W·(u/w) = X·(1/w)`, met where the affine planes along the piece give
/// `s = (X·Q₀ − W·A₀)/(W·A′ − X·Q′)` (`A = u/w`, `Q = 1/w` and their slopes).
fn breaks(tex: &ScreenTexture, span: &PieceSpan, out: &mut [f64; MAX_BREAKS + 2]) -> Option<usize> {
    let (t0, t1) = span.places;
    let (a, b) = span.positions;
    let start = span.center + span.unit * a;
    let q0 = tex.planes.at(start.x, start.y);
    let dq = (tex.planes.dx * span.unit.x + tex.planes.dy * span.unit.y) * (b - a);
    let scale = tex.texel_scale();
    let offset = lattice_offset(&tex.texture);
    let mut n = 1;
    out[0] = t0;
    for (size, a0, da) in [(scale.x, q0.x, dq.x), (scale.y, q0.y, dq.y)] {
        let at = |s: f64| size * (a0 + s * da) / (q0.z + s * dq.z);
        let (x0, x1) = (at(0.0), at(1.0));
        let (lo, hi) = (x0.min(x1) - offset, x0.max(x1) - offset);
        if !(lo.is_finite() && hi.is_finite()) || hi - lo > MAX_BREAKS as f64 {
            return None;
        }
        for k in (lo.ceil() as i64)..=(hi.floor() as i64) {
            let x = k as f64 + offset;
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
    out[1..n].sort_unstable_by(f64::total_cmp);
    out[n] = t1;
    Some(n + 1)
}

/// Cells of a line sample's support that [`by_cells`] cuts pieces in: [`CELLS`] cells of equal filter mass for a non-negative filter (the
/// quantiles of its marginal), of equal length for a signed one (whose cdf is not monotone).
pub const CELLS: usize = 4;

/// The most reads one stretch is split into along, and as many across, where its footprint
/// is long and narrow in texels ([`by_cells`]). 8 left the grazing inner rim of the
/// textured torus at RMSE 0.00158 against analytic, 16 at 0.00152, 32 no better.
pub const MAX_ANISOTROPY: u32 = 16;

/// How many levels finer than its footprint a read of a minified texture is taken
/// ([`by_cells`]). Trilinear filtering on the footprint's own level blurs over about three
/// times the footprint (the level's box times its bilinear tent), wider than the pixel
/// filter it stands for, and a finer level is sharper; but reads farther apart than the
/// level's texels alias. Measured against analytic, RMSE at bias 0 / 0.5 / 1: the textured
/// torus at 256² 0.00152 / 0.00133 / 0.00124, the minified half of `texture-checker` at
/// 128×64 0.00028 / 0.00486 / 0.01541 (the quadrature this rule replaced: 0.00013). The
/// checker's aliasing decides: 0.
pub const LOD_BIAS: f64 = 0.0;

/// The fewest reads across the sample per stretch ([`by_cells`]): a line sample sees the
/// image along one line, and a texture of about a texel per pixel varies as much across it
/// as along. Measured against analytic (RMSE, `point:16` for scale: torus 0.00098, box
/// 0.00251), reads across 1 / 2 / 3: the textured torus 0.00152 / 0.00133 / 0.00132, the
/// textured box (64² bilinear noise on each face, ~1.5 px a texel) 0.00792 / 0.00293 /
/// 0.00229; with 3 cells instead of 4 at 3 across, 0.00142 and 0.00231.
pub const ACROSS_MIN: u32 = 3;

/// The cells of [`by_cells`] for one filter: their bounds in places.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cells {
    bounds: [f64; CELLS + 1],
    /// Per cell, the width `√12·d` of the box with the second moment `d²` of the filter's
    /// mass across the sample over the cell (see [`by_cells`]).
    across: [f64; CELLS],
    non_negative: bool,
}

impl Cells {
    /// The cells of `filter`'s support `[−R, R]` (see [`CELLS`]): each inner bound of a
    /// non-negative filter the place where the cdf reaches `k / CELLS`, found by bisection
    /// to a relative 1e-12 of `R` (the cdf is continuous and non-decreasing there).
    pub fn new(filter: &Filter) -> Self {
        let r = filter.radius();
        let mut bounds = [0.0; CELLS + 1];
        for (k, b) in bounds.iter_mut().enumerate() {
            let q = k as f64 / CELLS as f64;
            *b = if k == 0 {
                -r
            } else if k == CELLS {
                r
            } else if filter.is_non_negative() {
                let (mut lo, mut hi) = (-r, r);
                while hi - lo > 1e-12 * r {
                    let mid = 0.5 * (lo + hi);
                    if filter.cdf(mid) < q {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            } else {
                -r + 2.0 * r * q
            };
        }
        Cells {
            bounds,
            across: across_widths(filter, &bounds),
            non_negative: filter.is_non_negative(),
        }
    }

    /// The cells' bounds in places, from `−R` to `R`.
    pub fn bounds(&self) -> &[f64; CELLS + 1] {
        &self.bounds
    }
}

/// Per cell `[lo, hi]` of `bounds`, the width `√12·d` of the box whose second moment is
/// the filter's across the sample over the cell, `d² = ∫∫ s²·f(τ, s) / ∫∫ f(τ, s)` (`τ` in
/// the cell, `s` across), by the midpoint rule on 48 × 96 points (a relative 1e-3 is
/// plenty: it sets where the texture is read across, [`by_cells`]). 0 where `d²` is not
/// positive (a signed filter's lobes can make it so).
fn across_widths(filter: &Filter, bounds: &[f64; CELLS + 1]) -> [f64; CELLS] {
    let r = filter.radius();
    let mut widths = [0.0; CELLS];
    for (k, width) in widths.iter_mut().enumerate() {
        let (lo, hi) = (bounds[k], bounds[k + 1]);
        let (mut m0, mut m2) = (0.0, 0.0);
        for i in 0..48 {
            let t = lo + (hi - lo) * (f64::from(i) + 0.5) / 48.0;
            for j in 0..96 {
                let s = -r + 2.0 * r * (f64::from(j) + 0.5) / 96.0;
                let w = filter.evaluate(t, s);
                m0 += w;
                m2 += w * s * s;
            }
        }
        let d2 = if m0 > 0.0 { m2 / m0 } else { 0.0 };
        *width = if d2 > 0.0 { (12.0 * d2).sqrt() } else { 0.0 };
    }
    widths
}

/// The offsets `[s_lo, s_hi]` along `across` from `p` that stay inside the triangle of
/// `edges` (each edge `E(p + s·n) = E(p) + s·(∇E·n) ≥ 0`), widened to contain 0 (a piece's
/// point may lie a rounding outside).
fn inside_across(edges: &[EdgeEquation; 3], p: DVec2, across: DVec2) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for e in edges {
        let (value, rate) = (e.eval(p.x, p.y), e.a * across.x + e.b * across.y);
        if rate > 0.0 {
            lo = lo.max(-value / rate);
        } else if rate < 0.0 {
            hi = hi.min(-value / rate);
        }
    }
    (lo.min(0.0), hi.max(0.0))
}

/// The value of a textured piece with colour `c0 + c1·τ`: the texture read a few times per
/// stretch of the piece, prefiltered over the stretch's footprint (see the module docs).
///
/// **Stretches.** The piece is cut at the inner bounds of `cells`; where the texture is
/// magnified both along and across the sample (at most one level-0 texel per pixel), also
/// at the lines where it is not smooth (texel edges for a nearest sampler, centres for a
/// linear one, found on the projective map), so that on each stretch the texture is constant
/// or bilinear.
///
/// **One stretch** `[lo, hi]` of places is worth `T(p)·c(p)·(F(hi) − F(lo))`, `p` the
/// position of the centroid `(M(hi) − M(lo)) / (F(hi) − F(lo))` of the filter's mass there
/// (inside the piece; the colour clamped to its triangle's vertex colours, as
/// [`gradient_piece`](crate::method::placement::gradient_piece) reads untextured pieces). That is exact for a colour affine along the
/// piece and a texture constant on the stretch (so a magnified nearest texture is
/// integrated exactly), second order for a bilinear one, and a weighted mean of colour ×
/// texel values, so a non-negative filter keeps the pixel in their range.
///
/// **`T` on a stretch** stands for the texture averaged over the stretch's footprint: its
/// length along the sample by the cell's box across it (`√12·d` wide, `d²` the filter's
/// second moment across the sample over the cell, [`Cells`]), read at the midpoints of
/// `n_along × n_across` equal parts of that rectangle and averaged. A magnified texture is
/// read on level 0 with its sampler, `n_along = 1`, `n_across =` [`ACROSS_MIN`]. Otherwise,
/// with the footprint `ℓ` level-0 texels along by `w` across, the longer side takes
/// `min(⌈long / max(short, 1)⌉, MAX_ANISOTROPY)` parts (anisotropic filtering, as GPUs do
/// it), the shorter one (and at least [`ACROSS_MIN`] across), and each read is trilinear at
/// level `log₂ max(ℓ/n_along, w/n_across) − LOD_BIAS`. Reads across may fall a fraction of
/// a pixel outside the line's piece but never outside the triangle (`edges`): where the
/// triangle's edge is nearer, a read is taken on it.
///
/// A signed filter (Mitchell) reads `T` at the stretch's midpoint times `c0·dt + c1·dm`
/// (its centroid may leave the stretch). The rule's error against the strip integral is
/// measured in `engine::tests::textures::textured_pieces_against_the_strip_integral`, and against the
/// analytic reference on textured meshes in docs/results.md.
pub fn by_cells(
    filter: &impl Kernel,
    cells: &Cells,
    (tex, edges): (&ScreenTexture, &[EdgeEquation; 3]),
    span: &PieceSpan,
    (colour, (c0, c1)): (&ColorPlane, (DVec3, DVec3)),
) -> DVec3 {
    let r = filter.radius();
    let (t0, t1) = (span.places.0.max(-r), span.places.1.min(r));
    if t1 <= t0 {
        return DVec3::ZERO;
    }
    let across = DVec2::new(-span.unit.y, span.unit.x);
    let mid = span.point(0.5 * (t0 + t1));
    let scale = tex.texel_scale();
    let texels_across = (tex.uv_derivative(mid.x, mid.y, across) * scale).length();
    // Level-0 texels per unit of place along the piece.
    let (a, b) = span.positions;
    let per_place = if span.places.1 > span.places.0 {
        (b - a) / (span.places.1 - span.places.0)
    } else {
        0.0
    };
    let texels_along =
        (tex.uv_derivative(mid.x, mid.y, span.unit) * scale).length() * per_place.abs();
    let mut ends = [0.0; CELLS + MAX_BREAKS + 2];
    let mut n = 0;
    let mut magnified = texels_across <= 1.0 && texels_along <= 1.0;
    if magnified {
        let mut lattice = [0.0; MAX_BREAKS + 2];
        match breaks(tex, span, &mut lattice) {
            Some(count) => {
                for &t in &lattice[1..count - 1] {
                    if t > t0 && t < t1 {
                        ends[n] = t;
                        n += 1;
                    }
                }
            }
            None => magnified = false,
        }
    }
    for &t in &cells.bounds[1..CELLS] {
        if t > t0 && t < t1 {
            ends[n] = t;
            n += 1;
        }
    }
    ends[n] = t0;
    ends[n + 1] = t1;
    n += 2;
    ends[..n].sort_unstable_by(f64::total_cmp);
    let table = |t: f64| (filter.cdf(t), filter.moment(t));
    let mut value = DVec3::ZERO;
    let mut start = table(t0);
    for w in ends[..n].windows(2) {
        let (lo, hi) = (w[0], w[1]);
        if hi <= lo {
            continue;
        }
        // Reads along (`parts`) and across (`rows`) the sample, and their level of detail.
        let cell = cells.bounds[1..CELLS].partition_point(|&b| b <= 0.5 * (lo + hi));
        let box_across = cells.across[cell];
        let (parts, rows, lod) = if magnified {
            (1, ACROSS_MIN, 0.0)
        } else {
            let length = (hi - lo) * texels_along;
            let width = box_across * texels_across;
            let split = |long: f64, short: f64| {
                if long > short.max(1.0) {
                    (long / short.max(1.0))
                        .ceil()
                        .min(f64::from(MAX_ANISOTROPY)) as u32
                } else {
                    1
                }
            };
            let (parts, rows) = (split(length, width), split(width, length).max(ACROSS_MIN));
            let lod = (length / f64::from(parts))
                .max(width / f64::from(rows))
                .log2()
                - LOD_BIAS;
            (parts, rows, lod)
        };
        let h = (hi - lo) / f64::from(parts);
        for part in 0..parts {
            let part_lo = lo + h * f64::from(part);
            let part_hi = if part + 1 == parts { hi } else { part_lo + h };
            let end = table(part_hi);
            let (dt, dm) = (end.0 - start.0, end.1 - start.1);
            start = end;
            let (place, signed) = if cells.non_negative {
                if dt <= 0.0 {
                    continue;
                }
                ((dm / dt).clamp(part_lo, part_hi), None)
            } else {
                (0.5 * (part_lo + part_hi), Some(c0 * dt + c1 * dm))
            };
            let position = span.position(place);
            let p = span.center + span.unit * position;
            let texel = if rows == 1 {
                let uv = tex.uv(p.x, p.y);
                tex.texture.sample_lod(uv.x, uv.y, lod)
            } else {
                // The box across in `rows` equal parts, each read at its midpoint, or at the
                // triangle's edge where that is nearer: the texture is read only where its
                // triangle is (an atlas island's neighbour is another surface's texels).
                let (s_lo, s_hi) = inside_across(edges, p, across);
                let mut sum = DVec3::ZERO;
                for row in 0..rows {
                    let s = box_across * ((f64::from(row) + 0.5) / f64::from(rows) - 0.5);
                    let q = p + across * s.clamp(s_lo, s_hi);
                    let uv = tex.uv(q.x, q.y);
                    sum += tex.texture.sample_lod(uv.x, uv.y, lod);
                }
                sum / f64::from(rows)
            };
            let coloured = match signed {
                Some(w) => w,
                None => colour.clamp(c0 + c1 * position.clamp(a.min(b), a.max(b))) * dt,
            };
            value += texel * coloured;
        }
    }
    value
}
