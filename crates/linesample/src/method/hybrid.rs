//! `line:hybrid`: `line:corrected` where its assumption holds, the exact integral where it
//! cannot (issue 16).
//!
//! `line:corrected` ([`Placement::Distance`]) filters every boundary that crosses the whole
//! footprint as a straight chord exactly: a half-plane's integral under a radially symmetric
//! filter is the marginal's `T(d)` at the chord's distance `d` from the centre
//! ([`crate::method::placement`]), and chords that do not cross each other inside the
//! footprint split it into regions whose integrals are differences of such half-planes. What
//! it cannot describe is a pixel whose footprint holds
//! - a **vertex** of a triangle (the chord ends inside: the starburst's apex, the spikes'
//!   square ends, the comb's tips, sub-pixel polygons, a corner entering the pixel, §4.3), or
//! - two edges that **cross** inside it (the image is then made of wedges, not slabs): two
//!   triangles' edges, a hidden edge that ends under a nearer triangle, or a created
//!   (depth-crossing) edge of two interpenetrating triangles.
//!
//! Those pixels are flagged in a [`HybridMask`] and take the analytic value
//! ([`crate::method::analytic`]); the others take `line:corrected`'s.
//!
//! **The mask** is built once per render from every triangle of the frame (a triangle that
//! may be hidden counts as visible: flagging too much costs time only). With `R` the filter's
//! radius, pixel `(i, j)` (centre `(i + 0.5, j + 0.5)`) is flagged when the box
//! `|x − i − 0.5| ≤ R + SLACK`, `|y − j − 0.5| ≤ R + SLACK` (which holds the footprint disk)
//! contains
//! 1. a vertex of any triangle (each vertex splats a box of pixels);
//! 2. a proper crossing of two edges of different triangles (found by pairs of triangles
//!    binned into [`CELL`]-pixel cells; each cell keeps the points inside it, and a cell
//!    whose nearby pixels the vertices flagged already is skipped); crossings at an end
//!    point are vertices already, and collinear overlaps end at vertices;
//! 3. any point of a created edge: where two triangles overlap on screen and their depth
//!    planes cross inside the overlap, the zero line of the depth difference clipped to the
//!    overlap is splatted at points at most `STEP` apart, each with `STEP / 2` more slack.
//!
//! **Deep scenes** (issue 30). Features of triangles that no footprint can see flag
//! nothing. For each cell of the frame's triangle grid (8 × 8 pixels, whose pixels share
//! one candidate list) that has many candidates, the triangles hidden in the whole cell's
//! footprint boxes by one triangle that contains them all are dropped
//! ([`crate::visibility::region`]); if such a triangle exists (the cell is *covered*), its
//! pixels are decided there: flagged for the vertices, crossings and created edges of the
//! triangles left only (the pairs stop once the cell is all flagged), and the splats of
//! every triangle's features below leave them alone. So the mask is a subset of the one
//! those splats alone make, and differs from it only where what it leaves out is hidden in
//! the whole footprint. On the `deep` built-in (4 000 triangles, ~500 over each point) it
//! flags a small part of the image where the splats flagged nearly all of it, and the
//! hybrid is no longer the analytic method at every pixel (16.8 → 0.24 s at 1 000
//! triangles, one thread). The pixels it leaves to `line:corrected` there carry that
//! method's error on straight edges, which is larger on these scenes (steep, random colour
//! jumps): on `deep` 4 000 the hybrid's worst pixel against `analytic` is 0.089 and its
//! RMSE 0.00054, against `point:16`'s 0.114 and 0.0074 (docs/benchmarks.md).
//!
//! `SLACK` (1e-7 px) covers the rounding of the crossing points. The cost is `O(n)` splats
//! plus the pairs of triangles in each cell not yet fully flagged; `docs/line-sampling.md` gives the figures.
//!
//! **Both engines** give the same image: the per-pixel engine asks the mask pixel by pixel
//! ([`Hybrid`]); the scanline engine renders `line:corrected` by scanlines and overwrites
//! the flagged pixels with the same analytic values (`engine/hybrid.rs`). They differ by
//! `line:corrected`'s own 1e-5 between engines, in unflagged pixels only.

