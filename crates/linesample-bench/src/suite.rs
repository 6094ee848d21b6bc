//! The fixed suite of the `linesample bench` command: its cases ([`suite`]), its methods
//! ([`methods`]), the ratios it reports ([`RATIOS`]), and the selection of both by name.
//!
//! *Which cases get an RMSE against the analytic reference* ([`Case::rmse`]) is a per-case
//! flag, not a formula of the triangle count: the analytic method integrates the filter
//! exactly over every visible triangle piece in each pixel's support, so its cost follows the
//! depth complexity and the number of pieces per pixel, which one count does not capture.
//! The rule: a case gets a reference when its analytic render was measured at **at most
//! 15 s** with 2 threads in a release build on the 2-core bench machine
//! (`docs/benchmarks.md`). Measured (load average ≈ 2.7): starburst-512 0.21 s,
//! starburst-2048 2.4 s, comb-2048 1.2 s, torus1e5-512 3.8 s, torus1e5-2048 13.3 s; random
//! 10⁴ at 2048² 2.0 s (render command). Random 10⁵ at 512² took 32 s, so random 10⁵ and 10⁶,
//! the 4096² case and the scaling series (built to time cost growth) are timing-only.
//!
//! Methods added to the library join the suite by adding an entry to [`methods`].

use crate::BenchError;
use crate::{meshes, torus};
use linesample::builtin::{self, BuiltinOptions};
use linesample::method::METHODS;
use linesample::sample::stratified::Sampler;
use linesample::{Engine, Method, RenderOptions, Scene};

/// One case of the suite.
#[derive(Clone, Debug)]
pub struct Case {
    /// Name shown and selected with `--scenes`.
    pub name: String,
    /// What it renders.
    pub source: Source,
    /// In the default selection.
    pub default: bool,
    /// The analytic reference is affordable: each method's RMSE against it is reported
    /// (unless `--no-rmse`). See the module doc for the rule.
    pub rmse: bool,
}

/// Where a case's scene comes from.
#[derive(Clone, Debug)]
pub enum Source {
    /// A built-in scene and its options (size, count).
    Builtin(&'static str, BuiltinOptions),
    /// The torus of [`torus`] at `width × height` with `major × minor` quads.
    Torus {
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// Segments around the axis.
        major: u32,
        /// Segments around the tube.
        minor: u32,
    },
    /// One of the real meshes of [`crate::meshes`], square, `size` pixels a side.
    Mesh(RealMesh, u32),
    /// [`crate::meshes::boxes`]: `boxes` overlapping boxes seen through each other, square,
    /// `size` pixels a side.
    Boxes {
        /// Image side.
        size: u32,
        /// How many boxes (12 triangles each).
        boxes: u32,
    },
    /// [`crate::meshes::moving_cube`]: a cube turning and sliding over the shutter under a
    /// perspective camera, square, this many pixels a side.
    MovingCube(u32),
}

/// The real-mesh cases of the frontier (issue 29), each built by [`crate::meshes`] and seen
/// from its own eye.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RealMesh {
    /// A smooth-shaded torus of 64 × 32 quads ([`crate::meshes::smooth_torus`]).
    SmoothTorus,
    /// A sphere of 40 × 20 quads, each triangle split into three, two of them slivers
    /// ([`crate::meshes::scanned_sphere`], about 4 700 triangles).
    ScannedSphere,
    /// The smooth torus textured with 32² hashed noise, bilinear
    /// ([`crate::meshes::textured`]).
    TexturedTorus,
    /// A cube, each face 64² hashed noise, bilinear ([`crate::meshes::textured_box`]).
    TexturedBox,
}

impl RealMesh {
    fn scene(self, size: u32) -> Result<Scene, linesample::SceneError> {
        let torus = || meshes::smooth_torus(size, 64, 32, [0.0, -3.2, 1.6]).validate();
        Ok(match self {
            RealMesh::SmoothTorus => torus()?,
            RealMesh::ScannedSphere => {
                meshes::scanned_sphere(size, 40, 20, [0.4, 0.9, 3.2]).validate()?
            }
            RealMesh::TexturedTorus => meshes::textured(
                torus()?,
                meshes::noise_texture(32, linesample::texture::TexelFilter::Linear),
            ),
            RealMesh::TexturedBox => meshes::textured_box(
                size,
                meshes::noise_texture(64, linesample::texture::TexelFilter::Linear),
            )?,
        })
    }
}

