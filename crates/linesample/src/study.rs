//! Studies that reproduce the paper's measurements.
//!
//! [`edge_study`] is Jones & Perry's Fig. 4: the value of one pixel against the signed
//! distance from a straight edge to its centre, for several edge angles, by line sampling and
//! by a reference method. The scene is a 3×3 image with the edge built by
//! [`crate::builtin`]'s `edge` generator, moved so that the centre of pixel (1, 1),
//! `(1.5, 1.5)`, lies at distance `d` on the lit side (`d < 0`: in the dark).

use crate::builtin::{generate, BuiltinOptions};
use crate::error::RenderError;
use crate::render::{render, RenderOptions};
use crate::scene::Scene;

/// One measured point of the edge study.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgePoint {
    /// Edge direction in degrees from +x towards +y.
    pub angle_deg: f64,
    /// Signed distance from the edge to the pixel centre, positive on the lit side.
    pub distance: f64,
    /// The value by line sampling.
    pub line: f64,
    /// The value by the reference method.
    pub reference: f64,
}

impl EdgePoint {
    /// `line − reference`.
    pub fn error(&self) -> f64 {
        self.line - self.reference
    }
}

/// The 3×3 single-edge scene with pixel (1, 1)'s centre at signed distance `distance`.
pub fn edge_scene(angle_deg: f64, distance: f64) -> Scene {
    let o = BuiltinOptions {
        width: Some(3),
        height: Some(3),
        angle: angle_deg,
        // The generator puts the edge through the centre shifted by `offset` along the lit
        // normal, which puts the pixel centre at signed distance −offset.
        offset: -distance,
        count: None,
    };
    generate("edge", &o)
        .map_err(|e| e.to_string())
        .and_then(|d| d.validate().map_err(|e| e.to_string()))
        .expect("the edge scene is valid for finite parameters")
}

/// The value of pixel (1, 1) of the edge scene under `options` (red channel; the scene is
/// white on black).
pub fn edge_value(
    angle_deg: f64,
    distance: f64,
    options: &RenderOptions,
) -> Result<f64, RenderError> {
    let img = render(&edge_scene(angle_deg, distance), options, None)?;
    Ok(img.get(1, 1)[0] as f64)
}

/// Evaluates line sampling (`line`) and the reference at every angle and distance.
pub fn edge_study(
    angles: &[f64],
    distances: &[f64],
    line: &RenderOptions,
    reference: &RenderOptions,
) -> Result<Vec<EdgePoint>, RenderError> {
    let mut out = Vec::with_capacity(angles.len() * distances.len());
    for &angle_deg in angles {
        for &distance in distances {
            out.push(EdgePoint {
                angle_deg,
                distance,
                line: edge_value(angle_deg, distance, line)?,
                reference: edge_value(angle_deg, distance, reference)?,
            });
        }
    }
    Ok(out)
}

/// Distances from `-(r + 0.25)` to `r + 0.25` in steps of `step`: through the footprint of a
/// filter of radius `r` and past it on both sides.
pub fn distances_through(r: f64, step: f64) -> Vec<f64> {
    let n = ((2.0 * (r + 0.25)) / step).round() as usize;
    (0..=n).map(|k| -(r + 0.25) + k as f64 * step).collect()
}

/// The largest error of the edge study at one angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleSummary {
    /// Angle in degrees.
    pub angle_deg: f64,
    /// `max |line − reference|`.
    pub max_error: f64,
    /// Where it occurs.
    pub at_distance: f64,
}