use crate::accel::{TriangleGrid, CELL as ACCEL_CELL};
use crate::filter::Filter;
use crate::method::analytic::{self, Analytic};
use crate::method::line::{self, LineEstimator};
use crate::method::placement::Placement;
use crate::method::{Estimator, Method, MethodInfo};
use crate::setup::{rect_corners, ScreenTriangle, DEPTH_BOUND_SLACK};
use crate::visibility::cap::PieceCap;
use crate::visibility::region;
use glam::{DVec2, DVec3};

/// The registry entry of `line:hybrid`.
pub const INFO: MethodInfo = MethodInfo {
    name: "line:hybrid",
    syntax: "line:hybrid",
    about: "line:corrected, and the exact integral in pixels with a vertex or an edge crossing in the footprint (gaussian filter only)",
    parse: |s| crate::method::exactly(s, "line:hybrid", Method::LineHybrid),
};

/// Side in pixels of the cells that pair triangles for the crossing test.
pub const CELL: u32 = 16;

/// Extra margin of every splat, in pixels: covers the rounding of computed crossing points.
pub const SLACK: f64 = 1e-7;

/// Largest spacing of the points splatted along a created edge, in pixels.
pub const STEP: f64 = 0.5;

/// The pixels whose footprint may hold a vertex or a crossing (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct HybridMask {
    width: u32,
    height: u32,
    radius: f64,
    flags: Vec<bool>,
    /// Pixels decided by their covered footprints ([`HybridMask::decide_covered`]), which
    /// the splats of every triangle's features leave alone.
    decided: Vec<bool>,
}

impl HybridMask {
    /// The mask of `tris` for a `width × height` image and a filter of support radius
    /// `radius`; `grid` bins them with margin at least `radius` (the analytic method's).
    pub fn new(
        tris: &[ScreenTriangle],
        grid: &TriangleGrid,
        width: u32,
        height: u32,
        radius: f64,
    ) -> Self {
        let mut mask = HybridMask::empty(width, height, radius);
        if !mask.flags.is_empty() {
            mask.decide_covered(tris, grid, 0..height);
            mask.splat_features(tris, std::slice::from_ref(&(0..height)));
        }
        mask
    }

    /// [`HybridMask::new`] built window by window, for images whose whole grid would be
    /// too large (`engine::GRID_WINDOW_BYTES`): `windows` are the image's rows, in order,
    /// each starting on a row of the grid's cells (a multiple of 8 rows), and `grid_for(k)` bins the triangles for
    /// window `k`'s pixels (at least; [`TriangleGrid::for_rows`]). The pairing cells are
    /// binned window by window too. The same mask: every pixel is decided by its own cell,
    /// and splats only ever set flags, so their order does not matter.
    pub fn windowed(
        tris: &[ScreenTriangle],
        (width, height): (u32, u32),
        radius: f64,
        windows: &[std::ops::Range<u32>],
        mut grid_for: impl FnMut(usize) -> TriangleGrid,
    ) -> Self {
        let mut mask = HybridMask::empty(width, height, radius);
        if !mask.flags.is_empty() {
            for (k, rows) in windows.iter().enumerate() {
                let grid = grid_for(k);
                mask.decide_covered(tris, &grid, rows.clone());
            }
            mask.splat_features(tris, windows);
        }
        mask
    }

    /// A mask with nothing flagged or decided.
    fn empty(width: u32, height: u32, radius: f64) -> Self {
        HybridMask {
            width,
            height,
            radius,
            flags: vec![false; width as usize * height as usize],
            decided: vec![false; width as usize * height as usize],
        }
    }

    /// The splats of every triangle's vertices and of every pair's features (crossings,
    /// created edges), the pairs binned for each of `windows` in turn (see the module docs).
    fn splat_features(&mut self, tris: &[ScreenTriangle], windows: &[std::ops::Range<u32>]) {
        if self.decided.iter().all(|&d| d) {
            // Every footprint is covered (a deep scene): binning every triangle for the
            // pairs would be most of the mask's time, for nothing.
            return;
        }
        for t in tris {
            for p in t.p {
                self.splat(p, 0.0);
            }
        }
        for rows in windows {
            let pair_rows = PairCells::rows_starting_in(rows.clone(), self.height, self.radius);
            if !pair_rows.is_empty() {
                self.splat_pairs(tris, pair_rows);
            }
        }
    }