impl Case {
    /// The scene, validated.
    pub fn scene(&self) -> Result<Scene, BenchError> {
        self.source.scene(&self.name)
    }
}

impl Source {
    /// The scene, validated (errors name `case`).
    pub fn scene(&self, case: &str) -> Result<Scene, BenchError> {
        let invalid = |source| BenchError::InvalidScene {
            case: case.to_string(),
            source,
        };
        let desc = match self {
            Source::Mesh(mesh, size) => return mesh.scene(*size).map_err(invalid),
            Source::Boxes { size, boxes } => meshes::boxes(*size, *boxes),
            Source::MovingCube(size) => meshes::moving_cube(*size),
            Source::Builtin(name, options) => {
                builtin::generate(name, options).map_err(BenchError::Scene)?
            }
            Source::Torus {
                width,
                height,
                major,
                minor,
            } => torus::torus(*width, *height, *major, *minor),
        };
        desc.validate().map_err(invalid)
    }
}

/// The fixed suite: the paper's Fig. 5 and Fig. 6 scenes, random thin triangles, a 3D mesh,
/// and (not in the default selection) the dense random scenes at 1024², a 4096² case and the
/// scaling series.
pub fn suite() -> Vec<Case> {
    let mut cases = vec![];
    let sized = |w: u32, count: Option<u32>| BuiltinOptions {
        width: Some(w),
        height: Some(w),
        count,
        ..Default::default()
    };
    let builtin = |name: String, scene, options, default, rmse| Case {
        name,
        source: Source::Builtin(scene, options),
        default,
        rmse,
    };
    for size in [512, 2048] {
        for scene in ["starburst", "comb"] {
            let name = format!("{scene}-{size}");
            cases.push(builtin(name, scene, sized(size, None), true, true));
        }
    }
    for size in [512, 2048] {
        for count in [1_000u32, 10_000, 100_000, 1_000_000] {
            let name = format!("random{}-{size}", count_name(count));
            let rmse = count <= RMSE_MAX_RANDOM;
            cases.push(builtin(
                name,
                "random",
                sized(size, Some(count)),
                true,
                rmse,
            ));
        }
    }
    for size in [512, 2048] {
        cases.push(Case {
            name: format!("torus1e5-{size}"),
            source: Source::Torus {
                width: size,
                height: size,
                major: torus::MAJOR,
                minor: torus::MINOR,
            },
            default: true,
            rmse: true,
        });
    }
    // Dense scenes at 1024² (issue 18: `line` against `regular` from 10⁴ to 10⁶ thin
    // triangles at 1024² and 2048²), not in the default selection; 10⁴ keeps its reference
    // as at the other sizes (the rule above), 10⁵ and 10⁶ are timing-only.
    for count in [10_000u32, 100_000, 1_000_000] {
        let name = format!("random{}-1024", count_name(count));
        let rmse = count <= RMSE_MAX_RANDOM;
        cases.push(builtin(
            name,
            "random",
            sized(1024, Some(count)),
            false,
            rmse,
        ));
    }
    let random = sized(4096, Some(1_000_000));
    cases.push(builtin(
        "random1e6-4096".into(),
        "random",
        random,
        false,
        false,
    ));
    // Scaling series (not in the default selection), each doubling one quantity: pixels
    // (Fig. 5 at 256² … 2048²), triangles (random at 1024², 12.5k … 200k), and edge
    // crossings per line at a fixed image and coverage pattern (the comb's tooth count).
    // Timing only: no reference.
    for size in [256u32, 512, 1024, 2048] {
        let name = format!("scale-pixels-{size}");
        cases.push(builtin(name, "starburst", sized(size, None), false, false));
    }
    for count in [12_500u32, 25_000, 50_000, 100_000, 200_000] {
        let name = format!("scale-tris-{count}");
        cases.push(builtin(
            name,
            "random",
            sized(1024, Some(count)),
            false,
            false,
        ));
    }
    for count in [128u32, 256, 512, 1024, 2023] {
        let options = BuiltinOptions {
            width: Some(2048),
            height: Some(512),
            count: Some(count),
            ..Default::default()
        };
        let name = format!("scale-crossings-{count}");
        cases.push(builtin(name, "comb", options, false, false));
    }
    // Textured meshes (issue 29 item 4: textured `line` against `regular`), not in the
    // default selection: the textured torus (its reference affordable at 256²) and the
    // 12-triangle textured box at 512².
    for size in [256u32, 1024] {
        cases.push(Case {
            name: format!("textured-torus-{size}"),
            source: Source::Mesh(RealMesh::TexturedTorus, size),
            default: false,
            rmse: size == 256,
        });
    }
    cases.push(Case {
        name: "textured-box-512".into(),
        source: Source::Mesh(RealMesh::TexturedBox, 512),
        default: false,
        rmse: false,
    });
    // Deep scenes (issue 30), not in the default selection, timing only: the `deep` built-in
    // (large sloped triangles, ~n/8 over each point) and overlapping boxes seen through each
    // other in 3D, from 10³ to 10⁵ triangles at 256² and 1024².
    for size in [256u32, 1024] {
        for count in DEEP_COUNTS {
            let name = format!("deep{count}-{size}");
            cases.push(builtin(
                name,
                "deep",
                sized(size, Some(count)),
                false,
                false,
            ));
        }
        for count in DEEP_COUNTS {
            cases.push(Case {
                name: format!("boxes{count}-{size}"),
                source: Source::Boxes {
                    size,
                    boxes: count.div_ceil(12),
                },
                default: false,
                rmse: false,
            });
        }
    }
    // Moving scenes (issue 31), not in the default selection: the built-ins blurred over the
    // shutter. The exact reference integrates every kink over the shutter (61 s for spin-256
    // and 229 s for slide-128 on one thread, docs/motion-blur.md): affordable on swap only.
    for (name, scene, size) in [
        ("spin-256", "spin", 256u32),
        ("slide-128", "slide", 128),
        ("swap-64", "swap", 64),
    ] {
        let options = BuiltinOptions {
            width: Some(size),
            height: Some(if scene == "slide" { 112 } else { size }),
            ..Default::default()
        };
        cases.push(builtin(name.into(), scene, options, false, scene == "swap"));
    }
    // A moving mesh under a camera: the cube turning and sliding (its reference takes 7–11 s
    // at 96², one thread).
    cases.push(Case {
        name: "moving-cube-96".into(),
        source: Source::MovingCube(96),
        default: false,
        rmse: false,
    });
    cases
}

