//! Estimators: what a pixel's value is.
//!
//! The closed set of methods is [`Method`]; each is an estimator in its own module —
//! [`mod@line`] (the paper's line sampling, with [`placement`] saying where its boundaries are
//! looked up; `line` and `line:corrected`), [`hybrid`] (`line:corrected` with the exact
//! integral where a vertex or an edge crossing lies in the footprint), [`regular`] (one point sample at the centre),
//! [`point`] (supersampling with the filter splat) and [`analytic`] (the exact filter
//! integral). How the pixels of a frame are visited is an engine's business
//! ([`crate::engine`]); an estimator that is computed pixel by pixel implements
//! [`Estimator`], which the per-pixel engine sweeps.
//!
//! Every front end reads method names through [`Method::from_str`](std::str::FromStr) and
//! lists them from [`METHODS`], so a name means the same in every command.

pub mod analytic;
pub mod hybrid;
pub mod line;
pub mod motion;
pub mod placement;
pub mod point;
pub mod regular;

use crate::error::MethodError;
use crate::sample::stratified::Sampler;
use glam::DVec3;
use placement::Placement;

/// What a pixel's value is, for estimators computed one pixel at a time: the interface the
/// per-pixel engine ([`crate::engine::pixel`]) sweeps.
pub trait Estimator: Sync {
    /// Per-thread buffers, reused from pixel to pixel.
    type Scratch: Default + Send;
    /// The value of pixel `(i, j)` (centre `(i + 0.5, j + 0.5)`), linear RGB.
    fn pixel(&self, i: u32, j: u32, scratch: &mut Self::Scratch) -> DVec3;
}

/// An antialiasing method: the closed set of estimators, with their parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Line sampling with two perpendicular samples and the cubic blend (the paper's).
    Line,
    /// Line sampling with every image edge looked up in the filter table at its distance from
    /// the pixel centre ([`Placement::Distance`]): exact for every straight edge, otherwise
    /// the paper's method. Needs a radially symmetric filter (the Gaussian).
    LineCorrected,
    /// `line:corrected`, and the exact integral in the pixels where a vertex or an edge
    /// crossing lies in the footprint ([`hybrid`]). Needs the Gaussian.
    LineHybrid,
    /// Line sampling with `N` directions per pixel, fixed or stochastically rotated, blended
    /// by [`crate::blend::blend_many`] ([`line::directions`]; `line:4`, `line:8:stochastic`,
    /// `line:corrected:4`). Never the paper's two fixed directions: those are [`Method::Line`]
    /// and [`Method::LineCorrected`]. Needs the Gaussian; per-pixel engine only.
    LineDirected {
        /// Where boundaries are looked up, as for `line` or `line:corrected`.
        placement: Placement,
        /// How many samples and their orientation.
        directions: line::directions::Directions,
    },
    /// One point sample at each pixel centre (no antialiasing).
    Regular,
    /// Supersampling: `spp` point samples per pixel area, splatted through the filter
    /// ([`point`]). Seeded by the render's seed.
    Point {
        /// Samples per pixel area, `1..=`[`point::MAX_SPP`].
        spp: u32,
        /// Their pattern.
        sampler: Sampler,
    },
    /// The exact filter integral over the visible parts of the triangles (the reference).
    Analytic,
}

/// Samples per pixel of `point` when not given (`"point"`, or the CLI's `--spp` default).
pub const DEFAULT_SPP: u32 = point::DEFAULT_SPP;

/// One entry of the registry: a method's name, how it is written and what it is.
#[derive(Clone, Copy, Debug)]
pub struct MethodInfo {
    /// The name, as the first `:`-separated part of a method string.
    pub name: &'static str,
    /// How it is written, with its parameters.
    pub syntax: &'static str,
    /// One line on what it computes.
    pub about: &'static str,
    /// Reads the whole method string (`name` or `name:PARAMS`).
    pub parse: fn(&str) -> Result<Method, MethodError>,
}

/// The registry of methods, in documentation order: every name a front end accepts.
pub const METHODS: [MethodInfo; 6] = [
    line::INFO,
    line::CORRECTED_INFO,
    hybrid::INFO,
    regular::INFO,
    point::INFO,
    analytic::INFO,
];

impl Method {
    /// Where a line-sampling method places its boundaries; `None` for the other methods.
    pub fn placement(self) -> Option<Placement> {
        match self {
            Method::Line => Some(Placement::AlongSample),
            Method::LineCorrected => Some(Placement::Distance),
            Method::LineDirected { placement, .. } => Some(placement),
            _ => None,
        }
    }

