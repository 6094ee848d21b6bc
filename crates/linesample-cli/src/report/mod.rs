//! Report building blocks: text, contact sheets and plots, drawn into linear-light images.

pub mod plot;
pub mod sheet;
pub mod text;