/// Triangle counts of the deep cases.
pub const DEEP_COUNTS: [u32; 4] = [1_000, 4_000, 20_000, 100_000];

/// Largest random-triangle count with a reference (module doc: 10⁵ at 512² took 32 s).
pub const RMSE_MAX_RANDOM: u32 = 10_000;

/// `1e3`, `1e4`, …: a power of ten as the case names write it.
fn count_name(n: u32) -> String {
    format!("1e{}", (n as f64).log10().round() as u32)
}

/// The cases named by `names`, each a full name or a prefix (every case it starts), in the
/// order given; with no names, the default selection.
pub fn select_cases<'a>(suite: &'a [Case], names: &[String]) -> Result<Vec<&'a Case>, BenchError> {
    if names.is_empty() {
        return Ok(suite.iter().filter(|c| c.default).collect());
    }
    let mut v = vec![];
    for s in names {
        let hits: Vec<&Case> = suite
            .iter()
            .filter(|c| c.name.starts_with(s.as_str()))
            .collect();
        if hits.is_empty() {
            return Err(BenchError::UnknownCase(s.clone()));
        }
        v.extend(hits);
    }
    Ok(v)
}

/// A method of the bench: a name and what it renders with.
#[derive(Clone, Debug)]
pub struct MethodSpec {
    /// Name in tables and `--methods`.
    pub name: &'static str,
    /// Render options.
    pub options: RenderOptions,
    /// In the default selection.
    pub default: bool,
}

