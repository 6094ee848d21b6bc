//! Adaptive Gauss–Kronrod quadrature (G7–K15), used to build filter tables and, in tests, as
//! the independent numerical integrator that closed forms are checked against.
//!
//! The nodes and weights are the standard 15-point Kronrod extension of the 7-point Gauss
//! rule (Piessens et al., *QUADPACK*, 1983, routine `qk15`). The difference between the two
//! estimates bounds the local error; intervals are bisected until it falls below the
//! requested tolerance (scaled by the interval's share of the whole).

/// Kronrod abscissae on [-1, 1] (non-negative half; symmetric).
const XK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights matching [`XK`].
const WK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_728,
];
/// Gauss weights of the 7-point rule, at the odd-indexed Kronrod nodes 1, 3, 5 and node 7.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One G7–K15 panel on [a, b]: returns (Kronrod estimate, |Kronrod − Gauss|).
pub fn gk15<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64) -> (f64, f64) {
    let (k, diff) = gk15_of(&mut |x| f(x), a, b);
    (k, diff.abs())
}

/// [`gk15`] of a vector-valued `f` (colours): returns (Kronrod estimate, Kronrod − Gauss),
/// the same nodes and weights, each component as the scalar rule would compute it.
pub fn gk15_of<T, F>(f: &mut F, a: f64, b: f64) -> (T, T)
where
    T: Copy
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<f64, Output = T>,
    F: FnMut(f64) -> T,
{
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = fc * WK[7];
    let mut g = fc * WG[3];
    for i in 0..7 {
        let dx = h * XK[i];
        let s = f(c - dx) + f(c + dx);
        k = k + s * WK[i];
        if i % 2 == 1 {
            g = g + s * WG[i / 2];
        }
    }
    (k * h, (k - g) * h)
}

/// Integrates `f` over [a, b] to an absolute tolerance `tol` by adaptive bisection.
///
/// The recursion depth is capped at 50 levels, far below where `f64` intervals stop
/// splitting; an integrand with a singularity the rule cannot resolve returns its best
/// estimate rather than looping.
pub fn integrate<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64, tol: f64) -> f64 {
    fn rec<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
        let (k, err) = gk15(f, a, b);
        if err <= tol || depth >= 50 || (b - a).abs() < 1e-15 {
            return k;
        }
        let m = 0.5 * (a + b);
        rec(f, a, m, 0.5 * tol, depth + 1) + rec(f, m, b, 0.5 * tol, depth + 1)
    }
    if a == b {
        return 0.0;
    }
    rec(f, a, b, tol, 0)
}

/// Integrates `f(x, y)` over the rectangle [x0, x1] × [y0, y1] as an iterated integral.
pub fn integrate_2d<F: Fn(f64, f64) -> f64>(
    f: &F,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    tol: f64,
) -> f64 {
    let width = (x1 - x0).abs().max(1e-300);
    integrate(
        &|y| integrate(&|x| f(x, y), x0, x1, tol / width),
        y0,
        y1,
        tol,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_are_exact() {
        // K15 integrates polynomials up to degree 22 exactly; x^9 − 3x^4 on [−1, 2].
        let v = integrate(&|x: f64| x.powi(9) - 3.0 * x.powi(4), -1.0, 2.0, 1e-14);
        let exact = (2f64.powi(10) - 1.0) / 10.0 - 3.0 * (2f64.powi(5) + 1.0) / 5.0;
        assert!((v - exact).abs() < 1e-12, "{v} vs {exact}");
    }

    #[test]
    fn smooth_transcendental() {
        let v = integrate(&|x: f64| (-x * x).exp(), -6.0, 6.0, 1e-13);
        assert!((v - std::f64::consts::PI.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn sqrt_endpoint_singularity_converges_adaptively() {
        // ∫_0^1 sqrt(1 − x²) dx = π/4: the derivative blows up at 1, bisection must cope.
        let v = integrate(&|x: f64| (1.0 - x * x).max(0.0).sqrt(), 0.0, 1.0, 1e-12);
        assert!((v - std::f64::consts::FRAC_PI_4).abs() < 1e-10);
    }

    #[test]
    fn two_dimensional_product() {
        let v = integrate_2d(&|x, y| x * y * y, (0.0, 2.0), (0.0, 3.0), 1e-12);
        assert!((v - 2.0 * 9.0).abs() < 1e-10);
    }
}
