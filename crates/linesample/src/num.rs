//! `max` and `min` for the hot loops, whose operands are never NaN.
//!
//! `f64::max` returns the other operand when one is NaN, which x86-64 compiles to a compare
//! for unordered, a `maxsd` and a blend: three instructions and a dependency chain where one
//! `maxsd` does. In the scanline cut, positions along a line and places in the filter table
//! are finite by construction (span ends are clipped to the line's finite range, pixel
//! centres are finite), so the plain comparison gives the same value. Measured on a 2048²
//! starburst with `line:corrected`: `f64.rs`'s min/max were 12 % of the cut's samples
//! (`perf annotate`).

/// The larger of `a` and `b` (`b` if they are equal); for operands that are not NaN.
#[inline(always)]
pub fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The smaller of `a` and `b` (`b` if they are equal); for operands that are not NaN.
#[inline(always)]
pub fn min(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn agree_with_the_standard_max_and_min_on_numbers() {
        let values = [-f64::INFINITY, -1.5, -0.0, 0.0, 1e-300, 2.0, f64::INFINITY];
        for a in values {
            for b in values {
                // Equal operands (−0 and +0 included) may give either: compare by value.
                assert!(super::max(a, b) == a.max(b), "{a} {b}");
                assert!(super::min(a, b) == a.min(b), "{a} {b}");
            }
        }
    }
}
