//! The radially truncated Gaussian integrated over a convex polygon: zeroth moment by
//! wedges about the pixel centre, first moments in closed form by Green's theorem.
//!
//! Filter (see [`crate::filter::Gaussian`]): `f(r) = g(r) = e^{−r²/2σ²}/Z` for `r ≤ R`,
//! 0 beyond, `Z = 2πσ²(1 − e^{−R²/2σ²})`. Coordinates are relative to the pixel centre.
//!
//! **Zeroth moment (wedges).** A polygon with vertices `vₖ` is the signed sum of the
//! triangles `(0, vₖ, vₖ₊₁)`. In polar coordinates a triangle over edge line `ℓ` (distance
//! `h` from the centre, foot of the perpendicular at angle `φₙ`) is
//! `∫ dφ ∫_0^{min(ρ(φ), R)} g(r) r dr` with `ρ(φ) = h / cos(φ − φₙ)`. With
//! `G(ρ) = ∫_0^ρ g(r) r dr = (σ²/Z)(1 − e^{−ρ²/2σ²})` and `ψ = φ − φₙ`, the wedge is
//! `∫ G(min(h sec ψ, R)) dψ` over its angle range. The range is split where `ℓ` meets the
//! circle, `|ψ| = ψ_c = arccos(h/R)`: beyond, the integrand is the constant `G(R) = 1/2π`
//! (exact); inside, it is `(σ²/Z)·(−expm1(−h² sec²ψ / 2σ²))` (its integral is Owen's T
//! function, which has no elementary closed form). That is integrated by adaptive
//! Gauss–Kronrod ([`crate::quadrature::integrate`]) in the edge coordinate `t = h tan ψ`
//! instead, where it reads `(σ²/Z)·h·φ(h² + t²)` with `φ(q) = −expm1(−q/2σ²)/q`: smooth on
//! the scale σ for every `h`. (In ψ, an edge passing at `h ≪ σ` from the centre puts a
//! step of width ~h at the range's ends, which the first Kronrod panel cannot see: the
//! wedge test below caught exactly that, an error of 1e-9 at h = 1e-9.)
//!
//! **Error bound.** Each inside range is integrated to the absolute tolerance
//! [`WEDGE_TOL`] on the pixel value (the G7/K15 difference bounds the local error, and is
//! itself a large overestimate for analytic integrands, whose K15 error is far smaller).
//! A polygon contributes at most one inside range per edge, so a pixel's error is at most
//! `WEDGE_TOL · (edges of its visible pieces)` plus rounding: below 1e-11 for up to 100
//! edges, well inside the 1e-9 target. Wedges of area below `1e-17·R²` (edges through the
//! centre) are skipped; they weigh less than `1e-17·R²·max f`.
//!
//! **First moments (closed form).** With `g̃ = (g − g(R))·[r ≤ R]`, continuous and
//! piecewise smooth, `∂g̃/∂x = −x g/σ²` inside the disk, so Green's theorem gives
//! `∫∫_P x f = −σ² ∮_{∂P} g̃ dy` and `∫∫_P y f = σ² ∮_{∂P} g̃ dx`: the circle contributes
//! nothing because `g̃` vanishes on it. Along an edge `foot + t·u` (unit `u`), `r² = h² + t²`,
//! so on the chord `|t| ≤ √(R² − h²)`:
//! `∫ g̃ dt = (e^{−h²/2σ²}/Z)·σ√(π/2)·[erf(t/σ√2)] − g(R)·Δt`.

use crate::filter::Gaussian;
use crate::quadrature::integrate;
use glam::DVec2;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// Absolute tolerance of each wedge's quadrature, in units of pixel value.
pub const WEDGE_TOL: f64 = 1e-13;

/// Integrals of the truncated Gaussian over polygons.
#[derive(Clone, Debug)]
pub struct RadialGaussian {
    sigma: f64,
    radius: f64,
    inv_z: f64,
    /// `σ²/Z`: the scale of `G`.
    g_scale: f64,
    /// `g(R) = e^{−R²/2σ²}/Z`.
    g_edge: f64,
}

impl RadialGaussian {
    /// The integrator for `filter`.
    pub fn new(filter: &Gaussian) -> Self {
        use crate::filter::Kernel;
        Self::from_params(filter.sigma(), filter.radius())
    }

    /// The integrator for σ and R directly (same normalization as [`Gaussian`]).
    pub fn from_params(sigma: f64, radius: f64) -> Self {
        let s2 = sigma * sigma;
        let z = 2.0 * PI * s2 * (-(-radius * radius / (2.0 * s2)).exp_m1());
        RadialGaussian {
            sigma,
            radius,
            inv_z: 1.0 / z,
            g_scale: s2 / z,
            g_edge: (-radius * radius / (2.0 * s2)).exp() / z,
        }
    }

