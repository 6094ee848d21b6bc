//! Where the scanline engine's samples go: the rows of a strip into its planes, the
//! columns blended straight into them ([`crate::blend::cubic_blend`]).
//!
//! **Flat samples.** Most samples lie inside one span of one flat colour (the cut's fast
//! path): their value is that colour exactly and their edge weight is 0. A row records them
//! as one bit per pixel, column-major (`flat[i]` bit `k`: the horizontal sample of the
//! strip's row `k` at column `i` was flat), instead of writing a weight. When a column's
//! sample is flat too, both samples lie inside one span each around the pixel centre, so both
//! spans belong to the surface visible there and carry its one flat colour: the values are
//! equal and the blend has nothing to do. So a flat run of a column only visits the rows
//! whose bit is clear: with all bits set (most columns of most images) it reads one word and
//! no pixel. Before the bits, reading every pixel of the run to compare it was a fifth of a
//! 2048² Fig. 5 render, and reading a marker weight per pixel still a twentieth (`perf`).

use super::cut::SampleSink;
use crate::blend::cubic_blend;
use glam::DVec3;

/// Most rows a strip can have: one bit each in a column's mask.
pub const MAX_ROWS: u32 = 64;

/// One row of a strip: values into the image, weights of non-flat samples into the
/// strip's weight plane, flat samples as bits of the column masks.
pub struct Row<'a> {
    /// The row's pixels.
    pub values: &'a mut [[f32; 3]],
    /// The row of the strip's weight plane.
    pub weights: &'a mut [f32],
    /// Per-column flat masks of the strip.
    pub flat: &'a mut [u64],
    /// This row's bit in the masks.
    pub bit: u64,
}

impl SampleSink for Row<'_> {
    fn samples(&self) -> usize {
        self.values.len()
    }

    #[inline]
    fn flat(&mut self, start: usize, end: usize, colour: [f32; 3]) {
        self.values[start..end].fill(colour);
        for mask in &mut self.flat[start..end] {
            *mask |= self.bit;
        }
    }

    #[inline]
    fn sample(&mut self, i: usize, value: [f32; 3], weight: f32) {
        self.values[i] = value;
        self.weights[i] = weight;
    }
}

/// One column of a strip, blended into the strip's pixels as it is cut.
pub struct BlendColumn<'a> {
    /// The strip's pixels, row-major.
    pub px: &'a mut [[f32; 3]],
    /// The strip's horizontal weights, row-major.
    pub horizontal_weights: &'a [f32],
    /// This column's flat mask.
    pub flat_rows: u64,
    /// Pixels per row.
    pub width: usize,
    /// The column.
    pub column: usize,
    /// Rows of the strip.
    pub rows: usize,
}

impl BlendColumn<'_> {
    /// The horizontal weight of row `k`: 0 for a flat sample.
    #[inline]
    fn horizontal_weight(&self, k: usize) -> f32 {
        if self.flat_rows >> k & 1 == 1 {
            0.0
        } else {
            self.horizontal_weights[k * self.width + self.column]
        }
    }
}

impl SampleSink for BlendColumn<'_> {
    fn samples(&self) -> usize {
        self.rows
    }

    /// A flat vertical sample has weight 0, so the blend factor is 0 (the pixel keeps its
    /// horizontal value exactly: `v_h + (v_v − v_h)·0`) unless the horizontal weight is 0
    /// too, when it is the mean; rows whose horizontal sample was flat as well are skipped
    /// (see the module docs).
    #[inline]
    fn flat(&mut self, start: usize, end: usize, colour: [f32; 3]) {
        let run = rows_mask(start, end);
        let mut todo = run & !self.flat_rows;
        while todo != 0 {
            let k = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let at = k * self.width + self.column;
            if self.horizontal_weights[at] == 0.0 {
                let p = &mut self.px[at];
                // Equal values blend to themselves exactly (v + (v − v)·s = v).
                if *p != colour {
                    *p = blend(*p, colour, 0.0, 0.0);
                }
            }
        }
        debug_assert!(
            (start..end)
                .all(|k| self.flat_rows >> k & 1 == 0
                    || self.px[k * self.width + self.column] == colour),
            "a pixel flat both ways with two colours"
        );
    }

    #[inline]
    fn sample(&mut self, k: usize, value: [f32; 3], weight: f32) {
        let wh = self.horizontal_weight(k);
        let p = &mut self.px[k * self.width + self.column];
        if *p != value {
            *p = blend(*p, value, wh, weight);
        }
    }
}

/// Bits `start..end` set (`end ≤ 64`).
#[inline]
fn rows_mask(start: usize, end: usize) -> u64 {
    let upto = |n: usize| if n >= 64 { u64::MAX } else { (1u64 << n) - 1 };
    upto(end) & !upto(start)
}

/// The cubic blend of a pixel's two samples, in `f64`.
#[inline]
pub fn blend(vh: [f32; 3], vv: [f32; 3], wh: f32, wv: f32) -> [f32; 3] {
    let c = cubic_blend(
        DVec3::from_array(vh.map(f64::from)),
        DVec3::from_array(vv.map(f64::from)),
        wh as f64,
        wv as f64,
    );
    [c.x as f32, c.y as f32, c.z as f32]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_mask_covers_exactly_the_rows() {
        assert_eq!(rows_mask(0, 0), 0);
        assert_eq!(rows_mask(0, 1), 1);
        assert_eq!(rows_mask(2, 5), 0b11100);
        assert_eq!(rows_mask(0, 64), u64::MAX);
        assert_eq!(rows_mask(63, 64), 1 << 63);
    }

    /// Flat rows are skipped, others blended as the engine's blend would.
    #[test]
    fn a_flat_column_run_touches_only_rows_that_were_not_flat() {
        let colour = [0.25, 0.5, 0.75];
        let other = [1.0, 0.0, 0.0];
        // Rows: 0 flat (same colour), 1 general with weight 0, 2 general with weight 0.5.
        let mut px = vec![colour, other, other];
        let weights = vec![7.0, 0.0, 0.5];
        let mut sink = BlendColumn {
            px: &mut px,
            horizontal_weights: &weights,
            flat_rows: 0b001,
            width: 1,
            column: 0,
            rows: 3,
        };
        sink.flat(0, 3, colour);
        assert_eq!(
            px[0], colour,
            "flat both ways: untouched (its stale weight unread)"
        );
        assert_eq!(
            px[1],
            blend(other, colour, 0.0, 0.0),
            "no weights: the mean"
        );
        assert_eq!(px[2], other, "only the horizontal sample crosses an edge");
    }
}
