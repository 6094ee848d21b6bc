//! The built-in animations ([`ANIMATIONS`]): the built-in scenes ([`crate::builtin`]) moved
//! by one track, as [`AnimationDesc`]s (so they can be printed as JSON and edited).

use super::{AnimationDesc, BuiltinSceneRef, TrackDesc, TransformKeyDesc};
use crate::builtin::{scene, tri, unknown};
use crate::error::BuiltinError;
use crate::scene::SceneDesc;

/// A built-in animation's name and one-line description.
pub const ANIMATIONS: [(&str, &str); 5] = [
    (
        "starburst-rotate",
        "the Fig. 5 starburst turning 0.1° a frame about its apex (step degrees)",
    ),
    (
        "comb-slide",
        "the Fig. 6 comb sliding right 0.05 px a frame (step pixels)",
    ),
    (
        "corner-enter",
        "an axis-aligned 90° corner entering pixel (8, 8) along the diagonal, 0.05 px a frame (a failure case, §4.3)",
    ),
    (
        "checker-45",
        "a checkerboard at 45° (4 px squares) sliding right 0.05 px a frame (a failure case, §4.3)",
    ),
    (
        "edge-creep",
        "one straight edge at angle (default 45°) moving along its normal 0.01 px a frame",
    ),
];

/// Parameters of the built-in animations; each uses those that make sense for it.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct AnimationOptions {
    /// Frame count (default 48; `edge-creep` 100).
    pub frames: Option<u32>,
    /// Image width (default per animation).
    pub width: Option<u32>,
    /// Image height (default per animation).
    pub height: Option<u32>,
    /// Angle in degrees (`edge-creep`'s edge direction; the starting rotation otherwise).
    pub angle: Option<f64>,
    /// Motion per frame: degrees for `starburst-rotate`, pixels otherwise.
    pub step: Option<f64>,
    /// The base generator's count (spikes, teeth, square size).
    pub count: Option<u32>,
}

/// Generates the named built-in animation; errors for an unknown name or a non-finite
/// angle or step.
pub fn builtin_animation(name: &str, o: &AnimationOptions) -> Result<AnimationDesc, BuiltinError> {
    for (what, v) in [("angle", o.angle), ("step", o.step)] {
        if v.is_some_and(|v| !v.is_finite()) {
            return Err(BuiltinError::NotFinite(what));
        }
    }
    let frames = o.frames.unwrap_or(match name {
        "edge-creep" => 100,
        _ => 48,
    });
    let last = frames.saturating_sub(1);
    let builtin_ref = |name: &str, w: u32, h: u32, count| BuiltinSceneRef {
        name: name.into(),
        width: Some(o.width.unwrap_or(w)),
        height: Some(o.height.unwrap_or(h)),
        angle: o.angle.unwrap_or(0.0),
        offset: 0.0,
        count: o.count.or(count),
    };
    // One track over every triangle, keyed at the first and last frame.
    let all = |k0: TransformKeyDesc, k1: TransformKeyDesc| {
        vec![TrackDesc {
            triangles: None,
            keys: if last == 0 { vec![k0] } else { vec![k0, k1] },
        }]
    };
    let slide = |dir: [f64; 2], step: f64| {
        let d = step * last as f64;
        all(
            TransformKeyDesc {
                frame: 0,
                translate: Some([0.0; 3]),
                ..Default::default()
            },
            TransformKeyDesc {
                frame: last,
                translate: Some([d * dir[0], d * dir[1], 0.0]),
                ..Default::default()
            },
        )
    };
    let desc = |scene: Option<SceneDesc>, b: Option<BuiltinSceneRef>, tracks| AnimationDesc {
        scene,
        scene_builtin: b,
        frames,
        tracks,
        camera_keys: vec![],
    };
    Ok(match name {
        "starburst-rotate" => {
            let b = builtin_ref("starburst", 128, 128, None);
            let c = [
                b.width.unwrap_or(128) as f64 / 2.0,
                b.height.unwrap_or(128) as f64 / 2.0,
            ];
            let step = o.step.unwrap_or(0.1);
            let key = |frame, a| TransformKeyDesc {
                frame,
                rotate_deg: Some(a),
                about: Some(c),
                ..Default::default()
            };
            desc(
                None,
                Some(b),
                all(key(0, 0.0), key(last, step * last as f64)),
            )
        }
        "comb-slide" => desc(
            None,
            Some(builtin_ref("comb", 64, 112, None)),
            slide([1.0, 0.0], o.step.unwrap_or(0.05)),
        ),
        "checker-45" => {
            let mut b = builtin_ref("checker", 64, 64, Some(4));
            b.angle = o.angle.unwrap_or(45.0);
            desc(None, Some(b), slide([1.0, 0.0], o.step.unwrap_or(0.05)))
        }
        "corner-enter" => {
            let scene = corner_scene(o.width.unwrap_or(16), o.height.unwrap_or(16));
            let s = o.step.unwrap_or(0.05);
            desc(Some(scene), None, slide([1.0, 1.0], s))
        }
        "edge-creep" => {
            let mut b = builtin_ref("edge", 16, 16, None);
            b.angle = o.angle.unwrap_or(45.0);
            let th = b.angle.to_radians();
            // The edge generator's normal, pointing to the lit side: n = (−sin θ, cos θ).
            let n = [-th.sin(), th.cos()];
            desc(None, Some(b), slide(n, o.step.unwrap_or(0.01)))
        }
        _ => return Err(unknown("animation", name, &ANIMATIONS)),
    })
}

