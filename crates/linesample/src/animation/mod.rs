//! Animated scenes: a base scene plus keyframed transforms and camera keys
//! (`docs/animation-format.md`).
//!
//! An animation file names a base scene (inline `scene` or a `scene_builtin` generator call),
//! a frame count, transform *tracks* that move groups of triangles, and *camera keys*. Frame
//! `f`'s scene ([`Animation::frame`]) is a plain validated [`Scene`], so every method of
//! [`crate::render`] renders it unchanged.
//!
//! Design decisions:
//! - **Linear interpolation of the parameters**, not of matrices: a key sets any of
//!   `translate`, `rotate_deg`, `about`, `scale`, and each parameter is interpolated linearly
//!   in the frame number between the keys that set it, held constant before its first and
//!   after its last key. A parameter no key sets keeps its identity value. Interpolating the
//!   angle (not a rotation matrix) is what makes a slow rotation slow: a key from 0° to 720°
//!   turns twice. Linear keys give piecewise-constant speed, which is what a temporal study
//!   wants (a constant sub-pixel step per frame).
//! - **Transforms act in the x–y plane**: rotation (degrees from +x towards +y, clockwise on
//!   screen since y points down) and uniform scale about the point `about` of the *original*
//!   coordinates, then translation by `translate` (x, y and z). Depth (z) is only translated,
//!   so a pixel-space scene keeps its depth order under rotation and scale.
//! - **Triangle indices** refer to the validated base scene's triangle list, in its order.
//!   A triangle may belong to at most one track (two would be ambiguous: which applies first).
//! - **Camera keys** override the base scene camera's fields per frame (`eye`, `target`, `up`,
//!   `fov_y_deg` for perspective, `height` for orthographic), each interpolated like a
//!   transform parameter. Every frame's camera is validated when the animation is loaded, so
//!   a key that puts the eye on the target fails with the frame number before any rendering.

use crate::builtin::{self, BuiltinOptions};
use crate::camera::{Camera, CameraDesc};
use crate::scene::{Scene, SceneDesc, SceneError, Triangle};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The built-in animations, defined beside the built-in scenes in [`crate::builtin`].
pub use crate::builtin::{builtin_animation, AnimationOptions, ANIMATIONS};

/// Largest accepted frame count.
pub const MAX_FRAMES: u32 = 100_000;

/// An animation file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnimationDesc {
    /// The base scene, inline (exclusive with `scene_builtin`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<SceneDesc>,
    /// The base scene from a built-in generator (exclusive with `scene`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene_builtin: Option<BuiltinSceneRef>,
    /// Number of frames, numbered `0..frames`.
    pub frames: u32,
    /// Transform tracks.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tracks: Vec<TrackDesc>,
    /// Camera keys (the base scene must have a camera).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub camera_keys: Vec<CameraKeyDesc>,
}

/// A call of a built-in scene generator ([`crate::builtin`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuiltinSceneRef {
    /// Generator name (`edge`, `starburst`, `comb`, `checker`, `tiles`).
    pub name: String,
    /// Image width (default per scene).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<u32>,
    /// Image height (default per scene).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<u32>,
    /// The generator's `angle` in degrees.
    #[serde(default)]
    pub angle: f64,
    /// The generator's `offset` in pixels.
    #[serde(default)]
    pub offset: f64,
    /// The generator's `count`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
}

/// One triangle index, or a half-open range `[start, end)` of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TriangleSel {
    /// One triangle.
    Index(usize),
    /// Triangles `start..end`.
    Range([usize; 2]),
}

/// A group of triangles and the keys that move it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackDesc {
    /// Which triangles (default: all of them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triangles: Option<Vec<TriangleSel>>,
    /// Keys in increasing frame order.
    pub keys: Vec<TransformKeyDesc>,
}

