//! Motion blur (issue 31, the paper's §5 future work; `docs/motion-blur.md`).
//!
//! **The image.** A triangle with `v_end` moves linearly from its vertices `v` at shutter
//! time `t = 0` to `v_end` at `t = 1`, depth included (in pixel space, or in world space
//! under a camera, where the projection makes the screen motion non-linear). The image is the
//! box-shutter average of the filtered image,
//!
//! ```text
//! I(p) = ∫₀¹ ∫∫ f(p − x) L(x, t) dx dt,
//! ```
//!
//! for `L(x, t)` the colour seen at `x` at time `t` ([`crate::scene::Triangle::at`]).
//!
//! **What each estimator does with time.** All of them read one structure, [`Motion`]: the
//! moving scene, each source triangle's screen bounds over the whole shutter (its *swept*
//! box) and a grid of those boxes, so that a pixel's candidates are every triangle that may
//! touch its footprint at any time. At a time `t` a pixel's candidates are set up where they
//! are then ([`Motion::set_up_at`], the static setup of [`crate::setup::Setup`]), and the
//! static estimator evaluates the pixel on them:
//! - [`MovingAnalytic`] integrates the exact static value over `t` by adaptive
//!   Gauss–Kronrod (G7–K15) to [`TIME_TOL`]: the static value is smooth in `t` between
//!   *events* (times where a vertex crosses an edge or the footprint's border, or depth
//!   orders change), where it has kinks, and the bisection closes in on those;
//! - [`MovingLine`] (`line`, `line:corrected`, and `line:N`, `line:corrected:N` fixed or
//!   stochastic) evaluates the paper's two line samples and their blend, or the `N`
//!   directions and their blend ([`DirectedEstimator`]), at stratified times, `M` strata over
//!   the shutter with one jittered time in each ([`time_samples`]);
//! - point sampling gives each sample a time as well as a place ([`shade_at`]; the splat
//!   is the engine's, [`crate::engine::motion`]).
//!
//! **Swept boxes.** In pixel space a point of the triangle at `t` is `(1 − t)·a + t·b` for
//! the same barycentric combination `a` of `v` and `b` of `v_end`, so the triangle stays in
//! the convex hull of its six vertices, and the box of those bounds it. Under a camera whose
//! view depth stays at or beyond the near plane at both ends (it is linear in `t`, so it
//! does throughout), the projection maps that hull to the hull of the six projected
//! vertices (a perspective map keeps segments straight in front of the eye). A triangle that
//! reaches behind the near plane at either end gets the whole plane as its box (the clipped
//! polygon's new vertices can project anywhere).
//!
//! **Pixels nothing moves in.** Where no moving candidate's swept box meets a pixel's
//! footprint, the value is the same at every time and is evaluated once (at `t = ½`).

use crate::accel::TriangleGrid;
use crate::camera::Projection;
use crate::filter::Filter;
use crate::method::analytic::polygon::{bounds, bounds_overlap};
use crate::method::analytic::{self, FilterIntegrator};
use crate::method::line::directions::{DirectedEstimator, Directions};
use crate::method::line::textured::Cells;
use crate::method::line::{self, LineEstimator};
use crate::method::placement::Placement;
use crate::method::{hybrid, Estimator};
use crate::quadrature::gk15_of;
use crate::sample::nearest::shade_point;
use crate::sample::rng::pixel_stream;
use crate::scene::{Scene, Triangle};
use crate::setup::{ScreenTriangle, Setup};
use glam::{DVec2, DVec3};

/// The absolute tolerance of [`MovingAnalytic`]'s integral over the shutter (per colour
/// channel, the G7–K15 difference summed over the panels it keeps; the true error is far
/// smaller, the difference bounding the Gauss estimate's error rather than Kronrod's).
pub const TIME_TOL: f64 = 1e-8;

/// The most bisections of the shutter [`MovingAnalytic`] makes towards one event (2⁻³⁰ of
/// the shutter; an event the rule cannot resolve returns its best estimate).
const MAX_DEPTH: u32 = 30;

