//! # linesample
//!
//! Antialiasing polygon scenes with line samples (Jones & Perry, "Antialiasing with Line
//! Samples", 2000), with the reference methods beside it.
//!
//! The modules follow the data flow:
//!
//! scene ([`scene`]) → screen-space setup ([`camera`], [`setup`]: projection, near-plane
//! clipping, edge equations, depth planes) → samples ([`sample`]: line samples, point
//! samples) → visibility ([`visibility`]) → filter tables ([`filter`]) → blend ([`blend`]) →
//! film ([`film`]). [`render`] ties them together; [`builtin`] generates the paper's scenes.
//! [`metrics`] measures renderings against references (RMSE, PSNR, SSIM, FLIP, heat maps).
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
pub mod film;
pub mod filter;
pub mod method;
pub mod metrics;
pub mod num;
pub mod quadrature;
pub mod render;
pub mod sample;
pub mod scene;
pub mod setup;
pub mod study;
pub mod temporal;
pub mod visibility;

#[cfg(test)]
mod testutil;

pub use film::Image;
pub use filter::{FilterKind, FilterSpec};
pub use render::{render, Engine, Method, RenderOptions};
pub use scene::{Scene, SceneDesc, SceneError};
