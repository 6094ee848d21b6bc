//! LDR-FLIP (Andersson, Nilsson, Akenine-Möller, Oskarsson, Åström & Fairchild, "FLIP: A
//! Difference Evaluator for Alternating Images", HPG 2020), implemented here from the paper
//! and the description of NVIDIA's reference code (github.com/NVlabs/flip).
//!
//! Per pixel, with `ppd` pixels per degree of visual angle (default ≈ 67: a 0.7 m wide
//! 3840-pixel monitor seen from 0.7 m):
//!
//! 1. **Colour pipeline.** sRGB → linear RGB → XYZ → YyCxCz (the linearized CIELab:
//!    `Yy = 116·Y/Yn − 16`, `Cx = 500·(X/Xn − Y/Yn)`, `Cz = 200·(Y/Yn − Z/Zn)`, white
//!    `(Xn, Yn, Zn)` = XYZ of linear RGB (1, 1, 1)). Each channel is convolved with the
//!    spatial contrast-sensitivity filter of Table 1 (achromatic `a₁ = 1, b₁ = 0.0047`;
//!    red–green `a₁ = 1, b₁ = 0.0053`; blue–yellow `a₁ = 34.1, b₁ = 0.04, a₂ = 13.5,
//!    b₂ = 0.025`):
//!    `s(x) = Σᵢ aᵢ·√(π/bᵢ)·exp(−π²‖x‖²/bᵢ)`, `x` in degrees (pixel offset / ppd), sampled on
//!    a `(2r + 1)²` grid with `r = ⌈3·√(b_max/(2π²))·ppd⌉` and normalized to sum 1 per
//!    channel. The filtered image goes back to linear RGB, is clamped to [0, 1], converted to
//!    CIELab, Hunt-adjusted (`a ← 0.01·L·a`, `b ← 0.01·L·b`) and compared with HyAB,
//!    `ΔE = |ΔL| + √(Δa² + Δb²)`. Then `ΔE_c = ΔE^qc` (`qc = 0.7`) is remapped piecewise
//!    linearly so that `pc·c_max` (`pc = 0.4`) maps to `pt = 0.95` and `c_max` to 1, where
//!    `c_max = HyAB(Hunt(Lab(green)), Hunt(Lab(blue)))^qc`.
//! 2. **Feature pipeline.** On the unfiltered normalized luminance `Y/Yn`, edges (first
//!    derivative of a Gaussian) and points (second derivative) with
//!    `σ = ½·0.082·ppd` pixels, kernel radius `⌈3σ⌉`, each kernel's positive and negative
//!    weights normalized to sum to +1 and −1. `ΔE_f = max(| ‖e_r‖ − ‖e_t‖ |,
//!    | ‖p_r‖ − ‖p_t‖ |)`, then `ΔE_f ← (ΔE_f/√2)^qf` (`qf = 0.5`).
//! 3. **FLIP** `= ΔE_c^(1 − ΔE_f)`, in [0, 1]; the image value is the mean.
//!
//! **Faithfulness.** Every step and constant above is the published LDR-FLIP. Differences
//! from NVIDIA's code that we know of: we compute in `f64` (theirs is `f32`), and the 2D
//! filters are applied as exact sums of separable passes (mathematically identical to the
//! 2D kernels). Borders are clamped to the edge, as the reference does. Our inputs are
//! linear-light renderings: they are clamped to [0, 1] and enter at step 1's linear RGB
//! directly, which is what the reference does after decoding an sRGB image. The test values
//! in this file's tests were produced by NVIDIA's C++ implementation (through the `nv-flip`
//! crate) on the same 8-bit inputs; see `docs/metrics.md`.

use super::{check_same_size, MetricError};
use crate::film::Image;
use std::f64::consts::PI;

/// Pixels per degree of the reference setup: 0.7 m from a 0.7 m wide 3840-pixel monitor,
/// `0.7 · (3840 / 0.7) · π/180 ≈ 67.02`.
pub const DEFAULT_PIXELS_PER_DEGREE: f64 = 0.7 * (3840.0 / 0.7) * PI / 180.0;

