//! Tabulated integrals for filters whose summed-area table has no closed form.
//!
//! The marginal of a radially truncated filter behaves like `sqrt(R − |t|)` at the ends of
//! its support, so a table uniform in `t` converges slowly there (`O(h^1.5)`). We tabulate in
//! the angle `φ` with `t = R·sin φ` instead: `dT/dφ = m(R sin φ)·R cos φ` is smooth (for the
//! Gaussian, `√(R² − t²) = R cos φ`), so cubic Hermite interpolation with exact derivatives
//! at the knots converges as `O(h⁴)`. With 1024 intervals the measured error against adaptive
//! quadrature is below 1e-12 (see the filter tests).

use crate::quadrature;

/// `∫_{-R}^{t} g(s) ds` tabulated over `[-R, R]` in the angle variable, Hermite-interpolated.
#[derive(Clone, Debug)]
pub struct AngleTable {
    radius: f64,
    step: f64,
    values: Vec<f64>,
    slopes: Vec<f64>,
}

/// Number of table intervals over `φ ∈ [-π/2, π/2]`.
pub const TABLE_INTERVALS: usize = 1024;

impl AngleTable {
    /// Tabulates `∫_{-R}^{t} g`, normalized by `norm` (pass the total for a CDF).
    /// Each interval is integrated by adaptive Gauss–Kronrod to 1e-15.
    pub fn new(radius: f64, g: impl Fn(f64) -> f64, norm: Option<f64>) -> Self {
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
        AngleTable {
            radius,
            step,
            values,
            slopes,
        }
    }

    /// The same table divided by `d`.
    pub fn divided_by(mut self, d: f64) -> Self {
        self.values.iter_mut().for_each(|v| *v /= d);
        self.slopes.iter_mut().for_each(|v| *v /= d);
        self
    }

    /// The tabulated value at `t = R`.
    pub fn last(&self) -> f64 {
        self.values[self.values.len() - 1]
    }

    /// Interpolated value at `t`, clamped to the ends of the table.
    pub fn eval(&self, t: f64) -> f64 {
        if t <= -self.radius {
            return self.values[0];
        }
        if t >= self.radius {
            return self.last();
        }
        let u = ((t / self.radius).asin() + std::f64::consts::FRAC_PI_2) / self.step;
        let i = (u.floor() as usize).min(self.values.len() - 2);
        let s = u - i as f64;
        // Cubic Hermite basis on the unit interval, slopes scaled by the step.
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        h00 * self.values[i]
            + h10 * self.step * self.slopes[i]
            + h01 * self.values[i + 1]
            + h11 * self.step * self.slopes[i + 1]
    }
}
