//! Piecewise-polynomial 1D profiles `k(x)` for separable filters, with exact antiderivatives.
//!
//! A profile is a list of pieces `[x_i, x_{i+1}]`, each a polynomial `Σ c_j x^j` in the
//! absolute coordinate `x`. Its integral `K(x) = ∫_{-R}^{x} k` and first moment
//! `Kₘ(x) = ∫_{-R}^{x} s·k(s) ds` are evaluated from the closed-form antiderivatives
//! `Σ c_j x^{j+1}/(j+1)` and `Σ c_j x^{j+2}/(j+2)`, with the totals of earlier pieces cached.

/// A piecewise polynomial with compact support `[knots[0], knots[last]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewisePolynomial {
    knots: Vec<f64>,
    pieces: Vec<Vec<f64>>,
    /// `K` at each knot (unnormalized).
    cum: Vec<f64>,
    /// `Kₘ` at each knot (unnormalized).
    cum_moment: Vec<f64>,
    /// `1 / K(R)`, so that the profile integrates to exactly the same 1 everywhere.
    inv_total: f64,
    /// Whether `k ≥ 0` everywhere ([`PiecewisePolynomial::is_non_negative`]).
    non_negative: bool,
}

fn eval_poly(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &cj| acc * x + cj)
}

/// `Σ c_j x^{j+1+shift} / (j+1+shift)`: antiderivative of `x^shift · p(x)`.
fn eval_antiderivative(c: &[f64], x: f64, shift: i32) -> f64 {
    c.iter()
        .enumerate()
        .map(|(j, &cj)| {
            let p = j as i32 + 1 + shift;
            cj * x.powi(p) / p as f64
        })
        .sum()
}

/// The least value of the polynomial `c` (ascending powers) on `[a, b]`: at an end or, for
/// degree ≤ 3, at a root of its derivative inside (the quadratic formula, exact to rounding);
/// a higher degree is sampled at 1024 points as well (this crate builds none).
fn piece_minimum(c: &[f64], a: f64, b: f64) -> f64 {
    let mut candidates = vec![a, b];
    let d: Vec<f64> = c
        .iter()
        .enumerate()
        .skip(1)
        .map(|(j, v)| v * j as f64)
        .collect();
    match d.len() {
        0 | 1 => {}
        2 if d[1] != 0.0 => candidates.push(-d[0] / d[1]),
        2 => {}
        3 if d[2] == 0.0 && d[1] != 0.0 => candidates.push(-d[0] / d[1]),
        3 if d[2] != 0.0 => {
            let disc = d[1] * d[1] - 4.0 * d[2] * d[0];
            if disc >= 0.0 {
                let s = disc.sqrt();
                candidates.push((-d[1] + s) / (2.0 * d[2]));
                candidates.push((-d[1] - s) / (2.0 * d[2]));
            }
        }
        3 => {}
        _ => candidates.extend((1..1024).map(|i| a + (b - a) * f64::from(i) / 1024.0)),
    }
    candidates
        .into_iter()
        .filter(|x| (a..=b).contains(x))
        .map(|x| eval_poly(c, x))
        .fold(f64::INFINITY, f64::min)
}

impl PiecewisePolynomial {
    /// Builds a profile from knots and per-piece coefficients (ascending powers of `x`).
    /// It is normalized to integrate to 1.
    ///
    /// # Panics
    /// If the knots are not strictly increasing or the counts disagree: profiles are built
    /// from constants in this crate, never from user input.
    pub fn new(knots: Vec<f64>, pieces: Vec<Vec<f64>>) -> Self {
        assert_eq!(
            knots.len(),
            pieces.len() + 1,
            "one piece between each knot pair"
        );
        assert!(knots.windows(2).all(|w| w[0] < w[1]), "knots must increase");
        let mut p = PiecewisePolynomial {
            knots,
            pieces,
            cum: vec![],
            cum_moment: vec![],
            inv_total: 1.0,
            non_negative: true,
        };
        let (mut acc, mut acc_m) = (0.0, 0.0);
        p.cum.push(0.0);
        p.cum_moment.push(0.0);
        for (i, c) in p.pieces.iter().enumerate() {
            let (a, b) = (p.knots[i], p.knots[i + 1]);
            acc += eval_antiderivative(c, b, 0) - eval_antiderivative(c, a, 0);
            acc_m += eval_antiderivative(c, b, 1) - eval_antiderivative(c, a, 1);
            p.cum.push(acc);
            p.cum_moment.push(acc_m);
        }
        p.inv_total = 1.0 / acc;
        p.non_negative = acc > 0.0
            && p.pieces
                .iter()
                .enumerate()
                .all(|(i, c)| piece_minimum(c, p.knots[i], p.knots[i + 1]) >= 0.0);
        p
    }

