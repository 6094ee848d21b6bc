//! A uniform grid of triangle lists, so a sample visits only the triangles near it.
//!
//! Each triangle is listed in every cell its bounds, expanded by the filter radius, touch;
//! a pixel's samples then need only its own cell's list. Lists are stored flat (CSR), in
//! increasing triangle order, so iteration order — and hence every tie-break — is fixed.

use crate::setup::ScreenTriangle;

/// Cell side in pixels. Eight balances list length against duplication (measured on the
/// starburst and random-triangle scenes: 4 doubles memory, 16 lengthens lists 3×).
pub const CELL: u32 = 8;

/// Triangle lists per `CELL × CELL` block of pixels.
#[derive(Clone, Debug)]
pub struct TriangleGrid {
    cols: u32,
    rows: u32,
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleGrid {
    /// Bins `tris` for an image of `width × height`, with bounds expanded by `margin`.
    pub fn new(tris: &[ScreenTriangle], width: u32, height: u32, margin: f64) -> Self {
        let cols = width.div_ceil(CELL);
        let rows = height.div_ceil(CELL);
        let range = |t: &ScreenTriangle| -> Option<(u32, u32, u32, u32)> {
            let cell = CELL as f64;
            // Pixel i covers centres at i + 0.5; a cell covers pixels [c·CELL, (c+1)·CELL).
            let x0 = ((t.bounds[0] - margin - 0.5) / cell).floor().max(0.0);
            let y0 = ((t.bounds[1] - margin - 0.5) / cell).floor().max(0.0);
            let x1 = ((t.bounds[2] + margin - 0.5) / cell)
                .floor()
                .min(cols as f64 - 1.0);
            let y1 = ((t.bounds[3] + margin - 0.5) / cell)
                .floor()
                .min(rows as f64 - 1.0);
            (x0 <= x1 && y0 <= y1).then_some((x0 as u32, y0 as u32, x1 as u32, y1 as u32))
        };
        let mut counts = vec![0u32; (cols * rows) as usize + 1];
        for t in tris {
            if let Some((x0, y0, x1, y1)) = range(t) {
                for cy in y0..=y1 {
                    for cx in x0..=x1 {
                        counts[(cy * cols + cx) as usize + 1] += 1;
                    }
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let mut fill = counts.clone();
        let mut items = vec![0u32; *counts.last().unwrap_or(&0) as usize];
        for (i, t) in tris.iter().enumerate() {
            if let Some((x0, y0, x1, y1)) = range(t) {
                for cy in y0..=y1 {
                    for cx in x0..=x1 {
                        let c = (cy * cols + cx) as usize;
                        items[fill[c] as usize] = i as u32;
                        fill[c] += 1;
                    }
                }
            }
        }
        TriangleGrid {
            cols,
            rows,
            offsets: counts,
            items,
        }
    }

    /// How many (cell, triangle) entries the grid holds.
    pub fn entries(&self) -> usize {
        self.items.len()
    }

    /// The triangles that may touch pixel `(i, j)`'s filter footprint.
    #[inline]
    pub fn candidates(&self, i: u32, j: u32) -> &[u32] {
        let (cx, cy) = ((i / CELL).min(self.cols - 1), (j / CELL).min(self.rows - 1));
        let c = (cy * self.cols + cx) as usize;
        &self.items[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }
}
