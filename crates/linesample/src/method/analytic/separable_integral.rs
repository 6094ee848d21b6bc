//! Separable piecewise-polynomial filters `f(x, y) = k(x)·k(y)` integrated exactly over a
//! convex polygon by Green's theorem.
//!
//! With `K(x) = ∫_{−R}^x k` (the profile's `cdf`) and `Kₘ(x) = ∫_{−R}^x s k(s) ds` (its
//! `moment`), Green's theorem `∫∫_P ∂Q/∂x dA = ∮_{∂P} Q dy` with `Q = K(x)k(y)`,
//! `Kₘ(x)k(y)` and `K(x)·y·k(y)` gives
//!
//! ```text
//! ∫∫_P f = ∮ K(x) k(y) dy,   ∫∫_P x f = ∮ Kₘ(x) k(y) dy,   ∫∫_P y f = ∮ K(x) y k(y) dy.
//! ```
//!
//! (`Q` need only be continuous in `x` for each `y`; `K` and `Kₘ` are, even for the box.)
//! Each edge is cut where `x` or `y` crosses a knot of the profile. On each cut piece the
//! integrand is a polynomial in the edge parameter of degree at most `2d + 2` (`d` the
//! profile's degree), which `n = d + 2` point Gauss–Legendre integrates exactly
//! (exact to degree `2n − 1 = 2d + 3`). The result is exact up to rounding (~1e-15).
//! Equivalently, this is the polygon split at the knot lines into cells on which `f` is one
//! polynomial `kᵢ(x)kⱼ(y)`, each integrated exactly; cutting the edges does the same work
//! without building the cells.

use crate::filter::PiecewisePolynomial;
use glam::DVec2;

/// Integrals of a separable filter over polygons.
#[derive(Clone, Debug)]
pub struct SeparableIntegral {
    profile: PiecewisePolynomial,
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl SeparableIntegral {
    /// The integrator for profile `k`.
    pub fn new(profile: &PiecewisePolynomial) -> Self {
        let (nodes, weights) = gauss_legendre(profile.degree() + 2);
        SeparableIntegral {
            profile: profile.clone(),
            nodes,
            weights,
        }
    }

    /// Support half-width R.
    pub fn radius(&self) -> f64 {
        self.profile.radius()
    }

    /// The filter's value `k(x)·k(y)` at `(x, y)`.
    pub fn evaluate(&self, x: f64, y: f64) -> f64 {
        self.profile.value(x) * self.profile.value(y)
    }

    /// `[∫f, ∫x f, ∫y f]` over the positively oriented polygon `p` (pixel-local
    /// coordinates), inside the square `[−R, R]²`; first moments only when `first`.
    pub fn moments(&self, p: &[DVec2], first: bool) -> [f64; 3] {
        let n = p.len();
        let mut m = [0.0; 3];
        let mut cuts: Vec<f64> = Vec::with_capacity(16);
        for k in 0..n {
            let (a, b) = (p[k], p[(k + 1) % n]);
            let d = b - a;
            if d.y == 0.0 {
                continue; // dy = 0 along the whole edge
            }
            cuts.clear();
            cuts.push(0.0);
            cuts.push(1.0);
            for &kn in self.profile.knots() {
                for (p0, dp) in [(a.x, d.x), (a.y, d.y)] {
                    if dp != 0.0 {
                        let s = (kn - p0) / dp;
                        if s > 0.0 && s < 1.0 {
                            cuts.push(s);
                        }
                    }
                }
            }
            cuts.sort_by(f64::total_cmp);
            for w in cuts.windows(2) {
                let (s0, s1) = (w[0], w[1]);
                if s1 <= s0 {
                    continue;
                }
                let half = 0.5 * (s1 - s0);
                let mid = 0.5 * (s0 + s1);
                for (xi, wi) in self.nodes.iter().zip(&self.weights) {
                    let q = a + d * (mid + half * xi);
                    let ky = self.profile.value(q.y);
                    let kx = self.profile.cdf(q.x);
                    let wy = wi * half * d.y;
                    m[0] += wy * kx * ky;
                    if first {
                        m[1] += wy * self.profile.moment(q.x) * ky;
                        m[2] += wy * kx * q.y * ky;
                    }
                }
            }
        }
        m
    }
}

/// Nodes and weights of the `n`-point Gauss–Legendre rule on `[−1, 1]`, by Newton's
/// method on the Legendre polynomial `Pₙ` (three-term recurrence) from Chebyshev-like
/// starting points `cos(π(i − ¼)/(n + ½))` (Abramowitz & Stegun 22.16.6 asymptotics).
/// Weights `2 / ((1 − x²) Pₙ'(x)²)` (A&S 25.4.29).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let legendre = |x: f64| -> (f64, f64) {
        // Returns (Pₙ(x), Pₙ'(x)).
        let (mut p0, mut p1) = (1.0, x);
        if n == 0 {
            return (1.0, 0.0);
        }
        for k in 2..=n {
            let kf = k as f64;
            let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
            p0 = p1;
            p1 = p2;
        }
        let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
        (p1, dp)
    };
    let mut nodes = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for i in 1..=n {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(x);
            let dx = p / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre(x);
        nodes.push(x);
        weights.push(2.0 / ((1.0 - x * x) * dp * dp));
    }
    (nodes, weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        for n in 1..=8 {
            let (x, w) = gauss_legendre(n);
            for deg in 0..2 * n {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!((q - exact).abs() < 1e-14, "n {n} deg {deg}: {q} vs {exact}");
            }
        }
    }
}