/// Every method the bench knows: each method of the library's registry
/// ([`linesample::method::METHODS`]) under its own name on its default engine, then the
/// per-pixel engines of the scanline methods and the supersampling configurations of the
/// paper's comparisons. A newly registered method is benchmarked with no change here.
pub fn methods() -> Vec<MethodSpec> {
    let with = |method, engine| RenderOptions {
        method,
        engine,
        ..Default::default()
    };
    // The paper's comparison is the default selection; ours (line:corrected), supersampling
    // and the exact reference are opt-in (`--methods`), since point:256 and analytic take
    // minutes at 2048² on the large scenes.
    let mut v: Vec<MethodSpec> = METHODS
        .iter()
        .filter(|m| m.name != "point")
        .filter_map(|m| {
            let method = (m.parse)(m.name).ok()?;
            Some(MethodSpec {
                name: m.name,
                options: with(method, None),
                default: matches!(m.name, "line" | "regular"),
            })
        })
        .collect();
    let point = |spp, sampler| Method::Point { spp, sampler };
    v.extend([
        MethodSpec {
            name: "line-pixel",
            options: with(Method::Line, Some(Engine::Pixel)),
            default: false,
        },
        MethodSpec {
            name: "regular-pixel",
            options: with(Method::Regular, Some(Engine::Pixel)),
            default: false,
        },
        MethodSpec {
            name: "point:16",
            options: with(point(16, Sampler::Stratified), None),
            default: false,
        },
        // The paper's Fig. 5 and 6 compare with "stochastic supersampling": the random
        // sampler, beside the stratified default.
        MethodSpec {
            name: "point:16:random",
            options: with(point(16, Sampler::Random), None),
            default: false,
        },
        // The fast supersampler (issue 18): the grid pattern by sub-scanlines, and the same
        // pattern through the bands engine's per-sample splat (the path it replaces).
        MethodSpec {
            name: "point:16:grid",
            options: with(point(16, Sampler::Grid), None),
            default: false,
        },
        MethodSpec {
            name: "point:16:grid-bands",
            options: with(point(16, Sampler::Grid), Some(Engine::Bands)),
            default: false,
        },
        // The dense-scene target of `line:hybrid` (issue 16) is against 64 stratified samples.
        MethodSpec {
            name: "point:64",
            options: with(point(64, Sampler::Stratified), None),
            default: false,
        },
        MethodSpec {
            name: "point:256",
            options: with(point(256, Sampler::Stratified), None),
            default: false,
        },
    ]);
    v
}

/// The methods named by `names` (exact names, in the order given); with no names, the
/// default selection.
pub fn select_methods<'a>(
    all: &'a [MethodSpec],
    names: &[String],
) -> Result<Vec<&'a MethodSpec>, BenchError> {
    if names.is_empty() {
        return Ok(all.iter().filter(|m| m.default).collect());
    }
    names
        .iter()
        .map(|name| {
            all.iter().find(|m| m.name == name).ok_or_else(|| {
                let names: Vec<&str> = all.iter().map(|m| m.name).collect();
                BenchError::UnknownMethod {
                    name: name.clone(),
                    known: names.join(", "),
                }
            })
        })
        .collect()
}

