//! The animation file format as written (`docs/animation-format.md`): the serde
//! description types, read and printed as JSON and checked by [`AnimationDesc::validate`].

use super::AnimationError;
use crate::scene::SceneDesc;
use serde::{Deserialize, Serialize};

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

impl AnimationDesc {
    /// Parses animation JSON text (no validation beyond the JSON shape).
    pub fn from_json(text: &str) -> Result<AnimationDesc, AnimationError> {
        serde_json::from_str(crate::scene::without_bom(text)).map_err(AnimationError::from)
    }

    /// Pretty JSON text of this description.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("an animation description always serializes")
    }
}
