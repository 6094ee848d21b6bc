//! A small, fixed pseudo-random generator for reproducible sample patterns.
//!
//! SplitMix64 (Steele, Lea & Flood, "Fast Splittable Pseudorandom Number Generators",
//! OOPSLA 2014; the constants are those of Vigna's public-domain reference code). It is
//! written by hand rather than taken from `rand` so that the sequence is fixed by this file
//! alone, whatever crate versions are in use: the same seed gives the same image forever.
//!
//! Each source pixel gets its own stream, seeded by [`pixel_stream`] from a hash of
//! `(seed, i, j)`, so the samples of a pixel do not depend on which thread generates them
//! or in which order pixels are visited.

/// The golden-ratio increment of SplitMix64.
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output mix (a bijection of `u64` with good avalanche).
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A SplitMix64 stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A stream starting from `state`.
    pub fn new(state: u64) -> Self {
        SplitMix64 { state }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GAMMA);
        mix64(self.state)
    }

    /// A uniform number in `[0, 1)`: the top 53 bits scaled by 2⁻⁵³, so every value is a
    /// multiple of 2⁻⁵³ and 1 is never returned.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The stream of source pixel `(i, j)` (signed: pixels of the halo outside the image have
/// negative or too-large indices) under `seed`. Each coordinate is mixed in turn, so
/// neighbouring pixels and neighbouring seeds get unrelated streams.
pub fn pixel_stream(seed: u64, i: i64, j: i64) -> SplitMix64 {
    let h = mix64(seed ^ GAMMA);
    let h = mix64(h ^ (i as u64).wrapping_mul(GAMMA));
    let h = mix64(h.wrapping_add(j as u64));
    SplitMix64::new(h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_splitmix64_sequence() {
        // Vigna's splitmix64.c seeded with 1234567: the first outputs as published on
        // Rosetta Code ("Pseudo-random numbers/Splitmix64": 0x599ED017FB08FC85, …).
        let mut r = SplitMix64::new(1_234_567);
        assert_eq!(r.next_u64(), 6_457_827_717_110_365_317);
        assert_eq!(r.next_u64(), 3_203_168_211_198_807_973);
        assert_eq!(r.next_u64(), 9_817_491_932_198_370_423);
    }

    #[test]
    fn uniform_in_unit_interval_with_the_right_mean() {
        let mut r = SplitMix64::new(7);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        // Mean of n uniforms: standard deviation 1/√(12n) ≈ 9e-4; allow 5 of them.
        assert!((sum / n as f64 - 0.5).abs() < 5e-3);
    }

    #[test]
    fn pixel_streams_differ_between_pixels_and_seeds() {
        let first = |s, i, j| pixel_stream(s, i, j).next_u64();
        let a = first(0, 0, 0);
        assert_ne!(a, first(0, 1, 0));
        assert_ne!(a, first(0, 0, 1));
        assert_ne!(a, first(1, 0, 0));
        assert_ne!(first(0, -1, 0), first(0, 0, -1));
        assert_eq!(a, first(0, 0, 0));
    }
}
