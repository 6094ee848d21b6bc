//! Checks on a glTF file's JSON made before the `gltf` crate reads it, so that files from
//! other tools get a message that names their problem rather than a serde message:
//! - glTF 1.0 (its `asset.version`, a GLB header of version 1, or the 1.0 layout of
//!   top-level objects keyed by name where 2.0 has arrays) is refused as
//!   "glTF 1.0 is not supported (only 2.0)" (1.0 read as 2.0 gave
//!   "invalid type: map, expected a sequence");
//! - each entry of `extensionsRequired` but those read ([`SUPPORTED_EXTENSIONS`]) is refused
//!   by name ("KHR_draco_mesh_compression is required but not supported"): a compressed
//!   primitive read without its extension gave "Missing data";
//! - materials with `alphaMode` `MASK` or `BLEND` are drawn opaque, with one warning naming
//!   them (the renderer has no transparency).
//!
//! JSON that does not parse is left to the `gltf` crate, whose message has the line and
//! column.

use serde_json::Value;

/// Top-level glTF properties that are arrays in 2.0 and objects keyed by id in 1.0.
const COLLECTIONS: [&str; 6] = [
    "meshes",
    "accessors",
    "nodes",
    "buffers",
    "bufferViews",
    "materials",
];

/// The refusal of a glTF 1.0 file.
pub const GLTF1: &str = "glTF 1.0 is not supported (only 2.0)";

/// Checks glTF JSON or GLB bytes (see the module doc); returns the warnings.
pub fn check(bytes: &[u8]) -> Result<Vec<String>, String> {
    let json = if bytes.starts_with(b"glTF") {
        if bytes.get(4..8) == Some(&1u32.to_le_bytes()[..]) {
            return Err(GLTF1.into());
        }
        match glb_json(bytes) {
            Some(j) => j,
            None => return Ok(vec![]), // the container check names what is wrong
        }
    } else {
        bytes
    };
    let Ok(root) = serde_json::from_slice::<Value>(json) else {
        return Ok(vec![]);
    };
    check_version(&root)?;
    check_required_extensions(&root)?;
    Ok(alpha_mode_warning(&root).into_iter().collect())
}

/// The JSON chunk of a GLB file, when its header and first chunk are in bounds.
fn glb_json(bytes: &[u8]) -> Option<&[u8]> {
    let len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
    bytes.get(20..20usize.checked_add(len)?)
}

fn check_version(root: &Value) -> Result<(), String> {
    let version = root.pointer("/asset/version").and_then(Value::as_str);
    let old_layout = COLLECTIONS
        .iter()
        .any(|k| root.get(k).is_some_and(Value::is_object));
    if version.is_some_and(|v| v.starts_with("1.") || v == "1") || old_layout {
        return Err(GLTF1.into());
    }
    Ok(())
}

/// The extensions the reader implements (so a file may require them).
pub const SUPPORTED_EXTENSIONS: [&str; 1] = ["KHR_texture_transform"];

fn check_required_extensions(root: &Value) -> Result<(), String> {
    let required: Vec<&str> = root
        .get("extensionsRequired")
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let required: Vec<&str> = required
        .into_iter()
        .filter(|e| !SUPPORTED_EXTENSIONS.contains(e))
        .collect();
    match required.as_slice() {
        [] => Ok(()),
        [one] => Err(format!("{one} is required but not supported")),
        many => Err(format!(
            "{} are required but not supported",
            many.join(", ")
        )),
    }
}

/// One warning naming the materials whose `alphaMode` is `MASK` or `BLEND` (at most five
/// named, then a count).
fn alpha_mode_warning(root: &Value) -> Option<String> {
    let materials = root.get("materials").and_then(Value::as_array)?;
    let named: Vec<String> = materials
        .iter()
        .enumerate()
        .filter_map(|(i, m)| {
            let mode = m.get("alphaMode").and_then(Value::as_str)?;
            (mode == "MASK" || mode == "BLEND").then(|| {
                match m.get("name").and_then(Value::as_str) {
                    Some(n) => format!("{i} '{n}' ({mode})"),
                    None => format!("{i} ({mode})"),
                }
            })
        })
        .collect();
    let (first, rest) = named.split_at(named.len().min(5));
    if first.is_empty() {
        return None;
    }
    let more = if rest.is_empty() {
        String::new()
    } else {
        format!(" and {} more", rest.len())
    };
    Some(format!(
        "material{} {}{more}: alphaMode rendered opaque (transparency is not drawn)",
        if named.len() == 1 { "" } else { "s" },
        first.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_one_is_named() {
        for json in [
            r#"{"asset": {"version": "1.0"}}"#,
            r#"{"meshes": {"mesh0": {"primitives": []}}}"#,
        ] {
            assert_eq!(check(json.as_bytes()), Err(GLTF1.to_string()), "{json}");
        }
        let mut glb = b"glTF".to_vec();
        glb.extend_from_slice(&1u32.to_le_bytes());
        glb.extend_from_slice(&[0; 12]);
        assert_eq!(check(&glb), Err(GLTF1.to_string()));
        assert_eq!(check(br#"{"asset": {"version": "2.0"}}"#), Ok(vec![]));
    }

    #[test]
    fn required_extensions_name_themselves() {
        let one = r#"{"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_draco_mesh_compression"]}"#;
        assert_eq!(
            check(one.as_bytes()),
            Err("KHR_draco_mesh_compression is required but not supported".into())
        );
        let two = r#"{"asset": {"version": "2.0"}, "extensionsRequired": ["A", "KHR_texture_transform", "B"]}"#;
        assert_eq!(
            check(two.as_bytes()),
            Err("A, B are required but not supported".into())
        );
        let read =
            r#"{"asset": {"version": "2.0"}, "extensionsRequired": ["KHR_texture_transform"]}"#;
        assert_eq!(check(read.as_bytes()), Ok(vec![]));
    }

    #[test]
    fn alpha_modes_warn_once() {
        let json = r#"{"asset": {"version": "2.0"}, "materials": [
            {"name": "glass", "alphaMode": "BLEND"}, {"alphaMode": "OPAQUE"}, {"alphaMode": "MASK"}]}"#;
        assert_eq!(
            check(json.as_bytes()).unwrap(),
            ["materials 0 'glass' (BLEND), 2 (MASK): alphaMode rendered opaque (transparency is not drawn)"]
        );
    }
}
