//! The quality–cost frontier (issue 16): every method's RMSE against `analytic` beside its
//! render time, on a few scenes, in one run (`linesample frontier`).
//!
//! **Cases** ([`cases`]): the paper's Fig. 5 (starburst, 256²) and Fig. 6 (comb, 128×112),
//! a dense random scene (`builtin:random`, 2·10⁴ thin triangles at 1024²), the
//! tessellated torus of [`crate::torus`] (256²), and three real meshes of [`crate::meshes`]
//! at 256² (issue 29): `smooth-torus` (Gouraud-shaded by a headlight, 4 096 triangles),
//! `scanned` (a sphere of about 4 700 triangles, most of them slivers, smooth-shaded) and
//! `textured-torus` (the smooth torus times a bilinear noise texture) and `textured-box` (a
//! cube of 12 triangles, each face 64² bilinear noise), and two deep scenes
//! at 256² (issue 30): `deep` (the `deep` built-in, 4 000 triangles, ~500 over each point)
//! and `boxes` (333 boxes seen through each other in 3D), and four moving scenes blurred over
//! the shutter (issue 31, `docs/motion-blur.md`): `spin` (96²), `slide` (48×42), `swap`
//! (64²) and `moving-cube` ([`crate::meshes::moving_cube`], 96², a mesh under a camera);
//! each size is scaled by `scale` (the deep scene's triangles keep their count). Sized so
//! that `analytic`, the reference, renders each in at most about 20 s on one thread of the
//! bench machine (measured on a shared 2-core machine, release build: 1.1 s, 1.0 s, 21 s;
//! the moving ones 13–17 s, 36 s, 1.2–1.7 s and 8–11 s in two frontier runs: the exact
//! space-time integral's cost grows with the events in a footprint, and `slide` has many,
//! so it is the one case above 20 s).
//!
//! **Methods** ([`default_methods`]): method strings of the registry
//! ([`linesample::method::METHODS`]; parsed by `Method::from_str`, so `--methods` takes any
//! of them): regular, point:N stratified and random for N = 4 … 1024, line with 2, 4 and 8
//! directions fixed and stochastic, line:corrected with 2 and 4, every other registered
//! method under its own name (analytic, and those added later) — each on its default engine.
//!
//! **Measurement.** The reference is rendered once per case (on the same pool, timed). Then
//! `runs` rounds each render every method once, the order turning by one method a round
//! (as [`crate::timing::time_rounds`] does); a method's time is the median of its rounds and
//! its RMSE ([`linesample::metrics::rmse`], linear light) that of its last image (the image
//! does not change from round to round: stochastic methods are seeded, seed 0), and so its
//! largest absolute error.

use crate::suite::{RealMesh, Source};
use crate::timing::median;
use crate::torus;
use crate::BenchError;
use linesample::builtin::BuiltinOptions;
use linesample::method::METHODS;
use linesample::{metrics, Method, RenderOptions, Scene};
use std::time::Instant;

/// One scene of the frontier.
#[derive(Clone, Debug)]
pub struct FrontierCase {
    /// Name shown and selected with `--scenes`.
    pub name: &'static str,
    /// Its scene.
    pub source: Source,
}

impl FrontierCase {
    /// The scene, validated.
    pub fn scene(&self) -> Result<Scene, BenchError> {
        self.source.scene(self.name)
    }

    /// Its image's width and height, known before the scene is made.
    pub fn size(&self) -> (u32, u32) {
        match &self.source {
            Source::Builtin(_, o) => (o.width.unwrap_or(1), o.height.unwrap_or(1)),
            Source::Torus { width, height, .. } => (*width, *height),
            Source::Mesh(_, side) | Source::Boxes { size: side, .. } | Source::MovingCube(side) => {
                (*side, *side)
            }
        }
    }
}

/// The frontier's cases with every size multiplied by `scale` (at least 1 pixel).
pub fn cases(scale: f64) -> Vec<FrontierCase> {
    let px = |n: u32| ((n as f64 * scale).round() as u32).max(1);
    let sized = |w: u32, h: u32, count: Option<u32>| BuiltinOptions {
        width: Some(px(w)),
        height: Some(px(h)),
        count,
        ..Default::default()
    };
    vec![
        FrontierCase {
            name: "fig5",
            source: Source::Builtin("starburst", sized(256, 256, None)),
        },
        FrontierCase {
            name: "fig6",
            source: Source::Builtin("comb", sized(128, 112, None)),
        },
        FrontierCase {
            name: "dense",
            source: Source::Builtin("random", sized(1024, 1024, Some(DENSE_TRIANGLES))),
        },
        FrontierCase {
            name: "torus",
            source: Source::Torus {
                width: px(256),
                height: px(256),
                major: torus::MAJOR,
                minor: torus::MINOR,
            },
        },
        FrontierCase {
            name: "smooth-torus",
            source: Source::Mesh(RealMesh::SmoothTorus, px(256)),
        },
        FrontierCase {
            name: "scanned",
            source: Source::Mesh(RealMesh::ScannedSphere, px(256)),
        },
        FrontierCase {
            name: "textured-torus",
            source: Source::Mesh(RealMesh::TexturedTorus, px(256)),
        },
        FrontierCase {
            name: "textured-box",
            source: Source::Mesh(RealMesh::TexturedBox, px(256)),
        },
        // Deep scenes (issue 30): most of what a pixel covers is hidden.
        FrontierCase {
            name: "deep",
            source: Source::Builtin("deep", sized(256, 256, Some(DEEP_TRIANGLES))),
        },
        FrontierCase {
            name: "boxes",
            source: Source::Boxes {
                size: px(256),
                boxes: DEEP_TRIANGLES / 12,
            },
        },
        // Moving scenes (issue 31), blurred over the shutter.
        FrontierCase {
            name: "spin",
            source: Source::Builtin("spin", sized(96, 96, None)),
        },
        FrontierCase {
            name: "slide",
            source: Source::Builtin("slide", sized(48, 42, None)),
        },
        FrontierCase {
            name: "swap",
            source: Source::Builtin("swap", sized(64, 64, None)),
        },
        FrontierCase {
            name: "moving-cube",
            source: Source::MovingCube(px(96)),
        },
    ]
}

