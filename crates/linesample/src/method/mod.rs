//! Rendering methods: line sampling (the paper's) and the references.

pub mod line_pixel;
pub mod regular;
pub mod scanline;