    /// Decides the pixels of every cell of `grid` whose footprints are covered (see the
    /// module docs, "Deep scenes"): each such pixel is flagged only for the features of the
    /// triangles that may be seen in the cell.
    fn decide_covered(
        &mut self,
        tris: &[ScreenTriangle],
        grid: &TriangleGrid,
        rows: std::ops::Range<u32>,
    ) {
        let r = self.radius + SLACK;
        let mut cell_seen = Vec::new();
        debug_assert!(rows.start % ACCEL_CELL == 0);
        for cj in (rows.start..rows.end.min(self.height)).step_by(ACCEL_CELL as usize) {
            for ci in (0..self.width).step_by(ACCEL_CELL as usize) {
                let candidates = grid.candidates(ci, cj);
                if candidates.len() < region::MIN_CANDIDATES {
                    continue;
                }
                let (i1, j1) = (
                    (ci + ACCEL_CELL).min(self.width) - 1,
                    (cj + ACCEL_CELL).min(self.height) - 1,
                );
                let cell_box = [
                    ci as f64 + 0.5 - r,
                    cj as f64 + 0.5 - r,
                    i1 as f64 + 0.5 + r,
                    j1 as f64 + 0.5 + r,
                ];
                if !region::visible_candidates(tris, candidates, cell_box, &mut cell_seen) {
                    continue;
                }
                self.flag_cell_features(tris, &cell_seen, (ci, cj), (i1, j1));
            }
        }
    }

    /// Flags the pixels of the cell `(ci, cj)..=(i1, j1)` whose footprint boxes hold a
    /// feature of the triangles `seen` (those that may be seen in the cell), and marks them
    /// all decided. Features of triangles hidden in the whole cell are left out; one of a
    /// triangle seen somewhere in the cell flags every pixel near it.
    fn flag_cell_features(
        &mut self,
        tris: &[ScreenTriangle],
        seen: &[u32],
        (ci, cj): (u32, u32),
        (i1, j1): (u32, u32),
    ) {
        let w = self.width as usize;
        for j in cj..=j1 {
            self.decided[j as usize * w + ci as usize..=j as usize * w + i1 as usize].fill(true);
        }
        if seen.len() < 2 {
            // One triangle that contains the cell's boxes (the one whose depth covers it).
            return;
        }
        let r = self.radius + SLACK;
        let cell_box = [
            ci as f64 + 0.5 - r,
            cj as f64 + 0.5 - r,
            i1 as f64 + 0.5 + r,
            j1 as f64 + 0.5 + r,
        ];
        let flag_point = |mask: &mut Self, p: DVec2| {
            // Centre i + 0.5 within r of p.x, inside the cell.
            let lo = |c: f64, first: u32| ((c - r - 0.5).ceil().max(first as f64)) as u32;
            let hi = |c: f64, last: u32| (c + r - 0.5).floor().min(last as f64);
            let (x1, y1) = (hi(p.x, i1), hi(p.y, j1));
            if x1 < 0.0 || y1 < 0.0 {
                return;
            }
            let (x0, y0) = (lo(p.x, ci), lo(p.y, cj));
            for j in y0..=y1 as u32 {
                for i in x0..=x1 as u32 {
                    mask.flags[j as usize * w + i as usize] = true;
                }
            }
        };
        for &k in seen {
            for p in tris[k as usize].p {
                flag_point(self, p);
            }
        }
        // Each one's depth range over the cell: two whose ranges are apart have no created
        // edge there (a plane's extremes on a rectangle are at its corners; the bounds
        // carry the rounding).
        let range = |k: u32| {
            let t = &tris[k as usize];
            (t.depth_lower_bound(cell_box), t.depth_upper_bound(cell_box))
        };
        for (n, &a) in seen.iter().enumerate() {
            let (a_lo, a_hi) = range(a);
            for &c in &seen[n + 1..] {
                let (ta, tc) = (&tris[a as usize], &tris[c as usize]);
                if !bounds_overlap(ta, tc) {
                    continue;
                }
                for ka in 0..3 {
                    for kc in 0..3 {
                        let (p0, p1) = (ta.p[ka], ta.p[(ka + 1) % 3]);
                        let (q0, q1) = (tc.p[kc], tc.p[(kc + 1) % 3]);
                        if let Some(x) = proper_crossing(p0, p1, q0, q1) {
                            flag_point(self, x);
                        }
                    }
                }
                let (c_lo, c_hi) = range(c);
                if a_lo > c_hi || c_lo > a_hi || !planes_cross_in(ta, tc, cell_box) {
                    continue;
                }
                if let Some((s, e)) = created_edge(ta, tc) {
                    if segment_meets_box(s, e, cell_box) {
                        for j in cj..=j1 {
                            for i in ci..=i1 {
                                let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
                                if segment_meets_box(s, e, [x - r, y - r, x + r, y + r]) {
                                    self.flags[j as usize * w + i as usize] = true;
                                }
                            }
                        }
                    }
                }
            }
            // A cell whose pixels are all flagged is done.
            if n % 8 == 7
                && (cj..=j1).all(|j| {
                    self.flags[j as usize * w + ci as usize..=j as usize * w + i1 as usize]
                        .iter()
                        .all(|&f| f)
                })
            {
                return;
            }
        }
    }