/// Colour exponent `qc`.
pub const QC: f64 = 0.7;
/// Feature exponent `qf`.
pub const QF: f64 = 0.5;
/// Colour-remap knee `pc`.
pub const PC: f64 = 0.4;
/// Colour-remap knee value `pt`.
pub const PT: f64 = 0.95;
/// Feature-detector width in degrees, `w`.
const FEATURE_WIDTH: f64 = 0.082;

/// Linear sRGB (D65) to XYZ; the reference code's exact rational entries.
const RGB_TO_XYZ: [[f64; 3]; 3] = [
    [
        10135552.0 / 24577794.0,
        8788810.0 / 24577794.0,
        4435075.0 / 24577794.0,
    ],
    [
        2613072.0 / 12288897.0,
        8788810.0 / 12288897.0,
        887015.0 / 12288897.0,
    ],
    [
        1425312.0 / 73733382.0,
        8788810.0 / 73733382.0,
        70074185.0 / 73733382.0,
    ],
];

type Color = [f64; 3];

fn mul(m: &[[f64; 3]; 3], v: Color) -> Color {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// The inverse of a 3×3 matrix by cofactors.
fn inverse(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |r: usize, k: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (k1, k2) = ((k + 1) % 3, (k + 2) % 3);
        m[r1][k1] * m[r2][k2] - m[r1][k2] * m[r2][k1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (k, v) in row.iter_mut().enumerate() {
            *v = c(k, r) / det;
        }
    }
    inv
}

/// The colour conversions of the pipeline, with the white point precomputed.
struct Spaces {
    xyz_to_rgb: [[f64; 3]; 3],
    white: Color,
}

impl Spaces {
    fn new() -> Self {
        Spaces {
            xyz_to_rgb: inverse(&RGB_TO_XYZ),
            white: mul(&RGB_TO_XYZ, [1.0; 3]),
        }
    }

    fn rgb_to_ycxcz(&self, rgb: Color) -> Color {
        let xyz = mul(&RGB_TO_XYZ, rgb);
        let [x, y, z] = [0, 1, 2].map(|k| xyz[k] / self.white[k]);
        [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
    }

    fn ycxcz_to_rgb(&self, c: Color) -> Color {
        let y = (c[0] + 16.0) / 116.0;
        let x = c[1] / 500.0 + y;
        let z = y - c[2] / 200.0;
        mul(
            &self.xyz_to_rgb,
            [x * self.white[0], y * self.white[1], z * self.white[2]],
        )
    }

    /// CIELab of a linear RGB colour, then the Hunt adjustment.
    fn hunt_lab(&self, rgb: Color) -> Color {
        let xyz = mul(&RGB_TO_XYZ, rgb);
        let delta: f64 = 6.0 / 29.0;
        let f = |t: f64| {
            if t > delta.powi(3) {
                t.cbrt()
            } else {
                t / (3.0 * delta * delta) + 4.0 / 29.0
            }
        };
        let [fx, fy, fz] = [0, 1, 2].map(|k| f(xyz[k] / self.white[k]));
        let l = 116.0 * fy - 16.0;
        let (a, b) = (500.0 * (fx - fy), 200.0 * (fy - fz));
        [l, 0.01 * l * a, 0.01 * l * b]
    }
}

/// HyAB distance (Abasi, Tehran & Fairchild 2020): `|ΔL| + ‖Δ(a, b)‖`.
fn hyab(p: Color, q: Color) -> f64 {
    (p[0] - q[0]).abs() + ((p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

/// A planar single-channel image with clamp-to-edge reads.
#[derive(Clone)]
struct Plane {
    w: usize,
    h: usize,
    v: Vec<f64>,
}

impl Plane {
    /// Convolves with the separable kernel `kx(x)·ky(y)` (each indexed `−r..=r`), reading
    /// outside the image from the nearest edge pixel.
    fn convolve(&self, kx: &[f64], ky: &[f64]) -> Plane {
        let (w, h) = (self.w as i64, self.h as i64);
        let (rx, ry) = ((kx.len() / 2) as i64, (ky.len() / 2) as i64);
        let mut tmp = vec![0.0; self.v.len()];
        for y in 0..h {
            for x in 0..w {
                let mut s = 0.0;
                for (t, k) in kx.iter().enumerate() {
                    let xx = (x + t as i64 - rx).clamp(0, w - 1);
                    s += k * self.v[(y * w + xx) as usize];
                }
                tmp[(y * w + x) as usize] = s;
            }
        }
        let mut out = vec![0.0; self.v.len()];
        for y in 0..h {
            for x in 0..w {
                let mut s = 0.0;
                for (t, k) in ky.iter().enumerate() {
                    let yy = (y + t as i64 - ry).clamp(0, h - 1);
                    s += k * tmp[(yy * w + x) as usize];
                }
                out[(y * w + x) as usize] = s;
            }
        }
        Plane {
            w: self.w,
            h: self.h,
            v: out,
        }
    }
}

/// One Gaussian term `a·√(π/b)·exp(−π²‖x‖²/b)` of a contrast-sensitivity filter: its weight
/// `a·√(π/b)` and its 1D factor `exp(−π²x²/b)` on `−r..=r` pixels.
fn csf_term(a: f64, b: f64, r: i64, ppd: f64) -> (f64, Vec<f64>) {
    let k = (-r..=r)
        .map(|x| {
            let d = x as f64 / ppd;
            (-PI * PI * d * d / b).exp()
        })
        .collect();
    (a * (PI / b).sqrt(), k)
}

/// Filters a plane with the sum of Gaussian terms `(a, b)`, normalized so that the 2D kernel
/// sums to 1: the exact 2D kernel `Σᵢ aᵢ√(π/bᵢ)·kᵢ(x)kᵢ(y) / S` applied term by term.
fn csf_filter(p: &Plane, terms: &[(f64, f64)], r: i64, ppd: f64) -> Plane {
    let terms: Vec<(f64, Vec<f64>)> = terms
        .iter()
        .filter(|t| t.0 != 0.0)
        .map(|&(a, b)| csf_term(a, b, r, ppd))
        .collect();
    let total: f64 = terms
        .iter()
        .map(|(wgt, k)| wgt * k.iter().sum::<f64>().powi(2))
        .sum();
    let mut out = vec![0.0; p.v.len()];
    for (wgt, k) in &terms {
        let f = p.convolve(k, k);
        for (o, v) in out.iter_mut().zip(&f.v) {
            *o += wgt / total * v;
        }
    }
    Plane {
        w: p.w,
        h: p.h,
        v: out,
    }
}

/// The 1D factors of the edge (first-derivative) or point (second-derivative) detector in
/// x: the derivative kernel with its positive and negative parts normalized to ±1, and the
/// Gaussian normalized to 1 (their outer product is the reference's 2D kernel exactly).
fn feature_kernels(ppd: f64, point: bool) -> (Vec<f64>, Vec<f64>) {
    let sd = 0.5 * FEATURE_WIDTH * ppd;
    let r = (3.0 * sd).ceil() as i64;
    let g: Vec<f64> = (-r..=r)
        .map(|x| (-(x * x) as f64 / (2.0 * sd * sd)).exp())
        .collect();
    let mut d: Vec<f64> = (-r..=r)
        .zip(&g)
        .map(|(x, g)| {
            let x = x as f64;
            if point {
                (x * x / (sd * sd) - 1.0) * g
            } else {
                -x * g
            }
        })
        .collect();
    let pos: f64 = d.iter().filter(|v| **v > 0.0).sum();
    let neg: f64 = -d.iter().filter(|v| **v < 0.0).sum::<f64>();
    for v in &mut d {
        if *v > 0.0 {
            *v /= pos;
        } else if *v < 0.0 {
            *v /= neg;
        }
    }
    let gs: f64 = g.iter().sum();
    (d, g.iter().map(|v| v / gs).collect())
}

/// Per-pixel ‖(∂ₓ, ∂ᵧ)‖ of a feature detector on luminance.
fn feature_magnitude(y: &Plane, d: &[f64], g: &[f64]) -> Vec<f64> {
    let fx = y.convolve(d, g);
    let fy = y.convolve(g, d);
    fx.v.iter().zip(&fy.v).map(|(a, b)| a.hypot(*b)).collect()
}

/// Everything FLIP needs from one image.
struct Prepared {
    /// Hunt-adjusted CIELab of the CSF-filtered image.
    lab: Vec<Color>,
    /// Edge magnitudes.
    edges: Vec<f64>,
    /// Point magnitudes.
    points: Vec<f64>,
}

fn prepare(img: &Image, ppd: f64, sp: &Spaces) -> Prepared {
    let (w, h) = (img.width as usize, img.height as usize);
    let ycc: Vec<Color> = img
        .pixels
        .iter()
        .map(|p| sp.rgb_to_ycxcz(p.map(|c| (c as f64).clamp(0.0, 1.0))))
        .collect();
    let plane = |k: usize| Plane {
        w,
        h,
        v: ycc.iter().map(|c| c[k]).collect(),
    };
    // Table 1 of the paper; the radius is set by the widest term (b = 0.04).
    let r = (3.0 * (0.04f64 / (2.0 * PI * PI)).sqrt() * ppd).ceil() as i64;
    let fa = csf_filter(&plane(0), &[(1.0, 0.0047)], r, ppd);
    let frg = csf_filter(&plane(1), &[(1.0, 0.0053)], r, ppd);
    let fby = csf_filter(&plane(2), &[(34.1, 0.04), (13.5, 0.025)], r, ppd);
    let lab = (0..w * h)
        .map(|i| {
            let rgb = sp.ycxcz_to_rgb([fa.v[i], frg.v[i], fby.v[i]]);
            sp.hunt_lab(rgb.map(|c| c.clamp(0.0, 1.0)))
        })
        .collect();
    let lum = Plane {
        w,
        h,
        v: ycc.iter().map(|c| (c[0] + 16.0) / 116.0).collect(),
    };
    let (de, ge) = feature_kernels(ppd, false);
    let (dp, gp) = feature_kernels(ppd, true);
    Prepared {
        lab,
        edges: feature_magnitude(&lum, &de, &ge),
        points: feature_magnitude(&lum, &dp, &gp),
    }
}

/// The per-pixel LDR-FLIP error map of `test` against `reference`, row-major, in [0, 1].
/// `ppd` is the number of pixels per degree of visual angle.
pub fn flip_map(test: &Image, reference: &Image, ppd: f64) -> Result<Vec<f64>, MetricError> {
    check_same_size(test, reference)?;
    let sp = Spaces::new();
    let r = prepare(reference, ppd, &sp);
    let t = prepare(test, ppd, &sp);
    let cmax = hyab(sp.hunt_lab([0.0, 1.0, 0.0]), sp.hunt_lab([0.0, 0.0, 1.0])).powf(QC);
    let knee = PC * cmax;
    let map = (0..r.lab.len())
        .map(|i| {
            let c = hyab(r.lab[i], t.lab[i]).powf(QC);
            let c = if c < knee {
                c * PT / knee
            } else {
                PT + (c - knee) / (cmax - knee) * (1.0 - PT)
            };
            let f = (r.edges[i] - t.edges[i])
                .abs()
                .max((r.points[i] - t.points[i]).abs());
            let f = (f / std::f64::consts::SQRT_2).powf(QF);
            c.powf(1.0 - f)
        })
        .collect();
    Ok(map)
}

/// The mean LDR-FLIP of `test` against `reference` (0 for identical images).
pub fn flip(test: &Image, reference: &Image, ppd: f64) -> Result<f64, MetricError> {
    let map = flip_map(test, reference, ppd)?;
    Ok(map.iter().sum::<f64>() / map.len() as f64)
}

#[cfg(test)]
mod tests;
