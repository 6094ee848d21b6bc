//! Exact analytic antialiasing: the filter integrated over the visible parts of the
//! triangles (the ground truth that line sampling and point sampling are measured against;
//! Jones & Perry §1, `I_f(p) = ∫∫ I(x) f(p − x) dx`).
//!
//! For pixel `(i, j)` with centre `c`:
//! 1. **Visibility by clipping** ([`visible`]): the candidate triangles of the pixel's grid
//!    cell are clipped to the footprint square `c + [−R, R]²`, and each triangle's visible
//!    part is found by subtracting, for every other triangle, the convex region where that
//!    one is in front (Catmull-style front-to-back polygon subtraction that needs no depth
//!    order). Interpenetrating triangles are **split along their intersection**, never
//!    refused. The result is a set of disjoint convex polygons per visible triangle.
//! 2. **The filter integral per polygon** ([`FilterIntegrator`]): `∫∫ f`, `∫∫ x f`,
//!    `∫∫ y f` (pixel-local coordinates). For the radially truncated Gaussian
//!    ([`radial`]): wedges about the pixel centre, each a 1D integral split where its edge
//!    meets the support circle, the smooth remainder by adaptive Gauss–Kronrod to 1e-13,
//!    the first moments in closed form (erf) by Green's theorem. For separable
//!    piecewise-polynomial filters ([`separable_integral`]): Green's theorem along the edges cut at
//!    the profile's knots, Gauss–Legendre exact for the polynomial integrand.
//! 3. **Colour.** A triangle's colour is affine, `c(x) = c₀ + c_x·x + c_y·y` about the pixel
//!    centre, so `∫∫ c f = c₀∫∫f + c_x∫∫x f + c_y∫∫y f` is exact too (first moments are only
//!    computed for triangles whose colour is not flat). The background fills the rest:
//!    `background·(1 − Σ ∫∫f)`, the filter integrating to exactly 1 over its footprint.
//! 4. **Textures.** A textured triangle's `c·T` is not affine: the texture at the pixel
//!    centre times the exact moments, plus the deviation from it by a quadrature fine in
//!    level-0 texels ([`textured`]): converged, not exact.
//!
//! **Error.** Separable filters: exact up to rounding (~1e-15). Gaussian: at most
//! [`radial::WEDGE_TOL`] (1e-13) per visible polygon edge plus rounding. The clipping
//! tolerance ([`polygon`]) adds at most ~1e-11. Measured against independent numerical 2D
//! integration in `tests.rs` (numbers in `docs/analytic.md`): max abs error 2.4e-15 over
//! every filter and case (asserted below 1e-10; the bar is 1e-6).
//!
//! **Cost.** Per pixel `O(n²)` convex subtractions for the `n` triangles touching the
//! footprint, plus per visible polygon edge one quadrature (Gaussian, typically 15–60
//! evaluations of `exp`) or a few Gauss–Legendre points per knot cell (separable).

pub mod polygon;
pub mod radial;
pub mod separable_integral;
pub mod textured;
pub mod visible;

#[cfg(test)]
mod tests;

use crate::accel::{TriangleGrid, CELL};
use crate::filter::Filter;
use crate::method::{Estimator, Method, MethodInfo};
use crate::setup::ScreenTriangle;
use crate::visibility::cap::{self, PieceCap};
use crate::visibility::region;
use glam::{DVec2, DVec3};
use radial::RadialGaussian;
use separable_integral::SeparableIntegral;

/// Exact integrals of one filter over convex polygons.
#[derive(Clone, Debug)]
pub enum FilterIntegrator {
    /// The radially truncated Gaussian.
    Radial(RadialGaussian),
    /// A separable piecewise-polynomial filter.
    Separable(SeparableIntegral),
}

/// The registry entry.
pub const INFO: MethodInfo = MethodInfo {
    name: "analytic",
    syntax: "analytic",
    about: "the exact filter integral over the visible parts of the triangles (the reference)",
    parse: |s| crate::method::exactly(s, "analytic", Method::Analytic),
};

impl FilterIntegrator {
    /// The integrator for `filter`: every filter of the closed set has an exact integral
    /// (the radial Gaussian's wedges, or Green's theorem for a separable profile).
    pub fn new(filter: &Filter) -> Self {
        match filter {
            Filter::Gaussian(g) => FilterIntegrator::Radial(RadialGaussian::new(g)),
            Filter::Separable(s) => {
                FilterIntegrator::Separable(SeparableIntegral::new(s.profile()))
            }
        }
    }

