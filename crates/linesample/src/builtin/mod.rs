//! Built-in scenes: the paper's test scenes and our invariant checks, as generators of
//! [`SceneDesc`] (so they can be printed as JSON and edited). The built-in animations, which
//! move these scenes, are in [`crate::animation`] (`animation/builtin.rs`), a layer above.
//!
//! All scenes are pixel-space scenes (no camera), white (or one colour) on black, depth 0.
//! Angles are in degrees, measured from +x towards +y (clockwise on screen, y down).
//!
//! The textured built-ins ([`TEXTURED_BUILTINS`], `builtin:texture-checker`) hold texels,
//! which a [`SceneDesc`] cannot, so [`generate_textured`] makes them as [`crate::scene::Scene`]s.
//!
//! This module holds the scene registry ([`BUILTINS`], [`generate`]) and the helpers the
//! generators share (also used by the built-in animations); the generators are in
//! `scenes.rs`.

mod scenes;
mod textured;

pub use scenes::{SLIDE_PX, SPIN_DEG, TILES_COLOR};
pub use textured::{
    checkerboard, generate_textured, textured_quad, MAGNIFICATION, MINIFICATION, TEXTURED_BUILTINS,
    TURN_DEG,
};

use crate::error::BuiltinError;
use crate::scene::{check_image_size, SceneDesc, TriangleDesc, MAX_TRIANGLES};

/// Parameters shared by the generators; each uses those that make sense for it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BuiltinOptions {
    /// Image width (default per scene).
    pub width: Option<u32>,
    /// Image height (default per scene).
    pub height: Option<u32>,
    /// Rotation in degrees (edge direction for `edge`; rotation for the others).
    pub angle: f64,
    /// Sub-pixel shift in pixels (along the edge normal for `edge`, along x for `comb`,
    /// along (1, 1) for `checker` and `tiles`, of the centre for `starburst`).
    pub offset: f64,
    /// Count: spikes (`starburst`), teeth (`comb`), square size in px (`checker`), cell
    /// size in px (`tiles`), triangles (`random`).
    pub count: Option<u32>,
}

/// A built-in scene's name and one-line description.
pub const BUILTINS: [(&str, &str); 7] = [
    (
        "edge",
        "one straight edge through the image centre (angle, offset)",
    ),
    (
        "starburst",
        "thin triangles scaled and rotated about one point (paper Fig. 5)",
    ),
    (
        "comb",
        "teeth 1.01 px wide at the base and 100 px high (paper Fig. 6)",
    ),
    (
        "checker",
        "a geometric checkerboard (angle, offset, count = square size)",
    ),
    (
        "tiles",
        "a watertight one-colour mesh, some edges on pixel centres (angle, offset)",
    ),
    (
        "random",
        "random thin triangles, deterministic (count triangles, default 1000; offset)",
    ),
    (
        "deep",
        "large sloped triangles overlapping ~120 deep, most hidden (count, default 1000)",
    ),
];

/// The built-in scenes that move (issue 31, `docs/motion-blur.md`): their triangles carry
/// `v_end`, so every render of them is blurred over the shutter. Kept apart from
/// [`BUILTINS`], whose scenes stand still (the engines' tests render every one of those on
/// every engine).
pub const MOVING_BUILTINS: [(&str, &str); 3] = [
    (
        "spin",
        "the starburst turning 8° over the shutter (angle, offset, count spikes)",
    ),
    (
        "slide",
        "the comb sliding 9.5 px to the right over the shutter (offset, count teeth)",
    ),
    (
        "swap",
        "two triangles passing each other and swapping depth order mid-shutter (offset)",
    ),
];

/// Generates the named scene; errors for an unknown name or a non-finite angle or offset.
pub fn generate(name: &str, o: &BuiltinOptions) -> Result<SceneDesc, BuiltinError> {
    if !o.angle.is_finite() || !o.offset.is_finite() {
        return Err(BuiltinError::NotFinite("angle and offset"));
    }
    // Sizes and counts are checked before anything is generated (the scene's own
    // validation comes after, and would come after the allocation).
    check_image_size(o.width.unwrap_or(1), o.height.unwrap_or(1))
        .map_err(|e| BuiltinError::Size(e.to_string()))?;
    if let (Some(count), Some((meaning, min))) = (o.count, scenes::count_meaning(name)) {
        if count < min {
            return Err(BuiltinError::Count {
                name: name.to_string(),
                meaning,
                min,
                count,
            });
        }
    }
    let count = scenes::triangle_count(name, o).ok_or_else(|| unknown_scene(name))?;
    if count > MAX_TRIANGLES as f64 {
        return Err(BuiltinError::TooManyTriangles {
            name: name.to_string(),
            count,
            max: MAX_TRIANGLES,
        });
    }
    let scene = match name {
        "edge" => scenes::edge(o),
        "starburst" => scenes::starburst(o),
        "comb" => scenes::comb(o),
        "checker" => scenes::checker(o),
        "tiles" => scenes::tiles(o),
        "random" => scenes::random(o),
        "deep" => scenes::deep(o),
        "spin" => scenes::spin(o),
        "slide" => scenes::slide(o),
        "swap" => scenes::swap(o),
        _ => return Err(unknown_scene(name)),
    };
    Ok(scene)
}

/// Which shaping options a built-in scene reads (the others do nothing to it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shaping {
    /// It reads [`BuiltinOptions::angle`].
    pub angle: bool,
    /// It reads [`BuiltinOptions::offset`].
    pub offset: bool,
    /// It reads [`BuiltinOptions::count`].
    pub count: bool,
}