    /// Support radius R.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The filter's value at `(x, y)` (as [`Gaussian`]'s: 0 beyond R).
    pub fn evaluate(&self, x: f64, y: f64) -> f64 {
        let r2 = x * x + y * y;
        if r2 > self.radius * self.radius {
            0.0
        } else {
            (-r2 / (2.0 * self.sigma * self.sigma)).exp() * self.inv_z
        }
    }

    /// `[∫f, ∫x f, ∫y f]` over the positively oriented convex polygon `p` (pixel-local
    /// coordinates); the first moments only when `first`, else 0.
    pub fn moments(&self, p: &[DVec2], first: bool) -> [f64; 3] {
        let n = p.len();
        let mut m = [0.0; 3];
        for k in 0..n {
            let (a, b) = (p[k], p[(k + 1) % n]);
            m[0] += self.wedge(a, b);
            if first {
                let (jx, jy) = self.edge_first_moments(a, b);
                m[1] += jx;
                m[2] += jy;
            }
        }
        m
    }

    /// The signed integral of f over the triangle `(0, a, b)`.
    fn wedge(&self, a: DVec2, b: DVec2) -> f64 {
        let d = b - a;
        let len = d.length();
        if len == 0.0 {
            return 0.0;
        }
        let u = d / len;
        // Signed distance of the line from the centre: positive when 0 → a → b turns
        // positively, and then the polar angle grows with t along u.
        let hs = a.perp_dot(u);
        let h = hs.abs();
        if h * len < 1e-17 * self.radius * self.radius {
            return 0.0;
        }
        let (ta, tb) = (a.dot(u), b.dot(u));
        let (psi_a, psi_b) = (ta.atan2(h), tb.atan2(h));
        let mut total = 0.0;
        if h >= self.radius {
            total = (psi_b - psi_a) / (2.0 * PI);
        } else {
            // The chord half-width, and its angle ψ_c from the same w, so that the inside
            // range in t and the outside ranges in ψ meet exactly (acos(h/R) would lose
            // half the digits for h ≈ R, e.g. edges of the footprint square).
            let w = ((self.radius - h) * (self.radius + h)).sqrt();
            let psi_c = w.atan2(h);
            // Three ranges: (−π/2, −ψ_c) outside, [−ψ_c, ψ_c] inside, (ψ_c, π/2) outside.
            let lo_out = (psi_a.min(-psi_c), psi_b.min(-psi_c));
            let hi_out = (psi_a.max(psi_c), psi_b.max(psi_c));
            total += ((lo_out.1 - lo_out.0) + (hi_out.1 - hi_out.0)) / (2.0 * PI);
            // Inside the disk, back in the edge coordinate t (ψ = atan(t/h), dψ = h dt/q):
            // G(h sec ψ) dψ = (σ²/Z) · h · φ(q) dt with q = h² + t² and
            // φ(q) = −expm1(−q/2σ²)/q, an entire function of q: the integrand is smooth
            // on the scale σ whatever h, where in ψ it would have a step of width ~h.
            let (t0, t1) = (ta.clamp(-w, w), tb.clamp(-w, w));
            if t1 > t0 {
                let k = 1.0 / (2.0 * self.sigma * self.sigma);
                let inner = |t: f64| {
                    let q = h * h + t * t;
                    -(-k * q).exp_m1() / q * h
                };
                total += self.g_scale * integrate(&inner, t0, t1, WEDGE_TOL / self.g_scale);
            }
        }
        total * hs.signum()
    }

    /// `(∫∫ x f, ∫∫ y f)` contributions of edge `a → b`: `(−σ² ∫ g̃ dy, σ² ∫ g̃ dx)`.
    fn edge_first_moments(&self, a: DVec2, b: DVec2) -> (f64, f64) {
        let d = b - a;
        let len = d.length();
        if len == 0.0 {
            return (0.0, 0.0);
        }
        let u = d / len;
        let h = a.perp_dot(u);
        let w2 = (self.radius - h.abs()) * (self.radius + h.abs());
        if w2 <= 0.0 {
            return (0.0, 0.0);
        }
        let w = w2.sqrt();
        let (ta, tb) = (a.dot(u), b.dot(u));
        let (t0, t1) = (ta.max(-w), tb.min(w));
        if t1 <= t0 {
            return (0.0, 0.0);
        }
        let s = self.sigma;
        let scale = FRAC_1_SQRT_2 / s;
        let gauss = (-h * h / (2.0 * s * s)).exp()
            * self.inv_z
            * s
            * (PI / 2.0).sqrt()
            * erf_diff(t0 * scale, t1 * scale);
        let j = gauss - self.g_edge * (t1 - t0);
        let s2 = s * s;
        (-s2 * u.y * j, s2 * u.x * j)
    }
}