    /// Whether pixel `(i, j)` is flagged (takes the analytic value).
    #[inline]
    pub fn is_flagged(&self, i: u32, j: u32) -> bool {
        self.flags[j as usize * self.width as usize + i as usize]
    }

    /// How many pixels are flagged.
    pub fn flagged(&self) -> usize {
        self.flags.iter().filter(|&&f| f).count()
    }

    /// The flags of row `j`, one per pixel.
    pub fn row(&self, j: u32) -> &[bool] {
        let w = self.width as usize;
        &self.flags[j as usize * w..(j as usize + 1) * w]
    }

    /// Flags every pixel whose footprint box, grown by `extra`, holds `p`.
    fn splat(&mut self, p: DVec2, extra: f64) {
        let r = self.radius + SLACK + extra;
        // Centre i + 0.5 within [p.x − r, p.x + r]  ⇔  i ∈ [p.x − r − 0.5, p.x + r − 0.5].
        let range = |c: f64, n: u32| -> Option<(u32, u32)> {
            let lo = (c - r - 0.5).ceil().max(0.0);
            let hi = (c + r - 0.5).floor().min(n as f64 - 1.0);
            (lo <= hi).then_some((lo as u32, hi as u32))
        };
        let (Some((i0, i1)), Some((j0, j1))) = (range(p.x, self.width), range(p.y, self.height))
        else {
            return;
        };
        let w = self.width as usize;
        for j in j0..=j1 {
            let row = j as usize * w + i0 as usize..=j as usize * w + i1 as usize;
            for (f, &d) in self.flags[row.clone()].iter_mut().zip(&self.decided[row]) {
                *f |= !d;
            }
        }
    }

