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
//! - **A shutter** ([`Animation::with_shutter`]) blurs each frame over the motion between
//!   its shutter's ends, taken as linear: a track's triangles move between where the track
//!   puts them at each end, and a camera the keys move within the shutter becomes the scene
//!   moving relative to the frame's own camera (each end's view, seen through the frame's
//!   camera), so every motion-blur method renders it as a plain moving scene.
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
use curves::{CameraTrack, Track};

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
    /// The camera keys, for the cameras at a shutter's ends.
    camera_track: Option<CameraTrack>,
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
    /// a track's motion within one shutter is taken as linear); and when the camera keys
    /// move the camera within the shutter, the scene moves relative to the frame's camera
    /// (see [`Animation::frame`]). Refused unless `0 < fraction ≤ 1`, and when a camera at
    /// a shutter's end is invalid (the error names the frame, `camera_keys (at frame 4.75)`).
    pub fn with_shutter(self, fraction: f64) -> Result<Animation, AnimationError> {
        if !(fraction > 0.0 && fraction <= 1.0) {
            return Err(SceneError::Invalid {
                field: "shutter".into(),
                message: format!(
                    "must be in (0, 1], a fraction of the frame interval; got {fraction}"
                ),
            });
        }
        if let Some(track) = &self.camera_track {
            for f in 0..self.frames {
                for t in shutter_ends(f, fraction) {
                    validate::camera_at(track, t, &self.base)?;
                }
            }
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
            let last = f.min(self.frames - 1);
            let mid = cams[last as usize];
            scene.camera = Some(mid);
            if let (Some(s), Some(track)) = (self.shutter, &self.camera_track) {
                let [open, close] = shutter_ends(last, s).map(|t| {
                    validate::camera_at(track, t, &self.base)
                        .expect("with_shutter validated the camera at every shutter's ends")
                });
                if open != mid || close != mid {
                    move_relative_to(&mut scene, [&open, &close], &mid);
                }
            }
        }
        scene
    }
}

/// The frame times at which frame `f`'s shutter of `fraction` opens and closes.
fn shutter_ends(f: u32, fraction: f64) -> [f64; 2] {
    let t = f as f64;
    [t - 0.5 * fraction, t + 0.5 * fraction]
}

/// A camera moving within the shutter, as the scene moving relative to the frame's camera
/// `mid` (issue 31). Each triangle's vertices at the shutter's ends (`v` and `v_end`, or `v`
/// at both for one that stands still) are taken into the view space of the camera at that
/// end, `[open, close]`, and back out to world space through `mid`'s, so that `mid` sees
/// each end where that end's camera saw it. The view-space coordinates `x` and `y` are scaled
/// by `mid`'s [`Camera::view_scale`] over the end camera's, so that a zoom (a keyed
/// `fov_y_deg` or `height`) projects alike. Between the ends the vertices move linearly in
/// view space (the motion is linearized, as a track's is: a camera turning by `θ` within the
/// shutter moves a point along the chord of its arc, `1 − cos(θ/2)` of its distance inward
/// at mid-shutter). View depth is kept, so clipping at the near plane (which keys do not
/// change) and depth order are those of each end. For a camera that only translates, the
/// motion is exactly the world moving the other way.
fn move_relative_to(scene: &mut Scene, ends: [&Camera; 2], mid: &Camera) {
    let relative = |cam: &Camera, p: glam::DVec3| {
        let v = cam.to_view(p);
        let k = mid.view_scale() / cam.view_scale();
        mid.to_world(glam::DVec3::new(v.x * k, v.y * k, v.z))
    };
    for tri in &mut scene.triangles {
        let end = tri.v_end.unwrap_or(tri.v);
        tri.v = tri.v.map(|p| relative(ends[0], p));
        tri.v_end = Some(end.map(|p| relative(ends[1], p)));
    }
}

#[cfg(test)]
mod tests;
