//! Helpers shared by the unit tests: independent numerical integrals of filters, small
//! scenes, thread pools.

use crate::filter::{Filter, Support};
use crate::quadrature::integrate;
use crate::scene::{Scene, SceneDesc, TriangleDesc};

/// A validated 2D scene of `triangles` on a dark purple background (distinct from black and
/// white, so that background pixels show), `None` if it does not validate.
pub fn scene_2d(triangles: Vec<TriangleDesc>, width: u32, height: u32) -> Option<Scene> {
    SceneDesc::screen(width, height, [0.05, 0.0, 0.1], triangles)
        .validate()
        .ok()
}

/// Runs `f` on a fresh rayon pool of `threads` threads.
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// `∫∫_{x ≤ t} f(x, y)` over the support, from `evaluate` alone (not from the marginal).
pub fn mass_left_of(f: &Filter, t: f64) -> f64 {
    let r = f.radius();
    let t = t.clamp(-r, r);
    let inner = |x: f64| {
        let h = match f.support() {
            Support::Disk => (r * r - x * x).max(0.0).sqrt(),
            Support::Square => r,
        };
        // Split at ±R/2 and 0 (the knots of every built-in profile) so that each panel
        // integrates one polynomial piece or a smooth function.
        let mut knots: Vec<f64> = vec![-h, h];
        for k in [-0.5 * r, 0.0, 0.5 * r] {
            if k > -h && k < h {
                knots.push(k);
            }
        }
        knots.sort_by(f64::total_cmp);
        knots
            .windows(2)
            .map(|w| integrate(&|y| f.evaluate(x, y), w[0], w[1], 1e-14))
            .sum::<f64>()
    };
    let mut knots = vec![-r, t];
    for k in [-1.0, -0.5, 0.0, 0.5, 1.0] {
        let k = k * r;
        if k > -r && k < t {
            knots.push(k);
        }
    }
    knots.sort_by(f64::total_cmp);
    knots
        .windows(2)
        .map(|w| integrate(&inner, w[0], w[1], 1e-12))
        .sum()
}
