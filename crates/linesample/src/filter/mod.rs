//! Antialiasing filters behind one small interface.
//!
//! A filter `f(x, y)` is centred on the pixel centre, normalized so that `∫∫ f = 1`, and
//! symmetric under `x ↔ y` and under reflection, so that the horizontal and the vertical
//! line sample see the same one-dimensional *marginal*
//!
//! ```text
//! m(t) = ∫ f(t, s) ds            (Jones & Perry §2, Fig. 3: "stretching" a visible segment
//! T(t) = ∫_{-R}^{t} m(s) ds       perpendicular to the sample and filtering it in 1D)
//! M(t) = ∫_{-R}^{t} s·m(s) ds
//! ```
//!
//! `T` is the paper's one-dimensional summed-area table: a visible segment `[a, b]` of constant
//! colour `c` contributes `c·(T(b) − T(a))`. `M`, the first moment, integrates a colour that
//! varies linearly along the sample exactly: `∫_a^b (c₀ + c₁ s) m(s) ds = c₀ ΔT + c₁ ΔM`.
//!
//! Two families implement the interface:
//! - [`Gaussian`]: radially truncated at `R` and renormalized over the disk (the paper's
//!   filter with σ = 0.5, R = 1; see `shared/paper/READING.md`). Its `T` has no closed form and
//!   is tabulated ([`table`]).
//! - [`Separable`] filters `f(x, y) = k(x)·k(y)` with a piecewise-polynomial profile `k`
//!   ([`profile`]): `box`, `tent`, `mitchell`. Their marginal is `k` itself and `T`, `M` are
//!   closed-form antiderivatives.

mod gaussian;
pub mod profile;
mod separable;
pub mod table;

pub use gaussian::Gaussian;
pub use profile::PiecewisePolynomial;
pub use separable::Separable;

use std::fmt;
use std::sync::Arc;

/// The shape of a filter's support.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Support {
    /// The disk `x² + y² ≤ R²`, and the filter is radially symmetric (a function of
    /// `x² + y²` only), so its integral over a half-plane depends only on the distance of the
    /// half-plane's boundary from the centre.
    Disk,
    /// The square `[-R, R]²`.
    Square,
}

/// An antialiasing filter: radius, evaluation, and the integrals of its marginal.
pub trait Filter: Send + Sync + fmt::Debug {
    /// Half-width `R` of the support; line samples span `[-R, R]` about the pixel centre.
    fn radius(&self) -> f64;
    /// Half-width of the filter's own support, where that differs from the sample extent
    /// [`Filter::radius`] ([`crate::method::placement::Extended`] lengthens the samples).
    fn footprint(&self) -> f64 {
        self.radius()
    }
    /// Shape of the support.
    fn support(&self) -> Support;
    /// The 2D filter at offset `(x, y)` from the pixel centre; integrates to 1.
    fn evaluate(&self, x: f64, y: f64) -> f64;
    /// The marginal `m(t) = ∫ f(t, s) ds`; integrates to 1 over `[-R, R]`.
    fn marginal(&self, t: f64) -> f64;
    /// The summed-area table `T(t) = ∫_{-R}^{t} m`: exactly 0 for `t ≤ -R`, 1 for `t ≥ R`.
    fn cdf(&self, t: f64) -> f64;
    /// The first moment `M(t) = ∫_{-R}^{t} s·m(s) ds`: 0 for `t ≤ -R`, `M(R)` (≈ 0) beyond.
    fn moment(&self, t: f64) -> f64;
    /// For a separable filter `f(x, y) = k(x)·k(y)`, its profile `k`.
    fn profile(&self) -> Option<&PiecewisePolynomial> {
        None
    }
    /// For the radially truncated Gaussian, the filter itself, so that exact methods can
    /// read its σ and R (the analytic method integrates its radial profile in closed form).
    fn as_gaussian(&self) -> Option<&Gaussian> {
        None
    }
    /// For the Gaussian with the longer samples of distance placement, the filter itself, so
    /// that the scanline cut calls its table lookups statically.
    fn as_extended(&self) -> Option<&crate::method::placement::Extended> {
        None
    }
    /// A short name with parameters, for reports.
    fn describe(&self) -> String;
}

/// Which filter family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterKind {
    /// Radially truncated Gaussian (the paper's filter).
    Gaussian,
    /// The pixel square.
    Box,
    /// Separable tent, radius 1.
    Tent,
    /// Separable Mitchell–Netravali, B = C = 1/3, radius 2.
    Mitchell,
}

