//! Image metrics: how far a rendering is from a reference.
//!
//! Conventions (see `docs/metrics.md` for the full definitions):
//! - Both images are **linear-light** RGB [`Image`]s of the same size; a size mismatch is a
//!   [`MetricError`], never a panic.
//! - The per-value metrics ([`rmse`], [`psnr`], [`mean_abs_error`], [`max_abs_error`])
//!   average over every channel of every pixel (3·W·H values), in linear light.
//! - [`psnr`] takes the peak as 1.0 (linear white).
//! - [`ssim()`] is computed on Rec. 709 luminance in linear light with the parameters of Wang et
//!   al. 2004 (11×11 Gaussian window, σ = 1.5, K₁ = 0.01, K₂ = 0.03, dynamic range 1).
//! - [`flip()`] is LDR-FLIP (Andersson et al. 2020), implemented here from the paper and the
//!   reference code's published description; it sees the images as an 8-bit display would
//!   after sRGB encoding, i.e. clamped to [0, 1].
//! - [`heatmap()`] turns per-pixel errors into a coloured image with an explicit scale, through
//!   a [`Colormap`] (viridis, or the black-red-yellow-white heat ramp of the temporal study).
//!
//! Each metric lives in its own file; [`Summary`] gathers them all for reports.

mod abs;
pub mod flip;
pub mod heatmap;
mod psnr;
mod rmse;
pub mod ssim;

pub use abs::{max_abs_error, mean_abs_error};
pub use flip::{flip, flip_map, DEFAULT_PIXELS_PER_DEGREE};
pub use heatmap::{abs_error_map, heatmap, Colormap};
pub use psnr::psnr;
pub use rmse::{mse, rmse};
pub use ssim::ssim;

use crate::film::Image;

/// Why two images cannot be compared.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MetricError {
    /// The images differ in size.
    #[error("image sizes differ: {0}×{1} against {2}×{3}")]
    SizeMismatch(u32, u32, u32, u32),
    /// The image is too small for the metric's window.
    #[error("{metric} needs images of at least {min}×{min} pixels, got {width}×{height}")]
    TooSmall {
        /// The metric.
        metric: &'static str,
        /// Smallest side it accepts.
        min: u32,
        /// Width given.
        width: u32,
        /// Height given.
        height: u32,
    },
    /// An image has no pixels.
    #[error("empty image")]
    Empty,
}

/// Checks that `a` and `b` can be compared value by value.
pub(crate) fn check_same_size(a: &Image, b: &Image) -> Result<(), MetricError> {
    if (a.width, a.height) != (b.width, b.height) {
        return Err(MetricError::SizeMismatch(
            a.width, a.height, b.width, b.height,
        ));
    }
    if a.pixels.is_empty() {
        return Err(MetricError::Empty);
    }
    Ok(())
}

/// Every metric of a test image against a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Root-mean-square error.
    pub rmse: f64,
    /// Peak signal-to-noise ratio in dB (peak 1.0); `+∞` for identical images.
    pub psnr: f64,
    /// Mean absolute error.
    pub mean_abs: f64,
    /// Largest absolute error of any channel of any pixel.
    pub max_abs: f64,
    /// Mean SSIM (`None` when an image is smaller than the 11×11 window).
    pub ssim: Option<f64>,
    /// Mean LDR-FLIP at [`DEFAULT_PIXELS_PER_DEGREE`].
    pub flip: f64,
}

impl Summary {
    /// Computes every metric of `test` against `reference`.
    pub fn new(test: &Image, reference: &Image) -> Result<Summary, MetricError> {
        Ok(Summary {
            rmse: rmse(test, reference)?,
            psnr: psnr(test, reference)?,
            mean_abs: mean_abs_error(test, reference)?,
            max_abs: max_abs_error(test, reference)?,
            ssim: match ssim(test, reference) {
                Ok(s) => Some(s),
                Err(MetricError::TooSmall { .. }) => None,
                Err(e) => return Err(e),
            },
            flip: flip(test, reference, DEFAULT_PIXELS_PER_DEGREE)?,
        })
    }
}

/// Per-value differences `a − b` over all channels, as `f64`.
pub(crate) fn diffs<'a>(a: &'a Image, b: &'a Image) -> impl Iterator<Item = f64> + 'a {
    a.pixels
        .iter()
        .zip(&b.pixels)
        .flat_map(|(p, q)| (0..3).map(move |c| p[c] as f64 - q[c] as f64))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// An image from rows of grey values.
    pub fn grey(rows: &[&[f32]]) -> Image {
        let mut img = Image::new(rows[0].len() as u32, rows.len() as u32);
        for (j, r) in rows.iter().enumerate() {
            for (i, &v) in r.iter().enumerate() {
                img.set(i as u32, j as u32, [v; 3]);
            }
        }
        img
    }

    #[test]
    fn size_mismatch_is_an_error() {
        let (a, b) = (Image::new(2, 2), Image::new(3, 2));
        assert_eq!(rmse(&a, &b), Err(MetricError::SizeMismatch(2, 2, 3, 2)));
        assert!(Summary::new(&a, &b).is_err());
        assert!(flip(&a, &b, 67.0).is_err());
    }

    #[test]
    fn summary_of_identical_images() {
        let row: &[f32] = &[0.1, 0.7, 0.3];
        let a = grey(&[row; 12]);
        let s = Summary::new(&a, &a).unwrap();
        assert_eq!(
            (s.rmse, s.mean_abs, s.max_abs, s.flip),
            (0.0, 0.0, 0.0, 0.0)
        );
        assert_eq!(s.psnr, f64::INFINITY);
        assert_eq!(s.ssim, None); // 3 pixels wide: smaller than the window
    }
}