/// The shaping options scene `name` reads; `None` for an unknown name. (Tested against the
/// generators: an option listed here changes the scene, one not listed does not.)
pub fn shaping(name: &str) -> Option<Shaping> {
    let s = |angle, offset, count| Shaping {
        angle,
        offset,
        count,
    };
    Some(match name {
        "edge" => s(true, true, false),
        "starburst" | "checker" | "tiles" => s(true, true, true),
        "comb" | "random" | "deep" | "slide" => s(false, true, true),
        "spin" => s(true, true, true),
        "swap" => s(false, true, false),
        _ => return None,
    })
}

/// The error for a scene name that is in neither [`BUILTINS`] nor [`MOVING_BUILTINS`].
fn unknown_scene(name: &str) -> BuiltinError {
    unknown(
        "scene",
        name,
        &[BUILTINS.as_slice(), &MOVING_BUILTINS].concat(),
    )
}

/// The error for a name that is not in `registry` (a list of names and descriptions).
pub(crate) fn unknown(what: &'static str, name: &str, registry: &[(&str, &str)]) -> BuiltinError {
    let names: Vec<&str> = registry.iter().map(|b| b.0).collect();
    BuiltinError::Unknown {
        what,
        name: name.to_string(),
        expected: names.join(", "),
    }
}

/// A pixel-space scene on a black background.
pub(crate) fn scene(width: u32, height: u32, triangles: Vec<TriangleDesc>) -> SceneDesc {
    SceneDesc::screen(width, height, [0.0; 3], triangles)
}

/// A flat-coloured triangle at depth 0 from three image points.
pub(crate) fn tri(a: [f64; 2], b: [f64; 2], c: [f64; 2], color: [f64; 3]) -> TriangleDesc {
    TriangleDesc::flat(
        [[a[0], a[1], 0.0], [b[0], b[1], 0.0], [c[0], c[1], 0.0]],
        color,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The count checked before generating is the count generated (for the counts that can
    /// be generated here), so the check refuses exactly the scenes over the limit.
    #[test]
    fn the_count_checked_first_is_the_count_generated() {
        for (name, _) in BUILTINS.iter().chain(&MOVING_BUILTINS) {
            for (w, h, count) in [
                (None, None, None),
                (Some(40), Some(30), Some(3)),
                (Some(97), Some(13), Some(7)),
            ] {
                let o = BuiltinOptions {
                    width: w,
                    height: h,
                    count,
                    angle: 30.0,
                    ..Default::default()
                };
                let made = generate(name, &o).unwrap().triangles.len() as f64;
                let counted = scenes::triangle_count(name, &o).unwrap();
                assert_eq!(counted, made, "{name} {o:?}");
            }
        }
    }

    #[test]
    fn counts_and_sizes_beyond_the_limits_are_refused_before_generating() {
        let o = |count| BuiltinOptions {
            count: Some(count),
            ..Default::default()
        };
        let e = generate("random", &o(100_000_000)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "built-in scene 'random' would have 100000000 triangles, more than the limit of 50000000"
        );
        let huge = BuiltinOptions {
            width: Some(1 << 30),
            ..Default::default()
        };
        for name in ["checker", "tiles", "edge"] {
            let e = generate(name, &huge).unwrap_err();
            assert!(matches!(e, BuiltinError::Size(_)), "{name}: {e}");
        }
    }

    /// `--count 0` means the same on every built-in that reads a count: refused, naming the
    /// scene, what the count is and its minimum (it emptied `comb` and `random` and was raised
    /// silently elsewhere); the minimum itself is a scene with triangles.
    #[test]
    fn a_count_below_the_minimum_is_refused_alike_by_every_builtin() {
        for (name, _) in BUILTINS.iter().chain(&MOVING_BUILTINS) {
            let o = |count| BuiltinOptions {
                width: Some(40),
                height: Some(30),
                count: Some(count),
                ..Default::default()
            };
            let Some((meaning, min)) = scenes::count_meaning(name) else {
                assert!(!shaping(name).unwrap().count, "{name} reads a count");
                assert!(generate(name, &o(0)).is_ok(), "{name}");
                continue;
            };
            assert!(shaping(name).unwrap().count, "{name}");
            let e = generate(name, &o(min - 1)).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!(
                    "built-in scene '{name}': count is {meaning} and must be at least {min} (got {})",
                    min - 1
                )
            );
            assert!(
                !generate(name, &o(min)).unwrap().triangles.is_empty(),
                "{name}"
            );
        }
    }

    #[test]
    fn the_shaping_table_says_which_options_change_each_scene() {
        let base = BuiltinOptions {
            width: Some(40),
            height: Some(30),
            ..Default::default()
        };
        for (name, _) in BUILTINS.iter().chain(&MOVING_BUILTINS) {
            let sh = shaping(name).unwrap();
            let scene = |o: &BuiltinOptions| generate(name, o).unwrap().to_json();
            let plain = scene(&base);
            let angle = BuiltinOptions {
                angle: 17.0,
                ..base
            };
            let offset = BuiltinOptions {
                offset: 0.3,
                ..base
            };
            let count = BuiltinOptions {
                count: Some(5),
                ..base
            };
            assert_eq!(scene(&angle) != plain, sh.angle, "{name} angle");
            assert_eq!(scene(&offset) != plain, sh.offset, "{name} offset");
            assert_eq!(scene(&count) != plain, sh.count, "{name} count");
        }
        assert_eq!(shaping("nope"), None);
    }
}