    /// Tests the pairs of triangles in each cell for edge crossings and a created edge, and
    /// splats the points found inside that cell (each point lies in one cell, so every
    /// crossing is kept once whatever cells the pair shares). A cell whose nearby pixels are
    /// all flagged already (by vertices: dense scenes) is skipped, since a point inside it
    /// could only flag those pixels; so is the rest of a cell's pairs once they are.
    ///
    /// Each pair's points are splatted as they are found, so memory is one pair's features:
    /// collected for the whole cell first, a cell that `k` large triangles all overlap (a deep
    /// scene) held `O(k²)` points, and 2·10⁴ triangles at 256² ran out of 23 GB (issue 30).
    /// The flags are a union, so neither the order nor the early stop changes them.
    fn splat_pairs(&mut self, tris: &[ScreenTriangle], pair_rows: std::ops::Range<u32>) {
        let cells = PairCells::new(tris, self.width, self.height, self.radius, pair_rows);
        let mut found = Vec::new();
        for (c, list) in cells.lists.iter().enumerate() {
            let rect = cells.rect(c);
            if self.all_flagged_near(rect) {
                continue;
            }
            // Grown by 1e-6 px: a point on a cell border (where rounding may have binned the
            // triangles on either side) is kept by both cells rather than by neither.
            let inside = |p: DVec2| {
                let e = 1e-6;
                rect[0] - e <= p.x && p.x < rect[2] + e && rect[1] - e <= p.y && p.y < rect[3] + e
            };
            for (k, &a) in list.iter().enumerate() {
                for &b in &list[k + 1..] {
                    let (ta, tb) = (&tris[a as usize], &tris[b as usize]);
                    if bounds_overlap(ta, tb) {
                        found.clear();
                        pair_features(ta, tb, &mut found);
                        for &(p, extra) in found.iter().filter(|(p, _)| inside(*p)) {
                            self.splat(p, extra);
                        }
                    }
                }
                // Every 32 rows of pairs: a cell whose pixels are all flagged is done.
                if k % 32 == 31 && self.all_flagged_near(rect) {
                    break;
                }
            }
        }
    }

    /// Whether every pixel that a point inside `rect` (`[x0, y0, x1, y1]`) could flag is
    /// flagged or decided already (also when there is no such pixel).
    fn all_flagged_near(&self, rect: [f64; 4]) -> bool {
        let r = self.radius + SLACK + STEP;
        let range = |lo: f64, hi: f64, n: u32| -> Option<(usize, usize)> {
            let lo = (lo - r - 0.5).ceil().max(0.0);
            let hi = (hi + r - 0.5).floor().min(n as f64 - 1.0);
            (lo <= hi).then_some((lo as usize, hi as usize))
        };
        let (Some((i0, i1)), Some((j0, j1))) = (
            range(rect[0], rect[2], self.width),
            range(rect[1], rect[3], self.height),
        ) else {
            return true;
        };
        let w = self.width as usize;
        (j0..=j1).all(|j| {
            let row = j * w + i0..=j * w + i1;
            self.flags[row.clone()]
                .iter()
                .zip(&self.decided[row])
                .all(|(&f, &d)| f || d)
        })
    }
}

/// Triangles binned by their bounds into [`CELL`]-pixel cells over the image grown by the
/// filter radius (bounds beyond it are clamped to the border cells, which keeps every pair
/// that overlaps in a shared cell).
struct PairCells {
    cols: u32,
    rows: u32,
    /// The first row of cells held (a window of rows, [`HybridMask::windowed`]).
    row0: u32,
    origin: f64,
    /// The lists of the rows held, from `row0`.
    lists: Vec<Vec<u32>>,
}

impl PairCells {
    /// The cells' origin (both axes): the image's, less the radius and a pixel.
    fn origin_of(radius: f64) -> f64 {
        -radius.ceil() - 1.0
    }

    /// Cells along a side of `n` pixels.
    fn span(n: u32, radius: f64) -> u32 {
        ((n as f64 - 2.0 * Self::origin_of(radius)) / CELL as f64)
            .ceil()
            .max(1.0) as u32
    }

    /// The rows of cells of an image `height` rows high.
    fn rows_of(height: u32, radius: f64) -> u32 {
        Self::span(height, radius)
    }

    /// The rows of cells whose top lies in the pixel rows `rows` (the first window takes
    /// those above the image, the last those below): windows of rows that cover the image
    /// in order give each row of cells to exactly one.
    fn rows_starting_in(
        rows: std::ops::Range<u32>,
        height: u32,
        radius: f64,
    ) -> std::ops::Range<u32> {
        let all = Self::rows_of(height, radius);
        let origin = Self::origin_of(radius);
        let first = |y: u32| {
            ((y as f64 - origin) / CELL as f64)
                .ceil()
                .clamp(0.0, all as f64) as u32
        };
        let lo = if rows.start == 0 {
            0
        } else {
            first(rows.start)
        };
        let hi = if rows.end >= height {
            all
        } else {
            first(rows.end)
        };
        lo..hi.max(lo)
    }