/// Salt of the line estimator's time streams, so they are not the point sampler's.
const TIME_SALT: u64 = 0x6d6f_7469_6f6e_2d74;

/// A moving scene prepared for the motion-blur estimators (see the module docs).
#[derive(Debug)]
pub struct Motion {
    scene: Scene,
    margin: f64,
    /// Per source triangle, its screen bounds over the shutter.
    swept: Vec<[f64; 4]>,
    /// Per source triangle, how far (pixels) its projected vertices travel at the most
    /// (infinite where it reaches behind the near plane); 0 for one that stands still.
    travel: Vec<f64>,
    grid: TriangleGrid,
}

impl Motion {
    /// `scene` prepared for motion blur with triangles kept out to `reach` pixels beyond the
    /// image (the frame's), or `None` when nothing in it moves.
    pub fn new(scene: &Scene, reach: f64) -> Option<Motion> {
        if !scene.is_moving() {
            return None;
        }
        let setup = Setup::new(scene, reach);
        let (swept, travel): (Vec<_>, Vec<_>) =
            scene.triangles.iter().map(|t| swept_box(&setup, t)).unzip();
        // The margin covers the longest sample (the reach) and the point sampler's halo
        // samples, which take the clamped cell's list.
        let margin = reach.ceil() + 1.0;
        let grid = TriangleGrid::new(&swept, scene.width, scene.height, margin);
        Some(Motion {
            scene: scene.clone(),
            margin: reach,
            swept,
            travel,
            grid,
        })
    }

    /// The bytes [`Motion::new`] holds for `scene` with `reach`, counted before anything
    /// is built: the scene's copy, each triangle's swept box and travel, and their grid
    /// (4 bytes an entry and a cell).
    pub fn estimate_bytes(scene: &Scene, reach: f64) -> u64 {
        if !scene.is_moving() {
            return 0;
        }
        let setup = Setup::new(scene, reach);
        let boxes = scene.triangles.iter().map(|t| swept_box(&setup, t).0);
        let (w, h) = (scene.width, scene.height);
        let entries = TriangleGrid::entries_of(boxes, w, h, reach.ceil() + 1.0);
        let cells = (w.div_ceil(crate::accel::CELL) * h.div_ceil(crate::accel::CELL)) as u64;
        let n = scene.triangles.len() as u64;
        let per_triangle = std::mem::size_of::<Triangle>() as u64 + 32 + 8;
        n * per_triangle + 4 * (entries + cells + 1)
    }

    /// The moving scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The swept boxes binned: a pixel's list holds every triangle that may reach its
    /// footprint at any time.
    pub fn grid(&self) -> &TriangleGrid {
        &self.grid
    }

    /// The setup of the scene's triangles (as the frame's).
    pub fn setup(&self) -> Setup<'_> {
        Setup::new(&self.scene, self.margin)
    }

    /// Source triangle `k`'s screen bounds over the shutter.
    pub fn swept(&self, k: u32) -> &[f64; 4] {
        &self.swept[k as usize]
    }

    /// The screen triangles of `candidates` (source indices) where they are at time `t`,
    /// into `out` (cleared), in candidate order; only those whose box meets one of the
    /// `probes` (boxes `[x0, y0, x1, y1]`, touching counts) over the shutter, and in pixel
    /// space at `t` (a candidate that misses every probe cannot matter there).
    pub fn set_up_at(
        &self,
        setup: &Setup<'_>,
        t: f64,
        candidates: &[u32],
        probes: &[[f64; 4]],
        out: &mut Vec<ScreenTriangle>,
    ) {
        out.clear();
        let pixel_space = setup.camera().is_none();
        let meets_any = |b: &[f64; 4]| probes.iter().any(|&p| meets(b, p));
        for &k in candidates {
            if !meets_any(self.swept(k)) {
                continue;
            }
            let tri = &self.scene.triangles[k as usize];
            let v = tri.vertices_at(t);
            // In pixel space the triangle at `t` lies in its vertices' box: one that misses
            // every probe is not set up (most of a turning starburst's candidates, at most
            // times).
            if pixel_space && !meets_any(&vertex_box(&v)) {
                continue;
            }
            setup.triangle_at(k, tri, &v, out);
        }
    }

    /// How far, in pixels, the candidates that move and whose swept boxes meet `rect` travel
    /// at the most over the shutter; 0 where none does (the pixel's value is then the same
    /// at every time).
    pub fn travel_in(&self, candidates: &[u32], rect: [f64; 4]) -> f64 {
        candidates
            .iter()
            .filter(|&&k| self.travel[k as usize] > 0.0 && meets(self.swept(k), rect))
            .map(|&k| self.travel[k as usize])
            .fold(0.0, f64::max)
    }
}

