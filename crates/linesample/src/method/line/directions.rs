//! Line sampling with `N` directions per pixel, fixed or stochastically rotated (Jones &
//! Perry §5: "more samples per pixel" and "stochastic orientations"; ours).
//!
//! **Directions.** Pixel `(i, j)` gets `N` line samples through its centre `(i + ½, j + ½)`
//! at the angles `θₖ = θ₀ + k·π/N`, `k = 0 … N − 1` (radians from +x towards +y, y down),
//! evenly spaced over the half turn (a line sample and its reverse are the same sample).
//! `N = 2` with `θ₀ = 0` is the paper's horizontal and vertical pair.
//! - `fixed`: `θ₀ = 0` everywhere.
//! - `stochastic`: `θ₀ = u·π/N` with `u ∈ [0, 1)` drawn from a hash of `(seed, i, j)`
//!   ([`crate::sample::rng::pixel_stream`], salted so it is not point sampling's stream):
//!   no state is carried from pixel to pixel, so the image is the same at any thread count.
//!
//! Each sample is filtered exactly as the paper's ([`super::LineEstimator::filter_visible`],
//! the same placement, weights and merging), and the `N` values are blended by their edge
//! weights with [`crate::blend::blend_many`], which is the paper's cubic at `N = 2`.
//! A sample along an axis (`θ = 0` or `π/2` of the fixed directions) is the paper's axis
//! sample itself, so `line:2` computed here is `line` bit for bit (tested).
//!
//! **Filters.** A sample at an angle looks its pieces up in the marginal table of the filter;
//! that is the filter's marginal in the sample's direction only for a radially symmetric
//! filter (the Gaussian). So every method of this module (any `N ≠ 2`, or stochastic) needs
//! the Gaussian ([`MethodError::NeedsRadialFilter`] otherwise).
//!
//! **Engines.** The per-pixel engine only: the scanline engine shares crossings along rows
//! and columns, which a sample at an angle does not lie on (`MethodError::Engine` otherwise).
//!
//! **Written** `line:N[:ORIENTATION]` and `line:corrected:N[:ORIENTATION]` with
//! `N ∈ 2..=`[`MAX_DIRECTIONS`] and `ORIENTATION` `fixed` (the default) or `stochastic`;
//! `line:2` and `line:2:fixed` are `line` itself.

use super::{LineEstimator, SampleResult, Scratch};
use crate::blend::blend_many;
use crate::error::MethodError;
use crate::filter::{Filter, Support};
use crate::method::placement::Placement;
use crate::method::{Estimator, Method};
use crate::sample::directed::{intersect_directed, DirectedSample};
use crate::sample::line::Axis;
use crate::sample::rng::pixel_stream;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Most line samples per pixel: beyond 16 the samples are within 11° of each other and cost
/// more than supersampling of the same quality would.
pub const MAX_DIRECTIONS: u32 = 16;

/// Salt of the stochastic orientations' per-pixel hash (so that the angles are not drawn from
/// the stream point sampling uses for the same seed and pixel).
const ORIENTATION_SALT: u64 = 0x6C69_6E65_2D64_6972; // "line-dir"

/// How a pixel's set of directions is oriented.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Hash)]
pub enum Orientation {
    /// The first direction along +x in every pixel.
    #[default]
    Fixed,
    /// Rotated in each pixel by a seeded angle in `[0, π/N)`.
    Stochastic,
}

impl Orientation {
    /// The name, as written in a method string.
    pub fn name(self) -> &'static str {
        match self {
            Orientation::Fixed => "fixed",
            Orientation::Stochastic => "stochastic",
        }
    }
}

impl std::str::FromStr for Orientation {
    type Err = MethodError;
    fn from_str(s: &str) -> Result<Self, MethodError> {
        match s {
            "fixed" => Ok(Orientation::Fixed),
            "stochastic" => Ok(Orientation::Stochastic),
            _ => Err(MethodError::Parameters {
                method: s.to_string(),
                message: format!("unknown orientation '{s}' (expected fixed or stochastic)"),
            }),
        }
    }
}

