//! The temporal study's computation: which reference sequence to measure against, which
//! methods to run, and every frame of an animation rendered by each ([`render_all`]).
//! The metrics are [`crate::temporal`]'s; plots, heat maps and animated images are the front
//! end's.
//!
//! **Methods by name.** A method list ([`parse_methods`]) is comma-separated method specs,
//! each parsed by `Method::from_str`; with `skip_unknown` (for a default list) entries this
//! build does not know are set aside instead of failing.
//!
//! **Reference.** A reference spec ([`parse_reference`]) is a method spec, or one of the
//! stand-ins of [`crate::temporal::reference`]: `edge-exact` (exact for one straight edge
//! under the Gaussian) or `grid:K` (K×K filter-weighted regular supersampling). Without a
//! spec, [`choose_reference`] takes `analytic`, and falls back to `edge-exact` where it
//! applies and to `grid:32` otherwise when this build has no analytic method, with a note.
//!
//! Error messages name the CLI's options (`--reference`, `--methods`), where they are shown.

use super::luminance;
use super::reference::{self, ReferenceError};
use crate::animation::Animation;
use crate::error::RenderError;
use crate::film::Image;
use crate::filter::FilterSpec;
use crate::method::Method;
use crate::render::{render, RenderOptions};
use crate::scene::Scene;
use std::time::Instant;

/// The `K` of the `grid:K` fallback reference.
pub const FALLBACK_GRID: u32 = 32;

/// Why a study's inputs or renders failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// `grid:K` with a `K` that is not a whole number.
    #[error("reference {0}: grid:K needs a whole number K")]
    GridNotANumber(String),
    /// `grid:K` with `K` out of range.
    #[error("reference {spec}: K must be between 1 and {max}")]
    GridOutOfRange {
        /// The spec as given.
        spec: String,
        /// Largest `K` ([`reference::MAX_GRID`]).
        max: u32,
    },
    /// A reference spec that names no method nor stand-in.
    #[error("reference: {0} (or edge-exact, grid:K)")]
    UnknownReference(String),
    /// An empty entry (1-based) in a method list.
    #[error("methods: entry {0} is empty")]
    EmptyMethod(usize),
    /// An entry (1-based) that names no method.
    #[error("methods: entry {index} '{item}': {message}")]
    UnknownMethod {
        /// 1-based position in the list.
        index: usize,
        /// The entry.
        item: String,
        /// Why it does not parse.
        message: String,
    },
    /// A method list with no method this build knows.
    #[error("methods: no method to run")]
    NoMethods,
    /// A method could not render.
    #[error("{0}")]
    Render(#[from] RenderError),
    /// A reference stand-in could not render (e.g. `edge-exact` on a scene that is not one
    /// straight edge).
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// A frame of a sequence could not render.
    #[error("{label}, frame {frame}: {message}")]
    Frame {
        /// The sequence's label.
        label: String,
        /// The frame.
        frame: u32,
        /// Why.
        message: String,
    },
}

/// Render options for `method` and `filter`, every other option at its default.
pub fn render_options(method: Method, filter: FilterSpec) -> RenderOptions {
    RenderOptions {
        method,
        filter,
        ..Default::default()
    }
}

/// How a reference sequence is made.
#[derive(Clone, Debug, PartialEq)]
pub enum Reference {
    /// A method of `render`, with its spec as written.
    Method(String, Method),
    /// [`reference::edge_exact`].
    EdgeExact,
    /// [`reference::grid_reference`] with K×K samples.
    Grid(u32),
}

impl Reference {
    /// The name shown in reports: the spec as written, `edge-exact` or `grid:K`.
    pub fn label(&self) -> String {
        match self {
            Reference::Method(s, _) => s.clone(),
            Reference::EdgeExact => "edge-exact".into(),
            Reference::Grid(k) => format!("grid:{k}"),
        }
    }

    /// Renders one reference frame.
    pub fn render(&self, scene: &Scene, filter: &FilterSpec) -> Result<Image, StudyError> {
        match self {
            Reference::Method(_, m) => Ok(render(scene, &render_options(*m, *filter), None)?),
            Reference::EdgeExact => {
                reference::edge_exact(scene, filter).map_err(StudyError::Reference)
            }
            Reference::Grid(k) => {
                reference::grid_reference(scene, filter, *k).map_err(StudyError::Reference)
            }
        }
    }
}

/// Parses a reference spec (see the module docs).
pub fn parse_reference(s: &str) -> Result<Reference, StudyError> {
    let s = s.trim();
    if s == "edge-exact" {
        return Ok(Reference::EdgeExact);
    }
    if let Some(k) = s.strip_prefix("grid:") {
        let k: u32 = k
            .parse()
            .map_err(|_| StudyError::GridNotANumber(s.to_string()))?;
        if k == 0 || k > reference::MAX_GRID {
            return Err(StudyError::GridOutOfRange {
                spec: s.to_string(),
                max: reference::MAX_GRID,
            });
        }
        return Ok(Reference::Grid(k));
    }
    s.parse::<Method>()
        .map(|m| Reference::Method(s.to_string(), m))
        .map_err(|e| StudyError::UnknownReference(e.to_string()))
}

