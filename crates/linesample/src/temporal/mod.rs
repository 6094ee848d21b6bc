//! Temporal metrics: how much a rendered sequence flickers against its reference sequence.
//!
//! Both sequences are reduced to linear luminance per pixel,
//! `Y = 0.2126 R + 0.7152 G + 0.0722 B` (Rec. 709 / sRGB primaries, linear light), so a
//! metric is one number per pixel per frame; for the white-on-black test scenes `Y` is the
//! pixel value itself. With `m_t` the method's frame `t`, `r_t` the reference's, `P` pixels
//! and `T` frames:
//!
//! ```text
//! flicker  F = sqrt( Σ_{t=0}^{T−2} Σ_p ((m_{t+1} − m_t) − (r_{t+1} − r_t))²  /  (P·(T−1)) )
//! temporal std of the error, per pixel:
//!          e_t = m_t − r_t,   ē = (1/T) Σ_t e_t,   σ_p = sqrt( (1/T) Σ_t (e_t − ē)² )
//! ```
//!
//! `F` measures changes from frame to frame that the reference does not have (twinkling),
//! independent of a constant bias; `σ_p` shows *where* the error moves over time (a method
//! with a fixed, time-independent error has `σ_p = 0`). `σ_p` uses the population
//! normalization `1/T` (the sequence is the whole population of frames, not a sample).
//!
//! [`heat_rgb8`] maps `σ_p` to a colour ramp for the heat-map images. [`mod@reference`] holds
//! reference renderers available before an exact analytic method.

pub mod reference;
pub mod study;

use crate::film::Image;
use crate::metrics::Colormap;

/// A metric that cannot be computed from the given sequences.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct TemporalError(pub String);

/// Linear luminance of every pixel (see the module docs).
pub fn luminance(image: &Image) -> Vec<f64> {
    image
        .pixels
        .iter()
        .map(|&p| crate::metrics::ssim::luminance(p))
        .collect()
}

/// Checks that two sequences have the same frame count (at least `min_frames`) and frames
/// of one size.
fn check(m: &[Vec<f64>], r: &[Vec<f64>], min_frames: usize) -> Result<usize, TemporalError> {
    if m.len() != r.len() {
        return Err(TemporalError(format!(
            "the sequence has {} frames but its reference {}",
            m.len(),
            r.len()
        )));
    }
    if m.len() < min_frames {
        return Err(TemporalError(format!(
            "needs at least {min_frames} frames, got {}",
            m.len()
        )));
    }
    let p = m.first().map_or(0, Vec::len);
    if p == 0 {
        return Err(TemporalError("frames have no pixels".into()));
    }
    for (t, (a, b)) in m.iter().zip(r).enumerate() {
        if a.len() != p || b.len() != p {
            return Err(TemporalError(format!(
                "frame {t} has {} pixels (reference {}), frame 0 has {p}",
                a.len(),
                b.len()
            )));
        }
    }
    Ok(p)
}

/// The flicker error `F` (module docs): at least two frames.
pub fn flicker(m: &[Vec<f64>], r: &[Vec<f64>]) -> Result<f64, TemporalError> {
    let p = check(m, r, 2)?;
    let mut sum = 0.0;
    for t in 0..m.len() - 1 {
        for k in 0..p {
            let d = (m[t + 1][k] - m[t][k]) - (r[t + 1][k] - r[t][k]);
            sum += d * d;
        }
    }
    Ok((sum / (p * (m.len() - 1)) as f64).sqrt())
}

/// Per-pixel temporal standard deviation of the error `m − r` (module docs).
pub fn error_temporal_std(m: &[Vec<f64>], r: &[Vec<f64>]) -> Result<Vec<f64>, TemporalError> {
    let p = check(m, r, 1)?;
    let n = m.len() as f64;
    Ok((0..p)
        .map(|k| {
            let mean = m.iter().zip(r).map(|(a, b)| a[k] - b[k]).sum::<f64>() / n;
            let var = m
                .iter()
                .zip(r)
                .map(|(a, b)| (a[k] - b[k] - mean).powi(2))
                .sum::<f64>()
                / n;
            var.sqrt()
        })
        .collect())
}