/// Whether boxes `a` and `b` (`[x0, y0, x1, y1]`) meet (touching counts).
fn meets(a: &[f64; 4], b: [f64; 4]) -> bool {
    bounds_overlap(a, &b)
}

/// The box of three pixel-space vertices.
fn vertex_box(v: &[DVec3; 3]) -> [f64; 4] {
    bounds(&v.map(|p| p.truncate()))
}

/// A triangle's screen bounds over the shutter and how far its vertices travel (see the
/// module docs).
fn swept_box(setup: &Setup<'_>, tri: &Triangle) -> ([f64; 4], f64) {
    let ends = [tri.v, tri.vertices_at(1.0)];
    let projected: Option<Vec<DVec2>> = match setup.camera() {
        None => Some(ends.iter().flatten().map(|p| p.truncate()).collect()),
        Some(cam) => {
            let view: Vec<DVec3> = ends.iter().flatten().map(|&p| cam.to_view(p)).collect();
            // An orthographic projection is affine: the hull's image is the hull of the
            // images, clipped or not.
            let affine = matches!(cam.projection, Projection::Orthographic { .. });
            (affine || view.iter().all(|v| v.z >= cam.near()))
                .then(|| view.iter().map(|&v| cam.project(v).truncate()).collect())
        }
    };
    let Some(p) = projected else {
        let everywhere = [
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::INFINITY,
        ];
        return (everywhere, if tri.moves() { f64::INFINITY } else { 0.0 });
    };
    let b = bounds(&p);
    let travel = if tri.moves() {
        (0..3)
            .map(|k| (p[k + 3] - p[k]).length())
            .fold(0.0, f64::max)
    } else {
        0.0
    };
    (b, travel)
}

/// The footprint square `centre ± r`.
fn square(centre: DVec2, r: f64) -> [f64; 4] {
    [centre.x - r, centre.y - r, centre.x + r, centre.y + r]
}

/// `∫₀¹ f(t) dt` by adaptive G7–K15 to the absolute tolerance `tol` (per channel).
pub fn integrate_time(f: &mut impl FnMut(f64) -> DVec3, tol: f64) -> DVec3 {
    fn rec(f: &mut impl FnMut(f64) -> DVec3, a: f64, b: f64, tol: f64, depth: u32) -> DVec3 {
        let (k, diff) = gk15_of(f, a, b);
        if diff.abs().max_element() <= tol || depth >= MAX_DEPTH {
            return k;
        }
        let m = 0.5 * (a + b);
        rec(f, a, m, 0.5 * tol, depth + 1) + rec(f, m, b, 0.5 * tol, depth + 1)
    }
    rec(f, 0.0, 1.0, tol, 0)
}

/// Per-thread buffers of the moving estimators.
#[derive(Debug, Default)]
pub struct Scratch {
    tris: Vec<ScreenTriangle>,
    all: Vec<u32>,
    analytic: analytic::Scratch,
    line: line::Scratch,
    features: Vec<(DVec2, f64)>,
}

impl Scratch {
    /// `0..n`, the candidates of a list of `n` screen triangles set up at one time.
    fn indices(&mut self) -> Vec<u32> {
        let mut all = std::mem::take(&mut self.all);
        all.clear();
        all.extend(0..self.tris.len() as u32);
        all
    }
}