/// `erf(b) − erf(a)` without cancellation when both are in one tail.
fn erf_diff(a: f64, b: f64) -> f64 {
    if a >= 0.0 && b >= 0.0 {
        libm::erfc(a) - libm::erfc(b)
    } else if a <= 0.0 && b <= 0.0 {
        libm::erfc(-b) - libm::erfc(-a)
    } else {
        libm::erf(b) - libm::erf(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One test wedge: the triangle `(0, a, b)` with `a = h·n + ta·e`, `b = h·n + tb·e`,
    /// `e = n⊥`, `ta < tb` (positively oriented).
    #[derive(Clone, Copy, Debug)]
    struct Case {
        sigma: f64,
        radius: f64,
        h: f64,
        n: DVec2,
        ta: f64,
        tb: f64,
    }

    impl Case {
        fn ends(&self) -> (DVec2, DVec2) {
            let e = self.n.perp();
            (self.n * self.h + e * self.ta, self.n * self.h + e * self.tb)
        }
    }

    /// `∫∫ w(x) f` over the wedge, independent of the wedge formula: in the frame
    /// `x = s·n + t·e` the triangle is `0 ≤ s ≤ h`, `s·ta/h ≤ t ≤ s·tb/h`, cut by the disk
    /// `t² ≤ R² − s²`; nested adaptive quadrature, the outer one split where the triangle's
    /// sides meet the circle (the only kinks).
    fn sliver(c: &Case, w: &dyn Fn(DVec2) -> f64) -> f64 {
        let g = RadialGaussian::from_params(c.sigma, c.radius);
        let (r, h) = (c.radius, c.h);
        let e = c.n.perp();
        let inner = |s: f64| {
            let chord = (r * r - s * s).max(0.0).sqrt();
            let (t0, t1) = ((s * c.ta / h).max(-chord), (s * c.tb / h).min(chord));
            if t1 <= t0 {
                return 0.0;
            }
            let f = |t: f64| {
                let q = c.n * s + e * t;
                (-q.length_squared() / (2.0 * c.sigma * c.sigma)).exp() * g.inv_z * w(q)
            };
            integrate(&f, t0, t1, 1e-14)
        };
        let top = h.min(r);
        let mut cuts = vec![0.0, top];
        for t in [c.ta, c.tb] {
            let s = r * h / (h * h + t * t).sqrt();
            if s > 0.0 && s < top {
                cuts.push(s);
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.windows(2)
            .map(|p| integrate(&inner, p[0], p[1], 1e-14))
            .sum()
    }

    fn cases() -> Vec<Case> {
        let mut v = vec![];
        for (sigma, radius) in [(0.5, 1.0), (0.8, 1.7)] {
            for h in [1e-9, 1e-3, 0.5, 0.99, 1.3] {
                for (ta, tb) in [(-2.0, 2.0), (-0.3, 0.8), (-3.0, -0.01)] {
                    v.push(Case {
                        sigma,
                        radius,
                        h: h * radius,
                        n: DVec2::from_angle(0.4),
                        ta: ta * radius,
                        tb: tb * radius,
                    });
                }
            }
        }
        v
    }

    #[test]
    fn wedge_meets_its_error_bound_against_independent_quadrature() {
        // The stated bound: each wedge within WEDGE_TOL (1e-13) of the true integral, here
        // measured against independent nested quadrature (tolerance 1e-14), including edges
        // that pass within 1e-9·R of the centre and edges outside the disk.
        let mut worst = 0.0f64;
        for c in cases() {
            let g = RadialGaussian::from_params(c.sigma, c.radius);
            let (a, b) = c.ends();
            let want = sliver(&c, &|_| 1.0);
            let got = g.wedge(a, b);
            worst = worst.max((got - want).abs());
            assert!((got - want).abs() < WEDGE_TOL, "{c:?}: {got} vs {want}");
            // Reversed orientation flips the sign (up to rounding).
            assert!((g.wedge(b, a) + got).abs() < 1e-15, "{c:?}");
        }
        eprintln!("wedge: max abs error {worst:e}");
    }

    #[test]
    fn closed_form_first_moments_match_independent_quadrature() {
        // Over a triangle (0, a, b) the Green's-theorem moments sum over its three edges
        // (the two through the centre included). Tolerance 3e-14 (reference: 1e-14).
        let mut worst = 0.0f64;
        for c in cases() {
            let g = RadialGaussian::from_params(c.sigma, c.radius);
            let (a, b) = c.ends();
            let m = g.moments(&[DVec2::ZERO, a, b], true);
            let (wx, wy) = (sliver(&c, &|q| q.x), sliver(&c, &|q| q.y));
            worst = worst.max((m[1] - wx).abs()).max((m[2] - wy).abs());
            assert!((m[1] - wx).abs() < 3e-14, "{c:?}: {} vs {wx}", m[1]);
            assert!((m[2] - wy).abs() < 3e-14, "{c:?}: {} vs {wy}", m[2]);
        }
        eprintln!("first moments: max abs error {worst:e}");
    }
}