impl FilterKind {
    /// All kinds, in documentation order.
    pub const ALL: [FilterKind; 4] = [
        FilterKind::Gaussian,
        FilterKind::Box,
        FilterKind::Tent,
        FilterKind::Mitchell,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            FilterKind::Gaussian => "gaussian",
            FilterKind::Box => "box",
            FilterKind::Tent => "tent",
            FilterKind::Mitchell => "mitchell",
        }
    }

    /// The default radius of this family.
    pub fn default_radius(self) -> f64 {
        match self {
            FilterKind::Gaussian => 1.0,
            FilterKind::Box => 0.5,
            FilterKind::Tent => 1.0,
            FilterKind::Mitchell => 2.0,
        }
    }
}

impl std::str::FromStr for FilterKind {
    type Err = FilterError;
    fn from_str(s: &str) -> Result<Self, FilterError> {
        FilterKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                FilterError(format!(
                    "unknown filter '{s}' (expected one of: gaussian, box, tent, mitchell)"
                ))
            })
    }
}

/// A filter request as a user states it: family plus optional parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterSpec {
    /// Family.
    pub kind: FilterKind,
    /// Gaussian standard deviation in pixels (Gaussian only; default 0.5).
    pub sigma: Option<f64>,
    /// Support half-width in pixels (default per family, see [`FilterKind::default_radius`]).
    pub radius: Option<f64>,
}

impl Default for FilterSpec {
    /// The paper's filter: Gaussian, σ = 0.5, truncated at R = 1.
    fn default() -> Self {
        FilterSpec {
            kind: FilterKind::Gaussian,
            sigma: None,
            radius: None,
        }
    }
}

/// An invalid filter request.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct FilterError(pub String);

/// Largest accepted radius: beyond 8 px a filter blurs more than any antialiasing needs, and
/// per-pixel work grows with R.
pub const MAX_RADIUS: f64 = 8.0;

impl FilterSpec {
    /// A spec of the given family with default parameters.
    pub fn of(kind: FilterKind) -> Self {
        FilterSpec {
            kind,
            sigma: None,
            radius: None,
        }
    }

    /// Validates the parameters and builds the filter.
    pub fn build(&self) -> Result<Arc<dyn Filter>, FilterError> {
        let radius = self.radius.unwrap_or(self.kind.default_radius());
        if !(radius.is_finite() && radius > 0.0 && radius <= MAX_RADIUS) {
            return Err(FilterError(format!(
                "filter radius must be in (0, {MAX_RADIUS}] pixels, got {radius}"
            )));
        }
        match self.kind {
            FilterKind::Gaussian => {
                let sigma = self.sigma.unwrap_or(0.5);
                if !(sigma.is_finite() && sigma >= 0.01 * radius && sigma <= 100.0 * radius) {
                    return Err(FilterError(format!(
                        "gaussian sigma must be between 0.01·radius and 100·radius, got {sigma}"
                    )));
                }
                Ok(cached_gaussian(sigma, radius))
            }
            other => {
                if self.sigma.is_some() {
                    return Err(FilterError(format!(
                        "--sigma applies to the gaussian filter only, not to '{}'",
                        other.name()
                    )));
                }
                let base = match other {
                    FilterKind::Box => PiecewisePolynomial::unit_box(),
                    FilterKind::Tent => PiecewisePolynomial::unit_tent(),
                    _ => PiecewisePolynomial::mitchell(1.0 / 3.0, 1.0 / 3.0),
                };
                let scale = radius / other.default_radius();
                Ok(Arc::new(Separable::new(other.name(), base.scaled(scale))))
            }
        }
    }
}

/// Gaussian tables cost about a millisecond to build; animations and studies render many
/// small images with the same filter, so built filters are kept (a handful of distinct
/// parameter pairs at most in practice; the cache holds the last 8).
fn cached_gaussian(sigma: f64, radius: f64) -> Arc<dyn Filter> {
    use std::sync::Mutex;
    type Entry = ((u64, u64), Arc<Gaussian>);
    static CACHE: Mutex<Vec<Entry>> = Mutex::new(Vec::new());
    let key = (sigma.to_bits(), radius.to_bits());
    let found = CACHE
        .lock()
        .ok()
        .and_then(|c| c.iter().find(|e| e.0 == key).map(|e| e.1.clone()));
    if let Some(g) = found {
        return g;
    }
    let g = Arc::new(Gaussian::new(sigma, radius));
    if let Ok(mut c) = CACHE.lock() {
        if c.len() >= 8 {
            c.remove(0);
        }
        c.push((key, g.clone()));
    }
    g
}

#[cfg(test)]
mod tests;