/// Ratios `a / b` of median times printed when both methods ran.
pub const RATIOS: [(&str, &str); 11] = [
    ("line", "regular"),
    ("line:corrected", "regular"),
    ("line:hybrid", "regular"),
    ("line:hybrid", "point:64"),
    ("line-pixel", "line"),
    ("point:16", "line"),
    ("point:16:random", "line"),
    ("point:256", "line"),
    ("point:16", "regular"),
    ("point:16:grid", "regular"),
    ("point:16:grid-bands", "point:16:grid"),
];

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn case_names_are_unique_and_power_names_read_right() {
        let s = suite();
        let names: HashSet<&str> = s.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names.len(), s.len());
        assert_eq!(count_name(1_000), "1e3");
        assert_eq!(count_name(1_000_000), "1e6");
        assert!(names.contains("random1e4-2048") && names.contains("torus1e5-512"));
    }

    /// Issue 18's dense series: 10⁴ … 10⁶ random triangles at 1024² and 2048², all in the
    /// suite, the 1024² ones outside the default selection.
    #[test]
    fn dense_random_series_is_in_the_suite() {
        let s = suite();
        for size in [1024, 2048] {
            for count in ["1e4", "1e5", "1e6"] {
                let name = format!("random{count}-{size}");
                let case = s.iter().find(|c| c.name == name).expect(&name);
                assert_eq!(case.default, size == 2048, "{name}");
            }
        }
        let case = s.iter().find(|c| c.name == "random1e6-1024").unwrap();
        match &case.source {
            Source::Builtin(scene, o) => {
                assert_eq!(*scene, "random");
                assert_eq!(
                    (o.width, o.height, o.count),
                    (Some(1024), Some(1024), Some(1_000_000))
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn default_selection_and_references_follow_the_documented_rule() {
        let s = suite();
        let default: Vec<&str> = select_cases(&s, &[])
            .unwrap()
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        assert_eq!(default.len(), 14);
        assert!(!default
            .iter()
            .any(|n| n.starts_with("scale-") || n.ends_with("4096")));
        let rmse: HashSet<&str> = s
            .iter()
            .filter(|c| c.rmse)
            .map(|c| c.name.as_str())
            .collect();
        for n in [
            "starburst-2048",
            "comb-512",
            "random1e4-2048",
            "torus1e5-2048",
        ] {
            assert!(rmse.contains(n), "{n}");
        }
        for n in [
            "random1e5-512",
            "random1e6-4096",
            "scale-pixels-256",
            "random1e5-1024",
            "random1e6-1024",
        ] {
            assert!(!rmse.contains(n), "{n}");
        }
        assert!(rmse.contains("random1e4-1024"));
    }

    #[test]
    fn cases_select_by_prefix_in_the_order_given() {
        let s = suite();
        let names = |sel: &[&str]| -> Vec<String> {
            let sel: Vec<String> = sel.iter().map(|x| x.to_string()).collect();
            select_cases(&s, &sel)
                .unwrap()
                .iter()
                .map(|c| c.name.clone())
                .collect()
        };
        assert_eq!(
            names(&["comb-512", "starburst"]),
            ["comb-512", "starburst-512", "starburst-2048"]
        );
        let e = select_cases(&s, &["nope".into()]).unwrap_err();
        assert_eq!(e, BenchError::UnknownCase("nope".into()));
        assert_eq!(
            e.to_string(),
            "--scenes: no case named 'nope' (see --scenes list)"
        );
    }

    #[test]
    fn method_names_are_unique_and_ratios_name_known_methods() {
        let all = methods();
        let names: HashSet<&str> = all.iter().map(|m| m.name).collect();
        assert_eq!(names.len(), all.len());
        for (a, b) in RATIOS {
            assert!(names.contains(a) && names.contains(b), "{a}/{b}");
        }
        let default: Vec<&str> = select_methods(&all, &[])
            .unwrap()
            .iter()
            .map(|m| m.name)
            .collect();
        assert_eq!(default, ["line", "regular"]);
        let picked = select_methods(&all, &["analytic".into(), "line".into()]).unwrap();
        assert_eq!(picked[0].options.method, Method::Analytic);
        assert_eq!(picked[1].name, "line");
        let e = select_methods(&all, &["nope".into()]).unwrap_err();
        assert!(matches!(&e, BenchError::UnknownMethod { name, .. } if name == "nope"));
        assert!(e.to_string().starts_with(
            "--methods: unknown method 'nope' (expected one of: line, line:corrected, line:hybrid, regular, "
        ));
    }

    #[test]
    fn small_cases_build_their_scenes() {
        let s = suite();
        let case = s.iter().find(|c| c.name == "comb-512").unwrap();
        let scene = case.scene().unwrap();
        assert_eq!((scene.width, scene.height), (512, 512));
        let bad = Case {
            name: "bad".into(),
            source: Source::Builtin("nope", BuiltinOptions::default()),
            default: false,
            rmse: false,
        };
        assert!(matches!(bad.scene(), Err(BenchError::Scene(_))));
    }
}
