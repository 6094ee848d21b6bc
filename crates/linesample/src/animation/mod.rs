//! Animated scenes: a base scene plus keyframed transforms and camera keys
//! (`docs/animation-format.md`).
//!
//! An animation file names a base scene (inline `scene` or a `scene_builtin` generator call),
//! a frame count, transform *tracks* that move groups of triangles, and *camera keys*. Frame
//! `f`'s scene ([`Animation::frame`]) is a plain validated [`Scene`], so every method of
//! [`mod@crate::render`] renders it unchanged.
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
//!
//! By concern: `format.rs` holds the file's description types ([`AnimationDesc`] and its
//! parts), `curves.rs` the keyframe interpolation ([`Transform`] and the keyed curves),
//! `validate.rs` the checks that turn a description into an [`Animation`], `builtin.rs` the
//! built-in animations ([`ANIMATIONS`]: the built-in scenes of [`crate::builtin`], which is a
//! layer below, moved by one track).

mod builtin;
mod curves;
mod format;
mod validate;

pub use curves::Transform;
pub use format::{
    AnimationDesc, BuiltinSceneRef, CameraKeyDesc, TrackDesc, TransformKeyDesc, TriangleSel,
};

pub use builtin::{builtin_animation, AnimationOptions, ANIMATIONS};

use crate::camera::Camera;
use crate::scene::{Scene, SceneError};
use curves::Track;

/// Largest accepted frame count.
pub const MAX_FRAMES: u32 = 100_000;

/// An animation that could not be read or is invalid: the same two cases as a scene (a JSON
/// position, or a field path such as `tracks[1].keys[0].scale`).
pub type AnimationError = SceneError;

/// A validated animation: every frame's scene can be built and is valid.
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    base: Scene,
    frames: u32,
    tracks: Vec<Track>,
    /// One validated camera per frame when there are camera keys.
    cameras: Option<Vec<Camera>>,
    /// The shutter, a fraction of the frame interval centred on each frame's time
    /// ([`Animation::with_shutter`]); `None`: no motion blur.
    shutter: Option<f64>,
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

    /// The same animation with each frame blurred over a shutter of `fraction` of the frame
    /// interval, centred on the frame's time, as film cameras and Blender do (0.5 is a 180°
    /// shutter; issue 31): frame `f`'s triangles move linearly from where the tracks put them
    /// at `f − fraction/2` to where they put them at `f + fraction/2` ([`Animation::frame`];
    /// a track's motion within one shutter is taken as linear). Camera keys are not blurred:
    /// each frame keeps its camera. Refused unless `0 < fraction ≤ 1`.
    pub fn with_shutter(self, fraction: f64) -> Result<Animation, AnimationError> {
        if !(fraction > 0.0 && fraction <= 1.0) {
            return Err(SceneError::Invalid {
                field: "shutter".into(),
                message: format!(
                    "must be in (0, 1], a fraction of the frame interval; got {fraction}"
                ),
            });
        }
        Ok(Animation {
            shutter: Some(fraction),
            ..self
        })
    }

    /// The shutter ([`Animation::with_shutter`]), if the frames are blurred.
    pub fn shutter(&self) -> Option<f64> {
        self.shutter
    }

    /// Frame `f`'s scene (frames past the last hold the last frame's camera). With a
    /// shutter ([`Animation::with_shutter`]) its tracked triangles move over it (`v_end`).
    pub fn frame(&self, f: u32) -> Scene {
        let mut scene = self.base.clone();
        let t = f as f64;
        for track in &self.tracks {
            let (open, close) = match self.shutter {
                None => (track.transform(t), None),
                Some(s) => (
                    track.transform(t - 0.5 * s),
                    Some(track.transform(t + 0.5 * s)),
                ),
            };
            for &i in &track.triangles {
                let tri = &mut scene.triangles[i];
                let v = tri.v;
                tri.v = v.map(|p| open.apply(p));
                // A base triangle's own `v_end` moves with the track when the frame is not
                // blurred by the animation's shutter; with one, the track's motion replaces it.
                tri.v_end = match close {
                    None => tri.v_end.map(|e| e.map(|p| open.apply(p))),
                    Some(xf) => Some(v.map(|p| xf.apply(p))),
                };
            }
        }
        if let Some(cams) = &self.cameras {
            scene.camera = Some(cams[(f as usize).min(cams.len() - 1)]);
        }
        scene
    }
}

#[cfg(test)]
mod tests;
