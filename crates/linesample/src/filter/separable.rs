//! Separable filters `f(x, y) = k(x)·k(y)` over the square `[-R, R]²`.

use super::{Kernel, PiecewisePolynomial, Support};

/// A separable filter built from a normalized 1D profile. Its marginal along either axis is
/// the profile itself, because `∫ k = 1`.
#[derive(Clone, Debug)]
pub struct Separable {
    name: &'static str,
    profile: PiecewisePolynomial,
}

impl Separable {
    /// Wraps a profile under a display name.
    pub fn new(name: &'static str, profile: PiecewisePolynomial) -> Self {
        Separable { name, profile }
    }

    /// The profile `k`.
    pub fn profile(&self) -> &PiecewisePolynomial {
        &self.profile
    }
}

impl Kernel for Separable {
    fn radius(&self) -> f64 {
        self.profile.radius()
    }
    fn support(&self) -> Support {
        Support::Square
    }
    fn evaluate(&self, x: f64, y: f64) -> f64 {
        self.profile.value(x) * self.profile.value(y)
    }
    fn marginal(&self, t: f64) -> f64 {
        self.profile.value(t)
    }
    fn cdf(&self, t: f64) -> f64 {
        self.profile.cdf(t)
    }
    fn moment(&self, t: f64) -> f64 {
        self.profile.moment(t)
    }
    fn describe(&self) -> String {
        format!("{} (radius {})", self.name, self.profile.radius())
    }
}