    /// Support half-width R.
    pub fn radius(&self) -> f64 {
        match self {
            FilterIntegrator::Radial(g) => g.radius(),
            FilterIntegrator::Separable(s) => s.radius(),
        }
    }

    /// The filter's value `f(x, y)` at a pixel-local point (for the textured quadrature).
    pub fn evaluate(&self, x: f64, y: f64) -> f64 {
        match self {
            FilterIntegrator::Radial(g) => g.evaluate(x, y),
            FilterIntegrator::Separable(s) => s.evaluate(x, y),
        }
    }

    /// `[∫∫f, ∫∫x f, ∫∫y f]` over the positively oriented convex polygon `p` in
    /// pixel-local coordinates, inside the footprint square; the first moments only when
    /// `first` (else 0).
    pub fn moments(&self, p: &[DVec2], first: bool) -> [f64; 3] {
        match self {
            FilterIntegrator::Radial(g) => g.moments(p, first),
            FilterIntegrator::Separable(s) => s.moments(p, first),
        }
    }
}

/// Per-thread buffers.
#[derive(Debug, Default)]
pub struct Scratch {
    visible: visible::Scratch,
    cells: textured::CellScratch,
    /// The candidates that may be seen in the footprint ([`Analytic::pixel`]).
    seen: Vec<u32>,
    /// Per grid cell of the current row of cells, those that may be seen in its pixels'
    /// footprints (rows of pixels come one after another, each crossing the same cells).
    /// (`None` inside: not yet computed; `Some(None)`: the cell is not covered, and its
    /// pixels take the grid's list as it is.)
    cells_seen: Vec<Option<Option<Vec<u32>>>>,
    /// The row of cells they are for.
    cell_row: Option<u32>,
    /// The piece cap's selection ([`cap::nearest_triangles`]).
    least: cap::Least,
}

/// The filtered value at `centre` of the scene made of `tris[k]` for `k` in `candidates`
/// over `background`: the exact filter integral over the visible parts. `candidates` must
/// include every triangle that touches the footprint (others are skipped cheaply).
pub fn filter_triangles(
    tris: &[ScreenTriangle],
    candidates: impl IntoIterator<Item = u32>,
    centre: DVec2,
    integrator: &FilterIntegrator,
    background: DVec3,
    scratch: &mut Scratch,
) -> DVec3 {
    filter_triangles_with(tris, candidates, centre, integrator, background, 1, scratch)
}

/// [`filter_triangles`] with the textured quadrature's panels multiplied by `refine` (1
/// there; more to measure its convergence, [`textured`]).
pub fn filter_triangles_with(
    tris: &[ScreenTriangle],
    candidates: impl IntoIterator<Item = u32>,
    centre: DVec2,
    integrator: &FilterIntegrator,
    background: DVec3,
    refine: u32,
    scratch: &mut Scratch,
) -> DVec3 {
    let mut value = DVec3::ZERO;
    let mut covered = 0.0;
    let radius = integrator.radius();
    let cells = &mut scratch.cells;
    visible::visible_regions(
        tris,
        candidates,
        centre,
        radius,
        &mut scratch.visible,
        |idx, pieces| {
            let t = &tris[idx as usize];
            let first = !t.color.is_flat();
            let mut m = [0.0; 3];
            for p in pieces.iter() {
                let q = integrator.moments(p, first);
                m[0] += q[0];
                m[1] += q[1];
                m[2] += q[2];
            }
            let c0 = t.color.at(centre.x, centre.y);
            match t.tex.as_deref() {
                None => {
                    value += c0 * m[0];
                    if first {
                        value += t.color.dx * m[1] + t.color.dy * m[2];
                    }
                }
                Some(tex) => {
                    // The texture at the centre times the exact part, plus the deviation
                    // from it by quadrature (`textured`).
                    let anchor = tex.sample(centre.x, centre.y);
                    value += (c0 * anchor) * m[0];
                    if first {
                        value += (t.color.dx * anchor) * m[1] + (t.color.dy * anchor) * m[2];
                    }
                    for p in pieces.iter() {
                        value += textured::deviation(
                            p, centre, &t.color, tex, anchor, integrator, refine, cells,
                        );
                    }
                }
            }
            covered += m[0];
        },
    );
    value + background * (1.0 - covered)
}

/// The analytic method over a prepared scene.
pub struct Analytic<'a> {
    tris: &'a [ScreenTriangle],
    grid: &'a TriangleGrid,
    integrator: FilterIntegrator,
    background: DVec3,
    /// The most triangles a footprint keeps ([`cap`]); `None`: all (exact).
    cap: Option<PieceCap>,
}