/// Triangles of the deep cases (`deep`: ~500 over each point; `boxes`: 333 boxes).
pub const DEEP_TRIANGLES: u32 = 4_000;

/// Thin triangles of the dense case.
pub const DENSE_TRIANGLES: u32 = 20_000;

/// The cases named by `names` (exact names, in the order given); all with no names.
pub fn select_cases(
    all: &[FrontierCase],
    names: &[String],
) -> Result<Vec<FrontierCase>, BenchError> {
    if names.is_empty() {
        return Ok(all.to_vec());
    }
    names
        .iter()
        .map(|n| {
            all.iter()
                .find(|c| c.name == n)
                .cloned()
                .ok_or_else(|| BenchError::UnknownCase(n.clone()))
        })
        .collect()
}

/// The default method list (see the module docs), as method strings.
pub fn default_methods() -> Vec<String> {
    let mut v = vec!["regular".to_string()];
    for n in [4, 16, 64, 256, 1024] {
        v.push(format!("point:{n}"));
        v.push(format!("point:{n}:random"));
    }
    for d in [2, 4, 8] {
        v.push(if d == 2 {
            "line".into()
        } else {
            format!("line:{d}")
        });
        v.push(format!("line:{d}:stochastic"));
    }
    v.extend(
        [
            "line:corrected",
            "line:corrected:4",
            "line:corrected:4:stochastic",
        ]
        .map(String::from),
    );
    for m in METHODS {
        if m.name != "point" && !v.iter().any(|s| s == m.name) {
            v.push(m.name.to_string());
        }
    }
    v
}

/// The methods of `names`, parsed; the default list with no names.
pub fn parse_methods(names: &[String]) -> Result<Vec<(String, Method)>, BenchError> {
    let names = if names.is_empty() {
        default_methods()
    } else {
        names.to_vec()
    };
    names
        .into_iter()
        .map(|n| Ok((n.clone(), n.parse::<Method>()?)))
        .collect()
}

/// One point of the frontier.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// The case.
    pub case: &'static str,
    /// The method string.
    pub method: String,
    /// Median render time, seconds.
    pub seconds: f64,
    /// RMSE against the analytic reference.
    pub rmse: f64,
    /// The largest absolute error of a channel against the reference
    /// ([`linesample::metrics::max_abs_error`]).
    pub max_abs: f64,
}

/// What [`measure`] found on one case.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// The reference's render time, seconds.
    pub reference_s: f64,
    /// One point per method, in the order of the methods.
    pub points: Vec<Point>,
}

/// Measures `methods` on `case` (see the module docs) on the current thread pool.
pub fn measure(
    case: &FrontierCase,
    methods: &[(String, Method)],
    runs: usize,
) -> Result<Measured, BenchError> {
    let scene = case.scene()?;
    let start = Instant::now();
    let reference = linesample::render(&scene, &crate::timing::reference_options(), None).map_err(
        |source| BenchError::Reference {
            case: case.name.to_string(),
            source,
        },
    )?;
    let reference_s = start.elapsed().as_secs_f64();
    let runs = runs.max(1);
    let mut times = vec![Vec::with_capacity(runs); methods.len()];
    let mut rmse = vec![(f64::NAN, f64::NAN); methods.len()];
    for round in 0..runs {
        for i in (0..methods.len()).map(|i| (i + round) % methods.len()) {
            let (name, method) = &methods[i];
            let options = RenderOptions {
                method: *method,
                ..Default::default()
            };
            let start = Instant::now();
            let image = linesample::render(&scene, &options, None).map_err(|source| {
                BenchError::Render {
                    method: name.clone(),
                    source,
                }
            })?;
            times[i].push(start.elapsed().as_secs_f64());
            if round + 1 == runs {
                let error = |source| BenchError::Rmse {
                    method: name.clone(),
                    source,
                };
                rmse[i] = (
                    metrics::rmse(&image, &reference).map_err(error)?,
                    metrics::max_abs_error(&image, &reference).map_err(error)?,
                );
            }
        }
    }
    let points = methods
        .iter()
        .zip(times.into_iter().zip(rmse))
        .map(|((name, _), (t, (rmse, max_abs)))| Point {
            case: case.name,
            method: name.clone(),
            seconds: median(t),
            rmse,
            max_abs,
        })
        .collect();
    Ok(Measured {
        reference_s,
        points,
    })
}

