//! Rendering methods: line sampling (the paper's) and the references.

pub mod analytic;
pub mod line_pixel;
pub mod placement;
pub mod point;
pub mod regular;
pub mod scanline;
