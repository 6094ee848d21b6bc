//! Mean and maximum absolute error.

use super::{check_same_size, diffs, MetricError};
use crate::film::Image;

/// `(1/3WH)·Σ |a − b|` over every channel of every pixel, in linear light.
pub fn mean_abs_error(a: &Image, b: &Image) -> Result<f64, MetricError> {
    check_same_size(a, b)?;
    let n = 3 * a.pixels.len();
    Ok(diffs(a, b).map(f64::abs).sum::<f64>() / n as f64)
}

/// `max |a − b|` over every channel of every pixel.
pub fn max_abs_error(a: &Image, b: &Image) -> Result<f64, MetricError> {
    check_same_size(a, b)?;
    Ok(diffs(a, b).map(f64::abs).fold(0.0, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::tests::grey;

    #[test]
    fn hand_computed() {
        let a = grey(&[&[0.0, 0.5], &[1.0, 0.75]]);
        let b = grey(&[&[0.25, 0.0], &[1.0, 0.5]]);
        // |d| = 0.25, 0.5, 0, 0.25 per channel: mean 0.25, max 0.5.
        assert_eq!(mean_abs_error(&a, &b).unwrap(), 0.25);
        assert_eq!(max_abs_error(&a, &b).unwrap(), 0.5);
        // Sign does not matter, one channel counts for a third.
        let mut c = b.clone();
        c.set(0, 0, [0.0, 0.25, 0.25]);
        assert_eq!(max_abs_error(&c, &b).unwrap(), 0.25);
        assert_eq!(mean_abs_error(&c, &b).unwrap(), 0.25 / 12.0);
    }
}