    /// The registered name (without parameters).
    pub fn name(self) -> &'static str {
        self.info().name
    }

    /// The registry entry of this method.
    pub fn info(self) -> &'static MethodInfo {
        match self {
            Method::Line => &line::INFO,
            Method::LineCorrected => &line::CORRECTED_INFO,
            Method::LineHybrid => &hybrid::INFO,
            Method::LineDirected { placement, .. } => match placement {
                Placement::AlongSample => &line::INFO,
                Placement::Distance => &line::CORRECTED_INFO,
            },
            Method::Regular => &regular::INFO,
            Method::Point { .. } => &point::INFO,
            Method::Analytic => &analytic::INFO,
        }
    }

    /// Whether the image depends on the seed.
    pub fn is_stochastic(self) -> bool {
        match self {
            Method::Point { .. } => true,
            Method::LineDirected { directions, .. } => {
                directions.orientation == line::directions::Orientation::Stochastic
            }
            _ => false,
        }
    }
}

/// The name with parameters, as [`Method::from_str`](std::str::FromStr) reads it back:
/// `line`, `line:corrected`, `line:4`, `line:8:stochastic`, `regular`, `point:16`,
/// `point:16:random`.
impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Method::Point { spp, sampler } => point::write_name(f, *spp, *sampler),
            Method::LineDirected {
                placement,
                directions,
            } => line::directions::write_name(f, *placement, *directions),
            m => f.write_str(m.name()),
        }
    }
}

impl std::str::FromStr for Method {
    type Err = MethodError;
    /// Finds the registry entry: the whole string for names that contain `:` themselves
    /// (`line:corrected`), else the part before the first `:`.
    fn from_str(s: &str) -> Result<Self, MethodError> {
        let head = s.split(':').next().unwrap_or(s);
        let entry = METHODS.iter().find(|m| m.name == s).or_else(|| {
            METHODS
                .iter()
                .find(|m| m.name == head && !m.name.contains(':'))
        });
        match entry {
            Some(m) => (m.parse)(s),
            None => Err(MethodError::Unknown(s.to_string())),
        }
    }
}

/// A parameterless method's parser: exactly its name.
fn exactly(s: &str, name: &str, method: Method) -> Result<Method, MethodError> {
    if s == name {
        Ok(method)
    } else {
        Err(MethodError::Unknown(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_method_reads_back_its_own_name() {
        for m in METHODS {
            let parsed: Method = m.name.parse().unwrap();
            assert_eq!(parsed.name(), m.name);
            assert_eq!(parsed.to_string().parse::<Method>().unwrap(), parsed);
        }
    }

    #[test]
    fn directions_read_back_and_the_papers_pair_is_line_itself() {
        use line::directions::{Directions, Orientation};
        assert_eq!("line:2".parse::<Method>().unwrap(), Method::Line);
        assert_eq!("line:2:fixed".parse::<Method>().unwrap(), Method::Line);
        assert_eq!(
            "line:corrected:2".parse::<Method>().unwrap(),
            Method::LineCorrected
        );
        let m = "line:corrected:8:stochastic".parse::<Method>().unwrap();
        assert_eq!(
            m,
            Method::LineDirected {
                placement: Placement::Distance,
                directions: Directions {
                    count: 8,
                    orientation: Orientation::Stochastic
                }
            }
        );
        assert!(m.is_stochastic() && !"line:4".parse::<Method>().unwrap().is_stochastic());
        for s in ["line:4", "line:2:stochastic", "line:corrected:3", "line:16"] {
            assert_eq!(s.parse::<Method>().unwrap().to_string(), s);
        }
        assert_eq!(
            "line:4:fixed".parse::<Method>().unwrap().to_string(),
            "line:4"
        );
    }

    #[test]
    fn the_unknown_method_message_lists_the_registry() {
        let listed = crate::error::METHOD_NAMES;
        for m in METHODS {
            assert!(
                listed.contains(m.name),
                "{} missing from '{listed}'",
                m.name
            );
        }
        let e = "fast".parse::<Method>().unwrap_err();
        assert_eq!(e, MethodError::Unknown("fast".into()));
        assert!(e
            .to_string()
            .starts_with("unknown method 'fast' (expected line, "));
    }

    #[test]
    fn parameters_are_read_and_refused_by_their_method() {
        assert_eq!(
            "point:64:random".parse::<Method>().unwrap(),
            Method::Point {
                spp: 64,
                sampler: Sampler::Random
            }
        );
        assert_eq!(
            "point".parse::<Method>().unwrap(),
            Method::Point {
                spp: DEFAULT_SPP,
                sampler: Sampler::Stratified
            }
        );
        for bad in ["point:0", "point:x", "point:4:halton", "point:4:random:1"] {
            assert!(
                matches!(bad.parse::<Method>(), Err(MethodError::Parameters { .. })),
                "{bad}"
            );
        }
        for bad in [
            "line:1",
            "line:17",
            "line:x",
            "line:4:spin",
            "line:4:fixed:1",
            "line:corrected:1",
            "line:corrected:corrected",
            "line:hybrid:1",
        ] {
            assert!(
                matches!(bad.parse::<Method>(), Err(MethodError::Parameters { .. })),
                "{bad}"
            );
        }
        for bad in ["regular:1", "analytic:x", "lines", ""] {
            assert!(bad.parse::<Method>().is_err(), "{bad}");
        }
    }
}