    /// The triangles of `tris` binned in the rows of cells `rows` (of the image's).
    fn new(
        tris: &[ScreenTriangle],
        width: u32,
        height: u32,
        radius: f64,
        rows: std::ops::Range<u32>,
    ) -> Self {
        let mut cells = PairCells {
            cols: Self::span(width, radius),
            rows: Self::rows_of(height, radius),
            row0: rows.start,
            origin: Self::origin_of(radius),
            lists: Vec::new(),
        };
        let held = rows.end.min(cells.rows).saturating_sub(rows.start);
        cells.lists = vec![Vec::new(); (cells.cols * held) as usize];
        if held == 0 {
            return cells;
        }
        let last = rows.start + held - 1;
        for (k, t) in tris.iter().enumerate() {
            let (x0, y0, x1, y1) = cells.range(t);
            let (y0, y1) = (y0.max(rows.start), y1.min(last));
            for cy in y0..=y1 {
                for cx in x0..=x1 {
                    cells.lists[((cy - cells.row0) * cells.cols + cx) as usize].push(k as u32);
                }
            }
        }
        cells
    }

    /// The cells `(x0, y0, x1, y1)` that `t`'s bounds touch, clamped to the grid.
    fn range(&self, t: &ScreenTriangle) -> (u32, u32, u32, u32) {
        let cell = |v: f64, n: u32| {
            ((v - self.origin) / CELL as f64)
                .floor()
                .clamp(0.0, n as f64 - 1.0) as u32
        };
        let b = t.bounds;
        (
            cell(b[0], self.cols),
            cell(b[1], self.rows),
            cell(b[2], self.cols),
            cell(b[3], self.rows),
        )
    }

    /// The region of cell `c`, `[x0, y0, x1, y1]`, half-open; the border cells reach to
    /// infinity, as the bounds clamped into them do.
    fn rect(&self, c: usize) -> [f64; 4] {
        let (cx, cy) = (c as u32 % self.cols, self.row0 + c as u32 / self.cols);
        let edge = |k: u32, n: u32, lo: bool| {
            if lo && k == 0 {
                f64::NEG_INFINITY
            } else if !lo && k == n - 1 {
                f64::INFINITY
            } else {
                self.origin + ((k + u32::from(!lo)) * CELL) as f64
            }
        };
        [
            edge(cx, self.cols, true),
            edge(cy, self.rows, true),
            edge(cx, self.cols, false),
            edge(cy, self.rows, false),
        ]
    }
}

/// Whether the footprint box of the pixel centred at `centre` (`R + SLACK` about it, `R` =
/// `radius`) holds a feature of `tris` that `line:corrected` cannot describe: a vertex, a
/// proper crossing of two triangles' edges, or a point of their created edge (within
/// `STEP / 2` more, the slack [`HybridMask`] splats a created edge's points with). The mask's
/// test for one pixel, over the triangles given, without its covered-cell refinement and
/// with the whole created edge rather than its points every `STEP`, so it flags every pixel
/// the mask flags and perhaps more (a property test holds it to that). The moving hybrid
/// asks it at each time, over the candidates set up then ([`crate::method::motion`]).
/// `features` is scratch.
pub fn footprint_has_features(
    tris: &[ScreenTriangle],
    centre: DVec2,
    radius: f64,
    features: &mut Vec<(DVec2, f64)>,
) -> bool {
    let r = radius + SLACK;
    let within = |p: DVec2| (p.x - centre.x).abs() <= r && (p.y - centre.y).abs() <= r;
    if tris.iter().any(|t| t.p.iter().any(|&p| within(p))) {
        return true;
    }
    let reach = r + 0.5 * STEP;
    let near = [
        centre.x - reach,
        centre.y - reach,
        centre.x + reach,
        centre.y + reach,
    ];
    let meets = |t: &ScreenTriangle| {
        let b = t.bounds;
        b[0] <= near[2] && near[0] <= b[2] && b[1] <= near[3] && near[1] <= b[3]
    };
    for (k, a) in tris.iter().enumerate().filter(|(_, t)| meets(t)) {
        for b in tris[k + 1..]
            .iter()
            .filter(|t| meets(t) && bounds_overlap(a, t))
        {
            features.clear();
            edge_crossings(a, b, features);
            if features.iter().any(|&(p, _)| within(p)) {
                return true;
            }
            if created_edge(a, b).is_some_and(|(s, e)| segment_meets_box(s, e, near)) {
                return true;
            }
        }
    }
    false
}