/// The exact space-time integral (`analytic` on a moving scene; see the module docs).
pub struct MovingAnalytic<'a> {
    motion: &'a Motion,
    setup: Setup<'a>,
    integrator: FilterIntegrator,
    background: DVec3,
}

impl<'a> MovingAnalytic<'a> {
    /// The estimator over `motion` with `filter`.
    pub fn new(motion: &'a Motion, filter: &Filter) -> Self {
        MovingAnalytic {
            motion,
            setup: motion.setup(),
            integrator: FilterIntegrator::new(filter),
            background: motion.scene.background,
        }
    }

    /// The exact static value of pixel `centre` at time `t` over `candidates`.
    fn at(&self, t: f64, centre: DVec2, candidates: &[u32], scratch: &mut Scratch) -> DVec3 {
        let rect = square(centre, self.integrator.radius());
        self.motion
            .set_up_at(&self.setup, t, candidates, &[rect], &mut scratch.tris);
        let n = scratch.tris.len() as u32;
        analytic::filter_triangles(
            &scratch.tris,
            0..n,
            centre,
            &self.integrator,
            self.background,
            &mut scratch.analytic,
        )
    }
}

impl Estimator for MovingAnalytic<'_> {
    type Scratch = Scratch;
    fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> DVec3 {
        let centre = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
        let candidates = self.motion.grid.candidates(i, j);
        let rect = square(centre, self.integrator.radius());
        if self.motion.travel_in(candidates, rect) == 0.0 {
            return self.at(0.5, centre, candidates, scratch);
        }
        integrate_time(&mut |t| self.at(t, centre, candidates, scratch), TIME_TOL)
    }
}

/// Time strata of a line-sampled pixel whose moving candidates travel `travel` pixels at
/// the most: one per half pixel of travel, at least 4 and at most 64 (a sample's value
/// changes on the time scale a boundary takes to cross it; fewer strata than that show as
/// noise, never as ghost copies, since every pixel draws its own times).
pub fn time_samples(travel: f64) -> u32 {
    if !travel.is_finite() {
        return 64;
    }
    ((2.0 * travel).ceil() as u32).clamp(4, 64)
}

/// What a moving line-sampled pixel evaluates at each of its times: the static method's
/// value over the candidates set up then.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LineSamples {
    /// The paper's two samples and blend (`line`, `line:corrected`).
    Pair,
    /// `N` directions blended by [`crate::blend::blend_many`] (`line:4`, …), as the static
    /// `line:N` has them.
    Directed(Directions),
    /// `line:hybrid`: the exact static value where the footprint holds a vertex or a crossing
    /// at that time ([`hybrid::footprint_has_features`]), else `line:corrected`'s pair.
    Hybrid,
}

/// Line sampling on a moving scene: the paper's two samples and blend, `N` directions
/// ([`DirectedEstimator`], `line:4`) or the hybrid, at stratified times (see the module
/// docs).
pub struct MovingLine<'a> {
    motion: &'a Motion,
    setup: Setup<'a>,
    filter: &'a Filter,
    placement: Placement,
    samples: LineSamples,
    /// The exact integrator of the hybrid's flagged pixels (a few constants of the filter,
    /// built whatever `samples` is).
    integrator: FilterIntegrator,
    cells: Cells,
    /// An empty grid for the static estimator, which is handed its candidates.
    no_grid: TriangleGrid,
    seed: u64,
}

impl<'a> MovingLine<'a> {
    /// The estimator over `motion` with `filter`, boundaries placed by `placement`
    /// (`Distance` for the hybrid), evaluating `samples`, its times drawn from streams seeded
    /// by `seed` (which orients stochastic directions too, as in the static case).
    pub fn new(
        motion: &'a Motion,
        filter: &'a Filter,
        placement: Placement,
        samples: LineSamples,
        seed: u64,
    ) -> Self {
        MovingLine {
            motion,
            setup: motion.setup(),
            filter,
            placement,
            samples,
            integrator: FilterIntegrator::new(filter),
            cells: Cells::new(filter),
            no_grid: TriangleGrid::empty(),
            seed,
        }
    }

