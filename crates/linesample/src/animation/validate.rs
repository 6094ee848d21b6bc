//! Validation of an [`AnimationDesc`] into an [`Animation`]: the base scene, the frame
//! count, each track's triangle selection and keys, and every frame's camera. Errors name
//! the field (`tracks[1].keys[0].scale`), as a scene's do.

use super::curves::{CameraTrack, Curve, Track};
use super::format::{AnimationDesc, CameraKeyDesc, TrackDesc, TriangleSel};
use super::{Animation, AnimationError, MAX_FRAMES};
use crate::builtin::{self, BuiltinOptions};
use crate::camera::{Camera, CameraDesc};
use crate::scene::{Scene, SceneDesc, SceneError, Triangle};
use crate::texture::Texture;
use std::sync::Arc;

/// An [`AnimationError::Invalid`] at `field`.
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

impl AnimationDesc {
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
                builtin::generate(&b.name, &o).map_err(|e| invalid("scene_builtin", e.to_string()))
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
        self.validate_with_textures(mesh_triangles, Vec::new())
    }

    /// [`AnimationDesc::validate_with`] for mesh triangles that may be textured (as
    /// [`SceneDesc::validate_with_textures`]): every frame carries the textures, and a
    /// track moves a triangle's vertices with its texture coordinates attached.
    pub fn validate_with_textures(
        &self,
        mesh_triangles: Vec<Triangle>,
        textures: Vec<Arc<Texture>>,
    ) -> Result<Animation, AnimationError> {
        let desc = self.base_desc()?;
        let prefix = if self.scene.is_some() {
            "scene"
        } else {
            "scene_builtin"
        };
        let base = desc
            .validate_with_textures(mesh_triangles, textures)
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
        let camera_track = match (&desc.camera, self.camera_keys.is_empty()) {
            (_, true) => None,
            (None, false) => {
                return Err(invalid(
                    "camera_keys",
                    "the base scene has no camera (move pixel-space triangles with tracks)",
                ))
            }
            (Some(cam), false) => Some(camera_track(cam, &self.camera_keys)?),
        };
        let cameras = camera_track
            .as_ref()
            .map(|track| camera_frames(track, self.frames, &base))
            .transpose()?;
        Ok(Animation {
            base,
            frames: self.frames,
            tracks,
            cameras,
            camera_track,
            shutter: None,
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

/// The camera keys over the base camera, checked: in frame order, each setting a field that
/// applies to the base camera's kind, every value finite.
fn camera_track(base: &CameraDesc, keys: &[CameraKeyDesc]) -> Result<CameraTrack, AnimationError> {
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
    Ok(CameraTrack {
        base: base.clone(),
        curves,
    })
}

/// The camera of `track` at frame `t` (fractional for a shutter's ends), validated for
/// `scene`'s image; an error names the frame.
pub(super) fn camera_at(
    track: &CameraTrack,
    t: f64,
    scene: &Scene,
) -> Result<Camera, AnimationError> {
    track
        .at(t)
        .validate(scene.width, scene.height)
        .map_err(|e| nested(&format!("camera_keys (at frame {t})"), e))
}

/// Every frame's camera, validated.
fn camera_frames(
    track: &CameraTrack,
    frames: u32,
    scene: &Scene,
) -> Result<Vec<Camera>, AnimationError> {
    (0..frames)
        .map(|f| camera_at(track, f as f64, scene))
        .collect()
}
