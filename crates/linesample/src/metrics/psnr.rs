//! Peak signal-to-noise ratio.

use super::{mse, MetricError};
use crate::film::Image;

/// `PSNR = 10·log₁₀(peak² / MSE)` in dB with `peak = 1.0` (linear-light white), over all
/// channels. Identical images give `+∞`.
pub fn psnr(a: &Image, b: &Image) -> Result<f64, MetricError> {
    let m = mse(a, b)?;
    Ok(if m == 0.0 {
        f64::INFINITY
    } else {
        -10.0 * m.log10()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::tests::grey;

    #[test]
    fn hand_computed() {
        // A uniform error of 0.1: MSE = 0.01, PSNR = 20 dB.
        let a = grey(&[&[0.5, 0.2], &[0.3, 0.9]]);
        let b = grey(&[&[0.6, 0.3], &[0.4, 1.0]]);
        assert!((psnr(&a, &b).unwrap() - 20.0).abs() < 1e-5); // f32 storage of 0.1 steps
                                                              // Black against white: MSE = 1, PSNR = 0 dB.
        let w = grey(&[&[1.0, 1.0]]);
        let k = grey(&[&[0.0, 0.0]]);
        assert_eq!(psnr(&w, &k).unwrap(), 0.0);
        assert_eq!(psnr(&w, &w).unwrap(), f64::INFINITY);
    }
}