/// Picks the reference: `given` parsed, or the default with its documented fallback. The
/// note says which fallback was taken and why.
pub fn choose_reference(
    given: Option<&str>,
    anim: &Animation,
    filter: &FilterSpec,
) -> Result<(Reference, Option<String>), StudyError> {
    if let Some(s) = given {
        return Ok((parse_reference(s)?, None));
    }
    if let Ok(r) = parse_reference("analytic") {
        return Ok((r, None));
    }
    let (r, why) = if reference::edge_exact(anim.base(), filter).is_ok() {
        (Reference::EdgeExact, "the scene is one straight edge")
    } else {
        (Reference::Grid(FALLBACK_GRID), "edge-exact does not apply")
    };
    let note = format!(
        "the analytic method is not available in this build; reference {} ({why})",
        r.label()
    );
    Ok((r, Some(note)))
}

/// Method specs as written, with the methods they name.
pub type MethodList = Vec<(String, Method)>;

/// Parses a comma-separated list of method specs. With `skip_unknown`, entries this build
/// does not know are returned in the second list instead of failing.
pub fn parse_methods(
    list: &str,
    skip_unknown: bool,
) -> Result<(MethodList, Vec<String>), StudyError> {
    let (mut known, mut skipped) = (vec![], vec![]);
    for (i, item) in list.split(',').enumerate() {
        let item = item.trim();
        if item.is_empty() {
            return Err(StudyError::EmptyMethod(i + 1));
        }
        match item.parse::<Method>() {
            Ok(m) => known.push((item.to_string(), m)),
            Err(_) if skip_unknown => skipped.push(item.to_string()),
            Err(message) => {
                return Err(StudyError::UnknownMethod {
                    index: i + 1,
                    item: item.to_string(),
                    message: message.to_string(),
                })
            }
        }
    }
    if known.is_empty() {
        return Err(StudyError::NoMethods);
    }
    Ok((known, skipped))
}

/// One rendered sequence.
#[derive(Clone, Debug)]
pub struct Run {
    /// The method's or reference's label.
    pub label: String,
    /// Every frame, in order.
    pub images: Vec<Image>,
    /// Every frame's luminance ([`luminance`]).
    pub lum: Vec<Vec<f64>>,
    /// Wall time of all frames, in seconds.
    pub seconds: f64,
}

