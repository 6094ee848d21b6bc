//! Tabulated integrals for filters whose summed-area table has no closed form.
//!
//! The marginal of a radially truncated filter behaves like `sqrt(R − |t|)` at the ends of
//! its support, so a table uniform in `t` converges slowly there (`O(h^1.5)`). We tabulate in
//! the angle `φ` with `t = R·sin φ` instead: `dT/dφ = m(R sin φ)·R cos φ` is smooth (for the
//! Gaussian, `√(R² − t²) = R cos φ`), so cubic Hermite interpolation with exact derivatives
//! at the knots converges as `O(h⁴)`. With 1024 intervals the measured error against adaptive
//! quadrature is below 1e-12 (see the filter tests).
//!
//! **Speed.** The `asin` of the angle variable is the most expensive step of a lookup (with
//! it, lookups took a third of a 2048² comb render). Away from the ends the integral is
//! smooth in `t` itself, so the middle `|t| ≤ MIDDLE·R` is tabulated a second time, uniform in
//! `t` (knot values from the angle table, slopes from `g` exactly), and only the ends pay the
//! `asin`. Cubic Hermite error is `h⁴/384 · max|T⁗|`, and `T⁗ = g‴` grows like
//! `(R − |t|)^(−5/2)` towards the ends, so [`MIDDLE`] and [`middle_intervals`] are chosen
//! together: the two tabulations differ by less than 1e-11 over the middle (tested).

use crate::quadrature;

/// `∫_{-R}^{t} g(s) ds` tabulated over `[-R, R]` in the angle variable, Hermite-interpolated.
#[derive(Clone, Debug)]
pub struct AngleTable {
    radius: f64,
    step: f64,
    values: Vec<f64>,
    slopes: Vec<f64>,
    middle: UniformTable,
}

/// Number of table intervals over `φ ∈ [-π/2, π/2]`.
pub const TABLE_INTERVALS: usize = 1024;

/// The middle part `|t| ≤ MIDDLE·R` uses the table uniform in `t` (see the module docs).
pub const MIDDLE: f64 = 0.95;

/// Intervals of the uniform table over `[−MIDDLE·R, MIDDLE·R]` for a filter whose features
/// are `scale` wide (the Gaussian's σ): 2048 for the paper's `R = 2σ`, more for filters that
/// are narrow inside their radius (the interpolation error grows like `(h/σ)⁴`), at most
/// 16384 (256 KiB per table).
pub fn middle_intervals(radius: f64, scale: f64) -> usize {
    let n = (1024.0 * radius / scale).ceil();
    if n.is_finite() {
        (n as usize).clamp(2048, 16384)
    } else {
        16384
    }
}

/// `∫ g` tabulated uniformly in `t` over `[−half, half]`: per interval the cubic Hermite
/// interpolant of its two knots (values and slopes times the step) as the coefficients of
/// `a + b·s + c·s² + d·s³`, so that a lookup reads 32 bytes and evaluates by Horner's rule
/// (three products instead of [`hermite`]'s ten; the lookups were a tenth of a 2048² comb
/// render). The polynomial is the same interpolant, so only the rounding differs.
#[derive(Clone, Debug)]
struct UniformTable {
    half: f64,
    inv_step: f64,
    cubics: Vec<[f64; 4]>,
}

impl UniformTable {
    /// The table of the knots `(value, slope × step)`, equally spaced over `[−half, half]`.
    fn new(half: f64, inv_step: f64, knots: &[[f64; 2]]) -> Self {
        let cubics = knots
            .windows(2)
            .map(|w| {
                let ([v0, d0], [v1, d1]) = (w[0], w[1]);
                // h00·v0 + h10·d0 + h01·v1 + h11·d1 collected by powers of s.
                [
                    v0,
                    d0,
                    3.0 * (v1 - v0) - 2.0 * d0 - d1,
                    2.0 * (v0 - v1) + d0 + d1,
                ]
            })
            .collect();
        UniformTable {
            half,
            inv_step,
            cubics,
        }
    }

    #[inline]
    fn eval(&self, t: f64) -> f64 {
        // `t + half ≥ 0` here, so the truncation is a floor.
        let u = (t + self.half) * self.inv_step;
        let i = (u as usize).min(self.cubics.len() - 1);
        let s = u - i as f64;
        let [a, b, c, d] = self.cubics[i];
        a + s * (b + s * (c + s * d))
    }
}

/// Cubic Hermite interpolation on the unit interval: values `v0`, `v1` and slopes `d0`, `d1`
/// (already scaled by the interval's length) at `s = 0` and `s = 1`.
#[inline]
fn hermite(v0: f64, d0: f64, v1: f64, d1: f64, s: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    h00 * v0 + h10 * d0 + h01 * v1 + h11 * d1
}