/// A pixel's line samples: how many and how they are oriented.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Directions {
    /// Samples per pixel, `2..=`[`MAX_DIRECTIONS`].
    pub count: u32,
    /// Their orientation.
    pub orientation: Orientation,
}

impl Directions {
    /// The paper's: a horizontal and a vertical sample.
    pub const PAPER: Directions = Directions {
        count: 2,
        orientation: Orientation::Fixed,
    };

    /// The method that samples so with `placement`: `line` or `line:corrected` for the
    /// paper's directions, [`Method::LineDirected`] otherwise.
    pub fn method(self, placement: Placement) -> Method {
        match (self == Directions::PAPER, placement) {
            (true, Placement::AlongSample) => Method::Line,
            (true, Placement::Distance) => Method::LineCorrected,
            (false, _) => Method::LineDirected {
                placement,
                directions: self,
            },
        }
    }

    /// `θ₀` of pixel `(i, j)` under `seed` (see the module docs).
    pub fn first_angle(self, seed: u64, i: u32, j: u32) -> f64 {
        match self.orientation {
            Orientation::Fixed => 0.0,
            Orientation::Stochastic => {
                let u = pixel_stream(seed ^ ORIENTATION_SALT, i as i64, j as i64).next_f64();
                u * PI / self.count as f64
            }
        }
    }

    /// The axis of sample `k` where it is one of the paper's (the fixed directions at `0`
    /// and `π/2`), so that it is computed by the paper's arithmetic.
    fn axis_of(self, k: u32) -> Option<Axis> {
        match self.orientation {
            Orientation::Stochastic => None,
            Orientation::Fixed if k == 0 => Some(Axis::Horizontal),
            Orientation::Fixed if 2 * k == self.count => Some(Axis::Vertical),
            Orientation::Fixed => None,
        }
    }
}

/// Parses `line[:corrected][:N[:ORIENTATION]]` (the registry entry of `line`; `line:corrected`
/// alone is matched whole by its own entry).
pub fn parse(s: &str) -> Result<Method, MethodError> {
    let bad = |message: &str| MethodError::Parameters {
        method: s.to_string(),
        message: message.to_string(),
    };
    let mut parts = s.split(':').peekable();
    if parts.next() != Some("line") {
        return Err(MethodError::Unknown(s.to_string()));
    }
    let placement = match parts.next_if_eq(&"corrected") {
        Some(_) => Placement::Distance,
        None => Placement::AlongSample,
    };
    let count = match parts.next() {
        None => 2,
        Some(n) => n
            .parse::<u32>()
            .ok()
            .filter(|n| (2..=MAX_DIRECTIONS).contains(n))
            .ok_or_else(|| {
                bad(&format!(
                    "the number of directions must be an integer in 2..={MAX_DIRECTIONS}"
                ))
            })?,
    };
    let orientation = match parts.next() {
        None => Orientation::Fixed,
        Some(o) => o.parse().map_err(|_| {
            bad(&format!(
                "unknown orientation '{o}' (expected fixed or stochastic)"
            ))
        })?,
    };
    if parts.next().is_some() {
        return Err(bad("expected line[:corrected][:N[:ORIENTATION]]"));
    }
    Ok(Directions { count, orientation }.method(placement))
}

/// Writes `line:N` or `line:corrected:N`, with `:stochastic` when it is.
pub(crate) fn write_name(
    f: &mut std::fmt::Formatter<'_>,
    placement: Placement,
    directions: Directions,
) -> std::fmt::Result {
    let base = match placement {
        Placement::AlongSample => "line",
        Placement::Distance => "line:corrected",
    };
    write!(f, "{base}:{}", directions.count)?;
    if directions.orientation != Orientation::Fixed {
        write!(f, ":{}", directions.orientation.name())?;
    }
    Ok(())
}

