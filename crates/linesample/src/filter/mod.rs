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
//! Two families implement the interface ([`Kernel`]); [`Filter`] is the closed set of them:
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

/// What every filter computes: radius, evaluation, and the integrals of its marginal.
///
/// Implemented by the two families, [`Gaussian`] and [`Separable`], and by the closed set
/// [`Filter`] that holds one of them; engines that are generic over it call a family's
/// lookups statically (the scanline cut does, for the Gaussian).
pub trait Kernel {
    /// Half-width `R` of the support.
    fn radius(&self) -> f64;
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
    /// A short name with parameters, for reports.
    fn describe(&self) -> String;
}

/// A built filter: the closed set of families, each with its parameters and tables (built
/// from a [`FilterSpec`] by [`FilterSpec::build`]). Cheap to clone: the Gaussian's tables are
/// shared.
#[derive(Clone, Debug)]
pub enum Filter {
    /// The radially truncated Gaussian (the paper's filter), with its tables.
    Gaussian(Arc<Gaussian>),
    /// A separable piecewise-polynomial filter (`box`, `tent`, `mitchell`).
    Separable(Separable),
}

impl Filter {
    /// The Gaussian, for methods that need radial symmetry or its σ (the analytic method
    /// integrates its radial profile in closed form).
    pub fn gaussian(&self) -> Option<&Gaussian> {
        match self {
            Filter::Gaussian(g) => Some(g),
            Filter::Separable(_) => None,
        }
    }

    /// Whether the filter is `≥ 0` everywhere: the Gaussian (truncated, never shifted below
    /// 0), the box and the tent; not Mitchell's. Only then is a filtered value a weighted
    /// mean of the colours in the footprint, which must stay in their range (issue 29's
    /// invariant, `tests/colour_range.rs`) and which estimators may clamp to it.
    pub fn is_non_negative(&self) -> bool {
        match self {
            Filter::Gaussian(_) => true,
            Filter::Separable(s) => s.profile().is_non_negative(),
        }
    }

    /// For a separable filter `f(x, y) = k(x)·k(y)`, its profile `k`.
    pub fn profile(&self) -> Option<&PiecewisePolynomial> {
        match self {
            Filter::Gaussian(_) => None,
            Filter::Separable(s) => Some(s.profile()),
        }
    }
}

/// The interface of [`Kernel`], callable without importing it.
impl Filter {
    /// Half-width `R` of the support.
    #[inline]
    pub fn radius(&self) -> f64 {
        match self {
            Filter::Gaussian(g) => g.radius(),
            Filter::Separable(s) => s.radius(),
        }
    }
    /// Shape of the support.
    pub fn support(&self) -> Support {
        match self {
            Filter::Gaussian(g) => g.support(),
            Filter::Separable(s) => s.support(),
        }
    }
    /// The 2D filter at offset `(x, y)` from the pixel centre; integrates to 1.
    #[inline]
    pub fn evaluate(&self, x: f64, y: f64) -> f64 {
        match self {
            Filter::Gaussian(g) => g.evaluate(x, y),
            Filter::Separable(s) => s.evaluate(x, y),
        }
    }
    /// The marginal `m(t) = ∫ f(t, s) ds`.
    pub fn marginal(&self, t: f64) -> f64 {
        match self {
            Filter::Gaussian(g) => g.marginal(t),
            Filter::Separable(s) => s.marginal(t),
        }
    }
    /// The summed-area table `T(t) = ∫_{-R}^{t} m`.
    #[inline]
    pub fn cdf(&self, t: f64) -> f64 {
        match self {
            Filter::Gaussian(g) => g.cdf(t),
            Filter::Separable(s) => s.cdf(t),
        }
    }
    /// The first moment `M(t) = ∫_{-R}^{t} s·m(s) ds`.
    #[inline]
    pub fn moment(&self, t: f64) -> f64 {
        match self {
            Filter::Gaussian(g) => g.moment(t),
            Filter::Separable(s) => s.moment(t),
        }
    }
    /// A short name with parameters, for reports.
    pub fn describe(&self) -> String {
        match self {
            Filter::Gaussian(g) => g.describe(),
            Filter::Separable(s) => s.describe(),
        }
    }
}