/// A transform key: any of the parameters, at a frame.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformKeyDesc {
    /// Frame number (0-based; may lie past the last frame to set a speed).
    pub frame: u32,
    /// Translation `[x, y, z]` (identity `[0, 0, 0]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub translate: Option<[f64; 3]>,
    /// Rotation in degrees, +x towards +y (identity 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotate_deg: Option<f64>,
    /// Centre of rotation and scale, `[x, y]` in the original coordinates (default origin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub about: Option<[f64; 2]>,
    /// Uniform scale in the x–y plane, positive (identity 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
}

/// A camera key: the fields it overrides, at a frame.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraKeyDesc {
    /// Frame number (0-based).
    pub frame: u32,
    /// Eye position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eye: Option<[f64; 3]>,
    /// Point looked at.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<[f64; 3]>,
    /// Up hint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub up: Option<[f64; 3]>,
    /// Vertical field of view in degrees (perspective cameras).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fov_y_deg: Option<f64>,
    /// View height in world units (orthographic cameras).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
}

/// An animation that could not be read or is invalid: the same two cases as a scene (a JSON
/// position, or a field path such as `tracks[1].keys[0].scale`).
pub type AnimationError = SceneError;

fn invalid(field: impl Into<String>, message: impl Into<String>) -> AnimationError {
    AnimationError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// A scene error inside the animation's base scene or a frame's camera, under `prefix`.
fn nested(prefix: &str, e: SceneError) -> AnimationError {
    match e {
        SceneError::Invalid { field, message } => invalid(format!("{prefix}.{field}"), message),
        SceneError::Json { message, .. } => invalid(prefix, message),
    }
}

/// A keyed parameter of up to three components: `(frame, value)` in increasing frame order.
#[derive(Clone, Debug, PartialEq, Default)]
struct Curve {
    keys: Vec<(f64, [f64; 3])>,
}

impl Curve {
    /// The value at frame `t`: linear between keys, held before the first and after the
    /// last; `None` when no key sets the parameter.
    fn at(&self, t: f64) -> Option<[f64; 3]> {
        let (first, last) = (self.keys.first()?, self.keys.last()?);
        if t <= first.0 {
            return Some(first.1);
        }
        if t >= last.0 {
            return Some(last.1);
        }
        let k = self.keys.partition_point(|&(f, _)| f <= t);
        let ((f0, a), (f1, b)) = (self.keys[k - 1], self.keys[k]);
        let u = (t - f0) / (f1 - f0);
        Some([0, 1, 2].map(|c| a[c] + (b[c] - a[c]) * u))
    }
}

/// The four parameters of one track, validated.
#[derive(Clone, Debug, PartialEq)]
struct Track {
    triangles: Vec<usize>,
    translate: Curve,
    rotate_deg: Curve,
    about: Curve,
    scale: Curve,
}

/// The similarity transform of one track at one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation.
    pub translate: DVec3,
    /// Rotation in degrees (+x towards +y).
    pub rotate_deg: f64,
    /// Centre of rotation and scale (x, y).
    pub about: [f64; 2],
    /// Uniform x–y scale.
    pub scale: f64,
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        translate: DVec3::ZERO,
        rotate_deg: 0.0,
        about: [0.0, 0.0],
        scale: 1.0,
    };

    /// `p' = about + s·R(θ)·(p.xy − about)`, then `+ translate` (z only translated).
    pub fn apply(&self, p: DVec3) -> DVec3 {
        let (s, c) = self.rotate_deg.to_radians().sin_cos();
        let (x, y) = (p.x - self.about[0], p.y - self.about[1]);
        DVec3::new(
            self.about[0] + self.scale * (c * x - s * y),
            self.about[1] + self.scale * (s * x + c * y),
            p.z,
        ) + self.translate
    }
}

