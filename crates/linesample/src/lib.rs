//! # linesample
//!
//! Antialiasing polygon scenes with line samples (Jones & Perry, "Antialiasing with Line
//! Samples", 2000), with the reference methods beside it.
//!
//! The modules follow the data flow:
//!
//! scene ([`scene`]) → screen-space setup ([`camera`], [`setup`]: projection, near-plane
//! clipping, edge equations, depth planes; [`accel`]: the triangle grid) → a prepared frame
//! ([`frame`], with the filter's tables, [`filter`]) → estimators ([`method`]: what a
//! pixel's value is — line, regular, point, analytic — built from samples ([`sample`]),
//! visibility along them ([`visibility`]) and the blend ([`blend`])) swept by engines
//! ([`engine`]: per pixel, scanline, bands — how pixels are visited) → film ([`film`]).
//! [`render()`] is the front door; [`error`] has the typed errors. Above it: [`builtin`] and
//! [`animation`] generate scenes, [`metrics`] measures renderings against references (RMSE,
//! PSNR, SSIM, FLIP, heat maps), [`study`] and [`temporal`] reproduce the paper's studies.
//! `ARCHITECTURE.md` at the repository root draws the layers.
//!
//! ```
//! use linesample::{builtin, render, Frame, Method, RenderOptions};
//! let scene = builtin::generate("starburst", &Default::default())?.validate()?;
//! // One call:
//! let image = render(&scene, &RenderOptions::default(), None)?;
//! // Or set the scene up once and render it with several methods:
//! let options = RenderOptions::default();
//! let frame = Frame::new(&scene, &options.filter)?;
//! for method in [Method::Line, Method::LineCorrected, Method::Regular] {
//!     let other = linesample::render_frame(&frame, &RenderOptions { method, ..options }, None)?;
//!     assert_eq!((other.width, other.height), (image.width, image.height));
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Conventions everywhere: image space has x to the right and y **down**, the origin at the
//! top-left corner of the image, pixel `(i, j)` centred at `(i + 0.5, j + 0.5)`; depth is
//! smaller for nearer surfaces; colours are linear RGB.

pub mod accel;
pub mod animation;
pub mod blend;
pub mod builtin;
pub mod camera;
pub mod compare;
pub mod edge;
pub mod engine;
pub mod error;
pub mod film;
pub mod filter;
pub mod frame;
pub mod method;
pub mod metrics;
pub mod num;
pub mod quadrature;
pub mod render;
pub mod sample;
pub mod scene;
pub mod setup;
pub mod simd;
pub mod study;
pub mod temporal;
pub mod texture;
pub mod visibility;

#[cfg(test)]
mod testutil;

pub use engine::{Engine, Renderer};
pub use error::{BuiltinError, Error, FilterError, MethodError, RenderError, SceneError};
pub use film::Image;
pub use filter::{Filter, FilterKind, FilterSpec, Kernel};
pub use frame::Frame;
pub use method::Method;
pub use render::{render, render_frame, RenderOptions};
pub use scene::{Scene, SceneDesc};