/// The points that no other point of their case beats in both time and RMSE (ties kept).
pub fn pareto(points: &[Point]) -> Vec<&Point> {
    points
        .iter()
        .filter(|p| {
            !points.iter().any(|q| {
                q.case == p.case
                    && q.seconds <= p.seconds
                    && q.rmse <= p.rmse
                    && (q.seconds < p.seconds || q.rmse < p.rmse)
            })
        })
        .collect()
}

/// The family a method's point belongs to on the plot: the method string without its sample
/// count (`point:64:random` → `point:random`, `line:8:stochastic` → `line:stochastic`).
pub fn family(method: &str) -> String {
    let parts: Vec<&str> = method
        .split(':')
        .filter(|p| p.parse::<u32>().is_err())
        .collect();
    match parts.as_slice() {
        ["point"] => "point:stratified".into(),
        _ => parts.join(":"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_methods_parse_and_cover_the_issues_list() {
        let m = parse_methods(&[]).unwrap();
        let names: Vec<&str> = m.iter().map(|(n, _)| n.as_str()).collect();
        for n in [
            "regular",
            "point:4",
            "point:1024:random",
            "line",
            "line:8:stochastic",
        ] {
            assert!(names.contains(&n), "{n}");
        }
        assert!(names.contains(&"analytic") && names.contains(&"line:corrected"));
        assert!(parse_methods(&["line:99".into()]).is_err());
    }

    #[test]
    fn a_tiny_frontier_measures_every_method_against_the_reference() {
        let case = FrontierCase {
            name: "tiny",
            source: Source::Builtin(
                "starburst",
                BuiltinOptions {
                    width: Some(16),
                    height: Some(16),
                    ..Default::default()
                },
            ),
        };
        let methods = parse_methods(&["regular", "line:4", "analytic"].map(String::from)).unwrap();
        let Measured { points, .. } = measure(&case, &methods, 2).unwrap();
        assert_eq!(points.len(), 3);
        let by = |m: &str| points.iter().find(|p| p.method == m).unwrap();
        assert_eq!(by("analytic").rmse, 0.0);
        // Line sampling antialiases the starburst: better than one sample per pixel.
        assert!(by("line:4").rmse < by("regular").rmse);
        assert!(points.iter().all(|p| p.seconds > 0.0));
        assert!(pareto(&points).iter().any(|p| p.method == "analytic"));
    }

    /// The moving cases measure every line method against the exact space-time reference;
    /// line samples in time (the paper's pair, `N` directions, the hybrid) beat one sample
    /// at mid-shutter by more than 2× on both a built-in and the moving cube under a camera.
    #[test]
    fn a_moving_frontier_measures_line_samples_in_time() {
        let all = cases(0.25);
        let moving = select_cases(&all, &["swap".into(), "moving-cube".into()]).unwrap();
        assert_eq!(moving[1].size(), (24, 24));
        let methods = parse_methods(
            &["regular", "line", "line:4", "line:hybrid", "analytic"].map(String::from),
        )
        .unwrap();
        for case in &moving {
            let m = measure(case, &methods, 1).unwrap();
            let names: Vec<&str> = m.points.iter().map(|p| p.method.as_str()).collect();
            assert_eq!(
                names,
                ["regular", "line", "line:4", "line:hybrid", "analytic"],
                "{}",
                case.name
            );
            let regular = &m.points[0];
            for line in &m.points[1..4] {
                assert!(
                    line.rmse < 0.5 * regular.rmse,
                    "{}: {line:?} {regular:?}",
                    case.name
                );
            }
            assert_eq!(m.points[4].rmse, 0.0);
        }
    }

    #[test]
    fn families_drop_the_counts_and_pareto_drops_the_beaten() {
        assert_eq!(family("point:64:random"), "point:random");
        assert_eq!(family("point:16"), "point:stratified");
        assert_eq!(family("line:8:stochastic"), "line:stochastic");
        assert_eq!(family("line:corrected:4"), "line:corrected");
        let p = |m: &str, seconds, rmse| Point {
            case: "c",
            method: m.into(),
            seconds,
            rmse,
            max_abs: 2.0 * rmse,
        };
        let pts = [p("a", 1.0, 0.1), p("b", 2.0, 0.2), p("c", 3.0, 0.05)];
        let front: Vec<&str> = pareto(&pts).iter().map(|p| p.method.as_str()).collect();
        assert_eq!(front, ["a", "c"]);
        assert_eq!(
            select_cases(&cases(1.0), &["dense".into()]).unwrap()[0].name,
            "dense"
        );
        assert!(select_cases(&cases(1.0), &["nope".into()]).is_err());
    }
}