impl Track {
    fn transform(&self, t: f64) -> Transform {
        let id = Transform::IDENTITY;
        Transform {
            translate: self.translate.at(t).map_or(id.translate, DVec3::from_array),
            rotate_deg: self.rotate_deg.at(t).map_or(id.rotate_deg, |v| v[0]),
            about: self.about.at(t).map_or(id.about, |v| [v[0], v[1]]),
            scale: self.scale.at(t).map_or(id.scale, |v| v[0]),
        }
    }
}

/// A validated animation: every frame's scene can be built and is valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    base: Scene,
    frames: u32,
    tracks: Vec<Track>,
    /// One validated camera per frame when there are camera keys.
    cameras: Option<Vec<Camera>>,
}

impl Animation {
    /// Parses and validates animation JSON text.
    pub fn from_json(text: &str) -> Result<Animation, AnimationError> {
        AnimationDesc::from_json(text)?.validate()
    }

    /// Number of frames.
    pub fn frames(&self) -> u32 {
        self.frames
    }

    /// The base (untransformed) scene.
    pub fn base(&self) -> &Scene {
        &self.base
    }

    /// The transform of track `k` at frame `t` (fractional frames interpolate too).
    pub fn track_transform(&self, k: usize, t: f64) -> Transform {
        self.tracks[k].transform(t)
    }

    /// Frame `f`'s scene (frames past the last hold the last frame's camera).
    pub fn frame(&self, f: u32) -> Scene {
        let mut scene = self.base.clone();
        let t = f as f64;
        for track in &self.tracks {
            let xf = track.transform(t);
            for &i in &track.triangles {
                let tri = &mut scene.triangles[i];
                tri.v = tri.v.map(|p| xf.apply(p));
            }
        }
        if let Some(cams) = &self.cameras {
            scene.camera = Some(cams[(f as usize).min(cams.len() - 1)]);
        }
        scene
    }
}

impl AnimationDesc {
    /// Parses animation JSON text (no validation beyond the JSON shape).
    pub fn from_json(text: &str) -> Result<AnimationDesc, AnimationError> {
        serde_json::from_str(text).map_err(AnimationError::from)
    }

    /// Pretty JSON text of this description.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("an animation description always serializes")
    }

    /// The base scene's description (generated for `scene_builtin`).
    pub fn base_desc(&self) -> Result<SceneDesc, AnimationError> {
        match (&self.scene, &self.scene_builtin) {
            (Some(s), None) => Ok(s.clone()),
            (None, Some(b)) => {
                let o = BuiltinOptions {
                    width: b.width,
                    height: b.height,
                    angle: b.angle,
                    offset: b.offset,
                    count: b.count,
                };
                builtin::generate(&b.name, &o).map_err(|e| invalid("scene_builtin", e))
            }
            (Some(_), Some(_)) => Err(invalid(
                "scene",
                "give either `scene` or `scene_builtin`, not both",
            )),
            (None, None) => Err(invalid(
                "scene",
                "missing: give `scene` (a scene object) or `scene_builtin`",
            )),
        }
    }

    /// Validates the description into an [`Animation`]. A base scene with `meshes` needs
    /// [`AnimationDesc::validate_with`], since the core reads no files.
    pub fn validate(&self) -> Result<Animation, AnimationError> {
        self.validate_with(Vec::new())
    }

    /// Validates with the base scene's mesh triangles, loaded by the caller (the
    /// `linesample-mesh` crate): they follow the scene's own `triangles` in the list that
    /// tracks index, mesh by mesh in file order.
    pub fn validate_with(
        &self,
        mesh_triangles: Vec<Triangle>,
    ) -> Result<Animation, AnimationError> {
        let desc = self.base_desc()?;
        let prefix = if self.scene.is_some() {
            "scene"
        } else {
            "scene_builtin"
        };
        let base = desc
            .validate_with(mesh_triangles)
            .map_err(|e| nested(prefix, e))?;
        if self.frames == 0 || self.frames > MAX_FRAMES {
            return Err(invalid(
                "frames",
                format!("must be between 1 and {MAX_FRAMES}, got {}", self.frames),
            ));
        }
        let mut owner: Vec<Option<usize>> = vec![None; base.triangles.len()];
        let tracks = self
            .tracks
            .iter()
            .enumerate()
            .map(|(k, t)| validate_track(k, t, &mut owner))
            .collect::<Result<Vec<_>, _>>()?;
        let cameras = match (&desc.camera, self.camera_keys.is_empty()) {
            (_, true) => None,
            (None, false) => {
                return Err(invalid(
                    "camera_keys",
                    "the base scene has no camera (move pixel-space triangles with tracks)",
                ))
            }
            (Some(cam), false) => Some(camera_frames(cam, &self.camera_keys, self.frames, &base)?),
        };
        Ok(Animation {
            base,
            frames: self.frames,
            tracks,
            cameras,
        })
    }
}

