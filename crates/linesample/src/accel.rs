//! A uniform grid of triangle lists, so a sample visits only the triangles near it.
//!
//! Each triangle is listed in every cell its bounds, expanded by the filter radius, touch;
//! a pixel's samples then need only its own cell's list. Lists are stored flat (CSR), in
//! increasing triangle order, so iteration order — and hence every tie-break — is fixed.

use crate::setup::ScreenTriangle;

/// What the grid bins: anything with axis-aligned bounds `[x_min, y_min, x_max, y_max]` in
/// pixels (screen triangles, or the boxes a moving triangle sweeps over the shutter).
pub trait Bounded {
    /// Its bounds.
    fn bounds(&self) -> &[f64; 4];
}

impl Bounded for ScreenTriangle {
    #[inline]
    fn bounds(&self) -> &[f64; 4] {
        &self.bounds
    }
}

impl Bounded for [f64; 4] {
    #[inline]
    fn bounds(&self) -> &[f64; 4] {
        self
    }
}

/// Cell side in pixels. Eight balances list length against duplication (measured on the
/// starburst and random-triangle scenes: 4 doubles memory, 16 lengthens lists 3×).
pub const CELL: u32 = 8;

/// The cells `(x0, y0, x1, y1)` of a `cols × rows` grid that `t`'s bounds, expanded by
/// `margin`, touch (pixel `i` covers centres at `i + 0.5`; a cell covers pixels
/// `[c·CELL, (c+1)·CELL)`), or `None` where they touch none.
fn cell_range(t: &impl Bounded, margin: f64, cols: u32, rows: u32) -> Option<(u32, u32, u32, u32)> {
    let cell = CELL as f64;
    let b = t.bounds();
    let x0 = ((b[0] - margin - 0.5) / cell).floor().max(0.0);
    let y0 = ((b[1] - margin - 0.5) / cell).floor().max(0.0);
    let x1 = ((b[2] + margin - 0.5) / cell)
        .floor()
        .min(cols as f64 - 1.0);
    let y1 = ((b[3] + margin - 0.5) / cell)
        .floor()
        .min(rows as f64 - 1.0);
    (x0 <= x1 && y0 <= y1).then_some((x0 as u32, y0 as u32, x1 as u32, y1 as u32))
}

/// The sum, for each of `rows` rows, of the counts of the `spans` (a range of rows and a
/// count for each of them) that cover it: a difference array, `O(spans + rows)`. How the
/// grid's entries per row of cells are counted before it is built.
pub fn per_row(
    rows: usize,
    spans: impl IntoIterator<Item = (std::ops::RangeInclusive<u32>, u64)>,
) -> Vec<u64> {
    let mut diff = vec![0i64; rows + 1];
    for (span, n) in spans {
        diff[*span.start() as usize] += n as i64;
        diff[*span.end() as usize + 1] -= n as i64;
    }
    let mut run = 0i64;
    diff[..rows]
        .iter()
        .map(|d| {
            run += d;
            run as u64
        })
        .collect()
}

/// Triangle lists per `CELL × CELL` block of pixels.
#[derive(Clone, Debug)]
pub struct TriangleGrid {
    cols: u32,
    /// The image's rows of cells.
    rows: u32,
    /// The first row of cells held ([`TriangleGrid::for_rows`]; 0 for the whole image).
    row0: u32,
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl TriangleGrid {
    /// A grid of nothing, for an estimator that is handed its candidates rather than reading
    /// them from a grid (the scanline engine's single samples, motion blur's samples).
    pub fn empty() -> Self {
        Self::new(&[] as &[[f64; 4]], 1, 1, 0.0)
    }

    /// Bins `tris` for an image of `width × height`, with bounds expanded by `margin`.
    pub fn new(tris: &[impl Bounded], width: u32, height: u32, margin: f64) -> Self {
        Self::for_rows(tris, width, height, margin, 0..height)
    }

    /// [`TriangleGrid::new`] for the cells of the image's pixel rows `rows` only: the same
    /// lists, in the same order, for every pixel of those rows, and a fraction of the
    /// memory where triangles are large (each is listed only in the cells of these rows).
    /// [`TriangleGrid::candidates`] may be asked for those rows' pixels alone.
    pub fn for_rows<T: Bounded>(
        tris: &[T],
        width: u32,
        height: u32,
        margin: f64,
        rows: std::ops::Range<u32>,
    ) -> Self {
        let cols = width.div_ceil(CELL);
        let all_rows = height.div_ceil(CELL);
        let (lo, hi) = (rows.start / CELL, rows.end.min(height).div_ceil(CELL));
        let (lo, hi) = (
            lo.min(all_rows.saturating_sub(1)),
            hi.clamp(lo + 1, all_rows.max(1)),
        );
        let rows = hi - lo;
        // The whole image's range of cells, its rows clipped to the rows held.
        let range = |t: &T| -> Option<(u32, u32, u32, u32)> {
            let (x0, y0, x1, y1) = cell_range(t, margin, cols, all_rows)?;
            let (y0, y1) = (y0.max(lo), y1.min(hi - 1));
            (y0 <= y1).then(|| (x0, y0 - lo, x1, y1 - lo))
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
            rows: all_rows,
            row0: lo,
            offsets: counts,
            items,
        }
    }

    /// The (cell, triangle) entries [`TriangleGrid::new`] would hold in each row of cells,
    /// counted without building it (`O(triangles + rows)`): what sizes the windows of a
    /// render whose whole grid would be too large.
    pub fn entries_by_cell_row(
        tris: &[ScreenTriangle],
        width: u32,
        height: u32,
        margin: f64,
    ) -> Vec<u64> {
        let (cols, rows) = (width.div_ceil(CELL), height.div_ceil(CELL));
        let spans = tris.iter().filter_map(|t| {
            let (x0, y0, x1, y1) = cell_range(t, margin, cols, rows)?;
            Some((y0..=y1, (x1 - x0 + 1) as u64))
        });
        per_row(rows as usize, spans)
    }

    /// The (cell, item) entries a grid of `items` for a `width × height` image with margin
    /// `margin` would hold, counted without building it or holding the items.
    pub fn entries_of<T: Bounded>(
        items: impl Iterator<Item = T>,
        width: u32,
        height: u32,
        margin: f64,
    ) -> u64 {
        let (cols, rows) = (width.div_ceil(CELL), height.div_ceil(CELL));
        items
            .filter_map(|t| cell_range(&t, margin, cols, rows))
            .map(|(x0, y0, x1, y1)| (x1 - x0 + 1) as u64 * (y1 - y0 + 1) as u64)
            .sum()
    }

    /// How many (cell, triangle) entries the grid holds.
    pub fn entries(&self) -> usize {
        self.items.len()
    }

    /// The triangles that may touch pixel `(i, j)`'s filter footprint.
    #[inline]
    pub fn candidates(&self, i: u32, j: u32) -> &[u32] {
        let (cx, cy) = ((i / CELL).min(self.cols - 1), (j / CELL).min(self.rows - 1));
        debug_assert!(cy >= self.row0, "row {j} is above the grid's rows");
        let c = ((cy - self.row0) * self.cols + cx) as usize;
        &self.items[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }
}
