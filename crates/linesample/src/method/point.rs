//! Point sampling (supersampling): the stochastic reference of Jones & Perry §4.
//!
//! The estimator: each pixel's unit square gets `N` point samples in a pattern
//! ([`crate::sample::stratified`]), each shaded with the nearest visible triangle
//! ([`crate::sample::nearest::shade_point`]) and splatted into every pixel whose filter
//! covers it; a pixel's value is the ratio estimator
//!
//! ```text
//! I(i, j) = Σₖ f(xₖ − cᵢⱼ) · L(xₖ) / Σₖ f(xₖ − cᵢⱼ).
//! ```
//!
//! A sample serves several pixels, so the estimator is not computed pixel by pixel: its
//! engine is [`crate::engine::bands`], which states the rules (halo, empty weight,
//! determinism) in full.
//!
//! Patterns ([`Sampler`]): `stratified` (jittered, the default), `random`, and `grid` (the
//! stratified cells' centres, rounded to `2⁻²⁰`, the same in every pixel: an ordered grid
//! as rasterizers use). `point:N:grid` runs on the `subrows` engine
//! ([`crate::engine::bands::subrows`]: sub-scanlines and one weight table, the bands
//! engine's image bit for bit, much faster); `--engine bands` renders it the slow way.

use super::{Method, MethodInfo};
use crate::error::MethodError;
use crate::sample::stratified::Sampler;

/// Samples per pixel when not given (`"point"`, or the CLI's `--spp` default).
pub const DEFAULT_SPP: u32 = 16;

/// Largest accepted samples per pixel (2²⁰): beyond it a render takes hours, and a typo is
/// likelier than intent.
pub const MAX_SPP: u32 = 1 << 20;

/// The registry entry.
pub const INFO: MethodInfo = MethodInfo {
    name: "point",
    syntax: "point[:SPP[:SAMPLER]]",
    about: "supersampling: SPP point samples per pixel (stratified, random or grid), splatted through the filter",
    parse,
};

/// Parses `point`, `point:SPP` or `point:SPP:SAMPLER` (stratified by default).
fn parse(s: &str) -> Result<Method, MethodError> {
    let bad = |message: String| MethodError::Parameters {
        method: s.to_string(),
        message,
    };
    let mut parts = s.split(':');
    if parts.next() != Some("point") {
        return Err(MethodError::Unknown(s.to_string()));
    }
    let spp = match parts.next() {
        None => DEFAULT_SPP,
        Some(n) => check_spp(n.parse::<u32>().ok()).map_err(bad)?,
    };
    let sampler = match parts.next() {
        None => Sampler::Stratified,
        Some(name) => name.parse().map_err(|e: MethodError| bad(e.to_string()))?,
    };
    if parts.next().is_some() {
        return Err(bad(
            "expected point, point:SPP or point:SPP:SAMPLER".to_string()
        ));
    }
    Ok(Method::Point { spp, sampler })
}

/// `spp` if it is in `1..=MAX_SPP`.
fn check_spp(spp: Option<u32>) -> Result<u32, String> {
    spp.filter(|n| (1..=MAX_SPP).contains(n))
        .ok_or_else(|| format!("samples per pixel must be an integer in 1..={MAX_SPP}"))
}

/// Writes `point:SPP`, with `:SAMPLER` unless it is the default (stratified).
pub(super) fn write_name(
    f: &mut std::fmt::Formatter<'_>,
    spp: u32,
    sampler: Sampler,
) -> std::fmt::Result {
    write!(f, "point:{spp}")?;
    if sampler != Sampler::Stratified {
        write!(f, ":{}", sampler.name())?;
    }
    Ok(())
}
