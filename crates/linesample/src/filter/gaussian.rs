//! The radially truncated Gaussian, the paper's filter (Jones & Perry §4: σ = 0.5, truncated
//! at R = 1 and normalized; see `shared/paper/READING.md` for why R = 1).

use super::table::{middle_intervals, AngleTable};
use super::{Kernel, Support};
use std::f64::consts::{PI, SQRT_2};

/// `f(x, y) = exp(−r²/2σ²) / Z` for `r ≤ R`, 0 beyond, with
/// `Z = 2πσ²·(1 − exp(−R²/2σ²))` so that it integrates to 1 over the disk.
///
/// Its marginal has the closed form (integrate the Gaussian in `s` over the chord
/// `|s| ≤ √(R² − t²)`):
/// `m(t) = exp(−t²/2σ²) · σ√(2π) · erf(√(R² − t²) / (σ√2)) / Z`.
#[derive(Clone, Debug)]
pub struct Gaussian {
    sigma: f64,
    radius: f64,
    inv_z: f64,
    cdf: AngleTable,
    moment: AngleTable,
}

impl Gaussian {
    /// Builds the filter and its tables. Parameters are validated by
    /// [`super::FilterSpec::build`].
    pub fn new(sigma: f64, radius: f64) -> Self {
        let z = 2.0 * PI * sigma * sigma * (1.0 - (-radius * radius / (2.0 * sigma * sigma)).exp());
        let inv_z = 1.0 / z;
        let m = move |t: f64| marginal(sigma, radius, inv_z, t);
        let n = middle_intervals(radius, sigma);
        let raw = AngleTable::new(radius, m, None, n);
        // Normalize by the tabulated total (≈ 1 already) so that T(R) is exactly 1.
        let total = raw.last();
        let cdf = raw.divided_by(total);
        let moment = AngleTable::new(radius, move |t| t * m(t), Some(total), n);
        Gaussian {
            sigma,
            radius,
            inv_z,
            cdf,
            moment,
        }
    }

    /// The standard deviation σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The table of the normalized marginal's integral `T(t)`.
    pub fn cdf_table(&self) -> &AngleTable {
        &self.cdf
    }

    /// The table of the first moment `∫ s·m(s) ds`.
    pub fn moment_table(&self) -> &AngleTable {
        &self.moment
    }
}

fn marginal(sigma: f64, radius: f64, inv_z: f64, t: f64) -> f64 {
    let chord2 = radius * radius - t * t;
    if chord2 <= 0.0 {
        return 0.0;
    }
    (-t * t / (2.0 * sigma * sigma)).exp()
        * sigma
        * (2.0 * PI).sqrt()
        * libm::erf(chord2.sqrt() / (sigma * SQRT_2))
        * inv_z
}

impl Kernel for Gaussian {
    #[inline]
    fn radius(&self) -> f64 {
        self.radius
    }
    fn support(&self) -> Support {
        Support::Disk
    }
    fn evaluate(&self, x: f64, y: f64) -> f64 {
        let r2 = x * x + y * y;
        if r2 > self.radius * self.radius {
            0.0
        } else {
            (-r2 / (2.0 * self.sigma * self.sigma)).exp() * self.inv_z
        }
    }
    fn marginal(&self, t: f64) -> f64 {
        marginal(self.sigma, self.radius, self.inv_z, t)
    }
    fn cdf(&self, t: f64) -> f64 {
        if t <= -self.radius {
            0.0
        } else if t >= self.radius {
            1.0
        } else {
            self.cdf.eval(t).clamp(0.0, 1.0)
        }
    }
    fn moment(&self, t: f64) -> f64 {
        self.moment.eval(t)
    }
    fn describe(&self) -> String {
        format!("gaussian (sigma {}, radius {})", self.sigma, self.radius)
    }
}
