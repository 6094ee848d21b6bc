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

/// The blend of `N ≥ 2` line samples by their edge weights (ours, generalizing the paper's
/// cubic to the `N` directions of [`crate::method::line::directions`]):
///
/// ```text
/// W = Σₖ wₖ,  xₖ = wₖ / W  (1/N each when W = 0),  gₖ = 3xₖ² − 2xₖ³,  G = Σₖ gₖ,
/// v = v₀ + Σₖ₌₁ (vₖ − v₀)·gₖ / G       (= Σₖ gₖ·vₖ / G).
/// ```
///
/// **At N = 2** `x₀ = 1 − x₁`, and `g(1 − x) + g(x) = 1` (the smoothstep's symmetry), so
/// `G = 1` and `v = v₀ + (v₁ − v₀)·g(x₁)`: the paper's cubic. It is evaluated as
/// [`cubic_blend`] there, so that `G`'s rounding does not change the paper's image by an ulp.
///
/// **Continuity in the weights** (where `W > 0`, as for the paper's blend, whose `W = 0` is
/// the same convention: the mean): each `xₖ` is continuous, `g` is a polynomial, and
/// `G ≥ g(maxₖ xₖ) ≥ g(1/N) > 0` because `g ≥ 0` and is increasing on `[0, 1]` and the
/// largest of `N` fractions summing to 1 is at least `1/N`; a quotient of continuous functions
/// with the denominator bounded away from 0 is continuous. The tests sweep it.
///
/// As the paper's: equal values blend to themselves exactly (every `vₖ − v₀` is 0), equal
/// weights give the mean, and a sample holding all the weight gets all of the value.
///
/// # Panics
///
/// If `values` and `weights` differ in length or hold fewer than 2 samples.
#[inline]
pub fn blend_many<T>(values: &[T], weights: &[f64]) -> T
where
    T: Copy
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<f64, Output = T>,
{
    assert!(values.len() == weights.len() && values.len() >= 2);
    if values.len() == 2 {
        return cubic_blend(values[0], values[1], weights[0], weights[1]);
    }
    blend_normalised(values, weights)
}

/// [`blend_many`]'s formula as written, for any `N` (at `N = 2` it differs from the paper's
/// cubic by `G`'s rounding only).
#[inline]
fn blend_normalised<T>(values: &[T], weights: &[f64]) -> T
where
    T: Copy
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<f64, Output = T>,
{
    let total: f64 = weights.iter().sum();
    let n = weights.len() as f64;
    let x = |w: f64| if total > 0.0 { w / total } else { 1.0 / n };
    let g_sum: f64 = weights.iter().map(|&w| blend_factor(x(w))).sum();
    let v0 = values[0];
    let mut v = v0;
    for (&vk, &wk) in values.iter().zip(weights).skip(1) {
        v = v + (vk - v0) * (blend_factor(x(wk)) / g_sum);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_samples_blend_as_the_papers_cubic() {
        // Bit for bit through `blend_many`; the general formula to rounding (1e-15: `G` is
        // 1 up to a few ulps).
        for i in 0..=40 {
            for j in 0..=40 {
                let (wh, wv) = (i as f64 / 17.0, j as f64 / 23.0);
                let paper = cubic_blend(0.2, 0.9, wh, wv);
                assert_eq!(
                    blend_many(&[0.2, 0.9], &[wh, wv]).to_bits(),
                    paper.to_bits()
                );
                assert!((blend_normalised(&[0.2, 0.9], &[wh, wv]) - paper).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn many_samples_blend_is_continuous_in_the_weights() {
        // A sweep of four weights, each nudged by h: the value moves by O(h), never by a
        // jump. Bound: |∂xₖ/∂wⱼ| ≤ 1/W and g′ ≤ 1.5, so |∂gₖ| ≤ 1.5/W and |∂G| ≤ 6/W;
        // |∂(gₖ/G)| ≤ (1.5 + 6)/(W·G) with G ≥ g(1/4) = 0.156 and W ≥ 1/4 here, so
        // |∂v/∂wⱼ| ≤ 3·0.9·7.5/(0.25·0.156) ≈ 520 for these values (|vₖ − v₀| ≤ 0.9).
        let values = [0.1, 0.8, 0.35, 1.0];
        let h = 1e-6;
        let steps = [0.0, 0.05, 0.25, 0.5, 0.75, 1.0];
        for &a in &steps {
            for &b in &steps {
                for &c in &steps {
                    for &d in &steps {
                        let w = [a, b, c, d];
                        if w.iter().sum::<f64>() < 0.25 {
                            continue;
                        }
                        let v = blend_many(&values, &w);
                        for k in 0..4 {
                            let mut nudged = w;
                            nudged[k] += h;
                            let dv = (blend_many(&values, &nudged) - v).abs();
                            assert!(dv < 600.0 * h, "{w:?} + h at {k}: {dv}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn many_samples_keep_the_papers_limits() {
        let values = [0.1, 0.8, 0.35, 1.0];
        assert_eq!(blend_many(&values, &[0.0, 0.0, 2.0, 0.0]), 0.35);
        let mean = values.iter().sum::<f64>() / 4.0;
        for w in [[0.0; 4], [0.3; 4]] {
            assert!((blend_many(&values, &w) - mean).abs() < 1e-15);
        }
        assert_eq!(blend_many(&[0.6; 5], &[0.1, 0.7, 0.0, 0.2, 0.9]), 0.6);
    }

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
