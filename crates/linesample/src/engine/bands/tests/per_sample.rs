//! The first point-sampling engine, kept as the reference the fast one must equal bit for
//! bit: each sample on its own, shaded by [`shade_point`] against its source pixel's grid
//! cell, then splatted. Used by the tests only.

use crate::accel::TriangleGrid;
use crate::engine::bands::{grid_margin, Accum, PointEngine, Supersampler};
use crate::filter::Filter;
use crate::sample::nearest::shade_point;
use crate::sample::rng::pixel_stream;
use crate::sample::stratified::{for_each_sample, Sampler};
use crate::scene::Scene;
use crate::setup::{prepare, ScreenTriangle};

/// Runs `f` with the bands engine of `scene` under `filter` (`spp` samples of `sampler`,
/// `seed`) and the screen triangles it renders: the setup every identity test starts from
/// (the engine borrows the triangles and its grid, hence the callback).
pub(super) fn with_engine<R>(
    scene: &Scene,
    filter: &Filter,
    (spp, sampler, seed): (u32, Sampler, u64),
    f: impl FnOnce(&PointEngine<'_>, &[ScreenTriangle]) -> R,
) -> R {
    let tris = prepare(scene, filter.radius());
    let (w, h) = (scene.width, scene.height);
    let grid = TriangleGrid::new(&tris, w, h, grid_margin(filter.radius()));
    let engine = PointEngine::new(&Supersampler {
        tris: &tris,
        grid: &grid,
        filter,
        background: scene.background,
        size: (w, h),
        spp,
        sampler,
        seed,
    });
    f(&engine, &tris)
}

/// The sums of rows `j0 .. j0 + rows`, one sample at a time (the engine before tiling).
pub(super) fn accumulate(e: &PointEngine<'_>, j0: u32, rows: u32) -> Vec<Accum> {
    let w = e.width as usize;
    let mut acc = vec![Accum::default(); rows as usize * w];
    let (h, r) = (e.halo, e.filter.radius());
    let (j0i, j1i) = (j0 as i64, (j0 + rows) as i64);
    for sj in j0i - h..j1i + h {
        for si in -h..e.width as i64 + h {
            let candidates = e.grid.candidates(
                si.clamp(0, e.width as i64 - 1) as u32,
                sj.clamp(0, e.height as i64 - 1) as u32,
            );
            let own = (si >= 0 && si < e.width as i64 && sj >= j0i && sj < j1i)
                .then(|| (sj - j0i) as usize * w + si as usize);
            let mut rng = pixel_stream(e.seed, si, sj);
            for_each_sample(e.sampler, e.spp, &mut rng, |u, v| {
                let (x, y) = (si as f64 + u, sj as f64 + v);
                // Output pixels whose centre (i + ½, j + ½) is within R of the sample.
                let i_lo = ((x - 0.5 - r).ceil() as i64).max(0);
                let i_hi = ((x - 0.5 + r).floor() as i64).min(e.width as i64 - 1);
                let j_lo = ((y - 0.5 - r).ceil() as i64).max(j0i);
                let j_hi = ((y - 0.5 + r).floor() as i64).min(j1i - 1);
                if (i_lo > i_hi || j_lo > j_hi) && own.is_none() {
                    return; // reaches no pixel of this band: no need to shade it
                }
                let c = shade_point(e.tris, candidates.iter().copied(), x, y, e.background);
                if let Some(k) = own {
                    acc[k].own += c;
                }
                for j in j_lo..=j_hi {
                    let dy = y - (j as f64 + 0.5);
                    let row = (j - j0i) as usize * w;
                    for i in i_lo..=i_hi {
                        let wgt = e.filter.evaluate(x - (i as f64 + 0.5), dy);
                        if wgt != 0.0 {
                            let a = &mut acc[row + i as usize];
                            a.sum += c * wgt;
                            a.weight += wgt;
                        }
                    }
                }
            });
        }
    }
    acc
}
