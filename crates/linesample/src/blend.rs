//! Combining the horizontal and vertical line samples (Jones & Perry §3.1, footnote 4).

/// Cubic blend of the two samples' values by their edge weights:
/// `x = w_v / (w_h + w_v)` (`1/2` when neither sample crosses a visible edge) and
/// `v = v_h + (v_v − v_h)·(3x² − 2x³)`.
///
/// The smoothstep makes the blend continuous in the weights (picking the larger weight is
/// discontinuous and flickers) while letting the better-oriented sample dominate.
#[inline]
pub fn cubic_blend<T>(v_h: T, v_v: T, w_h: f64, w_v: f64) -> T
where
    T: Copy
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<f64, Output = T>,
{
    let total = w_h + w_v;
    let x = if total > 0.0 { w_v / total } else { 0.5 };
    v_h + (v_v - v_h) * blend_factor(x)
}

/// `3x² − 2x³`, the blend's smoothstep.
#[inline]
pub fn blend_factor(x: f64) -> f64 {
    x * x * (3.0 - 2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_and_symmetry() {
        assert_eq!(cubic_blend(1.0, 3.0, 1.0, 0.0), 1.0);
        assert_eq!(cubic_blend(1.0, 3.0, 0.0, 1.0), 3.0);
        assert_eq!(cubic_blend(1.0, 3.0, 0.0, 0.0), 2.0);
        assert_eq!(cubic_blend(1.0, 3.0, 0.7, 0.7), 2.0);
        for i in 0..=10 {
            let x = i as f64 / 10.0;
            assert!((blend_factor(x) + blend_factor(1.0 - x) - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn equal_values_blend_to_themselves_exactly() {
        for (wh, wv) in [(0.3, 0.9), (0.0, 0.0), (1.0, 0.0), (0.25, 0.75)] {
            assert_eq!(cubic_blend(0.7, 0.7, wh, wv), 0.7);
        }
    }
}
