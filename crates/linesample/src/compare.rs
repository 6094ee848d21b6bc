//! Several methods on one scene, measured against a reference method: each rendered and
//! timed, each but the reference summarized by every metric ([`Summary`]) against it.
//!
//! Pure computation: [`run`] returns the images and the [`Row`]s; writing them (images,
//! error maps, contact sheets, tables) is the front end's business.
//!
//! The reference is rendered first, once; a method equal to the reference reuses its image
//! and time, and its row has no summary.

use crate::engine::Renderer;
use crate::error::RenderError;
use crate::film::Image;
use crate::filter::FilterSpec;
use crate::frame::Frame;
use crate::method::Method;
use crate::metrics::{MetricError, Summary};
use crate::render::RenderOptions;
use crate::scene::Scene;
use std::time::Instant;

/// What to compare.
#[derive(Clone, Debug)]
pub struct Comparison<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Methods, in report order.
    pub methods: Vec<Method>,
    /// The method every other one is measured against.
    pub reference: Method,
    /// Filter of every method.
    pub filter: FilterSpec,
    /// Seed of every method.
    pub seed: u64,
}

impl Comparison<'_> {
    /// The render options of `method` in this comparison (every other option at its
    /// default).
    pub fn options(&self, method: Method) -> RenderOptions {
        RenderOptions {
            method,
            filter: self.filter,
            seed: self.seed,
            ..Default::default()
        }
    }
}

/// One method's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The method.
    pub method: Method,
    /// Render wall time in seconds.
    pub seconds: f64,
    /// Metrics against the reference (`None` for the reference itself).
    pub summary: Option<Summary>,
}

/// Everything [`run`] computed.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The reference image.
    pub reference: Image,
    /// Its render wall time in seconds.
    pub reference_seconds: f64,
    /// Each method's image, in [`Comparison::methods`] order.
    pub images: Vec<Image>,
    /// Each method's row, in the same order.
    pub rows: Vec<Row>,
}

/// The render about to start, for progress reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The reference.
    Reference(Method),
    /// A method other than the reference.
    Method(Method),
}

/// Why a comparison failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// A method could not render.
    #[error("{method}: {source}")]
    Render {
        /// The method.
        method: Method,
        /// Why.
        source: RenderError,
    },
    /// A metric could not be computed.
    #[error("{0}")]
    Metric(#[from] MetricError),
}

/// Renders the reference and every method, timing each, and summarizes each method against
/// the reference. `progress` is called before each render.
pub fn run(c: &Comparison, mut progress: impl FnMut(Stage)) -> Result<Outcome, CompareError> {
    // The scene is set up once for every method, and every method is bound to its engine
    // before the first render, so a method that cannot run fails before any work.
    let fail = |method: Method, e: RenderError| CompareError::Render { method, source: e };
    let frame = Frame::new(c.scene, &c.filter).map_err(|e| fail(c.reference, e.into()))?;
    let bind = |m: Method| {
        let o = c.options(m);
        Renderer::new(&frame, m, o.engine, o.seed).map_err(|e| fail(m, e.into()))
    };
    let reference_renderer = bind(c.reference)?;
    let renderers = c
        .methods
        .iter()
        .map(|&m| bind(m))
        .collect::<Result<Vec<_>, _>>()?;
    let timed = |r: &Renderer| -> (Image, f64) {
        let t = Instant::now();
        let img = r.render(None);
        (img, t.elapsed().as_secs_f64())
    };
    progress(Stage::Reference(c.reference));
    let (reference, reference_seconds) = timed(&reference_renderer);
    let mut images = Vec::with_capacity(c.methods.len());
    let mut rows = Vec::with_capacity(c.methods.len());
    for (&m, renderer) in c.methods.iter().zip(&renderers) {
        let (img, seconds, summary) = if m == c.reference {
            (reference.clone(), reference_seconds, None)
        } else {
            progress(Stage::Method(m));
            let (img, seconds) = timed(renderer);
            let summary = Summary::new(&img, &reference)?;
            (img, seconds, Some(summary))
        };
        rows.push(Row {
            method: m,
            seconds,
            summary,
        });
        images.push(img);
    }
    Ok(Outcome {
        reference,
        reference_seconds,
        images,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::{generate, BuiltinOptions};

    fn scene() -> Scene {
        let o = BuiltinOptions {
            width: Some(24),
            height: Some(24),
            ..Default::default()
        };
        generate("starburst", &o).unwrap().validate().unwrap()
    }

    #[test]
    fn rows_follow_the_methods_and_the_reference_has_no_error() {
        let s = scene();
        let c = Comparison {
            scene: &s,
            methods: vec![Method::Line, Method::Analytic, Method::Regular],
            reference: Method::Analytic,
            filter: FilterSpec::default(),
            seed: 0,
        };
        let mut stages = vec![];
        let out = run(&c, |st| stages.push(st)).unwrap();
        // The reference renders once, first; the method equal to it is not rendered again.
        assert_eq!(
            stages,
            [
                Stage::Reference(Method::Analytic),
                Stage::Method(Method::Line),
                Stage::Method(Method::Regular)
            ]
        );
        let methods: Vec<Method> = out.rows.iter().map(|r| r.method).collect();
        assert_eq!(methods, c.methods);
        assert_eq!(out.images.len(), 3);
        let r = &out.rows[1];
        assert!(r.summary.is_none());
        assert_eq!(r.seconds, out.reference_seconds);
        assert_eq!(out.images[1], out.reference);
        let own = Summary::new(&out.images[1], &out.reference).unwrap();
        assert_eq!(own.rmse, 0.0);
        for k in [0, 2] {
            let s = out.rows[k].summary.expect("summary against the reference");
            assert!(
                s.rmse > 0.0 && s.rmse < 1.0,
                "{:?}: {}",
                out.rows[k].method,
                s.rmse
            );
            let again = Summary::new(&out.images[k], &out.reference).unwrap();
            assert_eq!(s, again);
        }
        // Line sampling is closer to the exact integral than one sample a pixel.
        assert!(out.rows[0].summary.unwrap().rmse < out.rows[2].summary.unwrap().rmse);
    }

    #[test]
    fn a_method_that_cannot_render_names_itself() {
        let s = scene();
        let bad = Method::Point {
            spp: 0,
            sampler: crate::sample::stratified::Sampler::Stratified,
        };
        let c = Comparison {
            scene: &s,
            methods: vec![Method::Line, bad],
            reference: Method::Line,
            filter: FilterSpec::default(),
            seed: 0,
        };
        let e = run(&c, |_| {}).unwrap_err();
        assert!(
            matches!(e, CompareError::Render { method, .. } if method == bad),
            "{e:?}"
        );
        assert!(e.to_string().starts_with(&format!("{bad}: ")), "{e}");
    }
}