impl AngleTable {
    /// Tabulates `∫_{-R}^{t} g`, normalized by `norm` (pass the total for a CDF).
    /// Each interval is integrated by adaptive Gauss–Kronrod to 1e-15.
    /// The middle is tabulated again with `middle` intervals ([`middle_intervals`]).
    pub fn new(radius: f64, g: impl Fn(f64) -> f64, norm: Option<f64>, middle: usize) -> Self {
        let n = TABLE_INTERVALS;
        let step = std::f64::consts::PI / n as f64;
        let phi = |i: usize| -std::f64::consts::FRAC_PI_2 + i as f64 * step;
        let dphi = |p: f64| g(radius * p.sin()) * radius * p.cos();
        let mut values = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        values.push(0.0);
        for i in 0..n {
            acc += quadrature::integrate(&dphi, phi(i), phi(i + 1), 1e-16);
            values.push(acc);
        }
        let scale = 1.0 / norm.unwrap_or(1.0);
        let values: Vec<f64> = values.iter().map(|v| v * scale).collect();
        let slopes = (0..=n).map(|i| dphi(phi(i)) * scale).collect();
        let mut table = AngleTable {
            radius,
            step,
            values,
            slopes,
            middle: UniformTable {
                half: 0.0,
                inv_step: 0.0,
                cubics: Vec::new(),
            },
        };
        // Knot values: the angle table's value at the middle's start, then the integrals of
        // `g` between knots, one Gauss–Kronrod panel each (`g` is smooth there and a panel is
        // at most `σ/500` wide, far below where the 15-point rule has any error left).
        let half = MIDDLE * radius;
        let middle = middle.max(1);
        let h = 2.0 * half / middle as f64;
        let knot = |i: usize| -half + i as f64 * h;
        let mut acc = table.eval_by_angle(-half) / scale;
        let mut knots = Vec::with_capacity(middle + 1);
        for i in 0..=middle {
            if i > 0 {
                acc += quadrature::gk15(&g, knot(i - 1), knot(i)).0;
            }
            knots.push([acc * scale, g(knot(i)) * scale * h]);
        }
        table.middle = UniformTable::new(half, 1.0 / h, &knots);
        table
    }

    /// The same table divided by `d`.
    pub fn divided_by(mut self, d: f64) -> Self {
        self.values.iter_mut().for_each(|v| *v /= d);
        self.slopes.iter_mut().for_each(|v| *v /= d);
        self.middle
            .cubics
            .iter_mut()
            .flatten()
            .for_each(|v| *v /= d);
        self
    }

    /// The tabulated value at `t = R`.
    pub fn last(&self) -> f64 {
        self.values[self.values.len() - 1]
    }

    /// Interpolated value at `t`, clamped to the ends of the table.
    #[inline]
    pub fn eval(&self, t: f64) -> f64 {
        if t.abs() < self.middle.half {
            return self.middle.eval(t);
        }
        self.eval_by_angle(t)
    }

    /// The angle table's value at `t` (what [`Self::eval`] gives near the ends).
    pub fn eval_by_angle(&self, t: f64) -> f64 {
        if t <= -self.radius {
            return self.values[0];
        }
        if t >= self.radius {
            return self.last();
        }
        // `asin > −π/2` here, so `u > 0` and the truncation is a floor.
        let u = ((t / self.radius).asin() + std::f64::consts::FRAC_PI_2) / self.step;
        let i = (u as usize).min(self.values.len() - 2);
        let s = u - i as f64;
        let (d0, d1) = (self.step * self.slopes[i], self.step * self.slopes[i + 1]);
        hermite(self.values[i], d0, self.values[i + 1], d1, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::{FilterKind, FilterSpec};

    /// Over the middle, the uniform table matches 1D adaptive quadrature of the Gaussian's
    /// closed-form marginal to 1e-11, for the paper's filter and two others, one narrow
    /// inside its radius (its knots are built from quadrature too, but interpolated: this is
    /// the Hermite error, which the bound leaves room for; the measured worst is below
    /// 1e-12). The angle table near the ends is tested against 2D quadrature in
    /// `filter::tests`.
    #[test]
    fn middle_table_matches_quadrature() {
        use crate::quadrature::integrate;
        for (sigma, radius) in [(0.5, 1.0), (0.8, 1.7), (0.3, 2.5)] {
            let f = FilterSpec {
                kind: FilterKind::Gaussian,
                sigma: Some(sigma),
                radius: Some(radius),
            }
            .build()
            .unwrap();
            let g = f.gaussian().unwrap();
            // Quadrature in the angle (t = R sin φ removes the end's square-root singularity).
            let in_angle = |h: fn(f64, f64) -> f64, t: f64| {
                let d =
                    |p: f64| h(radius * p.sin(), f.marginal(radius * p.sin())) * radius * p.cos();
                let lo = -std::f64::consts::FRAC_PI_2;
                let (mid, end) = (0.0f64.min((t / radius).asin()), (t / radius).asin());
                integrate(&d, lo, mid, 1e-15) + integrate(&d, mid, end.max(mid), 1e-15)
            };
            let cdf_g: fn(f64, f64) -> f64 = |_, m| m;
            let moment_g: fn(f64, f64) -> f64 = |t, m| t * m;
            let total = in_angle(cdf_g, radius);
            let mut worst = 0.0f64;
            for k in 0..=400 {
                let t = radius * MIDDLE * (-1.0 + 2.0 * k as f64 / 400.0) * 0.999_999;
                let cdf = in_angle(cdf_g, t) / total;
                let moment = in_angle(moment_g, t) / total;
                worst = worst.max((g.cdf_table().eval(t) - cdf).abs());
                worst = worst.max((g.moment_table().eval(t) - moment).abs());
            }
            assert!(worst < 1e-11, "sigma {sigma} radius {radius}: {worst:e}");
        }
    }
}