    /// Whether the profile is `≥ 0` everywhere (box, tent; not Mitchell's negative lobes).
    /// A filtered value is then a weighted mean with non-negative weights, which is what
    /// lets an estimator clamp a colour to the range of the colours it averages.
    pub fn is_non_negative(&self) -> bool {
        self.non_negative
    }

    /// The box `k(x) = 1` on `[-1/2, 1/2]`.
    pub fn unit_box() -> Self {
        Self::new(vec![-0.5, 0.5], vec![vec![1.0]])
    }

    /// The tent `k(x) = 1 − |x|` on `[-1, 1]`.
    pub fn unit_tent() -> Self {
        Self::new(vec![-1.0, 0.0, 1.0], vec![vec![1.0, 1.0], vec![1.0, -1.0]])
    }

    /// The Mitchell–Netravali cubic (Mitchell & Netravali 1988, eq. 8) on `[-2, 2]`:
    /// `6k(x) = (12−9B−6C)|x|³ + (−18+12B+6C)|x|² + (6−2B)` for `|x| < 1`,
    /// `6k(x) = (−B−6C)|x|³ + (6B+30C)|x|² + (−12B−48C)|x| + (8B+24C)` for `1 ≤ |x| < 2`.
    pub fn mitchell(b: f64, c: f64) -> Self {
        let inner = [
            6.0 - 2.0 * b,
            0.0,
            -18.0 + 12.0 * b + 6.0 * c,
            12.0 - 9.0 * b - 6.0 * c,
        ];
        let outer = [
            8.0 * b + 24.0 * c,
            -12.0 * b - 48.0 * c,
            6.0 * b + 30.0 * c,
            -b - 6.0 * c,
        ];
        let sixth = |p: &[f64; 4], neg: bool| -> Vec<f64> {
            // On x < 0, |x| = −x flips the sign of odd powers.
            p.iter()
                .enumerate()
                .map(|(j, v)| if neg && j % 2 == 1 { -v / 6.0 } else { v / 6.0 })
                .collect()
        };
        Self::new(
            vec![-2.0, -1.0, 0.0, 1.0, 2.0],
            vec![
                sixth(&outer, true),
                sixth(&inner, true),
                sixth(&inner, false),
                sixth(&outer, false),
            ],
        )
    }

    /// The profile stretched by `s`: `k_s(x) = k(x/s)/s`, still integrating to 1.
    pub fn scaled(&self, s: f64) -> Self {
        let knots = self.knots.iter().map(|k| k * s).collect();
        let pieces = self
            .pieces
            .iter()
            .map(|c| {
                c.iter()
                    .enumerate()
                    .map(|(j, cj)| cj / s.powi(j as i32 + 1))
                    .collect()
            })
            .collect();
        Self::new(knots, pieces)
    }

    /// Half-width of the support (profiles here are symmetric).
    pub fn radius(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// The knots `x_0 < x_1 < … < x_n`: the profile is one polynomial on each
    /// `[x_i, x_{i+1}]` (exact integrators split their domains there).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The highest polynomial degree over the pieces (trailing zero coefficients count).
    pub fn degree(&self) -> usize {
        self.pieces
            .iter()
            .map(|c| c.len().saturating_sub(1))
            .max()
            .unwrap_or(0)
    }

    fn piece_index(&self, x: f64) -> usize {
        let n = self.pieces.len();
        self.knots[1..n].partition_point(|&k| k <= x)
    }

    /// `k(x)`, zero outside the support.
    pub fn value(&self, x: f64) -> f64 {
        if x < self.knots[0] || x > self.radius() {
            return 0.0;
        }
        eval_poly(&self.pieces[self.piece_index(x)], x) * self.inv_total
    }

    /// `K(x) = ∫_{-R}^{x} k`: exactly 0 at and below `-R`, exactly 1 at and above `R`.
    pub fn cdf(&self, x: f64) -> f64 {
        if x <= self.knots[0] {
            return 0.0;
        }
        if x >= self.radius() {
            return 1.0;
        }
        let i = self.piece_index(x);
        let c = &self.pieces[i];
        let part = eval_antiderivative(c, x, 0) - eval_antiderivative(c, self.knots[i], 0);
        // No clamp: Mitchell's negative lobes take K below 0 and above 1.
        (self.cum[i] + part) * self.inv_total
    }

    /// `Kₘ(x) = ∫_{-R}^{x} s·k(s) ds`.
    pub fn moment(&self, x: f64) -> f64 {
        let x = x.clamp(self.knots[0], self.radius());
        let i = self.piece_index(x);
        let c = &self.pieces[i];
        let part = eval_antiderivative(c, x, 1) - eval_antiderivative(c, self.knots[i], 1);
        (self.cum_moment[i] + part) * self.inv_total
    }
}