/// The largest `|line − reference|` of `points` at each of `angles` (in that order), and the
/// distance where it occurs (the first, in the order of `points`, on ties; 0 with no error).
pub fn summarize(angles: &[f64], points: &[EdgePoint]) -> Vec<AngleSummary> {
    angles
        .iter()
        .map(|&angle_deg| {
            let (mut max_error, mut at_distance) = (0.0, 0.0);
            for p in points.iter().filter(|p| p.angle_deg == angle_deg) {
                if p.error().abs() > max_error {
                    (max_error, at_distance) = (p.error().abs(), p.distance);
                }
            }
            AngleSummary {
                angle_deg,
                max_error,
                at_distance,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::FilterSpec;

    #[test]
    fn edge_scene_puts_the_centre_at_the_requested_distance() {
        // With the box filter (radius 1/2) and an axis-aligned edge, the pixel value is
        // exactly the covered fraction 1/2 + d for |d| ≤ 1/2.
        let opts = RenderOptions {
            filter: FilterSpec::of(crate::FilterKind::Box),
            ..Default::default()
        };
        for d in [-0.4, -0.1, 0.0, 0.2, 0.45] {
            let v = edge_value(0.0, d, &opts).unwrap();
            assert!((v - (0.5 + d)).abs() < 1e-6, "d={d}: {v}");
        }
    }

    #[test]
    fn paper_errors_against_the_exact_gaussian_marginal() {
        // For the radial Gaussian the exact value of any straight edge is T(d), the marginal's
        // summed-area table, whatever the angle. The paper reports max errors 0 at 0°, 0.03 at
        // 22.5° and 0.09 at 45° (READING.md computes 0.030 and 0.088 for R = 1).
        let filter = FilterSpec::default().build().unwrap();
        let opts = RenderOptions::default();
        for (angle, expected, tol) in [
            (0.0, 0.0, 1e-6),
            (22.5, 0.0303, 0.002),
            (45.0, 0.0882, 0.002),
        ] {
            let max = distances_through(1.0, 0.02)
                .into_iter()
                .map(|d| (edge_value(angle, d, &opts).unwrap() - filter.cdf(d)).abs())
                .fold(0.0, f64::max);
            assert!((max - expected).abs() <= tol, "{angle}°: {max}");
        }
    }

    /// The paper's estimator is continuous in the edge's distance except where the edge
    /// leaves the end of one sample while the other still crosses it: at `d = ±R·cos θ` the
    /// vertical sample (half-length R) stops meeting an edge at angle θ > 45°, at `±R·sin θ`
    /// the horizontal one for θ < 45°. There its weight (`cos²θ` or `sin²θ`, §3.3) drops to
    /// 0 while its value is already the full side (0 or 1), so the blend steps by
    /// `|v_full − v_h|·f(w)`, `f` the smoothstep and `w` the leaving sample's share. This is
    /// the 67.5° step of `edge-study` (0.8334 → 0.8297 between the study's 0.01 px points;
    /// 0.0101 in full at d = 0.3827).
    ///
    /// Checked on a 1e-3 px grid at 22 angles: every step above 3e-3 is within one grid step
    /// of a predicted place (a continuous curve moves at most ~1.2e-3 per step: the marginal's
    /// slope is below 1/(σ√2π) ≈ 0.8 per px, the blend's below that), every predicted place
    /// off 45° steps, and across it (±1e-9 px) the step equals the closed form to 1e-6 (f32
    /// output, 6e-8, and the slope over 2e-9 px, far below) and is a real step (above 1e-4;
    /// 4e-4 at 7.9°, where the leaving share sin²θ is small).
    #[test]
    fn line_sampling_steps_only_where_an_edge_leaves_one_sample() {
        let opts = RenderOptions::default();
        let r = 1.0; // the Gaussian's radius: the samples' half-length
        let v = |angle, d| edge_value(angle, d, &opts).unwrap();
        let h = 1e-3;
        let angles = (1..12).map(|k| k as f64 * 7.5 + 0.4).chain([22.5, 67.5]);
        for angle in angles {
            let (sin, cos) = angle.to_radians().sin_cos();
            let (exit, share) = if angle > 45.0 {
                (r * cos, cos * cos) // the vertical sample leaves; its weight is cos²θ
            } else {
                (r * sin, sin * sin)
            };
            let predicted = [-exit, exit];
            let ds: Vec<f64> = (0..=2500).map(|k| -1.25 + k as f64 * h).collect();
            let vals: Vec<f64> = ds.iter().map(|&d| v(angle, d)).collect();
            for (k, w) in vals.windows(2).enumerate() {
                if (w[1] - w[0]).abs() > 3e-3 {
                    let at = ds[k] + h / 2.0;
                    assert!(
                        predicted.iter().any(|p| (p - at).abs() <= h),
                        "{angle}°: a step of {} at d = {at}, predicted only at ±{exit}",
                        w[1] - w[0]
                    );
                }
            }
            if (angle - 45.0).abs() < 1.0 {
                continue;
            }
            for p in predicted {
                let (inside, outside) = if p > 0.0 {
                    (p - 1e-9, p + 1e-9)
                } else {
                    (p + 1e-9, p - 1e-9)
                };
                let v_h = v(angle, outside); // the leaving sample has weight 0: v_h alone
                let full = if p > 0.0 { 1.0 } else { 0.0 };
                let expected = v_h + (full - v_h) * crate::blend::blend_factor(share);
                let got = v(angle, inside);
                assert!(
                    (got - expected).abs() < 1e-6 && (got - v_h).abs() > 1e-4,
                    "{angle}° at d = {p}: {got} inside, {v_h} outside, expected {expected}"
                );
            }
        }
    }

    #[test]
    fn corrected_line_sampling_is_exact_for_every_straight_edge() {
        // Distance placement looks an edge up at T(d), the exact value, and gives its weight
        // to a sample that meets it wherever it matters (see `method::placement`): exact at
        // every angle and distance, by both engines. Tolerance: the image is f32 (rounding
        // ~6e-8) and the table is within 1e-11 of quadrature; 1e-6 leaves room for the
        // edge's own rounding, while the paper's estimator misses by up to 0.09.
        let filter = FilterSpec::default().build().unwrap();
        let angles = (0..24).map(|k| k as f64 * 7.5 + 0.37).chain([45.0, 135.0]);
        for engine in [crate::Engine::Scanline, crate::Engine::Pixel] {
            let opts = RenderOptions {
                method: crate::Method::LineCorrected,
                engine: Some(engine),
                ..Default::default()
            };
            for angle in angles.clone() {
                for d in distances_through(1.0, 0.05) {
                    let v = edge_value(angle, d, &opts).unwrap();
                    let exact = filter.cdf(d);
                    let what = format!("{engine:?} {angle}° d={d}: {v} vs {exact}");
                    assert!((v - exact).abs() < 1e-6, "{what}");
                }
            }
        }
    }

    #[test]
    fn corrected_line_sampling_refuses_a_separable_filter_by_name() {
        let opts = RenderOptions {
            method: crate::Method::LineCorrected,
            filter: FilterSpec::of(crate::FilterKind::Box),
            ..Default::default()
        };
        let err = edge_value(45.0, 0.1, &opts).unwrap_err().to_string();
        assert!(
            err.contains("radially symmetric") && err.contains("box"),
            "{err}"
        );
    }

    #[test]
    fn the_summary_finds_each_angles_largest_error_where_it_is() {
        let at = |angle_deg, distance, line, reference| EdgePoint {
            angle_deg,
            distance,
            line,
            reference,
        };
        let points = [
            at(0.0, -0.5, 0.2, 0.25),
            at(0.0, 0.5, 0.9, 0.75),
            at(45.0, 0.0, 0.5, 0.5),
            at(0.0, 0.7, 0.7, 0.8),
        ];
        let s = summarize(&[45.0, 0.0, 10.0], &points);
        assert_eq!(s.len(), 3);
        assert_eq!((s[0].angle_deg, s[0].max_error), (45.0, 0.0));
        assert_eq!(s[1].at_distance, 0.5);
        assert!((s[1].max_error - 0.15).abs() < 1e-15);
        assert_eq!((s[2].max_error, s[2].at_distance), (0.0, 0.0));
    }
}