/// The upper-left quadrant `x ≤ cx, y ≤ cy` (two triangles reaching 4 image sizes away) with
/// its corner at `(cx, cy) = (7.3, 7.3)` for a 16-pixel image, 1.7 px up-left of the centre
/// of pixel (8, 8): outside that pixel's filter disk at first, so the animation's diagonal
/// slide brings the corner into the footprint, across both line samples at once (at the
/// pixel centre), and out the other side.
fn corner_scene(width: u32, height: u32) -> SceneDesc {
    let (cx, cy) = (width as f64 / 2.0 - 0.7, height as f64 / 2.0 - 0.7);
    let far = 4.0 * width.max(height) as f64;
    let (a, b, c, d) = (
        [cx - far, cy - far],
        [cx, cy - far],
        [cx, cy],
        [cx - far, cy],
    );
    scene(
        width,
        height,
        vec![tri(a, b, c, [1.0; 3]), tri(a, c, d, [1.0; 3])],
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn every_builtin_animation_validates_and_round_trips() {
        for (name, _) in ANIMATIONS {
            let o = AnimationOptions {
                frames: Some(5),
                ..Default::default()
            };
            let desc = builtin_animation(name, &o).unwrap();
            let a = desc.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(a.frames(), 5);
            // The JSON round trip keeps every frame (to 1e-12: serde_json's default float
            // parsing may differ from the printed value in the last bit).
            let again = AnimationDesc::from_json(&desc.to_json()).unwrap();
            let b = again.validate().unwrap();
            for f in 0..5 {
                let (fa, fb) = (a.frame(f), b.frame(f));
                for (ta, tb) in fa.triangles.iter().zip(&fb.triangles) {
                    for k in 0..3 {
                        assert!((ta.v[k] - tb.v[k]).length() < 1e-12, "{name} frame {f}");
                    }
                }
            }
            assert_ne!(a.frame(0), a.frame(4), "{name} does not move");
        }
        let e = builtin_animation("nope", &AnimationOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown built-in animation 'nope' (expected one of: starburst-rotate, comb-slide, corner-enter, checker-45, edge-creep)"
        );
        let o = AnimationOptions {
            step: Some(f64::INFINITY),
            ..Default::default()
        };
        let e = builtin_animation("edge-creep", &o).unwrap_err();
        assert_eq!(e.to_string(), "step must be finite");
    }

    #[test]
    fn edge_creep_moves_the_edge_by_the_step_along_its_normal() {
        let o = AnimationOptions {
            frames: Some(101),
            angle: Some(30.0),
            ..Default::default()
        };
        let a = builtin_animation("edge-creep", &o)
            .unwrap()
            .validate()
            .unwrap();
        // Signed distance of the image centre from the edge through vertices 0 and 1.
        let dist = |f: u32| {
            let v = a.frame(f).triangles[0].v;
            let (p, q) = (v[0], v[1]);
            let d = (q - p).normalize();
            let c = DVec3::new(8.0, 8.0, 0.0) - p;
            d.x * c.y - d.y * c.x
        };
        for f in [1, 37, 100] {
            assert!(
                (dist(0) - dist(f) - 0.01 * f as f64).abs() < 1e-9,
                "frame {f}"
            );
        }
    }

    #[test]
    fn corner_enters_the_pixel_across_both_samples_at_once() {
        let a = builtin_animation("corner-enter", &AnimationOptions::default())
            .unwrap()
            .validate()
            .unwrap();
        let corner = |f: u32| a.frame(f).triangles[0].v[2];
        assert_eq!(corner(0), DVec3::new(7.3, 7.3, 0.0));
        // 0.05 px a frame along (1, 1): the corner is on pixel (8, 8)'s centre at frame 24.
        assert!((corner(24) - DVec3::new(8.5, 8.5, 0.0)).length() < 1e-12);
    }
}
