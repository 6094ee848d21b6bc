//! Named views (`--view front|back|left|right|top|bottom|iso`) and the up axis of each mesh
//! format, for meshes framed without a camera of their own.
//!
//! Conventions. With +Y up (glTF, OBJ, PLY, JSON scenes): right-handed, the *front* of a
//! model faces +Z (glTF 2.0 §3.4: "the front of a glTF asset faces +Z"), its right is +X. The
//! `front` view looks from +Z towards −Z, `right` from +X, `top` from +Y with −Z (the back)
//! at the top of the image, `bottom` from −Y with +Z at the top, and `iso`, the default, from
//! the direction (1, 1, 1): above, in front, to the right, the three-quarter view.
//!
//! With +Z up (STL, the 3D-printing and CAD convention): the same views turned by +90° about
//! X, `(x, y, z) ↦ (x, −z, y)`, which takes +Y to +Z and the front (+Z) to −Y, as CAD front
//! views look from −Y towards +Y. This map is a rotation (determinant +1), so the views stay
//! right-handed.
//!
//! Up axis per format, the rule: glTF +Y (the specification), OBJ +Y (what Blender, Maya and
//! most exporters write), PLY +Y (the Stanford scans: bunny, dragon, Armadillo), STL +Z.
//! `--up` overrides it.

// The named views themselves (`ViewPreset`, `VIEW_NAMES`) are in `view`, which a
// `CameraRequest` holds one of; this module, which frames them, imports `view`, never the
// other way round.
use crate::view::{CameraRequest, Sphere};
pub use crate::view::{ViewPreset, VIEW_NAMES};
use crate::FileKind;
use glam::DVec3;

impl ViewPreset {
    /// The unit direction from the target to the eye and the camera's up vector, in a +Y-up
    /// world (see the module doc).
    fn y_up(self) -> (DVec3, DVec3) {
        match self {
            ViewPreset::Front => (DVec3::Z, DVec3::Y),
            ViewPreset::Back => (DVec3::NEG_Z, DVec3::Y),
            ViewPreset::Left => (DVec3::NEG_X, DVec3::Y),
            ViewPreset::Right => (DVec3::X, DVec3::Y),
            ViewPreset::Top => (DVec3::Y, DVec3::NEG_Z),
            ViewPreset::Bottom => (DVec3::NEG_Y, DVec3::Z),
            ViewPreset::Iso => (DVec3::ONE.normalize(), DVec3::Y),
        }
    }

    /// The direction from the target to the eye and the up vector, for a world whose up
    /// axis is `up`.
    pub fn direction(self, up: UpAxis) -> (DVec3, DVec3) {
        let (dir, cam_up) = self.y_up();
        (up.from_y_up(dir), up.from_y_up(cam_up))
    }
}

/// The +90° rotation about X, `(x, y, z) ↦ (x, −z, y)`, from a +Y-up to a +Z-up world.
fn z_up(v: DVec3) -> DVec3 {
    DVec3::new(v.x, -v.z, v.y)
}

/// Which world axis points up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpAxis {
    /// +Y.
    Y,
    /// +Z.
    Z,
}

impl UpAxis {
    /// `v`, given in a +Y-up world, in this one: itself for +Y, turned +90° about X for +Z.
    pub fn from_y_up(self, v: DVec3) -> DVec3 {
        match self {
            UpAxis::Y => v,
            UpAxis::Z => z_up(v),
        }
    }

    /// The world's up vector.
    pub fn vector(self) -> DVec3 {
        self.from_y_up(DVec3::Y)
    }

    /// The conventional up axis of a file of `kind` (the rule in the module doc).
    pub fn of(kind: FileKind) -> UpAxis {
        match kind {
            FileKind::Stl => UpAxis::Z,
            FileKind::Scene | FileKind::Obj | FileKind::Gltf | FileKind::Glb | FileKind::Ply => {
                UpAxis::Y
            }
        }
    }
}

/// Turns `preset` into an eye, target and up in `req`, framed (`fit`): the target is the
/// one asked for or the centre of `sphere`; an up asked for wins over the preset's. An eye
/// asked for as well is an error (the two say where to look from).
pub fn apply(
    req: &mut CameraRequest,
    preset: ViewPreset,
    up: UpAxis,
    sphere: Option<&Sphere>,
) -> Result<(), String> {
    if req.eye.is_some() {
        return Err("view and eye both say where the eye is: give one".into());
    }
    let (dir, cam_up) = preset.direction(up);
    let target = req
        .target
        .map(DVec3::from_array)
        .or(sphere.map(|s| s.center))
        .unwrap_or(DVec3::ZERO);
    req.target = Some(target.to_array());
    req.eye = Some((target + dir).to_array());
    req.up = Some(req.up.unwrap_or(cam_up.to_array()));
    req.fit = true;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [ViewPreset; 7] = [
        ViewPreset::Front,
        ViewPreset::Back,
        ViewPreset::Left,
        ViewPreset::Right,
        ViewPreset::Top,
        ViewPreset::Bottom,
        ViewPreset::Iso,
    ];

    #[test]
    fn names_round_trip_and_unknown_names_list_them() {
        for (p, name) in ALL.iter().zip(VIEW_NAMES.split(", ")) {
            assert_eq!(ViewPreset::parse(name), Ok(*p));
        }
        let e = ViewPreset::parse("side").unwrap_err();
        assert_eq!(
            e,
            format!("unknown view 'side' (expected one of {VIEW_NAMES})")
        );
    }

    #[test]
    fn views_are_unit_with_up_across_the_view_and_z_up_is_a_rotation() {
        for p in ALL {
            for axis in [UpAxis::Y, UpAxis::Z] {
                let (d, u) = p.direction(axis);
                assert!((d.length() - 1.0).abs() < 1e-15, "{p:?}");
                // The up vector is not along the view (the camera basis exists).
                assert!(d.cross(u).length() > 0.5, "{p:?} {axis:?}");
            }
            // Z-up views are the Y-up ones rotated: angles between them are kept.
            let (dy, uy) = p.direction(UpAxis::Y);
            let (dz, uz) = p.direction(UpAxis::Z);
            assert!((dy.dot(uy) - dz.dot(uz)).abs() < 1e-15);
            assert!((dy.cross(uy).dot(DVec3::X) - dz.cross(uz).dot(DVec3::X)).abs() < 1e-15);
        }
        // CAD front view: from −Y with +Z up; the iso view is above (+Z) for STL.
        assert_eq!(
            ViewPreset::Front.direction(UpAxis::Z),
            (DVec3::NEG_Y, DVec3::Z)
        );
        assert!(ViewPreset::Iso.direction(UpAxis::Z).0.z > 0.0);
        assert!(ViewPreset::Iso.direction(UpAxis::Y).0.y > 0.0);
    }

    #[test]
    fn apply_targets_the_centre_and_refuses_an_eye() {
        let s = Sphere {
            center: DVec3::new(1.0, 2.0, 3.0),
            radius: 1.0,
        };
        let mut req = CameraRequest::default();
        apply(&mut req, ViewPreset::Right, UpAxis::Y, Some(&s)).unwrap();
        assert_eq!(req.target, Some([1.0, 2.0, 3.0]));
        assert_eq!(req.eye, Some([2.0, 2.0, 3.0]));
        assert_eq!(req.up, Some([0.0, 1.0, 0.0]));
        assert!(req.fit);
        let mut req = CameraRequest {
            eye: Some([0.0; 3]),
            ..Default::default()
        };
        assert!(apply(&mut req, ViewPreset::Top, UpAxis::Y, Some(&s)).is_err());
    }
}
