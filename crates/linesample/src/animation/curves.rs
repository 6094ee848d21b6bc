//! Keyframe interpolation: a keyed parameter (`Curve`), a track's four parameters
//! (`Track`) and the similarity [`Transform`] they give at a frame (module docs of
//! [`super`]: linear in the frame number, held outside the keys).

use crate::camera::CameraDesc;
use glam::DVec3;

/// A keyed parameter of up to three components: `(frame, value)` in increasing frame order.
#[derive(Clone, Debug, PartialEq, Default)]
pub(super) struct Curve {
    pub(super) keys: Vec<(f64, [f64; 3])>,
}

impl Curve {
    /// The value at frame `t`: linear between keys, held before the first and after the
    /// last; `None` when no key sets the parameter.
    pub(super) fn at(&self, t: f64) -> Option<[f64; 3]> {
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
pub(super) struct Track {
    pub(super) triangles: Vec<usize>,
    pub(super) translate: Curve,
    pub(super) rotate_deg: Curve,
    pub(super) about: Curve,
    pub(super) scale: Curve,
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
    /// The track's transform at frame `t` (identity for the parameters no key sets).
    pub(super) fn transform(&self, t: f64) -> Transform {
        let id = Transform::IDENTITY;
        Transform {
            translate: self.translate.at(t).map_or(id.translate, DVec3::from_array),
            rotate_deg: self.rotate_deg.at(t).map_or(id.rotate_deg, |v| v[0]),
            about: self.about.at(t).map_or(id.about, |v| [v[0], v[1]]),
            scale: self.scale.at(t).map_or(id.scale, |v| v[0]),
        }
    }
}

/// The camera keys: the base camera and one curve per keyed field (`eye`, `target`, `up`,
/// `fov_y_deg`, `height`, in that order; the last two of one component).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct CameraTrack {
    pub(super) base: CameraDesc,
    pub(super) curves: [Curve; 5],
}

impl CameraTrack {
    /// The camera at frame `t` (fractional frames interpolate too), not yet validated.
    pub(super) fn at(&self, t: f64) -> CameraDesc {
        let mut cam = self.base.clone();
        let (eye, target, up, extra, extra_curve) = match &mut cam {
            CameraDesc::Perspective {
                eye,
                target,
                up,
                fov_y_deg,
                ..
            } => (eye, target, up, fov_y_deg, &self.curves[3]),
            CameraDesc::Orthographic {
                eye,
                target,
                up,
                height,
            } => (eye, target, up, height, &self.curves[4]),
        };
        for (c, slot) in [eye, target, up].into_iter().enumerate() {
            if let Some(v) = self.curves[c].at(t) {
                *slot = v;
            }
        }
        if let Some(v) = extra_curve.at(t) {
            *extra = v[0];
        }
        cam
    }
}