impl<'a> Analytic<'a> {
    /// The estimator over `tris`, binned in `grid` with margin at least the filter's radius.
    pub fn new(
        tris: &'a [ScreenTriangle],
        grid: &'a TriangleGrid,
        filter: &Filter,
        background: DVec3,
    ) -> Self {
        Analytic {
            tris,
            grid,
            integrator: FilterIntegrator::new(filter),
            background,
            cap: None,
        }
    }

    /// The same estimator with at most `cap` triangles kept per footprint, the nearest
    /// ([`cap::nearest_triangles`]); `None` keeps all (exact).
    pub fn with_cap(self, cap: Option<PieceCap>) -> Self {
        Analytic { cap, ..self }
    }

    /// The exact value of pixel `(i, j)`.
    ///
    /// Where many triangles may touch the footprint, those hidden in the whole of its
    /// square by a triangle that contains it are left out first
    /// ([`crate::visibility::region`]; issue 30's deep scenes, where the clipping is
    /// quadratic in the candidates). The visible parts are the same; the polygons they are
    /// cut into may differ, so the value may differ by the rounding of their moments.
    pub fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> DVec3 {
        let centre = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
        let candidates = self.grid.candidates(i, j);
        let r = self.integrator.radius();
        let square = [centre.x - r, centre.y - r, centre.x + r, centre.y + r];
        let mut seen = std::mem::take(&mut scratch.seen);
        let culled = self.cull_into(i, j, candidates, square, scratch, &mut seen);
        let value = match self.cap {
            None if culled => self.value_of(&seen, centre, scratch),
            None => self.value_of(candidates, centre, scratch),
            Some(cap) => {
                if !culled {
                    seen.clear();
                    seen.extend_from_slice(candidates);
                }
                if seen.len() > cap.get() {
                    cap::nearest_triangles(self.tris, &mut seen, square, cap, &mut scratch.least);
                }
                self.value_of(&seen, centre, scratch)
            }
        };
        scratch.seen = seen;
        value
    }

    /// The candidates of pixel `(i, j)` that may be seen in its footprint's `square`, into
    /// `seen`; `false` (and `seen` untouched) where they are the grid's list as it is (few
    /// candidates, or a cell that nothing covers).
    fn cull_into(
        &self,
        i: u32,
        j: u32,
        candidates: &[u32],
        square: [f64; 4],
        scratch: &mut Scratch,
        seen: &mut Vec<u32>,
    ) -> bool {
        if candidates.len() < region::MIN_CANDIDATES {
            return false;
        }
        let r = self.integrator.radius();
        // First for the grid cell's pixels together (their candidates are the cell's; what
        // is hidden in all their footprints is hidden in each), kept for the next pixel of
        // the same cell: a function of the cell alone, so the values do not depend on the
        // order in which pixels come.
        let (ci, cj) = (i / CELL, j / CELL);
        if scratch.cell_row != Some(cj) {
            scratch.cells_seen.iter_mut().for_each(|c| *c = None);
            scratch.cell_row = Some(cj);
        }
        if scratch.cells_seen.len() <= ci as usize {
            scratch.cells_seen.resize(ci as usize + 1, None);
        }
        let cell_seen = scratch.cells_seen[ci as usize].get_or_insert_with(|| {
            let (x0, y0) = ((ci * CELL) as f64 + 0.5, (cj * CELL) as f64 + 0.5);
            let far = (CELL - 1) as f64;
            let cell_box = [x0 - r, y0 - r, x0 + far + r, y0 + far + r];
            let mut out = Vec::new();
            // An uncovered cell (thin triangles, a silhouette) keeps its list as it is.
            region::visible_candidates(self.tris, candidates, cell_box, &mut out).then_some(out)
        });
        let Some(cell_seen) = cell_seen else {
            return false;
        };
        region::visible_candidates(self.tris, cell_seen, square, seen);
        true
    }

    /// [`filter_triangles`] of `candidates` about `centre`.
    fn value_of(&self, candidates: &[u32], centre: DVec2, scratch: &mut Scratch) -> DVec3 {
        filter_triangles(
            self.tris,
            candidates.iter().copied(),
            centre,
            &self.integrator,
            self.background,
            scratch,
        )
    }
}

impl Estimator for Analytic<'_> {
    type Scratch = Scratch;
    #[inline]
    fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> DVec3 {
        Analytic::pixel(self, i, j, scratch)
    }
}
