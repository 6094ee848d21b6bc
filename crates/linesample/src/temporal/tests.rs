use super::*;

fn seq(v: &[&[f64]]) -> Vec<Vec<f64>> {
    v.iter().map(|f| f.to_vec()).collect()
}

#[test]
fn flicker_by_hand() {
    // Two pixels, three frames. Method changes: (+1, 0), (−1, +2); reference: (0, 0), (0, 1).
    // Differences: (1, 0), (−1, 1): squares sum to 3 over P·(T−1) = 4 → F = √(3/4).
    let m = seq(&[&[0.0, 1.0], &[1.0, 1.0], &[0.0, 3.0]]);
    let r = seq(&[&[5.0, 0.0], &[5.0, 0.0], &[5.0, 1.0]]);
    assert!((flicker(&m, &r).unwrap() - 0.75f64.sqrt()).abs() < 1e-15);
    // A constant bias does not flicker.
    let biased: Vec<Vec<f64>> = r
        .iter()
        .map(|f| f.iter().map(|x| x + 0.3).collect())
        .collect();
    assert!(flicker(&biased, &r).unwrap() < 1e-15);
}

#[test]
fn temporal_std_by_hand() {
    // Pixel 0's error over four frames: 0, 2, 0, 2 → mean 1, population std 1.
    // Pixel 1's error: 3 on every frame → std 0.
    let m = seq(&[&[0.0, 3.0], &[2.0, 3.0], &[0.0, 3.0], &[2.0, 3.0]]);
    let r = seq(&[&[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0], &[0.0, 0.0]]);
    let sd = error_temporal_std(&m, &r).unwrap();
    assert_eq!(sd, vec![1.0, 0.0]);
    let (s, _) = stats(&m, &r).unwrap();
    assert_eq!((s.tstd_mean, s.tstd_max, s.max_step), (0.5, 1.0, 2.0));
    // Pixel 0 jumps by 2 first between frames 0 and 1.
    assert_eq!(s.max_step_at, (0, 0));
    let later = seq(&[&[0.0, 0.0], &[0.0, 0.5], &[0.0, -1.0]]);
    assert_eq!(max_step_location(&later), Some((1.5, 1, 1)));
    assert_eq!(max_step_location(&later[..1]), None);
    // RMSE: errors² sum to 0+9+4+9+0+9+4+9 = 44 over 8 → √5.5.
    assert!((s.rmse - 5.5f64.sqrt()).abs() < 1e-15);
    // Frame changes: pixel 0 flips by ±2 three times, pixel 1 never: F = √(12/6).
    assert!((s.flicker - 2f64.sqrt()).abs() < 1e-15);
}

#[test]
fn mismatched_sequences_are_errors() {
    let a = seq(&[&[0.0], &[1.0]]);
    let b = seq(&[&[0.0]]);
    assert!(flicker(&a, &b)
        .unwrap_err()
        .0
        .contains("2 frames but its reference 1"));
    assert!(flicker(&b, &b).unwrap_err().0.contains("at least 2"));
    let c = seq(&[&[0.0], &[1.0, 2.0]]);
    assert!(flicker(&c, &c)
        .unwrap_err()
        .0
        .contains("frame 1 has 2 pixels"));
}

#[test]
fn luminance_weights_sum_to_one() {
    let mut img = Image::new(2, 1);
    img.set(0, 0, [1.0, 1.0, 1.0]);
    img.set(1, 0, [0.0, 1.0, 0.0]);
    let y = luminance(&img);
    assert!((y[0] - 1.0).abs() < 1e-12);
    assert!((y[1] - 0.7152).abs() < 1e-12);
}

#[test]
fn heat_ramp_stops() {
    assert_eq!(heat_rgb8(0.0, 1.0), [0, 0, 0]);
    assert_eq!(heat_rgb8(1.0 / 3.0, 1.0), [255, 0, 0]);
    assert_eq!(heat_rgb8(2.0, 3.0), [255, 255, 0]);
    assert_eq!(heat_rgb8(5.0, 1.0), [255, 255, 255]);
    assert_eq!(heat_rgb8(0.5, 1.0), [255, 128, 0]);
    assert_eq!(heat_rgb8(0.5, 0.0), [0, 0, 0]);
    assert_eq!(heat_rgb8(f64::NAN, 1.0), [0, 0, 0]);
}