/// Whether two triangles' bounds overlap (touching counts).
fn bounds_overlap(a: &ScreenTriangle, b: &ScreenTriangle) -> bool {
    let (p, q) = (a.bounds, b.bounds);
    p[0] <= q[2] && q[0] <= p[2] && p[1] <= q[3] && q[1] <= p[3]
}

/// The points to splat for one pair of triangles, with their extra slack: the proper
/// crossings of their edges, and points along their created edge.
fn pair_features(a: &ScreenTriangle, b: &ScreenTriangle, out: &mut Vec<(DVec2, f64)>) {
    edge_crossings(a, b, out);
    if let Some((s, e)) = created_edge(a, b) {
        let steps = ((e - s).length() / STEP).ceil().max(1.0) as usize;
        for k in 0..=steps {
            out.push((s.lerp(e, k as f64 / steps as f64), 0.5 * STEP));
        }
    }
}

/// The proper crossings of `a`'s edges with `b`'s, each with no extra slack.
fn edge_crossings(a: &ScreenTriangle, b: &ScreenTriangle, out: &mut Vec<(DVec2, f64)>) {
    for ka in 0..3 {
        let (p0, p1) = (a.p[ka], a.p[(ka + 1) % 3]);
        for kb in 0..3 {
            let (q0, q1) = (b.p[kb], b.p[(kb + 1) % 3]);
            if let Some(x) = proper_crossing(p0, p1, q0, q1) {
                out.push((x, 0.0));
            }
        }
    }
}

/// Whether the depth planes of `a` and `c` may be equal somewhere in the box `b`: their
/// difference, affine, takes both signs (or 0) over its corners, up to the rounding of the
/// planes' evaluation ([`crate::setup::DEPTH_BOUND_SLACK`] of their terms). A created edge
/// of the two inside the box needs it.
fn planes_cross_in(a: &ScreenTriangle, c: &ScreenTriangle, b: [f64; 4]) -> bool {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (x, y) in rect_corners(b) {
        let (za, zc) = (a.depth_at(x, y), c.depth_at(x, y));
        let slack = DEPTH_BOUND_SLACK * (1.0 + za.abs() + zc.abs());
        lo = lo.min(za - zc - slack);
        hi = hi.max(za - zc + slack);
    }
    lo <= 0.0 && hi >= 0.0
}

/// Whether the segment `s e` meets the closed box `b` (Liang–Barsky clipping).
fn segment_meets_box(s: DVec2, e: DVec2, b: [f64; 4]) -> bool {
    let d = e - s;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, s.x - b[0]),
        (d.x, b[2] - s.x),
        (-d.y, s.y - b[1]),
        (d.y, b[3] - s.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    t0 <= t1
}