fn check_finite(field: &str, v: &[f64]) -> Result<(), AnimationError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(invalid(field, format!("{v:?} is not finite")))
    }
}

/// Checks that key frames strictly increase.
fn check_order(field: &str, frames: impl Iterator<Item = u32>) -> Result<(), AnimationError> {
    let mut prev: Option<u32> = None;
    for (i, f) in frames.enumerate() {
        if let Some(p) = prev {
            if f <= p {
                return Err(invalid(
                    format!("{field}[{i}].frame"),
                    format!("{f} is not after the previous key's frame {p} (keys must be in increasing frame order)"),
                ));
            }
        }
        prev = Some(f);
    }
    Ok(())
}

/// Expands a track's selectors into indices, marking each triangle's owner track.
fn select(
    k: usize,
    sel: &Option<Vec<TriangleSel>>,
    owner: &mut [Option<usize>],
) -> Result<Vec<usize>, AnimationError> {
    let n = owner.len();
    let field = format!("tracks[{k}].triangles");
    let ranges: Vec<(String, usize, usize)> = match sel {
        None => vec![(field.clone(), 0, n)],
        Some(list) if list.is_empty() => {
            return Err(invalid(
                &field,
                "empty list (leave the field out to select every triangle)",
            ))
        }
        Some(list) => list
            .iter()
            .enumerate()
            .map(|(i, s)| match *s {
                TriangleSel::Index(a) => (format!("{field}[{i}]"), a, a + 1),
                TriangleSel::Range([a, b]) => (format!("{field}[{i}]"), a, b),
            })
            .collect(),
    };
    let mut out = vec![];
    for (f, a, b) in ranges {
        if a >= b {
            return Err(invalid(
                f,
                format!("range [{a}, {b}) is empty (ranges are [start, end) with start < end)"),
            ));
        }
        if b > n {
            return Err(invalid(
                f,
                format!(
                    "triangle {} does not exist: the scene has {n} triangles",
                    b - 1
                ),
            ));
        }
        for (i, o) in owner.iter_mut().enumerate().take(b).skip(a) {
            if let Some(other) = *o {
                return Err(invalid(
                    f,
                    format!("triangle {i} is already moved by tracks[{other}] (a triangle may be in one track only)"),
                ));
            }
            *o = Some(k);
            out.push(i);
        }
    }
    Ok(out)
}