/// RMS of `m − r` over all pixels and frames.
pub fn rmse(m: &[Vec<f64>], r: &[Vec<f64>]) -> Result<f64, TemporalError> {
    let p = check(m, r, 1)?;
    let sum: f64 = m
        .iter()
        .zip(r)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).powi(2)))
        .sum();
    Ok((sum / (p * m.len()) as f64).sqrt())
}

/// Largest change of any pixel between consecutive frames, `max_{t,p} |m_{t+1} − m_t|`
/// (0 for fewer than two frames).
pub fn max_step(m: &[Vec<f64>]) -> f64 {
    m.windows(2)
        .flat_map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).abs()))
        .fold(0.0, f64::max)
}

/// Where the largest frame-to-frame change happens: `(change, t, pixel)` for the change from
/// frame `t` to `t + 1` of the pixel at index `pixel` (row-major); the first such in frame
/// then pixel order. `None` for fewer than two frames.
pub fn max_step_location(m: &[Vec<f64>]) -> Option<(f64, usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    for (t, w) in m.windows(2).enumerate() {
        for (k, (a, b)) in w[0].iter().zip(&w[1]).enumerate() {
            let d = (b - a).abs();
            if best.is_none_or(|(bd, _, _)| d > bd) {
                best = Some((d, t, k));
            }
        }
    }
    best
}

/// The summary of one method against the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TemporalStats {
    /// Flicker error `F`.
    pub flicker: f64,
    /// Mean over pixels of `σ_p`.
    pub tstd_mean: f64,
    /// Largest `σ_p`.
    pub tstd_max: f64,
    /// RMS error over pixels and frames.
    pub rmse: f64,
    /// Largest frame-to-frame change of one pixel ([`max_step`]).
    pub max_step: f64,
    /// Where it happens: `(t, pixel)` as in [`max_step_location`].
    pub max_step_at: (usize, usize),
}

/// All of [`TemporalStats`] at once, and the `σ_p` map.
pub fn stats(m: &[Vec<f64>], r: &[Vec<f64>]) -> Result<(TemporalStats, Vec<f64>), TemporalError> {
    let sd = error_temporal_std(m, r)?;
    let s = TemporalStats {
        flicker: flicker(m, r)?,
        tstd_mean: sd.iter().sum::<f64>() / sd.len() as f64,
        tstd_max: sd.iter().copied().fold(0.0, f64::max),
        rmse: rmse(m, r)?,
        max_step: max_step(m),
        max_step_at: max_step_location(m).map_or((0, 0), |(_, t, k)| (t, k)),
    };
    Ok((s, sd))
}

/// The colour of a `σ_p` heat map's pixel: `u = clamp(v / scale, 0, 1)` through
/// [`Colormap::Heat`] (black at 0, red, yellow, white at 1), as 8-bit sRGB code values.
///
/// This is the temporal study's use of the metrics' colour maps, not a ramp of its own: it
/// adds only the study's conventions for missing data, where a non-positive or non-finite
/// `scale` (a sequence with no temporal error) and a NaN value map to black, "no flicker",
/// whereas [`Colormap::srgb`] shows NaN as its top colour and [`crate::metrics::heatmap()`]
/// refuses such a scale. The compare command's error maps use [`Colormap::Viridis`]; the
/// heat ramp differs from it by design (see the module docs of [`mod@crate::metrics::heatmap`]).
pub fn heat_rgb8(v: f64, scale: f64) -> [u8; 3] {
    let u = if scale > 0.0 && scale.is_finite() {
        (v / scale).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let u = if u.is_nan() { 0.0 } else { u };
    Colormap::Heat.srgb8(u)
}

#[cfg(test)]
mod tests;