    /// The static line-sampled value of pixel `(i, j)` at time `t`.
    fn at(&self, t: f64, (i, j): (u32, u32), candidates: &[u32], scratch: &mut Scratch) -> DVec3 {
        let centre = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
        // Only a triangle that meets one of the two samples can matter to them
        // ([`crate::sample::line::LineSample::may_hit`] on the same box), so the probes are
        // the samples themselves rather than the square they span: a candidate the pixel's
        // cross misses is not set up (the image is the same bits; half the set-ups on `spin`).
        // `N` directions at any angle: the square the samples span; the hybrid: the square
        // that holds both its samples and its footprint box with the features' reach.
        let r = self.half_length();
        let cross = [
            [centre.x - r, centre.y, centre.x + r, centre.y],
            [centre.x, centre.y - r, centre.x, centre.y + r],
        ];
        let reach = r.max(self.filter.radius() + hybrid::SLACK + hybrid::STEP);
        let probes: &[[f64; 4]] = match self.samples {
            LineSamples::Pair => &cross,
            LineSamples::Directed(_) => &[square(centre, r)],
            LineSamples::Hybrid => &[square(centre, reach)],
        };
        self.motion
            .set_up_at(&self.setup, t, candidates, probes, &mut scratch.tris);
        let all = scratch.indices();
        let bg = self.motion.scene.background;
        let line =
            LineEstimator::with_cells(&scratch.tris, &self.no_grid, self.filter, bg, self.cells)
                .with_placement(self.placement);
        let value = match self.samples {
            LineSamples::Directed(d) => {
                DirectedEstimator::new(line, d, self.seed).pixel_of(i, j, &all, &mut scratch.line)
            }
            LineSamples::Hybrid
                if hybrid::footprint_has_features(
                    &scratch.tris,
                    centre,
                    self.filter.radius(),
                    &mut scratch.features,
                ) =>
            {
                let n = scratch.tris.len() as u32;
                analytic::filter_triangles(
                    &scratch.tris,
                    0..n,
                    centre,
                    &self.integrator,
                    bg,
                    &mut scratch.analytic,
                )
            }
            LineSamples::Pair | LineSamples::Hybrid => {
                line.pixel_of(i, j, &all, &mut scratch.line).value
            }
        };
        scratch.all = all;
        value
    }

    fn half_length(&self) -> f64 {
        self.placement.sample_half_length(self.filter.radius())
    }
}

impl Estimator for MovingLine<'_> {
    type Scratch = Scratch;
    fn pixel(&self, i: u32, j: u32, scratch: &mut Scratch) -> DVec3 {
        let centre = DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
        let candidates = self.motion.grid.candidates(i, j);
        let travel = self
            .motion
            .travel_in(candidates, square(centre, self.half_length()));
        if travel == 0.0 {
            return self.at(0.5, (i, j), candidates, scratch);
        }
        let m = time_samples(travel);
        let mut rng = pixel_stream(self.seed ^ TIME_SALT, i as i64, j as i64);
        let mut sum = DVec3::ZERO;
        for k in 0..m {
            let t = (k as f64 + rng.next_f64()) / m as f64;
            sum += self.at(t, (i, j), candidates, scratch);
        }
        sum / m as f64
    }
}

/// The colour seen at `(x, y)` at time `t` ([`shade_point`] over the candidates set up
/// where they are then), over `motion`'s background.
pub fn shade_at(
    motion: &Motion,
    setup: &Setup<'_>,
    (x, y, t): (f64, f64, f64),
    candidates: &[u32],
    tris: &mut Vec<ScreenTriangle>,
) -> DVec3 {
    motion.set_up_at(setup, t, candidates, &[[x, y, x, y]], tris);
    let n = tris.len() as u32;
    shade_point(tris, 0..n, x, y, motion.scene.background)
}

#[cfg(test)]
mod tests;