/// Refuses a filter the directed samples cannot use: any but a radially symmetric one (see
/// the module docs).
pub fn check_filter(method: Method, filter: &Filter) -> Result<(), MethodError> {
    if filter.support() == Support::Disk {
        return Ok(());
    }
    Err(MethodError::NeedsRadialFilter {
        method: method.to_string(),
        filter: filter.describe(),
    })
}

/// The per-pixel estimator of `N` line samples per pixel (see the module docs).
pub struct DirectedEstimator<'a> {
    line: LineEstimator<'a>,
    directions: Directions,
    seed: u64,
}

impl<'a> DirectedEstimator<'a> {
    /// `directions` over `line`'s triangles, filter and placement; `seed` orients the
    /// stochastic directions.
    ///
    /// # Panics
    ///
    /// If `directions.count` is outside `2..=`[`MAX_DIRECTIONS`] (the parser refuses it).
    pub fn new(line: LineEstimator<'a>, directions: Directions, seed: u64) -> Self {
        assert!((2..=MAX_DIRECTIONS).contains(&directions.count));
        DirectedEstimator {
            line,
            directions,
            seed,
        }
    }

    /// Evaluates the sample through `center` at angle `phi`.
    fn sample_at(
        &self,
        center: DVec2,
        phi: f64,
        candidates: &[u32],
        scratch: &mut Scratch,
    ) -> SampleResult {
        let e = &self.line;
        let s = DirectedSample::at_angle(center, phi, e.half_length);
        let mut segs = std::mem::take(&mut scratch.segments);
        let hits = candidates.iter().filter_map(|&idx| {
            let t = &e.tris[idx as usize];
            s.may_hit(&t.bounds)
                .then(|| intersect_directed(t, idx, &s))
                .flatten()
        });
        match e.cap {
            None => {
                segs.clear();
                segs.extend(hits);
            }
            Some(cap) => {
                crate::visibility::cap::collect(hits, cap, s.radius, &mut segs, &mut scratch.vis)
            }
        }
        crate::visibility::cull_hidden(&mut segs, s.radius, &mut scratch.vis);
        crate::visibility::resolve(&segs, s.radius, &mut scratch.vis, &mut scratch.visible);
        let result = e.filter_visible(&s, &segs, &scratch.visible, &mut scratch.places);
        scratch.segments = segs;
        result
    }
}

impl DirectedEstimator<'_> {
    /// The value of pixel `(i, j)` over `candidates` (indices into the line estimator's
    /// triangles) rather than its grid's list: the moving estimator's entry, which sets its
    /// candidates up at each time (`crate::method::motion`).
    pub fn pixel_of(&self, i: u32, j: u32, candidates: &[u32], scratch: &mut Scratch) -> DVec3 {
        let d = self.directions;
        let n = d.count as usize;
        let center = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
        let theta0 = d.first_angle(self.seed, i, j);
        let mut values = [DVec3::ZERO; MAX_DIRECTIONS as usize];
        let mut weights = [0.0; MAX_DIRECTIONS as usize];
        for k in 0..d.count {
            let r = match d.axis_of(k) {
                Some(axis) => {
                    self.line
                        .sample(&self.line.sample_of(i, j, axis), candidates, scratch)
                }
                None => {
                    let phi = theta0 + k as f64 * PI / d.count as f64;
                    self.sample_at(center, phi, candidates, scratch)
                }
            };
            (values[k as usize], weights[k as usize]) = (r.value, r.weight);
        }
        blend_many(&values[..n], &weights[..n])
    }
}

impl Estimator for DirectedEstimator<'_> {
    type Scratch = Scratch;
    fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> DVec3 {
        self.pixel_of(i, j, self.line.grid.candidates(i, j), scratch)
    }
}

#[cfg(test)]
mod tests;