fn validate_track(
    k: usize,
    t: &TrackDesc,
    owner: &mut [Option<usize>],
) -> Result<Track, AnimationError> {
    let triangles = select(k, &t.triangles, owner)?;
    let field = format!("tracks[{k}].keys");
    if t.keys.is_empty() {
        return Err(invalid(&field, "a track needs at least one key"));
    }
    check_order(&field, t.keys.iter().map(|key| key.frame))?;
    let mut track = Track {
        triangles,
        translate: Curve::default(),
        rotate_deg: Curve::default(),
        about: Curve::default(),
        scale: Curve::default(),
    };
    for (i, key) in t.keys.iter().enumerate() {
        let at = |name: &str| format!("{field}[{i}].{name}");
        let f = key.frame as f64;
        let mut set = false;
        if let Some(v) = key.translate {
            check_finite(&at("translate"), &v)?;
            track.translate.keys.push((f, v));
            set = true;
        }
        if let Some(a) = key.rotate_deg {
            check_finite(&at("rotate_deg"), &[a])?;
            track.rotate_deg.keys.push((f, [a, 0.0, 0.0]));
            set = true;
        }
        if let Some(p) = key.about {
            check_finite(&at("about"), &p)?;
            track.about.keys.push((f, [p[0], p[1], 0.0]));
            set = true;
        }
        if let Some(s) = key.scale {
            // Linear interpolation between positive scales stays positive, so every frame's
            // triangles stay non-degenerate.
            if !(s.is_finite() && s > 0.0) {
                return Err(invalid(
                    at("scale"),
                    format!("must be positive and finite, got {s}"),
                ));
            }
            track.scale.keys.push((f, [s, 0.0, 0.0]));
            set = true;
        }
        if !set {
            return Err(invalid(
                format!("{field}[{i}]"),
                "the key sets nothing (give translate, rotate_deg, about or scale)",
            ));
        }
    }
    Ok(track)
}

/// Builds and validates every frame's camera from the base camera and the keys.
fn camera_frames(
    base: &CameraDesc,
    keys: &[CameraKeyDesc],
    frames: u32,
    scene: &Scene,
) -> Result<Vec<Camera>, AnimationError> {
    check_order("camera_keys", keys.iter().map(|k| k.frame))?;
    let perspective = matches!(base, CameraDesc::Perspective { .. });
    let mut curves: [Curve; 5] = Default::default();
    for (i, key) in keys.iter().enumerate() {
        let at = |name: &str| format!("camera_keys[{i}].{name}");
        let f = key.frame as f64;
        let fields: [(&str, Option<[f64; 3]>); 5] = [
            ("eye", key.eye),
            ("target", key.target),
            ("up", key.up),
            ("fov_y_deg", key.fov_y_deg.map(|v| [v, 0.0, 0.0])),
            ("height", key.height.map(|v| [v, 0.0, 0.0])),
        ];
        if fields.iter().all(|(_, v)| v.is_none()) {
            return Err(invalid(
                format!("camera_keys[{i}]"),
                "the key sets nothing (give eye, target, up, fov_y_deg or height)",
            ));
        }
        for (c, (name, v)) in fields.into_iter().enumerate() {
            let Some(v) = v else { continue };
            if (name == "fov_y_deg" && !perspective) || (name == "height" && perspective) {
                let kind = if perspective {
                    "perspective"
                } else {
                    "orthographic"
                };
                return Err(invalid(
                    at(name),
                    format!("does not apply to the scene's {kind} camera"),
                ));
            }
            check_finite(&at(name), &v)?;
            curves[c].keys.push((f, v));
        }
    }
    (0..frames)
        .map(|f| {
            let t = f as f64;
            let mut cam = base.clone();
            let (eye, target, up, extra) = match &mut cam {
                CameraDesc::Perspective {
                    eye,
                    target,
                    up,
                    fov_y_deg,
                    ..
                } => (eye, target, up, fov_y_deg),
                CameraDesc::Orthographic {
                    eye,
                    target,
                    up,
                    height,
                } => (eye, target, up, height),
            };
            for (c, slot) in [eye, target, up].into_iter().enumerate() {
                if let Some(v) = curves[c].at(t) {
                    *slot = v;
                }
            }
            let extra_curve = if perspective { &curves[3] } else { &curves[4] };
            if let Some(v) = extra_curve.at(t) {
                *extra = v[0];
            }
            cam.validate(scene.width, scene.height)
                .map_err(|e| nested(&format!("camera_keys (at frame {f})"), e))
        })
        .collect()
}

#[cfg(test)]
mod tests;