impl Kernel for Filter {
    #[inline]
    fn radius(&self) -> f64 {
        Filter::radius(self)
    }
    fn support(&self) -> Support {
        Filter::support(self)
    }
    #[inline]
    fn evaluate(&self, x: f64, y: f64) -> f64 {
        Filter::evaluate(self, x, y)
    }
    fn marginal(&self, t: f64) -> f64 {
        Filter::marginal(self, t)
    }
    #[inline]
    fn cdf(&self, t: f64) -> f64 {
        Filter::cdf(self, t)
    }
    #[inline]
    fn moment(&self, t: f64) -> f64 {
        Filter::moment(self, t)
    }
    fn describe(&self) -> String {
        Filter::describe(self)
    }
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
            .ok_or_else(|| FilterError::UnknownName(s.to_string()))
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
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FilterError {
    /// No filter family has this name.
    #[error("unknown filter '{0}' (expected one of: gaussian, box, tent, mitchell)")]
    UnknownName(String),
    /// The radius is not in `(0, MAX_RADIUS]`.
    #[error("filter radius must be in (0, {MAX_RADIUS}] pixels, got {0}")]
    Radius(f64),
    /// The Gaussian's σ is not between `0.01·R` and `100·R`.
    #[error("gaussian sigma must be between 0.01·radius and 100·radius, got {0}")]
    Sigma(f64),
    /// σ was given for a family that has none.
    #[error("sigma applies to the gaussian filter only, not to '{0}'")]
    SigmaNotApplicable(&'static str),
}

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

    /// The request of family `kind` with these parameters, refused as [`FilterSpec::build`]
    /// refuses it (radius or σ out of range, σ on a family without one). For front ends that
    /// take a request from their options and build the filter later (in
    /// [`crate::Frame::new`]): the CLI, the Python package and the wasm module all check a
    /// request this way.
    pub fn checked(
        kind: FilterKind,
        sigma: Option<f64>,
        radius: Option<f64>,
    ) -> Result<FilterSpec, FilterError> {
        let spec = FilterSpec {
            kind,
            sigma,
            radius,
        };
        spec.build()?;
        Ok(spec)
    }

    /// Validates the parameters and builds the filter.
    pub fn build(&self) -> Result<Filter, FilterError> {
        let radius = self.radius.unwrap_or(self.kind.default_radius());
        if !(radius.is_finite() && radius > 0.0 && radius <= MAX_RADIUS) {
            return Err(FilterError::Radius(radius));
        }
        match self.kind {
            FilterKind::Gaussian => {
                let sigma = self.sigma.unwrap_or(0.5);
                if !(sigma.is_finite() && sigma >= 0.01 * radius && sigma <= 100.0 * radius) {
                    return Err(FilterError::Sigma(sigma));
                }
                Ok(Filter::Gaussian(cached_gaussian(sigma, radius)))
            }
            other => {
                if self.sigma.is_some() {
                    return Err(FilterError::SigmaNotApplicable(other.name()));
                }
                let base = match other {
                    FilterKind::Box => PiecewisePolynomial::unit_box(),
                    FilterKind::Tent => PiecewisePolynomial::unit_tent(),
                    _ => PiecewisePolynomial::mitchell(1.0 / 3.0, 1.0 / 3.0),
                };
                let scale = radius / other.default_radius();
                Ok(Filter::Separable(Separable::new(
                    other.name(),
                    base.scaled(scale),
                )))
            }
        }
    }
}

/// Gaussian tables cost about a millisecond to build; animations and studies render many
/// small images with the same filter, so built filters are kept (a handful of distinct
/// parameter pairs at most in practice; the cache holds the last 8).
fn cached_gaussian(sigma: f64, radius: f64) -> Arc<Gaussian> {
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