/// Twice the signed area of `(a, b, c)`.
fn orient(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// Where segments `p0p1` and `q0q1` cross at interior points of both; `None` when they do
/// not, touch at an end point (a vertex, splatted already) or are collinear (their overlap
/// ends at vertices).
fn proper_crossing(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2) -> Option<DVec2> {
    let (d0, d1) = (orient(p0, p1, q0), orient(p0, p1, q1));
    let (e0, e1) = (orient(q0, q1, p0), orient(q0, q1, p1));
    let strictly = |u: f64, v: f64| (u < 0.0 && v > 0.0) || (u > 0.0 && v < 0.0);
    if !(strictly(d0, d1) && strictly(e0, e1)) {
        return None;
    }
    // d0 and d1 have opposite signs, so the denominator is nonzero.
    Some(q0 + (q1 - q0) * (d0 / (d0 - d1)))
}

/// The created edge of two triangles whose depth planes cross where they overlap on screen:
/// the segment of the overlap where their depths are equal, or `None`.
fn created_edge(a: &ScreenTriangle, b: &ScreenTriangle) -> Option<(DVec2, DVec2)> {
    let overlap = clip_to_triangle(&a.p, b);
    let g = |p: DVec2| a.depth_at(p.x, p.y) - b.depth_at(p.x, p.y);
    let values: Vec<f64> = overlap.iter().map(|&p| g(p)).collect();
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    if overlap.len() < 3 || lo > 0.0 || hi < 0.0 || (lo == 0.0 && hi == 0.0) {
        return None;
    }
    // The zero line of the affine g meets the convex overlap in one segment: collect its
    // points on the overlap's boundary and keep the two farthest apart.
    let mut pts = Vec::new();
    for k in 0..overlap.len() {
        let (p, q) = (overlap[k], overlap[(k + 1) % overlap.len()]);
        let (gp, gq) = (values[k], values[(k + 1) % overlap.len()]);
        if gp == 0.0 {
            pts.push(p);
        } else if (gp < 0.0) != (gq < 0.0) && gq != 0.0 {
            pts.push(p + (q - p) * (gp / (gp - gq)));
        }
    }
    let first = *pts.first()?;
    let last = pts.iter().copied().max_by(|u, v| {
        u.distance_squared(first)
            .total_cmp(&v.distance_squared(first))
    })?;
    Some((first, last))
}

/// The polygon `poly` clipped to triangle `t` (Sutherland–Hodgman against its three edge
/// equations, each positive inside).
fn clip_to_triangle(poly: &[DVec2], t: &ScreenTriangle) -> Vec<DVec2> {
    let mut cur = poly.to_vec();
    for e in &t.edges {
        let mut next = Vec::with_capacity(cur.len() + 1);
        for k in 0..cur.len() {
            let (p, q) = (cur[k], cur[(k + 1) % cur.len()]);
            let (fp, fq) = (e.eval(p.x, p.y), e.eval(q.x, q.y));
            if fp >= 0.0 {
                next.push(p);
            }
            if (fp >= 0.0) != (fq >= 0.0) {
                next.push(p + (q - p) * (fp / (fp - fq)));
            }
        }
        cur = next;
        if cur.is_empty() {
            break;
        }
    }
    cur
}

/// Per-thread buffers of the hybrid: both estimators'.
#[derive(Debug, Default)]
pub struct Scratch {
    line: line::Scratch,
    analytic: analytic::Scratch,
}

/// The hybrid, pixel by pixel: the analytic value where `mask` flags the pixel, else
/// `line:corrected`'s.
pub struct Hybrid<'a> {
    line: LineEstimator<'a>,
    analytic: Analytic<'a>,
    mask: &'a HybridMask,
}

impl<'a> Hybrid<'a> {
    /// The hybrid over `tris`: `line_grid` binned with margin at least `line:corrected`'s
    /// sample half-length, `analytic_grid` with at least the filter's radius.
    pub fn new(
        tris: &'a [ScreenTriangle],
        (line_grid, analytic_grid): (&'a TriangleGrid, &'a TriangleGrid),
        filter: &'a Filter,
        background: DVec3,
        mask: &'a HybridMask,
    ) -> Self {
        Hybrid {
            line: LineEstimator::new(tris, line_grid, filter, background)
                .with_placement(Placement::Distance),
            analytic: Analytic::new(tris, analytic_grid, filter, background),
            mask,
        }
    }

    /// The same hybrid with at most `cap` pieces per sample in both of its parts
    /// ([`crate::visibility::cap`]).
    pub fn with_cap(self, cap: Option<PieceCap>) -> Self {
        Hybrid {
            line: self.line.with_cap(cap),
            analytic: self.analytic.with_cap(cap),
            ..self
        }
    }
}

impl Estimator for Hybrid<'_> {
    type Scratch = Scratch;
    #[inline]
    fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> DVec3 {
        if self.mask.is_flagged(i, j) {
            self.analytic.pixel(i, j, &mut scratch.analytic)
        } else {
            self.line.pixel(i, j, &mut scratch.line).value
        }
    }
}

#[cfg(test)]
mod tests;
