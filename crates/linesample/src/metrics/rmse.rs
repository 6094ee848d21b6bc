//! Mean squared and root-mean-square error.

use super::{check_same_size, diffs, MetricError};
use crate::film::Image;

/// `MSE = (1/3WH)·Σ (a − b)²` over every channel of every pixel, in linear light.
pub fn mse(a: &Image, b: &Image) -> Result<f64, MetricError> {
    check_same_size(a, b)?;
    let n = 3 * a.pixels.len();
    Ok(diffs(a, b).map(|d| d * d).sum::<f64>() / n as f64)
}

/// `RMSE = √MSE`.
pub fn rmse(a: &Image, b: &Image) -> Result<f64, MetricError> {
    mse(a, b).map(f64::sqrt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::tests::grey;

    #[test]
    fn hand_computed() {
        // Differences 0, 0.5, 0, 0.25 in each of three channels: MSE = (0.25 + 0.0625)/4.
        let a = grey(&[&[0.0, 0.5], &[1.0, 0.75]]);
        let b = grey(&[&[0.0, 0.0], &[1.0, 0.5]]);
        assert_eq!(mse(&a, &b).unwrap(), 0.078125);
        assert_eq!(rmse(&a, &b).unwrap(), 0.078125f64.sqrt());
        // One channel only: a third of the squared error.
        let mut c = b.clone();
        c.set(1, 0, [0.5, 0.0, 0.0]);
        assert_eq!(mse(&c, &b).unwrap(), 0.25 / 12.0);
        assert_eq!(mse(&a, &a).unwrap(), 0.0);
    }
}