/// Renders every frame of `anim` with `f` (in parallel with the `parallel` feature),
/// calling `progress(1)` after each frame (from any thread).
pub fn render_all<E: std::fmt::Display>(
    anim: &Animation,
    label: String,
    f: impl Fn(&Scene) -> Result<Image, E> + Sync,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Run, StudyError> {
    let start = Instant::now();
    let one = |t: u32| {
        let img = f(&anim.frame(t)).map_err(|e| StudyError::Frame {
            label: label.clone(),
            frame: t,
            message: e.to_string(),
        });
        progress(1);
        img
    };
    #[cfg(feature = "parallel")]
    let images = {
        use rayon::prelude::*;
        (0..anim.frames())
            .into_par_iter()
            .map(one)
            .collect::<Result<Vec<_>, _>>()?
    };
    #[cfg(not(feature = "parallel"))]
    let images = (0..anim.frames()).map(one).collect::<Result<Vec<_>, _>>()?;
    let seconds = start.elapsed().as_secs_f64();
    let lum = images.iter().map(luminance).collect();
    Ok(Run {
        label,
        images,
        lum,
        seconds,
    })
}

/// The pixel whose value varies most over the frames `lum` (luminance per pixel, row by row,
/// `w` pixels a row): the first such in row order, as `(column, row)`.
pub fn busiest_pixel(lum: &[Vec<f64>], w: u32) -> (u32, u32) {
    let p = lum[0].len();
    let n = lum.len() as f64;
    let mut best = (0usize, -1.0f64);
    for k in 0..p {
        let mean = lum.iter().map(|f| f[k]).sum::<f64>() / n;
        let var = lum.iter().map(|f| (f[k] - mean).powi(2)).sum::<f64>();
        if var > best.1 {
            best = (k, var);
        }
    }
    ((best.0 as u32) % w, (best.0 as u32) / w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animation::{builtin_animation, AnimationOptions};

    fn anim(name: &str, frames: u32) -> Animation {
        let o = AnimationOptions {
            frames: Some(frames),
            width: Some(16),
            height: Some(16),
            ..Default::default()
        };
        builtin_animation(name, &o)
            .unwrap()
            .validate_with(Vec::new())
            .unwrap()
    }

    #[test]
    fn references_parse_and_label_as_written() {
        assert_eq!(
            parse_reference(" edge-exact ").unwrap(),
            Reference::EdgeExact
        );
        assert_eq!(parse_reference("grid:8").unwrap(), Reference::Grid(8));
        assert_eq!(parse_reference("grid:8").unwrap().label(), "grid:8");
        let r = parse_reference("line").unwrap();
        assert_eq!(r, Reference::Method("line".into(), Method::Line));
        assert_eq!(r.label(), "line");
    }

    #[test]
    fn bad_references_are_typed_with_the_cli_messages() {
        let e = parse_reference("grid:x").unwrap_err();
        assert_eq!(e, StudyError::GridNotANumber("grid:x".into()));
        assert_eq!(
            e.to_string(),
            "reference grid:x: grid:K needs a whole number K"
        );
        for k in [0, reference::MAX_GRID + 1] {
            let e = parse_reference(&format!("grid:{k}")).unwrap_err();
            assert!(matches!(e, StudyError::GridOutOfRange { .. }), "{e:?}");
            assert_eq!(
                e.to_string(),
                format!(
                    "reference grid:{k}: K must be between 1 and {}",
                    reference::MAX_GRID
                )
            );
        }
        let e = parse_reference("nope").unwrap_err();
        assert!(matches!(e, StudyError::UnknownReference(_)), "{e:?}");
        assert!(e.to_string().ends_with(" (or edge-exact, grid:K)"), "{e}");
    }

    #[test]
    fn method_lists_skip_unknown_entries_only_when_asked() {
        let (known, skipped) = parse_methods("line, nope ,regular", true).unwrap();
        let names: Vec<&str> = known.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(names, ["line", "regular"]);
        assert_eq!(skipped, ["nope"]);
        let e = parse_methods("line,nope", false).unwrap_err();
        assert!(
            matches!(&e, StudyError::UnknownMethod { index: 2, item, .. } if item == "nope"),
            "{e:?}"
        );
        assert!(
            e.to_string().starts_with("methods: entry 2 'nope': "),
            "{e}"
        );
        assert_eq!(
            parse_methods("line,,regular", false).unwrap_err(),
            StudyError::EmptyMethod(2)
        );
        assert_eq!(
            parse_methods("nope", true).unwrap_err(),
            StudyError::NoMethods
        );
    }

    #[test]
    fn the_given_reference_wins_and_the_default_is_analytic() {
        let a = anim("edge-creep", 2);
        let f = FilterSpec::default();
        let (r, note) = choose_reference(Some("grid:4"), &a, &f).unwrap();
        assert_eq!((r, note), (Reference::Grid(4), None));
        let (r, note) = choose_reference(None, &a, &f).unwrap();
        assert_eq!(r, Reference::Method("analytic".into(), Method::Analytic));
        assert!(note.is_none());
    }

    #[test]
    fn render_all_renders_every_frame_in_order_and_reports_progress() {
        let a = anim("edge-creep", 3);
        let count = std::sync::atomic::AtomicU64::new(0);
        let progress = |n: u64| {
            count.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        };
        let opts = render_options(Method::Line, FilterSpec::default());
        let run = render_all(&a, "line".into(), |s| render(s, &opts, None), &progress).unwrap();
        assert_eq!(count.into_inner(), 3);
        assert_eq!(run.images.len(), 3);
        assert_eq!(run.lum.len(), 3);
        for t in 0..3 {
            assert_eq!(
                run.images[t as usize],
                render(&a.frame(t), &opts, None).unwrap()
            );
        }
        // The edge creeps: some frame differs from the first.
        assert!(run.images.iter().any(|i| *i != run.images[0]));
    }

    #[test]
    fn a_failing_frame_names_the_sequence_and_the_frame() {
        let a = anim("edge-creep", 2);
        let e = render_all(&a, "x".into(), |_| Err::<Image, _>("boom"), &|_| {}).unwrap_err();
        assert!(matches!(e, StudyError::Frame { .. }), "{e:?}");
        let s = e.to_string();
        assert!(s == "x, frame 0: boom" || s == "x, frame 1: boom", "{s}");
    }

    #[test]
    fn busiest_pixel_is_the_one_that_varies_most() {
        // 3×2 image, 3 frames: pixel (2, 1) (index 5) swings most, (0, 1) a little.
        let lum = vec![
            vec![0.5, 0.5, 0.5, 0.1, 0.5, 0.0],
            vec![0.5, 0.5, 0.5, 0.2, 0.5, 1.0],
            vec![0.5, 0.5, 0.5, 0.1, 0.5, 0.0],
        ];
        assert_eq!(busiest_pixel(&lum, 3), (2, 1));
        // Ties go to the first in row order.
        assert_eq!(busiest_pixel(&[vec![0.0; 4], vec![0.0; 4]], 2), (0, 0));
    }
}
