//! Shared code of the benchmarks: the same 2D triangles for linesample and for tiny-skia.
//!
//! tiny-skia (a port of Skia's CPU rasterizer) fills each triangle as an antialiased path,
//! in order, with source-over blending: what a 2D user would pick to draw these scenes. It
//! computes coverage by an analytic sparse scan converter and blends per shape, so it has no
//! visibility (later shapes are painted over earlier ones) and conflates coverage at shared
//! edges; the built-in benchmark scenes are flat-coloured and at one depth, where that is the
//! expected picture.
//!
//! The suite of the `linesample bench` command lives here too, so that any front end can run
//! it: its cases and methods ([`suite`]), the torus scene of its mesh cases ([`torus`]), and
//! its timing rounds and statistics ([`timing`]); and the frontier's ([`frontier`]), with
//! its real-mesh cases ([`meshes`]: smooth-shaded, slivered, textured).

pub mod frontier;
pub mod meshes;
pub mod suite;
pub mod timing;
pub mod torus;

use linesample::builtin::{generate, BuiltinOptions};
use linesample::metrics::MetricError;
use linesample::BuiltinError;
use linesample::RenderError;
use linesample::{Scene, SceneError};

/// Why the bench suite could not run. The messages are the CLI's (`error: …`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BenchError {
    /// A built-in scene could not be generated.
    #[error(transparent)]
    Scene(#[from] BuiltinError),
    /// A case's scene does not validate.
    #[error("{case}: {source}")]
    InvalidScene {
        /// The case.
        case: String,
        /// What is wrong.
        source: SceneError,
    },
    /// A case name or prefix that matches no case.
    #[error("--scenes: no case named '{0}' (see --scenes list)")]
    UnknownCase(String),
    /// A method name the bench does not know.
    #[error("--methods: unknown method '{name}' (expected one of: {known})")]
    UnknownMethod {
        /// The name given.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// A method string the registry refuses (the frontier's `--methods`).
    #[error("--methods: {0}")]
    Method(#[from] linesample::MethodError),
    /// A thread pool could not start.
    #[error("cannot start {threads} threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// Why not.
        message: String,
    },
    /// A method could not render.
    #[error("{method}: {source}")]
    Render {
        /// The method's name.
        method: String,
        /// Why.
        source: RenderError,
    },
    /// The RMSE of a method's image could not be computed.
    #[error("rmse of {method}: {source}")]
    Rmse {
        /// The method's name.
        method: String,
        /// Why.
        source: MetricError,
    },
    /// The analytic reference could not render.
    #[error("{case}: analytic reference: {source}")]
    Reference {
        /// The case.
        case: String,
        /// Why.
        source: RenderError,
    },
}
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Transform};

/// A built-in scene at `size × size`.
pub fn scene(name: &str, size: u32) -> Scene {
    let o = BuiltinOptions {
        width: Some(size),
        height: Some(size),
        ..Default::default()
    };
    generate(name, &o)
        .map_err(|e| e.to_string())
        .and_then(|d| d.validate().map_err(|e| e.to_string()))
        .unwrap_or_else(|e| panic!("built-in scene {name}: {e}"))
}

/// The scene's triangles as tiny-skia paths with their colours, back to front in scene order.
pub struct SkiaScene {
    width: u32,
    height: u32,
    background: [f64; 3],
    shapes: Vec<(tiny_skia::Path, [f64; 3])>,
}

impl SkiaScene {
    /// Converts a pixel-space scene (no camera); per-vertex colours are averaged.
    pub fn new(scene: &Scene) -> Self {
        let shapes = scene
            .triangles
            .iter()
            .filter_map(|t| {
                let mut pb = PathBuilder::new();
                pb.move_to(t.v[0].x as f32, t.v[0].y as f32);
                pb.line_to(t.v[1].x as f32, t.v[1].y as f32);
                pb.line_to(t.v[2].x as f32, t.v[2].y as f32);
                pb.close();
                let c = (t.colors[0] + t.colors[1] + t.colors[2]) / 3.0;
                pb.finish().map(|p| (p, c.to_array()))
            })
            .collect();
        SkiaScene {
            width: scene.width,
            height: scene.height,
            background: scene.background.to_array(),
            shapes,
        }
    }

    /// Fills every triangle, antialiased, into a new pixmap.
    pub fn render(&self) -> Pixmap {
        let mut pixmap = Pixmap::new(self.width, self.height).expect("non-empty image");
        let rgba = |c: [f64; 3]| {
            tiny_skia::Color::from_rgba(c[0] as f32, c[1] as f32, c[2] as f32, 1.0)
                .expect("colour in range")
        };
        pixmap.fill(rgba(self.background));
        let mut paint = Paint {
            anti_alias: true,
            ..Default::default()
        };
        for (path, c) in &self.shapes {
            paint.set_color(rgba(*c));
            pixmap.fill_path(path, &paint, FillRule::Winding, Transform::identity(), None);
        }
        pixmap
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiny_skia_and_line_sampling_see_the_same_coverage() {
        // Mean brightness is the covered fraction for white-on-black; both antialiased
        // methods must agree on it closely (the comb's teeth cover about half the rows).
        let s = scene("starburst", 128);
        let skia = SkiaScene::new(&s).render();
        let skia_mean = skia
            .pixels()
            .iter()
            .map(|p| p.red() as f64 / 255.0)
            .sum::<f64>()
            / skia.pixels().len() as f64;
        let line = linesample::render(&s, &Default::default(), None).unwrap();
        let line_mean =
            line.pixels.iter().map(|p| p[0] as f64).sum::<f64>() / line.pixels.len() as f64;
        assert!(skia_mean > 0.01, "{skia_mean}");
        assert!(
            (skia_mean - line_mean).abs() < 0.01 * 2.0,
            "{skia_mean} vs {line_mean}"
        );
    }
}
